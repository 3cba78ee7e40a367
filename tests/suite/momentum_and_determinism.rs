//! Conservation of linear momentum with nothing pinned; bit-identical repeated runs; the ECS
//! pipeline around the solver changing nothing, edits through the ECS included; and the spring
//! sum's two halves the same on one thread as on two (a sheet, the goal net with balls).

use crate::common;
use crate::common::{goal_net, run};
use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::Integrator;
use swish::scene::SceneDescription;

#[test]
fn momentum_is_conserved_with_gravity_off_and_nothing_pinned() {
    for integrator in Integrator::ALL {
        let mut scene = goal_net(integrator, 0.0005);
        scene.gravity = DVec3::ZERO;
        // Released pins, a drift, and a shake that varies from knot to knot so that every spring works.
        for (i, p) in scene.particles.iter_mut().enumerate() {
            p.pinned = false;
            let phase = i as f64 * 0.37;
            p.velocity = DVec3::new(0.5 + phase.sin(), (2.0 * phase).cos(), 0.3 * (3.0 * phase).sin());
        }
        let start = HeadlessSim::new(&scene);
        let momentum_before = start.solver().momentum();
        let scale: f64 = scene.particles.iter().map(|p| p.mass * p.velocity.length()).sum();
        let sim = run(&scene, 400);
        let change = (sim.solver().momentum() - momentum_before).length();
        assert!(
            change <= 1e-9 * scale,
            "{integrator}: momentum changed by {change:e} (scale {scale})"
        );
    }
}

#[test]
fn identical_runs_are_bit_identical() {
    for integrator in Integrator::ALL {
        let scene = goal_net(integrator, 0.0005);
        let a = run(&scene, 300);
        let b = run(&scene, 300);
        let bits = |sim: &HeadlessSim| -> Vec<u64> {
            let s = sim.solver();
            s.position
                .iter()
                .chain(&s.velocity)
                .flat_map(|v| v.to_array())
                .map(f64::to_bits)
                .collect()
        };
        assert!(bits(&a) == bits(&b), "{integrator}: two identical runs differ");
    }
}

/// The plugin's fixed tick (copy the components into the solver, run the step schedule, copy
/// back) gives, bit for bit, what `Stepper::step` gives on the arrays alone: the ECS around the
/// solver adds and loses nothing. Both run the same force, integrator and contact functions;
/// what this shows is the pipeline: the copies in and out, the step schedule's order, the state
/// kept between ticks. And an edit through the ECS (a knot moved and pushed by hand through
/// its `Position` and `Velocity`) reaches the next step exactly as the same edit made to the
/// arrays.
///
/// Fails when the copy in drops an edit (`sync::copy_state_in` skipping a body whose components
/// changed).
#[test]
fn the_ecs_pipeline_changes_nothing_of_the_solver_step_and_passes_edits_on() {
    use swish::physics::{Position, Velocity};
    for integrator in Integrator::ALL {
        let scene = goal_net(integrator, 0.0005);
        let mut ecs = HeadlessSim::new(&scene);
        let mut plain = ecs.solver().clone();
        let mut stepper = swish::physics::Stepper::default();
        // 100 steps on both sides, then the same state bit for bit.
        let mut step_both = |ecs: &mut HeadlessSim, plain: &mut swish::physics::PhysicsState| {
            for _ in 0..100 {
                stepper.step(plain, integrator, 0.0005);
            }
            ecs.run_steps(100);
            ecs.solver().position == plain.position && ecs.solver().velocity == plain.velocity
        };
        assert!(
            step_both(&mut ecs, &mut plain),
            "{integrator}: the ECS path and the plain arrays differ"
        );
        // The same edit on both sides: a free knot moved 3 cm and pushed at 2 m/s.
        let world = ecs.world_mut();
        let knot = common::free_knot(world);
        let index = world
            .resource::<swish::physics::sync::SolverLayout>()
            .bodies
            .iter()
            .position(|e| *e == knot)
            .unwrap();
        let (nudge, push) = (DVec3::new(0.03, 0.0, 0.0), DVec3::new(0.0, 2.0, 0.0));
        world.get_mut::<Position>(knot).unwrap().0 += nudge;
        world.get_mut::<Velocity>(knot).unwrap().0 += push;
        plain.position[index] += nudge;
        plain.velocity[index] += push;
        assert!(
            step_both(&mut ecs, &mut plain),
            "{integrator}: an edit through the ECS did not reach the step as the same edit to the arrays"
        );
    }
}

