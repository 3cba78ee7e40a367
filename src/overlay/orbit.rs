//! The free orbit camera: drag with the right mouse button to turn around a target, scroll to
//! move in and out, drag with the middle button to move the target. Switching it off hands the
//! camera back to the shooter's view.

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::prelude::*;

use crate::view::{ControlsFocus, ShooterCamera};

/// Radians of turn per pixel dragged.
const TURN_PER_PIXEL: f32 = 0.005;
/// The distance changes by this factor per scroll line.
const ZOOM_PER_LINE: f32 = 0.9;
pub const DISTANCE_RANGE: (f32, f32) = (0.5, 60.0);

/// Where the orbit camera is: around `target`, `distance` away, at `yaw` about the vertical and
/// `pitch` above the horizontal.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Resource)]
pub struct OrbitCamera {
    pub enabled: bool,
    pub target: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            enabled: false,
            target: Vec3::new(0.0, 2.8, 1.2),
            yaw: 0.7,
            pitch: 0.25,
            distance: 5.0,
        }
    }
}

impl OrbitCamera {
    /// The camera's transform: on the sphere around the target, looking at it.
    pub fn transform(&self) -> Transform {
        let direction = Vec3::new(
            self.pitch.cos() * self.yaw.sin(),
            self.pitch.sin(),
            self.pitch.cos() * self.yaw.cos(),
        );
        Transform::from_translation(self.target + direction * self.distance).looking_at(self.target, Vec3::Y)
    }

    /// Turns by a mouse drag of `delta` pixels; the pitch stays short of straight up or down.
    pub fn turn(&mut self, delta: Vec2) {
        self.yaw -= delta.x * TURN_PER_PIXEL;
        self.pitch = (self.pitch + delta.y * TURN_PER_PIXEL).clamp(-1.5, 1.5);
    }

    /// Moves in (positive `lines`) or out.
    pub fn zoom(&mut self, lines: f32) {
        self.distance = (self.distance * ZOOM_PER_LINE.powf(lines)).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
    }

    /// Moves the target in the camera's plane by a drag of `delta` pixels.
    pub fn pan(&mut self, delta: Vec2) {
        let transform = self.transform();
        let scale = self.distance * 0.0015;
        self.target += (transform.left() * delta.x + transform.up() * delta.y) * scale;
    }
}

/// Switches the orbit camera on or off; on, it starts looking at `target`.
pub fn set_orbit(world: &mut World, enabled: bool, target: Option<Vec3>) {
    let mut orbit = world.resource_mut::<OrbitCamera>();
    orbit.enabled = enabled;
    if let (true, Some(target)) = (enabled, target) {
        orbit.target = target;
    }
    world.resource_mut::<ControlsFocus>().camera_free = enabled;
}

/// Points the orbit camera at a scene with no basket (the goal net, a sheet): at the middle of
/// its particles, far enough back to see them all.
pub fn frame_scene(world: &mut World, scene: &crate::scene::SceneDescription) {
    let has_rim = scene
        .obstacles
        .iter()
        .any(|o| o.obstacle.part == crate::physics::contacts::SurfacePart::Rim);
    if has_rim || scene.particles.is_empty() {
        return;
    }
    let (mut low, mut high) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in &scene.particles {
        low = low.min(p.position.as_vec3());
        high = high.max(p.position.as_vec3());
    }
    set_orbit(world, true, Some((low + high) * 0.5));
    let mut orbit = world.resource_mut::<OrbitCamera>();
    orbit.distance = ((high - low).length() * 1.1).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
}

pub(super) fn drive_orbit_camera(
    mut orbit: ResMut<OrbitCamera>,
    mouse: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    ui_has_pointer: Res<super::state::UiHasPointer>,
    mut cameras: Query<&mut Transform, With<ShooterCamera>>,
) {
    if !orbit.enabled {
        return;
    }
    if !ui_has_pointer.0 {
        if mouse.pressed(MouseButton::Right) {
            orbit.turn(motion.delta);
        }
        if mouse.pressed(MouseButton::Middle) {
            orbit.pan(motion.delta);
        }
        let lines = match scroll.unit {
            MouseScrollUnit::Line => scroll.delta.y,
            MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
        };
        if lines != 0.0 {
            orbit.zoom(lines);
        }
    }
    for mut transform in &mut cameras {
        *transform = orbit.transform();
    }
}
