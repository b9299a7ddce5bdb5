//! The element-wise nonlinearity of the hidden layers.

use serde::{Deserialize, Serialize};

/// A hidden layer's activation `σ`, applied element by element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Activation {
    /// `σ(x) = tanh x`: bounded, smooth (a policy's output moves smoothly with its input).
    Tanh,
    /// `σ(x) = max(0, x)`.
    Relu,
}

impl Activation {
    /// `σ(x)`.
    #[inline]
    pub fn apply(self, x: f32) -> f32 {
        match self {
            Activation::Tanh => libm::tanhf(x),
            Activation::Relu => x.max(0.0),
        }
    }

    /// The name files and reports use.
    pub const fn name(self) -> &'static str {
        match self {
            Activation::Tanh => "tanh",
            Activation::Relu => "relu",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tanh_and_relu_have_their_textbook_values() {
        assert!((Activation::Tanh.apply(0.5) - 0.462_117_16).abs() < 1e-6);
        assert!((Activation::Tanh.apply(-20.0) + 1.0).abs() < 1e-6);
        assert_eq!(Activation::Relu.apply(-2.0), 0.0);
        assert_eq!(Activation::Relu.apply(1.5), 1.5);
    }
}
