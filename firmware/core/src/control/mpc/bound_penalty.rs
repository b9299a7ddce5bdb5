//! The penalty that keeps inputs inside their bounds: cubic in the violation.
//!
//! `β(u) = w Σ_j (max(0, u_j − u_max,j)³ + max(0, u_min,j − u_j)³)`. It is zero with zero gradient
//! and curvature at the bound, so it adds nothing while the bounds are inactive, and its gradient
//! (`3 w s²`) and curvature (`6 w s` for a violation `s`) grow smoothly past them: a quadratic
//! penalty would already bend the optimum at the first millimetre, and a barrier needs a feasible
//! start. The forward sweep also clamps, so a command never leaves the bounds; the penalty, which
//! starts a margin inside them ([`super::SolverSettings::penalty_margin`]), is what keeps the plan
//! from leaning on the clamp.

use super::layout::{InputVec, MatUU, NU};

/// Lower and upper input bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputBounds {
    /// Lower bounds.
    pub lower: InputVec,
    /// Upper bounds.
    pub upper: InputVec,
}

impl InputBounds {
    /// `u` clamped into the bounds (a NaN component stays NaN, so the caller's check sees it).
    pub fn clamp(&self, u: &InputVec) -> InputVec {
        InputVec::from_fn(|j, _| {
            let v = u[j];
            if v > self.upper[j] {
                self.upper[j]
            } else if v < self.lower[j] {
                self.lower[j]
            } else {
                v
            }
        })
    }
    /// The bounds moved `fraction` of each range inwards, on both sides.
    pub fn shrunk(&self, fraction: f32) -> InputBounds {
        let margin = (self.upper - self.lower) * fraction;
        InputBounds { lower: self.lower + margin, upper: self.upper - margin }
    }
    /// True when every lower bound is below its upper bound and all are finite.
    pub fn is_valid(&self) -> bool {
        (0..NU)
            .all(|j| self.lower[j].is_finite() && self.upper[j].is_finite() && self.lower[j] < self.upper[j])
    }
}

/// `β(u)` with weight `w`.
pub fn value(bounds: &InputBounds, w: f32, u: &InputVec) -> f32 {
    let mut sum = 0.0;
    for j in 0..NU {
        let s = violation(bounds, j, u[j]);
        sum += s * s * s.abs();
    }
    w * sum
}

/// Adds `∇β(u)` to `g` and `∇²β(u)` (diagonal) to `h`.
pub fn add_quadratic(bounds: &InputBounds, w: f32, u: &InputVec, g: &mut InputVec, h: &mut MatUU) {
    for j in 0..NU {
        let s = violation(bounds, j, u[j]);
        if s != 0.0 {
            g[j] += 3.0 * w * s * s.abs();
            h[(j, j)] += 6.0 * w * s.abs();
        }
    }
}

/// Signed violation of bound `j`: positive above the upper bound, negative below the lower.
fn violation(bounds: &InputBounds, j: usize, v: f32) -> f32 {
    if v > bounds.upper[j] {
        v - bounds.upper[j]
    } else if v < bounds.lower[j] {
        v - bounds.lower[j]
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn bounds() -> InputBounds {
        InputBounds {
            lower: InputVec::new(0.5, -10.0, -10.0, -6.0),
            upper: InputVec::new(48.0, 10.0, 10.0, 6.0),
        }
    }

    #[test]
    fn zero_inside_and_cubic_outside() {
        let b = bounds();
        assert_eq!(value(&b, 100.0, &InputVec::new(5.0, 1.0, -1.0, 0.0)), 0.0);
        assert_relative_eq!(value(&b, 100.0, &InputVec::new(50.0, 0.0, -11.0, 0.0)), 100.0 * (8.0 + 1.0));
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let b = bounds();
        let u = InputVec::new(49.0, 10.5, -10.7, 3.0);
        let (mut g, mut h) = (InputVec::zeros(), MatUU::zeros());
        add_quadratic(&b, 10.0, &u, &mut g, &mut h);
        for j in 0..NU {
            let mut d = InputVec::zeros();
            d[j] = 1e-2;
            let fd = (value(&b, 10.0, &(u + d)) - value(&b, 10.0, &(u - d))) / 2e-2;
            assert_relative_eq!(fd, g[j], epsilon = 1e-2, max_relative = 1e-3);
            let mut gp = InputVec::zeros();
            let mut gm = InputVec::zeros();
            add_quadratic(&b, 10.0, &(u + d), &mut gp, &mut MatUU::zeros());
            add_quadratic(&b, 10.0, &(u - d), &mut gm, &mut MatUU::zeros());
            assert_relative_eq!((gp[j] - gm[j]) / 2e-2, h[(j, j)], epsilon = 1e-2, max_relative = 1e-3);
        }
    }
}
