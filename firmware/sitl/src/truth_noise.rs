//! Optional noise on the true state handed to the diagnostic `truth` estimator, so a controller can
//! be judged on a perfect estimate and on a plausibly noisy one without bringing in a real estimator.
//!
//! Each field is perturbed by independent zero-mean Gaussian noise of the configured 1-σ, drawn from
//! the simulator's seeded `TruthEstimate` stream, so a seed still reproduces the flight bit for bit.

use cyb_core::frames::{Attitude, Vec3};
use cyb_core::types::VehicleState;
use cyb_sim::noise::{NoiseSource, NoiseStream};
use nalgebra::{UnitQuaternion, Vector3};

/// 1-σ of the noise added to each part of the true state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TruthNoise {
    /// Position, per axis [m].
    pub position_std_m: f64,
    /// Velocity, per axis [m/s].
    pub velocity_std_mps: f64,
    /// Attitude, per axis of a small rotation [rad].
    pub attitude_std_rad: f64,
    /// Body rate, per axis [rad/s].
    pub body_rate_std_radps: f64,
}

impl TruthNoise {
    /// True when every σ is zero (the estimate is the truth).
    pub fn is_off(&self) -> bool {
        *self == TruthNoise::default()
    }
}

/// Draws and applies [`TruthNoise`].
#[derive(Clone, Debug)]
pub struct TruthPerturber {
    noise: TruthNoise,
    stream: NoiseStream,
}

impl TruthPerturber {
    /// A perturber on the `TruthEstimate` stream of `seed`.
    pub fn new(noise: TruthNoise, seed: u64) -> Self {
        Self { noise, stream: NoiseStream::new(seed, NoiseSource::TruthEstimate) }
    }

    /// `truth` with noise added.
    pub fn perturb(&mut self, truth: &VehicleState) -> VehicleState {
        if self.noise.is_off() {
            return *truth;
        }
        let n = self.noise;
        let mut draw = |std: f64| -> Vector3<f32> { self.stream.gaussian3_iso(std).map(|c| c as f32) };
        let dp = draw(n.position_std_m);
        let dv = draw(n.velocity_std_mps);
        let dtheta = draw(n.attitude_std_rad);
        let dw = draw(n.body_rate_std_radps);
        let mut s = *truth;
        s.position_m += Vec3::from_raw(dp);
        s.velocity_mps += Vec3::from_raw(dv);
        s.attitude = Attitude(truth.attitude.0 * UnitQuaternion::from_scaled_axis(dtheta));
        s.body_rate_radps += Vec3::from_raw(dw);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_noise_is_the_identity_and_noise_has_its_spread() {
        let truth = VehicleState::default();
        let mut off = TruthPerturber::new(TruthNoise::default(), 1);
        assert_eq!(off.perturb(&truth), truth);
        let mut on = TruthPerturber::new(TruthNoise { position_std_m: 0.01, ..TruthNoise::default() }, 1);
        let n = 4000;
        let var: f64 =
            (0..n).map(|_| (on.perturb(&truth).position_m.x() as f64).powi(2)).sum::<f64>() / n as f64;
        assert!((var.sqrt() - 0.01).abs() < 0.001, "σ = {}", var.sqrt());
    }
}
