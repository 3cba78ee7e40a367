//! The compact arrays the hot loop runs on: body state, masses and springs by index.
//!
//! This is the "solver body" layout Avian moved to for speed: the ECS stays the source of truth,
//! `sync.rs` copies it in once per fixed tick and back out after the tick's steps, and every
//! integrator stage in between touches only these arrays, never an ECS lookup per spring.
//! It is also usable on its own, without an `App`: the benchmark's plain-array reference kernel
//! and the integrator unit tests build one directly.

use bevy::math::DVec3;
use bevy::prelude::Resource;

use super::contacts::CordContact;
use super::contacts::penalty::{for_each_cord_contact, penalty_potential_energy};
use super::forces::{gravity_force, is_slack, spring_damper_coefficient_from, spring_potential_energy};
use super::springs::{SpringKernel, SpringScratch, Springs, Threads, first_half_len};

/// A body moving faster than this (m/s) counts as blown up, as does any non-finite value.
/// (A ball or a knot has no business near 1000 m/s.)
pub const BLOW_UP_SPEED: f64 = 1000.0;

/// One spring between bodies `a` and `b` (indices into the body arrays).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringRow {
    pub a: u32,
    pub b: u32,
    pub rest_length: f64,
    pub stiffness: f64,
    pub damping: f64,
    /// Tension-only: it pulls when stretched and goes slack (no force at all) when shorter than
    /// its rest length; its tension (spring plus damper) never goes below zero.
    pub tension_only: bool,
}

impl SpringRow {
    /// A tension-only spring shorter than its rest length pushes nothing: it is slack.
    #[inline(always)]
    pub fn is_slack(&self, d: DVec3) -> bool {
        is_slack(self.tension_only, d.length_squared(), self.rest_length)
    }

    /// A tension-only spring that exerts no force at separation `d` and relative velocity `w`
    /// (`va - vb`): shorter than its rest length, or with a tension `ks (l - r) + kd (w . d) / l`
    /// below zero (its ends close faster than it can follow). What implicit Euler and the
    /// stability prediction leave out of their linearizations. One at its rest length or longer
    /// whose ends do not close is taut, whatever the round-off in its length: it pulls as soon as
    /// it is stretched.
    pub fn exerts_nothing(&self, d: DVec3, w: DVec3) -> bool {
        if !self.tension_only {
            return false;
        }
        let (length_sq, w_dot_d) = (d.length_squared(), w.dot(d));
        let damper_wins = w_dot_d < 0.0
            && spring_damper_coefficient_from(length_sq, w_dot_d, self.rest_length, self.stiffness, self.damping) > 0.0;
        is_slack(true, length_sq, self.rest_length) || damper_wins
    }
}

/// The parameters of a spring being added to a solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringParameters {
    pub rest_length: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub tension_only: bool,
    /// A cord of a net (a structural spring): balls collide with it.
    pub cord: bool,
}

impl SpringParameters {
    /// A plain two-way spring that balls do not collide with.
    pub fn new(rest_length: f64, stiffness: f64, damping: f64) -> Self {
        Self {
            rest_length,
            stiffness,
            damping,
            tension_only: false,
            cord: false,
        }
    }
}

