//! `swish simulate`: runs a scene headless for a number of steps (or seconds) and writes the
//! state as JSON, or as JSON Lines every K steps.

use std::io::Write;

use clap::Args;

use super::input::{CliError, prepare_scene};
use crate::game::shooting::ShotNoise;
use crate::game::shots::Shooting;
use crate::game::spots::{SPOTS, Spot};
use crate::headless::HeadlessSim;

#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("length").required(true).args(["steps", "time", "shots"]))]
pub struct SimulateArgs {
    /// A built-in scene (goal-net), a file name in assets/scenes, or a path to a RON file.
    #[arg(long)]
    pub scene: String,
    /// The time integrator (default: the scene's).
    #[arg(long, value_parser = super::input::integrator_value())]
    pub integrator: Option<crate::physics::Integrator>,
    /// The physics step in seconds (default: the scene's).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// XPBD's substeps per step, 1 to 1000 (default: the scene's; with `--integrator xpbd`).
    #[arg(long)]
    pub substeps: Option<u32>,
    /// How many physics steps to run.
    #[arg(long)]
    pub steps: Option<u64>,
    /// How many simulated seconds to run (rounded to whole steps).
    #[arg(long, allow_hyphen_values = true)]
    pub time: Option<f64>,
    /// KEY=VALUE: ks=, kd= (every spring), mass= (every particle), gravity=X,Y,Z. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub settings: Vec<String>,
    /// Write to this file instead of standard output.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Write JSON Lines: the state at step 0, every K steps, and at the end.
    #[arg(long, value_name = "K")]
    pub every: Option<u64>,
    /// The spring loop's kernel: portable, avx2 or avx512 (the fastest this CPU has unless
    /// given; every kernel gives the same result bit for bit).
    #[arg(long, value_name = "KERNEL", value_parser = clap::builder::ValueParser::new(|name: &str| name.parse::<crate::physics::springs::SpringKernel>()))]
    pub spring_kernel: Option<crate::physics::springs::SpringKernel>,
    /// Threads for the spring loop of a net of 6000 springs or more (the goal net): 1 or 2 (the
    /// default; the same result bit for bit).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=2))]
    pub threads: Option<u32>,
    /// Throw this many shots (one after another) and print what happened, instead of a state.
    #[arg(long)]
    pub shots: Option<u32>,
    /// Seed of the shooter's scatter: the same seed gives the same shots.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where the shots come from.
    #[arg(long = "from", value_name = "SPOT", default_value = "free-throw",
          value_parser = clap::builder::PossibleValuesParser::new(SPOTS.map(|spot| spot.name)))]
    pub from: String,
    /// The shooter's scatter, one standard deviation each: DEGREES,PERCENT (the launch and side
    /// angles, and the speed) or LAUNCH_DEG,SIDE_DEG,PERCENT.
    #[arg(long, value_name = "DEG,PCT", default_value = "0.5,1")]
    pub noise: String,
    /// Throw as the game's CPU opponent at this level throws: its scatter instead of --noise
    /// (with --shots).
    #[arg(long, value_name = "LEVEL", conflicts_with = "noise",
          value_parser = clap::builder::PossibleValuesParser::new(crate::game::cpu::CpuLevel::ALL.map(|level| level.name())))]
    pub cpu: Option<String>,
    /// Backspin at release, revolutions per second, 0 to 8 (default 3; with --shots).
    #[arg(long, value_name = "REV_PER_S", allow_hyphen_values = true)]
    pub spin: Option<f64>,
    /// Launch angle, degrees above the horizontal (the speed is solved for it; default: the arc
    /// entering the rim at 45 degrees; with --shots).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub angle: Option<f64>,
    /// Launch speed, m/s, 5 to 12 (the power meter's span), with --angle: the throw leaves at
    /// this speed and angle, straight at the basket, and nothing is solved (with --shots).
    #[arg(long, value_name = "M_PER_S", allow_hyphen_values = true)]
    pub speed: Option<f64>,
    /// Release the ball this high above the floor, m, 1.5 to 3 (default 2.2, the game's; with
    /// --shots).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub release_height: Option<f64>,
    /// Aim this far past the rim's centre, m, along the line to the basket (negative: short of
    /// it; default 0; with --shots).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub aim_offset: Option<f64>,
    /// Turn the aimed throw this far to the shooter's left, degrees, -10 to 10 (negative: to the
    /// right; default 0; with --shots).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub side_angle: Option<f64>,
    /// Draw the shot chart (the court from above, each shot's spot and outcome) to this file,
    /// .png or .svg (with --shots).
    #[arg(long, value_name = "FILE")]
    pub chart: Option<std::path::PathBuf>,
}

