//! Gains and limits of the geometric controller (always compiled: the stack's configuration
//! carries them, whichever outer loop is built in).

use crate::variants::InnerKind;
use nalgebra::Vector3;

/// Gains and limits of the geometric controller. All are run-time parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometricGains {
    /// Position gain per world axis [1/s²].
    pub kp_per_s2: Vector3<f32>,
    /// Velocity gain per world axis [1/s].
    pub kv_per_s: Vector3<f32>,
    /// Integral gain on position error per world axis [1/s³].
    pub ki_per_s3: Vector3<f32>,
    /// Limit on the integral's contribution to acceleration [m/s²].
    pub integral_limit_mps2: f32,
    /// Attitude gain per body axis [1/s].
    pub k_att_per_s: Vector3<f32>,
    /// Largest commanded tilt [rad]; π allows inverted flight.
    pub max_tilt_rad: f32,
    /// Scale of the rotor/body drag feed-forward (1 = the vehicle model, 0 = off).
    pub drag_compensation: f32,
    /// Scale of the collective's motor-lag lead (1 = the vehicle's motor time constant, 0 = off).
    ///
    /// Each rotor's speed follows its command through a first-order lag `τ_m`, and so, to first
    /// order, does its thrust (`T ∝ ω²`): the collective arrives `τ_m` late. The lead adds
    /// `m c τ_m (j_ref · f̂_ff)`, the reference's rate of change of the feed-forward collective
    /// `m‖a_ref + g e_z‖` times `c τ_m`, so `T_cmd ≈ T_ff(t + c τ_m)`. Over INDI on 25/9/25 it more
    /// than halved the figure-8, slalom and splits mid errors. Over PID on the standard gains it
    /// halves those three too (the circle barely moves), but it crashed the time-optimal slalom on
    /// 5 of 6 seeds, so the standard set keeps it off (see `docs/control.md`).
    pub thrust_lag_compensation: f32,
}

impl GeometricGains {
    /// Faster gains for an inner loop that tracks rates fast, the set INDI flies on by default
    /// (INDI: 90 % of a 3 rad/s roll step in 31 ms in SITL, against PID's 73 ms): position 30,
    /// velocity 9, attitude 30/30/6, about twice the standard set, with the collective's motor-lag
    /// lead on ([`GeometricGains::thrust_lag_compensation`] = 1). PID cannot carry them: its rate
    /// loop is too slow, and over it these gains track the mid missions worse than the standard
    /// set does (2.3–3.2 against 1.4–1.7 cm RMS, `cyb-robust`). The set came from a grid flown on
    /// the time-optimal slalom, the mission most sensitive to the outer gains, and the circle mid,
    /// where the ratio to PID is tightest: the fastest set that flew every time-optimal and fast
    /// indoor mission on every seed (see `docs/control.md`). `cyb-sitl fly --outer-gains agile`.
    pub fn agile() -> Self {
        Self {
            kp_per_s2: Vector3::new(30.0, 30.0, 30.0),
            kv_per_s: Vector3::new(9.0, 9.0, 9.0),
            k_att_per_s: Vector3::new(30.0, 30.0, 6.0),
            thrust_lag_compensation: 1.0,
            ..Self::default()
        }
    }

    /// The set matched to an inner loop: [`GeometricGains::agile`] over INDI, the standard
    /// [`GeometricGains::default`] over PID (and any other inner loop).
    pub fn matched_to(inner: InnerKind) -> Self {
        match inner {
            InnerKind::Indi => Self::agile(),
            _ => Self::default(),
        }
    }
}

impl Default for GeometricGains {
    /// The standard gains: PID's set, and a gentler one for INDI (`--outer-gains standard`).
    fn default() -> Self {
        Self {
            kp_per_s2: Vector3::new(14.0, 14.0, 18.0),
            kv_per_s: Vector3::new(7.0, 7.0, 8.0),
            ki_per_s3: Vector3::new(4.0, 4.0, 6.0),
            integral_limit_mps2: 3.0,
            k_att_per_s: Vector3::new(14.0, 14.0, 5.0),
            max_tilt_rad: core::f32::consts::PI,
            drag_compensation: 1.0,
            thrust_lag_compensation: 0.0,
        }
    }
}
