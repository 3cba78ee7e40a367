//! The whole `swish simulate` command timed as a user waits for it, beside the textbook RK4.

use std::time::Instant;

use serde::Serialize;

use super::timing::median;
use crate::physics::Integrator;
use crate::scene;

/// A whole `swish simulate` process, as a user waits for it: its wall time and its simulated
/// seconds per wall second.
#[derive(Debug, Clone, Serialize)]
pub struct CommandTiming {
    /// The command line after `swish`, or what else was timed.
    pub what: String,
    /// Median wall time over the rounds, seconds.
    pub wall_s: f64,
    /// Simulated seconds per wall second at the median.
    pub realtime_factor: f64,
}

/// `swish simulate` on the goal net (RK4 at 1 ms) timed whole, beside the textbook RK4 of the
/// same net for as many steps, in turns.
#[derive(Debug, Clone, Serialize)]
pub struct WholeCommand {
    pub simulated_s: f64,
    pub rounds: usize,
    /// The defaults, `--threads 1`, and pinned to one core (`taskset -c 0`, where the machine has it).
    pub commands: Vec<CommandTiming>,
    /// The textbook RK4's steps in this process, one thread.
    pub naive: CommandTiming,
    /// The textbook RK4's time over the pinned command's (the `--threads 1` one's without taskset).
    pub one_core_speedup: f64,
    /// Whether every command wrote the same state, byte for byte.
    pub same_bytes: bool,
}

/// [`WholeCommand`]: `rounds` rounds, each running `swish simulate` on the goal net for
/// `simulated_s` with the defaults, with `--threads 1` and under `taskset -c 0`, then the textbook
/// RK4 for as many steps; `None` unless this process is the `swish` program.
pub fn time_whole_command(simulated_s: f64, rounds: usize) -> Option<WholeCommand> {
    let swish = std::env::current_exe().ok()?;
    if swish.file_stem().is_none_or(|name| name != "swish") {
        return None;
    }
    let dt = 0.001;
    let steps = (simulated_s / dt).round() as u64;
    let time = format!("{simulated_s}");
    let args = [
        "simulate",
        "--scene",
        "goal-net",
        "--integrator",
        "rk4",
        "--dt",
        "0.001",
        "--time",
        &time,
    ];
    let pinned = std::process::Command::new("taskset")
        .args(["-c", "0", "true"])
        .status()
        .is_ok_and(|s| s.success());
    let mut ways: Vec<(String, std::process::Command)> = Vec::new();
    let command = |program: &std::path::Path, extra: &[&str]| {
        let mut command = std::process::Command::new(program);
        command.args(extra).args(args).stderr(std::process::Stdio::null());
        command
    };
    ways.push((args.join(" "), command(&swish, &[])));
    let mut threads_1 = command(&swish, &[]);
    threads_1.args(["--threads", "1"]);
    ways.push((format!("{} --threads 1", args.join(" ")), threads_1));
    if pinned {
        let mut under = std::process::Command::new("taskset");
        under
            .args(["-c", "0"])
            .arg(&swish)
            .args(args)
            .stderr(std::process::Stdio::null());
        ways.push((format!("(taskset -c 0) {}", args.join(" ")), under));
    }
    let scene = scene::built_in("goal-net").expect("built in");
    let start = crate::lab::work_precision::initial_solver(&crate::lab::with_method(&scene, Integrator::Rk4, dt));
    let mut samples = vec![Vec::new(); ways.len() + 1];
    let mut outputs: Vec<Vec<u8>> = Vec::new();
    for _ in 0..rounds.max(1) {
        for ((_, command), samples) in ways.iter_mut().zip(&mut samples) {
            let started = Instant::now();
            let output = command.output().ok()?;
            samples.push(started.elapsed().as_secs_f64());
            if !output.status.success() {
                return None;
            }
            outputs.push(output.stdout);
        }
        let mut naive = crate::lab::naive::NaiveRk4::of(&start);
        let started = Instant::now();
        for _ in 0..steps {
            naive.step(dt);
        }
        samples
            .last_mut()
            .expect("the naive run's")
            .push(started.elapsed().as_secs_f64());
    }
    let timing = |what: String, samples: Vec<f64>| {
        let wall_s = median(samples);
        CommandTiming {
            what,
            wall_s,
            realtime_factor: simulated_s / wall_s,
        }
    };
    let mut samples = samples.into_iter();
    let commands: Vec<CommandTiming> = ways
        .into_iter()
        .map(|(what, _)| timing(what, samples.next().expect("a way's samples")))
        .collect();
    let naive = timing(format!("textbook RK4 of the goal net, {steps} steps"), samples.next()?);
    let one_core = commands.last().expect("the one-core command").wall_s;
    Some(WholeCommand {
        simulated_s,
        rounds: rounds.max(1),
        one_core_speedup: naive.wall_s / one_core,
        commands,
        naive,
        same_bytes: outputs.windows(2).all(|pair| pair[0] == pair[1]),
    })
}
