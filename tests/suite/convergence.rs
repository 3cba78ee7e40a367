//! The measured convergence order of each integrator on the goal net (no contacts), against a
//! reference run of RK4 at a step far below the sweep; why no such reference converges on the
//! hoop's net of tension-only cords; that one does on the smooth hoop; and that the hoop net's
//! swish converges as its mesh refines; and RK4 against the textbook RK4.

use crate::common::{goal_net, rms_difference, run};
use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::lab::naive::NaiveRk4;
use swish::physics::Integrator;

/// Simulated time of every run, s: long enough for the net to start falling under gravity and
/// its fast (overdamped) modes to settle, short enough to keep the test quick.
const DURATION: f64 = 0.1;

fn final_positions(integrator: Integrator, dt: f64) -> Vec<bevy::math::DVec3> {
    let steps = (DURATION / dt).round() as u64;
    run(&goal_net(integrator, dt), steps).solver().position.clone()
}

/// log2 of the error ratio between dt and dt/2, with the errors.
fn measured_order(integrator: Integrator, dt: f64, reference: &[bevy::math::DVec3]) -> (f64, f64, f64) {
    let coarse = rms_difference(&final_positions(integrator, dt), reference);
    let fine = rms_difference(&final_positions(integrator, dt / 2.0), reference);
    ((coarse / fine).log2(), coarse, fine)
}

#[test]
fn each_method_converges_at_its_theoretical_order() {
    let reference = final_positions(Integrator::Rk4, 1.0 / 64_000.0);
    // Each method in its asymptotic range: below its stability bound (about 0.8 ms here for the
    // explicit methods) and above where round-off takes over.
    let cases = [
        (Integrator::ExplicitEuler, 0.25e-3),
        (Integrator::SymplecticEuler, 0.25e-3),
        (Integrator::Verlet, 0.25e-3),
        (Integrator::Rk4, 0.25e-3),
        (Integrator::ImplicitEuler, 0.25e-3),
        // Its default substeps in each step: the substep shrinks with dt.
        (Integrator::Xpbd, 0.25e-3),
    ];
    let mut report = String::new();
    let mut failed = false;
    for (integrator, dt) in cases {
        let (order, coarse, fine) = measured_order(integrator, dt, &reference);
        let expected = integrator.order() as f64;
        report += &format!(
            "{integrator}: order {order:.3} (expected {expected}), errors {coarse:.3e} at {dt} s, {fine:.3e} at {} s\n",
            dt / 2.0
        );
        failed |= (order - expected).abs() > 0.15;
    }
    println!("{report}");
    assert!(!failed, "measured orders off by more than 0.15:\n{report}");
}

/// Why no RK4 reference converges on the hoop: its tension-only cords switch between slack and
/// taut, and a taut cord's damper force appears at once as it pulls taut, at instants the
/// integrator steps over. Where the switches fall between steps then decides the end state:
/// halving dt moves it by far more than 1e-12 m. It is not sensitivity to the state: a 1e-12 m
/// nudge stays about that size. The same kicked net with two-way springs has no switches, and
/// its reference converges as the goal net's does. (`cargo test convergence:: --
/// --nocapture` prints the four figures.)
///
/// Fails when the cords are two-way (no switches: the first assertion on the tension-only net).
#[test]
fn a_net_of_tension_only_cords_does_not_converge_as_dt_falls_and_two_way_springs_do() {
    use bevy::math::DVec3;
    use swish::lab::work_precision::{initial_solver, nudged, rms_difference, run_for};
    let mut scene = swish::scene::builtin::hoop();
    scene.balls.clear();
    let mut start = initial_solver(&scene);
    // Kick the net: every free knot moves sideways and down, the lower ones faster.
    let knots = start.model.particle_count;
    for i in 0..knots {
        if !start.model.is_pinned(i) {
            start.velocity[i] = DVec3::new(0.8, -0.5, 0.3) * (i as f64 / knots as f64);
        }
    }
    let (dt, horizon) = (0.001 / 64.0, 0.25);
    let growth_and_change = |start: &swish::physics::PhysicsState| {
        let end = run_for(start, Integrator::Rk4, dt, horizon).0;
        let from_nudged = run_for(&nudged(start, 1e-12), Integrator::Rk4, dt, horizon).0;
        let finer = run_for(start, Integrator::Rk4, dt / 2.0, horizon).0;
        (
            rms_difference(start, &end.position, &from_nudged.position),
            rms_difference(start, &end.position, &finer.position),
        )
    };
    let (slack_growth, slack_change) = growth_and_change(&start);
    let mut two_way = start.clone();
    two_way
        .model
        .springs
        .rows_mut()
        .iter_mut()
        .for_each(|s| s.tension_only = false);
    let (two_way_growth, two_way_change) = growth_and_change(&two_way);
    println!(
        "kicked hoop net, RK4 at 1/64 ms for {horizon} s: tension-only cords: nudge grew to {slack_growth:.2e} m, \
         halving dt moved the end by {slack_change:.2e} m; two-way springs: {two_way_growth:.2e} m and {two_way_change:.2e} m"
    );
    assert!(
        two_way_growth < 1e-10 && two_way_change < 1e-12,
        "two-way springs: a 1e-12 m nudge grew to {two_way_growth:.2e} m, halving dt moved the end by {two_way_change:.2e} m"
    );
    assert!(
        slack_change > 1e-9,
        "tension-only cords: halving dt moved the end by only {slack_change:.2e} m"
    );
    assert!(
        slack_growth < 1e-10,
        "tension-only cords: a 1e-12 m nudge grew to {slack_growth:.2e} m"
    );
}

