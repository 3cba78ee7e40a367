//! The screenshot mode of `swish play --screenshot`: a fixed number of frames, optionally one
//! scripted free throw, a PNG saved, and the picture checked (not blank, the ball orange and the
//! cords light where they project, the overlay's panel drawn where egui put it); the app exits
//! with the verdict. `--state` picks the screen: the title (its name orange, its menu's panel),
//! free play, the pause menu (opened as the throw drops in: its panel), the replay (started
//! as the throw drops in and played at full speed, the picture taken as the replayed ball drops
//! in again: the ball, the cords and the banner), Around the World and HORSE in play (the
//! CPU's throw), and the results of each of the two (their panel).

use std::path::PathBuf;

use bevy::ecs::system::SystemParam;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};

use super::flow::{GameState, MenuAction, Mode};
use super::horse::HorseGame;
use super::menus::DrawnScreens;
use super::picture_check::{Expected, check_picture};
use super::replay::ReplayBall;
use super::shooter::Shooter;
use crate::game::around_the_world::AroundTheWorld;
use crate::game::cpu::CpuLevel;
use crate::game::horse::{Horse, Side};
use crate::game::spots::SPOTS;
use crate::game::{Basket, throw_ball};
use crate::overlay::OverlayState;
use crate::physics::{Ball, Position, Velocity};
use crate::render::net::DrawnCords;
use crate::view::ShooterCamera;

/// Which screen the screenshot shows (`swish play --state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ScreenshotState {
    /// The title over its demo.
    Title,
    /// Free play (with `auto_shoot`, a free throw as it drops into the net).
    #[default]
    Playing,
    /// The pause menu, over the game.
    Paused,
    /// A frame of the replay of a scripted free throw, from the side camera.
    Replay,
    /// Around the World, its scripted first shot as it drops into the net.
    AroundTheWorld,
    /// HORSE with the CPU to set: its throw from its spot, watched from beside it.
    Horse,
    /// Around the World's results, after a scripted make from the last spot.
    Results,
    /// The results of a game of HORSE the player won (its shots played through the rules).
    HorseResults,
}

impl ScreenshotState {
    /// The mode the screenshot plays, if it starts one.
    fn mode(self) -> Option<Mode> {
        match self {
            ScreenshotState::AroundTheWorld | ScreenshotState::Results => Some(Mode::AroundTheWorld),
            ScreenshotState::Horse | ScreenshotState::HorseResults => Some(Mode::Horse),
            _ => None,
        }
    }

    /// Whether the picture shows a scripted throw of the player's.
    pub fn throws(self) -> bool {
        matches!(
            self,
            ScreenshotState::Paused
                | ScreenshotState::Replay
                | ScreenshotState::AroundTheWorld
                | ScreenshotState::Results
        )
    }
}

/// The screenshot mode: play `frames` frames, save a PNG at `path`, check it and exit.
#[derive(Debug, Clone, PartialEq)]
pub struct ScreenshotOptions {
    pub path: PathBuf,
    /// At least [`MIN_SCREENSHOT_FRAMES`].
    pub frames: u32,
    /// Throw one scripted free throw and take the picture as it drops into the net.
    pub auto_shoot: bool,
    pub state: ScreenshotState,
}

/// The fewest frames before a screenshot: the scene must be spawned and drawn.
pub const MIN_SCREENSHOT_FRAMES: u32 = 30;

/// What the screenshot mode does, and where it stands.
#[derive(Resource, Debug, Default)]
pub(super) struct ScreenshotPlan {
    path: PathBuf,
    frames: u32,
    auto_shoot: bool,
    state: ScreenshotState,
    frame: u32,
    shot: Option<Entity>,
    /// The pause or the replay has been asked for, this many frames ago.
    acted: Option<u32>,
    /// Where the ball and the cords should appear, once the picture is asked for.
    expected: Option<Expected>,
    waited: u32,
}

impl ScreenshotPlan {
    pub(super) fn new(options: &ScreenshotOptions) -> Self {
        Self {
            path: options.path.clone(),
            frames: options.frames,
            auto_shoot: options.auto_shoot,
            state: options.state,
            ..default()
        }
    }
}

fn covered_by(rects: &[[f32; 4]], p: Vec2, margin: f32) -> bool {
    rects
        .iter()
        .any(|r| p.x >= r[0] - margin && p.x <= r[2] + margin && p.y >= r[1] - margin && p.y <= r[3] + margin)
}

/// Frames the pause menu is given to open and be drawn before the picture.
const MENU_FRAMES: u32 = 30;
/// The most frames a replay is waited for.
const REPLAY_FRAMES: u32 = 600;

/// Every ball's state, as the picture's checks read it.
type ShotBalls<'w, 's> = Query<
    'w,
    's,
    (
        &'static Position,
        &'static Velocity,
        &'static Ball,
        &'static GlobalTransform,
        Option<&'static crate::game::Shot>,
    ),
>;

