//! Work against precision: every integrator swept over dt in factors of 2, from where it blows
//! up down to where its error reaches a target (or its runs get too dear), each run's end state
//! compared with an RK4 reference at a far smaller dt. The runs step the plain solver arrays
//! (`Stepper::step`, the same arithmetic the ECS step runs, bit for bit) so that the cost measured
//! is the physics, not the app around it.

use std::time::Instant;

use bevy::math::DVec3;
use serde::Serialize;

use crate::headless::HeadlessSim;
use crate::physics::integrators::xpbd;
use crate::physics::stability::StabilityPrediction;
use crate::physics::{Integrator, PhysicsState, Stepper};
use crate::scene::SceneDescription;

/// How a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepConfig {
    /// Simulated seconds per run.
    pub horizon: f64,
    /// The reference is RK4 at this dt; it is checked against RK4 at half of it.
    pub reference_dt: f64,
    /// A sweep stops once its error is below this, m.
    pub target_error: f64,
    /// ... or its dt below this ...
    pub floor_dt: f64,
    /// ... or its next run would take longer than this, s (each halving doubles the cost).
    pub max_run_seconds: f64,
    /// Timed runs of a cheap dt (under a second each); the median is kept.
    pub repeats: usize,
}

/// One run of one method at one dt.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Run {
    pub integrator: Integrator,
    pub dt: f64,
    /// XPBD's substeps per step (`None` for the other methods).
    pub substeps: Option<u32>,
    /// A run of the substep sweep (XPBD at its largest dt, ever more substeps), not of the dt
    /// sweep: left out of the order's fit.
    pub substeps_swept: bool,
    /// RMS position error of the free bodies at the end, m; `None` if the run blew up.
    pub error: Option<f64>,
    /// Wall (single-thread CPU) seconds per simulated second, the median of the timed runs.
    pub cost_seconds: f64,
    /// Whole-system force evaluations per simulated second.
    pub force_evaluations: f64,
    pub timed_runs: usize,
}

#[derive(Debug, Clone, Serialize)]
pub struct WorkPrecision {
    pub system: String,
    pub config: SweepConfig,
    /// RMS difference between the reference and RK4 at half its dt, m: the reference's own
    /// error is about this (RK4's error at dt/2 is 1/16 of its error at dt).
    pub reference_change: f64,
    /// RMS difference at the end between the reference and the same run with one free body
    /// moved by [`NUDGE`] at the start, m: how much a difference of that size (a step's error,
    /// or round-off) grows over the horizon. A reference cannot be trusted below about this
    /// times its per-step errors over `NUDGE`, however small its dt.
    pub nudge_growth: f64,
    pub runs: Vec<Run>,
    /// The fitted slope of log error against log dt for each method: its observed order.
    pub slopes: Vec<(Integrator, f64)>,
}

/// The first dt of the methods with no bound (implicit Euler, XPBD), s.
pub const LARGEST_UNBOUNDED_DT: f64 = 0.016;

/// The start-state nudge of [`WorkPrecision::nudge_growth`], m.
pub const NUDGE: f64 = 1e-12;

/// `start` with its middle free body moved by `distance` along x.
pub fn nudged(start: &PhysicsState, distance: f64) -> PhysicsState {
    let mut nudged = start.clone();
    let free: Vec<usize> = (0..nudged.body_count())
        .filter(|&i| !nudged.model.is_pinned(i))
        .collect();
    if let Some(&i) = free.get(free.len() / 2) {
        nudged.position[i].x += distance;
    }
    nudged
}

/// The solver of `scene` at its start, laid out by the same sync the game uses, with its spring
/// loop on one thread (the studies' costs are one core's; the results are the same either way).
pub fn initial_solver(scene: &SceneDescription) -> PhysicsState {
    let mut solver = HeadlessSim::new(scene).solver().clone();
    solver.model.force_threads = 1;
    solver
}

/// Steps `start` with `integrator` at `dt` for `horizon` seconds; the end state, and whether it
/// blew up on the way (stepping stops there).
pub fn run_for(start: &PhysicsState, integrator: Integrator, dt: f64, horizon: f64) -> (PhysicsState, bool) {
    run_for_with_substeps(start, integrator, dt, xpbd::DEFAULT_SUBSTEPS, horizon)
}

/// As [`run_for`], with XPBD in `substeps` substeps a step.
pub fn run_for_with_substeps(
    start: &PhysicsState,
    integrator: Integrator,
    dt: f64,
    substeps: u32,
    horizon: f64,
) -> (PhysicsState, bool) {
    let mut stepper = Stepper {
        xpbd_substeps: substeps,
        ..Default::default()
    };
    run_with(start, &mut stepper, integrator, dt, horizon, |_| {})
}

