//! The free-throw study's charts: the make rate against the launch angle, and the aim.

use std::path::Path;

use crate::lab::free_throw::{FreeThrowPoint, FreeThrowStudy};
use crate::lab::plot::{Chart, Corner, PALETTE, Series, Style, write_chart, write_csv};

pub(super) fn write(study: &FreeThrowStudy, out: &Path) -> Result<Vec<String>, String> {
    let config = &study.config;
    let mut files = vec![write_points(study, out)?, write_inputs(study, out)?];
    let scatter = format!(
        "{} shots a point, {} deg and {}% scatter",
        config.shots, config.noise.angle_degrees, config.noise.speed_percent
    );
    files.extend(write_chart(&by_angle_chart(study, &scatter), out, "free-throw-angle")?);
    files.extend(write_chart(&by_offset_chart(study, &scatter), out, "free-throw-aim")?);
    Ok(files)
}

/// Every point of both panels, one row each, with its 95% intervals.
fn write_points(study: &FreeThrowStudy, out: &Path) -> Result<String, String> {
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
                format!("{:.2}", p.percent_low),
                format!("{:.2}", p.percent_high),
                format!("{:.2}", p.against_reference.points),
                format!("{:.2}", p.against_reference.low),
                format!("{:.2}", p.against_reference.high),
            ]
        })
        .collect();
    write_csv(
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
            "made_percent_95_low",
            "made_percent_95_high",
            "against_reference_points",
            "against_reference_95_low",
            "against_reference_95_high",
        ],
        &rows,
    )
}

/// The made share against the launch angle, a line for each backspin, with its fitted peak.
fn by_angle_chart(study: &FreeThrowStudy, scatter: &str) -> Chart {
    let config = &study.config;
    let mut series: Vec<Series> = config
        .spins
        .iter()
        .enumerate()
        .flat_map(|(i, &spin)| {
            let points: Vec<(f64, f64)> = study
                .by_angle
                .iter()
                .filter(|p| p.spin == spin)
                .map(|p| (p.angle_degrees, p.percent))
                .collect();
            let peak = study.peaks.iter().find(|p| p.spin == spin);
            let fitted = match peak.map(|p| (p.angle, p.low, p.high)) {
                Some((Some(angle), Some(low), Some(high))) => {
                    format!("best {angle:.1} deg, 95%: {low:.1} to {high:.1}")
                }
                _ => "no peak fitted".to_owned(),
            };
            let color = PALETTE[3 - i.min(3)];
            [
                Series {
                    name: format!("{spin} rev/s backspin ({fitted})"),
                    points,
                    color,
                    style: Style::LineAndDots,
                },
                intervals(
                    study.by_angle.iter().filter(|p| p.spin == spin),
                    |p| p.angle_degrees,
                    color,
                ),
            ]
        })
        .collect();
    series.push(Series {
        name: "95% intervals (Wilson)".into(),
        points: Vec::new(),
        color: PALETTE[5],
        style: Style::Bars,
    });
    Chart {
        title: format!("free throws released at {} m: {scatter}", config.release_height),
        x_label: "launch angle (degrees), the speed solved for it".into(),
        y_label: "made (%)".into(),
        log_x: false,
        log_y: false,
        series,
        legend: Corner::LowerRight,
    }
}

/// The made share against the aim point, at the best angle.
fn by_offset_chart(study: &FreeThrowStudy, scatter: &str) -> Chart {
    let spin = study.by_offset.first().map_or(0.0, |p| p.spin);
    Chart {
        title: format!("free throws at {} deg, {spin} rev/s: {scatter}", study.best_angle),
        x_label: "aim point past the rim's centre, towards the board (cm)".into(),
        y_label: "made (%)".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                name: format!("{} deg, {spin} rev/s", study.best_angle),
                points: study
                    .by_offset
                    .iter()
                    .map(|p| (100.0 * p.aim_offset, p.percent))
                    .collect(),
                color: PALETTE[3],
                style: Style::LineAndDots,
            },
            Series {
                name: "95% intervals (Wilson)".into(),
                ..intervals(study.by_offset.iter(), |p| 100.0 * p.aim_offset, PALETTE[3])
            },
        ],
        legend: Corner::LowerRight,
    }
}

/// The 95% intervals of `points` as bars at `x` of each, unnamed (no line in the legend).
fn intervals<'a>(
    points: impl Iterator<Item = &'a FreeThrowPoint>,
    x: impl Fn(&FreeThrowPoint) -> f64,
    color: plotters::style::RGBColor,
) -> Series {
    Series {
        name: String::new(),
        points: points
            .flat_map(|p| [(x(p), p.percent_low), (x(p), p.percent_high)])
            .collect(),
        color,
        style: Style::Bars,
    }
}

/// The inputs' rows: the best point with each input scaled, against the hoop as it is.
fn write_inputs(study: &FreeThrowStudy, out: &Path) -> Result<String, String> {
    let input_rows: Vec<Vec<String>> = (study.by_input.iter())
        .map(|row| {
            let (p, d) = (&row.point, &row.point.against_reference);
            vec![
                serde_json::to_value(row.input)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_owned))
                    .unwrap_or_default(),
                format!("{}", row.factor),
                format!("{:.4}", row.value),
                format!("{}", p.angle_degrees),
                format!("{}", p.spin),
                format!("{}", p.shots),
                format!("{}", p.made),
                format!("{:.2}", p.percent),
                format!("{:.2}", p.percent_low),
                format!("{:.2}", p.percent_high),
                format!("{:.2}", d.points),
                format!("{:.2}", d.low),
                format!("{:.2}", d.high),
            ]
        })
        .collect();
    write_csv(
        out,
        "free-throw-inputs",
        &[
            "input",
            "factor",
            "value",
            "launch_angle_deg",
            "backspin_rev_per_s",
            "shots",
            "made",
            "made_percent",
            "made_percent_95_low",
            "made_percent_95_high",
            "against_the_hoop_points",
            "against_the_hoop_95_low",
            "against_the_hoop_95_high",
        ],
        &input_rows,
    )
}
