//! `swish chart [--out DIR]`: the work-precision charts, the stability map and the net
//! resolution study, as SVG and PNG with their CSV (see `lab::charts`).

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::lab::charts::{ChartPlan, STUDIES, make_charts};

#[derive(Debug, Args)]
pub struct ChartArgs {
    /// Where the charts go.
    #[arg(long, default_value = "target/charts")]
    pub out: PathBuf,
    /// Tiny versions of every study (seconds, not minutes): a smoke test of the same code.
    #[arg(long)]
    pub quick: bool,
    /// Print the whole report as JSON at the end.
    #[arg(long)]
    pub json: bool,
    /// Run one study only: work-precision, stability or resolution.
    #[arg(long)]
    pub only: Option<String>,
}

pub fn run(args: &ChartArgs) -> Result<(), CliError> {
    let mut plan = if args.quick {
        ChartPlan::quick()
    } else {
        ChartPlan::full()
    };
    if let Some(only) = &args.only {
        if !STUDIES.contains(&only.as_str()) {
            return Err(CliError::Input(format!(
                "--only must be one of {}, got {only:?}",
                STUDIES.join(", ")
            )));
        }
        plan.only = Some(only.clone());
    }
    let report = make_charts(&plan, &args.out, |line| eprintln!("{line}")).map_err(CliError::Runtime)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Runtime(e.to_string()))?
        );
        return Ok(());
    }
    for study in &report.work_precision {
        println!(
            "work-precision {}: reference change on halving {:.2e} m; a {:.0e} m nudge grows to {:.2e} m; observed orders: {}",
            study.system,
            study.reference_change,
            crate::lab::work_precision::NUDGE,
            study.nudge_growth,
            study
                .slopes
                .iter()
                .map(|(m, s)| format!("{} {s:.2}", m.name()))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if let Some(r) = &report.resolution {
        let finest = r.config.meshes.last().copied().unwrap_or_default();
        let verdict = if r.chosen == finest {
            "none coarser than the finest".to_owned()
        } else {
            format!("{} x {}", r.chosen.0, r.chosen.1)
        };
        println!(
            "net resolution: coarsest mesh within {:.0}% of the finest: {verdict} ({}); the finest at half the dt: {:.1}%",
            r.config.tolerance * 100.0,
            r.runs
                .iter()
                .map(|m| format!("{}x{} {:.1}%", m.loops, m.rows, m.difference * 100.0))
                .collect::<Vec<_>>()
                .join(", "),
            r.finest_at_half_dt.difference * 100.0
        );
    }
    println!(
        "wrote {} files to {} in {:.0} s",
        report.files.len(),
        args.out.display(),
        report.seconds
    );
    Ok(())
}
