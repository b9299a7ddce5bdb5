//! A piecewise polynomial trajectory in fixed storage.
//!
//! Segment `i` covers trajectory time `[s_i, s_i + h_i]`, where `s_i = Σ_{j<i} h_j` is its start and
//! `h_i` its duration. On each of the four axes (x, y, z in the world frame ENU [m], and yaw [rad]) the
//! segment is a polynomial of degree ≤ 7 in *local* time `τ = t − s_i ∈ [0, h_i]`:
//!
//! ```text
//! p(τ) = Σ_{k=0}^{7} c_k τ^k,      p^(d)(τ) = Σ_{k=d}^{7} c_k · k!/(k−d)! · τ^(k−d)
//! ```
//!
//! Local time keeps the polynomial well conditioned in `f32`: `τ` stays within one segment, so no
//! power of a large time is ever formed (the global `t` itself is an `f32`, good to ~1 µs at 10 s).
//!
//! Evaluation at trajectory time `t`: `t` is clamped to `[0, T]` (`T = Σ h_i`; NaN is taken as 0), the
//! segment is found by binary search on the start times (at a joint the later segment is used), and each
//! derivative is a Horner loop. Nothing in [`Trajectory::evaluate`] can fail or panic: every segment was
//! checked (finite coefficients, finite positive duration) when it was pushed.

use super::error::TrajectoryError;
use crate::frames::{Vec3, World};
use crate::graph::Trajectory;
use crate::types::FlatOutput;

/// Segments a [`PiecewisePolynomial`] holds at most.
pub const MAX_SEGMENTS: usize = 128;
/// Coefficients per axis and segment (polynomial degree ≤ `MAX_COEFFS − 1` = 7).
pub const MAX_COEFFS: usize = 8;
/// Axes per segment: x, y, z [m] and yaw [rad], in that order.
pub const AXES: usize = 4;

/// `FALLING[k][d] = k!/(k−d)!` (zero for `d > k`): the factor of `c_k` in the `d`-th derivative.
const FALLING: [[f32; 5]; MAX_COEFFS] = falling_factorials();

const fn falling_factorials() -> [[f32; 5]; MAX_COEFFS] {
    let mut table = [[0.0f32; 5]; MAX_COEFFS];
    let mut k = 0;
    while k < MAX_COEFFS {
        let mut d = 0;
        let mut product = 1.0f32;
        while d < 5 && d <= k {
            table[k][d] = product;
            product *= (k - d) as f32;
            d += 1;
        }
        k += 1;
    }
    table
}

/// One polynomial segment: duration and coefficients in local time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolySegment {
    /// Duration `h` [s]; the segment covers local time `τ ∈ [0, h]`.
    pub duration_s: f32,
    /// `coeffs[axis][k]` multiplies `τ^k` (τ in seconds). Axes: x, y, z [m], yaw [rad].
    pub coeffs: [[f32; MAX_COEFFS]; AXES],
}

impl PolySegment {
    /// An all-zero segment of zero duration (not pushable; a placeholder for fixed storage).
    pub const ZERO: PolySegment = PolySegment { duration_s: 0.0, coeffs: [[0.0; MAX_COEFFS]; AXES] };

    /// A segment that holds `position_m` (world ENU) and `yaw_rad` for `duration_s`.
    pub fn hold(position_m: Vec3<World>, yaw_rad: f32, duration_s: f32) -> Self {
        let mut coeffs = [[0.0; MAX_COEFFS]; AXES];
        coeffs[0][0] = position_m.x();
        coeffs[1][0] = position_m.y();
        coeffs[2][0] = position_m.z();
        coeffs[3][0] = yaw_rad;
        Self { duration_s, coeffs }
    }

