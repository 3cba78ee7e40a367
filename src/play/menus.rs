//! The screens drawn over the game with egui: the title (over the demo ball and its camera) with
//! every mode and HORSE's CPU level, the pause menu with the settings, the shot chart, the
//! replay's banner (the results are `results`'). Their buttons send the same
//! [`MenuAction`]s as the keys; the settings edit [`PlayerSettings`], which `save` writes.
//! While egui wants the keyboard or the pointer, the game's keys and clicks are ignored
//! ([`ControlsFocus`], kept from bevy_egui's answer each frame).

use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use egui::{Align2, Color32, RichText};

use super::flow::{GameState, MenuAction, Mode, ShotLog};
use super::save::{BestScores, FIELD_OF_VIEW_RANGE, PlayerSettings, SENSITIVITY_RANGE};
use crate::game::Basket;
use crate::game::cpu::CpuLevel;
use crate::view::{ControlsFocus, ShooterCamera};

pub(super) const GOLD: Color32 = Color32::from_rgb(255, 200, 60);
const TITLE_ORANGE: Color32 = Color32::from_rgb(255, 140, 40);
const PANEL: Color32 = Color32::from_rgba_premultiplied(10, 12, 20, 215);

/// Where the screens were drawn in the last frame, in physical pixels (min x, min y, max x,
/// max y): the screenshot check looks there.
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct DrawnScreens {
    /// The title's name.
    pub title_word: Option<[f32; 4]>,
    /// The panel of the menu shown (the title's, the pause menu, the results).
    pub panel: Option<[f32; 4]>,
    /// The replay's banner.
    pub banner: Option<[f32; 4]>,
}

pub(super) fn physical(rect: egui::Rect, scale: f32) -> [f32; 4] {
    [
        rect.min.x * scale,
        rect.min.y * scale,
        rect.max.x * scale,
        rect.max.y * scale,
    ]
}

/// The title's and the pause menu's screens, the shot chart and the replay's banner.
pub struct MenusPlugin;

impl Plugin for MenusPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<EguiPlugin>() {
            app.add_plugins(EguiPlugin::default());
        }
        app.init_resource::<DrawnScreens>()
            .init_resource::<ShotChartShown>()
            .add_systems(PreUpdate, follow_egui_focus)
            .add_systems(OnExit(GameState::Title), forget_drawn)
            .add_systems(OnExit(GameState::Paused), forget_drawn)
            .add_systems(OnExit(GameState::Results), forget_drawn)
            .add_systems(OnExit(GameState::Replay), forget_drawn)
            .add_systems(Update, title_camera.run_if(in_state(GameState::Title)))
            .add_systems(Update, toggle_shot_chart.run_if(in_state(GameState::Playing)))
            .add_systems(
                EguiPrimaryContextPass,
                (
                    title_screen.run_if(in_state(GameState::Title)),
                    pause_menu.run_if(in_state(GameState::Paused)),
                    replay_banner.run_if(in_state(GameState::Replay)),
                    shot_chart_panel
                        .run_if(in_state(GameState::Playing).and_then(|shown: Res<ShotChartShown>| shown.0)),
                ),
            );
    }
}

/// The key that shows and hides the shot chart in free play.
pub const KEY_SHOT_CHART: KeyCode = KeyCode::KeyC;

/// Whether free play shows its shot chart.
#[derive(Resource, Debug, Default)]
pub struct ShotChartShown(pub bool);

fn toggle_shot_chart(keys: Res<ButtonInput<KeyCode>>, focus: Res<ControlsFocus>, mut shown: ResMut<ShotChartShown>) {
    if keys.just_pressed(KEY_SHOT_CHART) && !focus.keyboard_to_ui {
        shown.0 = !shown.0;
    }
}

