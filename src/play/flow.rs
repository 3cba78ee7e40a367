//! The game's screens as Bevy states, and how the player goes from one to the next:
//!
//! ```text
//! Title --Space, click--> Playing --G--> Challenge --60 s--------> Results --Space--> the same mode
//!   |  \--G, O, H-------->  ^  \--O--> AroundTheWorld --5 spots--^  |
//!   |                       |   \-H--> Horse --H-O-R-S-E---------^  Esc
//!   |                       |  Esc, P (from any mode)                v
//!   +<---- M, Title <---- Paused (resume, restart, settings, quit)  Title
//! ```
//!
//! Aiming, charging, throwing, spots and walking run in [`InPlay`] (free play or one of the
//! modes) and nowhere else, so nothing is thrown from the title, the pause menu or the results.
//! Every change of screen goes through one [`MenuAction`]: the keys here and the buttons of the
//! menus (`menus`) send the same messages, and [`apply_menu_actions`] alone moves the state. A
//! mode with rules of its own (`around_the_world`, `horse`) sets itself up when
//! [`ModeStarted`] is triggered for it, and sends the game to the results when it is over.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::state::app::StatesPlugin;

use super::save::BestScores;
use super::shooter::Shooter;
use crate::game::ReleaseSpin;
use crate::game::flight::Flight;
use crate::game::spots::SPOTS;
use crate::game::{Basket, Score, Shot, clear_balls};
use crate::physics::AngularVelocity;
use crate::physics::air::backspin;
use crate::physics::{Ball, ClockMode, PhysicsClock, PhysicsSettings, Position, Velocity};
use crate::scene::builtin::court;
use crate::view::ControlsFocus;

/// Where the player is.
#[derive(States, Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum GameState {
    /// The name, a demo ball through the net behind it, the controls and the best scores.
    #[default]
    Title,
    /// Free play: throw from anywhere, no clock.
    Playing,
    /// The 60-second challenge.
    Challenge,
    /// The five spots in order, against the clock.
    AroundTheWorld,
    /// HORSE against the CPU shooter.
    Horse,
    /// The last mode's results: its score, its shots, the best.
    Results,
    /// The pause menu: the physics stands still, nothing is aimed or thrown.
    Paused,
    /// The last shot again, slowly, from the side (see `replay`).
    Replay,
}

/// Free play or a mode: the player aims, charges, throws and moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct InPlay;

impl ComputedStates for InPlay {
    type SourceStates = GameState;
    // Free play to the challenge is no change of being in play.
    const ALLOW_SAME_STATE_TRANSITIONS: bool = false;

    fn compute(state: GameState) -> Option<Self> {
        Mode::of(state).map(|_| InPlay)
    }
}

/// What can be played: free play and the three modes.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Mode {
    #[default]
    FreePlay,
    Challenge,
    AroundTheWorld,
    Horse,
}

impl Mode {
    /// The screen it is played on.
    pub fn state(self) -> GameState {
        match self {
            Mode::FreePlay => GameState::Playing,
            Mode::Challenge => GameState::Challenge,
            Mode::AroundTheWorld => GameState::AroundTheWorld,
            Mode::Horse => GameState::Horse,
        }
    }

    /// The mode played on `state`, if one is.
    pub fn of(state: GameState) -> Option<Mode> {
        [Mode::FreePlay, Mode::Challenge, Mode::AroundTheWorld, Mode::Horse]
            .into_iter()
            .find(|mode| mode.state() == state)
    }
}

/// The mode started last: the results show it, Restart and Play again start it again.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[reflect(Resource)]
pub struct CurrentMode(pub Mode);

/// A mode starts: the court is cleared, the shot chart emptied and the shooter back at the
/// free-throw line. Triggered once that is done; a mode with rules of its own sets itself up.
#[derive(Event, Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModeStarted(pub Mode);

/// One change of screen, from a key or a menu's button.
#[derive(Message, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MenuAction {
    /// Free play from a fresh score, or a new game of a mode.
    Start(Mode),
    Pause,
    Resume,
    /// The same mode again from its start.
    Restart,
    /// Back to the title.
    Title,
    Quit,
}