    /// The same path flown `factor` times as fast: duration `T / factor`, and `c_k · factorᵏ`, so
    /// that `p'(τ) = p(factor · τ)` (velocities scale by `factor`, accelerations by `factor²`).
    pub fn time_scaled(&self, factor: f32) -> Self {
        let mut s = *self;
        s.duration_s /= factor;
        for axis in &mut s.coeffs {
            let mut scale = 1.0;
            for c in axis.iter_mut() {
                *c *= scale;
                scale *= factor;
            }
        }
        s
    }

    /// Checks what [`PiecewisePolynomial::try_push`] requires, reporting `index` in the error.
    fn validate(&self, index: usize) -> Result<(), TrajectoryError> {
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(TrajectoryError::InvalidDuration { index, duration_s: self.duration_s });
        }
        for (axis, row) in self.coeffs.iter().enumerate() {
            if let Some(power) = row.iter().position(|c| !c.is_finite()) {
                return Err(TrajectoryError::NonFiniteCoefficient { index, axis, power });
            }
        }
        Ok(())
    }

    /// The flat output at local time `tau_s` (not clamped: the caller keeps it in `[0, duration_s]`).
    pub fn evaluate_local(&self, tau_s: f32) -> FlatOutput {
        let x = derivatives::<5>(&self.coeffs[0], tau_s);
        let y = derivatives::<5>(&self.coeffs[1], tau_s);
        let z = derivatives::<5>(&self.coeffs[2], tau_s);
        let yaw = derivatives::<3>(&self.coeffs[3], tau_s);
        FlatOutput {
            position_m: Vec3::new(x[0], y[0], z[0]),
            velocity_mps: Vec3::new(x[1], y[1], z[1]),
            acceleration_mps2: Vec3::new(x[2], y[2], z[2]),
            jerk_mps3: Vec3::new(x[3], y[3], z[3]),
            snap_mps4: Vec3::new(x[4], y[4], z[4]),
            yaw_rad: yaw[0],
            yaw_rate_radps: yaw[1],
            yaw_accel_radps2: yaw[2],
        }
    }
}

/// Derivatives `0..D` (D ≤ 5) of `Σ c_k τ^k` at `tau`, each by a Horner loop.
#[inline]
fn derivatives<const D: usize>(c: &[f32; MAX_COEFFS], tau: f32) -> [f32; D] {
    let mut out = [0.0; D];
    for (d, value) in out.iter_mut().enumerate() {
        let mut acc = 0.0f32;
        for k in (d..MAX_COEFFS).rev() {
            acc = acc * tau + c[k] * FALLING[k][d];
        }
        *value = acc;
    }
    out
}

/// A trajectory of up to [`MAX_SEGMENTS`] polynomial segments, back to back from `t = 0`.
///
/// Invariants: `start_s[0] = 0`, `start_s[i+1] = start_s[i] + segments[i].duration_s`, every stored
/// segment has finite coefficients and a finite positive duration, and `duration_s` (the total) is
/// finite. Storage is `MAX_SEGMENTS · (4·8 + 2)` `f32`s (about 17 KiB); no heap.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewisePolynomial {
    segments: [PolySegment; MAX_SEGMENTS],
    start_s: [f32; MAX_SEGMENTS],
    len: usize,
    duration_s: f32,
}

impl Default for PiecewisePolynomial {
    fn default() -> Self {
        Self::new()
    }
}

impl PiecewisePolynomial {
    /// An empty trajectory (duration 0; evaluates to [`FlatOutput::default`]).
    pub const fn new() -> Self {
        Self {
            segments: [PolySegment::ZERO; MAX_SEGMENTS],
            start_s: [0.0; MAX_SEGMENTS],
            len: 0,
            duration_s: 0.0,
        }
    }

    /// A trajectory of `segments`, in order. Fails on the first segment [`try_push`](Self::try_push)
    /// refuses.
    pub fn from_segments(segments: &[PolySegment]) -> Result<Self, TrajectoryError> {
        let mut trajectory = Self::new();
        for segment in segments {
            trajectory.try_push(*segment)?;
        }
        Ok(trajectory)
    }

