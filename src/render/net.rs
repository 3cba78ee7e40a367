//! The net drawn as a mesh of cords: a thin square tube along every cord, rebuilt from the
//! interpolated knot positions every frame, so the net visibly swings and stretches. A hoop net
//! meshed finer than its real cords (`hoop-fine`) is drawn as its real cords, each laid through
//! the simulated mesh (`hoop_net_point`), so it looks like the net it simulates.

use bevy::camera::visibility::NoFrustumCulling;
use bevy::math::DVec3;
use bevy::prelude::*;

use super::interpolate::SolverTickPositions;
use crate::physics::{PhysicsState, SolverIndex};
use crate::scene::HoopNetKnots;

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

/// The cords drawn this frame, end to end, where this frame draws them (between two ticks).
#[derive(Resource, Debug, Default, Clone)]
pub struct DrawnCords(pub Vec<[Vec3; 2]>);

/// The net drawn as a mesh of cords, rebuilt from the knots every frame.
pub struct NetPlugin;

impl Plugin for NetPlugin {
    fn build(&self, app: &mut App) {
        // After the fixed ticks of this frame, before rendering: lay the cords where the knots are,
        // then redraw them.
        app.register_type::<HoopNetKnots>()
            .init_resource::<DrawnCords>()
            .add_systems(
                PostUpdate,
                (lay_out_cords, redraw_net).chain().before(TransformSystems::Propagate),
            );
    }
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
    super::mesh::triangle_mesh(
        vec![[0.0f32; 3]; cords * 8],
        vec![[0.0f32, 1.0, 0.0]; cords * 8],
        indices,
    )
}

/// Every hoop net through its drawn cords, and every other cord of the solver as it is.
fn lay_out_cords(
    solver: Res<PhysicsState>,
    ticks: Res<SolverTickPositions>,
    time: Res<Time<Fixed>>,
    nets: Query<&HoopNetKnots>,
    indices: Query<&SolverIndex>,
    mut drawn: ResMut<DrawnCords>,
) {
    drawn.0.clear();
    let bodies = solver.body_count();
    if ticks.current.len() != bodies || ticks.previous.len() != bodies {
        return;
    }
    let alpha = time.overstep_fraction_f64();
    let at = |i: usize| ticks.at(i, alpha);
    let mut drawn_by_net = vec![false; bodies];
    for net in &nets {
        let index: Option<Vec<usize>> = net
            .knots
            .iter()
            .map(|&knot| indices.get(knot).ok()?.0.map(|i| i as usize).filter(|&i| i < bodies))
            .collect();
        // Not laid out yet: its cords are drawn as the solver has them.
        let Some(index) = index else { continue };
        for &i in &index {
            drawn_by_net[i] = true;
        }
        let loops = net.mesh.0 as usize;
        hoop_net_cords(
            |row, column| at(index[row * loops + column]),
            net.mesh,
            net.drawn_cords,
            &mut drawn.0,
        );
    }
    for &cord in &solver.model.cords {
        let row = solver.model.springs[cord as usize];
        let (a, b) = (row.a as usize, row.b as usize);
        if !(drawn_by_net[a] && drawn_by_net[b]) {
            drawn.0.push([at(a).as_vec3(), at(b).as_vec3()]);
        }
    }
}

