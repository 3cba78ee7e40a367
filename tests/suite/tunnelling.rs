//! No tunnelling: a ball at 10, 20 and 30 m/s from several angles never passes through the
//! floor, the backboard, the rim or the net's cords, at the game's dt of 1 ms and at 10 ms. At
//! 1 ms even 30 m/s is 3 cm a step, far less than the ball's 12 cm radius; at 10 ms (30 cm a
//! step) the physics cuts each step into substeps sized by the fastest ball's and knot's speed. (The net's
//! cords need implicit Euler at 10 ms: RK4's bound on the hoop is 1.6 ms.)
//!
//! A contact pushes a ball out of what it overlaps, so where the ball is after each step says
//! little by itself. The static shapes are checked by the whole path against the closed form of
//! a Coulomb impact (gravity is off, so between contacts the ball moves in straight lines): the
//! velocity after the bounce, and where the ball is at the end. The net is checked by which side
//! of its wall the ball's centre is on, at every step.

use crate::common;
use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::BlowUpPolicy;
use swish::physics::contacts::{Material, materials};
use swish::scene::builtin::{self, court};
use swish::scene::{BallDescription, SceneDescription};

const SPEEDS: [f64; 3] = [10.0, 20.0, 30.0];
/// The game's dt, and a large one at which a 30 m/s ball would jump 30 cm a step.
const DTS: [f64; 2] = [0.001, 0.01];

fn hoop_with(position: DVec3, velocity: DVec3, dt: f64) -> SceneDescription {
    let mut scene = builtin::hoop();
    scene.dt = dt;
    if dt > 0.0015 {
        scene.integrator = swish::physics::Integrator::ImplicitEuler;
    }
    scene.gravity = DVec3::ZERO;
    scene.air = None; // the contact's closed form alone
    scene.balls = vec![BallDescription::basketball("ball", position, velocity)];
    scene
}

/// Runs one step at a time for `seconds`, calling `check` with the ball's centre after each;
/// returns the ball's final centre and velocity.
fn follow(scene: &SceneDescription, seconds: f64, mut check: impl FnMut(&HeadlessSim, DVec3)) -> (DVec3, DVec3) {
    let mut sim = HeadlessSim::new(scene);
    for _ in 0..(seconds / scene.dt).round() as u32 {
        sim.run_steps(1);
        let s = sim.solver();
        check(&sim, s.position[s.model.ball_body(0)]);
    }
    let s = sim.solver();
    let ball = s.model.ball_body(0);
    (s.position[ball], s.velocity[ball])
}

/// The textbook impact of a ball (a thin shell, not spinning) on a static surface of normal
/// `normal`: the normal velocity reversed and scaled by `e`; the tangential one cut by the
/// friction at the contact point, at most `mu (1 + e)` times the normal speed (Coulomb), and no
/// more than stops the point's slip, `|v_t| / (1 + m r^2 / I)` (the spin the friction gives the
/// ball takes the rest of it); never reversed.
fn bounce(velocity: DVec3, normal: DVec3, material: Material) -> DVec3 {
    let normal_speed = velocity.dot(normal);
    let tangential = velocity - normal * normal_speed;
    let r = court::BALL_RADIUS;
    let stops_the_slip = tangential.length() / (1.0 + r * r / swish::physics::shell_inertia(1.0, r));
    let cut = (material.friction * (1.0 + material.restitution) * -normal_speed).min(stops_the_slip);
    -normal * (material.restitution * normal_speed) + tangential - tangential.normalize_or_zero() * cut
}

/// Where and when a ball from `start` at `velocity` first touches a surface at signed distance
/// `distance(c)` from its centre `c` (a straight path, gravity off), found by bisection.
fn first_touch(start: DVec3, velocity: DVec3, seconds: f64, distance: impl Fn(DVec3) -> f64) -> (f64, DVec3) {
    // The first of 10^5 instants inside, then bisection between it and the one before.
    const SAMPLES: u32 = 100_000;
    let inside = (1..=SAMPLES)
        .find(|&k| distance(start + velocity * (seconds * k as f64 / SAMPLES as f64)) < 0.0)
        .expect("the straight path reaches the surface");
    let (mut before, mut after) = (
        seconds * (inside - 1) as f64 / SAMPLES as f64,
        seconds * inside as f64 / SAMPLES as f64,
    );
    for _ in 0..100 {
        let mid = 0.5 * (before + after);
        if distance(start + velocity * mid) > 0.0 {
            before = mid
        } else {
            after = mid
        }
    }
    (after, start + velocity * after)
}

