//! A perceptron of two hidden layers and a linear output layer.

use super::{Activation, Dense};

/// `y = W₃ σ(W₂ σ(W₁ x + b₁) + b₂) + b₃`: `I` inputs, hidden widths `H1` and `H2`, `O` outputs, the
/// same activation `σ` on both hidden layers and none on the output.
///
/// Sizes are const generics, so a network is `(I + 1)·H1 + (H1 + 1)·H2 + (H2 + 1)·O` floats in
/// place, and a forward pass costs `I·H1 + H1·H2 + H2·O` multiply-adds and `H1 + H2` activations.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp<const I: usize, const H1: usize, const H2: usize, const O: usize> {
    /// `σ` of the hidden layers.
    pub activation: Activation,
    /// Input → first hidden layer.
    pub hidden1: Dense<I, H1>,
    /// First → second hidden layer.
    pub hidden2: Dense<H1, H2>,
    /// Second hidden layer → output (linear).
    pub output: Dense<H2, O>,
}

impl<const I: usize, const H1: usize, const H2: usize, const O: usize> Mlp<I, H1, H2, O> {
    /// The layer sizes `[I, H1, H2, O]`, as a policy file's header names them.
    pub const SIZES: [usize; 4] = [I, H1, H2, O];

    /// A network of zeros (its output is zero for every input).
    pub const fn zeros(activation: Activation) -> Self {
        Self { activation, hidden1: Dense::zeros(), hidden2: Dense::zeros(), output: Dense::zeros() }
    }

    /// The forward pass.
    pub fn forward(&self, x: &[f32; I]) -> [f32; O] {
        let mut h1 = self.hidden1.forward(x);
        h1.iter_mut().for_each(|v| *v = self.activation.apply(*v));
        let mut h2 = self.hidden2.forward(&h1);
        h2.iter_mut().for_each(|v| *v = self.activation.apply(*v));
        self.output.forward(&h2)
    }

    /// True when every parameter is finite.
    pub fn is_finite(&self) -> bool {
        self.hidden1.is_finite() && self.hidden2.is_finite() && self.output.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hand_computed_network_gives_its_value() {
        // 1 → 2 → 1 → 1 with ReLU: h1 = relu([x, −x]), h2 = relu(h1₀ + h1₁), y = 2 h2 + 1 = 2|x| + 1.
        let mut n = Mlp::<1, 2, 1, 1>::zeros(Activation::Relu);
        assert!(n.hidden1.fill([1.0, -1.0], [0.0, 0.0]));
        assert!(n.hidden2.fill([1.0, 1.0], [0.0]));
        assert!(n.output.fill([2.0], [1.0]));
        assert_eq!(n.forward(&[3.0]), [7.0]);
        assert_eq!(n.forward(&[-1.5]), [4.0]);
        assert_eq!(Mlp::<1, 2, 1, 1>::SIZES, [1, 2, 1, 1]);
    }
}
