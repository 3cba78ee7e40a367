//! Robustness in a minimal app: a step that blows up is rolled back and retried smaller, so the
//! game carries on with finite values; no non-finite value reaches a `Transform`; a rollback puts
//! back who sleeps with the state.

use bevy::math::DVec3;
use bevy::prelude::*;
use swish::headless::HeadlessSim;
use swish::physics::sleep::Island;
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

/// A body whose position an edit made non-finite (an inspector typing NaN) is never drawn there:
/// its Transform keeps the last finite place.
///
/// Fails with `write_transforms` copying whatever the position is.
#[test]
fn a_non_finite_position_never_reaches_a_transform() {
    let mut sim = HeadlessSim::new(&builtin::hoop());
    sim.run_steps(10);
    let world = sim.world_mut();
    let (knot, drawn_at) = world
        .query_filtered::<(Entity, &Transform), With<swish::physics::Particle>>()
        .iter(world)
        .map(|(e, t)| (e, t.translation))
        .nth(40)
        .unwrap();
    world.get_mut::<Position>(knot).unwrap().0 = DVec3::NAN;
    sim.run_steps(1);
    assert!(
        !sim.world().get::<Position>(knot).unwrap().is_finite(),
        "the position stays non-finite (or this shows nothing)"
    );
    let transform = sim.world().get::<Transform>(knot).unwrap().translation;
    assert!(transform.is_finite(), "drawn at {transform}");
    assert_eq!(transform, drawn_at, "where it was last drawn");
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
    let ball = solver.position[solver.model.ball_body(0)];
    assert!(
        ball.y < builtin::court::rim_center().y,
        "the ball carried on falling: {ball}"
    );
    // Every body is drawn where it is: the transforms followed the recovered state.
    let world = sim.world_mut();
    for (position, transform) in world.query::<(&Position, &Transform)>().iter(world) {
        assert_eq!(transform.translation, position.as_vec3(), "drawn where it is");
    }
}

/// A ball resting on the floor falls asleep in the very step that a knot crosses the blow-up
/// speed (falling at 1000 m/s): that step is rolled back, and with it the ball's falling
/// asleep. After the rollback the ball is as it was before the step: awake, its mass back.
///
/// Fails when the rollback restores positions and velocities alone (`StepSnapshot::restore`
/// cut down to those): the ball stays asleep, held by a zero inverse mass, in a state that no
/// step that was kept ever put it in.
#[test]
fn a_rolled_back_step_takes_back_the_sleep_it_put_a_ball_into() {
    let r = builtin::court::BALL_RADIUS;
    let mut scene = scene::SceneDescription::empty("sleep and blow up");
    scene.obstacles = vec![builtin::floor(
        swish::physics::contacts::materials::BALL_FLOOR,
        swish::physics::contacts::materials::GOAL_NET,
    )];
    scene.balls = vec![scene::BallDescription {
        name: "resting".into(),
        position: DVec3::new(0.0, r, 0.0),
        velocity: DVec3::ZERO,
        angular_velocity: DVec3::ZERO,
        radius: r,
        mass: builtin::court::BALL_MASS,
        inertia: None,
    }];
    let sleeping_sim = |scene: &scene::SceneDescription| {
        let mut sim = HeadlessSim::new(scene);
        sim.settings_mut().sleeping = true;
        sim.settings_mut().on_blow_up = BlowUpPolicy::Recover;
        sim
    };
    // The step in which the ball falls asleep, alone.
    let mut alone = sleeping_sim(&scene);
    let falls_asleep_at = (1..=2000u64)
        .find(|_| {
            alone.run_steps(1);
            alone.solver().sleep.is_asleep(Island::Ball(0))
        })
        .expect("the resting ball falls asleep");
    // A knot high above, falling so that it passes 1000 m/s in that same step.
    let dt = scene.dt;
    let initial_speed = 1000.0 - 9.8 * dt * (falls_asleep_at as f64 - 0.5);
    scene.particles = vec![scene::ParticleDescription {
        name: "meteor".into(),
        position: DVec3::new(50.0, 1e4, 0.0),
        velocity: DVec3::new(0.0, -initial_speed, 0.0),
        mass: 0.2,
        pinned: false,
        drag: 0.0,
    }];
    let mut sim = sleeping_sim(&scene);
    sim.run_steps(falls_asleep_at - 1);
    let ball = sim.solver().model.particle_count;
    assert!(!sim.solver().sleep.is_asleep(Island::Ball(0)), "awake before the step");
    assert_eq!(sim.clock().recoveries, 0, "no step has failed yet");
    sim.run_steps(1);
    let solver = sim.solver();
    assert!(sim.clock().recoveries > 0, "the step blew up and was rolled back");
    assert!(
        !solver.sleep.is_asleep(Island::Ball(0)),
        "the ball's falling asleep in the failed step was rolled back too"
    );
    assert_eq!(
        solver.model.inverse_mass[ball],
        1.0 / builtin::court::BALL_MASS,
        "and its mass is back"
    );
}