/// Checks a ball's end state against one closed-form bounce off a surface: the velocity to 1e-9
/// (relative) and the position to 1 mm.
fn assert_one_bounce(
    what: &str,
    (start, velocity, seconds): (DVec3, DVec3, f64),
    (end, end_velocity): (DVec3, DVec3),
    surface: impl Fn(DVec3) -> f64,
    normal_at: impl Fn(DVec3) -> DVec3,
    material: Material,
) {
    let (touch_time, touch) = first_touch(start, velocity, seconds, &surface);
    let after = bounce(velocity, normal_at(touch), material);
    let expected_end = touch + after * (seconds - touch_time);
    assert!(
        (end_velocity - after).length() < 1e-9 * velocity.length(),
        "{what}: it came off at {end_velocity}, the closed form gives {after}"
    );
    assert!(
        end.distance(expected_end) < 1e-3,
        "{what}: it ended at {end}, the closed form gives {expected_end}"
    );
}

/// Fails without the balls' contacts with the static shapes (the ball goes on through the
/// plane), and without the bounce placed at the moment of impact inside the step (`inside` in
/// `contacts::resolve_all` set to zero: the ball ends off the closed-form path; so do the board's
/// and the rim's tests).
#[test]
fn the_floor_holds_at_any_speed_and_angle() {
    let r = court::BALL_RADIUS;
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for degrees in [0.0f64, 30.0, 60.0] {
            let direction = DVec3::new(degrees.to_radians().sin(), -degrees.to_radians().cos(), 0.0);
            let (start, velocity) = (DVec3::new(-3.0, 1.0, 4.0), direction * speed);
            let scene = hoop_with(start, velocity, dt);
            let mut lowest = f64::INFINITY;
            let end = follow(&scene, 0.2, |_, c| lowest = lowest.min(c.y));
            let what = format!("dt {dt}: {speed} m/s at {degrees} degrees onto the floor");
            assert!(lowest > r - 1e-9, "{what}: the centre went to y = {lowest}");
            assert_one_bounce(
                &what,
                (start, velocity, 0.2),
                end,
                |c| c.y - r,
                |_| DVec3::Y,
                materials::BALL_FLOOR,
            );
        }
    }
}

/// Fails without the board's contact (the ball passes into the board and out of its back).
#[test]
fn the_backboard_holds_at_any_speed_and_angle() {
    let face = court::BALL_RADIUS; // the board's face is the plane z = 0
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for degrees in [0.0f64, 25.0, 50.0] {
            let aim = DVec3::new(0.4, 3.6, 0.0);
            let direction = DVec3::new(degrees.to_radians().sin(), 0.0, -degrees.to_radians().cos());
            let (start, velocity) = (aim - direction * 1.0, direction * speed);
            let scene = hoop_with(start, velocity, dt);
            let mut nearest = f64::INFINITY;
            let end = follow(&scene, 0.2, |_, c| nearest = nearest.min(c.z));
            let what = format!("dt {dt}: {speed} m/s at {degrees} degrees onto the board");
            assert!(nearest > face - 1e-9, "{what}: the centre reached z = {nearest}");
            assert_one_bounce(
                &what,
                (start, velocity, 0.2),
                end,
                |c| c.z - face,
                |_| DVec3::Z,
                materials::BALL_BACKBOARD,
            );
        }
    }
}

