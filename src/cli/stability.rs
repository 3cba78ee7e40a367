//! `swish stability`: the predicted largest stable dt of each explicit method, and with
//! `--measure` the one found by running the scene.

use clap::Args;
use serde::Serialize;

use super::input::{CliError, prepare_scene};
use crate::lab;
use crate::physics::Integrator;
use crate::physics::stability::Mode;

#[derive(Debug, Args)]
pub struct StabilityArgs {
    /// A built-in scene (goal-net), a file name in assets/scenes, or a path to a RON file.
    #[arg(long)]
    pub scene: String,
    /// KEY=VALUE: ks=, kd= (every spring), mass= (every particle), gravity=X,Y,Z. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub settings: Vec<String>,
    /// Also find each method's critical dt by bisection on real runs (to 1%).
    #[arg(long)]
    pub measure: bool,
    /// Simulated seconds each measuring run lasts.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub horizon: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct Report {
    scene: String,
    stiffest_mode: Mode,
    most_damped_mode: Mode,
    horizon: Option<f64>,
    /// dt values in seconds; `null` for unbounded (implicit Euler) or not measured.
    methods: Vec<MethodReport>,
}

#[derive(Debug, Serialize)]
struct MethodReport {
    integrator: &'static str,
    predicted_dt_max: Option<f64>,
    measured_dt_max: Option<f64>,
}

pub fn run(args: &StabilityArgs) -> Result<(), CliError> {
    if !(args.horizon.is_finite() && args.horizon > 0.0) {
        return Err(CliError::Input(format!(
            "--horizon must be a positive number of seconds, got {}",
            args.horizon
        )));
    }
    let scene = prepare_scene(&args.scene, &args.settings, None, None)?;
    let prediction = lab::predict(&scene);
    // Where a method has no stable dt at all (explicit Euler without damping), start the
    // measurement from the smallest bound of the others.
    let fallback = Integrator::EXPLICIT
        .iter()
        .map(|&m| prediction.dt_max(m))
        .filter(|dt| *dt > 0.0)
        .fold(f64::INFINITY, f64::min);
    let measuring = args.measure && fallback.is_finite();
    let explicit = Integrator::ALL.iter().filter(|m| m.is_explicit()).count();
    let progress = if measuring {
        super::progress::bar(explicit as u64, "integrators")
    } else {
        indicatif::ProgressBar::hidden()
    };
    let methods = Integrator::ALL
        .into_iter()
        .map(|method| {
            let predicted = prediction.dt_max(method);
            let measured = (measuring && method.is_explicit()).then(|| {
                progress.set_message(format!("measuring {method}"));
                let guess = if predicted > 0.0 { predicted } else { fallback };
                let measured = lab::measure_critical_dt(&scene, method, guess, args.horizon, 0.01);
                progress.inc(1);
                measured
            });
            MethodReport {
                integrator: method.name(),
                predicted_dt_max: predicted.is_finite().then_some(predicted),
                measured_dt_max: measured.flatten(),
            }
        })
        .collect();
    progress.finish_and_clear();
    let report = Report {
        scene: scene.name.clone(),
        stiffest_mode: prediction.stiffest,
        most_damped_mode: prediction.most_damped,
        horizon: args.measure.then_some(args.horizon),
        methods,
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Runtime(e.to_string()))?
        );
    } else {
        print_table(&report, &scene);
    }
    Ok(())
}

fn print_table(report: &Report, scene: &crate::scene::SceneDescription) {
    let ms = |dt: Option<f64>| dt.map_or_else(|| "-".to_owned(), |dt| format!("{:.4} ms", dt * 1e3));
    println!(
        "scene {}: {} particles, {} springs, {} balls",
        report.scene,
        scene.particles.len(),
        scene.springs.len(),
        scene.balls.len()
    );
    for (label, mode) in [
        ("stiffest mode", report.stiffest_mode),
        ("most damped mode", report.most_damped_mode),
    ] {
        println!(
            "{label}: omega = {:.2} rad/s, damping c = {:.2} 1/s",
            mode.omega_sq.max(0.0).sqrt(),
            mode.damping
        );
    }
    println!();
    println!(
        "{:<18} {:>16} {:>16}",
        "integrator",
        "predicted dt_max",
        if report.horizon.is_some() { "measured" } else { "" }
    );
    for m in &report.methods {
        let predicted = match (m.integrator, m.predicted_dt_max) {
            (_, None) => "unbounded".to_owned(),
            (_, Some(0.0)) => "none stable".to_owned(),
            (_, dt) => ms(dt),
        };
        let measured = if report.horizon.is_some() && m.integrator != Integrator::ImplicitEuler.name() {
            ms(m.measured_dt_max)
        } else {
            String::new()
        };
        println!("{:<18} {:>16} {:>16}", m.integrator, predicted, measured);
    }
    if let Some(horizon) = report.horizon {
        println!("\nmeasured: the largest dt (to 1%) whose {horizon} s run stays finite and under 1000 m/s");
    }
}
