//! Around the World: the five spots in order, from the free-throw line to the corner three. A make
//! moves the shooter on to the next spot, a miss stays; the game is over at the last spot's make,
//! and its score is the time it took.

use bevy::prelude::*;

use super::spots::{SPOTS, Spot};

/// One game of Around the World.
#[derive(Resource, Reflect, Debug, Clone, Default, PartialEq)]
#[reflect(Resource)]
pub struct AroundTheWorld {
    /// The spot to make next (an index of [`SPOTS`]); `SPOTS.len()` once all are made.
    pub next_spot: usize,
    /// Seconds played so far (the clock stops at the last make).
    pub seconds: f64,
    pub attempts: u32,
    pub made: u32,
    /// The time beat the best there was before it (set when it finished).
    pub new_best: bool,
}

/// What a called shot did to the game.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Missed: shoot from the same spot again.
    Stay,
    /// Made: on to this spot (an index of [`SPOTS`]).
    MovedOn(usize),
    /// The last spot made: around the world.
    Finished,
}

impl AroundTheWorld {
    /// The spot to shoot from, until the game is over.
    pub fn spot(&self) -> Option<Spot> {
        SPOTS.get(self.next_spot).copied()
    }

    pub fn finished(&self) -> bool {
        self.next_spot >= SPOTS.len()
    }

    /// Runs the clock `dt` seconds, unless it is over.
    pub fn tick(&mut self, dt: f64) {
        if !self.finished() {
            self.seconds += dt;
        }
    }

    /// A shot from the current spot was called, `made` or not.
    pub fn shot_called(&mut self, made: bool) -> Progress {
        if self.finished() {
            return Progress::Finished;
        }
        self.attempts += 1;
        if !made {
            return Progress::Stay;
        }
        self.made += 1;
        self.next_spot += 1;
        if self.finished() {
            Progress::Finished
        } else {
            Progress::MovedOn(self.next_spot)
        }
    }

    /// Settles the best time (`None`: none yet) with this finished game's: the new best, and
    /// whether this game set it. A game not finished changes nothing.
    pub fn settle_best(&mut self, best: Option<f64>) -> Option<f64> {
        self.new_best = self.finished() && best.is_none_or(|b| self.seconds < b);
        if self.new_best { Some(self.seconds) } else { best }
    }
}

/// `seconds` as minutes and seconds to a tenth: `1:05.3`.
pub fn clock_label(seconds: f64) -> String {
    let tenths = (seconds.max(0.0) * 10.0).round() as u64;
    format!("{}:{:02}.{}", tenths / 600, (tenths / 10) % 60, tenths % 10)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fails when a miss moves the shooter on, a make does not, the clock runs after the end, or
    /// a slower time replaces the best.
    #[test]
    fn a_make_moves_on_a_miss_stays_and_the_last_make_stops_the_clock() {
        let mut game = AroundTheWorld::default();
        assert_eq!(game.spot(), Some(SPOTS[0]));
        game.tick(2.0);
        assert_eq!(game.shot_called(false), Progress::Stay);
        assert_eq!(game.spot(), Some(SPOTS[0]), "a miss stays");
        assert_eq!(game.shot_called(true), Progress::MovedOn(1));
        for spot in 2..SPOTS.len() {
            assert_eq!(game.shot_called(true), Progress::MovedOn(spot));
        }
        game.tick(3.0);
        assert_eq!(game.shot_called(false), Progress::Stay);
        assert_eq!(game.shot_called(true), Progress::Finished);
        assert!(game.finished() && game.spot().is_none());
        game.tick(10.0);
        assert_eq!(game.seconds, 5.0, "the clock stops at the last make");
        assert_eq!((game.made, game.attempts), (5, 7));
        assert_eq!(game.shot_called(true), Progress::Finished, "nothing after the end");
        assert_eq!(game.attempts, 7);

        assert_eq!(game.settle_best(None), Some(5.0));
        assert!(game.new_best);
        assert_eq!(game.settle_best(Some(4.0)), Some(4.0), "a slower time is no best");
        assert!(!game.new_best);
        let unfinished = &mut AroundTheWorld::default();
        assert_eq!(unfinished.settle_best(None), None);
        assert_eq!(clock_label(65.34), "1:05.3");
        assert_eq!(clock_label(9.96), "0:10.0");
    }
}
