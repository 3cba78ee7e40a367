//! The debug overlay's logic, in a minimal app without egui: picking rays, the live readouts,
//! every tuning function (clamped, taking effect on the next step), the dt_max prediction that
//! follows a change, reset, and the energy history. The panels only call these.

use crate::common::{goal_net, spring_mass_damper};
use bevy::math::DVec3;
use bevy::prelude::*;
use swish::game::{GamePlugin, Score};
use swish::headless::HeadlessSim;
use swish::overlay::picking::{self, Hit, body_readout, pick, ray_segment, ray_sphere, spring_readout};
use swish::overlay::stats::EnergyHistory;
use swish::overlay::tuning::{self, ContactPair};
use swish::physics::contacts::{ContactSettings, Material, StaticObstacle, SurfacePart};
use swish::physics::{
    Ball, ClockMode, Energy, Integrator, Mass, Particle, PhysicsClock, PhysicsSettings, PhysicsState, Spring,
    SpringKind,
};
use swish::scene::LoadedScene;

#[test]
fn a_ray_meets_a_sphere_at_its_near_side_and_misses_beside_it() {
    let hit = ray_sphere(DVec3::ZERO, DVec3::X, DVec3::new(5.0, 0.0, 0.0), 1.0).unwrap();
    assert!((hit - 4.0).abs() < 1e-12);
    assert!(ray_sphere(DVec3::ZERO, DVec3::X, DVec3::new(5.0, 1.01, 0.0), 1.0).is_none());
    assert!(
        ray_sphere(DVec3::ZERO, DVec3::X, DVec3::new(-5.0, 0.0, 0.0), 1.0).is_none(),
        "behind the camera"
    );
    let inside = ray_sphere(DVec3::ZERO, DVec3::X, DVec3::ZERO, 1.0).unwrap();
    assert!((inside - 1.0).abs() < 1e-12, "from inside it meets the far side");
}

#[test]
fn a_ray_passes_a_segment_at_the_right_distance_and_point() {
    // The segment from (2, 1, -1) to (2, 1, 1) crosses 1 m above the ray along x, at its middle.
    let (t, s, d) = ray_segment(
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(2.0, 1.0, -1.0),
        DVec3::new(2.0, 1.0, 1.0),
    );
    assert!((t - 2.0).abs() < 1e-12 && (s - 0.5).abs() < 1e-12 && (d - 1.0).abs() < 1e-12);
    // Past its end: the closest point is the end.
    let (_, s, d) = ray_segment(
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(2.0, 0.0, 1.0),
        DVec3::new(2.0, 0.0, 3.0),
    );
    assert!(s == 0.0 && (d - 1.0).abs() < 1e-12);
    // Parallel to the ray.
    let (_, _, d) = ray_segment(
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(1.0, 0.5, 0.0),
        DVec3::new(3.0, 0.5, 0.0),
    );
    assert!((d - 0.5).abs() < 1e-12);
}

/// A pinned knot, a free knot 1 m below on a spring, and a ball off to the side.
fn small_scene() -> HeadlessSim {
    let mut scene = spring_mass_damper(0.2, 100.0, 1.0, 1.0, 0.1);
    scene.balls.push(swish::scene::BallDescription {
        name: "ball 0".into(),
        position: DVec3::new(0.0, 0.0, 3.0),
        velocity: DVec3::ZERO,
        angular_velocity: DVec3::ZERO,
        mass: 0.6,
        radius: 0.12,
        inertia: None,
    });
    HeadlessSim::new(&scene)
}

