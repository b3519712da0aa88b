//! Composite rigid-body algorithm: the joint-space mass matrix `M(q)` (RBDA Table 6.2), and the
//! nonlinear effects `b(q, q̇) = C(q, q̇) q̇ + g(q) − Jᵀ fext` (RNEA with q̈ = 0), so that
//! `M q̈ + b = τ`.
//!
//! Backward pass (leaves to root), as Pinocchio's `crba` in its local convention: body i's
//! composite inertia `I^cᵢ = Iᵢ + Σ x I^c_child` is complete when i is reached; its column
//! `Fᵢ = I^cᵢ sᵢ`; row i of M is `M_ij = sᵢᵀ F_j` for every DOF j of i's subtree (those columns
//! are in i's frame by then); then `I^cᵢ` moves to the parent's frame, `x I^cᵢ xᵀ`, and so do the
//! subtree's columns, `x* F_j`, if an ancestor has a DOF. Each (ancestor, descendant) pair is
//! computed once and written to both triangles.
//!
//! The composite inertias are kept about the body origin in the ten numbers that add (mass, first
//! moment, rotational inertia about the origin). A joint whose placement has no rotation and
//! whose axis is a coordinate axis (every joint of the built-in human) rotates in one coordinate
//! plane: its transforms touch that plane only, and give the same numbers as the general 3×3
//! products (whose other terms are exact zeros).
//!
//! | symbol | meaning |
//! | --- | --- |
//! | `ic` | composite inertia about the body origin, body frame |
//! | `f` | `F_j = I^c_j s_j` of DOF j, in the frame of the body being processed |
//! | `a` | joint axis (the angular part of `s`) |
//! | `x` | `parent_from_body` `(R, t)` |

use super::kinematics::joint_transform;
use super::{check_fext, check_q, check_v, joint_axis};
use crate::error::DimError;
use crate::math::{DMat, DVec, Mat3, Real, Vec3};
use crate::model::{BaseMotion, BodyId, Data, Model};
use crate::spatial::{rotate_about, Force, Inertia, Motion, SpatialTransform};

/// A rigid-body (or composite) inertia about its frame's origin in the ten numbers that add
/// (RBDA §2.13): mass m \[kg\], first moment `h = m c` [kg·m] and rotational inertia about the
/// origin `Ī = I_c + m [c]×[c]×ᵀ` [kg·m²] (symmetric: `[xx, yy, zz, xy, xz, yz]`), all in the
/// body frame. As a 6×6 spatial inertia: `[Ī, [h]×; [h]×ᵀ, m 1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OriginInertia {
    m: Real,
    h: Vec3,
    i: [Real; 6],
}

/// Index of entry (p, q) of a symmetric 3×3 matrix stored `[xx, yy, zz, xy, xz, yz]`.
#[inline]
const fn sym(p: usize, q: usize) -> usize {
    match (p, q) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) | (1, 0) => 3,
        (0, 2) | (2, 0) => 4,
        _ => 5,
    }
}

/// The storage order of [`sym`]: (p, q) of each entry.
const SYM_PQ: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

impl OriginInertia {
    /// From mass, CoM and rotational inertia about the CoM.
    #[inline]
    fn from_inertia(b: &Inertia) -> Self {
        let (m, c, ic) = (b.mass, b.com, &b.inertia_com);
        let h = c * m;
        // I_c + m (|c|² 1 − c cᵀ), I_c symmetrised.
        let (xx, yy, zz) = (c.x * h.x, c.y * h.y, c.z * h.z);
        let i = [
            ic[(0, 0)] + (yy + zz),
            ic[(1, 1)] + (xx + zz),
            ic[(2, 2)] + (xx + yy),
            0.5 * (ic[(0, 1)] + ic[(1, 0)]) - c.x * h.y,
            0.5 * (ic[(0, 2)] + ic[(2, 0)]) - c.x * h.z,
            0.5 * (ic[(1, 2)] + ic[(2, 1)]) - c.y * h.z,
        ];
        Self { m, h, i }
    }

