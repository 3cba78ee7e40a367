//! The HUD in play: score, made / attempted, percentage and streak; the 60-second challenge's
//! clock, or the lines of Around the World and HORSE (where the game stands, what just
//! happened); the call-out of every shot (a swish, a bank, short, an airball...) and its numbers
//! (release, apex, entry angle, how far off a miss was) and the coach's line; the power meter;
//! the help line with the keys. The title and the replay show none of it (the replay's banner shows the numbers).

use bevy::prelude::*;

use super::BackgroundTraces;
use super::assist::AssistBand;
use super::coach::CoachLine;
use super::flow::{Challenge, GameState, PausedFrom};
use super::save::{BestScores, PlayerSettings};
use super::shooter::Shooter;
use super::turn::ModeLines;
use crate::game::ReleaseSpin;
pub use crate::game::scoring::numbers_label;
use crate::game::{Score, ShotCalled, ShotNumbers};
use crate::view::HudMargins;

/// The keys, as the help line shows them.
pub const HELP: &str = "mouse: aim  hold click or Space: charge, let go: throw  1-5: spots  WASD: walk  \
T: trajectory  Z/X: spin  V: replay  C: chart  R: clear  G, O, H: modes  Esc: menu";

/// Every part of the HUD: shown in play and paused, hidden on the title and in the replay.
#[derive(Component)]
struct HudPart;

#[derive(Component)]
struct ScoreText;
/// The release's backspin, beside the power meter.
#[derive(Component)]
struct SpinText;
#[derive(Component)]
struct ChallengeText;
/// The last called shot's numbers, under the challenge's clock.
#[derive(Component)]
struct NumbersText;
/// The coach's line on the last called shot, under its numbers.
#[derive(Component)]
struct CoachText;

/// What just happened in a mode with rules of its own, under the call-out.
#[derive(Component)]
struct NewsText;

/// The last shot called, for the HUD's numbers and the replay's banner.
#[derive(Resource, Debug, Default)]
pub struct LastCall(pub Option<ShotCalled>);
#[derive(Component)]
struct Announcement {
    shown_for: f32,
}
#[derive(Component)]
struct PowerFill;
/// The mark on the power meter where the last throw's power was.
#[derive(Component)]
struct LastPowerMark;
/// The aiming assist's band on the power meter: the powers that drop in clean at this aim.
#[derive(Component)]
struct AssistBandBar;
/// The crosshair at the middle of the view: the aim the throw leaves above.
#[derive(Component)]
struct Crosshair;

#[derive(Component)]
struct LeftAligned;
#[derive(Component)]
struct RightAligned;

/// The HUD's own gap to the window's edge, px.
const EDGE_GAP: f32 = 14.0;

/// How long an announcement stays, s.
const ANNOUNCEMENT_SECONDS: f32 = 1.6;

pub struct HudPlugin;

impl Plugin for HudPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<HudMargins>()
            .init_resource::<LastCall>()
            .add_systems(Startup, (spawn_hud, spawn_crosshair))
            .add_systems(
                Update,
                (
                    update_score,
                    announce_shots,
                    show_the_coach
                        .run_if(resource_changed::<CoachLine>)
                        .after(BackgroundTraces),
                    show_the_news.run_if(resource_changed::<ModeLines>),
                    update_power_meter,
                    update_assist_band.after(BackgroundTraces),
                    update_spin_text.run_if(resource_changed::<ReleaseSpin>),
                    keep_clear_of_margins.run_if(resource_changed::<HudMargins>),
                    show_in_play.run_if(state_changed::<GameState>),
                ),
            );
    }
}

fn keep_clear_of_margins(
    margins: Res<HudMargins>,
    mut left: Query<&mut Node, (With<LeftAligned>, Without<RightAligned>)>,
    mut right: Query<&mut Node, (With<RightAligned>, Without<LeftAligned>)>,
) {
    for mut node in &mut left {
        node.left = px(EDGE_GAP + margins.left.max(0.0));
    }
    for mut node in &mut right {
        node.right = px(EDGE_GAP + margins.right.max(0.0));
    }
}

