//! The game in a window: the app's assembly ([`PlayPlugin`]: physics, rules, rendering, controls,
//! HUD, overlay), and [`run`], which opens the window. With a screenshot asked for it plays a
//! fixed number of frames at a fixed 60 Hz clock (so the picture does not depend on how fast the
//! machine renders), saves a PNG, checks it, and exits.
//!
//! - `flow`: the screens as states (title, free play, the modes, results, paused, replay) and
//!   the keys and menu actions that move between them.
//! - `around_the_world`, `horse`: those two modes in play (HORSE's CPU shooter on its turn).
//! - `turn`: what a mode lets the player do now, and its lines for the HUD.
//! - `coach`: the coach's line on each of the player's shots; `assist`: the aiming assist's
//!   band of clean powers. Both trace their flights on Bevy's async compute pool.
//! - `controls`: the mouse and keys in play: aim, charge and throw, spots, walking.
//! - `hands`: the ball in the shooter's hands before the throw.
//! - `hud`: score, streak, the challenge's clock, announcements, the power meter, the keys.
//! - `menus`: the title and the pause menu with the settings (egui).
//! - `results`: the results screen of each mode.
//! - `replay`: the instant replay of the last shot.
//! - `save`: the best scores and the settings, kept in a file between games.
//! - `sound`: the sounds, synthesized in code and played from the impacts (`audio` feature).
//! - `pad`: the gamepad: stick, trigger and buttons (`gamepad` feature).
//! - `screenshot`: the screenshot mode; `picture_check`: its check of the picture.
//! - `window`: the window's icon, drawn in code, and F11 for fullscreen.

pub mod around_the_world;
pub mod assist;
pub mod coach;
pub mod controls;
pub mod flow;
pub mod hands;
pub mod horse;
pub mod hud;
pub mod menus;
#[cfg(feature = "gamepad")]
pub mod pad;
mod picture_check;
pub mod replay;
pub mod results;
pub mod save;
mod screenshot;
pub mod shooter;
pub mod sound;
pub mod turn;
pub mod window;

use std::fmt;
use std::path::PathBuf;
use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

use crate::game::GamePlugin;
use crate::overlay::{OverlayPlugin, set_overlay_open};
use crate::physics::{BlowUpPolicy, PhysicsPlugin, PhysicsSettings};
use crate::render::SceneRenderPlugin;
use crate::scene::LoadedScene;
use crate::scene::{self, SceneDescription};
use controls::ControlsPlugin;
use flow::FlowPlugin;
use hud::HudPlugin;
use menus::MenusPlugin;
use replay::ReplayPlugin;
use save::SavePlugin;
use screenshot::ScreenshotPlan;
pub use screenshot::{MIN_SCREENSHOT_FRAMES, ScreenshotOptions, ScreenshotState};

/// What to play, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayOptions {
    /// A built-in scene, a file in `assets/scenes`, or a path to a RON file.
    pub scene: String,
    /// Start with the debug overlay open.
    pub overlay: bool,
    /// Take a screenshot and exit.
    pub screenshot: Option<ScreenshotOptions>,
    /// Where the best scores and the settings are kept.
    pub save_file: SaveLocation,
}

/// Where the save file is.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum SaveLocation {
    /// The user's configuration directory ([`save::default_path`]); in the screenshot mode none.
    #[default]
    Default,
    At(PathBuf),
}

/// Why the game did not run, or did not end well.
#[derive(Debug, Clone, PartialEq)]
pub enum PlayError {
    /// No display to open a window on.
    NoDisplay,
    /// A screenshot of fewer than [`MIN_SCREENSHOT_FRAMES`] frames.
    TooFewFrames(u32),
    /// The scene cannot be loaded (the loader's message, which names what is wrong).
    Scene(String),
    /// The app exited with an error code (the screenshot check failed).
    Exited(u8),
}

impl PlayError {
    /// Whether the player's input was at fault (a bad scene or flag), rather than the machine.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, PlayError::TooFewFrames(_) | PlayError::Scene(_))
    }
}