/// Everything about the system that a step does not change: masses, springs, gravity, the
/// shapes and the contacts. In the app, `gravity`, `contacts` and `force_threads` come from the
/// `PhysicsSettings` and `ContactSettings` resources, where they live (`sync::copy_settings_in`
/// hands them over when they change); the model holds them so that it is a whole system on its
/// own, which the lab steps without an app.
#[derive(Debug, Clone, Default)]
pub struct MassSpringModel {
    pub mass: Vec<f64>,
    /// 1 / mass for free bodies, 0 for pinned ones: a pinned body never accelerates.
    pub inverse_mass: Vec<f64>,
    /// Linear drag of each body, N s/m: a force `-drag v` (air on a net's cords, and the
    /// friction in its knots). Zero for most bodies.
    pub drag: Vec<f64>,
    /// The springs, read as rows (`Vec<SpringRow>`); their layout for the kernels rides along.
    pub springs: Springs,
    pub gravity: DVec3,
    /// Bodies `[0, particle_count)` are net particles, the rest are balls.
    pub particle_count: usize,
    /// Radius of each ball: ball `b` is body `ball_body(b)`.
    pub ball_radius: Vec<f64>,
    /// 1 / moment of inertia of each ball, 1/(kg m^2).
    pub ball_inverse_inertia: Vec<f64>,
    /// The springs balls collide with (indices into `springs`): the structural ones, the net's
    /// real cords. Shear and bending springs are modelling devices, not string.
    pub cords: Vec<u32>,
    /// The static shapes (floor, rim, backboard, pole).
    pub obstacles: Vec<crate::physics::contacts::StaticObstacle>,
    pub contacts: crate::physics::contacts::ContactSettings,
    /// The net sleeps (see `sleep.rs`): its springs are skipped.
    pub skip_springs: bool,
    /// Threads for a large system's springs (`springs::TWO_THREADS_FROM`): 2 runs its two halves
    /// side by side, anything else one after the other. The result is the same bit for bit.
    pub force_threads: u32,
    /// Which CPU level the spring loops run at (`PhysicsSettings::spring_kernel`); every level
    /// gives the same forces bit for bit.
    pub spring_kernel: SpringKernel,
    /// Drag and lift on the balls, where the scene has air (`PhysicsSettings::air`).
    pub air: Option<super::air::Air>,
}

impl MassSpringModel {
    pub fn body_count(&self) -> usize {
        self.mass.len()
    }

    /// The body index of ball `b` (balls come after the particles).
    #[inline]
    pub fn ball_body(&self, b: usize) -> usize {
        self.particle_count + b
    }

    /// Which ball body `body` is, or `None` for a particle.
    #[inline]
    pub fn ball_of(&self, body: usize) -> Option<usize> {
        body.checked_sub(self.particle_count)
    }

    /// The threads a large system's springs and RK4's stage updates may use.
    pub fn threads(&self) -> Threads {
        Threads::for_system(self.force_threads, self.springs.len())
    }

    pub fn is_pinned(&self, body: usize) -> bool {
        self.inverse_mass[body] == 0.0
    }

    /// Total force on every body at state `(x, v)` with the balls spinning at `spin` (one per
    /// ball): gravity and drag, the air on the balls, then every spring and its damper, equal and
    /// opposite on the two ends. Pinned bodies get their force too (it is shown), but their zero
    /// inverse mass keeps them still.
    pub fn accumulate_forces(
        &self,
        x: &[DVec3],
        v: &[DVec3],
        spin: &[DVec3],
        f: &mut [DVec3],
        scratch: &mut SpringScratch,
    ) {
        let others = |f: &mut [DVec3]| self.accumulate_forces_but_springs(x, v, spin, f);
        if self.skip_springs {
            others(f);
        } else {
            self.springs
                .add_forces(self.spring_kernel, self.threads(), (x, v), (f, others), scratch);
        }
    }

    /// Every force at state `(x, v)` (the balls spinning at `spin`) but the springs': gravity,
    /// drag, the air on the balls and the penalty cord contact (what XPBD applies as forces; its
    /// springs are constraints).
    pub fn accumulate_forces_but_springs(&self, x: &[DVec3], v: &[DVec3], spin: &[DVec3], f: &mut [DVec3]) {
        self.spring_kernel.in_its_lanes(
            #[inline(always)]
            || {
                for (((f, mass), v), drag) in f.iter_mut().zip(&self.mass).zip(v).zip(&self.drag) {
                    *f = gravity_force(*mass, self.gravity) - *v * *drag;
                }
            },
        );
        if let Some(air) = &self.air {
            assert!(spin.len() >= self.ball_radius.len(), "one spin per ball");
            for (b, radius) in self.ball_radius.iter().enumerate() {
                let i = self.ball_body(b);
                f[i] += air.force(*radius, v[i], spin[b]);
            }
        }
        super::contacts::penalty::add_cord_penalty_forces(self, x, f);
    }

