//! The classic 4-stage Runge-Kutta over the whole coupled state (every position and velocity at
//! once), each stage re-evaluating every spring and damper, as in the seed.

use super::{IntegratorScratch, fit_to_overwrite};
use crate::physics::solver::Solver;
use crate::physics::spring_worker::in_body_halves;

/// Joins of the spring worker a step makes on a system large enough for it: 4 force
/// evaluations and 4 stage updates (the k1 update, k2 and k3's, and the final average).
pub const JOINS_PER_STEP: u64 = 8;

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
    // A large system (one whose springs go to two threads) updates its bodies in two halves too,
    // the second on the spring worker: each body's update is its own, so the result is the same.
    let two_threads = model.sums_on_two_threads();
    // Each update compiled for AVX2 wherever a vector kernel is in use (the same results).
    let kernel = model.spring_kernel;
    let split = if two_threads { n / 2 } else { n };
    let im = &model.inverse_mass[..n];
    let (position, velocity, force) = (&mut position[..n], &mut velocity[..n], &force[..n]);
    let (sum_position, sum_velocity) = (&mut scratch.sum_position[..n], &mut scratch.sum_velocity[..n]);

    // k1 from the start state; the stage-2 state is start + dt/2 k1.
    {
        let (position, velocity) = (&*position, &*velocity);
        let (stage_position, stage_velocity) = (&mut scratch.stage_position[..n], &mut scratch.stage_velocity[..n]);
        in_body_halves(
            two_threads,
            model.springs.len(),
            split,
            [&mut *sum_position, &mut *sum_velocity, stage_position, stage_velocity],
            |bodies, [sum_position, sum_velocity, stage_position, stage_velocity]| {
                // Every array cut to the same length, so that the loop needs no bounds checks.
                let (x, v, f, im) = (
                    &position[bodies.clone()],
                    &velocity[bodies.clone()],
                    &force[bodies.clone()],
                    &im[bodies],
                );
                let m = x.len();
                let (sum_position, sum_velocity) = (&mut sum_position[..m], &mut sum_velocity[..m]);
                let (stage_position, stage_velocity) = (&mut stage_position[..m], &mut stage_velocity[..m]);
                kernel.in_its_lanes(
                    #[inline(always)]
                    || {
                        for j in 0..m {
                            let (kx, kv) = (v[j], f[j] * im[j]);
                            sum_position[j] = kx;
                            sum_velocity[j] = kv;
                            stage_position[j] = x[j] + kx * (0.5 * dt);
                            stage_velocity[j] = v[j] + kv * (0.5 * dt);
                        }
                    },
                );
            },
        );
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
        let (position, velocity, stage_forces) = (&*position, &*velocity, &scratch.stage_forces);
        let (stage_position, stage_velocity) = (&mut scratch.stage_position[..n], &mut scratch.stage_velocity[..n]);
        in_body_halves(
            two_threads,
            model.springs.len(),
            split,
            [&mut *sum_position, &mut *sum_velocity, stage_position, stage_velocity],
            |bodies, [sum_position, sum_velocity, stage_position, stage_velocity]| {
                let (x, v, im) = (
                    &position[bodies.clone()],
                    &velocity[bodies.clone()],
                    &im[bodies.clone()],
                );
                let m = x.len();
                let (sum_position, sum_velocity) = (&mut sum_position[..m], &mut sum_velocity[..m]);
                let (stage_position, stage_velocity) = (&mut stage_position[..m], &mut stage_velocity[..m]);
                stage_forces.for_each_in_lanes_of(
                    kernel,
                    bodies,
                    #[inline(always)]
                    |j, stage_force| {
                        let (kx, kv) = (stage_velocity[j], stage_force * im[j]);
                        sum_position[j] += kx * 2.0;
                        sum_velocity[j] += kv * 2.0;
                        stage_position[j] = x[j] + kx * (next_stage_fraction * dt);
                        stage_velocity[j] = v[j] + kv * (next_stage_fraction * dt);
                    },
                );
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
    let (sum_position, sum_velocity) = (&*sum_position, &*sum_velocity);
    let (stage_velocity, stage_forces) = (&scratch.stage_velocity[..n], &scratch.stage_forces);
    let sixth = dt / 6.0;
    in_body_halves(
        two_threads,
        model.springs.len(),
        split,
        [position, velocity],
        |bodies, [position, velocity]| {
            let (sum_position, sum_velocity) = (&sum_position[bodies.clone()], &sum_velocity[bodies.clone()]);
            let (stage_velocity, im) = (&stage_velocity[bodies.clone()], &im[bodies.clone()]);
            let m = im.len();
            let (position, velocity) = (&mut position[..m], &mut velocity[..m]);
            stage_forces.for_each_in_lanes_of(
                kernel,
                bodies,
                #[inline(always)]
                |j, stage_force| {
                    let (kx, kv) = (stage_velocity[j], stage_force * im[j]);
                    position[j] += (sum_position[j] + kx) * sixth;
                    velocity[j] += (sum_velocity[j] + kv) * sixth;
                },
            );
        },
    );
}
