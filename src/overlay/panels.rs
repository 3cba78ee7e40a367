//! The overlay's egui panels: simulation, stats (with the live energy plot and the dt_max
//! readouts), selection, model, and the world inspector. Every change goes through
//! `tuning`, which clamps it, so the panels hold no physics of their own.

use std::ops::RangeInclusive;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_egui::{EguiContext, PrimaryEguiContext, egui};
use bevy_inspector_egui::bevy_inspector;
use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use super::picking::{self, Selection};
use super::state::{OverlayState, UiHasPointer};
use super::stats::{EnergyHistory, PredictedLimits, StepTiming};
use super::{draw, orbit, tuning};
use crate::physics::contacts::StaticObstacle;
use crate::physics::sleep::Island;
use crate::physics::sync::SolverLayout;
use crate::physics::{
    Ball, BlowUpPolicy, Integrator, Particle, PhysicsClock, PhysicsSettings, PhysicsState, Spring, SpringKind,
};

const WARNING: Color32 = Color32::from_rgb(255, 90, 80);
const NOTE: Color32 = Color32::from_rgb(255, 190, 60);
/// Width of the side panel, in egui points.
pub const PANEL_WIDTH: f32 = 340.0;

pub(super) fn overlay_ui(world: &mut World) {
    let Ok(context) = world
        .query_filtered::<&mut EguiContext, With<PrimaryEguiContext>>()
        .single_mut(world)
    else {
        return;
    };
    let mut context = context.clone();
    let ctx = context.get_mut();
    let mut root = egui::Ui::new(
        ctx.clone(),
        "swish overlay".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let panel = egui::Panel::left("swish debug")
        .default_size(PANEL_WIDTH)
        .resizable(true)
        .show_inside(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading("swish debug");
                ui.label("F1 closes, O toggles the orbit camera, click to pick");
                egui::CollapsingHeader::new("Simulation")
                    .default_open(true)
                    .show(ui, |ui| simulation_panel(world, ui));
                egui::CollapsingHeader::new("Stats")
                    .default_open(true)
                    .show(ui, |ui| stats_panel(world, ui));
                egui::CollapsingHeader::new("Selection")
                    .default_open(true)
                    .show(ui, |ui| selection_panel(world, ui));
                egui::CollapsingHeader::new("Model")
                    .default_open(true)
                    .show(ui, |ui| model_panel(world, ui));
            });
        });
    let mut covered = vec![panel.response.rect];
    let inspector = egui::Window::new("Entities")
        // Below the HUD's top line, so the challenge line at the top right stays in sight.
        .default_pos(ctx.viewport_rect().right_top() + egui::vec2(-330.0, 56.0))
        .default_size((320.0, 380.0))
        .show(ctx, |ui| {
            egui::ScrollArea::both().show(ui, |ui| {
                bevy_inspector::ui_for_world(world, ui);
                ui.allocate_space(ui.available_size());
            });
        });
    if let Some(inspector) = inspector {
        covered.push(inspector.response.rect);
    }
    // Keep the HUD's score and help line clear of the panel. (The challenge line at the top
    // right stays where it is: the Entities window opens below it.)
    let margins = crate::view::HudMargins {
        left: panel.response.rect.right(),
        right: 0.0,
    };
    if let Some(mut current) = world.get_resource_mut::<crate::view::HudMargins>()
        && *current != margins
    {
        *current = margins;
    }
    let scale = ctx.pixels_per_point();
    world.resource_mut::<OverlayState>().covered = covered
        .iter()
        .map(|r| [r.min.x * scale, r.min.y * scale, r.max.x * scale, r.max.y * scale])
        .collect();
    world.resource_mut::<UiHasPointer>().0 = ctx.is_pointer_over_egui() || ctx.egui_wants_pointer_input();
}

