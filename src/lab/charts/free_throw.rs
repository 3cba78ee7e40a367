//! The free-throw study's charts: the make rate against the launch angle, and the aim.

use std::path::Path;

use crate::lab::free_throw::FreeThrowStudy;
use crate::lab::plot::{Chart, Corner, PALETTE, Series, Style, write_chart, write_csv};

pub(super) fn write(study: &FreeThrowStudy, out: &Path) -> Result<Vec<String>, String> {
    let config = &study.config;
    let rows: Vec<Vec<String>> = study
        .by_angle
        .iter()
        .map(|p| ("angle", p))
        .chain(study.by_offset.iter().map(|p| ("aim", p)))
        .map(|(panel, p)| {
            vec![
                panel.to_owned(),
                format!("{}", p.angle_degrees),
                format!("{}", p.spin),
                format!("{}", p.aim_offset),
                format!("{}", p.shots),
                format!("{}", p.made),
                format!("{}", p.swishes),
                format!("{:.2}", p.percent),
            ]
        })
        .collect();
    let mut files = vec![write_csv(
        out,
        "free-throw",
        &[
            "panel",
            "launch_angle_deg",
            "backspin_rev_per_s",
            "aim_offset_m",
            "shots",
            "made",
            "swishes",
            "made_percent",
        ],
        &rows,
    )?];
    let scatter = format!(
        "{} shots a point, {} deg and {}% scatter",
        config.shots, config.noise.angle_degrees, config.noise.speed_percent
    );
    let series: Vec<Series> = config
        .spins
        .iter()
        .enumerate()
        .map(|(i, &spin)| {
            let points: Vec<(f64, f64)> = study
                .by_angle
                .iter()
                .filter(|p| p.spin == spin)
                .map(|p| (p.angle_degrees, p.percent))
                .collect();
            let best = points
                .iter()
                .copied()
                .fold((f64::NAN, -1.0), |b, p| if p.1 > b.1 { p } else { b });
            Series {
                name: format!("{spin} rev/s backspin (best {} deg, {:.1}%)", best.0, best.1),
                points,
                color: PALETTE[3 - i.min(3)],
                style: Style::LineAndDots,
            }
        })
        .collect();
    let by_angle = Chart {
        title: format!("free throws released at {} m: {scatter}", config.release_height),
        x_label: "launch angle (degrees), the speed solved for it".into(),
        y_label: "made (%)".into(),
        log_x: false,
        log_y: false,
        series,
        legend: Corner::LowerRight,
    };
    files.extend(write_chart(&by_angle, out, "free-throw-angle")?);
    let spin = study.by_offset.first().map_or(0.0, |p| p.spin);
    let by_offset = Chart {
        title: format!("free throws at {} deg, {spin} rev/s: {scatter}", study.best_angle),
        x_label: "aim point past the rim's centre, towards the board (cm)".into(),
        y_label: "made (%)".into(),
        log_x: false,
        log_y: false,
        series: vec![Series {
            name: format!("{} deg, {spin} rev/s", study.best_angle),
            points: study
                .by_offset
                .iter()
                .map(|p| (100.0 * p.aim_offset, p.percent))
                .collect(),
            color: PALETTE[3],
            style: Style::LineAndDots,
        }],
        legend: Corner::LowerRight,
    };
    files.extend(write_chart(&by_offset, out, "free-throw-aim")?);
    Ok(files)
}