    /// Energy of state `(x, v)`. Gravity's potential is `-m g . x` (zero at the origin).
    pub fn energy(&self, x: &[DVec3], v: &[DVec3]) -> Energy {
        let mut energy = Energy::default();
        for i in 0..self.body_count() {
            if !self.is_pinned(i) {
                energy.kinetic += 0.5 * self.mass[i] * v[i].length_squared();
            }
            energy.gravity -= self.mass[i] * self.gravity.dot(x[i]);
        }
        for spring in &self.springs {
            let (a, b) = (spring.a as usize, spring.b as usize);
            if !spring.is_slack(x[a] - x[b]) {
                energy.spring += spring_potential_energy(x[a], x[b], spring.rest_length, spring.stiffness);
            }
        }
        if let CordContact::Penalty { stiffness, samples } = self.contacts.cord_contact {
            for_each_cord_contact(self, x, samples, |touch| {
                energy.contact += penalty_potential_energy(touch.depth, stiffness);
            });
        }
        energy.total = energy.kinetic + energy.gravity + energy.spring + energy.contact;
        energy
    }
}

/// Kinetic, gravitational, spring and contact energy in joules, and their sum. The contact
/// energy is the penalty cord contact's (`CordContact::Penalty`); the impulse contacts store none.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Energy {
    pub kinetic: f64,
    pub gravity: f64,
    pub spring: f64,
    pub contact: f64,
    pub total: f64,
}

/// The whole simulated system as plain arrays: the model, the state, and the force at the start
/// of the current step.
#[derive(Resource, Debug, Clone, Default)]
pub struct Solver {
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
    pub ball_impacts: Vec<[f64; super::contacts::Struck::COUNT]>,
    /// Which islands of bodies sleep (see `sleep.rs`).
    pub sleep: super::sleep::SleepState,
}

impl Solver {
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

    /// Evaluates the forces at the current state into `force` (the first stage of every method).
    pub fn compute_forces(&mut self, scratch: &mut SpringScratch) {
        if self.sleep.everything_asleep() {
            return;
        }
        self.model.accumulate_forces(
            &self.position,
            &self.velocity,
            &self.angular_velocity,
            &mut self.force,
            scratch,
        );
        self.force_evaluations += 1;
        if !self.model.obstacles.is_empty() {
            self.step_start_position.clone_from(&self.position);
        }
    }

    pub fn energy(&self) -> Energy {
        self.model.energy(&self.position, &self.velocity)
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
    /// coordinates in branch-free folds, compiled for AVX2 wherever a vector kernel is in use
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
fn coordinates(vectors: &[DVec3]) -> &[f64] {
    const { assert!(std::mem::size_of::<DVec3>() == 3 * std::mem::size_of::<f64>()) };
    // SAFETY: `DVec3` is `#[repr(C)]` with three `f64` fields and no padding (asserted above), so
    // a slice of them is `3 * len` contiguous, aligned `f64`s, borrowed for as long.
    unsafe { std::slice::from_raw_parts(vectors.as_ptr().cast::<f64>(), vectors.len() * 3) }
}

/// Whether every position and every knot's squared speed is finite, and the knots' largest
/// squared speed (the [`Solver::motion`] pass), run through `SpringKernel::in_its_lanes`. A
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

/// What one pass over a state says ([`Solver::motion`]).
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

    /// The state pass says what its plain definition says (every coordinate finite, no body past
    /// `BLOW_UP_SPEED`, the knots' largest `length_squared`) with every kernel this CPU has, for
    /// nets of every length against the passes' chunks of 16 coordinates and 4 knots, with a
    /// NaN, an infinity or a speed past the limit on each body in turn.
    #[test]
    fn the_state_pass_is_its_plain_definition_in_every_lane() {
        let reference = |solver: &Solver| {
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
            let mut solver = Solver::new(DVec3::ZERO);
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
        let mut solver = Solver::new(DVec3::ZERO);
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
