//! The paper's Fig. 4 for one log: (a) the planned path (grey, dashed) and the executed path
//! coloured by the estimate's speed, from above (x east, y north, ENU) and from the south
//! (x east, z up), equal aspect, with the speed's colour bar [m/s]; (b) the tracking error over
//! time with its mean as a dashed line. The data is a [`FlightTrack`].

use super::colour_map::ColourMap;
use super::fonts::FAMILY;
use super::ranges::{equal_aspect, extent, padded};
use super::{
    ERROR_COLOUR, Figure, MEAN_COLOUR, PLAN_COLOUR, Panel, PlotError, draw_error, draw_legend, save,
};
use cyb_flightlog::{FlightTrack, PlanSource};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The image's size [px].
pub const SIZE: (u32, u32) = (1400, 1100);
/// Space around each chart [px].
const MARGIN: u32 = 14;
/// Height of the x axis' labels [px].
const X_LABELS: u32 = 56;
/// Width of the y axis' labels [px].
const Y_LABELS: u32 = 80;
/// Samples further apart than this [s] (two active stretches) are not joined.
const GAP_S: f64 = 0.5;
/// Width of the executed path [px]; the plan's dashes are drawn over it, narrower.
const EXECUTED_WIDTH: u32 = 6;
const PLAN_WIDTH: u32 = 2;

fn font(px: u32) -> FontDesc<'static> {
    (FAMILY, px).into_font()
}

/// Writes the figure of `track` titled `title` to `path` (`.png` or `.svg`).
pub fn write(path: &Path, track: &FlightTrack, title: &str) -> Result<Figure, PlotError> {
    save(path, SIZE, |root| draw(&root, track, title), |root| draw(&root, track, title))
}

/// Draws the figure on `root` (module docs).
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    track: &FlightTrack,
    title: &str,
) -> Result<Figure, PlotError> {
    root.fill(&WHITE).map_err(draw_error)?;
    let (width_px, height_px) = root.dim_in_pixel();
    let body = root.titled(title, font(26)).map_err(draw_error)?;
    let (bw, bh) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(bh as i32 * 62 / 100);
    let (xy_area, rest) = top.split_horizontally(bw as i32 * 54 / 100);
    let (xz_area, bar_area) = rest.split_horizontally(bw as i32 * 34 / 100);

    let speeds = extent(track.executed.iter().map(|s| s.speed_mps)).unwrap_or((0.0, 1.0));
    let cmap = ColourMap::new(0.0, speeds.1.max(0.1));
    let mut panels = vec![
        path_panel(&xy_area, "xy", track, (0, 1), ("x east [m] (ENU)", "y north [m] (ENU)"), &cmap, true)?,
        path_panel(&xz_area, "xz", track, (0, 2), ("x east [m] (ENU)", "z up [m] (ENU)"), &cmap, false)?,
        speed_bar(&bar_area, &cmap)?,
    ];
    panels.push(error_panel(&bottom, track)?);
    Ok(Figure { width_px, height_px, panels })
}

/// One view of the paths: ENU axes `axes` (0 x east, 1 y north, 2 z up), equal aspect.
fn path_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &'static str,
    track: &FlightTrack,
    (a, b): (usize, usize),
    (x_desc, y_desc): (&str, &str),
    cmap: &ColourMap,
    legend: bool,
) -> Result<Panel, PlotError> {
    let (aw, ah) = area.dim_in_pixel();
    let plot_w = aw.saturating_sub(2 * MARGIN + Y_LABELS);
    let plot_h = ah.saturating_sub(2 * MARGIN + X_LABELS);
    let all = || track.planned_enu_m.iter().copied().chain(track.executed.iter().map(|s| s.enu_m));
    let xe = extent(all().map(|p| p[a])).unwrap_or((0.0, 0.0));
    let ye = extent(all().map(|p| p[b])).unwrap_or((0.0, 0.0));
    let (rx, ry) = equal_aspect(xe, ye, plot_w, plot_h, 0.06, 1.0);
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(rx, ry)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(font(16))
        .axis_desc_style(font(18))
        .light_line_style(WHITE)
        .draw()
        .map_err(draw_error)?;
    let executed = &track.executed;
    let mid = cmap.colour(0.5 * (cmap.lo + cmap.hi));
    chart
        .draw_series(executed.windows(2).filter(|w| w[1].t_s - w[0].t_s < GAP_S).map(|w| {
            let colour = cmap.colour(0.5 * (w[0].speed_mps + w[1].speed_mps));
            PathElement::new(
                vec![(w[0].enu_m[a], w[0].enu_m[b]), (w[1].enu_m[a], w[1].enu_m[b])],
                colour.stroke_width(EXECUTED_WIDTH),
            )
        }))
        .map_err(draw_error)?
        .label("executed (colour: speed)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], mid.stroke_width(EXECUTED_WIDTH)));
    chart
        .draw_series(DashedLineSeries::new(
            track.planned_enu_m.iter().map(|p| (p[a], p[b])),
            8,
            10,
            PLAN_COLOUR.stroke_width(PLAN_WIDTH),
        ))
        .map_err(draw_error)?
        .label(match track.plan_source {
            PlanSource::Uploaded => "planned (uploaded)",
            PlanSource::Reference => "planned (the reference flown)",
        })
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], PLAN_COLOUR.stroke_width(PLAN_WIDTH)));
    if legend {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(Panel::of(name, &chart))
}