/// Runs `scene` (with RK4) on one thread and on two, `chunks` times `steps` steps each, asserts
/// after every chunk that the two hold the same state, bit for bit, and at the end that the
/// two-thread run's halves of the springs ran on two threads in some of its force evaluations
/// (where this machine has a second core) and the one-thread run's never.
fn run_on_one_and_two_threads(scene: &SceneDescription, chunks: u64, steps: u64) -> [HeadlessSim; 2] {
    assert!(
        scene.springs.len() >= swish::physics::springs::TWO_THREADS_FROM && scene.integrator == Integrator::Rk4,
        "{} is big enough to run its spring loop on two threads, with RK4",
        scene.name
    );
    let mut runs = [1, 2].map(|threads| {
        let mut sim = HeadlessSim::new(scene);
        sim.settings_mut().force_threads = threads;
        sim
    });
    for chunk in 1..=chunks {
        for (sim, threads) in runs.iter_mut().zip([1, 2]) {
            assert_eq!(sim.run_steps(steps), steps);
            assert_eq!(sim.solver().model.force_threads, threads);
        }
        let (one, two) = (runs[0].solver(), runs[1].solver());
        assert!(
            one.position == two.position && one.velocity == two.velocity && one.force == two.force,
            "{}: one thread and two differ after {} steps",
            scene.name,
            chunk * steps
        );
    }
    let on_two_threads = runs.each_ref().map(|sim| {
        sim.world()
            .resource::<swish::physics::integrators::IntegratorScratch>()
            .springs
            .halves_on_two_threads
    });
    assert_eq!(on_two_threads[0], 0, "one thread: every half on the caller");
    if std::thread::available_parallelism().is_ok_and(|n| n.get() > 1) {
        assert!(on_two_threads[1] > 0, "two threads: some halves side by side");
    }
    runs
}

/// A system of `SPLIT_SPRINGS_AT` springs or more sums its spring forces in two fixed halves,
/// so that the halves may run on two threads (from `TWO_THREADS_FROM` springs: the 100 x 100
/// sheet here). The halves are the same whatever the thread count, so one thread and two give
/// the same forces and the same runs, bit for bit. That the comparison would see a split that
/// changed with the thread count: summing the springs in one pass instead differs in the last
/// bits (and only there).
///
/// RK4's stage update runs in two halves of the bodies then, side by side too: each body's
/// update is its own, so that changes nothing either.
///
/// Fails when the split depends on the thread count (one thread summing in one pass), when the
/// second thread sums no springs, and when the second half of the stage update reads another
/// body's state (its stage velocities not cut to its bodies).
#[test]
fn the_spring_loop_on_two_threads_is_bit_identical_to_one() {
    let mut scene = swish::scene::generated::sheet(100);
    scene.integrator = Integrator::Rk4;
    scene.dt = 0.001;
    let runs = run_on_one_and_two_threads(&scene, 3, 20);
    let one = runs[0].solver();
    let start = HeadlessSim::new(&scene);
    assert!(
        one.position != start.solver().position,
        "the net moved, so the comparison means something"
    );
    // The same forces summed spring by spring in one pass, in the test.
    let (x, v, model) = (&one.position, &one.velocity, &one.model);
    let mut unsplit: Vec<DVec3> = (0..x.len())
        .map(|i| model.gravity * model.mass[i] - v[i] * model.drag[i])
        .collect();
    for s in &model.springs {
        let (a, b) = (s.a as usize, s.b as usize);
        let d = x[a] - x[b];
        let c = swish::physics::forces::tension_only_or_two_way_coefficient(
            s.tension_only,
            d.length_squared(),
            (v[a] - v[b]).dot(d),
            s.rest_length,
            s.stiffness,
            s.damping,
        );
        unsplit[a] += d * c;
        unsplit[b] -= d * c;
    }
    let mut split = vec![DVec3::ZERO; x.len()];
    model.accumulate_forces(x, v, &[], &mut split, &mut Default::default());
    let scale = unsplit.iter().map(|f| f.length()).fold(0.0, f64::max);
    let apart = split
        .iter()
        .zip(&unsplit)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(
        split != unsplit,
        "a one-pass sum differs in its last bits, so a changed split would show"
    );
    assert!(
        apart < 1e-12 * scale,
        "and only there: {apart} N apart, scale {scale} N"
    );
}

/// The goal net (over `TWO_THREADS_FROM` springs) with three balls flying into it: the
/// contacts, the balls' air and spin and the net's split springs on two threads give the same
/// run as on one, bit for bit, checked every 50 steps as the balls reach the net and bounce.
#[test]
fn the_goal_net_with_balls_on_two_threads_is_bit_identical_to_one() {
    let mut scene = swish::scene::built_in("goal-net-balls").expect("a built-in scene");
    scene.integrator = Integrator::Rk4;
    scene.dt = 0.001;
    let runs = run_on_one_and_two_threads(&scene, 12, 50);
    let (start, end) = (HeadlessSim::new(&scene), runs[0].solver());
    let balls = end.position.len() - scene.balls.len()..end.position.len();
    assert!(
        balls
            .clone()
            .all(|i| start.solver().velocity[i].x < 0.0 && end.velocity[i].x > 0.0),
        "every ball flew into the net and bounced back (air alone cannot turn it), so the contacts \
         ran on both: {:?}",
        &end.velocity[balls]
    );
}

#[test]
fn a_run_split_into_many_ticks_matches_one_long_tick() {
    let scene = goal_net(Integrator::Rk4, 0.001);
    let whole = run(&scene, 120);
    let mut split = HeadlessSim::new(&scene);
    for _ in 0..12 {
        split.run_steps(10);
    }
    assert!(
        whole.solver().position == split.solver().position,
        "stepping 12 x 10 differs from 1 x 120"
    );
}

