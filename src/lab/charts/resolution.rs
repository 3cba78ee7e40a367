//! The net resolution study's charts: each mesh's motion against the finest's.

use std::path::Path;

use crate::lab::plot::{Chart, Corner, PALETTE, Series, Style, write_chart, write_csv};
use crate::lab::resolution::ResolutionStudy;

pub(super) fn write(study: &ResolutionStudy, out: &Path) -> Result<Vec<String>, String> {
    let stem = "net-resolution";
    let half_dt_label =
        |run: &crate::lab::resolution::MeshRun| format!("{} x {} at {} ms", run.loops, run.rows, study.dt * 0.5e3);
    let mut rows = Vec::new();
    let labelled = study
        .runs
        .iter()
        .map(|run| (format!("{}x{}", run.loops, run.rows), run))
        .chain(std::iter::once((
            half_dt_label(&study.finest_at_half_dt),
            &study.finest_at_half_dt,
        )));
    for (label, run) in labelled {
        for (t, rise, side) in &run.samples {
            rows.push(vec![
                label.clone(),
                format!("{t}"),
                format!("{rise:e}"),
                format!("{side:e}"),
                format!("{}", run.difference),
            ]);
        }
    }
    let csv = write_csv(
        out,
        stem,
        &[
            "mesh",
            "t_s",
            "bottom_ring_rise_m",
            "bottom_ring_sideways_m",
            "relative_rms_difference",
        ],
        &rows,
    )?;
    let series = study
        .runs
        .iter()
        .enumerate()
        .map(|(i, run)| Series {
            name: format!(
                "{} x {} ({} knots): {:.1}% off{}",
                run.loops,
                run.rows,
                run.knots,
                run.difference * 100.0,
                if (run.loops, run.rows) == study.chosen && i + 1 < study.runs.len() {
                    ", chosen"
                } else if i + 1 == study.runs.len() {
                    ", the reference"
                } else {
                    ""
                }
            ),
            points: run.samples.iter().map(|(t, rise, _)| (*t, *rise)).collect(),
            color: PALETTE[i % PALETTE.len()],
            style: if i + 1 == study.runs.len() {
                Style::LineAndDots
            } else {
                Style::Line
            },
        })
        .chain(std::iter::once(Series {
            name: format!(
                "{}: {:.1}% off (the step's own share)",
                half_dt_label(&study.finest_at_half_dt),
                study.finest_at_half_dt.difference * 100.0
            ),
            points: study
                .finest_at_half_dt
                .samples
                .iter()
                .map(|(t, rise, _)| (*t, *rise))
                .collect(),
            color: plotters::style::BLACK,
            style: Style::Line,
        }))
        .collect();
    let chart = Chart {
        title: {
            let finest = study.config.meshes.last().copied().unwrap_or_default();
            let verdict = if study.chosen == finest {
                format!(
                    "no coarser mesh is within {:.0}% of the finest ({} x {})",
                    study.config.tolerance * 100.0,
                    finest.0,
                    finest.1
                )
            } else {
                format!(
                    "the coarsest mesh within {:.0}% of the finest is {} x {}",
                    study.config.tolerance * 100.0,
                    study.chosen.0,
                    study.chosen.1
                )
            };
            format!("hoop net after a swish, RK4 at {} ms: {verdict}", study.dt * 1e3)
        },
        x_label: "time after release (s)".into(),
        y_label: "bottom ring's rise from where it hung (m)".into(),
        log_x: false,
        log_y: false,
        series,
        legend: Corner::UpperRight,
    };
    let mut files = vec![csv];
    files.extend(write_chart(&chart, out, stem)?);
    Ok(files)
}
