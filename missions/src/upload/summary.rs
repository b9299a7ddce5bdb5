//! What a trajectory asks of the vehicle, in numbers, for display before an upload.
//!
//! The trajectory is sampled densely: every segment at `n + 1` evenly spaced local times from 0 to
//! its end, `n = max(`[`MIN_SAMPLES_PER_SEGMENT`]`, ⌈h / `[`MAX_SAMPLE_DT_S`]`⌉)`, so short segments
//! are not skipped and no interval is longer than the feasibility check's. At each sample the
//! quantities are those of [`feasibility::check`](cyb_core::trajectory::feasibility::check), from the
//! same core code:
//!
//! - collective thrust `T = m‖a + g·e_z‖` [N];
//! - tilt `acos(z_b · e_z)` and body rates (FLU) from the flat map
//!   ([`flat_to_attitude`]); the yaw rate only where the tilt is below the check's
//!   `yaw_check_tilt_rad` (45°), where the check looks at it too. Samples where the map has no
//!   attitude (free fall) are counted in [`TrajectorySummary::singular_samples`].
//!
//! Peaks and the bounding box are over the samples (a peak between samples can be slightly higher).

use cyb_core::control::flatness::flat_to_attitude;
use cyb_core::frames::Vec3;
use cyb_core::graph::Trajectory;
use cyb_core::trajectory::PiecewisePolynomial;
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use cyb_core::vehicle::{GRAVITY_MPS2, VehicleParams};

/// Fewest samples per segment.
pub const MIN_SAMPLES_PER_SEGMENT: usize = 64;
/// Longest interval between samples [s] (that of the vehicle's check).
pub const MAX_SAMPLE_DT_S: f32 = 0.01;

/// A trajectory in numbers (module docs). Positions are world ENU [m]; zeros for no segments.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TrajectorySummary {
    /// Segments.
    pub segment_count: usize,
    /// Total duration [s].
    pub duration_s: f32,
    /// Position at `t = 0`, world ENU [m].
    pub start_enu_m: [f32; 3],
    /// Position at the end, world ENU [m].
    pub end_enu_m: [f32; 3],
    /// Smallest x, y, z over the samples, world ENU [m].
    pub bbox_min_enu_m: [f32; 3],
    /// Largest x, y, z over the samples, world ENU [m].
    pub bbox_max_enu_m: [f32; 3],
    /// Peak speed [m/s].
    pub peak_speed_mps: f32,
    /// Peak acceleration magnitude [m/s²].
    pub peak_acceleration_mps2: f32,
    /// Peak collective thrust the vehicle would need [N].
    pub peak_thrust_n: f32,
    /// The rotors' maximum collective thrust [N], for comparison.
    pub max_collective_thrust_n: f32,
    /// Peak tilt of the thrust axis from vertical [deg].
    pub peak_tilt_deg: f32,
    /// Peak magnitude of the body rates roll, pitch, yaw (FLU) [rad/s]; yaw below 45° tilt only.
    pub peak_body_rate_radps: [f32; 3],
    /// Samples taken.
    pub samples: usize,
    /// Samples where no attitude follows (free fall): tilt and rates are not known there.
    pub singular_samples: usize,
}

