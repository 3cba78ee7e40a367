//! swish: a basketball-throwing game on Bevy whose net is a real mass-spring simulation, and a
//! small physics lab around it.
//!
//! - [`physics`]: the `PhysicsPlugin` (forces, integrators, stability prediction), no rendering.
//! - [`scene`]: scene files, their validation, and the built-in nets.
//! - [`headless`]: a minimal app around the physics plugin, stepped deterministically.
//! - [`game`]: the game's rules (spots, throws, scoring), without rendering or input.
//! - [`render`]: drawing the court, the net and the balls.
//! - [`play`]: the game in a window: its assembly (`PlayPlugin`), controls, HUD, screenshot mode.
//! - [`overlay`]: the F1 debug overlay (egui): inspector, picking, live tuning, stats.
//! - [`view`]: what the game's window shares with the overlay drawn over it (focus, camera,
//!   margins).
//! - [`cli`]: the `swish` command line.
//!
//! Every feature is a plugin struct (`PhysicsPlugin`, `GamePlugin`, `PlayPlugin`, ...), and its
//! parts are plugins of their own that it adds (`physics::step::StepPlugin`,
//! `render::net::NetPlugin`, ...).
//!
//! # Words
//! - **body**: anything with a position, a velocity and a mass in the solver: a particle or a
//!   ball. Particles come first in the solver's arrays, then balls.
//! - **particle**: a point mass of a net (`Particle`); a pinned one never moves.
//! - **ball**: a sphere with a radius (`Ball`), which collides with the static shapes, the other
//!   balls and the net's cords.
//! - **spring**: a Hooke spring with a damper along it between two particles (`Spring`), of one
//!   of three kinds: structural, shear, bending.
//! - **knot**: a net's particle, where its cords meet.
//! - **cord**: a net's structural spring, the string a ball collides with (`model.cords`), whether
//!   it is tension-only (the hoop nets') or two-way (the goal net's).
//! - **island**: what falls asleep and wakes as one: the net, or one ball (`physics::sleep::Island`).
//! - **tension-only**: a spring that only pulls (`Spring::tension_only`): slack when shorter than
//!   its rest length, its tension never below zero. The hoop nets' cords are.
//! - **the seed** (in comments): the computer-animation homework the project began from, with its
//!   goal net, its parameters (dt 1 ms, ks 2500, kd 50, 0.2 kg knots, restitution 0.5, friction
//!   0.3) and its Euler and RK4. Not the `--seed` of the shooter's scatter.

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
pub mod view;
