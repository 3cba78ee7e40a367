//! The system tests, one module per capability, in one test binary (one link of Bevy instead of
//! one per file). Each runs the physics in a minimal app (`swish::headless`), or the `swish`
//! binary itself (`cli`); `cargo test MODULE::` runs one capability, e.g. `cargo test stability::`.

mod common;

mod air;
mod cli;
mod contacts;
mod controls;
mod convergence;
mod ecs_model;
mod energy;
mod free_throw_study;
mod fuzz_scenes;
mod game_rules;
mod gamepad;
mod impacts;
mod modes;
mod momentum_and_determinism;
mod overlay;
mod play_app;
mod replay;
mod robustness;
mod save_file;
mod scene_files;
mod scoring_rules;
mod screens;
mod sleeping;
mod sound;
mod spin;
mod spring_mass_damper;
mod stability;
mod tunnelling;
mod xpbd;
