//! `swish chart [--out DIR]`: the work-precision charts, the stability map, the net resolution
//! study, the free-throw study and its success region, as SVG and PNG with their CSV (see `lab::charts`).

use std::path::PathBuf;

use clap::Args;

use super::input::CliError;
use crate::lab::charts::{ChartPlan, Study, make_charts};
use crate::lab::free_throw::FreeThrowStudy;
use crate::lab::resolution::ResolutionStudy;
use crate::lab::success_region::SuccessRegion;
use crate::lab::work_precision::WorkPrecision;
use crate::scene::nets::HoopNet;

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
    /// Run one study only.
    #[arg(long, value_enum)]
    pub only: Option<Study>,
    /// The resolution study's meshes, loops x rows, coarse to fine, the last the reference:
    /// for example `12x8,24x16,48x32,64x42` (default: 6x4 up to 48x32).
    #[arg(long, value_delimiter = ',')]
    pub meshes: Option<Vec<String>>,
}

/// Reads `LOOPSxROWS` meshes (within `HoopNet::LOOPS` and `HoopNet::ROWS`, as a scene file's
/// `HoopNet`), at least two, each finer than the one before it.
pub fn parse_meshes(texts: &[String]) -> Result<Vec<(u32, u32)>, String> {
    let mut meshes: Vec<(u32, u32)> = Vec::new();
    for text in texts {
        let bad = || format!("--meshes: `{text}` is not LOOPSxROWS (for example 12x8)");
        let (loops, rows) = text.trim().split_once('x').ok_or_else(bad)?;
        let (loops, rows): (u32, u32) = (loops.parse().map_err(|_| bad())?, rows.parse().map_err(|_| bad())?);
        let (loop_range, row_range) = (HoopNet::LOOPS, HoopNet::ROWS);
        if !loop_range.contains(&loops) || !row_range.contains(&rows) {
            return Err(format!(
                "--meshes: `{text}` needs {} to {} loops and {} to {} rows",
                loop_range.start(),
                loop_range.end(),
                row_range.start(),
                row_range.end()
            ));
        }
        if let Some(&(last_loops, last_rows)) = meshes.last()
            && (loops < last_loops || rows < last_rows || (loops, rows) == (last_loops, last_rows))
        {
            return Err(format!(
                "--meshes: `{text}` is not finer than {last_loops}x{last_rows}: list them coarse to fine, the reference last"
            ));
        }
        meshes.push((loops, rows));
    }
    if meshes.len() < 2 {
        return Err("--meshes: give at least two meshes, the finest last (it is the reference)".into());
    }
    Ok(meshes)
}

pub fn run(args: &ChartArgs) -> Result<(), CliError> {
    let mut plan = if args.quick {
        ChartPlan::quick()
    } else {
        ChartPlan::full()
    };
    plan.only = args.only;
    if let Some(meshes) = &args.meshes {
        plan.resolution.meshes = parse_meshes(meshes).map_err(CliError::Input)?;
    }
    let progress = super::progress::spinner();
    let report = make_charts(&plan, &args.out, |step| {
        progress.inc(1);
        progress.set_message(step.to_owned());
    });
    progress.finish_and_clear();
    let report = report.map_err(CliError::Runtime)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Runtime(e.to_string()))?
        );
        return Ok(());
    }
    print_work_precision(&report.work_precision);
    if let Some(study) = &report.resolution {
        print_resolution(study);
    }
    if let Some(study) = &report.free_throw {
        print_free_throws(study);
    }
    if let Some(region) = &report.success_region {
        print_success_region(region);
    }
    println!(
        "wrote {} files to {} in {:.0} s",
        report.files.len(),
        args.out.display(),
        report.seconds
    );
    Ok(())
}

