//! HORSE, as the playground game has it: the setter shoots from a spot of their choosing; if it
//! goes in, the other must make a shot from the same spot or take a letter. The setter goes on
//! setting until they miss, and then the other sets. Whoever has all of H-O-R-S-E loses.

use bevy::math::DVec3;
use bevy::prelude::*;

/// The word a loser spells.
pub const WORD: &str = "HORSE";

/// One of the two shooters.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The player (who sets first).
    You,
    /// The CPU shooter.
    Cpu,
}

impl Side {
    pub fn other(self) -> Side {
        match self {
            Side::You => Side::Cpu,
            Side::Cpu => Side::You,
        }
    }

    fn index(self) -> usize {
        match self {
            Side::You => 0,
            Side::Cpu => 1,
        }
    }
}

/// Whose shot it is, and what kind.
#[derive(Reflect, Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    /// The setter shoots from anywhere.
    Set,
    /// The setter made a shot from above `from` (a point on the floor): the other must match it.
    Match { from: DVec3 },
    /// One side has spelled the word.
    Over { winner: Side },
}

/// What a called shot did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Turn {
    /// The setter made it: the other must match it from `from`.
    Set { from: DVec3 },
    /// The setter missed: the other sets now.
    NoSet { next_setter: Side },
    /// Matched: no letter, and the setter sets again.
    Matched,
    /// Not matched: `to` takes a letter, and the setter sets again.
    Letter { to: Side },
    /// Not matched, and that was the last letter: `winner` wins.
    Won { winner: Side },
}

/// One game of HORSE.
#[derive(Resource, Reflect, Debug, Clone, PartialEq)]
#[reflect(Resource)]
pub struct Horse {
    /// Letters taken: the player's, the CPU's.
    letters: [usize; 2],
    pub setter: Side,
    pub phase: Phase,
    /// Shots taken by each: the player's, the CPU's.
    pub shots: [u32; 2],
}

impl Default for Horse {
    fn default() -> Self {
        Self::new(Side::You)
    }
}

impl Horse {
    /// A game in which `first` sets first.
    pub fn new(first: Side) -> Self {
        Self {
            letters: [0, 0],
            setter: first,
            phase: Phase::Set,
            shots: [0, 0],
        }
    }

    /// Who shoots next (`None` once it is over).
    pub fn to_shoot(&self) -> Option<Side> {
        match self.phase {
            Phase::Set => Some(self.setter),
            Phase::Match { .. } => Some(self.setter.other()),
            Phase::Over { .. } => None,
        }
    }

    /// The spot to match, if the next shot must match one.
    pub fn spot_to_match(&self) -> Option<DVec3> {
        match self.phase {
            Phase::Match { from } => Some(from),
            _ => None,
        }
    }

    pub fn winner(&self) -> Option<Side> {
        match self.phase {
            Phase::Over { winner } => Some(winner),
            _ => None,
        }
    }

    /// The letters `side` has taken: "" to "HORSE".
    pub fn letters(&self, side: Side) -> &'static str {
        &WORD[..self.letters[side.index()]]
    }

    /// The shot of whoever was to shoot was called, `made` or not, from above `from` (a point
    /// on the floor; a matching shot is from the spot to match).
    pub fn shot_called(&mut self, made: bool, from: DVec3) -> Option<Turn> {
        let shooter = self.to_shoot()?;
        self.shots[shooter.index()] += 1;
        let turn = match (self.phase, made) {
            (Phase::Set, true) => {
                self.phase = Phase::Match { from };
                Turn::Set { from }
            }
            (Phase::Set, false) => {
                self.setter = self.setter.other();
                Turn::NoSet {
                    next_setter: self.setter,
                }
            }
            (_, true) => {
                self.phase = Phase::Set;
                Turn::Matched
            }
            (_, false) => {
                self.letters[shooter.index()] += 1;
                if self.letters[shooter.index()] == WORD.len() {
                    self.phase = Phase::Over { winner: self.setter };
                    Turn::Won { winner: self.setter }
                } else {
                    self.phase = Phase::Set;
                    Turn::Letter { to: shooter }
                }
            }
        };
        Some(turn)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fails when a missed set is not passed on, a missed match gives no letter or gives it to
    /// the setter, the setter does not set again, or the fifth letter does not end the game.
    #[test]
    fn a_made_set_must_be_matched_and_the_fifth_letter_loses() {
        let (here, there) = (DVec3::new(1.0, 0.0, 5.0), DVec3::new(-3.0, 0.0, 4.0));
        let mut game = Horse::new(Side::You);
        assert_eq!(game.to_shoot(), Some(Side::You));
        assert_eq!(
            game.shot_called(false, here),
            Some(Turn::NoSet { next_setter: Side::Cpu })
        );
        assert_eq!(game.to_shoot(), Some(Side::Cpu), "a missed set passes the ball");
        assert_eq!(game.shot_called(true, there), Some(Turn::Set { from: there }));
        assert_eq!((game.to_shoot(), game.spot_to_match()), (Some(Side::You), Some(there)));
        assert_eq!(game.shot_called(false, there), Some(Turn::Letter { to: Side::You }));
        assert_eq!(game.letters(Side::You), "H");
        assert_eq!(game.to_shoot(), Some(Side::Cpu), "the setter sets again");
        assert_eq!(game.shot_called(true, there), Some(Turn::Set { from: there }));
        assert_eq!(game.shot_called(true, there), Some(Turn::Matched));
        assert_eq!(game.letters(Side::You), "H", "matched: no letter");
        assert_eq!(game.to_shoot(), Some(Side::Cpu));
        for letters in ["HO", "HOR", "HORS"] {
            game.shot_called(true, there);
            assert_eq!(game.shot_called(false, there), Some(Turn::Letter { to: Side::You }));
            assert_eq!(game.letters(Side::You), letters);
        }
        game.shot_called(true, there);
        assert_eq!(game.shot_called(false, there), Some(Turn::Won { winner: Side::Cpu }));
        assert_eq!((game.letters(Side::You), game.letters(Side::Cpu)), ("HORSE", ""));
        assert_eq!((game.winner(), game.to_shoot()), (Some(Side::Cpu), None));
        assert_eq!(game.shot_called(true, here), None, "nothing after the end");
        assert_eq!(game.shots, [7, 6]);
    }
}
