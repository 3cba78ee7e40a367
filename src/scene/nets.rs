//! Generated nets: the seed's goal net (a box of four faces) and a flat sheet, each a grid of
//! particles joined by structural, shear and bending springs.

use bevy::math::DVec3;
use bevy::platform::collections::{HashMap, HashSet};
use serde::Deserialize;

use super::description::{ParticleDescription, SceneDescription, SpringDescription};
use super::locate::{Checker, FieldPath};
use crate::physics::SpringKind;

/// The seed's goal net: a grid of `counts` particles over a box of `size` metres, keeping only
/// the four faces x = 0 (the back), y = top (the roof), z = 0 and z = last (the sides); the front
/// (x = last) is the open mouth, y = 0 the floor. Pinned: the edges of the roof, the bottom edges
/// of the back and the sides, and the four vertical corner edges (the posts).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GoalNet {
    /// Where the grid's (0, 0, 0) corner stands, m.
    pub origin: (f64, f64, f64),
    /// Depth, height and width of the box, m.
    pub size: (f64, f64, f64),
    /// Particles along x, y and z (each at least 3, so that bending springs fit).
    pub counts: (u32, u32, u32),
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
}

impl Default for GoalNet {
    /// The seed's net: 10 x 20 x 35 particles over 2 x 3 x 8 m, 0.2 kg, ks 2500, kd 50.
    fn default() -> Self {
        Self {
            origin: (0.0, 0.0, 0.0),
            size: (2.0, 3.0, 8.0),
            counts: (10, 20, 35),
            mass: 0.2,
            stiffness: 2500.0,
            damping: 50.0,
        }
    }
}

/// A flat rectangular sheet in the y = origin plane, `counts` particles along x and z.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sheet {
    pub origin: (f64, f64, f64),
    /// Extent along x and z, m.
    pub size: (f64, f64),
    pub counts: (u32, u32),
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub pinned: SheetPins,
}

/// Which particles of a sheet are held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum SheetPins {
    /// None: the sheet falls freely.
    None,
    /// The two corners of the z = 0 edge, like a cloth hung from two pegs.
    #[default]
    TwoCorners,
    /// The whole z = 0 edge, like a curtain.
    Edge,
}

impl Default for Sheet {
    fn default() -> Self {
        Self {
            origin: (0.0, 2.0, 0.0),
            size: (2.0, 2.0),
            counts: (20, 20),
            mass: 0.05,
            stiffness: 2500.0,
            damping: 50.0,
            pinned: SheetPins::TwoCorners,
        }
    }
}

fn vec3((x, y, z): (f64, f64, f64)) -> DVec3 {
    DVec3::new(x, y, z)
}

/// Adds the springs of one rectangular face, given the particle at face coordinates (u, v).
/// Shared edges between faces are added once: `seen` holds every pair already joined.
fn add_face_springs(
    scene: &mut SceneDescription,
    seen: &mut HashSet<(usize, usize)>,
    (nu, nv): (u32, u32),
    stiffness: f64,
    damping: f64,
    at: impl Fn(u32, u32) -> usize,
) {
    // (du, dv) offsets of each kind, from every particle of the face.
    const PATTERN: [(i32, i32, SpringKind); 6] = [
        (1, 0, SpringKind::Structural),
        (0, 1, SpringKind::Structural),
        (1, 1, SpringKind::Shear),
        (1, -1, SpringKind::Shear),
        (2, 0, SpringKind::Bending),
        (0, 2, SpringKind::Bending),
    ];
    for u in 0..nu {
        for v in 0..nv {
            for (du, dv, kind) in PATTERN {
                let (u2, v2) = (u as i32 + du, v as i32 + dv);
                if u2 < 0 || v2 < 0 || u2 >= nu as i32 || v2 >= nv as i32 {
                    continue;
                }
                let (a, b) = (at(u, v), at(u2 as u32, v2 as u32));
                if seen.insert((a.min(b), a.max(b))) {
                    let rest_length = scene.particles[a].position.distance(scene.particles[b].position);
                    scene.springs.push(SpringDescription {
                        a,
                        b,
                        rest_length,
                        stiffness,
                        damping,
                        kind,
                        tension_only: false,
                    });
                }
            }
        }
    }
}

