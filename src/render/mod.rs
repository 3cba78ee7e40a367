//! Drawing the simulation: the court and the static shapes, the net as a mesh of cords rebuilt
//! from the knots every frame, the balls, and the interpolation between physics steps that keeps
//! motion smooth at any frame rate. Nothing here changes the physics.
//!
//! - `court`: floor, markings, backboard with its shooter's square, rim, pole; lights.
//! - `net`: the cord mesh.
//! - `balls`: basketball meshes on every `Ball`.
//! - `interpolate`: rendered positions between the last two physics ticks.

pub mod balls;
pub mod court;
pub mod interpolate;
pub mod net;

use bevy::prelude::*;

/// Everything the window draws; the physics and the game's rules run without it.
pub struct SceneRenderPlugin;

impl Plugin for SceneRenderPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins((interpolate::plugin, court::plugin, balls::plugin, net::plugin));
    }
}
