//! The screenshot mode of `swish play --screenshot`: a fixed number of frames, optionally one
//! scripted free throw, a PNG saved, and the picture checked (not blank, the ball orange and the
//! cords light where they project, the overlay's panel drawn where egui put it); the app exits
//! with the verdict. `--state` picks the screen: the title (its name orange, its menu's panel),
//! free play, the pause menu (opened as the throw drops in: its panel), the replay (started
//! as the throw drops in and played at full speed, the picture taken as the replayed ball drops
//! in again: the ball, the cords and the banner), Around the World and HORSE in play (the
//! CPU's throw), and the results of each of the two (their panel).

use std::path::PathBuf;
use std::time::Duration;

use bevy::ecs::system::SystemParam;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};

use super::flow::{GameState, MenuAction, Mode};
use super::horse::HorseGame;
use super::menus::DrawnScreens;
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

#[derive(Debug, Clone)]
struct Expected {
    ball: Option<(Vec2, f32)>,
    /// The cords that pass in front of the ball, end to end on the picture: the ball's colour is
    /// looked for only where none of them covers it.
    cords_over_ball: Vec<[Vec2; 2]>,
    /// Where cords should be seen on the picture: each one's midpoint, and its direction there.
    cords: Vec<(Vec2, Vec2)>,
    /// Where the overlay's panel and windows are (min x, min y, max x, max y), if it is open:
    /// the first is its side panel.
    overlay: Vec<[f32; 4]>,
    /// Where the screen's own parts are: the title's name, a menu's panel, the replay's banner.
    screens: DrawnScreens,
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

/// The picture is not blank, the ball is orange where it should be, and the cords are light
/// where they should be.
fn check_picture(path: &std::path::Path, expected: &Expected) -> Result<String, String> {
    // The file may still be being written: retry a few times.
    let mut image = None;
    for _ in 0..20 {
        if let Ok(loaded) = image::open(path) {
            image = Some(loaded.to_rgb8());
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let image = image.ok_or("cannot read the PNG")?;
    let (w, h) = image.dimensions();
    let pixel = |p: Vec2| -> Option<[u8; 3]> {
        let (x, y) = (p.x.round() as i64, p.y.round() as i64);
        (x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h).then(|| image.get_pixel(x as u32, y as u32).0)
    };
    let luminance: Vec<f64> = image
        .pixels()
        .map(|p| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64)
        .collect();
    let mean = luminance.iter().sum::<f64>() / luminance.len() as f64;
    let spread = (luminance.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luminance.len() as f64).sqrt();
    if spread < 10.0 {
        return Err(format!("the picture is blank (luminance {mean:.0} +- {spread:.1})"));
    }
    let mut report = format!("{w}x{h}, luminance {mean:.0} +- {spread:.0}");
    if let Some((centre, radius)) = expected.ball {
        let orange = |c: [u8; 3]| c[0] > 110 && c[0] as i32 - c[2] as i32 > 50 && c[0] >= c[1];
        // Where no cord in front covers it (a cord is 2 to 3 px wide, and smoothed at its edges).
        let (angles, rings) = (48, [0.2, 0.4, 0.6]);
        let looked_at = angles * rings.len();
        let samples: Vec<Vec2> = (0..angles)
            .flat_map(|i| {
                let angle = i as f32 / angles as f32 * std::f32::consts::TAU;
                rings.map(|f| centre + Vec2::from_angle(angle) * radius * f)
            })
            .filter(|p| {
                !expected
                    .cords_over_ball
                    .iter()
                    .any(|&[a, b]| distance_to_segment(*p, a, b) < 2.5)
            })
            .collect();
        if samples.len() < 12 {
            return Err(format!(
                "the ball at {centre} (radius {radius:.1} px) is all but hidden by the cords in front of it: \
                 {} of {looked_at} points clear",
                samples.len()
            ));
        }
        let hits = samples.iter().filter(|p| pixel(**p).is_some_and(orange)).count();
        let share = hits as f64 / samples.len() as f64;
        if share < 0.4 {
            return Err(format!(
                "the ball is not orange at {centre} (radius {radius:.1} px): {:.0}% of the {} points \
                 no cord covers are orange",
                share * 100.0,
                samples.len()
            ));
        }
        report += &format!(
            ", ball at ({:.0}, {:.0}) {:.0}% orange of {} points clear of the cords",
            centre.x,
            centre.y,
            share * 100.0,
            samples.len()
        );
    }
    if expected.cords.is_empty() {
        return Err("no cord of the net is in view".into());
    }
    // A cord is 1 to 3 px wide: look within 1 px of where it should be for a light pixel, or for a
    // grey one (a cord in its own shade) that the picture 4 px to either side of the cord is
    // lighter or darker than, both sides alike: a thin grey line, not the edge of something grey.
    let spread = |c: [u8; 3]| c.iter().max().unwrap() - c.iter().min().unwrap();
    let light = |c: [u8; 3]| c.iter().all(|&v| v > 150) && spread(c) < 60;
    let luma = |c: [u8; 3]| 0.2126 * c[0] as f32 + 0.7152 * c[1] as f32 + 0.0722 * c[2] as f32;
    let grey_line = |q: Vec2, c: [u8; 3], across: Vec2| {
        let sides = [q + across * 4.0, q - across * 4.0].map(|side| pixel(side).map(|s| luma(s) - luma(c)));
        spread(c) < 30 && matches!(sides, [Some(a), Some(b)] if (a > 25.0 && b > 25.0) || (a < -25.0 && b < -25.0))
    };
    let near = |(p, along): (Vec2, Vec2)| {
        let across = along.perp().normalize_or_zero();
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                let q = p + Vec2::new(dx as f32, dy as f32);
                pixel(q).is_some_and(|c| light(c) || grey_line(q, c, across))
            })
        })
    };
    let seen = expected.cords.iter().filter(|cord| near(**cord)).count();
    let share = seen as f64 / expected.cords.len() as f64;
    if share < 0.5 {
        return Err(format!(
            "only {seen} of {} cords are drawn where they should be",
            expected.cords.len()
        ));
    }
    report += &format!(", {seen} of {} cords seen", expected.cords.len());
    if let Some(panel) = expected.overlay.first() {
        report += &check_overlay_panel(&image, *panel)?;
    }
    let screens = &expected.screens;
    if let Some(word) = screens.title_word {
        report += &check_title_word(&image, word)?;
    }
    for (what, rect) in [("menu", screens.panel), ("replay banner", screens.banner)] {
        if let Some(rect) = rect {
            report += &check_menu_panel(&image, what, rect)?;
        }
    }
    Ok(report)
}

