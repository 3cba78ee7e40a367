//! Rendered positions between physics ticks: each fixed tick records the state it ended with,
//! and each frame draws the state `overstep_fraction` of the way from the previous tick's to the
//! last one's (as Bevy's `physics_in_fixed_timestep` example does), so motion is smooth at any
//! frame rate. The simulated `Position` is never touched.

use bevy::math::DVec3;
use bevy::prelude::*;

use crate::physics::{Ball, PhysicsSystems, Position, Solver};

/// A body's position at the end of the last two fixed ticks.
#[derive(Component, Reflect, Debug, Clone, Copy, Default, PartialEq)]
#[reflect(Component)]
pub struct TickPositions {
    pub previous: DVec3,
    pub current: DVec3,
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

fn start_tracking(add: On<Add, Ball>, mut commands: Commands, positions: Query<&Position>) {
    let at = positions.get(add.entity).map_or(DVec3::ZERO, |p| p.0);
    commands.entity(add.entity).insert(TickPositions {
        previous: at,
        current: at,
    });
}

fn record_tick(
    mut balls: Query<(&Position, &mut TickPositions)>,
    solver: Res<Solver>,
    mut all: ResMut<SolverTickPositions>,
) {
    for (position, mut ticks) in &mut balls {
        ticks.previous = ticks.current;
        ticks.current = position.0;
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
        let at = ticks.previous.lerp(ticks.current, alpha);
        if at.is_finite() {
            transform.translation = at.as_vec3();
        }
    }
}
