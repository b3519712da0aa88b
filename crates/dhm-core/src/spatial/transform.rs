//! Rigid transforms acting on points and on spatial vectors (Plücker transforms).
//!
//! A `SpatialTransform` named `a_from_b` holds the rotation `R = a_R_b` and the position `t` of
//! b's origin in a. It maps a point `p_b ↦ p_a = R p_b + t`, a motion
//! `[ω; v]_b ↦ [R ω; R v + t × R ω]_a` and a force `[n; f]_b ↦ [R n + t × R f; R f]_a`
//! (Featherstone's `ᵃX_b` and `ᵃX_b*`). Composition cancels frames:
//! `world_from_c = world_from_b * b_from_c`.

use super::{Force, Motion};
use crate::math::{skew, Iso3, Mat3, Mat6, Real, UnitQuat, Vec3};
use nalgebra as na;
use serde::{Deserialize, Serialize};
use std::ops::Mul;

/// A rigid transform `a_from_b`: rotation `a_R_b` and translation (b's origin in a) \[m\].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpatialTransform {
    /// Rotation matrix `a_R_b` (orthonormal, det +1).
    pub rotation: Mat3,
    /// Position of b's origin, in a's axes \[m\].
    pub translation: Vec3,
}

impl Default for SpatialTransform {
    fn default() -> Self {
        Self::identity()
    }
}

impl SpatialTransform {
    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self { rotation: Mat3::identity(), translation: Vec3::zeros() }
    }
    /// From a rotation matrix and a translation.
    #[inline]
    pub fn new(rotation: Mat3, translation: Vec3) -> Self {
        Self { rotation, translation }
    }
    /// A pure translation.
    #[inline]
    pub fn from_translation(translation: Vec3) -> Self {
        Self { rotation: Mat3::identity(), translation }
    }
    /// A pure rotation by `angle` \[rad\] about the unit vector `axis`.
    #[inline]
    pub fn from_axis_angle(axis: &Vec3, angle: Real) -> Self {
        Self { rotation: rotation_about(axis, angle), translation: Vec3::zeros() }
    }
    /// From a unit quaternion and a translation.
    pub fn from_quaternion(q: &UnitQuat, translation: Vec3) -> Self {
        Self { rotation: q.to_rotation_matrix().into_inner(), translation }
    }
    /// From an nalgebra isometry.
    pub fn from_isometry(iso: &Iso3) -> Self {
        Self::from_quaternion(&iso.rotation, iso.translation.vector)
    }
    /// As an nalgebra isometry.
    pub fn to_isometry(&self) -> Iso3 {
        let rot = na::Rotation3::from_matrix_unchecked(self.rotation);
        Iso3::from_parts(self.translation.into(), UnitQuat::from_rotation_matrix(&rot))
    }
    /// The rotation as a unit quaternion.
    pub fn quaternion(&self) -> UnitQuat {
        UnitQuat::from_rotation_matrix(&na::Rotation3::from_matrix_unchecked(self.rotation))
    }
    /// The inverse, `b_from_a`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self { rotation: rt, translation: -(rt * self.translation) }
    }
    /// Maps a point of b to a.
    #[inline]
    pub fn transform_point(&self, p: &Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }
    /// Maps a point of a to b.
    #[inline]
    pub fn inverse_transform_point(&self, p: &Vec3) -> Vec3 {
        self.rotation.tr_mul(&(p - self.translation))
    }
    /// Motion in b → motion in a.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion { angular: w, linear: self.rotation * m.linear + self.translation.cross(&w) }
    }
    /// Motion in a → motion in b.
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        Motion { angular: self.rotation.tr_mul(&m.angular), linear: self.rotation.tr_mul(&(m.linear - self.translation.cross(&m.angular))) }
    }
    /// Force in b → force in a.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force { angular: self.rotation * f.angular + self.translation.cross(&lin), linear: lin }
    }
    /// Force in a → force in b.
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        Force { angular: self.rotation.tr_mul(&(f.angular - self.translation.cross(&f.linear))), linear: self.rotation.tr_mul(&f.linear) }
    }
    /// [`Self::act_force`] for a rotation about coordinate axis K (rows and columns K of the
    /// rotation those of the identity): the same products without the exact zeros.
    #[inline]
    pub(crate) fn act_force_about<const K: usize>(&self, f: &Force) -> Force {
        let lin = rotate_about::<K>(&self.rotation, &f.linear);
        Force { angular: rotate_about::<K>(&self.rotation, &f.angular) + self.translation.cross(&lin), linear: lin }
    }
    /// [`Self::inv_act_motion`] for a rotation about coordinate axis K.
    #[inline]
    pub(crate) fn inv_act_motion_about<const K: usize>(&self, m: &Motion) -> Motion {
        let r = &self.rotation;
        Motion { angular: tr_rotate_about::<K>(r, &m.angular), linear: tr_rotate_about::<K>(r, &(m.linear - self.translation.cross(&m.angular))) }
    }
    /// `x f` for each force of `fs`, in place, for a rotation about coordinate axis K: as
    /// [`Self::act_force_about`], without the translation's terms when it is zero (the
    /// intermediate bodies of a multi-axis joint).
    #[inline]
    pub(crate) fn act_forces_about<const K: usize>(&self, fs: &mut [Force]) {
        let (r, t) = (&self.rotation, &self.translation);
        if *t == Vec3::zeros() {
            for f in fs {
                *f = Force { angular: rotate_about::<K>(r, &f.angular), linear: rotate_about::<K>(r, &f.linear) };
            }
        } else {
            for f in fs {
                let lin = rotate_about::<K>(r, &f.linear);
                *f = Force { angular: rotate_about::<K>(r, &f.angular) + t.cross(&lin), linear: lin };
            }
        }
    }
    /// `self · b_from_c` for `b_from_c` rotating about coordinate axis K (row and column K of its
    /// rotation those of the identity): column K of the rotation is self's as it is and the other
    /// two come from two products each (the same roundings as the 3×3 product's: only its exact
    /// zeros left out); when `b_from_c` has no translation (the intermediate bodies of a
    /// multi-axis joint), the translation is self's.
    #[inline]
    pub(crate) fn compose_about<const K: usize>(&self, b_from_c: &SpatialTransform) -> SpatialTransform {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let (ra, rb) = (&self.rotation, &b_from_c.rotation);
        let mut rotation = *ra;
        for c in [i, j] {
            let (bi, bj) = (rb[(i, c)], rb[(j, c)]);
            for r in 0..3 {
                rotation[(r, c)] = ra[(r, i)] * bi + ra[(r, j)] * bj;
            }
        }
        let t = &b_from_c.translation;
        let translation = if *t == Vec3::zeros() { self.translation } else { ra * t + self.translation };
        SpatialTransform { rotation, translation }
    }
    /// The 6×6 motion transform matrix `ᵃX_b = [R 0; [t]×R R]`.
    pub fn motion_matrix(&self) -> Mat6 {
        let mut x = Mat6::zeros();
        let tr = skew(&self.translation) * self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&tr);
        x
    }
    /// The 6×6 force transform matrix `ᵃX_b* = [R [t]×R; 0 R]`.
    pub fn force_matrix(&self) -> Mat6 {
        let mut x = Mat6::zeros();
        let tr = skew(&self.translation) * self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&tr);
        x
    }
    /// True if every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation.iter().chain(self.translation.iter()).all(|x| x.is_finite())
    }
}

