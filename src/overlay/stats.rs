//! The overlay's numbers: physics step time (a moving average), simulated seconds per wall
//! second, the energy history for the live plot, and the predicted dt_max of every method,
//! recomputed off the main thread whenever the model changes.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use bevy::prelude::*;

use crate::physics::stability::{StabilityPrediction, predict};
use crate::physics::{Energy, PhysicsClock, PhysicsState};

/// Weight of the newest sample in the moving averages (about the last 20 samples count).
pub const AVERAGE_WEIGHT: f64 = 0.05;

/// An exponential moving average; empty until the first sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MovingAverage(pub Option<f64>);

impl MovingAverage {
    pub fn add(&mut self, sample: f64) {
        if sample.is_finite() {
            self.0 = Some(self.0.map_or(sample, |a| a + AVERAGE_WEIGHT * (sample - a)));
        }
    }
}

/// How long the physics takes (from `PhysicsClock`, measured around each tick's steps), and how
/// fast simulated time goes.
#[derive(Resource, Debug, Default)]
pub struct StepTiming {
    /// Wall seconds per physics step.
    pub step_seconds: MovingAverage,
    /// Simulated seconds per wall second, over the frames.
    pub sim_rate: MovingAverage,
    last_frame: Option<(Instant, f64)>,
}

pub(super) fn average_step_time(mut timing: ResMut<StepTiming>, clock: Res<PhysicsClock>) {
    if clock.last_tick_steps > 0 {
        timing
            .step_seconds
            .add(clock.last_tick_step_seconds / clock.last_tick_steps as f64);
    }
}

pub(super) fn measure_sim_rate(mut timing: ResMut<StepTiming>, clock: Res<PhysicsClock>) {
    let now = Instant::now();
    if let Some((then, sim_then)) = timing.last_frame {
        let wall = now.duration_since(then).as_secs_f64();
        if wall > 0.0 && clock.time >= sim_then {
            timing.sim_rate.add((clock.time - sim_then) / wall);
        }
    }
    timing.last_frame = Some((now, clock.time));
}

/// Seconds of simulated time the energy plot keeps.
pub const ENERGY_WINDOW_SECONDS: f64 = 10.0;

/// Energy against simulated time, sampled once a frame.
#[derive(Resource, Debug, Default)]
pub struct EnergyHistory {
    pub samples: VecDeque<(f64, Energy)>,
}

impl EnergyHistory {
    /// Adds a sample at simulated time `t`; a time that went back (a reset) starts over.
    pub fn record(&mut self, t: f64, energy: Energy) {
        if self.samples.back().is_some_and(|(last, _)| t < *last) {
            self.samples.clear();
        }
        if self.samples.back().is_some_and(|(last, _)| t == *last) {
            return; // paused: nothing new
        }
        self.samples.push_back((t, energy));
        while self
            .samples
            .front()
            .is_some_and(|(first, _)| t - first > ENERGY_WINDOW_SECONDS)
        {
            self.samples.pop_front();
        }
    }
}

pub(super) fn record_energy(mut history: ResMut<EnergyHistory>, solver: Res<PhysicsState>, clock: Res<PhysicsClock>) {
    if solver.body_count() > 0 {
        let energy = solver.energy();
        if energy.total.is_finite() {
            history.record(clock.time, energy);
        }
    }
}

/// The predicted dt_max of each method for the current model. The prediction (power iteration,
/// too slow for a frame on a large net) runs on a thread of its own whenever `PhysicsState::revision` moves on,
/// and again every [`PREDICTION_REFRESH_SECONDS`] (the stretched springs' geometric stiffness
/// depends on the state), one at a time.
#[derive(Resource, Default)]
pub struct PredictedLimits {
    pub prediction: Option<StabilityPrediction>,
    /// The solver revision the shown prediction is for.
    pub revision: Option<u64>,
    /// The revision being predicted, and the slot its thread fills.
    pending: Option<(u64, Arc<Mutex<Option<StabilityPrediction>>>)>,
    last_started: Option<Instant>,
}

pub const PREDICTION_REFRESH_SECONDS: f64 = 2.0;

impl PredictedLimits {
    /// True while the shown numbers are for an older model than the solver's.
    pub fn is_stale(&self, solver: &PhysicsState) -> bool {
        self.revision != Some(solver.revision)
    }
}

pub(super) fn update_prediction(mut limits: ResMut<PredictedLimits>, solver: Res<PhysicsState>) {
    if let Some((revision, slot)) = &limits.pending {
        let done = slot.lock().ok().and_then(|mut s| s.take());
        let Some(prediction) = done else {
            return; // still computing
        };
        let revision = *revision;
        limits.prediction = Some(prediction);
        limits.revision = Some(revision);
        limits.pending = None;
    }
    let due = limits
        .last_started
        .is_none_or(|t| t.elapsed().as_secs_f64() > PREDICTION_REFRESH_SECONDS);
    if solver.body_count() == 0 || solver.model.springs.is_empty() || !(limits.is_stale(&solver) || due) {
        return;
    }
    if solver.position.iter().any(|x| !x.is_finite()) {
        return; // nothing to linearize about
    }
    // On the model as it is awake: a sleeping net's springs still bound the dt once it wakes.
    let (model, position, velocity, revision) = (
        solver.model.clone(),
        solver.position.clone(),
        solver.velocity.clone(),
        solver.revision,
    );
    let slot = Arc::new(Mutex::new(None));
    let filled = slot.clone();
    std::thread::spawn(move || {
        let prediction = predict(&model, &position, &velocity);
        if let Ok(mut slot) = filled.lock() {
            *slot = Some(prediction);
        }
    });
    limits.pending = Some((revision, slot));
    limits.last_started = Some(Instant::now());
}
