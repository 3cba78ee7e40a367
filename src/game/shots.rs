//! Many shots thrown headless through the same physics and scoring as the game: the shooter aims
//! like a good one (an arc solved in the scene's air to the rim's centre, entering at 45
//! degrees, or at a launch angle it is given), then scatters it by the noise.

use bevy::math::DVec3;
use bevy::prelude::*;
use serde::Serialize;

use super::flight::{Flight, rev_per_s};
use super::shooting::{ShotNoise, ShotRng};
use super::spots::Spot;
use super::{DEFAULT_RELEASE_SPIN, GamePlugin, ReleaseSpin, Shot, throw_ball};
use crate::headless::HeadlessSim;
use crate::physics::Position;
use crate::physics::contacts::Touches;
use crate::scene::SceneDescription;

pub use super::spots::ENTRY_ANGLE_DEGREES;
/// A shot still unresolved after this long (stuck on the rim, say) counts as a miss, s.
pub const SHOT_TIMEOUT: f64 = 6.0;

/// How the headless shooter throws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shooting {
    /// The scatter about the aimed throw.
    pub noise: ShotNoise,
    /// Backspin at release, rev/s.
    pub spin: f64,
    /// The launch angle, degrees above the horizontal, the speed solved for it; `None`: the arc
    /// that enters the rim at [`ENTRY_ANGLE_DEGREES`].
    pub launch_angle: Option<f64>,
    /// How far past the rim's centre the aim point lies, along the line from the shooter, m.
    pub aim_offset: f64,
    /// Where the ball leaves the hands above the floor, m.
    pub release_height: f64,
    /// End each shot once its outcome is known: made, or falling a ball's width below the rim
    /// without having gone in (not once a made ball has fallen out of the net, or a missed one
    /// reached the floor): what a study of many shots needs.
    pub until_called: bool,
}

impl Shooting {
    /// The good shooter's aim with `noise`: 3 rev/s of backspin, entering at 45 degrees, at the
    /// rim's centre.
    pub fn with_noise(noise: ShotNoise) -> Self {
        Self {
            noise,
            spin: DEFAULT_RELEASE_SPIN,
            launch_angle: None,
            aim_offset: 0.0,
            release_height: super::spots::RELEASE_HEIGHT,
            until_called: false,
        }
    }

    /// The aimed launch velocity from `release` at the basket centred on `rim_center`, solved in
    /// `flight` (gravity and the scene's air); `None` when no throw gets there.
    pub fn aim(&self, flight: &Flight, release: DVec3, rim_center: DVec3) -> Option<DVec3> {
        let towards = DVec3::new(rim_center.x - release.x, 0.0, rim_center.z - release.z).normalize_or_zero();
        let target = rim_center + towards * self.aim_offset;
        let spin = rev_per_s(self.spin);
        match self.launch_angle {
            Some(angle) => flight.throw_at_pitch(release, target, angle.to_radians(), spin),
            None => flight.throw_entering_at(release, target, ENTRY_ANGLE_DEGREES.to_radians(), spin),
        }
    }
}

/// What `swish simulate --shots` prints.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ShotsReport {
    pub scene: String,
    pub spot: String,
    pub seed: u64,
    pub shots: u32,
    pub made: u32,
    pub swishes: u32,
    /// Shots that touched the rim (made or not).
    pub rim_hits: u32,
    pub backboard_hits: u32,
    pub misses: u32,
    pub points: u32,
    /// What held all along (checked after every tick of [`steps_per_tick`] steps).
    pub checks: SoakChecks,
}

/// The invariants a long run of shots must keep: `swish simulate --scene hoop --shots 10000`.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SoakChecks {
    /// Checks in which some position or velocity was not finite.
    pub non_finite_states: u32,
    /// Checks in which a ball's centre was below the floor.
    pub balls_below_floor: u32,
    /// Checks in which a ball's centre was inside the backboard.
    pub balls_inside_backboard: u32,
    /// The longest any cord got, over its rest length.
    pub max_cord_stretch: f64,
    /// Shots whose make changed the score by other than exactly one make.
    pub makes_miscounted: u32,
    /// True when every check held: finite, no ball below the floor or in the board, no cord
    /// past 3x its rest length, every make counted once.
    pub all_held: bool,
}

/// The longest a cord may stretch in the soak check, over its rest length.
pub const MAX_CORD_STRETCH: f64 = 3.0;

