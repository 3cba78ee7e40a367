//! HORSE against the CPU shooter in the game (the rules are `game::horse`, the shooter
//! `game::cpu`). The player sets first, from anywhere; a made set puts the other on its spot. On
//! the CPU's turn the camera steps aside to watch it: it stands on its spot (the one to match,
//! or one of the five it picks to set from), waits a moment and throws through the same physics
//! and scoring as the player, its call-outs and all. Space, Enter or a click skips the wait
//! and plays its ball at [`SKIP_SPEED`] times real time. Each called shot stays in sight for
//! [`TURN_CHANGE`] before the next shooter takes the ball. The game's end brings the results.

use bevy::math::DVec3;
use bevy::prelude::*;

use super::flow::{GameState, Mode, ModeStarted};
use super::save::PlayerSettings;
use super::shooter::Shooter;
use super::turn::{ModeLines, PlayerTurn, TURN_CHANGE};
use crate::game::cpu::CpuLevel;
use crate::game::flight::Flight;
use crate::game::horse::{Horse, Phase, Side, Turn};
use crate::game::shooting::ShotRng;
use crate::game::spots::SPOTS;
use crate::game::{Basket, DEFAULT_RELEASE_SPIN, Shot, ShotCalled, Thrower, throw_ball_by};
use crate::physics::PhysicsSettings;
use crate::view::ControlsFocus;

/// Seconds the CPU stands on its spot before it throws.
pub const CPU_WAIT: f64 = 1.5;
/// How much faster than real time a skipped CPU turn plays.
pub const SKIP_SPEED: f64 = 4.0;
/// After the last letter, the results wait this long, s.
pub const RESULTS_AFTER: f64 = 2.0;
/// Where the camera watches the CPU from: this far behind its spot and to its side, m.
const WATCH_BEHIND: f64 = 4.5;
const WATCH_BESIDE: f64 = 2.0;

/// A game of HORSE in the game: the rules, the CPU shooter and where its turn stands.
#[derive(Resource, Debug, Clone)]
pub struct HorseGame {
    pub rules: Horse,
    pub level: CpuLevel,
    rng: ShotRng,
    /// Where the CPU shoots from this turn (a point on the floor), once its turn has begun.
    pub cpu_spot: Option<DVec3>,
    /// Seconds until the CPU throws.
    pub cpu_wait: f64,
    /// The CPU has thrown, and its shot is not called yet.
    pub cpu_threw: bool,
    /// Where the player stood when the CPU's turn took the camera.
    player_feet: Option<DVec3>,
    /// While a CPU turn is skipped: the time's speed to go back to.
    skipped_from: Option<f64>,
    /// Seconds before the next shooter takes the ball (see [`TURN_CHANGE`]).
    pub next_turn_in: f64,
    /// Seconds since the game was won.
    over_for: Option<f64>,
    /// What the last shot did, as the HUD says it.
    last_turn: String,
}

impl HorseGame {
    /// A game against `level` in which `first` sets first, its CPU's scatter drawn from `seed`.
    pub fn new(level: CpuLevel, first: Side, seed: u64) -> Self {
        Self {
            rules: Horse::new(first),
            level,
            rng: ShotRng::new(seed),
            cpu_spot: None,
            cpu_wait: CPU_WAIT,
            cpu_threw: false,
            player_feet: None,
            skipped_from: None,
            next_turn_in: 0.0,
            over_for: None,
            last_turn: String::new(),
        }
    }
}

/// How many games of HORSE have started: each draws its CPU's scatter from the next seed, so a
/// game differs from the last and a run of the app is the same every time.
#[derive(Resource, Debug, Default)]
struct GamesStarted(u64);

pub struct HorsePlugin;

impl Plugin for HorsePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<GamesStarted>()
            .insert_resource(HorseGame::new(CpuLevel::default(), Side::You, 0))
            .add_observer(start)
            .add_systems(
                Update,
                (follow_the_shots, skip_the_cpu, cpu_turn, keep_turn, to_the_results)
                    .chain()
                    .run_if(in_state(GameState::Horse)),
            )
            .add_systems(OnExit(GameState::Horse), play_at_real_speed);
        if app.is_plugin_added::<bevy::pbr::PbrPlugin>() {
            app.add_systems(Startup, spawn_cpu_figure)
                .add_systems(Update, place_cpu_figure);
        }
    }
}

fn start(
    started: On<ModeStarted>,
    settings: Res<PlayerSettings>,
    mut games: ResMut<GamesStarted>,
    mut commands: Commands,
) {
    if started.0 == Mode::Horse {
        games.0 += 1;
        commands.insert_resource(HorseGame::new(settings.horse_level, Side::You, games.0));
    }
}