    /// Back to mass, CoM and rotational inertia about the CoM (no mass: the CoM at the origin).
    #[inline]
    fn to_inertia(self) -> Inertia {
        let (m, h, s) = (self.m, &self.h, &self.i);
        let c = if m > 0.0 { h / m } else { Vec3::zeros() };
        let (xx, yy, zz) = (c.x * h.x, c.y * h.y, c.z * h.z);
        let (xy, xz, yz) = (s[3] + c.x * h.y, s[4] + c.x * h.z, s[5] + c.y * h.z);
        Inertia { mass: m, com: c, inertia_com: Mat3::new(s[0] - (yy + zz), xy, xz, xy, s[1] - (xx + zz), yz, xz, yz, s[2] - (xx + yy)) }
    }

    /// `Ī v`.
    #[inline]
    fn rot_mul(&self, v: &Vec3) -> Vec3 {
        let s = &self.i;
        Vec3::new(s[0] * v.x + s[3] * v.y + s[4] * v.z, s[3] * v.x + s[1] * v.y + s[5] * v.z, s[4] * v.x + s[5] * v.y + s[2] * v.z)
    }

    /// `F = I s` for `s = [a; 0]`: `[Ī a; a × h]`.
    #[inline]
    fn mul_axis(&self, a: &Vec3) -> Force {
        Force { angular: self.rot_mul(a), linear: a.cross(&self.h) }
    }

    /// Adds this inertia, expressed in frame p, to `out`, given `p_from_b = (R, t)` (self in b)
    /// and `R Ī Rᵀ` (upper triangle): with `y = R h`, `h' = y + m t` and
    /// `Ī' = R Ī Rᵀ + 2 (z·t) 1 − (z tᵀ + t zᵀ)`, `z = y + (m/2) t` (from `r' = R r + t` in
    /// `Σ mₖ (|r|² 1 − r rᵀ)`).
    #[inline]
    fn add_moved(&self, rir: [Real; 6], y: Vec3, t: &Vec3, out: &mut OriginInertia) {
        let m = self.m;
        let z = y + t * (0.5 * m);
        let zt2 = 2.0 * z.dot(t);
        let o = &mut out.i;
        o[0] += rir[0] + (zt2 - 2.0 * z.x * t.x);
        o[1] += rir[1] + (zt2 - 2.0 * z.y * t.y);
        o[2] += rir[2] + (zt2 - 2.0 * z.z * t.z);
        o[3] += rir[3] - (z.x * t.y + t.x * z.y);
        o[4] += rir[4] - (z.x * t.z + t.x * z.z);
        o[5] += rir[5] - (z.y * t.z + t.y * z.z);
        out.h += y + t * m;
        out.m += m;
    }

    /// [`Self::add_moved`] for any rotation: `R Ī Rᵀ` entry (p, q) as `r_p · (Ī r_q)` with `r_p`
    /// row p of R.
    #[inline]
    fn add_transformed_to(&self, x: &SpatialTransform, out: &mut OriginInertia) {
        let r = &x.rotation;
        let rows = [r.row(0).transpose(), r.row(1).transpose(), r.row(2).transpose()];
        let a = [self.rot_mul(&rows[0]), self.rot_mul(&rows[1]), self.rot_mul(&rows[2])];
        let rir = SYM_PQ.map(|(p, q)| rows[p].dot(&a[q]));
        self.add_moved(rir, r * self.h, &x.translation, out);
    }

    /// [`Self::add_transformed_to`] for R a rotation about coordinate axis K (rows and columns K
    /// of R are those of the identity): the same products without the exact zeros.
    #[inline]
    fn add_transformed_about<const K: usize>(&self, x: &SpatialTransform, out: &mut OriginInertia) {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let r = &x.rotation;
        let s = &self.i;
        // Ī r_q: column K of Ī for q = K, else the terms of columns i and j.
        let col = |q: usize| {
            if q == K {
                Vec3::new(s[sym(0, K)], s[sym(1, K)], s[sym(2, K)])
            } else {
                let (ri, rj) = (r[(q, i)], r[(q, j)]);
                Vec3::new(s[sym(0, i)] * ri + s[sym(0, j)] * rj, s[sym(1, i)] * ri + s[sym(1, j)] * rj, s[sym(2, i)] * ri + s[sym(2, j)] * rj)
            }
        };
        let a = [col(0), col(1), col(2)];
        let rir = SYM_PQ.map(|(p, q)| if p == K { a[q][K] } else { r[(p, i)] * a[q][i] + r[(p, j)] * a[q][j] });
        self.add_moved(rir, rotate_about::<K>(r, &self.h), &x.translation, out);
    }

