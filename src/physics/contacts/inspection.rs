//! Every contact of a state and every near one, found without resolving any: what the debug
//! overlay draws.

use bevy::math::DVec3;

use super::broadphase;
use super::shapes::{self, Penetration};
use crate::physics::state::PhysicsState;

/// One contact of the current state, for drawing and inspection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// On the surface of the thing touched, m.
    pub point: DVec3,
    /// Unit normal from the thing touched towards the body.
    pub normal: DVec3,
    /// How far the body is inside, m (negative: within `margin` but not touching).
    pub depth: f64,
    /// The body (solver index) that touches.
    pub body: usize,
}

/// Every contact of the current state, and every near one within `margin` m: balls and knots
/// against the static shapes, ball against ball, ball against cord. It changes nothing (the
/// resolving pass is [`resolve_all`]); the overlay draws these.
pub fn current_contacts(solver: &PhysicsState, margin: f64) -> Vec<ContactPoint> {
    let model = &solver.model;
    let inverse_mass = solver.sleep.inverse_mass(model);
    let x = &solver.position;
    let particle_count = model.particle_count;
    let radius_of = |i: usize| {
        model
            .ball_of(i)
            .map_or(model.contacts.cord_radius, |b| model.ball_radius[b])
    };
    let mut found = Vec::new();
    let mut add = |body: usize, center: DVec3, radius: f64, p: Penetration| {
        found.push(ContactPoint {
            point: center - p.normal * (radius + margin - p.depth),
            normal: p.normal,
            depth: p.depth - margin,
            body,
        });
    };
    for i in 0..x.len() {
        if inverse_mass[i] == 0.0 {
            continue;
        }
        let radius = radius_of(i);
        for obstacle in &model.obstacles {
            if let Some(p) = obstacle.shape.penetration(x[i], radius + margin) {
                add(i, x[i], radius, p);
            }
        }
    }
    // Ball pairs from the same grid the contact pass uses, each radius grown by half the margin.
    let balls = particle_count..x.len();
    let grown: Vec<f64> = model.ball_radius.iter().map(|r| r + margin / 2.0).collect();
    let mut pairs = Vec::new();
    broadphase::ball_pairs(
        &x[balls.clone()],
        &grown,
        &mut broadphase::BallGrid::default(),
        &mut pairs,
    );
    for (a, b) in pairs {
        let (a, b) = (model.ball_body(a as usize), model.ball_body(b as usize));
        let (offset, reach) = (x[a] - x[b], radius_of(a) + radius_of(b) + margin);
        let distance = offset.length();
        if distance < reach && distance > 1e-12 {
            let normal = offset / distance;
            add(
                a,
                x[a],
                radius_of(a),
                Penetration {
                    normal,
                    depth: reach - distance,
                },
            );
        }
    }
    for a in balls {
        for &cord in &model.cords {
            let spring = model.springs[cord as usize];
            let (ends_a, ends_b) = (x[spring.a as usize], x[spring.b as usize]);
            let cord_radius = model.contacts.cord_radius + margin;
            if let Some((p, _)) = shapes::sphere_segment(x[a], radius_of(a), ends_a, ends_b, cord_radius) {
                add(a, x[a], radius_of(a), p);
            }
        }
    }
    found
}
