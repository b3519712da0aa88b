//! Scalar and fixed-size type aliases used throughout the crate (as in rapier's `math`).

use nalgebra as na;

/// The scalar type of every computation: `f64`.
pub type Real = f64;
/// A 3-vector.
pub type Vec3 = na::Vector3<Real>;
/// A 6-vector, in this crate always `[angular; linear]`.
pub type Vec6 = na::Vector6<Real>;
/// A 3×3 matrix.
pub type Mat3 = na::Matrix3<Real>;
/// A 6×6 matrix (spatial inertias, articulated-body inertias).
pub type Mat6 = na::Matrix6<Real>;
/// A unit quaternion (nalgebra stores `[x, y, z, w]`).
pub type UnitQuat = na::UnitQuaternion<Real>;
/// A rigid transform (rotation + translation).
pub type Iso3 = na::Isometry3<Real>;
/// A dynamically sized vector (joint space).
pub type DVec = na::DVector<Real>;
/// A dynamically sized matrix.
pub type DMat = na::DMatrix<Real>;
/// A 6×n matrix (frame Jacobians), rows `[angular; linear]`.
pub type Mat6x = na::Matrix6xX<Real>;

/// The skew-symmetric cross-product matrix `[v]×`, so that `skew(a) * b == a.cross(&b)`.
#[inline]
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}
