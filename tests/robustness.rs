//! Robustness in a minimal app: a step that blows up is rolled back and retried smaller, so the
//! game carries on with finite values; no non-finite value reaches a `Transform`.

use bevy::prelude::*;
use swish::headless::HeadlessSim;
use swish::physics::{BlowUpPolicy, Integrator, PhysicsSettings, Position};
use swish::scene::{self, builtin};

/// The hoop with its cords at ks = 1e7, explicit Euler at dt = 4 ms: far beyond its bound.
fn wildly_stiff_hoop() -> scene::SceneDescription {
    let mut scene = builtin::hoop();
    scene::apply_setting(&mut scene, "ks=1e7").unwrap();
    scene.integrator = Integrator::ExplicitEuler;
    scene.dt = 0.004;
    scene
}

#[test]
fn without_recovery_the_stiff_hoop_blows_up() {
    let mut sim = HeadlessSim::new(&wildly_stiff_hoop());
    sim.run_steps(250);
    assert!(
        !sim.is_stable(),
        "explicit Euler at 4 ms with ks = 1e7 must blow up (or this test shows nothing)"
    );
}

#[test]
fn with_recovery_it_carries_on_with_finite_values() {
    let mut sim = HeadlessSim::new(&wildly_stiff_hoop());
    sim.world_mut().resource_mut::<PhysicsSettings>().on_blow_up = BlowUpPolicy::Recover;
    let ran = sim.run_steps(250);
    assert_eq!(ran, 250, "every step was taken");
    assert!(sim.is_stable());
    let clock = sim.clock().clone();
    assert!(
        clock.recoveries > 0 && clock.last_recovery_tick.is_some(),
        "steps were rolled back: {clock:?}"
    );
    let solver = sim.solver();
    assert!(
        solver.position.iter().chain(&solver.velocity).all(|v| v.is_finite()),
        "the state is finite"
    );
    let settings = sim.world().resource::<PhysicsSettings>();
    assert_eq!(
        (settings.dt, settings.integrator),
        (0.004, Integrator::ExplicitEuler),
        "the player's settings are kept"
    );
    // The ball fell through the hoop as balls do.
    let ball = solver.position[solver.model.particle_count];
    assert!(
        ball.y < builtin::court::rim_center().y,
        "the ball carried on falling: {ball}"
    );
    let world = sim.world_mut();
    for (position, transform) in world.query::<(&Position, &Transform)>().iter(world) {
        assert!(position.is_finite() && transform.translation.is_finite());
    }
}