impl GoalNet {
    /// Notes what is wrong with this net at `path` of a scene file.
    pub(super) fn check(&self, checker: &mut Checker, path: &FieldPath) {
        checker.vector(&path.field("origin"), self.origin);
        checker.vector(&path.field("size"), self.size);
        checker.grid_net(
            path,
            [self.size.0, self.size.1, self.size.2],
            &[self.counts.0, self.counts.1, self.counts.2],
            self.mass,
            self.stiffness,
            self.damping,
        );
    }

    /// Appends the net's particles and springs to `scene`.
    pub fn build(&self, scene: &mut SceneDescription) {
        let (nx, ny, nz) = self.counts;
        let spacing = DVec3::new(
            self.size.0 / (nx - 1) as f64,
            self.size.1 / (ny - 1) as f64,
            self.size.2 / (nz - 1) as f64,
        );
        let origin = vec3(self.origin);
        let (last_x, top, last_z) = (nx - 1, ny - 1, nz - 1);
        let mut index = HashMap::new();
        for i in 0..nx {
            for j in 0..ny {
                for k in 0..nz {
                    let on_face = i == 0 || j == top || k == 0 || k == last_z;
                    if !on_face {
                        continue;
                    }
                    let roof_edge = j == top && (i == 0 || i == last_x || k == 0 || k == last_z);
                    let post = (i == 0 || i == last_x) && (k == 0 || k == last_z);
                    index.insert((i, j, k), scene.particles.len());
                    scene.particles.push(ParticleDescription {
                        name: format!("knot x{i} y{j} z{k}"),
                        position: origin + spacing * DVec3::new(i as f64, j as f64, k as f64),
                        velocity: DVec3::ZERO,
                        mass: self.mass,
                        pinned: j == 0 || roof_edge || post,
                        drag: 0.0,
                    });
                }
            }
        }
        let at = |i, j, k| index[&(i, j, k)];
        let mut seen = HashSet::new();
        let (ks, kd) = (self.stiffness, self.damping);
        add_face_springs(scene, &mut seen, (ny, nz), ks, kd, |j, k| at(0, j, k)); // back
        add_face_springs(scene, &mut seen, (nx, nz), ks, kd, |i, k| at(i, top, k)); // roof
        add_face_springs(scene, &mut seen, (nx, ny), ks, kd, |i, j| at(i, j, 0)); // side z = 0
        add_face_springs(scene, &mut seen, (nx, ny), ks, kd, |i, j| at(i, j, last_z)); // side z = last
    }
}

impl Sheet {
    /// Notes what is wrong with this sheet at `path` of a scene file.
    pub(super) fn check(&self, checker: &mut Checker, path: &FieldPath) {
        checker.vector(&path.field("origin"), self.origin);
        checker.grid_net(
            path,
            [self.size.0, self.size.1],
            &[self.counts.0, self.counts.1],
            self.mass,
            self.stiffness,
            self.damping,
        );
    }

    /// Appends the sheet's particles and springs to `scene`.
    pub fn build(&self, scene: &mut SceneDescription) {
        let (nx, nz) = self.counts;
        let first = scene.particles.len();
        let origin = vec3(self.origin);
        for i in 0..nx {
            for k in 0..nz {
                let pinned = match self.pinned {
                    SheetPins::None => false,
                    SheetPins::TwoCorners => k == 0 && (i == 0 || i == nx - 1),
                    SheetPins::Edge => k == 0,
                };
                let offset = DVec3::new(
                    self.size.0 * i as f64 / (nx - 1) as f64,
                    0.0,
                    self.size.1 * k as f64 / (nz - 1) as f64,
                );
                scene.particles.push(ParticleDescription {
                    name: format!("knot x{i} z{k}"),
                    position: origin + offset,
                    velocity: DVec3::ZERO,
                    mass: self.mass,
                    pinned,
                    drag: 0.0,
                });
            }
        }
        let mut seen = HashSet::new();
        add_face_springs(scene, &mut seen, (nx, nz), self.stiffness, self.damping, |i, k| {
            first + (i * nz + k) as usize
        });
    }
}

