//! The linearisation the solver builds along its current plan: per stage, the dynamics' Jacobians and
//! the cost's quadratic model. Rebuilt each iteration; nothing in it outlives a solve.

use super::cost::{StageQuadratic, TerminalQuadratic};
use super::layout::{MatXU, MatXX};

/// Jacobians and cost models along the plan.
#[derive(Clone, Debug)]
pub struct Cache<const N: usize> {
    /// `A_k = ∂F/∂x` at `(x_k, u_k)`.
    pub a: [MatXX; N],
    /// `B_k = ∂F/∂u` at `(x_k, u_k)`.
    pub b: [MatXU; N],
    /// The cost model of stage `k`, bound penalty included.
    pub stage: [StageQuadratic; N],
    /// The terminal cost model.
    pub terminal: TerminalQuadratic,
}

impl<const N: usize> Default for Cache<N> {
    fn default() -> Self {
        Self {
            a: [MatXX::zeros(); N],
            b: [MatXU::zeros(); N],
            stage: [StageQuadratic::ZERO; N],
            terminal: TerminalQuadratic::ZERO,
        }
    }
}
