//! Scratch the sweeps write: the Riccati gains and the candidate plan of the forward sweep.

use super::layout::{InputVec, MatUX, StateVec};

/// Gains and the candidate plan.
#[derive(Clone, Debug)]
pub struct Workspace<const N: usize> {
    /// Feedback gain `K_k`.
    pub gain: [MatUX; N],
    /// Feed-forward step `d_k`.
    pub feedforward: [InputVec; N],
    /// The forward sweep's states, `x_{k+1}` at index `k`.
    pub candidate_x: [StateVec; N],
    /// The forward sweep's inputs.
    pub candidate_u: [InputVec; N],
    /// The model's predicted decrease, `(Σ dᵀQ_u, Σ ½ dᵀQ_uu d)`: a step `α` predicts
    /// `α·first + α²·second`.
    pub expected: (f32, f32),
}

impl<const N: usize> Default for Workspace<N> {
    fn default() -> Self {
        Self {
            gain: [MatUX::zeros(); N],
            feedforward: [InputVec::zeros(); N],
            candidate_x: [StateVec::zeros(); N],
            candidate_u: [InputVec::zeros(); N],
            expected: (0.0, 0.0),
        }
    }
}