/// Every CPU level this CPU has (`SpringKernel::available`: the portable one, AVX2, AVX-512)
/// steps the goal net (its springs in two halves) and the game's hoop (tension-only
/// cords, slack and taut, three balls dropping through and around the rim) and the smooth hoop
/// (its ball meeting the cords through the penalty force) exactly as the portable kernel does:
/// positions, velocities and forces compared bit for bit every 50 steps.
///
/// Fails when a vector level's arithmetic differs from the portable one's in any bit (a sum in
/// another order, a fused multiply-add, another select for a slack or pushing cord).
#[test]
fn every_spring_kernel_this_cpu_has_steps_the_nets_bit_for_bit_like_the_portable_one() {
    use swish::physics::springs::SpringKernel;
    let kernels = SpringKernel::available();
    eprintln!("spring kernels on this CPU: {kernels:?}");
    assert_eq!(kernels[0], SpringKernel::Portable);
    let hoop = swish::scene::generated::balls_through(swish::scene::built_in("hoop-fine").expect("built in"), 3);
    // The smooth hoop's ball meets the cords through the penalty force; it reaches them after about 0.5 s, so it is compared every 250 steps (of 1 ms) to 1.5 s.
    for (scene, steps) in [
        (goal_net(Integrator::Rk4, 0.001), 50),
        (hoop, 50),
        (swish::scene::builtin::hoop_smooth(), 250),
    ] {
        let bits = |sim: &HeadlessSim| -> Vec<u64> {
            let s = sim.solver();
            [&s.position, &s.velocity, &s.force]
                .into_iter()
                .flat_map(|values| values.iter().flat_map(|v| v.to_array().map(f64::to_bits)))
                .collect()
        };
        let runs: Vec<Vec<Vec<u64>>> = kernels
            .iter()
            .map(|&kernel| {
                let mut sim = HeadlessSim::new(&scene);
                sim.settings_mut().spring_kernel = kernel;
                let snapshots = (0..6)
                    .map(|_| {
                        assert_eq!(sim.run_steps(steps), steps);
                        bits(&sim)
                    })
                    .collect();
                assert_eq!(sim.solver().model.spring_kernel, kernel);
                snapshots
            })
            .collect();
        for (kernel, run) in kernels.iter().zip(&runs).skip(1) {
            for (k, (snapshot, reference)) in run.iter().zip(&runs[0]).enumerate() {
                assert!(
                    snapshot == reference,
                    "{}: the {kernel} kernel differs from the portable one after {} steps",
                    scene.name,
                    steps * (k as u64 + 1)
                );
            }
        }
        assert!(runs[0][0] != runs[0][5], "{}: the scene moved", scene.name);
    }
}

/// The layout interleaves the springs for the kernels' scatter (`PhysicsState::schedule_springs`)
/// keeping each body's springs in their order, so that the forces, and every run, are the same
/// bit for bit as with the springs in the order they were laid out in (sorted by their ends,
/// each half on its own).
///
/// Fails when the schedule reorders a body's springs.
#[test]
fn the_scheduled_springs_give_the_forces_of_the_springs_as_laid_out_bit_for_bit() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    assert_eq!(sim.run_steps(100), 100);
    let scheduled = sim.solver().clone();
    let laid_out = scheduled.with_springs_as_laid_out();
    let half = swish::physics::springs::first_half_len(scheduled.model.springs.len());
    assert!(
        half < scheduled.model.springs.len(),
        "the goal net's springs are in two halves"
    );
    assert!(
        laid_out.model.springs != scheduled.model.springs,
        "the schedule moved springs, so the comparison means something"
    );
    // Each half holds the springs it was laid out with: the first half of them all sorted.
    let ends = |springs: &[swish::physics::state::SpringRow]| -> Vec<(u32, u32)> {
        let mut ends: Vec<(u32, u32)> = springs.iter().map(|s| (s.a, s.b)).collect();
        ends.sort();
        ends
    };
    assert_eq!(
        ends(&laid_out.model.springs[..half]),
        ends(&scheduled.model.springs)[..half],
        "the halves keep their springs"
    );
    let forces = |solver: &swish::physics::PhysicsState| {
        let mut f = vec![DVec3::ZERO; solver.body_count()];
        solver.model.accumulate_forces(
            &solver.position,
            &solver.velocity,
            &solver.angular_velocity,
            &mut f,
            &mut Default::default(),
        );
        f
    };
    assert!(forces(&scheduled) == forces(&laid_out), "the forces differ");
    let (mut a, mut b) = (scheduled, laid_out);
    let (mut stepper_a, mut stepper_b) = (swish::physics::Stepper::default(), swish::physics::Stepper::default());
    for _ in 0..50 {
        stepper_a.step(&mut a, Integrator::Rk4, 0.001);
        stepper_b.step(&mut b, Integrator::Rk4, 0.001);
    }
    assert!(
        a.position == b.position && a.velocity == b.velocity,
        "50 steps on from there differ"
    );
}
