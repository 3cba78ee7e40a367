//! The measured convergence order of each integrator on the goal net (no contacts), against a
//! reference run of RK4 at a step far below the sweep.

mod common;

use common::{goal_net, rms_difference, run};
use swish::physics::Integrator;

/// Simulated time of every run, s: long enough for the net to start falling under gravity and
/// its fast (overdamped) modes to settle, short enough to keep the test quick.
const DURATION: f64 = 0.1;

fn final_positions(integrator: Integrator, dt: f64) -> Vec<bevy::math::DVec3> {
    let steps = (DURATION / dt).round() as u64;
    run(&goal_net(integrator, dt), steps).solver().position.clone()
}

/// log2 of the error ratio between dt and dt/2, with the errors.
fn measured_order(integrator: Integrator, dt: f64, reference: &[bevy::math::DVec3]) -> (f64, f64, f64) {
    let coarse = rms_difference(&final_positions(integrator, dt), reference);
    let fine = rms_difference(&final_positions(integrator, dt / 2.0), reference);
    ((coarse / fine).log2(), coarse, fine)
}

#[test]
fn each_method_converges_at_its_theoretical_order() {
    let reference = final_positions(Integrator::Rk4, 1.0 / 64_000.0);
    // Each method in its asymptotic range: below its stability bound (about 0.8 ms here for the
    // explicit methods) and above where round-off takes over.
    let cases = [
        (Integrator::ExplicitEuler, 0.25e-3),
        (Integrator::SymplecticEuler, 0.25e-3),
        (Integrator::Verlet, 0.25e-3),
        (Integrator::Rk4, 0.25e-3),
        (Integrator::ImplicitEuler, 0.25e-3),
    ];
    let mut report = String::new();
    let mut failed = false;
    for (integrator, dt) in cases {
        let (order, coarse, fine) = measured_order(integrator, dt, &reference);
        let expected = integrator.order() as f64;
        report += &format!(
            "{integrator}: order {order:.3} (expected {expected}), errors {coarse:.3e} at {dt} s, {fine:.3e} at {} s\n",
            dt / 2.0
        );
        failed |= (order - expected).abs() > 0.15;
    }
    println!("{report}");
    assert!(!failed, "measured orders off by more than 0.15:\n{report}");
}