/// What the pause menu goes back to.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct PausedFrom {
    pub state: GameState,
    /// The physics clock's mode before the pause (the overlay may have paused it on its own).
    pub clock_mode: ClockMode,
}

/// Keys of the screens, named once (the menus show them on their buttons).
pub const KEY_PAUSE: [KeyCode; 2] = [KeyCode::Escape, KeyCode::KeyP];
pub const KEY_CHALLENGE: KeyCode = KeyCode::KeyG;
pub const KEY_AROUND_THE_WORLD: KeyCode = KeyCode::KeyO;
pub const KEY_HORSE: KeyCode = KeyCode::KeyH;
pub const KEY_RESTART: KeyCode = KeyCode::KeyR;
pub const KEY_TITLE: KeyCode = KeyCode::KeyM;
pub const KEY_QUIT: KeyCode = KeyCode::KeyQ;
pub const KEYS_START: [KeyCode; 2] = [KeyCode::Space, KeyCode::Enter];

/// The 60-second challenge: its clock, and the score it started from. Shots in the air at the
/// buzzer still count: the results wait until each has come down (or for [`BUZZER_GRACE`]).
/// The default is a full minute from a zero score.
#[derive(Resource, Reflect, Debug, Clone, PartialEq)]
#[reflect(Resource)]
pub struct Challenge {
    /// Seconds left on the clock (0 from the buzzer on).
    pub remaining: f64,
    /// Seconds since the buzzer.
    pub after_buzzer: f64,
    /// The score when it started.
    pub at_start: Score,
    /// What the run scored (so far, or in the end).
    pub tally: ChallengeTally,
    /// The run beat the best there was before it.
    pub new_best: bool,
}

/// What one challenge scored.
#[derive(Reflect, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ChallengeTally {
    pub points: u32,
    pub made: u32,
    pub attempts: u32,
    pub swishes: u32,
}

impl ChallengeTally {
    /// Made over attempted, in percent (0 before the first attempt).
    pub fn percentage(&self) -> f64 {
        crate::game::scoring::percentage(self.made, self.attempts)
    }
}

pub const CHALLENGE_SECONDS: f64 = 60.0;
/// After the buzzer, the longest the results wait for the balls still in the air, s.
pub const BUZZER_GRACE: f64 = 4.0;

impl Default for Challenge {
    fn default() -> Self {
        Self::starting(&Score::default())
    }
}

impl Challenge {
    /// A challenge starting now, from `score`.
    pub fn starting(score: &Score) -> Self {
        Self {
            remaining: CHALLENGE_SECONDS,
            after_buzzer: 0.0,
            at_start: score.clone(),
            tally: ChallengeTally::default(),
            new_best: false,
        }
    }

    /// Whether the clock still runs: throws are taken.
    pub fn accepts_throws(&self) -> bool {
        self.remaining > 0.0
    }

    /// Advances the clock by `dt` seconds and counts what `score` gained since the start. True
    /// when it is over: past the buzzer with no shot left in the air (`shots_in_the_air`), or
    /// past the grace.
    pub fn tick(&mut self, dt: f64, score: &Score, shots_in_the_air: bool) -> bool {
        self.tally = ChallengeTally {
            points: score.points - self.at_start.points,
            made: score.made - self.at_start.made,
            attempts: score.attempts - self.at_start.attempts,
            swishes: score.swishes - self.at_start.swishes,
        };
        if self.remaining > 0.0 {
            self.remaining = (self.remaining - dt).max(0.0);
            return false;
        }
        self.after_buzzer += dt;
        !shots_in_the_air || self.after_buzzer >= BUZZER_GRACE
    }
}

/// The shots called since free play or the challenge began, for the shot chart: where each
/// left the hands and whether it went in.
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct ShotLog(pub Vec<crate::lab::shot_chart::ChartedShot>);

/// Every shot the player took in play goes into the [`ShotLog`].
fn log_shots(mut called: MessageReader<crate::game::ShotCalled>, mut log: ResMut<ShotLog>) {
    log.0.extend(
        called
            .read()
            .filter(|shot| shot.thrower == crate::game::Thrower::Player)
            .map(|shot| crate::lab::shot_chart::ChartedShot {
                release: shot.numbers.release,
                made: shot.call.made(),
            }),
    );
}