    /// Appends `segment` after the last one. Refuses (and leaves `self` unchanged) when full, when the
    /// duration is not finite and positive, or when a coefficient is not finite.
    pub fn try_push(&mut self, segment: PolySegment) -> Result<(), TrajectoryError> {
        if self.len == MAX_SEGMENTS {
            return Err(TrajectoryError::CapacityFull { capacity: MAX_SEGMENTS });
        }
        segment.validate(self.len)?;
        let end_s = self.duration_s + segment.duration_s;
        if !end_s.is_finite() {
            return Err(TrajectoryError::InvalidDuration { index: self.len, duration_s: segment.duration_s });
        }
        self.segments[self.len] = segment;
        self.start_s[self.len] = self.duration_s;
        self.len += 1;
        self.duration_s = end_s;
        Ok(())
    }

    /// Removes every segment.
    pub fn clear(&mut self) {
        self.len = 0;
        self.duration_s = 0.0;
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no segment.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Segment `i`, if it exists.
    pub fn segment(&self, i: usize) -> Option<&PolySegment> {
        self.segments[..self.len].get(i)
    }

    /// Start time of segment `i` on the trajectory clock [s], if it exists.
    pub fn segment_start_s(&self, i: usize) -> Option<f32> {
        self.start_s[..self.len].get(i).copied()
    }

    /// The segments in order.
    pub fn segments(&self) -> &[PolySegment] {
        &self.segments[..self.len]
    }

    /// Index of the segment that covers `t_s` (already clamped to `[0, T]`) and the local time in it.
    /// At a joint the later segment wins; `t = T` falls in the last segment at `τ = h`.
    fn locate(&self, t_s: f32) -> (usize, f32) {
        let starts = &self.start_s[..self.len];
        // Segments whose start ≤ t form a prefix (starts increase); `len ≥ 1` and `starts[0] = 0 ≤ t`.
        let i = starts.partition_point(|&s| s <= t_s).saturating_sub(1);
        let tau = (t_s - starts[i]).clamp(0.0, self.segments[i].duration_s);
        (i, tau)
    }
}

impl Trajectory for PiecewisePolynomial {
    fn duration_s(&self) -> f32 {
        self.duration_s
    }

