//! Around the World and HORSE against the CPU in a minimal app, played through the keys as a
//! player plays them (the throw charged with Space and let go), each throw's outcome scripted by
//! setting the ball's velocity as it leaves the hands: solved to drop in, or far short. And the
//! CPU shooter's three levels over 200 free throws each, headless.

use bevy::math::DVec3;
use bevy::prelude::*;
use swish::game::around_the_world::AroundTheWorld;
use swish::game::cpu::CpuLevel;
use swish::game::horse::{Phase, Side, WORD};
use swish::game::spots::SPOTS;
use swish::game::{self, Score, Shot, Thrower};
use swish::headless::HeadlessSim;
use swish::physics::{Position, Velocity};
use swish::play::controls::Shooter;
use swish::play::flow::GameState;
use swish::play::horse::{HorseGame, SKIP_SPEED};
use swish::play::save::BestScores;
use swish::play::turn::{ModeLines, PlayerTurn};
use swish::scene::builtin;

use crate::play_app::{balls, frame, frames, game_in, press, release, state, tap};

/// The unresolved shot thrown by `thrower`, if one is in the air.
fn ball_in_the_air(sim: &mut HeadlessSim, thrower: Thrower) -> Option<Entity> {
    let world = sim.world_mut();
    world
        .query::<(Entity, &Shot)>()
        .iter(world)
        .find(|(_, shot)| shot.thrower == thrower && !shot.resolved)
        .map(|(entity, _)| entity)
}

/// Sends `ball` on its way from where it is: solved to drop in, or at 60% of that speed.
fn script(sim: &mut HeadlessSim, ball: Entity, make: bool) {
    let from = sim.world().get::<Position>(ball).unwrap().0;
    let aimed = game::aimed_throw(sim.world(), from).expect("an arc to the basket");
    sim.world_mut().get_mut::<Velocity>(ball).unwrap().0 = if make { aimed } else { aimed * 0.6 };
}

/// Runs frames until `ball`'s shot is called (or it is gone); whether it went in.
fn until_called(sim: &mut HeadlessSim, ball: Entity) -> bool {
    for _ in 0..1200 {
        match sim.world().get::<Shot>(ball) {
            Some(shot) if shot.resolved => return shot.made,
            Some(_) => frame(sim),
            None => panic!("the ball went before its shot was called"),
        }
    }
    panic!("the shot was never called");
}

/// Runs frames until the mode gives the player the ball (for at most 200).
fn wait_for_the_ball(sim: &mut HeadlessSim) {
    for _ in 0..200 {
        if sim.world().resource::<PlayerTurn>().may_throw {
            return;
        }
        frame(sim);
    }
}

/// The player's throw, through the keys, once the mode gives them the ball: Space held half a
/// second and let go. Its ball.
fn throw_with_space(sim: &mut HeadlessSim) -> Entity {
    wait_for_the_ball(sim);
    press(sim, KeyCode::Space);
    frames(sim, 30);
    release(sim, KeyCode::Space);
    ball_in_the_air(sim, Thrower::Player).expect("the throw left the hands")
}

fn feet(sim: &HeadlessSim) -> DVec3 {
    sim.world().resource::<Shooter>().feet
}

