//! The static shapes the bodies meet (floor, rim, backboard, pole) and what a ball struck.

use bevy::prelude::*;

use super::response::Material;
use super::shapes::Shape;
use crate::physics::components::Touches;

/// Which part of the court a static shape is, so that the game can tell a swish from a rim hit.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
pub enum SurfacePart {
    #[default]
    Other,
    Floor,
    Rim,
    Backboard,
    Pole,
}

impl SurfacePart {
    pub fn touch_flag(self) -> u8 {
        match self {
            SurfacePart::Other => Touches::OTHER,
            SurfacePart::Floor => Touches::FLOOR,
            SurfacePart::Rim => Touches::RIM,
            SurfacePart::Backboard => Touches::BACKBOARD,
            SurfacePart::Pole => Touches::POLE,
        }
    }
}

/// A static shape with the materials it presents to balls and to net knots.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Component)]
pub struct StaticObstacle {
    pub shape: Shape,
    pub part: SurfacePart,
    pub ball: Material,
    pub net: Material,
}

/// What a ball struck, for the sounds of its impacts.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Struck {
    Floor,
    Rim,
    Backboard,
    Pole,
    Net,
    Ball,
    Other,
}

impl Struck {
    pub const COUNT: usize = 7;
    pub const ALL: [Struck; Self::COUNT] = [
        Struck::Floor,
        Struck::Rim,
        Struck::Backboard,
        Struck::Pole,
        Struck::Net,
        Struck::Ball,
        Struck::Other,
    ];

    pub fn of(part: SurfacePart) -> Self {
        match part {
            SurfacePart::Other => Struck::Other,
            SurfacePart::Floor => Struck::Floor,
            SurfacePart::Rim => Struck::Rim,
            SurfacePart::Backboard => Struck::Backboard,
            SurfacePart::Pole => Struck::Pole,
        }
    }
}

/// A ball's impacts on one thing during one fixed tick: the normal impulse (N s) of the contacts
/// that approached it faster than resting, summed (a bounce is one contact; a ball dropping
/// through the net strikes many cords). Resting and rolling contacts make none. Written by the
/// physics' `SyncOut` after every tick, for the sounds.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct BallImpact {
    pub ball: Entity,
    pub struck: Struck,
    pub impulse: f64,
}