/// Head on at the front of the rod, a little from below or above: the ball comes straight back
/// at `e` times its speed, along the line it came in on.
///
/// Fails without the rim's contact (the ball passes the rod).
#[test]
fn the_rim_holds_at_any_speed_and_angle() {
    let rim = court::rim_center();
    let major = court::RIM_INNER_RADIUS + court::ROD_RADIUS;
    let reach = court::BALL_RADIUS + court::ROD_RADIUS;
    // The ball's centre's distance from the rod's centre line, less the reach.
    let surface = |c: DVec3| {
        let radial = DVec3::new(c.x - rim.x, 0.0, c.z - rim.z);
        c.distance(rim + radial.normalize_or(DVec3::Z) * major) - reach
    };
    let normal_at = |c: DVec3| {
        let radial = DVec3::new(c.x - rim.x, 0.0, c.z - rim.z);
        (c - (rim + radial.normalize_or(DVec3::Z) * major)).normalize()
    };
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for degrees in [-20.0f64, 0.0, 20.0] {
            let front = rim + DVec3::new(0.0, 0.0, major);
            let direction = DVec3::new(0.0, degrees.to_radians().sin(), -degrees.to_radians().cos());
            let (start, velocity) = (front - direction * 0.8, direction * speed);
            let scene = hoop_with(start, velocity, dt);
            let mut closest = f64::INFINITY;
            let end = follow(&scene, 0.15, |_, c| closest = closest.min(surface(c)));
            let what = format!("dt {dt}: {speed} m/s at {degrees} degrees onto the rim");
            assert!(
                closest > -1e-9,
                "{what}: the centre came {closest} m inside the rod's reach"
            );
            assert_one_bounce(
                &what,
                (start, velocity, 0.15),
                end,
                surface,
                normal_at,
                materials::BALL_RIM,
            );
        }
    }
}

/// What the ball went through, checked after every substep (a system in the step schedule):
/// the cord, and when.
#[derive(bevy::prelude::Resource, Default)]
struct SubstepWatch {
    sides: common::CordSides,
    substeps: u64,
    crossed: Option<(usize, u64)>,
}

fn watch_every_substep(
    solver: bevy::prelude::Res<swish::physics::PhysicsState>,
    mut watch: bevy::prelude::ResMut<SubstepWatch>,
) {
    watch.substeps += 1;
    if let Some(cord) = watch.sides.crossed(&solver, 0) {
        let substep = watch.substeps;
        watch.crossed.get_or_insert((cord, substep));
    }
}

/// From the side, below the rim, at the net's wall: after no substep has the ball's centre gone
/// through a cord (seen from the cord, its path never passes within half its radius of it:
/// `common::CordSides`, checked by a system after every substep's contacts, so that a large
/// step's substeps are each seen), and the net takes some of its momentum (at least 5% of its
/// speed). The net is free below the rim: a fast ball low on it sweeps its skirt aside, and cords
/// slide round the ball, which is no tunnelling.
///
/// Fails without the ball-cord contact (the ball's centre goes through the first cord it meets,
/// and it flies on at full speed); and at 10 ms and 10 m/s, 0.15 m below the rim, when the
/// substeps are sized by the balls' speed alone (`substeps_for_speed` without its knots: a knot
/// of the net, stretched far by the ball, snaps back 24 cm in one 5 ms substep, through it);
/// under the game's policy, also when a step's substeps are sized from the tick's first state
/// instead of each step's.
#[test]
fn the_net_holds_at_any_speed() {
    use bevy::prelude::IntoScheduleConfigs;
    let rim = court::rim_center();
    // The tests' policy (stop at a blow-up) and the game's (roll back and retry), which size the
    // substeps in their own loops.
    let runs = [BlowUpPolicy::Stop, BlowUpPolicy::Recover]
        .into_iter()
        .flat_map(|policy| DTS.iter().flat_map(move |&dt| SPEEDS.map(|s| (policy, dt, s))));
    for (policy, dt, speed) in runs {
        for height in [0.15, 0.3] {
            let target = rim - DVec3::new(0.0, height, 0.0);
            let scene = hoop_with(target + DVec3::new(0.6, 0.0, 0.0), DVec3::new(-speed, 0.0, 0.0), dt);
            let mut sim = HeadlessSim::new_with(&scene, |app| {
                app.init_resource::<SubstepWatch>().add_systems(
                    swish::physics::PhysicsStep,
                    watch_every_substep.after(swish::physics::StepSystems::Collide),
                );
            });
            sim.settings_mut().on_blow_up = policy;
            sim.run_steps((0.15 / dt).round() as u64);
            let what = format!("{policy:?}, dt {dt}: {speed} m/s, {height} m below the rim");
            let watch = sim.world().resource::<SubstepWatch>();
            assert!(
                watch.substeps as f64 >= 0.15 / dt,
                "{what}: the watch saw every substep ({})",
                watch.substeps
            );
            assert_eq!(
                watch.crossed, None,
                "{what}: the ball's centre went through a cord (cord, substep)"
            );
            let s = sim.solver();
            let velocity = s.velocity[s.model.ball_body(0)];
            assert!(
                velocity.length() < 0.95 * speed,
                "{what}: the net did not slow the ball (it leaves at {velocity})"
            );
        }
    }
}