    /// Adds this inertia, expressed in the parent's frame, to `out`, given `parent_from_body`
    /// and the form of its rotation: the products of that form.
    #[inline]
    fn add_to_parent(&self, x: &SpatialTransform, form: JointRotation, out: &mut OriginInertia) {
        match form {
            JointRotation::AboutX => self.add_transformed_about::<0>(x, out),
            JointRotation::AboutY => self.add_transformed_about::<1>(x, out),
            JointRotation::AboutZ => self.add_transformed_about::<2>(x, out),
            JointRotation::General => self.add_transformed_to(x, out),
        }
    }
}

/// `x* f` for each column, with `x` a rotation about coordinate axis K and a translation (zero
/// for the intermediate bodies of a multi-axis joint): as [`SpatialTransform::act_force`].
#[inline]
fn act_force_about<const K: usize>(x: &SpatialTransform, fs: &mut [Force]) {
    let (r, t) = (&x.rotation, &x.translation);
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

/// The form of a body's `parent_from_body` rotation (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum JointRotation {
    /// Any rotation.
    #[default]
    General,
    /// A rotation about x.
    AboutX,
    /// A rotation about y.
    AboutY,
    /// A rotation about z.
    AboutZ,
}

impl JointRotation {
    /// `x⁻¹ m` (a parent's motion into the body frame) on the products this form needs.
    #[inline(always)]
    pub(crate) fn inv_act_motion(self, x: &SpatialTransform, m: &Motion) -> Motion {
        match self {
            JointRotation::AboutX => x.inv_act_motion_about::<0>(m),
            JointRotation::AboutY => x.inv_act_motion_about::<1>(m),
            JointRotation::AboutZ => x.inv_act_motion_about::<2>(m),
            JointRotation::General => x.inv_act_motion(m),
        }
    }

    /// `x f` (a body's force into the parent frame) on the products this form needs.
    #[inline(always)]
    pub(crate) fn act_force(self, x: &SpatialTransform, f: &Force) -> Force {
        match self {
            JointRotation::AboutX => x.act_force_about::<0>(f),
            JointRotation::AboutY => x.act_force_about::<1>(f),
            JointRotation::AboutZ => x.act_force_about::<2>(f),
            JointRotation::General => x.act_force(f),
        }
    }
}

/// The index K of a coordinate axis `a = ±e_K` (every joint of the built-in human).
#[inline]
pub(crate) fn coordinate_axis(a: &Vec3) -> Option<usize> {
    match (a.x == 0.0, a.y == 0.0, a.z == 0.0) {
        (false, true, true) => Some(0),
        (true, false, true) => Some(1),
        (true, true, false) => Some(2),
        _ => None,
    }
}

/// The form of a body's `parent_from_body` rotation `r`, for a joint about `axis`: about the
/// coordinate axis K when the axis is `±e_K` and row and column K of `r` are those of the identity
/// (a placement without rotation), so that its transforms skip the exact zeros; general otherwise
/// (fixed joints). The model's build fixes each body's form once (`Body::rotation`), about K
/// for an axis `±e_K` and a placement without rotation, where it holds at every finite q; at a
/// non-finite q the plane's entries are NaN and spread from there.
#[inline]
pub(crate) fn rotation_form(axis: Option<&Vec3>, r: &Mat3) -> JointRotation {
    match axis.and_then(coordinate_axis) {
        Some(0) if is_about::<0>(r) => JointRotation::AboutX,
        Some(1) if is_about::<1>(r) => JointRotation::AboutY,
        Some(2) if is_about::<2>(r) => JointRotation::AboutZ,
        _ => JointRotation::General,
    }
}

/// Whether row and column K of `r` are those of the identity (false if one is NaN).
#[inline]
fn is_about<const K: usize>(r: &Mat3) -> bool {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    r[(K, K)] == 1.0 && r[(K, i)] == 0.0 && r[(K, j)] == 0.0 && r[(i, K)] == 0.0 && r[(j, K)] == 0.0
}

/// Fills `data.mass_matrix` (both triangles) at `q` and returns it. Updates
/// `data.parent_from_body` and `data.composite` (not the world poses).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &DVec) -> Result<&'a DMat, DimError> {
    crba_impl(model, data, q, true)
}

