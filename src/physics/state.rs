//! The compact arrays the hot loop runs on: body state, masses and springs by index.
//!
//! This is the "solver body" layout Avian moved to for speed: the ECS stays the source of truth,
//! `sync.rs` copies it in once per fixed tick and back out after the tick's steps, and every
//! integrator stage in between touches only these arrays, never an ECS lookup per spring.
//! It is also usable on its own, without an `App`: the benchmark's plain-array reference kernel
//! and the integrator unit tests build one directly.

use bevy::math::DVec3;
use bevy::prelude::Resource;

pub use super::model::{MassSpringModel, SpringParameters};
pub use super::springs::SpringRow;
use super::springs::first_half_len;

/// A body moving faster than this (m/s) counts as blown up, as does any non-finite value.
/// (A ball or a knot has no business near 1000 m/s.)
pub const BLOW_UP_SPEED: f64 = 1000.0;

/// The whole simulated system as plain arrays: the model, the state, and the force at the start
/// of the current step.
#[derive(Resource, Debug, Clone, Default)]
pub struct PhysicsState {
    pub model: MassSpringModel,
    pub position: Vec<DVec3>,
    pub velocity: Vec<DVec3>,
    /// Force at the start of the current step (computed in `StepSystems::Forces`).
    pub force: Vec<DVec3>,
    /// Positions at the start of the current step, kept (with `force`) where there are static
    /// shapes to rest on: static friction takes back a resting body's slide of the step.
    pub step_start_position: Vec<DVec3>,
    /// How many times the whole system's forces were evaluated, for the cost charts.
    pub force_evaluations: u64,
    /// Counts the layouts: one more every time the ECS sync lays the arrays out anew (a body or
    /// spring added, removed or edited), so that anything derived from the model (the overlay's
    /// dt_max prediction) knows when to recompute.
    pub revision: u64,
    /// Each ball's spin, rad/s (world frame): constant between contacts (no torque acts on a
    /// ball in flight), changed by the contacts' friction.
    pub angular_velocity: Vec<DVec3>,
    /// Each ball's orientation, turned by its spin every step.
    pub orientation: Vec<bevy::math::DQuat>,
    /// What each ball touched since the ECS last collected it (bits of `contacts::Touches`).
    pub ball_touches: Vec<u8>,
    /// The impacts of each ball since the ECS last collected them: the normal impulse (N s)
    /// summed over the contacts that approached faster than resting, by what was struck
    /// (indexed by `contacts::Struck`).
    pub ball_impacts: Vec<[f64; super::contacts::obstacles::Struck::COUNT]>,
    /// Which islands of bodies sleep (see `sleep.rs`).
    pub sleep: super::islands::SleepState,
}

