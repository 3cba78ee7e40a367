//! Contacts with restitution and friction, resolved after each integration step whichever
//! integrator ran: knots against the static shapes (the net on the floor), balls against the
//! static shapes (floor, rim, backboard, pole), balls against each other, and balls against the
//! net's cords, two-way.
//!
//! - `shapes`: sphere against plane, box, torus and cord segment (pure functions).
//! - `response`: the impulse and push-apart of one contact (a pure function).
//! - `broadphase`: a uniform grid so that ball-ball pairs do not grow quadratically.
//! - `inspection`: every contact of a state, found without resolving any (the overlay draws them).
//!
//! A contact only acts on bodies that touch, so between contacts every integrator keeps its
//! accuracy (RK4 stays fourth order through the smooth phases).

pub mod broadphase;
pub mod inspection;
pub mod obstacles;
pub mod penalty;
pub mod response;
pub mod settings;
pub mod shapes;

use bevy::math::DVec3;
use bevy::prelude::*;
use shapes::Aabb;

pub use inspection::{ContactPoint, current_contacts};
pub use obstacles::{BallImpact, StaticObstacle, Struck, SurfacePart};
pub use response::Material;
pub use settings::{ContactSettings, CordContact, materials};
pub use shapes::{Penetration, Shape};

pub use crate::physics::components::Touches;

use super::islands::wake_island;
use super::islands::{Island, SleepState};
use super::model::MassSpringModel;
use super::state::PhysicsState;

/// Reusable buffers of the contact pass, so that it allocates nothing: owned by the contact
/// stage of the step (its system's `Local` in the app, a field of `step::Stepper` on the arrays
/// alone).
#[derive(Debug, Clone, Default)]
pub struct ContactScratch {
    pub ball_grid: broadphase::BallGrid,
    pub ball_pairs: Vec<(u32, u32)>,
    /// Each static obstacle's bounding box, and whether it can reach the net's knots this step,
    /// for the contact pass's early outs.
    pub obstacle_bounds: Vec<(Option<shapes::Aabb>, bool)>,
    /// For each shape, the index of the first from it on that can reach the net's knots (the
    /// number of shapes for none): a knot skips the rest without a look.
    pub next_reaching_net: Vec<usize>,
    /// The balls touching a cord, with the penalty cord contact.
    pub touching_balls: Vec<u32>,
    /// The knots near a shape that reaches the net's box, this pass: the only ones it tests.
    knots_near_shapes: Vec<u32>,
    /// How a knot is found near each shape that reaches the net's box.
    near_tests: NearTests,
}

/// How the contact pass finds the knots that may touch the shapes reaching the net's box: tests
/// as cheap as they get, never false where a shape's own test would find a touch, kept by kind
/// so that a knot goes through each kind's list with no branch.
#[derive(Debug, Clone, Default)]
struct NearTests {
    /// The bounded shapes' boxes grown by the cord's radius: a knot strictly inside one may
    /// touch its shape (`Aabb::may_touch_sphere`).
    grown_boxes: Vec<Aabb>,
    /// The planes (the one shape with no box), `(point, normal)`: a knot less than the cord's
    /// radius above one touches it.
    planes: Vec<(DVec3, DVec3)>,
    /// The knots' radius the tests are made for.
    radius: f64,
}

impl NearTests {
    /// The tests for the shapes of `shapes` that reach the net's box, each with its box.
    fn make(&mut self, shapes: impl Iterator<Item = (Shape, Option<Aabb>)>, radius: f64) {
        self.grown_boxes.clear();
        self.planes.clear();
        self.radius = radius;
        for (shape, bounds) in shapes {
            match (shape, bounds) {
                (Shape::Plane { point, normal }, _) => self.planes.push((point, normal)),
                (_, Some(b)) => self.grown_boxes.push(b.grown(radius)),
                (_, None) => unreachable!("every shape but the plane has a box (`Shape::bounds`)"),
            }
        }
    }

