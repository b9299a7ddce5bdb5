//! The paper's Fig. 5a over several logs: each log's average executed speed while the trajectory
//! was active [m/s] against its RMS tracking error (cm below 1 m, else m), one marker per log.
//!
//! As in the paper, connected markers are the same geometry: logs whose file stems share all
//! but their last `_` part (`circle_slow`, `circle_mid`, `circle_timeopt`) form a group
//! ([`groups`]), drawn in one colour and joined in order of speed. The legend has one line per
//! group, naming each member by that last part with its two values.

use super::fonts::FAMILY;
use super::ranges::{extent, padded};
use super::{Figure, Panel, PlotError, draw_error, draw_legend, save};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::path::Path;

/// The image's size [px].
pub const SIZE: (u32, u32) = (1100, 800);
/// The markers' colours, one per group in turn (Tableau 10: distinct, none grey).
pub const PALETTE: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
/// A marker's radius [px].
const MARKER_PX: i32 = 8;

/// One log's point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnvelopePoint {
    /// The label (the file stem).
    pub label: String,
    /// Its group ([`groups`]): the geometry it shares with other logs, or its own label.
    pub group: String,
    /// Mean speed of the estimate while active [m/s].
    pub mean_speed_mps: f64,
    /// RMS tracking error while active [m].
    pub rms_error_m: f64,
    /// The marker's colour, `[r, g, b]`: its group's ([`colours`], which [`draw`] uses too).
    pub colour_rgb: [u8; 3],
}

fn font(px: u32) -> FontDesc<'static> {
    (FAMILY, px).into_font()
}

/// The colour of the `i`-th group.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The group of each label (module docs): the label up to its last `_` when another label has
/// the same, else the label itself.
pub fn groups(labels: &[String]) -> Vec<String> {
    let prefix = |l: &str| l.rsplit_once('_').map(|(head, _)| head.to_string());
    labels
        .iter()
        .map(|l| match prefix(l) {
            Some(p) if labels.iter().filter(|m| prefix(m).as_deref() == Some(p.as_str())).count() > 1 => p,
            _ => l.clone(),
        })
        .collect()
}

/// The groups of `points` in the order they first appear, each with its members' indices.
fn members(points: &[EnvelopePoint]) -> Vec<(&str, Vec<usize>)> {
    let mut out: Vec<(&str, Vec<usize>)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        match out.iter_mut().find(|(g, _)| *g == p.group) {
            Some((_, m)) => m.push(i),
            None => out.push((&p.group, vec![i])),
        }
    }
    out
}

/// The colour of each point: its group's, groups numbered as they first appear.
pub fn colours(points: &[EnvelopePoint]) -> Vec<RGBColor> {
    let groups = members(points);
    points.iter().map(|p| colour(groups.iter().position(|(g, _)| *g == p.group).unwrap_or(0))).collect()
}

/// The error axis' unit: centimetres when every RMS is under a metre, else metres (the factor
/// from metres and the unit's symbol).
pub fn error_unit(points: &[EnvelopePoint]) -> (f64, &'static str) {
    if points.iter().all(|p| p.rms_error_m < 1.0) { (100.0, "cm") } else { (1.0, "m") }
}

/// Writes the figure of `points` titled `title` to `path` (`.png` or `.svg`).
pub fn write(path: &Path, points: &[EnvelopePoint], title: &str) -> Result<Figure, PlotError> {
    save(path, SIZE, |root| draw(&root, points, title), |root| draw(&root, points, title))
}

