//! The gym around the court, built from Bevy's own meshes and a texture drawn in code (no
//! downloaded assets): unlit walls in a dark paint (so the white cords stand out against them), a
//! ceiling with rows of light panels, bleachers along both sides, banners on
//! the wall behind the basket, and the maple floor's boards and grain ([`wood_texture`], which
//! `court` lays on the floor). The walls and the ceiling are one-sided, facing in, so a camera
//! outside (the overlay's orbit camera far out) looks through them, and they cast no shadows.

use bevy::asset::RenderAssetUsages;
use bevy::image::{ImageAddressMode, ImageFilterMode, ImageSampler, ImageSamplerDescriptor};
use bevy::light::NotShadowCaster;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};

/// The hall's inside: x from -HALF_WIDTH to HALF_WIDTH, z from BACK to FRONT (the basket's board
/// is at z = 0, the shooter looks towards -z), the floor at y = 0 and the ceiling at HEIGHT, m.
pub const HALF_WIDTH: f32 = 11.0;
pub const BACK: f32 = -4.0;
pub const FRONT: f32 = 18.0;
pub const HEIGHT: f32 = 9.0;

/// Metres of floor one repeat of the wood texture covers.
pub const WOOD_TILE_METRES: f32 = 4.0;

pub struct ArenaPlugin;

impl Plugin for ArenaPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(Startup, spawn_arena);
    }
}

/// A small deterministic generator for the texture's variations.
struct Noise(u64);

