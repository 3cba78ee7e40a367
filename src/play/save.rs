//! What lasts from one game to the next: the best scores and the player's settings, in a small
//! RON file in the user's configuration directory (found with `directories`: on Linux
//! `~/.config/swish/swish.ron`). A missing file starts from the defaults; an unreadable or corrupt
//! one gives one warning and the defaults, and is kept beside the new one (`swish.ron.bad`) when
//! it is first replaced. Every write goes to a temporary file that is then renamed over the old
//! one, so a crash or a full disk in the middle never loses it; a file that cannot be written
//! gives one warning and the game goes on.

use std::path::{Path, PathBuf};

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use crate::game::Score;
use crate::game::cpu::CpuLevel;

/// How the player likes to play.
#[derive(Resource, Reflect, Serialize, Deserialize, Debug, Clone, PartialEq)]
#[reflect(Resource)]
#[serde(default)]
pub struct PlayerSettings {
    /// Multiplies the mouse's turn per pixel (1: 0.0025 rad a pixel). [`SENSITIVITY_RANGE`].
    pub mouse_sensitivity: f64,
    /// Moving the mouse up looks down.
    pub invert_y: bool,
    /// The shooter's vertical field of view, degrees. [`FIELD_OF_VIEW_RANGE`].
    pub field_of_view_degrees: f64,
    /// The power meter shows the band of powers that make it from here at this aim.
    pub aiming_assist: bool,
    /// Each make in free play is shown again, slowly, from the side.
    pub replay_makes: bool,
    /// The sounds' loudness, 0 to 1 (with the `audio` feature).
    pub volume: f64,
    /// The CPU shooter HORSE is played against.
    pub horse_level: CpuLevel,
}

pub const SENSITIVITY_RANGE: std::ops::RangeInclusive<f64> = 0.1..=5.0;
pub const FIELD_OF_VIEW_RANGE: std::ops::RangeInclusive<f64> = 40.0..=100.0;

impl Default for PlayerSettings {
    fn default() -> Self {
        Self {
            mouse_sensitivity: 1.0,
            invert_y: false,
            // Bevy's own default perspective: 45 degrees.
            field_of_view_degrees: 45.0,
            aiming_assist: true,
            replay_makes: true,
            volume: 0.8,
            horse_level: CpuLevel::default(),
        }
    }
}

impl PlayerSettings {
    /// The settings with every number brought into its range; a line for each one that was not.
    pub fn checked(mut self) -> (Self, Vec<String>) {
        let mut problems = Vec::new();
        let defaults = Self::default();
        let mut clamp = |name: &str, value: &mut f64, range: std::ops::RangeInclusive<f64>, default: f64| {
            let fixed = if value.is_finite() {
                value.clamp(*range.start(), *range.end())
            } else {
                default
            };
            if fixed != *value {
                problems.push(format!(
                    "{name} {value} is outside {}..={}: using {fixed}",
                    range.start(),
                    range.end()
                ));
                *value = fixed;
            }
        };
        clamp(
            "mouse_sensitivity",
            &mut self.mouse_sensitivity,
            SENSITIVITY_RANGE,
            defaults.mouse_sensitivity,
        );
        clamp(
            "field_of_view_degrees",
            &mut self.field_of_view_degrees,
            FIELD_OF_VIEW_RANGE,
            defaults.field_of_view_degrees,
        );
        clamp("volume", &mut self.volume, 0.0..=1.0, defaults.volume);
        (self, problems)
    }
}

/// The best scores, per mode.
#[derive(Resource, Reflect, Serialize, Deserialize, Debug, Clone, Default, PartialEq)]
#[reflect(Resource)]
#[serde(default)]
pub struct BestScores {
    /// The most points in a 60-second challenge.
    pub challenge_points: u32,
    /// The longest run of makes in free play.
    pub free_play_streak: u32,
    /// The fastest Around the World, s (none until one is finished).
    pub around_the_world_seconds: Option<f64>,
}

impl BestScores {
    /// The bests with a time that cannot be one (not a positive number) dropped; a line for it.
    pub fn checked(mut self) -> (Self, Vec<String>) {
        let mut problems = Vec::new();
        if let Some(seconds) = self.around_the_world_seconds
            && !(seconds.is_finite() && seconds > 0.0)
        {
            problems.push(format!(
                "around_the_world_seconds {seconds} is not a time: the best is forgotten"
            ));
            self.around_the_world_seconds = None;
        }
        (self, problems)
    }
}

/// The file's contents.
#[derive(Serialize, Deserialize, Debug, Clone, Default, PartialEq)]
#[serde(default)]
pub struct SaveData {
    pub settings: PlayerSettings,
    pub best: BestScores,
}

/// Where the save file is, and whether it is due to be written.
#[derive(Resource, Debug, Default)]
pub struct SaveFile {
    /// None: nothing is read or written (the screenshot mode, the tests).
    pub path: Option<PathBuf>,
    /// The file there was corrupt: keep it aside before the first write replaces it.
    keep_aside: bool,
    /// Seconds since the settings or the best scores last changed, while unwritten.
    dirty_for: Option<f64>,
    /// A write failed: said once, not every time.
    warned: bool,
    /// How many times a failed write has been said.
    warnings: u32,
}

impl SaveFile {
    /// How many times a failed write has been said (once until a write succeeds again).
    pub fn warnings(&self) -> u32 {
        self.warnings
    }
}

/// The default place of the save file, when the system has a home directory.
pub fn default_path() -> Option<PathBuf> {
    directories::ProjectDirs::from("", "", "swish").map(|dirs| dirs.config_dir().join("swish.ron"))
}

