//! INDI parameters. Every gain and every filter cut-off is a run-time parameter.

use nalgebra::Vector3;

/// Gains, filter and guard settings of the INDI inner loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndiConfig {
    /// Rate-error gain per body axis [1/s]: the commanded angular acceleration is
    /// `K·(ω_des − ω) + ω̇_ff`.
    pub rate_gain_per_s: Vector3<f32>,
    /// Lead in the rate loop [s] (0 = none): the commanded acceleration gets `K ⊙ τ_L (ω̇_ff − α_f)`
    /// added, which damps the loop the rotors' lag makes oscillatory (see the module docs; 10 ms
    /// measured best with the default gain and sync filter).
    pub actuator_lead_s: f32,
    /// Scale of the outer loop's angular-acceleration feed-forward (1 = as commanded).
    pub feedforward: f32,
    /// Cut-off of the sync filter applied to the gyro, the specific force and the rotor speeds
    /// alike [Hz].
    pub sync_cutoff_hz: f32,
    /// Rate the controller is called at, for which the sync filter is designed [Hz] (the flight
    /// stack sets it to its inner-loop rate).
    pub sample_rate_hz: f32,
    /// Share of the thrust correction from the measured specific force, in `[0, 1]`: 1 makes the
    /// collective fully incremental (robust to unknown mass and weak rotors), 0 passes the outer
    /// loop's thrust through.
    pub thrust_correction: f32,
    /// Largest thrust correction, as a fraction of the nominal weight.
    pub max_thrust_correction: f32,
    /// Largest magnitude of the torque increment `J(α_cmd − α_f)` per axis [N·m] (a guard against a
    /// corrupted derivative, not a tuning knob).
    pub max_torque_increment_nm: f32,
    /// Rotor-speed feedback older than this is stale and the motor model takes over [s].
    pub feedback_stale_s: f32,
    /// A step longer than this many nominal periods is an overrun: the filters restart [–].
    pub overrun_periods: f32,
    /// Share of the commanded angular acceleration used while on the floor, in `[0, 1]`: the floor
    /// holds the attitude, so a full-authority inversion there only rocks the vehicle on its feet.
    pub ground_gain: f32,
    /// Spin-up (G2) yaw term on (the rotors' inertia from the vehicle description). Off by default:
    /// the tangent `g2 = I_r/(2 c_T ω τ)` at the synchronised (delayed) speed over-predicts large
    /// thrust steps, and in SITL it made aggressive tracking worse (figure-8 time-optimal 9.0 vs
    /// 6.5 cm RMS over the earlier 40/12/40 outer gains) without a measured gain elsewhere.
    pub spin_up: bool,
}

impl Default for IndiConfig {
    fn default() -> Self {
        Self {
            rate_gain_per_s: Vector3::new(120.0, 120.0, 60.0),
            actuator_lead_s: 0.01,
            feedforward: 1.0,
            sync_cutoff_hz: 40.0,
            sample_rate_hz: 1000.0,
            thrust_correction: 1.0,
            max_thrust_correction: 0.6,
            max_torque_increment_nm: 2.0,
            feedback_stale_s: 0.02,
            overrun_periods: 3.0,
            ground_gain: 0.2,
            spin_up: false,
        }
    }
}

/// A parameter out of its range: which, its value, what is allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndiConfigError {
    /// Field name, e.g. `sync_cutoff_hz`.
    pub field: &'static str,
    /// The value found.
    pub value: f32,
    /// What is allowed.
    pub allowed: &'static str,
}

impl core::fmt::Display for IndiConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "INDI parameter '{}' = {}: {}", self.field, self.value, self.allowed)
    }
}

impl IndiConfig {
    /// Checks every field against its range.
    pub fn validate(&self) -> Result<(), IndiConfigError> {
        let err = |field, value: f32, allowed| Err(IndiConfigError { field, value, allowed });
        for (i, field) in
            ["rate_gain_per_s.x", "rate_gain_per_s.y", "rate_gain_per_s.z"].into_iter().enumerate()
        {
            let k = self.rate_gain_per_s[i];
            if !(k.is_finite() && k > 0.0 && k <= 500.0) {
                return err(field, k, "must be within (0, 500] 1/s");
            }
        }
        if !(self.actuator_lead_s.is_finite() && (0.0..=0.1).contains(&self.actuator_lead_s)) {
            return err("actuator_lead_s", self.actuator_lead_s, "must be within [0, 0.1] s");
        }
        if !(self.feedforward.is_finite() && (0.0..=2.0).contains(&self.feedforward)) {
            return err("feedforward", self.feedforward, "must be within [0, 2]");
        }
        if !(self.sample_rate_hz.is_finite()
            && self.sample_rate_hz >= 100.0
            && self.sample_rate_hz <= 20_000.0)
        {
            return err("sample_rate_hz", self.sample_rate_hz, "must be within [100, 20000] Hz");
        }
        let c = self.sync_cutoff_hz;
        if !(c.is_finite() && c >= 1.0 && c < 0.45 * self.sample_rate_hz) {
            return err("sync_cutoff_hz", c, "must be ≥ 1 Hz and below 0.45 × sample_rate_hz");
        }
        if !(self.thrust_correction.is_finite() && (0.0..=1.0).contains(&self.thrust_correction)) {
            return err("thrust_correction", self.thrust_correction, "must be within [0, 1]");
        }
        if !(self.max_thrust_correction.is_finite() && (0.0..=2.0).contains(&self.max_thrust_correction)) {
            return err(
                "max_thrust_correction",
                self.max_thrust_correction,
                "must be within [0, 2] (× weight)",
            );
        }
        if !(self.max_torque_increment_nm.is_finite() && self.max_torque_increment_nm > 0.0) {
            return err("max_torque_increment_nm", self.max_torque_increment_nm, "must be finite and > 0");
        }
        if !(self.feedback_stale_s.is_finite() && self.feedback_stale_s > 0.0 && self.feedback_stale_s <= 1.0)
        {
            return err("feedback_stale_s", self.feedback_stale_s, "must be within (0, 1] s");
        }
        if !(self.ground_gain.is_finite() && (0.0..=1.0).contains(&self.ground_gain)) {
            return err("ground_gain", self.ground_gain, "must be within [0, 1]");
        }
        if !(self.overrun_periods.is_finite() && self.overrun_periods >= 1.5) {
            return err("overrun_periods", self.overrun_periods, "must be finite and ≥ 1.5");
        }
        Ok(())
    }
}