/// Summarises `trajectory` as flown by `vehicle` (module docs).
pub fn summarize(trajectory: &PiecewisePolynomial, vehicle: &VehicleParams) -> TrajectorySummary {
    let yaw_check_tilt_rad = FeasibilityLimits::default().yaw_check_tilt_rad;
    let segments = trajectory.segments();
    let position = |p: Vec3<cyb_core::frames::World>| [p.x(), p.y(), p.z()];
    let mut s = TrajectorySummary {
        segment_count: segments.len(),
        duration_s: trajectory.duration_s(),
        start_enu_m: [0.0; 3],
        end_enu_m: [0.0; 3],
        bbox_min_enu_m: [f32::INFINITY; 3],
        bbox_max_enu_m: [f32::NEG_INFINITY; 3],
        peak_speed_mps: 0.0,
        peak_acceleration_mps2: 0.0,
        peak_thrust_n: 0.0,
        max_collective_thrust_n: vehicle.max_collective_thrust_n(),
        peak_tilt_deg: 0.0,
        peak_body_rate_radps: [0.0; 3],
        samples: 0,
        singular_samples: 0,
    };
    let (Some(first), Some(last)) = (segments.first(), segments.last()) else {
        s.bbox_min_enu_m = [0.0; 3];
        s.bbox_max_enu_m = [0.0; 3];
        return s;
    };
    s.start_enu_m = position(first.evaluate_local(0.0).position_m);
    s.end_enu_m = position(last.evaluate_local(last.duration_s).position_m);
    for seg in segments {
        let n = MIN_SAMPLES_PER_SEGMENT.max((seg.duration_s / MAX_SAMPLE_DT_S).ceil() as usize);
        for k in 0..=n {
            let tau = (seg.duration_s * k as f32 / n as f32).min(seg.duration_s);
            let r = seg.evaluate_local(tau);
            s.samples += 1;
            for (axis, v) in position(r.position_m).into_iter().enumerate() {
                s.bbox_min_enu_m[axis] = s.bbox_min_enu_m[axis].min(v);
                s.bbox_max_enu_m[axis] = s.bbox_max_enu_m[axis].max(v);
            }
            s.peak_speed_mps = s.peak_speed_mps.max(r.velocity_mps.norm());
            s.peak_acceleration_mps2 = s.peak_acceleration_mps2.max(r.acceleration_mps2.norm());
            let thrust_accel = r.acceleration_mps2 + Vec3::new(0.0, 0.0, GRAVITY_MPS2);
            s.peak_thrust_n = s.peak_thrust_n.max(vehicle.mass_kg * thrust_accel.norm());
            let Some(flat) = flat_to_attitude(&r) else {
                s.singular_samples += 1;
                continue;
            };
            let tilt_rad = flat.attitude.tilt_rad();
            s.peak_tilt_deg = s.peak_tilt_deg.max(tilt_rad.to_degrees());
            let axes = if tilt_rad < yaw_check_tilt_rad { 3 } else { 2 };
            for axis in 0..axes {
                let rate = flat.body_rate_radps.raw()[axis].abs();
                s.peak_body_rate_radps[axis] = s.peak_body_rate_radps[axis].max(rate);
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::trajectory::PolySegment;

    #[test]
    fn a_hold_needs_its_weight_and_nothing_else() {
        let v = VehicleParams::reference();
        let hold = PolySegment::hold(Vec3::new(1.0, -2.0, 3.0), 0.4, 2.0);
        let s = summarize(&PiecewisePolynomial::from_segments(&[hold]).unwrap(), &v);
        assert_eq!(s.segment_count, 1);
        assert_eq!(s.duration_s, 2.0);
        assert_eq!(s.start_enu_m, [1.0, -2.0, 3.0]);
        assert_eq!(s.end_enu_m, [1.0, -2.0, 3.0]);
        assert_eq!((s.bbox_min_enu_m, s.bbox_max_enu_m), ([1.0, -2.0, 3.0], [1.0, -2.0, 3.0]));
        assert_eq!((s.peak_speed_mps, s.peak_acceleration_mps2), (0.0, 0.0));
        assert!((s.peak_thrust_n - v.mass_kg * GRAVITY_MPS2).abs() < 1e-5, "{}", s.peak_thrust_n);
        assert!(s.peak_tilt_deg < 1e-3, "{}", s.peak_tilt_deg);
        assert!(s.peak_body_rate_radps.iter().all(|&w| w < 1e-6), "{:?}", s.peak_body_rate_radps);
        assert_eq!((s.samples, s.singular_samples), (201, 0));
    }

    #[test]
    fn a_short_segment_is_sampled_too_and_nothing_is_all_zeros() {
        let v = VehicleParams::reference();
        let hold = PolySegment::hold(Vec3::zeros(), 0.0, 0.001);
        let s = summarize(&PiecewisePolynomial::from_segments(&[hold]).unwrap(), &v);
        assert_eq!(s.samples, MIN_SAMPLES_PER_SEGMENT + 1);
        let empty = summarize(&PiecewisePolynomial::new(), &v);
        assert_eq!((empty.segment_count, empty.samples, empty.bbox_min_enu_m), (0, 0, [0.0; 3]));
    }

    #[test]
    fn the_summary_serializes_with_unit_names() {
        let hold = PolySegment::hold(Vec3::zeros(), 0.0, 1.0);
        let s = summarize(&PiecewisePolynomial::from_segments(&[hold]).unwrap(), &VehicleParams::reference());
        let text = toml::to_string(&s).unwrap();
        for key in ["peak_thrust_n", "peak_tilt_deg", "peak_body_rate_radps", "bbox_min_enu_m"] {
            assert!(text.contains(key), "{text}");
        }
    }
}
