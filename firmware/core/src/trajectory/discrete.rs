//! A trajectory of time-stamped samples with interpolation, in fixed storage.
//!
//! Between samples `a` (time `t_a`) and `b` (time `t_b`), with `h = t_b − t_a` and `s = (t − t_a)/h`:
//!
//! - position: cubic Hermite through both positions with both velocities,
//!   `p = h00·p_a + h10·h·v_a + h01·p_b + h11·h·v_b` with `h00 = 2s³−3s²+1`, `h10 = s³−2s²+s`,
//!   `h01 = −2s³+3s²`, `h11 = s³−s²`; velocity is its exact time derivative;
//! - acceleration: linear, `a = (1−s)·a_a + s·a_b`; jerk is its slope `(a_b − a_a)/h`; snap is zero;
//! - yaw: linear in the stored value (store yaw *unwrapped* — continuous, no ±π jumps); yaw rate is its
//!   slope; yaw acceleration is zero.
//!
//! At a sample time the result is that sample exactly. Trajectory time runs from the first sample's time
//! to the last's; outside that, time is clamped (NaN is taken as the first time).

use super::error::TrajectoryError;
use crate::frames::{Vec3, World};
use crate::graph::Trajectory;
use crate::types::FlatOutput;

/// One sample: the flat output at trajectory time `t_s`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TrajectorySample {
    /// Trajectory time [s], ≥ 0.
    pub t_s: f32,
    /// Position, world ENU [m].
    pub position_m: Vec3<World>,
    /// Velocity, world ENU [m/s].
    pub velocity_mps: Vec3<World>,
    /// Acceleration, world ENU [m/s²].
    pub acceleration_mps2: Vec3<World>,
    /// Yaw, unwrapped [rad].
    pub yaw_rad: f32,
}

impl TrajectorySample {
    fn is_finite(&self) -> bool {
        self.t_s.is_finite()
            && self.position_m.is_finite()
            && self.velocity_mps.is_finite()
            && self.acceleration_mps2.is_finite()
            && self.yaw_rad.is_finite()
    }

    /// The sample as a flat output with the given higher derivatives.
    fn flat(&self, jerk_mps3: Vec3<World>, yaw_rate_radps: f32) -> FlatOutput {
        FlatOutput {
            position_m: self.position_m,
            velocity_mps: self.velocity_mps,
            acceleration_mps2: self.acceleration_mps2,
            jerk_mps3,
            snap_mps4: Vec3::zeros(),
            yaw_rad: self.yaw_rad,
            yaw_rate_radps,
            yaw_accel_radps2: 0.0,
        }
    }
}

/// Up to `N` samples with strictly increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteTrajectory<const N: usize> {
    samples: [TrajectorySample; N],
    len: usize,
}

impl<const N: usize> Default for DiscreteTrajectory<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> DiscreteTrajectory<N> {
    /// An empty trajectory (evaluates to [`FlatOutput::default`]).
    pub fn new() -> Self {
        Self { samples: [TrajectorySample::default(); N], len: 0 }
    }

    /// Appends `sample`. Refuses (leaving `self` unchanged) when full, when a value is not finite, or
    /// when its time is negative or not after the previous sample's.
    pub fn try_push(&mut self, sample: TrajectorySample) -> Result<(), TrajectoryError> {
        let index = self.len;
        if index == N {
            return Err(TrajectoryError::CapacityFull { capacity: N });
        }
        if !sample.is_finite() {
            return Err(TrajectoryError::NonFiniteSample { index });
        }
        let previous_s = self.last().map_or(0.0, |s| s.t_s);
        let increasing = if index == 0 { sample.t_s >= 0.0 } else { sample.t_s > previous_s };
        if !increasing {
            return Err(TrajectoryError::TimeNotIncreasing { index, t_s: sample.t_s, previous_s });
        }
        self.samples[index] = sample;
        self.len += 1;
        Ok(())
    }

    /// Removes every sample.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The samples in order.
    pub fn samples(&self) -> &[TrajectorySample] {
        &self.samples[..self.len]
    }

    fn last(&self) -> Option<&TrajectorySample> {
        self.samples().last()
    }

    /// Interpolates between samples `a` and `b` at `t` (with `a.t_s ≤ t ≤ b.t_s`).
    fn interpolate(a: &TrajectorySample, b: &TrajectorySample, t: f32) -> FlatOutput {
        let h = b.t_s - a.t_s;
        let s = ((t - a.t_s) / h).clamp(0.0, 1.0);
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) =
            (2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2);
        // d/dt of the basis (the h10, h11 terms already carry the 1/h of d/dt against their factor h).
        let (d00, d10, d01, d11) = (
            (6.0 * s2 - 6.0 * s) / h,
            3.0 * s2 - 4.0 * s + 1.0,
            (6.0 * s - 6.0 * s2) / h,
            3.0 * s2 - 2.0 * s,
        );
        FlatOutput {
            position_m: a.position_m * h00
                + a.velocity_mps * (h10 * h)
                + b.position_m * h01
                + b.velocity_mps * (h11 * h),
            velocity_mps: a.position_m * d00
                + a.velocity_mps * d10
                + b.position_m * d01
                + b.velocity_mps * d11,
            acceleration_mps2: a.acceleration_mps2 * (1.0 - s) + b.acceleration_mps2 * s,
            jerk_mps3: (b.acceleration_mps2 - a.acceleration_mps2) * (1.0 / h),
            snap_mps4: Vec3::zeros(),
            yaw_rad: a.yaw_rad * (1.0 - s) + b.yaw_rad * s,
            yaw_rate_radps: (b.yaw_rad - a.yaw_rad) / h,
            yaw_accel_radps2: 0.0,
        }
    }
}