fn simulation_panel(world: &mut World, ui: &mut egui::Ui) {
    let settings = world.resource::<PhysicsSettings>().clone();
    let mut integrator = settings.integrator;
    egui::ComboBox::from_label("integrator")
        .selected_text(integrator.name())
        .show_ui(ui, |ui| {
            for method in Integrator::ALL {
                ui.selectable_value(&mut integrator, method, method.name());
            }
        });
    if integrator != settings.integrator {
        tuning::set_integrator(world, integrator);
    }
    if settings.integrator == Integrator::Xpbd {
        let mut substeps = settings.xpbd_substeps;
        if ui
            .add(egui::Slider::new(&mut substeps, tuning::SUBSTEPS_RANGE).text("XPBD substeps"))
            .changed()
        {
            tuning::set_xpbd_substeps(world, substeps);
        }
    }
    let dt_ms_range = *tuning::DT_RANGE.start() * 1e3..=*tuning::DT_RANGE.end() * 1e3;
    if let Some(dt_ms) = log_slider(ui, settings.dt * 1e3, dt_ms_range, "dt (ms)") {
        tuning::set_dt(world, dt_ms * 1e-3);
    }
    let scale = world.resource::<Time<Virtual>>().relative_speed_f64();
    if let Some(scale) = log_slider(ui, scale, tuning::TIME_SCALE_RANGE, "time scale") {
        tuning::set_time_scale(world, scale);
    }
    ui.horizontal(|ui| {
        let paused = tuning::is_paused(world);
        if ui.button(if paused { "run" } else { "pause" }).clicked() {
            tuning::set_paused(world, !paused);
        }
        if ui.button("single step").clicked() {
            tuning::single_step(world);
        }
        if ui.button("reset scene").clicked() {
            tuning::reset_scene(world);
        }
    });
    let mut recover = settings.on_blow_up == BlowUpPolicy::Recover;
    if ui
        .checkbox(&mut recover, "recover from blow-ups (roll back, smaller steps)")
        .changed()
    {
        world.resource_mut::<PhysicsSettings>().on_blow_up = if recover {
            BlowUpPolicy::Recover
        } else {
            BlowUpPolicy::Stop
        };
    }
    let mut sleeping = settings.sleeping;
    if ui
        .checkbox(&mut sleeping, "sleeping (what rests skips its work)")
        .changed()
    {
        world.resource_mut::<PhysicsSettings>().sleeping = sleeping;
    }
    let mut air = settings.air.is_some();
    if ui
        .checkbox(&mut air, "air on the balls (drag and Magnus lift)")
        .changed()
    {
        tuning::set_air(world, air);
    }
    if let Some(spin) = world.get_resource::<crate::game::ReleaseSpin>() {
        let mut rev_per_s = spin.rev_per_s;
        if ui
            .add(egui::Slider::new(&mut rev_per_s, crate::game::RELEASE_SPIN_RANGE).text("release backspin (rev/s)"))
            .changed()
        {
            tuning::set_release_spin(world, rev_per_s);
        }
    }
    let mut orbiting = world.resource::<orbit::OrbitCamera>().enabled;
    if ui
        .checkbox(
            &mut orbiting,
            "orbit camera (right drag turns, middle drag moves, wheel zooms)",
        )
        .changed()
    {
        let target = draw::net_centre(world.resource::<PhysicsState>()).map(|c| c.as_vec3());
        orbit::set_orbit(world, orbiting, target);
    }
    let clock = world.resource::<PhysicsClock>().clone();
    ui.label(format!("t = {:.3} s, {} steps", clock.time, clock.steps));
    let solver = world.resource::<PhysicsState>();
    if world.resource::<PhysicsSettings>().sleeping {
        let balls = solver.model.ball_radius.len();
        let sleeping_balls = (0..balls).filter(|&b| solver.sleep.is_asleep(Island::Ball(b))).count();
        let net = if solver.model.particle_count == 0 {
            "no net"
        } else if solver.sleep.is_asleep(Island::Net) {
            "net asleep"
        } else {
            "net awake"
        };
        ui.label(format!(
            "{net}, {sleeping_balls} of {balls} balls asleep, {} wake-ups",
            solver.sleep.wakes
        ));
    }
    if let Some(step) = clock.blown_up_at_step {
        ui.colored_label(WARNING, format!("blew up at step {step}: stopped. Reset, or lower dt"));
    }
    if clock.recoveries > 0 {
        let recent = clock.last_recovery_tick.is_some_and(|t| clock.ticks - t < 64);
        let text = format!("{} steps rolled back and retried smaller", clock.recoveries);
        ui.colored_label(if recent { WARNING } else { NOTE }, text);
    }
}