fn redraw_net(
    mut commands: Commands,
    drawn: Res<DrawnCords>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut nets: Query<(Entity, &mut NetMesh)>,
) {
    let cords = drawn.0.len();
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
    let Some(mut mesh) = meshes.get_mut(&handle) else {
        return;
    };
    let mut positions = Vec::with_capacity(cords * 8);
    let mut normals = Vec::with_capacity(cords * 8);
    for &[a, b] in &drawn.0 {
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

/// A point of a hoop net, `around` knots round from knot (0, 0) and `down` rows below the rim, in
/// a mesh of `loops` x `rows` whose knot (row, column) is `knot(row, column)` and sits `column +
/// row / 2` knots round. Bilinear across the diamond of four cords around the point, so exact
/// along every cord; above the rim and below the bottom row the diamond is completed as a
/// parallelogram, so that the rim and the bottom ring run straight from knot to knot.
pub fn hoop_net_point(
    knot: &impl Fn(usize, usize) -> DVec3,
    (loops, rows): (u32, u32),
    around: f64,
    down: f64,
) -> DVec3 {
    let (loops, rows) = (loops as i64, rows as i64);
    let down = down.clamp(0.0, rows as f64);
    // Along the two cords from a knot: m counts steps to (row + 1, column), n to (row + 1, column - 1).
    let (m, n) = (around + 0.5 * down, 0.5 * down - around);
    let (m0, n0) = (m.floor(), n.floor());
    let (fm, fn_) = (m - m0, n - n0);
    let k = |row: i64, column: i64| knot(row as usize, column.rem_euclid(loops) as usize);
    let corner = |m: i64, n: i64| -> DVec3 {
        let (row, column) = ((m + n).clamp(-1, rows + 1), -n);
        if row < 0 {
            k(0, column) + k(0, column - 1) - k(1, column - 1)
        } else if row > rows {
            k(rows, column) + k(rows, column + 1) - k(rows - 1, column + 1)
        } else {
            k(row, column)
        }
    };
    let (m0, n0) = (m0 as i64, n0 as i64);
    [
        (0, 0, (1.0 - fm) * (1.0 - fn_)),
        (1, 0, fm * (1.0 - fn_)),
        (0, 1, (1.0 - fm) * fn_),
        (1, 1, fm * fn_),
    ]
    .into_iter()
    .filter(|&(_, _, weight)| weight > 0.0)
    .map(|(dm, dn, weight)| corner(m0 + dm, n0 + dn) * weight)
    .sum()
}

/// The cords of a net of `drawn` loops x rows laid through a mesh of `mesh` (see
/// [`hoop_net_point`]), in `nets::HoopNet::build`'s order, each in as many straight pieces as the
/// mesh has cords along it (one where the two are the same).
pub fn hoop_net_cords(
    knot: impl Fn(usize, usize) -> DVec3,
    mesh: (u32, u32),
    drawn: (u32, u32),
    out: &mut Vec<[Vec3; 2]>,
) {
    let scale = (mesh.0 as f64 / drawn.0 as f64, mesh.1 as f64 / drawn.1 as f64);
    let pieces = scale.0.max(scale.1).ceil().max(1.0) as u32;
    for row in 0..drawn.1 {
        for column in 0..drawn.0 {
            let from = (column as f64 + 0.5 * row as f64, row as f64);
            for side in [0.5, -0.5] {
                let point = |t: f64| {
                    hoop_net_point(&knot, mesh, (from.0 + side * t) * scale.0, (from.1 + t) * scale.1).as_vec3()
                };
                let mut last = point(0.0);
                for piece in 1..=pieces {
                    let next = point(piece as f64 / pieces as f64);
                    out.push([last, next]);
                    last = next;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::SceneDescription;
    use crate::scene::nets::tests::hoop_net;

    fn knots(scene: &SceneDescription) -> impl Fn(usize, usize) -> DVec3 + '_ {
        let loops = scene.hoop_nets[0].mesh.0 as usize;
        move |row, column| scene.particles[row * loops + column].position
    }

    #[test]
    fn inside_a_diamond_and_past_the_rim_and_the_bottom_a_point_is_bilinear() {
        // A flat mesh laid out by an affine map of (around, down): every point must come out exact,
        // the corners completed above the rim and below the bottom row too.
        let affine =
            |around: f64, down: f64| DVec3::new(0.1 * around + 0.01 * down, -0.05 * down, 0.02 * around + 0.03 * down);
        let (loops, rows) = (40, 6);
        let knot = |row: usize, column: usize| affine(column as f64 + 0.5 * row as f64, row as f64);
        for i in 0..=24 {
            for j in 0..=24 {
                let (around, down) = (5.0 + i as f64 * 0.37, j as f64 * rows as f64 / 24.0);
                let point = hoop_net_point(&knot, (loops, rows), around, down);
                assert!(
                    point.distance(affine(around, down)) < 1e-12,
                    "({around}, {down}): {point} vs {}",
                    affine(around, down)
                );
            }
        }
    }

    #[test]
    fn round_the_seam_a_point_lies_between_the_last_knot_and_the_first() {
        let scene = hoop_net(12, 8);
        let knot = knots(&scene);
        let between = hoop_net_point(&knot, (12, 8), 11.5, 0.0);
        assert!(between.distance((knot(0, 11) + knot(0, 0)) * 0.5) < 1e-12);
        let below = hoop_net_point(&knot, (12, 8), 12.0 + 0.5, 1.0);
        assert!(below.distance(knot(1, 0)) < 1e-12, "knot (1, 0) sits half a knot round");
    }

    #[test]
    fn a_hoop_net_drawn_with_its_own_cords_is_its_cords() {
        let scene = hoop_net(12, 8);
        let mut drawn = Vec::new();
        hoop_net_cords(knots(&scene), (12, 8), (12, 8), &mut drawn);
        assert_eq!(drawn.len(), scene.springs.len());
        for (piece, cord) in drawn.iter().zip(&scene.springs) {
            let ends = [scene.particles[cord.a].position, scene.particles[cord.b].position].map(|p| p.as_vec3());
            assert!(
                piece[0].distance(ends[0]) < 1e-6 && piece[1].distance(ends[1]) < 1e-6,
                "{piece:?} vs {ends:?}"
            );
        }
    }

    #[test]
    fn the_regulation_net_drawn_through_a_finer_mesh_has_its_knots_where_they_belong() {
        // Hung, not yet settled: both nets lie on the same cone, the fine one's rows being circles
        // through more knots. The regulation knots drawn through it are where the 12 x 8 net has
        // them, but for the chords between the fine knots (their sagitta, a millimetre or two).
        let (fine, regulation) = (hoop_net(30, 20), hoop_net(12, 8));
        let mut drawn = Vec::new();
        hoop_net_cords(knots(&fine), (30, 20), (12, 8), &mut drawn);
        assert_eq!(drawn.len(), regulation.springs.len() * 3, "each cord in three pieces");
        for (pieces, cord) in drawn.chunks(3).zip(&regulation.springs) {
            assert!(
                pieces[0][1] == pieces[1][0] && pieces[1][1] == pieces[2][0],
                "joined up"
            );
            for (at, knot) in [(pieces[0][0], cord.a), (pieces[2][1], cord.b)] {
                let miss = at.as_dvec3().distance(regulation.particles[knot].position);
                assert!(
                    miss < 2e-3,
                    "{} drawn {:.1} mm away",
                    regulation.particles[knot].name,
                    miss * 1e3
                );
            }
        }
    }
}
