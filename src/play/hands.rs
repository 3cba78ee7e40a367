//! The ball in the shooter's hands: a basketball low at the right of the view while playing,
//! raised as the throw charges, gone for a moment after the throw (it is the ball in flight)
//! and back for the next one. Drawn only: the physics knows the ball from the moment it leaves.

use bevy::prelude::*;

use super::flow::InPlay;
use super::shooter::Shooter;
use crate::render::balls::BallAssets;
use crate::scene::builtin::court;
use crate::view::ShooterCamera;

/// Where the held ball sits in the camera's frame, m (x right, y up, -z ahead), and how much it
/// rises at full charge.
const HELD_AT: Vec3 = Vec3::new(0.42, -0.37, -1.0);
const RAISED_BY: f32 = 0.1;
/// Seconds after a throw before the next ball is in the hands.
const NEXT_BALL_AFTER: f32 = 0.5;

/// Marks the held ball.
#[derive(Component, Debug, Default)]
pub struct HeldBall {
    /// Seconds since the last throw, while the next ball is not yet in the hands.
    since_throw: Option<f32>,
}

pub struct HandsPlugin;

impl Plugin for HandsPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(PostStartup, spawn_held_ball)
            .add_systems(Update, hold_the_ball);
    }
}

fn spawn_held_ball(
    mut commands: Commands,
    assets: Option<Res<BallAssets>>,
    camera: Single<Entity, With<ShooterCamera>>,
) {
    let Some(assets) = assets else {
        return;
    };
    commands.entity(*camera).with_child((
        Name::new("ball in the hands"),
        HeldBall::default(),
        Mesh3d(assets.mesh.clone()),
        MeshMaterial3d(assets.material.clone()),
        Transform::from_translation(HELD_AT).with_scale(Vec3::splat(court::BALL_RADIUS as f32)),
        Visibility::Hidden,
    ));
}

fn hold_the_ball(
    time: Res<Time>,
    shooter: Res<Shooter>,
    in_play: Option<Res<State<InPlay>>>,
    turn: Res<super::turn::PlayerTurn>,
    mut was_charging: Local<bool>,
    held: Single<(&mut HeldBall, &mut Transform, &mut Visibility)>,
) {
    let (mut held, mut transform, mut visibility) = held.into_inner();
    // A charge let go in play is a throw.
    if *was_charging && shooter.charge.is_none() && in_play.is_some() {
        held.since_throw = Some(0.0);
    }
    *was_charging = shooter.charge.is_some();
    if let Some(seconds) = &mut held.since_throw {
        *seconds += time.delta_secs();
        if *seconds >= NEXT_BALL_AFTER {
            held.since_throw = None;
        }
    }
    let power = shooter.charge.map_or(0.0, Shooter::power_after) as f32;
    transform.translation = HELD_AT + Vec3::Y * RAISED_BY * power;
    // Not while the mode keeps the ball from the player (the CPU's turn, a ball in the air).
    *visibility = if in_play.is_some() && turn.may_throw && held.since_throw.is_none() {
        Visibility::Inherited
    } else {
        Visibility::Hidden
    };
}
