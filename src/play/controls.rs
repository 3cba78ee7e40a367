//! The player's controls in play (free play or the challenge, [`InPlay`]): the mouse aims (the
//! cursor is grabbed while playing), holding the left button or Space charges a throw and
//! releasing throws it; 1-5 jump between spots, WASD walks, T shows the trajectory, R clears the
//! balls. The keys that change screens (pause, challenge, title) are `flow`'s; a gamepad's
//! stick and trigger (`pad`, with the `gamepad` feature) feed the same shooter.

use bevy::input::mouse::AccumulatedMouseMotion;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::window::{CursorGrabMode, CursorOptions};

use super::flow::{Challenge, GameState, InPlay, Mode};
use super::save::PlayerSettings;
pub use super::shooter::{AIM_LOFT_DEGREES, FULL_CHARGE_SECONDS, Shooter};
use super::turn::PlayerTurn;
use crate::game::shooting::aim_direction;
use crate::game::spots::SPOTS;
use crate::game::{Basket, clear_balls, throw_ball};
use crate::view::{ControlsFocus, ShooterCamera};

/// Keys, named once.
pub const KEY_TRAJECTORY: KeyCode = KeyCode::KeyT;
pub const KEY_CLEAR: KeyCode = KeyCode::KeyR;
/// Less and more backspin at release, a revolution per second a press.
pub const KEY_LESS_SPIN: KeyCode = KeyCode::KeyZ;
pub const KEY_MORE_SPIN: KeyCode = KeyCode::KeyX;
pub const SPOT_KEYS: [KeyCode; 5] = [
    KeyCode::Digit1,
    KeyCode::Digit2,
    KeyCode::Digit3,
    KeyCode::Digit4,
    KeyCode::Digit5,
];

/// Walking speed, m/s.
pub const WALK_SPEED: f64 = 3.0;
/// Radians of turn per pixel of mouse motion at a sensitivity of 1.
pub const RADIANS_PER_PIXEL: f64 = 0.0025;

/// The throw's trigger on a gamepad (written by `pad` with the `gamepad` feature; without it
/// never held): held charges, let go throws, like the mouse button and Space.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[reflect(Resource)]
pub struct ThrowTrigger {
    pub held: bool,
    pub just_pressed: bool,
}

/// The player's input in play, after which the camera follows: other inputs (the gamepad's)
/// that move the shooter run `.before(PlayerInput)`.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PlayerInput;

/// A throw may leave now: in play when the mode allows it ([`PlayerTurn`]), and in the
/// challenge until the buzzer.
fn throws_allowed(state: Res<State<GameState>>, challenge: Res<Challenge>, turn: Res<PlayerTurn>) -> bool {
    turn.may_throw
        && match state.get() {
            GameState::Challenge => challenge.accepts_throws(),
            in_play => Mode::of(*in_play).is_some(),
        }
}

/// The mode lets the player walk and change spots.
fn moving_allowed(turn: Res<PlayerTurn>) -> bool {
    turn.may_move
}

/// The camera is the shooter's eyes: in play, paused and on the results (the title and the
/// replay have cameras of their own).
fn camera_is_the_shooters(state: Res<State<GameState>>) -> bool {
    !matches!(state.get(), GameState::Title | GameState::Replay)
}

/// The keys are the player's: no UI field is being typed into.
fn keyboard_is_the_players(focus: Res<ControlsFocus>) -> bool {
    !focus.keyboard_to_ui
}

/// The controls and the shooter's camera.
pub struct ControlsPlugin;

impl Plugin for ControlsPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<Shooter>()
            .register_type::<ControlsFocus>()
            .register_type::<ThrowTrigger>()
            .init_resource::<ControlsFocus>()
            .init_resource::<ThrowTrigger>()
            .init_resource::<PlayerSettings>()
            .add_systems(Startup, spawn_camera)
            .add_systems(OnEnter(InPlay), grab_cursor)
            .add_systems(OnExit(InPlay), drop_the_charge)
            .add_systems(
                Update,
                (
                    (
                        grab_or_release_cursor,
                        (
                            aim_with_mouse,
                            choose_spot.run_if(keyboard_is_the_players.and_then(moving_allowed)),
                            walk.run_if(keyboard_is_the_players.and_then(moving_allowed)),
                            charge_and_throw.run_if(throws_allowed),
                            toggles.run_if(keyboard_is_the_players),
                        )
                            .chain()
                            .run_if(in_state(InPlay)),
                    )
                        .chain()
                        .in_set(PlayerInput),
                    // The camera follows the shooter after every input is in.
                    place_camera.run_if(camera_is_the_shooters),
                    apply_field_of_view.run_if(resource_changed::<PlayerSettings>),
                )
                    .chain(),
            );
        // The preview draws with gizmos, which only a rendering app has.
        if app.is_plugin_added::<bevy::gizmos::GizmoPlugin>() {
            app.add_systems(Update, draw_trajectory.after(place_camera));
        }
    }
}

