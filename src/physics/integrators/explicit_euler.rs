//! Explicit (forward) Euler: both updates use the state at the start of the step. (The seed's own
//! "Euler" set the velocity first and the position from it: that is symplectic Euler.)

use crate::physics::state::PhysicsState;

pub fn step(solver: &mut PhysicsState, dt: f64) {
    let PhysicsState {
        model,
        sleep,
        position,
        velocity,
        force,
        ..
    } = solver;
    let im = sleep.inverse_mass(model);
    for i in 0..position.len() {
        let acceleration = force[i] * im[i];
        position[i] += velocity[i] * dt;
        velocity[i] += acceleration * dt;
    }
}
