//! swish: a basketball-throwing game on Bevy whose net is a real mass-spring simulation, and a
//! small physics lab around it.
//!
//! - [`physics`]: the `PhysicsPlugin` (forces, integrators, stability prediction), no rendering.
//! - [`scene`]: scene files, their validation, and the built-in nets.
//! - [`headless`]: a minimal app around the physics plugin, stepped deterministically.
//! - [`game`]: the game's rules (spots, throws, scoring), without rendering.
//! - [`render`], [`play`]: the window: drawing, and the game app with its screenshot mode.
//! - [`overlay`]: the F1 debug overlay (egui): inspector, picking, live tuning, stats.
//! - [`cli`]: the `swish` command line.

// The solver's loops index several parallel arrays at once; an index reads clearer there than a
// zip of five iterators.
#![allow(clippy::needless_range_loop)]

pub mod cli;
pub mod game;
pub mod headless;
pub mod lab;
pub mod overlay;
pub mod physics;
pub mod play;
pub mod render;
pub mod scene;
