//! The gamepad (the `gamepad` cargo feature: Bevy's gilrs backend, libudev on Linux): in play the
//! left stick aims, the right trigger charges and lets go to throw, the face buttons and the
//! right bumper choose the spots; Start pauses and resumes, and on the other screens the buttons
//! do what their keys do. Every connected gamepad works.

use bevy::input::gamepad::{Gamepad, GamepadButton};
use bevy::prelude::*;

use super::controls::{PlayerInput, Shooter, ThrowTrigger};
use super::flow::{GameState, InPlay, MenuAction, Mode};
use super::save::PlayerSettings;
use crate::game::Basket;

/// The spots' buttons, in the order of `SPOTS` (free throw, left wing, right wing, top of the
/// key, corner three).
pub const SPOT_BUTTONS: [GamepadButton; 5] = [
    GamepadButton::South,
    GamepadButton::East,
    GamepadButton::West,
    GamepadButton::North,
    GamepadButton::RightTrigger,
];
/// Charges while held, throws when let go (an analog trigger: pressed past Bevy's threshold).
pub const THROW_BUTTON: GamepadButton = GamepadButton::RightTrigger2;
/// Radians a second the aim turns with the stick all the way over, at a sensitivity of 1.
pub const AIM_RADIANS_PER_SECOND: f64 = 1.2;

/// What a button does on each screen outside play, as the screen's keys would.
pub fn screen_action(state: GameState, button: GamepadButton) -> Option<MenuAction> {
    use GamepadButton::{East, North, RightTrigger, Select, South, Start, West};
    match (state, button) {
        (GameState::Title, Start | South) => Some(MenuAction::Start(Mode::FreePlay)),
        (GameState::Title, North) => Some(MenuAction::Start(Mode::Challenge)),
        (GameState::Title, West) => Some(MenuAction::Start(Mode::AroundTheWorld)),
        (GameState::Title, RightTrigger) => Some(MenuAction::Start(Mode::Horse)),
        (in_play, Start) if Mode::of(in_play).is_some() => Some(MenuAction::Pause),
        (GameState::Paused, Start | East) => Some(MenuAction::Resume),
        (GameState::Paused, North) => Some(MenuAction::Restart),
        (GameState::Paused, Select) => Some(MenuAction::Title),
        (GameState::Results, Start | South) => Some(MenuAction::Restart),
        (GameState::Results, Select | East) => Some(MenuAction::Title),
        _ => None,
    }
}

/// The gamepads' systems.
pub struct PadPlugin;

impl Plugin for PadPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(
            Update,
            (
                screen_buttons,
                (aim_and_choose_spots, read_the_trigger)
                    .run_if(in_state(InPlay))
                    .before(PlayerInput),
                skip_the_replay.run_if(in_state(GameState::Replay)),
            ),
        )
        .add_systems(OnExit(InPlay), |mut trigger: ResMut<ThrowTrigger>| {
            *trigger = ThrowTrigger::default()
        });
    }
}

fn screen_buttons(gamepads: Query<&Gamepad>, state: Res<State<GameState>>, mut actions: MessageWriter<MenuAction>) {
    let action = gamepads
        .iter()
        .flat_map(|pad| pad.get_just_pressed().copied())
        .find_map(|button| screen_action(*state.get(), button));
    if let Some(action) = action {
        actions.write(action);
    }
}

fn aim_and_choose_spots(
    gamepads: Query<&Gamepad>,
    time: Res<Time>,
    settings: Res<PlayerSettings>,
    basket: Res<Basket>,
    turn: Res<super::turn::PlayerTurn>,
    mut shooter: ResMut<Shooter>,
) {
    let stick = gamepads
        .iter()
        .map(Gamepad::left_stick)
        .sum::<Vec2>()
        .clamp_length_max(1.0);
    if stick != Vec2::ZERO {
        let turn = AIM_RADIANS_PER_SECOND * settings.mouse_sensitivity * time.delta_secs_f64();
        let up = if settings.invert_y { -1.0 } else { 1.0 };
        shooter.yaw -= stick.x as f64 * turn;
        shooter.pitch = (shooter.pitch + up * stick.y as f64 * turn).clamp(-1.2, 1.4);
    }
    for (spot, button) in SPOT_BUTTONS.iter().enumerate() {
        if turn.may_move && gamepads.iter().any(|pad| pad.just_pressed(*button)) {
            *shooter = shooter.moved_to_spot(spot, basket.center);
        }
    }
}

fn read_the_trigger(gamepads: Query<&Gamepad>, mut trigger: ResMut<ThrowTrigger>) {
    trigger.set_if_neq(ThrowTrigger {
        held: gamepads.iter().any(|pad| pad.pressed(THROW_BUTTON)),
        just_pressed: gamepads.iter().any(|pad| pad.just_pressed(THROW_BUTTON)),
    });
}

fn skip_the_replay(gamepads: Query<&Gamepad>, mut commands: Commands) {
    if gamepads.iter().any(|pad| pad.get_just_pressed().next().is_some()) {
        commands.queue(super::replay::end_replay);
    }
}
