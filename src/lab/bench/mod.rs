//! `swish bench`: step times of every integrator on the ECS path and on the plain arrays, side by
//! side in one run, and how the cost scales with particles and balls.
//!
//! Each figure is the median of several timed runs. The ECS path steps a minimal app in ticks of
//! 16 steps (the game's 64 Hz at dt = 1 ms), so its sync in and out of the arrays is counted;
//! the plain-array kernel is the same `Stepper::step` called in a loop on a copy of the same
//! arrays, with no app around it. Everything but the two-thread table runs on one thread.

mod command;
mod ecs;
mod implicit;
mod levels;
mod methods;
mod timing;

use serde::Serialize;

pub use command::{CommandTiming, WholeCommand, time_whole_command};
pub use ecs::{EcsParts, IdleTiming, time_ecs_parts, time_idle};
pub use implicit::{IMPLICIT_HORIZON, ImplicitTiming, implicit_run, time_implicit};
pub use levels::{FloorTiming, KernelTiming, NaiveTiming, time_floor, time_kernels, time_naive};
pub use methods::{MethodTiming, ScalingPoint, ThreadTiming, time_method, time_one_and_two_threads};
use timing::STEPS_PER_TICK;

use crate::physics::Integrator;
use crate::physics::springs::SpringKernel;
use crate::scene::generated::{ball_field, balls_through, hoop_with_balls, sheet};
use crate::scene::{self, SceneDescription, builtin};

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