/// Fails when a miss moves the shooter on or a make does not, when a second ball leaves while
/// the first is up, when the spot keys move the shooter, when the clock does not stop at the
/// last make, or when its time is not saved as the best.
#[test]
fn around_the_world_moves_on_with_each_make_stays_on_a_miss_and_keeps_the_best_time() {
    let mut sim = game_in(GameState::Title);
    tap(&mut sim, KeyCode::KeyO);
    assert_eq!(state(&sim), GameState::AroundTheWorld);
    assert_eq!(feet(&sim), SPOTS[0].floor_position());
    tap(&mut sim, KeyCode::Digit4);
    assert_eq!(
        feet(&sim),
        SPOTS[0].floor_position(),
        "the spot keys are off: the game places the shooter"
    );

    frames(&mut sim, 10);
    tap(&mut sim, KeyCode::Escape);
    assert_eq!(state(&sim), GameState::Paused);
    let clock = sim.world().resource::<AroundTheWorld>().seconds;
    frames(&mut sim, 64);
    assert_eq!(
        sim.world().resource::<AroundTheWorld>().seconds,
        clock,
        "no clock behind the menu"
    );
    tap(&mut sim, KeyCode::Escape);
    assert_eq!(state(&sim), GameState::AroundTheWorld, "Esc resumes the game");
    assert!(clock > 0.1, "the clock runs in play: {clock} s");

    let script_of = [true, false, true, false, false, true, true, true];
    let mut spot = 0;
    for (shot, &make) in script_of.iter().enumerate() {
        wait_for_the_ball(&mut sim);
        assert_eq!(
            feet(&sim),
            SPOTS[spot].floor_position(),
            "on spot {spot} for shot {shot}"
        );
        let ball = throw_with_space(&mut sim);
        script(&mut sim, ball, make);
        if shot == 0 {
            press(&mut sim, KeyCode::Space);
            frames(&mut sim, 30);
            release(&mut sim, KeyCode::Space);
            assert_eq!(balls(&mut sim).len(), 1, "one ball at a time");
        }
        assert_eq!(until_called(&mut sim, ball), make, "shot {shot} went as scripted");
        frames(&mut sim, 2);
        spot += usize::from(make);
        let game = sim.world().resource::<AroundTheWorld>().clone();
        assert_eq!(game.next_spot, spot, "after shot {shot}");
        assert_eq!(state(&sim), GameState::AroundTheWorld);
    }
    let game = sim.world().resource::<AroundTheWorld>().clone();
    assert!(game.finished());
    assert_eq!((game.made, game.attempts), (5, 8));
    assert!(
        game.seconds > 8.0,
        "the clock ran through eight shots: {} s",
        game.seconds
    );
    assert!(!sim.world().resource::<PlayerTurn>().may_throw, "over: no more throws");
    frames(&mut sim, 200);
    assert_eq!(state(&sim), GameState::Results);
    let stopped = sim.world().resource::<AroundTheWorld>().seconds;
    assert_eq!(stopped, game.seconds, "the clock stopped at the last make");
    assert_eq!(
        sim.world().resource::<BestScores>().around_the_world_seconds,
        Some(stopped)
    );
    assert!(sim.world().resource::<AroundTheWorld>().new_best);
    assert_eq!(
        sim.world().resource::<Score>().attempts,
        8,
        "the shots count in the session's score"
    );

    tap(&mut sim, KeyCode::Space);
    assert_eq!(state(&sim), GameState::AroundTheWorld, "Space plays again");
    assert_eq!(sim.world().resource::<AroundTheWorld>().next_spot, 0);
    assert_eq!(feet(&sim), SPOTS[0].floor_position());
}

