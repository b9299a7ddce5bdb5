//! Rotation by a raw quaternion `q = (w, r)` (`r` its vector part) and its derivatives, written so
//! that they hold for any `q`, unit or not: the rollout keeps `q` only approximately unit between its
//! normalisations, and the derivatives must be those of the formulas it evaluates.
//!
//! ```text
//! R(q) a  = (w² − r·r) a + 2 (r·a) r + 2 w (r × a)
//! R(q)ᵀ a = (w² − r·r) a + 2 (r·a) r − 2 w (r × a)
//! ∂(R a)/∂w = 2 w a + 2 r × a
//! ∂(R a)/∂r = 2 (r·a) I + 2 r aᵀ − 2 a rᵀ − 2 w [a]×
//! ```
//!
//! (For the transpose, flip the sign of every `w`-odd term.) `R(q) e_z` is the body z axis
//! `(2(xz + wy), 2(yz − wx), w² − x² − y² + z²)`.

use nalgebra::{Matrix3, Matrix3x4, Matrix4, Matrix4x3, Vector3, Vector4};

fn vector_part(q: &Vector4<f32>) -> Vector3<f32> {
    Vector3::new(q[1], q[2], q[3])
}

/// `R(q) a` (`sign = 1`) or `R(q)ᵀ a` (`sign = −1`).
fn rotate_signed(q: &Vector4<f32>, a: &Vector3<f32>, sign: f32) -> Vector3<f32> {
    let w = q[0];
    let r = vector_part(q);
    a * (w * w - r.dot(&r)) + r * (2.0 * r.dot(a)) + r.cross(a) * (2.0 * sign * w)
}

/// `∂(R(q) a)/∂q` (`sign = 1`) or `∂(R(q)ᵀ a)/∂q` (`sign = −1`), a 3×4 matrix over `(w, x, y, z)`.
fn rotate_signed_jacobian(q: &Vector4<f32>, a: &Vector3<f32>, sign: f32) -> Matrix3x4<f32> {
    let w = q[0];
    let r = vector_part(q);
    let d_w = a * (2.0 * w) + r.cross(a) * (2.0 * sign);
    let d_r = Matrix3::identity() * (2.0 * r.dot(a)) + r * a.transpose() * 2.0
        - a * r.transpose() * 2.0
        - a.cross_matrix() * (2.0 * sign * w);
    let mut j = Matrix3x4::zeros();
    j.set_column(0, &d_w);
    j.fixed_columns_mut::<3>(1).copy_from(&d_r);
    j
}

/// `R(q) a`: a body vector in the world.
pub fn rotate(q: &Vector4<f32>, a: &Vector3<f32>) -> Vector3<f32> {
    rotate_signed(q, a, 1.0)
}
/// `R(q)ᵀ a`: a world vector in the body.
pub fn rotate_inverse(q: &Vector4<f32>, a: &Vector3<f32>) -> Vector3<f32> {
    rotate_signed(q, a, -1.0)
}
/// `∂(R(q) a)/∂q`.
pub fn rotate_jacobian(q: &Vector4<f32>, a: &Vector3<f32>) -> Matrix3x4<f32> {
    rotate_signed_jacobian(q, a, 1.0)
}
/// `∂(R(q)ᵀ a)/∂q`.
pub fn rotate_inverse_jacobian(q: &Vector4<f32>, a: &Vector3<f32>) -> Matrix3x4<f32> {
    rotate_signed_jacobian(q, a, -1.0)
}

/// `R(q)` as a matrix (columns are the body axes in the world).
pub fn rotation_matrix(q: &Vector4<f32>) -> Matrix3<f32> {
    Matrix3::from_columns(&[rotate(q, &Vector3::x()), rotate(q, &Vector3::y()), rotate(q, &Vector3::z())])
}

/// `Ω(ω)` with `q ⊗ (0, ω) = Ω(ω) q`: the quaternion kinematics `q̇ = ½ Ω(ω) q` are linear in `q`.
pub fn omega_matrix(w: &Vector3<f32>) -> Matrix4<f32> {
    let (x, y, z) = (w.x, w.y, w.z);
    Matrix4::new(0.0, -x, -y, -z, x, 0.0, z, -y, y, -z, 0.0, x, z, y, -x, 0.0)
}

/// `Ξ(q)` with `q ⊗ (0, ω) = Ξ(q) ω`: the kinematics are linear in `ω` too.
pub fn xi_matrix(q: &Vector4<f32>) -> Matrix4x3<f32> {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Matrix4x3::new(-x, -y, -z, w, -z, y, z, w, -x, -y, x, w)
}

/// `L(a)` with `a ⊗ q = L(a) q`.
pub fn left_product_matrix(a: &Vector4<f32>) -> Matrix4<f32> {
    let (w, x, y, z) = (a[0], a[1], a[2], a[3]);
    Matrix4::new(w, -x, -y, -z, x, w, -z, y, y, z, w, -x, z, -y, x, w)
}

/// The conjugate `(w, −x, −y, −z)`.
pub fn conjugate(q: &Vector4<f32>) -> Vector4<f32> {
    Vector4::new(q[0], -q[1], -q[2], -q[3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Quaternion, UnitQuaternion};

    fn sample_q() -> Vector4<f32> {
        Vector4::new(0.8, 0.3, -0.4, 0.25) * 1.1 // deliberately not unit
    }

    #[test]
    fn rotation_matches_nalgebra_on_unit_quaternions() {
        let q = sample_q().normalize();
        let uq = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let a = Vector3::new(0.3, -1.2, 2.0);
        assert_relative_eq!(rotate(&q, &a), uq * a, epsilon = 1e-5);
        assert_relative_eq!(rotate_inverse(&q, &a), uq.inverse() * a, epsilon = 1e-5);
        assert_relative_eq!(rotation_matrix(&q), *uq.to_rotation_matrix().matrix(), epsilon = 1e-5);
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let q = sample_q();
        let a = Vector3::new(0.3, -1.2, 2.0);
        let h = 1e-3;
        for (f, j) in [
            (rotate as fn(&Vector4<f32>, &Vector3<f32>) -> Vector3<f32>, rotate_jacobian(&q, &a)),
            (rotate_inverse, rotate_inverse_jacobian(&q, &a)),
        ] {
            for i in 0..4 {
                let mut dq = Vector4::zeros();
                dq[i] = h;
                let fd = (f(&(q + dq), &a) - f(&(q - dq), &a)) / (2.0 * h);
                assert_relative_eq!(fd, j.column(i).into_owned(), epsilon = 2e-3);
            }
        }
    }

    #[test]
    fn products_match_the_hamilton_product() {
        let q = sample_q();
        let a = Vector4::new(0.1, 0.7, -0.2, 0.5);
        let w = Vector3::new(0.4, -2.0, 1.5);
        let hq = |v: &Vector4<f32>| Quaternion::new(v[0], v[1], v[2], v[3]);
        let prod = hq(&a) * hq(&q);
        let wxyz = |h: Quaternion<f32>| Vector4::new(h.w, h.i, h.j, h.k);
        assert_relative_eq!(left_product_matrix(&a) * q, wxyz(prod), epsilon = 1e-6);
        let qw = hq(&q) * Quaternion::new(0.0, w.x, w.y, w.z);
        let expect = wxyz(qw);
        assert_relative_eq!(omega_matrix(&w) * q, expect, epsilon = 1e-6);
        assert_relative_eq!(xi_matrix(&q) * w, expect, epsilon = 1e-6);
    }
}
