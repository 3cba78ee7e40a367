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

/// An axis-aligned box, `low` to `high`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub low: DVec3,
    pub high: DVec3,
}

impl Aabb {
    /// The box around `points`; `None` for none.
    pub fn around(points: &[DVec3]) -> Option<Self> {
        let first = *points.first()?;
        let (low, high) = points
            .iter()
            .fold((first, first), |(low, high), p| (low.min(*p), high.max(*p)));
        Some(Self { low, high })
    }

    /// Whether a sphere at `center` of `radius` can touch anything inside the box: false when its
    /// centre is `radius` or more outside it on some axis, that is unless the centre is strictly
    /// inside the box [`Self::grown`] by the radius.
    #[inline]
    pub fn may_touch_sphere(&self, center: DVec3, radius: f64) -> bool {
        self.grown(radius).strictly_contains(center)
    }

    /// Whether `point` is strictly inside the box, on every axis (six compares, no branch).
    #[inline(always)]
    pub fn strictly_contains(&self, point: DVec3) -> bool {
        let (low, high) = (self.low, self.high);
        (point.x > low.x)
            & (point.y > low.y)
            & (point.z > low.z)
            & (point.x < high.x)
            & (point.y < high.y)
            & (point.z < high.z)
    }

    /// This box grown by `margin` on every side.
    #[inline]
    pub fn grown(&self, margin: f64) -> Aabb {
        Aabb {
            low: self.low - margin,
            high: self.high + margin,
        }
    }

    /// Whether this box, grown by `margin` on every side, overlaps `other`.
    #[inline]
    pub fn overlaps(&self, other: &Aabb, margin: f64) -> bool {
        (self.low - margin).cmplt(other.high).all() && other.low.cmplt(self.high + margin).all()
    }
}

/// Where a sphere touches something: the unit normal towards the sphere, and how deep it is in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penetration {
    pub normal: DVec3,
    pub depth: f64,
}

impl Shape {
    /// The axis-aligned box around the whole shape, `(low, high)`, for a cheap early out; `None`
    /// for the unbounded plane. A sphere whose centre is farther than its radius outside this box
    /// (on any axis) cannot touch the shape.
    pub fn bounds(&self) -> Option<Aabb> {
        match *self {
            Shape::Plane { .. } => None,
            Shape::Box { center, half_extents } => Some(Aabb {
                low: center - half_extents,
                high: center + half_extents,
            }),
            Shape::Torus {
                center,
                axis,
                major_radius,
                minor_radius,
            } => {
                // The circle's reach along world axis e is major * sqrt(1 - (axis . e)^2).
                let axis = axis.normalize_or(DVec3::Y);
                let circle = (DVec3::ONE - axis * axis).max(DVec3::ZERO).map(f64::sqrt) * major_radius;
                let half = circle + DVec3::splat(minor_radius);
                Some(Aabb {
                    low: center - half,
                    high: center + half,
                })
            }
        }
    }

    /// Whether a sphere of `radius` anywhere inside `region` could touch this shape: false when
    /// the shape's bounding box, grown by `radius`, is clear of the region, or for a plane when the
    /// whole region is `radius` or more above it.
    pub fn may_touch_region(&self, region: &Aabb, radius: f64) -> bool {
        self.may_touch_region_within(self.bounds(), region, radius)
    }

    /// [`Shape::may_touch_region`] with the shape's bounding box already at hand (`bounds`, what
    /// [`Shape::bounds`] gives).
    pub fn may_touch_region_within(&self, bounds: Option<Aabb>, region: &Aabb, radius: f64) -> bool {
        match (*self, bounds) {
            (Shape::Plane { point, normal }, _) => {
                // The corner of the region deepest along -normal.
                let deepest = DVec3::select(normal.cmpge(DVec3::ZERO), region.low, region.high);
                normal.dot(deepest - point) < radius
            }
            (_, Some(bounds)) => bounds.overlaps(region, radius),
            (_, None) => true,
        }
    }

