//! A validated scene, as the rest of the crate reads it: its particles, springs, balls,
//! obstacles and settings.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::air::Air;
use crate::physics::contacts::{ContactSettings, StaticObstacle};
use crate::physics::{DEFAULT_DT, DEFAULT_GRAVITY, Integrator, SpringKind};

/// A validated scene, ready to spawn: every number finite, every mass and length positive, every
/// spring between two distinct particles of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneDescription {
    pub name: String,
    pub gravity: DVec3,
    pub dt: f64,
    pub integrator: Integrator,
    /// XPBD's substeps per step (with the `xpbd` integrator).
    pub xpbd_substeps: u32,
    pub particles: Vec<ParticleDescription>,
    pub springs: Vec<SpringDescription>,
    pub balls: Vec<BallDescription>,
    /// Floor, rim, backboard, pole: static shapes with their materials.
    pub obstacles: Vec<ObstacleDescription>,
    /// Ball-ball and ball-net materials, the cord radius, the resting speed.
    pub contacts: ContactSettings,
    /// Drag and lift on the balls; none where the scene leaves the air out.
    pub air: Option<Air>,
    /// Where each hoop net's knots lie among `particles`, and which cords it is drawn with.
    pub hoop_nets: Vec<HoopNetLayout>,
}

/// A hoop net's knots among a scene's particles: `mesh.0` loops around times `mesh.1 + 1` rows
/// from the rim's, row by row from `first_knot` (knot (row, column) sits at `column + row / 2`
/// knots around; see `nets::HoopNet`). `drawn_cords` is the net the game draws: the real net's
/// loops and rows, each of its cords laid through the simulated mesh, which may be finer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoopNetLayout {
    pub first_knot: usize,
    pub mesh: (u32, u32),
    pub drawn_cords: (u32, u32),
}

/// A hoop net's knot entities, rim row first (see [`HoopNetLayout`]), for drawing it.
#[derive(Component, Reflect, Debug, Clone, PartialEq)]
#[reflect(Component)]
pub struct HoopNetKnots {
    pub knots: Vec<Entity>,
    /// Loops around and rows below the rim of the simulated mesh.
    pub mesh: (u32, u32),
    /// Loops and rows of the cords drawn.
    pub drawn_cords: (u32, u32),
}

#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleDescription {
    pub name: String,
    pub obstacle: StaticObstacle,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ParticleDescription {
    pub name: String,
    pub position: DVec3,
    pub velocity: DVec3,
    pub mass: f64,
    pub pinned: bool,
    /// Linear drag, N s/m (see `LinearDrag`); 0 for none.
    pub drag: f64,
}

/// A spring between particles `a` and `b` (indices into the scene's particles).
#[derive(Debug, Clone, PartialEq)]
pub struct SpringDescription {
    pub a: usize,
    pub b: usize,
    pub rest_length: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub kind: SpringKind,
    /// A cord that only pulls (see `Spring::tension_only`).
    pub tension_only: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BallDescription {
    pub name: String,
    pub position: DVec3,
    pub velocity: DVec3,
    /// Spin, rad/s (world frame).
    pub angular_velocity: DVec3,
    pub radius: f64,
    pub mass: f64,
    /// Moment of inertia, kg m^2; `None`: a thin shell's.
    pub inertia: Option<f64>,
}

impl SceneDescription {
    /// An empty scene with the seed's gravity, dt and RK4.
    pub fn empty(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            gravity: DEFAULT_GRAVITY,
            dt: DEFAULT_DT,
            integrator: Integrator::Rk4,
            xpbd_substeps: crate::physics::integrators::xpbd::DEFAULT_SUBSTEPS,
            particles: Vec::new(),
            springs: Vec::new(),
            balls: Vec::new(),
            obstacles: Vec::new(),
            contacts: ContactSettings::default(),
            air: None,
            hoop_nets: Vec::new(),
        }
    }
}
