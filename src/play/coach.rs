//! The coach: for each of the player's called shots, the tracer's clean bands at each of
//! [`COACHED_ANGLES`] from where it was thrown, and where the shot's launch angle fell, as one
//! line the HUD shows while the player stands where that shot was thrown. The bands of a new
//! spot, backspin or air are traced on Bevy's async compute pool (thousands of flights), so the
//! line follows the call by as long as that takes; a shot from the spot last traced is coached
//! at once. In the screenshot mode ([`WaitForTraces`]) the tracing is waited for.

use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task};

use crate::game::flight::{Flight, rev_per_s};
use crate::game::scoring::ShotNumbers;
use crate::game::shooting::{COACHED_ANGLES, CleanBand, Coaching, clean_bands};
use crate::game::{Basket, ShotCalled, Thrower};
use crate::physics::PhysicsSettings;
use crate::play::flow::ModeStarted;
use crate::play::shooter::Shooter;
use crate::play::{BackgroundTraces, WaitForTraces, trace_done};

/// The coach's line on the player's last called shot (empty before the first, while its bands
/// are traced, and once the player stands elsewhere).
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct CoachLine(pub String);

/// The coach's line for a shot with `numbers`, traced here and now (what the coach computes in
/// the background, for a check to compare with).
pub fn coaching_line(physics: &PhysicsSettings, basket: &Basket, numbers: &ShotNumbers) -> String {
    line_from(
        &trace(Flight::basketball(physics), basket.center, numbers),
        numbers.launch_angle_degrees,
    )
}

fn trace(flight: Flight, rim_center: bevy::math::DVec3, numbers: &ShotNumbers) -> Vec<CleanBand> {
    clean_bands(
        &flight,
        numbers.release,
        rim_center,
        rev_per_s(numbers.backspin),
        COACHED_ANGLES.map(|i| 2.0 * f64::from(i)),
    )
}

fn line_from(bands: &[CleanBand], thrown_at: f64) -> String {
    Coaching::of(bands, thrown_at).map_or_else(
        || "coach: nothing drops in clean from here".to_owned(),
        |coaching| coaching.line(),
    )
}

/// What a set of bands was traced for: the release point to the centimetre, the backspin's
/// bits and the flight's gravity and air.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TracedFor {
    spot: IVec3,
    spin: u64,
    flight: Flight,
}

impl TracedFor {
    fn of(numbers: &ShotNumbers, flight: Flight) -> Self {
        Self {
            spot: (numbers.release * 100.0).round().as_ivec3(),
            spin: numbers.backspin.to_bits(),
            flight,
        }
    }
}

/// The bands last traced, the tracing under way (and the launch angle of the shot waiting for
/// it, if one still is: a later shot coached from the bands already traced takes its place),
/// and where the line's shot was thrown from.
#[derive(Resource, Default)]
struct Coach {
    traced: Option<(TracedFor, Vec<CleanBand>)>,
    tracing: Option<(TracedFor, Option<f64>, Task<Vec<CleanBand>>)>,
    line_from: Option<IVec3>,
}

pub struct CoachPlugin;

impl Plugin for CoachPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<CoachLine>()
            .init_resource::<Coach>()
            .add_systems(
                Update,
                (coach_the_shot, take_the_traced_bands, forget_the_line_off_its_spot)
                    .chain()
                    .in_set(BackgroundTraces),
            )
            .add_observer(forget_the_line_of_another_game);
    }
}

/// The coach's line for each of the player's called shots: at once from the bands already
/// traced for its spot and backspin, else once they are (a tracing for another spot is dropped).
fn coach_the_shot(
    mut called: MessageReader<ShotCalled>,
    (physics, basket): (Res<PhysicsSettings>, Res<Basket>),
    mut coach: ResMut<Coach>,
    mut line: ResMut<CoachLine>,
) {
    // The coach coaches the player.
    let Some(shot) = called.read().filter(|shot| shot.thrower == Thrower::Player).last() else {
        return;
    };
    let numbers = shot.numbers;
    let flight = Flight::basketball(&physics);
    let wanted = TracedFor::of(&numbers, flight);
    let known = coach.traced.as_ref().filter(|(traced, _)| *traced == wanted);
    if let Some(text) = known.map(|(_, bands)| line_from(bands, numbers.launch_angle_degrees)) {
        line.0 = text;
        coach.line_from = Some(wanted.spot);
        if let Some((_, waiting, _)) = &mut coach.tracing {
            *waiting = None;
        }
        return;
    }
    line.0.clear();
    coach.line_from = None;
    match &mut coach.tracing {
        Some((tracing, waiting, _)) if *tracing == wanted => *waiting = Some(numbers.launch_angle_degrees),
        tracing => {
            let rim_center = basket.center;
            let task = AsyncComputeTaskPool::get().spawn(async move { trace(flight, rim_center, &numbers) });
            *tracing = Some((wanted, Some(numbers.launch_angle_degrees), task));
        }
    }
}

/// The bands traced in the background, once they are: kept, and the line of the shot waiting
/// for them written (if one still is).
fn take_the_traced_bands(mut coach: ResMut<Coach>, mut line: ResMut<CoachLine>, wait: Option<Res<WaitForTraces>>) {
    let Some((traced, thrown_at, task)) = coach.tracing.as_mut() else {
        return;
    };
    let Some(bands) = trace_done(task, wait.is_some()) else {
        return;
    };
    let (traced, waiting) = (*traced, *thrown_at);
    if let Some(thrown_at) = waiting {
        line.0 = line_from(&bands, thrown_at);
        coach.line_from = Some(traced.spot);
    }
    coach.traced = Some((traced, bands));
    coach.tracing = None;
}

/// The line speaks of the spot its shot was thrown from: once the player stands elsewhere (a spot
/// key, a walk, a mode moving them on), it is cleared until their next shot there is called.
fn forget_the_line_off_its_spot(shooter: Res<Shooter>, mut coach: ResMut<Coach>, mut line: ResMut<CoachLine>) {
    let Some(spot) = coach.line_from else {
        return;
    };
    if !shooter.stands_at(spot.as_dvec3() / 100.0) {
        line.0.clear();
        coach.line_from = None;
    }
}

/// A new game (a mode, or free play again) starts without the last game's line, and no shot of
/// it waits for a tracing still under way.
fn forget_the_line_of_another_game(_: On<ModeStarted>, mut coach: ResMut<Coach>, mut line: ResMut<CoachLine>) {
    line.0.clear();
    coach.line_from = None;
    if let Some((_, waiting, _)) = &mut coach.tracing {
        *waiting = None;
    }
}