/// Steps `start` with `stepper` and `integrator` at `dt` for `horizon` seconds, calling
/// `after_step` after each step; the end state, and whether it blew up on the way (stepping
/// stops there).
pub fn run_with(
    start: &PhysicsState,
    stepper: &mut Stepper,
    integrator: Integrator,
    dt: f64,
    horizon: f64,
    mut after_step: impl FnMut(&Stepper),
) -> (PhysicsState, bool) {
    let mut solver = start.clone();
    // Whole steps, then one shorter step of what is left, so that every run ends at the horizon
    // exactly (1 s is 62.5 steps of 16 ms).
    let steps = (horizon / dt * (1.0 + 1e-12)).floor() as u64;
    for step in 0..steps {
        stepper.step(&mut solver, integrator, dt);
        after_step(stepper);
        if step % 64 == 63 && solver.is_blown_up() {
            return (solver, true);
        }
    }
    let rest = horizon - steps as f64 * dt;
    if rest > 1e-9 * dt {
        stepper.step(&mut solver, integrator, rest);
        after_step(stepper);
    }
    let blown_up = solver.is_blown_up();
    (solver, blown_up)
}

/// RMS over the free bodies of the distance between two states' positions.
pub fn rms_difference(solver: &PhysicsState, a: &[DVec3], b: &[DVec3]) -> f64 {
    let free: Vec<usize> = (0..a.len()).filter(|&i| !solver.model.is_pinned(i)).collect();
    if free.is_empty() {
        return 0.0;
    }
    let sum: f64 = free.iter().map(|&i| a[i].distance_squared(b[i])).sum();
    (sum / free.len() as f64).sqrt()
}

/// The largest power-of-two multiple of 1 ms at or above `dt`.
fn power_of_two_above(dt: f64) -> f64 {
    0.001 * 2f64.powi((dt / 0.001).log2().ceil() as i32)
}

/// Least-squares slope of log10(y) against log10(x).
pub fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.log10(), y.log10()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let n = logs.len() as f64;
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / n,
        logs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The RK4 reference at `config.reference_dt`, its check at half that dt, and the reference from
/// a nudged start, run side by side on two threads.
fn references(start: &PhysicsState, config: &SweepConfig) -> (PhysicsState, PhysicsState, PhysicsState) {
    std::thread::scope(|s| {
        let fine = s.spawn(|| run_for(start, Integrator::Rk4, config.reference_dt / 2.0, config.horizon).0);
        let nudged_start = nudged(start, NUDGE);
        let from_nudged =
            s.spawn(move || run_for(&nudged_start, Integrator::Rk4, config.reference_dt, config.horizon).0);
        let reference = run_for(start, Integrator::Rk4, config.reference_dt, config.horizon).0;
        (
            reference,
            fine.join().expect("the reference check run panicked"),
            from_nudged.join().expect("the nudged reference run panicked"),
        )
    })
}

/// Each method's order where its error is asymptotic: the log-log slope of its finest three
/// runs, leaving out errors near the reference's own (they say nothing about the method) and
/// runs past the method's predicted dt_max (unstable, even where the short horizon ended before
/// the growth became a blow-up: explicit Euler at 1 ms on the goal net).
fn asymptotic_slopes(runs: &[Run], prediction: &StabilityPrediction, reference_change: f64) -> Vec<(Integrator, f64)> {
    Integrator::ALL
        .iter()
        .filter_map(|&method| {
            let dt_max = prediction.dt_max(method);
            let mut points: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.integrator == method && r.dt <= dt_max && !r.substeps_swept)
                .filter_map(|r| r.error.map(|e| (r.dt, e)))
                .filter(|(_, e)| *e > 100.0 * reference_change.max(1e-15))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            points.truncate(3);
            log_log_slope(&points).map(|slope| (method, slope))
        })
        .collect()
}