/// Marks a ball the title's demo threw: it counts for nothing and goes after a while.
#[derive(Component, Debug, Default)]
pub struct DemoBall {
    pub age: f64,
}

/// The title's demo: seconds to its next throw.
#[derive(Resource, Debug)]
struct DemoThrower {
    next_throw_in: f64,
}

/// Seconds between the demo's throws, and how long a demo ball stays.
const DEMO_EVERY: f64 = 3.0;
const DEMO_BALL_LIFE: f64 = 5.0;

/// The states, the keys that change them and what each change does.
pub struct FlowPlugin;

impl Plugin for FlowPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<StatesPlugin>() {
            app.add_plugins(StatesPlugin);
        }
        app.register_type::<GameState>()
            .register_type::<Challenge>()
            .register_type::<CurrentMode>()
            .init_state::<GameState>()
            .add_computed_state::<InPlay>()
            .add_message::<MenuAction>()
            .init_resource::<Challenge>()
            .init_resource::<CurrentMode>()
            .init_resource::<super::turn::PlayerTurn>()
            .init_resource::<super::turn::ModeLines>()
            .init_resource::<ShotLog>()
            .insert_resource(DemoThrower { next_throw_in: 0.5 })
            .add_systems(
                Update,
                (
                    screen_keys,
                    (demo_throws, age_demo_balls).run_if(in_state(GameState::Title)),
                    run_challenge.run_if(in_state(GameState::Challenge)),
                    log_shots.run_if(in_state(InPlay)),
                    apply_menu_actions,
                )
                    .chain(),
            )
            .add_systems(OnEnter(GameState::Paused), freeze_physics)
            .add_systems(OnExit(GameState::Paused), thaw_physics)
            .add_systems(OnEnter(GameState::Results), settle_best)
            .add_systems(OnExit(GameState::Title), clear_demo_balls);
    }
}

/// The keys of each screen, as [`MenuAction`]s. None while a UI field has the keyboard.
fn screen_keys(
    keys: Res<ButtonInput<KeyCode>>,
    mouse: Res<ButtonInput<MouseButton>>,
    focus: Res<ControlsFocus>,
    state: Res<State<GameState>>,
    mut actions: MessageWriter<MenuAction>,
) {
    if focus.keyboard_to_ui {
        return;
    }
    let pressed = |candidates: &[KeyCode]| candidates.iter().any(|k| keys.just_pressed(*k));
    let mode_key = [
        (KEY_CHALLENGE, Mode::Challenge),
        (KEY_AROUND_THE_WORLD, Mode::AroundTheWorld),
        (KEY_HORSE, Mode::Horse),
    ]
    .into_iter()
    .find_map(|(key, mode)| keys.just_pressed(key).then_some(mode));
    let action = match (*state.get(), mode_key) {
        (GameState::Title, _) if pressed(&KEYS_START) => Some(MenuAction::Start(Mode::FreePlay)),
        // A click on one of the title's buttons is the button's.
        (GameState::Title, _)
            if mouse.just_pressed(MouseButton::Left) && !focus.pointer_to_ui && !focus.pointer_over_ui =>
        {
            Some(MenuAction::Start(Mode::FreePlay))
        }
        (GameState::Title | GameState::Playing, Some(mode)) => Some(MenuAction::Start(mode)),
        (GameState::Title, _) if pressed(&[KeyCode::Escape]) => Some(MenuAction::Quit),
        (in_play, _) if Mode::of(in_play).is_some() && pressed(&KEY_PAUSE) => Some(MenuAction::Pause),
        (GameState::Paused, _) if pressed(&KEY_PAUSE) => Some(MenuAction::Resume),
        (GameState::Paused, _) if pressed(&[KEY_RESTART]) => Some(MenuAction::Restart),
        (GameState::Paused, _) if pressed(&[KEY_TITLE]) => Some(MenuAction::Title),
        (GameState::Paused, _) if pressed(&[KEY_QUIT]) => Some(MenuAction::Quit),
        (GameState::Results, _) if pressed(&KEYS_START) => Some(MenuAction::Restart),
        (GameState::Results, _) if pressed(&[KeyCode::Escape, KEY_TITLE]) => Some(MenuAction::Title),
        _ => None,
    };
    if let Some(action) = action {
        actions.write(action);
    }
}