/// The aim offsets `--aim-offset` takes, m: within the rim's inner radius of its centre.
pub const AIM_OFFSET_RANGE: std::ops::RangeInclusive<f64> = -0.2..=0.2;
/// The release heights `--release-height` takes, m.
pub const RELEASE_HEIGHT_RANGE: std::ops::RangeInclusive<f64> = 1.5..=3.0;
/// The launch speeds `--speed` takes, m/s: the power meter's.
pub const LAUNCH_SPEED_RANGE: std::ops::RangeInclusive<f64> =
    crate::game::shooting::MIN_THROW_SPEED..=crate::game::shooting::MAX_THROW_SPEED;
/// The side angles `--side-angle` takes, degrees.
pub const SIDE_ANGLE_RANGE: std::ops::RangeInclusive<f64> = -10.0..=10.0;
/// The launch angles `--angle` takes, degrees.
pub const LAUNCH_ANGLE_RANGE: std::ops::RangeInclusive<f64> = 20.0..=80.0;

pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let mut scene = prepare_scene(&args.scene, &args.settings, args.integrator, args.dt)?;
    if let Some(substeps) = args.substeps {
        let allowed = 1..=crate::physics::integrators::xpbd::MAX_SUBSTEPS;
        if !allowed.contains(&substeps) {
            return Err(CliError::Input(format!(
                "--substeps must be from 1 to {}, got {substeps}",
                allowed.end()
            )));
        }
        scene.xpbd_substeps = substeps;
    }
    if let Some(shots) = args.shots {
        if args.spring_kernel.is_some() || args.threads.is_some() {
            return Err(CliError::Input(
                "--spring-kernel and --threads set how a state run sums its springs; --shots runs \
                 the hoop's net with the defaults"
                    .into(),
            ));
        }
        return run_shots(args, &scene, shots);
    }
    if args.spin.is_some()
        || args.angle.is_some()
        || args.speed.is_some()
        || args.aim_offset.is_some()
        || args.side_angle.is_some()
        || args.release_height.is_some()
        || args.chart.is_some()
        || args.cpu.is_some()
    {
        return Err(CliError::Input(
            "--spin, --angle, --speed, --aim-offset, --side-angle, --release-height, --cpu and \
             --chart describe the shooter and its shots: they need --shots"
                .into(),
        ));
    }
    let steps = match (args.steps, args.time) {
        (Some(steps), _) => steps,
        (None, Some(time)) if time.is_finite() && time >= 0.0 => (time / scene.dt).round() as u64,
        (None, Some(time)) => {
            return Err(CliError::Input(format!(
                "--time must be a non-negative number of seconds, got {time}"
            )));
        }
        (None, None) => unreachable!("clap requires --steps, --time or --shots"),
    };
    if args.every == Some(0) {
        return Err(CliError::Input("--every must be at least 1".into()));
    }

    let mut out: Box<dyn Write> = match &args.out {
        Some(path) => {
            Box::new(std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| {
                CliError::Runtime(format!("cannot write {}: {e}", path.display()))
            })?))
        }
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let mut write = |sim: &HeadlessSim, pretty: bool| -> Result<(), CliError> {
        let snapshot = sim.snapshot();
        let text = if pretty {
            serde_json::to_string_pretty(&snapshot)
        } else {
            serde_json::to_string(&snapshot)
        };
        let text = text.map_err(|e| CliError::Runtime(e.to_string()))?;
        writeln!(out, "{text}").map_err(|e| CliError::Runtime(format!("cannot write the output: {e}")))
    };

    let mut sim = HeadlessSim::new(&scene);
    if let Some(kernel) = args.spring_kernel {
        sim.settings_mut().spring_kernel = kernel;
    }
    if let Some(threads) = args.threads {
        sim.settings_mut().force_threads = threads;
    }
    match args.every {
        None => {
            sim.run_steps(steps);
            write(&sim, true)?;
        }
        Some(every) => {
            write(&sim, false)?;
            let mut done = 0;
            while done < steps && sim.is_stable() {
                let chunk = every.min(steps - done);
                let ran = sim.run_steps(chunk);
                done += chunk;
                write(&sim, false)?;
                if ran < chunk {
                    break; // blown up: the last line says so
                }
            }
        }
    }
    Ok(())
}

