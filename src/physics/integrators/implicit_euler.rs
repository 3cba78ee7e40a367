//! Implicit (backward) Euler, linearized once per step and solved with preconditioned conjugate
//! gradient on the spring Jacobians (Baraff & Witkin, "Large steps in cloth simulation", 1998).
//!
//! It is *linearly* implicit: one Newton step per step, not a converged backward Euler. Backward
//! Euler asks for `v1 = v0 + dt M^-1 f(x0 + dt v1, v1)`. One Newton step from `(x0, v0)` gives
//! the linear system for the velocity change `dv`:
//!
//! ```text
//! (M - dt df/dv - dt^2 df/dx) dv = dt (f0 + dt df/dx v0),   then v1 = v0 + dv, x1 = x0 + dt v1.
//! ```
//!
//! Per spring, `-df/dx` is `ks u u^T + ks max(0, 1 - r/l) (I - u u^T)` (the compressed geometric
//! term clamped, as Baraff & Witkin do, so the matrix stays symmetric positive definite) and
//! `-df/dv` is `kd u u^T`, plus each body's linear drag on the diagonal. What the linearization
//! leaves out: the damper's dependence on position (through `u` and `l`), as is usual, and every
//! tension-only spring that exerts nothing at the start of the step (slack, or closing faster than
//! it can follow: `SpringRow::exerts_nothing`), so one that pulls taut during a large step is felt
//! only from the next one. Any bounded Jacobian keeps the method first order; that it stays
//! bounded is shown where it matters, on the game's tension-only net with a ball through it at 16
//! and 20 ms (`tests/suite/stability.rs`). A
//! penalty contact (`contacts::penalty`, the smooth hoop's) is linearized the same way: a spring
//! of stiffness `3 k depth^2` along the push, between the ball and its point on the cord (shared
//! by the cord's knots as `(1 - s, s)`), its transverse term left out as a compressed spring's is. The
//! matrix is never assembled: CG applies it spring by spring. Pinned bodies are filtered out of
//! the solve (their rows are held at zero), and a block-Jacobi preconditioner takes each body's
//! 3 x 3 block of the system (`Preconditioner`; the diagonal alone is the other choice). CG
//! starts from the last step's `dv` (consecutive steps change little) and stops at 1% of the
//! step's own error or at a residual [`CG_RELATIVE_TOLERANCE`] of the right-hand side's,
//! whichever comes first ([`CgStop`]); a step that reaches
//! [`CG_MAX_ITERATIONS`] short of it is counted (`ImplicitScratch::capped_steps`, and
//! `PhysicsClock::implicit_capped_steps`, which counts the attempts of steps the blow-up recovery
//! rolled back too).

use bevy::math::{DMat3, DVec3};

use super::buffers::reset_to_default;
use crate::physics::contacts::CordContact;
use crate::physics::contacts::penalty::{for_each_cord_contact, penalty_stiffness};
use crate::physics::forces::hooke_jacobian;
use crate::physics::state::PhysicsState;

/// CG stops when the residual is this small relative to the right-hand side, if the step-error
/// stop ([`CgStop::StepError`]) has not stopped it first. The step itself is first order, off by
/// about `dt^2 |a'|` a step, far more than this; what bound the tolerance before the step-error
/// stop was momentum: the spring blocks sum to zero, so the residual's sum is the step's momentum
/// error. At 1e-6 the goal net, free and shaken, drifted by 2.2e-9 of its momentum's scale in 400
/// steps, over the 1e-9 that `tests/suite/momentum_and_determinism.rs` holds every method to;
/// 1e-8 keeps within it (and the step-error stop gives that momentum back).
pub const CG_RELATIVE_TOLERANCE: f64 = 1e-8;
/// CG gives up after this many iterations (the result is still the best iterate so far).
pub const CG_MAX_ITERATIONS: usize = 1000;

/// With [`CgStop::StepError`], CG stops once the error it leaves in the step's velocity change is
/// about this fraction of the step's own error.
pub const STEP_ERROR_FRACTION: f64 = 0.01;

