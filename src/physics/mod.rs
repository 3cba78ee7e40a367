//! The physics plugin: a mass-spring net and balls, stepped at their own dt inside Bevy's fixed
//! timestep. It imports no window, renderer or UI, so the game, the headless CLI and the tests all
//! run this same plugin.
//!
//! | module | what lives there |
//! | --- | --- |
//! | `components` | `Particle`, `Ball`, `Spring` and the small state components |
//! | `forces` | the force formulas and Jacobians, as pure functions |
//! | `solver` | the compact arrays the hot loop runs on |
//! | `sync` | ECS to solver and back, once per fixed tick |
//! | `integrators/` | explicit and symplectic Euler, Verlet, RK4, implicit Euler |
//! | `stability` | the predicted largest stable dt of each explicit method |
//! | `contacts/` | floor, rim, backboard, ball-ball and ball-net contacts |
//! | `sleep` | islands at rest skip their work and wake on contact |

pub mod components;
pub mod contacts;
pub mod forces;
pub mod integrators;
pub mod sleep;
pub mod solver;
pub mod stability;
pub mod sync;

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::math::DVec3;
use bevy::prelude::*;

pub use components::{
    AccumulatedForce, Ball, BodyOrder, LinearDrag, Mass, Particle, Position, SolverIndex, Spring, SpringKind, Velocity,
};
pub use integrators::Integrator;
pub use solver::{Energy, Solver};

/// Gravity unless a scene says otherwise, m/s^2 (the homework the project began from used 9.8).
pub const DEFAULT_GRAVITY: DVec3 = DVec3::new(0.0, -9.8, 0.0);
/// The physics step unless a scene says otherwise, s (1 ms, as the homework's framework).
pub const DEFAULT_DT: f64 = 0.001;

/// How the simulation is integrated. Changes take effect on the next step.
#[derive(Resource, Reflect, Debug, Clone, PartialEq)]
#[reflect(Resource)]
pub struct PhysicsSettings {
    /// The physics step in seconds, independent of the frame rate and of Bevy's fixed rate.
    pub dt: f64,
    pub integrator: Integrator,
    /// Acceleration of gravity, m/s^2.
    pub gravity: DVec3,
    /// At most this many steps per fixed tick when following the clock, so that a slow frame
    /// slows the simulation down instead of piling up ever more work.
    pub max_steps_per_tick: u32,
    /// What a step that blows up does: stop there (the CLI and the tests, which must see it), or
    /// roll back and retry smaller (the game, where a player must never see it).
    pub on_blow_up: BlowUpPolicy,
    /// Let the net and the balls fall asleep at rest (see `sleep.rs`). Off by default, so that
    /// the lab's measurements integrate every step; the game turns it on.
    pub sleeping: bool,
    /// Threads for the spring loop of a system of [`solver::SPLIT_SPRINGS_AT`] springs or more:
    /// 2 (the default) or 1. The results are the same either way, bit for bit.
    pub force_threads: u32,
}

/// What happens when a step leaves a non-finite state or a body faster than 1000 m/s.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BlowUpPolicy {
    /// Stop stepping and record the step (`PhysicsClock::blown_up_at_step`).
    #[default]
    Stop,
    /// Roll the step back to the last good state and take it again in 2, 4, 8 and then 16
    /// substeps; if even that blows up, with implicit Euler. The rest of that tick keeps the
    /// smaller step. Each rollback is counted in `PhysicsClock::recoveries`.
    Recover,
}

/// The most substeps a recovering step is cut into before implicit Euler takes over.
pub const MAX_RECOVERY_SUBSTEPS: u32 = 16;

/// No ball moves more than this fraction of its radius in one (sub)step, so none can pass
/// through a 5 cm board or a 3 mm cord between two contact checks.
pub const MAX_BALL_TRAVEL_PER_STEP: f64 = 0.5;
/// The most substeps a fast ball's step is cut into.
pub const MAX_SPEED_SUBSTEPS: u32 = 256;

