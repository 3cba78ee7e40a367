//! The integrators' reusable buffers, owned by the integrate stage.

use bevy::math::DVec3;
use bevy::prelude::Resource;

use super::implicit_euler::ImplicitScratch;

/// Reusable buffers for the integrators' intermediate stages, so that a step allocates nothing:
/// owned by the integrate stage of the step (a resource in the app, a field of `step::Stepper` on
/// the arrays alone).
#[derive(Resource, Debug, Clone, Default)]
pub struct IntegratorScratch {
    pub stage_position: Vec<DVec3>,
    pub stage_velocity: Vec<DVec3>,
    pub stage_force: Vec<DVec3>,
    /// The spring layer's scratch for the stages' force evaluations.
    pub springs: crate::physics::springs::SpringScratch,
    pub sum_position: Vec<DVec3>,
    pub sum_velocity: Vec<DVec3>,
    /// RK4's inverse masses, each body's once for each of its three coordinates.
    pub inverse_mass_xyz: Vec<f64>,
    /// Implicit Euler's linear system, and its last solution (the next solve's start).
    pub implicit: ImplicitScratch,
}
