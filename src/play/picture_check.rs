//! The screenshot's picture check: not blank, the ball orange where it projects (where no cord
//! in front covers it), the cords light where they project, and the overlay's panel, the
//! title's name and a menu's panel drawn where egui put them.

use std::time::Duration;

use bevy::prelude::*;

use super::menus::DrawnScreens;

/// What the picture should show, and where.
#[derive(Debug, Clone)]
pub(super) struct Expected {
    pub(super) ball: Option<(Vec2, f32)>,
    /// The cords that pass in front of the ball, end to end on the picture: the ball's colour is
    /// looked for only where none of them covers it.
    pub(super) cords_over_ball: Vec<[Vec2; 2]>,
    /// Where cords should be seen on the picture: each one's midpoint, and its direction there.
    pub(super) cords: Vec<(Vec2, Vec2)>,
    /// Where the overlay's panel and windows are (min x, min y, max x, max y), if it is open:
    /// the first is its side panel.
    pub(super) overlay: Vec<[f32; 4]>,
    /// Where the screen's own parts are: the title's name, a menu's panel, the replay's banner.
    pub(super) screens: DrawnScreens,
}

/// The picture is not blank, the ball is orange where it should be, and the cords are light
/// where they should be.
pub(super) fn check_picture(path: &std::path::Path, expected: &Expected) -> Result<String, String> {
    // The file may still be being written: retry a few times.
    let mut image = None;
    for _ in 0..20 {
        if let Ok(loaded) = image::open(path) {
            image = Some(loaded.to_rgb8());
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let image = image.ok_or("cannot read the PNG")?;
    let (w, h) = image.dimensions();
    let pixel = |p: Vec2| -> Option<[u8; 3]> {
        let (x, y) = (p.x.round() as i64, p.y.round() as i64);
        (x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h).then(|| image.get_pixel(x as u32, y as u32).0)
    };
    let luminance: Vec<f64> = image
        .pixels()
        .map(|p| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64)
        .collect();
    let mean = luminance.iter().sum::<f64>() / luminance.len() as f64;
    let spread = (luminance.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luminance.len() as f64).sqrt();
    if spread < 10.0 {
        return Err(format!("the picture is blank (luminance {mean:.0} +- {spread:.1})"));
    }
    let mut report = format!("{w}x{h}, luminance {mean:.0} +- {spread:.0}");
    if let Some((centre, radius)) = expected.ball {
        let orange = |c: [u8; 3]| c[0] > 110 && c[0] as i32 - c[2] as i32 > 50 && c[0] >= c[1];
        // Where no cord in front covers it (a cord is 2 to 3 px wide, and smoothed at its edges).
        let (angles, rings) = (48, [0.2, 0.4, 0.6]);
        let looked_at = angles * rings.len();
        let samples: Vec<Vec2> = (0..angles)
            .flat_map(|i| {
                let angle = i as f32 / angles as f32 * std::f32::consts::TAU;
                rings.map(|f| centre + Vec2::from_angle(angle) * radius * f)
            })
            .filter(|p| {
                !expected
                    .cords_over_ball
                    .iter()
                    .any(|&[a, b]| distance_to_segment(*p, a, b) < 2.5)
            })
            .collect();
        if samples.len() < 12 {
            return Err(format!(
                "the ball at {centre} (radius {radius:.1} px) is all but hidden by the cords in front of it: \
                 {} of {looked_at} points clear",
                samples.len()
            ));
        }
        let hits = samples.iter().filter(|p| pixel(**p).is_some_and(orange)).count();
        let share = hits as f64 / samples.len() as f64;
        if share < 0.4 {
            return Err(format!(
                "the ball is not orange at {centre} (radius {radius:.1} px): {:.0}% of the {} points \
                 no cord covers are orange",
                share * 100.0,
                samples.len()
            ));
        }
        report += &format!(
            ", ball at ({:.0}, {:.0}) {:.0}% orange of {} points clear of the cords",
            centre.x,
            centre.y,
            share * 100.0,
            samples.len()
        );
    }
    if expected.cords.is_empty() {
        return Err("no cord of the net is in view".into());
    }
    // A cord is 1 to 3 px wide: look within 1 px of where it should be for a light pixel, or for a
    // grey one (a cord in its own shade) that the picture 4 px to either side of the cord is
    // lighter or darker than, both sides alike: a thin grey line, not the edge of something grey.
    let spread = |c: [u8; 3]| c.iter().max().unwrap() - c.iter().min().unwrap();
    let light = |c: [u8; 3]| c.iter().all(|&v| v > 150) && spread(c) < 60;
    let luma = |c: [u8; 3]| 0.2126 * c[0] as f32 + 0.7152 * c[1] as f32 + 0.0722 * c[2] as f32;
    let grey_line = |q: Vec2, c: [u8; 3], across: Vec2| {
        let sides = [q + across * 4.0, q - across * 4.0].map(|side| pixel(side).map(|s| luma(s) - luma(c)));
        spread(c) < 30 && matches!(sides, [Some(a), Some(b)] if (a > 25.0 && b > 25.0) || (a < -25.0 && b < -25.0))
    };
    let near = |(p, along): (Vec2, Vec2)| {
        let across = along.perp().normalize_or_zero();
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                let q = p + Vec2::new(dx as f32, dy as f32);
                pixel(q).is_some_and(|c| light(c) || grey_line(q, c, across))
            })
        })
    };
    let seen = expected.cords.iter().filter(|cord| near(**cord)).count();
    let share = seen as f64 / expected.cords.len() as f64;
    if share < 0.5 {
        return Err(format!(
            "only {seen} of {} cords are drawn where they should be",
            expected.cords.len()
        ));
    }
    report += &format!(", {seen} of {} cords seen", expected.cords.len());
    if let Some(panel) = expected.overlay.first() {
        report += &check_overlay_panel(&image, *panel)?;
    }
    let screens = &expected.screens;
    if let Some(word) = screens.title_word {
        report += &check_title_word(&image, word)?;
    }
    for (what, rect) in [("menu", screens.panel), ("replay banner", screens.banner)] {
        if let Some(rect) = rect {
            report += &check_menu_panel(&image, what, rect)?;
        }
    }
    Ok(report)
}