/// When conjugate gradient has converged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CgStop {
    /// At [`STEP_ERROR_FRACTION`] of the step's own error, or at [`CG_RELATIVE_TOLERANCE`] of the
    /// right-hand side if that comes first. Backward Euler's error in a step's velocity change is
    /// about half the change of that change from step to step, `(dv_n - dv_n-1) / 2`; the
    /// estimate takes the last two steps' (so it needs two solved steps at this dt and layout,
    /// the right-hand side's tolerance serving until then). The error CG leaves is measured in
    /// the preconditioned residual's norm, `r . P^-1 r` (an energy, J), against the estimate's
    /// `sum m |(dv_n-1 - dv_n-2) / 2|^2`. On a system with nothing pinned, the momentum an unfinished
    /// solve would leave (the residual's sum: the spring blocks sum to zero) is given back as one
    /// velocity to every body, so that momentum stays conserved to round-off.
    #[default]
    StepError,
    /// At [`CG_RELATIVE_TOLERANCE`] of the right-hand side alone.
    RightHandSide,
}

/// The linearized spring between bodies `a` and `b`: `S d = transverse d + along u (u . d)`,
/// where `S` is this spring's block of `-dt df/dv - dt^2 df/dx` and `along` is its axial term
/// less its transverse one. Only the springs that exert something are linearized.
#[derive(Debug, Clone, Copy)]
struct LinearizedSpring {
    a: u32,
    b: u32,
    direction: DVec3,
    transverse: f64,
    along: f64,
}

impl LinearizedSpring {
    #[inline(always)]
    fn apply(&self, d: DVec3) -> DVec3 {
        d * self.transverse + self.direction * (self.along * self.direction.dot(d))
    }
}

/// A linearized penalty contact: `T d = axial n (n . r)` on the ball and `-(1 - s)`, `-s` of it on
/// the cord's knots `a`, `b`, where `r = d_ball - (1 - s) d_a - s d_b` is the ball's motion
/// relative to its contact point and `axial` is `dt^2` times the push's growth with depth.
#[derive(Debug, Clone, Copy, Default)]
struct LinearizedTouch {
    ball: usize,
    a: usize,
    b: usize,
    s: f64,
    direction: DVec3,
    axial: f64,
}

impl LinearizedTouch {
    #[inline(always)]
    fn apply(&self, d: &[DVec3]) -> DVec3 {
        let relative = d[self.ball] - d[self.a] * (1.0 - self.s) - d[self.b] * self.s;
        self.direction * (self.axial * self.direction.dot(relative))
    }

    /// Adds `c` on the ball and its share against it on the cord's two knots.
    #[inline(always)]
    fn scatter(&self, c: DVec3, out: &mut [DVec3]) {
        out[self.ball] += c;
        out[self.a] -= c * (1.0 - self.s);
        out[self.b] -= c * self.s;
    }
}

/// What CG divides its residual by each iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preconditioner {
    /// The inverse of each body's 3 x 3 block of the system (its mass and every spring and
    /// contact block on it, the couplings between the axes included).
    #[default]
    BlockJacobi,
    /// The inverse of the system's diagonal alone, axis by axis.
    Jacobi,
}

/// Buffers for the linear solve, kept between steps so that a step allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct ImplicitScratch {
    /// The preconditioner of the solve ([`Preconditioner::BlockJacobi`] unless set).
    pub preconditioner: Preconditioner,
    /// When the solve stops ([`CgStop::StepError`] unless set).
    pub stop: CgStop,
    /// The `dv` of the step before the last, for the step-error estimate.
    earlier_delta_velocity: Vec<DVec3>,
    /// Solved steps in a row at `history_dt` on the layout `history_revision` (`PhysicsState::revision`).
    history: u32,
    history_dt: f64,
    history_revision: u64,
    springs: Vec<LinearizedSpring>,
    touches: Vec<LinearizedTouch>,
    rhs: Vec<DVec3>,
    delta_velocity: Vec<DVec3>,
    residual: Vec<DVec3>,
    preconditioned: Vec<DVec3>,
    direction: Vec<DVec3>,
    product: Vec<DVec3>,
    inverse_diagonal: Vec<DVec3>,
    inverse_block: Vec<DMat3>,
    /// CG iterations the last step took.
    pub last_iterations: usize,
    /// Steps whose CG stopped at [`CG_MAX_ITERATIONS`] short of the tolerance.
    pub capped_steps: u64,
}

