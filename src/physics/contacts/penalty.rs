//! The smooth ball-cord contact ([`CordContact::Penalty`]): a force inside every force
//! evaluation instead of an impulse after the step, for the lab's accuracy studies.
//!
//! The impulse contact of the game acts once per step, so its effect depends on where the steps
//! fall, and no step is small enough to make a run converge (see docs/lab.md, "Work against
//! precision"). Here each cord is a row of `samples` contact points at fixed places along it
//! (`s = (k + 1/2) / samples`), and a ball whose surface is `depth` into one (within
//! `ball radius + cord radius` of it) is pushed out by `stiffness * depth^3`, the opposite force
//! shared by the cord's two knots as `(1 - s, s)`. Every part of that is a smooth function of the
//! positions (the cube makes the force twice continuously differentiable where a contact starts),
//! so the integrators see an ordinary ODE and keep their orders through a contact. Equal and
//! opposite: momentum is kept. It is elastic; the cords' dampers and drag take the energy.

use bevy::math::DVec3;

use super::settings::CordContact;
use super::shapes::Aabb;
use crate::physics::model::MassSpringModel;

/// The push of one contact point `depth` m into a ball's surface, N: `stiffness * depth^3`, zero
/// when it is not in (`depth <= 0`).
#[inline]
pub fn penalty_force(depth: f64, stiffness: f64) -> f64 {
    if depth > 0.0 {
        stiffness * depth * depth * depth
    } else {
        0.0
    }
}

/// How fast the push grows with depth, N/m: `3 stiffness depth^2`, the derivative of
/// [`penalty_force`] (implicit Euler's linearization of the contact).
#[inline]
pub fn penalty_stiffness(depth: f64, stiffness: f64) -> f64 {
    if depth > 0.0 {
        3.0 * stiffness * depth * depth
    } else {
        0.0
    }
}

/// The energy stored in one contact point `depth` m in, J: `stiffness * depth^4 / 4`, whose
/// derivative is [`penalty_force`].
#[inline]
pub fn penalty_potential_energy(depth: f64, stiffness: f64) -> f64 {
    if depth > 0.0 {
        0.25 * stiffness * depth.powi(4)
    } else {
        0.0
    }
}

/// The place along a cord (0 at its first knot, 1 at its second) of contact point `k` of
/// `samples`.
#[inline]
pub fn sample_place(k: u32, samples: u32) -> f64 {
    (k as f64 + 0.5) / samples as f64
}

/// One contact point of a cord inside a ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CordTouch {
    /// Which ball (`MassSpringModel::ball_radius` index), and its body index.
    pub ball: usize,
    pub ball_body: usize,
    /// The cord's knots.
    pub a: usize,
    pub b: usize,
    /// Where along the cord the point is (0 at `a`, 1 at `b`).
    pub s: f64,
    /// From the point to the ball's centre, m.
    pub offset: DVec3,
    /// How far the point is inside the ball's surface (grown by the cord's radius), m.
    pub depth: f64,
}

/// Calls `touch` for every contact point of every cord inside a ball. The boxes only skip what
/// cannot touch; they change no result.
#[inline]
pub fn for_each_cord_contact(model: &MassSpringModel, x: &[DVec3], samples: u32, mut touch: impl FnMut(CordTouch)) {
    if model.cords.is_empty() || model.ball_radius.is_empty() {
        return;
    }
    let Some(net) = Aabb::around(&x[..model.particle_count]) else {
        return;
    };
    let cord_radius = model.contacts.cord_radius;
    for (ball, &radius) in model.ball_radius.iter().enumerate() {
        let i = model.ball_body(ball);
        let reach = radius + cord_radius;
        if !net.may_touch_sphere(x[i], reach) {
            continue;
        }
        for &cord in &model.cords {
            let spring = model.springs[cord as usize];
            let (a, b) = (spring.a as usize, spring.b as usize);
            let (low, high) = (x[a].min(x[b]), x[a].max(x[b]));
            if !(Aabb { low, high }).may_touch_sphere(x[i], reach) {
                continue;
            }
            for k in 0..samples {
                let s = sample_place(k, samples);
                let offset = x[i] - x[a].lerp(x[b], s);
                let distance_sq = offset.length_squared();
                if distance_sq < reach * reach && distance_sq > 0.0 {
                    touch(CordTouch {
                        ball,
                        ball_body: i,
                        a,
                        b,
                        s,
                        offset,
                        depth: reach - distance_sq.sqrt(),
                    });
                }
            }
        }
    }
}