/// The colour bar: the map's colours from its low (bottom) to its high (top) value [m/s].
fn speed_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cmap: &ColourMap,
) -> Result<Panel, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(0.0..1.0, cmap.lo..cmap.hi)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_desc("speed [m/s]")
        .label_style(font(16))
        .axis_desc_style(font(18))
        .draw()
        .map_err(draw_error)?;
    let steps = 160;
    let (lo, hi) = (cmap.lo, cmap.hi);
    chart
        .draw_series((0..steps).map(|i| {
            let v0 = lo + (hi - lo) * f64::from(i) / f64::from(steps);
            let v1 = lo + (hi - lo) * f64::from(i + 1) / f64::from(steps);
            Rectangle::new([(0.0, v0), (1.0, v1)], cmap.colour(0.5 * (v0 + v1)).filled())
        }))
        .map_err(draw_error)?;
    Ok(Panel::of("speed_bar", &chart))
}

/// The tracking error over time [m] with its mean.
fn error_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    track: &FlightTrack,
) -> Result<Panel, PlotError> {
    let stats = track.error_stats();
    let times = track.errors.iter().map(|e| e.t_s).chain(track.executed.iter().map(|s| s.t_s));
    let t_end = extent(times).map_or(1.0, |(_, hi)| hi.max(0.1));
    let e_max = stats.map_or(0.0, |s| s.max).max(0.01);
    let y = padded((0.0, e_max), 0.0, 0.0);
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(0.0..t_end, y.start..y.end * 1.15)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc("time since the trajectory started [s]")
        .y_desc("tracking error [m]")
        .label_style(font(16))
        .axis_desc_style(font(18))
        .light_line_style(WHITE)
        .draw()
        .map_err(draw_error)?;
    chart
        .draw_series(LineSeries::new(
            track.errors.iter().map(|e| (e.t_s, e.error_m)),
            ERROR_COLOUR.stroke_width(2),
        ))
        .map_err(draw_error)?
        .label("tracking error (3-D, to the reference)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], ERROR_COLOUR.stroke_width(2)));
    if let Some(s) = stats {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, s.mean), (t_end, s.mean)],
                12,
                6,
                MEAN_COLOUR.stroke_width(2),
            ))
            .map_err(draw_error)?
            .label(format!("mean {:.3} m (RMS {:.3} m, {} samples)", s.mean, s.rms, s.samples))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], MEAN_COLOUR.stroke_width(2)));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(Panel::of("error", &chart))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::draw_bitmap;
    use cyb_flightlog::{ErrorSample, PathSample, PlanSource};

    /// A 3-m circle flown in 10 s at 1 m height, its speed rising from 0 to 3 m/s, its error
    /// `0.02 + 0.01·sin` m.
    fn circle() -> FlightTrack {
        let n = 500;
        let at = |i: usize| {
            let th = std::f64::consts::TAU * i as f64 / n as f64;
            [3.0 * th.cos(), 3.0 * th.sin(), 1.0]
        };
        FlightTrack {
            executed: (0..=n)
                .map(|i| PathSample {
                    t_s: 0.02 * i as f64,
                    enu_m: at(i),
                    speed_mps: 3.0 * i as f64 / n as f64,
                })
                .collect(),
            errors: (0..=n)
                .map(|i| ErrorSample { t_s: 0.02 * i as f64, error_m: 0.02 + 0.01 * (i as f64 * 0.1).sin() })
                .collect(),
            planned_enu_m: (0..=n).map(at).collect(),
            plan_source: PlanSource::Reference,
            trajectory_s: 10.0,
        }
    }

    fn pixel(rgb: &[u8], x: i32, y: i32) -> (u8, u8, u8) {
        let i = (y as usize * SIZE.0 as usize + x as usize) * 3;
        (rgb[i], rgb[i + 1], rgb[i + 2])
    }

    fn count(rgb: &[u8], p: &Panel, c: RGBColor) -> usize {
        let mut n = 0;
        for y in p.y_px[0]..p.y_px[1] {
            for x in p.x_px[0]..p.x_px[1] {
                n += usize::from(pixel(rgb, x, y) == (c.0, c.1, c.2));
            }
        }
        n
    }

    #[test]
    fn the_figure_has_equal_aspect_paths_the_plan_the_speeds_and_the_mean() {
        let track = circle();
        let (rgb, fig) = draw_bitmap(SIZE, |root| draw(&root, &track, "circle")).unwrap();
        assert_eq!((fig.width_px, fig.height_px), SIZE);
        let names: Vec<_> = fig.panels.iter().map(|p| p.name).collect();
        assert_eq!(names, ["xy", "xz", "speed_bar", "error"]);
        let [xy, xz, bar, error] = &fig.panels[..] else { unreachable!() };

        // One metre is as many pixels across as up, in both views.
        for p in [xy, xz] {
            let sx = (p.x_range[1] - p.x_range[0]) / f64::from(p.x_px[1] - p.x_px[0]);
            let sy = (p.y_range[1] - p.y_range[0]) / f64::from(p.y_px[1] - p.y_px[0]);
            assert!((sx / sy - 1.0).abs() < 0.01, "{}: {sx} vs {sy} m/px", p.name);
        }
        assert!(xy.x_range[0] < -3.0 && xy.x_range[1] > 3.0 && xy.y_range[0] < -3.0 && xy.y_range[1] > 3.0);

        // The plan's dashes, and the slow and the fast end of the executed path.
        assert!(count(&rgb, xy, PLAN_COLOUR) > 500, "plan pixels: {}", count(&rgb, xy, PLAN_COLOUR));
        let cmap = ColourMap::new(0.0, 3.0);
        let slow = cmap.colour(0.5 * (0.0 + 3.0 / 500.0));
        let fast = cmap.colour(0.5 * (3.0 + 3.0 * 499.0 / 500.0));
        assert!(count(&rgb, xy, slow) > 0 && count(&rgb, xy, fast) > 0, "the speed's ends on the path");
        // The bar spans the map: its bottom row is the slow colour, its top the fast one.
        let mid_x = (bar.x_px[0] + bar.x_px[1]) / 2;
        let near = |p: (u8, u8, u8), c: RGBColor| {
            [(p.0, c.0), (p.1, c.1), (p.2, c.2)].iter().all(|&(a, b)| (i32::from(a) - i32::from(b)).abs() < 6)
        };
        let (bottom, top) = (pixel(&rgb, mid_x, bar.y_px[1] - 2), pixel(&rgb, mid_x, bar.y_px[0] + 1));
        assert!(near(bottom, cmap.colour(0.0)), "{bottom:?}");
        assert!(near(top, cmap.colour(3.0)), "{top:?}");

        // The mean's dashed line lies on the row of the mean error.
        let mean = track.error_stats().unwrap().mean;
        let frac = (mean - error.y_range[0]) / (error.y_range[1] - error.y_range[0]);
        let row = error.y_px[1] as f64 - frac * f64::from(error.y_px[1] - error.y_px[0]);
        let red_in_row = |y: i32| {
            (error.x_px[0]..error.x_px[1])
                .filter(|&x| pixel(&rgb, x, y) == (MEAN_COLOUR.0, MEAN_COLOUR.1, MEAN_COLOUR.2))
                .count()
        };
        let best = (error.y_px[0]..error.y_px[1]).max_by_key(|&y| red_in_row(y)).unwrap();
        assert!((f64::from(best) - row).abs() <= 2.0, "mean line at row {best}, expected {row:.1}");
        assert!(red_in_row(best) > (error.x_px[1] - error.x_px[0]) as usize / 2, "dashed across the panel");
    }

    #[test]
    fn an_svg_figure_is_text_with_the_title() {
        let (svg, fig) = crate::plot::draw_svg(SIZE, |root| draw(&root, &circle(), "circle 3 m")).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("circle 3 m") && svg.contains("speed [m/s]"));
        assert_eq!(fig.panels.len(), 4);
    }
}