/// What the picture is taken with: the camera and what is drawn.
#[derive(SystemParam)]
pub(super) struct DrawnScene<'w, 's> {
    basket: Res<'w, Basket>,
    balls: ShotBalls<'w, 's>,
    camera: Single<'w, 's, (&'static Camera, &'static GlobalTransform), With<ShooterCamera>>,
    drawn_cords: Res<'w, DrawnCords>,
    drawn_screens: Res<'w, DrawnScreens>,
    overlay: Res<'w, OverlayState>,
}

/// Plays the screenshot's plan a frame at a time: throws, waits for the moment (the shot in the
/// net, the menu open, the replay's ball in the net, or out of frames), takes the picture with
/// what it should show, then checks the written file and exits with the verdict.
pub(super) fn screenshot_mode(
    mut plan: ResMut<ScreenshotPlan>,
    mut commands: Commands,
    mut exit: MessageWriter<AppExit>,
    mut actions: MessageWriter<MenuAction>,
    (shooter, state): (Res<Shooter>, Res<State<GameState>>),
    replayed: Query<Entity, With<ReplayBall>>,
    drawn: DrawnScene,
) {
    let (basket, balls) = (&drawn.basket, &drawn.balls);
    plan.frame += 1;
    set_up_the_mode(&mut plan, &mut actions, &mut commands);
    let shoot_at = plan.frames.saturating_sub(90).max(10);
    let players_screen = !matches!(
        plan.state,
        ScreenshotState::Title | ScreenshotState::Horse | ScreenshotState::HorseResults
    );
    if plan.auto_shoot && players_screen && plan.frame == shoot_at {
        let release = shooter.release_point();
        commands.queue(move |world: &mut World| {
            let Some(velocity) = crate::game::aimed_throw(world, release) else {
                return;
            };
            let ball = throw_ball(world, release, velocity);
            world.resource_mut::<ScreenshotPlan>().shot = Some(ball);
        });
    }
    if plan.expected.is_none() {
        // Just inside the net: below the rim, coming down, within the rim's circle.
        let in_net = |ball: Option<Entity>| {
            ball.and_then(|b| balls.get(b).ok()).is_some_and(|(p, v, ..)| {
                let off_centre = DVec3::new(p.x - basket.center.x, 0.0, p.z - basket.center.z).length();
                p.y < basket.center.y - 0.15 && v.y < 0.0 && off_centre < basket.inner_radius
            })
        };
        let made = plan
            .shot
            .and_then(|b| balls.get(b).ok())
            .is_some_and(|(.., shot)| shot.is_some_and(|s| s.made));
        let shot_in_net = made && in_net(plan.shot);
        let out_of_frames = plan.frame >= plan.frames;
        // (The results' frames are counted with their moment below.)
        let counted_below = plan.state.mode().is_some();
        if let (Some(frames), false) = (&mut plan.acted, counted_below) {
            *frames += 1;
        }
        let moment = match plan.state {
            ScreenshotState::Title => out_of_frames,
            ScreenshotState::Playing | ScreenshotState::AroundTheWorld => shot_in_net || out_of_frames,
            // The CPU's ball as it comes down at the rim, above it: from beside the CPU the net's
            // front cords would hide it in the net.
            ScreenshotState::Horse => {
                let coming_down = plan
                    .shot
                    .and_then(|b| balls.get(b).ok())
                    .is_some_and(|(p, v, ..)| p.y > basket.center.y + 0.4 && v.y < 0.0);
                coming_down || out_of_frames
            }
            ScreenshotState::Results | ScreenshotState::HorseResults => {
                plan.acted = plan
                    .acted
                    .map(|f| f + 1)
                    .or((*state == GameState::Results).then_some(0));
                plan.acted >= Some(MENU_FRAMES) || plan.frame >= plan.frames + REPLAY_FRAMES
            }
            ScreenshotState::Paused | ScreenshotState::Replay if plan.acted.is_none() => {
                if shot_in_net || out_of_frames {
                    plan.acted = Some(0);
                    if plan.state == ScreenshotState::Paused {
                        actions.write(MenuAction::Pause);
                    } else {
                        commands.queue(|world: &mut World| super::replay::start_replay(world, GameState::Playing));
                    }
                }
                false
            }
            ScreenshotState::Paused => plan.acted >= Some(MENU_FRAMES),
            ScreenshotState::Replay => {
                let ball = replayed.iter().next();
                (plan.acted > Some(10) && in_net(ball)) || plan.acted >= Some(REPLAY_FRAMES)
            }
        };
        if moment {
            if plan.state == ScreenshotState::Replay {
                plan.shot = replayed.iter().next();
            }
            take_the_picture(&mut plan, &drawn, &mut commands);
        }
        return;
    }
    check_the_written_picture(&mut plan, &mut exit);
}