    /// The sphere at `center` with `radius` against this shape.
    pub fn penetration(&self, center: DVec3, radius: f64) -> Option<Penetration> {
        match *self {
            Shape::Plane { point, normal } => {
                let distance = height_above_plane(point, normal, center);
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

/// How far `x` is above the plane through `point` with unit `normal` (negative below it): a
/// sphere of radius r touches the floor's half-space when this is less than r.
#[inline(always)]
pub fn height_above_plane(point: DVec3, normal: DVec3, x: DVec3) -> f64 {
    normal.dot(x - point)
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
    fn bounds_hold_every_contact() {
        let shapes = [
            Shape::Box {
                center: DVec3::new(0.3, 2.0, -1.0),
                half_extents: DVec3::new(0.9, 0.5, 0.025),
            },
            Shape::Torus {
                center: DVec3::new(0.0, 3.05, 0.0),
                axis: DVec3::Y,
                major_radius: 0.2366,
                minor_radius: 0.008,
            },
            Shape::Torus {
                center: DVec3::ZERO,
                axis: DVec3::new(1.0, 2.0, -0.5).normalize(),
                major_radius: 0.5,
                minor_radius: 0.05,
            },
        ];
        let radius = 0.12;
        // Every touching sphere of a dense grid of centres lies within the box grown by its radius,
        // and the box is tight: some centre near each face touches.
        for shape in shapes {
            let bounds = shape.bounds().unwrap();
            let (low, high) = (bounds.low - 0.3, bounds.high + 0.3);
            let mut touched = Aabb {
                low: DVec3::INFINITY,
                high: DVec3::NEG_INFINITY,
            };
            let n = 40;
            for i in 0..=n {
                for j in 0..=n {
                    for k in 0..=n {
                        let f = DVec3::new(i as f64, j as f64, k as f64) / n as f64;
                        let centre = low + (high - low) * f;
                        if shape.penetration(centre, radius).is_some() {
                            assert!(bounds.may_touch_sphere(centre, radius), "{shape:?} at {centre}");
                            touched.low = touched.low.min(centre);
                            touched.high = touched.high.max(centre);
                        }
                    }
                }
            }
            let step = (high - low) / n as f64;
            assert!(
                (touched.low - (bounds.low - radius)).abs().cmple(step).all()
                    && (touched.high - (bounds.high + radius)).abs().cmple(step).all(),
                "{shape:?}: touched {touched:?}, bounds {bounds:?}"
            );
        }
        let floor = Shape::Plane {
            point: DVec3::ZERO,
            normal: DVec3::Y,
        };
        assert!(floor.bounds().is_none());
        // A region whose lowest corner is a radius above the floor cannot touch it, one lower can.
        let region = |low_y: f64| Aabb {
            low: DVec3::new(-1.0, low_y, -1.0),
            high: DVec3::new(1.0, low_y + 0.5, 1.0),
        };
        assert!(!floor.may_touch_region(&region(0.12), 0.12));
        assert!(floor.may_touch_region(&region(0.119), 0.12));
        let tilted = Shape::Plane {
            point: DVec3::ZERO,
            normal: DVec3::new(1.0, 1.0, 0.0).normalize(),
        };
        // The corner (-1, 0.5, z) of region(0.5) is at height (-1 + 0.5)/sqrt(2) below zero.
        assert!(tilted.may_touch_region(&region(0.5), 0.01));
        assert!(!tilted.may_touch_region(&region(2.5), 0.01));
    }

    /// On each of a box's six faces, a sphere a hair less than its radius out touches the box and
    /// passes the box test; one exactly its radius out touches nothing and is turned away.
    #[test]
    fn the_box_test_lets_through_a_sphere_touching_any_face_and_no_farther() {
        let half = DVec3::splat(0.5);
        let shape = Shape::Box {
            center: DVec3::ZERO,
            half_extents: half,
        };
        let bounds = shape.bounds().unwrap();
        let radius = 0.25;
        let hair = 1.0 / (1u64 << 20) as f64;
        for axis in 0..3 {
            for side in [-1.0, 1.0] {
                let mut touching = DVec3::ZERO;
                touching[axis] = side * (0.75 - hair);
                assert!(shape.penetration(touching, radius).is_some(), "at {touching}");
                assert!(bounds.may_touch_sphere(touching, radius), "at {touching}");
                let mut clear = DVec3::ZERO;
                clear[axis] = side * 0.75;
                assert!(shape.penetration(clear, radius).is_none(), "at {clear}");
                assert!(!bounds.may_touch_sphere(clear, radius), "at {clear}");
            }
        }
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