/// Each called shot of whoever was to shoot goes to the rules; [`TURN_CHANGE`] later the next
/// shooter takes the ball (the player on their spot: the one to match, or where they stood).
fn follow_the_shots(
    time: Res<Time>,
    mut called: MessageReader<ShotCalled>,
    basket: Res<Basket>,
    mut game: ResMut<HorseGame>,
    mut shooter: ResMut<Shooter>,
    mut lines: ResMut<ModeLines>,
) {
    if game.next_turn_in > 0.0 {
        game.next_turn_in -= time.delta_secs_f64();
        if game.next_turn_in <= 0.0 && game.rules.to_shoot() == Some(Side::You) {
            let back_to = game.rules.spot_to_match().or(game.player_feet.take());
            if let Some(feet) = back_to {
                *shooter = shooter.standing_at(feet, basket.center);
            }
        }
    }
    for shot in called.read() {
        let (shooting, from) = match shot.thrower {
            Thrower::Cpu if game.cpu_threw => {
                game.cpu_threw = false;
                (Side::Cpu, game.cpu_spot.take())
            }
            Thrower::Player => (Side::You, Some(on_the_floor(shot.numbers.release))),
            Thrower::Cpu => continue,
        };
        if game.rules.to_shoot() != Some(shooting) {
            continue;
        }
        let from = from.unwrap_or(on_the_floor(shot.numbers.release));
        let Some(turn) = game.rules.shot_called(shot.call.made(), from) else {
            continue;
        };
        game.last_turn = news(&game, turn);
        game.next_turn_in = TURN_CHANGE;
        match game.rules.to_shoot() {
            Some(Side::Cpu) => game.cpu_wait = CPU_WAIT,
            Some(Side::You) => {}
            None => game.over_for = Some(0.0),
        }
    }
    let (status, whose) = status(&game);
    let news = match game.last_turn.as_str() {
        "" => whose.to_owned(),
        last => format!("{last}\n{whose}"),
    };
    lines.set_if_neq(ModeLines { status, news });
}

/// The point on the floor under `point`.
fn on_the_floor(point: DVec3) -> DVec3 {
    DVec3::new(point.x, 0.0, point.z)
}

/// What a turn did, as the HUD says it.
fn news(game: &HorseGame, turn: Turn) -> String {
    let cpu = game.level.title();
    let letter = |side: Side| game.rules.letters(side).chars().last().unwrap_or(' ');
    match (turn, game.rules.setter) {
        (Turn::Set { .. }, Side::You) => format!("made! the {cpu} must match it"),
        (Turn::Set { .. }, Side::Cpu) => "the CPU made it: match it!".into(),
        (Turn::NoSet { next_setter: Side::Cpu }, _) => "missed: the CPU sets".into(),
        (Turn::NoSet { next_setter: Side::You }, _) => "the CPU missed: your shot".into(),
        (Turn::Matched, _) => "matched: no letter".into(),
        (Turn::Letter { to: Side::You }, _) => format!("you take an {}", letter(Side::You)),
        (Turn::Letter { to: Side::Cpu }, _) => format!("the CPU takes an {}", letter(Side::Cpu)),
        (Turn::Won { winner: Side::You }, _) => format!("H-O-R-S-E: you beat the {cpu}!"),
        (Turn::Won { winner: Side::Cpu }, _) => format!("H-O-R-S-E: the {cpu} wins"),
    }
}

/// The letters, and whose shot it is.
fn status(game: &HorseGame) -> (String, &'static str) {
    let letters = |side: Side| match game.rules.letters(side) {
        "" => "-".to_owned(),
        some => some.chars().map(String::from).collect::<Vec<_>>().join("-"),
    };
    let whose = match (game.rules.to_shoot(), game.rules.phase) {
        (Some(Side::You), Phase::Set) => "your shot: set one from anywhere",
        (Some(Side::You), _) => "your shot: match it from here",
        (Some(Side::Cpu), Phase::Set) => "the CPU's shot (Space: skip)",
        (Some(Side::Cpu), _) => "the CPU's shot to match (Space: skip)",
        (None, _) => "game over",
    };
    let letters = format!(
        "HORSE vs {}:  you {}   CPU {}",
        game.level.title(),
        letters(Side::You),
        letters(Side::Cpu)
    );
    (letters, whose)
}

/// On the CPU's turn, Space, Enter or a click: no more waiting, and its ball at [`SKIP_SPEED`].
fn skip_the_cpu(
    keys: Res<ButtonInput<KeyCode>>,
    mouse: Res<ButtonInput<MouseButton>>,
    focus: Res<ControlsFocus>,
    mut time: ResMut<Time<Virtual>>,
    mut game: ResMut<HorseGame>,
) {
    let cpu_turn = game.rules.to_shoot() == Some(Side::Cpu);
    if !cpu_turn {
        if let Some(speed) = game.skipped_from.take() {
            time.set_relative_speed_f64(speed);
        }
        return;
    }
    let asked = !focus.keyboard_to_ui && keys.any_just_pressed([KeyCode::Space, KeyCode::Enter])
        || !focus.pointer_over_ui && mouse.just_pressed(MouseButton::Left);
    if asked && game.skipped_from.is_none() {
        game.skipped_from = Some(time.relative_speed_f64());
        time.set_relative_speed_f64(SKIP_SPEED);
        game.cpu_wait = game.cpu_wait.min(0.0);
        game.next_turn_in = game.next_turn_in.min(0.0);
    }
}

