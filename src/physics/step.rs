//! One physics step and the loops around it: the [`PhysicsStep`] schedule (forces, integrate,
//! contacts, sleep, in that order, each stage with its own scratch), the substeps a fast body
//! needs, and the roll-back-and-retry of a step that blew up. [`Stepper`] is the same step on
//! the arrays alone, for the lab.

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::math::DVec3;
use bevy::prelude::*;

use super::contacts::{self, ContactScratch};
use super::integrators::{self, Integrator, IntegratorScratch};
use super::springs::SpringScratch;
use super::state::Motion;
use super::{BlowUpPolicy, PhysicsClock, PhysicsSettings, PhysicsState};

/// The most substeps a recovering step is cut into before implicit Euler takes over.
pub const MAX_RECOVERY_SUBSTEPS: u32 = 16;

/// No ball moves more than this fraction of its radius in one (sub)step, so none can pass
/// through a 5 cm board or a 3 mm cord between two contact checks.
pub const MAX_BALL_TRAVEL_PER_STEP: f64 = 0.5;
/// The most substeps a fast ball's step is cut into.
pub const MAX_SPEED_SUBSTEPS: u32 = 256;

/// One physics step of `dt`, run as many times per fixed tick as `PhysicsClock` says. It works
/// on the solver arrays only (no queries), in the chained sets of [`StepSystems`].
#[derive(ScheduleLabel, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PhysicsStep;

/// The stages of one physics step, chained in this order:
/// 1. `Forces`: gravity, springs and dampers at the start state, into `PhysicsState::force`.
/// 2. `Integrate`: the chosen integrator advances positions and velocities by `dt`, evaluating
///    the forces again as often as its method needs.
/// 3. `Collide`: contacts are resolved on the integrated state (after integration, whichever
///    integrator ran).
/// 4. `Sleep`: islands still for long enough fall asleep (with `CurrentStep::sleeping`, from
///    `PhysicsSettings::sleeping`).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepSystems {
    Forces,
    Integrate,
    Collide,
    Sleep,
}

/// The (sub)step the [`PhysicsStep`] schedule takes next: its dt, integrator and whether islands
/// may fall asleep. Written by `run_physics_steps` at a tick's first step and whenever the
/// (sub)step changes, from `PhysicsSettings` as the tick found them or smaller (a fast ball's
/// substeps, a recovery's retries), so that the player's settings are never touched.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct CurrentStep {
    pub dt: f64,
    pub integrator: Integrator,
    /// XPBD's substeps within this (sub)step.
    pub xpbd_substeps: u32,
    /// `PhysicsSettings::sleeping`: lets the islands at rest fall asleep.
    pub sleeping: bool,
}

impl CurrentStep {
    /// A whole step as `settings` say.
    pub fn from_settings(settings: &PhysicsSettings) -> Self {
        Self {
            dt: settings.dt,
            integrator: settings.integrator,
            xpbd_substeps: settings.xpbd_substeps,
            sleeping: settings.sleeping,
        }
    }
}

impl Default for CurrentStep {
    fn default() -> Self {
        Self::from_settings(&PhysicsSettings::default())
    }
}

/// The step schedule and its stages' scratch.
pub struct StepPlugin;

impl Plugin for StepPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<CurrentStep>().init_resource::<IntegratorScratch>();
        let mut step = Schedule::new(PhysicsStep);
        // A handful of systems on one resource, a thousand times a simulated second: threads
        // would only add overhead. Each resource a system takes is looked up on each of its runs,
        // so the stages take what they need and no more: the contacts' scratch is
        // their system's own (`Local`), and the sleep stage reads its switch from `CurrentStep`.
        step.set_executor(SingleThreadedExecutor::new());
        step.configure_sets(
            (
                StepSystems::Forces,
                StepSystems::Integrate,
                StepSystems::Collide,
                StepSystems::Sleep,
            )
                .chain(),
        );
        step.add_systems((
            compute_forces.in_set(StepSystems::Forces),
            integrate.in_set(StepSystems::Integrate),
            resolve_contacts.in_set(StepSystems::Collide),
            update_sleep.in_set(StepSystems::Sleep),
        ));
        app.add_schedule(step);
    }
}

fn compute_forces(mut solver: ResMut<PhysicsState>, mut scratch: Local<SpringScratch>) {
    solver.compute_forces(&mut scratch);
}

fn integrate(mut solver: ResMut<PhysicsState>, mut scratch: ResMut<IntegratorScratch>, step: Res<CurrentStep>) {
    integrators::integrate(step.integrator, &mut solver, &mut scratch, step.dt, step.xpbd_substeps);
}

fn resolve_contacts(mut solver: ResMut<PhysicsState>, mut scratch: Local<ContactScratch>, step: Res<CurrentStep>) {
    contacts::resolve_all(&mut solver, &mut scratch, step.dt);
}

