//! The results screen of the mode just played (egui): the challenge's points, Around the World's
//! time, HORSE's winner and letters; each with its numbers, the best, the shot chart of the
//! player's shots, and the buttons to play it again or go back to the title.

use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui::{Align2, Color32, RichText};

use super::flow::{Challenge, CurrentMode, GameState, MenuAction, Mode, ShotLog};
use super::horse::HorseGame;
use super::menus::{DrawnScreens, GOLD, big_button, paint_shot_chart, panel_frame, physical};
use super::save::BestScores;
use crate::game::around_the_world::{AroundTheWorld, clock_label};
use crate::game::horse::Side;

/// The results screen, drawn with egui (after `menus::MenusPlugin`, which adds egui).
pub struct ResultsPlugin;

impl Plugin for ResultsPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(
            EguiPrimaryContextPass,
            results_screen.run_if(in_state(GameState::Results)),
        );
    }
}

/// What the results show: a headline, a big line, whether it is a new best, and the lines under.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultsText {
    pub headline: String,
    pub big: String,
    pub new_best: bool,
    pub lines: Vec<String>,
}

/// The results of the challenge.
pub fn challenge_results(challenge: &Challenge, best: &BestScores) -> ResultsText {
    let tally = challenge.tally;
    ResultsText {
        headline: "Time!".into(),
        big: format!("{} points", tally.points),
        new_best: challenge.new_best,
        lines: vec![
            format!("made {} of {} ({:.0}%)", tally.made, tally.attempts, tally.percentage()),
            format!("swishes {}", tally.swishes),
            format!("best {}", best.challenge_points),
        ],
    }
}

/// The results of a game of Around the World.
pub fn around_the_world_results(game: &AroundTheWorld, best: &BestScores) -> ResultsText {
    ResultsText {
        headline: "Around the World!".into(),
        big: clock_label(game.seconds),
        new_best: game.new_best,
        lines: vec![
            format!(
                "{} {} for the five spots ({:.0}% made)",
                game.attempts,
                if game.attempts == 1 { "shot" } else { "shots" },
                crate::game::scoring::percentage(game.made, game.attempts)
            ),
            format!("best {}", best.around_the_world_seconds.map_or("-".into(), clock_label)),
        ],
    }
}

/// The results of a game of HORSE.
pub fn horse_results(game: &HorseGame) -> ResultsText {
    let rules = &game.rules;
    let letters = |side| match rules.letters(side) {
        "" => "no letters".to_owned(),
        some => some.to_owned(),
    };
    ResultsText {
        headline: format!("HORSE against the {}", game.level.title()),
        big: match rules.winner() {
            Some(Side::You) => "You win!".into(),
            Some(Side::Cpu) => "The CPU wins".into(),
            None => "Not finished".into(),
        },
        new_best: false,
        lines: vec![
            format!("you: {}   CPU: {}", letters(Side::You), letters(Side::Cpu)),
            format!("shots: you {}, the CPU {}", rules.shots[0], rules.shots[1]),
        ],
    }
}

/// The results of the mode last played.
#[derive(bevy::ecs::system::SystemParam)]
pub struct LastResults<'w> {
    mode: Res<'w, CurrentMode>,
    challenge: Res<'w, Challenge>,
    around_the_world: Res<'w, AroundTheWorld>,
    horse: Res<'w, HorseGame>,
    best: Res<'w, BestScores>,
}

impl LastResults<'_> {
    pub fn text(&self) -> ResultsText {
        match self.mode.0 {
            Mode::AroundTheWorld => around_the_world_results(&self.around_the_world, &self.best),
            Mode::Horse => horse_results(&self.horse),
            Mode::Challenge | Mode::FreePlay => challenge_results(&self.challenge, &self.best),
        }
    }
}

fn results_screen(
    mut contexts: EguiContexts,
    results: LastResults,
    log: Res<ShotLog>,
    mut actions: MessageWriter<MenuAction>,
    mut drawn: ResMut<DrawnScreens>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let text = results.text();
    let menu = egui::Area::new(egui::Id::new("swish results"))
        // At the left, as the pause menu: the court stays in sight.
        .anchor(Align2::LEFT_CENTER, [60.0, 0.0])
        .show(ctx, |ui| {
            panel_frame().show(ui, |ui| {
                ui.vertical_centered(|ui| {
                    ui.label(RichText::new(&text.headline).size(36.0).strong().color(GOLD));
                    ui.label(RichText::new(&text.big).size(60.0).strong().color(Color32::WHITE));
                    if text.new_best {
                        ui.label(RichText::new("NEW BEST!").size(30.0).strong().color(GOLD));
                    }
                    for line in &text.lines {
                        ui.label(RichText::new(line).size(21.0).color(Color32::WHITE));
                    }
                    ui.add_space(8.0);
                    paint_shot_chart(ui, &log.0, egui::vec2(300.0, 200.0));
                    ui.add_space(10.0);
                    if big_button(ui, "Play again  (Space)") {
                        actions.write(MenuAction::Restart);
                    }
                    if big_button(ui, "Title  (Esc)") {
                        actions.write(MenuAction::Title);
                    }
                });
            });
        });
    drawn.panel = Some(physical(menu.response.rect, ctx.pixels_per_point()));
    Ok(())
}
