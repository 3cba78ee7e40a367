//! The CPU levels side by side on the plain arrays, the machine's floor for a spring, and the textbook RK4.

use std::time::Instant;

use serde::Serialize;

use super::timing::{STEPS_PER_TICK, median};
use crate::headless::HeadlessSim;
use crate::physics::springs::SpringKernel;
use crate::physics::{Integrator, PhysicsState, Stepper};
use crate::scene::SceneDescription;

/// One spring kernel's plain-array step on one scene.
#[derive(Debug, Clone, Serialize)]
pub struct KernelTiming {
    pub scene: String,
    pub integrator: &'static str,
    pub dt: f64,
    pub kernel: SpringKernel,
    /// Whether the springs ran in the layout's schedule (`PhysicsState::schedule_springs`) or in the
    /// order they were laid out in (sorted by their ends, each half on its own): the same
    /// results, bit for bit.
    pub scheduled: bool,
    pub springs: usize,
    /// Median step of the plain arrays, microseconds.
    pub step_us: f64,
    /// The step's time over its springs and force evaluations, nanoseconds.
    pub ns_per_spring_evaluation: f64,
    /// The step of the portable kernel on the springs as laid out (the first row) over this one's.
    pub speedup: f64,
    /// Whether every round ended in the first row's state, bit for bit.
    pub same_bits: bool,
}

/// `integrator` on `scene` at `dt` on the plain arrays: the portable kernel on the springs as
/// laid out, then every spring kernel this CPU has on the scheduled springs, one after another
/// in each of `repeats` rounds of `ticks` ticks of 16 steps.
pub fn time_kernels(
    scene: &SceneDescription,
    integrator: Integrator,
    dt: f64,
    ticks: u64,
    repeats: usize,
) -> Vec<KernelTiming> {
    let run = crate::lab::with_method(scene, integrator, dt);
    let steps = ticks * STEPS_PER_TICK;
    let kernels: Vec<(SpringKernel, bool)> = std::iter::once((SpringKernel::Portable, false))
        .chain(SpringKernel::available().into_iter().map(|kernel| (kernel, true)))
        .collect();
    let mut samples = vec![Vec::new(); kernels.len()];
    let mut same_bits = vec![true; kernels.len()];
    let mut evaluations = 0.0;
    for _ in 0..repeats {
        let mut first_end: Option<PhysicsState> = None;
        let mut sim = HeadlessSim::new(&run);
        sim.settings_mut().force_threads = 1;
        sim.run_steps(STEPS_PER_TICK);
        for ((&(kernel, scheduled), samples), same_bits) in kernels.iter().zip(&mut samples).zip(&mut same_bits) {
            let mut plain = if scheduled {
                sim.solver().clone()
            } else {
                sim.solver().with_springs_as_laid_out()
            };
            let mut stepper = Stepper::default();
            plain.model.spring_kernel = kernel;
            let before = plain.force_evaluations;
            let start = Instant::now();
            for _ in 0..steps {
                stepper.step(&mut plain, integrator, dt);
            }
            samples.push(start.elapsed().as_secs_f64() / steps as f64);
            evaluations = (plain.force_evaluations - before) as f64 / steps as f64;
            let first = first_end.get_or_insert_with(|| plain.clone());
            *same_bits &= plain.position == first.position && plain.velocity == first.velocity;
        }
    }
    let steps: Vec<f64> = samples.into_iter().map(median).collect();
    let springs = scene.springs.len();
    kernels
        .iter()
        .zip(&steps)
        .zip(same_bits)
        .map(|((&(kernel, scheduled), step), same_bits)| KernelTiming {
            scene: scene.name.clone(),
            integrator: integrator.name(),
            dt,
            kernel,
            scheduled,
            springs,
            step_us: step * 1e6,
            ns_per_spring_evaluation: step * 1e9 / (evaluations * springs as f64),
            speedup: steps[0] / step,
            same_bits,
        })
        .collect()
}