fn show_in_play(state: Res<State<GameState>>, mut parts: Query<&mut Visibility, With<HudPart>>) {
    let shown = !matches!(state.get(), GameState::Title | GameState::Replay);
    for mut visibility in &mut parts {
        *visibility = if shown {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        };
    }
}

fn spawn_hud(mut commands: Commands) {
    spawn_texts(&mut commands);
    spawn_power_meter(&mut commands);
}

/// The score and the challenge's clock in the top corners, the call-out across the middle, the
/// help line and the backspin at the bottom.
fn spawn_texts(commands: &mut Commands) {
    let text = |size: f32| {
        (
            TextFont {
                font_size: size.into(),
                ..default()
            },
            TextColor(Color::WHITE),
        )
    };
    commands.spawn((
        Name::new("score"),
        HudPart,
        ScoreText,
        LeftAligned,
        Text::new(""),
        text(22.0),
        Node {
            position_type: PositionType::Absolute,
            top: px(12),
            left: px(EDGE_GAP),
            ..default()
        },
    ));
    commands.spawn((
        Name::new("challenge"),
        HudPart,
        ChallengeText,
        RightAligned,
        Text::new(""),
        text(22.0),
        Node {
            position_type: PositionType::Absolute,
            top: px(12),
            right: px(EDGE_GAP),
            ..default()
        },
    ));
    spawn_shot_texts(commands);
    commands.spawn((
        Name::new("announcement"),
        HudPart,
        Announcement {
            shown_for: ANNOUNCEMENT_SECONDS,
        },
        Text::new(""),
        (
            TextFont {
                font_size: 56.0.into(),
                ..default()
            },
            TextColor(MAKE_COLOR),
        ),
        Node {
            position_type: PositionType::Absolute,
            top: percent(30),
            width: percent(100),
            justify_content: JustifyContent::Center,
            ..default()
        },
        TextLayout::justify(Justify::Center),
    ));
    commands.spawn((
        Name::new("news"),
        HudPart,
        NewsText,
        Text::new(""),
        text(22.0),
        Node {
            position_type: PositionType::Absolute,
            top: percent(41),
            width: percent(100),
            justify_content: JustifyContent::Center,
            ..default()
        },
        TextLayout::justify(Justify::Center),
    ));
    commands.spawn((
        Name::new("help"),
        HudPart,
        LeftAligned,
        Text::new(HELP),
        (
            TextFont {
                font_size: 13.0.into(),
                ..default()
            },
            TextColor(Color::srgba(1.0, 1.0, 1.0, 0.8)),
        ),
        Node {
            position_type: PositionType::Absolute,
            bottom: px(10),
            left: px(EDGE_GAP),
            ..default()
        },
    ));
    commands.spawn((
        Name::new("backspin"),
        HudPart,
        SpinText,
        Text::new(""),
        text(15.0),
        Node {
            position_type: PositionType::Absolute,
            bottom: px(41),
            right: percent(61),
            ..default()
        },
    ));
}

/// The last shot's numbers and the coach's line, under the challenge's clock.
fn spawn_shot_texts(commands: &mut Commands) {
    commands.spawn((
        Name::new("shot numbers"),
        HudPart,
        NumbersText,
        RightAligned,
        Text::new(""),
        (
            TextFont {
                font_size: 15.0.into(),
                ..default()
            },
            TextColor(Color::WHITE),
        ),
        TextLayout::justify(Justify::Right),
        Node {
            position_type: PositionType::Absolute,
            top: px(44),
            right: px(EDGE_GAP),
            ..default()
        },
    ));
    commands.spawn((
        Name::new("coach"),
        HudPart,
        CoachText,
        RightAligned,
        Text::new(""),
        (
            TextFont {
                font_size: 14.0.into(),
                ..default()
            },
            TextColor(Color::srgb(0.75, 0.95, 0.75)),
        ),
        TextLayout::justify(Justify::Right),
        Node {
            position_type: PositionType::Absolute,
            top: px(112),
            right: px(EDGE_GAP),
            ..default()
        },
    ));
}