/// The pixels of `rect` on `image`, clipped to it, and the clipped width and height; None
/// unless more than `min_side` pixels of each side are on the picture.
fn pixels_in(image: &image::RgbImage, rect: [f32; 4], min_side: u32) -> Option<(u32, u32, Vec<[u8; 3]>)> {
    let (w, h) = image.dimensions();
    let (x0, y0) = (rect[0].max(0.0) as u32, rect[1].max(0.0) as u32);
    let (x1, y1) = ((rect[2].max(0.0) as u32).min(w), (rect[3].max(0.0) as u32).min(h));
    (x1 > x0 + min_side && y1 > y0 + min_side).then(|| {
        let pixels = (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| image.get_pixel(x, y).0))
            .collect();
        (x1 - x0, y1 - y0, pixels)
    })
}

/// The share of `pixels` for which `is` holds.
fn share(pixels: &[[u8; 3]], is: impl Fn(&[u8; 3]) -> bool) -> f64 {
    pixels.iter().filter(|p| is(p)).count() as f64 / pixels.len() as f64
}

/// The title's name is drawn where egui put it: in its orange, on a good share of its box.
fn check_title_word(image: &image::RgbImage, rect: [f32; 4]) -> Result<String, String> {
    let (.., pixels) =
        pixels_in(image, rect, 10).ok_or(format!("the title's name is not on the picture ({rect:?})"))?;
    let share = share(&pixels, |c| c[0] > 200 && (90..=190).contains(&c[1]) && c[2] < 100);
    if share < 0.08 {
        return Err(format!(
            "the title's name at {rect:?} is not drawn: {:.1}% of its box is its orange",
            share * 100.0
        ));
    }
    Ok(format!(", title {:.0}% orange", share * 100.0))
}

