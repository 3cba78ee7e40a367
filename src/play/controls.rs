//! The player's controls in the window: the mouse aims (the cursor is grabbed while playing),
//! holding the left button or Space charges a throw and releasing throws it; 1-5 jump between
//! spots, WASD walks, T shows the trajectory, P pauses, R clears the balls, G starts the
//! 60-second challenge, Esc releases the mouse and Esc again quits.

use bevy::input::mouse::AccumulatedMouseMotion;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::window::{CursorGrabMode, CursorOptions};

use crate::game::shooting::{aim_direction, throw_velocity};
use crate::game::spots::{EYE_HEIGHT, SPOTS};
use crate::game::{Basket, Score, throw_ball};
use crate::physics::{Ball, PhysicsClock, PhysicsPace};

/// Keys, named once.
pub const KEY_TRAJECTORY: KeyCode = KeyCode::KeyT;
pub const KEY_PAUSE: KeyCode = KeyCode::KeyP;
pub const KEY_CLEAR: KeyCode = KeyCode::KeyR;
pub const KEY_CHALLENGE: KeyCode = KeyCode::KeyG;
pub const KEY_RELEASE_OR_QUIT: KeyCode = KeyCode::Escape;
pub const SPOT_KEYS: [KeyCode; 5] = [
    KeyCode::Digit1,
    KeyCode::Digit2,
    KeyCode::Digit3,
    KeyCode::Digit4,
    KeyCode::Digit5,
];

/// The throw leaves this much above the line of sight: look at the rim, and the ball arcs.
pub const AIM_LOFT_DEGREES: f64 = 40.0;
/// Seconds of holding for a full power meter.
pub const FULL_CHARGE_SECONDS: f64 = 1.0;
/// Walking speed, m/s.
pub const WALK_SPEED: f64 = 3.0;
/// Radians of turn per pixel of mouse motion.
const MOUSE_SENSITIVITY: f64 = 0.0025;

/// Where the player stands and looks, and the throw being charged.
#[derive(Resource, Reflect, Debug, Clone, PartialEq)]
#[reflect(Resource)]
pub struct Shooter {
    /// The point on the floor under the player.
    pub feet: DVec3,
    /// Radians about +y; 0 looks towards -z (the basket from the free-throw line).
    pub yaw: f64,
    /// Radians above the horizon.
    pub pitch: f64,
    /// Seconds the throw button has been held, while charging.
    pub charge: Option<f64>,
    /// The power (0 to 1) of the last throw, which the power meter keeps marked.
    pub last_power: Option<f64>,
    pub show_trajectory: bool,
}

impl Shooter {
    /// Standing at `feet`, looking at the basket.
    pub fn at(feet: DVec3, basket: DVec3) -> Self {
        let mut shooter = Self {
            feet,
            yaw: 0.0,
            pitch: 0.0,
            charge: None,
            last_power: None,
            show_trajectory: false,
        };
        shooter.look_at(basket);
        shooter
    }

    pub fn eye(&self) -> DVec3 {
        self.feet + DVec3::new(0.0, EYE_HEIGHT, 0.0)
    }

    pub fn look_at(&mut self, target: DVec3) {
        let d = target - self.eye();
        self.yaw = (-d.x).atan2(-d.z);
        self.pitch = d.y.atan2(DVec3::new(d.x, 0.0, d.z).length());
    }

    /// Where the ball leaves the hands: above and in front of the eyes.
    pub fn release_point(&self) -> DVec3 {
        self.eye() + aim_direction(self.yaw, 0.0) * 0.3 + DVec3::new(0.0, 0.3, 0.0)
    }

    /// Power in [0, 1] after holding for `seconds`.
    pub fn power_after(seconds: f64) -> f64 {
        (seconds / FULL_CHARGE_SECONDS).clamp(0.0, 1.0)
    }

    /// The launch velocity at `power` along the current aim.
    pub fn throw_at(&self, power: f64) -> DVec3 {
        throw_velocity(self.yaw, self.pitch + AIM_LOFT_DEGREES.to_radians(), power)
    }
}

