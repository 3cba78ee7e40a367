//! Sleeping: a ball at rest on the floor falls asleep and costs nothing; another ball hitting it
//! wakes it (a two-way impact); a settled net sleeps and a ball dropped into it wakes it; an
//! edit through the ECS wakes what it touches; with sleeping off (the default) nothing sleeps.

use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::sleep::{Island, SLEEP_SECONDS};
use swish::physics::{PhysicsSettings, Position, Velocity};
use swish::scene::builtin::{self, court};
use swish::scene::{BallDescription, SceneDescription};

/// The hoop with one ball dropped from 0.5 m onto the floor, away from the net.
fn ball_on_the_floor() -> SceneDescription {
    let mut scene = builtin::hoop();
    scene.balls = vec![BallDescription::basketball(
        "resting",
        DVec3::new(2.0, 0.5, 4.0),
        DVec3::ZERO,
    )];
    scene
}

fn sleeping_sim(scene: &SceneDescription) -> HeadlessSim {
    let mut sim = HeadlessSim::new(scene);
    sim.settings_mut().sleeping = true;
    sim
}

#[test]
fn a_ball_at_rest_and_the_net_fall_asleep_and_the_step_does_no_work() {
    let mut sim = sleeping_sim(&ball_on_the_floor());
    // The net's knots jiggle on their tension-only cords for about 4 s before they are all
    // slower than 2 cm/s.
    let steps_to_sleep = ((5.0 + SLEEP_SECONDS) / 0.001) as u64;
    sim.run_steps(steps_to_sleep);
    let b = sim.solver().model.ball_body(0);
    let solver = sim.solver();
    assert!(
        solver.sleep.is_asleep(Island::of(&solver.model, b)),
        "the ball rests and sleeps"
    );
    assert!(solver.sleep.is_asleep(Island::Net), "the settled net sleeps");
    assert!(solver.sleep.everything_asleep());
    let resting_at = solver.position[b];
    assert!(
        (resting_at.y - court::BALL_RADIUS).abs() < 2e-3,
        "on the floor: {resting_at}"
    );
    let evaluations = solver.force_evaluations;
    sim.run_steps(2000);
    let solver = sim.solver();
    assert_eq!(
        solver.force_evaluations, evaluations,
        "sleeping bodies cost no force evaluation"
    );
    assert_eq!(solver.position[b], resting_at, "and do not move (or sink)");
}

/// Everything settles with both balls on the floor apart; then the second is sent at the first
/// through the ECS. The edit wakes the second; the contact wakes the first before it is
/// resolved, so momentum passes as between two free balls of equal mass: in the step of the
/// hit, the struck ball leaves at `(1 + e) / 2` of the striker's speed and the striker keeps
/// `(1 - e) / 2` of it (e = 0.8 between balls), to within what the floor's friction takes in a
/// step.
///
/// Fails when the contact does not wake the sleeping ball (the ball-ball `wake_island` calls in
/// `contacts::resolve_all` removed): it is hit as a static body, and the striker bounces back.
#[test]
fn a_ball_thrown_at_a_sleeping_ball_wakes_it_in_the_same_contact() {
    let mut scene = ball_on_the_floor();
    scene.balls.push(BallDescription::basketball(
        "striker",
        DVec3::new(0.5, 0.5, 4.0),
        DVec3::ZERO,
    ));
    let mut sim = sleeping_sim(&scene);
    sim.run_steps(6000);
    assert!(sim.solver().sleep.everything_asleep());
    let (first, striker) = (sim.solver().model.ball_body(0), sim.solver().model.ball_body(1));
    let layout = sim.world().resource::<swish::physics::sync::SolverLayout>().clone();
    let striker_entity = layout.bodies[striker];
    sim.world_mut().get_mut::<Velocity>(striker_entity).unwrap().0 = DVec3::new(4.0, 0.0, 0.0);
    let wakes = sim.solver().sleep.wakes;
    // Up to the step of the hit.
    let mut before = sim.solver().velocity[striker].x;
    for _ in 0..1000 {
        sim.run_steps(1);
        if sim.solver().velocity[first].x != 0.0 {
            break;
        }
        before = sim.solver().velocity[striker].x;
    }
    let solver = sim.solver();
    assert!(
        solver.sleep.wakes >= wakes + 2,
        "the edit woke the striker, the contact the other"
    );
    let e = swish::physics::contacts::materials::BALL_BALL.restitution;
    let friction_per_step = 2.0 * swish::physics::contacts::materials::BALL_FLOOR.friction * 9.8 * 0.001;
    let (v1, v2) = (solver.velocity[first].x, solver.velocity[striker].x);
    assert!(before > 1.0, "the striker arrives sliding at {before} m/s");
    assert!(
        (v1 - 0.5 * (1.0 + e) * before).abs() < friction_per_step,
        "the struck ball leaves at {v1} m/s; from {before} m/s, (1 + e) / 2 of it is {}",
        0.5 * (1.0 + e) * before
    );
    assert!(
        (v2 - 0.5 * (1.0 - e) * before).abs() < friction_per_step,
        "the striker keeps {v2} m/s; (1 - e) / 2 of {before} is {}",
        0.5 * (1.0 - e) * before
    );
}

