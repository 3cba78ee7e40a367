//! The aiming assist's band: the powers whose throws at the player's aim drop in clean
//! ([`clean_powers`]), solved on Bevy's async compute pool, since a solve traces a few hundred
//! flights, again when the aim, the spin or the air changes and at
//! most every [`ASSIST_RESOLVE_SECONDS`] while the aim keeps moving (in the screenshot mode,
//! [`WaitForTraces`], waited for). The power meter shows it.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task};

use super::save::PlayerSettings;
use super::shooter::Shooter;
use super::{BackgroundTraces, WaitForTraces, trace_done};
use crate::game::flight::Flight;
use crate::game::shooting::clean_powers;
use crate::game::{Basket, ReleaseSpin};
use crate::physics::PhysicsSettings;
use crate::scene::builtin::court;

/// The least time between two solves of the band while the aim keeps moving, s.
pub const ASSIST_RESOLVE_SECONDS: f64 = 0.1;

/// What the band depends on: where the player stands and looks, the release's backspin (rev/s),
/// and the flight's gravity and air.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssistAim {
    pub feet: DVec3,
    pub yaw: f64,
    pub pitch: f64,
    pub spin_rev_per_s: f64,
    pub flight: Flight,
}

impl AssistAim {
    pub fn of(shooter: &Shooter, spin: &ReleaseSpin, physics: &PhysicsSettings) -> Self {
        Self {
            feet: shooter.feet,
            yaw: shooter.yaw,
            pitch: shooter.pitch,
            spin_rev_per_s: spin.rev_per_s,
            flight: Flight::basketball(physics),
        }
    }

    /// The band of powers (0 to 1) that drop in clean at this aim into `basket`, solved here
    /// and now; `None` where none does.
    pub fn clean_powers(&self, basket: &Basket) -> Powers {
        let shooter = Shooter {
            charge: None,
            last_power: None,
            show_trajectory: false,
            feet: self.feet,
            yaw: self.yaw,
            pitch: self.pitch,
        };
        clean_powers(
            &self.flight,
            shooter.release_point(),
            |power| shooter.throw_at(power),
            ReleaseSpin {
                rev_per_s: self.spin_rev_per_s,
            }
            .rad_per_s(),
            basket.center,
            basket.inner_radius + court::ROD_RADIUS,
            court::ROD_RADIUS,
        )
    }
}

/// A band of powers (0 to 1); `None` where no power drops in clean.
pub type Powers = Option<(f64, f64)>;

/// The band last solved and the aim it was solved for (`None` before the first solve).
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct AssistBand {
    pub solved: Option<(AssistAim, Powers)>,
}

impl AssistBand {
    /// The band to show `shooter`: the last solved, if solved where they stand
    /// ([`Shooter::stands_at`]); a band of another spot (solved late while the pool traces the
    /// coach's bands) is not shown.
    pub fn powers_for(&self, shooter: &Shooter) -> Powers {
        let (aim, powers) = self.solved?;
        shooter.stands_at(aim.feet).then_some(powers)?
    }
}

/// The solve under way, for its aim, and the time (virtual, s) the last one started.
#[derive(Resource, Default)]
struct AssistSolve {
    solving: Option<(AssistAim, Task<Powers>)>,
    last_start: Option<f64>,
}

pub struct AssistPlugin;

impl Plugin for AssistPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<AssistBand>()
            .init_resource::<AssistSolve>()
            .add_systems(
                Update,
                (solve_the_band, take_the_solved_band).chain().in_set(BackgroundTraces),
            );
    }
}

/// With the assist on, a solve of the band for the aim as it is, when the last solved was for
/// another and none started in the last [`ASSIST_RESOLVE_SECONDS`]. One solve at a time: while
/// one is under way the aim may move on, and the next solve, once it is done, takes the aim as
/// it is then (so a sweep of the mouse still sees bands on a machine slower than the interval).
fn solve_the_band(
    time: Res<Time>,
    (shooter, spin, physics, basket): (Res<Shooter>, Res<ReleaseSpin>, Res<PhysicsSettings>, Res<Basket>),
    settings: Res<PlayerSettings>,
    band: Res<AssistBand>,
    mut solve: ResMut<AssistSolve>,
) {
    if !settings.aiming_assist {
        solve.solving = None;
        return;
    }
    if solve.solving.is_some() {
        return;
    }
    let aim = AssistAim::of(&shooter, &spin, &physics);
    let now = time.elapsed_secs_f64();
    let due = solve
        .last_start
        .is_none_or(|start| now - start >= ASSIST_RESOLVE_SECONDS);
    if band.solved.is_none_or(|(solved_for, _)| solved_for != aim) && due {
        let basket = *basket;
        let task = AsyncComputeTaskPool::get().spawn(async move { aim.clean_powers(&basket) });
        solve.solving = Some((aim, task));
        solve.last_start = Some(now);
    }
}

/// The solve's band, once it is done.
fn take_the_solved_band(
    mut solve: ResMut<AssistSolve>,
    mut band: ResMut<AssistBand>,
    wait: Option<Res<WaitForTraces>>,
) {
    let Some((aim, task)) = solve.solving.as_mut() else {
        return;
    };
    if let Some(powers) = trace_done(task, wait.is_some()) {
        band.solved = Some((*aim, powers));
        solve.solving = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fails when a band solved at another spot is shown, or the spot's own is not.
    #[test]
    fn a_band_is_shown_only_near_where_it_was_solved() {
        let aim = AssistAim {
            feet: DVec3::new(0.0, 0.0, 4.6),
            yaw: 0.0,
            pitch: 0.3,
            spin_rev_per_s: 3.0,
            flight: Flight::basketball(&PhysicsSettings::default()),
        };
        let band = AssistBand {
            solved: Some((aim, Some((0.3, 0.32)))),
        };
        let at = |feet: DVec3| Shooter::at(feet, DVec3::ZERO);
        assert_eq!(band.powers_for(&at(aim.feet)), Some((0.3, 0.32)));
        assert_eq!(
            band.powers_for(&at(aim.feet + DVec3::new(0.5, 0.0, 0.5))),
            Some((0.3, 0.32))
        );
        assert_eq!(
            band.powers_for(&at(aim.feet + DVec3::new(-3.7, 0.0, -0.5))),
            None,
            "on the wing"
        );
        assert_eq!(AssistBand::default().powers_for(&at(aim.feet)), None);
    }
}