    fn evaluate(&self, t_s: f32) -> FlatOutput {
        if self.len == 0 {
            return FlatOutput::default();
        }
        let t = if t_s.is_nan() { 0.0 } else { t_s.clamp(0.0, self.duration_s) };
        let (i, tau) = self.locate(t);
        self.segments[i].evaluate_local(tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// x = 1 + 2τ − τ² + 0.5τ³ + 0.25τ⁴ − 0.1τ⁵ + 0.02τ⁶ − 0.003τ⁷; y = 3x; z = −x; yaw = 0.1 + 0.2τ + 0.3τ².
    fn known_segment(duration_s: f32) -> PolySegment {
        let x = [1.0, 2.0, -1.0, 0.5, 0.25, -0.1, 0.02, -0.003];
        let mut coeffs = [[0.0; MAX_COEFFS]; AXES];
        for k in 0..MAX_COEFFS {
            coeffs[0][k] = x[k];
            coeffs[1][k] = 3.0 * x[k];
            coeffs[2][k] = -x[k];
        }
        coeffs[3][..3].copy_from_slice(&[0.1, 0.2, 0.3]);
        PolySegment { duration_s, coeffs }
    }

    /// Analytic derivatives of the x polynomial above, in f64.
    fn analytic_x(tau: f64) -> [f64; 5] {
        let c = [1.0, 2.0, -1.0, 0.5, 0.25, -0.1, 0.02, -0.003];
        let mut out = [0.0; 5];
        for (d, o) in out.iter_mut().enumerate() {
            for (k, ck) in c.iter().enumerate().skip(d) {
                let falling: f64 = (0..d).map(|j| (k - j) as f64).product();
                *o += ck * falling * tau.powi((k - d) as i32);
            }
        }
        out
    }

    #[test]
    fn evaluation_matches_analytic_derivatives() {
        let traj = PiecewisePolynomial::from_segments(&[known_segment(2.0)]).unwrap();
        for &t in &[0.0f32, 0.3, 1.0, 1.7, 2.0] {
            let f = traj.evaluate(t);
            let a = analytic_x(t as f64);
            let got = [f.position_m, f.velocity_mps, f.acceleration_mps2, f.jerk_mps3, f.snap_mps4];
            for d in 0..5 {
                assert_relative_eq!(got[d].x() as f64, a[d], epsilon = 1e-5, max_relative = 1e-5);
                assert_relative_eq!(got[d].y() as f64, 3.0 * a[d], epsilon = 1e-5, max_relative = 1e-5);
                assert_relative_eq!(got[d].z() as f64, -a[d], epsilon = 1e-5, max_relative = 1e-5);
            }
            assert_relative_eq!(f.yaw_rad, 0.1 + 0.2 * t + 0.3 * t * t, epsilon = 1e-6);
            assert_relative_eq!(f.yaw_rate_radps, 0.2 + 0.6 * t, epsilon = 1e-6);
            assert_relative_eq!(f.yaw_accel_radps2, 0.6, epsilon = 1e-6);
        }
    }

    #[test]
    fn a_time_scaled_segment_flies_the_same_path_faster() {
        let s = known_segment(2.0);
        let fast = s.time_scaled(2.0);
        assert_eq!(fast.duration_s, 1.0);
        for &t in &[0.0f32, 0.4, 1.1, 2.0] {
            let (a, b) = (s.evaluate_local(t), fast.evaluate_local(t / 2.0));
            assert_relative_eq!((a.position_m - b.position_m).norm(), 0.0, epsilon = 1e-5);
            assert_relative_eq!((2.0 * a.velocity_mps - b.velocity_mps).norm(), 0.0, epsilon = 1e-4);
            assert_relative_eq!(
                (4.0 * a.acceleration_mps2 - b.acceleration_mps2).norm(),
                0.0,
                epsilon = 1e-3
            );
        }
    }

    #[test]
    fn derivatives_agree_with_finite_differences() {
        let traj = PiecewisePolynomial::from_segments(&[known_segment(2.0)]).unwrap();
        let h = 1e-3f32;
        for &t in &[0.2f32, 0.9, 1.5] {
            let (lo, mid, hi) = (traj.evaluate(t - h), traj.evaluate(t), traj.evaluate(t + h));
            let central = |a: f32, b: f32| (b - a) / (2.0 * h);
            assert_relative_eq!(
                central(lo.position_m.x(), hi.position_m.x()),
                mid.velocity_mps.x(),
                epsilon = 2e-3
            );
            assert_relative_eq!(
                central(lo.velocity_mps.y(), hi.velocity_mps.y()),
                mid.acceleration_mps2.y(),
                epsilon = 5e-3
            );
            assert_relative_eq!(
                central(lo.acceleration_mps2.z(), hi.acceleration_mps2.z()),
                mid.jerk_mps3.z(),
                epsilon = 5e-3
            );
            assert_relative_eq!(
                central(lo.jerk_mps3.x(), hi.jerk_mps3.x()),
                mid.snap_mps4.x(),
                epsilon = 5e-3
            );
            assert_relative_eq!(central(lo.yaw_rad, hi.yaw_rad), mid.yaw_rate_radps, epsilon = 1e-3);
        }
    }

    #[test]
    fn lookup_uses_local_time_and_the_later_segment_at_joints() {
        let a = PolySegment::hold(Vec3::new(1.0, 0.0, 0.0), 0.0, 1.0);
        let mut b = PolySegment::hold(Vec3::new(2.0, 0.0, 0.0), 0.5, 0.5);
        b.coeffs[0][1] = 4.0; // x = 2 + 4τ on the second segment
        let c = PolySegment::hold(Vec3::new(9.0, 0.0, 0.0), 1.0, 2.0);
        let traj = PiecewisePolynomial::from_segments(&[a, b, c]).unwrap();
        assert_eq!(traj.len(), 3);
        assert_eq!(traj.segment_start_s(1), Some(1.0));
        assert_eq!(traj.segment_start_s(2), Some(1.5));
        assert_eq!(traj.segment_start_s(3), None);
        assert_relative_eq!(traj.duration_s(), 3.5);
        assert_eq!(traj.evaluate(0.999).position_m.x(), 1.0);
        assert_eq!(traj.evaluate(1.0).position_m.x(), 2.0);
        assert_relative_eq!(traj.evaluate(1.25).position_m.x(), 3.0);
        assert_relative_eq!(traj.evaluate(1.25).velocity_mps.x(), 4.0);
        assert_eq!(traj.evaluate(1.5).position_m.x(), 9.0);
        assert_eq!(traj.evaluate(3.5).yaw_rad, 1.0);
    }

    #[test]
    fn time_is_clamped_to_the_trajectory() {
        let traj = PiecewisePolynomial::from_segments(&[known_segment(2.0)]).unwrap();
        assert_eq!(traj.evaluate(-5.0), traj.evaluate(0.0));
        assert_eq!(traj.evaluate(f32::NAN), traj.evaluate(0.0));
        assert_eq!(traj.evaluate(7.0), traj.evaluate(2.0));
        assert_eq!(traj.evaluate(f32::INFINITY), traj.evaluate(2.0));
        assert!(traj.evaluate(2.0).is_finite());
        let empty = PiecewisePolynomial::new();
        assert!(empty.is_empty());
        assert_eq!(empty.duration_s(), 0.0);
        assert_eq!(empty.evaluate(1.0), FlatOutput::default());
    }

    #[test]
    fn bad_segments_and_a_full_trajectory_are_refused() {
        let mut traj = PiecewisePolynomial::new();
        let zero = PolySegment::hold(Vec3::zeros(), 0.0, 0.0);
        assert_eq!(traj.try_push(zero), Err(TrajectoryError::InvalidDuration { index: 0, duration_s: 0.0 }));
        let nan_time = PolySegment { duration_s: f32::NAN, ..zero };
        assert!(matches!(traj.try_push(nan_time), Err(TrajectoryError::InvalidDuration { .. })));
        let mut bad = PolySegment::hold(Vec3::zeros(), 0.0, 1.0);
        bad.coeffs[2][5] = f32::INFINITY;
        assert_eq!(
            traj.try_push(bad),
            Err(TrajectoryError::NonFiniteCoefficient { index: 0, axis: 2, power: 5 })
        );
        let huge = PolySegment::hold(Vec3::zeros(), 0.0, f32::MAX);
        traj.try_push(huge).unwrap();
        assert!(matches!(traj.try_push(huge), Err(TrajectoryError::InvalidDuration { index: 1, .. })));
        assert_eq!(traj.len(), 1);

        let mut full = PiecewisePolynomial::new();
        let ok = PolySegment::hold(Vec3::zeros(), 0.0, 0.1);
        for _ in 0..MAX_SEGMENTS {
            full.try_push(ok).unwrap();
        }
        assert_eq!(full.try_push(ok), Err(TrajectoryError::CapacityFull { capacity: MAX_SEGMENTS }));
        assert_eq!(full.len(), MAX_SEGMENTS);
        assert_relative_eq!(full.duration_s(), 12.8, epsilon = 1e-4);
    }

    #[test]
    fn storage_is_not_larger_than_the_coefficients() {
        let floats = MAX_SEGMENTS * (AXES * MAX_COEFFS + 2) + 4;
        assert!(core::mem::size_of::<PiecewisePolynomial>() <= floats * 4);
    }
}
