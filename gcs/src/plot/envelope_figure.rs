//! The paper's Fig. 5a over several logs: each log's average executed speed while the trajectory
//! was active [m/s] against its RMS tracking error (cm below 1 m, else m), one marker per log
//! in its own colour, the legend naming each by the log's file stem with its two values.

use super::fonts::FAMILY;
use super::ranges::{extent, padded};
use super::{Figure, Panel, PlotError, draw_error, save};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::path::Path;

/// The image's size [px].
pub const SIZE: (u32, u32) = (1100, 800);
/// The markers' colours, one per log in turn (Tableau 10: distinct, none grey).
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
    /// Mean speed of the estimate while active [m/s].
    pub mean_speed_mps: f64,
    /// RMS tracking error while active [m].
    pub rms_error_m: f64,
    /// The marker's colour, `[r, g, b]` (filled in when drawn).
    pub colour_rgb: [u8; 3],
}

fn font(px: u32) -> FontDesc<'static> {
    (FAMILY, px).into_font()
}

/// The colour of the `i`-th log.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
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
    // One series per log, so the legend names each marker's colour (labels beside markers
    // overwrite each other where logs lie close, as the same geometry's speeds do).
    for (i, p) in points.iter().enumerate() {
        let c = colour(i);
        chart
            .draw_series(std::iter::once(Circle::new(
                (p.mean_speed_mps, p.rms_error_m * scale),
                MARKER_PX,
                c.filled(),
            )))
            .map_err(draw_error)?
            .label(format!("{}: {:.2} m/s, {:.2} {unit}", p.label, p.mean_speed_mps, p.rms_error_m * scale))
            .legend(move |(x, y)| Circle::new((x + 8, y), MARKER_PX - 2, c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(font(18))
        .draw()
        .map_err(draw_error)?;
    Ok(Figure { width_px, height_px, panels: vec![Panel::of("envelope", &chart)] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::draw_bitmap;

    fn point(label: &str, v: f64, e: f64) -> EnvelopePoint {
        EnvelopePoint { label: label.into(), mean_speed_mps: v, rms_error_m: e, colour_rgb: [0; 3] }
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
}
