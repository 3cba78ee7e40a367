//! Scoring, as the rulebook has it: a basket counts once the ball has passed through the ring from
//! above (its centre came down through the rim's plane inside the ring and is now inside the ring
//! at least a ball's radius below that plane), so an in-and-out that dips under the plane and
//! rises back out does not; never for a ball that came up through the net from below; and never
//! once the ball is dead (it touched the floor, or lodged on the rim). 3 points from beyond the arc.
//! Every shot is called once its outcome is known ([`call_shot`]): a swish, a bank or off the rim
//! and in; a miss short, long, left or right of the rim, an airball when it touched nothing;
//! with its numbers ([`ShotNumbers`]): how it left the hands, how high it rose, how steeply it
//! came down at the rim, and how far off a miss was.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::contacts::Touches;
use crate::physics::{Ball, Position, Velocity};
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

/// Who threw a shot: the player's count in the [`Score`], a CPU opponent's do not (its shots
/// are called all the same).
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Thrower {
    #[default]
    Player,
    Cpu,
}

/// A thrown ball's shot: what it is worth and what has happened to it.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Component)]
pub struct Shot {
    pub points: u32,
    pub thrower: Thrower,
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
    /// The ball's velocity at the last check (zero before the first).
    pub previous_velocity: DVec3,
    /// Its numbers so far.
    pub numbers: ShotNumbers,
}

/// A shot's numbers, as the HUD and the replay show them once it is called.
#[derive(Reflect, Debug, Clone, Copy, Default, PartialEq)]
pub struct ShotNumbers {
    /// Where the ball left the hands.
    pub release: DVec3,
    /// The release speed, m/s, and the launch angle, degrees above the horizontal.
    pub release_speed: f64,
    pub launch_angle_degrees: f64,
    /// The backspin at release, rev/s.
    pub backspin: f64,
    /// The ball centre's highest point, m above the floor (as checked each tick).
    pub apex_height: f64,
    /// How steeply the ball's centre first came down through the rim's plane, degrees below
    /// the horizontal (its velocity there interpolated between two checks); `None` if it never
    /// came down through it.
    pub entry_angle_degrees: Option<f64>,
    /// For a miss that reached the basket: where its centre was then from the rim's centre, m,
    /// along the line from the shooter (positive: long) and across it (positive: to the right).
    pub missed_by: Option<(f64, f64)>,
}

impl ShotNumbers {
    /// A throw's numbers as it leaves `release` at `velocity` with `backspin` rev/s.
    pub fn at_release(release: DVec3, velocity: DVec3, backspin: f64) -> Self {
        let horizontal = DVec3::new(velocity.x, 0.0, velocity.z).length();
        Self {
            release,
            release_speed: velocity.length(),
            launch_angle_degrees: velocity.y.atan2(horizontal).to_degrees(),
            backspin,
            apex_height: release.y,
            entry_angle_degrees: None,
            missed_by: None,
        }
    }
}

/// A ball that reached the basket and then moves slower than this (m/s) is still.
pub const LODGED_SPEED: f64 = 0.05;
/// Still for this long (s) at the basket, unmade, a ball is lodged: the shot is a miss.
pub const LODGED_SECONDS: f64 = 1.0;

impl Shot {
    pub fn new(points: u32, release: DVec3) -> Self {
        Self {
            points,
            thrower: Thrower::Player,
            release,
            previous: release,
            arrival: None,
            entered_from_below: false,
            entered_from_above: false,
            made: false,
            resolved: false,
            still_for: 0.0,
            previous_velocity: DVec3::ZERO,
            numbers: ShotNumbers {
                release,
                apex_height: release.y,
                ..ShotNumbers::default()
            },
        }
    }

