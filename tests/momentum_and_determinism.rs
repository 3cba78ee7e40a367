//! Conservation of linear momentum with nothing pinned, and bit-identical repeated runs.

mod common;

use bevy::math::DVec3;
use common::{goal_net, run};
use swish::headless::HeadlessSim;
use swish::physics::Integrator;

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

#[test]
fn the_ecs_step_is_bit_identical_to_the_plain_array_kernel() {
    for integrator in Integrator::ALL {
        let scene = goal_net(integrator, 0.0005);
        let mut plain = HeadlessSim::new(&scene).solver().clone();
        for _ in 0..200 {
            plain.step(integrator, 0.0005);
        }
        let ecs = run(&scene, 200);
        assert!(
            ecs.solver().position == plain.position && ecs.solver().velocity == plain.velocity,
            "{integrator}: the ECS path and the plain arrays differ"
        );
    }
}

#[test]
fn the_spring_loop_on_two_threads_is_bit_identical_to_one() {
    let scene = goal_net(Integrator::Rk4, 0.001);
    assert!(
        scene.springs.len() >= swish::physics::solver::SPLIT_SPRINGS_AT,
        "the goal net is big enough to split its spring loop"
    );
    let runs: Vec<HeadlessSim> = [1, 2]
        .map(|threads| {
            let mut sim = HeadlessSim::new(&scene);
            sim.settings_mut().force_threads = threads;
            assert_eq!(sim.run_steps(300), 300);
            assert_eq!(sim.solver().model.force_threads, threads);
            sim
        })
        .into();
    let (one, two) = (runs[0].solver(), runs[1].solver());
    assert!(
        one.position == two.position && one.velocity == two.velocity && one.force == two.force,
        "one thread and two differ"
    );
    let start = HeadlessSim::new(&scene);
    assert!(
        one.position != start.solver().position,
        "the net moved, so the comparison means something"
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