/// A menu's panel (or the replay's banner) is drawn where egui put it: mostly its dark fill,
/// with light or gold text on it.
fn check_menu_panel(image: &image::RgbImage, what: &str, rect: [f32; 4]) -> Result<String, String> {
    let (.., pixels) = pixels_in(image, rect, 10).ok_or(format!("the {what} is not on the picture ({rect:?})"))?;
    let dark = share(&pixels, |c| c.iter().all(|&v| v < 70));
    let text = share(&pixels, |c| c[0] > 180 && c[1] > 150);
    if dark < 0.4 || text < 0.005 {
        return Err(format!(
            "the {what} at {rect:?} is not drawn: {:.0}% dark panel, {:.2}% light text pixels",
            dark * 100.0,
            text * 100.0
        ));
    }
    Ok(format!(
        ", {what} {:.0}% panel, {:.1}% text",
        dark * 100.0,
        text * 100.0
    ))
}

/// How far `p` is from the segment `a`-`b`.
fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let along = b - a;
    let t = ((p - a).dot(along) / along.length_squared().max(f32::EPSILON)).clamp(0.0, 1.0);
    p.distance(a + along * t)
}

/// The overlay's side panel is drawn where egui says it is: mostly egui's dark panel fill, with
/// light text on it.
fn check_overlay_panel(image: &image::RgbImage, panel: [f32; 4]) -> Result<String, String> {
    let (width, height, pixels) =
        pixels_in(image, panel, 20).ok_or(format!("the overlay's panel is not on the picture ({panel:?})"))?;
    // egui's dark panel fill is grey 27.
    let fill_share = share(&pixels, |p| p.iter().all(|&c| (20..=36).contains(&c)));
    let text_share = share(&pixels, |p| p.iter().all(|&c| c > 140));
    if fill_share < 0.4 || text_share < 0.003 {
        return Err(format!(
            "the overlay's panel at {panel:?} is not drawn: {:.0}% panel fill, {:.2}% light text pixels",
            fill_share * 100.0,
            text_share * 100.0
        ));
    }
    Ok(format!(
        ", overlay panel {width}x{height} px: {:.0}% panel fill, {:.1}% text",
        fill_share * 100.0,
        text_share * 100.0
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dark 200 x 100 picture with an orange disk at (50, 50) and a white line along y = 80.
    fn picture(with_ball: bool, with_net: bool) -> std::path::PathBuf {
        let mut image = image::RgbImage::from_pixel(200, 100, image::Rgb([25, 27, 35]));
        for (x, y, pixel) in image.enumerate_pixels_mut() {
            let (dx, dy) = (x as f32 - 50.0, y as f32 - 50.0);
            if with_ball && dx * dx + dy * dy < 20.0 * 20.0 {
                *pixel = image::Rgb([220, 110, 40]);
            }
            if with_net && (79..=81).contains(&y) {
                *pixel = image::Rgb([240, 240, 235]);
            }
            if x > 150 {
                *pixel = image::Rgb([200, 150, 90]); // some floor, so that it is not blank
            }
        }
        let path = std::env::temp_dir().join(format!("swish-check-{with_ball}-{with_net}-{}.png", std::process::id()));
        image.save(&path).unwrap();
        path
    }

    fn expected() -> Expected {
        Expected {
            ball: Some((Vec2::new(50.0, 50.0), 20.0)),
            cords_over_ball: Vec::new(),
            cords: (0..10)
                .map(|i| (Vec2::new(10.0 + 12.0 * i as f32, 80.0), Vec2::X))
                .collect(),
            overlay: Vec::new(),
            screens: DrawnScreens::default(),
        }
    }

    #[test]
    fn the_check_passes_a_picture_with_ball_and_net() {
        assert!(check_picture(&picture(true, true), &expected()).is_ok());
    }

    #[test]
    fn the_check_fails_without_the_ball_or_the_net_or_on_a_blank_picture() {
        let no_ball = check_picture(&picture(false, true), &expected()).unwrap_err();
        assert!(no_ball.contains("ball"), "{no_ball}");
        let no_net = check_picture(&picture(true, false), &expected()).unwrap_err();
        assert!(no_net.contains("cords"), "{no_net}");
        let blank = std::env::temp_dir().join(format!("swish-check-blank-{}.png", std::process::id()));
        image::RgbImage::from_pixel(64, 64, image::Rgb([0, 0, 0]))
            .save(&blank)
            .unwrap();
        assert!(check_picture(&blank, &expected()).unwrap_err().contains("blank"));
    }

    #[test]
    fn a_thin_grey_cord_on_the_floor_is_seen_and_the_edge_of_a_grey_block_is_not() {
        // The goal net from above: cords in their own shade, 1 px wide, on the tan floor.
        let floor = |grey: Option<std::ops::RangeInclusive<u32>>| {
            let mut image = image::RgbImage::from_pixel(200, 100, image::Rgb([220, 175, 128]));
            for (x, y, pixel) in image.enumerate_pixels_mut() {
                if grey.as_ref().is_some_and(|rows| rows.contains(&y)) && x < 150 {
                    *pixel = image::Rgb([114, 114, 112]);
                }
                if x >= 150 {
                    *pixel = image::Rgb([25, 27, 35]); // some background, so that it is not blank
                }
            }
            let path = std::env::temp_dir().join(format!("swish-check-floor-{grey:?}-{}.png", std::process::id()));
            image.save(&path).unwrap();
            path
        };
        let expected = Expected {
            ball: None,
            ..expected()
        };
        assert!(check_picture(&floor(Some(80..=80)), &expected).is_ok(), "a grey line");
        let bare = check_picture(&floor(None), &expected).unwrap_err();
        assert!(bare.contains("cords"), "{bare}");
        // A grey block from y = 80 down: its edge is grey, but only one side of it is not.
        let edge = check_picture(&floor(Some(80..=99)), &expected).unwrap_err();
        assert!(edge.contains("cords"), "{edge}");
    }

    #[test]
    fn the_ball_is_looked_for_between_the_cords_in_front_of_it() {
        // A fine net in front of the ball: white cords 4 px wide every 6 px, so that only 1 in 3
        // of the ball's pixels shows orange.
        let path = picture(true, true);
        let mut image = image::open(&path).unwrap().to_rgb8();
        for (x, _, pixel) in image.enumerate_pixels_mut() {
            if x < 150 && x % 6 < 4 {
                *pixel = image::Rgb([240, 240, 235]);
            }
        }
        let netted = std::env::temp_dir().join(format!("swish-check-netted-{}.png", std::process::id()));
        image.save(&netted).unwrap();
        let cords_every = |step: usize, first: f32| -> Vec<[Vec2; 2]> {
            (0..150 / step)
                .map(|k| first + (k * step) as f32)
                .map(|x| [Vec2::new(x, 0.0), Vec2::new(x, 100.0)])
                .collect()
        };
        let unaware = check_picture(&netted, &expected()).unwrap_err();
        assert!(unaware.contains("not orange"), "{unaware}");
        let aware = Expected {
            cords_over_ball: cords_every(6, 1.5),
            ..expected()
        };
        assert!(check_picture(&netted, &aware).is_ok());
        // Cords said to be in front everywhere: nothing left to look at is a failure, not a pass.
        let hidden = Expected {
            cords_over_ball: cords_every(3, 0.0),
            ..expected()
        };
        let hidden = check_picture(&netted, &hidden).unwrap_err();
        assert!(hidden.contains("hidden"), "{hidden}");
    }

    #[test]
    fn the_overlay_check_wants_egui_panel_fill_with_text_where_the_panel_is() {
        let mut image = image::RgbImage::from_pixel(200, 100, image::Rgb([60, 80, 120]));
        let panel = [0.0, 0.0, 80.0, 100.0];
        assert!(check_overlay_panel(&image, panel).unwrap_err().contains("not drawn"));
        for (x, y, pixel) in image.enumerate_pixels_mut() {
            if x < 80 {
                // Panel grey, with a line of light "text" every 10 rows.
                *pixel = if y % 10 == 0 && x % 3 == 0 {
                    image::Rgb([220, 220, 220])
                } else {
                    image::Rgb([27, 27, 27])
                };
            }
        }
        assert!(check_overlay_panel(&image, panel).is_ok());
        assert!(
            check_overlay_panel(&image, [150.0, 0.0, 200.0, 100.0]).is_err(),
            "nothing there"
        );
        assert!(
            check_overlay_panel(&image, [0.0, 0.0, 5.0, 5.0]).is_err(),
            "too small to be the panel"
        );
    }
}
