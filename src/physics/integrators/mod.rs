//! The six time integrators, chosen at run time through [`Integrator`] in `PhysicsSettings`.
//!
//! Each advances the solver arrays by one step of `dt`, starting from the force the
//! `StepSystems::Forces` stage left in `PhysicsState::force` (the force at the start of the step), and
//! re-evaluating the forces as often as its method needs.
//!
//! | method | forces per step | order | stable for |
//! | --- | --- | --- | --- |
//! | explicit Euler | 1 | 1 | dt below its bound, and only with damping |
//! | symplectic Euler | 1 | 1 | dt below about 2/omega_max |
//! | velocity Verlet | 2 | 2 | dt below about 2/omega_max |
//! | RK4 | 4 | 4 | dt below about 2.8/omega_max |
//! | implicit Euler | 1 + CG | 1 | any dt |
//! | XPBD | `substeps` (forces but the springs, and one projection of each) | 1 | any dt |

mod buffers;
pub mod explicit_euler;
pub mod implicit_euler;
pub mod rk4;
mod scratch;
pub mod symplectic_euler;
pub mod verlet;
pub mod xpbd;

pub use scratch::IntegratorScratch;

use std::fmt;
use std::str::FromStr;

use bevy::prelude::Reflect;

use super::state::PhysicsState;

/// Which time integrator advances the system.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Integrator {
    /// Forward Euler: position from the old velocity, velocity from the old force.
    ExplicitEuler,
    /// Semi-implicit Euler: velocity first, then position from the new velocity (the seed's
    /// "Euler": "I set velocity first, then set new position").
    SymplecticEuler,
    /// Velocity Verlet, second order; exactly symplectic when the forces do not depend on velocity.
    Verlet,
    /// The classic 4-stage Runge-Kutta over the whole coupled state, as in the seed.
    #[default]
    Rk4,
    /// Backward Euler linearized once per step and solved with conjugate gradient (Baraff & Witkin 1998).
    ImplicitEuler,
    /// Extended position-based dynamics in small substeps (Macklin et al. 2016, 2019): what games use.
    Xpbd,
}

impl Integrator {
    pub const ALL: [Integrator; 6] = [
        Integrator::ExplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::Verlet,
        Integrator::Rk4,
        Integrator::ImplicitEuler,
        Integrator::Xpbd,
    ];

    /// The methods whose largest stable dt is bounded (all but implicit Euler and XPBD).
    pub const EXPLICIT: [Integrator; 4] = [
        Integrator::ExplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::Verlet,
        Integrator::Rk4,
    ];

    /// The name used on the command line and in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::Verlet => "verlet",
            Integrator::Rk4 => "rk4",
            Integrator::ImplicitEuler => "implicit-euler",
            Integrator::Xpbd => "xpbd",
        }
    }

    /// The global order of accuracy: the error falls as dt^order.
    pub fn order(self) -> u32 {
        match self {
            Integrator::ExplicitEuler | Integrator::SymplecticEuler | Integrator::ImplicitEuler | Integrator::Xpbd => 1,
            Integrator::Verlet => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// One of [`Integrator::EXPLICIT`]: a method with a largest stable dt. (Implicit Euler and
    /// XPBD have none: both treat the springs implicitly.)
    pub fn is_explicit(self) -> bool {
        Integrator::EXPLICIT.contains(&self)
    }
}

/// Serialized by its command-line name.
impl serde::Serialize for Integrator {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error for a name that is not one of [`Integrator::ALL`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownIntegrator(pub String);

impl fmt::Display for UnknownIntegrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<_> = Integrator::ALL.iter().map(|i| i.name()).collect();
        write!(
            f,
            "unknown integrator `{}` (expected one of: {})",
            self.0,
            names.join(", ")
        )
    }
}

impl std::error::Error for UnknownIntegrator {}

impl FromStr for Integrator {
    type Err = UnknownIntegrator;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Integrator::ALL
            .into_iter()
            .find(|i| i.name() == name)
            .ok_or_else(|| UnknownIntegrator(name.to_owned()))
    }
}

/// Advances `solver` by one step of `dt` with `integrator` (XPBD in `xpbd_substeps` substeps).
/// `solver.force` must hold the force at the current state. Nothing to do when everything sleeps.
pub fn integrate(
    integrator: Integrator,
    solver: &mut PhysicsState,
    scratch: &mut IntegratorScratch,
    dt: f64,
    xpbd_substeps: u32,
) {
    if solver.sleep.everything_asleep() {
        return;
    }
    match integrator {
        Integrator::ExplicitEuler => explicit_euler::step(solver, dt),
        Integrator::SymplecticEuler => symplectic_euler::step(solver, dt),
        Integrator::Verlet => verlet::step(solver, scratch, dt),
        Integrator::Rk4 => rk4::step(solver, scratch, dt),
        Integrator::ImplicitEuler => implicit_euler::step(solver, &mut scratch.implicit, dt),
        Integrator::Xpbd => xpbd::step(solver, scratch, dt, xpbd_substeps),
    }
    // No torque acts on a ball between contacts: its spin is constant through the step, and its
    // orientation turns by it exactly, whichever method moved the centres.
    solver.turn_balls(dt);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for integrator in Integrator::ALL {
            assert_eq!(integrator.name().parse::<Integrator>(), Ok(integrator));
        }
        let err = "euler".parse::<Integrator>().unwrap_err().to_string();
        assert!(err.contains("`euler`") && err.contains("rk4"), "{err}");
    }
}
