//! The player: where they stand and look, and the throw being charged.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::game::shooting::{aim_direction, throw_velocity};
use crate::game::spots::{EYE_HEIGHT, SPOTS};

/// The throw leaves this much above the line of sight: look at the rim, and the ball arcs.
pub const AIM_LOFT_DEGREES: f64 = 40.0;
/// How far across the floor from a point the player may stand and still be at it, m.
const HERE_METRES: f64 = 1.0;
/// Seconds of holding for a full power meter.
pub const FULL_CHARGE_SECONDS: f64 = 1.5;
/// Where the player stands and looks, and the throw being charged.
#[derive(Resource, Reflect, Debug, Clone, PartialEq)]
#[reflect(Resource)]
pub struct Shooter {
    /// The point on the floor under the player.
    pub feet: DVec3,
    /// Radians about +y; 0 looks towards -z (the basket from the free-throw line).
    pub yaw: f64,
    /// Radians above the horizon.
    pub pitch: f64,
    /// Seconds the throw button has been held, while charging.
    pub charge: Option<f64>,
    /// The power (0 to 1) of the last throw, which the power meter keeps marked.
    pub last_power: Option<f64>,
    pub show_trajectory: bool,
}

impl Shooter {
    /// Standing at `feet`, looking at the basket.
    pub fn at(feet: DVec3, basket: DVec3) -> Self {
        let mut shooter = Self {
            feet,
            yaw: 0.0,
            pitch: 0.0,
            charge: None,
            last_power: None,
            show_trajectory: false,
        };
        shooter.look_at(basket);
        shooter
    }

    /// Whether the player stands at `point` as a "here" means it: within a metre of it across
    /// the floor (a throw's release is 0.3 m in front of the feet; the spots are metres apart).
    pub fn stands_at(&self, point: DVec3) -> bool {
        (self.feet - point).with_y(0.0).length() <= HERE_METRES
    }

    pub fn eye(&self) -> DVec3 {
        self.feet + DVec3::new(0.0, EYE_HEIGHT, 0.0)
    }

    pub fn look_at(&mut self, target: DVec3) {
        let d = target - self.eye();
        self.yaw = (-d.x).atan2(-d.z);
        self.pitch = d.y.atan2(DVec3::new(d.x, 0.0, d.z).length());
    }

    /// Where the ball leaves the hands: above and in front of the eyes.
    pub fn release_point(&self) -> DVec3 {
        self.eye() + aim_direction(self.yaw, 0.0) * 0.3 + DVec3::new(0.0, 0.3, 0.0)
    }

    /// The shooter moved to `spot` (an index of `SPOTS`), facing the basket, with the throw
    /// being charged, the last power and the preview as they were.
    pub fn moved_to_spot(&self, spot: usize, basket: DVec3) -> Self {
        Shooter {
            charge: self.charge,
            ..self.standing_at(SPOTS[spot].floor_position(), basket)
        }
    }

    /// The shooter put at `feet` facing the basket (a mode placing them, the camera watching
    /// the CPU): the last power and the preview as they were, no throw being charged.
    pub fn standing_at(&self, feet: DVec3, basket: DVec3) -> Self {
        Shooter {
            last_power: self.last_power,
            show_trajectory: self.show_trajectory,
            ..Shooter::at(feet, basket)
        }
    }

    /// Power in [0, 1] after holding for `seconds`.
    pub fn power_after(seconds: f64) -> f64 {
        (seconds / FULL_CHARGE_SECONDS).clamp(0.0, 1.0)
    }

    /// The launch velocity at `power` along the current aim.
    pub fn throw_at(&self, power: f64) -> DVec3 {
        throw_velocity(self.yaw, self.pitch + AIM_LOFT_DEGREES.to_radians(), power)
    }
}
