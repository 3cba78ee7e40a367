//! Stability where the methods fail: the predicted dt_max against real runs on the goal net, and
//! implicit Euler far past the explicit bounds on the goal net and on the smooth hoop.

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

/// The smooth hoop's penalty contact is in implicit Euler's linearization: at 16 ms (25 times
/// RK4's bound on that hoop) it holds the ball in the net, where leaving the contact out of its
/// Jacobian blew it up. (It damps: at 0.55 s its ball is still in the net's bottom, which RK4's
/// leaves at 0.54 s.)
#[test]
fn implicit_euler_holds_the_smooth_hoops_ball_in_the_net_at_sixteen_ms() {
    use swish::lab::work_precision::{initial_solver, run_for};
    let horizon = swish::lab::charts::ChartPlan::full().hoop_smooth.horizon;
    let start = initial_solver(&swish::scene::builtin::hoop_smooth());
    let (end, blown_up) = run_for(&start, Integrator::ImplicitEuler, 0.016, horizon);
    assert!(!blown_up, "implicit Euler blew up at 16 ms on the smooth hoop");
    let knots = end.model.particle_count;
    let (ball, radius) = (end.position[knots], end.model.ball_radius[0]);
    let rim = swish::scene::builtin::court::rim_center();
    let off_axis = (ball - rim).with_y(0.0).length();
    assert!(
        ball.y < rim.y - radius && off_axis < swish::scene::builtin::court::RIM_INNER_RADIUS,
        "the ball went down through the rim: at {ball}, {off_axis:.3} m off its axis"
    );
    let stretch = end.longest_spring_stretch();
    assert!(
        stretch < 1.5,
        "no cord is torn: the longest is {stretch:.2} times its rest length"
    );
}
