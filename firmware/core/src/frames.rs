//! Frame-tagged vectors and the attitude that maps between frames.
//!
//! A [`Vec3<F>`] is a `nalgebra::Vector3<f32>` that carries its frame in the type. Arithmetic is only
//! defined between vectors of the same frame, and the only way from one frame to the other is through
//! an [`Attitude`]:
//!
//! - [`World`]: ENU, x east, y north, z up; gravity is `−g·e_z`.
//! - [`Body`]: FLU, x forward, y left, z up (thrust direction).
//!
//! The attitude `q` rotates body vectors into the world: `v_world = q · v_body`.
//!
//! ```compile_fail
//! use cyb_core::frames::{Body, Vec3, World};
//! let a = Vec3::<World>::new(1.0, 0.0, 0.0);
//! let b = Vec3::<Body>::new(1.0, 0.0, 0.0);
//! let _ = a + b; // different frames: does not compile
//! ```

use core::fmt;
use core::marker::PhantomData;
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// A coordinate frame marker.
pub trait Frame: Copy + Clone + fmt::Debug + PartialEq + Default + 'static {
    /// Short name used in `Debug` output.
    const NAME: &'static str;
}

/// World frame: ENU, origin at the arena (or GNSS) origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct World;
/// Body frame: FLU, origin at the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Body;

impl Frame for World {
    const NAME: &'static str = "world-ENU";
}
impl Frame for Body {
    const NAME: &'static str = "body-FLU";
}

/// A 3-vector expressed in frame `F`. Units are given by the field or function that holds it.
#[derive(Clone, Copy, PartialEq)]
pub struct Vec3<F: Frame> {
    v: Vector3<f32>,
    frame: PhantomData<F>,
}

impl<F: Frame> Default for Vec3<F> {
    fn default() -> Self {
        Self::zeros()
    }
}

impl<F: Frame> fmt::Debug for Vec3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}[{}, {}, {}]", F::NAME, self.v.x, self.v.y, self.v.z)
    }
}

impl<F: Frame> Vec3<F> {
    /// From components in frame `F`.
    pub const fn new(x: f32, y: f32, z: f32) -> Self {
        Self { v: Vector3::new(x, y, z), frame: PhantomData }
    }
    /// The zero vector.
    pub const fn zeros() -> Self {
        Self::new(0.0, 0.0, 0.0)
    }
    /// Tags a raw vector as being in frame `F`. The caller vouches for the frame.
    pub const fn from_raw(v: Vector3<f32>) -> Self {
        Self { v, frame: PhantomData }
    }
    /// The raw components (frame dropped).
    pub const fn raw(&self) -> &Vector3<f32> {
        &self.v
    }
    /// The raw components by value.
    pub const fn into_raw(self) -> Vector3<f32> {
        self.v
    }
    /// x component.
    pub fn x(&self) -> f32 {
        self.v.x
    }
    /// y component.
    pub fn y(&self) -> f32 {
        self.v.y
    }
    /// z component.
    pub fn z(&self) -> f32 {
        self.v.z
    }
    /// Squared Euclidean norm.
    pub fn norm_squared(&self) -> f32 {
        self.v.norm_squared()
    }
    /// Euclidean norm.
    pub fn norm(&self) -> f32 {
        self.v.norm()
    }
    /// Dot product (same frame only).
    pub fn dot(&self, o: &Self) -> f32 {
        self.v.dot(&o.v)
    }
    /// Cross product (same frame only).
    pub fn cross(&self, o: &Self) -> Self {
        Self::from_raw(self.v.cross(&o.v))
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.v.iter().all(|c| c.is_finite())
    }
    /// Component-wise product (for diagonal gains).
    pub fn component_mul(&self, o: &Vector3<f32>) -> Self {
        Self::from_raw(self.v.component_mul(o))
    }
    /// Each component limited to `[-|limit_i|, |limit_i|]`. Never panics: a NaN limit leaves the
    /// component as it is.
    pub fn clamp_abs(&self, limit: &Vector3<f32>) -> Self {
        let c = |x: f32, l: f32| x.max(-l.abs()).min(l.abs());
        Self::new(c(self.v.x, limit.x), c(self.v.y, limit.y), c(self.v.z, limit.z))
    }
    /// The vector scaled to unit length, or `None` below `min_norm`.
    pub fn try_normalize(&self, min_norm: f32) -> Option<Self> {
        self.v.try_normalize(min_norm).map(Self::from_raw)
    }
}