/// The 60-second challenge: points scored since it started, and the session's best.
#[derive(Resource, Reflect, Debug, Clone, Default, PartialEq)]
#[reflect(Resource)]
pub struct Challenge {
    /// Seconds left, while one runs.
    pub remaining: Option<f64>,
    /// The score's points when it started.
    pub start_points: u32,
    /// Points of the one running (or the last one).
    pub points: u32,
    pub best: u32,
}

pub const CHALLENGE_SECONDS: f64 = 60.0;

impl Challenge {
    pub fn start(&mut self, score: &Score) {
        self.remaining = Some(CHALLENGE_SECONDS);
        self.start_points = score.points;
        self.points = 0;
    }

    /// Advances the clock by `dt` seconds; when time is up, the best is kept.
    pub fn tick(&mut self, dt: f64, score: &Score) {
        let Some(remaining) = self.remaining else {
            return;
        };
        self.points = score.points - self.start_points;
        let left = remaining - dt;
        if left <= 0.0 {
            self.remaining = None;
            self.best = self.best.max(self.points);
        } else {
            self.remaining = Some(left);
        }
    }
}

/// Who the mouse and the camera answer to. A tool drawn over the game (the debug overlay) takes
/// them while it is open; the game never needs to know what that tool is.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[reflect(Resource)]
pub struct ControlsFocus {
    /// A click goes to the UI (picking, sliders): it does not grab the mouse to aim or throw.
    pub pointer_to_ui: bool,
    /// Something else moves the camera (the orbit camera): it does not follow the shooter.
    pub camera_free: bool,
    /// A UI field has the keyboard (typing a number into the overlay): keys go to it, and move,
    /// throw, toggle and quit nothing.
    pub keyboard_to_ui: bool,
}

/// The game runs: while it is paused (P) nothing is aimed, charged or thrown into the frozen scene.
fn not_paused(clock: Res<PhysicsClock>) -> bool {
    clock.pace != PhysicsPace::Paused
}

/// The keys are the player's: no UI field is being typed into.
fn keyboard_is_the_players(focus: Res<ControlsFocus>) -> bool {
    !focus.keyboard_to_ui
}

/// Marks the shooter's camera.
#[derive(Component, Debug, Default)]
pub struct ShooterCamera;

/// The controls and the shooter's camera.
pub struct ControlsPlugin;