/// A whole game of HORSE, the player through the keys and the CPU through its own turns (each
/// skipped with Space), every outcome scripted: the letters after each shot, who matches from
/// where, the CPU's throws left out of the player's score, and the winner.
///
/// Fails when a missed match gives no letter (or gives it to the setter), when the setter does
/// not set again, when the matcher is not put on the setter's spot, when the skip does not
/// speed the CPU's ball, or when the fifth letter does not end the game.
#[test]
fn a_whole_game_of_horse_between_two_scripted_shooters_ends_with_the_right_letters_and_winner() {
    let mut sim = game_in(GameState::Title);
    tap(&mut sim, KeyCode::KeyH);
    assert_eq!(state(&sim), GameState::Horse);
    tap(&mut sim, KeyCode::Escape);
    assert_eq!(state(&sim), GameState::Paused);
    tap(&mut sim, KeyCode::Escape);
    assert_eq!(state(&sim), GameState::Horse, "Esc resumes the game");
    // Who shoots, whether it goes in, and the letters after it (the player's, the CPU's).
    let script_of: [(Side, bool, &str, &str); 16] = [
        (Side::You, true, "", ""),
        (Side::Cpu, false, "", "H"),
        (Side::You, false, "", "H"),
        (Side::Cpu, true, "", "H"),
        (Side::You, false, "H", "H"),
        (Side::Cpu, true, "H", "H"),
        (Side::You, true, "H", "H"),
        (Side::Cpu, false, "H", "H"),
        (Side::You, true, "H", "H"),
        (Side::Cpu, false, "H", "HO"),
        (Side::You, true, "H", "HO"),
        (Side::Cpu, false, "H", "HOR"),
        (Side::You, true, "H", "HOR"),
        (Side::Cpu, false, "H", "HORS"),
        (Side::You, true, "H", "HORS"),
        (Side::Cpu, false, "H", WORD),
    ];
    for (shot, &(side, make, yours, cpus)) in script_of.iter().enumerate() {
        let game = sim.world().resource::<HorseGame>().clone();
        assert_eq!(game.rules.to_shoot(), Some(side), "shot {shot}'s shooter");
        let to_match = game.rules.spot_to_match();
        let ball = match side {
            Side::You => {
                wait_for_the_ball(&mut sim);
                if let Some(spot) = to_match {
                    assert_eq!(feet(&sim), spot, "shot {shot}: the player matches from the CPU's spot");
                    assert!(!sim.world().resource::<PlayerTurn>().may_move);
                }
                throw_with_space(&mut sim)
            }
            Side::Cpu => {
                assert!(!sim.world().resource::<PlayerTurn>().may_throw, "the CPU's turn");
                frames(&mut sim, 3);
                assert!(
                    ball_in_the_air(&mut sim, Thrower::Cpu).is_none(),
                    "it waits on its spot first"
                );
                tap(&mut sim, KeyCode::Space);
                let speed = sim.world().resource::<Time<Virtual>>().relative_speed_f64();
                assert_eq!(speed, SKIP_SPEED, "Space skips the wait and speeds its ball");
                frames(&mut sim, 2);
                let ball = ball_in_the_air(&mut sim, Thrower::Cpu).expect("the CPU threw");
                let from = sim.world().get::<Shot>(ball).unwrap().release;
                if let Some(spot) = to_match {
                    assert!(
                        (DVec3::new(from.x, 0.0, from.z) - spot).length() < 1e-9,
                        "shot {shot}: the CPU matches from the player's spot"
                    );
                }
                ball
            }
        };
        script(&mut sim, ball, make);
        assert_eq!(until_called(&mut sim, ball), make, "shot {shot} went as scripted");
        frames(&mut sim, 2);
        let game = sim.world().resource::<HorseGame>().clone();
        assert_eq!(
            (game.rules.letters(Side::You), game.rules.letters(Side::Cpu)),
            (yours, cpus),
            "the letters after shot {shot}"
        );
        if side == Side::Cpu && game.rules.to_shoot() != Some(Side::Cpu) {
            let speed = sim.world().resource::<Time<Virtual>>().relative_speed_f64();
            assert_eq!(speed, 1.0, "real time again after the CPU's turn");
        }
    }
    let game = sim.world().resource::<HorseGame>().clone();
    assert_eq!(game.rules.winner(), Some(Side::You));
    assert_eq!(game.rules.phase, Phase::Over { winner: Side::You });
    assert_eq!(game.rules.shots, [8, 8]);
    assert!(
        sim.world().resource::<ModeLines>().news.contains("you beat the"),
        "the HUD says who won: {:?}",
        sim.world().resource::<ModeLines>().news
    );
    let score = sim.world().resource::<Score>().clone();
    assert_eq!(
        (score.attempts, score.made),
        (8, 6),
        "only the player's shots count in the score"
    );
    frames(&mut sim, 200);
    assert_eq!(state(&sim), GameState::Results);
}

/// Fails when a level's scatter is changed so that it makes other than what it is named by:
/// over 200 free throws each level makes its share within the 95% band of 200 throws.
#[test]
fn the_cpu_at_each_level_makes_its_share_of_200_free_throws() {
    let scene = builtin::hoop();
    for level in CpuLevel::ALL {
        let report = game::shots::run_shots(&scene, SPOTS[0], 200, 2026, level.shooting());
        let p = level.free_throw_percent() / 100.0;
        let band = 1.96 * (p * (1.0 - p) / 200.0).sqrt() * 100.0;
        let made = 100.0 * f64::from(report.made) / 200.0;
        assert!(
            (made - 100.0 * p).abs() <= band,
            "{}: {made}% made, named by {}% +- {band:.1}",
            level.name(),
            100.0 * p
        );
    }
}
