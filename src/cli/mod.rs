//! The `swish` command line: `play` (the default) opens the game; `simulate` and `stability`
//! run headless.
//!
//! Exit codes: 0 success; 1 a run-time failure (a file that cannot be written); 2 bad input
//! (an invalid scene file, an unknown scene, a bad flag or value).

pub mod bench;
pub mod chart;
pub mod input;
pub mod play;
mod progress;
pub mod simulate;
pub mod stability;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use input::CliError;

#[derive(Debug, Parser)]
#[command(
    name = "swish",
    version,
    about = "A basketball net as a real mass-spring simulation, and a small physics lab around it"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Play the game in a window (the default).
    Play(play::PlayArgs),
    /// Run a scene headless and print its state as JSON.
    Simulate(Box<simulate::SimulateArgs>),
    /// Predict (and optionally measure) the largest stable dt of each explicit integrator.
    Stability(stability::StabilityArgs),
    /// Time every integrator on the ECS path and on plain arrays, and the scaling.
    Bench(bench::BenchArgs),
    /// Chart speed against accuracy: work-precision, the stability map, the net resolution study.
    Chart(chart::ChartArgs),
}

/// Parses the arguments, runs the command, and reports any error on stderr.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Simulate(args)) => simulate::run(&args),
        Some(Command::Stability(args)) => stability::run(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Chart(args)) => chart::run(&args),
        Some(Command::Play(args)) => play::run(&args),
        // `swish` alone is `swish play`, with play's defaults as its flags declare them.
        None => match Cli::parse_from(["swish", "play"]).command {
            Some(Command::Play(args)) => play::run(&args),
            _ => unreachable!("`swish play` parses as the play command"),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            let (CliError::Input(message) | CliError::Runtime(message)) = &error;
            eprintln!("swish: {message}");
            error.exit_code()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene;

    #[test]
    fn the_game_plays_the_net_the_resolution_study_chose_drawn_as_the_regulation_net() {
        use clap::Parser;
        let Some(Command::Play(args)) = Cli::parse_from(["swish", "play"]).command else {
            panic!("`swish play` is the play command");
        };
        assert_eq!(args.scene, scene::GAME_SCENE);
        let played = scene::load(&args.scene).unwrap();
        let net = played.hoop_nets[0];
        assert_eq!(net.mesh, scene::builtin::FINE_NET);
        let regulation = scene::nets::HoopNet::default();
        assert_eq!(net.drawn_cords, (regulation.loops, regulation.rows));
    }
}
