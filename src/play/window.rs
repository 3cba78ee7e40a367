//! The window itself: its icon, a basketball drawn in code and handed to winit once the window
//! exists; F11 between windowed and borderless fullscreen. (Its title, size and resizing are
//! set where the window is made, in `play::run`.)

use bevy::ecs::system::NonSendMarker;
use bevy::prelude::*;
use bevy::window::{MonitorSelection, PrimaryWindow, WindowMode};
use bevy::winit::WINIT_WINDOWS;

pub const KEY_FULLSCREEN: KeyCode = KeyCode::F11;
/// The icon's side, px.
pub const ICON_SIZE: u32 = 64;

pub struct WindowPlugin;

impl Plugin for WindowPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(Update, (set_icon_once, toggle_fullscreen));
    }
}

/// The icon's pixels, RGBA row by row: an orange ball with dark seams (a horizontal one, a
/// vertical one and two curved ones), transparent around it.
pub fn icon_pixels(size: u32) -> Vec<u8> {
    let mut rgba = Vec::with_capacity((size * size * 4) as usize);
    let r = size as f32 / 2.0 - 1.0;
    for y in 0..size {
        for x in 0..size {
            let (dx, dy) = (x as f32 + 0.5 - size as f32 / 2.0, y as f32 + 0.5 - size as f32 / 2.0);
            let d = dx.hypot(dy);
            let seam_width = size as f32 / 28.0;
            let curve = (dx.abs() - r * 0.95).hypot(dy) - r * 0.62;
            let seam = dx.abs() < seam_width || dy.abs() < seam_width || curve.abs() < seam_width;
            let pixel = if d > r + 0.5 {
                [0, 0, 0, 0]
            } else if seam || d > r - seam_width {
                [40, 20, 10, 255]
            } else {
                // A little lighter towards the top left.
                let light = 1.0 - 0.25 * ((dx + dy) / (2.0 * r) + 0.5);
                [(235.0 * light) as u8, (110.0 * light) as u8, (35.0 * light) as u8, 255]
            };
            rgba.extend_from_slice(&pixel);
        }
    }
    rgba
}

/// Hands the icon to the window the first frame it exists (the window manager shows it).
fn set_icon_once(
    window: Option<Single<Entity, With<PrimaryWindow>>>,
    mut done: Local<bool>,
    _main_thread: NonSendMarker,
) {
    let Some(window) = window else {
        return;
    };
    if *done {
        return;
    }
    WINIT_WINDOWS.with_borrow(|windows| {
        if let Some(winit_window) = windows.get_window(*window)
            && let Ok(icon) = winit::window::Icon::from_rgba(icon_pixels(ICON_SIZE), ICON_SIZE, ICON_SIZE)
        {
            winit_window.set_window_icon(Some(icon));
            *done = true;
        }
    });
}

fn toggle_fullscreen(keys: Res<ButtonInput<KeyCode>>, mut window: Single<&mut Window, With<PrimaryWindow>>) {
    if keys.just_pressed(KEY_FULLSCREEN) {
        window.mode = match window.mode {
            WindowMode::Windowed => WindowMode::BorderlessFullscreen(MonitorSelection::Current),
            _ => WindowMode::Windowed,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_icon_is_a_ball_on_a_clear_ground() {
        let pixels = icon_pixels(ICON_SIZE);
        assert_eq!(pixels.len(), (ICON_SIZE * ICON_SIZE * 4) as usize);
        let at = |x: u32, y: u32| &pixels[((y * ICON_SIZE + x) * 4) as usize..][..4];
        assert_eq!(at(0, 0)[3], 0, "the corner is clear");
        let orange = at(ICON_SIZE / 4 + 4, ICON_SIZE / 4 + 2);
        assert!(orange[0] > 150 && orange[2] < 60 && orange[3] == 255, "{orange:?}");
        assert!(at(ICON_SIZE / 2, ICON_SIZE / 4)[0] < 60, "a seam down the middle");
    }
}