#[test]
fn picking_finds_the_ball_the_knot_and_the_spring_under_the_cursor() {
    let sim = small_scene();
    let solver = sim.solver();
    let camera = DVec3::new(0.0, 0.0, 10.0);
    // Straight at the ball (it hides the knot behind it, at the origin).
    match pick(solver, camera, DVec3::NEG_Z).unwrap() {
        Hit::Body { index, distance } => {
            assert_eq!(index, 2, "the ball is the third body");
            assert!((distance - (7.0 - 0.12)).abs() < 1e-9);
        }
        other => panic!("picked {other:?}"),
    }
    // At the free knot at (1.1, 0, 0), from above.
    let from_above = DVec3::new(1.1, 5.0, 0.0);
    assert!(matches!(
        pick(solver, from_above, DVec3::NEG_Y),
        Some(Hit::Body { index: 1, .. })
    ));
    // At the middle of the spring, from above: the spring.
    let hit = pick(solver, DVec3::new(0.55, 5.0, 0.0), DVec3::NEG_Y).unwrap();
    assert!(matches!(hit, Hit::Spring { index: 0, .. }), "{hit:?}");
    // Well beside everything: nothing.
    assert_eq!(pick(solver, DVec3::new(5.0, 5.0, 5.0), DVec3::NEG_Y), None);
    // The hit names the entity.
    let layout = sim.world().resource::<swish::physics::sync::SolverLayout>();
    let ball = picking::hit_entity(
        layout,
        Hit::Body {
            index: 2,
            distance: 1.0,
        },
    )
    .unwrap();
    assert!(sim.world().get::<Ball>(ball).is_some());
}

#[test]
fn the_readouts_give_a_springs_length_strain_and_tension_and_a_bodys_state() {
    let mut sim = small_scene();
    sim.run_steps(1);
    let solver = sim.solver();
    let r = spring_readout(solver, 0).unwrap();
    let length = solver.position[0].distance(solver.position[1]);
    assert!((r.length - length).abs() < 1e-15 && r.rest_length == 1.0);
    assert!((r.strain - (length - 1.0)).abs() < 1e-12);
    // Stretched by about 0.1 m at ks = 100: about 10 N, plus the damper's share.
    let relative_speed =
        (solver.velocity[1] - solver.velocity[0]).dot((solver.position[1] - solver.position[0]) / length);
    let expected = 100.0 * (length - 1.0) + 1.0 * relative_speed;
    assert!((r.tension - expected).abs() < 1e-9, "{} vs {expected}", r.tension);
    assert!(!r.slack);
    let knot = body_readout(solver, 1).unwrap();
    assert_eq!(
        (knot.position, knot.velocity, knot.force),
        (solver.position[1], solver.velocity[1], solver.force[1])
    );
    assert!(body_readout(solver, 99).is_none());
}

#[test]
fn every_tuning_value_is_clamped_and_a_non_finite_one_is_refused() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    let world = sim.world_mut();
    assert_eq!(tuning::set_dt(world, 1.0), 0.02, "dt at most 20 ms");
    assert_eq!(tuning::set_dt(world, 0.0), 1e-5, "dt at least 0.01 ms");
    assert_eq!(tuning::set_dt(world, f64::NAN), 1e-5, "NaN keeps the last dt");
    assert_eq!(tuning::set_dt(world, 0.002), 0.002);
    assert_eq!(world.resource::<PhysicsSettings>().dt, 0.002);
    assert_eq!(tuning::set_knot_mass(world, -3.0), 1e-4);
    assert_eq!(
        tuning::set_knot_mass(world, f64::INFINITY),
        1e-4,
        "infinity keeps the last mass"
    );
    assert_eq!(tuning::set_knot_mass(world, 0.3), 0.3);
    let g = tuning::set_gravity(world, DVec3::new(f64::NAN, -1e9, 3.0));
    assert_eq!(g, DVec3::new(0.0, -50.0, 3.0));
    assert_eq!(tuning::set_time_scale(world, 0.0), 0.01);
    assert_eq!(tuning::set_time_scale(world, 10.0), 2.0);
    let m = tuning::set_material(world, ContactPair::BallBall, Material::new(7.0, -1.0));
    assert_eq!((m.restitution, m.friction), (1.0, 0.0));
    let m = tuning::set_material(world, ContactPair::BallBall, Material::new(f64::NAN, f64::NAN));
    assert!(m.restitution.is_finite() && m.friction.is_finite());
    tuning::set_spring_kind(world, SpringKind::Shear, -5.0, f64::NAN);
    let shear = tuning::spring_kind_summary(world, SpringKind::Shear);
    assert_eq!((shear.stiffness, shear.damping), (0.0, 50.0));
    tuning::set_spring_kind(world, SpringKind::Shear, 1e12, 1e12);
    let shear = tuning::spring_kind_summary(world, SpringKind::Shear);
    assert_eq!((shear.stiffness, shear.damping), (1e7, 1e4));
}