/// [`crba`]; `planar: false` takes the general 3×3 path for every joint (for the tests).
fn crba_impl<'a>(model: &Model, data: &'a mut Data, q: &DVec, planar: bool) -> Result<&'a DMat, DimError> {
    check_q(model, q)?;
    let bodies = model.bodies();
    let n = model.nv();
    init_bodies(model, data, q, planar);
    let mm = data.mass_matrix.as_mut_slice();
    for i in (0..bodies.len()).rev() {
        let b = &bodies[i];
        let ic = data.crb_inertia[i];
        let dofs = model.subtree_dofs(BodyId(i));
        // Whether an ancestor has a DOF (else the columns are not needed above).
        let carry = match (b.dof, joint_axis(&b.joint.kind)) {
            (Some(d), Some(a)) => {
                data.crb_force[d] = ic.mul_axis(a);
                for (j, f) in dofs.clone().zip(&data.crb_force[dofs.clone()]) {
                    let mij = a.dot(&f.angular);
                    mm[d * n + j] = mij;
                    mm[j * n + d] = mij;
                }
                model.dof_parent(d).is_some()
            }
            _ => true,
        };
        if let Some(p) = b.parent {
            let x = &data.parent_from_body[i];
            let cols = if carry { dofs } else { dofs.start..dofs.start };
            let (icp, fs) = (&mut data.crb_inertia[p.0], &mut data.crb_force[cols]);
            let form = data.crb_rotation[i];
            ic.add_to_parent(x, form, icp);
            match form {
                JointRotation::AboutX => act_force_about::<0>(x, fs),
                JointRotation::AboutY => act_force_about::<1>(x, fs),
                JointRotation::AboutZ => act_force_about::<2>(x, fs),
                JointRotation::General => {
                    for f in fs {
                        *f = x.act_force(f);
                    }
                }
            }
        }
    }
    for (c, ic) in data.composite.iter_mut().zip(&data.crb_inertia) {
        *c = ic.to_inertia();
    }
    // Entries between DOFs on different branches are never written: they stay zero from
    // `Data::new`.
    Ok(&data.mass_matrix)
}

/// Composite rigid-body inertias at `q`: `data.composite[i]` is the inertia of body i's subtree
/// (body i and everything it carries), in body i's frame: CRBA's backward pass without the mass
/// matrix. Also fills `data.parent_from_body` and `data.world_from_body`, the latter from the
/// base pose `world_from_base`.
///
/// With every joint at rest the tree moves as one rigid body with the base, so the torque at a
/// joint of body i is `sᵢᵀ (I^cᵢ aᵢ + vᵢ ×* I^cᵢ vᵢ)`, with the base's twist and acceleration
/// expressed in body i's frame: RNEA at q̇ = q̈ = 0 for any base motion, from one O(n) pass at q.
pub fn composite_inertias(model: &Model, data: &mut Data, world_from_base: &SpatialTransform, q: &DVec) -> Result<(), DimError> {
    check_q(model, q)?;
    init_bodies(model, data, q, true);
    let bodies = model.bodies();
    for (i, b) in bodies.iter().enumerate() {
        let parent_pose = b.parent.map_or(*world_from_base, |p| data.world_from_body[p.0]);
        data.world_from_body[i] = parent_pose * data.parent_from_body[i];
    }
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            let ic = data.crb_inertia[i];
            ic.add_to_parent(&data.parent_from_body[i], data.crb_rotation[i], &mut data.crb_inertia[p.0]);
        }
    }
    for (c, ic) in data.composite.iter_mut().zip(&data.crb_inertia) {
        *c = ic.to_inertia();
    }
    Ok(())
}