/// Carries out each [`MenuAction`] that makes sense where the player is; the others are ignored.
fn apply_menu_actions(
    mut actions: MessageReader<MenuAction>,
    (state, current): (Res<State<GameState>>, Res<CurrentMode>),
    paused_from: Option<Res<PausedFrom>>,
    clock: Res<PhysicsClock>,
    mut next: ResMut<NextState<GameState>>,
    mut commands: Commands,
    mut exit: MessageWriter<AppExit>,
) {
    let now = *state.get();
    // Only the first action of a frame counts: the state changes once.
    let Some(action) = actions.read().next().copied() else {
        return;
    };
    actions.clear();
    let resume_to = paused_from.map_or(GameState::Playing, |p| p.state);
    let mut start = |mode: Mode| {
        commands.queue(move |world: &mut World| start_mode(world, mode));
        next.set(mode.state());
    };
    match (action, now) {
        (MenuAction::Start(mode), GameState::Title | GameState::Playing | GameState::Results | GameState::Paused) => {
            start(mode);
        }
        (MenuAction::Restart, GameState::Paused) => start(Mode::of(resume_to).unwrap_or(current.0)),
        (MenuAction::Restart, GameState::Results) => start(current.0),
        (MenuAction::Pause, in_play) if Mode::of(in_play).is_some() => {
            commands.insert_resource(PausedFrom {
                state: now,
                clock_mode: clock.mode,
            });
            next.set(GameState::Paused);
        }
        (MenuAction::Resume, GameState::Paused) => next.set(resume_to),
        (MenuAction::Title, GameState::Paused | GameState::Results) => {
            commands.queue(clear_balls);
            next.set(GameState::Title);
        }
        (MenuAction::Quit, _) => {
            exit.write(AppExit::Success);
        }
        _ => {}
    }
}

/// Starts `mode` from the free-throw line, the court cleared and the shot chart empty: free play
/// from a fresh score, the challenge from the score as it is (it counts what it adds); then
/// [`ModeStarted`].
fn start_mode(world: &mut World, mode: Mode) {
    clear_balls(world);
    world.insert_resource(ShotLog::default());
    world.insert_resource(CurrentMode(mode));
    world.insert_resource(super::turn::PlayerTurn::FREE);
    world.insert_resource(super::turn::ModeLines::default());
    match mode {
        Mode::FreePlay => world.insert_resource(Score::default()),
        Mode::Challenge => {
            let challenge = Challenge::starting(world.resource::<Score>());
            world.insert_resource(challenge);
        }
        Mode::AroundTheWorld | Mode::Horse => {}
    }
    back_to_the_line(world);
    world.trigger(ModeStarted(mode));
}

fn back_to_the_line(world: &mut World) {
    let basket = world.resource::<Basket>().center;
    if let Some(mut shooter) = world.get_resource_mut::<Shooter>() {
        *shooter = shooter.standing_at(SPOTS[0].floor_position(), basket);
    }
}

fn freeze_physics(mut clock: ResMut<PhysicsClock>) {
    clock.mode = ClockMode::Paused;
}

fn thaw_physics(mut clock: ResMut<PhysicsClock>, paused_from: Option<Res<PausedFrom>>) {
    clock.mode = paused_from.map_or(ClockMode::FollowClock, |p| p.clock_mode);
}

/// The challenge's clock; at its end, the results.
fn run_challenge(
    time: Res<Time>,
    score: Res<Score>,
    shots: Query<&Shot>,
    mut challenge: ResMut<Challenge>,
    mut next: ResMut<NextState<GameState>>,
) {
    let in_the_air = shots.iter().any(|shot| !shot.resolved);
    if challenge.tick(time.delta_secs_f64(), &score, in_the_air) {
        next.set(GameState::Results);
    }
}

/// The challenge's best: a run that beats it is the new best.
fn settle_best(mut challenge: ResMut<Challenge>, current: Res<CurrentMode>, best: Option<ResMut<BestScores>>) {
    if current.0 != Mode::Challenge {
        return;
    }
    if let Some(mut best) = best {
        challenge.new_best = challenge.tally.points > best.challenge_points;
        if challenge.new_best {
            best.challenge_points = challenge.tally.points;
        }
    }
}

