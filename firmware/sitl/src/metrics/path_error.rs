//! Tracking error as the paper defines it: the 3-D distance from a position to the *nearest point* of
//! the planned path (not to the reference of the same instant).
//!
//! The path is the polyline through the plan sampled every `dt` (1 ms by default, so at 14 m/s the
//! chords are 14 mm long and their sagitta is far below a millimetre). The nearest point is searched
//! over the whole path: chunks of [`CHUNK`] chords keep an axis-aligned bounding box, and a chunk is
//! skipped when its box is farther than the best distance found so far.

use nalgebra::Vector3;

/// Chords per bounding-box chunk.
const CHUNK: usize = 64;

/// A planned path prepared for nearest-point queries.
#[derive(Clone, Debug)]
pub struct PlannedPath {
    points: Vec<Vector3<f64>>,
    boxes: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl PlannedPath {
    /// From path points in order; an empty list becomes the single point at the origin.
    pub fn new(mut points: Vec<Vector3<f64>>) -> Self {
        if points.is_empty() {
            points.push(Vector3::zeros());
        }
        let mut boxes = Vec::new();
        let chords = points.len().saturating_sub(1).max(1);
        for start in (0..chords).step_by(CHUNK) {
            let end = (start + CHUNK).min(points.len() - 1);
            let mut lo = points[start];
            let mut hi = points[start];
            for p in &points[start..=end] {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            boxes.push((lo, hi));
        }
        Self { points, boxes }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Length of the polyline [m].
    pub fn length_m(&self) -> f64 {
        self.points.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    /// Index of the point nearest `p` among points `from ..= from + window` (clamped to the path): a
    /// monotone alignment, when each query starts from the previous answer, that cannot jump to
    /// another branch of a self-crossing path further along than `window` points.
    pub fn nearest_index_after(&self, p: &Vector3<f64>, from: usize, window: usize) -> usize {
        let last = self.points.len() - 1;
        let from = from.min(last);
        let to = from.saturating_add(window).min(last);
        let mut best = from;
        let mut best_sq = f64::INFINITY;
        for (i, q) in self.points[from..=to].iter().enumerate() {
            let d = (q - p).norm_squared();
            if d < best_sq {
                best_sq = d;
                best = from + i;
            }
        }
        best
    }

    /// Distance from `p` to the nearest point of the path [m].
    pub fn distance_m(&self, p: &Vector3<f64>) -> f64 {
        if self.points.len() == 1 {
            return (p - self.points[0]).norm();
        }
        let mut best_sq = f64::INFINITY;
        for (k, (lo, hi)) in self.boxes.iter().enumerate() {
            let d = (lo - p).sup(&(p - hi)).sup(&Vector3::zeros());
            if d.norm_squared() >= best_sq {
                continue;
            }
            let start = k * CHUNK;
            let end = (start + CHUNK).min(self.points.len() - 1);
            for i in start..end {
                best_sq = best_sq.min(segment_distance_sq(p, &self.points[i], &self.points[i + 1]));
            }
        }
        best_sq.sqrt()
    }
}

/// Squared distance from `p` to the segment `a–b`.
fn segment_distance_sq(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let len_sq = ab.norm_squared();
    let t = if len_sq > 0.0 { ((p - a).dot(&ab) / len_sq).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t - p).norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_sampled_circle_is_radial() {
        let pts: Vec<_> = (0..=2000)
            .map(|i| {
                let a = i as f64 / 2000.0 * std::f64::consts::TAU;
                Vector3::new(2.0 * a.cos(), 2.0 * a.sin(), 1.0)
            })
            .collect();
        let path = PlannedPath::new(pts);
        assert!((path.distance_m(&Vector3::new(0.0, 0.0, 1.0)) - 2.0).abs() < 1e-4);
        assert!((path.distance_m(&Vector3::new(2.3, 0.0, 1.0)) - 0.3).abs() < 1e-4);
        assert!((path.distance_m(&Vector3::new(0.0, -2.0, 1.4)) - 0.4).abs() < 1e-4);
        assert!((path.length_m() - 4.0 * std::f64::consts::PI).abs() < 1e-3);
    }

    #[test]
    fn pruned_search_equals_brute_force() {
        let pts: Vec<_> =
            (0..1000).map(|i| Vector3::new((i as f64 * 0.01).sin() * 3.0, i as f64 * 0.005, 0.0)).collect();
        let path = PlannedPath::new(pts.clone());
        for q in [Vector3::new(0.5, 1.0, 0.3), Vector3::new(-4.0, 2.0, -1.0), Vector3::new(3.0, 4.9, 0.0)] {
            let brute =
                pts.windows(2).map(|w| segment_distance_sq(&q, &w[0], &w[1])).fold(f64::INFINITY, f64::min);
            assert!((path.distance_m(&q) - brute.sqrt()).abs() < 1e-12);
        }
    }
}