/// Free play's shot chart, at the left.
fn shot_chart_panel(mut contexts: EguiContexts, log: Res<ShotLog>) -> Result {
    let ctx = contexts.ctx_mut()?;
    egui::Area::new(egui::Id::new("swish shot chart"))
        .anchor(Align2::LEFT_CENTER, [20.0, 0.0])
        .show(ctx, |ui| {
            panel_frame().show(ui, |ui| {
                ui.label(RichText::new("shot chart  (C: hide)").size(18.0).color(GOLD));
                paint_shot_chart(ui, &log.0, egui::vec2(330.0, 240.0));
            });
        });
    Ok(())
}

/// The court from above (its markings, the rim, the board) and each of `shots` at its spot: a
/// green dot made, a red cross missed, with the made and attempted counts under it.
pub fn paint_shot_chart(ui: &mut egui::Ui, shots: &[crate::lab::shot_chart::ChartedShot], size: egui::Vec2) {
    use crate::game::spots::HALF_COURT_WIDTH;
    use crate::scene::builtin::court;
    let (response, painter) = ui.allocate_painter(size, egui::Sense::hover());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, Color32::from_rgb(70, 52, 36));
    // x across the court, z out from the board: the half court's first 9.5 m.
    let (near, far) = (-1.5, 9.5);
    let scale = (rect.width() / (2.0 * HALF_COURT_WIDTH) as f32).min(rect.height() / (far - near) as f32);
    let at = |x: f64, z: f64| rect.center_top() + egui::vec2(x as f32 * scale, (z - near) as f32 * scale);
    let stroke = egui::Stroke::new(1.5, Color32::from_gray(220));
    for polyline in crate::game::spots::court_markings() {
        let points: Vec<egui::Pos2> = polyline.iter().map(|p| at(p.x, p.y)).collect();
        painter.add(egui::Shape::line(points, stroke));
    }
    let rim = court::rim_center();
    painter.line_segment(
        [at(-court::BOARD_WIDTH / 2.0, 0.0), at(court::BOARD_WIDTH / 2.0, 0.0)],
        egui::Stroke::new(2.5, Color32::WHITE),
    );
    painter.circle_stroke(
        at(rim.x, rim.z),
        court::RIM_INNER_RADIUS as f32 * scale,
        egui::Stroke::new(2.0, TITLE_ORANGE),
    );
    for shot in shots {
        let spot = at(shot.release.x, shot.release.z);
        if shot.made {
            painter.circle_filled(spot, 4.5, Color32::from_rgb(80, 220, 90));
        } else {
            let (d, red) = (4.0, egui::Stroke::new(2.0, Color32::from_rgb(240, 70, 60)));
            painter.line_segment([spot - egui::vec2(d, d), spot + egui::vec2(d, d)], red);
            painter.line_segment([spot - egui::vec2(d, -d), spot + egui::vec2(d, -d)], red);
        }
    }
    let made = shots.iter().filter(|s| s.made).count();
    ui.label(
        RichText::new(format!("{made} made of {}", shots.len()))
            .size(16.0)
            .color(Color32::WHITE),
    );
}

fn forget_drawn(mut drawn: ResMut<DrawnScreens>) {
    *drawn = default();
}

/// The game's keys and clicks yield to egui while it wants them (last frame's answer).
fn follow_egui_focus(wants: Res<EguiWantsInput>, mut focus: ResMut<ControlsFocus>) {
    let keyboard = wants.wants_any_keyboard_input();
    let pointer = wants.wants_any_pointer_input();
    if focus.keyboard_to_ui != keyboard || focus.pointer_over_ui != pointer {
        focus.keyboard_to_ui = keyboard;
        focus.pointer_over_ui = pointer;
    }
}

/// The title's camera: a slow sway in front of the basket, the net in the middle.
fn title_camera(time: Res<Time>, basket: Res<Basket>, mut cameras: Query<&mut Transform, With<ShooterCamera>>) {
    let angle = 0.45 * (0.15 * time.elapsed_secs_wrapped()).sin();
    let rim = basket.center.as_vec3();
    let eye = rim + Vec3::new(4.2 * angle.sin(), -0.6, 4.2 * angle.cos());
    for mut transform in &mut cameras {
        *transform = Transform::from_translation(eye).looking_at(rim - Vec3::new(0.0, 0.45, 0.0), Vec3::Y);
    }
}

