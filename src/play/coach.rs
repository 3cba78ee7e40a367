//! The coach: for each of the player's called shots, the tracer's clean bands at each of
//! [`COACHED_ANGLES`] from where it was thrown (traced again only when the spot or the backspin
//! changes), and where the shot's launch angle fell, as one line the HUD shows.

use bevy::prelude::*;

use crate::game::flight::Flight;
use crate::game::shooting::{COACHED_ANGLES, CleanBand, Coaching, clean_bands};
use crate::game::{Basket, ShotCalled, Thrower};
use crate::physics::PhysicsSettings;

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
            .add_systems(Update, coach_the_shot);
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
