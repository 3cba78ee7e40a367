//! The classic 4-stage Runge-Kutta over the whole coupled state (every position and velocity at
//! once), each stage re-evaluating every spring and damper, as in the seed.
//!
//! With `k = (v, f(x, v) / m)` at a state, `k1` at the start, `k2` at `start + dt/2 k1`, `k3` at
//! `start + dt/2 k2`, `k4` at `start + dt k3`, the step ends at `start + dt/6 (k1 + 2 k2 + 2 k3 + k4)`.
//! Each stage's update is a pass over the bodies, in two halves side by side on a large system
//! (`Threads::in_body_halves`: each body's update is its own, so the result is the same).

use bevy::math::DVec3;

use super::{IntegratorScratch, fit_to_overwrite};
use crate::physics::solver::Solver;

pub fn step(solver: &mut Solver, scratch: &mut IntegratorScratch, dt: f64) {
    let Solver {
        model,
        position,
        velocity,
        force,
        force_evaluations,
        angular_velocity: spin,
        ..
    } = solver;
    let IntegratorScratch {
        stage_position,
        stage_velocity,
        stage_force,
        sum_position,
        sum_velocity,
        springs,
        ..
    } = scratch;
    let n = position.len();
    for buffer in [
        &mut *stage_position,
        &mut *stage_velocity,
        &mut *stage_force,
        &mut *sum_position,
        &mut *sum_velocity,
    ] {
        fit_to_overwrite(buffer, n);
    }
    let (threads, level, im) = (model.threads(), model.spring_kernel, &model.inverse_mass[..n]);
    let (x, v) = (&mut position[..n], &mut velocity[..n]);

    // k1 from the force at the start; it starts the sum, and the second stage is start + dt/2 k1.
    let parts = [
        &mut sum_position[..],
        &mut sum_velocity[..],
        &mut stage_position[..],
        &mut stage_velocity[..],
    ];
    threads.in_body_halves(parts, |bodies, [sum_x, sum_v, stage_x, stage_v]| {
        let (x, v, f, im) = (
            &x[bodies.clone()],
            &v[bodies.clone()],
            &force[bodies.clone()],
            &im[bodies],
        );
        let m = x.len();
        let (sum_x, sum_v, stage_x, stage_v) = (&mut sum_x[..m], &mut sum_v[..m], &mut stage_x[..m], &mut stage_v[..m]);
        level.in_its_lanes(
            #[inline(always)]
            || {
                for j in 0..m {
                    let (kx, kv) = (v[j], f[j] * im[j]);
                    sum_x[j] = kx;
                    sum_v[j] = kv;
                    stage_x[j] = x[j] + kx * (0.5 * dt);
                    stage_v[j] = v[j] + kv * (0.5 * dt);
                }
            },
        );
    });

    // k2 and k3 at the stage before, each weighted 2 in the sum; the next stage is start + c dt k.
    for next_stage in [0.5, 1.0] {
        model.accumulate_forces(stage_position, stage_velocity, spin, stage_force, springs);
        *force_evaluations += 1;
        let parts = [
            &mut sum_position[..],
            &mut sum_velocity[..],
            &mut stage_position[..],
            &mut stage_velocity[..],
        ];
        threads.in_body_halves(parts, |bodies, [sum_x, sum_v, stage_x, stage_v]| {
            let (x, v, f, im) = (
                &x[bodies.clone()],
                &v[bodies.clone()],
                &stage_force[bodies.clone()],
                &im[bodies],
            );
            let m = x.len();
            let (sum_x, sum_v, stage_x, stage_v) =
                (&mut sum_x[..m], &mut sum_v[..m], &mut stage_x[..m], &mut stage_v[..m]);
            level.in_its_lanes(
                #[inline(always)]
                || {
                    for j in 0..m {
                        let (kx, kv) = (stage_v[j], f[j] * im[j]);
                        sum_x[j] += kx * 2.0;
                        sum_v[j] += kv * 2.0;
                        stage_x[j] = x[j] + kx * (next_stage * dt);
                        stage_v[j] = v[j] + kv * (next_stage * dt);
                    }
                },
            );
        });
    }

    // k4 at the last stage, then the weighted average (k1 + 2 k2 + 2 k3 + k4) / 6.
    model.accumulate_forces(stage_position, stage_velocity, spin, stage_force, springs);
    *force_evaluations += 1;
    let sixth = dt / 6.0;
    let (stage_v, f) = (&*stage_velocity, &*stage_force);
    let (sum_x, sum_v) = (&*sum_position, &*sum_velocity);
    threads.in_body_halves([x, v], |bodies, [x, v]: [&mut [DVec3]; 2]| {
        let (sum_x, sum_v, stage_v, f, im) = (
            &sum_x[bodies.clone()],
            &sum_v[bodies.clone()],
            &stage_v[bodies.clone()],
            &f[bodies.clone()],
            &im[bodies],
        );
        let m = im.len();
        let (x, v) = (&mut x[..m], &mut v[..m]);
        level.in_its_lanes(
            #[inline(always)]
            || {
                for j in 0..m {
                    let (kx, kv) = (stage_v[j], f[j] * im[j]);
                    x[j] += (sum_x[j] + kx) * sixth;
                    v[j] += (sum_v[j] + kv) * sixth;
                }
            },
        );
    });
}