/// Sweeps every integrator on `scene`. The first dt of each explicit method is the power of two
/// (in ms) just above its predicted dt_max, so that the sweep starts where it blows up; implicit
/// Euler and XPBD (its default substeps in each step) start at 16 ms. XPBD is then swept over its
/// substeps too, at 16 ms. `progress` hears about each run.
pub fn sweep(scene: &SceneDescription, config: SweepConfig, mut progress: impl FnMut(&str)) -> WorkPrecision {
    let start = initial_solver(scene);
    let prediction = start.stability_prediction();

    let (reference, check, from_nudged) = references(&start, &config);
    let reference_change = rms_difference(&start, &reference.position, &check.position);
    let nudge_growth = rms_difference(&start, &reference.position, &from_nudged.position);
    progress(&format!(
        "{}: reference RK4 at {:.3e} s; halving it changes the end state by {reference_change:.2e} m RMS; \
         a {NUDGE:.0e} m nudge of one body at the start grows to {nudge_growth:.2e} m",
        scene.name, config.reference_dt
    ));

    let mut runs = Vec::new();
    // One timed run (or a few, when cheap) at `dt` with `substeps`, reported to `progress`.
    let mut measure = |integrator: Integrator, dt: f64, substeps: u32, swept: bool| -> (Run, f64) {
        let mut costs = Vec::new();
        let evaluations_before = start.force_evaluations;
        let (mut end, mut blown_up, mut evaluations) = (None, false, 0);
        while costs.len() < config.repeats.max(1) {
            let timer = Instant::now();
            let (state, blew) = run_for_with_substeps(&start, integrator, dt, substeps, config.horizon);
            costs.push(timer.elapsed().as_secs_f64());
            evaluations = state.force_evaluations - evaluations_before;
            blown_up = blew;
            end = Some(state);
            if costs[0] > 1.0 || blown_up {
                break; // dear enough that one timing is steady; or it blew up
            }
        }
        costs.sort_by(f64::total_cmp);
        let run_seconds = costs[costs.len() / 2];
        let end = end.expect("at least one run");
        let error = (!blown_up).then(|| rms_difference(&start, &end.position, &reference.position));
        let run = Run {
            integrator,
            dt,
            substeps: (integrator == Integrator::Xpbd).then_some(substeps),
            substeps_swept: swept,
            error,
            cost_seconds: run_seconds / config.horizon,
            force_evaluations: evaluations as f64 / config.horizon,
            timed_runs: costs.len(),
        };
        progress(&format!(
            "  {:<16} dt {:>10.3e} s{}  error {:>10}  {:.3e} s per simulated s",
            integrator.name(),
            dt,
            run.substeps.map_or(String::new(), |n| format!(" x {n}")),
            error.map_or("blew up".into(), |e| format!("{e:.2e}")),
            run.cost_seconds
        ));
        (run, run_seconds)
    };
    let finished = |run: &Run, run_seconds: f64, next_dt: f64| {
        run.error.is_some_and(|e| e < config.target_error)
            || next_dt < config.floor_dt * 0.999
            || run_seconds * 2.0 > config.max_run_seconds
    };
    for integrator in Integrator::ALL {
        let mut dt = if !integrator.is_explicit() {
            LARGEST_UNBOUNDED_DT
        } else {
            power_of_two_above(prediction.dt_max(integrator) * 1.0001)
        };
        loop {
            let (run, run_seconds) = measure(integrator, dt, xpbd::DEFAULT_SUBSTEPS, false);
            runs.push(run);
            if finished(&run, run_seconds, dt / 2.0) {
                break;
            }
            dt /= 2.0;
        }
    }
    // XPBD's other knob: its largest dt, in ever more substeps (the same substep sizes as the dt
    // sweep's, reached the other way).
    let mut substeps = 2 * xpbd::DEFAULT_SUBSTEPS;
    loop {
        let (run, run_seconds) = measure(Integrator::Xpbd, LARGEST_UNBOUNDED_DT, substeps, true);
        runs.push(run);
        let next_substep = LARGEST_UNBOUNDED_DT / (2 * substeps) as f64;
        if finished(&run, run_seconds, next_substep * xpbd::DEFAULT_SUBSTEPS as f64)
            || 2 * substeps > xpbd::MAX_SUBSTEPS
        {
            break;
        }
        substeps *= 2;
    }
    let slopes = asymptotic_slopes(&runs, &prediction, reference_change);
    WorkPrecision {
        system: scene.name.clone(),
        config,
        reference_change,
        nudge_growth,
        runs,
        slopes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_of_a_power_law_is_its_exponent() {
        let points: Vec<(f64, f64)> = [1e-3, 5e-4, 2.5e-4].iter().map(|&h| (h, 3.0 * h * h * h * h)).collect();
        assert!((log_log_slope(&points).unwrap() - 4.0).abs() < 1e-9);
        assert_eq!(log_log_slope(&points[..1]), None);
    }

    /// Fails when the steps are rounded to whole ones (63 steps of 16 ms: 1.008 s).
    #[test]
    fn a_run_ends_at_its_horizon_whatever_its_dt() {
        let mut start = PhysicsState::new(DVec3::ZERO);
        start.add_particle(DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0), 0.2, false);
        for integrator in [Integrator::SymplecticEuler, Integrator::Rk4, Integrator::Xpbd] {
            for (dt, horizon) in [(0.016, 1.0), (0.008, 0.55), (0.001, 0.55)] {
                let (end, _) = run_for(&start, integrator, dt, horizon);
                assert!(
                    (end.position[0].x - horizon).abs() < 1e-12,
                    "{integrator} at {dt} s for {horizon} s ends at {}",
                    end.position[0].x
                );
            }
        }
    }

    #[test]
    fn sweeps_start_at_the_power_of_two_above_dt_max() {
        assert_eq!(power_of_two_above(0.0008), 0.001);
        assert_eq!(power_of_two_above(0.0011), 0.002);
        assert_eq!(power_of_two_above(0.0003), 0.0005);
    }
}
