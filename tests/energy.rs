//! Energy over 10 s on the goal net: conserved (to 1%) by the symplectic methods without
//! damping, gained by explicit Euler, and lost by every method once the dampers act.

mod common;

use common::goal_net;
use swish::headless::HeadlessSim;
use swish::physics::{Integrator, SEED_DT};

const DURATION: f64 = 10.0;

/// Total energy sampled every `every` steps over `DURATION`, stopping if the run blows up,
/// and the largest kinetic energy seen (the scale of the energy that sloshes around).
fn energy_history(integrator: Integrator, dt: f64, damping: f64, every: u64) -> (Vec<f64>, f64) {
    let mut scene = goal_net(integrator, dt);
    scene.springs.iter_mut().for_each(|s| s.damping = damping);
    let mut sim = HeadlessSim::new(&scene);
    let mut totals = vec![sim.solver().energy().total];
    let mut max_kinetic: f64 = 0.0;
    let steps = (DURATION / dt).round() as u64;
    let mut done = 0;
    while done < steps && sim.is_stable() {
        sim.run_steps(every.min(steps - done));
        done += every;
        if sim.is_stable() {
            let energy = sim.solver().energy();
            totals.push(energy.total);
            max_kinetic = max_kinetic.max(energy.kinetic);
        }
    }
    (totals, max_kinetic)
}

#[test]
fn without_damping_symplectic_methods_keep_energy_and_explicit_euler_gains_it() {
    for integrator in [Integrator::Verlet, Integrator::SymplecticEuler] {
        let (totals, max_kinetic) = energy_history(integrator, SEED_DT, 0.0, 100);
        assert_eq!(totals.len(), 101, "{integrator} must run the whole 10 s at dt = 1 ms");
        let start = totals[0];
        let drift = totals.iter().map(|e| (e - start).abs()).fold(0.0, f64::max);
        // Relative to the energy in motion, not to the large constant gravity offset.
        assert!(
            max_kinetic > 1.0,
            "the net must really move (max kinetic energy {max_kinetic} J)"
        );
        assert!(
            drift < 0.01 * max_kinetic,
            "{integrator}: energy drifted by {drift:.4} J, over 1% of the {max_kinetic:.3} J kinetic scale"
        );
    }

    let (totals, max_kinetic) = energy_history(Integrator::ExplicitEuler, SEED_DT, 0.0, 10);
    let gained = totals.last().unwrap() - totals[0];
    assert!(
        gained > 0.01 * max_kinetic,
        "explicit Euler must gain energy without damping: gained {gained} J"
    );
}

#[test]
fn with_damping_every_method_ends_with_less_energy_than_it_started() {
    // Each at a stable dt: half of its predicted dt_max, and implicit Euler at 5 ms, several
    // times the explicit bounds (about 0.8 ms on the goal net).
    let prediction = swish::lab::predict(&goal_net(Integrator::Rk4, SEED_DT));
    for integrator in Integrator::ALL {
        let dt = if integrator.is_explicit() {
            0.5 * prediction.dt_max(integrator)
        } else {
            5e-3
        };
        let (totals, _) = energy_history(integrator, dt, 50.0, 1000);
        let steps = (DURATION / dt).round() as u64;
        assert_eq!(
            totals.len() as u64,
            1 + steps.div_ceil(1000),
            "{integrator} must stay bounded at dt {dt}"
        );
        let (start, end) = (totals[0], *totals.last().unwrap());
        assert!(
            end < start,
            "{integrator}: energy rose from {start} J to {end} J over 10 s with damping"
        );
    }
}
