//! Spatial motion vectors `[ω; v]`.

use super::Force;
use crate::math::{Real, Vec3, Vec6};
use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial motion vector (twist or spatial acceleration) `[angular; linear]`, expressed in
/// some frame `F`: `angular` is ω in F's axes, `linear` the velocity of the point at F's origin.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Angular part ω [rad/s] (or ω̇ [rad/s²]).
    pub angular: Vec3,
    /// Linear part v [m/s] (or v̇ [m/s²]) of the frame's origin.
    pub linear: Vec3,
}

impl Motion {
    /// Motion cross product `self ×ₘ m` (Featherstone's `crm(self) m`).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion { angular: self.angular.cross(&m.angular), linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular) }
    }
    /// Force cross product `self ×* f` (Featherstone's `crf(self) f`).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear), linear: self.angular.cross(&f.linear) }
    }
    /// The scalar product with a force (power, W).
    #[inline]
    pub fn dot(&self, f: &Force) -> Real {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }
}

/// The constructors, 6-vector conversions and linear-space operators shared by [`Motion`] and
/// [`Force`](super::Force).
macro_rules! impl_vec_ops {
    ($t:ty) => {
        impl $t {
            /// Builds the vector from its angular and linear parts.
            #[inline]
            pub const fn new(angular: Vec3, linear: Vec3) -> Self {
                Self { angular, linear }
            }
            /// The zero vector.
            #[inline]
            pub fn zero() -> Self {
                Self { angular: Vec3::zeros(), linear: Vec3::zeros() }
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
        impl Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                Self { angular: self.angular + o.angular, linear: self.linear + o.linear }
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                Self { angular: self.angular - o.angular, linear: self.linear - o.linear }
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                Self { angular: -self.angular, linear: -self.linear }
            }
        }
        impl Mul<Real> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: Real) -> $t {
                Self { angular: self.angular * s, linear: self.linear * s }
            }
        }
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.angular += o.angular;
                self.linear += o.linear;
            }
        }
        impl SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: $t) {
                self.angular -= o.angular;
                self.linear -= o.linear;
            }
        }
    };
}
pub(crate) use impl_vec_ops;
impl_vec_ops!(Motion);
