//! Around the World in the game (the rules are `game::around_the_world`): the shooter stands on
//! each spot in turn, one ball at a time; a make moves them on ([`TURN_CHANGE`] later, once the
//! ball has dropped through), a miss stays. The clock runs while the mode is played (not while
//! paused); the last make settles the best time and, once the ball has dropped through, brings
//! the results.

use bevy::prelude::*;

use super::flow::{GameState, Mode, ModeStarted};
use super::save::BestScores;
use super::shooter::Shooter;
use super::turn::{ModeLines, PlayerTurn, TURN_CHANGE};
use crate::game::around_the_world::{AroundTheWorld, Progress, clock_label};
use crate::game::spots::SPOTS;
use crate::game::{Basket, Shot, ShotCalled, Thrower};

/// After the last make, the results wait this long (the ball drops through the net), s.
pub const RESULTS_AFTER: f64 = 1.5;

/// Seconds since the last make, once the game is over.
#[derive(Resource, Debug, Default)]
struct OverFor(Option<f64>);

/// Seconds before the shooter moves on to the next spot, after a make.
#[derive(Resource, Debug, Default)]
struct MovingOnIn(Option<f64>);

pub struct AroundTheWorldPlugin;

impl Plugin for AroundTheWorldPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<AroundTheWorld>()
            .init_resource::<AroundTheWorld>()
            .init_resource::<OverFor>()
            .init_resource::<MovingOnIn>()
            .add_observer(start)
            .add_systems(
                Update,
                (follow_the_shots, move_on, keep_turn, to_the_results)
                    .chain()
                    .run_if(in_state(GameState::AroundTheWorld)),
            );
    }
}

fn start(started: On<ModeStarted>, mut commands: Commands) {
    if started.0 == Mode::AroundTheWorld {
        commands.insert_resource(AroundTheWorld::default());
        commands.insert_resource(OverFor(None));
        commands.insert_resource(MovingOnIn(None));
    }
}

/// The clock, and each of the player's called shots: a make moves the shooter to the next spot.
fn follow_the_shots(
    time: Res<Time>,
    mut called: MessageReader<ShotCalled>,
    mut game: ResMut<AroundTheWorld>,
    mut moving_on: ResMut<MovingOnIn>,
    mut best: Option<ResMut<BestScores>>,
    mut lines: ResMut<ModeLines>,
) {
    game.tick(time.delta_secs_f64());
    for shot in called.read().filter(|shot| shot.thrower == Thrower::Player) {
        match game.shot_called(shot.call.made()) {
            Progress::Stay => lines.news = format!("again from the {}", spot_words(game.next_spot)),
            Progress::MovedOn(spot) => {
                moving_on.0 = Some(TURN_CHANGE);
                lines.news = format!("on to the {}", spot_words(spot));
            }
            Progress::Finished => {
                if let Some(best) = best.as_deref_mut() {
                    best.around_the_world_seconds = game.settle_best(best.around_the_world_seconds);
                }
                lines.news = format!("around the world in {}!", clock_label(game.seconds));
            }
        }
    }
    let status = match game.spot() {
        Some(_) => format!(
            "Around the World  spot {} of {}  {}",
            game.next_spot + 1,
            SPOTS.len(),
            clock_label(game.seconds)
        ),
        None => format!("Around the World  {}", clock_label(game.seconds)),
    };
    if lines.status != status {
        lines.status = status;
    }
}

/// A spot's name as a player says it ("free-throw line", "left wing").
pub fn spot_words(spot: usize) -> String {
    match SPOTS.get(spot).map(|s| s.name) {
        Some("free-throw") => "free-throw line".into(),
        Some(name) => name.replace('-', " "),
        None => String::new(),
    }
}

/// [`TURN_CHANGE`] after a make, the shooter on the next spot.
fn move_on(
    time: Res<Time>,
    basket: Res<Basket>,
    game: Res<AroundTheWorld>,
    mut moving_on: ResMut<MovingOnIn>,
    mut shooter: ResMut<Shooter>,
) {
    if let Some(seconds) = &mut moving_on.0 {
        *seconds -= time.delta_secs_f64();
        if *seconds <= 0.0 {
            moving_on.0 = None;
            *shooter = shooter.moved_to_spot(game.next_spot.min(SPOTS.len() - 1), basket.center);
        }
    }
}

/// One ball at a time, from the spot: no throw while the player's last is in the air, or
/// before the move to the next spot.
fn keep_turn(game: Res<AroundTheWorld>, moving_on: Res<MovingOnIn>, shots: Query<&Shot>, mut turn: ResMut<PlayerTurn>) {
    let in_the_air = shots
        .iter()
        .any(|shot| shot.thrower == Thrower::Player && !shot.resolved);
    turn.set_if_neq(PlayerTurn {
        may_throw: !in_the_air && moving_on.0.is_none() && !game.finished(),
        may_move: false,
    });
}

fn to_the_results(
    time: Res<Time>,
    game: Res<AroundTheWorld>,
    mut over_for: ResMut<OverFor>,
    mut next: ResMut<NextState<GameState>>,
) {
    if !game.finished() {
        return;
    }
    let seconds = over_for.0.get_or_insert(0.0);
    *seconds += time.delta_secs_f64();
    if *seconds >= RESULTS_AFTER {
        next.set(GameState::Results);
    }
}
