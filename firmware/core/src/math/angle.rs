//! Angles.

/// An angle wrapped to `(−π, π]`, as `atan2(sin a, cos a)`.
pub fn wrap_angle_rad(a: f32) -> f32 {
    libm::atan2f(libm::sinf(a), libm::cosf(a))
}