/// A basketball net knotted the way a real one is: a diamond mesh of cords hanging from the rim's
/// loops, tapering towards the bottom.
///
/// Row 0 is the `loops` knots tied to the rim (pinned, on the rod's centre line); each further
/// row has as many knots, turned by half a mesh, and every knot is tied by two cords to the two
/// nearest knots of the row below: the diamonds. Only cords (structural springs) are modelled:
/// a knotted nylon net has no shear or bending stiffness worth a spring, and gravity and the ball
/// keep it taut. The cords are tension-only: a real cord goes slack instead of pushing, which
/// lets the net bunch up and swing the way string does. Stiffness and damping are given per
/// unit length (EA and its damping, N and N s) and divided by each cord's length, so a finer
/// mesh of the same net behaves the same.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoopNet {
    /// Centre of the rim's rod circle, m.
    pub rim_center: (f64, f64, f64),
    /// Radius of the rod's centre line, m (regulation: 0.4572/2 + 0.008).
    pub rim_radius: f64,
    /// Knots tied to the rim, and so knots in every row (regulation: 12 loops).
    pub loops: u32,
    /// Rows of knots below the loops.
    pub rows: u32,
    /// How far the net hangs below the rim, m.
    pub length: f64,
    /// Radius of the bottom row, m (about half the rim's).
    pub bottom_radius: f64,
    /// Mass of the whole net, kg, spread evenly along its cords: each knot carries half of every
    /// cord tied to it (the rim carries half of the top row's cords), so a finer mesh of the same
    /// net moves the same mass in the same places.
    pub mass: f64,
    /// Axial stiffness EA of a cord, N: a cord of length L gets ks = EA / L.
    pub axial_stiffness: f64,
    /// Axial damping of a cord, N s: a cord of length L gets kd = this / L.
    pub axial_damping: f64,
    pub tension_only: bool,
    /// Linear drag of the whole net, N s/m, shared out along its cords like its mass: the air on the
    /// cords and the friction in the knots, which bring a swinging net to rest in a second or two.
    /// (Without it only the cords' axial dampers act, and a swinging net never settles.)
    pub drag: f64,
}

impl Default for HoopNet {
    fn default() -> Self {
        Self {
            rim_center: (0.0, 3.04, 0.3806),
            rim_radius: 0.2366,
            loops: 12,
            rows: 8,
            length: 0.40,
            bottom_radius: 0.115,
            mass: 0.15,
            axial_stiffness: 50.0,
            axial_damping: 0.025,
            tension_only: true,
            drag: 0.3,
        }
    }
}

impl HoopNet {
    /// The knots around a net may be (a scene file's and `swish chart --meshes`' bounds).
    pub const LOOPS: std::ops::RangeInclusive<u32> = 3..=200;
    /// The rows below the rim a net may have.
    pub const ROWS: std::ops::RangeInclusive<u32> = 1..=200;

    /// Notes what is wrong with this net at `path` of a scene file.
    pub(super) fn check(&self, checker: &mut Checker, path: &FieldPath) {
        checker.vector(&path.field("rim_center"), self.rim_center);
        for (field, value) in [
            ("rim_radius", self.rim_radius),
            ("length", self.length),
            ("bottom_radius", self.bottom_radius),
            ("mass", self.mass),
        ] {
            checker.positive(&path.field(field), value);
        }
        checker.non_negative(&path.field("axial_stiffness"), self.axial_stiffness);
        checker.non_negative(&path.field("axial_damping"), self.axial_damping);
        checker.non_negative(&path.field("drag"), self.drag);
        checker.within(&path.field("loops"), self.loops, Self::LOOPS);
        checker.within(&path.field("rows"), self.rows, Self::ROWS);
    }

