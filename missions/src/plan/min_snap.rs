//! Minimum-snap rest-to-rest spline through timed points.
//!
//! Given points `q_0 … q_M` at times `t_0 < … < t_M`, find the trajectory `p(t)` that passes every
//! point at its time, is at rest at both ends (velocity, acceleration and jerk zero) and minimises
//! `∫ ‖p⁗(t)‖² dt`. Its Euler–Lagrange equation is `p⁽⁸⁾ = 0`, so on each segment `p` is a polynomial of
//! degree 7, and optimality at a fixed interior point asks for continuity of derivatives 1…6 there
//! (C6). Those conditions,
//!
//! ```text
//! start:        p(t_0) = q_0,  p' = p'' = p''' = 0                          4
//! each joint j: p_{j−1}(t_j) = q_j,  p_j(t_j) = q_j,  p^(d) continuous, d=1..6   8 · (M−1)
//! end:          p(t_M) = q_M,  p' = p'' = p''' = 0                          4
//! ```
//!
//! are `8M` linear equations in the `8M` coefficients: the minimum-snap solution *is* the unique
//! degree-7 spline, found by one dense LU factorisation (solved for x, y, z and yaw at once).
//!
//! Conditioning: each segment is written in normalised time `s = τ/h ∈ [0, 1]`, `p = Σ a_k s^k`, so the
//! `d`-th time derivative at `s = 1` is `d!/h^d · Σ_k C(k,d) a_k`. A continuity row between segments of
//! durations `h_L`, `h_R` is divided by `d!` and multiplied by `min(h_L, h_R)^d`, so every entry is a
//! binomial coefficient times a ratio ≤ 1. The residual `‖A a − b‖∞` is checked after the solve. The
//! core's local-time coefficients are `c_k = a_k / h^k`, converted to `f32`.

use super::error::PlanError;
use cyb_core::trajectory::{AXES, MAX_COEFFS, MAX_SEGMENTS, PiecewisePolynomial, PolySegment};
use nalgebra::DMatrix;

/// Highest derivative pinned to zero at the rest ends (jerk).
const REST_ORDER: usize = 3;
/// Highest derivative kept continuous at interior points (C6).
const CONTINUITY_ORDER: usize = 6;
/// Allowed residual of the linear solve, relative to the largest right-hand side (at least 1 m).
const RELATIVE_RESIDUAL_TOLERANCE: f64 = 1e-9;

/// A point to pass at a given time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedPoint {
    /// Time on the plan's clock [s].
    pub t_s: f64,
    /// Position, world ENU [m].
    pub position_m: [f64; 3],
    /// Yaw [rad], taken as given (unwrap before if the sequence crosses ±π).
    pub yaw_rad: f64,
}

impl TimedPoint {
    /// The four planned axes: x, y, z [m], yaw [rad].
    fn axes(&self) -> [f64; AXES] {
        [self.position_m[0], self.position_m[1], self.position_m[2], self.yaw_rad]
    }
}

/// `C(k, d)`, the binomial coefficient, as `f64`.
fn binomial(k: usize, d: usize) -> f64 {
    if d > k {
        return 0.0;
    }
    (0..d).fold(1.0, |acc, j| acc * (k - j) as f64 / (j + 1) as f64)
}

/// The minimum-snap rest-to-rest trajectory through `points`, as a core trajectory starting at `t = 0`
/// (the first point's time maps to 0).
pub fn plan_rest_to_rest(points: &[TimedPoint]) -> Result<PiecewisePolynomial, PlanError> {
    Ok(PiecewisePolynomial::from_segments(&rest_to_rest_segments(points)?)?)
}

/// The segments of [`plan_rest_to_rest`], one per pair of consecutive points, for appending to a larger
/// trajectory.
pub fn rest_to_rest_segments(points: &[TimedPoint]) -> Result<Vec<PolySegment>, PlanError> {
    let durations_s = check_points(points)?;
    let (a, b) = assemble(points, &durations_s);
    let solution = a.clone().lu().solve(&b).ok_or(PlanError::Singular)?;
    let residual = (&a * &solution - &b).amax();
    let tolerance = RELATIVE_RESIDUAL_TOLERANCE * b.amax().max(1.0);
    if residual.is_nan() || residual > tolerance {
        return Err(PlanError::Residual { residual, tolerance });
    }
    Ok(to_segments(&solution, &durations_s))
}

/// Checks the points and returns the segment durations [s].
fn check_points(points: &[TimedPoint]) -> Result<Vec<f64>, PlanError> {
    if points.len() < 2 {
        return Err(PlanError::TooFewPoints { count: points.len() });
    }
    let segments = points.len() - 1;
    if segments > MAX_SEGMENTS {
        return Err(PlanError::TooManySegments { count: segments, max: MAX_SEGMENTS });
    }
    for (index, p) in points.iter().enumerate() {
        if !p.t_s.is_finite() {
            return Err(PlanError::NonFinite { index, field: "t_s" });
        }
        if !p.position_m.iter().all(|v| v.is_finite()) {
            return Err(PlanError::NonFinite { index, field: "position_m" });
        }
        if !p.yaw_rad.is_finite() {
            return Err(PlanError::NonFinite { index, field: "yaw_rad" });
        }
    }
    let mut durations_s = Vec::with_capacity(segments);
    for (i, pair) in points.windows(2).enumerate() {
        let h = pair[1].t_s - pair[0].t_s;
        // An f32 duration must stay positive too: the core refuses zero-length segments.
        if !(h > 0.0 && (h as f32) > 0.0) {
            return Err(PlanError::TimeNotIncreasing {
                index: i + 1,
                t_s: pair[1].t_s,
                previous_s: pair[0].t_s,
            });
        }
        durations_s.push(h);
    }
    Ok(durations_s)
}

