//! Copies between the ECS (the source of truth) and the solver arrays, once per fixed tick.

use bevy::ecs::change_detection::Tick;
use bevy::ecs::system::{SystemChangeTick, SystemParam};
use bevy::platform::collections::HashMap;
use bevy::prelude::*;

use super::PhysicsSettings;
use super::components::SpringKind;
use super::components::{
    AccumulatedForce, AngularVelocity, Ball, BodyOrder, LinearDrag, Mass, Orientation, Particle, Position, SolverIndex,
    Spring, Velocity,
};
use super::contacts::{BallImpact, ContactSettings, StaticObstacle, Struck, Touches};
use super::model::MassSpringModel;
use super::sleep::Island;
use super::state::{PhysicsState, SpringParameters};

/// Which entity each solver index stands for.
#[derive(Resource, Debug, Default, Clone)]
pub struct SolverLayout {
    /// Particles in spawn order, then balls in spawn order.
    pub bodies: Vec<Entity>,
    /// Springs in solver order.
    pub springs: Vec<Entity>,
}

/// The next spawn-order number to hand out.
#[derive(Resource, Debug, Default)]
pub struct NextBodyOrder(pub u64);

pub(super) fn order_new_particle(add: On<Add, Particle>, next: ResMut<NextBodyOrder>, orders: Query<&mut BodyOrder>) {
    assign_order(add.entity, next, orders);
}

pub(super) fn order_new_ball(add: On<Add, Ball>, next: ResMut<NextBodyOrder>, orders: Query<&mut BodyOrder>) {
    assign_order(add.entity, next, orders);
}

fn assign_order(entity: Entity, mut next: ResMut<NextBodyOrder>, mut orders: Query<&mut BodyOrder>) {
    if let Ok(mut order) = orders.get_mut(entity) {
        order.0 = next.0;
        next.0 += 1;
    }
}

type BodyRow<'a> = (Entity, &'a BodyOrder, &'a Position, &'a Velocity, &'a Mass);

type ChangedBodyFilter = Or<(Changed<Particle>, Changed<Ball>, Changed<Mass>, Changed<LinearDrag>)>;
type SimulatedBodyFilter = Or<(With<Particle>, With<Ball>)>;

/// What tells the solver its layout is stale: a body or spring added, removed or edited.
#[derive(SystemParam)]
pub(super) struct LayoutChanges<'w, 's> {
    changed_bodies: Query<'w, 's, (), ChangedBodyFilter>,
    changed_springs: Query<'w, 's, (), Changed<Spring>>,
    removed_particles: RemovedComponents<'w, 's, Particle>,
    removed_balls: RemovedComponents<'w, 's, Ball>,
    removed_springs: RemovedComponents<'w, 's, Spring>,
    changed_obstacles: Query<'w, 's, (), Changed<StaticObstacle>>,
    removed_obstacles: RemovedComponents<'w, 's, StaticObstacle>,
}

impl LayoutChanges<'_, '_> {
    fn any(&mut self) -> bool {
        // Drain every reader, so that a removal is not seen again next tick.
        let removed = self.removed_particles.read().count()
            + self.removed_balls.read().count()
            + self.removed_springs.read().count()
            + self.removed_obstacles.read().count();
        removed > 0
            || !self.changed_bodies.is_empty()
            || !self.changed_springs.is_empty()
            || !self.changed_obstacles.is_empty()
    }
}

