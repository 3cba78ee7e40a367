//! No tunnelling: a ball at 10, 20 and 30 m/s from several angles never passes through the
//! floor, the backboard, the rim or the net's cords, at the game's dt of 1 ms and at 10 ms. The
//! contact at the step where the ball is found inside pushes it out on the side it came from; at
//! 1 ms even 30 m/s is 3 cm a step, far less than the ball's 12 cm radius, and at 10 ms (30 cm a
//! step) the physics cuts each step into substeps sized by the fastest ball's speed. (The net's
//! cords need implicit Euler at 10 ms: RK4's bound on the hoop is 1.6 ms.)

mod common;

use bevy::math::DVec3;
use swish::headless::HeadlessSim;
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
    scene.balls = vec![BallDescription {
        name: "ball".into(),
        position,
        velocity,
        radius: court::BALL_RADIUS,
        mass: court::BALL_MASS,
    }];
    scene
}

/// Runs one step at a time for `seconds`, calling `check` with the ball's centre after each.
fn follow(scene: &SceneDescription, seconds: f64, mut check: impl FnMut(&HeadlessSim, DVec3)) -> DVec3 {
    let mut sim = HeadlessSim::new(scene);
    for _ in 0..(seconds / scene.dt).round() as u32 {
        sim.run_steps(1);
        let s = sim.solver();
        check(&sim, s.position[s.model.particle_count]);
    }
    let s = sim.solver();
    s.velocity[s.model.particle_count]
}

#[test]
fn the_floor_holds_at_any_speed_and_angle() {
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for degrees in [0.0f64, 30.0, 60.0] {
            let direction = DVec3::new(degrees.to_radians().sin(), -degrees.to_radians().cos(), 0.0);
            let scene = hoop_with(DVec3::new(-3.0, 1.0, 4.0), direction * speed, dt);
            let mut lowest = f64::INFINITY;
            let velocity = follow(&scene, 0.2, |_, c| lowest = lowest.min(c.y));
            assert!(
                lowest > 0.0,
                "dt {dt}: {speed} m/s at {degrees} degrees: the centre went to y = {lowest}"
            );
            assert!(
                velocity.y > 0.0,
                "dt {dt}: {speed} m/s at {degrees} degrees: it bounced up ({velocity})"
            );
        }
    }
}

#[test]
fn the_backboard_holds_at_any_speed_and_angle() {
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for degrees in [0.0f64, 25.0, 50.0] {
            let aim = DVec3::new(0.4, 3.6, 0.0);
            let direction = DVec3::new(degrees.to_radians().sin(), 0.0, -degrees.to_radians().cos());
            let scene = hoop_with(aim - direction * 1.0, direction * speed, dt);
            let mut nearest = f64::INFINITY;
            let velocity = follow(&scene, 0.2, |_, c| nearest = nearest.min(c.z));
            assert!(
                nearest > 0.0,
                "dt {dt}: {speed} m/s at {degrees} degrees: the centre reached z = {nearest}, inside the board"
            );
            assert!(
                velocity.z > 0.0,
                "dt {dt}: {speed} m/s at {degrees} degrees: it came back off the board ({velocity})"
            );
        }
    }
}

#[test]
fn the_rim_holds_at_any_speed_and_angle() {
    let rim = court::rim_center();
    let major = court::RIM_INNER_RADIUS + court::ROD_RADIUS;
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for degrees in [-20.0f64, 0.0, 20.0] {
            // At the front of the rod, from the court side, a little from below or above.
            let front = rim + DVec3::new(0.0, 0.0, major);
            let direction = DVec3::new(0.0, degrees.to_radians().sin(), -degrees.to_radians().cos());
            let scene = hoop_with(front - direction * 0.8, direction * speed, dt);
            let mut closest = f64::INFINITY;
            let velocity = follow(&scene, 0.15, |_, c| {
                let radial = DVec3::new(c.x - rim.x, 0.0, c.z - rim.z);
                let on_circle = rim + radial.normalize_or(DVec3::Z) * major;
                closest = closest.min(c.distance(on_circle));
            });
            assert!(
                closest > court::ROD_RADIUS + 0.05,
                "dt {dt}: {speed} m/s at {degrees} degrees: the centre came within {closest} m of the rod's centre line"
            );
            assert!(
                velocity.z > 0.0,
                "dt {dt}: {speed} m/s at {degrees} degrees: it came back off the rim ({velocity})"
            );
        }
    }
}

#[test]
fn the_net_holds_at_any_speed() {
    let rim = court::rim_center();
    for (dt, speed) in DTS.iter().flat_map(|&dt| SPEEDS.map(|s| (dt, s))) {
        for height in [0.15, 0.3] {
            let target = rim - DVec3::new(0.0, height, 0.0);
            let scene = hoop_with(target + DVec3::new(0.6, 0.0, 0.0), DVec3::new(-speed, 0.0, 0.0), dt);
            let reach = court::BALL_RADIUS + scene.contacts.cord_radius;
            let mut deepest: f64 = 0.0;
            follow(&scene, 0.15, |sim, _| {
                deepest = deepest.max(common::deepest_cord_overlap(sim.solver(), reach));
            });
            assert!(
                deepest < 0.5 * court::BALL_RADIUS,
                "dt {dt}: {speed} m/s, {height} m below the rim: a cord got {deepest} m into the ball"
            );
        }
    }
}
