//! The instant replay in a minimal app: the shot simulated again from the state saved at its
//! release is the shot itself, step for step and bit for bit, and the present comes back as it
//! was (the balls, their shots, the score).

use bevy::math::DVec3;
use bevy::prelude::*;
use swish::game::spots::SPOTS;
use swish::game::{self, Basket, Score, Shot};
use swish::headless::HeadlessSim;
use swish::physics::{Ball, Particle, Position, Velocity};
use swish::play::flow::GameState;
use swish::play::replay::{self, ReplayBall, ReplayRun};
use swish::play::save::PlayerSettings;

use crate::common::aimed_throw;
use crate::play_app::{frame, game_in, press, state};

/// Steps since `since`, the shot's ball's position and velocity, and where the net's knots are
/// on average (the net the ball goes through moves as well).
type PathPoint = (u64, DVec3, DVec3, DVec3);

fn path_point(sim: &mut HeadlessSim, ball: Entity, since: u64) -> PathPoint {
    let steps = sim.clock().steps - since;
    let world = sim.world_mut();
    let knots: Vec<DVec3> = world
        .query_filtered::<&Position, With<Particle>>()
        .iter(world)
        .map(|p| p.0)
        .collect();
    let net = knots.iter().sum::<DVec3>() / knots.len() as f64;
    (
        steps,
        world.get::<Position>(ball).unwrap().0,
        world.get::<Velocity>(ball).unwrap().0,
        net,
    )
}

fn balls_now(sim: &mut HeadlessSim) -> Vec<(DVec3, DVec3, Option<Shot>)> {
    let world = sim.world_mut();
    let mut balls: Vec<_> = world
        .query_filtered::<(&Position, &Velocity, Option<&Shot>), With<Ball>>()
        .iter(world)
        .map(|(p, v, s)| (p.0, v.0, s.copied()))
        .collect();
    balls.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
    balls
}

/// Fails when the replay leaves out part of the state (the knots' velocities, the clock's
/// part-step, a ball already on the court), when it scores, or when the present is not put back.
#[test]
fn the_replay_is_the_shot_itself_bit_for_bit_and_the_present_comes_back() {
    let mut sim = game_in(GameState::Playing);
    sim.world_mut().resource_mut::<PlayerSettings>().replay_makes = false;
    // A ball already bouncing on the court, and the net still swinging from it.
    let release = SPOTS[0].release_point();
    let target = sim.world().resource::<Basket>().center;
    let velocity = aimed_throw(&sim, release, target, 45.0);
    game::throw_ball(sim.world_mut(), release, velocity);
    for _ in 0..70 {
        frame(&mut sim);
    }
    // The shot, thrown as the controls throw it.
    let shot_velocity = aimed_throw(&sim, release, target + DVec3::new(0.03, 0.0, 0.05), 50.0);
    let ball = game::throw_ball(sim.world_mut(), release, shot_velocity);
    replay::save_release(sim.world_mut(), ball);
    let released_at = sim.clock().steps;
    let mut shot = vec![path_point(&mut sim, ball, released_at)];
    // 83 ticks of 15.625 ms: not a whole number of 1 ms steps, so that the present's part-step
    // is not the release's.
    for _ in 0..83 {
        frame(&mut sim);
        shot.push(path_point(&mut sim, ball, released_at));
    }
    assert!(
        sim.world().get::<Shot>(ball).unwrap().made,
        "the shot goes in: its path passes the net"
    );
    let score = sim.world().resource::<Score>().clone();
    let present = balls_now(&mut sim);

    // As V does, between two frames (so that the present saved is the one just recorded).
    replay::start_replay(sim.world_mut(), GameState::Playing);
    let mut replayed = Vec::new();
    let mut came_back = None;
    // At a quarter of the speed a fixed tick comes every fourth frame.
    for _ in 0..1000 {
        frame(&mut sim);
        if let Some(run) = sim.world().get_resource::<ReplayRun>().cloned() {
            let world = sim.world_mut();
            let replay_ball = world
                .query_filtered::<Entity, With<ReplayBall>>()
                .single(world)
                .unwrap();
            replayed.push(path_point(&mut sim, replay_ball, run.started_at_step));
        } else if came_back.is_none() && !replayed.is_empty() {
            // The frame the replay ended in put the present back.
            came_back = Some(balls_now(&mut sim));
        }
        if !replayed.is_empty() && state(&sim) == GameState::Playing {
            break;
        }
    }
    // Tick for tick (the same steps since the release, so the same frames are drawn), the same
    // ball and net, bit for bit.
    let last_of_the_shot = shot.last().unwrap().0;
    let mut compared = 0;
    for again in replayed.iter().filter(|p| p.0 <= last_of_the_shot) {
        let first = shot.iter().find(|p| p.0 == again.0);
        assert!(
            first.is_some(),
            "the replay has a tick {} steps after the release, the shot none",
            again.0
        );
        assert_eq!(
            first.unwrap(),
            again,
            "{} steps after the release the replay differs from the shot",
            again.0
        );
        compared += 1;
    }
    assert!(
        compared >= 70,
        "the replay ran as long as the shot had: {compared} frames compared"
    );
    assert_eq!(
        came_back.as_ref(),
        Some(&present),
        "the balls of the present, as they were"
    );
    assert_eq!(*sim.world().resource::<Score>(), score, "nothing is scored in a replay");
    assert_eq!(
        sim.world().resource::<Time<Virtual>>().relative_speed(),
        1.0,
        "full speed again"
    );
}

