//! Helpers shared by the system tests: small scenes and error measures.

use bevy::math::DVec3;
use swish::headless::HeadlessSim;
use swish::physics::{Integrator, SpringKind};
use swish::scene::{self, ParticleDescription, SceneDescription, SpringDescription};

/// The seed's goal net, with `integrator` and `dt`.
pub fn goal_net(integrator: Integrator, dt: f64) -> SceneDescription {
    let mut scene = scene::built_in("goal-net").expect("goal-net is built in");
    scene.integrator = integrator;
    scene.dt = dt;
    scene
}

/// One particle of `mass` hung on a spring from a pinned particle at the origin, along x,
/// displaced `displacement` from rest, gravity off.
pub fn spring_mass_damper(
    mass: f64,
    stiffness: f64,
    damping: f64,
    rest_length: f64,
    displacement: f64,
) -> SceneDescription {
    let mut scene = SceneDescription::empty("spring-mass-damper");
    scene.gravity = DVec3::ZERO;
    let particle = |name: &str, x: f64, pinned: bool| ParticleDescription {
        name: name.into(),
        position: DVec3::new(x, 0.0, 0.0),
        velocity: DVec3::ZERO,
        mass,
        pinned,
        drag: 0.0,
    };
    scene.particles = vec![
        particle("anchor", 0.0, true),
        particle("bob", rest_length + displacement, false),
    ];
    scene.springs = vec![SpringDescription {
        a: 1,
        b: 0,
        rest_length,
        stiffness,
        damping,
        kind: SpringKind::Structural,
        tension_only: false,
    }];
    scene
}

/// Runs `scene` for `steps` steps in a minimal app and returns the simulation.
pub fn run(scene: &SceneDescription, steps: u64) -> HeadlessSim {
    let mut sim = HeadlessSim::new(scene);
    let ran = sim.run_steps(steps);
    assert_eq!(
        ran, steps,
        "{} with {} at dt {} blew up at step {ran}",
        scene.name, scene.integrator, scene.dt
    );
    sim
}

/// Root-mean-square distance between two sets of positions.
pub fn rms_difference(a: &[DVec3], b: &[DVec3]) -> f64 {
    assert_eq!(a.len(), b.len());
    (a.iter().zip(b).map(|(x, y)| x.distance_squared(*y)).sum::<f64>() / a.len() as f64).sqrt()
}

/// The first free (unpinned) knot of a net, as an entity.
pub fn free_knot(world: &mut bevy::prelude::World) -> bevy::prelude::Entity {
    use swish::physics::Particle;
    world
        .query::<(bevy::prelude::Entity, &Particle)>()
        .iter(world)
        .find(|(_, particle)| !particle.pinned)
        .map(|(entity, _)| entity)
        .expect("a net with a free knot")
}

/// Which side of each of the net's cords a ball's centre is on, from step to step. A contact
/// pushes the ball back out of a cord it overlaps; a ball that went *through* a cord (a cord that
/// passed through its centre) is found on the other side of it the step after. Seen from the
/// cord, the centre moves from `before` to `now` (each from the cord's nearest point to the
/// centre); it went through when the straight line between the two passes within half the
/// ball's radius of the cord, however far it moved in the step (a large step's substeps are not
/// seen one by one).
#[derive(Default)]
pub struct CordSides {
    /// Per cord: from its nearest point to the ball's centre, after the last step.
    previous: Vec<Option<DVec3>>,
}

/// The distance from the origin to the segment `a b`.
fn distance_from_origin(a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        (-a.dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t).length()
}

impl CordSides {
    /// Records the sides after a step; returns the first cord (index into `model.cords`) the
    /// centre of ball `ball` went through since the last call.
    pub fn crossed(&mut self, solver: &swish::physics::PhysicsState, ball: usize) -> Option<usize> {
        let centre = solver.position[solver.model.ball_body(ball)];
        let too_close = 0.5 * solver.model.ball_radius[ball];
        let cords = &solver.model.cords;
        self.previous.resize(cords.len(), None);
        let mut crossed = None;
        for (c, &cord) in cords.iter().enumerate() {
            let row = solver.model.springs[cord as usize];
            let (a, b) = (solver.position[row.a as usize], solver.position[row.b as usize]);
            let t = swish::physics::contacts::shapes::segment_closest_fraction(a, b, centre);
            let now = centre - a.lerp(b, t);
            let through = self.previous[c].is_some_and(|before| distance_from_origin(before, now) < too_close);
            if through && crossed.is_none() {
                crossed = Some(c);
            }
            self.previous[c] = Some(now);
        }
        crossed
    }
}

/// The good shooter's throw from `release` through `target`, coming down at `entry_degrees`,
/// solved in the sim's gravity and air with its release spin (`game::aimed_throw_at`).
pub fn aimed_throw(sim: &HeadlessSim, release: DVec3, target: DVec3, entry_degrees: f64) -> DVec3 {
    swish::game::aimed_throw_at(sim.world(), release, target, entry_degrees).expect("an arc to the target")
}
