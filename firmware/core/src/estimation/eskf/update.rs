//! The generic measurement update: innovation covariance, χ² gate, Joseph form, injection, reset.
//!
//! For a measurement with innovation `ν = z ⊖ h(x̂)` (m-vector), Jacobian `H = ∂ν/∂δx` (m × 15) and
//! noise `R` (m × m):
//!
//! ```text
//! S   = H P Hᵀ + R                  (inverted through its Cholesky factor; fails → Singular)
//! NIS = νᵀ S⁻¹ ν                    (> gate → Rejected { nis })
//! K   = P Hᵀ S⁻¹
//! δx̂  = K ν
//! P   ← (I − K H) P (I − K H)ᵀ + K R Kᵀ      (Joseph form: stays symmetric positive semi-definite)
//! x̂   ← x̂ ⊞ δx̂
//! P   ← G P Gᵀ,  G = reset Jacobian of δθ̂ (see `nominal::reset_jacobian`)
//! ```
//!
//! Nothing is written unless every step succeeded and the result is finite.

use super::nominal::{IDX_ATTITUDE, Matrix15, NominalState, reset_jacobian, symmetrise};
use nalgebra::{SMatrix, SVector, Vector3};

/// A linearised measurement of `M` components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearised<const M: usize> {
    /// Innovation `ν = z ⊖ h(x̂)`.
    pub innovation: SVector<f32, M>,
    /// `H = ∂ν/∂δx`.
    pub jacobian: SMatrix<f32, M, 15>,
    /// Measurement noise covariance `R`.
    pub noise: SMatrix<f32, M, M>,
}

/// Why an update was not applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UpdateFailure {
    /// NIS above the gate.
    Rejected {
        /// The NIS of the refused innovation.
        nis: f32,
    },
    /// `S` not positive definite, or something non-finite along the way.
    Singular,
    /// The measurement itself was non-finite or degenerate before linearisation.
    NonFinite,
    /// The model does not hold in the current state (e.g. the magnetometer heading above its tilt
    /// limit); nothing was fused.
    OutOfEnvelope,
}

/// Fuses `m` into `(x, p)` with NIS gate `gate`; returns the NIS when applied (module docs).
pub fn fuse<const M: usize>(
    x: &mut NominalState,
    p: &mut Matrix15,
    m: &Linearised<M>,
    gate: f32,
) -> Result<f32, UpdateFailure> {
    let finite = |s: &[f32]| s.iter().all(|c| c.is_finite());
    if !finite(m.innovation.as_slice()) {
        return Err(UpdateFailure::NonFinite);
    }
    if !finite(m.jacobian.as_slice()) || !finite(m.noise.as_slice()) {
        return Err(UpdateFailure::Singular);
    }
    let h = &m.jacobian;
    let hp = h * *p;
    let s = hp * h.transpose() + m.noise;
    let s = (s + s.transpose()) * 0.5;
    let chol = s.cholesky().ok_or(UpdateFailure::Singular)?;
    let s_inv_nu = chol.solve(&m.innovation);
    let nis = m.innovation.dot(&s_inv_nu);
    if !nis.is_finite() || nis < 0.0 {
        return Err(UpdateFailure::Singular);
    }
    if nis > gate {
        return Err(UpdateFailure::Rejected { nis });
    }
    // K = P Hᵀ S⁻¹ = (S⁻¹ H P)ᵀ, since P and S are symmetric.
    let k = chol.solve(&hp).transpose();
    let dx = k * m.innovation;
    let a = Matrix15::identity() - k * h;
    let p_upd = a * *p * a.transpose() + k * m.noise * k.transpose();
    let x_new = x.boxplus(&dx);
    let dtheta = Vector3::new(dx[IDX_ATTITUDE], dx[IDX_ATTITUDE + 1], dx[IDX_ATTITUDE + 2]);
    let g = reset_jacobian(&dtheta);
    let p_new = symmetrise(&(g * p_upd * g.transpose()));
    if !x_new.is_finite() || !finite(p_new.as_slice()) {
        return Err(UpdateFailure::Singular);
    }
    *x = x_new;
    *p = p_new;
    Ok(nis)
}

#[cfg(test)]
mod tests {
    use super::super::nominal::IDX_POSITION;
    use super::*;

    fn position_x(z: f32, x: &NominalState, r: f32) -> Linearised<1> {
        let mut h = SMatrix::<f32, 1, 15>::zeros();
        h[(0, IDX_POSITION)] = 1.0;
        Linearised {
            innovation: SVector::from([z - x.position_m.x]),
            jacobian: h,
            noise: SMatrix::from([[r]]),
        }
    }

    #[test]
    fn scalar_update_matches_the_textbook() {
        let mut x = NominalState::zero();
        let mut p = Matrix15::identity();
        let nis = fuse(&mut x, &mut p, &position_x(1.0, &NominalState::zero(), 1.0), 100.0);
        assert_eq!(nis, Ok(0.5));
        assert!((x.position_m.x - 0.5).abs() < 1e-6);
        assert!((p[(0, 0)] - 0.5).abs() < 1e-6);
    }

    #[test]
    fn singular_and_gated_updates_leave_the_state_alone() {
        let mut x = NominalState::zero();
        let mut p = Matrix15::zeros();
        assert_eq!(
            fuse(&mut x, &mut p, &position_x(1.0, &NominalState::zero(), 0.0), 100.0),
            Err(UpdateFailure::Singular)
        );
        let mut p = Matrix15::identity();
        let r = fuse(&mut x, &mut p, &position_x(10.0, &NominalState::zero(), 1.0), 9.0);
        assert_eq!(r, Err(UpdateFailure::Rejected { nis: 50.0 }));
        assert_eq!(x, NominalState::zero());
        let r = fuse(&mut x, &mut p, &position_x(f32::NAN, &NominalState::zero(), 1.0), 9.0);
        assert_eq!(r, Err(UpdateFailure::NonFinite));
    }
}
