//! The main table (every integrator on the ECS path and on the plain arrays), one thread against two, and the scalings.

use std::time::Instant;

use serde::Serialize;

use super::timing::{STEPS_PER_TICK, median};
use crate::headless::HeadlessSim;
use crate::physics::springs::SpringKernel;
use crate::physics::{Integrator, PhysicsState, Stepper};
use crate::scene::SceneDescription;

/// One scene's RK4 with the spring loop on one thread and on two, timed in turns
/// ([`time_one_and_two_threads`]).
#[derive(Debug, Clone, Serialize)]
pub struct ThreadTiming {
    pub one_thread: MethodTiming,
    pub two_threads: MethodTiming,
}

#[derive(Debug, Clone, Serialize)]
pub struct MethodTiming {
    pub scene: String,
    pub integrator: &'static str,
    pub dt: f64,
    /// Threads of the spring loop (`PhysicsSettings::force_threads`; only systems of
    /// `TWO_THREADS_FROM` springs or more use a second one).
    pub threads: u32,
    /// The spring kernel the row ran (`PhysicsSettings::spring_kernel`: the fastest this CPU
    /// has); the portable one's plain-array times are beside it.
    pub kernel: SpringKernel,
    pub particles: usize,
    pub springs: usize,
    pub balls: usize,
    /// Median wall time of one step through the ECS: the physics pipeline of each fixed tick
    /// (`PhysicsClock::last_tick_seconds`: the systems that copy the components in, run the
    /// steps' schedule and copy the results back to the components and transforms) divided by
    /// its steps, microseconds.
    pub ecs_step_us: f64,
    /// The same for the whole app update around it (Bevy's main loop with its time and empty
    /// schedules included), microseconds.
    pub app_step_us: f64,
    /// Median wall time of one step of the plain-array kernel, microseconds.
    pub plain_step_us: f64,
    /// The same with the portable spring kernel, microseconds.
    pub portable_plain_step_us: f64,
    /// portable / plain: what the row's kernel saves.
    pub kernel_speedup: f64,
    /// ecs / plain.
    pub ecs_over_plain: f64,
    pub force_evaluations_per_step: f64,
    /// Plain-kernel time per spring per force evaluation (the whole step's time over its springs
    /// and evaluations, the rest of the step included), nanoseconds.
    pub ns_per_spring_evaluation: Option<f64>,
    /// The same with the portable spring kernel.
    pub portable_ns_per_spring_evaluation: Option<f64>,
    /// Simulated seconds per wall second on the ECS path at this dt.
    pub realtime_factor: f64,
    /// The same for the whole app update.
    pub app_realtime_factor: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ScalingPoint {
    pub bodies: usize,
    pub step_us: f64,
    /// step time per body, nanoseconds: flat means linear scaling.
    pub ns_per_body: f64,
}

/// Times `integrator` on `scene` at `dt` with `threads` for the spring loop: `repeats` runs of
/// `ticks` ticks of 16 steps each, after a tick of warm-up.
pub fn time_method(
    scene: &SceneDescription,
    integrator: Integrator,
    dt: f64,
    threads: u32,
    ticks: u64,
    repeats: usize,
) -> MethodTiming {
    let run = crate::lab::with_method(scene, integrator, dt);
    let steps = ticks * STEPS_PER_TICK;
    let time_plain_steps = |solver: &mut PhysicsState, stepper: &mut Stepper| {
        let start = Instant::now();
        for _ in 0..steps {
            stepper.step(solver, integrator, dt);
        }
        start.elapsed().as_secs_f64() / steps as f64
    };
    let (mut ecs_samples, mut app_samples) = (Vec::new(), Vec::new());
    let (mut plain_samples, mut portable_samples) = (Vec::new(), Vec::new());
    let mut evaluations = 0.0;
    let mut kernel = SpringKernel::Portable;
    for _ in 0..repeats {
        let mut sim = HeadlessSim::new(&run);
        sim.settings_mut().force_threads = threads;
        // Warm: the first tick lays out the arrays and fills the caches.
        sim.run_steps(STEPS_PER_TICK);
        kernel = sim.solver().model.spring_kernel;
        let (mut plain, mut stepper) = (sim.solver().clone(), Stepper::default());
        let (mut portable, mut portable_stepper) = (sim.solver().clone(), Stepper::default());
        portable.model.spring_kernel = SpringKernel::Portable;
        let before = sim.solver().force_evaluations;
        let start = Instant::now();
        let mut in_pipeline = 0.0;
        for _ in 0..ticks {
            sim.run_steps(STEPS_PER_TICK);
            in_pipeline += sim.clock().last_tick_seconds;
        }
        app_samples.push(start.elapsed().as_secs_f64() / steps as f64);
        ecs_samples.push(in_pipeline / steps as f64);
        evaluations = (sim.solver().force_evaluations - before) as f64 / steps as f64;
        plain_samples.push(time_plain_steps(&mut plain, &mut stepper));
        portable_samples.push(time_plain_steps(&mut portable, &mut portable_stepper));
    }
    let (ecs, app, plain) = (median(ecs_samples), median(app_samples), median(plain_samples));
    let portable = median(portable_samples);
    let springs = scene.springs.len();
    let per_spring =
        |seconds: f64| (springs > 0 && evaluations > 0.0).then(|| seconds * 1e9 / (evaluations * springs as f64));
    MethodTiming {
        scene: scene.name.clone(),
        integrator: integrator.name(),
        dt,
        threads,
        kernel,
        particles: scene.particles.len(),
        springs,
        balls: scene.balls.len(),
        ecs_step_us: ecs * 1e6,
        app_step_us: app * 1e6,
        plain_step_us: plain * 1e6,
        portable_plain_step_us: portable * 1e6,
        kernel_speedup: portable / plain,
        ecs_over_plain: ecs / plain,
        force_evaluations_per_step: evaluations,
        ns_per_spring_evaluation: per_spring(plain),
        portable_ns_per_spring_evaluation: per_spring(portable),
        realtime_factor: dt / ecs,
        app_realtime_factor: dt / app,
    }
}

/// RK4 at 1 ms on `scene` with the spring loop on one thread and on two, in `repeats` rounds that
/// time one then the other, so that a slow spell of a shared machine falls on both; each side is
/// its round of median ECS step time.
pub fn time_one_and_two_threads(scene: &SceneDescription, ticks: u64, repeats: usize) -> ThreadTiming {
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for _ in 0..repeats.max(1) {
        one.push(time_method(scene, Integrator::Rk4, 0.001, 1, ticks, 1));
        two.push(time_method(scene, Integrator::Rk4, 0.001, 2, ticks, 1));
    }
    let median_round = |mut rounds: Vec<MethodTiming>| {
        rounds.sort_by(|a, b| a.ecs_step_us.total_cmp(&b.ecs_step_us));
        rounds.swap_remove(rounds.len() / 2)
    };
    ThreadTiming {
        one_thread: median_round(one),
        two_threads: median_round(two),
    }
}
