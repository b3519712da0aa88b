//! Rigid-body inertia.
//!
//! Stored as mass m, centre of mass c and rotational inertia `I_c` about the CoM, all in the
//! body's frame. Its 6×6 spatial form about the frame's origin (Featherstone eq. 2.63) is
//! `[I_c + m[c]×[c]×ᵀ, m[c]×; m[c]×ᵀ, m 1]`.

use super::{Force, Motion, SpatialTransform};
use crate::math::{skew, Mat3, Mat6, Real, Vec3};
use serde::{Deserialize, Serialize};
use std::ops::Add;

/// Rigid-body inertia in a body frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inertia {
    /// Mass \[kg\].
    pub mass: Real,
    /// Centre of mass in the body frame \[m\].
    pub com: Vec3,
    /// Rotational inertia about the centre of mass, body axes [kg·m²].
    pub inertia_com: Mat3,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// Builds an inertia from mass \[kg\], CoM \[m\] and rotational inertia about the CoM [kg·m²].
    pub fn new(mass: Real, com: Vec3, inertia_com: Mat3) -> Self {
        Self { mass, com, inertia_com }
    }
    /// No mass (massless intermediate bodies of multi-axis joints).
    pub fn zero() -> Self {
        Self { mass: 0.0, com: Vec3::zeros(), inertia_com: Mat3::zeros() }
    }
    /// A solid cylinder of mass `m`, radius `r` and length `l` along the local axis `axis`
    /// (0 = x, 1 = y, 2 = z), centred at `com`.
    pub fn cylinder(m: Real, r: Real, l: Real, axis: usize, com: Vec3) -> Self {
        let i_long = 0.5 * m * r * r;
        let i_trans = m * (3.0 * r * r + l * l) / 12.0;
        let mut d = Vec3::repeat(i_trans);
        d[axis.min(2)] = i_long;
        Self { mass: m, com, inertia_com: Mat3::from_diagonal(&d) }
    }
    /// Whether mass and rotational inertia are both exactly zero (the intermediate bodies of
    /// multi-axis joints): then `I v` is zero for every finite v.
    #[inline]
    pub(crate) fn is_massless(&self) -> bool {
        self.mass == 0.0 && self.inertia_com == Mat3::zeros()
    }
    /// The spatial momentum (or `I a`) of a motion: `I v` as a force.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let lin = (v.linear + v.angular.cross(&self.com)) * self.mass;
        Force { angular: self.inertia_com * v.angular + self.com.cross(&lin), linear: lin }
    }
    /// The same inertia expressed in frame a, given `a_from_b` (self is in b).
    #[inline]
    pub fn transformed(&self, a_from_b: &SpatialTransform) -> Inertia {
        let r = &a_from_b.rotation;
        Inertia { mass: self.mass, com: a_from_b.transform_point(&self.com), inertia_com: r * self.inertia_com * r.transpose() }
    }
    /// Kinetic energy ½ vᵀ I v \[J\] of a body moving with twist `v` (same frame).
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> Real {
        0.5 * v.dot(&self.mul_motion(v))
    }
    /// The 6×6 spatial inertia matrix about the frame's origin, `[angular; linear]` order.
    #[inline]
    pub fn to_matrix(&self) -> Mat6 {
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.inertia_about_origin());
        let hx = skew(&(self.com * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&Mat3::from_diagonal_element(self.mass));
        m
    }
    /// Rotational inertia about the frame's origin, `I_c + m [c]×[c]×ᵀ` [kg·m²], entry by entry:
    /// `[c]×[c]×ᵀ = |c|² 1 − c cᵀ` has the sum of the other two squares on its diagonal and
    /// `−c_p c_q` off it.
    pub fn inertia_about_origin(&self) -> Mat3 {
        let c = &self.com;
        let (xx, yy, zz) = (c.x * c.x, c.y * c.y, c.z * c.z);
        let (xy, xz, yz) = (-(c.x * c.y), -(c.x * c.z), -(c.y * c.z));
        let cc = Mat3::new(yy + zz, xy, xz, xy, xx + zz, yz, xz, yz, xx + yy);
        self.inertia_com + cc * self.mass
    }
    /// Checks physical consistency: finite, m ≥ 0, `I_c` symmetric with non-negative principal
    /// moments that satisfy the triangle inequality. Returns a description of the first problem.
    pub fn check(&self) -> Result<(), String> {
        if !(self.mass.is_finite() && self.com.iter().all(|x| x.is_finite()) && self.inertia_com.iter().all(|x| x.is_finite())) {
            return Err("non-finite mass, CoM or inertia".into());
        }
        if self.mass < 0.0 {
            return Err(format!("negative mass {}", self.mass));
        }
        let asym = (self.inertia_com - self.inertia_com.transpose()).abs().max();
        let scale = self.inertia_com.abs().max().max(1e-12);
        if asym > 1e-9 * scale {
            return Err(format!("inertia not symmetric (asymmetry {asym:e})"));
        }
        let eig = self.inertia_com.symmetric_eigenvalues();
        let tol = 1e-9 * scale;
        if eig.iter().any(|&e| e < -tol) {
            return Err(format!("inertia not positive semi-definite (principal moments {eig:?})"));
        }
        let (a, b, c) = (eig[0], eig[1], eig[2]);
        if a + b < c - tol || a + c < b - tol || b + c < a - tol {
            return Err(format!("principal moments {a}, {b}, {c} violate the triangle inequality"));
        }
        Ok(())
    }
}

impl Add for Inertia {
    type Output = Inertia;
    /// The combined inertia of two bodies expressed in the same frame.
    fn add(self, o: Inertia) -> Inertia {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return Inertia { mass: 0.0, com: Vec3::zeros(), inertia_com: self.inertia_com + o.inertia_com };
        }
        let c = (self.com * self.mass + o.com * o.mass) / m;
        let d1 = skew(&(self.com - c));
        let d2 = skew(&(o.com - c));
        let ic = self.inertia_com + o.inertia_com + d1 * d1.transpose() * self.mass + d2 * d2.transpose() * o.mass;
        Inertia { mass: m, com: c, inertia_com: ic }
    }
}
