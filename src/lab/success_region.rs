//! The free throw's success region: a grid of launch angle and release speed from the
//! free-throw line, every throw without scatter through the game's physics (rim, board, net and
//! air) into a net at rest, each called made (a swish, off the rim, a bank) or missed; the
//! region's band of speeds at each angle, the "smile" of Barzykina, "The physics of an optimal
//! basketball free throw", arXiv 1702.07234 (2017).

use bevy::math::DVec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::game::flight::rev_per_s;
use crate::game::shots::{Outcome, flight_in, throw_from_rest, with_the_net_at_rest};
use crate::game::spots::SPOTS;
use crate::scene::builtin;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionConfig {
    /// Launch angles, degrees above the horizontal.
    pub angles: Vec<f64>,
    /// Backspin at release, rev/s: one region each.
    pub spins: Vec<f64>,
    /// At each angle the speeds scanned reach this far either side of the speed solved for the
    /// rim's centre, m/s.
    pub speed_half_width: f64,
    /// The step between speeds, m/s.
    pub speed_step: f64,
    /// Where the ball leaves the hands, m above the floor (Tran and Silverberg's 7 ft).
    pub release_height: f64,
}

impl RegionConfig {
    pub fn full() -> Self {
        Self {
            angles: (0..=100).map(|i| 40.0 + 0.25 * f64::from(i)).collect(),
            spins: vec![0.0, 3.0],
            speed_half_width: 0.35,
            speed_step: 0.01,
            release_height: 2.13,
        }
    }

    pub fn quick() -> Self {
        Self {
            angles: vec![45.0, 52.0, 60.0],
            speed_half_width: 0.1,
            speed_step: 0.1,
            ..Self::full()
        }
    }

    /// The speeds scanned about `centre`, slowest first: the centre and whole steps either side.
    pub fn speeds_about(&self, centre: f64) -> Vec<f64> {
        let steps = (self.speed_half_width / self.speed_step + 1e-9).floor() as i32;
        (-steps..=steps)
            .map(|k| centre + f64::from(k) * self.speed_step)
            .collect()
    }
}

/// One throw of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegionThrow {
    pub angle_degrees: f64,
    pub speed: f64,
    pub spin: f64,
    pub outcome: Outcome,
}

/// The region at one angle and spin: the speeds that went in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionBand {
    pub angle_degrees: f64,
    pub spin: f64,
    /// The speed solved for the rim's centre in the air, m/s (`None`: no throw at this angle
    /// reaches it).
    pub centre_speed: Option<f64>,
    /// The slowest and fastest throws that went in, m/s.
    pub slowest_made: Option<f64>,
    pub fastest_made: Option<f64>,
    /// Throws made, and of them swishes and banks.
    pub made: u32,
    pub swishes: u32,
    pub banks: u32,
    /// The speeds that go in, m/s: the throws made times the step.
    pub made_width: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuccessRegion {
    pub config: RegionConfig,
    pub throws: Vec<RegionThrow>,
    pub bands: Vec<RegionBand>,
    /// Makes at the slowest or fastest speed scanned: nonzero when the scan is too narrow to hold
    /// the region.
    pub makes_at_the_edge: u32,
    /// Wall seconds the study took.
    pub seconds: f64,
}

impl SuccessRegion {
    /// The band at `angle` with `spin`, if scanned.
    pub fn band(&self, angle: f64, spin: f64) -> Option<&RegionBand> {
        self.bands.iter().find(|b| b.angle_degrees == angle && b.spin == spin)
    }
}

/// The band of `throws`, all at one angle and spin, slowest first.
fn band_of(angle: f64, spin: f64, centre_speed: Option<f64>, throws: &[RegionThrow], step: f64) -> RegionBand {
    let made: Vec<&RegionThrow> = throws.iter().filter(|t| t.outcome.made()).collect();
    let count = |outcome: Outcome| throws.iter().filter(|t| t.outcome == outcome).count() as u32;
    RegionBand {
        angle_degrees: angle,
        spin,
        centre_speed,
        slowest_made: made.first().map(|t| t.speed),
        fastest_made: made.last().map(|t| t.speed),
        made: made.len() as u32,
        swishes: count(Outcome::Swish),
        banks: count(Outcome::Bank),
        made_width: made.len() as f64 * step,
    }
}

