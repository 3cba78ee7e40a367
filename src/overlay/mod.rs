//! The debug overlay: F1 opens an egui panel over the game with the simulation and model
//! controls, live stats and an energy plot, the predicted dt_max of every method, a world
//! inspector, picking in the 3D view, gizmo drawing of the model, and a free orbit camera.
//! It lives in this plugin alone: the physics plugin and the minimal-app tests never load it.
//!
//! | module | what lives there |
//! | --- | --- |
//! | `tuning` | what the panels change, as clamped functions on the `World` |
//! | `picking` | ray against spheres and segments; live readouts of the selection |
//! | `stats` | step time, simulated seconds per second, energy history, dt_max prediction |
//! | `draw` | gizmos: knots, springs by kind, contacts, the selection |
//! | `orbit` | the orbit camera |
//! | `panels` | the egui panels |
//!
//! Order: `Update` toggles the overlay and picks (with last frame's idea of whether egui has the
//! pointer), measures and draws; `EguiPrimaryContextPass` (in `PostUpdate`) draws the panels.
//! The step time is averaged in `FixedUpdate` after `PhysicsSystems::Step`, from the wall time
//! the physics records for each tick's steps.

pub mod draw;
pub mod orbit;
pub mod panels;
pub mod picking;
pub mod state;
pub mod stats;
pub mod tuning;

use bevy::diagnostic::FrameTimeDiagnosticsPlugin;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};

use crate::physics::sync::SolverLayout;
use crate::physics::{PhysicsState, PhysicsSystems};
use crate::view::{ControlsFocus, ShooterCamera};
pub use state::{OverlayState, UiHasPointer};

/// Opens and closes the overlay.
pub const KEY_OVERLAY: KeyCode = KeyCode::F1;
/// Switches between the orbit camera and the shooter's view.
pub const KEY_ORBIT: KeyCode = KeyCode::KeyO;

pub struct OverlayPlugin;

impl Plugin for OverlayPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<EguiPlugin>() {
            app.add_plugins(EguiPlugin::default());
        }
        if !app.is_plugin_added::<FrameTimeDiagnosticsPlugin>() {
            app.add_plugins(FrameTimeDiagnosticsPlugin::default());
        }
        app.add_plugins(bevy_inspector_egui::DefaultInspectorConfigPlugin)
            .register_type::<orbit::OrbitCamera>()
            .init_resource::<OverlayState>()
            .init_resource::<UiHasPointer>()
            .init_resource::<picking::Selection>()
            .init_resource::<stats::StepTiming>()
            .init_resource::<stats::EnergyHistory>()
            .init_resource::<stats::PredictedLimits>()
            .init_resource::<orbit::OrbitCamera>()
            .add_systems(FixedUpdate, stats::average_step_time.after(PhysicsSystems::Step))
            .add_systems(
                Update,
                (
                    (toggle_overlay, pick_on_click).chain(),
                    stats::measure_sim_rate,
                    stats::record_energy.run_if(overlay_open),
                    stats::update_prediction.run_if(overlay_open),
                    orbit::drive_orbit_camera,
                    draw::draw_model.run_if(overlay_open),
                ),
            )
            .add_systems(EguiPrimaryContextPass, panels::overlay_ui.run_if(overlay_open));
    }
}

fn overlay_open(state: Res<OverlayState>) -> bool {
    state.open
}

/// Opens or closes the overlay. While it is open the mouse is the UI's: it picks and drags
/// sliders instead of aiming (Space still throws).
pub fn set_overlay_open(world: &mut World, open: bool) {
    world.resource_mut::<OverlayState>().open = open;
    world.resource_mut::<ControlsFocus>().pointer_to_ui = open;
    if !open {
        world.resource_mut::<ControlsFocus>().keyboard_to_ui = false;
        world.resource_mut::<OverlayState>().covered.clear();
        world.resource_mut::<UiHasPointer>().0 = false;
        if let Some(mut margins) = world.get_resource_mut::<crate::view::HudMargins>() {
            *margins = default();
        }
    }
}

fn toggle_overlay(keys: Res<ButtonInput<KeyCode>>, state: Res<OverlayState>, mut commands: Commands) {
    let open = state.open;
    if keys.just_pressed(KEY_OVERLAY) {
        commands.queue(move |world: &mut World| set_overlay_open(world, !open));
    }
    if keys.just_pressed(KEY_ORBIT) {
        commands.queue(|world: &mut World| {
            let enabled = !world.resource::<orbit::OrbitCamera>().enabled;
            let target = draw::net_centre(world.resource::<PhysicsState>()).map(|c| c.as_vec3());
            orbit::set_orbit(world, enabled, target);
        });
    }
}

/// A left click in the 3D view (not on a panel) selects the nearest knot, cord or ball under
/// the cursor, or clears the selection.
#[allow(clippy::too_many_arguments)] // a Bevy system: each parameter is one query or resource
fn pick_on_click(
    state: Res<OverlayState>,
    mouse: Res<ButtonInput<MouseButton>>,
    ui_has_pointer: Res<UiHasPointer>,
    window: Single<&Window, With<PrimaryWindow>>,
    camera: Single<(&Camera, &GlobalTransform), With<ShooterCamera>>,
    solver: Res<PhysicsState>,
    layout: Res<SolverLayout>,
    mut selection: ResMut<picking::Selection>,
) {
    if !state.open || ui_has_pointer.0 || !mouse.just_pressed(MouseButton::Left) {
        return;
    }
    let Some(cursor) = window.cursor_position() else {
        return;
    };
    let (camera, at) = *camera;
    let Ok(ray) = camera.viewport_to_world(at, cursor) else {
        return;
    };
    let hit = picking::pick(&solver, ray.origin.as_dvec3(), ray.direction.as_dvec3());
    selection.0 = hit.and_then(|h| picking::hit_entity(&layout, h));
}
