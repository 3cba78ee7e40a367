//! XPBD, what games run their nets on: rigid rods hold their length, compliant springs sag as the
//! force model's do at rest, and the method stays bounded and loses energy at 20 ms on the goal
//! net and the game's hoop. (Its order against the RK4 reference is in `convergence`.)

use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::state::SpringParameters;
use swish::physics::{Integrator, PhysicsState, Stepper};
use swish::scene::{BallDescription, builtin};

use crate::common::goal_net;

/// A chain of `links` links of `length` m, each knot `mass` kg, pinned at its top end, laid out
/// from the origin along `direction`.
fn chain(links: usize, length: f64, mass: f64, stiffness: f64, damping: f64, direction: DVec3) -> PhysicsState {
    let mut solver = PhysicsState::new(DVec3::new(0.0, -9.8, 0.0));
    solver.add_particle(DVec3::ZERO, DVec3::ZERO, mass, true);
    for i in 1..=links {
        solver.add_particle(direction * (length * i as f64), DVec3::ZERO, mass, false);
        solver.add_spring(i - 1, i, SpringParameters::new(length, stiffness, damping));
    }
    solver
}

/// The largest relative error of any link's length.
fn worst_length_error(solver: &PhysicsState) -> f64 {
    solver
        .model
        .springs
        .iter()
        .map(|s| {
            let length = solver.position[s.a as usize].distance(solver.position[s.b as usize]);
            (length / s.rest_length - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

/// With compliance 0 (infinite stiffness) a chain dropped from the horizontal swings for 10 s
/// (50 substeps of 20 us in each 1 ms step): every link within 1e-4 of its length at every step
/// of the swing, and within 1e-6 at the end of it.
///
/// Fails when the projection moves only one end of a constraint (or the wrong share), or when
/// the velocity is not taken from the positions (the links stretch under the swing).
#[test]
fn rigid_links_hold_their_length_while_the_chain_swings() {
    let mut solver = chain(10, 0.1, 0.05, f64::INFINITY, 0.0, DVec3::X);
    let mut stepper = Stepper {
        xpbd_substeps: 50,
        ..Default::default()
    };
    let (dt, seconds) = (0.001, 10.0);
    let mut worst: f64 = 0.0;
    let mut lowest: f64 = 0.0;
    for _ in 0..(seconds / dt) as usize {
        stepper.step(&mut solver, Integrator::Xpbd, dt);
        worst = worst.max(worst_length_error(&solver));
        lowest = lowest.min(solver.position[10].y);
    }
    let at_the_end = worst_length_error(&solver);
    println!(
        "relative length error: at worst {worst:.2e} over {seconds} s, {at_the_end:.2e} at the end; the end fell to {lowest:.3} m"
    );
    assert!(lowest < -0.9, "the chain swings down: its end reached only {lowest} m");
    assert!(
        worst < 1e-4,
        "a rigid link stretched by {worst:.2e} of its length during the swing"
    );
    assert!(
        at_the_end < 1e-6,
        "a rigid link is {at_the_end:.2e} off its length after {seconds} s"
    );
}

/// A compliant chain hung straight down comes to rest where the force model rests, each link
/// stretched by the weight below it over its stiffness (`n m g / ks`): to 0.1% of that stretch
/// with 128 substeps a step, and closer the smaller the substep (XPBD's stiffness depends on it:
/// with 8 substeps the links stretch about 0.4% too far).
///
/// Fails when the compliance is not scaled by `1 / h^2` (the chain barely sags) or the
/// damping term enters the static balance.
#[test]
fn a_compliant_chain_sags_as_the_force_model_says() {
    let (links, length, mass, stiffness) = (8, 0.1, 0.05, 200.0);
    let stretch_error = |substeps: u32| {
        let mut solver = chain(links, length, mass, stiffness, 2.0, -DVec3::Y);
        let mut stepper = Stepper {
            xpbd_substeps: substeps,
            ..Default::default()
        };
        for _ in 0..20_000 {
            stepper.step(&mut solver, Integrator::Xpbd, 0.001);
        }
        let fastest = solver.velocity.iter().map(|v| v.length()).fold(0.0, f64::max);
        assert!(
            fastest < 1e-6,
            "{substeps} substeps: the chain is at rest ({fastest} m/s)"
        );
        solver
            .model
            .springs
            .iter()
            .enumerate()
            .map(|(link, spring)| {
                let expected = (links - link) as f64 * mass * 9.8 / stiffness;
                let a = solver.position[spring.a as usize];
                let actual = a.distance(solver.position[spring.b as usize]) - length;
                (actual / expected - 1.0).abs()
            })
            .fold(0.0, f64::max)
    };
    let errors = [8, 32, 128].map(stretch_error);
    println!("worst link stretch off the force model's with 8, 32, 128 substeps: {errors:?}");
    assert!(
        errors[2] < 1e-3,
        "with 128 substeps a link is {:.2e} off its static stretch",
        errors[2]
    );
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2],
        "the static error falls with the substep: {errors:?}"
    );
}

/// A run's total energy at its start, at its highest and at its end, J.
struct Energies {
    start: f64,
    highest: f64,
    end: f64,
}

/// Runs `scene` for `steps` steps, one at a time, asserting it never blows up.
fn energies(scene: &swish::scene::SceneDescription, steps: usize) -> Energies {
    let mut sim = HeadlessSim::new(scene);
    let start = sim.solver().energy().total;
    let mut highest = start;
    for _ in 0..steps {
        sim.run_steps(1);
        assert!(sim.is_stable(), "{}: blew up at {} s steps", scene.name, scene.dt);
        highest = highest.max(sim.solver().energy().total);
    }
    Energies {
        start,
        highest,
        end: sim.solver().energy().total,
    }
}

/// At 20 ms (one step a frame and then some) XPBD stays bounded on the goal net and on the
/// game's hoop with a ball thrown through it, and its energy ends lower and never rises above
/// where it began by more than 1e-4 of it. (The hoop's first step, its net let go at its rest
/// layout, couples the cords' projections one after the other and rises 0.4 mJ of 37 J, 1.05e-5;
/// implicit Euler's first step there rises 0.05 J.)
///
/// Fails when the damping term adds energy instead of taking it (its sign flipped: the goal net
/// blows up). That a tension-only cord never pushes, with XPBD too, is
/// `spring_mass_damper::a_taut_cord_whose_ends_close_fast_goes_slack_instead_of_pushing`.
#[test]
fn at_20_ms_it_stays_bounded_and_its_energy_never_grows() {
    let mut hoop = builtin::hoop_fine();
    hoop.balls = vec![BallDescription::basketball(
        "ball",
        DVec3::new(0.0, 3.6, 0.4),
        DVec3::new(0.0, -6.0, 0.0),
    )];
    for mut scene in [goal_net(Integrator::Xpbd, 0.02), hoop] {
        scene.integrator = Integrator::Xpbd;
        scene.dt = 0.02;
        let Energies { start, highest, end } = energies(&scene, 200);
        println!(
            "{}: energy {start:.3} J -> {end:.3} J in 4 s, at most {:.2e} J above the start",
            scene.name,
            highest - start
        );
        assert!(end < start, "{}: the energy grew from {start} J to {end} J", scene.name);
        assert!(
            highest - start <= 1e-4 * start.abs(),
            "{}: the energy rose {} J above its start",
            scene.name,
            highest - start
        );
    }
}

/// The default substeps are the fewest (a power of two) with which the goal net stepped at 20 ms
/// never rises above its starting energy: with half as many, its dampers' term (`kd / (ks h)`, 8
/// times the constraint's weight at 2.5 ms substeps) lifts it above for a moment.
///
/// Fails when the default is lowered to 8.
#[test]
fn the_default_substeps_keep_the_goal_net_s_energy_down_at_20_ms_and_half_as_many_do_not() {
    let highest_above_start = |substeps: u32| {
        let mut scene = goal_net(Integrator::Xpbd, 0.02);
        scene.xpbd_substeps = substeps;
        let Energies { start, highest, .. } = energies(&scene, 50);
        highest - start
    };
    let default = swish::physics::integrators::xpbd::DEFAULT_SUBSTEPS;
    let (with_default, with_half) = (highest_above_start(default), highest_above_start(default / 2));
    println!(
        "at most {with_default:.3} J above the start with {default} substeps, {with_half:.3} J with {}",
        default / 2
    );
    assert!(
        with_default <= 0.0,
        "{default} substeps: {with_default} J above the start"
    );
    assert!(
        with_half > 1.0,
        "{} substeps: only {with_half} J above the start",
        default / 2
    );
}
