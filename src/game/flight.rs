//! A thrown ball's free flight, traced ahead of the physics with the same forces (gravity and the
//! scene's air: `physics::air`), and the aim solved on it: what the headless shooter, the title's
//! demo, the aiming assist and the trajectory preview see.

use bevy::math::DVec3;

use crate::physics::PhysicsSettings;
use crate::physics::air::{Air, backspin};
use crate::physics::forces::gravity_force;
use crate::scene::builtin::court;

/// The tracer's step, s: classic RK4 on the ball's smooth flight stays within 1e-6 m of the
/// physics' own path at this step (`air::the_aims_tracer_follows_the_physics_flight`), and a step
/// moves a 9 m/s ball 1.8 cm, fine enough to see it graze the rim's rod.
pub const TRACE_STEP: f64 = 0.002;
/// The longest flight traced, s.
pub const TRACE_SECONDS: f64 = 6.0;

/// The fastest throw the aim solver tries, m/s (a 10 m three leaves at about 10).
pub const MAX_SOLVED_SPEED: f64 = 20.0;

/// Revolutions per second, to rad/s.
pub fn rev_per_s(rate: f64) -> f64 {
    rate * std::f64::consts::TAU
}

/// A ball in free flight: what moves it (gravity, the air) and what it is (radius, mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    pub gravity: DVec3,
    pub air: Option<Air>,
    pub radius: f64,
    pub mass: f64,
}

/// One instant of a traced flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightPoint {
    pub time: f64,
    pub position: DVec3,
    pub velocity: DVec3,
}

impl Flight {
    /// A regulation ball under the physics' gravity and air.
    pub fn basketball(settings: &PhysicsSettings) -> Self {
        Self {
            gravity: settings.gravity,
            air: settings.air,
            radius: court::BALL_RADIUS,
            mass: court::BALL_MASS,
        }
    }

    /// A regulation ball under `gravity` (m/s^2, downward) in a vacuum.
    pub fn in_vacuum(gravity: f64) -> Self {
        Self {
            gravity: DVec3::new(0.0, -gravity, 0.0),
            air: None,
            radius: court::BALL_RADIUS,
            mass: court::BALL_MASS,
        }
    }

    /// The acceleration at `velocity` spinning at `spin`: the model's force (gravity, then the
    /// air's `Air::force`) over the mass.
    fn acceleration(&self, velocity: DVec3, spin: DVec3) -> DVec3 {
        let mut force = gravity_force(self.mass, self.gravity);
        if let Some(air) = &self.air {
            force += air.force(self.radius, velocity, spin);
        }
        force * (1.0 / self.mass)
    }

    /// Traces the flight from `release` at `velocity` with `spin` (rad/s, constant: nothing in
    /// the air changes it), handing `visit` every point after the first, every
    /// [`TRACE_STEP`], until it returns false or [`TRACE_SECONDS`] have passed.
    pub fn trace(&self, release: DVec3, velocity: DVec3, spin: DVec3, mut visit: impl FnMut(FlightPoint) -> bool) {
        let h = TRACE_STEP;
        let (mut x, mut v) = (release, velocity);
        let steps = (TRACE_SECONDS / h).round() as usize;
        for i in 1..=steps {
            let k1v = self.acceleration(v, spin);
            let v2 = v + k1v * (0.5 * h);
            let k2v = self.acceleration(v2, spin);
            let v3 = v + k2v * (0.5 * h);
            let k3v = self.acceleration(v3, spin);
            let v4 = v + k3v * h;
            let k4v = self.acceleration(v4, spin);
            x += (v + 2.0 * v2 + 2.0 * v3 + v4) * (h / 6.0);
            v += (k1v + 2.0 * k2v + 2.0 * k3v + k4v) * (h / 6.0);
            let point = FlightPoint {
                time: i as f64 * h,
                position: x,
                velocity: v,
            };
            if !visit(point) {
                return;
            }
        }
    }