fn stats_panel(world: &mut World, ui: &mut egui::Ui) {
    let timing = world.resource::<StepTiming>();
    let (step, rate) = (timing.step_seconds.0, timing.sim_rate.0);
    // Bevy's frame-time diagnostics, smoothed.
    let fps = world
        .get_resource::<bevy::diagnostic::DiagnosticsStore>()
        .and_then(|store| store.get(&bevy::diagnostic::FrameTimeDiagnosticsPlugin::FPS))
        .and_then(|fps| fps.smoothed());
    ui.label(format!(
        "{} frames per s   step {}   simulated {} s per s",
        fps.map_or("-".into(), |f| format!("{f:.0}")),
        step.map_or("-".into(), |s| format!("{:.1} us", s * 1e6)),
        rate.map_or("-".into(), |r| format!("{r:.2}")),
    ));
    let solver = world.resource::<PhysicsState>();
    let (knots, balls, springs, cords) = (
        solver.model.particle_count,
        solver.model.ball_radius.len(),
        solver.model.springs.len(),
        solver.model.cords.len(),
    );
    let entities = world.entities().count_spawned();
    ui.label(format!(
        "{knots} knots, {springs} springs ({cords} cords), {balls} balls; {entities} entities"
    ));

    // The energy plot: each term's change since the first sample, so that they share an axis.
    let history = world.resource::<EnergyHistory>();
    if let Some((_, first)) = history.samples.front() {
        let series = |name: &str, term: fn(&crate::physics::Energy) -> f64, color: Color32| {
            let points: PlotPoints = history
                .samples
                .iter()
                .map(|(t, e)| [*t, term(e) - term(first)])
                .collect();
            Line::new(name.to_owned(), points).color(color)
        };
        Plot::new("energy")
            .height(150.0)
            .legend(Legend::default())
            .x_axis_label("t (s)")
            .y_axis_label("E - E(start) (J)")
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(series("kinetic", |e| e.kinetic, Color32::from_rgb(255, 170, 60)));
                plot.line(series("gravity", |e| e.gravity, Color32::from_rgb(120, 170, 255)));
                plot.line(series("spring", |e| e.spring, Color32::from_rgb(110, 230, 120)));
                if history.samples.iter().any(|(_, e)| e.contact != 0.0) {
                    plot.line(series("contact", |e| e.contact, Color32::from_rgb(230, 110, 200)));
                }
                plot.line(series("total", |e| e.total, Color32::WHITE));
            });
    }

    // Each method's predicted dt_max beside the current dt.
    let settings = world.resource::<PhysicsSettings>();
    let limits = world.resource::<PredictedLimits>();
    let solver = world.resource::<PhysicsState>();
    ui.label(format!(
        "dt = {:.4} ms; predicted largest stable dt:",
        settings.dt * 1e3
    ));
    match &limits.prediction {
        None => {
            ui.label("(computing...)");
        }
        Some(prediction) => {
            egui::Grid::new("dt max").striped(true).show(ui, |ui| {
                for method in Integrator::EXPLICIT {
                    let dt_max = prediction.dt_max(method);
                    let beyond = settings.dt > dt_max;
                    let mut name = RichText::new(method.name());
                    if method == settings.integrator {
                        name = name.strong();
                    }
                    ui.label(name);
                    let text = RichText::new(format!("{:.4} ms", dt_max * 1e3));
                    ui.label(if beyond { text.color(WARNING) } else { text });
                    ui.label(if beyond {
                        RichText::new("dt beyond it").color(WARNING)
                    } else {
                        "".into()
                    });
                    ui.end_row();
                }
                for method in [Integrator::ImplicitEuler, Integrator::Xpbd] {
                    ui.label(method.name());
                    ui.label("any dt");
                    ui.end_row();
                }
            });
            if limits.is_stale(solver) {
                ui.label("(model changed: updating...)");
            }
        }
    }
}

fn selection_panel(world: &mut World, ui: &mut egui::Ui) {
    let Some(selected) = world.resource::<Selection>().0 else {
        ui.label("Click a knot, a cord or a ball in the view.");
        return;
    };
    let Ok(entity) = world.get_entity(selected) else {
        world.resource_mut::<Selection>().0 = None;
        return;
    };
    let name = entity
        .get::<Name>()
        .map_or_else(|| format!("{selected}"), |n| n.to_string());
    ui.label(RichText::new(name).strong());
    let layout = world.resource::<SolverLayout>();
    let solver = world.resource::<PhysicsState>();
    let vector = |v: DVec3| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
    if let Some(i) = layout.bodies.iter().position(|e| *e == selected) {
        if let Some(r) = picking::body_readout(solver, i) {
            ui.label(format!("position {} m", vector(r.position)));
            ui.label(format!(
                "velocity {} m/s ({:.3})",
                vector(r.velocity),
                r.velocity.length()
            ));
            ui.label(format!("force {} N ({:.3})", vector(r.force), r.force.length()));
        }
    } else if let Some(s) = layout.springs.iter().position(|e| *e == selected)
        && let Some(r) = picking::spring_readout(solver, s)
    {
        ui.label(format!("length {:.4} m (rest {:.4})", r.length, r.rest_length));
        ui.label(format!("strain {:+.3} %", r.strain * 100.0));
        ui.label(if r.slack {
            "tension 0 N (slack)".to_owned()
        } else {
            format!("tension {:.3} N", r.tension)
        });
    }
    egui::CollapsingHeader::new("components (editable)")
        .id_salt("selected components")
        .show(ui, |ui| bevy_inspector::ui_for_entity(world, selected, ui));
}

