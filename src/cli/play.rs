//! `swish play` (and `swish` alone): the flags, with the game's defaults, turned into
//! `play::PlayOptions`.

use std::path::PathBuf;

use clap::Args;

use super::input::CliError;
use crate::play::{self, PlayOptions, SaveLocation, ScreenshotOptions, ScreenshotState};
use crate::scene;

#[derive(Debug, Args)]
pub struct PlayArgs {
    /// The scene to play in: hoop-fine (default), hoop (its coarse 12 x 8 net), goal-net-balls,
    /// or any scene.
    #[arg(long, default_value = scene::GAME_SCENE)]
    pub scene: String,
    /// Play `--frames` frames, save a PNG here, check it and exit.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Frames to play before the screenshot (at least 30).
    #[arg(long, default_value_t = 240)]
    pub frames: u32,
    /// Throw one scripted free throw and take the picture as it drops into the net.
    #[arg(long)]
    pub auto_shoot: bool,
    /// Which screen the screenshot shows: the title, free play, the pause menu, a frame of the
    /// replay of the scripted throw, Around the World, HORSE (the CPU's throw) or the results of
    /// either.
    #[arg(long, value_enum, default_value_t = ScreenshotState::Playing)]
    pub state: ScreenshotState,
    /// Keep the best scores and the settings in this file (default: swish.ron in the user's
    /// configuration directory; none for a screenshot).
    #[arg(long)]
    pub save_file: Option<PathBuf>,
    /// Start with the debug overlay open (F1 toggles it); the screenshot check then also checks
    /// that the overlay is drawn.
    #[arg(long)]
    pub overlay: bool,
}

impl PlayArgs {
    pub fn options(&self) -> PlayOptions {
        PlayOptions {
            scene: self.scene.clone(),
            overlay: self.overlay,
            screenshot: self.screenshot.as_ref().map(|path| ScreenshotOptions {
                path: path.clone(),
                frames: self.frames,
                auto_shoot: self.auto_shoot || self.state.throws(),
                state: self.state,
            }),
            save_file: self.save_file.clone().map_or(SaveLocation::Default, SaveLocation::At),
        }
    }
}

pub fn run(args: &PlayArgs) -> Result<(), CliError> {
    play::run(&args.options()).map_err(|error| {
        if error.is_bad_input() {
            CliError::Input(error.to_string())
        } else {
            CliError::Runtime(error.to_string())
        }
    })
}