/// How many substeps a step of `dt` needs so that no ball moves more than
/// [`MAX_BALL_TRAVEL_PER_STEP`] of its radius in one, and no knot more than that of the smallest
/// ball's (a knot snapping back faster than that could pass through a ball between two contact
/// checks): 1 at 1 ms up to 60 m/s, 10 for a 30 m/s ball at 20 ms. Without balls, 1.
pub fn substeps_for_speed(solver: &Solver, dt: f64) -> u32 {
    let first_ball = solver.model.particle_count;
    let Some(smallest) = solver.model.ball_radius.iter().copied().reduce(f64::min) else {
        return 1;
    };
    let balls = solver
        .model
        .ball_radius
        .iter()
        .enumerate()
        .fold(0.0f64, |worst, (b, radius)| {
            let travel = solver.velocity[first_ball + b].length() * dt;
            worst.max(travel / (MAX_BALL_TRAVEL_PER_STEP * radius))
        });
    let fastest_knot_sq = solver.velocity[..first_ball]
        .iter()
        .fold(0.0f64, |fastest, v| fastest.max(v.length_squared()));
    let knots = fastest_knot_sq.sqrt() * dt / (MAX_BALL_TRAVEL_PER_STEP * smallest);
    let worst = balls.max(knots);
    if worst.is_finite() {
        (worst.ceil() as u32).clamp(1, MAX_SPEED_SUBSTEPS)
    } else {
        1
    }
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            integrator: Integrator::default(),
            gravity: DEFAULT_GRAVITY,
            max_steps_per_tick: 200,
            on_blow_up: BlowUpPolicy::Stop,
            sleeping: false,
            force_threads: 2,
        }
    }
}

/// What decides how many physics steps a fixed tick runs.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PhysicsPace {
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
    pub pace: PhysicsPace,
    /// Time owed to the simulation that does not yet fill a whole step (`FollowClock`).
    pub unstepped_time: f64,
    /// Physics steps taken since the start.
    pub steps: u64,
    /// Simulated seconds since the start.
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
struct PipelineTimer(Option<std::time::Instant>);

fn start_pipeline_timer(mut timer: ResMut<PipelineTimer>) {
    timer.0 = Some(std::time::Instant::now());
}

fn stop_pipeline_timer(mut timer: ResMut<PipelineTimer>, mut clock: ResMut<PhysicsClock>) {
    if let Some(started) = timer.0.take() {
        clock.last_tick_seconds = started.elapsed().as_secs_f64();
    }
}

