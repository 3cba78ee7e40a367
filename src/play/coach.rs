//! The coach: for each of the player's called shots, the tracer's clean bands at each of
//! [`COACHED_ANGLES`] from where it was thrown (traced again only when the spot or the backspin
//! changes), and where the shot's launch angle fell, as one line the HUD shows while the
//! player stands where that shot was thrown.

use bevy::prelude::*;

use crate::game::flight::Flight;
use crate::game::shooting::{COACHED_ANGLES, CleanBand, Coaching, clean_bands};
use crate::game::{Basket, ShotCalled, Thrower};
use crate::physics::PhysicsSettings;
use crate::play::shooter::Shooter;

/// How far from the coached throw's release point, across the floor, the player may stand and
/// still be where the line says "from here" (the release is 0.3 m in front of the feet; the
/// spots are metres apart).
const COACHED_HERE_METRES: f64 = 1.0;

/// The coach's line on the player's last called shot (empty before the first).
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct CoachLine(pub String);

/// The coach's clean bands by launch angle, kept for the spot and the backspin they were traced
/// for.
#[derive(Resource, Debug, Default)]
struct CoachedBands(Option<TracedBands>);

#[derive(Debug)]
struct TracedBands {
    /// The release point to the centimetre.
    spot: IVec3,
    /// The backspin's bits.
    spin: u64,
    bands: Vec<CleanBand>,
}

pub struct CoachPlugin;

impl Plugin for CoachPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<CoachLine>()
            .init_resource::<CoachedBands>()
            .add_systems(
                Update,
                (
                    coach_the_shot,
                    forget_the_line_off_its_spot.run_if(resource_changed::<Shooter>),
                )
                    .chain(),
            );
    }
}

/// The coach's line for each of the player's called shots.
fn coach_the_shot(
    mut called: MessageReader<ShotCalled>,
    (physics, basket): (Res<PhysicsSettings>, Res<Basket>),
    mut bands: ResMut<CoachedBands>,
    mut line: ResMut<CoachLine>,
) {
    // The coach coaches the player.
    let Some(shot) = called.read().filter(|shot| shot.thrower == Thrower::Player).last() else {
        return;
    };
    let numbers = shot.numbers;
    let spot = (numbers.release * 100.0).round().as_ivec3();
    let spin = numbers.backspin.to_bits();
    if !bands.0.as_ref().is_some_and(|t| t.spot == spot && t.spin == spin) {
        let traced = clean_bands(
            &Flight::basketball(&physics),
            numbers.release,
            basket.center,
            crate::game::flight::rev_per_s(numbers.backspin),
            COACHED_ANGLES.map(|i| 2.0 * f64::from(i)),
        );
        bands.0 = Some(TracedBands {
            spot,
            spin,
            bands: traced,
        });
    }
    let traced = bands.0.as_ref().map_or(&[][..], |t| &t.bands);
    line.0 = Coaching::of(traced, numbers.launch_angle_degrees).map_or_else(
        || "coach: nothing drops in clean from here".to_owned(),
        |coaching| coaching.line(),
    );
}

/// The line speaks of the spot its shot was thrown from: once the player stands elsewhere (a spot
/// key, a walk, a mode moving them on), it is cleared until their next shot there is called.
fn forget_the_line_off_its_spot(shooter: Res<Shooter>, bands: Res<CoachedBands>, mut line: ResMut<CoachLine>) {
    let Some(traced) = bands.0.as_ref().filter(|_| !line.0.is_empty()) else {
        return;
    };
    let thrown_from = traced.spot.as_dvec3() / 100.0;
    let across = (shooter.feet - thrown_from).with_y(0.0).length();
    if across > COACHED_HERE_METRES {
        line.0.clear();
    }
}
