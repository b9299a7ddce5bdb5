//! Central differences of a map `(x, u) ↦ y`, the reference the Jacobian tests compare against.

use super::layout::{InputVec, NU, NX, StateVec};
use nalgebra::SMatrix;

/// `[∂y/∂x | ∂y/∂u]` by central differences with step `h`.
pub fn jacobian(
    f: impl Fn(&StateVec, &InputVec) -> StateVec,
    x: &StateVec,
    u: &InputVec,
    h: f32,
) -> SMatrix<f32, NX, { NX + NU }> {
    let mut out = SMatrix::<f32, NX, { NX + NU }>::zeros();
    for i in 0..NX + NU {
        let (mut xp, mut xm, mut up, mut um) = (*x, *x, *u, *u);
        if i < NX {
            xp[i] += h;
            xm[i] -= h;
        } else {
            up[i - NX] += h;
            um[i - NX] -= h;
        }
        out.set_column(i, &((f(&xp, &up) - f(&xm, &um)) / (2.0 * h)));
    }
    out
}
