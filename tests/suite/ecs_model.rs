//! The ECS model in a minimal app: named entities, reflected components, edits that take effect
//! on the next step, and positions written to `Transform`.

use crate::common;
use crate::common::goal_net;
use bevy::math::DVec3;
use bevy::prelude::*;
use swish::headless::HeadlessSim;
use swish::physics::{Integrator, Mass, Particle, PhysicsSettings, Position, Spring, SpringKind};

#[test]
fn the_goal_net_is_the_seeds() {
    let scene = goal_net(Integrator::Rk4, 0.001);
    assert_eq!(scene.particles.len(), 1357);
    let pinned = scene.particles.iter().filter(|p| p.pinned).count();
    assert!(pinned > 100 && pinned < 400, "{pinned} pinned");
    for kind in SpringKind::ALL {
        assert!(scene.springs.iter().any(|s| s.kind == kind), "no {kind:?} springs");
    }
    // 7908 springs on the four faces, less the 175 on the shared edges counted twice.
    assert_eq!(scene.springs.len(), 7733);
    assert_eq!((scene.gravity.y, scene.dt), (-9.8, 0.001));
    assert!(
        scene.particles.iter().all(|p| p.mass == 0.2)
            && scene.springs.iter().all(|s| s.stiffness == 2500.0 && s.damping == 50.0)
    );
}

#[test]
fn every_entity_is_named_and_its_components_are_registered() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    let world = sim.world_mut();
    let unnamed = world
        .query_filtered::<Entity, (Without<Name>, Or<(With<Particle>, With<Spring>)>)>()
        .iter(world)
        .count();
    assert_eq!(unnamed, 0);
    let registry = world.resource::<AppTypeRegistry>().read();
    for type_path in [
        "swish::physics::components::Particle",
        "swish::physics::components::Spring",
        "swish::physics::components::Ball",
        "swish::physics::components::Position",
        "swish::physics::components::Velocity",
        "swish::physics::components::Mass",
        "swish::physics::components::AccumulatedForce",
    ] {
        assert!(
            registry.get_with_type_path(type_path).is_some(),
            "{type_path} is not registered for reflection"
        );
    }
}

/// After 0.2 s under gravity nine in ten free knots have dropped from where they started (by
/// 0.1 mm or more; the one that dropped most by more than 1 cm), the pinned ones have not moved,
/// and every knot's `Transform` is its `Position`.
///
/// Fails when the positions are not written back to the components (`sync::copy_state_out`
/// leaving `Position` alone): the next tick copies the old ones in again, and the net stays put.
#[test]
fn the_net_sags_and_its_transforms_follow() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    let world = sim.world_mut();
    let start: std::collections::HashMap<Entity, DVec3> = world
        .query::<(Entity, &Position)>()
        .iter(world)
        .map(|(entity, position)| (entity, position.0))
        .collect();
    sim.run_steps(200);
    let world = sim.world_mut();
    let (mut free, mut sagged, mut deepest) = (0, 0, 0.0f64);
    for (entity, particle, position, transform) in
        world.query::<(Entity, &Particle, &Position, &Transform)>().iter(world)
    {
        assert_eq!(transform.translation, position.as_vec3(), "Transform follows Position");
        let drop = start[&entity].y - position.y;
        if particle.pinned {
            assert_eq!(position.0, start[&entity], "a pinned knot stays put");
        } else {
            free += 1;
            sagged += usize::from(drop > 1e-4);
            deepest = deepest.max(drop);
        }
    }
    assert!(
        sagged > free * 9 / 10 && deepest > 0.01,
        "{sagged} of {free} free knots dropped more than 0.1 mm in 0.2 s, the most {deepest} m"
    );
    let moved = sim.solver().velocity.iter().filter(|v| v.length() > 1e-3).count();
    assert!(moved > 500, "the free knots fall under gravity ({moved} moving)");
}

#[test]
fn an_edit_to_a_component_takes_effect_on_the_next_step() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    // Stiffen one spring tenfold and make one knot heavy, through the ECS alone.
    let world = sim.world_mut();
    let (spring_entity, end) = {
        let mut query = world.query::<(Entity, &Spring)>();
        let (e, s) = query.iter(world).next().unwrap();
        (e, s.a)
    };
    world.get_mut::<Spring>(spring_entity).unwrap().stiffness = 25_000.0;
    world.get_mut::<Mass>(end).unwrap().0 = 3.0;
    sim.settings_mut().integrator = Integrator::Verlet;
    let evaluations = sim.solver().force_evaluations;
    sim.run_steps(1);
    let solver = sim.solver();
    assert!(
        solver.model.springs.iter().any(|s| s.stiffness == 25_000.0),
        "the stiffer spring reached the solver"
    );
    assert!(solver.model.mass.contains(&3.0), "the heavier knot reached the solver");
    assert_eq!(
        solver.force_evaluations - evaluations,
        2,
        "Verlet ran: two force evaluations per step"
    );

    // Moving a knot by hand is picked up too.
    let world = sim.world_mut();
    let knot = common::free_knot(world);
    world.get_mut::<Position>(knot).unwrap().0.x += 0.05;
    let x_before = world.get::<Position>(knot).unwrap().x;
    sim.run_steps(1);
    let x_after = sim.world().get::<Position>(knot).unwrap().x;
    assert!(
        (x_after - x_before).abs() < 0.01,
        "a knot moved 5 cm by hand continues from there ({x_before} -> {x_after})"
    );
}

#[test]
fn despawning_a_spring_removes_it_from_the_solver() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    let before = sim.solver().model.springs.len();
    let world = sim.world_mut();
    let spring = world
        .query_filtered::<Entity, With<Spring>>()
        .iter(world)
        .next()
        .unwrap();
    world.despawn(spring);
    sim.run_steps(1);
    assert_eq!(sim.solver().model.springs.len(), before - 1);
}

#[test]
fn the_physics_dt_is_independent_of_the_fixed_rate() {
    // Following the clock: one 1/64 s fixed tick at dt = 0.5 ms runs 31 or 32 steps.
    let mut sim = HeadlessSim::new(&goal_net(Integrator::SymplecticEuler, 0.0005));
    sim.world_mut().resource_mut::<swish::physics::PhysicsClock>().mode = swish::physics::ClockMode::FollowClock;
    let start = sim.clock().steps;
    for _ in 0..64 {
        sim.app.update();
    }
    let steps = sim.clock().steps - start;
    assert!(
        (1999..=2001).contains(&steps),
        "one simulated second took {steps} steps of 0.5 ms"
    );
    assert_eq!(sim.world().resource::<PhysicsSettings>().dt, 0.0005);
}