impl fmt::Display for PlayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlayError::NoDisplay => write!(
                f,
                "no display to open a window on ({}). The physics runs headless: try \
                 `swish simulate --scene hoop --shots 10`, or run the game under a virtual display \
                 (xvfb-run)",
                if cfg!(feature = "wayland") {
                    "neither DISPLAY nor WAYLAND_DISPLAY is set"
                } else {
                    "DISPLAY is not set; for a Wayland session without XWayland, build with \
                     `--features wayland`"
                }
            ),
            PlayError::TooFewFrames(frames) => {
                write!(f, "--frames must be at least {MIN_SCREENSHOT_FRAMES}, got {frames}")
            }
            PlayError::Scene(message) => f.write_str(message),
            PlayError::Exited(code) => write!(f, "the game exited with code {code}"),
        }
    }
}

impl std::error::Error for PlayError {}

/// The whole game on top of `DefaultPlugins`: the physics plugin (as in the tests and the CLI),
/// the rules, the rendering, the controls, the HUD and the overlay, in `scene`. A player never
/// sees a blow-up (a step that blows up is rolled back and retried smaller), and what rests
/// sleeps until a ball comes.
pub struct PlayPlugin {
    pub scene: SceneDescription,
    /// The save file (None: nothing is read or written).
    pub save_file: Option<PathBuf>,
}

impl Plugin for PlayPlugin {
    fn build(&self, app: &mut App) {
        let scene = self.scene.clone();
        app.add_plugins((
            PhysicsPlugin,
            GamePlugin,
            SceneRenderPlugin,
            SavePlugin {
                path: self.save_file.clone(),
            },
            FlowPlugin,
            around_the_world::AroundTheWorldPlugin,
            horse::HorsePlugin,
            (assist::AssistPlugin, coach::CoachPlugin),
            ControlsPlugin,
            ReplayPlugin,
            HudPlugin,
            hands::HandsPlugin,
            window::WindowPlugin,
            (MenusPlugin, results::ResultsPlugin),
            OverlayPlugin,
        ))
        .add_plugins(features_plugins)
        .insert_resource(LoadedScene(scene.clone()))
        .add_systems(Startup, move |world: &mut World| {
            scene::spawn(world, &scene);
            // A scene without a basket is looked at from outside, with the orbit camera.
            crate::overlay::orbit::frame_scene(world, &scene);
            let mut settings = world.resource_mut::<PhysicsSettings>();
            settings.on_blow_up = BlowUpPolicy::Recover;
            settings.sleeping = true;
        });
    }
}

/// The coach's and the assist's systems in `Update` (their tracing started, taken once done):
/// the HUD shows their results after them, in the same frame.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BackgroundTraces;

/// Present in the screenshot mode: the flights the coach and the assist trace in the background
/// in play are waited for on the frame that asked for them, so that the picture does not depend
/// on how fast the machine traces.
#[derive(Resource, Debug, Default)]
pub struct WaitForTraces;

/// A background trace's result: once it is done, or at once (waited for) with `wait`.
fn trace_done<T>(task: &mut bevy::tasks::Task<T>, wait: bool) -> Option<T> {
    if wait {
        Some(bevy::tasks::block_on(task))
    } else {
        bevy::tasks::futures::check_ready(task)
    }
}

/// What the cargo features add: the sounds (`audio`), the gamepad (`gamepad`).
fn features_plugins(app: &mut App) {
    #[cfg(feature = "audio")]
    app.add_plugins(sound::SoundPlugin);
    #[cfg(feature = "gamepad")]
    app.add_plugins(pad::PadPlugin);
    #[cfg(not(any(feature = "audio", feature = "gamepad")))]
    let _ = app;
}

