//! What the overlay's parts share: whether it is open, what it draws, where it was drawn, and
//! whether egui has the pointer.

use bevy::prelude::*;

use crate::physics::SpringKind;

/// Which parts of the model the overlay draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawToggles {
    pub knots: bool,
    pub structural: bool,
    pub shear: bool,
    pub bending: bool,
    pub contacts: bool,
}

impl Default for DrawToggles {
    fn default() -> Self {
        // The net mesh already shows the cords: the model's lines are there to switch on.
        Self {
            knots: false,
            structural: false,
            shear: false,
            bending: false,
            contacts: true,
        }
    }
}

impl DrawToggles {
    pub fn spring_kind(&mut self, kind: SpringKind) -> &mut bool {
        match kind {
            SpringKind::Structural => &mut self.structural,
            SpringKind::Shear => &mut self.shear,
            SpringKind::Bending => &mut self.bending,
        }
    }
}

/// Whether the overlay is open, what it draws, and where it was drawn on screen.
#[derive(Resource, Debug, Clone, Default)]
pub struct OverlayState {
    pub open: bool,
    pub draw: DrawToggles,
    /// The screen rectangles (physical pixels: min x, min y, max x, max y) the overlay's panel
    /// and windows covered in the last frame; the screenshot check looks there.
    pub covered: Vec<[f32; 4]>,
}

/// True while the pointer is over an egui panel or egui is using it (last frame's answer).
#[derive(Resource, Debug, Default)]
pub struct UiHasPointer(pub bool);
