//! The classic 4-stage Runge-Kutta over the whole coupled state (every position and velocity at
//! once), each stage re-evaluating every spring and damper, as in the seed.
//!
//! With `k = (v, f(x, v) / m)` at a state, `k1` at the start, `k2` at `start + dt/2 k1`, `k3` at
//! `start + dt/2 k2`, `k4` at `start + dt k3`, the step ends at `start + dt/6 (k1 + 2 k2 + 2 k3 + k4)`.
//! Each stage's update is a pass over the bodies' coordinates (x, y and z of each in turn, each
//! body's inverse mass beside each of its three), in two halves side by side on a large system
//! (`Threads::in_body_halves`: each body's update is its own, so the result is the same). A
//! coordinate's update is the same IEEE operations as its vector's, so that the passes vectorize
//! at any width and give the same bits.

use bevy::math::DVec3;

use super::buffers::size_to_overwrite;
use super::scratch::IntegratorScratch;
use crate::physics::state::{PhysicsState, coordinates, coordinates_mut};

pub fn step(solver: &mut PhysicsState, scratch: &mut IntegratorScratch, dt: f64) {
    let PhysicsState {
        model,
        sleep,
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
        inverse_mass_xyz,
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
        size_to_overwrite(buffer, n);
    }
    let (threads, level) = (model.threads(), model.spring_kernel);
    size_to_overwrite(inverse_mass_xyz, 3 * n);
    for (xyz, im) in inverse_mass_xyz
        .chunks_exact_mut(3)
        .zip(&sleep.inverse_mass(model)[..n])
    {
        xyz.fill(*im);
    }
    let im = &inverse_mass_xyz[..];
    let (x, v) = (&mut position[..n], &mut velocity[..n]);
    let xyz = |bodies: std::ops::Range<usize>| 3 * bodies.start..3 * bodies.end;

    // k1 from the force at the start; it starts the sum, and the second stage is start + dt/2 k1.
    let parts = [
        &mut sum_position[..],
        &mut sum_velocity[..],
        &mut stage_position[..],
        &mut stage_velocity[..],
    ];
    threads.in_body_halves(parts, |bodies, [sum_x, sum_v, stage_x, stage_v]| {
        let start = (
            coordinates(&x[bodies.clone()]),
            coordinates(&v[bodies.clone()]),
            coordinates(&force[bodies.clone()]),
            &im[xyz(bodies)],
        );
        let stages = [sum_x, sum_v, stage_x, stage_v].map(coordinates_mut);
        level.in_its_lanes(
            #[inline(always)]
            || start_the_sum(start, stages, dt),
        );
    });

    // k2 and k3 at the stage before, each weighted 2 in the sum; the next stage is start + c dt k.
    for next_stage in [0.5, 1.0] {
        sleep.accumulate_forces(model, (stage_position, stage_velocity, spin), stage_force, springs);
        *force_evaluations += 1;
        let parts = [
            &mut sum_position[..],
            &mut sum_velocity[..],
            &mut stage_position[..],
            &mut stage_velocity[..],
        ];
        threads.in_body_halves(parts, |bodies, [sum_x, sum_v, stage_x, stage_v]| {
            let start = (
                coordinates(&x[bodies.clone()]),
                coordinates(&v[bodies.clone()]),
                coordinates(&stage_force[bodies.clone()]),
                &im[xyz(bodies)],
            );
            let stages = [sum_x, sum_v, stage_x, stage_v].map(coordinates_mut);
            level.in_its_lanes(
                #[inline(always)]
                || add_a_middle_stage(start, stages, next_stage * dt),
            );
        });
    }

    // k4 at the last stage, then the weighted average (k1 + 2 k2 + 2 k3 + k4) / 6.
    sleep.accumulate_forces(model, (stage_position, stage_velocity, spin), stage_force, springs);
    *force_evaluations += 1;
    let (stage_v, f, sum_x, sum_v) = (&*stage_velocity, &*stage_force, &*sum_position, &*sum_velocity);
    threads.in_body_halves([x, v], |bodies, [x, v]: [&mut [DVec3]; 2]| {
        let sums = (coordinates(&sum_x[bodies.clone()]), coordinates(&sum_v[bodies.clone()]));
        let last = (
            coordinates(&stage_v[bodies.clone()]),
            coordinates(&f[bodies.clone()]),
            &im[xyz(bodies)],
        );
        level.in_its_lanes(
            #[inline(always)]
            || finish(sums, last, [x, v].map(coordinates_mut), dt / 6.0),
        );
    });
}

/// A stage's reads for a range of bodies, as coordinates: the start's positions and velocities,
/// the stage's forces and the inverse masses (each body's once for each of its coordinates).
type StageInputs<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a [f64]);

/// `k1 = (v, f / m)` into the sums, and the second stage at `start + h k1`, `h = dt / 2`.
#[inline(always)]
fn start_the_sum((x, v, f, im): StageInputs, [sum_x, sum_v, stage_x, stage_v]: [&mut [f64]; 4], dt: f64) {
    let m = x.len();
    let (v, f, im) = (&v[..m], &f[..m], &im[..m]);
    let (sum_x, sum_v, stage_x, stage_v) = (&mut sum_x[..m], &mut sum_v[..m], &mut stage_x[..m], &mut stage_v[..m]);
    for j in 0..m {
        let (kx, kv) = (v[j], f[j] * im[j]);
        sum_x[j] = kx;
        sum_v[j] = kv;
        stage_x[j] = x[j] + kx * (0.5 * dt);
        stage_v[j] = v[j] + kv * (0.5 * dt);
    }
}

/// `k = (stage v, f / m)` at the stage in `stage_x` and `stage_v`, added twice to the sums, and
/// the next stage at `start + h k` over it.
#[inline(always)]
fn add_a_middle_stage((x, v, f, im): StageInputs, [sum_x, sum_v, stage_x, stage_v]: [&mut [f64]; 4], h: f64) {
    let m = x.len();
    let (v, f, im) = (&v[..m], &f[..m], &im[..m]);
    let (sum_x, sum_v, stage_x, stage_v) = (&mut sum_x[..m], &mut sum_v[..m], &mut stage_x[..m], &mut stage_v[..m]);
    for j in 0..m {
        let (kx, kv) = (stage_v[j], f[j] * im[j]);
        sum_x[j] += kx * 2.0;
        sum_v[j] += kv * 2.0;
        stage_x[j] = x[j] + kx * h;
        stage_v[j] = v[j] + kv * h;
    }
}

/// `k4` at the last stage, and the step's end: `start + (sum + k4) dt / 6`.
#[inline(always)]
fn finish(
    (sum_x, sum_v): (&[f64], &[f64]),
    (stage_v, f, im): (&[f64], &[f64], &[f64]),
    [x, v]: [&mut [f64]; 2],
    sixth: f64,
) {
    let m = im.len();
    let (sum_x, sum_v, stage_v, f) = (&sum_x[..m], &sum_v[..m], &stage_v[..m], &f[..m]);
    let (x, v) = (&mut x[..m], &mut v[..m]);
    for j in 0..m {
        let (kx, kv) = (stage_v[j], f[j] * im[j]);
        x[j] += (sum_x[j] + kx) * sixth;
        v[j] += (sum_v[j] + kv) * sixth;
    }
}
