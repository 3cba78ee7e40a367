//! The stability map: each explicit method's measured dt_max against its predicted line, over ks.

use std::path::Path;

use crate::lab::plot::{Chart, Corner, Series, Style, method_color, write_chart, write_csv};
use crate::lab::stability_map::StabilityMap;
use crate::physics::Integrator;

pub(super) fn write(map: &StabilityMap, out: &Path) -> Result<Vec<String>, String> {
    let stem = "stability-map";
    let mut rows: Vec<Vec<String>> = map
        .points
        .iter()
        .map(|p| {
            vec![
                p.integrator.name().to_owned(),
                format!("{}", p.stiffness),
                format!("{}", p.damping),
                format!("{:e}", p.predicted),
                p.measured.map_or("none found".into(), |m| format!("{m:e}")),
                String::new(),
            ]
        })
        .collect();
    rows.extend(map.large_steps.iter().map(|r| {
        vec![
            r.integrator.name().to_owned(),
            format!("{}", r.stiffness),
            format!("{}", r.damping),
            "inf".into(),
            if r.bounded {
                format!("bounded at {:e}", map.config.implicit_dt)
            } else {
                format!("blew up at {:e}", map.config.implicit_dt)
            },
            r.error.map_or(String::new(), |e| format!("{e:e}")),
        ]
    }));
    let mut files = vec![write_csv(
        out,
        stem,
        &[
            "integrator",
            "ks_n_per_m",
            "kd_n_s_per_m",
            "predicted_dt_max_s",
            "measured_dt_max_s",
            "rms_error_at_the_large_step_m",
        ],
        &rows,
    )?];
    for &damping in &map.config.dampings {
        let mut series = Vec::new();
        for method in Integrator::EXPLICIT {
            let of_method = || {
                map.points
                    .iter()
                    .filter(move |p| p.integrator == method && p.damping == damping)
            };
            series.push(Series {
                name: format!("{} predicted", method.name()),
                points: of_method().map(|p| (p.stiffness, p.predicted)).collect(),
                color: method_color(method),
                style: Style::Line,
            });
            series.push(Series {
                name: format!("{} measured", method.name()),
                points: of_method()
                    .filter_map(|p| p.measured.map(|m| (p.stiffness, m)))
                    .collect(),
                color: method_color(method),
                style: Style::Dots,
            });
        }
        for (method, style) in [
            (Integrator::ImplicitEuler, Style::Crosses),
            (Integrator::Xpbd, Style::Dots),
        ] {
            series.push(Series {
                name: format!("{} stays bounded at {} ms", method.name(), map.config.implicit_dt * 1e3),
                points: map
                    .large_steps
                    .iter()
                    .filter(|r| r.integrator == method && r.damping == damping && r.bounded)
                    .map(|r| (r.stiffness, map.config.implicit_dt))
                    .collect(),
                color: method_color(method),
                style,
            });
        }
        let chart = Chart {
            title: format!("critical dt vs ks at kd = {damping}: {}", map.system),
            x_label: "spring stiffness ks (N/m)".into(),
            y_label: "largest stable dt (s)".into(),
            log_x: true,
            log_y: true,
            series,
            legend: Corner::LowerLeft,
        };
        let name = format!("{stem}-kd{damping}");
        files.extend(write_chart(&chart, out, &name)?);
    }
    Ok(files)
}
