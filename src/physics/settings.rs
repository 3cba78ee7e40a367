//! How the simulation is stepped and what shapes its forces: the `PhysicsSettings` resource, the
//! one place each setting lives (the scene sets it, the overlay and the tests edit it, and
//! `sync::copy_settings_in` hands what the array code reads to the solver's model).

use bevy::math::DVec3;
use bevy::prelude::*;

use super::Integrator;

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
    /// Substeps of each step with XPBD (one constraint projection each).
    pub xpbd_substeps: u32,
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
    /// Threads for the spring loop of a system of [`super::springs::TWO_THREADS_FROM`] springs or
    /// more: 2 (the default) or 1. The results are the same either way, bit for bit.
    pub force_threads: u32,
    /// Which CPU level the spring loops run at: the widest this CPU has unless set
    /// (`springs::SpringKernel`). The results are the same at every level, bit for bit.
    pub spring_kernel: super::springs::SpringKernel,
    /// Drag and lift on the balls (`air.rs`); none unless the scene has air.
    pub air: Option<super::air::Air>,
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

impl Default for PhysicsSettings {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            integrator: Integrator::default(),
            xpbd_substeps: super::integrators::xpbd::DEFAULT_SUBSTEPS,
            gravity: DEFAULT_GRAVITY,
            max_steps_per_tick: 200,
            on_blow_up: BlowUpPolicy::Stop,
            sleeping: false,
            force_threads: 2,
            spring_kernel: super::springs::SpringKernel::fastest(),
            air: None,
        }
    }
}