/// Scans every angle and spin of `config` on the regulation hoop from the free-throw line, the
/// throws of each angle on the rayon pool, telling `progress` as each angle is done.
pub fn study(config: &RegionConfig, mut progress: impl FnMut(&str)) -> SuccessRegion {
    let timer = std::time::Instant::now();
    let scene = with_the_net_at_rest(&builtin::hoop());
    let flight = flight_in(&scene);
    let release = SPOTS[0].floor_position() + DVec3::Y * config.release_height;
    let rim = builtin::court::rim_center();
    let heading = DVec3::new(rim.x - release.x, 0.0, rim.z - release.z).normalize();
    let mut throws = Vec::new();
    let mut bands = Vec::new();
    let mut makes_at_the_edge = 0;
    let total = config.spins.len() * config.angles.len();
    for &spin in &config.spins {
        for &angle in &config.angles {
            let pitch = angle.to_radians();
            let direction = heading * pitch.cos() + DVec3::Y * pitch.sin();
            let centre_speed = flight
                .throw_at_pitch(release, rim, pitch, rev_per_s(spin))
                .map(DVec3::length);
            let speeds = centre_speed.map_or_else(Vec::new, |centre| config.speeds_about(centre));
            let these: Vec<RegionThrow> = speeds
                .par_iter()
                .map(|&speed| RegionThrow {
                    angle_degrees: angle,
                    speed,
                    spin,
                    outcome: throw_from_rest(&scene, release, direction * speed, spin),
                })
                .collect();
            let edges = [these.first(), these.last()];
            makes_at_the_edge += edges.iter().flatten().filter(|t| t.outcome.made()).count() as u32;
            let band = band_of(angle, spin, centre_speed, &these, config.speed_step);
            progress(&format!(
                "success region: {} of {total} ({angle} deg, {spin} rev/s: {} of {} in)",
                bands.len() + 1,
                band.made,
                these.len()
            ));
            bands.push(band);
            throws.extend(these);
        }
    }
    SuccessRegion {
        config: config.clone(),
        throws,
        bands,
        makes_at_the_edge,
        seconds: timer.elapsed().as_secs_f64(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn throw(speed: f64, outcome: Outcome) -> RegionThrow {
        RegionThrow {
            angle_degrees: 50.0,
            speed,
            spin: 0.0,
            outcome,
        }
    }

    /// Fails with the band's ends swapped, a miss counted, or the width not the step's.
    #[test]
    fn a_band_spans_the_speeds_that_went_in() {
        let throws = [
            throw(7.00, Outcome::Miss),
            throw(7.01, Outcome::OffTheRim),
            throw(7.02, Outcome::Swish),
            throw(7.03, Outcome::Swish),
            throw(7.04, Outcome::Bank),
            throw(7.05, Outcome::Miss),
        ];
        let band = band_of(50.0, 0.0, Some(7.02), &throws, 0.01);
        assert_eq!((band.slowest_made, band.fastest_made), (Some(7.01), Some(7.04)));
        assert_eq!((band.made, band.swishes, band.banks), (4, 2, 1));
        assert!((band.made_width - 0.04).abs() < 1e-12);
    }

    #[test]
    fn the_speeds_scanned_are_centred_whole_steps() {
        let config = RegionConfig {
            speed_half_width: 0.03,
            speed_step: 0.01,
            ..RegionConfig::quick()
        };
        let speeds = config.speeds_about(7.0);
        assert_eq!(speeds.len(), 7);
        assert!((speeds[0] - 6.97).abs() < 1e-12 && (speeds[6] - 7.03).abs() < 1e-12);
        assert_eq!(speeds[3], 7.0);
    }
}
