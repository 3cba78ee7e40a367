//! Where the simulation stands in time: the `PhysicsClock` resource, how many steps each fixed
//! tick runs (`ClockMode`), and the timer of the whole physics pipeline.

use bevy::prelude::*;

/// What decides how many physics steps a fixed tick runs.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ClockMode {
    /// Cover each fixed tick's duration with steps of `dt` (the game).
    #[default]
    FollowClock,
    /// Run exactly these steps at the next fixed tick, whatever its duration (headless runs and
    /// tests: see `headless::HeadlessSim::run_steps`).
    Manual { pending_steps: u64 },
    /// Run none.
    Paused,
}

/// Where the simulation stands: simulated time, steps taken, and whether it blew up.
#[derive(Resource, Reflect, Debug, Clone, Default, PartialEq)]
#[reflect(Resource)]
pub struct PhysicsClock {
    pub mode: ClockMode,
    /// Time owed to the simulation that does not yet fill a whole step (`FollowClock`).
    pub unstepped_time: f64,
    /// Physics steps taken since the start. Like `time`, it moves on once a tick, after the
    /// tick's steps: a system in the step schedule (`PhysicsStep`) reads the tick's start.
    pub steps: u64,
    /// Simulated seconds since the start (the steps' dt summed one at a time).
    pub time: f64,
    /// Fixed ticks the physics has seen.
    pub ticks: u64,
    /// The step at which the state went non-finite or too fast. Stepping stops there.
    pub blown_up_at_step: Option<u64>,
    /// Steps rolled back and retried smaller (`BlowUpPolicy::Recover`).
    pub recoveries: u64,
    /// Implicit Euler steps (and substeps) whose conjugate gradient stopped at its iteration
    /// cap short of its tolerance (`integrators::implicit_euler::CG_MAX_ITERATIONS`).
    pub implicit_capped_steps: u64,
    /// Fixed ticks in which a step had to be taken smaller or implicitly: the overlay says so.
    pub last_recovery_tick: Option<u64>,
    /// Wall seconds the last tick spent running its physics steps, and how many it ran: the
    /// step time the overlay and the benchmark show (the app's own per-tick work left out).
    pub last_tick_step_seconds: f64,
    pub last_tick_steps: u64,
    /// Wall seconds the last tick spent in the whole physics pipeline, from the start of
    /// `PhysicsSystems::SyncIn` to the end of `WriteTransforms`: the steps plus the copies between
    /// the ECS and the arrays and the scheduling of those systems (what `swish bench` calls the
    /// ECS step).
    pub last_tick_seconds: f64,
}

/// When the current tick's physics pipeline started (see `PhysicsClock::last_tick_seconds`).
#[derive(Resource, Debug, Default)]
pub(super) struct PipelineTimer(Option<std::time::Instant>);

pub(super) fn start_pipeline_timer(mut timer: ResMut<PipelineTimer>) {
    timer.0 = Some(std::time::Instant::now());
}

pub(super) fn stop_pipeline_timer(mut timer: ResMut<PipelineTimer>, mut clock: ResMut<PhysicsClock>) {
    if let Some(started) = timer.0.take() {
        clock.last_tick_seconds = started.elapsed().as_secs_f64();
    }
}

impl PhysicsClock {
    /// How many steps of `dt` this tick of length `tick_seconds` runs.
    pub(super) fn steps_for_tick(&mut self, tick_seconds: f64, dt: f64, max_steps: u32) -> u64 {
        if self.blown_up_at_step.is_some() {
            return 0;
        }
        match &mut self.mode {
            ClockMode::Paused => 0,
            ClockMode::Manual { pending_steps } => std::mem::take(pending_steps),
            ClockMode::FollowClock => {
                self.unstepped_time += tick_seconds;
                // The small allowance stops round-off from skipping a step when the tick is an
                // exact multiple of dt.
                let mut steps = ((self.unstepped_time / dt) * (1.0 + 1e-9)).floor() as u64;
                if steps > max_steps as u64 {
                    steps = max_steps as u64;
                    self.unstepped_time = 0.0;
                } else {
                    self.unstepped_time = (self.unstepped_time - steps as f64 * dt).max(0.0);
                }
                steps
            }
        }
    }
}