/// Each system's work-precision line: how sure its reference is, and each method's order.
fn print_work_precision(studies: &[WorkPrecision]) {
    for study in studies {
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
}

/// The coarsest mesh within the tolerance, and the ball's exit from each mesh.
fn print_resolution(r: &ResolutionStudy) {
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
    println!(
        "net resolution: the ball's velocity as it leaves the net, off the finest's: {}",
        r.runs
            .iter()
            .map(|m| match m.ball_exit {
                Some((t, v)) => format!(
                    "{}x{} {:.2}% ({:.3} m/s at {t:.3} s)",
                    m.loops,
                    m.rows,
                    m.ball_exit_difference * 100.0,
                    v.length()
                ),
                None => format!("{}x{} still in the net", m.loops, m.rows),
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
}

/// The free throws made by launch angle, what backspin adds, the best angle, the aim point.
fn print_free_throws(study: &FreeThrowStudy) {
    let line = |spin: f64| {
        study
            .by_angle
            .iter()
            .filter(|p| p.spin == spin)
            .map(|p| {
                format!(
                    "{} {:.1}% ({:.1} to {:.1})",
                    p.angle_degrees, p.percent, p.percent_low, p.percent_high
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    for &spin in &study.config.spins {
        println!(
            "free throws, {spin} rev/s backspin, made by launch angle (deg), with 95% intervals: {}",
            line(spin)
        );
    }
    let gains = study.spin_gains();
    if !gains.is_empty() {
        println!(
            "free throws, what the backspin adds by launch angle (deg: points, paired 95% interval): {}",
            gains
                .iter()
                .map(|(angle, gain)| format!("{angle} {:+.1} ({:+.1} to {:+.1})", gain.points, gain.low, gain.high))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    for peak in &study.peaks {
        let show = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.1}"));
        println!(
            "free throws, {} rev/s backspin: the best launch angle fitted to {:?} deg: {} deg (95%: {} to {})",
            peak.spin,
            peak.fitted_to,
            show(peak.angle),
            show(peak.low),
            show(peak.high)
        );
    }
    println!(
        "free throws at {} deg, made by aim point past the rim's centre (cm), with 95% intervals: {}",
        study.best_angle,
        study
            .by_offset
            .iter()
            .map(|p| format!(
                "{:+.1} {:.1}% ({:.1} to {:.1})",
                100.0 * p.aim_offset,
                p.percent,
                p.percent_low,
                p.percent_high
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
}

/// The widest band of speeds that go in, for each backspin.
fn print_success_region(region: &SuccessRegion) {
    for &spin in &region.config.spins {
        let widest = region.bands.iter().filter(|b| b.spin == spin).fold(
            None::<&crate::lab::success_region::RegionBand>,
            |best, b| match best {
                Some(best) if best.made_width >= b.made_width => Some(best),
                _ => Some(b),
            },
        );
        if let Some(b) = widest {
            println!(
                "success region, {spin} rev/s backspin: widest band of speeds that go in at {} deg, {:.2} m/s ({} to {} m/s)",
                b.angle_degrees,
                b.made_width,
                b.slowest_made.map_or("-".into(), |v| format!("{v:.2}")),
                b.fastest_made.map_or("-".into(), |v| format!("{v:.2}"))
            );
        }
    }
    if region.makes_at_the_edge > 0 {
        println!(
            "success region: {} makes at the edge of the speeds scanned: the region reaches past the scan",
            region.makes_at_the_edge
        );
    }
}

#[cfg(test)]
mod tests {
    use super::parse_meshes;

    fn texts(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn meshes_are_read_coarse_to_fine() {
        assert_eq!(
            parse_meshes(&texts(&["12x8", " 24x16", "64x42"])),
            Ok(vec![(12, 8), (24, 16), (64, 42)])
        );
    }

    #[test]
    fn bad_meshes_are_named() {
        for (list, words) in [
            (&["12x8", "24-16"][..], "`24-16` is not LOOPSxROWS"),
            (&["12x8", "ax16"][..], "`ax16` is not LOOPSxROWS"),
            (&["2x8", "24x16"][..], "3 to 200 loops"),
            (&["12x8", "24x0"][..], "1 to 200 rows"),
            (&["24x16", "12x8"][..], "`12x8` is not finer than 24x16"),
            (&["12x8", "12x8"][..], "not finer"),
            (&["12x8"][..], "at least two meshes"),
        ] {
            let error = parse_meshes(&texts(list)).expect_err("rejected");
            assert!(error.contains(words), "{list:?}: {error}");
        }
    }
}