/// Draws the figure on `root` (module docs).
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[EnvelopePoint],
    title: &str,
) -> Result<Figure, PlotError> {
    root.fill(&WHITE).map_err(draw_error)?;
    let (width_px, height_px) = root.dim_in_pixel();
    let body = root.titled(title, font(26)).map_err(draw_error)?;
    let (scale, unit) = error_unit(points);
    let xs = extent(points.iter().map(|p| p.mean_speed_mps)).unwrap_or((0.0, 1.0));
    let ys = extent(points.iter().map(|p| p.rms_error_m * scale)).unwrap_or((0.0, 1.0));
    // From zero, as in the paper, with room for the labels.
    let x = padded((0.0, xs.1.max(0.1)), 0.12, 0.5);
    let y = padded((0.0, ys.1.max(0.1)), 0.12, 0.5);
    let mut chart = ChartBuilder::on(&body)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..x.end, 0.0..y.end)
        .map_err(draw_error)?;
    let y_desc = format!("RMS tracking error [{unit}]");
    chart
        .configure_mesh()
        .x_desc("average speed while the trajectory was active [m/s]")
        .y_desc(y_desc.as_str())
        .label_style(font(18))
        .axis_desc_style(font(20))
        .light_line_style(WHITE)
        .draw()
        .map_err(draw_error)?;
    // One series per group, so the legend names each colour (labels beside markers overwrite
    // each other where logs lie close, as the same geometry's speeds do).
    for (gi, (group, mut m)) in members(points).into_iter().enumerate() {
        let c = colour(gi);
        m.sort_by(|&a, &b| points[a].mean_speed_mps.total_cmp(&points[b].mean_speed_mps));
        let at = |i: &usize| (points[*i].mean_speed_mps, points[*i].rms_error_m * scale);
        chart.draw_series(LineSeries::new(m.iter().map(at), c.stroke_width(2))).map_err(draw_error)?;
        let text = if m.len() == 1 {
            let p = &points[m[0]];
            format!("{group}: {:.2} m/s, {:.2} {unit}", p.mean_speed_mps, p.rms_error_m * scale)
        } else {
            let part = |i: &usize| {
                let p = &points[*i];
                let name =
                    p.label.strip_prefix(group).map_or(p.label.as_str(), |s| s.trim_start_matches('_'));
                format!("{name} {:.1} m/s {:.2} {unit}", p.mean_speed_mps, p.rms_error_m * scale)
            };
            format!("{group}: {}", m.iter().map(part).collect::<Vec<_>>().join(" · "))
        };
        chart
            .draw_series(m.iter().map(|i| Circle::new(at(i), MARKER_PX, c.filled())))
            .map_err(draw_error)?
            .label(text)
            .legend(move |(x, y)| Circle::new((x + 8, y), MARKER_PX - 2, c.filled()));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(Figure { width_px, height_px, panels: vec![Panel::of("envelope", &chart)] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::draw_bitmap;

    fn point(label: &str, v: f64, e: f64) -> EnvelopePoint {
        EnvelopePoint {
            label: label.into(),
            group: label.into(),
            mean_speed_mps: v,
            rms_error_m: e,
            colour_rgb: [0; 3],
        }
    }

    #[test]
    fn one_marker_of_its_own_colour_per_log_where_its_values_are() {
        let points = [point("slow", 1.0, 0.02), point("fast", 4.0, 0.08)];
        let (rgb, fig) = draw_bitmap(SIZE, |root| draw(&root, &points, "envelope")).unwrap();
        let p = &fig.panels[0];
        assert_eq!(error_unit(&points), (100.0, "cm"));
        assert!(p.y_range[1] > 8.0 && p.y_range[1] < 10.0, "cm: {:?}", p.y_range);
        for (i, q) in points.iter().enumerate() {
            let px = p.x_px[0] as f64
                + (q.mean_speed_mps - p.x_range[0]) / (p.x_range[1] - p.x_range[0])
                    * f64::from(p.x_px[1] - p.x_px[0]);
            let py = p.y_px[1] as f64
                - (q.rms_error_m * 100.0 - p.y_range[0]) / (p.y_range[1] - p.y_range[0])
                    * f64::from(p.y_px[1] - p.y_px[0]);
            let (x, y) = (px.round() as usize, py.round() as usize);
            let at = (y * SIZE.0 as usize + x) * 3;
            let c = colour(i);
            assert_eq!(&rgb[at..at + 3], &[c.0, c.1, c.2], "{} at ({x}, {y})", q.label);
        }
        assert_eq!(error_unit(&[point("wild", 9.0, 1.5)]), (1.0, "m"));
    }

    #[test]
    fn logs_of_one_geometry_are_one_group() {
        let labels: Vec<String> =
            ["circle_slow", "circle_mid", "splits_mid", "hover", "a_b_c", "a_b_d"].map(String::from).into();
        assert_eq!(groups(&labels), ["circle", "circle", "splits_mid", "hover", "a_b", "a_b"]);
        let mut points: Vec<_> = labels.iter().map(|l| point(l, 1.0, 0.1)).collect();
        for (p, g) in points.iter_mut().zip(groups(&labels)) {
            p.group = g;
        }
        let c = colours(&points);
        assert_eq!(c[0], c[1]);
        assert_eq!(c[4], c[5]);
        assert_eq!([c[0], c[2], c[3], c[4]], [colour(0), colour(1), colour(2), colour(3)]);
    }
}