/// The power meter, bottom centre: a frame, the charge's fill, the clean band (assist) and the
/// last throw's mark.
fn spawn_power_meter(commands: &mut Commands) {
    commands
        .spawn((
            Name::new("power meter"),
            HudPart,
            Node {
                position_type: PositionType::Absolute,
                bottom: px(44),
                left: percent(40),
                width: percent(20),
                height: px(14),
                border: UiRect::all(px(2)),
                ..default()
            },
            BorderColor::all(Color::WHITE),
            BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.4)),
        ))
        .with_children(|meter| {
            meter.spawn((
                PowerFill,
                Node {
                    width: percent(0),
                    height: percent(100),
                    ..default()
                },
                BackgroundColor(Color::srgb(1.0, 0.5, 0.1)),
            ));
            meter.spawn((
                AssistBandBar,
                Node {
                    position_type: PositionType::Absolute,
                    left: percent(0),
                    width: percent(0),
                    height: percent(100),
                    ..default()
                },
                BackgroundColor(ASSIST_GREEN),
                Visibility::Hidden,
            ));
            meter.spawn((
                LastPowerMark,
                Node {
                    position_type: PositionType::Absolute,
                    left: percent(0),
                    width: px(3),
                    height: percent(100),
                    ..default()
                },
                BackgroundColor(Color::WHITE),
                Visibility::Hidden,
            ));
        });
}

/// The assist band's colour: a translucent green under the fill.
const ASSIST_GREEN: Color = Color::srgba(0.2, 0.9, 0.35, 0.55);

fn spawn_crosshair(mut commands: Commands) {
    let bar = |width: f32, height: f32| {
        (
            Node {
                position_type: PositionType::Absolute,
                left: percent(50),
                top: percent(50),
                width: px(width),
                height: px(height),
                margin: UiRect {
                    left: px(-width / 2.0),
                    top: px(-height / 2.0),
                    ..default()
                },
                ..default()
            },
            BackgroundColor(Color::srgba(1.0, 1.0, 1.0, 0.75)),
        )
    };
    commands.spawn((Name::new("crosshair"), HudPart, Crosshair, bar(18.0, 2.0)));
    commands.spawn((Name::new("crosshair"), HudPart, Crosshair, bar(2.0, 18.0)));
}

fn update_score(
    score: Res<Score>,
    (challenge, lines): (Res<Challenge>, Res<ModeLines>),
    best: Res<BestScores>,
    state: Res<State<GameState>>,
    paused_from: Option<Res<PausedFrom>>,
    mut score_text: Single<&mut Text, (With<ScoreText>, Without<ChallengeText>)>,
    mut challenge_text: Single<&mut Text, (With<ChallengeText>, Without<ScoreText>)>,
) {
    score_text.0 = format!(
        "Score {}   Made {}/{} ({:.0}%)   Streak {}   Swishes {}",
        score.points,
        score.made,
        score.attempts,
        score.percentage(),
        score.streak,
        score.swishes
    );
    let playing = match state.get() {
        GameState::Paused => paused_from.map(|p| p.state),
        now => Some(*now),
    };
    challenge_text.0 = match playing {
        Some(GameState::Challenge) if challenge.accepts_throws() => format!(
            "60 s challenge: {:.1} s   {} pts   best {}",
            challenge.remaining, challenge.tally.points, best.challenge_points
        ),
        Some(GameState::Challenge) => format!("time! {} pts", challenge.tally.points),
        Some(GameState::AroundTheWorld | GameState::Horse) => lines.status.clone(),
        Some(GameState::Playing) => format!("G: challenge (best {})", best.challenge_points),
        _ => String::new(),
    };
}

fn update_spin_text(spin: Res<ReleaseSpin>, mut text: Single<&mut Text, With<SpinText>>) {
    text.0 = spin_label(&spin);
}

/// The backspin as the HUD shows it: "backspin 3.0 rev/s".
pub fn spin_label(spin: &ReleaseSpin) -> String {
    format!("backspin {:.1} rev/s", spin.rev_per_s)
}

