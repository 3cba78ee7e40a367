//! Implicit Euler at a large dt with each preconditioner and stop: its cost and its error.

use std::time::Instant;

use serde::Serialize;

use super::timing::median;
use crate::physics::{Integrator, PhysicsState, Stepper};
use crate::scene::SceneDescription;

/// Implicit Euler at a large dt with one preconditioner: its cost and its error.
#[derive(Debug, Clone, Serialize)]
pub struct ImplicitTiming {
    pub scene: String,
    pub dt: f64,
    pub preconditioner: &'static str,
    /// When CG stops: `step-error` (at 1% of the step's own error) or `rhs` (at 1e-8 of the
    /// right-hand side alone; with Jacobi, the plain preconditioned solve of Baraff and Witkin).
    pub stop: &'static str,
    /// Median step on the plain arrays over the run, microseconds.
    pub step_us: f64,
    /// CG iterations per step, the mean over the run.
    pub iterations_per_step: f64,
    /// RMS position error of the free bodies after [`IMPLICIT_HORIZON`] against RK4 at the
    /// reference dt, m.
    pub error: f64,
    /// RK4's dt for the reference, s.
    pub reference_dt: f64,
}

/// Simulated seconds of each implicit Euler run.
pub const IMPLICIT_HORIZON: f64 = 1.0;

/// Implicit Euler from `start` at `dt` for `horizon` seconds (whole steps, then one of what is
/// left) with `preconditioner` and `stop`: the end state, the CG iterations of every step, and
/// the steps.
pub fn implicit_run(
    start: &PhysicsState,
    dt: f64,
    horizon: f64,
    preconditioner: crate::physics::integrators::implicit_euler::Preconditioner,
    stop: crate::physics::integrators::implicit_euler::CgStop,
) -> (PhysicsState, usize, u64) {
    let mut stepper = Stepper::default();
    stepper.integrator.implicit.preconditioner = preconditioner;
    stepper.integrator.implicit.stop = stop;
    let (mut iterations, mut steps) = (0, 0);
    let (solver, _) =
        crate::lab::work_precision::run_with(start, &mut stepper, Integrator::ImplicitEuler, dt, horizon, |stepper| {
            iterations += stepper.integrator.implicit.last_iterations;
            steps += 1;
        });
    (solver, iterations, steps)
}

/// Implicit Euler on `scene` at `dt` for [`IMPLICIT_HORIZON`]: block-Jacobi with the step-error
/// stop (the default), block-Jacobi and Jacobi stopping at 1e-8 of the right-hand side; `repeats`
/// runs each, the end state against RK4 at `reference_dt`.
pub fn time_implicit(scene: &SceneDescription, dt: f64, reference_dt: f64, repeats: usize) -> Vec<ImplicitTiming> {
    use crate::lab::work_precision::{initial_solver, rms_difference, run_for};
    use crate::physics::integrators::implicit_euler::{CgStop, Preconditioner};
    let start = initial_solver(scene);
    let reference = run_for(&start, Integrator::Rk4, reference_dt, IMPLICIT_HORIZON).0;
    [
        (
            Preconditioner::BlockJacobi,
            "block-jacobi",
            CgStop::StepError,
            "step-error",
        ),
        (
            Preconditioner::BlockJacobi,
            "block-jacobi",
            CgStop::RightHandSide,
            "rhs",
        ),
        (Preconditioner::Jacobi, "jacobi", CgStop::RightHandSide, "rhs"),
    ]
    .into_iter()
    .map(|(preconditioner, name, stop, stop_name)| {
        let (mut samples, mut run) = (Vec::new(), None);
        for _ in 0..repeats.max(1) {
            let timer = Instant::now();
            let (end, iterations, steps) = implicit_run(&start, dt, IMPLICIT_HORIZON, preconditioner, stop);
            samples.push(timer.elapsed().as_secs_f64() / steps as f64);
            run = Some((end, iterations, steps));
        }
        let (end, iterations, steps) = run.expect("at least one run");
        ImplicitTiming {
            scene: scene.name.clone(),
            dt,
            preconditioner: name,
            stop: stop_name,
            step_us: median(samples) * 1e6,
            iterations_per_step: iterations as f64 / steps as f64,
            error: rms_difference(&start, &end.position, &reference.position),
            reference_dt,
        }
    })
    .collect()
}