    /// Whether a knot at `x` may touch any of the shapes, with the arithmetic of their box tests
    /// (`Aabb::may_touch_sphere`) or, for a plane, of its touch (`Shape::penetration`), each
    /// shape tried with no branch.
    #[inline(always)]
    fn may_touch(&self, x: DVec3) -> bool {
        let in_a_box = self
            .grown_boxes
            .iter()
            .fold(false, |near, b| near | b.strictly_contains(x));
        let on_a_plane = self.planes.iter().fold(false, |near, &(point, normal)| {
            near | (shapes::height_above_plane(point, normal, x) < self.radius)
        });
        in_a_box | on_a_plane
    }
}

/// A ball's side of a contact: where it touches (`arm`, from its centre a radius against the
/// normal that points towards it) and how readily it turns (its inverse inertia, or 0 while it
/// cannot move: asleep or pinned). Knots and static shapes have [`BallSide::NONE`].
#[derive(Debug, Clone, Copy)]
struct BallSide {
    arm: DVec3,
    radius: f64,
    inverse_inertia: f64,
}

impl BallSide {
    const NONE: BallSide = BallSide {
        arm: DVec3::ZERO,
        radius: 0.0,
        inverse_inertia: 0.0,
    };

    /// Ball `ball`'s side, `inverse_mass` the bodies' as the step moves them.
    fn of(model: &MassSpringModel, inverse_mass: &[f64], ball: usize, normal_towards_ball: DVec3) -> Self {
        let radius = model.ball_radius[ball];
        let movable = inverse_mass[model.ball_body(ball)] > 0.0;
        Self {
            arm: -normal_towards_ball * radius,
            radius,
            inverse_inertia: if movable { model.ball_inverse_inertia[ball] } else { 0.0 },
        }
    }

    /// The velocity of the contact point of a ball whose centre moves at `velocity`, spinning.
    fn point_velocity(self, velocity: DVec3, spin: DVec3) -> DVec3 {
        velocity + spin.cross(self.arm)
    }

    /// `r^2 / I`: how much more the point's tangential velocity answers an impulse because the
    /// ball turns (see `response::EffectiveMass`).
    fn turning(self) -> f64 {
        self.radius * self.radius * self.inverse_inertia
    }

    /// The spin an impulse `impulse` at the contact point gives the ball.
    fn spin_from(self, impulse: DVec3) -> DVec3 {
        self.arm.cross(impulse) * self.inverse_inertia
    }
}

/// Resolves every contact of the current state in place: knots and balls against the static
/// shapes, ball against ball, ball against cord. Records what each ball touched. Nothing to do
/// when everything sleeps.
pub fn resolve_all(solver: &mut PhysicsState, scratch: &mut ContactScratch, dt: f64) {
    if solver.model.obstacles.is_empty() && solver.model.ball_radius.is_empty() || solver.sleep.everything_asleep() {
        return;
    }
    let PhysicsState {
        model,
        position,
        velocity,
        angular_velocity,
        force,
        step_start_position,
        ball_touches,
        ball_impacts,
        sleep,
        ..
    } = solver;
    ball_touches.resize(model.ball_radius.len(), 0);
    ball_impacts.resize(model.ball_radius.len(), [0.0; Struck::COUNT]);
    let settings = model.contacts;
    let mut pass = ContactPass {
        // Where each body was when the step began (`PhysicsState::compute_forces` records it; a buffer
        // of another length, from before a layout change, is not used): static friction takes
        // back a resting body's slide.
        step_start: Some(&step_start_position[..]).filter(|start| start.len() == position.len()),
        // A contact approaching no faster than its forces alone could have pushed it during this
        // step (from rest on the surface) is resting, not an impact: it must not bounce, or a
        // knot pressed to the floor by its springs would chatter there for ever.
        gravity_rest: settings.resting_speed + 2.0 * model.gravity.length() * dt,
        settings,
        dt,
        model,
        position,
        velocity,
        angular_velocity,
        force,
        ball_touches,
        ball_impacts,
        sleep,
    };
    let net_moved = pass.against_shapes(scratch);
    pass.ball_against_ball(scratch);
    pass.balls_against_cords(scratch, net_moved);
}

/// One contact pass's view of the solver: the model, the state it changes, and what a contact
/// of the step has to know.
struct ContactPass<'a> {
    model: &'a MassSpringModel,
    position: &'a mut [DVec3],
    velocity: &'a mut [DVec3],
    angular_velocity: &'a mut [DVec3],
    force: &'a [DVec3],
    step_start: Option<&'a [DVec3]>,
    ball_touches: &'a mut [u8],
    ball_impacts: &'a mut [[f64; Struck::COUNT]],
    sleep: &'a mut SleepState,
    settings: ContactSettings,
    dt: f64,
    /// The approach speed below which a ball-ball or ball-cord contact rests.
    gravity_rest: f64,
}