/// The `8M × 8M` system `A a = b` (see the module docs); unknown `8i + k` is `a_k` of segment `i`, and
/// `b` has one column per axis.
fn assemble(points: &[TimedPoint], durations_s: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let m = durations_s.len();
    let n = MAX_COEFFS * m;
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, AXES);
    let mut row = 0;
    // Start: position, then derivatives 1..=3 zero (a_d = 0).
    a[(row, 0)] = 1.0;
    set_rhs(&mut b, row, &points[0]);
    row += 1;
    for d in 1..=REST_ORDER {
        a[(row, d)] = 1.0;
        row += 1;
    }
    for j in 1..m {
        let (left, right) = (MAX_COEFFS * (j - 1), MAX_COEFFS * j);
        // Left segment ends at q_j: Σ a_k = q_j.
        for k in 0..MAX_COEFFS {
            a[(row, left + k)] = 1.0;
        }
        set_rhs(&mut b, row, &points[j]);
        row += 1;
        // Right segment starts at q_j.
        a[(row, right)] = 1.0;
        set_rhs(&mut b, row, &points[j]);
        row += 1;
        let (h_left, h_right) = (durations_s[j - 1], durations_s[j]);
        let h_min = h_left.min(h_right);
        for d in 1..=CONTINUITY_ORDER {
            let w_left = (h_min / h_left).powi(d as i32);
            let w_right = (h_min / h_right).powi(d as i32);
            for k in d..MAX_COEFFS {
                a[(row, left + k)] = w_left * binomial(k, d);
            }
            a[(row, right + d)] = -w_right;
            row += 1;
        }
    }
    // End: position, then derivatives 1..=3 zero.
    let last = MAX_COEFFS * (m - 1);
    for k in 0..MAX_COEFFS {
        a[(row, last + k)] = 1.0;
    }
    set_rhs(&mut b, row, &points[m]);
    row += 1;
    for d in 1..=REST_ORDER {
        for k in d..MAX_COEFFS {
            a[(row, last + k)] = binomial(k, d);
        }
        row += 1;
    }
    debug_assert_eq!(row, n);
    (a, b)
}

/// Row `row` of `b` is the four axes of `p`.
fn set_rhs(b: &mut DMatrix<f64>, row: usize, p: &TimedPoint) {
    for (axis, v) in p.axes().into_iter().enumerate() {
        b[(row, axis)] = v;
    }
}

/// Normalised coefficients → core segments in local time: `c_k = a_k / h^k`.
fn to_segments(solution: &DMatrix<f64>, durations_s: &[f64]) -> Vec<PolySegment> {
    durations_s
        .iter()
        .enumerate()
        .map(|(i, &h)| {
            let mut coeffs = [[0.0f32; MAX_COEFFS]; AXES];
            for (axis, row) in coeffs.iter_mut().enumerate() {
                let mut h_pow = 1.0;
                for (k, c) in row.iter_mut().enumerate() {
                    *c = (solution[(MAX_COEFFS * i + k, axis)] / h_pow) as f32;
                    h_pow *= h;
                }
            }
            PolySegment { duration_s: h as f32, coeffs }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::graph::Trajectory;

    fn point(t_s: f64, x: f64, yaw_rad: f64) -> TimedPoint {
        TimedPoint { t_s, position_m: [x, -x, 1.0 + x], yaw_rad }
    }

    #[test]
    fn single_segment_is_the_septic_smoothstep() {
        // 0 → 1 in 2 s at rest: x(s) = 35s⁴ − 84s⁵ + 70s⁶ − 20s⁷, peak speed 35/16 · D/T.
        let traj = plan_rest_to_rest(&[point(0.0, 0.0, 0.0), point(2.0, 1.0, 0.5)]).unwrap();
        let f = traj.evaluate(1.0);
        assert!((f.position_m.x() - 0.5).abs() < 1e-6);
        assert!((f.velocity_mps.x() - 35.0 / 32.0).abs() < 1e-5);
        assert!((f.yaw_rad - 0.25).abs() < 1e-6);
    }

    #[test]
    fn bad_points_are_refused() {
        assert!(matches!(
            plan_rest_to_rest(&[point(0.0, 0.0, 0.0)]),
            Err(PlanError::TooFewPoints { count: 1 })
        ));
        let repeated = [point(0.0, 0.0, 0.0), point(1.0, 1.0, 0.0), point(1.0, 2.0, 0.0)];
        assert!(matches!(plan_rest_to_rest(&repeated), Err(PlanError::TimeNotIncreasing { index: 2, .. })));
        let nan = [point(0.0, 0.0, 0.0), point(1.0, f64::NAN, 0.0)];
        assert!(matches!(
            plan_rest_to_rest(&nan),
            Err(PlanError::NonFinite { index: 1, field: "position_m" })
        ));
        let many: Vec<_> = (0..=MAX_SEGMENTS + 1).map(|i| point(i as f64, 0.0, 0.0)).collect();
        assert!(matches!(plan_rest_to_rest(&many), Err(PlanError::TooManySegments { .. })));
    }

    #[test]
    fn binomials() {
        assert_eq!(binomial(7, 3), 35.0);
        assert_eq!(binomial(6, 6), 1.0);
        assert_eq!(binomial(3, 4), 0.0);
    }
}
