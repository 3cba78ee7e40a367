//! The scoring rules as the rulebook has them, each case built by placing a ball along a path,
//! tick by tick, through the game's own scoring system in a minimal app: a clean swish counts
//! once it is through the ring, an in-and-out does not, a ball dead on the floor or lodged on the
//! rim does not count when it later drops in, and a ball up through the net from below never does.

use std::time::Duration;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use swish::game::scoring::{self, Basket, Score, Shot, ShotCall, ShotCalled, ShotMade};
use swish::physics::contacts::Touches;
use swish::physics::{Ball, Position};
use swish::scene::builtin::court;

/// The scoring system alone, ticking at the game's 64 Hz.
fn scorer() -> App {
    let mut app = App::new();
    app.add_plugins(bevy::time::TimePlugin)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / 64.0)))
        .init_resource::<Basket>()
        .init_resource::<Score>()
        .add_message::<ShotMade>()
        .add_message::<ShotCalled>()
        .add_systems(Update, scoring::score_shots);
    app.update(); // the first update has no delta
    app
}

/// A two-point shot released from the free-throw line, its ball at `start`.
fn ball_at(app: &mut App, start: DVec3) -> Entity {
    let release = DVec3::new(0.0, 2.1, 4.6);
    let mut shot = Shot::new(2, release);
    shot.previous = start;
    app.world_mut()
        .spawn((
            Ball::of_radius(court::BALL_RADIUS),
            Position(start),
            Touches::default(),
            shot,
        ))
        .id()
}

/// Moves the ball to `to` in steps of at most 2 cm, one tick each.
fn move_to(app: &mut App, ball: Entity, to: DVec3) {
    move_collecting(app, ball, to, &mut Vec::new());
}

fn touch(app: &mut App, ball: Entity, flag: u8) {
    app.world_mut().get_mut::<Touches>(ball).unwrap().0 |= flag;
}

fn made(app: &App) -> u32 {
    app.world().resource::<Score>().made
}

/// The calls of shots made in the last tick.
fn calls(app: &App) -> Vec<ShotCall> {
    let messages = app.world().resource::<Messages<ShotCalled>>();
    messages.iter_current_update_messages().map(|c| c.call).collect()
}

/// As [`move_to`], collecting the calls of every tick.
fn move_collecting(app: &mut App, ball: Entity, to: DVec3, seen: &mut Vec<ShotCall>) {
    let from = app.world().get::<Position>(ball).unwrap().0;
    let steps = ((to - from).length() / 0.02).ceil().max(1.0) as usize;
    for i in 1..=steps {
        app.world_mut().get_mut::<Position>(ball).unwrap().0 = from.lerp(to, i as f64 / steps as f64);
        app.update();
        seen.extend(calls(app));
    }
}

fn rim() -> DVec3 {
    court::rim_center()
}

const RADIUS: f64 = court::BALL_RADIUS;

/// Fails when a make is counted at the rim's plane (before the ball is through the ring), or
/// counted twice, or not at all.
#[test]
fn a_clean_swish_counts_once_it_is_through_the_ring() {
    let mut app = scorer();
    let ball = ball_at(&mut app, rim() + DVec3::Y * 0.6);
    let mut seen = Vec::new();
    move_collecting(&mut app, ball, rim() - DVec3::Y * (0.5 * RADIUS), &mut seen);
    assert_eq!(made(&app), 0, "half a ball below the plane is not yet through");
    move_collecting(&mut app, ball, rim() - DVec3::Y * (1.05 * RADIUS), &mut seen);
    assert_eq!(
        made(&app),
        1,
        "a ball's radius below the plane inside the ring: a basket"
    );
    move_collecting(&mut app, ball, rim() - DVec3::Y * 2.5, &mut seen);
    let score = app.world().resource::<Score>().clone();
    assert_eq!((score.made, score.points, score.swishes), (1, 2, 1), "{score:?}");
    assert_eq!(seen, vec![ShotCall::Swish], "called once, a swish");
}

