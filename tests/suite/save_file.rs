//! The file that keeps the best scores and the settings (`play::save`): a round trip, a missing,
//! a corrupt, an out-of-range and an unwritable file, and the plugin writing a change once it
//! settles without losing the file it replaces.

use std::path::PathBuf;

use bevy::prelude::*;
use swish::game::GamePlugin;
use swish::headless::minimal_app;
use swish::play::save::{self, BestScores, Loaded, PlayerSettings, SaveData, SavePlugin};

/// A fresh folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swish-save-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn app_saving_to(path: &std::path::Path) -> App {
    let mut app = minimal_app();
    app.add_plugins((
        GamePlugin,
        SavePlugin {
            path: Some(path.to_owned()),
        },
    ));
    app.update();
    app
}

#[test]
fn scores_and_settings_round_trip_through_the_file() {
    let path = folder("round-trip").join("nested").join("swish.ron");
    let data = SaveData {
        settings: PlayerSettings {
            mouse_sensitivity: 1.7,
            invert_y: true,
            field_of_view_degrees: 70.0,
            aiming_assist: false,
            replay_makes: false,
            volume: 0.25,
            horse_level: swish::game::cpu::CpuLevel::AllStar,
        },
        best: BestScores {
            challenge_points: 31,
            free_play_streak: 9,
            around_the_world_seconds: Some(41.3),
        },
    };
    save::store(&path, &data).unwrap();
    assert_eq!(save::load(&path), (data, Loaded::Read { fixed: vec![] }));
    assert!(
        !save::with_suffix(&path, ".tmp").exists(),
        "no temporary file left behind"
    );
}

#[test]
fn a_missing_file_gives_the_defaults_and_a_bad_number_is_brought_in_by_name() {
    let dir = folder("missing");
    assert_eq!(
        save::load(&dir.join("none.ron")),
        (SaveData::default(), Loaded::Missing)
    );
    let path = dir.join("odd.ron");
    std::fs::write(
        &path,
        "(settings: (mouse_sensitivity: -2.0, invert_y: true), \
         best: (challenge_points: 12, around_the_world_seconds: Some(-3.0)))",
    )
    .unwrap();
    let (data, loaded) = save::load(&path);
    let Loaded::Read { fixed } = loaded else {
        panic!("a readable file with a bad number is read: {loaded:?}");
    };
    assert!(fixed.len() == 2 && fixed[0].contains("mouse_sensitivity"), "{fixed:?}");
    assert!(fixed[1].contains("around_the_world_seconds"), "{fixed:?}");
    assert_eq!(data.best.around_the_world_seconds, None, "a negative time is no best");
    assert_eq!(data.settings.mouse_sensitivity, 0.1);
    assert!(data.settings.invert_y, "the rest of the file stands");
    assert_eq!(data.best.challenge_points, 12);
    assert_eq!(
        data.settings.field_of_view_degrees,
        PlayerSettings::default().field_of_view_degrees,
        "missing fields are the defaults"
    );
}

/// Fails when a corrupt file crashes the game, or is overwritten without being kept.
#[test]
fn a_corrupt_file_gives_the_defaults_and_is_kept_aside_when_replaced() {
    let path = folder("corrupt").join("swish.ron");
    std::fs::write(&path, "this is { not a save file").unwrap();
    let (data, loaded) = save::load(&path);
    assert_eq!(data, SaveData::default());
    assert!(
        matches!(&loaded, Loaded::Unusable(why) if why.contains("not a swish save file")),
        "{loaded:?}"
    );

    let mut app = app_saving_to(&path);
    assert_eq!(*app.world().resource::<PlayerSettings>(), PlayerSettings::default());
    app.world_mut().resource_mut::<BestScores>().challenge_points = 17;
    for _ in 0..10 {
        app.update();
    }
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        "this is { not a save file",
        "not written while the change is fresh"
    );
    for _ in 0..40 {
        app.update();
    }
    assert_eq!(save::load(&path).0.best.challenge_points, 17, "written once it settled");
    assert_eq!(
        std::fs::read_to_string(save::with_suffix(&path, ".bad")).unwrap(),
        "this is { not a save file",
        "the corrupt file is kept"
    );
}

