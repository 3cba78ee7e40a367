//! Contact response as pure functions: the impulse and the push apart for two bodies touching
//! along a normal, with restitution and Coulomb friction. A static surface is a body of zero
//! inverse mass.

use bevy::math::DVec3;
use bevy::prelude::Reflect;
use serde::Deserialize;

/// How two surfaces meet: the normal restitution `e` (0 dead, 1 perfectly elastic) and the
/// Coulomb friction coefficient `mu` (tangential impulse at most `mu` times the normal one).
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub restitution: f64,
    pub friction: f64,
}

impl Material {
    pub const fn new(restitution: f64, friction: f64) -> Self {
        Self { restitution, friction }
    }
}

/// What resolving one contact does: `impulse` on body a (b gets the opposite), and how far to
/// push the two apart along the normal in total.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    pub impulse: DVec3,
    pub separation: f64,
    /// Static friction held: the bodies approached and friction stopped their sliding within
    /// Coulomb's cone (the tangential impulse needed was at most `mu` times the normal one).
    pub sticks: bool,
}

/// The response of bodies a and b (inverse masses `wa`, `wb`) touching along `normal` (from b
/// towards a) at `depth`, with relative velocity `relative_velocity = va - vb` at the contact.
///
/// - Approaching faster than `resting_speed`: the normal velocity is reversed and scaled by `e`,
///   as in the seed's exchange of normal components by mass; slower, it is stopped (a resting
///   contact does not bounce, so it does not jitter).
/// - Friction takes tangential velocity, at most `mu` times the normal impulse (Coulomb), so a
///   sliding body decelerates at `mu g` on a floor.
/// - The bodies are pushed apart by `(1 + e) depth`: the penetration is mirrored, as if the bounce
///   had happened at the moment of contact inside the step. Nothing sinks.
pub fn resolve(
    relative_velocity: DVec3,
    normal: DVec3,
    depth: f64,
    wa: f64,
    wb: f64,
    material: Material,
    resting_speed: f64,
) -> Response {
    let bodies = EffectiveMass {
        a: wa,
        b: wb,
        turning: 0.0,
    };
    resolve_turning(relative_velocity, normal, depth, bodies, material, resting_speed)
}

/// How two touching bodies answer an impulse at the contact point: their inverse masses, and
/// `turning`, how much more the point's tangential velocity changes because the bodies turn
/// (`r^2 / I` of each ball that touches, summed: a sphere's contact point is `r` from its centre
/// along the normal, so every tangential direction gets the same; 0 for knots and static shapes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectiveMass {
    pub a: f64,
    pub b: f64,
    pub turning: f64,
}

/// As [`resolve`], with `relative_velocity` the contact points' (`v + w x r` of each) and the
/// bodies' rotation in the friction: the impulse that stops the slip is
/// `|v_t| / (wa + wb + turning)`, at most `mu` times the normal impulse (which the rotation of a
/// sphere does not change: its normal passes through the centre).
pub fn resolve_turning(
    relative_velocity: DVec3,
    normal: DVec3,
    depth: f64,
    bodies: EffectiveMass,
    material: Material,
    resting_speed: f64,
) -> Response {
    let (wa, wb) = (bodies.a, bodies.b);
    let inverse_mass = wa + wb;
    let normal_speed = relative_velocity.dot(normal);
    if inverse_mass <= 0.0 {
        return Response {
            impulse: DVec3::ZERO,
            separation: 0.0,
            sticks: false,
        };
    }
    if normal_speed >= 0.0 {
        // Already separating: only undo the overlap.
        return Response {
            impulse: DVec3::ZERO,
            separation: depth,
            sticks: false,
        };
    }
    let e = if -normal_speed > resting_speed {
        material.restitution
    } else {
        0.0
    };
    let normal_impulse = -(1.0 + e) * normal_speed / inverse_mass;
    let tangential = relative_velocity - normal * normal_speed;
    let tangential_speed = tangential.length();
    // Enough to stop the sliding, but no more than Coulomb allows.
    let stop = tangential_speed / (inverse_mass + bodies.turning);
    let limit = material.friction * normal_impulse;
    let friction_impulse = if tangential_speed > 0.0 {
        -tangential * (stop.min(limit) / tangential_speed)
    } else {
        DVec3::ZERO
    };
    Response {
        impulse: normal * normal_impulse + friction_impulse,
        separation: (1.0 + e) * depth,
        sticks: stop <= limit,
    }
}