/// `a b^T`.
#[inline(always)]
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

impl ImplicitScratch {
    /// Body `i`'s residual `r` through the preconditioner.
    #[inline(always)]
    fn precondition(&self, i: usize, r: DVec3) -> DVec3 {
        match self.preconditioner {
            Preconditioner::BlockJacobi => self.inverse_block[i] * r,
            Preconditioner::Jacobi => r * self.inverse_diagonal[i],
        }
    }

    /// Drops the last step's `dv`, so that the next solve starts from zero (and has no error
    /// estimate until two more steps are solved).
    pub fn forget_last_solution(&mut self) {
        self.delta_velocity.clear();
        self.history = 0;
    }
}

pub fn step(solver: &mut PhysicsState, s: &mut ImplicitScratch, dt: f64) {
    let solver_revision = solver.revision;
    let PhysicsState {
        model,
        sleep,
        position,
        velocity,
        force,
        ..
    } = solver;
    // A body held still (pinned, or its island asleep) has no row of its own in the solve.
    let im = sleep.inverse_mass(model);
    let n = position.len();
    if s.delta_velocity.len() != n {
        reset_to_default(&mut s.delta_velocity, n); // a new layout: no last step to start from
        s.history = 0;
    }
    if s.history_dt != dt || s.history_revision != solver_revision {
        s.history = 0;
    }
    for buffer in [
        &mut s.rhs,
        &mut s.residual,
        &mut s.preconditioned,
        &mut s.direction,
        &mut s.product,
        &mut s.inverse_diagonal,
    ] {
        reset_to_default(buffer, n);
    }
    let blocks = s.preconditioner == Preconditioner::BlockJacobi;
    if blocks {
        reset_to_default(&mut s.inverse_block, n);
    }

    linearize(dt, (model, im), (position, velocity, force), s, blocks);

    // The step's own error, estimated from the last two steps' dv (before CG overwrites the last).
    let step_error_sq = (s.stop == CgStop::StepError && s.history >= 2).then(|| {
        (0..n)
            .filter(|&i| im[i] != 0.0)
            .map(|i| model.mass[i] * ((s.delta_velocity[i] - s.earlier_delta_velocity[i]) * 0.5).length_squared())
            .sum::<f64>()
    });
    s.earlier_delta_velocity.clone_from(&s.delta_velocity);
    let converged;
    (s.last_iterations, converged) = conjugate_gradient(dt, (model, im), s, step_error_sq);
    if !converged {
        s.capped_steps += 1;
    }
    if s.stop == CgStop::StepError && (0..n).all(|i| im[i] != 0.0) {
        give_back_momentum(dt, model, s);
    }
    s.history += 1;
    s.history_dt = dt;
    s.history_revision = solver_revision;

    for i in 0..n {
        velocity[i] += s.delta_velocity[i];
        position[i] += velocity[i] * dt;
    }
}

