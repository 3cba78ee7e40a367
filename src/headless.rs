//! A minimal app around the physics plugin (no window, renderer or UI), stepped an exact number
//! of physics steps at a time: what the CLI and the tests run.

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use serde::Serialize;

use crate::physics::{ClockMode, Energy, PhysicsClock, PhysicsPlugin, PhysicsSettings, PhysicsState};
use crate::scene::{self, SceneDescription};

/// `MinimalPlugins` plus the physics plugin; each `update` runs exactly one fixed tick, every
/// schedule on one thread (see [`run_schedules_on_one_thread`]).
pub fn minimal_app() -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, PhysicsPlugin))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    run_schedules_on_one_thread(&mut app);
    app
}

/// Gives every schedule of `app` the single-threaded executor. A headless app's schedules hold
/// a few small systems each, and the fixed tick's are one chain (`PhysicsSystems`): threads have
/// nothing to overlap, and waking them costs more than the systems (`swish bench`'s app column
/// shows what the schedules cost around the physics).
pub fn run_schedules_on_one_thread(app: &mut App) {
    let mut schedules = app.world_mut().resource_mut::<bevy::ecs::schedule::Schedules>();
    for (_, schedule) in schedules.iter_mut() {
        // `new`, not `default`: the derived default never applies the systems' commands at the
        // end of the schedule (the controls tests fail with it: the shooter is never inserted).
        schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
    }
}

/// A scene running in a minimal app.
pub struct HeadlessSim {
    pub app: App,
    pub scene_name: String,
}

impl HeadlessSim {
    /// Spawns `scene` and runs one tick with no physics steps, so the solver is laid out.
    pub fn new(scene: &SceneDescription) -> Self {
        Self::new_with(scene, |_| {})
    }

    /// As [`HeadlessSim::new`], with more plugins or resources added by `extend` before the
    /// scene is spawned (the game's rules, for headless shots).
    pub fn new_with(scene: &SceneDescription, extend: impl FnOnce(&mut App)) -> Self {
        let mut app = minimal_app();
        extend(&mut app);
        run_schedules_on_one_thread(&mut app); // and those `extend` added
        scene::spawn(app.world_mut(), scene);
        let mut sim = Self {
            app,
            scene_name: scene.name.clone(),
        };
        sim.run_steps(0);
        sim
    }

    pub fn world(&self) -> &World {
        self.app.world()
    }

    pub fn world_mut(&mut self) -> &mut World {
        self.app.world_mut()
    }

    pub fn settings_mut(&mut self) -> Mut<'_, PhysicsSettings> {
        self.app.world_mut().resource_mut::<PhysicsSettings>()
    }

    pub fn solver(&self) -> &PhysicsState {
        self.app.world().resource::<PhysicsState>()
    }

    pub fn clock(&self) -> &PhysicsClock {
        self.app.world().resource::<PhysicsClock>()
    }

    /// False once the state has gone non-finite or too fast.
    pub fn is_stable(&self) -> bool {
        self.clock().blown_up_at_step.is_none()
    }

    /// Runs `steps` physics steps through the plugin's fixed-tick systems (fewer if the state
    /// blows up: stepping stops there) and returns how many ran. Always runs at least one tick.
    pub fn run_steps(&mut self, steps: u64) -> u64 {
        let start = self.clock().steps;
        let ticks_before = self.clock().ticks;
        self.app.world_mut().resource_mut::<PhysicsClock>().mode = ClockMode::Manual { pending_steps: steps };
        // The first update of an app may run no fixed tick; every later one runs exactly one.
        for _ in 0..3 {
            self.app.update();
            let clock = self.clock();
            let done = matches!(clock.mode, ClockMode::Manual { pending_steps: 0 }) || clock.blown_up_at_step.is_some();
            if done && clock.ticks > ticks_before {
                break;
            }
        }
        self.app.world_mut().resource_mut::<PhysicsClock>().mode = ClockMode::Manual { pending_steps: 0 };
        self.clock().steps - start
    }

    /// The state as the CLI prints it.
    pub fn snapshot(&self) -> Snapshot {
        let solver = self.solver();
        let settings = self.app.world().resource::<PhysicsSettings>();
        let clock = self.clock();
        let model = &solver.model;
        let particles = (0..model.particle_count)
            .map(|i| ParticleState {
                pos: solver.position[i].to_array(),
                vel: solver.velocity[i].to_array(),
                pinned: model.is_pinned(i),
            })
            .collect();
        let balls = (0..model.ball_radius.len())
            .map(|b| (b, model.ball_body(b)))
            .map(|(b, i)| BallState {
                pos: solver.position[i].to_array(),
                vel: solver.velocity[i].to_array(),
                angular_velocity: solver.angular_velocity[b].to_array(),
                radius: model.ball_radius[b],
                mass: model.mass[i],
            })
            .collect();
        Snapshot {
            scene: self.scene_name.clone(),
            integrator: settings.integrator.name().to_owned(),
            dt: settings.dt,
            steps: clock.steps,
            time: clock.time,
            stable: clock.blown_up_at_step.is_none(),
            implicit_capped_steps: clock.implicit_capped_steps,
            particles,
            balls,
            energy: solver.energy(),
        }
    }
}

/// The JSON object `swish simulate` writes.
#[derive(Debug, Clone, Serialize)]
pub struct Snapshot {
    pub scene: String,
    pub integrator: String,
    pub dt: f64,
    pub steps: u64,
    pub time: f64,
    pub stable: bool,
    /// Implicit Euler steps whose linear solve stopped at its iteration cap (0 for the other
    /// methods, and for implicit Euler whenever it converged).
    pub implicit_capped_steps: u64,
    pub particles: Vec<ParticleState>,
    pub balls: Vec<BallState>,
    pub energy: Energy,
}

#[derive(Debug, Clone, Serialize)]
pub struct ParticleState {
    pub pos: [f64; 3],
    pub vel: [f64; 3],
    pub pinned: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct BallState {
    pub pos: [f64; 3],
    pub vel: [f64; 3],
    /// Spin, rad/s.
    pub angular_velocity: [f64; 3],
    pub radius: f64,
    pub mass: f64,
}