impl SoakChecks {
    fn check(&mut self, sim: &HeadlessSim) {
        let s = sim.solver();
        if s.position.iter().chain(&s.velocity).any(|v| !v.is_finite()) {
            self.non_finite_states += 1;
        }
        let board = s
            .model
            .obstacles
            .iter()
            .find(|o| o.part == crate::physics::contacts::SurfacePart::Backboard);
        for i in s.model.particle_count..s.body_count() {
            let centre = s.position[i];
            self.balls_below_floor += u32::from(centre.y < 0.0);
            if let Some(board) = board {
                self.balls_inside_backboard += u32::from(board.shape.penetration(centre, 0.0).is_some());
            }
        }
        self.max_cord_stretch = self.max_cord_stretch.max(s.longest_spring_stretch());
    }

    fn conclude(&mut self) {
        self.all_held = self.non_finite_states == 0
            && self.balls_below_floor == 0
            && self.balls_inside_backboard == 0
            && self.max_cord_stretch <= MAX_CORD_STRETCH
            && self.makes_miscounted == 0;
    }
}

/// The steps of one of the game's fixed ticks (Bevy's default 64 Hz) at `dt`: the headless
/// shooter runs the scoring as often as the game does.
pub fn steps_per_tick(dt: f64) -> u64 {
    ((1.0 / 64.0) / dt).round().max(1.0) as u64
}

/// Throws `shots` shots from `spot` in `scene` (its own balls are taken out first), one after
/// the other, and reports what happened.
pub fn run_shots(scene: &SceneDescription, spot: Spot, shots: u32, seed: u64, shooting: Shooting) -> ShotsReport {
    run_shots_with_progress(scene, spot, shots, seed, shooting, |_| {})
}

/// As [`run_shots`], telling `shot_done` how many shots are done after each.
pub fn run_shots_with_progress(
    scene: &SceneDescription,
    spot: Spot,
    shots: u32,
    seed: u64,
    shooting: Shooting,
    mut shot_done: impl FnMut(u32),
) -> ShotsReport {
    let mut scene = scene.clone();
    scene.balls.clear();
    let mut sim = HeadlessSim::new_with(&scene, |app| {
        app.add_plugins(GamePlugin);
    });
    // As in the game, the net sleeps between shots and each ball wakes it: the soak covers that.
    sim.settings_mut().sleeping = true;
    sim.world_mut().resource_mut::<ReleaseSpin>().rev_per_s = shooting.spin;
    let settings = sim.world().resource::<crate::physics::PhysicsSettings>();
    let (flight, dt) = (Flight::basketball(settings), settings.dt);
    let target = sim.world().resource::<super::Basket>().center;
    let mut rng = ShotRng::new(seed);
    let mut report = ShotsReport {
        scene: scene.name.clone(),
        spot: spot.name.to_owned(),
        seed,
        shots,
        ..Default::default()
    };
    let release = spot.floor_position() + DVec3::Y * shooting.release_height;
    let aimed = shooting.aim(&flight, release, target);
    let steps = steps_per_tick(dt);
    for done in 1..=shots {
        let velocity = aimed.map_or(DVec3::ZERO, |v| shooting.noise.perturb(v, &mut rng));
        let made_before = sim.world().resource::<super::Score>().made;
        let ball = throw_ball(sim.world_mut(), release, velocity);
        let mut elapsed = 0.0;
        loop {
            sim.run_steps(steps);
            report.checks.check(&sim);
            elapsed += steps as f64 * dt;
            let shot = *sim.world().get::<Shot>(ball).expect("the shot's ball");
            let y = sim.world().get::<Position>(ball).map_or(0.0, |p| p.y);
            // Made, or down on the floor (a miss, or the made ball falling out of the net).
            let settled = shot.made && (shooting.until_called || y < 1.0);
            // Falling a ball's width below the rim and not in, it can no longer be made.
            let vy = sim.world().get::<crate::physics::Velocity>(ball).map_or(0.0, |v| v.y);
            let missed = shooting.until_called && !shot.made && y < target.y - 0.25 && vy < 0.0;
            if settled || missed || (shot.resolved && !shot.made) || elapsed > SHOT_TIMEOUT || !sim.is_stable() {
                break;
            }
        }
        let shot = *sim.world().get::<Shot>(ball).unwrap();
        let touches = *sim.world().get::<Touches>(ball).unwrap();
        let made_now = sim.world().resource::<super::Score>().made;
        report.checks.makes_miscounted += u32::from(made_now - made_before != u32::from(shot.made));
        report.made += u32::from(shot.made);
        report.misses += u32::from(!shot.made);
        report.points += if shot.made { shot.points } else { 0 };
        report.swishes += u32::from(shot.made && !touches.has(Touches::RIM) && !touches.has(Touches::BACKBOARD));
        report.rim_hits += u32::from(touches.has(Touches::RIM));
        report.backboard_hits += u32::from(touches.has(Touches::BACKBOARD));
        sim.world_mut().despawn(ball);
        shot_done(done);
    }
    report.checks.conclude();
    report
}
