//! Explicit (forward) Euler: both updates use the state at the start of the step. (The seed's own
//! "Euler" set the velocity first and the position from it: that is symplectic Euler.)

use crate::physics::solver::Solver;

pub fn step(solver: &mut Solver, dt: f64) {
    let Solver {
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
