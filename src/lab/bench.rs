//! `swish bench`: step times of every integrator on the ECS path and on the plain arrays, side by
//! side in one run, and how the cost scales with particles and balls.
//!
//! Each figure is the median of several timed runs. The ECS path steps a minimal app in ticks of
//! 16 steps (the game's 64 Hz at dt = 1 ms), so its sync in and out of the arrays is counted;
//! the plain-array kernel is the same `Stepper::step` called in a loop on a copy of the same
//! arrays, with no app around it. Everything but the two-thread table runs on one thread.

use std::time::Instant;

use bevy::math::DVec3;
use serde::Serialize;

use crate::headless::HeadlessSim;
use crate::physics::springs::SpringKernel;
use crate::physics::springs::first_half_len;
use crate::physics::{Integrator, Solver, Stepper};
use crate::scene::nets::{Sheet, SheetPins};
use crate::scene::{self, BallDescription, SceneDescription, builtin};

/// Steps per tick on the ECS path, as in the game.
const STEPS_PER_TICK: u64 = 16;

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

/// One spring kernel's plain-array step on one scene.
#[derive(Debug, Clone, Serialize)]
pub struct KernelTiming {
    pub scene: String,
    pub integrator: &'static str,
    pub dt: f64,
    pub kernel: SpringKernel,
    /// Whether the springs ran in the layout's schedule (`Solver::schedule_springs`) or in the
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

/// An idle scene (everything at rest) stepped with sleeping off and on.
#[derive(Debug, Clone, Serialize)]
pub struct IdleTiming {
    pub scene: String,
    /// Median step of the plain-array kernel, awake and asleep, microseconds.
    pub awake_step_us: f64,
    pub asleep_step_us: f64,
    pub plain_drop: f64,
    /// The same through the ECS app (ticks of 16 steps: the app's own cost per tick stays).
    pub ecs_awake_step_us: f64,
    pub ecs_asleep_step_us: f64,
    pub ecs_drop: f64,
    /// The ECS path's step alone: the wall time inside `PhysicsSystems::Step` per step
    /// (`PhysicsClock::last_tick_step_seconds`), what the overlay shows as the step time.
    pub step_set_awake_us: f64,
    pub step_set_asleep_us: f64,
    pub step_set_drop: f64,
    /// Whether the settled scene was wholly asleep when timed.
    pub all_asleep: bool,
}

/// Where the ECS step's time goes beyond the plain arrays' on one scene: the same steps from the
/// same start state, timed five ways in each round (the median round of each, microseconds a
/// step), each adding a part of the ECS path to the one before.
#[derive(Debug, Clone, Serialize)]
pub struct EcsParts {
    pub scene: String,
    pub integrator: &'static str,
    pub dt: f64,
    /// `Stepper::step` in a loop on the plain arrays.
    pub plain_us: f64,
    /// The same followed by the check the ECS loop makes after each step: the state finite and
    /// in bounds (`Solver::motion`), and the substeps the next step needs (`substeps_for_motion`).
    pub plain_checked_us: f64,
    /// One run of the `PhysicsStep` schedule a step, nothing around it: Bevy's executor and its
    /// systems' resources added to the plain step.
    pub schedule_us: f64,
    /// The tick's steps as the plugin runs them (`PhysicsClock::last_tick_step_seconds`): the
    /// schedule, the check and the step loop's bookkeeping.
    pub steps_us: f64,
    /// The whole fixed-tick pipeline (`PhysicsClock::last_tick_seconds`, the main table's ECS
    /// column): the steps, the copies in and out and the pipeline's other systems.
    pub pipeline_us: f64,
    /// Whether all five ended in the same state, bit for bit (the same steps were timed).
    pub same_end_state: bool,
}

/// RK4 of a net on the plain arrays against the same net stepped as a textbook writes it
/// ([`super::naive::NaiveRk4`]), one thread, in turns.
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

/// The machine's floor for a spring at one CPU level ([`super::naive::chain_alone`]), beside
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
    let mut chain = super::naive::Chain::new(springs);
    SpringKernel::available()
        .into_iter()
        .map(|kernel| {
            let samples = (0..repeats.max(1))
                .map(|_| {
                    let started = Instant::now();
                    for _ in 0..sums {
                        super::naive::chain_alone(kernel, std::hint::black_box(&mut chain));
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

/// A whole `swish simulate` process, as a user waits for it: its wall time and its simulated
/// seconds per wall second.
#[derive(Debug, Clone, Serialize)]
pub struct CommandTiming {
    /// The command line after `swish`, or what else was timed.
    pub what: String,
    /// Median wall time over the rounds, seconds.
    pub wall_s: f64,
    /// Simulated seconds per wall second at the median.
    pub realtime_factor: f64,
}

/// `swish simulate` on the goal net (RK4 at 1 ms) timed whole, beside the textbook RK4 of the
/// same net for as many steps, in turns.
#[derive(Debug, Clone, Serialize)]
pub struct WholeCommand {
    pub simulated_s: f64,
    pub rounds: usize,
    /// The defaults, `--threads 1`, and pinned to one core (`taskset -c 0`, where the machine has it).
    pub commands: Vec<CommandTiming>,
    /// The textbook RK4's steps in this process, one thread.
    pub naive: CommandTiming,
    /// The textbook RK4's time over the pinned command's (the `--threads 1` one's without taskset).
    pub one_core_speedup: f64,
    /// Whether every command wrote the same state, byte for byte.
    pub same_bytes: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub build: &'static str,
    /// Threads of the main table's runs.
    pub threads: usize,
    pub methods: Vec<MethodTiming>,
    /// RK4 at 1 ms on the scenes with `TWO_THREADS_FROM` springs or more, the spring loop on one
    /// thread and on two, timed in turns.
    pub two_threads: Vec<ThreadTiming>,
    /// The spring kernels this CPU has, the portable one first; the main table's rows ran the
    /// last of them that [`SpringKernel::fastest`] picks.
    pub spring_kernels: Vec<SpringKernel>,
    /// RK4 on the scenes with the most springs, every kernel side by side on the plain arrays.
    pub kernels: Vec<KernelTiming>,
    /// Implicit Euler at 16 ms on the goal net and the game's hoop: the default solve beside
    /// block-Jacobi and Jacobi to 1e-8 of the right-hand side.
    pub implicit: Vec<ImplicitTiming>,
    /// RK4 on sheets of growing size.
    pub particle_scaling: Vec<ScalingPoint>,
    /// Symplectic Euler on balls falling onto a floor, from 1 to 1000.
    pub ball_scaling: Vec<ScalingPoint>,
    /// The hoop at rest with a ball on the floor: sleeping off and on.
    pub idle: IdleTiming,
    /// The ECS step timed apart on the hoop's shortest steps (explicit and symplectic Euler),
    /// where its fixed cost weighs the most.
    pub ecs_parts: Vec<EcsParts>,
    /// RK4 on the goal net against the textbook RK4 of the same net.
    pub naive: NaiveTiming,
    /// The machine's floor for a spring at each level, beside the goal net's step.
    pub floor: Vec<FloorTiming>,
    /// The whole `swish simulate` command on the goal net; `None` where this process is not the
    /// `swish` program (it runs itself).
    pub whole_command: Option<WholeCommand>,
}

/// [`NaiveTiming`] of RK4 at `dt` on `scene` (a net that touches nothing): `repeats` rounds of
/// `steps` steps each way from the same start.
pub fn time_naive(scene: &SceneDescription, dt: f64, steps: u64, repeats: usize) -> NaiveTiming {
    let start = super::work_precision::initial_solver(&super::with_method(scene, Integrator::Rk4, dt));
    let (mut naive_samples, mut plain_samples) = (Vec::new(), Vec::new());
    let mut end_apart_m = 0.0;
    for _ in 0..repeats.max(1) {
        let mut naive = super::naive::NaiveRk4::of(&start);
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

/// [`WholeCommand`]: `rounds` rounds, each running `swish simulate` on the goal net for
/// `simulated_s` with the defaults, with `--threads 1` and under `taskset -c 0`, then the textbook
/// RK4 for as many steps; `None` unless this process is the `swish` program.
pub fn time_whole_command(simulated_s: f64, rounds: usize) -> Option<WholeCommand> {
    let swish = std::env::current_exe().ok()?;
    if swish.file_stem().is_none_or(|name| name != "swish") {
        return None;
    }
    let dt = 0.001;
    let steps = (simulated_s / dt).round() as u64;
    let time = format!("{simulated_s}");
    let args = [
        "simulate",
        "--scene",
        "goal-net",
        "--integrator",
        "rk4",
        "--dt",
        "0.001",
        "--time",
        &time,
    ];
    let pinned = std::process::Command::new("taskset")
        .args(["-c", "0", "true"])
        .status()
        .is_ok_and(|s| s.success());
    let mut ways: Vec<(String, std::process::Command)> = Vec::new();
    let command = |program: &std::path::Path, extra: &[&str]| {
        let mut command = std::process::Command::new(program);
        command.args(extra).args(args).stderr(std::process::Stdio::null());
        command
    };
    ways.push((args.join(" "), command(&swish, &[])));
    let mut threads_1 = command(&swish, &[]);
    threads_1.args(["--threads", "1"]);
    ways.push((format!("{} --threads 1", args.join(" ")), threads_1));
    if pinned {
        let mut under = std::process::Command::new("taskset");
        under
            .args(["-c", "0"])
            .arg(&swish)
            .args(args)
            .stderr(std::process::Stdio::null());
        ways.push((format!("(taskset -c 0) {}", args.join(" ")), under));
    }
    let scene = scene::built_in("goal-net").expect("built in");
    let start = super::work_precision::initial_solver(&super::with_method(&scene, Integrator::Rk4, dt));
    let mut samples = vec![Vec::new(); ways.len() + 1];
    let mut outputs: Vec<Vec<u8>> = Vec::new();
    for _ in 0..rounds.max(1) {
        for ((_, command), samples) in ways.iter_mut().zip(&mut samples) {
            let started = Instant::now();
            let output = command.output().ok()?;
            samples.push(started.elapsed().as_secs_f64());
            if !output.status.success() {
                return None;
            }
            outputs.push(output.stdout);
        }
        let mut naive = super::naive::NaiveRk4::of(&start);
        let started = Instant::now();
        for _ in 0..steps {
            naive.step(dt);
        }
        samples
            .last_mut()
            .expect("the naive run's")
            .push(started.elapsed().as_secs_f64());
    }
    let timing = |what: String, samples: Vec<f64>| {
        let wall_s = median(samples);
        CommandTiming {
            what,
            wall_s,
            realtime_factor: simulated_s / wall_s,
        }
    };
    let mut samples = samples.into_iter();
    let commands: Vec<CommandTiming> = ways
        .into_iter()
        .map(|(what, _)| timing(what, samples.next().expect("a way's samples")))
        .collect();
    let naive = timing(format!("textbook RK4 of the goal net, {steps} steps"), samples.next()?);
    let one_core = commands.last().expect("the one-core command").wall_s;
    Some(WholeCommand {
        simulated_s,
        rounds: rounds.max(1),
        one_core_speedup: naive.wall_s / one_core,
        commands,
        naive,
        same_bytes: outputs.windows(2).all(|pair| pair[0] == pair[1]),
    })
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(|a, b| a.total_cmp(b));
    samples[samples.len() / 2]
}

/// The hoop with `balls` balls dropping through and around the rim.
pub fn hoop_with_balls(balls: usize) -> SceneDescription {
    balls_through(builtin::hoop(), balls)
}

/// `hoop` (the regulation or the fine one) with `balls` balls dropping through and around its rim.
pub fn balls_through(mut scene: SceneDescription, balls: usize) -> SceneDescription {
    let rim = builtin::court::rim_center();
    scene.balls = (0..balls)
        .map(|i| {
            let angle = i as f64 * 2.4;
            let offset = if i == 0 {
                DVec3::ZERO
            } else {
                DVec3::new(angle.cos(), 0.0, angle.sin()) * (0.3 + 0.1 * i as f64)
            };
            BallDescription::basketball(
                format!("ball {i}"),
                rim + offset + DVec3::new(0.0, 0.35 + 0.3 * i as f64, 0.0),
                DVec3::new(0.0, -2.0, 0.0),
            )
        })
        .collect();
    scene.name = format!("{}, {balls} ball{}", scene.name, if balls == 1 { "" } else { "s" });
    scene
}

/// A sheet of `n` x `n` particles hung by two corners, with the goal net's spacing and
/// parameters (0.2 kg, ks 2500, kd 50), so that RK4 is stable at dt = 1 ms as there.
pub fn sheet(n: u32) -> SceneDescription {
    let mut scene = SceneDescription::empty(format!("sheet {n}x{n}"));
    let extent = 0.2 * (n - 1) as f64;
    Sheet {
        counts: (n, n),
        size: (extent, extent),
        mass: 0.2,
        stiffness: 2500.0,
        damping: 50.0,
        pinned: SheetPins::TwoCorners,
        ..Default::default()
    }
    .build(&mut scene);
    scene
}

/// `n` balls on a grid above a floor.
pub fn ball_field(n: usize) -> SceneDescription {
    let mut scene = SceneDescription::empty(format!("{n} balls"));
    scene.obstacles = vec![builtin::floor(
        crate::physics::contacts::materials::BALL_FLOOR,
        crate::physics::contacts::materials::GOAL_NET,
    )];
    let side = (n as f64).sqrt().ceil() as usize;
    scene.balls = (0..n)
        .map(|i| BallDescription {
            name: format!("ball {i}"),
            position: DVec3::new(
                (i % side) as f64 * 0.3,
                0.2 + 0.05 * (i % 7) as f64,
                (i / side) as f64 * 0.3,
            ),
            velocity: DVec3::new(0.1 * ((i % 5) as f64 - 2.0), 0.0, 0.0),
            angular_velocity: DVec3::ZERO,
            radius: builtin::court::BALL_RADIUS,
            mass: builtin::court::BALL_MASS,
            inertia: None,
        })
        .collect();
    scene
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
    let run = super::with_method(scene, integrator, dt);
    let steps = ticks * STEPS_PER_TICK;
    let time_plain_steps = |solver: &mut Solver, stepper: &mut Stepper| {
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

/// The solver's springs in the order they were laid out in, before the schedule: sorted by their
/// ends, each half of a split system on its own (the same forces, bit for bit).
pub fn as_laid_out(solver: &Solver) -> Solver {
    let mut laid_out = solver.clone();
    let springs = &solver.model.springs;
    let half = first_half_len(springs.len());
    let mut order: Vec<usize> = (0..springs.len()).collect();
    order[..half].sort_by_key(|&j| (springs[j].a, springs[j].b));
    order[half..].sort_by_key(|&j| (springs[j].a, springs[j].b));
    laid_out.permute_springs(&order);
    laid_out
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
    let run = super::with_method(scene, integrator, dt);
    let steps = ticks * STEPS_PER_TICK;
    let kernels: Vec<(SpringKernel, bool)> = std::iter::once((SpringKernel::Portable, false))
        .chain(SpringKernel::available().into_iter().map(|kernel| (kernel, true)))
        .collect();
    let mut samples = vec![Vec::new(); kernels.len()];
    let mut same_bits = vec![true; kernels.len()];
    let mut evaluations = 0.0;
    for _ in 0..repeats {
        let mut first_end: Option<Solver> = None;
        let mut sim = HeadlessSim::new(&run);
        sim.settings_mut().force_threads = 1;
        sim.run_steps(STEPS_PER_TICK);
        for ((&(kernel, scheduled), samples), same_bits) in kernels.iter().zip(&mut samples).zip(&mut same_bits) {
            let mut plain = if scheduled {
                sim.solver().clone()
            } else {
                as_laid_out(sim.solver())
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

/// Implicit Euler from `start` at `dt` for `horizon` seconds (whole steps, then one of what is
/// left) with `preconditioner` and `stop`: the end state, the CG iterations of every step, and
/// the steps.
pub fn implicit_run(
    start: &Solver,
    dt: f64,
    horizon: f64,
    preconditioner: crate::physics::integrators::implicit_euler::Preconditioner,
    stop: crate::physics::integrators::implicit_euler::CgStop,
) -> (Solver, usize, u64) {
    let mut stepper = Stepper::default();
    stepper.integrator.implicit.preconditioner = preconditioner;
    stepper.integrator.implicit.stop = stop;
    let (mut iterations, mut steps) = (0, 0);
    let (solver, _) =
        super::work_precision::run_with(start, &mut stepper, Integrator::ImplicitEuler, dt, horizon, |stepper| {
            iterations += stepper.integrator.implicit.last_iterations;
            steps += 1;
        });
    (solver, iterations, steps)
}

/// Implicit Euler on `scene` at `dt` for [`IMPLICIT_HORIZON`]: block-Jacobi with the step-error
/// stop (the default), block-Jacobi and Jacobi stopping at 1e-8 of the right-hand side; `repeats`
/// runs each, the end state against RK4 at `reference_dt`.
pub fn time_implicit(scene: &SceneDescription, dt: f64, reference_dt: f64, repeats: usize) -> Vec<ImplicitTiming> {
    use super::work_precision::{initial_solver, rms_difference, run_for};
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

/// [`EcsParts`] of `integrator` (explicit or symplectic Euler: methods with no state of their
/// own between steps, so that each way can start from the same solver) on `scene` at `dt`:
/// `repeats` rounds of `ticks` ticks of 16 steps, after a tick of warm-up.
pub fn time_ecs_parts(
    scene: &SceneDescription,
    integrator: Integrator,
    dt: f64,
    ticks: u64,
    repeats: usize,
) -> EcsParts {
    use crate::physics::step::substeps_for_motion;
    use crate::physics::{CurrentStep, PhysicsStep};
    let run = super::with_method(scene, integrator, dt);
    let steps = ticks * STEPS_PER_TICK;
    let per_step = |started: Instant| started.elapsed().as_secs_f64() / steps as f64;
    let mut samples: [Vec<f64>; 5] = Default::default();
    let mut same_end_state = true;
    for _ in 0..repeats {
        let mut sim = HeadlessSim::new(&run);
        sim.settings_mut().force_threads = 1;
        sim.run_steps(STEPS_PER_TICK);
        let start = sim.solver().clone();
        // The plain loops step as the app's settings say.
        let settings = sim.world().resource::<crate::physics::PhysicsSettings>().clone();
        let stepper = || Stepper {
            sleeping: settings.sleeping,
            xpbd_substeps: settings.xpbd_substeps,
            ..Stepper::default()
        };
        let (mut in_pipeline, mut in_steps) = (0.0, 0.0);
        for _ in 0..ticks {
            sim.run_steps(STEPS_PER_TICK);
            in_pipeline += sim.clock().last_tick_seconds;
            in_steps += sim.clock().last_tick_step_seconds;
        }
        let through_ecs = sim.solver().clone();
        let (mut plain, mut plain_stepper) = (start.clone(), stepper());
        let started = Instant::now();
        for _ in 0..steps {
            plain_stepper.step(&mut plain, integrator, dt);
        }
        let plain_time = per_step(started);
        let (mut checked, mut checked_stepper) = (start.clone(), stepper());
        let started = Instant::now();
        for _ in 0..steps {
            checked_stepper.step(&mut checked, integrator, dt);
            let motion = checked.motion();
            std::hint::black_box((motion.in_bounds, substeps_for_motion(&checked, &motion, dt)));
        }
        let checked_time = per_step(started);
        // The step schedule on the app's own solver, put back at the start.
        let start_evaluations = start.force_evaluations;
        let world = sim.world_mut();
        *world.resource_mut::<Solver>() = start;
        *world.resource_mut::<CurrentStep>() = CurrentStep {
            dt,
            integrator,
            ..CurrentStep::from_settings(&settings)
        };
        let started = Instant::now();
        world.schedule_scope(PhysicsStep, |world, schedule| {
            for _ in 0..steps {
                schedule.run(world);
            }
        });
        let schedule_time = per_step(started);
        let scheduled = world.resource::<Solver>();
        let evaluations = |solver: &Solver| solver.force_evaluations - start_evaluations;
        same_end_state &= [&plain, &checked, scheduled].iter().all(|end| {
            end.position == through_ecs.position
                && end.velocity == through_ecs.velocity
                && end.angular_velocity == through_ecs.angular_velocity
                && end.orientation == through_ecs.orientation
                && evaluations(end) == evaluations(&through_ecs)
        });
        let times = [
            plain_time,
            checked_time,
            schedule_time,
            in_steps / steps as f64,
            in_pipeline / steps as f64,
        ];
        for (sample, time) in samples.iter_mut().zip(times) {
            sample.push(time * 1e6);
        }
    }
    let [plain_us, plain_checked_us, schedule_us, steps_us, pipeline_us] = samples.map(median);
    EcsParts {
        scene: scene.name.clone(),
        integrator: integrator.name(),
        dt,
        plain_us,
        plain_checked_us,
        schedule_us,
        steps_us,
        pipeline_us,
        same_end_state,
    }
}

/// The hoop at rest, a ball lying on the floor: RK4 at 1 ms, timed awake (sleeping off) and
/// asleep, on the plain arrays and through the ECS app.
pub fn time_idle(ticks: u64, repeats: usize) -> IdleTiming {
    let mut scene = builtin::hoop();
    scene.name = "hoop at rest, a ball on the floor".into();
    scene.balls[0].position = DVec3::new(2.0, builtin::court::BALL_RADIUS + 0.01, 4.0);
    let steps = ticks * STEPS_PER_TICK;
    let (mut plain, mut ecs) = ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
    let mut inside = [Vec::new(), Vec::new()];
    let mut all_asleep = true;
    for _ in 0..repeats {
        for (slot, sleeping) in [(0, false), (1, true)] {
            let mut sim = HeadlessSim::new(&scene);
            sim.settings_mut().sleeping = true;
            // Settle: the net's knots jiggle for about 4 s before all are under the sleep speed.
            sim.run_steps(6000);
            all_asleep &= sim.solver().sleep.everything_asleep();
            sim.settings_mut().sleeping = sleeping;
            sim.run_steps(STEPS_PER_TICK);
            let mut arrays = sim.solver().clone();
            let mut stepper = Stepper {
                sleeping,
                ..Default::default()
            };
            let start = Instant::now();
            let mut in_step_set = 0.0;
            for _ in 0..ticks {
                sim.run_steps(STEPS_PER_TICK);
                in_step_set += sim.clock().last_tick_step_seconds;
            }
            ecs[slot].push(start.elapsed().as_secs_f64() / steps as f64);
            inside[slot].push(in_step_set / steps as f64);
            let start = Instant::now();
            for _ in 0..steps {
                stepper.step(&mut arrays, Integrator::Rk4, 0.001);
            }
            plain[slot].push(start.elapsed().as_secs_f64() / steps as f64);
        }
    }
    let [plain_awake, plain_asleep] = plain.map(median);
    let [ecs_awake, ecs_asleep] = ecs.map(median);
    let [set_awake, set_asleep] = inside.map(median);
    IdleTiming {
        scene: scene.name,
        awake_step_us: plain_awake * 1e6,
        asleep_step_us: plain_asleep * 1e6,
        plain_drop: plain_awake / plain_asleep,
        ecs_awake_step_us: ecs_awake * 1e6,
        ecs_asleep_step_us: ecs_asleep * 1e6,
        ecs_drop: ecs_awake / ecs_asleep,
        step_set_awake_us: set_awake * 1e6,
        step_set_asleep_us: set_asleep * 1e6,
        step_set_drop: set_awake / set_asleep,
        all_asleep,
    }
}

/// Every measurement of the report. `quick` runs fewer, shorter repeats (for a smoke test);
/// `progress` hears what is being timed.
pub fn run(quick: bool, mut progress: impl FnMut(&str)) -> BenchReport {
    let (repeats, scale) = if quick { (1, 0.1) } else { (5, 1.0) };
    let ticks = |base: f64| ((base * scale).ceil() as u64).max(1);
    let scenes: Vec<(SceneDescription, u64)> = vec![
        (hoop_with_balls(1), ticks(40.0)),
        (hoop_with_balls(10), ticks(40.0)),
        // The resolution study's net, the game's, to weigh it against the 12 x 8 in one run.
        (balls_through(builtin::hoop_fine(), 1), ticks(10.0)),
        (scene::built_in("goal-net").expect("built in"), ticks(10.0)),
        (sheet(100), ticks(2.0)),
    ];
    let mut methods = Vec::new();
    for (scene, ticks) in &scenes {
        let prediction = super::predict(scene);
        for integrator in Integrator::ALL {
            // The scene's dt where the method is stable there (with 5% to spare), else 80% of its bound.
            let bound = prediction.dt_max(integrator);
            let dt = if scene.dt <= 0.95 * bound {
                scene.dt
            } else {
                0.8 * bound
            };
            if dt > 0.0 {
                progress(&format!("{}: {integrator} at {:.3} ms", scene.name, dt * 1e3));
                methods.push(time_method(scene, integrator, dt, 1, *ticks, repeats));
            }
        }
    }
    let particle_scaling = [10, 32, 100]
        .iter()
        .map(|&n| {
            progress(&format!("scaling: a {n} x {n} sheet"));
            let timing = time_method(
                &sheet(n),
                Integrator::Rk4,
                0.001,
                1,
                ticks(if n == 100 { 2.0 } else { 10.0 }),
                repeats,
            );
            let bodies = (n * n) as usize;
            ScalingPoint {
                bodies,
                step_us: timing.plain_step_us,
                ns_per_body: timing.plain_step_us * 1e3 / bodies as f64,
            }
        })
        .collect();
    let ball_scaling = [1, 10, 100, 1000]
        .iter()
        .map(|&n| {
            progress(&format!("scaling: {n} balls"));
            let timing = time_method(
                &ball_field(n),
                Integrator::SymplecticEuler,
                0.001,
                1,
                ticks(10.0),
                repeats,
            );
            ScalingPoint {
                bodies: n,
                step_us: timing.plain_step_us,
                ns_per_body: timing.plain_step_us * 1e3 / n as f64,
            }
        })
        .collect();
    // RK4 at 1 ms with the spring loop on two threads, on the scenes big enough to split it.
    let two_threads = scenes
        .iter()
        .filter(|(scene, _)| scene.springs.len() >= crate::physics::springs::TWO_THREADS_FROM)
        .map(|(scene, ticks)| {
            progress(&format!("{}: rk4 at 1 ms on one thread and on two", scene.name));
            time_one_and_two_threads(scene, 4 * *ticks, repeats)
        })
        .collect();
    let kernels: Vec<KernelTiming> = scenes[2..]
        .iter()
        .flat_map(|(scene, ticks)| {
            let dt = if scene.dt < 0.001 { scene.dt } else { 0.001 };
            progress(&format!("{}: rk4 with every spring kernel", scene.name));
            time_kernels(scene, Integrator::Rk4, dt, *ticks, repeats)
        })
        .collect();
    let implicit = [(2, 0.00025), (3, 0.001)]
        .into_iter()
        .flat_map(|(index, reference_dt)| {
            progress(&format!("{}: implicit euler at 16 ms", scenes[index].0.name));
            time_implicit(&scenes[index].0, 0.016, reference_dt, repeats.min(3))
        })
        .collect();
    progress("the hoop at rest, awake and asleep");
    let idle = time_idle(ticks(40.0), repeats);
    // The main table's hoop rows of explicit and symplectic Euler, timed apart.
    let (hoop, hoop_ticks) = &scenes[0];
    let ecs_parts = [Integrator::ExplicitEuler, Integrator::SymplecticEuler]
        .into_iter()
        .filter_map(|integrator| {
            let row = methods
                .iter()
                .find(|m| m.scene == hoop.name && m.integrator == integrator.name())?;
            progress(&format!("{}: the ECS step of {integrator} timed apart", hoop.name));
            Some(time_ecs_parts(hoop, integrator, row.dt, *hoop_ticks, repeats))
        })
        .collect();
    progress("the machine's floor: a chain's springs alone");
    let floor = time_floor(7733, if quick { 20 } else { 200 }, repeats, &kernels);
    progress("the goal net: rk4 against the textbook rk4");
    let goal_net = scene::built_in("goal-net").expect("built in");
    let naive = time_naive(&goal_net, 0.001, ticks(10.0) * STEPS_PER_TICK, repeats);
    progress("the goal net: the whole swish simulate command");
    let whole_command = time_whole_command(if quick { 0.2 } else { 4.0 }, if quick { 1 } else { 5 });
    BenchReport {
        build: if cfg!(debug_assertions) {
            "dev profile: this crate at opt-level 3 with debug assertions, dependencies unoptimized"
        } else {
            "release profile"
        },
        threads: 1,
        methods,
        spring_kernels: SpringKernel::available(),
        kernels,
        implicit,
        two_threads,
        particle_scaling,
        ball_scaling,
        idle,
        ecs_parts,
        naive,
        floor,
        whole_command,
    }
}