pub(super) fn big_button(ui: &mut egui::Ui, label: &str) -> bool {
    ui.add_sized([300.0, 40.0], egui::Button::new(RichText::new(label).size(22.0)))
        .clicked()
}

pub(super) fn panel_frame() -> egui::Frame {
    egui::Frame::new()
        .fill(PANEL)
        .corner_radius(10.0)
        .inner_margin(egui::Margin::same(22))
}

fn title_screen(
    mut contexts: EguiContexts,
    best: Res<BestScores>,
    mut settings: ResMut<PlayerSettings>,
    mut actions: MessageWriter<MenuAction>,
    mut drawn: ResMut<DrawnScreens>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let scale = ctx.pixels_per_point();
    egui::Area::new(egui::Id::new("swish title"))
        .anchor(Align2::CENTER_TOP, [0.0, 40.0])
        .show(ctx, |ui| {
            ui.vertical_centered(|ui| {
                let word = ui.label(RichText::new("swish").size(110.0).strong().color(TITLE_ORANGE));
                drawn.title_word = Some(physical(word.rect, scale));
                ui.label(
                    RichText::new("basketball with a net that is a real mass-spring simulation")
                        .size(20.0)
                        .color(Color32::WHITE),
                );
            });
        });
    // At the left, as the pause menu and the results are: the net in the middle stays in view.
    let menu = egui::Area::new(egui::Id::new("swish title menu"))
        .anchor(Align2::LEFT_CENTER, [60.0, 90.0])
        .show(ctx, |ui| {
            panel_frame().show(ui, |ui| {
                ui.vertical_centered(|ui| {
                    ui.label(RichText::new("click or press Space to play").size(26.0).color(GOLD));
                    ui.add_space(10.0);
                    for (label, mode) in [
                        ("Free play  (Space)", Mode::FreePlay),
                        ("60-second challenge  (G)", Mode::Challenge),
                        ("Around the World  (O)", Mode::AroundTheWorld),
                        ("HORSE against the CPU  (H)", Mode::Horse),
                    ] {
                        if big_button(ui, label) {
                            actions.write(MenuAction::Start(mode));
                        }
                    }
                    horse_level_choice(ui, &mut settings);
                    if big_button(ui, "Quit  (Esc)") {
                        actions.write(MenuAction::Quit);
                    }
                    ui.add_space(10.0);
                    let around = best
                        .around_the_world_seconds
                        .map_or("-".to_owned(), crate::game::around_the_world::clock_label);
                    ui.label(
                        RichText::new(format!(
                            "best challenge: {} points\nbest streak: {}\nbest Around the World: {around}",
                            best.challenge_points, best.free_play_streak
                        ))
                        .size(18.0)
                        .color(Color32::WHITE),
                    );
                    ui.add_space(6.0);
                    ui.label(
                        RichText::new(
                            "mouse: aim    1-5: spots    WASD: walk\n\
                             hold the button or Space: charge, let go: throw\n\
                             T: trajectory    Z/X: backspin    V: replay\n\
                             C: shot chart    Esc or P: pause    F1: debug overlay",
                        )
                        .size(14.0)
                        .color(Color32::from_gray(210)),
                    );
                });
            });
        });
    drawn.panel = Some(physical(menu.response.rect, scale));
    Ok(())
}

/// The CPU shooter HORSE is played against: one button a level, named by its free throws.
fn horse_level_choice(ui: &mut egui::Ui, settings: &mut PlayerSettings) {
    ui.horizontal(|ui| {
        ui.label(RichText::new("CPU:").size(16.0).color(Color32::WHITE));
        for level in CpuLevel::ALL {
            let label = format!("{} ({:.0}% FT)", level.title(), level.free_throw_percent());
            let chosen = settings.horse_level == level;
            if ui.selectable_label(chosen, RichText::new(label).size(16.0)).clicked() && !chosen {
                settings.horse_level = level;
            }
        }
    });
}

