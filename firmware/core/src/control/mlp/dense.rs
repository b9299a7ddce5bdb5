//! One fully connected layer: `y = W x + b`.

/// A dense layer from `IN` to `OUT` values. `weights[o][i]` multiplies input `i` into output `o`
/// (row-major, one row per output, as the policy file stores it).
#[derive(Clone, Debug, PartialEq)]
pub struct Dense<const IN: usize, const OUT: usize> {
    /// `W`, `OUT × IN`.
    pub weights: [[f32; IN]; OUT],
    /// `b`.
    pub bias: [f32; OUT],
}

impl<const IN: usize, const OUT: usize> Dense<IN, OUT> {
    /// All weights and biases zero.
    pub const fn zeros() -> Self {
        Self { weights: [[0.0; IN]; OUT], bias: [0.0; OUT] }
    }

    /// `y = W x + b`, summed in input order (so a reference in f32 that sums the same way agrees to
    /// rounding).
    pub fn forward(&self, x: &[f32; IN]) -> [f32; OUT] {
        let mut y = self.bias;
        for (y_o, row) in y.iter_mut().zip(self.weights.iter()) {
            let mut acc = 0.0f32;
            for (w, xi) in row.iter().zip(x.iter()) {
                acc += w * xi;
            }
            *y_o += acc;
        }
        y
    }

    /// Fills `W` row by row, then `b`, from two flat iterators (the file's order); `false` (and the
    /// layer unchanged) when either runs short.
    pub fn fill(
        &mut self,
        weights: impl IntoIterator<Item = f32>,
        bias: impl IntoIterator<Item = f32>,
    ) -> bool {
        let mut new = self.clone();
        let mut w = weights.into_iter();
        for row in new.weights.iter_mut() {
            for v in row.iter_mut() {
                match w.next() {
                    Some(x) => *v = x,
                    None => return false,
                }
            }
        }
        let mut b = bias.into_iter();
        for v in new.bias.iter_mut() {
            match b.next() {
                Some(x) => *v = x,
                None => return false,
            }
        }
        *self = new;
        true
    }

    /// True when every weight and bias is finite.
    pub fn is_finite(&self) -> bool {
        self.weights.iter().flatten().chain(self.bias.iter()).all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_is_the_matrix_product_plus_bias() {
        let mut d = Dense::<3, 2>::zeros();
        assert!(d.fill([1.0, 2.0, 3.0, -1.0, 0.5, 0.0], [0.25, -0.5]));
        assert_eq!(d.forward(&[1.0, 1.0, 2.0]), [1.0 + 2.0 + 6.0 + 0.25, -1.0 + 0.5 - 0.5]);
    }

    #[test]
    fn a_short_fill_leaves_the_layer_as_it_was() {
        let mut d = Dense::<2, 2>::zeros();
        assert!(!d.fill([1.0, 2.0, 3.0], [0.0, 0.0]));
        assert!(!d.fill([1.0, 2.0, 3.0, 4.0], [0.0]));
        assert_eq!(d, Dense::zeros());
    }
}
