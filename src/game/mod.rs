//! The basketball game's rules, without any rendering or input: shooting spots, throws, scoring,
//! the ball cap. The windowed game (`play`: camera, controls, HUD) builds on this plugin; the
//! headless `swish simulate --shots` runs it as it is.
//!
//! - `spots`: the five shooting spots and the 2-or-3-points rule.
//! - `flight`: a throw's free flight in the scene's air, and the aim solved on it.
//! - `shooting`: throw velocity from aim and power; the assist's clean band; noise.
//! - `scoring`: the make rule, the score.
//! - `shots`: many shots thrown headless through the same physics and scoring.
//! - `around_the_world`, `horse`: the rules of those two games, as plain data.
//! - `cpu`: the CPU opponent's skill levels, as the headless shooter's scatter.

pub mod around_the_world;
pub mod cpu;
pub mod flight;
pub mod horse;
pub mod scoring;
pub mod shooting;
pub mod shots;
pub mod spots;

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::air::backspin;
use crate::physics::{AngularVelocity, Ball, BodyOrder, Mass, PhysicsSystems, Position, Velocity};
use crate::scene::builtin::court;
pub use scoring::{Basket, Score, Shot, ShotCall, ShotCalled, ShotMade, ShotNumbers, Thrower};

/// At most this many balls are in play; throwing another removes the oldest.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq, Eq)]
#[reflect(Resource)]
pub struct BallCap(pub usize);

impl Default for BallCap {
    fn default() -> Self {
        Self(10)
    }
}

/// The backspin every throw leaves the hand with, revolutions per second about the horizontal
/// axis across the throw: 3 by default, the free-throw studies' figure (a shooter's wrist
/// flick). The game's keys and the overlay set it, `swish simulate --spin` too.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Resource)]
pub struct ReleaseSpin {
    pub rev_per_s: f64,
}

/// The backspin the keys and the overlay offer, rev/s.
pub const RELEASE_SPIN_RANGE: std::ops::RangeInclusive<f64> = 0.0..=8.0;
/// The default backspin, rev/s.
pub const DEFAULT_RELEASE_SPIN: f64 = 3.0;

impl Default for ReleaseSpin {
    fn default() -> Self {
        Self {
            rev_per_s: DEFAULT_RELEASE_SPIN,
        }
    }
}

/// `rev_per_s` within [`RELEASE_SPIN_RANGE`]; not a number: the default.
pub fn clamped_release_spin(rev_per_s: f64) -> f64 {
    if rev_per_s.is_finite() {
        rev_per_s.clamp(*RELEASE_SPIN_RANGE.start(), *RELEASE_SPIN_RANGE.end())
    } else {
        DEFAULT_RELEASE_SPIN
    }
}

impl ReleaseSpin {
    /// The world's backspin (the default where the game's rules are not added).
    pub fn of(world: &World) -> Self {
        world.get_resource::<ReleaseSpin>().copied().unwrap_or_default()
    }

    /// The spin in rad/s.
    pub fn rad_per_s(&self) -> f64 {
        flight::rev_per_s(self.rev_per_s)
    }
}

/// The game's rules: scoring runs in `FixedUpdate` right after the physics has written its
/// state back, so it sees every tick's positions.
pub struct GamePlugin;

impl Plugin for GamePlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<Shot>()
            .register_type::<Score>()
            .register_type::<Basket>()
            .register_type::<BallCap>()
            .register_type::<ReleaseSpin>()
            .init_resource::<ReleaseSpin>()
            .init_resource::<Score>()
            .init_resource::<Basket>()
            .init_resource::<BallCap>()
            .add_message::<ShotMade>()
            .add_message::<ShotCalled>()
            .add_systems(FixedUpdate, scoring::score_shots.after(PhysicsSystems::SyncOut));
    }
}

/// The good shooter's throw from `release` at the basket: entering the rim at 45 degrees
/// (`spots::ENTRY_ANGLE_DEGREES`), with the [`ReleaseSpin`]'s backspin, solved in the world's
/// gravity and air. `None` when no arc gets there.
pub fn aimed_throw(world: &World, release: DVec3) -> Option<DVec3> {
    let target = world.get_resource::<Basket>().copied().unwrap_or_default().center;
    aimed_throw_at(world, release, target, spots::ENTRY_ANGLE_DEGREES)
}

/// The throw from `release` through `target` coming down at `entry_degrees` below the
/// horizontal, with the [`ReleaseSpin`]'s backspin, solved in the world's gravity and air.
pub fn aimed_throw_at(world: &World, release: DVec3, target: DVec3, entry_degrees: f64) -> Option<DVec3> {
    let flight = flight::Flight::basketball(world.get_resource::<crate::physics::PhysicsSettings>()?);
    let spin = ReleaseSpin::of(world).rad_per_s();
    flight.throw_entering_at(release, target, entry_degrees.to_radians(), spin)
}

/// A ball has just left a shooter's hands ([`throw_ball`], triggered once the cap is kept):
/// what remembers a shot (the replay) observes it.
#[derive(Event, Debug, Clone, Copy, PartialEq, Eq)]
pub struct BallThrown {
    pub ball: Entity,
}

/// Takes every ball off the court.
pub fn clear_balls(world: &mut World) {
    let balls: Vec<Entity> = world.query_filtered::<Entity, With<Ball>>().iter(world).collect();
    for ball in balls {
        world.despawn(ball);
    }
}

/// Throws a regulation ball from `release` at `velocity`, with the [`ReleaseSpin`]'s backspin,
/// for the player: counts the attempt, removes the oldest balls beyond the cap, and triggers
/// [`BallThrown`]. Returns the new ball.
pub fn throw_ball(world: &mut World, release: DVec3, velocity: DVec3) -> Entity {
    let spin = ReleaseSpin::of(world).rev_per_s;
    throw_ball_by(world, Thrower::Player, release, velocity, spin)
}

/// As [`throw_ball`], by `thrower` with `spin_rev_per_s` of backspin: only the player's
/// attempts count in the [`Score`].
pub fn throw_ball_by(
    world: &mut World,
    thrower: Thrower,
    release: DVec3,
    velocity: DVec3,
    spin_rev_per_s: f64,
) -> Entity {
    let spin = backspin(velocity, flight::rev_per_s(spin_rev_per_s));
    let points = spots::points_from(release);
    if thrower == Thrower::Player {
        world.resource_mut::<Score>().attempts += 1;
    }
    let name = match thrower {
        Thrower::Player => format!("ball {}", world.resource::<Score>().attempts),
        Thrower::Cpu => "CPU's ball".to_owned(),
    };
    let ball = world
        .spawn((
            Name::new(name),
            Ball::of_radius(court::BALL_RADIUS),
            Position(release),
            Velocity(velocity),
            AngularVelocity(spin),
            Mass(court::BALL_MASS),
            Transform::from_translation(release.as_vec3()),
            Shot {
                thrower,
                ..Shot::thrown(points, release, velocity, spin_rev_per_s)
            },
        ))
        .id();
    let cap = world.resource::<BallCap>().0;
    let mut balls: Vec<(BodyOrder, Entity)> = world
        .query_filtered::<(&BodyOrder, Entity), With<Ball>>()
        .iter(world)
        .map(|(o, e)| (*o, e))
        .collect();
    if balls.len() > cap {
        balls.sort();
        for (_, oldest) in balls.drain(..balls.len() - cap) {
            world.despawn(oldest);
        }
    }
    world.trigger(BallThrown { ball });
    ball
}