/// Adds the penalty forces of every ball on every cord into `f` (nothing for
/// [`CordContact::Impulse`]).
pub(crate) fn add_cord_penalty_forces(model: &MassSpringModel, x: &[DVec3], f: &mut [DVec3]) {
    let CordContact::Penalty { stiffness, samples } = model.contacts.cord_contact else {
        return;
    };
    for_each_cord_contact(model, x, samples, |touch| {
        let push = touch.offset * (penalty_force(touch.depth, stiffness) / touch.offset.length());
        f[touch.ball_body] += push;
        f[touch.a] -= push * (1.0 - touch.s);
        f[touch.b] -= push * touch.s;
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::state::{PhysicsState, SpringParameters};

    #[test]
    fn the_stored_energy_is_the_integral_of_the_push() {
        let (k, h) = (1e7, 1e-7);
        for depth in [0.0005, 0.002, 0.01] {
            let numeric = (penalty_potential_energy(depth + h, k) - penalty_potential_energy(depth - h, k)) / (2.0 * h);
            let push = penalty_force(depth, k);
            assert!((numeric / push - 1.0).abs() < 1e-6, "at {depth} m: {numeric} vs {push}");
        }
        assert_eq!(penalty_potential_energy(-0.01, k), 0.0);
    }

    #[test]
    fn the_push_is_cubic_in_depth_and_starts_at_zero() {
        assert_eq!(penalty_force(-0.01, 1e6), 0.0);
        assert_eq!(penalty_force(0.0, 1e6), 0.0);
        let (f1, f2) = (penalty_force(0.001, 1e6), penalty_force(0.002, 1e6));
        assert!((f1 - 1e-3).abs() < 1e-15, "{f1}");
        assert!(
            (f2 / f1 - 8.0).abs() < 1e-9,
            "doubling the depth pushes 8 times as hard"
        );
    }

    #[test]
    fn the_penalty_stiffness_is_the_pushs_derivative() {
        for depth in [-0.001, 0.0, 0.0005, 0.003] {
            let h = 1e-9;
            let numeric = (penalty_force(depth + h, 1e7) - penalty_force(depth - h, 1e7)) / (2.0 * h);
            let exact = penalty_stiffness(depth, 1e7);
            assert!(
                (numeric - exact).abs() <= 1e-5 * exact.abs() + 1e-6,
                "at {depth}: {numeric} vs {exact}"
            );
        }
    }

    #[test]
    fn contact_points_sit_at_the_middles_of_equal_parts() {
        let places: Vec<f64> = (0..4).map(|k| sample_place(k, 4)).collect();
        assert_eq!(places, vec![0.125, 0.375, 0.625, 0.875]);
    }

    /// A ball pressed on a free cord: the forces are equal and opposite, and push the ball away.
    #[test]
    fn a_ball_on_a_cord_is_pushed_off_and_the_cord_pushed_back_equally() {
        let mut solver = PhysicsState::new(DVec3::ZERO);
        let a = solver.add_particle(DVec3::new(-0.1, 0.0, 0.0), DVec3::ZERO, 0.01, false);
        let b = solver.add_particle(DVec3::new(0.2, 0.0, 0.0), DVec3::ZERO, 0.01, false);
        solver.add_spring(
            a,
            b,
            SpringParameters {
                cord: true,
                ..SpringParameters::new(0.3, 100.0, 0.0)
            },
        );
        let ball = solver.add_ball(DVec3::new(0.0, 0.1, 0.0), DVec3::ZERO, 0.6, 0.105);
        solver.model.contacts.cord_radius = 0.0;
        solver.model.contacts.cord_contact = CordContact::Penalty {
            stiffness: 1e7,
            samples: 4,
        };
        let mut f = vec![DVec3::ZERO; 3];
        add_cord_penalty_forces(&solver.model, &solver.position, &mut f);
        assert!(f[ball].y > 0.0, "the ball is pushed up, off the cord: {}", f[ball]);
        assert!(f[a].y < 0.0 && f[b].y < 0.0, "both knots are pushed down");
        let total: DVec3 = f.iter().sum();
        assert!(total.length() < 1e-12 * f[ball].length(), "net force {total}");
        // The nearer knot to the points pressed takes more.
        assert!(f[a].y < f[b].y, "{} {}", f[a], f[b]);

        solver.model.contacts.cord_contact = CordContact::Impulse;
        let mut none = vec![DVec3::ZERO; 3];
        add_cord_penalty_forces(&solver.model, &solver.position, &mut none);
        assert!(none.iter().all(|f| *f == DVec3::ZERO));
    }
}