fn spawn_camera(mut commands: Commands, basket: Res<Basket>) {
    let shooter = Shooter::at(SPOTS[0].floor_position(), basket.center);
    commands.spawn((
        Name::new("shooter camera"),
        Camera3d::default(),
        ShooterCamera,
        camera_transform(&shooter),
    ));
    commands.insert_resource(shooter);
}

fn camera_transform(shooter: &Shooter) -> Transform {
    Transform::from_translation(shooter.eye().as_vec3()).with_rotation(Quat::from_euler(
        EulerRot::YXZ,
        shooter.yaw as f32,
        shooter.pitch as f32,
        0.0,
    ))
}

fn place_camera(
    shooter: Res<Shooter>,
    focus: Res<ControlsFocus>,
    mut cameras: Query<&mut Transform, With<ShooterCamera>>,
) {
    if focus.camera_free {
        return;
    }
    for mut transform in &mut cameras {
        *transform = camera_transform(&shooter);
    }
}

/// The mouse is grabbed for aiming in play, unless the UI has the pointer; anywhere else it is
/// free for the menus. In play a click grabs it again.
fn grab_or_release_cursor(
    mouse: Res<ButtonInput<MouseButton>>,
    focus: Res<ControlsFocus>,
    in_play: Option<Res<State<InPlay>>>,
    mut cursor: Single<&mut CursorOptions>,
) {
    let grabbed = cursor.grab_mode != CursorGrabMode::None;
    if grabbed && (in_play.is_none() || focus.pointer_to_ui) {
        set_grabbed(&mut cursor, false);
    } else if !grabbed
        && in_play.is_some()
        && !focus.pointer_to_ui
        && !focus.pointer_over_ui
        && mouse.just_pressed(MouseButton::Left)
    {
        set_grabbed(&mut cursor, true);
    }
}

fn set_grabbed(cursor: &mut CursorOptions, grabbed: bool) {
    cursor.grab_mode = if grabbed {
        CursorGrabMode::Locked
    } else {
        CursorGrabMode::None
    };
    cursor.visible = !grabbed;
}

/// Into play: the mouse aims at once (unless the overlay has it).
fn grab_cursor(focus: Res<ControlsFocus>, mut cursor: Single<&mut CursorOptions>) {
    if !focus.pointer_to_ui {
        set_grabbed(&mut cursor, true);
    }
}

/// Out of play (paused, the buzzer's results): a throw being charged is let go, not thrown.
fn drop_the_charge(mut shooter: ResMut<Shooter>) {
    shooter.charge = None;
}

fn apply_field_of_view(settings: Res<PlayerSettings>, mut cameras: Query<&mut Projection, With<ShooterCamera>>) {
    for mut projection in &mut cameras {
        if let Projection::Perspective(perspective) = &mut *projection {
            perspective.fov = (settings.field_of_view_degrees as f32).to_radians();
        }
    }
}

fn aim_with_mouse(
    motion: Res<AccumulatedMouseMotion>,
    cursor: Single<&CursorOptions>,
    settings: Res<PlayerSettings>,
    mut shooter: ResMut<Shooter>,
) {
    if cursor.grab_mode == CursorGrabMode::None || motion.delta == Vec2::ZERO {
        return;
    }
    let per_pixel = RADIANS_PER_PIXEL * settings.mouse_sensitivity;
    let up = if settings.invert_y { -1.0 } else { 1.0 };
    shooter.yaw -= motion.delta.x as f64 * per_pixel;
    shooter.pitch = (shooter.pitch - up * motion.delta.y as f64 * per_pixel).clamp(-1.2, 1.4);
}

fn choose_spot(keys: Res<ButtonInput<KeyCode>>, basket: Res<Basket>, mut shooter: ResMut<Shooter>) {
    for (spot, key) in SPOT_KEYS.iter().enumerate() {
        if keys.just_pressed(*key) {
            *shooter = shooter.moved_to_spot(spot, basket.center);
        }
    }
}

fn walk(keys: Res<ButtonInput<KeyCode>>, time: Res<Time>, mut shooter: ResMut<Shooter>) {
    let forward = aim_direction(shooter.yaw, 0.0);
    let right = DVec3::new(-forward.z, 0.0, forward.x);
    let mut step = DVec3::ZERO;
    for (key, direction) in [
        (KeyCode::KeyW, forward),
        (KeyCode::KeyS, -forward),
        (KeyCode::KeyD, right),
        (KeyCode::KeyA, -right),
    ] {
        if keys.pressed(key) {
            step += direction;
        }
    }
    if step != DVec3::ZERO {
        let moved = shooter.feet + step.normalize() * WALK_SPEED * time.delta_secs_f64();
        // Stay on the court's half: in front of the board, within the sidelines.
        shooter.feet = DVec3::new(moved.x.clamp(-7.5, 7.5), 0.0, moved.z.clamp(0.3, 14.0));
    }
}