impl PhysicsState {
    /// An empty system with the given gravity.
    pub fn new(gravity: DVec3) -> Self {
        Self {
            model: MassSpringModel {
                gravity,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    /// Adds a particle and returns its index. Particles must all be added before any ball.
    pub fn add_particle(&mut self, position: DVec3, velocity: DVec3, mass: f64, pinned: bool) -> usize {
        assert_eq!(
            self.model.ball_radius.len(),
            0,
            "particles come before balls in the solver arrays"
        );
        self.model.particle_count += 1;
        self.push_body(position, if pinned { DVec3::ZERO } else { velocity }, mass, pinned)
    }

    /// Adds a ball (a thin shell, not spinning) and returns its index.
    pub fn add_ball(&mut self, position: DVec3, velocity: DVec3, mass: f64, radius: f64) -> usize {
        self.model.ball_radius.push(radius);
        self.model
            .ball_inverse_inertia
            .push(1.0 / super::components::shell_inertia(mass, radius));
        self.angular_velocity.push(DVec3::ZERO);
        self.orientation.push(bevy::math::DQuat::IDENTITY);
        self.push_body(position, velocity, mass, false)
    }

    /// Turns every ball's orientation by its spin over `dt`: exactly, since the spin is constant
    /// during a step (`q <- exp(w dt) q`), then renormalized.
    pub fn turn_balls(&mut self, dt: f64) {
        for (q, w) in self.orientation.iter_mut().zip(&self.angular_velocity) {
            if *w != DVec3::ZERO {
                *q = (bevy::math::DQuat::from_scaled_axis(*w * dt) * *q).normalize();
            }
        }
    }

    fn push_body(&mut self, position: DVec3, velocity: DVec3, mass: f64, pinned: bool) -> usize {
        self.position.push(position);
        self.velocity.push(velocity);
        self.force.push(DVec3::ZERO);
        self.model.mass.push(mass);
        self.model.inverse_mass.push(if pinned { 0.0 } else { 1.0 / mass });
        self.model.drag.push(0.0);
        self.position.len() - 1
    }

    /// Adds a spring between bodies `a` and `b`.
    pub fn add_spring(&mut self, a: usize, b: usize, spring: SpringParameters) {
        assert!(
            a < self.body_count() && b < self.body_count() && a != b,
            "spring {a}-{b} needs two distinct bodies"
        );
        if spring.cord {
            self.model.cords.push(self.model.springs.len() as u32);
        }
        self.model.springs.rows_mut().push(SpringRow {
            a: a as u32,
            b: b as u32,
            rest_length: spring.rest_length,
            stiffness: spring.stiffness,
            damping: spring.damping,
            tension_only: spring.tension_only,
        });
    }

    pub fn body_count(&self) -> usize {
        self.position.len()
    }

    /// Reorders the springs for the scatter of the springs left out of runs
    /// ([`super::springs::layout::schedule`]), each
    /// of the two halves of a split system on its own so that the halves hold the same springs:
    /// the forces, and every result, stay the same bit for bit. Returns the order, `order[k]`
    /// being the spring that is now `k`-th.
    pub fn schedule_springs(&mut self) -> Vec<usize> {
        let ends: Vec<(u32, u32)> = self.model.springs.iter().map(|s| (s.a, s.b)).collect();
        let bodies = self.body_count();
        let half = first_half_len(ends.len());
        let mut order = super::springs::layout::schedule(&ends[..half], bodies);
        order.extend(
            super::springs::layout::schedule(&ends[half..], bodies)
                .into_iter()
                .map(|j| j + half),
        );
        self.permute_springs(&order);
        order
    }

    /// This system with its springs in the order they were laid out in, before the schedule:
    /// sorted by their ends, each half of a split system on its own (the same forces, bit for
    /// bit, as the scheduled springs').
    pub fn with_springs_as_laid_out(&self) -> PhysicsState {
        let mut laid_out = self.clone();
        let springs = &self.model.springs;
        let half = first_half_len(springs.len());
        let mut order: Vec<usize> = (0..springs.len()).collect();
        order[..half].sort_by_key(|&j| (springs[j].a, springs[j].b));
        order[half..].sort_by_key(|&j| (springs[j].a, springs[j].b));
        laid_out.permute_springs(&order);
        laid_out
    }

    /// Puts the springs in the order `order` (`order[k]` goes `k`-th), the cords following them
    /// (the list of cords keeps its own order).
    pub fn permute_springs(&mut self, order: &[usize]) {
        assert_eq!(order.len(), self.model.springs.len(), "an order of every spring");
        let old = std::mem::take(&mut self.model.springs);
        self.model.springs = order.iter().map(|&j| old[j]).collect();
        let mut now_at = vec![0u32; order.len()];
        for (k, &j) in order.iter().enumerate() {
            now_at[j] = k as u32;
        }
        for cord in &mut self.model.cords {
            *cord = now_at[*cord as usize];
        }
    }

    /// The longest any spring is now, over its rest length.
    pub fn longest_spring_stretch(&self) -> f64 {
        self.model
            .springs
            .iter()
            .map(|row| self.position[row.a as usize].distance(self.position[row.b as usize]) / row.rest_length)
            .fold(0.0, f64::max)
    }

    /// The height of the lowest particle (a net's lowest knot), m; infinite with none.
    pub fn lowest_particle_height(&self) -> f64 {
        self.position[..self.model.particle_count]
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min)
    }

    /// Total linear momentum of the free bodies.
    pub fn momentum(&self) -> DVec3 {
        (0..self.body_count())
            .filter(|&i| !self.model.is_pinned(i))
            .map(|i| self.velocity[i] * self.model.mass[i])
            .sum()
    }

    /// True when any position or velocity is non-finite, or any body moves faster than
    /// [`BLOW_UP_SPEED`] (see [`Motion`]).
    pub fn is_blown_up(&self) -> bool {
        !self.motion().in_bounds
    }

    /// One pass over the state: whether it is in bounds, and how fast its fastest knot goes
    /// (what sizes the next step's substeps with the balls' own speeds, [`super::substeps_for_speed`]).
    /// The ECS pipeline asks after every (sub)step, so it reads the state as flat runs of
    /// coordinates in branch-free folds, compiled for the vector level in use, if any
    /// (`SpringKernel::in_its_lanes`; the same answer either way): every coordinate finite, and
    /// no body faster than [`BLOW_UP_SPEED`].
    pub fn motion(&self) -> Motion {
        let (knots, balls) = self.velocity.split_at(self.model.particle_count);
        debug_assert_eq!(balls.len(), self.model.ball_radius.len(), "every body a knot or a ball");
        let (finite, fastest_knot_sq) = self.model.spring_kernel.in_its_lanes(
            #[inline(always)]
            || state_pass(&self.position, knots),
        );
        let limit_sq = BLOW_UP_SPEED * BLOW_UP_SPEED;
        // A ball's NaN fails its compare, so this checks the balls' velocities are finite too.
        let balls_slow = balls.iter().fold(true, |all, v| all & (v.length_squared() <= limit_sq));
        Motion {
            in_bounds: finite & (fastest_knot_sq <= limit_sq) & balls_slow,
            fastest_knot_sq,
        }
    }
}

/// The coordinates of `vectors`, x, y and z of each in turn.
#[inline(always)]
pub(crate) fn coordinates(vectors: &[DVec3]) -> &[f64] {
    bytemuck::cast_slice(vectors)
}

/// [`coordinates`], to write.
#[inline(always)]
pub(crate) fn coordinates_mut(vectors: &mut [DVec3]) -> &mut [f64] {
    bytemuck::cast_slice_mut(vectors)
}

/// Whether every position and every knot's squared speed is finite, and the knots' largest
/// squared speed (the [`PhysicsState::motion`] pass), run through `SpringKernel::in_its_lanes`. A
/// velocity with a NaN or an infinity has a squared speed that is no finite number, so the knots'
/// velocities need no pass of their own; one finite but too large to square (past 1e154 m/s) is
/// past [`BLOW_UP_SPEED`] too, so the state is out of bounds either way.
#[inline(always)]
fn state_pass(position: &[DVec3], knots: &[DVec3]) -> (bool, f64) {
    let (fastest, speeds_finite) = fastest_speed_sq(knots);
    (all_finite(position) & speeds_finite, fastest)
}

/// Whether every coordinate is finite: sixteen running sums of each times zero, which stay zero
/// unless a NaN or an infinity joins them (sixteen, so that the adds fill the lanes instead of
/// each waiting on the one before).
#[inline(always)]
fn all_finite(vectors: &[DVec3]) -> bool {
    let mut zero = [0.0f64; 16];
    let sixteen = coordinates(vectors).chunks_exact(16);
    let rest = sixteen.remainder();
    for chunk in sixteen {
        for k in 0..16 {
            zero[k] += chunk[k] * 0.0;
        }
    }
    for (sum, x) in zero.iter_mut().zip(rest) {
        *sum += x * 0.0;
    }
    zero.iter().sum::<f64>() == 0.0
}

/// The largest squared speed of `velocities`, four at a time in four running maxima so that the
/// compares and selects fill vector lanes, and whether every squared speed is finite (four
/// running sums of each times zero, as in [`all_finite`]). Each squared speed is
/// `(x x + y y) + z z`, as `DVec3::length_squared`; the select, like `f64::max`, never takes a
/// NaN for the maximum (the finite sums catch it), so a NaN hides no other speed.
#[inline(always)]
fn fastest_speed_sq(velocities: &[DVec3]) -> (f64, bool) {
    let (mut fastest, mut zero) = ([0.0f64; 4], [0.0f64; 4]);
    let four_at_a_time = coordinates(velocities).chunks_exact(12);
    let rest = four_at_a_time.remainder();
    for four in four_at_a_time {
        for l in 0..4 {
            take_speed(&mut fastest[l], &mut zero[l], &four[3 * l..3 * l + 3]);
        }
    }
    for (l, v) in rest.chunks_exact(3).enumerate() {
        take_speed(&mut fastest[l], &mut zero[l], v);
    }
    let finite = zero.iter().sum::<f64>() == 0.0;
    (fastest.into_iter().fold(0.0f64, f64::max), finite)
}

/// One velocity `v` (three coordinates) into a running maximum and a running finite check of
/// [`fastest_speed_sq`].
#[inline(always)]
fn take_speed(fastest: &mut f64, zero: &mut f64, v: &[f64]) {
    let speed_sq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    *fastest = if speed_sq > *fastest { speed_sq } else { *fastest };
    *zero += speed_sq * 0.0;
}

/// What one pass over a state says ([`PhysicsState::motion`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// False when any position or velocity is non-finite, or any body moves faster than
    /// [`BLOW_UP_SPEED`].
    pub in_bounds: bool,
    /// The fastest knot's speed, squared (m^2/s^2); NaN speeds left out.
    pub fastest_knot_sq: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::springs::SpringKernel;

    /// The state pass says what its plain definition says (every coordinate finite, no body past
    /// `BLOW_UP_SPEED`, the knots' largest `length_squared`) with every kernel this CPU has, for
    /// nets of every length against the passes' chunks of 16 coordinates and 4 knots, with a
    /// NaN, an infinity or a speed past the limit on each body in turn.
    #[test]
    fn the_state_pass_is_its_plain_definition_in_every_lane() {
        let reference = |solver: &PhysicsState| {
            let finite = solver.position.iter().chain(&solver.velocity).all(|v| v.is_finite());
            let (knots, balls) = solver.velocity.split_at(solver.model.particle_count);
            let fastest = knots.iter().map(|v| v.length_squared()).fold(0.0f64, f64::max);
            let limit = BLOW_UP_SPEED * BLOW_UP_SPEED;
            let slow = fastest <= limit && balls.iter().all(|v| v.length_squared() <= limit);
            (finite && slow, fastest)
        };
        let mut checked = 0;
        let kernels = SpringKernel::available();
        eprintln!("spring kernels on this CPU: {kernels:?}");
        for knots in [0, 1, 2, 3, 4, 5, 6, 7, 15, 16, 17, 31, 33] {
            let mut solver = PhysicsState::new(DVec3::ZERO);
            for i in 0..knots {
                let x = DVec3::new(i as f64 * 0.3, 1.0 - i as f64, 0.5);
                let v = DVec3::new((i % 5) as f64 - 2.0, (i * 7 % 11) as f64, -(i as f64) * 1.5);
                solver.add_particle(x, v, 0.1, false);
            }
            solver.add_ball(DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.0, -4.0, 1.0), 0.6, 0.12);
            let bodies = solver.body_count();
            let mut states = vec![solver.clone()];
            for body in 0..bodies {
                for coordinate in 0..3 {
                    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let (mut x, mut v) = (solver.clone(), solver.clone());
                        x.position[body][coordinate] = bad;
                        v.velocity[body][coordinate] = bad;
                        states.extend([x, v]);
                    }
                }
                let mut fast = solver.clone();
                fast.velocity[body] = DVec3::new(0.0, BLOW_UP_SPEED * 1.01, 0.0);
                let mut fastest_but_in_bounds = solver.clone();
                fastest_but_in_bounds.velocity[body] = DVec3::new(0.0, 0.0, -BLOW_UP_SPEED);
                // Finite, but its squared speed is infinite.
                let mut overflowing = solver.clone();
                overflowing.velocity[body] = DVec3::new(1e200, 0.0, 0.0);
                states.extend([fast, fastest_but_in_bounds, overflowing]);
            }
            for state in &mut states {
                let expected = reference(state);
                for &kernel in &kernels {
                    state.model.spring_kernel = kernel;
                    let motion = state.motion();
                    assert_eq!(
                        (motion.in_bounds, motion.fastest_knot_sq.to_bits()),
                        (expected.0, expected.1.to_bits()),
                        "{knots} knots, kernel {}",
                        kernel.name()
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked} states checked");
    }

    #[test]
    fn a_state_is_blown_up_by_any_non_finite_value_or_a_body_too_fast() {
        let mut solver = PhysicsState::new(DVec3::ZERO);
        for i in 0..5 {
            solver.add_particle(
                DVec3::new(i as f64, 3.0, -2.0),
                DVec3::new(0.0, -900.0, 0.0),
                0.1,
                false,
            );
        }
        assert!(!solver.is_blown_up(), "900 m/s and finite positions are not blown up");
        let bad_values = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        for (k, bad) in bad_values.into_iter().enumerate() {
            let mut position = solver.clone();
            position.position[k + 1].z = bad;
            assert!(position.is_blown_up(), "a position of {bad}");
            let mut velocity = solver.clone();
            velocity.velocity[k + 1].x = bad;
            assert!(velocity.is_blown_up(), "a velocity of {bad}");
        }
        let mut fast = solver.clone();
        fast.velocity[4] = DVec3::new(600.0, 0.0, -900.0);
        assert!(fast.is_blown_up(), "1082 m/s is over the limit");
    }
}
