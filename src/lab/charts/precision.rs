//! The work-precision charts: each method's error against its cost, per scene.

use std::path::Path;

use crate::lab::plot::{Chart, Corner, PALETTE, Series, Style, method_color, write_chart, write_csv};
use crate::lab::work_precision::WorkPrecision;
use crate::physics::Integrator;

pub(super) fn write(study: &WorkPrecision, what: &str, out: &Path) -> Result<Vec<String>, String> {
    let stem = format!("work-precision-{}", study.system);
    let rows: Vec<Vec<String>> = study
        .runs
        .iter()
        .map(|r| {
            vec![
                r.integrator.name().to_owned(),
                format!("{:e}", r.dt),
                r.error.map_or("blew up".into(), |e| format!("{e:e}")),
                format!("{:e}", r.cost_seconds),
                format!("{}", r.force_evaluations),
                format!("{}", r.timed_runs),
                r.substeps.map_or(String::new(), |n| n.to_string()),
            ]
        })
        .collect();
    let mut files = vec![write_csv(
        out,
        &stem,
        &[
            "integrator",
            "dt_s",
            "rms_error_m",
            "cpu_s_per_simulated_s",
            "force_evaluations_per_simulated_s",
            "timed_runs",
            "xpbd_substeps",
        ],
        &rows,
    )?];
    let top = study.runs.iter().filter_map(|r| r.error).fold(1e-12, f64::max) * 10.0;
    for (suffix, x_label, cost) in [
        ("cost", "CPU seconds per simulated second (one core)", true),
        ("evaluations", "force evaluations per simulated second", false),
    ] {
        let x_of = |r: &crate::lab::work_precision::Run| if cost { r.cost_seconds } else { r.force_evaluations };
        let mut series = Vec::new();
        for method in Integrator::ALL {
            let slope = study.slopes.iter().find(|(m, _)| *m == method).map(|(_, s)| *s);
            let points: Vec<(f64, f64)> = study
                .runs
                .iter()
                .filter(|r| r.integrator == method && !r.substeps_swept)
                .filter_map(|r| r.error.map(|e| (x_of(r), e)))
                .collect();
            series.push(Series {
                name: format!(
                    "{} (order {})",
                    method.name(),
                    slope.map_or("-".into(), |s| format!("{s:.2}"))
                ),
                points,
                color: method_color(method),
                style: Style::LineAndDots,
            });
        }
        let substep_sweep: Vec<(f64, f64)> = study
            .runs
            .iter()
            .filter(|r| r.substeps_swept)
            .filter_map(|r| r.error.map(|e| (x_of(r), e)))
            .collect();
        if !substep_sweep.is_empty() {
            series.push(Series {
                name: format!(
                    "xpbd at {} ms, substeps from {} up",
                    crate::lab::work_precision::LARGEST_UNBOUNDED_DT * 1e3,
                    2 * crate::physics::integrators::xpbd::DEFAULT_SUBSTEPS
                ),
                points: substep_sweep,
                color: PALETTE[7],
                style: Style::Dots,
            });
        }
        let blown: Vec<(f64, f64)> = study
            .runs
            .iter()
            .filter(|r| r.error.is_none())
            .map(|r| (x_of(r), top))
            .collect();
        series.push(Series {
            name: "blew up (placed at the top)".into(),
            points: blown,
            color: PALETTE[5],
            style: Style::Crosses,
        });
        let chart = Chart {
            title: if study.reference_change < 1e-12 {
                format!(
                    "{what}: {} s; vs RK4 at dt = {:.4} ms (halving it moves it {:.1e} m)",
                    study.config.horizon,
                    study.config.reference_dt * 1e3,
                    study.reference_change,
                )
            } else {
                format!(
                    "{what}, {} s: NOT converged vs RK4 at {:.4} ms (halving: {:.0e} m; {:.0e} m nudge: {:.0e} m)",
                    study.config.horizon,
                    study.config.reference_dt * 1e3,
                    study.reference_change,
                    crate::lab::work_precision::NUDGE,
                    study.nudge_growth
                )
            },
            x_label: x_label.into(),
            y_label: "RMS position error at the end (m)".into(),
            log_x: true,
            log_y: true,
            series,
            legend: Corner::LowerLeft,
        };
        let name = format!("{stem}-{suffix}");
        files.extend(write_chart(&chart, out, &name)?);
    }
    Ok(files)
}