#[test]
fn a_net_asleep_before_the_ball_arrives_is_woken_by_it() {
    // Everything settles, a ball lying on the floor; then the ball is put above the rim,
    // dropping (an ECS edit: it wakes the ball, not the net).
    let mut sim = sleeping_sim(&ball_on_the_floor());
    sim.run_steps(6000);
    assert!(sim.solver().sleep.everything_asleep());
    let knots_before: Vec<DVec3> = sim.solver().position[..sim.solver().model.particle_count].to_vec();
    let b = sim.solver().model.ball_body(0);
    let ball_entity = sim.world().resource::<swish::physics::sync::SolverLayout>().bodies[b];
    let mut entity = sim.world_mut().entity_mut(ball_entity);
    entity.get_mut::<Position>().unwrap().0 = court::rim_center() + DVec3::new(0.02, 0.5, 0.0);
    entity.get_mut::<Velocity>().unwrap().0 = DVec3::new(0.0, -2.0, 0.0);
    sim.run_steps(50);
    assert!(
        sim.solver().sleep.is_asleep(Island::Net),
        "the net still sleeps while the ball falls"
    );
    let wakes = sim.solver().sleep.wakes;
    sim.run_steps(500);
    let solver = sim.solver();
    assert!(solver.sleep.wakes > wakes, "the ball woke the net");
    let moved: f64 = solver.position[..solver.model.particle_count]
        .iter()
        .zip(&knots_before)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(moved > 0.02, "the ball pushed the net: a knot moved {moved} m");
    assert!(
        solver.position[b].y < court::RIM_HEIGHT - 0.45,
        "the ball went down through the net, not stuck on a frozen one: y = {}",
        solver.position[b].y
    );
}

#[test]
fn with_sleeping_off_nothing_sleeps_and_turning_it_off_wakes_everything() {
    let mut sim = HeadlessSim::new(&ball_on_the_floor());
    assert!(!sim.world().resource::<PhysicsSettings>().sleeping, "off by default");
    sim.run_steps(4000);
    assert!(!sim.solver().sleep.is_asleep(Island::Net) && !sim.solver().sleep.is_asleep(Island::Ball(0)));
    sim.settings_mut().sleeping = true;
    sim.run_steps(2000);
    assert!(sim.solver().sleep.everything_asleep());
    sim.settings_mut().sleeping = false;
    sim.run_steps(1);
    assert!(!sim.solver().sleep.is_asleep(Island::Net) && !sim.solver().sleep.is_asleep(Island::Ball(0)));
    let evaluations = sim.solver().force_evaluations;
    sim.run_steps(10);
    assert!(sim.solver().force_evaluations > evaluations);
}

/// A ball asleep on another wakes when its support wakes, in the same tick, and falls when the
/// support is sent away: it does not hover where the other ball was.
///
/// Fails when a waking island does not wake what rests on it (the `islands_touch` cascade in
/// `sleep::wake_island` removed): the top ball stays asleep 0.24 m above the floor.
#[test]
fn a_ball_asleep_on_a_ball_falls_when_its_support_is_sent_away() {
    let mut scene = SceneDescription::empty("stack");
    scene.obstacles = vec![builtin::floor(
        swish::physics::contacts::materials::BALL_FLOOR,
        swish::physics::contacts::materials::GOAL_NET,
    )];
    let r = court::BALL_RADIUS;
    scene.balls = vec![
        BallDescription::basketball("support", DVec3::new(0.0, r, 0.0), DVec3::ZERO),
        BallDescription::basketball("on top", DVec3::new(0.0, 3.0 * r, 0.0), DVec3::ZERO),
    ];
    let mut sim = sleeping_sim(&scene);
    sim.run_steps(2000);
    let (support, top) = (sim.solver().model.ball_body(0), sim.solver().model.ball_body(1));
    let solver = sim.solver();
    assert!(solver.sleep.everything_asleep(), "the stack settles and sleeps");
    assert!(
        (solver.position[top].y - 3.0 * r).abs() < 2e-3,
        "the top ball rests on the other: {}",
        solver.position[top]
    );
    let support_entity = sim.world().resource::<swish::physics::sync::SolverLayout>().bodies[support];
    sim.world_mut().get_mut::<Velocity>(support_entity).unwrap().0 = DVec3::new(3.0, 0.0, 0.0);
    sim.run_steps(1);
    let solver = sim.solver();
    assert!(
        !solver.sleep.is_asleep(Island::of(&solver.model, support))
            && !solver.sleep.is_asleep(Island::of(&solver.model, top)),
        "the edit woke the support, and the support the ball resting on it"
    );
    let mut lowest = f64::INFINITY;
    for _ in 0..600 {
        sim.run_steps(1);
        lowest = lowest.min(sim.solver().position[top].y);
    }
    assert!(
        lowest < r + 2e-3,
        "the top ball fell to the floor once its support left: its lowest was y = {lowest}"
    );
}