/// Lays the solver arrays out anew from the components, when anything in the layout changed.
#[allow(clippy::too_many_arguments)] // a Bevy system: each parameter is one query or resource
pub(super) fn rebuild_solver(
    mut changes: LayoutChanges,
    mut solver: ResMut<PhysicsState>,
    mut layout: ResMut<SolverLayout>,
    settings: Res<PhysicsSettings>,
    contacts: Res<ContactSettings>,
    particles: Query<(BodyRow, &Particle, Option<&LinearDrag>)>,
    balls: Query<(BodyRow, &Ball, &AngularVelocity, &Orientation), Without<Particle>>,
    springs: Query<(Entity, &Spring, Option<&Name>)>,
    obstacles: Query<(Entity, &StaticObstacle)>,
    mut indices: Query<&mut SolverIndex>,
) {
    if !changes.any() {
        return;
    }
    let mut rebuilt = PhysicsState::new(settings.gravity);
    rebuilt.force_evaluations = solver.force_evaluations;
    rebuilt.revision = solver.revision + 1;
    let mut bodies = Vec::new();

    let mut sorted_particles: Vec<_> = particles.iter().collect();
    sorted_particles.sort_by_key(|((_, order, ..), _, _)| **order);
    for ((entity, _, position, velocity, mass), particle, drag) in sorted_particles {
        let (mass, pinned) = usable_mass(entity, mass.0, particle.pinned);
        let index = rebuilt.add_particle(position.0, velocity.0, mass, pinned);
        // A negative or non-finite drag would pump energy in: it is ignored.
        rebuilt.model.drag[index] = drag.map_or(0.0, |d| d.0).max(0.0);
        if !rebuilt.model.drag[index].is_finite() {
            rebuilt.model.drag[index] = 0.0;
        }
        bodies.push(entity);
    }
    let mut sorted_balls: Vec<_> = balls.iter().collect();
    sorted_balls.sort_by_key(|((_, order, ..), ..)| **order);
    for ((entity, _, position, velocity, mass), ball, spin, orientation) in sorted_balls {
        let (mass, pinned) = usable_mass(entity, mass.0, false);
        let b = rebuilt.add_ball(position.0, velocity.0, mass, ball.radius) - rebuilt.model.particle_count;
        let inertia = ball.inertia_at(mass);
        if inertia.is_finite() && inertia > 0.0 {
            rebuilt.model.ball_inverse_inertia[b] = 1.0 / inertia;
        } else {
            warn!("ball {entity} has an inertia of {inertia} kg m^2; a thin shell's is used");
        }
        rebuilt.angular_velocity[b] = spin.0;
        rebuilt.orientation[b] = orientation.0;
        if pinned {
            rebuilt.model.inverse_mass[bodies.len()] = 0.0;
        }
        bodies.push(entity);
    }

    let index: HashMap<Entity, usize> = bodies.iter().enumerate().map(|(i, e)| (*e, i)).collect();
    let mut rows = Vec::new();
    for (entity, spring, name) in &springs {
        let ends = (index.get(&spring.a), index.get(&spring.b));
        let parameters_ok = [spring.rest_length, spring.stiffness, spring.damping]
            .iter()
            .all(|p| p.is_finite() && *p >= 0.0);
        match ends {
            (Some(&a), Some(&b)) if a != b && parameters_ok => rows.push((a, b, entity, *spring)),
            _ => warn!(
                "spring {} ({entity}) is left out: it needs two distinct bodies and finite, non-negative parameters",
                name.map_or("", |n| n.as_str())
            ),
        }
    }
    // Sorted by end index: the same order whatever the query's, and kinder to the cache.
    rows.sort_by_key(|(a, b, entity, _)| (*a, *b, *entity));
    let mut spring_entities = Vec::with_capacity(rows.len());
    for (a, b, entity, spring) in rows {
        rebuilt.add_spring(
            a,
            b,
            SpringParameters {
                rest_length: spring.rest_length,
                stiffness: spring.stiffness,
                damping: spring.damping,
                tension_only: spring.tension_only,
                cord: spring.kind == SpringKind::Structural,
            },
        );
        spring_entities.push(entity);
    }
    // Interleaved for the spring kernels' scatter; every force and state stays the same bit for
    // bit (only a sum over all the springs, such as their energy, changes in its last bits).
    let order = rebuilt.schedule_springs();
    let spring_entities: Vec<Entity> = order.iter().map(|&j| spring_entities[j]).collect();

    let mut sorted_obstacles: Vec<_> = obstacles.iter().collect();
    sorted_obstacles.sort_by_key(|(entity, _)| *entity);
    rebuilt.model.obstacles = sorted_obstacles.into_iter().map(|(_, obstacle)| *obstacle).collect();
    hand_settings_to(&mut rebuilt.model, &settings, &contacts);

    *solver = rebuilt;
    for (i, entity) in bodies.iter().enumerate() {
        if let Ok(mut index) = indices.get_mut(*entity) {
            index.0 = Some(i as u32);
        }
    }
    *layout = SolverLayout {
        bodies,
        springs: spring_entities,
    };
}