impl PhysicsClock {
    /// How many steps of `dt` this tick of length `tick_seconds` runs.
    fn steps_for_tick(&mut self, tick_seconds: f64, dt: f64, max_steps: u32) -> u64 {
        if self.blown_up_at_step.is_some() {
            return 0;
        }
        match &mut self.pace {
            PhysicsPace::Paused => 0,
            PhysicsPace::Manual { pending_steps } => std::mem::take(pending_steps),
            PhysicsPace::FollowClock => {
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

/// The fixed-tick pipeline, chained in this order in `FixedUpdate` (which runs before
/// `PostUpdate`'s transform propagation):
/// 1. `SyncIn`: rebuild the solver arrays when bodies or springs changed; copy positions and
///    velocities in every tick (so an edit in the inspector takes effect on the next step).
/// 2. `Step`: run this tick's physics steps; each is one run of [`PhysicsStep`].
/// 3. `SyncOut`: write positions, velocities and forces back to the components.
/// 4. `WriteTransforms`: copy finite positions into `Transform` for rendering.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhysicsSystems {
    SyncIn,
    Step,
    SyncOut,
    WriteTransforms,
}

/// One physics step of `dt`, run as many times per fixed tick as `PhysicsClock` says. It works
/// on the solver arrays only (no queries), in the chained sets of [`StepSystems`].
#[derive(ScheduleLabel, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PhysicsStep;

/// The stages of one physics step, chained in this order:
/// 1. `Forces`: gravity, springs and dampers at the start state, into `Solver::force`.
/// 2. `Integrate`: the chosen integrator advances positions and velocities by `dt`, evaluating
///    the forces again as often as its method needs.
/// 3. `Collide`: contacts are resolved on the integrated state (after integration, whichever
///    integrator ran).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepSystems {
    Forces,
    Integrate,
    Collide,
}

/// Everything the simulation needs, for the game, the CLI and the tests alike.
pub struct PhysicsPlugin;

impl Plugin for PhysicsPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<Position>()
            .register_type::<Velocity>()
            .register_type::<Mass>()
            .register_type::<AccumulatedForce>()
            .register_type::<BodyOrder>()
            .register_type::<SolverIndex>()
            .register_type::<Particle>()
            .register_type::<LinearDrag>()
            .register_type::<Ball>()
            .register_type::<Spring>()
            .register_type::<PhysicsSettings>()
            .register_type::<PhysicsClock>()
            .register_type::<contacts::StaticObstacle>()
            .register_type::<contacts::Touches>()
            .register_type::<contacts::ContactSettings>()
            .init_resource::<contacts::ContactSettings>()
            .init_resource::<PhysicsSettings>()
            .init_resource::<PhysicsClock>()
            .init_resource::<CurrentStep>()
            .init_resource::<PipelineTimer>()
            .init_resource::<Solver>()
            .init_resource::<sync::SolverLayout>()
            .init_resource::<sync::NextBodyOrder>()
            .add_observer(sync::order_new_particle)
            .add_observer(sync::order_new_ball);

        app.configure_sets(
            FixedUpdate,
            (
                PhysicsSystems::SyncIn,
                PhysicsSystems::Step,
                PhysicsSystems::SyncOut,
                PhysicsSystems::WriteTransforms,
            )
                .chain(),
        );
        app.add_systems(
            FixedUpdate,
            (
                // Rebuilding is rare (a spawn, a despawn, an edited mass or spring) and returns at
                // once when nothing changed; the state copy runs every tick.
                (start_pipeline_timer, sync::rebuild_solver, sync::copy_state_in)
                    .chain()
                    .in_set(PhysicsSystems::SyncIn),
                run_physics_steps.in_set(PhysicsSystems::Step),
                sync::copy_state_out.in_set(PhysicsSystems::SyncOut),
                (sync::write_transforms, stop_pipeline_timer)
                    .chain()
                    .in_set(PhysicsSystems::WriteTransforms),
            ),
        );

        let mut step = Schedule::new(PhysicsStep);
        // A handful of systems on one resource, a thousand times a simulated second: threads
        // would only add overhead.
        step.set_executor(SingleThreadedExecutor::new());
        step.configure_sets((StepSystems::Forces, StepSystems::Integrate, StepSystems::Collide).chain());
        step.add_systems((
            compute_forces.in_set(StepSystems::Forces),
            integrate.in_set(StepSystems::Integrate),
            resolve_contacts.in_set(StepSystems::Collide),
        ));
        app.add_schedule(step);
    }
}

fn compute_forces(mut solver: ResMut<Solver>) {
    solver.compute_forces();
}

/// The (sub)step the [`PhysicsStep`] schedule takes next: its dt and integrator. Set by
/// `run_physics_steps` before each run of the schedule, from `PhysicsSettings` or smaller (a fast
/// ball's substeps, a recovery's retries), so that the player's settings are never touched.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct CurrentStep {
    pub dt: f64,
    pub integrator: Integrator,
}

impl Default for CurrentStep {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            integrator: Integrator::default(),
        }
    }
}

fn integrate(mut solver: ResMut<Solver>, step: Res<CurrentStep>) {
    integrators::integrate(step.integrator, &mut solver, step.dt);
}

fn resolve_contacts(mut solver: ResMut<Solver>, step: Res<CurrentStep>) {
    solver.resolve_contacts(step.dt);
}