/// A number field with its prefix, kept to `range`, dragged in steps of `speed`; true if changed.
fn number(ui: &mut egui::Ui, value: &mut f64, range: RangeInclusive<f64>, speed: f64, prefix: &str) -> bool {
    ui.add(egui::DragValue::new(value).range(range).speed(speed).prefix(prefix))
        .changed()
}

fn model_panel(world: &mut World, ui: &mut egui::Ui) {
    ui.label("springs: ks (N/m), kd (N s/m), medians; edits scale every spring of the kind");
    egui::Grid::new("springs").show(ui, |ui| {
        for kind in SpringKind::ALL {
            let summary = tuning::spring_kind_summary(world, kind);
            if summary.count == 0 {
                continue;
            }
            let (mut ks, mut kd) = (summary.stiffness, summary.damping);
            let (ks_speed, kd_speed) = (ks.max(1.0) * 0.01, kd.max(0.01) * 0.01);
            ui.label(format!("{} ({})", kind.label(), summary.count));
            let ks_changed = number(ui, &mut ks, tuning::STIFFNESS_RANGE, ks_speed, "ks ");
            let kd_changed = number(ui, &mut kd, tuning::DAMPING_RANGE, kd_speed, "kd ");
            if ks_changed || kd_changed {
                tuning::set_spring_kind(world, kind, ks, kd);
            }
            ui.end_row();
        }
    });
    if let Some(mut mass) = tuning::knot_mass(world) {
        let speed = mass * 0.01;
        if number(ui, &mut mass, tuning::KNOT_MASS_RANGE, speed, "knot mass, median (kg) ") {
            tuning::set_knot_mass(world, mass);
        }
    }
    let mut gravity = world.resource::<PhysicsSettings>().gravity;
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label("gravity (m/s^2)");
        for component in [&mut gravity.x, &mut gravity.y, &mut gravity.z] {
            changed |= number(ui, component, tuning::GRAVITY_RANGE, 0.05, "");
        }
    });
    if changed {
        tuning::set_gravity(world, gravity);
    }
    ui.label("contacts: restitution e, friction mu");
    egui::Grid::new("materials").show(ui, |ui| {
        for (pair, mut material) in tuning::contact_pairs(world) {
            ui.label(pair.label());
            let e = number(ui, &mut material.restitution, tuning::RESTITUTION_RANGE, 0.01, "e ");
            let mu = number(ui, &mut material.friction, tuning::FRICTION_RANGE, 0.01, "mu ");
            if e || mu {
                tuning::set_material(world, pair, material);
            }
            ui.end_row();
        }
    });
    ui.label("draw");
    let mut toggles = world.resource::<OverlayState>().draw;
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut toggles.knots, "knots");
        for kind in SpringKind::ALL {
            let [r, g, b, _] = draw::spring_color(kind).to_srgba().to_u8_array();
            let label = RichText::new(kind.label()).color(Color32::from_rgb(r, g, b));
            ui.checkbox(toggles.spring_kind(kind), label);
        }
        ui.checkbox(&mut toggles.contacts, "contacts and normals");
    });
    world.resource_mut::<OverlayState>().draw = toggles;
    let (particles, balls, springs, obstacles) = (
        world.query_filtered::<(), With<Particle>>().iter(world).count(),
        world.query_filtered::<(), With<Ball>>().iter(world).count(),
        world.query_filtered::<(), With<Spring>>().iter(world).count(),
        world.query_filtered::<(), With<StaticObstacle>>().iter(world).count(),
    );
    ui.label(format!(
        "ECS: {particles} particles, {springs} springs, {balls} balls, {obstacles} static shapes"
    ));
}

/// A logarithmic slider over `range`; the new value when the user moved it.
fn log_slider(ui: &mut egui::Ui, mut value: f64, range: std::ops::RangeInclusive<f64>, text: &str) -> Option<f64> {
    ui.add(egui::Slider::new(&mut value, range).logarithmic(true).text(text))
        .changed()
        .then_some(value)
}