    /// Where the flight comes down through the height `y` (interpolated within the step), or
    /// `None` if it never does.
    pub fn descent_through(&self, release: DVec3, velocity: DVec3, spin: DVec3, y: f64) -> Option<FlightPoint> {
        let mut previous = FlightPoint {
            time: 0.0,
            position: release,
            velocity,
        };
        let mut found = None;
        self.trace(release, velocity, spin, |point| {
            if point.velocity.y < 0.0 && previous.position.y >= y && point.position.y < y {
                let s = (previous.position.y - y) / (previous.position.y - point.position.y);
                found = Some(FlightPoint {
                    time: previous.time + s * (point.time - previous.time),
                    position: previous.position.lerp(point.position, s),
                    velocity: previous.velocity.lerp(point.velocity, s),
                });
                return false;
            }
            previous = point;
            point.velocity.y >= 0.0 || point.position.y >= y
        });
        found
    }

    /// The launch velocity of a throw from `release` at `pitch` (radians above the horizontal)
    /// towards `target`, with `spin_rate` rad/s of backspin, whose ball comes down through the
    /// target's height at the target (the speed to 1e-6 m/s, the landing within 0.1 mm); `None`
    /// when no speed up to [`MAX_SOLVED_SPEED`] does (a launch too flat to come down there: its
    /// slowest throw that reaches the height already lands beyond the target).
    pub fn throw_at_pitch(&self, release: DVec3, target: DVec3, pitch: f64, spin_rate: f64) -> Option<DVec3> {
        self.landing_at_pitch(release, target, pitch, spin_rate)
            .map(|(velocity, _)| velocity)
    }

    /// [`Flight::throw_at_pitch`]'s launch velocity, and where its ball comes down through the
    /// target's height.
    fn landing_at_pitch(
        &self,
        release: DVec3,
        target: DVec3,
        pitch: f64,
        spin_rate: f64,
    ) -> Option<(DVec3, FlightPoint)> {
        let offset = target - release;
        let across = DVec3::new(offset.x, 0.0, offset.z);
        let distance = across.length();
        if distance < 1e-9 {
            return None;
        }
        let heading = across / distance;
        let launch = |speed: f64| (heading * pitch.cos() + DVec3::Y * pitch.sin()) * speed;
        let landing = |speed: f64| {
            let velocity = launch(speed);
            self.descent_through(release, velocity, backspin(velocity, spin_rate), target.y)
        };
        // How far past the target (along the heading) the ball comes down through its height;
        // a throw that never gets that high counts as a metre shorter than none at all.
        let overshoot = |point: Option<FlightPoint>| match point {
            Some(point) => (point.position - release).dot(heading) - distance,
            None => -distance - 1.0,
        };
        let speed = find_root(|speed| overshoot(landing(speed)), 0.5, MAX_SOLVED_SPEED, 1e-6)?;
        // A root at the jump where the throw first reaches the height is no answer.
        let point = landing(speed);
        (overshoot(point).abs() < 1e-4).then(|| (launch(speed), point.expect("it lands at the target")))
    }

    /// The throw from `release` with `spin_rate` rad/s of backspin whose ball passes through
    /// `target` coming down at `entry_angle` (radians below the horizontal), to 1e-6 rad; `None`
    /// when no arc does. The entry angle grows with the launch angle: the launch angles from the
    /// line of sight to 80 degrees are tried every 5 degrees for the two the answer lies between.
    pub fn throw_entering_at(&self, release: DVec3, target: DVec3, entry_angle: f64, spin_rate: f64) -> Option<DVec3> {
        let offset = target - release;
        let distance = DVec3::new(offset.x, 0.0, offset.z).length();
        let line_of_sight = offset.y.atan2(distance);
        let entry_error = |pitch: f64| {
            let (_, point) = self.landing_at_pitch(release, target, pitch, spin_rate)?;
            let v = point.velocity;
            Some((-v.y).atan2(DVec3::new(v.x, 0.0, v.z).length()) - entry_angle)
        };
        let (low, high) = (line_of_sight + 1e-3, 80f64.to_radians());
        let step = 5f64.to_radians();
        let mut below: Option<f64> = None;
        let mut pitch = low;
        while pitch <= high + 1e-12 {
            match entry_error(pitch) {
                Some(error) if error < 0.0 => below = Some(pitch),
                Some(_) => {
                    let start = below?;
                    let found = find_root(|p| entry_error(p).unwrap_or(f64::NAN), start, pitch, 1e-6)?;
                    return self.throw_at_pitch(release, target, found, spin_rate);
                }
                None => {}
            }
            pitch += step;
        }
        None
    }
}