/// Whether a machine running `os` has no display the game can open a window on, given its
/// `DISPLAY` (X11) and `WAYLAND_DISPLAY` variables and whether this build has winit's Wayland
/// backend (the `wayland` feature). Only where windows go through X11 or Wayland (Linux and the
/// BSDs) does that depend on the variables; Windows and macOS have no such variables and always
/// have a display to try.
pub fn lacks_a_display(
    os: &str,
    x11_display: Option<&std::ffi::OsStr>,
    wayland_display: Option<&std::ffi::OsStr>,
    with_wayland: bool,
) -> bool {
    let through_x11_or_wayland = matches!(os, "linux" | "freebsd" | "dragonfly" | "netbsd" | "openbsd");
    let set = |variable: Option<&std::ffi::OsStr>| variable.is_some_and(|v| !v.is_empty());
    through_x11_or_wayland && !set(x11_display) && !(with_wayland && set(wayland_display))
}

/// Opens the window and plays; returns when the window closes.
/// The options are checked first, so that a bad flag or scene is reported as such on any machine.
pub fn run(options: &PlayOptions) -> Result<(), PlayError> {
    if let Some(shot) = &options.screenshot
        && shot.frames < MIN_SCREENSHOT_FRAMES
    {
        return Err(PlayError::TooFewFrames(shot.frames));
    }
    let scene = scene::load(&options.scene).map_err(|e| PlayError::Scene(e.to_string()))?;
    if lacks_a_display(
        std::env::consts::OS,
        std::env::var_os("DISPLAY").as_deref(),
        std::env::var_os("WAYLAND_DISPLAY").as_deref(),
        cfg!(feature = "wayland"),
    ) {
        return Err(PlayError::NoDisplay);
    }

    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: "swish: basketball with a simulated net".into(),
            resolution: (1280, 720).into(),
            resizable: true,
            ..default()
        }),
        ..default()
    }))
    .add_plugins(PlayPlugin {
        scene,
        save_file: match (&options.save_file, &options.screenshot) {
            (SaveLocation::At(path), _) => Some(path.clone()),
            // A screenshot leaves the player's file alone.
            (SaveLocation::Default, Some(_)) => None,
            (SaveLocation::Default, None) => save::default_path(),
        },
    });
    if options.overlay {
        app.add_systems(Startup, |world: &mut World| set_overlay_open(world, true));
    }
    if let Some(shot) = &options.screenshot {
        if shot.state != ScreenshotState::Title {
            app.insert_state(flow::GameState::Playing);
        }
        app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / 60.0)))
            .insert_resource(ScreenshotPlan::new(shot))
            .init_resource::<WaitForTraces>()
            // One frame of the replay is the picture: it need not be slow to get there.
            .insert_resource(replay::ReplaySpeed(1.0))
            // After transforms propagate: project exactly what this frame will draw.
            .add_systems(
                PostUpdate,
                screenshot::screenshot_mode.after(TransformSystems::Propagate),
            );
    }
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(code) => Err(PlayError::Exited(code.get())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fails when every system is asked for `DISPLAY` (no Windows or macOS machine has it), and
    /// when `WAYLAND_DISPLAY` is honoured by a build without Wayland or ignored by one with it.
    #[test]
    fn only_an_x11_or_wayland_system_needs_the_display_variables() {
        let (set, empty) = (Some(std::ffi::OsStr::new(":0")), Some(std::ffi::OsStr::new("")));
        let wayland = Some(std::ffi::OsStr::new("wayland-0"));
        for with_wayland in [false, true] {
            for os in ["windows", "macos"] {
                assert!(!lacks_a_display(os, None, None, with_wayland), "{os} needs no variable");
            }
            assert!(lacks_a_display("linux", None, None, with_wayland));
            assert!(lacks_a_display("linux", empty, empty, with_wayland));
            assert!(!lacks_a_display("linux", set, None, with_wayland));
            assert!(lacks_a_display("freebsd", None, None, with_wayland));
        }
        assert!(
            lacks_a_display("linux", None, wayland, false),
            "no Wayland in this build"
        );
        assert!(!lacks_a_display("linux", None, wayland, true), "a Wayland session");
        assert!(!lacks_a_display("netbsd", None, wayland, true));
    }
}
