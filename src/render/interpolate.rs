//! Rendered positions (and the balls' orientations) between physics ticks: each fixed tick
//! records the state it ended with,
//! and each frame draws the state `overstep_fraction` of the way from the previous tick's to the
//! last one's (as Bevy's `physics_in_fixed_timestep` example does), so motion is smooth at any
//! frame rate. The simulated `Position` is never touched.

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;

use crate::physics::{Ball, Orientation, PhysicsState, PhysicsSystems, Position};

/// A ball's position and orientation at the end of the last two fixed ticks.
#[derive(Component, Reflect, Debug, Clone, Copy, Default, PartialEq)]
#[reflect(Component)]
pub struct TickPositions {
    pub previous: DVec3,
    pub current: DVec3,
    pub previous_orientation: DQuat,
    pub current_orientation: DQuat,
}

impl TickPositions {
    /// The pose drawn `alpha` of the way from the previous tick to the last: the position along
    /// the line between them, the orientation along the shorter arc (a ball turns less than
    /// half a turn a tick: 30 rev/s at 60 Hz).
    pub fn pose_at(&self, alpha: f64) -> (DVec3, DQuat) {
        (
            self.previous.lerp(self.current, alpha),
            self.previous_orientation.slerp(self.current_orientation, alpha),
        )
    }
}

/// Every body of the solver at the end of the last two ticks, by solver index (for the net mesh).
#[derive(Resource, Debug, Clone, Default)]
pub struct SolverTickPositions {
    pub previous: Vec<DVec3>,
    pub current: Vec<DVec3>,
}

impl SolverTickPositions {
    /// Body `i` drawn `alpha` of the way from the previous tick to the last.
    pub fn at(&self, i: usize, alpha: f64) -> DVec3 {
        self.previous[i].lerp(self.current[i], alpha)
    }
}

/// Rendered positions between the last two physics ticks.
pub struct InterpolationPlugin;

impl Plugin for InterpolationPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<TickPositions>()
            .init_resource::<SolverTickPositions>()
            .add_observer(start_tracking)
            // After the physics wrote its state back: record where every body ended this tick.
            .add_systems(FixedUpdate, record_tick.after(PhysicsSystems::SyncOut))
            // Before transforms propagate: move each ball's Transform to its interpolated position.
            .add_systems(PostUpdate, draw_balls_between_ticks.before(TransformSystems::Propagate));
    }
}

fn start_tracking(add: On<Add, Ball>, mut commands: Commands, poses: Query<(&Position, &Orientation)>) {
    let (at, turned) = poses
        .get(add.entity)
        .map_or((DVec3::ZERO, DQuat::IDENTITY), |(p, q)| (p.0, q.0));
    commands.entity(add.entity).insert(TickPositions {
        previous: at,
        current: at,
        previous_orientation: turned,
        current_orientation: turned,
    });
}

fn record_tick(
    mut balls: Query<(&Position, &Orientation, &mut TickPositions)>,
    solver: Res<PhysicsState>,
    mut all: ResMut<SolverTickPositions>,
) {
    for (position, orientation, mut ticks) in &mut balls {
        ticks.previous = ticks.current;
        ticks.current = position.0;
        ticks.previous_orientation = ticks.current_orientation;
        ticks.current_orientation = orientation.0;
    }
    let all = &mut *all;
    if all.current.len() != solver.position.len() {
        all.current = solver.position.clone(); // the layout changed: start afresh
    }
    std::mem::swap(&mut all.previous, &mut all.current);
    all.current.clone_from(&solver.position);
}

fn draw_balls_between_ticks(time: Res<Time<Fixed>>, mut balls: Query<(&TickPositions, &mut Transform)>) {
    let alpha = time.overstep_fraction_f64();
    for (ticks, mut transform) in &mut balls {
        let (at, turned) = ticks.pose_at(alpha);
        if at.is_finite() {
            transform.translation = at.as_vec3();
        }
        if turned.is_finite() {
            transform.rotation = turned.as_quat();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Halfway between two ticks a ball is drawn halfway along its path and halfway through its
    /// turn; at the ends exactly as the physics left it.
    #[test]
    fn a_ball_is_drawn_where_and_as_turned_as_the_physics_had_it() {
        let turned = DQuat::from_rotation_x(0.4);
        let ticks = TickPositions {
            previous: DVec3::ZERO,
            current: DVec3::new(0.1, 0.0, 0.0),
            previous_orientation: DQuat::IDENTITY,
            current_orientation: turned,
        };
        let (at, q) = ticks.pose_at(0.5);
        assert!((at - DVec3::new(0.05, 0.0, 0.0)).length() < 1e-15);
        assert!(q.angle_between(DQuat::from_rotation_x(0.2)) < 1e-9, "{q}");
        assert!(ticks.pose_at(1.0).1.angle_between(turned) < 1e-12);
        assert!(ticks.pose_at(0.0).1.angle_between(DQuat::IDENTITY) < 1e-12);
    }
}
