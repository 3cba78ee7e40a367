//! Scoring: a make counts once, when the ball's centre crosses the rim's plane downward inside the
//! rim; never for a ball that came up through the net from below. 3 points from beyond the arc.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::Position;
use crate::physics::contacts::Touches;
use crate::scene::builtin::court;

/// Where the basket is: the rim's plane and its inner circle.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Resource)]
pub struct Basket {
    /// Centre of the rim (on its rod's centre line).
    pub center: DVec3,
    pub inner_radius: f64,
}

impl Default for Basket {
    fn default() -> Self {
        Self {
            center: court::rim_center(),
            inner_radius: court::RIM_INNER_RADIUS,
        }
    }
}

/// A thrown ball's shot: what it is worth and what has happened to it.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Component)]
pub struct Shot {
    pub points: u32,
    /// The ball's centre at the last check.
    pub previous: DVec3,
    /// It crossed the rim's plane upward inside the rim: it can no longer score.
    pub entered_from_below: bool,
    pub made: bool,
    /// Made or missed: the outcome is in the score.
    pub resolved: bool,
}

impl Shot {
    pub fn new(points: u32, release: DVec3) -> Self {
        Self {
            points,
            previous: release,
            entered_from_below: false,
            made: false,
            resolved: false,
        }
    }
}

/// The session's score.
#[derive(Resource, Reflect, Debug, Clone, Default, PartialEq)]
#[reflect(Resource)]
pub struct Score {
    pub points: u32,
    pub made: u32,
    pub attempts: u32,
    pub swishes: u32,
    /// Makes in a row.
    pub streak: u32,
}

impl Score {
    /// Made over attempted, in percent (0 before the first attempt).
    pub fn percentage(&self) -> f64 {
        if self.attempts == 0 {
            0.0
        } else {
            100.0 * self.made as f64 / self.attempts as f64
        }
    }
}

/// Sent once for every make.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct ShotMade {
    pub ball: Entity,
    pub points: u32,
    /// Through without touching the rim or the backboard.
    pub swish: bool,
}

/// How the ball's centre moved through the rim's plane between two checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RimCrossing {
    None,
    DownwardInside,
    UpwardInside,
}

/// Whether the segment `previous` -> `current` crosses the rim's plane inside its inner circle.
pub fn rim_crossing(previous: DVec3, current: DVec3, basket: &Basket) -> RimCrossing {
    let (above_before, above_now) = (previous.y - basket.center.y, current.y - basket.center.y);
    if (above_before > 0.0) == (above_now > 0.0) {
        return RimCrossing::None;
    }
    let t = above_before / (above_before - above_now);
    let at = previous.lerp(current, t);
    let off_centre = DVec3::new(at.x - basket.center.x, 0.0, at.z - basket.center.z).length();
    match (off_centre < basket.inner_radius, above_before > 0.0) {
        (false, _) => RimCrossing::None,
        (true, true) => RimCrossing::DownwardInside,
        (true, false) => RimCrossing::UpwardInside,
    }
}

/// Scores every ball with a `Shot`: counts makes once, and ends a shot as a miss when the ball
/// reaches the floor unmade. It looks once per fixed tick, at the straight line between the last
/// tick's centre and this one's, so a tick must stay short next to a ball's flight (the game's
/// 1/64 s, or the 10 steps per tick of `shots::run_shots`), not one long headless run.
pub fn score_shots(
    basket: Res<Basket>,
    mut score: ResMut<Score>,
    mut made: MessageWriter<ShotMade>,
    mut balls: Query<(Entity, &Position, &Touches, &mut Shot)>,
) {
    for (entity, position, touches, mut shot) in &mut balls {
        match rim_crossing(shot.previous, position.0, &basket) {
            RimCrossing::UpwardInside => shot.entered_from_below = true,
            RimCrossing::DownwardInside if !shot.entered_from_below && !shot.made => {
                shot.made = true;
                shot.resolved = true;
                let swish = !touches.has(Touches::RIM) && !touches.has(Touches::BACKBOARD);
                score.points += shot.points;
                score.made += 1;
                score.streak += 1;
                score.swishes += u32::from(swish);
                made.write(ShotMade {
                    ball: entity,
                    points: shot.points,
                    swish,
                });
            }
            _ => {}
        }
        if !shot.resolved && touches.has(Touches::FLOOR) {
            shot.resolved = true;
            score.streak = 0;
        }
        shot.previous = position.0;
    }
}