/// A body with a non-finite or non-positive mass is held still rather than divided by.
fn usable_mass(entity: Entity, mass: f64, pinned: bool) -> (f64, bool) {
    if mass.is_finite() && mass > 0.0 {
        (mass, pinned)
    } else {
        warn!("body {entity} has mass {mass}: it is held still until its mass is positive");
        (1.0, true)
    }
}

/// Hands the settings the array code reads (gravity, the contacts, the force threads and kernel, the air) to the
/// solver's model when the resources that hold them change, and wakes every island when gravity
/// changes or sleeping is switched off.
pub(super) fn copy_settings_in(
    settings: Res<PhysicsSettings>,
    contacts: Res<ContactSettings>,
    mut solver: ResMut<PhysicsState>,
) {
    if !settings.is_changed() && !contacts.is_changed() {
        return;
    }
    if solver.model.gravity != settings.gravity || !settings.sleeping {
        solver.wake_all();
    }
    hand_settings_to(&mut solver.model, &settings, &contacts);
}

/// What the array code reads of the settings, into `model`: the one place the resources' values
/// reach the model (a rebuild, and `copy_settings_in` when they change).
fn hand_settings_to(model: &mut MassSpringModel, settings: &PhysicsSettings, contacts: &ContactSettings) {
    model.gravity = settings.gravity;
    model.contacts = *contacts;
    model.force_threads = settings.force_threads;
    model.spring_kernel = settings.spring_kernel;
    model.air = settings.air;
}

/// The change tick at which `copy_state_out` last wrote every laid-out body's position and
/// velocity: a body whose two still carry it was not edited since, and the solver holds its state.
#[derive(Resource, Debug, Default)]
pub struct StateWrittenAt(Option<Tick>);

/// Copies positions and velocities (and the balls' spins and orientations) into the solver
/// (pinned bodies keep zero velocity), skipping the bodies not edited since `copy_state_out`
/// wrote them ([`StateWrittenAt`]). A sleeping body whose state the ECS changed (an edit in the
/// inspector) wakes its island first.
pub(super) fn copy_state_in(
    mut solver: ResMut<PhysicsState>,
    written: Res<StateWrittenAt>,
    bodies: Query<(&SolverIndex, Ref<Position>, Ref<Velocity>), SimulatedBodyFilter>,
    balls: Query<(&SolverIndex, &AngularVelocity, &Orientation), With<Ball>>,
) {
    let solver = &mut *solver;
    let particle_count = solver.model.particle_count;
    for (index, spin, orientation) in &balls {
        let Some(b) = laid_out(index, solver).and_then(|i| i.checked_sub(particle_count)) else {
            continue;
        };
        let island = Island::Ball(b);
        let edited = solver.angular_velocity[b] != spin.0 || solver.orientation[b] != orientation.0;
        if edited && solver.sleep.is_asleep(island) {
            solver.wake(island);
        }
        solver.angular_velocity[b] = spin.0;
        // An edited orientation need not be unit: it is made so (the identity if it cannot be).
        solver.orientation[b] = if orientation.is_normalized() {
            orientation.0
        } else {
            Some(orientation.normalize())
                .filter(|q| q.is_finite())
                .unwrap_or_default()
        };
    }
    for (index, position, velocity) in &bodies {
        let unedited = written
            .0
            .is_some_and(|tick| position.last_changed() == tick && velocity.last_changed() == tick);
        let Some(i) = laid_out(index, solver).filter(|_| !unedited) else {
            continue;
        };
        let island = Island::of(&solver.model, i);
        let edited = solver.position[i] != position.0 || solver.velocity[i] != velocity.0;
        if edited && solver.sleep.is_asleep(island) {
            solver.wake(island);
        }
        solver.position[i] = position.0;
        solver.velocity[i] = if solver.model.is_pinned(i) {
            Default::default()
        } else {
            velocity.0
        };
    }
}

