//! The cost contract the solver minimises, and the quadratic models it builds from it.
//!
//! `J = Σ_{k<h} ℓ_k(x_k, u_k) + ℓ_h(x_h)` over a horizon of `h` stages. The solver asks a [`Cost`]
//! for values and for Gauss–Newton quadratic models (gradient and a positive semi-definite Hessian
//! of the residuals, never second derivatives of the residuals themselves). The penalty on input
//! bounds is the solver's own ([`super::bound_penalty`]) and is added on top.

use super::layout::{InputVec, MatUU, MatUX, MatXX, StateVec};

/// A quadratic model of one stage:
/// `ℓ(x + δx, u + δu) ≈ ℓ + g_xᵀ δx + g_uᵀ δu + ½ δxᵀ H_xx δx + δuᵀ H_ux δx + ½ δuᵀ H_uu δu`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageQuadratic {
    /// `∂ℓ/∂x`.
    pub gx: StateVec,
    /// `∂ℓ/∂u`.
    pub gu: InputVec,
    /// `H_xx`.
    pub hxx: MatXX,
    /// `H_uu`.
    pub huu: MatUU,
    /// `H_ux`.
    pub hux: MatUX,
}

impl StageQuadratic {
    /// All zero.
    pub const ZERO: Self = Self {
        gx: StateVec::from_array_storage(nalgebra::ArrayStorage([[0.0; 10]])),
        gu: InputVec::from_array_storage(nalgebra::ArrayStorage([[0.0; 4]])),
        hxx: MatXX::from_array_storage(nalgebra::ArrayStorage([[0.0; 10]; 10])),
        huu: MatUU::from_array_storage(nalgebra::ArrayStorage([[0.0; 4]; 4])),
        hux: MatUX::from_array_storage(nalgebra::ArrayStorage([[0.0; 4]; 10])),
    };
}

/// A quadratic model of the terminal cost: `ℓ_h(x + δx) ≈ ℓ_h + g_xᵀ δx + ½ δxᵀ H_xx δx`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TerminalQuadratic {
    /// `∂ℓ_h/∂x`.
    pub gx: StateVec,
    /// `H_xx`.
    pub hxx: MatXX,
}

impl TerminalQuadratic {
    /// All zero.
    pub const ZERO: Self = Self { gx: StageQuadratic::ZERO.gx, hxx: StageQuadratic::ZERO.hxx };
}

/// A stage-wise cost over the horizon.
pub trait Cost {
    /// `ℓ_k(x, u)` for `k < h`.
    fn stage(&self, k: usize, x: &StateVec, u: &InputVec) -> f32;
    /// `ℓ_h(x)`, the terminal cost at stage `k = h`.
    fn terminal(&self, k: usize, x: &StateVec) -> f32;
    /// The Gauss–Newton model of `ℓ_k` at `(x, u)`, written into `out` (every field).
    fn quadratize_stage(&self, k: usize, x: &StateVec, u: &InputVec, out: &mut StageQuadratic);
    /// The Gauss–Newton model of `ℓ_h` at `x`, written into `out` (every field).
    fn quadratize_terminal(&self, k: usize, x: &StateVec, out: &mut TerminalQuadratic);
}