/// The smooth hoop (two-way cords, the penalty cord contact) is an ordinary ODE through the
/// ball's passage: the work-precision chart's reference (RK4 at 1/256 ms for 0.55 s) moves by
/// under 1e-12 m when its dt is halved, while the ball falls through the net, touching only the
/// cords, and leaves it below.
#[test]
fn the_smooth_hoops_reference_converges_while_the_ball_goes_through_the_net() {
    use swish::lab::work_precision::{initial_solver, run_for};
    use swish::physics::contacts::Touches;
    let config = swish::lab::charts::ChartPlan::full().hoop_smooth;
    let start = initial_solver(&swish::scene::builtin::hoop_smooth());
    let (reference, finer) = std::thread::scope(|s| {
        let finer = s.spawn(|| run_for(&start, Integrator::Rk4, config.reference_dt / 2.0, config.horizon).0);
        let reference = run_for(&start, Integrator::Rk4, config.reference_dt, config.horizon).0;
        (reference, finer.join().expect("the finer run"))
    });
    let change = swish::lab::work_precision::rms_difference(&start, &reference.position, &finer.position);
    println!(
        "smooth hoop, RK4 at {} s for {} s: halving dt moves the end by {change:.2e} m",
        config.reference_dt, config.horizon
    );
    assert!(
        change < 1e-12,
        "halving the reference's dt moved the end by {change:.2e} m"
    );

    let knots = reference.model.particle_count;
    let ball = reference.position[knots];
    let lowest_knot = reference.lowest_particle_height();
    let radius = reference.model.ball_radius[0];
    assert!(
        ball.y + radius < lowest_knot,
        "the ball ({:.3} m, radius {radius}) is below the net's lowest knot ({lowest_knot:.3} m)",
        ball.y
    );
    assert_eq!(
        reference.ball_touches[0],
        Touches::NET,
        "the ball touched the cords and nothing else"
    );
}

/// The resolution study's physics, on four meshes of one shape: each net settles still, the
/// ball whips its bottom ring up (the finest nearly to the rim), and each finer mesh is closer to
/// the finest than the coarser one, while halving the finest's dt moves it far less; the ball
/// leaves every net at about the same velocity.
#[test]
fn a_settled_hoop_nets_swish_converges_as_its_mesh_refines() {
    use swish::lab::resolution::{ResolutionConfig, study};
    let config = ResolutionConfig {
        meshes: vec![(12, 8), (18, 12), (24, 16), (36, 24)],
        horizon: 0.45,
        ..ResolutionConfig::full()
    };
    let study = study(&config, |line| println!("{line}"));
    let differences: Vec<f64> = study.runs.iter().map(|run| run.difference).collect();
    println!(
        "differences from 36 x 24: {differences:?}, at half the dt: {}",
        study.finest_at_half_dt.difference
    );
    for run in &study.runs {
        assert!(
            run.settled_speed < 1e-5,
            "{} x {} still moves at {} m/s",
            run.loops,
            run.rows,
            run.settled_speed
        );
    }
    let finest = study.runs.last().unwrap();
    let rise = finest.samples.iter().map(|(_, rise, _)| *rise).fold(f64::MIN, f64::max);
    assert!(rise > 0.3, "the finest net's bottom ring rose only {rise} m");
    assert!(
        differences.windows(2).all(|pair| pair[0] > pair[1]),
        "no steady convergence: {differences:?}"
    );
    // What the player sees of the ball barely depends on the mesh: it leaves every net at
    // nearly the finest's velocity.
    for run in &study.runs {
        assert!(
            run.ball_exit.is_some(),
            "the ball is still in the {} x {} net",
            run.loops,
            run.rows
        );
        assert!(
            run.ball_exit_difference < 0.02,
            "{} x {}: the ball leaves {:.1}% off",
            run.loops,
            run.rows,
            run.ball_exit_difference * 100.0
        );
    }
    assert!(
        study.finest_at_half_dt.difference < differences[2] / 2.0,
        "the step's share ({}) is not well below the mesh's ({differences:?})",
        study.finest_at_half_dt.difference
    );
}