/// A root of `f` in `[low, high]` where `f` changes sign, to `tolerance` in x (the bracket that
/// narrow, or a step that short): regula falsi with the Illinois halving, bisection where its
/// point falls outside. `None` without a sign change, or where `f` is not a number.
fn find_root(mut f: impl FnMut(f64) -> f64, low: f64, high: f64, tolerance: f64) -> Option<f64> {
    let (mut a, mut b) = (low, high);
    let (mut fa, mut fb) = (f(a), f(b));
    if !fa.is_finite() || !fb.is_finite() {
        return None;
    }
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if fa.signum() == fb.signum() {
        return None;
    }
    let mut side = 0;
    let mut last = f64::NAN;
    for _ in 0..200 {
        if (b - a).abs() < tolerance {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        if (x - last).abs() < 0.1 * tolerance {
            return Some(x);
        }
        last = x;
        let fx = f(x);
        if !fx.is_finite() {
            return None;
        }
        if fx == 0.0 {
            return Some(x);
        }
        if fx.signum() == fb.signum() {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Some(0.5 * (a + b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_finder_brackets_and_converges() {
        let root = find_root(|x| x * x - 2.0, 0.0, 2.0, 1e-12).unwrap();
        assert!((root - 2f64.sqrt()).abs() < 1e-11);
        assert_eq!(find_root(|x| x * x + 1.0, -1.0, 1.0, 1e-9), None);
        // A jump, as where a throw stops reaching the target's height.
        let step = find_root(|x| if x < 0.3 { -5.0 } else { x - 0.4 }, 0.0, 1.0, 1e-9).unwrap();
        assert!((step - 0.4).abs() < 1e-8, "{step}");
    }

    /// A launch too flat to come down at the target (its slowest throw that reaches the height
    /// already lands beyond it) has no answer, though its overshoot changes sign at that jump;
    /// a steeper one lands on the target.
    #[test]
    fn a_launch_too_flat_to_come_down_at_the_target_has_no_throw() {
        let flight = Flight {
            air: Some(Air::BASKETBALL),
            ..Flight::in_vacuum(9.8)
        };
        let (release, target) = (DVec3::new(0.0, 2.13, 4.6), DVec3::new(0.0, 3.04, 0.38));
        assert_eq!(flight.throw_at_pitch(release, target, 21f64.to_radians(), 18.85), None);
        let velocity = flight
            .throw_at_pitch(release, target, 30f64.to_radians(), 18.85)
            .unwrap();
        let down = flight
            .descent_through(release, velocity, backspin(velocity, 18.85), target.y)
            .unwrap();
        assert!((down.position - target).length() < 1e-4, "{}", down.position);
    }

    /// With drag the throw must be harder than in a vacuum, and with backspin's lift softer than
    /// with drag alone; each still comes down through the target.
    #[test]
    fn the_air_changes_the_solved_throw_as_it_should() {
        let (release, target) = (DVec3::new(0.0, 2.13, 4.57), DVec3::new(0.0, 3.048, 0.38));
        let pitch = 52f64.to_radians();
        let vacuum = Flight::in_vacuum(9.8);
        let drag = Flight {
            air: Some(Air {
                lift: false,
                ..Air::BASKETBALL
            }),
            ..vacuum
        };
        let lift = Flight {
            air: Some(Air::BASKETBALL),
            ..vacuum
        };
        let spin = rev_per_s(3.0);
        let v_vacuum = vacuum.throw_at_pitch(release, target, pitch, spin).unwrap().length();
        let v_drag = drag.throw_at_pitch(release, target, pitch, spin).unwrap().length();
        let v_lift = lift.throw_at_pitch(release, target, pitch, spin).unwrap().length();
        assert!(v_drag > v_vacuum && v_lift < v_drag, "{v_vacuum} {v_drag} {v_lift}");
        for flight in [vacuum, drag, lift] {
            let velocity = flight.throw_at_pitch(release, target, pitch, spin).unwrap();
            let down = flight
                .descent_through(release, velocity, backspin(velocity, spin), target.y)
                .unwrap();
            assert!((down.position - target).length() < 1e-5, "{}", down.position);
        }
    }
}