/// The pixels of `rect` on `image`, clipped to it, and the clipped width and height; None
/// unless more than `min_side` pixels of each side are on the picture.
fn pixels_in(image: &image::RgbImage, rect: [f32; 4], min_side: u32) -> Option<(u32, u32, Vec<[u8; 3]>)> {
    let (w, h) = image.dimensions();
    let (x0, y0) = (rect[0].max(0.0) as u32, rect[1].max(0.0) as u32);
    let (x1, y1) = ((rect[2].max(0.0) as u32).min(w), (rect[3].max(0.0) as u32).min(h));
    (x1 > x0 + min_side && y1 > y0 + min_side).then(|| {
        let pixels = (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| image.get_pixel(x, y).0))
            .collect();
        (x1 - x0, y1 - y0, pixels)
    })
}

/// The share of `pixels` for which `is` holds.
fn share(pixels: &[[u8; 3]], is: impl Fn(&[u8; 3]) -> bool) -> f64 {
    pixels.iter().filter(|p| is(p)).count() as f64 / pixels.len() as f64
}

/// The title's name is drawn where egui put it: in its orange, on a good share of its box.
fn check_title_word(image: &image::RgbImage, rect: [f32; 4]) -> Result<String, String> {
    let (.., pixels) =
        pixels_in(image, rect, 10).ok_or(format!("the title's name is not on the picture ({rect:?})"))?;
    let share = share(&pixels, |c| c[0] > 200 && (90..=190).contains(&c[1]) && c[2] < 100);
    if share < 0.08 {
        return Err(format!(
            "the title's name at {rect:?} is not drawn: {:.1}% of its box is its orange",
            share * 100.0
        ));
    }
    Ok(format!(", title {:.0}% orange", share * 100.0))
}