/// Implicit Euler's default solve stops conjugate gradient at 1% of the step's own error
/// (`CgStop::StepError`) instead of at 1e-8 of the right-hand side. On the goal net at 16 ms over
/// 1 s it takes at most a third of the iterations, and its error against RK4 at 1 ms is the
/// tight solve's within 1%: the error left in the solve is small beside the method's own.
///
/// Fails when the step-error stop does not stop early (as many iterations), or when it stops on
/// the wrong scale (the error moves).
#[test]
fn implicit_eulers_step_error_stop_takes_a_third_of_the_iterations_for_the_same_error() {
    use swish::lab::bench::implicit_run;
    use swish::lab::work_precision::{initial_solver, run_for};
    use swish::physics::integrators::implicit_euler::{CgStop, Preconditioner};
    let start = initial_solver(&goal_net(Integrator::ImplicitEuler, 0.016));
    let reference = run_for(&start, Integrator::Rk4, 0.001, 1.0).0;
    let [(loose, loose_iterations), (tight, tight_iterations)] =
        [CgStop::StepError, CgStop::RightHandSide].map(|stop| {
            let (end, iterations, _) = implicit_run(&start, 0.016, 1.0, Preconditioner::BlockJacobi, stop);
            (rms_difference(&end.position, &reference.position), iterations)
        });
    eprintln!(
        "step-error stop: {loose_iterations} iterations, error {loose:e} m; 1e-8 of the rhs: {tight_iterations}, {tight:e} m"
    );
    assert!(
        3 * loose_iterations <= tight_iterations,
        "{loose_iterations} iterations against {tight_iterations}"
    );
    assert!(
        (loose - tight).abs() <= 0.01 * tight,
        "the error {loose:e} m against {tight:e} m"
    );
}

/// RK4 on the goal net (it touches nothing) with a mass of its own at each knot and a velocity
/// of its own at each free one, through the ECS path, against the textbook RK4 of the same net
/// (`lab::naive::NaiveRk4`: one spring at a time, a new vector a stage) from the same start:
/// after 0.1 s they are the same motion to round-off, and the knots have moved.
///
/// Fails when a stage weighs a body's force by another body's inverse mass (or by one of its
/// own coordinates'), or when a stage's weights or steps are wrong.
#[test]
fn rk4_with_a_mass_of_its_own_at_each_knot_is_the_textbook_rk4() {
    let mut scene = goal_net(Integrator::Rk4, 0.001);
    for (i, particle) in scene.particles.iter_mut().enumerate() {
        particle.mass = 0.2 + 0.05 * (i % 7) as f64;
        if !particle.pinned {
            let wave = |k: usize| (i % k) as f64 - 0.5 * (k - 1) as f64;
            particle.velocity = DVec3::new(0.3 * wave(5), 0.2 * wave(3), -0.25 * wave(4));
        }
    }
    let mut sim = HeadlessSim::new(&scene);
    let start = sim.solver().position.clone();
    let mut textbook = NaiveRk4::of(sim.solver());
    let steps = 100;
    assert_eq!(sim.run_steps(steps), steps, "no blow-up");
    for _ in 0..steps {
        textbook.step(0.001);
    }
    let farthest = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(a, b)| a.distance(*b)).fold(0.0, f64::max);
    let ecs = &sim.solver().position;
    let moved = farthest(ecs, &start);
    let apart = farthest(ecs, &textbook.position);
    assert!(moved > 0.01, "the knots moved {moved} m at most");
    assert!(
        apart < 1e-12,
        "RK4 ended {apart:e} m from the textbook RK4 (the knots moved up to {moved} m)"
    );
}