#[test]
fn a_changed_parameter_takes_effect_on_the_next_step_and_the_prediction_follows() {
    let mut sim = HeadlessSim::new(&goal_net(Integrator::Rk4, 0.001));
    let before = sim.solver().revision;
    let predicted = sim.solver().stability_prediction();

    tuning::set_spring_kind(sim.world_mut(), SpringKind::Structural, 10_000.0, 50.0);
    tuning::set_spring_kind(sim.world_mut(), SpringKind::Shear, 10_000.0, 50.0);
    tuning::set_spring_kind(sim.world_mut(), SpringKind::Bending, 10_000.0, 50.0);
    tuning::set_knot_mass(sim.world_mut(), 0.4);
    tuning::set_gravity(sim.world_mut(), DVec3::new(0.0, -3.0, 0.0));
    sim.run_steps(1);
    let solver = sim.solver();
    assert!(solver.revision > before, "the edit laid the solver out anew");
    assert!(solver.model.springs.iter().all(|s| s.stiffness == 10_000.0));
    assert!((0..solver.model.particle_count).all(|i| solver.model.mass[i] == 0.4));
    assert_eq!(solver.model.gravity, DVec3::new(0.0, -3.0, 0.0));
    // The prediction for the edited model is the one for a net built with those values from
    // the start, and it moved (the seed's kd = 50 binds the goal net through its most damped
    // mode, whose rate kd / m the doubled mass halves).
    let after = solver.stability_prediction();
    let mut built = goal_net(Integrator::Rk4, 0.001);
    built.springs.iter_mut().for_each(|s| s.stiffness = 10_000.0);
    built.particles.iter_mut().for_each(|p| p.mass = 0.4);
    let fresh = HeadlessSim::new(&built);
    let expected = fresh.solver().stability_prediction();
    for method in Integrator::EXPLICIT {
        let (edited, built) = (after.dt_max(method), expected.dt_max(method));
        assert!((edited / built - 1.0).abs() < 0.01, "{method:?}: {edited} vs {built}");
        assert!(
            (predicted.dt_max(method) / edited - 1.0).abs() > 0.2,
            "{method:?} did not move"
        );
    }
    // A material edit reaches the solver's copy on the next step too.
    tuning::set_material(sim.world_mut(), ContactPair::BallNet, Material::new(0.9, 0.1));
    tuning::set_material(
        sim.world_mut(),
        ContactPair::Net(SurfacePart::Floor),
        Material::new(0.1, 0.9),
    );
    sim.run_steps(1);
    assert_eq!(sim.solver().model.contacts.ball_net, Material::new(0.9, 0.1));
    assert!(
        sim.solver()
            .model
            .obstacles
            .iter()
            .filter(|o| o.part == SurfacePart::Floor)
            .all(|o| o.net == Material::new(0.1, 0.9))
    );
    assert_eq!(
        sim.world().resource::<ContactSettings>().ball_net,
        Material::new(0.9, 0.1)
    );
}

#[test]
fn the_hoop_nets_cords_keep_their_stiffness_ratios_when_scaled() {
    let mut sim = HeadlessSim::new(&swish::scene::built_in("hoop").unwrap());
    let world = sim.world_mut();
    let mut springs = world.query::<&Spring>();
    let before: Vec<f64> = springs.iter(world).map(|s| s.stiffness).collect();
    let median = tuning::spring_kind_summary(world, SpringKind::Structural).stiffness;
    tuning::set_spring_kind(world, SpringKind::Structural, median * 2.0, 0.0);
    let after: Vec<f64> = springs.iter(world).map(|s| s.stiffness).collect();
    assert!(before.iter().zip(&after).all(|(b, a)| (a / b - 2.0).abs() < 1e-12));
    let pairs = tuning::contact_pairs(world);
    for pair in [
        ContactPair::Ball(SurfacePart::Rim),
        ContactPair::Ball(SurfacePart::Backboard),
        ContactPair::Net(SurfacePart::Floor),
    ] {
        assert!(pairs.iter().any(|(p, _)| *p == pair), "{pair:?} missing");
    }
    tuning::set_material(world, ContactPair::Ball(SurfacePart::Rim), Material::new(0.4, 0.2));
    let mut obstacles = world.query::<&StaticObstacle>();
    assert!(
        obstacles
            .iter(world)
            .filter(|o| o.part == SurfacePart::Rim)
            .all(|o| o.ball == Material::new(0.4, 0.2))
    );
}

