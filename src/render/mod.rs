//! Drawing the simulation: the court and the static shapes, the net as a mesh of cords rebuilt
//! from the knots every frame, the balls, and the interpolation between physics steps that keeps
//! motion smooth at any frame rate. Nothing here changes the physics.
//!
//! - `arena`: the gym around the court: walls, ceiling lights, bleachers, banners, the floor's wood.
//! - `court`: floor, markings, backboard with its shooter's square, rim, pole; lights.
//! - `net`: the cord mesh.
//! - `balls`: basketball meshes on every `Ball`.
//! - `interpolate`: rendered positions between the last two physics ticks.

pub mod arena;
pub mod balls;
pub mod court;
pub mod interpolate;
pub mod net;

use bevy::prelude::*;

/// A triangle-list mesh the main world can still change (the net's is rewritten every frame).
pub fn triangle_mesh(positions: Vec<[f32; 3]>, normals: Vec<[f32; 3]>, indices: Vec<u32>) -> Mesh {
    Mesh::new(
        bevy::mesh::PrimitiveTopology::TriangleList,
        bevy::asset::RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_indices(bevy::mesh::Indices::U32(indices))
}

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
