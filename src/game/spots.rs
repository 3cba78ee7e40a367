//! The shooting spots (keys 1-5) and the rule that decides 2 or 3 points.

use bevy::math::DVec3;

use crate::scene::builtin::court;

/// The entry angle a good shooter aims for, degrees below the horizontal.
pub const ENTRY_ANGLE_DEGREES: f64 = 45.0;
/// Shots from farther than this from the basket's centre (on the floor) are worth 3 points.
pub const THREE_POINT_DISTANCE: f64 = 6.75;
/// Where the ball leaves the hands, above the floor, m.
pub const RELEASE_HEIGHT: f64 = 2.2;
/// The shooter's eyes, m.
pub const EYE_HEIGHT: f64 = 1.9;

/// A place on the court to shoot from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spot {
    pub name: &'static str,
    /// Distance from the basket's centre on the floor, m.
    pub distance: f64,
    /// Angle from the line through the basket perpendicular to the backboard, degrees
    /// (positive to the shooter's right).
    pub angle_degrees: f64,
}

/// Keys 1-5: the free-throw line, both wings, the top of the key beyond the arc, a corner three.
pub const SPOTS: [Spot; 5] = [
    // FIBA: the free-throw line is 5.8 m from the baseline, the basket 1.575 m: 4.225 m apart.
    Spot {
        name: "free-throw",
        distance: 4.225,
        angle_degrees: 0.0,
    },
    Spot {
        name: "left-wing",
        distance: 5.2,
        angle_degrees: -45.0,
    },
    Spot {
        name: "right-wing",
        distance: 5.2,
        angle_degrees: 45.0,
    },
    Spot {
        name: "top-of-the-key",
        distance: 7.3,
        angle_degrees: 0.0,
    },
    // Near the baseline, but past the 6.75 m arc.
    Spot {
        name: "corner-three",
        distance: 6.9,
        angle_degrees: 80.0,
    },
];

impl Spot {
    /// The spot named `name`, or `None`.
    pub fn named(name: &str) -> Option<Spot> {
        SPOTS.iter().copied().find(|s| s.name == name)
    }

    /// The point on the floor.
    pub fn floor_position(&self) -> DVec3 {
        let basket = court::rim_center();
        let angle = self.angle_degrees.to_radians();
        DVec3::new(
            basket.x + self.distance * angle.sin(),
            0.0,
            basket.z + self.distance * angle.cos(),
        )
    }

    /// Where a ball thrown from this spot leaves the hands.
    pub fn release_point(&self) -> DVec3 {
        self.floor_position() + DVec3::new(0.0, RELEASE_HEIGHT, 0.0)
    }

    pub fn points(&self) -> u32 {
        points_from(self.floor_position())
    }
}

/// 3 points from beyond the arc, 2 otherwise, for a shot released above `position`.
pub fn points_from(position: DVec3) -> u32 {
    let basket = court::rim_center();
    let on_floor = DVec3::new(position.x - basket.x, 0.0, position.z - basket.z);
    if on_floor.length() > THREE_POINT_DISTANCE { 3 } else { 2 }
}
