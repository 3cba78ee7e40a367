//! The classic 4-stage Runge-Kutta over the whole coupled state (every position and velocity at
//! once), each stage re-evaluating every spring and damper, as in the seed.

use super::{IntegratorScratch, fit_to_overwrite};
use crate::physics::solver::Solver;

pub fn step(solver: &mut Solver, scratch: &mut IntegratorScratch, dt: f64) {
    let Solver {
        model,
        position,
        velocity,
        force,
        force_evaluations,
        angular_velocity,
        ..
    } = solver;
    let n = position.len();
    for buffer in [
        &mut scratch.stage_position,
        &mut scratch.stage_velocity,
        &mut scratch.sum_position,
        &mut scratch.sum_velocity,
    ] {
        fit_to_overwrite(buffer, n);
    }
    // Every array cut to the same length, so that the loops below need no bounds checks.
    let im = &model.inverse_mass[..n];
    let (position, velocity, force) = (&mut position[..n], &mut velocity[..n], &force[..n]);
    let sum_position = &mut scratch.sum_position[..n];
    let sum_velocity = &mut scratch.sum_velocity[..n];

    // k1 from the start state; the stage-2 state is start + dt/2 k1.
    {
        let (stage_position, stage_velocity) = (&mut scratch.stage_position[..n], &mut scratch.stage_velocity[..n]);
        for i in 0..n {
            let (kx, kv) = (velocity[i], force[i] * im[i]);
            sum_position[i] = kx;
            sum_velocity[i] = kv;
            stage_position[i] = position[i] + kx * (0.5 * dt);
            stage_velocity[i] = velocity[i] + kv * (0.5 * dt);
        }
    }
    // k2 and k3, each weighted 2 in the sum; the next stage is start + c dt k. Each stage's
    // update reads the forces where the spring kernel left them (`StageForces`).
    for next_stage_fraction in [0.5, 1.0] {
        model.accumulate_stage_forces(
            &scratch.stage_position,
            &scratch.stage_velocity,
            angular_velocity,
            &mut scratch.stage_forces,
        );
        *force_evaluations += 1;
        let (stage_position, stage_velocity) = (&mut scratch.stage_position[..n], &mut scratch.stage_velocity[..n]);
        scratch.stage_forces.for_each(
            #[inline(always)]
            |i, stage_force| {
                let (kx, kv) = (stage_velocity[i], stage_force * im[i]);
                sum_position[i] += kx * 2.0;
                sum_velocity[i] += kv * 2.0;
                stage_position[i] = position[i] + kx * (next_stage_fraction * dt);
                stage_velocity[i] = velocity[i] + kv * (next_stage_fraction * dt);
            },
        );
    }
    // k4, then the weighted average (k1 + 2 k2 + 2 k3 + k4) / 6.
    model.accumulate_stage_forces(
        &scratch.stage_position,
        &scratch.stage_velocity,
        angular_velocity,
        &mut scratch.stage_forces,
    );
    *force_evaluations += 1;
    let stage_velocity = &scratch.stage_velocity[..n];
    let sixth = dt / 6.0;
    scratch.stage_forces.for_each(
        #[inline(always)]
        |i, stage_force| {
            let (kx, kv) = (stage_velocity[i], stage_force * im[i]);
            position[i] += (sum_position[i] + kx) * sixth;
            velocity[i] += (sum_velocity[i] + kv) * sixth;
        },
    );
}
