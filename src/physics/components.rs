//! The ECS side of the simulation: particles, balls and springs as small reflectable components.
//!
//! The components are the source of truth. The physics state (`state.rs`) mirrors them into compact
//! arrays once per fixed tick, runs its steps there, and writes the state back.

use bevy::math::DVec3;
use bevy::prelude::*;

/// Position of a simulated body in metres (f64, as in the seed; rendering converts to f32).
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct Position(pub DVec3);

/// Velocity of a simulated body in metres per second.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct Velocity(pub DVec3);

/// Mass in kilograms. Must be finite and positive.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct Mass(pub f64);

impl Default for Mass {
    fn default() -> Self {
        Self(1.0)
    }
}

/// The total force (gravity + springs + dampers) acting on the body at the start of the last
/// physics step, in newtons. Written by the solver; shown by the overlay.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct AccumulatedForce(pub DVec3);

/// Spawn order of a body, assigned when its `Particle` or `Ball` is added. The solver lays its
/// arrays out in this order, so "scene order" survives despawns and entity reuse.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[reflect(Component)]
pub struct BodyOrder(pub u64);

/// Where a body's state sits in the solver arrays: set each time they are laid out, `None`
/// before. It lets the copies in and out of the arrays walk the bodies in table order instead of
/// looking each entity up.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Eq)]
#[reflect(Component)]
pub struct SolverIndex(pub Option<u32>);

/// Linear drag on a body, N s/m: a force `-drag v`. A net's cords are light and wide, so the air
/// (and the friction in the knots) is what brings a swinging net to rest.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct LinearDrag(pub f64);

/// A mass point of a net (a knot). Pinned particles never move.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq)]
#[reflect(Component)]
#[require(Position, Velocity, Mass, AccumulatedForce, BodyOrder, SolverIndex, Transform)]
pub struct Particle {
    pub pinned: bool,
}

/// A rigid ball: a sphere that moves under gravity with the same integrator as the net, and
/// spins (`AngularVelocity`, `Orientation`). The contacts between balls and everything else are
/// resolved after each step, at the contact point.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Component)]
#[require(
    Position,
    Velocity,
    AngularVelocity,
    Orientation,
    Mass,
    AccumulatedForce,
    BodyOrder,
    SolverIndex,
    Transform,
    Touches
)]
pub struct Ball {
    /// Radius in metres.
    pub radius: f64,
    /// Moment of inertia about any axis through the centre, kg m^2; `None`: a thin shell's
    /// (a basketball's), [`shell_inertia`].
    pub inertia: Option<f64>,
}

impl Ball {
    /// A ball of `radius` with a thin shell's inertia.
    pub fn of_radius(radius: f64) -> Self {
        Self { radius, inertia: None }
    }

    /// The moment of inertia of this ball at `mass`.
    pub fn inertia_at(&self, mass: f64) -> f64 {
        self.inertia.unwrap_or_else(|| shell_inertia(mass, self.radius))
    }
}

impl Default for Ball {
    fn default() -> Self {
        Self::of_radius(0.12)
    }
}

/// A thin spherical shell's moment of inertia, `2/3 m r^2` (a basketball is a rubber shell).
pub fn shell_inertia(mass: f64, radius: f64) -> f64 {
    2.0 / 3.0 * mass * radius * radius
}

/// A ball's spin in rad/s, in the world frame: the axis and the rate.
#[derive(Component, Reflect, Debug, Default, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct AngularVelocity(pub DVec3);

/// A ball's orientation: the rotation from its own frame to the world's, kept unit.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq, Deref, DerefMut)]
#[reflect(Component)]
pub struct Orientation(pub bevy::math::DQuat);

impl Default for Orientation {
    fn default() -> Self {
        Self(bevy::math::DQuat::IDENTITY)
    }
}

/// What a spring stands for in a net, as in the seed: structural springs join grid neighbours,
/// shear springs the diagonals of a cell, bending springs every other particle along a line.
#[derive(
    Reflect, Debug, Default, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum SpringKind {
    #[default]
    Structural,
    Shear,
    Bending,
}

impl SpringKind {
    pub const ALL: [SpringKind; 3] = [SpringKind::Structural, SpringKind::Shear, SpringKind::Bending];

    pub fn label(self) -> &'static str {
        match self {
            SpringKind::Structural => "structural",
            SpringKind::Shear => "shear",
            SpringKind::Bending => "bending",
        }
    }
}

/// A Hooke spring with a damper along it, between two particle (or ball) entities. Structural
/// springs are the net's real cords: balls collide with them.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Component)]
pub struct Spring {
    pub a: Entity,
    pub b: Entity,
    /// Rest length in metres (> 0).
    pub rest_length: f64,
    /// Hooke stiffness ks in N/m.
    pub stiffness: f64,
    /// Damping kd in N s/m, acting on the relative velocity along the spring.
    pub damping: f64,
    pub kind: SpringKind,
    /// Tension-only (a hoop net's cords): pulls when stretched, goes slack (no force) when
    /// shorter than its rest length.
    pub tension_only: bool,
}

/// What a ball has touched since its flags were last cleared (bits of the `Touches` consts).
/// The solver ORs new contacts in after every tick; the game reads and clears them.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq, Eq, Default, Deref, DerefMut)]
#[reflect(Component)]
pub struct Touches(pub u8);

impl Touches {
    pub const FLOOR: u8 = 1;
    pub const RIM: u8 = 2;
    pub const BACKBOARD: u8 = 4;
    pub const NET: u8 = 8;
    pub const BALL: u8 = 16;
    pub const POLE: u8 = 32;
    pub const OTHER: u8 = 64;

    pub fn has(self, flag: u8) -> bool {
        self.0 & flag != 0
    }
}