/// The machine's floor for a spring at one CPU level ([`crate::lab::naive::chain_alone`]), beside
/// the goal net's whole RK4 step per spring evaluation at the same level (the kernel table's).
#[derive(Debug, Clone, Serialize)]
pub struct FloorTiming {
    pub kernel: SpringKernel,
    /// The chain's loop alone, nanoseconds a spring (the median of the rounds).
    pub loop_ns_per_spring: f64,
    /// The goal net's RK4 step on the plain arrays over its springs and evaluations, ns.
    pub step_ns_per_spring_evaluation: Option<f64>,
    /// step / loop: what the step costs beyond the machine's floor, as a factor.
    pub over_the_floor: Option<f64>,
}

/// [`FloorTiming`] of every level this CPU has: `repeats` rounds of `sums` sums of a chain of
/// `springs` springs each.
pub fn time_floor(springs: usize, sums: usize, repeats: usize, kernels: &[KernelTiming]) -> Vec<FloorTiming> {
    let mut chain = crate::lab::naive::Chain::new(springs);
    SpringKernel::available()
        .into_iter()
        .map(|kernel| {
            let samples = (0..repeats.max(1))
                .map(|_| {
                    let started = Instant::now();
                    for _ in 0..sums {
                        crate::lab::naive::chain_alone(kernel, std::hint::black_box(&mut chain));
                    }
                    started.elapsed().as_secs_f64() * 1e9 / (sums * springs) as f64
                })
                .collect();
            let loop_ns_per_spring = median(samples);
            let step = kernels
                .iter()
                .find(|k| k.scene == "goal-net" && k.kernel == kernel && k.scheduled)
                .map(|k| k.ns_per_spring_evaluation);
            FloorTiming {
                kernel,
                loop_ns_per_spring,
                step_ns_per_spring_evaluation: step,
                over_the_floor: step.map(|step| step / loop_ns_per_spring),
            }
        })
        .collect()
}

/// RK4 of a net on the plain arrays against the same net stepped as a textbook writes it
/// ([`crate::lab::naive::NaiveRk4`]), one thread, in turns.
#[derive(Debug, Clone, Serialize)]
pub struct NaiveTiming {
    pub scene: String,
    pub dt: f64,
    pub springs: usize,
    /// The textbook RK4's median step, microseconds.
    pub naive_step_us: f64,
    /// `Stepper::step` on the same net, one thread, microseconds.
    pub plain_step_us: f64,
    /// naive / plain.
    pub speedup: f64,
    /// The farthest any knot of the two ended apart, m: the same motion within round-off.
    pub end_apart_m: f64,
}

/// [`NaiveTiming`] of RK4 at `dt` on `scene` (a net that touches nothing): `repeats` rounds of
/// `steps` steps each way from the same start.
pub fn time_naive(scene: &SceneDescription, dt: f64, steps: u64, repeats: usize) -> NaiveTiming {
    let start = crate::lab::work_precision::initial_solver(&crate::lab::with_method(scene, Integrator::Rk4, dt));
    let (mut naive_samples, mut plain_samples) = (Vec::new(), Vec::new());
    let mut end_apart_m = 0.0;
    for _ in 0..repeats.max(1) {
        let mut naive = crate::lab::naive::NaiveRk4::of(&start);
        let started = Instant::now();
        for _ in 0..steps {
            naive.step(dt);
        }
        naive_samples.push(started.elapsed().as_secs_f64() / steps as f64);
        let (mut plain, mut stepper) = (start.clone(), Stepper::default());
        let started = Instant::now();
        for _ in 0..steps {
            stepper.step(&mut plain, Integrator::Rk4, dt);
        }
        plain_samples.push(started.elapsed().as_secs_f64() / steps as f64);
        end_apart_m = naive
            .position
            .iter()
            .zip(&plain.position)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f64::max);
    }
    let (naive, plain) = (median(naive_samples), median(plain_samples));
    NaiveTiming {
        scene: scene.name.clone(),
        dt,
        springs: scene.springs.len(),
        naive_step_us: naive * 1e6,
        plain_step_us: plain * 1e6,
        speedup: naive / plain,
        end_apart_m,
    }
}