/// Fails when an unwritable place panics the game or loses what the player has.
#[test]
fn an_unwritable_file_leaves_the_game_going() {
    let dir = folder("unwritable");
    std::fs::write(dir.join("a-file"), "").unwrap();
    let path = dir.join("a-file").join("swish.ron"); // a folder that is a file
    let mut app = app_saving_to(&path);
    app.world_mut().resource_mut::<PlayerSettings>().invert_y = true;
    app.world_mut().resource_mut::<BestScores>().challenge_points = 5;
    for _ in 0..50 {
        app.update();
    }
    assert!(app.world().resource::<PlayerSettings>().invert_y);
    assert_eq!(app.world().resource::<BestScores>().challenge_points, 5);
    assert!(!path.exists());
}

/// A longer run of makes in free play is the best streak, saved.
#[test]
fn the_best_streak_follows_the_score_and_is_saved() {
    let path = folder("streak").join("swish.ron");
    let mut app = app_saving_to(&path);
    app.world_mut().resource_mut::<swish::game::Score>().streak = 4;
    for _ in 0..50 {
        app.update();
    }
    assert_eq!(save::load(&path).0.best.free_play_streak, 4);
    app.world_mut().resource_mut::<swish::game::Score>().streak = 0;
    for _ in 0..50 {
        app.update();
    }
    assert_eq!(save::load(&path).0.best.free_play_streak, 4, "a miss keeps the best");
    drop(app);
    let app = app_saving_to(&path);
    assert_eq!(
        app.world().resource::<BestScores>().free_play_streak,
        4,
        "read back at the start"
    );
}

/// A saved volume above 1 plays at full gain, below 0 silent, each named; a sensitivity above the
/// range is brought in to its top.
///
/// Fails with either end of the volume's clamp gone (a `volume: 5.0` would play five times
/// louder).
#[test]
fn a_saved_volume_or_sensitivity_out_of_range_is_brought_in_at_either_end() {
    let dir = folder("volume");
    for (saved, expected) in [(5.0, 1.0), (-0.5, 0.0)] {
        let path = dir.join("loud.ron");
        std::fs::write(&path, format!("(settings: (volume: {saved}, mouse_sensitivity: 50.0))")).unwrap();
        let (data, loaded) = save::load(&path);
        let Loaded::Read { fixed } = loaded else {
            panic!("a readable file: {loaded:?}");
        };
        assert_eq!(data.settings.volume, expected, "volume {saved}");
        assert_eq!(data.settings.mouse_sensitivity, *save::SENSITIVITY_RANGE.end());
        assert!(
            fixed.iter().any(|f| f.contains("volume")) && fixed.iter().any(|f| f.contains("mouse_sensitivity")),
            "{fixed:?}"
        );
    }
}

/// A change not yet written (fresher than the settle time) is written when the game exits.
///
/// Fails with the write on exit gone.
#[test]
fn a_fresh_change_is_written_on_exit() {
    let path = folder("exit").join("swish.ron");
    let mut app = app_saving_to(&path);
    app.world_mut().resource_mut::<BestScores>().challenge_points = 23;
    app.update();
    assert!(!path.exists(), "not written while fresh");
    app.world_mut().write_message(AppExit::Success);
    app.update();
    assert_eq!(save::load(&path).0.best.challenge_points, 23, "written on exit");
}

/// A place that cannot be written is said once, however many writes fail after.
///
/// Fails when every failed write warns again.
#[test]
fn an_unwritable_file_is_said_once_not_every_write() {
    let dir = folder("said-once");
    std::fs::write(dir.join("a-file"), "").unwrap();
    let path = dir.join("a-file").join("swish.ron");
    let mut app = app_saving_to(&path);
    for points in 1..=3 {
        app.world_mut().resource_mut::<BestScores>().challenge_points = points;
        for _ in 0..50 {
            app.update();
        }
    }
    assert_eq!(app.world().resource::<save::SaveFile>().warnings(), 1, "said once");
    assert_eq!(app.world().resource::<BestScores>().challenge_points, 3);
}