/// Runs this tick's physics steps, each cut into substeps when a ball is fast for its dt, stopping
/// at the first blown-up state.
fn run_physics_steps(world: &mut World) {
    let tick_seconds = world.resource::<Time<Fixed>>().delta_secs_f64();
    let settings = world.resource::<PhysicsSettings>().clone();
    let contacts = *world.resource::<contacts::ContactSettings>();
    {
        let mut solver = world.resource_mut::<Solver>();
        if solver.model.gravity != settings.gravity || !settings.sleeping {
            solver.wake_all();
        }
        solver.sleep.enabled = settings.sleeping;
        solver.model.gravity = settings.gravity;
        solver.model.contacts = contacts;
        solver.model.force_threads = settings.force_threads;
    }
    let steps = {
        let mut clock = world.resource_mut::<PhysicsClock>();
        clock.ticks += 1;
        clock.last_tick_steps = 0;
        clock.steps_for_tick(tick_seconds, settings.dt, settings.max_steps_per_tick)
    };
    if steps == 0 {
        return;
    }
    let started = std::time::Instant::now();
    let steps_before = world.resource::<PhysicsClock>().steps;
    let capped_before = world.resource::<Solver>().scratch.implicit.capped_steps;
    if world.resource::<Solver>().sleep.everything_asleep() {
        // Everything sleeps: no step has anything to do, so none is run; time goes on. (What
        // could wake an island, an ECS edit or a new body, arrives before this set.)
        let mut clock = world.resource_mut::<PhysicsClock>();
        clock.steps += steps;
        clock.time += steps as f64 * settings.dt;
        clock.last_tick_step_seconds = started.elapsed().as_secs_f64();
        clock.last_tick_steps = steps;
        return;
    }
    world.schedule_scope(PhysicsStep, |world, schedule| match settings.on_blow_up {
        BlowUpPolicy::Stop => {
            for _ in 0..steps {
                let parts = substeps_for_speed(world.resource::<Solver>(), settings.dt);
                let blown_up = !step_in_parts(world, schedule, &settings, parts, false);
                let mut clock = world.resource_mut::<PhysicsClock>();
                clock.steps += 1;
                clock.time += settings.dt;
                if blown_up {
                    clock.blown_up_at_step = Some(clock.steps);
                    warn!(
                        "the simulation blew up at step {} (t = {:.4} s)",
                        clock.steps, clock.time
                    );
                    break;
                }
            }
        }
        BlowUpPolicy::Recover => run_recovering(world, schedule, steps, &settings),
    });
    let capped = world.resource::<Solver>().scratch.implicit.capped_steps - capped_before;
    let mut clock = world.resource_mut::<PhysicsClock>();
    clock.implicit_capped_steps += capped;
    clock.last_tick_step_seconds = started.elapsed().as_secs_f64();
    clock.last_tick_steps = clock.steps - steps_before;
}

/// Runs `steps` steps, rolling back any that blows up and retrying it in ever more substeps
/// (and never fewer than a fast ball needs).
fn run_recovering(world: &mut World, schedule: &mut Schedule, steps: u64, settings: &PhysicsSettings) {
    let mut substeps = 1u32;
    let mut implicit = false;
    let mut good = sleep::StepSnapshot::default();
    for _ in 0..steps {
        good.save(world.resource::<Solver>());
        loop {
            let parts = substeps.max(substeps_for_speed(world.resource::<Solver>(), settings.dt));
            if step_in_parts(world, schedule, settings, parts, implicit) {
                break;
            }
            // Roll back to the state before this step, who sleeps included, and take it smaller.
            good.restore(&mut world.resource_mut::<Solver>());
            {
                let mut clock = world.resource_mut::<PhysicsClock>();
                clock.recoveries += 1;
                clock.last_recovery_tick = Some(clock.ticks);
            }
            if implicit {
                // Even implicit Euler blew up: keep the last good state and stop this tick.
                warn!("a step blew up even with implicit Euler; the state is held at the last good one");
                return;
            }
            if substeps < MAX_RECOVERY_SUBSTEPS {
                substeps *= 2;
            } else {
                implicit = true;
                substeps = 1;
            }
        }
        let mut clock = world.resource_mut::<PhysicsClock>();
        clock.steps += 1;
        clock.time += settings.dt;
    }
}

/// One step of `settings.dt` as `parts` substeps (with implicit Euler if `implicit`); false if
/// any substep blew up.
fn step_in_parts(
    world: &mut World,
    schedule: &mut Schedule,
    settings: &PhysicsSettings,
    parts: u32,
    implicit: bool,
) -> bool {
    *world.resource_mut::<CurrentStep>() = CurrentStep {
        dt: settings.dt / parts as f64,
        integrator: if implicit {
            Integrator::ImplicitEuler
        } else {
            settings.integrator
        },
    };
    for _ in 0..parts {
        schedule.run(world);
        if world.resource::<Solver>().is_blown_up() {
            return false;
        }
    }
    true
}