/// A menu's panel (or the replay's banner) is drawn where egui put it: mostly its dark fill,
/// with light or gold text on it.
fn check_menu_panel(image: &image::RgbImage, what: &str, rect: [f32; 4]) -> Result<String, String> {
    let (.., pixels) = pixels_in(image, rect, 10).ok_or(format!("the {what} is not on the picture ({rect:?})"))?;
    let dark = share(&pixels, |c| c.iter().all(|&v| v < 70));
    let text = share(&pixels, |c| c[0] > 180 && c[1] > 150);
    if dark < 0.4 || text < 0.005 {
        return Err(format!(
            "the {what} at {rect:?} is not drawn: {:.0}% dark panel, {:.2}% light text pixels",
            dark * 100.0,
            text * 100.0
        ));
    }
    Ok(format!(
        ", {what} {:.0}% panel, {:.1}% text",
        dark * 100.0,
        text * 100.0
    ))
}

/// How far `p` is from the segment `a`-`b`.
fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let along = b - a;
    let t = ((p - a).dot(along) / along.length_squared().max(f32::EPSILON)).clamp(0.0, 1.0);
    p.distance(a + along * t)
}

/// The overlay's side panel is drawn where egui says it is: mostly egui's dark panel fill, with
/// light text on it.
fn check_overlay_panel(image: &image::RgbImage, panel: [f32; 4]) -> Result<String, String> {
    let (width, height, pixels) =
        pixels_in(image, panel, 20).ok_or(format!("the overlay's panel is not on the picture ({panel:?})"))?;
    // egui's dark panel fill is grey 27.
    let fill_share = share(&pixels, |p| p.iter().all(|&c| (20..=36).contains(&c)));
    let text_share = share(&pixels, |p| p.iter().all(|&c| c > 140));
    if fill_share < 0.4 || text_share < 0.003 {
        return Err(format!(
            "the overlay's panel at {panel:?} is not drawn: {:.0}% panel fill, {:.2}% light text pixels",
            fill_share * 100.0,
            text_share * 100.0
        ));
    }
    Ok(format!(
        ", overlay panel {width}x{height} px: {:.0}% panel fill, {:.1}% text",
        fill_share * 100.0,
        text_share * 100.0
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dark 200 x 100 picture with an orange disk at (50, 50) and a white line along y = 80.
    fn picture(with_ball: bool, with_net: bool) -> std::path::PathBuf {
        let mut image = image::RgbImage::from_pixel(200, 100, image::Rgb([25, 27, 35]));
        for (x, y, pixel) in image.enumerate_pixels_mut() {
            let (dx, dy) = (x as f32 - 50.0, y as f32 - 50.0);
            if with_ball && dx * dx + dy * dy < 20.0 * 20.0 {
                *pixel = image::Rgb([220, 110, 40]);
            }
            if with_net && (79..=81).contains(&y) {
                *pixel = image::Rgb([240, 240, 235]);
            }
            if x > 150 {
                *pixel = image::Rgb([200, 150, 90]); // some floor, so that it is not blank
            }
        }
        let path = std::env::temp_dir().join(format!("swish-check-{with_ball}-{with_net}-{}.png", std::process::id()));
        image.save(&path).unwrap();
        path
    }

    fn expected() -> Expected {
        Expected {
            ball: Some((Vec2::new(50.0, 50.0), 20.0)),
            cords_over_ball: Vec::new(),
            cords: (0..10)
                .map(|i| (Vec2::new(10.0 + 12.0 * i as f32, 80.0), Vec2::X))
                .collect(),
            overlay: Vec::new(),
            screens: DrawnScreens::default(),
        }
    }

    #[test]
    fn the_check_passes_a_picture_with_ball_and_net() {
        assert!(check_picture(&picture(true, true), &expected()).is_ok());
    }

    #[test]
    fn the_check_fails_without_the_ball_or_the_net_or_on_a_blank_picture() {
        let no_ball = check_picture(&picture(false, true), &expected()).unwrap_err();
        assert!(no_ball.contains("ball"), "{no_ball}");
        let no_net = check_picture(&picture(true, false), &expected()).unwrap_err();
        assert!(no_net.contains("cords"), "{no_net}");
        let blank = std::env::temp_dir().join(format!("swish-check-blank-{}.png", std::process::id()));
        image::RgbImage::from_pixel(64, 64, image::Rgb([0, 0, 0]))
            .save(&blank)
            .unwrap();
        assert!(check_picture(&blank, &expected()).unwrap_err().contains("blank"));
    }

    #[test]
    fn a_thin_grey_cord_on_the_floor_is_seen_and_the_edge_of_a_grey_block_is_not() {
        // The goal net from above: cords in their own shade, 1 px wide, on the tan floor.
        let floor = |grey: Option<std::ops::RangeInclusive<u32>>| {
            let mut image = image::RgbImage::from_pixel(200, 100, image::Rgb([220, 175, 128]));
            for (x, y, pixel) in image.enumerate_pixels_mut() {
                if grey.as_ref().is_some_and(|rows| rows.contains(&y)) && x < 150 {
                    *pixel = image::Rgb([114, 114, 112]);
                }
                if x >= 150 {
                    *pixel = image::Rgb([25, 27, 35]); // some background, so that it is not blank
                }
            }
            let path = std::env::temp_dir().join(format!("swish-check-floor-{grey:?}-{}.png", std::process::id()));
            image.save(&path).unwrap();
            path
        };
        let expected = Expected {
            ball: None,
            ..expected()
        };
        assert!(check_picture(&floor(Some(80..=80)), &expected).is_ok(), "a grey line");
        let bare = check_picture(&floor(None), &expected).unwrap_err();
        assert!(bare.contains("cords"), "{bare}");
        // A grey block from y = 80 down: its edge is grey, but only one side of it is not.
        let edge = check_picture(&floor(Some(80..=99)), &expected).unwrap_err();
        assert!(edge.contains("cords"), "{edge}");
    }

    #[test]
    fn the_ball_is_looked_for_between_the_cords_in_front_of_it() {
        // A fine net in front of the ball: white cords 4 px wide every 6 px, so that only 1 in 3
        // of the ball's pixels shows orange.
        let path = picture(true, true);
        let mut image = image::open(&path).unwrap().to_rgb8();
        for (x, _, pixel) in image.enumerate_pixels_mut() {
            if x < 150 && x % 6 < 4 {
                *pixel = image::Rgb([240, 240, 235]);
            }
        }
        let netted = std::env::temp_dir().join(format!("swish-check-netted-{}.png", std::process::id()));
        image.save(&netted).unwrap();
        let cords_every = |step: usize, first: f32| -> Vec<[Vec2; 2]> {
            (0..150 / step)
                .map(|k| first + (k * step) as f32)
                .map(|x| [Vec2::new(x, 0.0), Vec2::new(x, 100.0)])
                .collect()
        };
        let unaware = check_picture(&netted, &expected()).unwrap_err();
        assert!(unaware.contains("not orange"), "{unaware}");
        let aware = Expected {
            cords_over_ball: cords_every(6, 1.5),
            ..expected()
        };
        assert!(check_picture(&netted, &aware).is_ok());
        // Cords said to be in front everywhere: nothing left to look at is a failure, not a pass.
        let hidden = Expected {
            cords_over_ball: cords_every(3, 0.0),
            ..expected()
        };
        let hidden = check_picture(&netted, &hidden).unwrap_err();
        assert!(hidden.contains("hidden"), "{hidden}");
    }

    #[test]
    fn the_overlay_check_wants_egui_panel_fill_with_text_where_the_panel_is() {
        let mut image = image::RgbImage::from_pixel(200, 100, image::Rgb([60, 80, 120]));
        let panel = [0.0, 0.0, 80.0, 100.0];
        assert!(check_overlay_panel(&image, panel).unwrap_err().contains("not drawn"));
        for (x, y, pixel) in image.enumerate_pixels_mut() {
            if x < 80 {
                // Panel grey, with a line of light "text" every 10 rows.
                *pixel = if y % 10 == 0 && x % 3 == 0 {
                    image::Rgb([220, 220, 220])
                } else {
                    image::Rgb([27, 27, 27])
                };
            }
        }
        assert!(check_overlay_panel(&image, panel).is_ok());
        assert!(
            check_overlay_panel(&image, [150.0, 0.0, 200.0, 100.0]).is_err(),
            "nothing there"
        );
        assert!(
            check_overlay_panel(&image, [0.0, 0.0, 5.0, 5.0]).is_err(),
            "too small to be the panel"
        );
    }
}
