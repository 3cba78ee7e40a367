//! Velocity Verlet: half kick, drift, force at the new position, half kick.
//!
//! The dampers make the force depend on velocity, and plain velocity Verlet would evaluate the
//! end force with the half-step velocity, an O(dt) error in the damping that drops the method to
//! first order. Here the end force is evaluated with the predicted end velocity `v + dt a0`
//! instead, which keeps second order with damping. With no damping the force ignores velocity and
//! this is exactly the classic, symplectic velocity Verlet.

use super::buffers::size_to_overwrite;
use super::scratch::IntegratorScratch;
use crate::physics::state::PhysicsState;

pub fn step(solver: &mut PhysicsState, scratch: &mut IntegratorScratch, dt: f64) {
    let half = 0.5 * dt;
    let PhysicsState {
        model,
        sleep,
        position,
        velocity,
        force,
        force_evaluations,
        angular_velocity,
        ..
    } = solver;
    let n = position.len();
    size_to_overwrite(&mut scratch.stage_velocity, n);
    size_to_overwrite(&mut scratch.stage_force, n);
    let im = sleep.inverse_mass(model);
    for i in 0..n {
        let kick = force[i] * im[i] * half;
        velocity[i] += kick; // half-step velocity
        position[i] += velocity[i] * dt;
        scratch.stage_velocity[i] = velocity[i] + kick; // predicted end velocity
    }
    sleep.accumulate_forces(
        model,
        (position, &scratch.stage_velocity, angular_velocity),
        &mut scratch.stage_force,
        &mut scratch.springs,
    );
    *force_evaluations += 1;
    for i in 0..n {
        velocity[i] += scratch.stage_force[i] * im[i] * half;
    }
}
