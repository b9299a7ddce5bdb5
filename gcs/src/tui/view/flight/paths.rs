//! The paths on the flight canvases, as canvas shapes: the executed path coloured by speed, the
//! reference flown, and the planned path. Consecutive samples are joined by lines, except across
//! a gap of more than [`GAP_S`] (a link outage, or a reboot that restarted the clock), and long
//! histories are thinned to at most [`MAX_SEGMENTS`] lines, keeping the newest sample.

use super::super::palette;
use super::projection::Projection;
use crate::tui::model::ring::Ring;
use crate::tui::model::samples::{PositionSample, ReferenceSample};
use ratatui::style::Color;
use ratatui::widgets::canvas::{Line, Painter, Shape};

/// A silence longer than this breaks a path [s].
pub const GAP_S: f64 = 1.0;
/// The most lines one path is drawn with.
pub const MAX_SEGMENTS: usize = 4000;

/// Every `stride`-th index of `0..len`, and the last one.
fn thinned(len: usize) -> impl Iterator<Item = usize> {
    let stride = len.div_ceil(MAX_SEGMENTS).max(1);
    (0..len).filter(move |i| i % stride == 0 || i + 1 == len)
}

/// Draws the polyline through `points` (time [s], canvas point, colour of the line to it).
fn polyline(painter: &mut Painter, points: impl Iterator<Item = (f64, (f64, f64), Color)>) {
    let mut previous: Option<(f64, (f64, f64))> = None;
    for (t, p, color) in points {
        if !(t.is_finite() && p.0.is_finite() && p.1.is_finite()) {
            // A sample without a position breaks the path instead of drawing to a corner.
            previous = None;
            continue;
        }
        match previous {
            Some((t0, p0)) if (0.0..=GAP_S).contains(&(t - t0)) => {
                Line::new(p0.0, p0.1, p.0, p.1, color).draw(painter);
            }
            _ => {
                if let Some((x, y)) = painter.get_point(p.0, p.1) {
                    painter.paint(x, y, color);
                }
            }
        }
        previous = Some((t, p));
    }
}

/// The estimate's path, each line coloured by the speed at its end ([`palette::speed`]).
pub struct SpeedPath<'a> {
    /// The estimates.
    pub samples: &'a Ring<PositionSample>,
    /// The canvas.
    pub projection: Projection,
    /// The speed at the top of the ramp [m/s].
    pub full_scale_mps: f32,
}

impl Shape for SpeedPath<'_> {
    fn draw(&self, painter: &mut Painter) {
        let points = thinned(self.samples.len()).filter_map(|i| self.samples.get(i)).map(|s| {
            let color = palette::speed(s.speed_mps(), self.full_scale_mps);
            (s.time_s, self.projection.project(s.position_ned_m), color)
        });
        polyline(painter, points);
    }
}

/// The reference flown, in one colour.
pub struct ReferencePath<'a> {
    /// The references.
    pub samples: &'a Ring<ReferenceSample>,
    /// The canvas.
    pub projection: Projection,
}

impl Shape for ReferencePath<'_> {
    fn draw(&self, painter: &mut Painter) {
        let points = thinned(self.samples.len())
            .filter_map(|i| self.samples.get(i))
            .map(|s| (s.time_s, self.projection.project(s.position_ned_m), palette::REFERENCE));
        polyline(painter, points);
    }
}

/// The planned path (points of the uploaded trajectory, in order), in one colour.
pub struct PlanPath<'a> {
    /// Its points, local NED [m].
    pub points_ned_m: &'a [[f32; 3]],
    /// The canvas.
    pub projection: Projection,
}

impl Shape for PlanPath<'_> {
    fn draw(&self, painter: &mut Painter) {
        let n = self.points_ned_m.len();
        let points = thinned(n).map(|i| (0.0, self.projection.project(self.points_ned_m[i]), palette::PLAN));
        polyline(painter, points);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_first_and_the_newest_and_bounds_the_count() {
        assert_eq!(thinned(3).collect::<Vec<_>>(), [0, 1, 2]);
        let t: Vec<_> = thinned(18_000).collect();
        assert!(t.len() <= MAX_SEGMENTS + 1, "{}", t.len());
        assert_eq!((t[0], *t.last().unwrap()), (0, 17_999));
        assert_eq!(thinned(0).count(), 0);
    }
}
