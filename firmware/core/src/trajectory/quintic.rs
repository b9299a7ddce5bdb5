//! Quintic boundary-value segments: the polynomial that joins two (position, velocity,
//! acceleration) states in a given time, the building block of the plans the vehicle makes itself
//! (takeoff, braking to a hold, landing, the transfer to an uploaded trajectory's start).
//!
//! With `p(τ) = Σ₀⁵ cₖ τᵏ`, `p(0) = p₀, ṗ(0) = v₀, p̈(0) = a₀` fix `c₀ = p₀, c₁ = v₀, c₂ = a₀/2`.
//! Writing the end conditions as the residuals `h = p₁ − p₀ − v₀T − a₀T²/2`, `δv = v₁ − v₀ − a₀T`,
//! `δa = a₁ − a₀`, the remaining three are
//!
//! ```text
//! c₃ = (10h − 4δv·T + δa·T²/2) / T³
//! c₄ = (−15h + 7δv·T − δa·T²) / T⁴
//! c₅ = (6h − 3δv·T + δa·T²/2) / T⁵
//! ```
//!
//! Rest to rest (`v = a = 0` at both ends) over a distance `d` this is the minimum-jerk profile,
//! whose peak speed is `15d/(8T)`.

use super::polynomial::MAX_COEFFS;

/// Peak speed of a rest-to-rest quintic over distance `d` in time `T` is `PEAK_SPEED_FACTOR·d/T`.
pub const PEAK_SPEED_FACTOR: f32 = 15.0 / 8.0;

/// One axis' boundary state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AxisState {
    /// Position (or angle).
    pub p: f32,
    /// First derivative.
    pub v: f32,
    /// Second derivative.
    pub a: f32,
}

impl AxisState {
    /// At rest at `p`.
    pub const fn rest(p: f32) -> Self {
        Self { p, v: 0.0, a: 0.0 }
    }
}

/// The coefficients (ascending powers, padded to [`MAX_COEFFS`]) of the quintic from `s0` to `s1`
/// in `duration_s` (module docs). The caller keeps `duration_s` positive and finite.
pub fn quintic(s0: AxisState, s1: AxisState, duration_s: f32) -> [f32; MAX_COEFFS] {
    let t = duration_s;
    let h = s1.p - s0.p - s0.v * t - 0.5 * s0.a * t * t;
    let dv = s1.v - s0.v - s0.a * t;
    let da = s1.a - s0.a;
    let t2 = t * t;
    let t3 = t2 * t;
    let mut c = [0.0; MAX_COEFFS];
    c[0] = s0.p;
    c[1] = s0.v;
    c[2] = 0.5 * s0.a;
    c[3] = (10.0 * h - 4.0 * dv * t + 0.5 * da * t2) / t3;
    c[4] = (-15.0 * h + 7.0 * dv * t - da * t2) / (t3 * t);
    c[5] = (6.0 * h - 3.0 * dv * t + 0.5 * da * t2) / (t3 * t2);
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(c: &[f32; MAX_COEFFS], t: f32) -> (f32, f32, f32) {
        let mut p = 0.0;
        let mut v = 0.0;
        let mut a = 0.0;
        for k in (0..MAX_COEFFS).rev() {
            p = p * t + c[k];
        }
        for k in (1..MAX_COEFFS).rev() {
            v = v * t + c[k] * k as f32;
        }
        for k in (2..MAX_COEFFS).rev() {
            a = a * t + c[k] * (k * (k - 1)) as f32;
        }
        (p, v, a)
    }

    #[test]
    fn meets_both_boundary_states() {
        let s0 = AxisState { p: 1.0, v: 2.0, a: -1.0 };
        let s1 = AxisState { p: 4.0, v: -0.5, a: 0.3 };
        let c = quintic(s0, s1, 1.7);
        let (p, v, a) = eval(&c, 0.0);
        assert!((p - 1.0).abs() < 1e-5 && (v - 2.0).abs() < 1e-5 && (a + 1.0).abs() < 1e-5);
        let (p, v, a) = eval(&c, 1.7);
        assert!((p - 4.0).abs() < 1e-4 && (v + 0.5).abs() < 1e-4 && (a - 0.3).abs() < 1e-3, "{p} {v} {a}");
    }

    #[test]
    fn rest_to_rest_peaks_at_fifteen_eighths_of_the_mean_speed() {
        let c = quintic(AxisState::rest(0.0), AxisState::rest(2.0), 4.0);
        let (_, v_mid, _) = eval(&c, 2.0);
        assert!((v_mid - PEAK_SPEED_FACTOR * 2.0 / 4.0).abs() < 1e-5);
    }
}