#[test]
fn pause_single_step_and_reset_keep_the_score() {
    let scene = goal_net(Integrator::ExplicitEuler, 0.001);
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin).insert_resource(LoadedScene(scene.clone()));
    });
    let world = sim.world_mut();
    world.resource_mut::<Score>().points = 7;
    // Forward Euler at the seed's 1 ms is beyond its dt_max (0.81 ms): it blows up and stops.
    sim.run_steps(3000);
    assert!(
        sim.clock().blown_up_at_step.is_some(),
        "Euler at 1 ms blows up on the goal net"
    );
    let world = sim.world_mut();
    tuning::set_integrator(world, Integrator::Rk4);
    tuning::reset_scene(world);
    let clock = world.resource::<PhysicsClock>().clone();
    assert_eq!((clock.blown_up_at_step, clock.steps, clock.time), (None, 0, 0.0));
    assert_eq!(world.resource::<Score>().points, 7, "the score stays");
    assert_eq!(
        world.query_filtered::<(), With<Particle>>().iter(world).count(),
        1357,
        "one net, not two"
    );
    assert_eq!(
        world.resource::<PhysicsSettings>().integrator,
        Integrator::ExplicitEuler,
        "the scene's own settings"
    );
    tuning::set_integrator(world, Integrator::Rk4);
    sim.run_steps(200);
    assert!(sim.is_stable());
    sim.app.update();
    let world = sim.world_mut();
    let mut masses = world.query_filtered::<&Mass, With<Particle>>();
    assert!(masses.iter(world).all(|m| m.0 == 0.2));

    // Paused, nothing moves; a single step takes exactly one.
    tuning::set_paused(world, true);
    let steps = world.resource::<PhysicsClock>().steps;
    sim.app.update();
    sim.app.update();
    assert_eq!(sim.clock().steps, steps);
    tuning::single_step(sim.world_mut());
    sim.app.update();
    sim.app.update();
    assert_eq!(sim.clock().steps, steps + 1);
    assert!(tuning::is_paused(sim.world()));
    tuning::set_paused(sim.world_mut(), false);
    assert_eq!(sim.clock().mode, ClockMode::FollowClock);
}

#[test]
fn the_energy_history_keeps_a_window_and_starts_over_after_a_reset() {
    let mut history = EnergyHistory::default();
    let e = |total| Energy {
        total,
        ..Default::default()
    };
    for i in 0..2000 {
        history.record(i as f64 * 0.01, e(i as f64));
    }
    let (first, last) = (history.samples.front().unwrap().0, history.samples.back().unwrap().0);
    assert!(last - first <= 10.0 + 1e-9 && last - first > 9.9);
    history.record(last, e(0.0));
    assert_eq!(
        history.samples.back().unwrap().1.total,
        1999.0,
        "a paused frame adds nothing"
    );
    history.record(0.0, e(5.0));
    assert_eq!(history.samples.len(), 1, "time went back: a reset");
}

#[test]
fn the_solver_revision_moves_only_when_the_layout_changes() {
    let mut sim = small_scene();
    let revision = sim.solver().revision;
    sim.run_steps(10);
    assert_eq!(sim.solver().revision, revision, "stepping is not a change");
    let world = sim.world_mut();
    let mut balls = world.query_filtered::<&mut Mass, With<Ball>>();
    balls.single_mut(world).unwrap().0 = 1.0;
    sim.run_steps(1);
    assert_eq!(sim.solver().revision, revision + 1);
    let _: &PhysicsState = sim.solver();
}
