//! swish: a basketball-throwing game on Bevy whose net is a real mass-spring simulation, and a
//! small physics lab around it.
//!
//! - [`physics`]: the `PhysicsPlugin` (forces, integrators, stability prediction), no rendering.
//! - [`scene`]: scene files, their validation, and the built-in nets.
//! - [`headless`]: a minimal app around the physics plugin, stepped deterministically.
//! - [`cli`]: the `swish` command line.

pub mod cli;
pub mod headless;
pub mod lab;
pub mod physics;
pub mod scene;