    /// A shot thrown from `release` at `velocity` with `backspin` rev/s.
    pub fn thrown(points: u32, release: DVec3, velocity: DVec3, backspin: f64) -> Self {
        Self {
            previous_velocity: velocity,
            numbers: ShotNumbers::at_release(release, velocity, backspin),
            ..Self::new(points, release)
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
    pub thrower: Thrower,
    pub call: ShotCall,
    /// A miss that touched neither the rim, the backboard nor the net.
    pub airball: bool,
    /// Points scored (0 for a miss).
    pub points: u32,
    pub numbers: ShotNumbers,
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
    let Some((along, across)) = arrival_offset(shot, basket) else {
        return (ShotCall::Short, airball);
    };
    let call = if along.abs() >= across.abs() {
        if along > 0.0 { ShotCall::Long } else { ShotCall::Short }
    } else if across > 0.0 {
        ShotCall::Right
    } else {
        ShotCall::Left
    };
    (call, airball)
}

/// Where the ball's centre reached the basket from the rim's centre, m: along the line from the
/// release to the basket (positive: past the centre) and across it (positive: to the shooter's
/// right); `None` if it never reached the basket.
pub fn arrival_offset(shot: &Shot, basket: &Basket) -> Option<(f64, f64)> {
    let flat = |v: DVec3| DVec3::new(v.x, 0.0, v.z);
    let forward = flat(basket.center - shot.release).normalize_or_zero();
    let right = DVec3::new(-forward.z, 0.0, forward.x);
    let off = flat(shot.arrival? - basket.center);
    Some((off.dot(forward), off.dot(right)))
}

/// The numbers a check from `previous` to `current` (positions and velocities) adds to `numbers`:
/// the apex, and the entry angle where the centre first comes down through the rim's plane.
pub fn track_numbers(numbers: &mut ShotNumbers, previous: (DVec3, DVec3), current: (DVec3, DVec3), basket: &Basket) {
    numbers.apex_height = numbers.apex_height.max(current.0.y);
    let (above_before, above_now) = (previous.0.y - basket.center.y, current.0.y - basket.center.y);
    if numbers.entry_angle_degrees.is_none() && above_before > 0.0 && above_now <= 0.0 {
        let t = above_before / (above_before - above_now);
        let velocity = previous.1.lerp(current.1, t);
        let horizontal = DVec3::new(velocity.x, 0.0, velocity.z).length();
        numbers.entry_angle_degrees = Some((-velocity.y).atan2(horizontal).to_degrees());
    }
}

/// A called shot's numbers as the HUD and the replay show them: "7.31 m/s at 52.0 deg, backspin
/// 3.0 rev/s", "apex 4.46 m, into the rim at 44.2 deg", and for a miss where it reached the
/// basket, "12 cm long, 3 cm left".
pub fn numbers_label(numbers: &ShotNumbers) -> String {
    let mut label = format!(
        "{:.2} m/s at {:.1} deg, backspin {:.1} rev/s\napex {:.2} m",
        numbers.release_speed, numbers.launch_angle_degrees, numbers.backspin, numbers.apex_height
    );
    if let Some(entry) = numbers.entry_angle_degrees {
        label += &format!(", into the rim at {entry:.1} deg");
    }
    if let Some((along, across)) = numbers.missed_by {
        let part = |metres: f64, ahead: &str, behind: &str| {
            let centimetres = (100.0 * metres.abs()).round();
            format!("{centimetres:.0} cm {}", if metres >= 0.0 { ahead } else { behind })
        };
        label += &format!("\n{}, {}", part(along, "long", "short"), part(across, "right", "left"));
    }
    label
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

/// What the scoring reads and writes of a thrown ball (a ball without a velocity counts as still).
type ScoredBall<'a> = (
    Entity,
    &'a Position,
    Option<&'a Velocity>,
    &'a Ball,
    &'a Touches,
    &'a mut Shot,
);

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
    mut balls: Query<ScoredBall>,
) {
    for (entity, position, velocity, ball, touches, mut shot) in &mut balls {
        let velocity = velocity.map_or(DVec3::ZERO, |v| v.0);
        if !shot.resolved {
            let previous = (shot.previous, shot.previous_velocity);
            track_numbers(&mut shot.numbers, previous, (position.0, velocity), &basket);
        }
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
            if shot.thrower == Thrower::Player {
                score.points += shot.points;
                score.made += 1;
                score.streak += 1;
                score.swishes += u32::from(swish);
            }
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
            if shot.thrower == Thrower::Player {
                score.streak = 0;
            }
        }
        if shot.resolved && !was_resolved {
            let (call, airball) = call_shot(&shot, *touches, &basket);
            if !shot.made {
                shot.numbers.missed_by = arrival_offset(&shot, &basket);
            }
            called.write(ShotCalled {
                ball: entity,
                thrower: shot.thrower,
                call,
                airball,
                points: if shot.made { shot.points } else { 0 },
                numbers: shot.numbers,
            });
        }
        shot.previous = position.0;
        shot.previous_velocity = velocity;
    }
}