/// The call-out of a shot, as the HUD announces it: "SWISH!  3 POINTS", "BANK!  +2",
/// "AIRBALL, SHORT", "LEFT"; the CPU's without points, "CPU: SWISH!".
pub fn call_out(called: &ShotCalled) -> String {
    let words = called.call.words().to_uppercase();
    let cpu = called.thrower == crate::game::Thrower::Cpu;
    let call = match (called.call.made(), called.points, called.airball) {
        (true, ..) if cpu => format!("{words}!"),
        (true, 3, _) => format!("{words}!  3 POINTS"),
        (true, points, _) => format!("{words}!  +{points}"),
        (false, _, true) => format!("AIRBALL, {words}"),
        (false, _, false) => words,
    };
    if cpu { format!("CPU: {call}") } else { call }
}

/// What the replay's banner says of the replayed shot: its numbers once it was called (the last
/// call being its own), else how it left the hands.
pub fn replay_label(last_call: &LastCall, replayed: Option<(Entity, ShotNumbers)>) -> String {
    let Some((ball, at_release)) = replayed else {
        return String::new();
    };
    match last_call.0 {
        Some(called) if called.ball == ball => format!("{}\n{}", call_out(&called), numbers_label(&called.numbers)),
        _ => format!(
            "{:.2} m/s at {:.1} deg, backspin {:.1} rev/s",
            at_release.release_speed, at_release.launch_angle_degrees, at_release.backspin
        ),
    }
}

/// The gold of a make's call-out, and the pale blue of a miss's.
const MAKE_COLOR: Color = Color::srgb(1.0, 0.8, 0.2);
const MISS_COLOR: Color = Color::srgb(0.7, 0.82, 1.0);

fn announce_shots(
    time: Res<Time>,
    mut called: MessageReader<ShotCalled>,
    mut last_call: ResMut<LastCall>,
    announcement: Single<(&mut Text, &mut TextColor, &mut Announcement), Without<NumbersText>>,
    mut numbers: Single<&mut Text, With<NumbersText>>,
) {
    let (mut text, mut color, mut shown) = announcement.into_inner();
    if let Some(shot) = called.read().last() {
        text.0 = call_out(shot);
        color.0 = if shot.call.made() { MAKE_COLOR } else { MISS_COLOR };
        shown.shown_for = 0.0;
        numbers.0 = numbers_label(&shot.numbers);
        last_call.0 = Some(*shot);
    }
    shown.shown_for += time.delta_secs();
    color.0 = color
        .0
        .with_alpha((1.0 - shown.shown_for / ANNOUNCEMENT_SECONDS).clamp(0.0, 1.0));
}

fn show_the_coach(line: Res<CoachLine>, mut text: Single<&mut Text, With<CoachText>>) {
    text.0.clone_from(&line.0);
}

fn show_the_news(lines: Res<ModeLines>, mut text: Single<&mut Text, With<NewsText>>) {
    text.0.clone_from(&lines.news);
}

fn update_power_meter(
    shooter: Res<Shooter>,
    mut fill: Single<&mut Node, (With<PowerFill>, Without<LastPowerMark>)>,
    mut mark: Single<(&mut Node, &mut Visibility), With<LastPowerMark>>,
) {
    fill.width = percent(100.0 * shooter.charge.map_or(0.0, Shooter::power_after) as f32);
    let (node, visibility) = &mut *mark;
    if let Some(power) = shooter.last_power {
        node.left = percent(100.0 * power as f32);
        **visibility = Visibility::Inherited;
    }
}

/// The assist band on the power meter, as last solved near where the player stands
/// ([`AssistBand::powers_for`]), with the setting on.
fn update_assist_band(
    (settings, shooter): (Res<PlayerSettings>, Res<Shooter>),
    solved: Res<AssistBand>,
    bar: Single<(&mut Node, &mut Visibility), With<AssistBandBar>>,
) {
    let (mut node, mut visibility) = bar.into_inner();
    match solved.powers_for(&shooter) {
        Some((low, high)) if settings.aiming_assist => {
            node.left = percent(100.0 * low as f32);
            node.width = percent((100.0 * (high - low) as f32).max(0.6));
            *visibility = Visibility::Inherited;
        }
        _ => *visibility = Visibility::Hidden,
    }
}