fn update_sleep(mut solver: ResMut<PhysicsState>, step: Res<CurrentStep>) {
    solver.update_sleep(step.dt, step.sleeping);
}

/// The physics step on the solver arrays alone, with the scratch of its stages: exactly what one
/// run of the [`PhysicsStep`] schedule does, minus the scheduling (the lab's studies and the
/// benchmark's plain-array kernel run it).
#[derive(Debug, Clone)]
pub struct Stepper {
    /// The forces stage's spring scratch.
    pub springs: SpringScratch,
    pub integrator: IntegratorScratch,
    pub contacts: ContactScratch,
    /// Lets the islands at rest fall asleep (off: every step integrates everything).
    pub sleeping: bool,
    /// XPBD's substeps per step.
    pub xpbd_substeps: u32,
}

impl Default for Stepper {
    fn default() -> Self {
        Self {
            springs: SpringScratch::default(),
            integrator: IntegratorScratch::default(),
            contacts: ContactScratch::default(),
            sleeping: false,
            xpbd_substeps: integrators::xpbd::DEFAULT_SUBSTEPS,
        }
    }
}

impl Stepper {
    /// One whole step of `dt` with `integrator`: forces, integrate, contacts, sleep.
    pub fn step(&mut self, solver: &mut PhysicsState, integrator: Integrator, dt: f64) {
        solver.model.threads().scope(|| {
            solver.compute_forces(&mut self.springs);
            integrators::integrate(integrator, solver, &mut self.integrator, dt, self.xpbd_substeps);
            contacts::resolve_all(solver, &mut self.contacts, dt);
            solver.update_sleep(dt, self.sleeping);
        });
    }
}

/// How many substeps a step of `dt` needs so that no ball moves more than
/// [`MAX_BALL_TRAVEL_PER_STEP`] of its radius in one, and no knot more than that of the smallest
/// ball's (a knot snapping back faster than that could pass through a ball between two contact
/// checks): 1 at 1 ms up to 60 m/s, 10 for a 30 m/s ball at 20 ms. Without balls, 1.
pub fn substeps_for_speed(solver: &PhysicsState, dt: f64) -> u32 {
    substeps_for_motion(solver, &solver.motion(), dt)
}

/// [`substeps_for_speed`] with the knots' speed from the state's [`Motion`], already measured
/// (the balls, a few, are read again).
pub fn substeps_for_motion(solver: &PhysicsState, motion: &Motion, dt: f64) -> u32 {
    let model = &solver.model;
    let Some(smallest) = model.ball_radius.iter().copied().reduce(f64::min) else {
        return 1;
    };
    let balls = model.ball_radius.iter().enumerate().fold(0.0f64, |worst, (b, radius)| {
        let travel = solver.velocity[model.ball_body(b)].length() * dt;
        worst.max(travel / (MAX_BALL_TRAVEL_PER_STEP * radius))
    });
    let knots = motion.fastest_knot_sq.sqrt() * dt / (MAX_BALL_TRAVEL_PER_STEP * smallest);
    let worst = balls.max(knots);
    if worst.is_finite() {
        (worst.ceil() as u32).clamp(1, MAX_SPEED_SUBSTEPS)
    } else {
        1
    }
}

/// Runs this tick's physics steps, each cut into substeps when a ball is fast for its dt, stopping
/// at the first blown-up state.
pub(super) fn run_physics_steps(world: &mut World) {
    let tick_seconds = world.resource::<Time<Fixed>>().delta_secs_f64();
    let settings = world.resource::<PhysicsSettings>().clone();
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
    let capped_before = world.resource::<IntegratorScratch>().implicit.capped_steps;
    if world.resource::<PhysicsState>().sleep.everything_asleep() {
        // Everything sleeps: no step has anything to do, so none is run; time goes on. (What
        // could wake an island, an ECS edit or a new body, arrives before this set.)
        let mut clock = world.resource_mut::<PhysicsClock>();
        clock.steps += steps;
        clock.time += steps as f64 * settings.dt;
        clock.last_tick_step_seconds = started.elapsed().as_secs_f64();
        clock.last_tick_steps = steps;
        return;
    }
    let mut tick = TickSteps::starting_from(world.resource::<PhysicsClock>());
    // A large net's steps run where their halves can go to two threads (`Threads::scope`).
    let threads = world.resource::<PhysicsState>().model.threads();
    threads.scope(|| {
        world.schedule_scope(PhysicsStep, |world, schedule| match settings.on_blow_up {
            BlowUpPolicy::Stop => {
                // Each step's substeps from the state the step before it left (measured in the same
                // pass as its blow-up check); the tick's first from the state as it came in.
                let mut parts = substeps_for_speed(world.resource::<PhysicsState>(), settings.dt);
                for _ in 0..steps {
                    let after = step_in_parts(world, schedule, &mut tick, &settings, settings.integrator, parts);
                    tick.count_step(settings.dt);
                    let Some(next_parts) = after else {
                        world.resource_mut::<PhysicsClock>().blown_up_at_step = Some(tick.steps);
                        warn!("the simulation blew up at step {} (t = {:.4} s)", tick.steps, tick.time);
                        break;
                    };
                    parts = next_parts;
                }
            }
            BlowUpPolicy::Recover => run_recovering(world, schedule, &mut tick, steps, &settings),
        })
    });
    let capped = world.resource::<IntegratorScratch>().implicit.capped_steps - capped_before;
    let mut clock = world.resource_mut::<PhysicsClock>();
    (clock.steps, clock.time) = (tick.steps, tick.time);
    clock.implicit_capped_steps += capped;
    clock.last_tick_step_seconds = started.elapsed().as_secs_f64();
    clock.last_tick_steps = clock.steps - steps_before;
}

