//! Scoring, as the rulebook has it: a basket counts once the ball has passed through the ring from
//! above (its centre came down through the rim's plane inside the ring and is now inside the ring
//! at least a ball's radius below that plane), so an in-and-out that dips under the plane and
//! rises back out does not; never for a ball that came up through the net from below; and never
//! once the ball is dead (it touched the floor, or lodged on the rim). 3 points from beyond the arc.
//! Every shot is called once its outcome is known ([`call_shot`]): a swish, a bank or off the rim
//! and in; a miss short, long, left or right of the rim, an airball when it touched nothing.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::contacts::Touches;
use crate::physics::{Ball, Position};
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
    /// Where it left the hands.
    pub release: DVec3,
    /// The ball's centre at the last check.
    pub previous: DVec3,
    /// Where the ball's centre was when it first reached the basket: its first touch of the rim,
    /// the backboard or the net, or its first fall through the rim's plane.
    pub arrival: Option<DVec3>,
    /// It crossed the rim's plane upward inside the rim: it can no longer score.
    pub entered_from_below: bool,
    /// It came down through the rim's plane inside the ring and has not risen back above the
    /// plane since: it scores once it is a ball's radius below the plane, inside the ring.
    pub entered_from_above: bool,
    pub made: bool,
    /// Made or missed: the outcome is in the score.
    pub resolved: bool,
    /// Seconds the ball has stayed still after reaching the basket, unmade: lodged between the
    /// rim and the backboard (their 15 cm gap is narrower than the ball) after
    /// [`LODGED_SECONDS`], and called a miss.
    pub still_for: f64,
}

/// A ball that reached the basket and then moves slower than this (m/s) is still.
pub const LODGED_SPEED: f64 = 0.05;
/// Still for this long (s) at the basket, unmade, a ball is lodged: the shot is a miss.
pub const LODGED_SECONDS: f64 = 1.0;

