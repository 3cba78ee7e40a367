//! What every timing of `swish bench` shares: the ticks of the ECS path and the median.

/// Steps per tick on the ECS path, as in the game.
pub(super) const STEPS_PER_TICK: u64 = 16;

pub(super) fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(|a, b| a.total_cmp(b));
    samples[samples.len() / 2]
}
