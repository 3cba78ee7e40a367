//! Many shots thrown headless through the same physics and scoring as the game: the shooter aims
//! like a good one (an arc solved to the rim's centre, entering at about 45 degrees), then
//! scatters it by the noise.

use bevy::prelude::*;
use serde::Serialize;

use super::shooting::{ShotNoise, ShotRng, solve_shot};
use super::spots::Spot;
use super::{GamePlugin, Shot, throw_ball};
use crate::headless::HeadlessSim;
use crate::physics::Position;
use crate::physics::contacts::Touches;
use crate::scene::SceneDescription;

/// The entry angle a good shooter aims for, degrees below the horizontal.
pub const ENTRY_ANGLE_DEGREES: f64 = 45.0;
/// A shot still unresolved after this long (stuck on the rim, say) counts as a miss, s.
pub const SHOT_TIMEOUT: f64 = 6.0;

/// What `swish simulate --shots` prints.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ShotsReport {
    pub scene: String,
    pub spot: String,
    pub seed: u64,
    pub shots: u32,
    pub made: u32,
    pub swishes: u32,
    /// Shots that touched the rim (made or not).
    pub rim_hits: u32,
    pub backboard_hits: u32,
    pub misses: u32,
    pub points: u32,
}

/// Throws `shots` shots from `spot` in `scene` (its own balls are taken out first), one after
/// the other, and reports what happened.
pub fn run_shots(scene: &SceneDescription, spot: Spot, shots: u32, seed: u64, noise: ShotNoise) -> ShotsReport {
    let mut scene = scene.clone();
    scene.balls.clear();
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin);
    });
    let gravity = -sim.world().resource::<crate::physics::PhysicsSettings>().gravity.y;
    let dt = sim.world().resource::<crate::physics::PhysicsSettings>().dt;
    let target = sim.world().resource::<super::Basket>().center;
    let mut rng = ShotRng::new(seed);
    let mut report = ShotsReport {
        scene: scene.name.clone(),
        spot: spot.name.to_owned(),
        seed,
        shots,
        ..Default::default()
    };
    let release = spot.release_point();
    let aimed = solve_shot(release, target, ENTRY_ANGLE_DEGREES.to_radians(), gravity.max(1e-9));
    for _ in 0..shots {
        let velocity = aimed.map_or(bevy::math::DVec3::ZERO, |v| noise.perturb(v, &mut rng));
        let ball = throw_ball(sim.world_mut(), release, velocity);
        let mut elapsed = 0.0;
        loop {
            sim.run_steps(10);
            elapsed += 10.0 * dt;
            let shot = *sim.world().get::<Shot>(ball).expect("the shot's ball");
            let y = sim.world().get::<Position>(ball).map_or(0.0, |p| p.y);
            // Made, or down on the floor (a miss, or the made ball falling out of the net).
            let settled = shot.made && y < 1.0;
            if settled || (shot.resolved && !shot.made) || elapsed > SHOT_TIMEOUT || !sim.is_stable() {
                break;
            }
        }
        let shot = *sim.world().get::<Shot>(ball).unwrap();
        let touches = *sim.world().get::<Touches>(ball).unwrap();
        report.made += u32::from(shot.made);
        report.misses += u32::from(!shot.made);
        report.points += if shot.made { shot.points } else { 0 };
        report.swishes += u32::from(shot.made && !touches.has(Touches::RIM) && !touches.has(Touches::BACKBOARD));
        report.rim_hits += u32::from(touches.has(Touches::RIM));
        report.backboard_hits += u32::from(touches.has(Touches::BACKBOARD));
        sim.world_mut().despawn(ball);
    }
    report
}