/// Linearizes every spring and contact at the start of the step: the right-hand side
/// `dt (f0 + dt df/dx v0)`, the spring and contact blocks CG applies, and the preconditioner.
fn linearize(
    dt: f64,
    (model, im): (&crate::physics::state::MassSpringModel, &[f64]),
    (position, velocity, force): (&[DVec3], &[DVec3], &[DVec3]),
    s: &mut ImplicitScratch,
    blocks: bool,
) {
    let n = position.len();
    for i in 0..n {
        s.rhs[i] = force[i] * dt;
        s.inverse_diagonal[i] = DVec3::splat(model.mass[i] + dt * model.drag[i]);
        if blocks {
            s.inverse_block[i] = DMat3::from_diagonal(s.inverse_diagonal[i]);
        }
    }
    s.springs.clear();
    for row in &model.springs {
        let (a, b) = (row.a as usize, row.b as usize);
        let d = position[a] - position[b];
        if row.exerts_nothing(d, velocity[a] - velocity[b]) {
            continue; // a slack spring couples nothing
        }
        let jacobian = hooke_jacobian(d, row.rest_length, row.stiffness, true);
        let stiffness_times_v = jacobian.stiffness_times(velocity[a] - velocity[b]);
        s.rhs[a] -= stiffness_times_v * (dt * dt);
        s.rhs[b] += stiffness_times_v * (dt * dt);
        let transverse = dt * dt * jacobian.transverse;
        let linear = LinearizedSpring {
            a: row.a,
            b: row.b,
            direction: jacobian.direction,
            transverse,
            along: (dt * row.damping + dt * dt * jacobian.axial) - transverse,
        };
        s.springs.push(linear);
        if blocks {
            let u = jacobian.direction;
            let block = DMat3::from_diagonal(DVec3::splat(linear.transverse)) + outer(u, u * linear.along);
            s.inverse_block[a] += block;
            s.inverse_block[b] += block;
        } else {
            let u_sq = jacobian.direction * jacobian.direction;
            let diagonal = DVec3::splat(linear.transverse) + u_sq * linear.along;
            s.inverse_diagonal[a] += diagonal;
            s.inverse_diagonal[b] += diagonal;
        }
    }
    s.touches.clear();
    if let CordContact::Penalty { stiffness, samples } = model.contacts.cord_contact {
        for_each_cord_contact(model, position, samples, |touch| {
            s.touches.push(LinearizedTouch {
                ball: touch.ball_body,
                a: touch.a,
                b: touch.b,
                s: touch.s,
                direction: touch.offset / touch.offset.length(),
                axial: dt * dt * penalty_stiffness(touch.depth, stiffness),
            });
        });
    }
    for touch in &s.touches {
        // dt^2 df/dx v0 of the contact (its `axial` holds the dt^2).
        touch.scatter(-touch.apply(velocity), &mut s.rhs);
        if blocks {
            let block = outer(touch.direction, touch.direction * touch.axial);
            s.inverse_block[touch.ball] += block;
            s.inverse_block[touch.a] += block * (1.0 - touch.s).powi(2);
            s.inverse_block[touch.b] += block * touch.s.powi(2);
        } else {
            let diagonal = touch.direction * touch.direction * touch.axial;
            s.inverse_diagonal[touch.ball] += diagonal;
            s.inverse_diagonal[touch.a] += diagonal * (1.0 - touch.s).powi(2);
            s.inverse_diagonal[touch.b] += diagonal * touch.s.powi(2);
        }
    }
    for i in 0..n {
        if im[i] == 0.0 {
            s.rhs[i] = DVec3::ZERO;
        }
        if blocks {
            // Symmetric positive definite (a mass on its diagonal plus positive semidefinite
            // blocks), so invertible; one that is not finite (a non-finite state) falls back
            // to its diagonal, as CG then stops anyway.
            let inverse = s.inverse_block[i].inverse();
            s.inverse_block[i] = if inverse.is_finite() {
                inverse
            } else {
                DMat3::from_diagonal(s.inverse_diagonal[i].recip())
            };
        } else {
            s.inverse_diagonal[i] = s.inverse_diagonal[i].recip();
        }
    }
}

/// `product = A p` with `A = M + sum of spring and contact blocks`, pinned rows held at zero;
/// returns `p . A p` (summed in the same pass that zeroes the pinned rows).
fn apply_system(
    dt: f64,
    (model, im): (&crate::physics::state::MassSpringModel, &[f64]),
    (springs, touches): (&[LinearizedSpring], &[LinearizedTouch]),
    p: &[DVec3],
    product: &mut [DVec3],
) -> f64 {
    for i in 0..p.len() {
        product[i] = p[i] * (model.mass[i] + dt * model.drag[i]);
    }
    for linear in springs {
        let (a, b) = (linear.a as usize, linear.b as usize);
        let coupling = linear.apply(p[a] - p[b]);
        product[a] += coupling;
        product[b] -= coupling;
    }
    for touch in touches {
        touch.scatter(touch.apply(p), product);
    }
    let mut curvature = -0.0;
    for i in 0..p.len() {
        if im[i] == 0.0 {
            product[i] = DVec3::ZERO;
        }
        curvature += p[i].dot(product[i]);
    }
    curvature
}

