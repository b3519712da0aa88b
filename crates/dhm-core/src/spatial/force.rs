//! Spatial force vectors (wrenches) `[n; f]`.

use super::motion::impl_vec_ops;
use crate::math::{Real, Vec3, Vec6};
use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force (wrench) `[angular; linear]` expressed in some frame `F`: `angular` is the
/// moment about F's origin [N·m], `linear` the force [N], both in F's axes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Force {
    /// Moment about the frame's origin [N·m].
    pub angular: Vec3,
    /// Force [N].
    pub linear: Vec3,
}

impl Force {
    /// Builds a force from its moment and force parts.
    #[inline]
    pub const fn new(angular: Vec3, linear: Vec3) -> Self {
        Self { angular, linear }
    }
    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self { angular: Vec3::zeros(), linear: Vec3::zeros() }
    }
    /// A pure force `f` acting at point `p` (both in the same frame), as a wrench about that
    /// frame's origin.
    #[inline]
    pub fn at_point(f: Vec3, p: Vec3) -> Self {
        Self { angular: p.cross(&f), linear: f }
    }
    /// From a 6-vector `[angular; linear]`.
    #[inline]
    pub fn from_vec6(v: &Vec6) -> Self {
        Self { angular: v.fixed_rows::<3>(0).into(), linear: v.fixed_rows::<3>(3).into() }
    }
    /// As a 6-vector `[angular; linear]`.
    #[inline]
    pub fn to_vec6(&self) -> Vec6 {
        Vec6::new(self.angular.x, self.angular.y, self.angular.z, self.linear.x, self.linear.y, self.linear.z)
    }
}

impl_vec_ops!(Force);