impl Shot {
    pub fn new(points: u32, release: DVec3) -> Self {
        Self {
            points,
            release,
            previous: release,
            arrival: None,
            entered_from_below: false,
            entered_from_above: false,
            made: false,
            resolved: false,
            still_for: 0.0,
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
        percentage(self.made, self.attempts)
    }
}

/// `made` over `attempts`, in percent (0 before the first attempt).
pub fn percentage(made: u32, attempts: u32) -> f64 {
    if attempts == 0 {
        0.0
    } else {
        100.0 * made as f64 / attempts as f64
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

/// What a shot did, as the call-out says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Reflect)]
pub enum ShotCall {
    /// In without touching the rim or the backboard.
    Swish,
    /// In off the backboard.
    Bank,
    /// In off the rim.
    OffTheRimAndIn,
    /// Missed, short of the rim (towards the shooter).
    Short,
    /// Missed, past the rim.
    Long,
    /// Missed to the shooter's left.
    Left,
    /// Missed to the shooter's right.
    Right,
    /// Missed: stuck between the rim and the backboard.
    Lodged,
}

impl ShotCall {
    pub fn made(self) -> bool {
        matches!(self, ShotCall::Swish | ShotCall::Bank | ShotCall::OffTheRimAndIn)
    }

    pub fn words(self) -> &'static str {
        match self {
            ShotCall::Swish => "swish",
            ShotCall::Bank => "bank",
            ShotCall::OffTheRimAndIn => "off the rim and in",
            ShotCall::Short => "short",
            ShotCall::Long => "long",
            ShotCall::Left => "left",
            ShotCall::Right => "right",
            ShotCall::Lodged => "stuck on the rim",
        }
    }
}

/// Sent once for every shot, when its outcome is known (made, or down on the floor unmade).
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct ShotCalled {
    pub ball: Entity,
    pub call: ShotCall,
    /// A miss that touched neither the rim, the backboard nor the net.
    pub airball: bool,
    /// Points scored (0 for a miss).
    pub points: u32,
}

/// Calls a shot whose outcome is known: made off the board, off the rim or clean; missed in
/// the direction it arrived at the basket from the rim's centre, as the shooter sees it (along
/// the line from the release to the basket: short or long; across it: left or right, whichever
/// is farther), or short when it never reached the basket.
pub fn call_shot(shot: &Shot, touches: Touches, basket: &Basket) -> (ShotCall, bool) {
    let (rim, board, net) = (
        touches.has(Touches::RIM),
        touches.has(Touches::BACKBOARD),
        touches.has(Touches::NET),
    );
    if shot.made {
        let call = if board {
            ShotCall::Bank
        } else if rim {
            ShotCall::OffTheRimAndIn
        } else {
            ShotCall::Swish
        };
        return (call, false);
    }
    if shot.still_for >= LODGED_SECONDS {
        return (ShotCall::Lodged, false);
    }
    let airball = !(rim || board || net);
    let Some(arrival) = shot.arrival else {
        return (ShotCall::Short, airball);
    };
    let flat = |v: DVec3| DVec3::new(v.x, 0.0, v.z);
    let forward = flat(basket.center - shot.release).normalize_or_zero();
    let right = DVec3::new(-forward.z, 0.0, forward.x);
    let off = flat(arrival - basket.center);
    let (along, across) = (off.dot(forward), off.dot(right));
    let call = if along.abs() >= across.abs() {
        if along > 0.0 { ShotCall::Long } else { ShotCall::Short }
    } else if across > 0.0 {
        ShotCall::Right
    } else {
        ShotCall::Left
    };
    (call, airball)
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

/// Whether a ball of `radius` whose centre is at `center` has passed through the ring: inside the
/// ring's circle and at least a ball's radius below the rim's plane (a ball that entered from
/// above, [`Shot::entered_from_above`], and got this deep is through).
pub fn through_the_ring(center: DVec3, radius: f64, basket: &Basket) -> bool {
    let off_centre = DVec3::new(center.x - basket.center.x, 0.0, center.z - basket.center.z).length();
    off_centre < basket.inner_radius && center.y <= basket.center.y - radius
}

/// Scores every ball with a `Shot`: counts makes once, and ends a shot as a miss when the ball
/// reaches the floor unmade, or lodges at the basket; a dead ball (its shot resolved) scores
/// nothing after. It looks once per fixed tick, at the straight line between the last tick's
/// centre and this one's, so a tick must stay short next to a ball's flight (the game's 1/64 s,
/// as `shots::run_shots` runs it too), not one long headless run.
pub fn score_shots(
    basket: Res<Basket>,
    time: Res<Time>,
    mut score: ResMut<Score>,
    mut made: MessageWriter<ShotMade>,
    mut called: MessageWriter<ShotCalled>,
    mut balls: Query<(Entity, &Position, &Ball, &Touches, &mut Shot)>,
) {
    for (entity, position, ball, touches, mut shot) in &mut balls {
        let crossing = rim_crossing(shot.previous, position.0, &basket);
        let reached = touches.has(Touches::RIM) || touches.has(Touches::BACKBOARD) || touches.has(Touches::NET);
        let fell_through_the_plane = shot.previous.y > basket.center.y && position.y <= basket.center.y;
        if shot.arrival.is_none() && (reached || fell_through_the_plane) {
            shot.arrival = Some(if reached { position.0 } else { shot.previous });
        }
        let was_resolved = shot.resolved;
        let rose_above_the_plane = shot.previous.y <= basket.center.y && position.y > basket.center.y;
        match crossing {
            // Back up and out after coming in from above (an in-and-out): it is out again.
            _ if rose_above_the_plane && shot.entered_from_above => shot.entered_from_above = false,
            RimCrossing::UpwardInside => shot.entered_from_below = true,
            RimCrossing::DownwardInside if !shot.entered_from_below => shot.entered_from_above = true,
            _ => {}
        }
        if shot.entered_from_above && !shot.made && !shot.resolved && through_the_ring(position.0, ball.radius, &basket)
        {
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
        let dt = time.delta_secs_f64();
        let still = dt > 0.0 && position.distance(shot.previous) < LODGED_SPEED * dt;
        shot.still_for = if shot.arrival.is_some() && still {
            shot.still_for + dt
        } else {
            0.0
        };
        let lodged = shot.still_for >= LODGED_SECONDS;
        if !shot.resolved && (touches.has(Touches::FLOOR) || lodged) {
            shot.resolved = true;
            score.streak = 0;
        }
        if shot.resolved && !was_resolved {
            let (call, airball) = call_shot(&shot, *touches, &basket);
            called.write(ShotCalled {
                ball: entity,
                call,
                airball,
                points: if shot.made { shot.points } else { 0 },
            });
        }
        shot.previous = position.0;
    }
}