/// How reading the save file went.
#[derive(Debug, Clone, PartialEq)]
pub enum Loaded {
    /// Read and sound (numbers out of range are brought in, with a line each).
    Read { fixed: Vec<String> },
    /// No file yet: the defaults.
    Missing,
    /// Unreadable or corrupt: the defaults, and why.
    Unusable(String),
}

/// Reads the save file at `path`. Never fails: the defaults stand in for what cannot be read.
pub fn load(path: &Path) -> (SaveData, Loaded) {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return (SaveData::default(), Loaded::Missing),
        Err(e) => return (SaveData::default(), Loaded::Unusable(format!("cannot read it: {e}"))),
    };
    match ron::from_str::<SaveData>(&text) {
        Ok(mut data) => {
            let (settings, mut fixed) = data.settings.checked();
            let (best, best_fixed) = data.best.checked();
            (data.settings, data.best) = (settings, best);
            fixed.extend(best_fixed);
            (data, Loaded::Read { fixed })
        }
        Err(e) => (
            SaveData::default(),
            Loaded::Unusable(format!("it is not a swish save file: {e}")),
        ),
    }
}

/// Writes `data` to `path`: to a temporary file beside it first, then renamed over it, so that
/// the old file stays whole until the new one is.
pub fn store(path: &Path, data: &SaveData) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let text = ron::ser::to_string_pretty(data, ron::ser::PrettyConfig::default()).map_err(std::io::Error::other)?;
    let temporary = with_suffix(path, ".tmp");
    {
        use std::io::Write;
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(text.as_bytes())?;
        file.sync_all()?;
    }
    std::fs::rename(&temporary, path)
}

/// `path` with `suffix` added to its file name.
pub fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

/// Seconds after the last change before it is written (a slider being dragged writes once).
const WRITE_AFTER: f64 = 0.5;

/// Loads the save file at `path` (None: nothing is saved) into the [`PlayerSettings`] and
/// [`BestScores`] resources, and writes them back when they change.
pub struct SavePlugin {
    pub path: Option<PathBuf>,
}

impl Plugin for SavePlugin {
    fn build(&self, app: &mut App) {
        let (data, keep_aside) = match &self.path {
            None => (SaveData::default(), false),
            Some(path) => {
                let (data, loaded) = load(path);
                match loaded {
                    Loaded::Read { fixed } => {
                        for problem in fixed {
                            warn!("{}: {problem}", path.display());
                        }
                        (data, false)
                    }
                    Loaded::Missing => {
                        info!("no saved scores yet ({}): the defaults", path.display());
                        (data, false)
                    }
                    Loaded::Unusable(why) => {
                        warn!(
                            "{}: {why}; playing with the defaults (the file is kept as {})",
                            path.display(),
                            with_suffix(path, ".bad").display()
                        );
                        (data, true)
                    }
                }
            }
        };
        app.register_type::<PlayerSettings>()
            .register_type::<BestScores>()
            .insert_resource(data.settings)
            .insert_resource(data.best)
            .insert_resource(SaveFile {
                path: self.path.clone(),
                keep_aside,
                ..default()
            })
            .add_systems(Update, (keep_best_streak, write_when_due).chain())
            .add_systems(Last, write_on_exit);
    }
}

fn keep_best_streak(score: Res<Score>, mut best: ResMut<BestScores>) {
    if score.streak > best.free_play_streak {
        best.free_play_streak = score.streak;
    }
}

fn write_when_due(time: Res<Time>, settings: Res<PlayerSettings>, best: Res<BestScores>, mut file: ResMut<SaveFile>) {
    let changed = (settings.is_changed() && !settings.is_added()) || (best.is_changed() && !best.is_added());
    if changed {
        file.dirty_for = Some(0.0);
    } else if let Some(seconds) = &mut file.dirty_for {
        *seconds += time.delta_secs_f64();
    }
    if file.dirty_for.is_some_and(|s| s >= WRITE_AFTER) {
        write_now(&mut file, &settings, &best);
    }
}

fn write_on_exit(
    exits: MessageReader<AppExit>,
    settings: Res<PlayerSettings>,
    best: Res<BestScores>,
    mut file: ResMut<SaveFile>,
) {
    if !exits.is_empty() && file.dirty_for.is_some() {
        write_now(&mut file, &settings, &best);
    }
}

/// Writes the file now (keeping a corrupt one aside first); a failure is said once.
pub fn write_now(file: &mut SaveFile, settings: &PlayerSettings, best: &BestScores) {
    file.dirty_for = None;
    let Some(path) = file.path.clone() else {
        return;
    };
    if file.keep_aside {
        file.keep_aside = false;
        if let Err(e) = std::fs::rename(&path, with_suffix(&path, ".bad")) {
            warn!("cannot keep the unusable {} aside: {e}", path.display());
        }
    }
    let data = SaveData {
        settings: settings.clone(),
        best: best.clone(),
    };
    match store(&path, &data) {
        Ok(()) => file.warned = false,
        Err(e) if !file.warned => {
            file.warned = true;
            file.warnings += 1;
            warn!(
                "cannot save the scores and settings to {}: {e} (the game goes on)",
                path.display()
            );
        }
        Err(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_out_of_range_are_brought_in_and_named() {
        let (settings, problems) = PlayerSettings {
            mouse_sensitivity: -3.0,
            field_of_view_degrees: f64::NAN,
            volume: 0.5,
            ..default()
        }
        .checked();
        assert_eq!(settings.mouse_sensitivity, *SENSITIVITY_RANGE.start());
        assert_eq!(
            settings.field_of_view_degrees,
            PlayerSettings::default().field_of_view_degrees
        );
        assert_eq!(settings.volume, 0.5);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].contains("mouse_sensitivity") && problems[1].contains("field_of_view_degrees"));
    }
}