/// [`composite_inertias`] at `q` on a `data` that holds them at `q_prev` (and nothing has
/// written since), from the same `world_from_base`: only what the changed DOFs move is
/// recomputed — the changed joints' transforms, the composites of their ancestors, the poses
/// below them — with the same operations in the same order, so the result is the same bit for
/// bit. A `q_prev` with a NaN (none yet) computes everything. For a caller that keeps a `Data`
/// for this alone (the human's torso feed-forward, whose reference posture changes in the arms
/// only).
pub(crate) fn composite_inertias_since(model: &Model, data: &mut Data, world_from_base: &SpatialTransform, q: &DVec, q_prev: &DVec) -> Result<(), DimError> {
    check_q(model, q)?;
    check_q(model, q_prev)?;
    if q_prev.as_slice().iter().any(|x| x.is_nan()) {
        return composite_inertias(model, data, world_from_base, q);
    }
    // Slices: a DVec's index costs several times a slice's.
    let (q, q_prev) = (q.as_slice(), q_prev.as_slice());
    let bodies = model.bodies();
    // `crb_dirty[i]`: body i's pose changes (its joint or an ancestor's moved); `composite_dirty`:
    // its composite does (a joint below it moved).
    for (i, b) in bodies.iter().enumerate() {
        let moved = match (b.dof, joint_axis(&b.joint.kind)) {
            (Some(d), Some(a)) if q[d] != q_prev[d] => {
                data.parent_from_body[i] = joint_transform(&b.joint.parent_from_joint, b.rotation == JointRotation::General, Some(a), q[d]);
                data.crb_rotation[i] = b.rotation;
                true
            }
            _ => false,
        };
        let posed = moved || b.parent.is_some_and(|p| data.crb_posed[p.0]);
        data.crb_posed[i] = posed;
        data.crb_dirty[i] = false;
        if posed {
            let parent_pose = b.parent.map_or(*world_from_base, |p| data.world_from_body[p.0]);
            data.world_from_body[i] = parent_pose * data.parent_from_body[i];
        }
    }
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            let moved = bodies[i].dof.is_some_and(|d| q[d] != q_prev[d]);
            if moved || data.crb_dirty[i] {
                data.crb_dirty[p.0] = true;
            }
        }
    }
    for (i, b) in bodies.iter().enumerate() {
        if data.crb_dirty[i] {
            data.crb_inertia[i] = OriginInertia::from_inertia(&b.inertia);
        }
    }
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            if data.crb_dirty[p.0] {
                let ic = data.crb_inertia[i];
                ic.add_to_parent(&data.parent_from_body[i], data.crb_rotation[i], &mut data.crb_inertia[p.0]);
            }
        }
    }
    for i in 0..bodies.len() {
        if data.crb_dirty[i] {
            data.composite[i] = data.crb_inertia[i].to_inertia();
        }
    }
    Ok(())
}

/// The first pass of [`crba`] and [`composite_inertias`]: each body's `parent_from_body` at `q`,
/// the form of its rotation (`planar: false` takes the general 3×3 path for every joint) and its
/// own inertia as the start of its composite.
fn init_bodies(model: &Model, data: &mut Data, q: &DVec, planar: bool) {
    for (i, b) in model.bodies().iter().enumerate() {
        data.parent_from_body[i] = match (b.dof, joint_axis(&b.joint.kind)) {
            (Some(d), Some(a)) => joint_transform(&b.joint.parent_from_joint, b.rotation == JointRotation::General, Some(a), q[d]),
            _ => b.joint.parent_from_joint,
        };
        data.crb_rotation[i] = if planar { b.rotation } else { JointRotation::General };
        data.crb_inertia[i] = OriginInertia::from_inertia(&b.inertia);
    }
}