/// Any key skips the replay, and the present comes back at once.
#[test]
fn any_key_skips_the_replay() {
    let mut sim = game_in(GameState::Playing);
    let release = SPOTS[0].release_point();
    let ball = game::throw_ball(sim.world_mut(), release, DVec3::new(0.0, 3.0, -3.0));
    replay::save_release(sim.world_mut(), ball);
    for _ in 0..30 {
        frame(&mut sim);
    }
    press(&mut sim, replay::KEY_REPLAY);
    frame(&mut sim);
    assert_eq!(state(&sim), GameState::Replay);
    assert_eq!(
        sim.world().resource::<Time<Virtual>>().relative_speed(),
        replay::REPLAY_SPEED as f32
    );
    press(&mut sim, KeyCode::KeyK);
    frame(&mut sim);
    assert_eq!(state(&sim), GameState::Playing, "skipped");
    assert!(!sim.world().contains_resource::<ReplayRun>());
}

/// Every knot's position, by entity.
fn knots(sim: &mut HeadlessSim) -> Vec<(Entity, DVec3)> {
    let world = sim.world_mut();
    let mut knots: Vec<_> = world
        .query_filtered::<(Entity, &Position), With<Particle>>()
        .iter(world)
        .map(|(e, p)| (e, p.0))
        .collect();
    knots.sort_by_key(|(e, _)| *e);
    knots
}

/// After a make in free play the replay starts by itself once `REPLAY_AFTER_MAKE` has passed
/// (the setting `replay_makes`, on by default), a click skips it, and the present comes back:
/// every knot where it was the moment the replay began, the score as it was, no ball thrown by
/// the click.
///
/// Fails with the replay after a make gone, the click not skipping, or the knots left where the
/// replay had them.
#[test]
fn a_make_replays_itself_a_click_skips_it_and_the_knots_come_back() {
    let mut sim = game_in(GameState::Playing);
    let release = SPOTS[0].release_point();
    let target = sim.world().resource::<Basket>().center;
    let velocity = aimed_throw(&sim, release, target, 45.0);
    let ball = game::throw_ball(sim.world_mut(), release, velocity);
    for _ in 0..400 {
        frame(&mut sim);
        if sim.world().get::<Shot>(ball).is_some_and(|s| s.made) {
            break;
        }
    }
    assert!(sim.world().get::<Shot>(ball).unwrap().made, "the aimed shot goes in");
    let score = sim.world().resource::<Score>().clone();
    let mut waited = 0.0;
    while state(&sim) != GameState::Replay {
        assert!(
            waited < replay::REPLAY_AFTER_MAKE + 0.2,
            "no replay {waited} s after the make"
        );
        frame(&mut sim);
        waited += sim.world().resource::<Time>().delta_secs_f64();
    }
    assert!(
        waited >= replay::REPLAY_AFTER_MAKE - 0.05,
        "the replay waits {} s after a make, started after {waited} s",
        replay::REPLAY_AFTER_MAKE
    );
    let run = sim.world().resource::<ReplayRun>().clone();
    let mut present: Vec<(Entity, DVec3)> = run.present.knots().iter().map(|(e, p, _)| (*e, *p)).collect();
    present.sort_by_key(|(e, _)| *e);
    for _ in 0..20 {
        frame(&mut sim);
    }
    assert_ne!(
        knots(&mut sim),
        present,
        "the replay moves the net (or this shows nothing)"
    );
    assert!(sim.clock().steps < run.ends_at_step, "still replaying");
    sim.world_mut()
        .resource_mut::<ButtonInput<MouseButton>>()
        .press(MouseButton::Left);
    frame(&mut sim);
    sim.world_mut()
        .resource_mut::<ButtonInput<MouseButton>>()
        .release(MouseButton::Left);
    assert!(
        sim.world().get_resource::<ReplayRun>().is_none(),
        "the click skipped the replay"
    );
    assert_eq!(knots(&mut sim), present, "every knot back where the replay found it");
    frame(&mut sim);
    assert_eq!(state(&sim), GameState::Playing);
    assert_eq!(*sim.world().resource::<Score>(), score);
    assert_eq!(sim.world().resource::<Score>().attempts, 1, "the click threw nothing");
}
