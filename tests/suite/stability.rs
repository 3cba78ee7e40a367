//! Stability where the methods fail: the predicted dt_max against real runs on the goal net, and
//! implicit Euler far past the explicit bounds on the goal net and on the smooth hoop.

use crate::common::goal_net;
use swish::lab;
use swish::physics::Integrator;

const HORIZON: f64 = 10.0;

/// Each explicit method on the seed's goal net stays bounded for 10 s at 0.97 times its
/// predicted dt_max and blows up within 10 s at 1.03 times it: the prediction is the real edge
/// to 3%.
///
/// Fails when the prediction gets the dampers wrong (`Matrix::Damping` at half the springs'
/// damping: kd = 50 binds the goal net through its most damped mode), by far more than 3%.
#[test]
fn explicit_methods_hold_below_their_predicted_bound_and_blow_up_above_it() {
    let scene = goal_net(Integrator::Rk4, 0.001);
    let prediction = lab::predict(&scene);
    for integrator in Integrator::EXPLICIT {
        let dt_max = prediction.dt_max(integrator);
        assert!(
            lab::stays_bounded(&scene, integrator, 0.97 * dt_max, HORIZON),
            "{integrator} blew up at 0.97 x its predicted dt_max ({} ms)",
            dt_max * 1e3
        );
        assert!(
            !lab::stays_bounded(&scene, integrator, 1.03 * dt_max, HORIZON),
            "{integrator} stayed bounded at 1.03 x its predicted dt_max ({} ms)",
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

/// Implicit Euler's claim, "bounded at any dt", where it matters: the game's net (`hoop-fine`,
/// tension-only cords whose slack and taut switches its one Newton step cannot see coming),
/// with gravity and its ball dropped through it, at 16 and 20 ms (64 and 80 times the game's
/// dt). At every step nothing blows up, no knot strays more than 0.5 m from where it hung and no
/// cord is stretched past 3.5 times its rest length;
/// the ball goes down through the rim and out of the bottom of the net. Bounded is all it is: a
/// cord slack at the start of a step is not in that step's linearization, so one that pulls
/// taut during it overshoots: cords reach about 2.6 times their rest length for a step at 16 ms
/// and 2.5 times at 20 ms (printed below).
///
/// Fails when the springs are left out of the linear system (`apply_system` with the mass
/// alone: then the step is symplectic Euler, far past its bound): it blows up.
#[test]
fn implicit_euler_holds_the_games_net_with_a_ball_through_it_at_sixteen_and_twenty_ms() {
    use swish::scene::builtin::{self, court};
    let rim = court::rim_center();
    for dt in [0.016, 0.020] {
        let mut scene = builtin::hoop_fine();
        scene.integrator = Integrator::ImplicitEuler;
        scene.dt = dt;
        let mut sim = swish::headless::HeadlessSim::new(&scene);
        let ball = sim.solver().model.particle_count;
        let hanging = sim.solver().position[..ball].to_vec();
        let (mut longest, mut strayed, mut lowest): (f64, f64, f64) = (0.0, 0.0, f64::INFINITY);
        for _ in 0..(1.5 / dt).round() as u32 {
            sim.run_steps(1);
            assert!(sim.is_stable(), "implicit Euler blew up at {dt} s on hoop-fine");
            let solver = sim.solver();
            longest = longest.max(solver.longest_spring_stretch());
            strayed = solver.position[..ball]
                .iter()
                .zip(&hanging)
                .map(|(a, b)| a.distance(*b))
                .fold(strayed, f64::max);
            let centre = solver.position[ball];
            if centre.y > rim.y - 0.5 {
                let off_axis = (centre - rim).with_y(0.0).length();
                assert!(
                    off_axis < court::RIM_INNER_RADIUS,
                    "at {dt} s the ball left the net's axis above its bottom: {centre}"
                );
            }
            lowest = lowest.min(centre.y);
        }
        println!(
            "implicit Euler at {dt} s on hoop-fine: longest cord {longest:.2} x rest, a knot {strayed:.3} m from its place"
        );
        assert!(strayed < 0.5, "at {dt} s a knot went {strayed} m from where it hung");
        assert!(
            longest < 3.5,
            "at {dt} s a cord overshot to {longest:.2} times its rest length (2.6 at 16 ms, 2.5 at 20)"
        );
        assert!(
            lowest < rim.y - 0.5 - court::BALL_RADIUS,
            "at {dt} s the ball never came out of the bottom of the net (lowest {lowest} m)"
        );
    }
}

/// A step whose conjugate gradient stops at its iteration cap is counted in `PhysicsClock` (and
/// so in `swish simulate`'s JSON): a chain of 3000 knots at 1e9 N/m and 20 ms needs far more
/// than the cap, every step; the same chain at 1e3 N/m converges, none counted.
///
/// Fails when the tick does not add the solver's capped steps to the clock.
#[test]
fn implicit_euler_steps_at_the_iteration_cap_are_counted_in_the_clock() {
    use bevy::math::DVec3;
    use swish::physics::SpringKind;
    use swish::scene::{ParticleDescription, SceneDescription, SpringDescription};
    let chain = |stiffness: f64| {
        let mut scene = SceneDescription::empty("hanging chain");
        scene.integrator = Integrator::ImplicitEuler;
        scene.dt = 0.02;
        scene.particles = (0..3000)
            .map(|i| ParticleDescription {
                name: format!("knot {i}"),
                position: DVec3::new(0.0, -0.01 * i as f64, 0.0),
                velocity: DVec3::ZERO,
                mass: 0.01,
                pinned: i == 0,
                drag: 0.0,
            })
            .collect();
        scene.springs = (1..3000)
            .map(|i| SpringDescription {
                a: i - 1,
                b: i,
                rest_length: 0.01,
                stiffness,
                damping: 0.0,
                kind: SpringKind::Structural,
                tension_only: false,
            })
            .collect();
        scene
    };
    let mut stiff = swish::headless::HeadlessSim::new(&chain(1e9));
    stiff.run_steps(3);
    assert_eq!(stiff.clock().implicit_capped_steps, 3, "every stiff step hit the cap");
    let mut soft = swish::headless::HeadlessSim::new(&chain(1e3));
    soft.run_steps(3);
    assert_eq!(soft.clock().implicit_capped_steps, 0, "the soft chain converges");
}
