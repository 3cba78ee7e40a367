//! Picking in the 3D view: a ray from the camera through the cursor against every ball
//! (a sphere), every knot (a small sphere) and every spring (a segment), and the live readouts
//! of what was picked. Pure functions on the solver arrays; the selection itself is an entity,
//! which survives the solver being laid out anew.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::PhysicsState;
use crate::physics::forces::spring_damper_force;
use crate::physics::sync::SolverLayout;

/// A knot is picked within this many metres of the ray per metre of distance (about 0.6 deg,
/// a handful of pixels at any zoom), and never less than [`MIN_KNOT_PICK_RADIUS`].
pub const PICK_TOLERANCE_PER_METRE: f64 = 0.01;
pub const MIN_KNOT_PICK_RADIUS: f64 = 0.01;

/// The picked entity: a knot, a ball or a spring.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Selection(pub Option<Entity>);

/// What a ray hit, by solver index, and how far along the ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hit {
    Body { index: usize, distance: f64 },
    Spring { index: usize, distance: f64 },
}

impl Hit {
    pub fn distance(&self) -> f64 {
        match *self {
            Hit::Body { distance, .. } | Hit::Spring { distance, .. } => distance,
        }
    }
}

/// Where along the ray (`origin + t direction`, `direction` of unit length) it first meets the
/// sphere, if it does in front of the origin.
pub fn ray_sphere(origin: DVec3, direction: DVec3, center: DVec3, radius: f64) -> Option<f64> {
    let to_center = center - origin;
    let along = to_center.dot(direction);
    let miss_sq = to_center.length_squared() - along * along;
    let r_sq = radius * radius;
    if miss_sq > r_sq {
        return None;
    }
    let half_chord = (r_sq - miss_sq).sqrt();
    let t = if along - half_chord >= 0.0 {
        along - half_chord
    } else {
        along + half_chord
    };
    (t >= 0.0).then_some(t)
}

/// The closest approach of the ray to the segment `a`-`b`: `(t along the ray, s in [0, 1]
/// along the segment, distance between them)`.
pub fn ray_segment(origin: DVec3, direction: DVec3, a: DVec3, b: DVec3) -> (f64, f64, f64) {
    // Closest points of a line and a segment (Ericson, Real-Time Collision Detection 5.1.9),
    // with the line cut to t >= 0.
    let edge = b - a;
    let r = origin - a;
    let (e, f) = (edge.dot(edge), edge.dot(r));
    let (along, c) = (direction.dot(edge), direction.dot(r));
    let (t, s) = if e <= 1e-24 {
        ((-c).max(0.0), 0.0)
    } else {
        let denominator = e - along * along;
        let t = if denominator > 1e-12 * e {
            ((along * f - c * e) / denominator).max(0.0)
        } else {
            0.0 // parallel: any point of the ray will do
        };
        let s = (along * t + f) / e;
        if s < 0.0 {
            ((-c).max(0.0), 0.0)
        } else if s > 1.0 {
            ((along - c).max(0.0), 1.0)
        } else {
            (t, s)
        }
    };
    let distance = (origin + direction * t).distance(a + edge * s);
    (t, s, distance)
}

/// The nearest ball, knot or spring along the ray. Balls are spheres of their radius; knots
/// and springs are picked within a tolerance that grows with distance, so that a thin cord far
/// away is as easy to click as one nearby. A ball in front hides what is behind it.
pub fn pick(solver: &PhysicsState, origin: DVec3, direction: DVec3) -> Option<Hit> {
    let direction = direction.normalize();
    let model = &solver.model;
    let x = &solver.position;
    let mut best: Option<Hit> = None;
    let mut consider = |hit: Hit| {
        if best.is_none_or(|b| hit.distance() < b.distance()) {
            best = Some(hit);
        }
    };
    for (i, &p) in x.iter().enumerate() {
        let radius = match model.ball_of(i) {
            Some(b) => model.ball_radius[b],
            None => {
                let along = (p - origin).dot(direction).max(0.0);
                (along * PICK_TOLERANCE_PER_METRE).max(MIN_KNOT_PICK_RADIUS)
            }
        };
        if let Some(distance) = ray_sphere(origin, direction, p, radius) {
            consider(Hit::Body { index: i, distance });
        }
    }
    for (index, spring) in model.springs.iter().enumerate() {
        let (t, _, miss) = ray_segment(origin, direction, x[spring.a as usize], x[spring.b as usize]);
        if t > 0.0 && miss <= t * PICK_TOLERANCE_PER_METRE * 0.6 {
            // A knot at the same spot wins over the springs that meet there.
            consider(Hit::Spring {
                index,
                distance: t + 1e-6,
            });
        }
    }
    best
}

/// The entity a hit stands for.
pub fn hit_entity(layout: &SolverLayout, hit: Hit) -> Option<Entity> {
    match hit {
        Hit::Body { index, .. } => layout.bodies.get(index).copied(),
        Hit::Spring { index, .. } => layout.springs.get(index).copied(),
    }
}

/// The live state of a knot or ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyReadout {
    pub position: DVec3,
    pub velocity: DVec3,
    /// Gravity, springs, dampers and drag at the start of the last step, N.
    pub force: DVec3,
}

pub fn body_readout(solver: &PhysicsState, index: usize) -> Option<BodyReadout> {
    Some(BodyReadout {
        position: *solver.position.get(index)?,
        velocity: solver.velocity[index],
        force: solver.force[index],
    })
}

/// The live state of a spring or cord.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringReadout {
    pub length: f64,
    pub rest_length: f64,
    /// (length - rest) / rest.
    pub strain: f64,
    /// The pull along the spring, spring and damper together, N (negative: it pushes). A slack
    /// cord carries none.
    pub tension: f64,
    pub slack: bool,
}

pub fn spring_readout(solver: &PhysicsState, index: usize) -> Option<SpringReadout> {
    let spring = solver.model.springs.get(index)?;
    let (a, b) = (spring.a as usize, spring.b as usize);
    let d = solver.position[a] - solver.position[b];
    let length = d.length();
    let w = solver.velocity[a] - solver.velocity[b];
    let slack = spring.exerts_nothing(d, w);
    let tension = if slack || length == 0.0 {
        0.0
    } else {
        let on_a = spring_damper_force(d, w, spring.rest_length, spring.stiffness, spring.damping);
        -on_a.dot(d / length)
    };
    Some(SpringReadout {
        length,
        rest_length: spring.rest_length,
        strain: (length - spring.rest_length) / spring.rest_length,
        tension,
        slack,
    })
}