/// The body's index in the solver arrays, if it has one there.
fn laid_out(index: &SolverIndex, solver: &PhysicsState) -> Option<usize> {
    index.0.map(|i| i as usize).filter(|&i| i < solver.body_count())
}

/// What `copy_state_out` writes of each particle.
type ParticleStateOut<'a> = (
    &'a SolverIndex,
    &'a mut Position,
    &'a mut Velocity,
    &'a mut AccumulatedForce,
);

/// What `copy_state_out` writes of each ball (a body that is a ball and not a particle, as the
/// layout has it).
type BallStateOut<'a> = (
    Entity,
    &'a SolverIndex,
    &'a mut Position,
    &'a mut Velocity,
    &'a mut AccumulatedForce,
    &'a mut AngularVelocity,
    &'a mut Orientation,
    Option<&'a mut Touches>,
);

/// Writes the state (the balls' spins and orientations too) and the last start-of-step force
/// back to the components, and each ball's impacts of the tick as [`BallImpact`] messages.
pub(super) fn copy_state_out(
    mut solver: ResMut<PhysicsState>,
    mut impacts: MessageWriter<BallImpact>,
    mut particles: Query<ParticleStateOut, With<Particle>>,
    mut balls: Query<BallStateOut, (With<Ball>, Without<Particle>)>,
    mut written: ResMut<StateWrittenAt>,
    ticks: SystemChangeTick,
) {
    written.0 = Some(ticks.this_run());
    let solver = &mut *solver;
    // The knots, the most of the bodies, in a loop of their own: nothing but the state.
    for (index, mut position, mut velocity, mut force) in &mut particles {
        if let Some(i) = laid_out(index, solver) {
            position.0 = solver.position[i];
            velocity.0 = solver.velocity[i];
            force.0 = solver.force[i];
        }
    }
    let particle_count = solver.model.particle_count;
    for (entity, index, mut position, mut velocity, mut force, mut spin, mut orientation, touches) in &mut balls {
        let Some(i) = laid_out(index, solver) else {
            continue;
        };
        position.0 = solver.position[i];
        velocity.0 = solver.velocity[i];
        force.0 = solver.force[i];
        let Some(b) = i.checked_sub(particle_count) else {
            continue;
        };
        spin.0 = solver.angular_velocity[b];
        orientation.0 = solver.orientation[b];
        // What a ball touched is kept until the game clears it. (The contact pass sizes these
        // arrays: before its first run they are empty.)
        if let (Some(mut touches), Some(new)) = (touches, solver.ball_touches.get(b)) {
            touches.0 |= *new;
        }
        let struck_by_part = solver.ball_impacts.get(b);
        for (struck, &impulse) in Struck::ALL.iter().zip(struck_by_part.into_iter().flatten()) {
            if impulse > 0.0 {
                impacts.write(BallImpact {
                    ball: entity,
                    struck: *struck,
                    impulse,
                });
            }
        }
    }
    solver.ball_touches.iter_mut().for_each(|t| *t = 0);
    solver.ball_impacts.iter_mut().for_each(|i| *i = [0.0; Struck::COUNT]);
}

/// Copies each body's position into its `Transform` (and a ball's orientation into its
/// rotation); a non-finite position is never written.
pub(super) fn write_transforms(
    mut bodies: Query<(&Position, Option<&Orientation>, &mut Transform), SimulatedBodyFilter>,
) {
    for (position, orientation, mut transform) in &mut bodies {
        if position.is_finite() {
            transform.translation = position.as_vec3();
        }
        if let Some(q) = orientation.filter(|q| q.is_finite()) {
            transform.rotation = q.as_quat();
        }
    }
}
