//! The force formulas, as pure functions: gravity, Hooke springs, dampers along a spring, and the
//! spring Jacobians the implicit integrator needs. Every force here is the one on end `a`; end `b`
//! gets the opposite.

use bevy::math::{DMat3, DVec3};

/// Gravity on a body of mass `mass`.
#[inline(always)]
pub fn gravity_force(mass: f64, gravity: DVec3) -> DVec3 {
    gravity * mass
}

/// Hooke's law as in the seed: `f_a = -ks (|xa - xb| - r) (xa - xb) / |xa - xb|`.
/// Coincident ends have no direction, so they feel no force.
#[inline]
pub fn spring_force(xa: DVec3, xb: DVec3, rest_length: f64, stiffness: f64) -> DVec3 {
    let d = xa - xb;
    let length = d.length();
    if length <= f64::MIN_POSITIVE {
        return DVec3::ZERO;
    }
    -stiffness * (length - rest_length) * (d / length)
}

/// The damper along the spring as in the seed: `f_a = -kd ((va - vb) . u) u`, u = unit(xa - xb).
#[inline]
pub fn damper_force(xa: DVec3, xb: DVec3, va: DVec3, vb: DVec3, damping: f64) -> DVec3 {
    let d = xa - xb;
    let length = d.length();
    if length <= f64::MIN_POSITIVE {
        return DVec3::ZERO;
    }
    let u = d / length;
    -damping * (va - vb).dot(u) * u
}

/// Spring plus damper on end `a`, from the separation `d = xa - xb` and the relative velocity
/// `w = va - vb`: `d` times [`spring_damper_coefficient_from`].
#[inline(always)]
pub fn spring_damper_force(d: DVec3, w: DVec3, rest_length: f64, stiffness: f64, damping: f64) -> DVec3 {
    d * spring_damper_coefficient_from(d.length_squared(), w.dot(d), rest_length, stiffness, damping)
}

/// The spring plus damper force on end `a` is `d` times this scalar,
/// `-(ks (l - r) + kd (w . d) / l) / l` with `l = |d|` (one square root and one division), from
/// `|d|^2` and `w . d` alone: the form the solver's hot loop calls, on arrays of them. Coincident
/// ends give 0. Written without a branch, so that a loop of it vectorizes: the coincident case is
/// chosen at the end.
#[inline(always)]
pub fn spring_damper_coefficient_from(
    length_sq: f64,
    w_dot_d: f64,
    rest_length: f64,
    stiffness: f64,
    damping: f64,
) -> f64 {
    let coefficient = coefficient_of_ends_apart(length_sq, w_dot_d, rest_length, stiffness, damping);
    if ends_apart(length_sq) { coefficient } else { 0.0 }
}

/// [`spring_damper_coefficient_from`] before the coincident ends' zero: not finite when they are.
#[inline(always)]
fn coefficient_of_ends_apart(length_sq: f64, w_dot_d: f64, rest_length: f64, stiffness: f64, damping: f64) -> f64 {
    let inv_length = length_sq.sqrt().recip();
    let length = length_sq * inv_length;
    -(stiffness * (length - rest_length) + damping * w_dot_d * inv_length) * inv_length
}

/// Whether the ends are far enough apart to give the spring a direction (also true for a NaN
/// length, which then stays NaN).
#[inline(always)]
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "true for NaN, in one compare (`> MIN_POSITIVE | is_nan` is two in lanes)"
)]
fn ends_apart(length_sq: f64) -> bool {
    !(length_sq <= f64::MIN_POSITIVE)
}

/// The slack rule from `|d|^2` alone: a tension-only spring shorter than its rest length. Both
/// operands are always evaluated (`&`, not `&&`), so that a loop of it has no branch and
/// vectorizes.
#[inline(always)]
pub fn is_slack(tension_only: bool, length_sq: f64, rest_length: f64) -> bool {
    tension_only & (length_sq < rest_length * rest_length)
}

