//! Explicit (forward) Euler, the seed's first method: both updates use the state at the start.

use crate::physics::solver::Solver;

pub fn step(solver: &mut Solver, dt: f64) {
    let Solver {
        model,
        position,
        velocity,
        force,
        ..
    } = solver;
    for i in 0..position.len() {
        let acceleration = force[i] * model.inverse_mass[i];
        position[i] += velocity[i] * dt;
        velocity[i] += acceleration * dt;
    }
}
