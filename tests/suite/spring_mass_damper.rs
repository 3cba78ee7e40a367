//! A single spring-mass-damper in a minimal app against its closed-form solution, and a single
//! tension-only cord, which pulls or does nothing.

use crate::common::{run, spring_mass_damper};
use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::{Integrator, SpringKind};
use swish::scene::{ParticleDescription, SceneDescription, SpringDescription};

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

/// Two free 0.2 kg knots on a tension-only cord (ks 1000, kd 5, rest 0.5 m) 0.1 mm longer than
/// its rest length, closing at 1 m/s, gravity off: the damper's 5 N against the spring's 0.1 N
/// would push them apart, but a cord only pulls. It goes slack, and they coast on at 0.5 m/s
/// each until it pulls taut again, one second later, with them swapped.
///
/// Fails when the tension is not clamped at zero (the cord's coefficient left as a two-way
/// spring's when it is not shorter than its rest length): they leave at 0.4755 m/s.
#[test]
fn a_taut_cord_whose_ends_close_fast_goes_slack_instead_of_pushing() {
    let knot = |x: f64, vx: f64| ParticleDescription {
        name: format!("knot at {x}"),
        position: DVec3::new(x, 0.0, 0.0),
        velocity: DVec3::new(vx, 0.0, 0.0),
        mass: 0.2,
        pinned: false,
        drag: 0.0,
    };
    for integrator in Integrator::ALL {
        let mut scene = SceneDescription::empty("closing cord");
        scene.gravity = DVec3::ZERO;
        scene.integrator = integrator;
        scene.particles = vec![knot(-0.25005, 0.5), knot(0.25005, -0.5)];
        scene.springs = vec![SpringDescription {
            a: 0,
            b: 1,
            rest_length: 0.5,
            stiffness: 1000.0,
            damping: 5.0,
            kind: SpringKind::Structural,
            tension_only: true,
        }];
        let mut sim = HeadlessSim::new(&scene);
        // Every step of the 0.9 s before the cord is taut again (with the knots crossed).
        for step in 0..900 {
            sim.run_steps(1);
            let v = &sim.solver().velocity;
            assert!(
                (v[0].x - 0.5).abs() < 1e-12 && (v[1].x + 0.5).abs() < 1e-12,
                "{integrator}, step {step}: the cord pushed its ends: {} and {} m/s",
                v[0].x,
                v[1].x
            );
        }
    }
}