/// Rolling resistance on a ball (inverse mass `w`, inverse inertia `turn`, `radius`) that rolls
/// on a surface of `normal`, for the step's resisting impulse `resistance` (the coefficient times
/// the normal impulse): its rolling slows as a whole (the ball's `m + I / r^2` resists, so it
/// goes on rolling without slip), and so does its spin about the normal; neither is reversed.
pub fn resist_rolling(
    velocity: &mut DVec3,
    spin: &mut DVec3,
    normal: DVec3,
    radius: f64,
    w: f64,
    turn: f64,
    resistance: f64,
) {
    if resistance <= 0.0 || w <= 0.0 {
        return;
    }
    let rolling = *velocity - normal * velocity.dot(normal);
    let speed = rolling.length();
    if speed > 0.0 {
        let resisting_mass = 1.0 / w
            + if turn > 0.0 {
                1.0 / (radius * radius * turn)
            } else {
                0.0
            };
        let slowed = (resistance / resisting_mass).min(speed);
        let change = -rolling * (slowed / speed);
        *velocity += change;
        // Rolling is `v = r (w x n)`: the spin changes with the velocity.
        if turn > 0.0 {
            *spin += normal.cross(change) / radius;
        }
    }
    let pivot = spin.dot(normal);
    let slowed = (resistance * radius * turn).min(pivot.abs());
    *spin -= normal * (slowed * pivot.signum());
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRICTIONLESS: f64 = 0.0;

    #[test]
    fn head_on_equal_masses_exchange_velocities_when_elastic() {
        let r = resolve(
            DVec3::new(-2.0, 0.0, 0.0),
            DVec3::X,
            0.0,
            1.0,
            1.0,
            Material::new(1.0, FRICTIONLESS),
            0.0,
        );
        // va' = va + impulse * wa: a (moving at -1) and b (at +1) swap.
        assert_eq!(r.impulse, DVec3::new(2.0, 0.0, 0.0));
    }

    #[test]
    fn static_bounce_reverses_and_scales_the_normal_velocity() {
        let v = DVec3::new(1.0, -5.0, 0.0);
        let r = resolve(v, DVec3::Y, 0.01, 2.0, 0.0, Material::new(0.8, FRICTIONLESS), 0.05);
        let after = v + r.impulse * 2.0;
        assert!((after - DVec3::new(1.0, 4.0, 0.0)).length() < 1e-12, "{after}");
        assert!(
            (r.separation - 0.018).abs() < 1e-15,
            "the 1 cm overlap is mirrored by e"
        );
    }

    #[test]
    fn slow_contacts_stop_instead_of_bouncing() {
        let v = DVec3::new(0.0, -0.01, 0.0);
        let r = resolve(v, DVec3::Y, 1e-5, 1.0, 0.0, Material::new(0.8, 0.5), 0.05);
        assert_eq!((v + r.impulse).y, 0.0);
        assert_eq!(r.separation, 1e-5);
    }

    #[test]
    fn friction_is_capped_by_coulomb_and_never_reverses_sliding() {
        let v = DVec3::new(3.0, -1.0, 0.0);
        let r = resolve(v, DVec3::Y, 0.0, 1.0, 0.0, Material::new(0.0, 0.5), 0.0);
        assert!(
            ((v + r.impulse).x - 2.5).abs() < 1e-12,
            "friction impulse is mu times the normal one"
        );
        assert!(!r.sticks, "it slides on");
        let slow = DVec3::new(0.1, -1.0, 0.0);
        let r = resolve(slow, DVec3::Y, 0.0, 1.0, 0.0, Material::new(0.0, 0.5), 0.0);
        assert_eq!((slow + r.impulse).x, 0.0, "friction stops the sliding, no more");
        assert!(r.sticks, "and holds it");
    }
}