/// Adds to every body the one velocity that takes the momentum error of the solve (the sum of its
/// residual `rhs - A dv`, in N s) back to zero: a uniform `c` changes `A dv` by `(m + dt drag) c`
/// on every body, since the spring and contact blocks of a uniform motion vanish. Only for a
/// system with nothing pinned (a pinned body's row is not in the solve).
fn give_back_momentum(dt: f64, model: &crate::physics::state::MassSpringModel, s: &mut ImplicitScratch) {
    let residual: DVec3 = s.residual.iter().copied().sum();
    let mass: f64 = (0..s.residual.len()).map(|i| model.mass[i] + dt * model.drag[i]).sum();
    if residual.is_finite() && mass > 0.0 {
        let c = residual / mass;
        for dv in &mut s.delta_velocity {
            *dv += c;
        }
    }
}

/// `a . b`, summed in index order from -0.0 (as the solve's fused passes sum theirs).
fn dot(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter().zip(b).fold(-0.0, |sum, (x, y)| sum + x.dot(*y))
}

/// Preconditioned CG (block-Jacobi unless set), starting from the `dv` it holds (the last step's; zero on the
/// pinned rows, which stay zero); returns the iterations taken and whether it reached the
/// tolerance.
fn conjugate_gradient(
    dt: f64,
    (model, im): (&crate::physics::state::MassSpringModel, &[f64]),
    s: &mut ImplicitScratch,
    step_error_sq: Option<f64>,
) -> (usize, bool) {
    let n = s.rhs.len();
    let rhs_sq = dot(&s.rhs, &s.rhs);
    for i in 0..n {
        // Nothing drives the step (at rest, gravity off): dv = 0 exactly, whatever came before.
        if im[i] == 0.0 || !s.delta_velocity[i].is_finite() || rhs_sq == 0.0 {
            s.delta_velocity[i] = DVec3::ZERO;
        }
    }
    if rhs_sq == 0.0 {
        return (0, true);
    }
    apply_system(
        dt,
        (model, im),
        (&s.springs, &s.touches),
        &s.delta_velocity,
        &mut s.product,
    );
    for i in 0..n {
        s.residual[i] = s.rhs[i] - s.product[i];
        s.preconditioned[i] = s.precondition(i, s.residual[i]);
        s.direction[i] = s.preconditioned[i];
    }
    let target = CG_RELATIVE_TOLERANCE * CG_RELATIVE_TOLERANCE * rhs_sq;
    let energy_target = step_error_sq.map_or(0.0, |e| STEP_ERROR_FRACTION * STEP_ERROR_FRACTION * e);
    let mut rz = dot(&s.residual, &s.preconditioned);
    let mut rr = dot(&s.residual, &s.residual);
    for iteration in 0..CG_MAX_ITERATIONS {
        if rr <= target || rz < energy_target {
            return (iteration, true);
        }
        let curvature = apply_system(dt, (model, im), (&s.springs, &s.touches), &s.direction, &mut s.product);
        if curvature.is_nan() || curvature <= 0.0 {
            return (iteration, true); // converged to round-off, or a non-finite state
        }
        let alpha = rz / curvature;
        // The update, the preconditioner and both dot products in one pass.
        let (mut rz_next, mut rr_next) = (-0.0, -0.0);
        for i in 0..n {
            s.delta_velocity[i] += s.direction[i] * alpha;
            s.residual[i] -= s.product[i] * alpha;
            s.preconditioned[i] = s.precondition(i, s.residual[i]);
            rz_next += s.residual[i].dot(s.preconditioned[i]);
            rr_next += s.residual[i].dot(s.residual[i]);
        }
        rr = rr_next;
        let beta = rz_next / rz;
        rz = rz_next;
        for i in 0..n {
            s.direction[i] = s.preconditioned[i] + s.direction[i] * beta;
        }
    }
    (CG_MAX_ITERATIONS, rr <= target || rz < energy_target)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::model::SpringParameters;
    use crate::physics::springs::SpringScratch;

    /// The forces and the implicit step alone, with the scratch both keep between steps.
    #[derive(Default, Clone)]
    struct ImplicitStepper {
        springs: SpringScratch,
        implicit: ImplicitScratch,
    }

    impl ImplicitStepper {
        fn step(&mut self, solver: &mut PhysicsState, dt: f64) {
            solver.compute_forces(&mut self.springs);
            step(solver, &mut self.implicit, dt);
        }
    }

    /// A chain of `knots` 10 g knots 1 cm apart hanging from a pinned first one, its springs at
    /// rest length with stiffness `stiffness` and no damping, under gravity.
    fn hanging_chain(knots: usize, stiffness: f64) -> PhysicsState {
        let mut solver = PhysicsState::new(DVec3::new(0.0, -9.8, 0.0));
        solver.add_particle(DVec3::ZERO, DVec3::ZERO, 0.01, true);
        for i in 1..knots {
            solver.add_particle(DVec3::new(0.0, -0.01 * i as f64, 0.0), DVec3::ZERO, 0.01, false);
            solver.add_spring(i - 1, i, SpringParameters::new(0.01, stiffness, 0.0));
        }
        solver
    }

    /// Fails when a capped step is not counted.
    #[test]
    fn a_step_whose_solve_stops_at_the_iteration_cap_is_counted() {
        // 3000 knots at 1e9 N/m and 20 ms: the chain's slowest modes need thousands of iterations.
        let (mut stiff, mut stiff_stepper) = (hanging_chain(3000, 1e9), ImplicitStepper::default());
        for _ in 0..2 {
            stiff_stepper.step(&mut stiff, 0.02);
        }
        assert_eq!(stiff_stepper.implicit.last_iterations, CG_MAX_ITERATIONS);
        assert_eq!(stiff_stepper.implicit.capped_steps, 2, "both steps hit the cap");
        let (mut easy, mut easy_stepper) = (hanging_chain(10, 1e3), ImplicitStepper::default());
        for _ in 0..20 {
            easy_stepper.step(&mut easy, 0.02);
        }
        assert_eq!(easy_stepper.implicit.capped_steps, 0, "a short soft chain converges");
    }

    /// Warm-started from the last step's `dv`, the solve takes fewer iterations than from zero,
    /// to the same answer within the tolerance; and a body pinned since (asleep) is held still
    /// although the last `dv` moved it.
    ///
    /// Fails when the warm start keeps the pinned rows of the last `dv` (the held knot moves).
    #[test]
    fn the_solve_starts_from_the_last_steps_answer() {
        let (mut warm, mut warm_stepper) = (hanging_chain(200, 1e4), ImplicitStepper::default());
        // Both solves to the right-hand side's tolerance, so that they agree to it.
        warm_stepper.implicit.stop = CgStop::RightHandSide;
        for _ in 0..10 {
            warm_stepper.step(&mut warm, 0.005);
        }
        let (mut cold, mut cold_stepper) = (warm.clone(), warm_stepper.clone());
        cold_stepper.implicit.forget_last_solution();
        warm_stepper.step(&mut warm, 0.005);
        cold_stepper.step(&mut cold, 0.005);
        let (warm_iterations, cold_iterations) = (
            warm_stepper.implicit.last_iterations,
            cold_stepper.implicit.last_iterations,
        );
        assert!(
            warm_iterations < cold_iterations,
            "warm start {warm_iterations} iterations, from zero {cold_iterations}"
        );
        let scale = cold.velocity.iter().map(|v| v.length()).fold(0.0, f64::max);
        let apart = warm
            .velocity
            .iter()
            .zip(&cold.velocity)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f64::max);
        assert!(
            apart < 1e-4 * scale,
            "the two solves agree: {apart} m/s apart, scale {scale}"
        );

        let held = 100;
        assert!(warm_stepper.implicit.delta_velocity[held].length() > 0.0);
        warm.model.inverse_mass[held] = 0.0; // pinned, as a layout pins it
        warm.velocity[held] = DVec3::ZERO;
        let before = warm.position[held];
        warm_stepper.step(&mut warm, 0.005);
        assert_eq!(warm.position[held], before, "a pinned body gets no warm-start dv");
    }
}