impl Mul for SpatialTransform {
    type Output = SpatialTransform;
    /// `a_from_b * b_from_c = a_from_c`.
    #[inline]
    fn mul(self, o: SpatialTransform) -> SpatialTransform {
        SpatialTransform { rotation: self.rotation * o.rotation, translation: self.rotation * o.translation + self.translation }
    }
}

impl Mul for &SpatialTransform {
    type Output = SpatialTransform;
    #[inline]
    fn mul(self, o: &SpatialTransform) -> SpatialTransform {
        *self * *o
    }
}

/// Rotation matrix for `angle` \[rad\] about the unit vector `axis` (Rodrigues' formula).
#[inline]
pub(crate) fn rotation_about(axis: &Vec3, angle: Real) -> Mat3 {
    let (s, c) = angle.sin_cos();
    let k = skew(axis);
    Mat3::identity() + k * s + (k * k) * (1.0 - c)
}

/// `R v` for R a rotation about coordinate axis K: component K unchanged, the other two from
/// R's 2×2 block.
#[inline]
pub(crate) fn rotate_about<const K: usize>(r: &Mat3, v: &Vec3) -> Vec3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let mut out = *v;
    out[i] = r[(i, i)] * v[i] + r[(i, j)] * v[j];
    out[j] = r[(j, i)] * v[i] + r[(j, j)] * v[j];
    out
}

/// `Rᵀ v` for R a rotation about coordinate axis K.
#[inline]
fn tr_rotate_about<const K: usize>(r: &Mat3, v: &Vec3) -> Vec3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let mut out = *v;
    out[i] = r[(i, i)] * v[i] + r[(j, i)] * v[j];
    out[j] = r[(i, j)] * v[i] + r[(j, j)] * v[j];
    out
}
