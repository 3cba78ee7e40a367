//! The net drawn as a mesh of cords: a thin square tube along every structural spring, rebuilt
//! from the interpolated knot positions every frame, so the net visibly swings and stretches.

use bevy::camera::visibility::NoFrustumCulling;
use bevy::prelude::*;

use super::interpolate::SolverTickPositions;
use crate::physics::Solver;

/// Half the drawn thickness of a cord, m. Real cords are 3 mm thick, under a pixel from the
/// free-throw line; they are drawn thicker so that the net reads on screen.
pub const DRAWN_CORD_RADIUS: f32 = 0.006;

/// The colour of the nylon cords.
pub const CORD_WHITE: Color = Color::srgb(0.97, 0.97, 0.95);

/// Marks the entity that carries the net's mesh.
#[derive(Component, Debug)]
pub struct NetMesh {
    handle: Handle<Mesh>,
    cords: usize,
}

pub(super) fn plugin(app: &mut App) {
    // After the fixed ticks of this frame, before rendering: redraw the cords where the knots are.
    app.add_systems(PostUpdate, redraw_net.before(TransformSystems::Propagate));
}

fn cord_mesh(cords: usize) -> Mesh {
    // 8 vertices per cord (4 around each end) and 4 side quads.
    let mut indices = Vec::with_capacity(cords * 24);
    for c in 0..cords as u32 {
        let base = c * 8;
        for side in 0..4 {
            let (a0, a1) = (base + side, base + (side + 1) % 4);
            let (b0, b1) = (a0 + 4, a1 + 4);
            indices.extend([a0, b0, a1, a1, b0, b1]);
        }
    }
    super::triangle_mesh(
        vec![[0.0f32; 3]; cords * 8],
        vec![[0.0f32, 1.0, 0.0]; cords * 8],
        indices,
    )
}

#[allow(clippy::too_many_arguments)] // a Bevy system: each parameter is one query or resource
fn redraw_net(
    mut commands: Commands,
    solver: Res<Solver>,
    ticks: Res<SolverTickPositions>,
    time: Res<Time<Fixed>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut nets: Query<(Entity, &mut NetMesh)>,
) {
    let cords = solver.model.cords.len();
    let net = nets.single_mut().ok();
    let handle = match net {
        Some((_, net)) if net.cords == cords => net.handle.clone(),
        found => {
            // First frame, or the net changed: a mesh of the right size.
            if let Some((entity, _)) = found {
                commands.entity(entity).despawn();
            }
            if cords == 0 {
                return;
            }
            let handle = meshes.add(cord_mesh(cords));
            let material = materials.add(StandardMaterial {
                base_color: CORD_WHITE,
                perceptual_roughness: 0.9,
                ..default()
            });
            commands.spawn((
                Name::new("net mesh"),
                NetMesh {
                    handle: handle.clone(),
                    cords,
                },
                Mesh3d(handle.clone()),
                MeshMaterial3d(material),
                Transform::default(),
                NoFrustumCulling,
            ));
            handle
        }
    };
    if ticks.current.len() != solver.body_count() || ticks.previous.len() != ticks.current.len() {
        return;
    }
    let Some(mut mesh) = meshes.get_mut(&handle) else {
        return;
    };
    let alpha = time.overstep_fraction_f64();
    let mut positions = Vec::with_capacity(cords * 8);
    let mut normals = Vec::with_capacity(cords * 8);
    for &cord in &solver.model.cords {
        let row = solver.model.springs[cord as usize];
        let a = ticks.at(row.a as usize, alpha).as_vec3();
        let b = ticks.at(row.b as usize, alpha).as_vec3();
        let (p, q) = (b - a).normalize_or(Vec3::Y).any_orthonormal_pair();
        for end in [a, b] {
            for offset in [p, q, -p, -q] {
                let at = end + offset * DRAWN_CORD_RADIUS;
                positions.push(if at.is_finite() { at.to_array() } else { [0.0; 3] });
                normals.push(offset.to_array());
            }
        }
    }
    mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, positions);
    mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, normals);
}