impl Noise {
    /// A number in [0, 1).
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A maple floor, `size` pixels square, tiling: 64 boards across (about 6 cm each on a 4 m
/// tile), each cut into lengths with their own shade, with a fine grain along them and a dark
/// seam between boards.
pub fn wood_texture(size: u32) -> Image {
    const BOARDS: u32 = 64;
    let board_width = size / BOARDS;
    let mut noise = Noise(0x05ee_df10_07b0_a4d5);
    // Each board: where its joints fall along it, a shade per length, and its grain's phase.
    let boards: Vec<(Vec<(u32, f32)>, f32)> = (0..BOARDS)
        .map(|_| {
            let mut lengths = Vec::new();
            let mut at = (noise.next() * size as f32) as u32 % size;
            for _ in 0..3 {
                lengths.push((at, 0.9 + 0.2 * noise.next()));
                at = (at + size / 4 + (noise.next() * size as f32 / 2.0) as u32) % size;
            }
            lengths.sort_by_key(|(at, _)| *at);
            (lengths, noise.next() * 40.0)
        })
        .collect();
    let base = Vec3::new(0.80, 0.58, 0.35);
    let mut data = Vec::with_capacity((size * size * 4) as usize);
    for y in 0..size {
        for x in 0..size {
            let board = (x / board_width) as usize;
            let (lengths, phase) = &boards[board];
            // The length of board this pixel is on: the last joint at or before y, wrapping.
            let shade = lengths
                .iter()
                .rev()
                .find(|(at, _)| *at <= y)
                .or(lengths.last())
                .map_or(1.0, |(_, s)| *s);
            let joint = lengths.iter().any(|(at, _)| y.abs_diff(*at) < 1);
            let across = (x % board_width) as f32 / board_width as f32;
            let grain =
                1.0 + 0.05 * ((y as f32 * 0.09 + phase + 6.0 * across).sin() * (y as f32 * 0.013 + phase).sin());
            let seam = x % board_width == 0 || joint;
            let colour = if seam { base * 0.72 } else { base * shade * grain };
            let rgb = colour.clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
            data.extend_from_slice(&[rgb.x as u8, rgb.y as u8, rgb.z as u8, 255]);
        }
    }
    let mut image = Image::new(
        Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        data,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.sampler = ImageSampler::Descriptor(ImageSamplerDescriptor {
        address_mode_u: ImageAddressMode::Repeat,
        address_mode_v: ImageAddressMode::Repeat,
        mag_filter: ImageFilterMode::Linear,
        min_filter: ImageFilterMode::Linear,
        ..default()
    });
    image
}

fn spawn_arena(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let (commands, meshes, materials) = (&mut commands, meshes.as_mut(), materials.as_mut());
    spawn_walls_and_ceiling(commands, meshes, materials);
    spawn_ceiling_lights(commands, meshes, materials);
    spawn_bleachers(commands, meshes, materials);
    spawn_banners(commands, meshes, materials);
}

/// A matte material of `color`.
fn paint(materials: &mut Assets<StandardMaterial>, color: Color) -> Handle<StandardMaterial> {
    materials.add(StandardMaterial {
        base_color: color,
        perceptual_roughness: 0.9,
        ..default()
    })
}

/// An unlit material of `color`. The walls and the ceiling fill most of the picture: unlit, in
/// the shade the hall's light gives them, they cost a frame (on a software renderer above all)
/// next to nothing.
fn flat(materials: &mut Assets<StandardMaterial>, color: Color) -> Handle<StandardMaterial> {
    materials.add(StandardMaterial {
        base_color: color,
        unlit: true,
        ..default()
    })
}

/// The four walls and the ceiling, each a plane facing into the hall.
fn spawn_walls_and_ceiling(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
) {
    let wall = flat(materials, Color::srgb(0.21, 0.23, 0.29));
    let ceiling = flat(materials, Color::srgb(0.12, 0.13, 0.15));
    let (width, depth) = (2.0 * HALF_WIDTH, FRONT - BACK);
    let middle_z = 0.5 * (BACK + FRONT);
    // Each surface a plane facing into the hall: (its normal, its centre, its size).
    let surfaces = [
        (
            "back wall",
            Vec3::Z,
            Vec3::new(0.0, HEIGHT / 2.0, BACK),
            Vec2::new(width, HEIGHT),
        ),
        (
            "front wall",
            Vec3::NEG_Z,
            Vec3::new(0.0, HEIGHT / 2.0, FRONT),
            Vec2::new(width, HEIGHT),
        ),
        (
            "left wall",
            Vec3::X,
            Vec3::new(-HALF_WIDTH, HEIGHT / 2.0, middle_z),
            Vec2::new(depth, HEIGHT),
        ),
        (
            "right wall",
            Vec3::NEG_X,
            Vec3::new(HALF_WIDTH, HEIGHT / 2.0, middle_z),
            Vec2::new(depth, HEIGHT),
        ),
    ];
    for (name, normal, centre, size) in surfaces {
        commands.spawn((
            Name::new(name),
            Mesh3d(meshes.add(Plane3d::new(Vec3::Z, size / 2.0).mesh())),
            MeshMaterial3d(wall.clone()),
            Transform::from_translation(centre).with_rotation(Quat::from_rotation_arc(Vec3::Z, normal)),
            NotShadowCaster,
        ));
    }
    commands.spawn((
        Name::new("ceiling"),
        Mesh3d(meshes.add(Plane3d::new(Vec3::NEG_Y, Vec2::new(HALF_WIDTH, depth / 2.0)).mesh())),
        MeshMaterial3d(ceiling),
        Transform::from_xyz(0.0, HEIGHT, middle_z),
        NotShadowCaster,
    ));
}

/// Rows of light panels in the ceiling. They light nothing: the court's sun and ambient light do,
/// and lamps under them would be more lights for every pixel of the hall.
fn spawn_ceiling_lights(commands: &mut Commands, meshes: &mut Assets<Mesh>, materials: &mut Assets<StandardMaterial>) {
    let panel = materials.add(StandardMaterial {
        base_color: Color::WHITE,
        emissive: LinearRgba::rgb(6.0, 6.0, 5.5),
        unlit: true,
        ..default()
    });
    let panel_mesh = meshes.add(Plane3d::new(Vec3::NEG_Y, Vec2::new(0.9, 0.5)).mesh());
    for x in [-6.0, 0.0, 6.0] {
        for z in [-1.0, 4.0, 9.0, 14.0] {
            commands.spawn((
                Name::new("ceiling light"),
                Mesh3d(panel_mesh.clone()),
                MeshMaterial3d(panel.clone()),
                Transform::from_xyz(x, HEIGHT - 0.01, z),
                NotShadowCaster,
            ));
        }
    }
}

/// Bleachers along both sides: five steps of benches, the seats a lighter shade.
fn spawn_bleachers(commands: &mut Commands, meshes: &mut Assets<Mesh>, materials: &mut Assets<StandardMaterial>) {
    let step = paint(materials, Color::srgb(0.20, 0.22, 0.28));
    let seat = paint(materials, Color::srgb(0.55, 0.14, 0.12));
    let (rows, rise, tread, length) = (5, 0.45, 0.65, 13.0);
    let bleacher_z = 7.5;
    for side in [-1.0f32, 1.0] {
        for row in 0..rows {
            let height = rise * (row + 1) as f32;
            // Back against the wall, each row higher and farther back.
            let x = side * (HALF_WIDTH - tread * (rows - row) as f32 + tread / 2.0);
            commands.spawn((
                Name::new("bleacher step"),
                Mesh3d(meshes.add(Cuboid::new(tread, height, length))),
                MeshMaterial3d(step.clone()),
                Transform::from_xyz(x, height / 2.0, bleacher_z),
            ));
            commands.spawn((
                Name::new("bleacher seat"),
                Mesh3d(meshes.add(Cuboid::new(tread * 0.5, 0.06, length))),
                MeshMaterial3d(seat.clone()),
                Transform::from_xyz(x - side * tread * 0.15, height + 0.03, bleacher_z),
            ));
        }
    }
}

/// Banners on the wall behind the basket, clear of the board.
fn spawn_banners(commands: &mut Commands, meshes: &mut Assets<Mesh>, materials: &mut Assets<StandardMaterial>) {
    for (i, color) in [
        Color::srgb(0.75, 0.16, 0.12),
        Color::srgb(0.95, 0.70, 0.15),
        Color::srgb(0.15, 0.35, 0.70),
        Color::srgb(0.95, 0.70, 0.15),
        Color::srgb(0.75, 0.16, 0.12),
    ]
    .into_iter()
    .enumerate()
    {
        let x = -8.0 + 4.0 * i as f32;
        if x.abs() < 3.0 {
            continue; // behind the board
        }
        commands.spawn((
            Name::new("banner"),
            Mesh3d(meshes.add(Plane3d::new(Vec3::Z, Vec2::new(0.6, 1.1)).mesh())),
            MeshMaterial3d(flat(materials, color)),
            Transform::from_xyz(x, HEIGHT - 2.5, BACK + 0.02),
            NotShadowCaster,
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wood_has_boards_of_their_own_shade_with_seams_and_tiles() {
        let image = wood_texture(256);
        let data = image.data.as_ref().unwrap();
        let pixel = |x: u32, y: u32| {
            let i = ((y * 256 + x) * 4) as usize;
            Vec3::new(data[i] as f32, data[i + 1] as f32, data[i + 2] as f32)
        };
        // A seam at every board's edge is darker than the board beside it.
        assert!(pixel(0, 10).length() < pixel(2, 10).length());
        // Not one flat colour: the boards' shades differ.
        let shades: Vec<f32> = (0..16).map(|b| pixel(b * 4 + 2, 100).x).collect();
        let spread = shades.iter().cloned().fold(f32::MIN, f32::max) - shades.iter().cloned().fold(f32::MAX, f32::min);
        assert!(spread > 8.0, "board shades {shades:?}");
        assert!(matches!(&image.sampler, ImageSampler::Descriptor(d) if d.address_mode_u == ImageAddressMode::Repeat));
    }
}