/// The coefficient of [`spring_damper_coefficient_from`] for a spring that may be tension-only:
/// a tension-only spring (a hoop net's cord) pulls or does nothing. It is slack (no force) when
/// shorter than its rest length, and its tension `ks (l - r) + kd (w . d) / l` is clamped at
/// zero, so that a taut one whose ends close faster than its spring can follow goes slack instead
/// of pushing them apart.
/// Branch-free like the coefficient itself (the solver's hot loop calls it on arrays).
#[inline(always)]
pub fn tension_only_or_two_way_coefficient(
    tension_only: bool,
    length_sq: f64,
    w_dot_d: f64,
    rest_length: f64,
    stiffness: f64,
    damping: f64,
) -> f64 {
    let coefficient = coefficient_of_ends_apart(length_sq, w_dot_d, rest_length, stiffness, damping);
    // The force on end a is `d` times the coefficient, so a pull (positive tension) is a
    // coefficient below zero. Kept are the coefficients of ends apart, of a two-way spring or of
    // a tension-only one neither slack nor pushing (a zero or NaN coefficient is not kept); the
    // rest are +0.0. The choice is a mask on the bits, not a chain of selects: in lanes every
    // condition is a compare's mask of all ones or zeros, so the whole choice is three ands.
    let pulls = !is_slack(tension_only, length_sq, rest_length) & (coefficient < 0.0);
    let keep = ends_apart(length_sq) & (!tension_only | pulls);
    f64::from_bits(coefficient.to_bits() & 0u64.wrapping_sub(keep as u64))
}

/// Potential energy stored in a Hooke spring: `ks (l - r)^2 / 2`.
#[inline]
pub fn spring_potential_energy(xa: DVec3, xb: DVec3, rest_length: f64, stiffness: f64) -> f64 {
    let stretch = (xa - xb).length() - rest_length;
    0.5 * stiffness * stretch * stretch
}

/// The Hooke Jacobian of one spring, in the form `d f_a / d x_a = -(axial u u^T + transverse (I - u u^T))`.
///
/// `axial` is ks; `transverse` is the geometric term `ks (1 - r/l)`, which is negative for a
/// compressed spring. Baraff & Witkin (1998) clamp it at zero so that the implicit system stays
/// symmetric positive definite and conjugate gradient applies; `clamp_compression` does that.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HookeJacobian {
    pub direction: DVec3,
    pub axial: f64,
    pub transverse: f64,
}

#[inline]
pub fn hooke_jacobian(d: DVec3, rest_length: f64, stiffness: f64, clamp_compression: bool) -> HookeJacobian {
    let length = d.length();
    if length <= f64::MIN_POSITIVE {
        return HookeJacobian {
            direction: DVec3::ZERO,
            axial: 0.0,
            transverse: 0.0,
        };
    }
    let mut geometric = 1.0 - rest_length / length;
    if clamp_compression {
        geometric = geometric.max(0.0);
    }
    HookeJacobian {
        direction: d / length,
        axial: stiffness,
        transverse: stiffness * geometric,
    }
}

impl HookeJacobian {
    /// `-(d f_a / d x_a)` applied to `p`: `axial u (u.p) + transverse (p - u (u.p))`.
    #[inline(always)]
    pub fn stiffness_times(&self, p: DVec3) -> DVec3 {
        let along = self.direction * self.direction.dot(p);
        along * self.axial + (p - along) * self.transverse
    }

    /// The full 3x3 matrix `d f_a / d x_a`.
    pub fn matrix(&self) -> DMat3 {
        let uu = outer(self.direction, self.direction);
        -(uu * self.axial + (DMat3::IDENTITY - uu) * self.transverse)
    }
}

