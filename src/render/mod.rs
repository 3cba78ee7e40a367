//! Drawing the simulation: the court and the static shapes, the net as a mesh of cords rebuilt
//! from the knots every frame, the balls, and the interpolation between physics steps that keeps
//! motion smooth at any frame rate. Nothing here changes the physics.
//!
//! - `arena`: the gym around the court: walls, ceiling lights, bleachers, banners, the floor's wood.
//! - `court`: floor, markings, backboard with its shooter's square, rim, pole; lights.
//! - `net`: the cord mesh.
//! - `balls`: basketball meshes on every `Ball`.
//! - `interpolate`: rendered positions between the last two physics ticks.
//! - `mesh`: the triangle meshes the court and the net are built as.

pub mod arena;
pub mod balls;
pub mod court;
pub mod interpolate;
pub mod mesh;
pub mod net;

use bevy::prelude::*;

/// Everything the window draws; the physics and the game's rules run without it.
pub struct SceneRenderPlugin;

impl Plugin for SceneRenderPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins((
            interpolate::InterpolationPlugin,
            court::CourtPlugin,
            arena::ArenaPlugin,
            balls::BallsPlugin,
            net::NetPlugin,
        ));
    }
}