impl Plugin for ControlsPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<Shooter>()
            .register_type::<Challenge>()
            .register_type::<ControlsFocus>()
            .init_resource::<Challenge>()
            .init_resource::<ControlsFocus>()
            .add_systems(Startup, spawn_camera)
            .add_systems(
                Update,
                (
                    (
                        grab_or_release_cursor,
                        aim_with_mouse.run_if(not_paused),
                        choose_spot.run_if(keyboard_is_the_players),
                        walk.run_if(keyboard_is_the_players),
                        charge_and_throw.run_if(not_paused),
                        toggles.run_if(keyboard_is_the_players),
                        run_challenge,
                    )
                        .chain(),
                    // The camera follows the shooter after every input is in.
                    place_camera,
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

fn grab_or_release_cursor(
    keys: Res<ButtonInput<KeyCode>>,
    mouse: Res<ButtonInput<MouseButton>>,
    focus: Res<ControlsFocus>,
    mut cursor: Single<&mut CursorOptions>,
    mut exit: MessageWriter<AppExit>,
) {
    let grabbed = cursor.grab_mode != CursorGrabMode::None;
    // Esc in a UI field leaves the field.
    let escape = keys.just_pressed(KEY_RELEASE_OR_QUIT) && !focus.keyboard_to_ui;
    let release = escape || (grabbed && focus.pointer_to_ui);
    if release && grabbed {
        cursor.grab_mode = CursorGrabMode::None;
        cursor.visible = true;
    } else if escape {
        exit.write(AppExit::Success);
    } else if !grabbed && !focus.pointer_to_ui && mouse.just_pressed(MouseButton::Left) {
        cursor.grab_mode = CursorGrabMode::Locked;
        cursor.visible = false;
    }
}

fn aim_with_mouse(motion: Res<AccumulatedMouseMotion>, cursor: Single<&CursorOptions>, mut shooter: ResMut<Shooter>) {
    if cursor.grab_mode == CursorGrabMode::None || motion.delta == Vec2::ZERO {
        return;
    }
    shooter.yaw -= motion.delta.x as f64 * MOUSE_SENSITIVITY;
    shooter.pitch = (shooter.pitch - motion.delta.y as f64 * MOUSE_SENSITIVITY).clamp(-1.2, 1.4);
}

fn choose_spot(keys: Res<ButtonInput<KeyCode>>, basket: Res<Basket>, mut shooter: ResMut<Shooter>) {
    for (key, spot) in SPOT_KEYS.iter().zip(SPOTS) {
        if keys.just_pressed(*key) {
            let charge = shooter.charge;
            *shooter = Shooter {
                charge,
                last_power: shooter.last_power,
                show_trajectory: shooter.show_trajectory,
                ..Shooter::at(spot.floor_position(), basket.center)
            };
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

fn charge_and_throw(
    keys: Res<ButtonInput<KeyCode>>,
    mouse: Res<ButtonInput<MouseButton>>,
    cursor: Single<&CursorOptions>,
    focus: Res<ControlsFocus>,
    time: Res<Time>,
    mut shooter: ResMut<Shooter>,
    mut commands: Commands,
) {
    let playing = cursor.grab_mode != CursorGrabMode::None;
    // Space is a space in a UI field.
    let space = |pressed: bool| pressed && !focus.keyboard_to_ui;
    let held = space(keys.pressed(KeyCode::Space)) || (playing && mouse.pressed(MouseButton::Left));
    match (shooter.charge, held) {
        (None, true) if space(keys.just_pressed(KeyCode::Space)) || mouse.just_pressed(MouseButton::Left) => {
            shooter.charge = Some(0.0)
        }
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
    mut clock: ResMut<PhysicsClock>,
    mut challenge: ResMut<Challenge>,
    score: Res<Score>,
    balls: Query<Entity, With<Ball>>,
    mut commands: Commands,
) {
    if keys.just_pressed(KEY_TRAJECTORY) {
        shooter.show_trajectory = !shooter.show_trajectory;
    }
    if keys.just_pressed(KEY_PAUSE) {
        clock.pace = if clock.pace == PhysicsPace::Paused {
            PhysicsPace::FollowClock
        } else {
            PhysicsPace::Paused
        };
    }
    if keys.just_pressed(KEY_CLEAR) {
        for ball in &balls {
            commands.entity(ball).despawn();
        }
    }
    if keys.just_pressed(KEY_CHALLENGE) {
        challenge.start(&score);
    }
}

fn run_challenge(time: Res<Time>, clock: Res<PhysicsClock>, score: Res<Score>, mut challenge: ResMut<Challenge>) {
    if clock.pace != PhysicsPace::Paused {
        challenge.tick(time.delta_secs_f64(), &score);
    }
}

/// The flight of a throw at the current aim and power (or half power while not charging),
/// under gravity alone, for the first 1.5 s.
fn draw_trajectory(shooter: Res<Shooter>, settings: Res<crate::physics::PhysicsSettings>, mut gizmos: Gizmos) {
    if !shooter.show_trajectory {
        return;
    }
    let power = shooter.charge.map_or(0.5, Shooter::power_after);
    let (start, velocity) = (shooter.release_point(), shooter.throw_at(power));
    let points = (0..=60).map(|i| {
        let t = i as f64 * 0.025;
        (start + velocity * t + settings.gravity * (0.5 * t * t)).as_vec3()
    });
    gizmos.linestrip(points, Color::srgb(1.0, 0.85, 0.2));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_challenge_counts_sixty_seconds_of_points_and_keeps_the_best() {
        let mut score = Score {
            points: 10,
            ..default()
        };
        let mut challenge = Challenge::default();
        challenge.start(&score);
        score.points = 16;
        challenge.tick(30.0, &score);
        assert_eq!((challenge.remaining, challenge.points), (Some(30.0), 6));
        score.points = 19;
        challenge.tick(30.5, &score);
        assert_eq!((challenge.remaining, challenge.points, challenge.best), (None, 9, 9));
        challenge.start(&score);
        challenge.tick(61.0, &score);
        assert_eq!((challenge.points, challenge.best), (0, 9), "a worse run keeps the best");
    }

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
