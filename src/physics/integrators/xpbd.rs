//! XPBD with small steps, what games run their cloth and nets on: Macklin, Müller and Chentanez,
//! "XPBD: position-based simulation of compliant constrained dynamics" (MIG 2016), with the
//! scheme of Macklin et al., "Small steps in physics simulation" (SCA 2019): a step of `dt` is
//! `substeps` substeps of one constraint iteration each. In each substep of `h = dt / substeps`:
//!
//! 1. every force but the springs (gravity, drag, the penalty cord contact) kicks the velocity:
//!    `v += h f / m`, and the positions move on: `x += h v` (from `x0`);
//! 2. each spring is a distance constraint `C = |xa - xb| - r` with compliance `alpha = 1 / ks`
//!    and XPBD's damping `beta = kd`, projected once, in order (Gauss-Seidel):
//!    `dlambda = -(C + gamma grad C . (x - x0)) / ((1 + gamma)(wa + wb) + alpha / h^2)`, with
//!    `gamma = alpha beta / h`, moving each end by `w grad C dlambda`. A tension-only spring is
//!    one-sided: slack (left alone) when shorter than its rest length, and it never pushes;
//! 3. the velocity is what the positions did: `v = (x - x0) / h`.
//!
//! As `h` shrinks the projection is the spring's and damper's force times `h^2 / m`, so the
//! method converges to the same motion as the force-based ones, at first order; its stiffness
//! at a finite substep is less than `ks` (the Gauss-Seidel pass leaves some of each constraint for
//! the next substep). With `ks` infinite (compliance 0) a spring is a rigid rod. The contacts run
//! after the whole step, as for every integrator.

use super::buffers::size_to_overwrite;
use super::scratch::IntegratorScratch;
use crate::physics::state::PhysicsState;

/// Substeps per step unless a scene or `--substeps` says otherwise: the fewest (a power of two)
/// with which the goal net stepped at 20 ms never rises above its starting energy (with 8, its
/// dampers' term, `kd / (ks h)` = 8 times the constraint's weight, lifts it for a moment:
/// `tests/suite/xpbd.rs::the_default_substeps_keep_the_goal_net_s_energy_down_at_20_ms_and_half_as_many_do_not`).
pub const DEFAULT_SUBSTEPS: u32 = 16;

/// The most substeps a step may be cut into.
pub const MAX_SUBSTEPS: u32 = 1000;

/// One step of `dt` in `substeps` substeps (at least 1, at most [`MAX_SUBSTEPS`]).
pub fn step(solver: &mut PhysicsState, scratch: &mut IntegratorScratch, dt: f64, substeps: u32) {
    let substeps = substeps.clamp(1, MAX_SUBSTEPS);
    let h = dt / substeps as f64;
    let PhysicsState {
        model,
        sleep,
        position,
        velocity,
        force_evaluations,
        angular_velocity,
        ..
    } = solver;
    let n = position.len();
    size_to_overwrite(&mut scratch.stage_position, n);
    size_to_overwrite(&mut scratch.stage_force, n);
    let IntegratorScratch {
        stage_position: start,
        stage_force: external,
        ..
    } = scratch;
    let im = sleep.inverse_mass(model);
    for _ in 0..substeps {
        model.accumulate_forces_but_springs(position, velocity, angular_velocity, external);
        *force_evaluations += 1;
        start[..n].copy_from_slice(&position[..n]);
        for i in 0..n {
            velocity[i] += external[i] * (im[i] * h);
            position[i] += velocity[i] * h;
        }
        if !sleep.net_asleep() {
            for spring in &model.springs {
                let (a, b) = (spring.a as usize, spring.b as usize);
                let (wa, wb) = (im[a], im[b]);
                if wa + wb == 0.0 || spring.stiffness == 0.0 {
                    continue;
                }
                let d = position[a] - position[b];
                let length = d.length();
                if length <= 1e-12 {
                    continue;
                }
                let c = length - spring.rest_length;
                if spring.tension_only && c < 0.0 {
                    continue; // slack
                }
                let normal = d / length;
                let compliance = 1.0 / (spring.stiffness * h * h);
                let gamma = spring.damping / (spring.stiffness * h);
                let closing = normal.dot((position[a] - start[a]) - (position[b] - start[b]));
                let mut delta = -(c + gamma * closing) / ((1.0 + gamma) * (wa + wb) + compliance);
                if spring.tension_only {
                    delta = delta.min(0.0); // it pulls or does nothing
                }
                position[a] += normal * (wa * delta);
                position[b] -= normal * (wb * delta);
            }
        }
        for i in 0..n {
            velocity[i] = (position[i] - start[i]) / h;
        }
    }
}