/// Everything that holds the throw: Space (unless a UI field has the keyboard), the left button
/// while aiming, a gamepad's trigger.
#[derive(bevy::ecs::system::SystemParam)]
struct ThrowButtons<'w, 's> {
    keys: Res<'w, ButtonInput<KeyCode>>,
    mouse: Res<'w, ButtonInput<MouseButton>>,
    cursor: Single<'w, 's, &'static CursorOptions>,
    focus: Res<'w, ControlsFocus>,
    trigger: Res<'w, ThrowTrigger>,
}

impl ThrowButtons<'_, '_> {
    /// Whether the throw is held, and whether it was pressed this frame.
    fn held_and_pressed(&self) -> (bool, bool) {
        let aiming = self.cursor.grab_mode != CursorGrabMode::None;
        // Space is a space in a UI field.
        let space = |pressed: bool| pressed && !self.focus.keyboard_to_ui;
        let held = space(self.keys.pressed(KeyCode::Space))
            || (aiming && self.mouse.pressed(MouseButton::Left))
            || self.trigger.held;
        let pressed = space(self.keys.just_pressed(KeyCode::Space))
            || self.mouse.just_pressed(MouseButton::Left)
            || self.trigger.just_pressed;
        (held, pressed)
    }
}

fn charge_and_throw(buttons: ThrowButtons, time: Res<Time>, mut shooter: ResMut<Shooter>, mut commands: Commands) {
    let (held, starts) = buttons.held_and_pressed();
    match (shooter.charge, held) {
        (None, true) if starts => shooter.charge = Some(0.0),
        (Some(seconds), true) => shooter.charge = Some(seconds + time.delta_secs_f64()),
        (Some(seconds), false) => {
            let power = Shooter::power_after(seconds);
            let (release, velocity) = (shooter.release_point(), shooter.throw_at(power));
            shooter.charge = None;
            shooter.last_power = Some(power);
            commands.queue(move |world: &mut World| {
                throw_ball(world, release, velocity);
            });
        }
        _ => {}
    }
}

fn toggles(
    keys: Res<ButtonInput<KeyCode>>,
    mut shooter: ResMut<Shooter>,
    mut spin: ResMut<crate::game::ReleaseSpin>,
    mut commands: Commands,
) {
    if keys.just_pressed(KEY_TRAJECTORY) {
        shooter.show_trajectory = !shooter.show_trajectory;
    }
    for (key, change) in [(KEY_LESS_SPIN, -1.0), (KEY_MORE_SPIN, 1.0)] {
        if keys.just_pressed(key) {
            spin.rev_per_s = crate::game::clamped_release_spin(spin.rev_per_s + change);
        }
    }
    if keys.just_pressed(KEY_CLEAR) {
        commands.queue(clear_balls);
    }
}

/// The flight of a throw at the current aim and power (or half power while not charging), with
/// the release's backspin, traced in the physics' gravity and air (`game::flight`) for the first
/// 1.5 s or until it reaches the floor.
fn draw_trajectory(
    shooter: Res<Shooter>,
    settings: Res<crate::physics::PhysicsSettings>,
    spin: Res<crate::game::ReleaseSpin>,
    mut gizmos: Gizmos,
) {
    if !shooter.show_trajectory {
        return;
    }
    gizmos.linestrip(
        trajectory_preview(&shooter, &settings, &spin),
        Color::srgb(1.0, 0.85, 0.2),
    );
}

/// The points [`draw_trajectory`] draws: the release, then every 10 ms of the traced flight.
pub fn trajectory_preview(
    shooter: &Shooter,
    settings: &crate::physics::PhysicsSettings,
    spin: &crate::game::ReleaseSpin,
) -> Vec<Vec3> {
    let power = shooter.charge.map_or(0.5, Shooter::power_after);
    let (start, velocity) = (shooter.release_point(), shooter.throw_at(power));
    let flight = crate::game::flight::Flight::basketball(settings);
    let mut points = vec![start.as_vec3()];
    let spin = crate::physics::air::backspin(velocity, spin.rad_per_s());
    let mut step = 0;
    flight.trace(start, velocity, spin, |point| {
        step += 1;
        if step % 5 == 0 {
            points.push(point.position.as_vec3());
        }
        point.time < 1.5 && point.position.y > flight.radius
    });
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shooter_faces_the_basket_and_throws_above_the_line_of_sight() {
        let basket = crate::scene::builtin::court::rim_center();
        let shooter = Shooter::at(SPOTS[0].floor_position(), basket);
        let to_basket = (basket - shooter.eye()).normalize();
        assert!(
            (aim_direction(shooter.yaw, shooter.pitch) - to_basket).length() < 1e-12,
            "looks at the rim"
        );
        let v = shooter.throw_at(0.5);
        let launch = v.y.atan2(DVec3::new(v.x, 0.0, v.z).length());
        assert!((launch - shooter.pitch - AIM_LOFT_DEGREES.to_radians()).abs() < 1e-12);
        assert_eq!(Shooter::power_after(0.25), 0.25 / FULL_CHARGE_SECONDS);
        assert_eq!(Shooter::power_after(5.0), 1.0, "the meter tops out");
    }
}
