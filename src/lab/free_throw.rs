//! The free-throw study: the make percentage against the launch angle (with and without
//! backspin) and against the aim point, each point many scattered shots through the game's own
//! physics and scoring on the regulation hoop, after Tran and Silverberg, "Optimal release
//! conditions for the free throw in men's basketball", J. Sports Sciences 26(11), 2008.

use serde::Serialize;

use crate::game::shooting::ShotNoise;
use crate::game::shots::{Shooting, run_shots};
use crate::game::spots::SPOTS;
use crate::scene::builtin;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeThrowConfig {
    /// Launch angles, degrees above the horizontal.
    pub angles: Vec<f64>,
    /// Backspin at release, rev/s: one curve each.
    pub spins: Vec<f64>,
    /// Aim points past the rim's centre, m, for the second panel (at the best angle with the
    /// most spin).
    pub aim_offsets: Vec<f64>,
    /// Shots at each point (the same scatter, seed by seed, at every point).
    pub shots: u32,
    /// The scatter: one standard deviation in each of the launch and side angles, and in speed.
    pub noise: ShotNoise,
    /// Where the ball leaves the hands, m above the floor (the paper's 7 ft).
    pub release_height: f64,
    pub seed: u64,
}

impl FreeThrowConfig {
    pub fn full() -> Self {
        Self {
            // Every 5 degrees, every 2.5 about the optimum, and the aim every 2.5 cm.
            angles: vec![40.0, 45.0, 50.0, 52.5, 55.0, 57.5, 60.0, 65.0],
            spins: vec![0.0, 3.0],
            aim_offsets: vec![-0.05, -0.025, 0.0, 0.025, 0.05, 0.075, 0.10],
            shots: 1000,
            noise: ShotNoise {
                angle_degrees: 1.0,
                speed_percent: 1.0,
            },
            release_height: 2.13,
            seed: 1,
        }
    }

    pub fn quick() -> Self {
        Self {
            angles: vec![45.0, 55.0],
            spins: vec![0.0, 3.0],
            aim_offsets: vec![0.0, 0.05],
            shots: 4,
            ..Self::full()
        }
    }
}

/// One point: the shots at one launch angle, spin and aim offset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeThrowPoint {
    pub angle_degrees: f64,
    pub spin: f64,
    pub aim_offset: f64,
    pub shots: u32,
    pub made: u32,
    pub swishes: u32,
    /// Made over shots, percent.
    pub percent: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeThrowStudy {
    pub config: FreeThrowConfig,
    /// Every angle with every spin, at the rim's centre.
    pub by_angle: Vec<FreeThrowPoint>,
    /// The launch angle and spin of the best point of `by_angle` with the most spin.
    pub best_angle: f64,
    /// The aim offsets at that angle and spin.
    pub by_offset: Vec<FreeThrowPoint>,
    /// Wall seconds the study took.
    pub seconds: f64,
}

impl FreeThrowStudy {
    /// At each launch angle scanned with no spin and with the most backspin, what the backspin
    /// adds to the make percentage, in percentage points: `(angle, gain)`. Empty when the study
    /// scanned no backspin.
    pub fn spin_gains(&self) -> Vec<(f64, f64)> {
        let most = self.config.spins.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if most <= 0.0 {
            return Vec::new();
        }
        let at = |angle: f64, spin: f64| {
            self.by_angle
                .iter()
                .find(|p| p.angle_degrees == angle && p.spin == spin && p.aim_offset == 0.0)
                .map(|p| p.percent)
        };
        self.config
            .angles
            .iter()
            .filter_map(|&angle| Some((angle, at(angle, most)? - at(angle, 0.0)?)))
            .collect()
    }
}

/// Shots at one point, on the regulation hoop (with its air), from the free-throw line.
fn point(config: &FreeThrowConfig, angle: f64, spin: f64, aim_offset: f64) -> FreeThrowPoint {
    let shooting = Shooting {
        noise: config.noise,
        spin,
        launch_angle: Some(angle),
        aim_offset,
        release_height: config.release_height,
        until_called: true,
    };
    let report = run_shots(&builtin::hoop(), SPOTS[0], config.shots, config.seed, shooting);
    FreeThrowPoint {
        angle_degrees: angle,
        spin,
        aim_offset,
        shots: report.shots,
        made: report.made,
        swishes: report.swishes,
        percent: 100.0 * f64::from(report.made) / f64::from(report.shots.max(1)),
    }
}