/// Nonlinear effects `b` (RNEA at q̈ = 0) into `data.nle`: `b = C q̇ + g`, minus `Jᵀ fext` when
/// external wrenches are given, so that `M q̈ + b = τ` always holds.
pub fn nonlinear_effects<'a>(model: &Model, data: &'a mut Data, base: &BaseMotion, q: &DVec, v: &DVec, fext: Option<&[Force]>) -> Result<&'a DVec, DimError> {
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_fext(model, fext)?;
    super::rnea::rnea_impl(model, data, base, q, v, None, fext)?;
    data.nle.copy_from(&data.tau);
    Ok(&data.nle)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::math::Mat6;
    use crate::spatial::rotation_about;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rand3(rng: &mut ChaCha8Rng, s: Real) -> Vec3 {
        Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
    }

    /// The 6×6 spatial inertia `[Ī, [h]×; [h]×ᵀ, m 1]`.
    fn spatial(o: &OriginInertia) -> Mat6 {
        let s = &o.i;
        let ib = Mat3::new(s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2]);
        let hx = crate::math::skew(&o.h);
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&ib);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Mat3::identity() * o.m));
        m
    }

    /// The unit axes the fast path recognises, both signs, and general ones.
    fn axes(rng: &mut ChaCha8Rng) -> Vec<Vec3> {
        let mut v: Vec<Vec3> = (0..3).flat_map(|k| [Vec3::ith(k, 1.0), Vec3::ith(k, -1.0)]).collect();
        v.extend((0..6).map(|_| rand3(rng, 1.0).normalize()));
        v
    }

    /// `parent_from_body` of a revolute joint about the unit axis `a` at angle `q`, and the form
    /// of that rotation.
    fn revolute_transform(placement: &SpatialTransform, a: &Vec3, q: Real) -> (SpatialTransform, JointRotation) {
        let x = joint_transform(placement, placement.rotation != Mat3::identity(), Some(a), q);
        (x, rotation_form(Some(a), &x.rotation))
    }

    #[test]
    fn revolute_transform_is_the_placement_times_rodrigues_products() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for a in axes(&mut rng) {
            let coordinate_axis = a.iter().filter(|x| **x == 0.0).count() == 2;
            for placement in [
                SpatialTransform::from_translation(rand3(&mut rng, 0.5)),
                SpatialTransform::new(rotation_about(&rand3(&mut rng, 1.0).normalize(), 0.7), rand3(&mut rng, 0.5)),
            ] {
                for _ in 0..50 {
                    let q = rng.random_range(-4.0..4.0);
                    let (x, form) = revolute_transform(&placement, &a, q);
                    let x_ref = SpatialTransform::new(placement.rotation * rotation_about(&a, q), placement.translation);
                    // `==`: equal values (an exact zero of either sign).
                    assert!(x.rotation == x_ref.rotation && x.translation == x_ref.translation, "axis {a:?}, q {q}: {x:?} vs {x_ref:?}");
                    let planar = coordinate_axis && placement.rotation == Mat3::identity();
                    assert_eq!(form != JointRotation::General, planar, "axis {a:?}");
                }
            }
        }
    }

    #[test]
    fn origin_inertia_moves_and_adds_as_the_spatial_inertia() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for a in axes(&mut rng) {
            for _ in 0..20 {
                let d = rand3(&mut rng, 0.1).abs() + Vec3::repeat(0.01);
                let r = rotation_about(&rand3(&mut rng, 1.0).normalize(), rng.random_range(-3.0..3.0));
                let ic = r * Mat3::from_diagonal(&Vec3::new(d.y * d.y + d.z * d.z, d.x * d.x + d.z * d.z, d.x * d.x + d.y * d.y)) * r.transpose();
                let body = Inertia::new(rng.random_range(0.1..5.0), rand3(&mut rng, 0.3), ic);
                let o = OriginInertia::from_inertia(&body);
                assert!((spatial(&o) - body.to_matrix()).amax() < 1e-14, "from_inertia");
                assert!((o.to_inertia().to_matrix() - body.to_matrix()).amax() < 1e-14, "to_inertia");
                let (x, form) = revolute_transform(&SpatialTransform::from_translation(rand3(&mut rng, 0.5)), &a, rng.random_range(-4.0..4.0));
                let other = OriginInertia::from_inertia(&Inertia::new(1.3, rand3(&mut rng, 0.3), Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.04))));
                let mut sum = other;
                o.add_transformed_to(&x, &mut sum);
                // I_p = ᵖX_b* I_b ᵇX_p, plus the other inertia.
                let expected = x.force_matrix() * body.to_matrix() * x.inverse().motion_matrix() + spatial(&other);
                assert!((spatial(&sum) - expected).amax() < 1e-13, "axis {a:?}: {:e}", (spatial(&sum) - expected).amax());
                // The planar forms give the general form's numbers.
                let mut planar = other;
                match form {
                    JointRotation::AboutX => o.add_transformed_about::<0>(&x, &mut planar),
                    JointRotation::AboutY => o.add_transformed_about::<1>(&x, &mut planar),
                    JointRotation::AboutZ => o.add_transformed_about::<2>(&x, &mut planar),
                    JointRotation::General => continue,
                }
                assert!(planar == sum, "axis {a:?}: {planar:?} vs {sum:?}");
                let f = Force::new(rand3(&mut rng, 2.0), rand3(&mut rng, 20.0));
                let mut fs = [f, Force::zero()];
                match form {
                    JointRotation::AboutX => act_force_about::<0>(&x, &mut fs),
                    JointRotation::AboutY => act_force_about::<1>(&x, &mut fs),
                    _ => act_force_about::<2>(&x, &mut fs),
                }
                assert!(fs[0] == x.act_force(&f), "axis {a:?}");
            }
        }
    }

    #[test]
    fn composites_are_the_subtrees_inertias_in_the_body_frame() {
        // Reference: Σ over the subtree of the body inertias moved by `Inertia::transformed` and
        // added with `Inertia`'s `+`, poses from forward kinematics.
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for model in [crate::HumanModel::builtin_male().unwrap().model, crate::samples::random_tree(15, 5)] {
            let mut data = model.make_data();
            let q = DVec::from_fn(model.nv(), |_, _| rng.random_range(-3.0..3.0));
            crba(&model, &mut data, &q).unwrap();
            let composite = data.composite.clone();
            crate::algo::forward_kinematics(&model, &mut data, &BaseMotion::fixed(Vec3::zeros()), &q).unwrap();
            for (i, c) in composite.iter().enumerate() {
                let body_from_world = data.world_from_body[i].inverse();
                let mut expected = Inertia::zero();
                for (k, b) in model.bodies().iter().enumerate() {
                    let mut a = Some(BodyId(k));
                    while a.is_some_and(|a| a.0 != i) {
                        a = a.and_then(|a| model.body(a).parent);
                    }
                    if a.is_some() {
                        expected = expected + b.inertia.transformed(&(body_from_world * data.world_from_body[k]));
                    }
                }
                let err = (c.to_matrix() - expected.to_matrix()).amax();
                assert!(err < 1e-13 * (1.0 + expected.mass), "{} body {i}: {c:?} vs {expected:?}", model.name);
            }
        }
    }

    #[test]
    fn planar_joints_give_the_general_paths_mass_matrix() {
        // The human: every joint on the planar path, with and without a translation.
        let model = crate::HumanModel::builtin_male().unwrap().model;
        let (mut d1, mut d2) = (model.make_data(), model.make_data());
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let q = DVec::from_fn(model.nv(), |_, _| rng.random_range(-3.0..3.0));
            let fast = crba_impl(&model, &mut d1, &q, true).unwrap().clone();
            assert!(d1.crb_rotation.iter().skip(1).all(|r| *r != JointRotation::General), "the pelvis alone is fixed");
            let general = crba_impl(&model, &mut d2, &q, false).unwrap();
            assert!(&fast == general, "max difference {:e}", (&fast - general).amax());
        }
    }

    #[test]
    fn the_incremental_composites_are_the_full_ones_bit_for_bit() {
        // A sequence of postures, each changing a random subset of the DOFs (one, a few, all,
        // none), from a random base pose: the update equals a full pass at every posture.
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for model in [crate::HumanModel::builtin_male().unwrap().model, crate::samples::random_tree(15, 7)] {
            let base = SpatialTransform::new(rotation_about(&Vec3::new(0.3, -0.5, 0.8).normalize(), 0.9), Vec3::new(0.1, -0.2, 0.3));
            let (mut inc, mut full) = (model.make_data(), model.make_data());
            let nv = model.nv();
            let mut q_prev = DVec::from_element(nv, Real::NAN);
            let mut q = DVec::from_fn(nv, |_, _| rng.random_range(-3.0..3.0));
            let mut changed_somewhere = 0;
            for step in 0..60 {
                composite_inertias_since(&model, &mut inc, &base, &q, &q_prev).unwrap();
                composite_inertias(&model, &mut full, &base, &q).unwrap();
                assert!(inc.composite == full.composite, "{} step {step}: composites differ", model.name);
                assert!(inc.world_from_body == full.world_from_body, "{} step {step}: poses differ", model.name);
                changed_somewhere += usize::from(inc.crb_dirty.iter().any(|d| !d));
                q_prev.copy_from(&q);
                let share = [0.0, 0.05, 0.3, 1.0][step % 4];
                for d in 0..nv {
                    if rng.random_range(0.0..1.0) < share {
                        q[d] += rng.random_range(-0.5..0.5);
                    }
                }
            }
            // The update did skip bodies.
            assert!(changed_somewhere > 30, "{}: {changed_somewhere}", model.name);
        }
    }
}