/// The title's demo: a free throw every few seconds, solved to drop through the net (again only
/// when the physics' gravity or air, or the backspin, changed).
fn demo_throws(
    time: Res<Time>,
    basket: Res<Basket>,
    settings: Res<PhysicsSettings>,
    spin: Res<ReleaseSpin>,
    mut thrower: ResMut<DemoThrower>,
    mut solved: Local<Option<(Flight, f64, Option<DVec3>)>>,
    mut commands: Commands,
) {
    thrower.next_throw_in -= time.delta_secs_f64();
    if thrower.next_throw_in > 0.0 {
        return;
    }
    thrower.next_throw_in = DEMO_EVERY;
    let release = SPOTS[0].release_point();
    let flight = Flight::basketball(&settings);
    if solved.is_none_or(|(f, rate, _)| (f, rate) != (flight, spin.rev_per_s)) {
        let entry = crate::game::spots::ENTRY_ANGLE_DEGREES.to_radians();
        let velocity = flight.throw_entering_at(release, basket.center, entry, spin.rad_per_s());
        *solved = Some((flight, spin.rev_per_s, velocity));
    }
    let Some((.., Some(velocity))) = *solved else {
        return;
    };
    commands.spawn(demo_ball(release, velocity, backspin(velocity, spin.rad_per_s())));
}

fn demo_ball(release: DVec3, velocity: DVec3, spin: DVec3) -> impl Bundle {
    (
        Name::new("demo ball"),
        DemoBall::default(),
        Ball::of_radius(court::BALL_RADIUS),
        Position(release),
        Velocity(velocity),
        AngularVelocity(spin),
        crate::physics::Mass(court::BALL_MASS),
        Transform::from_translation(release.as_vec3()),
    )
}

fn age_demo_balls(time: Res<Time>, mut balls: Query<(Entity, &mut DemoBall)>, mut commands: Commands) {
    for (entity, mut ball) in &mut balls {
        ball.age += time.delta_secs_f64();
        if ball.age > DEMO_BALL_LIFE {
            commands.entity(entity).despawn();
        }
    }
}

fn clear_demo_balls(balls: Query<Entity, With<DemoBall>>, mut commands: Commands) {
    for ball in &balls {
        commands.entity(ball).despawn();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_challenge_counts_sixty_seconds_and_waits_for_the_balls_in_the_air() {
        let mut score = Score {
            points: 10,
            made: 4,
            attempts: 9,
            swishes: 1,
            streak: 0,
        };
        let mut challenge = Challenge::starting(&score);
        score.points += 6;
        score.made += 3;
        score.attempts += 5;
        assert!(!challenge.tick(30.0, &score, true));
        assert_eq!(challenge.remaining, 30.0);
        assert_eq!(
            challenge.tally,
            ChallengeTally {
                points: 6,
                made: 3,
                attempts: 5,
                swishes: 0
            }
        );
        assert!(challenge.accepts_throws());
        assert!(!challenge.tick(30.0, &score, true), "the buzzer: a ball is still up");
        assert!(!challenge.accepts_throws(), "no throws after the buzzer");
        score.points += 2;
        assert!(challenge.tick(0.5, &score, false), "it came down: over");
        assert_eq!(challenge.tally.points, 8, "the buzzer-beater counts");
        let mut stuck = Challenge::starting(&score);
        stuck.tick(CHALLENGE_SECONDS, &score, true);
        assert!(!stuck.tick(BUZZER_GRACE / 2.0, &score, true));
        assert!(
            stuck.tick(BUZZER_GRACE, &score, true),
            "a ball stuck on the rim waits no longer"
        );
        // The grace's edge: a quarter second inside it the results still wait, at it they come.
        let mut edge = Challenge::starting(&score);
        edge.tick(CHALLENGE_SECONDS, &score, true);
        assert!(!edge.tick(BUZZER_GRACE - 0.25, &score, true), "just inside the grace");
        assert!(edge.tick(0.25, &score, true), "at the grace: over");
        assert_eq!(challenge.tally.percentage(), 60.0);
    }
}