    /// Appends the net's knots and cords to `scene`, and its layout to `scene.hoop_nets` (drawn
    /// with its own cords).
    pub fn build(&self, scene: &mut SceneDescription) {
        let (loops, rows) = (self.loops as usize, self.rows as usize);
        let center = vec3(self.rim_center);
        let first = scene.particles.len();
        scene.hoop_nets.push(super::HoopNetLayout {
            first_knot: first,
            mesh: (self.loops, self.rows),
            drawn_cords: (self.loops, self.rows),
        });
        for row in 0..=rows {
            let along = row as f64 / rows as f64;
            let radius = self.rim_radius + (self.bottom_radius - self.rim_radius) * along;
            for column in 0..loops {
                let angle = std::f64::consts::TAU * (column as f64 + 0.5 * row as f64) / loops as f64;
                scene.particles.push(ParticleDescription {
                    name: format!("knot r{row} c{column}"),
                    position: center + DVec3::new(radius * angle.cos(), -self.length * along, radius * angle.sin()),
                    velocity: DVec3::ZERO,
                    mass: 0.0,
                    pinned: row == 0,
                    drag: 0.0,
                });
            }
        }
        let at = |row: usize, column: usize| first + row * loops + column % loops;
        let first_cord = scene.springs.len();
        for row in 0..rows {
            for column in 0..loops {
                // Knot (row, c) sits half a mesh before (row + 1, c) and half after (row + 1, c - 1).
                for below in [at(row + 1, column), at(row + 1, column + loops - 1)] {
                    let a = at(row, column);
                    let rest_length = scene.particles[a].position.distance(scene.particles[below].position);
                    scene.springs.push(SpringDescription {
                        a,
                        b: below,
                        rest_length,
                        stiffness: self.axial_stiffness / rest_length,
                        damping: self.axial_damping / rest_length,
                        kind: SpringKind::Structural,
                        tension_only: self.tension_only,
                    });
                }
            }
        }
        // Each knot carries half of every cord tied to it; a cord's share of the net is its length's.
        let length: f64 = scene.springs[first_cord..].iter().map(|cord| cord.rest_length).sum();
        for cord in first_cord..scene.springs.len() {
            let SpringDescription { a, b, rest_length, .. } = scene.springs[cord];
            let share = 0.5 * rest_length / length;
            for knot in [a, b] {
                scene.particles[knot].mass += self.mass * share;
                scene.particles[knot].drag += self.drag * share;
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The regulation net meshed `loops` x `rows`, alone in an empty scene.
    pub(crate) fn hoop_net(loops: u32, rows: u32) -> SceneDescription {
        let mut scene = SceneDescription::empty("net");
        HoopNet {
            loops,
            rows,
            ..HoopNet::default()
        }
        .build(&mut scene);
        scene
    }

    #[test]
    fn a_hoop_nets_mass_and_drag_lie_along_its_cords() {
        for (loops, rows) in [(12, 8), (5, 2), (48, 32)] {
            let scene = hoop_net(loops, rows);
            let net = HoopNet::default();
            let mass: f64 = scene.particles.iter().map(|p| p.mass).sum();
            let drag: f64 = scene.particles.iter().map(|p| p.drag).sum();
            assert!(
                (mass - net.mass).abs() < 1e-12 && (drag - net.drag).abs() < 1e-12,
                "{loops} x {rows}"
            );
            // The knots' centre of mass is the cords' own (each cord's mass at its middle).
            let knots: DVec3 = scene.particles.iter().map(|p| p.mass * p.position).sum::<DVec3>() / mass;
            let length: f64 = scene.springs.iter().map(|s| s.rest_length).sum();
            let cords: DVec3 = scene
                .springs
                .iter()
                .map(|s| s.rest_length * 0.5 * (scene.particles[s.a].position + scene.particles[s.b].position))
                .sum::<DVec3>()
                / length;
            assert!(knots.distance(cords) < 1e-12, "{loops} x {rows}: {knots} vs {cords}");
            // The bottom row's knots hang from two cords, the row above's (not the rim's) from four.
            let bottom = &scene.particles[scene.particles.len() - 1];
            let above = &scene.particles[scene.particles.len() - 1 - loops as usize];
            assert!(bottom.mass < 0.75 * above.mass, "{loops} x {rows}");
        }
    }
}