/// The screenshot's mode: started at the first frame, and at the second made ready for the
/// picture (the last spot of Around the World for its results; for HORSE the CPU to set; for
/// HORSE's results a game played to its end through the rules); the CPU's ball is the shot.
fn set_up_the_mode(plan: &mut ScreenshotPlan, actions: &mut MessageWriter<MenuAction>, commands: &mut Commands) {
    let Some(mode) = plan.state.mode() else {
        return;
    };
    let state = plan.state;
    match plan.frame {
        1 => {
            actions.write(MenuAction::Start(mode));
        }
        2 => commands.queue(move |world: &mut World| match state {
            ScreenshotState::Results => {
                world.resource_mut::<AroundTheWorld>().next_spot = SPOTS.len() - 1;
                let basket = world.resource::<Basket>().center;
                let mut shooter = world.resource_mut::<Shooter>();
                *shooter = shooter.moved_to_spot(SPOTS.len() - 1, basket);
            }
            ScreenshotState::Horse => {
                let mut game = world.resource_mut::<HorseGame>();
                game.level = CpuLevel::AllStar;
                game.rules = Horse::new(Side::Cpu);
            }
            ScreenshotState::HorseResults => {
                let spot = SPOTS[1].floor_position();
                let rules = &mut world.resource_mut::<HorseGame>().rules;
                while rules.winner().is_none() {
                    rules.shot_called(true, spot);
                    rules.shot_called(false, spot);
                }
                world.resource_mut::<NextState<GameState>>().set(GameState::Results);
            }
            _ => {}
        }),
        _ if state == ScreenshotState::Horse && plan.shot.is_none() => {
            commands.queue(|world: &mut World| {
                let ball = world
                    .query::<(Entity, &crate::game::Shot)>()
                    .iter(world)
                    .find(|(_, shot)| shot.thrower == crate::game::Thrower::Cpu)
                    .map(|(ball, _)| ball);
                world.resource_mut::<ScreenshotPlan>().shot = ball;
            });
        }
        _ => {}
    }
}

/// Takes the picture now, with what it should show: the shot's ball where the camera projects
/// it, the cords in front of it and below the rim, the overlay's and the screens' rectangles.
fn take_the_picture(plan: &mut ScreenshotPlan, drawn: &DrawnScene, commands: &mut Commands) {
    let (camera, at) = *drawn.camera;
    let (basket, balls) = (&drawn.basket, &drawn.balls);
    let project = |p: DVec3| camera.world_to_viewport(at, p.as_vec3()).ok();
    let screens = drawn.drawn_screens.clone();
    let mut hidden = drawn.overlay.covered.clone();
    hidden.extend(
        [screens.title_word, screens.panel, screens.banner]
            .into_iter()
            .flatten(),
    );
    let ball_at = plan
        .shot
        .and_then(|b| balls.get(b).ok())
        .map(|(_, _, ball, drawn_at, _)| (drawn_at.translation().as_dvec3(), ball.radius));
    let ball = ball_at
        .and_then(|(at, radius)| {
            let centre = project(at)?;
            let edge = project(at + DVec3::X * radius)?;
            Some((centre, centre.distance(edge)))
        })
        .filter(|(centre, radius)| !covered_by(&hidden, *centre, *radius));
    let eye = at.translation().as_dvec3();
    let cords_over_ball = ball_at
        .map(|(centre, _)| {
            drawn
                .drawn_cords
                .0
                .iter()
                .map(|ends| ends.map(|p| p.as_dvec3()))
                .filter_map(|[a, b]| {
                    let in_front = ((a + b) * 0.5).distance(eye) < centre.distance(eye);
                    in_front.then(|| Some([project(a)?, project(b)?]))?
                })
                .collect()
        })
        .unwrap_or_default();
    // Cord midpoints below the rim (on the hoop, the dark background is behind them).
    let cords = drawn
        .drawn_cords
        .0
        .iter()
        .map(|ends| ends.map(|p| p.as_dvec3()))
        .filter(|[a, b]| (a.y + b.y) * 0.5 < basket.center.y - 0.2)
        .filter_map(|[a, b]| {
            let (a, b) = (project(a)?, project(b)?);
            Some(((a + b) * 0.5, b - a))
        })
        .filter(|(p, _)| ball.is_none_or(|(c, r)| p.distance(c) > r + 4.0))
        .filter(|(p, _)| !covered_by(&hidden, *p, 4.0))
        .collect();
    plan.expected = Some(Expected {
        ball,
        cords_over_ball,
        cords,
        overlay: drawn.overlay.covered.clone(),
        screens,
    });
    // An old picture at the same path must not pass for the new one.
    let _ = std::fs::remove_file(&plan.path);
    commands
        .spawn(Screenshot::primary_window())
        .observe(save_to_disk(plan.path.clone()));
}

/// Once the file is written (or after 600 frames), checks it and exits with the verdict.
fn check_the_written_picture(plan: &mut ScreenshotPlan, exit: &mut MessageWriter<AppExit>) {
    // Wait for the file to be written, then check it.
    plan.waited += 1;
    let written = std::fs::metadata(&plan.path).is_ok_and(|m| m.len() > 0);
    if written || plan.waited > 600 {
        let verdict = if written {
            check_picture(&plan.path, plan.expected.as_ref().unwrap())
        } else {
            Err("the screenshot was never written".into())
        };
        match verdict {
            Ok(report) => {
                println!("screenshot {}: ok ({report})", plan.path.display());
                exit.write(AppExit::Success);
            }
            Err(problem) => {
                eprintln!("screenshot {}: check failed: {problem}", plan.path.display());
                exit.write(AppExit::from_code(1));
            }
        }
    }
}
