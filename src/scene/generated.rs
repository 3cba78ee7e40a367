//! Scenes made from the built-in ones for measurements and tests: the hoop with balls dropping
//! through it, a hung sheet of any size, a field of balls on a floor.

use bevy::math::DVec3;

use super::builtin;
use super::description::{BallDescription, SceneDescription};
use super::nets::{Sheet, SheetPins};

/// The hoop with `balls` balls dropping through and around the rim.
pub fn hoop_with_balls(balls: usize) -> SceneDescription {
    balls_through(builtin::hoop(), balls)
}

/// `hoop` (the regulation or the fine one) with `balls` balls dropping through and around its rim.
pub fn balls_through(mut scene: SceneDescription, balls: usize) -> SceneDescription {
    let rim = builtin::court::rim_center();
    scene.balls = (0..balls)
        .map(|i| {
            let angle = i as f64 * 2.4;
            let offset = if i == 0 {
                DVec3::ZERO
            } else {
                DVec3::new(angle.cos(), 0.0, angle.sin()) * (0.3 + 0.1 * i as f64)
            };
            BallDescription::basketball(
                format!("ball {i}"),
                rim + offset + DVec3::new(0.0, 0.35 + 0.3 * i as f64, 0.0),
                DVec3::new(0.0, -2.0, 0.0),
            )
        })
        .collect();
    scene.name = format!("{}, {balls} ball{}", scene.name, if balls == 1 { "" } else { "s" });
    scene
}

/// A sheet of `n` x `n` particles hung by two corners, with the goal net's spacing and
/// parameters (0.2 kg, ks 2500, kd 50), so that RK4 is stable at dt = 1 ms as there.
pub fn sheet(n: u32) -> SceneDescription {
    let mut scene = SceneDescription::empty(format!("sheet {n}x{n}"));
    let extent = 0.2 * (n - 1) as f64;
    Sheet {
        counts: (n, n),
        size: (extent, extent),
        mass: 0.2,
        stiffness: 2500.0,
        damping: 50.0,
        pinned: SheetPins::TwoCorners,
        ..Default::default()
    }
    .build(&mut scene);
    scene
}

/// `n` balls on a grid above a floor.
pub fn ball_field(n: usize) -> SceneDescription {
    let mut scene = SceneDescription::empty(format!("{n} balls"));
    scene.obstacles = vec![builtin::floor(
        crate::physics::contacts::materials::BALL_FLOOR,
        crate::physics::contacts::materials::GOAL_NET,
    )];
    let side = (n as f64).sqrt().ceil() as usize;
    scene.balls = (0..n)
        .map(|i| BallDescription {
            name: format!("ball {i}"),
            position: DVec3::new(
                (i % side) as f64 * 0.3,
                0.2 + 0.05 * (i % 7) as f64,
                (i / side) as f64 * 0.3,
            ),
            velocity: DVec3::new(0.1 * ((i % 5) as f64 - 2.0), 0.0, 0.0),
            angular_velocity: DVec3::ZERO,
            radius: builtin::court::BALL_RADIUS,
            mass: builtin::court::BALL_MASS,
            inertia: None,
        })
        .collect();
    scene
}