/// `d f_a / d v_a` of the damper: `-kd u u^T`.
pub fn damper_jacobian(d: DVec3, damping: f64) -> DMat3 {
    let length = d.length();
    if length <= f64::MIN_POSITIVE {
        return DMat3::ZERO;
    }
    let u = d / length;
    -(outer(u, u) * damping)
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    const XA: DVec3 = DVec3::new(0.3, 1.2, -0.4);
    const XB: DVec3 = DVec3::new(-0.5, 0.9, 0.6);

    #[test]
    fn stretched_spring_pulls_the_ends_together() {
        let f = spring_force(DVec3::new(2.0, 0.0, 0.0), DVec3::ZERO, 1.0, 100.0);
        assert_eq!(
            f,
            DVec3::new(-100.0, 0.0, 0.0),
            "a spring stretched by 1 m with ks 100 pulls a by 100 N towards b"
        );
        let f = spring_force(DVec3::new(0.5, 0.0, 0.0), DVec3::ZERO, 1.0, 100.0);
        assert_eq!(
            f,
            DVec3::new(50.0, 0.0, 0.0),
            "a compressed spring pushes a away from b"
        );
    }

    #[test]
    fn damper_acts_only_along_the_spring() {
        let f = damper_force(DVec3::X, DVec3::ZERO, DVec3::new(2.0, 5.0, -3.0), DVec3::ZERO, 10.0);
        assert_eq!(
            f,
            DVec3::new(-20.0, 0.0, 0.0),
            "only the separating speed (2 m/s along x) is damped"
        );
    }

    #[test]
    fn combined_form_matches_the_homeworks_two_formulas() {
        let (va, vb) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(0.2, 0.1, -0.7));
        let expected = spring_force(XA, XB, 0.8, 2500.0) + damper_force(XA, XB, va, vb, 50.0);
        let got = spring_damper_force(XA - XB, va - vb, 0.8, 2500.0, 50.0);
        assert!(
            (got - expected).length() < 1e-11 * expected.length(),
            "{got} != {expected}"
        );
    }

    #[test]
    fn coincident_ends_give_no_force_and_no_nan() {
        assert_eq!(spring_force(XA, XA, 1.0, 10.0), DVec3::ZERO);
        assert_eq!(damper_force(XA, XA, DVec3::X, DVec3::Y, 10.0), DVec3::ZERO);
        assert_eq!(spring_damper_force(DVec3::ZERO, DVec3::X, 1.0, 10.0, 1.0), DVec3::ZERO);
        for tension_only in [false, true] {
            let c = tension_only_or_two_way_coefficient(tension_only, 0.0, 0.0, 1.0, 10.0, 1.0);
            assert_eq!(
                c.to_bits(),
                0,
                "coincident ends, tension-only {tension_only}: +0.0, not {c}"
            );
        }
        // Not slack (a rest length of 0) and pulling (-inf): still no force, the ends coincide.
        let c = tension_only_or_two_way_coefficient(true, 1e-310, 1.0, 0.0, 10.0, 1.0);
        assert_eq!(c.to_bits(), 0, "coincident ends of a taut cord: +0.0, not {c}");
    }

    /// A blown-up state must stay visible: a NaN separation gives a two-way spring a NaN force,
    /// not zero; a cord (tension-only) never pushes, so its NaN is no force.
    #[test]
    fn a_nan_gives_a_two_way_spring_a_nan_force_and_a_cord_none() {
        assert!(spring_damper_coefficient_from(f64::NAN, 0.0, 1.0, 10.0, 1.0).is_nan());
        assert!(tension_only_or_two_way_coefficient(false, f64::NAN, 0.0, 1.0, 10.0, 1.0).is_nan());
        // A taut cord's NaN coefficient is no pull: +0.0 (as the clamp of any other push).
        let c = tension_only_or_two_way_coefficient(true, 1.0, f64::NAN, 0.5, 10.0, 1.0);
        assert_eq!(c.to_bits(), 0, "a taut cord's NaN coefficient: +0.0, not {c}");
    }

    #[test]
    fn hooke_jacobian_matches_finite_differences() {
        let (rest, ks) = (0.8, 2500.0);
        let jac = hooke_jacobian(XA - XB, rest, ks, false).matrix();
        let h = 1e-6;
        for axis in 0..3 {
            let mut e = DVec3::ZERO;
            e[axis] = h;
            let numeric = (spring_force(XA + e, XB, rest, ks) - spring_force(XA - e, XB, rest, ks)) / (2.0 * h);
            let analytic = jac.col(axis);
            assert!(
                (numeric - analytic).length() < 1e-5 * ks,
                "column {axis}: {numeric} vs {analytic}"
            );
        }
    }

    #[test]
    fn damper_jacobian_matches_finite_differences() {
        let jac = damper_jacobian(XA - XB, 50.0);
        for axis in 0..3 {
            let mut e = DVec3::ZERO;
            e[axis] = 1.0;
            // The damper is linear in the velocity, so one difference is exact.
            let numeric = damper_force(XA, XB, e, DVec3::ZERO, 50.0);
            assert!((numeric - jac.col(axis)).length() < 1e-12, "column {axis}");
        }
    }

    #[test]
    fn clamped_jacobian_drops_only_the_compressed_geometric_term() {
        let compressed = hooke_jacobian(DVec3::new(0.5, 0.0, 0.0), 1.0, 100.0, true);
        assert_eq!(compressed.transverse, 0.0);
        let stretched = hooke_jacobian(DVec3::new(2.0, 0.0, 0.0), 1.0, 100.0, true);
        assert_eq!(stretched.transverse, 50.0);
        let p = DVec3::new(1.0, 2.0, 3.0);
        assert_eq!(stretched.stiffness_times(p), -(stretched.matrix() * p));
    }

    #[test]
    fn a_tension_only_spring_pulls_or_does_nothing() {
        let (rest, ks, kd) = (0.5, 1000.0, 5.0);
        let d = DVec3::new(0.5001, 0.0, 0.0);
        let closing = DVec3::new(-1.0, 0.0, 0.0); // the ends approach at 1 m/s
        let c = |tension_only, d: DVec3, w: DVec3| {
            tension_only_or_two_way_coefficient(tension_only, d.length_squared(), w.dot(d), rest, ks, kd)
        };
        // ks * 1e-4 m = 0.1 N of spring against kd * 1 m/s = 5 N of damper: a spring pushes.
        assert!(
            c(false, d, closing) > 0.0,
            "a two-way spring pushes its closing ends apart"
        );
        assert_eq!(
            c(true, d, closing).to_bits(),
            0,
            "a tension-only spring's tension never goes below zero: +0.0 on every kernel"
        );
        let opening = -closing;
        let expected = spring_damper_coefficient_from(d.length_squared(), opening.dot(d), rest, ks, kd);
        assert_eq!(c(true, d, opening), expected, "taut, it pulls as a two-way spring");
        let short = DVec3::new(0.4, 0.0, 0.0);
        assert_eq!(
            c(true, short, opening).to_bits(),
            0,
            "shorter than its rest length, it is slack: +0.0"
        );
        assert!(
            spring_damper_coefficient_from(short.length_squared(), (opening * 100.0).dot(short), rest, ks, kd) < 0.0,
            "the damper of ends opening fast pulls"
        );
        assert_eq!(
            c(true, short, opening * 100.0).to_bits(),
            0,
            "shorter than its rest length, it is slack even while its damper would pull"
        );
        let at_rest = DVec3::new(rest, 0.0, 0.0);
        assert_eq!(
            spring_damper_coefficient_from(at_rest.length_squared(), 0.0, rest, ks, kd).to_bits(),
            (-0.0f64).to_bits(),
            "at its rest length and still, a spring's coefficient is -0.0"
        );
        assert_eq!(
            c(true, at_rest, DVec3::ZERO).to_bits(),
            0,
            "which a tension-only one makes +0.0"
        );
        assert!(c(false, short, DVec3::ZERO) > 0.0, "a compressed spring pushes");
    }

    #[test]
    fn potential_energy_is_half_ks_stretch_squared() {
        let e = spring_potential_energy(DVec3::new(1.5, 0.0, 0.0), DVec3::ZERO, 1.0, 100.0);
        assert!((e - 12.5).abs() < 1e-12);
    }
}
