//! A single spring-mass-damper in a minimal app against its closed-form solution.

mod common;

use common::{run, spring_mass_damper};
use swish::physics::Integrator;

const MASS: f64 = 1.0;
const STIFFNESS: f64 = 100.0; // omega_0 = 10 rad/s
const DAMPING: f64 = 1.0; // zeta = 0.05, underdamped
const REST: f64 = 1.0;
const DISPLACEMENT: f64 = 0.1;

/// The exact displacement from rest of the underdamped oscillator released from rest.
fn exact_displacement(t: f64) -> f64 {
    let omega0 = (STIFFNESS / MASS).sqrt();
    let zeta = DAMPING / (2.0 * (STIFFNESS * MASS).sqrt());
    let omega_d = omega0 * (1.0 - zeta * zeta).sqrt();
    let decay = (-zeta * omega0 * t).exp();
    decay * DISPLACEMENT * ((omega_d * t).cos() + zeta * omega0 / omega_d * (omega_d * t).sin())
}

/// |numeric - exact| displacement after 1 s, relative to the initial displacement.
fn relative_error_after_one_second(integrator: Integrator, dt: f64) -> f64 {
    let mut scene = spring_mass_damper(MASS, STIFFNESS, DAMPING, REST, DISPLACEMENT);
    scene.integrator = integrator;
    scene.dt = dt;
    let steps = (1.0 / dt).round() as u64;
    let sim = run(&scene, steps);
    let bob = sim.solver().position[1];
    assert!(
        bob.y == 0.0 && bob.z == 0.0,
        "the motion stays on the spring's axis, got {bob}"
    );
    let numeric = bob.x - REST;
    (numeric - exact_displacement(1.0)).abs() / DISPLACEMENT
}

#[test]
fn rk4_matches_the_closed_form_to_1e_8_after_one_second() {
    let error = relative_error_after_one_second(Integrator::Rk4, 0.001);
    assert!(
        error < 1e-8,
        "RK4 at dt = 1 ms is off by {error:e} (relative) after 1 s"
    );
}

#[test]
fn every_method_gets_closer_as_dt_halves() {
    for integrator in Integrator::ALL {
        let errors: Vec<f64> = [0.002, 0.001, 0.0005]
            .iter()
            .map(|&dt| relative_error_after_one_second(integrator, dt))
            .collect();
        for pair in errors.windows(2) {
            assert!(
                pair[1] < pair[0],
                "{integrator}: error did not fall as dt halved: {errors:?}"
            );
        }
        // And by about the method's order: the ratio is 2^order, within a generous factor.
        let ratio = errors[1] / errors[2];
        let expected = 2f64.powi(integrator.order() as i32);
        assert!(
            ratio > expected * 0.7 && ratio < expected * 1.4,
            "{integrator}: error ratio {ratio} for halving dt, expected about {expected}"
        );
    }
}
