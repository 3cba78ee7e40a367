//! What the game's window shares with a tool drawn over it (the debug overlay): who the mouse
//! and the keyboard answer to, the game's camera, and the window's edges the tool covers. The
//! game and the tool both read and write these; neither imports the other for them.

use bevy::prelude::*;

/// Who the mouse and the camera answer to. A tool drawn over the game (the debug overlay) takes
/// them while it is open; the game never needs to know what that tool is.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[reflect(Resource)]
pub struct ControlsFocus {
    /// A click goes to the UI (picking, sliders): it does not grab the mouse to aim or throw.
    pub pointer_to_ui: bool,
    /// Something else moves the camera (the orbit camera): it does not follow the shooter.
    pub camera_free: bool,
    /// A UI field has the keyboard (typing a number into the overlay): keys go to it, and move,
    /// throw, toggle and quit nothing.
    pub keyboard_to_ui: bool,
    /// The pointer is over a panel or a menu (egui wants it): a click there is the UI's.
    pub pointer_over_ui: bool,
}

/// Marks the shooter's camera.
#[derive(Component, Debug, Default)]
pub struct ShooterCamera;

/// How much of the window's left and right edges something drawn over the game covers (the
/// debug overlay's panels), in logical pixels: the HUD's corner texts move inwards by that much.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Default)]
pub struct HudMargins {
    pub left: f32,
    pub right: f32,
}