impl<F: Frame> Add for Vec3<F> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::from_raw(self.v + o.v)
    }
}
impl<F: Frame> Sub for Vec3<F> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::from_raw(self.v - o.v)
    }
}
impl<F: Frame> AddAssign for Vec3<F> {
    fn add_assign(&mut self, o: Self) {
        self.v += o.v;
    }
}
impl<F: Frame> SubAssign for Vec3<F> {
    fn sub_assign(&mut self, o: Self) {
        self.v -= o.v;
    }
}
impl<F: Frame> Neg for Vec3<F> {
    type Output = Self;
    fn neg(self) -> Self {
        Self::from_raw(-self.v)
    }
}
impl<F: Frame> Mul<f32> for Vec3<F> {
    type Output = Self;
    fn mul(self, s: f32) -> Self {
        Self::from_raw(self.v * s)
    }
}
impl<F: Frame> Mul<Vec3<F>> for f32 {
    type Output = Vec3<F>;
    fn mul(self, v: Vec3<F>) -> Vec3<F> {
        Vec3::from_raw(v.v * self)
    }
}

/// Attitude of the body: the rotation that takes body-FLU vectors into world-ENU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attitude(pub UnitQuaternion<f32>);

impl Default for Attitude {
    fn default() -> Self {
        Self::identity()
    }
}

impl Attitude {
    /// Level, nose east.
    pub fn identity() -> Self {
        Attitude(UnitQuaternion::identity())
    }
    /// From roll, pitch, yaw (rad), applied as yaw·pitch·roll (ZYX intrinsic).
    pub fn from_euler_rad(roll: f32, pitch: f32, yaw: f32) -> Self {
        Attitude(UnitQuaternion::from_euler_angles(roll, pitch, yaw))
    }
    /// From a body→world rotation matrix whose columns are the body axes in world coordinates. The
    /// columns must be orthonormal (this is a closed-form conversion, not a projection).
    pub fn from_body_axes(m: &Matrix3<f32>) -> Self {
        Attitude(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m)))
    }
    /// The rotation matrix `R` (body→world); its columns are the body axes in the world.
    pub fn matrix(&self) -> Matrix3<f32> {
        self.0.to_rotation_matrix().into_inner()
    }
    /// `v_world = R · v_body`.
    pub fn to_world(&self, v: &Vec3<Body>) -> Vec3<World> {
        Vec3::from_raw(self.0 * v.raw())
    }
    /// `v_body = Rᵀ · v_world`.
    pub fn to_body(&self, v: &Vec3<World>) -> Vec3<Body> {
        Vec3::from_raw(self.0.inverse_transform_vector(v.raw()))
    }
    /// The body z axis (thrust direction) in the world.
    pub fn thrust_axis_world(&self) -> Vec3<World> {
        self.to_world(&Vec3::new(0.0, 0.0, 1.0))
    }
    /// Tilt: the angle between the body z axis and world up, in radians.
    pub fn tilt_rad(&self) -> f32 {
        libm::acosf(self.thrust_axis_world().z().clamp(-1.0, 1.0))
    }
    /// Heading: the yaw of the body x axis projected on the horizontal plane (rad, from east, CCW).
    pub fn yaw_rad(&self) -> f32 {
        self.0.euler_angles().2
    }
    /// True when every quaternion component is finite.
    pub fn is_finite(&self) -> bool {
        self.0.coords.iter().all(|c| c.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn yaw_90_maps_body_forward_to_world_north() {
        let a = Attitude::from_euler_rad(0.0, 0.0, core::f32::consts::FRAC_PI_2);
        let w = a.to_world(&Vec3::new(1.0, 0.0, 0.0));
        assert_relative_eq!(w.y(), 1.0, epsilon = 1e-6);
        let b = a.to_body(&w);
        assert_relative_eq!(b.x(), 1.0, epsilon = 1e-6);
    }

    #[test]
    fn positive_roll_tilts_thrust_towards_world_minus_y() {
        // Roll right (FLU: positive about x) turns body z towards world −y for a nose-east vehicle.
        let a = Attitude::from_euler_rad(0.3, 0.0, 0.0);
        assert!(a.thrust_axis_world().y() < 0.0);
        assert_relative_eq!(a.tilt_rad(), 0.3, epsilon = 1e-5);
    }
}
