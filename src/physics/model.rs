//! What a system is: its bodies' masses, its springs, gravity, the static shapes and the
//! contacts' settings, by index. The solver's state and every stage of a step read it.

use bevy::math::DVec3;

use super::air::Air;
use super::contacts::obstacles::StaticObstacle;
use super::contacts::settings::ContactSettings;
use super::springs::{SpringKernel, Springs, Threads};

/// The parameters of a spring being added to a solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringParameters {
    pub rest_length: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub tension_only: bool,
    /// A cord of a net (a structural spring): balls collide with it.
    pub cord: bool,
}

impl SpringParameters {
    /// A plain two-way spring that balls do not collide with.
    pub fn new(rest_length: f64, stiffness: f64, damping: f64) -> Self {
        Self {
            rest_length,
            stiffness,
            damping,
            tension_only: false,
            cord: false,
        }
    }
}

/// Everything about the system that a step does not change (sleeping holds bodies in the
/// solver's state, `SleepState`, never here): masses, springs, gravity, the
/// shapes and the contacts. In the app, `gravity`, `contacts` and `force_threads` come from the
/// `PhysicsSettings` and `ContactSettings` resources, where they live (`sync::copy_settings_in`
/// hands them over when they change); the model holds them so that it is a whole system on its
/// own, which the lab steps without an app.
#[derive(Debug, Clone, Default)]
pub struct MassSpringModel {
    pub mass: Vec<f64>,
    /// 1 / mass for free bodies, 0 for pinned ones: a pinned body never accelerates.
    pub inverse_mass: Vec<f64>,
    /// Linear drag of each body, N s/m: a force `-drag v` (air on a net's cords, and the
    /// friction in its knots). Zero for most bodies.
    pub drag: Vec<f64>,
    /// The springs, read as rows (`Vec<SpringRow>`); their layout for the kernels rides along.
    pub springs: Springs,
    pub gravity: DVec3,
    /// Bodies `[0, particle_count)` are net particles, the rest are balls.
    pub particle_count: usize,
    /// Radius of each ball: ball `b` is body `ball_body(b)`.
    pub ball_radius: Vec<f64>,
    /// 1 / moment of inertia of each ball, 1/(kg m^2).
    pub ball_inverse_inertia: Vec<f64>,
    /// The springs balls collide with (indices into `springs`): the structural ones, the net's
    /// real cords. Shear and bending springs are modelling devices, not string.
    pub cords: Vec<u32>,
    /// The static shapes (floor, rim, backboard, pole).
    pub obstacles: Vec<StaticObstacle>,
    pub contacts: ContactSettings,
    /// Threads for a large system's springs (`springs::TWO_THREADS_FROM`): 2 runs its two halves
    /// side by side, anything else one after the other. The result is the same bit for bit.
    pub force_threads: u32,
    /// Which CPU level the spring loops run at (`PhysicsSettings::spring_kernel`); every level
    /// gives the same forces bit for bit.
    pub spring_kernel: SpringKernel,
    /// Drag and lift on the balls, where the scene has air (`PhysicsSettings::air`).
    pub air: Option<Air>,
}

impl MassSpringModel {
    pub fn body_count(&self) -> usize {
        self.mass.len()
    }

    /// The body index of ball `b` (balls come after the particles).
    #[inline]
    pub fn ball_body(&self, b: usize) -> usize {
        self.particle_count + b
    }

    /// Which ball body `body` is, or `None` for a particle.
    #[inline]
    pub fn ball_of(&self, body: usize) -> Option<usize> {
        body.checked_sub(self.particle_count)
    }

    /// The threads a large system's springs and RK4's stage updates may use.
    pub fn threads(&self) -> Threads {
        Threads::for_system(self.force_threads, self.springs.len())
    }

    pub fn is_pinned(&self, body: usize) -> bool {
        self.inverse_mass[body] == 0.0
    }
}
