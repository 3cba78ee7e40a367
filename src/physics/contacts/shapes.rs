//! Closest points and penetration of a sphere against the static shapes and against a cord
//! segment, as pure functions. Each returns the contact normal (pointing from the shape towards
//! the sphere's centre) and the depth, or `None` when they do not touch.

use bevy::math::DVec3;
use bevy::prelude::Reflect;

/// A static shape a ball or a knot can hit.
#[derive(Reflect, Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// The half-space below a plane (the floor): everything on the far side of `normal` is solid.
    Plane { point: DVec3, normal: DVec3 },
    /// An axis-aligned solid box (a backboard, a pole).
    Box { center: DVec3, half_extents: DVec3 },
    /// A solid torus: the circle of `major_radius` around `axis` through `center`, swept by a
    /// tube of `minor_radius` (a rim: the circle is the rod's centre line).
    Torus {
        center: DVec3,
        axis: DVec3,
        major_radius: f64,
        minor_radius: f64,
    },
}

/// Where a sphere touches something: the unit normal towards the sphere, and how deep it is in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penetration {
    pub normal: DVec3,
    pub depth: f64,
}

impl Shape {
    /// A sphere around the whole shape, `(centre, radius)`, for a cheap early out; `None` for
    /// the unbounded plane.
    pub fn bounding_sphere(&self) -> Option<(DVec3, f64)> {
        match *self {
            Shape::Plane { .. } => None,
            Shape::Box { center, half_extents } => Some((center, half_extents.length())),
            Shape::Torus {
                center,
                major_radius,
                minor_radius,
                ..
            } => Some((center, major_radius + minor_radius)),
        }
    }

    /// The sphere at `center` with `radius` against this shape.
    pub fn penetration(&self, center: DVec3, radius: f64) -> Option<Penetration> {
        match *self {
            Shape::Plane { point, normal } => {
                let distance = normal.dot(center - point);
                (distance < radius).then_some(Penetration {
                    normal,
                    depth: radius - distance,
                })
            }
            Shape::Box {
                center: box_center,
                half_extents,
            } => sphere_box(center - box_center, half_extents, radius),
            Shape::Torus {
                center: torus_center,
                axis,
                major_radius,
                minor_radius,
            } => {
                let w = center - torus_center;
                let along_axis = axis.dot(w);
                // Farther from the torus' plane than the tube's radius: nowhere near the tube.
                if along_axis.abs() >= minor_radius + radius {
                    return None;
                }
                let radial = w - axis * along_axis;
                let length = radial.length();
                // On the axis every point of the circle is equally close: pick any direction.
                let direction = if length > 1e-12 {
                    radial / length
                } else {
                    axis.any_orthonormal_vector()
                };
                sphere_point(center, torus_center + direction * major_radius, radius + minor_radius)
            }
        }
    }
}

fn sphere_point(center: DVec3, point: DVec3, reach: f64) -> Option<Penetration> {
    let offset = center - point;
    // Most tests miss: compare squares, and take the root only for a contact.
    let distance_sq = offset.length_squared();
    if distance_sq >= reach * reach {
        return None;
    }
    let distance = distance_sq.sqrt();
    let normal = if distance > 1e-12 { offset / distance } else { DVec3::Y };
    Some(Penetration {
        normal,
        depth: reach - distance,
    })
}

/// `local` is the sphere's centre relative to the box centre.
fn sphere_box(local: DVec3, half: DVec3, radius: f64) -> Option<Penetration> {
    let clamped = local.clamp(-half, half);
    if clamped != local {
        return sphere_point(local, clamped, radius);
    }
    // The centre is inside: push out through the nearest face.
    let room = half - local.abs();
    let axis = if room.x <= room.y && room.x <= room.z {
        0
    } else if room.y <= room.z {
        1
    } else {
        2
    };
    let mut normal = DVec3::ZERO;
    normal[axis] = if local[axis] >= 0.0 { 1.0 } else { -1.0 };
    Some(Penetration {
        normal,
        depth: radius + room[axis],
    })
}

/// The closest point of segment `a`-`b` to `point`, as the fraction `t` from `a`.
pub fn segment_closest_fraction(a: DVec3, b: DVec3, point: DVec3) -> f64 {
    let ab = b - a;
    let length_sq = ab.length_squared();
    if length_sq <= f64::MIN_POSITIVE {
        return 0.0;
    }
    ((point - a).dot(ab) / length_sq).clamp(0.0, 1.0)
}

/// A sphere against a cord of `cord_radius` from `a` to `b`: the contact and where along the cord.
pub fn sphere_segment(center: DVec3, radius: f64, a: DVec3, b: DVec3, cord_radius: f64) -> Option<(Penetration, f64)> {
    let t = segment_closest_fraction(a, b, center);
    sphere_point(center, a.lerp(b, t), radius + cord_radius).map(|p| (p, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_contact_depth_and_normal() {
        let floor = Shape::Plane {
            point: DVec3::ZERO,
            normal: DVec3::Y,
        };
        let p = floor.penetration(DVec3::new(3.0, 0.1, -2.0), 0.12).unwrap();
        assert_eq!(p.normal, DVec3::Y);
        assert!((p.depth - 0.02).abs() < 1e-12);
        assert!(floor.penetration(DVec3::new(0.0, 0.13, 0.0), 0.12).is_none());
    }

    #[test]
    fn box_contact_outside_on_an_edge_and_inside() {
        let board = Shape::Box {
            center: DVec3::ZERO,
            half_extents: DVec3::new(1.0, 0.5, 0.025),
        };
        let front = board.penetration(DVec3::new(0.2, 0.1, 0.1), 0.12).unwrap();
        assert_eq!(front.normal, DVec3::Z);
        assert!((front.depth - 0.045).abs() < 1e-12);
        let edge = board.penetration(DVec3::new(1.05, 0.55, 0.0), 0.12).unwrap();
        assert!((edge.normal - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-12);
        let inside = board.penetration(DVec3::new(0.0, 0.0, -0.02), 0.12).unwrap();
        assert_eq!(inside.normal, -DVec3::Z, "pushed out through the nearest face");
        assert!((inside.depth - 0.125).abs() < 1e-12);
    }

    #[test]
    fn torus_contact_is_against_the_rod() {
        let rim = Shape::Torus {
            center: DVec3::ZERO,
            axis: DVec3::Y,
            major_radius: 0.2366,
            minor_radius: 0.008,
        };
        // A ball resting on the rod from above.
        let p = rim.penetration(DVec3::new(0.2366, 0.12, 0.0), 0.1213).unwrap();
        assert!((p.normal - DVec3::Y).length() < 1e-12);
        assert!((p.depth - 0.0093).abs() < 1e-12);
        // A ball through the middle clears it.
        assert!(rim.penetration(DVec3::new(0.0, 0.0, 0.0), 0.1213).is_none());
    }

    #[test]
    fn segment_contact_finds_the_closest_point() {
        let (p, t) = sphere_segment(DVec3::new(0.25, 0.1, 0.0), 0.12, DVec3::ZERO, DVec3::X, 0.003).unwrap();
        assert!((t - 0.25).abs() < 1e-12);
        assert_eq!(p.normal, DVec3::Y);
        assert!((p.depth - 0.023).abs() < 1e-12);
        assert!(sphere_segment(DVec3::new(2.0, 0.0, 0.0), 0.12, DVec3::ZERO, DVec3::X, 0.003).is_none());
    }
}