/// Fails when a make counts the instant the centre crosses the rim's plane (the in-and-out
/// would count), or when coming back up does not undo the entry.
#[test]
fn an_in_and_out_does_not_count() {
    let mut app = scorer();
    let ball = ball_at(&mut app, rim() + DVec3::new(0.05, 0.5, 0.0));
    touch(&mut app, ball, Touches::RIM);
    // Down through the plane inside the ring, but less than a radius deep...
    move_to(&mut app, ball, rim() + DVec3::new(0.05, -0.8 * RADIUS, 0.0));
    assert!(app.world().get::<Shot>(ball).unwrap().entered_from_above);
    // ...and back up and out over the rim...
    move_to(&mut app, ball, rim() + DVec3::new(0.05, 0.15, 0.0));
    assert!(!app.world().get::<Shot>(ball).unwrap().entered_from_above, "out again");
    move_to(&mut app, ball, rim() + DVec3::new(0.45, 0.15, 0.0));
    // ...and down beside the basket to the floor.
    move_to(&mut app, ball, rim() + DVec3::new(0.45, -2.9, 0.0));
    touch(&mut app, ball, Touches::FLOOR);
    app.update();
    assert_eq!(made(&app), 0, "in and out is no basket");
    assert!(app.world().get::<Shot>(ball).unwrap().resolved, "a miss on the floor");

    // The same ball that rims out and then drops back in from above is a basket.
    let mut app = scorer();
    let ball = ball_at(&mut app, rim() + DVec3::new(0.05, 0.5, 0.0));
    move_to(&mut app, ball, rim() + DVec3::new(0.05, -0.8 * RADIUS, 0.0));
    move_to(&mut app, ball, rim() + DVec3::new(0.05, 0.15, 0.0));
    move_to(&mut app, ball, rim() + DVec3::new(0.0, -2.0 * RADIUS, 0.0));
    assert_eq!(made(&app), 1, "back up, then down through: it counts");
}

/// Fails when a ball that touched the floor can still score (the make unguarded by a resolved
/// shot).
#[test]
fn a_roll_in_after_the_floor_does_not_count() {
    let mut app = scorer();
    let ball = ball_at(&mut app, rim() + DVec3::new(1.0, -2.9, 1.0));
    touch(&mut app, ball, Touches::FLOOR);
    let mut seen = Vec::new();
    move_collecting(&mut app, ball, rim() + DVec3::new(1.0, -2.8, 1.0), &mut seen);
    assert_eq!(seen, vec![ShotCall::Short], "dead on the floor: called a miss");
    // Picked up by a bounce (in the tests' hands) and dropped down through the ring.
    move_to(&mut app, ball, rim() + DVec3::Y * 0.6);
    move_collecting(&mut app, ball, rim() - DVec3::Y * 1.0, &mut seen);
    let score = app.world().resource::<Score>().clone();
    assert_eq!(
        (score.made, score.points),
        (0, 0),
        "a dead ball scores nothing: {score:?}"
    );
    assert_eq!(seen.len(), 1, "called once: {seen:?}");
}

/// Fails when a ball called lodged can still score when it drops.
#[test]
fn a_lodged_ball_that_drops_does_not_count() {
    let mut app = scorer();
    // Wedged between the rim's back and the board, its centre above the rim's plane.
    let wedged = rim() + DVec3::new(0.0, 0.1, -court::RIM_INNER_RADIUS + 0.02);
    let ball = ball_at(&mut app, wedged);
    touch(&mut app, ball, Touches::RIM | Touches::BACKBOARD);
    let mut seen = Vec::new();
    for _ in 0..(1.5 * 64.0) as usize {
        app.update();
        seen.extend(calls(&app));
    }
    assert_eq!(seen, vec![ShotCall::Lodged], "still at the basket for a second: lodged");
    // It shakes loose over the ring and drops through.
    move_to(&mut app, ball, rim() + DVec3::Y * 0.2);
    move_collecting(&mut app, ball, rim() - DVec3::Y * 1.0, &mut seen);
    assert_eq!(made(&app), 0, "a lodged ball is dead");
    assert_eq!(seen.len(), 1, "called once: {seen:?}");
}

/// Fails when a ball that came up through the ring from below scores on its way back down.
#[test]
fn a_ball_up_through_the_net_from_below_does_not_count() {
    let mut app = scorer();
    let ball = ball_at(&mut app, rim() - DVec3::Y * 0.6);
    move_to(&mut app, ball, rim() + DVec3::Y * 0.4);
    assert!(app.world().get::<Shot>(ball).unwrap().entered_from_below);
    move_to(&mut app, ball, rim() - DVec3::Y * 0.6);
    assert_eq!(made(&app), 0, "up through the net and back down is no basket");
}