impl<const N: usize> Trajectory for DiscreteTrajectory<N> {
    /// The last sample's time [s].
    fn duration_s(&self) -> f32 {
        self.last().map_or(0.0, |s| s.t_s)
    }

    fn evaluate(&self, t_s: f32) -> FlatOutput {
        let samples = self.samples();
        let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
            return FlatOutput::default();
        };
        if samples.len() == 1 {
            return first.flat(Vec3::zeros(), 0.0);
        }
        let t = if t_s.is_nan() { first.t_s } else { t_s.clamp(first.t_s, last.t_s) };
        // Index of the first sample after t, kept in 1..len so that (i−1, i) is a valid interval.
        let i = samples.partition_point(|s| s.t_s <= t).clamp(1, samples.len() - 1);
        let (a, b) = (&samples[i - 1], &samples[i]);
        if t == a.t_s {
            let h = b.t_s - a.t_s;
            return a
                .flat((b.acceleration_mps2 - a.acceleration_mps2) * (1.0 / h), (b.yaw_rad - a.yaw_rad) / h);
        }
        Self::interpolate(a, b, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample(t_s: f32, x: f32, vx: f32, ax: f32, yaw: f32) -> TrajectorySample {
        TrajectorySample {
            t_s,
            position_m: Vec3::new(x, -x, 2.0 * x),
            velocity_mps: Vec3::new(vx, -vx, 2.0 * vx),
            acceleration_mps2: Vec3::new(ax, 0.0, 0.0),
            yaw_rad: yaw,
        }
    }

    fn three_samples() -> DiscreteTrajectory<4> {
        let mut traj = DiscreteTrajectory::<4>::new();
        traj.try_push(sample(0.0, 0.0, 0.0, 1.0, 0.0)).unwrap();
        traj.try_push(sample(0.5, 0.3, 1.1, 0.5, 0.2)).unwrap();
        traj.try_push(sample(1.25, 1.0, 0.4, -2.0, -0.1)).unwrap();
        traj
    }

    #[test]
    fn interpolation_hits_every_sample_exactly() {
        let traj = three_samples();
        for s in traj.samples() {
            let f = traj.evaluate(s.t_s);
            assert_eq!(f.position_m, s.position_m);
            assert_eq!(f.velocity_mps, s.velocity_mps);
            assert_eq!(f.acceleration_mps2, s.acceleration_mps2);
            assert_eq!(f.yaw_rad, s.yaw_rad);
        }
        assert_relative_eq!(traj.duration_s(), 1.25);
    }

    #[test]
    fn hermite_velocity_is_the_derivative_of_position() {
        let traj = three_samples();
        let h = 1e-3;
        for &t in &[0.1f32, 0.4, 0.8, 1.1] {
            let v = (traj.evaluate(t + h).position_m.x() - traj.evaluate(t - h).position_m.x()) / (2.0 * h);
            assert_relative_eq!(v, traj.evaluate(t).velocity_mps.x(), epsilon = 2e-3);
        }
        let mid = traj.evaluate(0.25);
        assert_relative_eq!(mid.acceleration_mps2.x(), 0.75, epsilon = 1e-6);
        assert_relative_eq!(mid.jerk_mps3.x(), -1.0, epsilon = 1e-6);
        assert_relative_eq!(mid.yaw_rad, 0.1, epsilon = 1e-6);
        assert_relative_eq!(mid.yaw_rate_radps, 0.4, epsilon = 1e-5);
    }

    #[test]
    fn time_is_clamped_and_empty_is_default() {
        let traj = three_samples();
        assert_eq!(traj.evaluate(-1.0), traj.evaluate(0.0));
        assert_eq!(traj.evaluate(f32::NAN), traj.evaluate(0.0));
        assert_eq!(traj.evaluate(9.0).position_m, traj.samples()[2].position_m);
        assert_eq!(DiscreteTrajectory::<2>::new().evaluate(0.3), FlatOutput::default());
    }

    #[test]
    fn bad_samples_and_a_full_trajectory_are_refused() {
        let mut traj = three_samples();
        assert_eq!(
            traj.try_push(sample(1.25, 0.0, 0.0, 0.0, 0.0)),
            Err(TrajectoryError::TimeNotIncreasing { index: 3, t_s: 1.25, previous_s: 1.25 })
        );
        assert_eq!(
            traj.try_push(sample(2.0, f32::NAN, 0.0, 0.0, 0.0)),
            Err(TrajectoryError::NonFiniteSample { index: 3 })
        );
        traj.try_push(sample(2.0, 0.0, 0.0, 0.0, 0.0)).unwrap();
        assert_eq!(
            traj.try_push(sample(3.0, 0.0, 0.0, 0.0, 0.0)),
            Err(TrajectoryError::CapacityFull { capacity: 4 })
        );
        let mut negative = DiscreteTrajectory::<2>::new();
        assert!(matches!(
            negative.try_push(sample(-0.1, 0.0, 0.0, 0.0, 0.0)),
            Err(TrajectoryError::TimeNotIncreasing { index: 0, .. })
        ));
    }
}
