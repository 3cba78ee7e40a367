//! Semi-implicit (symplectic) Euler: the velocity is updated first and the position moves with the
//! new velocity. Same cost as explicit Euler, but energy stays bounded instead of growing.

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
        velocity[i] += force[i] * im[i] * dt;
        position[i] += velocity[i] * dt;
    }
}
