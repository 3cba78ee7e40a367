//! What the mode being played tells the rest of the game, without the rest knowing the mode:
//! what the player may do now ([`PlayerTurn`], which the controls and the hands read) and the
//! mode's own lines for the HUD ([`ModeLines`]).

use bevy::prelude::*;

/// What the player may do now. Free play and the challenge allow everything (the challenge's
/// buzzer stops throws on its own); Around the World and HORSE take one ball at a time, from
/// the spot the game puts the player on, and HORSE only on the player's turn.
#[derive(Resource, Reflect, Debug, Clone, Copy, PartialEq, Eq)]
#[reflect(Resource)]
pub struct PlayerTurn {
    /// A throw may leave the hands.
    pub may_throw: bool,
    /// The player may walk and jump between spots.
    pub may_move: bool,
}

impl Default for PlayerTurn {
    fn default() -> Self {
        Self::FREE
    }
}

impl PlayerTurn {
    pub const FREE: PlayerTurn = PlayerTurn {
        may_throw: true,
        may_move: true,
    };
}

/// In a mode that takes turns, a called shot stays in sight this long before the next shot is
/// taken (the ball drops through the net, or off the rim), s.
pub const TURN_CHANGE: f64 = 1.0;

/// The lines a mode with rules of its own shows on the HUD: where the game stands (at the top
/// right, in place of the challenge's clock) and what just happened in it (under the call-out).
/// Empty in free play and the challenge.
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct ModeLines {
    pub status: String,
    pub news: String,
}
