//! The ECS step timed apart, and the idle scene awake and asleep.

use std::time::Instant;

use bevy::math::DVec3;
use serde::Serialize;

use super::timing::{STEPS_PER_TICK, median};
use crate::headless::HeadlessSim;
use crate::physics::{Integrator, PhysicsState, Stepper};
use crate::scene::{SceneDescription, builtin};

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
    /// in bounds (`PhysicsState::motion`), and the substeps the next step needs (`substeps_for_motion`).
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
    let run = crate::lab::with_method(scene, integrator, dt);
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
        *world.resource_mut::<PhysicsState>() = start;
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
        let scheduled = world.resource::<PhysicsState>();
        let evaluations = |solver: &PhysicsState| solver.force_evaluations - start_evaluations;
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