fn pause_menu(
    mut contexts: EguiContexts,
    mut settings: ResMut<PlayerSettings>,
    mut actions: MessageWriter<MenuAction>,
    mut show_settings: Local<bool>,
    mut drawn: ResMut<DrawnScreens>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let mut edited = settings.clone();
    // At the left: the frozen shot stays in sight.
    let menu = egui::Area::new(egui::Id::new("swish pause"))
        .anchor(Align2::LEFT_CENTER, [60.0, 0.0])
        .show(ctx, |ui| {
            panel_frame().show(ui, |ui| {
                ui.vertical_centered(|ui| {
                    ui.label(RichText::new("Paused").size(48.0).strong().color(GOLD));
                    ui.add_space(8.0);
                    if big_button(ui, "Resume  (Esc)") {
                        actions.write(MenuAction::Resume);
                    }
                    if big_button(ui, "Restart  (R)") {
                        actions.write(MenuAction::Restart);
                    }
                    if big_button(ui, if *show_settings { "Settings  -" } else { "Settings  +" }) {
                        *show_settings = !*show_settings;
                    }
                    if *show_settings {
                        settings_fields(ui, &mut edited);
                    }
                    if big_button(ui, "Title  (M)") {
                        actions.write(MenuAction::Title);
                    }
                    if big_button(ui, "Quit  (Q)") {
                        actions.write(MenuAction::Quit);
                    }
                });
            });
        });
    drawn.panel = Some(physical(menu.response.rect, ctx.pixels_per_point()));
    settings.set_if_neq(edited);
    Ok(())
}

fn settings_fields(ui: &mut egui::Ui, settings: &mut PlayerSettings) {
    egui::Grid::new("swish settings")
        .num_columns(2)
        .spacing([16.0, 8.0])
        .show(ui, |ui| {
            ui.label("mouse sensitivity");
            ui.add(egui::Slider::new(&mut settings.mouse_sensitivity, SENSITIVITY_RANGE).logarithmic(true));
            ui.end_row();
            ui.label("invert Y");
            ui.checkbox(&mut settings.invert_y, "");
            ui.end_row();
            ui.label("field of view");
            ui.add(egui::Slider::new(&mut settings.field_of_view_degrees, FIELD_OF_VIEW_RANGE).suffix(" deg"));
            ui.end_row();
            ui.label("aiming assist");
            ui.checkbox(&mut settings.aiming_assist, "show the powers that make it");
            ui.end_row();
            ui.label("replay makes");
            ui.checkbox(&mut settings.replay_makes, "in free play");
            ui.end_row();
            // Only a build with sound has a volume to set.
            if cfg!(feature = "audio") {
                ui.label("volume");
                ui.add(egui::Slider::new(&mut settings.volume, 0.0..=1.0));
                ui.end_row();
            }
        });
}

fn replay_banner(
    mut contexts: EguiContexts,
    speed: Res<super::replay::ReplaySpeed>,
    (last_call, release): (Res<super::hud::LastCall>, Res<super::replay::LastRelease>),
    mut drawn: ResMut<DrawnScreens>,
) -> Result {
    let numbers = super::hud::replay_label(&last_call, release.0.as_ref().and_then(|r| r.shot()));
    let ctx = contexts.ctx_mut()?;
    let banner = egui::Area::new(egui::Id::new("swish replay"))
        .anchor(Align2::CENTER_TOP, [0.0, 24.0])
        .show(ctx, |ui| {
            panel_frame().show(ui, |ui| {
                ui.label(
                    RichText::new(format!("REPLAY  {}x      any key: skip", speed.0))
                        .size(26.0)
                        .strong()
                        .color(GOLD),
                );
                if !numbers.is_empty() {
                    ui.label(RichText::new(&numbers).size(16.0).color(egui::Color32::WHITE));
                }
            });
        });
    drawn.banner = Some(physical(banner.response.rect, ctx.pixels_per_point()));
    Ok(())
}