/// With the net asleep, the overlay's dt_max prediction is the awake net's: the sleeping knots
/// are held still only while they sleep.
///
/// Fails when the prediction runs on the sleeping model (its knots' inverse masses zero): every
/// explicit method reads an infinite dt_max.
#[test]
fn the_predicted_dt_max_is_the_nets_while_it_sleeps() {
    let mut sim = sleeping_sim(&ball_on_the_floor());
    sim.run_steps(6000);
    assert!(sim.solver().sleep.is_asleep(Island::Net), "the net sleeps");
    let asleep = sim.solver().stability_prediction();
    // The same net one step after waking up (sleeping switched off).
    sim.settings_mut().sleeping = false;
    sim.run_steps(1);
    assert!(!sim.solver().sleep.is_asleep(Island::Net));
    let awake = sim.solver().stability_prediction();
    for method in swish::physics::Integrator::EXPLICIT {
        let (now, woken) = (asleep.dt_max(method), awake.dt_max(method));
        assert!(
            now.is_finite() && (now / woken - 1.0).abs() < 0.05,
            "{method}: {now} s asleep, {woken} s awake"
        );
    }
}

/// A ball at rest on a net that is still moving elsewhere stays awake: it falls asleep only with
/// what it rests on, or the net could move away from under it and leave it hovering. Here a
/// sheet pinned all round holds a ball in its middle, and a knot near one corner is kept
/// moving (pushed through the ECS every tick), so the net never sleeps; the ball, still, does
/// not either.
///
/// Fails when a ball may fall asleep on an awake net (the `supported_by_something_awake` check
/// in `PhysicsState::update_sleep` removed): the ball sleeps after half a second of stillness.
#[test]
fn a_ball_at_rest_on_a_net_still_moving_stays_awake() {
    // An 8 x 8 sheet of 1 m, pinned all round: a trampoline.
    let mut scene = swish::lab::stability_map::test_sheet(8, 2500.0, 50.0);
    for (index, knot) in scene.particles.iter_mut().enumerate() {
        let (i, k) = (index / 8, index % 8);
        knot.pinned = i == 0 || i == 7 || k == 0 || k == 7;
    }
    let r = court::BALL_RADIUS;
    scene.balls = vec![BallDescription::basketball(
        "resting",
        DVec3::new(0.5, 2.0 + r + 0.01, 0.5),
        DVec3::ZERO,
    )];
    let mut sim = sleeping_sim(&scene);
    let corner = sim.world().resource::<swish::physics::sync::SolverLayout>().bodies[9];
    let b = sim.solver().model.ball_body(0);
    let mut slowest_for = 0.0;
    for step in 0..3000 {
        sim.world_mut().get_mut::<Velocity>(corner).unwrap().0 = DVec3::new(0.0, 0.05, 0.0);
        sim.run_steps(1);
        let solver = sim.solver();
        assert!(
            !solver.sleep.is_asleep(Island::Net),
            "step {step}: the net is kept awake"
        );
        if solver.velocity[b].length() < swish::physics::sleep::SLEEP_SPEED {
            slowest_for += 0.001;
        } else {
            slowest_for = 0.0;
        }
        assert!(
            !solver.sleep.is_asleep(Island::of(&solver.model, b)),
            "step {step}: the ball fell asleep on a net still moving"
        );
    }
    assert!(
        slowest_for > 1.0,
        "the ball rests on the sheet (still for {slowest_for} s), so only its support keeps it awake"
    );
}