/// A tick's steps as they run: the clock's step count and time, written back to `PhysicsClock`
/// once the tick's steps are done (so a system in the step schedule reads the tick's start, as
/// `PhysicsClock::steps` says), and the (sub)step last handed to the step schedule, written to
/// `CurrentStep` only when it changes.
struct TickSteps {
    steps: u64,
    time: f64,
    handed: Option<CurrentStep>,
}

impl TickSteps {
    fn starting_from(clock: &PhysicsClock) -> Self {
        Self {
            steps: clock.steps,
            time: clock.time,
            handed: None,
        }
    }

    /// One more whole step of `dt` taken (the time summed step by step, as the clock always was).
    fn count_step(&mut self, dt: f64) {
        self.steps += 1;
        self.time += dt;
    }

    /// Makes `step` the schedule's `CurrentStep`.
    fn hand(&mut self, world: &mut World, step: CurrentStep) {
        if self.handed != Some(step) {
            *world.resource_mut::<CurrentStep>() = step;
            self.handed = Some(step);
        }
    }
}

/// Runs `steps` steps of `settings.dt` with `settings.integrator`, rolling back any that blows up
/// and retrying it in 2, 4, 8 and then 16 substeps (never fewer than a fast ball needs), and then
/// with implicit Euler.
fn run_recovering(
    world: &mut World,
    schedule: &mut Schedule,
    tick: &mut TickSteps,
    steps: u64,
    settings: &PhysicsSettings,
) {
    let (dt, integrator) = (settings.dt, settings.integrator);
    let mut substeps = 1u32;
    let mut implicit = false;
    let mut good = StepSnapshot::default();
    // The substeps the last good state needs (a fast ball's or knot's).
    let mut good_parts = substeps_for_speed(world.resource::<PhysicsState>(), dt);
    for _ in 0..steps {
        good.save(world.resource::<PhysicsState>());
        loop {
            let parts = substeps.max(good_parts);
            let method = if implicit {
                Integrator::ImplicitEuler
            } else {
                integrator
            };
            if let Some(next_parts) = step_in_parts(world, schedule, tick, settings, method, parts) {
                good_parts = next_parts;
                break;
            }
            // Roll back to the state before this step, who sleeps included, and take it smaller;
            // the failed attempt's solve is no start for the retry.
            good.restore(&mut world.resource_mut::<PhysicsState>());
            world
                .resource_mut::<IntegratorScratch>()
                .implicit
                .forget_last_solution();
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
        tick.count_step(dt);
    }
}

/// One step of `settings.dt` with `integrator` as `parts` substeps: the substeps the state after
/// it needs for the next step ([`substeps_for_motion`], from the same pass as the blow-up check),
/// or `None` if any substep blew up.
fn step_in_parts(
    world: &mut World,
    schedule: &mut Schedule,
    tick: &mut TickSteps,
    settings: &PhysicsSettings,
    integrator: Integrator,
    parts: u32,
) -> Option<u32> {
    debug_assert!(parts > 0, "a step is at least one substep");
    let step = CurrentStep {
        dt: settings.dt / parts as f64,
        integrator,
        ..CurrentStep::from_settings(settings)
    };
    tick.hand(world, step);
    for part in 1..=parts {
        schedule.run(world);
        let solver = world.resource::<PhysicsState>();
        let after = solver.motion();
        if !after.in_bounds {
            return None;
        }
        if part == parts {
            return Some(substeps_for_motion(solver, &after, settings.dt));
        }
    }
    None // no substep at all
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::math::DVec3;

    /// Seven knots at 1 m/s and two balls (radii 1/8 and 1/16 m), stepped at 1/64 s, in exact
    /// binary numbers so that each count sits on its boundary.
    fn knots_and_balls() -> PhysicsState {
        let mut solver = PhysicsState::new(DVec3::ZERO);
        for i in 0..7 {
            solver.add_particle(DVec3::new(i as f64, 1.0, 0.0), DVec3::X, 0.1, false);
        }
        solver.add_ball(DVec3::new(0.0, 3.0, 0.0), DVec3::ZERO, 0.6, 0.125);
        solver.add_ball(DVec3::new(2.0, 3.0, 0.0), DVec3::ZERO, 0.6, 0.0625);
        solver
    }

    /// Each count on its boundary, from the fastest ball or knot; a NaN or a ball too fast is out
    /// of bounds.
    #[test]
    fn the_fastest_ball_or_knot_sizes_the_substeps() {
        let dt = 1.0 / 64.0;
        let mut solver = knots_and_balls();
        assert_eq!(substeps_for_speed(&solver, dt), 1, "slow: one step");
        // 32 m/s on a radius of 1/8: 256 radii a second, 4 in the step, 8 half-radii.
        let big_ball = solver.model.ball_body(0);
        solver.velocity[big_ball] = DVec3::new(0.0, 0.0, 32.0);
        assert_eq!(substeps_for_speed(&solver, dt), 8, "exactly 8 half-radii");
        solver.velocity[big_ball].z = 33.0;
        assert_eq!(substeps_for_speed(&solver, dt), 9, "a little over 8");
        // A knot is measured against the smallest ball: 40 m/s on 1/16 is 20 half-radii, whichever
        // knot it is (0 to 3 in the whole four, 4 to 6 past them).
        for knot in 0..7 {
            let mut fast_knot = knots_and_balls();
            fast_knot.velocity[knot] = DVec3::new(0.0, -40.0, 0.0);
            assert_eq!(substeps_for_speed(&fast_knot, dt), 20, "knot {knot} at 40 m/s");
        }
        // A NaN is no speed (the blow-up check catches it), and hides no other.
        let mut nan = knots_and_balls();
        nan.velocity[1].x = f64::NAN;
        nan.velocity[5] = DVec3::new(0.0, -40.0, 0.0);
        assert!(!nan.motion().in_bounds);
        assert_eq!(substeps_for_speed(&nan, dt), 20, "the fast knot beside a NaN");
        // A ball is in the blow-up check too.
        for bad in [f64::NAN, 1001.0] {
            let mut ball = knots_and_balls();
            ball.velocity[ball.model.ball_body(1)].y = bad;
            assert!(!ball.motion().in_bounds, "a ball at {bad} m/s");
        }
        assert!(knots_and_balls().motion().in_bounds);
        // Without balls nothing can tunnel: one step, however fast the knots.
        let mut no_balls = PhysicsState::new(DVec3::ZERO);
        no_balls.add_particle(DVec3::ZERO, DVec3::new(900.0, 0.0, 0.0), 0.1, false);
        assert_eq!(substeps_for_speed(&no_balls, dt), 1);
        // And never more than the cap.
        solver.velocity[big_ball].z = 999.0;
        solver.velocity[3].y = 999.0;
        assert_eq!(substeps_for_speed(&solver, 1.0), MAX_SPEED_SUBSTEPS);
    }
}

/// What a step changes that the blow-up recovery must put back when it rolls the step back: the
/// state, who sleeps among it (an island put to sleep by the failed attempt holds its bodies).
#[derive(Debug, Clone, Default)]
pub struct StepSnapshot {
    position: Vec<DVec3>,
    velocity: Vec<DVec3>,
    angular_velocity: Vec<DVec3>,
    orientation: Vec<bevy::math::DQuat>,
    sleep: super::islands::SleepState,
}

impl StepSnapshot {
    /// Records `solver`'s state, reusing this snapshot's buffers.
    pub fn save(&mut self, solver: &PhysicsState) {
        self.position.clone_from(&solver.position);
        self.velocity.clone_from(&solver.velocity);
        self.angular_velocity.clone_from(&solver.angular_velocity);
        self.orientation.clone_from(&solver.orientation);
        self.sleep.clone_from(&solver.sleep);
    }

    /// Puts the recorded state back into `solver` (laid out as when it was saved). The count of
    /// wakes stays as it is: it counts what happened, failed attempts included.
    pub fn restore(&self, solver: &mut PhysicsState) {
        solver.position.clone_from(&self.position);
        solver.velocity.clone_from(&self.velocity);
        solver.angular_velocity.clone_from(&self.angular_velocity);
        solver.orientation.clone_from(&self.orientation);
        let wakes = solver.sleep.wakes;
        solver.sleep.clone_from(&self.sleep);
        solver.sleep.wakes = wakes;
    }
}