/// Whether a knot was pushed out of a shape, and the net's box before the pass (`None`: no knots).
struct NetAfterShapes {
    knots_pushed: bool,
    bounds: Option<Aabb>,
}

impl ContactPass<'_> {
    /// Knots (as points of the cord's thickness) and balls against the static shapes; a body
    /// outside a shape's bounding box cannot touch it, and a knot that has not been pushed in
    /// this pass is inside the net's box, so a shape whose box is clear of the net's is skipped
    /// for it without a test (the board and the pole, unless the net swings back against them).
    fn against_shapes(&mut self, scratch: &mut ContactScratch) -> NetAfterShapes {
        let particle_count = self.model.particle_count;
        let cord_radius = self.settings.cord_radius;
        let net_bounds = Aabb::around(&self.position[..particle_count]);
        let bounds = &mut scratch.obstacle_bounds;
        bounds.clear();
        bounds.extend(self.model.obstacles.iter().map(|o| {
            let shape_bounds = o.shape.bounds();
            let reaches_net =
                net_bounds.is_some_and(|net| o.shape.may_touch_region_within(shape_bounds, &net, cord_radius));
            (shape_bounds, reaches_net)
        }));
        // From each shape on, the first that reaches the net's box (past the last: none).
        let next_reaching_net = &mut scratch.next_reaching_net;
        next_reaching_net.clear();
        next_reaching_net.resize(bounds.len() + 1, bounds.len());
        for o in (0..bounds.len()).rev() {
            next_reaching_net[o] = if bounds[o].1 { o } else { next_reaching_net[o + 1] };
        }
        // The knots that may touch a shape reaching the net's box: inside its box grown by the
        // cord's radius, or for a shape without one (a plane) touching it. A knot near none of
        // them meets nothing below (an unpushed knot tries only those shapes), so only these
        // knots and the balls go through the tests, in their order.
        let tests = &mut scratch.near_tests;
        let reaching = self
            .model
            .obstacles
            .iter()
            .zip(bounds.iter())
            .filter(|(_, (_, reaches_net))| *reaches_net);
        tests.make(reaching.map(|(o, (b, _))| (o.shape, *b)), cord_radius);
        let near = &mut scratch.knots_near_shapes;
        near.clear();
        for (i, &knot) in self.position[..particle_count].iter().enumerate() {
            if tests.may_touch(knot) {
                near.push(i as u32);
            }
        }
        let mut knots_pushed = false;
        let knots_then_balls = near
            .iter()
            .map(|&i| i as usize)
            .chain(particle_count..self.position.len());
        for i in knots_then_balls {
            let pushed = self.body_against_shapes(i, bounds, next_reaching_net);
            knots_pushed |= pushed && self.model.ball_of(i).is_none();
        }
        NetAfterShapes {
            knots_pushed,
            bounds: net_bounds,
        }
    }

    /// Body `i` against the static shapes in order (a knot not yet pushed only those that reach
    /// the net's box, `next_reaching_net`); whether any pushed it.
    fn body_against_shapes(&mut self, i: usize, bounds: &[(Option<Aabb>, bool)], next_reaching_net: &[usize]) -> bool {
        let (model, settings, dt) = (self.model, self.settings, self.dt);
        let im = self.sleep.inverse_mass(model);
        let (position, velocity, angular_velocity, force) = (
            &mut *self.position,
            &mut *self.velocity,
            &mut *self.angular_velocity,
            self.force,
        );
        let w = im[i];
        if w == 0.0 {
            return false;
        }
        let ball = model.ball_of(i);
        let is_ball = ball.is_some();
        let radius = ball.map_or(settings.cord_radius, |b| model.ball_radius[b]);
        let mut pushed = false;
        // What the integrator moved the body this step, less what sticking contacts took back:
        // each takes back only its share, so two shapes touched at once (the floor and the
        // pole) do not undo each other's push out.
        let mut unheld = self.step_start.map(|start| position[i] - start[i]);
        let mut next = if is_ball { 0 } else { next_reaching_net[0] };
        while next < model.obstacles.len() {
            let o = next;
            next = if is_ball || pushed {
                o + 1
            } else {
                next_reaching_net[o + 1]
            };
            let (obstacle, shape_bounds) = (&model.obstacles[o], bounds[o].0);
            if shape_bounds.is_some_and(|b| !b.may_touch_sphere(position[i], radius)) {
                continue;
            }
            let Some(p) = obstacle.shape.penetration(position[i], radius) else {
                continue;
            };
            let material = if is_ball { obstacle.ball } else { obstacle.net };
            // Between contacts a ball moves under gravity and the air alone (its force at the
            // step's start, nearly constant over a step), so its bounce can be put at the moment
            // of impact inside the step: undo that acceleration over the time spent inside the
            // surface, bounce, and redo it. A knot's springs forbid that: it is projected.
            let normal_speed = velocity[i].dot(p.normal);
            let resting_speed = settings.resting_speed + 2.0 * (force[i] * w).dot(p.normal).abs() * dt;
            let impact = is_ball && -normal_speed > resting_speed;
            let inside = if impact { (p.depth / -normal_speed).min(dt) } else { 0.0 };
            let at_impact = velocity[i] - force[i] * (w * inside);
            // A ball touches at a point moving at `v + w x arm`; the friction there turns it.
            let (side, spin) = match ball {
                Some(b) => (BallSide::of(model, im, b, p.normal), angular_velocity[b]),
                None => (BallSide::NONE, DVec3::ZERO),
            };
            let bodies = response::EffectiveMass {
                a: w,
                b: 0.0,
                turning: side.turning(),
            };
            let point_velocity = side.point_velocity(at_impact, spin);
            let r = response::resolve_turning(point_velocity, p.normal, p.depth, bodies, material, resting_speed);
            let change = r.impulse * w;
            velocity[i] += change;
            if let Some(b) = ball {
                angular_velocity[b] += side.spin_from(r.impulse);
            }
            // After the bounce the ball has moved on for `inside` seconds: the change times that
            // time (which mirrors the penetration), and never less than out of the surface.
            let push = if impact {
                (change * inside).dot(p.normal).max(p.depth)
            } else {
                r.separation
            };
            // Static friction holds a resting body where it was: the integrator already moved it
            // along the surface during the step (by what its velocity, stopped now, carried it),
            // and only undoing that keeps it from creeping downhill. A ball's contact point
            // slipped by its centre's move plus what its spin carried the point back: a rolling
            // ball's point does not slip, and it rolls on.
            if let Some(moved) = unheld.as_mut().filter(|_| r.sticks && !impact) {
                let slip = *moved + spin.cross(side.arm) * dt;
                let slide = slip - p.normal * slip.dot(p.normal);
                position[i] -= slide;
                *moved -= slide;
            }
            if let Some(b) = ball.filter(|_| r.sticks && !impact && w > 0.0) {
                let resistance = settings.rolling_resistance * r.impulse.dot(p.normal).max(0.0);
                let (v, spin) = (&mut velocity[i], &mut angular_velocity[b]);
                response::resist_rolling(v, spin, p.normal, radius, w, side.inverse_inertia, resistance);
            }
            position[i] += p.normal * push + (change - p.normal * change.dot(p.normal)) * inside;
            pushed = true;
            next = o + 1; // pushed, it may have left the net's box: every shape after this one
            if let Some(b) = ball {
                self.ball_touches[b] |= obstacle.part.touch_flag();
                if impact {
                    self.ball_impacts[b][Struck::of(obstacle.part) as usize] += r.impulse.dot(p.normal);
                }
            }
        }
        pushed
    }

    /// Wakes both islands when one sleeps and the other does not, before they collide, so that
    /// both move (an awake ball wakes a sleeping one, a net or a ball asleep in it).
    fn wake_both_if_one_sleeps(&mut self, first: Island, second: Island) {
        if self.sleep.is_asleep(first) != self.sleep.is_asleep(second) {
            wake_island(self.model, self.sleep, self.position, first);
            wake_island(self.model, self.sleep, self.position, second);
        }
    }

    /// Ball against ball, over the pairs the grid finds.
    fn ball_against_ball(&mut self, scratch: &mut ContactScratch) {
        let balls = self.model.particle_count..self.position.len();
        scratch.ball_pairs.clear();
        broadphase::ball_pairs(
            &self.position[balls],
            &self.model.ball_radius,
            &mut scratch.ball_grid,
            &mut scratch.ball_pairs,
        );
        for &(a, b) in &scratch.ball_pairs {
            let (a, b) = (a as usize, b as usize);
            let (ia, ib) = (self.model.ball_body(a), self.model.ball_body(b));
            let reach = self.model.ball_radius[a] + self.model.ball_radius[b];
            let offset = self.position[ia] - self.position[ib];
            let distance = offset.length();
            if distance >= reach || distance <= 1e-12 {
                continue;
            }
            self.wake_both_if_one_sleeps(Island::Ball(a), Island::Ball(b));
            let (model, velocity, angular_velocity) = (self.model, &mut *self.velocity, &mut *self.angular_velocity);
            let im = self.sleep.inverse_mass(model);
            let normal = offset / distance;
            let (wa, wb) = (im[ia], im[ib]);
            let approach = -(velocity[ia] - velocity[ib]).dot(normal);
            // Each ball touches at its radius along the normal; the friction there turns both.
            let (side_a, side_b) = (BallSide::of(model, im, a, normal), BallSide::of(model, im, b, -normal));
            let point_velocity = side_a.point_velocity(velocity[ia], angular_velocity[a])
                - side_b.point_velocity(velocity[ib], angular_velocity[b]);
            let bodies = response::EffectiveMass {
                a: wa,
                b: wb,
                turning: side_a.turning() + side_b.turning(),
            };
            let r = response::resolve_turning(
                point_velocity,
                normal,
                reach - distance,
                bodies,
                self.settings.ball_ball,
                self.gravity_rest,
            );
            if wa + wb > 0.0 {
                velocity[ia] += r.impulse * wa;
                velocity[ib] -= r.impulse * wb;
                angular_velocity[a] += side_a.spin_from(r.impulse);
                angular_velocity[b] -= side_b.spin_from(r.impulse);
                self.position[ia] += normal * (r.separation * wa / (wa + wb));
                self.position[ib] -= normal * (r.separation * wb / (wa + wb));
            }
            self.ball_touches[a] |= Touches::BALL;
            self.ball_touches[b] |= Touches::BALL;
            if approach > self.gravity_rest {
                self.ball_impacts[a][Struck::Ball as usize] += r.impulse.dot(normal);
                self.ball_impacts[b][Struck::Ball as usize] += r.impulse.dot(normal);
            }
        }
    }

    /// Ball against the net's cords: sphere against segment, so that a ball cannot slip between
    /// knots where the mesh is open. The impulse at the contact point is shared by the cord's
    /// two ends by where along the cord it lands, so momentum is conserved. With the penalty
    /// contact the forces did the work: only what a ball touched, and who wakes.
    fn balls_against_cords(&mut self, scratch: &mut ContactScratch, net: NetAfterShapes) {
        if self.model.cords.is_empty() {
            return;
        }
        if let CordContact::Penalty { samples, .. } = self.settings.cord_contact {
            self.touches_by_penalty(scratch, samples);
            return;
        }
        // A knot pushed out of a static shape may have left the net's box: lay it anew then.
        let net_bounds = if net.knots_pushed {
            Aabb::around(&self.position[..self.model.particle_count])
        } else {
            net.bounds
        };
        let Some(net_bounds) = net_bounds else {
            return;
        };
        for ball in 0..self.model.ball_radius.len() {
            let i = self.model.ball_body(ball);
            let reach = self.model.ball_radius[ball] + self.settings.cord_radius;
            if !net_bounds.may_touch_sphere(self.position[i], reach) {
                continue; // nowhere near the net
            }
            for &cord in &self.model.cords {
                // Most cords are far from the ball: a box test before the closest point.
                let spring = self.model.springs[cord as usize];
                let (a, b) = (self.position[spring.a as usize], self.position[spring.b as usize]);
                if (Aabb {
                    low: a.min(b),
                    high: a.max(b),
                })
                .may_touch_sphere(self.position[i], reach)
                {
                    self.ball_against_cord(ball, cord as usize);
                }
            }
        }
    }

    /// Ball `ball` against the cord that is spring `cord`, whose box it may touch.
    fn ball_against_cord(&mut self, ball: usize, cord: usize) {
        let i = self.model.ball_body(ball);
        let radius = self.model.ball_radius[ball];
        let spring = self.model.springs[cord];
        let (a, b) = (spring.a as usize, spring.b as usize);
        let position = &*self.position;
        let Some((p, t)) =
            shapes::sphere_segment(position[i], radius, position[a], position[b], self.settings.cord_radius)
        else {
            return;
        };
        self.wake_both_if_one_sleeps(Island::Net, Island::Ball(ball));
        let (model, position, velocity, angular_velocity) = (
            self.model,
            &mut *self.position,
            &mut *self.velocity,
            &mut *self.angular_velocity,
        );
        let im = self.sleep.inverse_mass(model);
        let (wa, wb) = (im[a], im[b]);
        let w_cord = (1.0 - t) * (1.0 - t) * wa + t * t * wb;
        let w_ball = im[i];
        let cord_velocity = velocity[a].lerp(velocity[b], t);
        let approach = -(velocity[i] - cord_velocity).dot(p.normal);
        // The ball touches the cord at its radius: friction there turns it.
        let side = BallSide::of(model, im, ball, p.normal);
        let bodies = response::EffectiveMass {
            a: w_ball,
            b: w_cord,
            turning: side.turning(),
        };
        let r = response::resolve_turning(
            side.point_velocity(velocity[i], angular_velocity[ball]) - cord_velocity,
            p.normal,
            p.depth,
            bodies,
            self.settings.ball_net,
            self.gravity_rest,
        );
        angular_velocity[ball] += side.spin_from(r.impulse);
        let total = w_ball + w_cord;
        if total <= 0.0 {
            return;
        }
        velocity[i] += r.impulse * w_ball;
        position[i] += p.normal * (r.separation * w_ball / total);
        if w_cord > 0.0 {
            let cord_push = r.separation * w_cord / total / w_cord;
            velocity[a] -= r.impulse * ((1.0 - t) * wa);
            velocity[b] -= r.impulse * (t * wb);
            position[a] -= p.normal * (cord_push * (1.0 - t) * wa);
            position[b] -= p.normal * (cord_push * t * wb);
        }
        self.ball_touches[ball] |= Touches::NET;
        if approach > self.gravity_rest {
            self.ball_impacts[ball][Struck::Net as usize] += r.impulse.dot(p.normal);
        }
    }

    /// With the penalty cord contact: which balls touch the net (their flags), and who wakes.
    fn touches_by_penalty(&mut self, scratch: &mut ContactScratch, samples: u32) {
        let touching = &mut scratch.touching_balls;
        touching.clear();
        penalty::for_each_cord_contact(self.model, self.position, samples, |touch| {
            touching.push(touch.ball as u32)
        });
        touching.dedup();
        for &ball in touching.iter() {
            let ball = ball as usize;
            self.wake_both_if_one_sleeps(Island::Net, Island::Ball(ball));
            self.ball_touches[ball] |= Touches::NET;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slab(center_y: f64, half_height: f64) -> StaticObstacle {
        block(DVec3::new(0.0, center_y, 0.0), DVec3::new(0.5, half_height, 0.5))
    }

    fn block(center: DVec3, half_extents: DVec3) -> StaticObstacle {
        StaticObstacle {
            shape: Shape::Box { center, half_extents },
            part: SurfacePart::Other,
            ball: materials::BALL_FLOOR,
            net: materials::GOAL_NET,
        }
    }

    /// A knot pushed out of one shape is tested against every shape after it, also one whose box
    /// is clear of the net's (which an unpushed knot skips): two knots at y = 0 inside a slab down
    /// to y = -0.05 are pushed out of its bottom into a second slab, y = -0.06 to -0.02, clear of
    /// the net's box, and out of that one's bottom too (a slab far aside between them, missed).
    #[test]
    fn a_knot_pushed_out_of_one_shape_is_pushed_out_of_the_next() {
        let mut solver = PhysicsState::new(DVec3::ZERO);
        for x in [0.0, 0.1] {
            solver.add_particle(DVec3::new(x, 0.0, 0.0), DVec3::ZERO, 0.1, false);
        }
        // Between the two, a third slab far aside: missed, it must not end the pushed knot's tests.
        let aside = block(DVec3::new(5.0, 0.0, 0.0), DVec3::new(0.5, 0.02, 0.5));
        solver.model.obstacles = vec![slab(0.03, 0.08), aside, slab(-0.04, 0.02)];
        let r = solver.model.contacts.cord_radius;
        resolve_all(&mut solver, &mut ContactScratch::default(), 0.001);
        for (i, x) in solver.position.iter().enumerate() {
            assert!(
                (x.y - (-0.06 - r)).abs() < 1e-12,
                "knot {i} out of the second slab's bottom, at y = {}",
                x.y
            );
        }
    }

    /// A knot outside a shape's box but within the cord's radius of it touches the shape: the
    /// knots that the pass tests are those within that radius of a box, not inside it, on each of
    /// its six sides. Two knots half a cord's radius above a slab's top and one past each of two
    /// opposite corners (outside the box on every axis, within the radius of the corner) are
    /// pushed to a radius from the slab; one far above is left alone.
    #[test]
    fn a_knot_within_its_radius_outside_a_box_is_pushed_out() {
        let mut solver = PhysicsState::new(DVec3::ZERO);
        let r = solver.model.contacts.cord_radius;
        let (low, high) = (DVec3::new(-0.5, 0.01, -0.5), DVec3::new(0.5, 0.05, 0.5));
        for x in [0.0, 0.1] {
            solver.add_particle(DVec3::new(x, high.y + 0.5 * r, 0.0), DVec3::ZERO, 0.1, false);
        }
        for (corner, outwards) in [(low, -1.0), (high, 1.0)] {
            solver.add_particle(corner + DVec3::splat(outwards * 0.5 * r), DVec3::ZERO, 0.1, false);
        }
        solver.add_particle(DVec3::new(0.2, high.y + 0.5, 0.0), DVec3::ZERO, 0.1, false);
        solver.model.obstacles = vec![slab(0.03, 0.02)];
        resolve_all(&mut solver, &mut ContactScratch::default(), 0.001);
        for knot in 0..2 {
            let y = solver.position[knot].y;
            assert!(
                (y - (high.y + r)).abs() < 1e-12,
                "knot {knot} a cord's radius above the slab, at y = {y}"
            );
        }
        for (knot, corner) in [(2, low), (3, high)] {
            let distance = (solver.position[knot] - corner).length();
            assert!(
                (distance - r).abs() < 1e-12,
                "knot {knot} a cord's radius from its corner, at {distance}"
            );
        }
        assert_eq!(solver.position[4].y, high.y + 0.5, "the far knot left where it was");
    }

    /// A knot not pushed by one shape that reaches the net's box still meets the next that does,
    /// and a ball meets every shape, also the first one, clear of the net's box.
    #[test]
    fn every_knot_meets_each_shape_reaching_the_net_and_a_ball_every_shape() {
        let mut solver = PhysicsState::new(DVec3::ZERO);
        for x in [0.0, 1.0] {
            solver.add_particle(DVec3::new(x, 0.0, 0.0), DVec3::ZERO, 0.1, false);
        }
        let ball = solver.add_ball(DVec3::new(5.0, 0.25, 0.0), DVec3::ZERO, 0.6, 0.12);
        let around_knot = |x: f64| block(DVec3::new(x, 0.03, 0.0), DVec3::new(0.2, 0.08, 0.2));
        let far = block(DVec3::new(5.0, 0.0, 0.0), DVec3::new(0.5, 0.3, 0.5));
        solver.model.obstacles = vec![far, around_knot(0.0), around_knot(1.0)];
        let r = solver.model.contacts.cord_radius;
        resolve_all(&mut solver, &mut ContactScratch::default(), 0.001);
        for knot in 0..2 {
            let y = solver.position[knot].y;
            assert!(
                (y - (-0.05 - r)).abs() < 1e-12,
                "knot {knot} out of its block's bottom, at y = {y}"
            );
        }
        let y = solver.position[ball].y;
        assert!(
            y >= 0.3 + 0.12 - 1e-9,
            "the ball out of the far block's top, at y = {y}"
        );
    }
}
