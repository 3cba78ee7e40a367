//! The HUD in play: score, made / attempted, percentage and streak; the 60-second challenge's
//! clock; a "SWISH!" or points announcement for every make; the power meter; the help line with
//! the keys. The title and the replay show none of it.

use bevy::prelude::*;

use super::controls::Shooter;
use super::flow::{Challenge, GameState, PausedFrom};
use super::save::BestScores;
use crate::game::{Score, ShotMade};

/// The keys, as the help line shows them.
pub const HELP: &str = "mouse: aim   hold left button or Space: charge, release: throw   1-5: spots   WASD: walk   \
T: trajectory   V: replay   R: clear   G: 60 s challenge   Esc or P: pause menu";

/// Every part of the HUD: shown in play and paused, hidden on the title and in the replay.
#[derive(Component)]
struct HudPart;

#[derive(Component)]
struct ScoreText;
#[derive(Component)]
struct ChallengeText;
#[derive(Component)]
struct Announcement {
    shown_for: f32,
}
#[derive(Component)]
struct PowerFill;
/// The mark on the power meter where the last throw's power was.
#[derive(Component)]
struct LastPowerMark;

/// How much of the window's left and right edges something drawn over the game covers (the
/// debug overlay's panels), in logical pixels: the HUD's corner texts move inwards by that much.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Default)]
pub struct HudMargins {
    pub left: f32,
    pub right: f32,
}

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
            .add_systems(Startup, spawn_hud)
            .add_systems(
                Update,
                (
                    update_score,
                    announce_makes,
                    update_power_meter,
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
            TextColor(Color::srgb(1.0, 0.8, 0.2)),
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
    // The power meter: a frame and its fill, bottom centre.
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

fn update_score(
    score: Res<Score>,
    challenge: Res<Challenge>,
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
    let in_challenge = match state.get() {
        GameState::Challenge => true,
        GameState::Paused => paused_from.is_some_and(|p| p.state == GameState::Challenge),
        _ => false,
    };
    challenge_text.0 = if in_challenge {
        if challenge.accepts_throws() {
            format!(
                "60 s challenge: {:.1} s   {} pts   best {}",
                challenge.remaining, challenge.tally.points, best.challenge_points
            )
        } else {
            format!("time! {} pts", challenge.tally.points)
        }
    } else {
        format!("G: 60 s challenge (best {})", best.challenge_points)
    };
}

fn announce_makes(
    time: Res<Time>,
    mut made: MessageReader<ShotMade>,
    announcement: Single<(&mut Text, &mut TextColor, &mut Announcement)>,
) {
    let (mut text, mut color, mut shown) = announcement.into_inner();
    if let Some(make) = made.read().last() {
        text.0 = if make.swish {
            format!("SWISH!  +{}", make.points)
        } else {
            format!("+{}", make.points)
        };
        shown.shown_for = 0.0;
    }
    shown.shown_for += time.delta_secs();
    color.0 = color
        .0
        .with_alpha((1.0 - shown.shown_for / ANNOUNCEMENT_SECONDS).clamp(0.0, 1.0));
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
