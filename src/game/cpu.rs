//! The CPU opponent: a shooter that throws through the same physics and scoring as the player,
//! aiming like the headless shooter of `swish simulate --shots` (the arc solved to the rim's
//! centre) and scattering each throw by its level's noise. A level is named by what it makes
//! from the free-throw line; `swish simulate --shots 1000 --cpu LEVEL` measures it.

use bevy::math::DVec3;

use super::flight::Flight;
use super::shooting::{ShotNoise, ShotRng};
use super::shots::Shooting;

/// How good the CPU shooter is.
#[derive(
    bevy::prelude::Reflect, serde::Serialize, serde::Deserialize, Debug, Clone, Copy, PartialEq, Eq, Hash, Default,
)]
#[serde(rename_all = "kebab-case")]
pub enum CpuLevel {
    Rookie,
    #[default]
    Starter,
    AllStar,
}

impl CpuLevel {
    pub const ALL: [CpuLevel; 3] = [CpuLevel::Rookie, CpuLevel::Starter, CpuLevel::AllStar];

    /// The name the CLI and the save file use.
    pub fn name(self) -> &'static str {
        match self {
            CpuLevel::Rookie => "rookie",
            CpuLevel::Starter => "starter",
            CpuLevel::AllStar => "all-star",
        }
    }

    /// The level named `name`, or `None`.
    pub fn named(name: &str) -> Option<CpuLevel> {
        Self::ALL.into_iter().find(|level| level.name() == name)
    }

    /// The name a player reads.
    pub fn title(self) -> &'static str {
        match self {
            CpuLevel::Rookie => "Rookie",
            CpuLevel::Starter => "Starter",
            CpuLevel::AllStar => "All-Star",
        }
    }

    /// The share of free throws the level is made to make, percent: what it is named by.
    pub fn free_throw_percent(self) -> f64 {
        match self {
            CpuLevel::Rookie => 40.0,
            CpuLevel::Starter => 60.0,
            CpuLevel::AllStar => 80.0,
        }
    }

    /// The scatter of its throws (one standard deviation each), chosen so that it makes its
    /// [`CpuLevel::free_throw_percent`] from the free-throw line.
    pub fn noise(self) -> ShotNoise {
        match self {
            CpuLevel::Rookie => ShotNoise::even(1.2, 2.4),
            CpuLevel::Starter => ShotNoise::even(0.8, 1.6),
            CpuLevel::AllStar => ShotNoise::even(0.57, 1.15),
        }
    }

    /// How it throws: the headless shooter's aim with the level's noise.
    pub fn shooting(self) -> Shooting {
        Shooting::with_noise(self.noise())
    }

    /// Its throw from above `feet` (a point on the floor) at the basket centred on `rim_center`,
    /// in `flight`, drawing its scatter from `rng`: where the ball leaves the hands, and its
    /// velocity (a ball dropped from the hands when no arc gets there).
    pub fn throw(self, feet: DVec3, rim_center: DVec3, flight: &Flight, rng: &mut ShotRng) -> (DVec3, DVec3) {
        let shooting = self.shooting();
        let release = DVec3::new(feet.x, 0.0, feet.z) + DVec3::Y * shooting.release_height;
        let aimed = shooting.aim(flight, release, rim_center);
        (release, shooting.scattered(aimed, rng))
    }
}