/// Runs `points` (angle, spin, aim offset) on two threads, in order, telling `progress` as each
/// is done.
fn run_points(
    config: &FreeThrowConfig,
    points: &[(f64, f64, f64)],
    progress: &mut impl FnMut(&str),
) -> Vec<FreeThrowPoint> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (sender, receiver) = std::sync::mpsc::channel();
    let mut results: Vec<Option<FreeThrowPoint>> = vec![None; points.len()];
    std::thread::scope(|scope| {
        for _ in 0..2 {
            let (next, sender) = (&next, sender.clone());
            scope.spawn(move || {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(angle, spin, offset)) = points.get(i) else {
                        break;
                    };
                    if sender.send((i, point(config, angle, spin, offset))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(sender);
        for (done, (i, result)) in receiver.iter().enumerate() {
            progress(&format!(
                "free throws: {} of {} points ({} deg, {} rev/s, aim {:+} m: {:.1}%)",
                done + 1,
                points.len(),
                result.angle_degrees,
                result.spin,
                result.aim_offset,
                result.percent
            ));
            results[i] = Some(result);
        }
    });
    results.into_iter().flatten().collect()
}

/// The whole study: every angle with every spin at the rim's centre, then every aim offset at the
/// best angle with the most spin.
pub fn study(config: &FreeThrowConfig, mut progress: impl FnMut(&str)) -> FreeThrowStudy {
    let timer = std::time::Instant::now();
    let by_angle_points: Vec<(f64, f64, f64)> = config
        .spins
        .iter()
        .flat_map(|&spin| config.angles.iter().map(move |&angle| (angle, spin, 0.0)))
        .collect();
    let by_angle = run_points(config, &by_angle_points, &mut progress);
    let most_spin = config.spins.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let best_angle = by_angle
        .iter()
        .filter(|p| p.spin == most_spin)
        .fold(None::<&FreeThrowPoint>, |best, p| match best {
            Some(b) if b.percent >= p.percent => Some(b),
            _ => Some(p),
        })
        .map_or(f64::NAN, |p| p.angle_degrees);
    let offset_points: Vec<(f64, f64, f64)> = config
        .aim_offsets
        .iter()
        .map(|&offset| (best_angle, most_spin, offset))
        .collect();
    let by_offset = run_points(config, &offset_points, &mut progress);
    FreeThrowStudy {
        config: config.clone(),
        by_angle,
        best_angle,
        by_offset,
        seconds: timer.elapsed().as_secs_f64(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(angle_degrees: f64, spin: f64, made: u32) -> FreeThrowPoint {
        FreeThrowPoint {
            angle_degrees,
            spin,
            aim_offset: 0.0,
            shots: 100,
            made,
            swishes: 0,
            percent: f64::from(made),
        }
    }

    /// Fails with the gain's sign turned, the spins swapped, or the angles mixed up.
    #[test]
    fn the_spins_gain_is_the_backspins_percentage_less_no_spins_at_each_angle() {
        let config = FreeThrowConfig {
            angles: vec![50.0, 55.0],
            spins: vec![0.0, 3.0],
            ..FreeThrowConfig::quick()
        };
        let study = FreeThrowStudy {
            config,
            by_angle: vec![
                point(50.0, 0.0, 54),
                point(55.0, 0.0, 62),
                point(50.0, 3.0, 69),
                point(55.0, 3.0, 76),
            ],
            best_angle: 55.0,
            by_offset: Vec::new(),
            seconds: 0.0,
        };
        assert_eq!(study.spin_gains(), vec![(50.0, 15.0), (55.0, 14.0)]);
        let no_spin = FreeThrowStudy {
            config: FreeThrowConfig {
                spins: vec![0.0],
                ..study.config.clone()
            },
            ..study.clone()
        };
        assert!(no_spin.spin_gains().is_empty());
    }
}
