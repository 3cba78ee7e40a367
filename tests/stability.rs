//! Stability where the methods fail: the predicted dt_max against real runs on the goal net.

mod common;

use common::goal_net;
use swish::lab;
use swish::physics::Integrator;

const HORIZON: f64 = 10.0;

#[test]
fn explicit_methods_hold_below_their_predicted_bound_and_blow_up_above_it() {
    let scene = goal_net(Integrator::Rk4, 0.001);
    let prediction = lab::predict(&scene);
    for integrator in Integrator::EXPLICIT {
        let dt_max = prediction.dt_max(integrator);
        assert!(
            dt_max > 1e-4 && dt_max < 1e-2,
            "{integrator}: predicted dt_max {dt_max} s is implausible"
        );
        assert!(
            lab::stays_bounded(&scene, integrator, 0.9 * dt_max, HORIZON),
            "{integrator} blew up at 0.9 x its predicted dt_max ({} ms)",
            dt_max * 1e3
        );
        assert!(
            !lab::stays_bounded(&scene, integrator, 1.2 * dt_max, HORIZON),
            "{integrator} stayed bounded at 1.2 x its predicted dt_max ({} ms)",
            dt_max * 1e3
        );
    }
}

#[test]
fn implicit_euler_holds_at_twenty_times_the_explicit_euler_bound() {
    let scene = goal_net(Integrator::ImplicitEuler, 0.001);
    let prediction = lab::predict(&scene);
    let dt = 20.0 * prediction.dt_max(Integrator::ExplicitEuler);
    assert_eq!(prediction.dt_max(Integrator::ImplicitEuler), f64::INFINITY);
    assert!(
        lab::stays_bounded(&scene, Integrator::ImplicitEuler, dt, HORIZON),
        "implicit Euler blew up at dt = {dt} s"
    );
}