/// Every measurement of the report. `quick` runs fewer, shorter repeats (for a smoke test);
/// `progress` hears what is being timed.
pub fn run(quick: bool, mut progress: impl FnMut(&str)) -> BenchReport {
    let (repeats, scale) = if quick { (1, 0.1) } else { (5, 1.0) };
    let ticks = |base: f64| ((base * scale).ceil() as u64).max(1);
    let cases = Cases {
        hoop: Case::new(hoop_with_balls(1), ticks(40.0)),
        hoop_10_balls: Case::new(hoop_with_balls(10), ticks(40.0)),
        hoop_fine: Case::new(balls_through(builtin::hoop_fine(), 1), ticks(10.0)),
        goal_net: Case::new(scene::built_in("goal-net").expect("built in"), ticks(10.0)),
        sheet: Case::new(sheet(100), ticks(2.0)),
    };
    let methods = time_every_method(&cases, repeats, &mut progress);
    let (particle_scaling, ball_scaling) = time_scalings(&ticks, repeats, &mut progress);
    // RK4 at 1 ms with the spring loop on two threads, on the nets big enough to split it.
    let two_threads = [&cases.goal_net, &cases.sheet]
        .into_iter()
        .map(|case| {
            progress(&format!("{}: rk4 at 1 ms on one thread and on two", case.scene.name));
            time_one_and_two_threads(&case.scene, 4 * case.ticks, repeats)
        })
        .collect();
    let kernels: Vec<KernelTiming> = [&cases.hoop_fine, &cases.goal_net, &cases.sheet]
        .into_iter()
        .flat_map(|case| {
            let dt = case.scene.dt.min(0.001);
            progress(&format!("{}: rk4 at every CPU level", case.scene.name));
            time_kernels(&case.scene, Integrator::Rk4, dt, case.ticks, repeats)
        })
        .collect();
    let implicit = [(&cases.hoop_fine, 0.00025), (&cases.goal_net, 0.001)]
        .into_iter()
        .flat_map(|(case, reference_dt)| {
            progress(&format!("{}: implicit euler at 16 ms", case.scene.name));
            time_implicit(&case.scene, 0.016, reference_dt, repeats.min(3))
        })
        .collect();
    progress("the hoop at rest, awake and asleep");
    let idle = time_idle(ticks(40.0), repeats);
    // The main table's hoop rows of explicit and symplectic Euler, timed apart.
    let hoop = &cases.hoop;
    let ecs_parts = [Integrator::ExplicitEuler, Integrator::SymplecticEuler]
        .into_iter()
        .filter_map(|integrator| {
            let row = methods
                .iter()
                .find(|m| m.scene == hoop.scene.name && m.integrator == integrator.name())?;
            progress(&format!(
                "{}: the ECS step of {integrator} timed apart",
                hoop.scene.name
            ));
            Some(time_ecs_parts(&hoop.scene, integrator, row.dt, hoop.ticks, repeats))
        })
        .collect();
    progress("the machine's floor: a chain's springs alone");
    let floor = time_floor(
        cases.goal_net.scene.springs.len(),
        if quick { 20 } else { 200 },
        repeats,
        &kernels,
    );
    progress("the goal net: rk4 against the textbook rk4");
    let naive = time_naive(
        &cases.goal_net.scene,
        0.001,
        cases.goal_net.ticks * STEPS_PER_TICK,
        repeats,
    );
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

/// A scene the bench times, and how many ticks of 16 steps a timed run of it lasts.
struct Case {
    scene: SceneDescription,
    ticks: u64,
}

impl Case {
    fn new(scene: SceneDescription, ticks: u64) -> Self {
        Self { scene, ticks }
    }
}

/// The main table's scenes, by name.
struct Cases {
    hoop: Case,
    hoop_10_balls: Case,
    /// The resolution study's net, the game's, to weigh against the 12 x 8 in one run.
    hoop_fine: Case,
    goal_net: Case,
    sheet: Case,
}

impl Cases {
    fn all(&self) -> [&Case; 5] {
        [
            &self.hoop,
            &self.hoop_10_balls,
            &self.hoop_fine,
            &self.goal_net,
            &self.sheet,
        ]
    }
}

/// The main table: every integrator on every case, at the scene's dt where the method is stable
/// there (with 5% to spare), else at 80% of its predicted bound.
fn time_every_method(cases: &Cases, repeats: usize, progress: &mut impl FnMut(&str)) -> Vec<MethodTiming> {
    let mut methods = Vec::new();
    for case in cases.all() {
        let prediction = super::predict(&case.scene);
        for integrator in Integrator::ALL {
            let bound = prediction.dt_max(integrator);
            let dt = if case.scene.dt <= 0.95 * bound {
                case.scene.dt
            } else {
                0.8 * bound
            };
            if dt > 0.0 {
                progress(&format!("{}: {integrator} at {:.3} ms", case.scene.name, dt * 1e3));
                methods.push(time_method(&case.scene, integrator, dt, 1, case.ticks, repeats));
            }
        }
    }
    methods
}

/// RK4's cost against the number of particles (sheets), symplectic Euler's against the number
/// of balls (on a floor).
fn time_scalings(
    ticks: &impl Fn(f64) -> u64,
    repeats: usize,
    progress: &mut impl FnMut(&str),
) -> (Vec<ScalingPoint>, Vec<ScalingPoint>) {
    let point = |bodies: usize, timing: MethodTiming| ScalingPoint {
        bodies,
        step_us: timing.plain_step_us,
        ns_per_body: timing.plain_step_us * 1e3 / bodies as f64,
    };
    let particles = [10u32, 32, 100]
        .iter()
        .map(|&n| {
            progress(&format!("scaling: a {n} x {n} sheet"));
            let sheet_ticks = ticks(if n == 100 { 2.0 } else { 10.0 });
            point(
                (n * n) as usize,
                time_method(&sheet(n), Integrator::Rk4, 0.001, 1, sheet_ticks, repeats),
            )
        })
        .collect();
    let balls = [1usize, 10, 100, 1000]
        .iter()
        .map(|&n| {
            progress(&format!("scaling: {n} balls"));
            point(
                n,
                time_method(
                    &ball_field(n),
                    Integrator::SymplecticEuler,
                    0.001,
                    1,
                    ticks(10.0),
                    repeats,
                ),
            )
        })
        .collect();
    (particles, balls)
}
