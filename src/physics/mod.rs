//! The physics plugin: a mass-spring net and balls, stepped at their own dt inside Bevy's fixed
//! timestep. It imports no window, renderer or UI, so the game, the headless CLI and the tests all
//! run this same plugin.
//!
//! | module | what lives there |
//! | --- | --- |
//! | `settings` | `PhysicsSettings`: dt, integrator, gravity, what a blow-up does, sleeping |
//! | `clock` | `PhysicsClock`: simulated time, steps taken, steps per fixed tick |
//! | `components` | `Particle`, `Ball`, `Spring` and the small state components |
//! | `forces` | the force formulas and Jacobians, as pure functions |
//! | `air` | drag and Magnus lift on a ball, where a scene has air |
//! | `model` | `MassSpringModel`: what a system is (masses, springs, shapes, settings), unchanged by a step |
//! | `state` | `PhysicsState`: the compact arrays the hot loop runs on (positions, velocities, forces) |
//! | `islands` | who sleeps, the inverse masses a step moves the bodies with, the wake-up |
//! | `total_force` | the total force on every body at a state, and the energy |
//! | `springs/` | every spring's force at a state: the layout, the loops per CPU level, the threads |
//! | `sync` | ECS to the physics state and back, once per fixed tick |
//! | `step` | one step (forces, integrate, contacts, sleep), its substeps and its recovery |
//! | `integrators/` | explicit and symplectic Euler, Verlet, RK4, implicit Euler, XPBD |
//! | `stability` | the predicted largest stable dt of each explicit method |
//! | `contacts/` | floor, rim, backboard, ball-ball and ball-net contacts |
//! | `sleep` | islands at rest skip their work and wake on contact |

pub mod air;
pub mod clock;
pub mod components;
pub mod contacts;
pub mod forces;
pub mod integrators;
pub mod islands;
pub mod model;
pub mod settings;
pub mod sleep;
pub mod springs;
pub mod stability;
pub mod state;
pub mod step;
pub mod sync;
pub mod total_force;

use bevy::prelude::*;

pub use clock::{ClockMode, PhysicsClock};
pub use components::{
    AccumulatedForce, AngularVelocity, Ball, BodyOrder, LinearDrag, Mass, Orientation, Particle, Position, SolverIndex,
    Spring, SpringKind, Velocity, shell_inertia,
};
pub use integrators::Integrator;
pub use settings::{BlowUpPolicy, DEFAULT_DT, DEFAULT_GRAVITY, PhysicsSettings};
pub use state::PhysicsState;
pub use step::{CurrentStep, PhysicsStep, StepSystems, Stepper, substeps_for_speed};
pub use total_force::Energy;

/// The fixed-tick pipeline, chained in this order in `FixedUpdate` (which runs before
/// `PostUpdate`'s transform propagation):
/// 1. `SyncIn`: rebuild the solver arrays when bodies or springs changed; hand changed settings
///    to the solver; copy in every tick the positions and velocities edited since the last
///    tick's `SyncOut` (so an edit in the inspector takes effect on the next step).
/// 2. `Step`: run this tick's physics steps; each is one run of [`PhysicsStep`].
/// 3. `SyncOut`: write positions, velocities and forces back to the components, and the balls'
///    impacts of the tick as `contacts::BallImpact` messages.
/// 4. `WriteTransforms`: copy finite positions into `Transform` for rendering.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhysicsSystems {
    SyncIn,
    Step,
    SyncOut,
    WriteTransforms,
}

/// Everything the simulation needs, for the game, the CLI and the tests alike.
pub struct PhysicsPlugin;

impl Plugin for PhysicsPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<Position>()
            .register_type::<Velocity>()
            .register_type::<AngularVelocity>()
            .register_type::<Orientation>()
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
            .add_message::<contacts::BallImpact>()
            .init_resource::<PhysicsSettings>()
            .init_resource::<PhysicsClock>()
            .init_resource::<clock::PipelineTimer>()
            .init_resource::<PhysicsState>()
            .init_resource::<sync::SolverLayout>()
            .init_resource::<sync::NextBodyOrder>()
            .init_resource::<sync::StateWrittenAt>()
            .add_observer(sync::order_new_particle)
            .add_observer(sync::order_new_ball)
            .add_plugins(step::StepPlugin);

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
                // once when nothing changed, as does the settings' hand-over; the state copy runs
                // every tick, over the bodies edited since the last copy out.
                (
                    clock::start_pipeline_timer,
                    sync::rebuild_solver,
                    sync::copy_settings_in,
                    sync::copy_state_in,
                )
                    .chain()
                    .in_set(PhysicsSystems::SyncIn),
                step::run_physics_steps.in_set(PhysicsSystems::Step),
                sync::copy_state_out.in_set(PhysicsSystems::SyncOut),
                (sync::write_transforms, clock::stop_pipeline_timer)
                    .chain()
                    .in_set(PhysicsSystems::WriteTransforms),
            ),
        );
    }
}