/// `--shots N`: throws N shots through the same physics and scoring code and prints the tally.
fn run_shots(args: &SimulateArgs, scene: &crate::scene::SceneDescription, shots: u32) -> Result<(), CliError> {
    let spot = Spot::named(&args.from).ok_or_else(|| {
        let names: Vec<_> = SPOTS.iter().map(|s| s.name).collect();
        CliError::Input(format!(
            "--from: unknown spot `{}` (spots: {})",
            args.from,
            names.join(", ")
        ))
    })?;
    let shooting = shooting(args)?;
    if let Some(path) = &args.chart {
        let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        if !matches!(extension.as_deref(), Some("png" | "svg")) {
            return Err(CliError::Input(format!(
                "--chart: `{}` must end in .png or .svg",
                path.display()
            )));
        }
    }
    let progress = super::progress::bar(shots.into(), "shots");
    let mut charted = Vec::new();
    let report = crate::game::shots::run_shots_with_progress(scene, spot, shots, args.seed, shooting, |done, shot| {
        progress.set_position(done.into());
        charted.push(crate::lab::shot_chart::ChartedShot {
            release: shot.release,
            made: shot.made,
        });
    });
    progress.finish_and_clear();
    if let Some(path) = &args.chart {
        let title = format!("{} shots from the {}: {} made", report.shots, report.spot, report.made);
        let chart = crate::lab::shot_chart::shot_chart(&title, &charted);
        crate::lab::plot::write_chart_file(&chart, path).map_err(CliError::Runtime)?;
    }
    let text = serde_json::to_string_pretty(&report).map_err(|e| CliError::Runtime(e.to_string()))?;
    match &args.out {
        Some(path) => std::fs::write(path, text + "\n")
            .map_err(|e| CliError::Runtime(format!("cannot write {}: {e}", path.display()))),
        None => {
            println!("{text}");
            Ok(())
        }
    }
}

/// The shooter `--noise`, `--spin`, `--angle`, `--speed`, `--aim-offset`, `--side-angle` and
/// `--release-height` describe, each checked.
fn shooting(args: &SimulateArgs) -> Result<Shooting, CliError> {
    if args.speed.is_some() && args.angle.is_none() {
        return Err(CliError::Input(
            "--speed needs --angle: a throw given its speed leaves at the angle given".into(),
        ));
    }
    if args.speed.is_some() && args.aim_offset.is_some() {
        return Err(CliError::Input(
            "--aim-offset moves the point a throw is solved for; with --angle and --speed nothing \
             is solved"
                .into(),
        ));
    }
    let within = |name: &str, value: f64, range: std::ops::RangeInclusive<f64>, unit: &str| {
        if range.contains(&value) {
            Ok(value)
        } else {
            Err(CliError::Input(format!(
                "--{name} must be from {} to {} {unit}, got {value}",
                range.start(),
                range.end()
            )))
        }
    };
    let noise = match &args.cpu {
        Some(name) => crate::game::cpu::CpuLevel::named(name)
            .ok_or_else(|| CliError::Input(format!("--cpu: no level named `{name}`")))?
            .noise(),
        None => parse_noise(&args.noise).map_err(CliError::Input)?,
    };
    Ok(Shooting {
        spin: within(
            "spin",
            args.spin.unwrap_or(crate::game::DEFAULT_RELEASE_SPIN),
            crate::game::RELEASE_SPIN_RANGE,
            "rev/s",
        )?,
        launch_angle: args
            .angle
            .map(|angle| within("angle", angle, LAUNCH_ANGLE_RANGE, "degrees"))
            .transpose()?,
        launch_speed: args
            .speed
            .map(|speed| within("speed", speed, LAUNCH_SPEED_RANGE, "m/s"))
            .transpose()?,
        aim_offset: within("aim-offset", args.aim_offset.unwrap_or(0.0), AIM_OFFSET_RANGE, "m")?,
        side_angle: within(
            "side-angle",
            args.side_angle.unwrap_or(0.0),
            SIDE_ANGLE_RANGE,
            "degrees",
        )?,
        release_height: within(
            "release-height",
            args.release_height.unwrap_or(crate::game::spots::RELEASE_HEIGHT),
            RELEASE_HEIGHT_RANGE,
            "m",
        )?,
        ..Shooting::with_noise(noise)
    })
}

/// `DEGREES,PERCENT` (the same scatter in the launch and side angles) or
/// `LAUNCH_DEGREES,SIDE_DEGREES,PERCENT`, each finite and not negative.
pub fn parse_noise(text: &str) -> Result<ShotNoise, String> {
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|v| v.is_finite() && *v >= 0.0))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("--noise: `{text}` has a part that is not a number, or is negative"))?;
    match parts[..] {
        [angle, speed] => Ok(ShotNoise::even(angle, speed)),
        [angle, side, speed] => Ok(ShotNoise {
            angle_degrees: angle,
            side_degrees: side,
            speed_percent: speed,
        }),
        _ => Err(format!(
            "--noise: `{text}` is not DEGREES,PERCENT or LAUNCH_DEGREES,SIDE_DEGREES,PERCENT"
        )),
    }
}