fn play_at_real_speed(mut time: ResMut<Time<Virtual>>, mut game: ResMut<HorseGame>) {
    if let Some(speed) = game.skipped_from.take() {
        time.set_relative_speed_f64(speed);
    }
}

/// The CPU's turn: it takes its spot (the camera steps aside to watch), waits, and throws;
/// a ball of its that is gone uncalled (cleared off the court) it throws again. Its ball is
/// known by its thrower, not its entity: a replay spawns the balls of the present again.
fn cpu_turn(
    time: Res<Time>,
    basket: Res<Basket>,
    settings: Res<PhysicsSettings>,
    shots: Query<&Shot>,
    mut game: ResMut<HorseGame>,
    mut shooter: ResMut<Shooter>,
    mut commands: Commands,
) {
    if game.rules.to_shoot() != Some(Side::Cpu) || game.next_turn_in > 0.0 {
        return;
    }
    if game.cpu_threw {
        if shots.iter().any(|shot| shot.thrower == Thrower::Cpu && !shot.resolved) {
            return;
        }
        game.cpu_threw = false;
        game.cpu_wait = CPU_WAIT;
    }
    let feet = match game.cpu_spot {
        Some(feet) => feet,
        None => {
            let feet = game.rules.spot_to_match().unwrap_or_else(|| {
                let pick = (game.rng.uniform() * SPOTS.len() as f64) as usize;
                SPOTS[pick.min(SPOTS.len() - 1)].floor_position()
            });
            game.cpu_spot = Some(feet);
            game.player_feet.get_or_insert(shooter.feet);
            *shooter = shooter.standing_at(watching(feet, basket.center), basket.center);
            feet
        }
    };
    game.cpu_wait -= time.delta_secs_f64();
    if game.cpu_wait > 0.0 {
        return;
    }
    let level = game.level;
    let (release, velocity) = level.throw(feet, basket.center, &Flight::basketball(&settings), &mut game.rng);
    game.cpu_threw = true;
    commands.queue(move |world: &mut World| {
        throw_ball_by(world, Thrower::Cpu, release, velocity, DEFAULT_RELEASE_SPIN);
    });
}

/// Where the camera watches a shot from `feet` at the basket centred on `basket`: behind the
/// shooter and to its side, on the court.
pub fn watching(feet: DVec3, basket: DVec3) -> DVec3 {
    let away = DVec3::new(feet.x - basket.x, 0.0, feet.z - basket.z).normalize_or(DVec3::Z);
    let beside = DVec3::new(-away.z, 0.0, away.x);
    let at = feet + away * WATCH_BEHIND + beside * WATCH_BESIDE;
    DVec3::new(at.x.clamp(-7.3, 7.3), 0.0, at.z.clamp(0.5, 13.5))
}

/// The player throws on their turn only, one ball at a time; walks only to set.
fn keep_turn(game: Res<HorseGame>, shots: Query<&Shot>, mut turn: ResMut<PlayerTurn>) {
    let in_the_air = shots.iter().any(|shot| !shot.resolved);
    let theirs = game.rules.to_shoot() == Some(Side::You) && game.next_turn_in <= 0.0;
    turn.set_if_neq(PlayerTurn {
        may_throw: theirs && !in_the_air,
        may_move: theirs && game.rules.phase == Phase::Set,
    });
}

fn to_the_results(time: Res<Time>, mut game: ResMut<HorseGame>, mut next: ResMut<NextState<GameState>>) {
    if let Some(seconds) = &mut game.over_for {
        *seconds += time.delta_secs_f64();
        if *seconds >= RESULTS_AFTER {
            next.set(GameState::Results);
        }
    }
}

/// Marks the CPU shooter's figure.
#[derive(Component, Debug)]
struct CpuFigure;

/// The CPU shooter as a figure on the court: a capsule as tall as a player.
fn spawn_cpu_figure(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        Name::new("CPU shooter"),
        CpuFigure,
        Mesh3d(meshes.add(Capsule3d::new(0.22, 1.46))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.15, 0.35, 0.85),
            ..default()
        })),
        Transform::default(),
        Visibility::Hidden,
    ));
}

/// The figure stands on the CPU's spot during its turn in HORSE (and the pause over it).
fn place_cpu_figure(
    state: Res<State<GameState>>,
    current: Res<super::flow::CurrentMode>,
    game: Res<HorseGame>,
    figure: Single<(&mut Transform, &mut Visibility), With<CpuFigure>>,
) {
    let (mut transform, mut visibility) = figure.into_inner();
    let playing = matches!(state.get(), GameState::Horse | GameState::Paused) && current.0 == Mode::Horse;
    let shown = playing && game.cpu_spot.is_some();
    *visibility = if shown {
        Visibility::Inherited
    } else {
        Visibility::Hidden
    };
    if let Some(feet) = game.cpu_spot {
        // Half its height above the floor, a little behind the release point.
        transform.translation = (feet + DVec3::Y * 0.95).as_vec3();
    }
}
