//! Joints (kind, placement, limits) and the form of a body's `parent_from_body` rotation that the
//! model's build fixes per body, with the spatial operations each form takes.
//!
//! A revolute joint's body frame is its joint frame rotated by q about the axis, a prismatic
//! joint's the joint frame translated by q along it: `parent_from_body(q) = parent_from_joint ·
//! Rot(axis, q)` or `parent_from_joint · Trans(axis q)`. The motion subspace, in the body frame,
//! is `s = [axis; 0]` (revolute) or `[0; axis]` (prismatic).
//!
//! For a revolute joint about a coordinate axis `±e_K` whose placement has no rotation (every
//! joint of the built-in human), `parent_from_body` rotates in one coordinate plane: rows and
//! columns K of its rotation are those of the identity. [`JointRotation`] records that form, and
//! its methods take the products of that plane only: the general products without their exact
//! zeros (the same roundings; only the sign of an exact zero may differ).

use crate::math::{Mat3, Mat6, Real, Vec3};
use crate::spatial::{ArticulatedBlocks, Force, Motion, OriginInertia, SpatialTransform};
use serde::{Deserialize, Serialize};

/// The kind of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum JointKind {
    /// One rotational DOF about `axis` (unit vector, joint frame = body frame axes); q in rad.
    Revolute {
        /// Unit rotation axis.
        axis: Vec3,
    },
    /// One translational DOF along `axis` (unit vector, in the joint frame, whose axes the body
    /// frame keeps); q in m.
    Prismatic {
        /// Unit translation axis.
        axis: Vec3,
    },
    /// No DOF: the body is welded to its parent.
    Fixed,
}

impl JointKind {
    /// The unit axis of a revolute or prismatic joint, `None` for a fixed one.
    pub fn axis(&self) -> Option<&Vec3> {
        match self {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => Some(axis),
            JointKind::Fixed => None,
        }
    }

    /// `sᵀ f`: the part of a wrench (body frame, about the body origin) that the joint's DOF takes,
    /// the moment about the axis [N·m] (revolute) or the force along it \[N\] (prismatic); 0 for a
    /// fixed joint.
    #[inline(always)]
    pub(crate) fn project(&self, f: &Force) -> Real {
        match self {
            JointKind::Revolute { axis } => axis.dot(&f.angular),
            JointKind::Prismatic { axis } => axis.dot(&f.linear),
            JointKind::Fixed => 0.0,
        }
    }

    /// `m += s q̇` (or `s q̈`).
    #[inline(always)]
    pub(crate) fn add_motion(&self, m: &mut Motion, qd: Real) {
        match self {
            JointKind::Revolute { axis } => m.angular += axis * qd,
            JointKind::Prismatic { axis } => m.linear += axis * qd,
            JointKind::Fixed => {}
        }
    }

    /// `F = I s` for an inertia about the body origin: `[Ī a; a × h]` (revolute) or
    /// `[h × a; m a]` (prismatic); zero for a fixed joint.
    #[inline]
    pub(crate) fn inertia_times_subspace(&self, ic: &OriginInertia) -> Force {
        match self {
            JointKind::Revolute { axis } => ic.mul_angular_axis(axis),
            JointKind::Prismatic { axis } => ic.mul_linear_axis(axis),
            JointKind::Fixed => Force::zero(),
        }
    }
}

/// Position and torque limits of one DOF (rad and N·m for a revolute joint, m and N for a
/// prismatic one).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lower position limit \[rad or m\].
    pub q_min: Real,
    /// Upper position limit \[rad or m\].
    pub q_max: Real,
    /// Most negative torque (force) the joint can produce [N·m or N] (≤ 0 for a muscle-driven
    /// joint).
    pub tau_min: Real,
    /// Most positive torque (force) [N·m or N].
    pub tau_max: Real,
    /// Largest speed magnitude [rad/s or m/s] (informational; exported to URDF).
    pub velocity: Real,
}

impl Default for JointLimits {
    /// Unlimited: ±∞ everywhere.
    fn default() -> Self {
        Self { q_min: -Real::INFINITY, q_max: Real::INFINITY, tau_min: -Real::INFINITY, tau_max: Real::INFINITY, velocity: Real::INFINITY }
    }
}

/// A joint: name, kind, placement in the parent body's frame and limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Unique joint name (a DOF takes its joint's name).
    pub name: String,
    /// Revolute, prismatic or fixed.
    pub kind: JointKind,
    /// Joint frame in the parent body's frame (or in the base frame for a root body).
    pub parent_from_joint: SpatialTransform,
    /// Limits (used by joints with a DOF only).
    pub limits: JointLimits,
}

impl Joint {
    /// A revolute joint about `axis` (normalised by the builder), unlimited.
    pub fn revolute(name: impl Into<String>, parent_from_joint: SpatialTransform, axis: Vec3) -> Self {
        Self { name: name.into(), kind: JointKind::Revolute { axis }, parent_from_joint, limits: JointLimits::default() }
    }
    /// A prismatic joint along `axis` (in the joint frame, normalised by the builder), unlimited.
    pub fn prismatic(name: impl Into<String>, parent_from_joint: SpatialTransform, axis: Vec3) -> Self {
        Self { name: name.into(), kind: JointKind::Prismatic { axis }, parent_from_joint, limits: JointLimits::default() }
    }
    /// A fixed joint.
    pub fn fixed(name: impl Into<String>, parent_from_joint: SpatialTransform) -> Self {
        Self { name: name.into(), kind: JointKind::Fixed, parent_from_joint, limits: JointLimits::default() }
    }
    /// Sets the position limits \[rad or m\].
    pub fn with_position_limits(mut self, q_min: Real, q_max: Real) -> Self {
        self.limits.q_min = q_min;
        self.limits.q_max = q_max;
        self
    }
    /// Sets the torque (force) limits [N·m or N].
    pub fn with_torque_limits(mut self, tau_min: Real, tau_max: Real) -> Self {
        self.limits.tau_min = tau_min;
        self.limits.tau_max = tau_max;
        self
    }
    /// Sets the speed limit [rad/s or m/s].
    pub fn with_velocity_limit(mut self, velocity: Real) -> Self {
        self.limits.velocity = velocity;
        self
    }
}

/// Joint transform `parent_from_body` at `q`: the placement itself for a fixed joint;
/// `placement · Trans(axis q)` for a prismatic one; `placement · Rot(axis, q)` for a revolute
/// one, with Rodrigues' `1 + [a]× sin q + [a]×² (1 − cos q)` term by term instead of two 3×3
/// products (the same roundings as `rotation_about`'s products; only the sign of an exact zero
/// may differ), and without the placement's rotation unless `placement_rotates` (false for a
/// placement without rotation, as in every joint of the built-in human: the product by the
/// identity has the same values).
#[inline]
pub(crate) fn joint_transform(placement: &SpatialTransform, placement_rotates: bool, kind: &JointKind, q: f64) -> SpatialTransform {
    let a = match kind {
        JointKind::Revolute { axis } => axis,
        JointKind::Prismatic { axis } => {
            return SpatialTransform { rotation: placement.rotation, translation: placement.translation + placement.rotation * (axis * q) };
        }
        JointKind::Fixed => return *placement,
    };
    let (s, c) = q.sin_cos();
    let omc = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (xy, xz, yz) = ((x * y) * omc, (x * z) * omc, (y * z) * omc);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    #[rustfmt::skip]
    let rot = Mat3::new(
        1.0 - (zz + yy) * omc, xy - zs, ys + xz,
        zs + xy, 1.0 - (zz + xx) * omc, yz - xs,
        xz - ys, xs + yz, 1.0 - (yy + xx) * omc,
    );
    let rotation = if placement_rotates { placement.rotation * rot } else { rot };
    SpatialTransform { rotation, translation: placement.translation }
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

/// `$about` with the constant `$k` the form's axis index, or `$general` for the general form:
/// the one dispatch of [`JointRotation`]'s operations.
macro_rules! by_form {
    ($form:expr, $k:ident => $about:expr, general => $general:expr) => {
        match $form {
            JointRotation::AboutX => {
                const $k: usize = 0;
                $about
            }
            JointRotation::AboutY => {
                const $k: usize = 1;
                $about
            }
            JointRotation::AboutZ => {
                const $k: usize = 2;
                $about
            }
            JointRotation::General => $general,
        }
    };
}

impl JointRotation {
    /// The form of a rotation `r` for a revolute joint about `axis`: about the coordinate axis K
    /// when the axis is `±e_K` and row and column K of `r` are those of the identity (a
    /// placement without rotation), general otherwise (fixed and prismatic joints). The model's
    /// build fixes each body's form once (`Body::rotation`), about K for an axis `±e_K` and a
    /// placement without rotation, where it holds at every finite q; at a non-finite q the
    /// plane's entries are NaN and spread from there.
    #[inline]
    pub(crate) fn of(axis: Option<&Vec3>, r: &Mat3) -> JointRotation {
        match axis.and_then(coordinate_axis) {
            Some(0) if is_about::<0>(r) => JointRotation::AboutX,
            Some(1) if is_about::<1>(r) => JointRotation::AboutY,
            Some(2) if is_about::<2>(r) => JointRotation::AboutZ,
            _ => JointRotation::General,
        }
    }

    /// The form of a rotation about the unit vector `a`: about K for `a = ±e_K`.
    #[inline]
    pub(crate) fn of_axis(a: &Vec3) -> JointRotation {
        JointRotation::of(Some(a), &Mat3::identity())
    }

    /// `x⁻¹ m` (a parent's motion into the body frame).
    #[inline(always)]
    pub(crate) fn inv_act_motion(self, x: &SpatialTransform, m: &Motion) -> Motion {
        by_form!(self, K => x.inv_act_motion_about::<K>(m), general => x.inv_act_motion(m))
    }

    /// [`Self::inv_act_motion`] of a twist and an acceleration, in one dispatch.
    #[inline(always)]
    pub(crate) fn inv_act_motions(self, x: &SpatialTransform, v: &Motion, a: &Motion) -> (Motion, Motion) {
        by_form!(self, K => (x.inv_act_motion_about::<K>(v), x.inv_act_motion_about::<K>(a)), general => (x.inv_act_motion(v), x.inv_act_motion(a)))
    }

    /// `x f` (a body's force into the parent frame).
    #[inline(always)]
    pub(crate) fn act_force(self, x: &SpatialTransform, f: &Force) -> Force {
        by_form!(self, K => x.act_force_about::<K>(f), general => x.act_force(f))
    }

    /// `x f` for each force of `fs`, in place.
    #[inline]
    pub(crate) fn act_forces(self, x: &SpatialTransform, fs: &mut [Force]) {
        by_form!(self, K => x.act_forces_about::<K>(fs), general => {
            for f in fs {
                *f = x.act_force(f);
            }
        })
    }

    /// `a_from_b · b_from_c` for `b_from_c` of this form (the world pose of a body from its
    /// parent's).
    #[inline(always)]
    pub(crate) fn compose(self, a_from_b: &SpatialTransform, b_from_c: &SpatialTransform) -> SpatialTransform {
        by_form!(self, K => a_from_b.compose_about::<K>(b_from_c), general => a_from_b * b_from_c)
    }

    /// Adds the inertia `ic` (about the origin of frame b), expressed in frame p, to `out`,
    /// given `p_from_b = x` of this form.
    #[inline]
    pub(crate) fn add_inertia(self, ic: &OriginInertia, x: &SpatialTransform, out: &mut OriginInertia) {
        by_form!(self, K => ic.add_transformed_about::<K>(x, out), general => ic.add_transformed_to(x, out))
    }

    /// Adds an articulated inertia and bias force of body frame c, expressed in the parent frame
    /// p, to `ia_p` and `pa_p`, given `p_from_c = x` of this form.
    #[inline(always)]
    pub(crate) fn add_articulated(self, ia: &ArticulatedBlocks, pa: &Force, x: &SpatialTransform, ia_p: &mut Mat6, pa_p: &mut Force) {
        by_form!(self, K => {
            ia.add_moved_about::<K>(x, ia_p);
            *pa_p += x.act_force_about::<K>(pa);
        }, general => {
            ia.add_moved(x, ia_p);
            *pa_p += x.act_force(pa);
        })
    }

    /// The joint's terms of a forward pass, `vᵢ += s q̇` and `aᵢ += vᵢ ×ₘ s q̇ + s q̈` (`q̈` when
    /// given), for a body of this form whose joint is `kind` (a revolute joint of form about K
    /// has the axis `±e_K`).
    #[inline(always)]
    pub(crate) fn add_joint_motion(self, kind: &JointKind, vi: &mut Motion, ai: &mut Motion, qd: Real, qdd: Option<Real>) {
        match kind {
            JointKind::Revolute { axis } => by_form!(self, K => add_revolute_motion_about::<K>(vi, ai, axis[K], qd, qdd), general => {
                // s q̇ = [axis q̇; 0]: vᵢ += s q̇ and aᵢ += vᵢ ×ₘ s q̇ without the zero linear
                // part's products.
                let w = axis * qd;
                vi.angular += w;
                ai.angular += vi.angular.cross(&w);
                ai.linear += vi.linear.cross(&w);
                if let Some(qdd) = qdd {
                    ai.angular += axis * qdd;
                }
            }),
            JointKind::Prismatic { axis } => {
                // s q̇ = [0; axis q̇]: vᵢ ×ₘ s q̇ = [0; ωᵢ × axis q̇].
                let w = axis * qd;
                vi.linear += w;
                ai.linear += vi.angular.cross(&w);
                if let Some(qdd) = qdd {
                    ai.linear += axis * qdd;
                }
            }
            JointKind::Fixed => {}
        }
    }
}

/// [`JointRotation::add_joint_motion`] for a revolute joint about `sign · e_K`: the general
/// form's products without their exact zeros. Each component takes one term, so the roundings
/// are those of the general form in either order of its terms (only the sign of an exact zero may
/// differ).
#[inline]
fn add_revolute_motion_about<const K: usize>(vi: &mut Motion, ai: &mut Motion, sign: Real, qd: Real, qdd: Option<Real>) {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let w = sign * qd;
    vi.angular[K] += w;
    // ω × (w e_K) = (ω_j w, −ω_i w) in components (i, j), 0 in K.
    ai.angular[i] += vi.angular[j] * w;
    ai.angular[j] -= vi.angular[i] * w;
    ai.linear[i] += vi.linear[j] * w;
    ai.linear[j] -= vi.linear[i] * w;
    if let Some(qdd) = qdd {
        ai.angular[K] += sign * qdd;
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

/// Whether row and column K of `r` are those of the identity (false if one is NaN).
#[inline]
fn is_about<const K: usize>(r: &Mat3) -> bool {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    r[(K, K)] == 1.0 && r[(K, i)] == 0.0 && r[(K, j)] == 0.0 && r[(i, K)] == 0.0 && r[(j, K)] == 0.0
}

impl JointKind {
    /// The velocity product `c = vᵢ ×ₘ s q̇` (ABA): `[ω × w; v × w]` with `w = axis q̇`
    /// (revolute; for `axis = ±e_K`, in components (i, j) of both parts `(x_j w, −x_i w)`, 0 in
    /// K: the cross products without their exact zeros, only the sign of an exact zero may
    /// differ), `[0; ω × w]` (prismatic), zero for a fixed joint.
    #[inline]
    pub(crate) fn velocity_product(&self, vi: &Motion, qd: Real) -> Motion {
        match self {
            // A constant K for each axis: with a K known at compile time the result stays in
            // registers (written at a run-time index, it goes through memory, and reading it back
            // as a whole waits on the partial stores).
            JointKind::Revolute { axis } => by_form!(JointRotation::of_axis(axis), K => {
                let (i, j, w) = ((K + 1) % 3, (K + 2) % 3, axis[K] * qd);
                let mut c = Motion::zero();
                c.angular[i] = vi.angular[j] * w;
                c.angular[j] = -(vi.angular[i] * w);
                c.linear[i] = vi.linear[j] * w;
                c.linear[j] = -(vi.linear[i] * w);
                c
            }, general => vi.cross_motion(&Motion::new(axis * qd, Vec3::zeros()))),
            JointKind::Prismatic { axis } => Motion::new(Vec3::zeros(), vi.angular.cross(&(axis * qd))),
            JointKind::Fixed => Motion::zero(),
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::spatial::{rotation_about, Inertia};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rand3(rng: &mut ChaCha8Rng, s: Real) -> Vec3 {
        Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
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
        let x = joint_transform(placement, placement.rotation != Mat3::identity(), &JointKind::Revolute { axis: *a }, q);
        (x, JointRotation::of(Some(a), &x.rotation))
    }

    #[test]
    fn joint_transforms_are_the_placement_times_the_joints_motion() {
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
                    let x_ref = placement * SpatialTransform::from_axis_angle(&a, q);
                    // `==`: equal values (an exact zero of either sign).
                    assert!(x.rotation == x_ref.rotation && x.translation == x_ref.translation, "axis {a:?}, q {q}: {x:?} vs {x_ref:?}");
                    let planar = coordinate_axis && placement.rotation == Mat3::identity();
                    assert_eq!(form != JointRotation::General, planar, "axis {a:?}");
                    // Prismatic: the joint frame moved by q along the axis, in its own axes.
                    let x = joint_transform(&placement, true, &JointKind::Prismatic { axis: a }, q);
                    let x_ref = placement * SpatialTransform::from_translation(a * q);
                    assert!(x.rotation == x_ref.rotation && (x.translation - x_ref.translation).amax() < 1e-15, "prismatic axis {a:?}, q {q}");
                }
            }
        }
    }

    #[test]
    fn the_planar_forms_give_the_general_forms_numbers() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for a in axes(&mut rng) {
            for _ in 0..20 {
                let t = if rng.random_bool(0.3) { Vec3::zeros() } else { rand3(&mut rng, 0.5) };
                let (x, form) = revolute_transform(&SpatialTransform::from_translation(t), &a, rng.random_range(-4.0..4.0));
                if form == JointRotation::General {
                    assert!(JointRotation::of_axis(&a) == JointRotation::General, "axis {a:?}");
                    continue;
                }
                let general = JointRotation::General;
                let m = Motion::new(rand3(&mut rng, 2.0), rand3(&mut rng, 2.0));
                let f = Force::new(rand3(&mut rng, 2.0), rand3(&mut rng, 20.0));
                assert!(form.inv_act_motion(&x, &m) == general.inv_act_motion(&x, &m), "axis {a:?}: x⁻¹ m");
                assert!(form.act_force(&x, &f) == general.act_force(&x, &f), "axis {a:?}: x f");
                let (mut fs, mut fs_general) = ([f, Force::zero()], [f, Force::zero()]);
                form.act_forces(&x, &mut fs);
                general.act_forces(&x, &mut fs_general);
                assert!(fs == fs_general, "axis {a:?}: x f in place");
                let parent = SpatialTransform::new(rotation_about(&rand3(&mut rng, 1.0).normalize(), 0.9), rand3(&mut rng, 1.0));
                let (c, c_general) = (form.compose(&parent, &x), general.compose(&parent, &x));
                assert!(c.rotation == c_general.rotation && c.translation == c_general.translation, "axis {a:?}: composed pose");
                let body = Inertia::new(rng.random_range(0.1..5.0), rand3(&mut rng, 0.3), Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.04)));
                let ic = OriginInertia::from_inertia(&body);
                let other = OriginInertia::from_inertia(&Inertia::new(1.3, rand3(&mut rng, 0.3), Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.04))));
                let (mut sum, mut sum_general) = (other, other);
                form.add_inertia(&ic, &x, &mut sum);
                general.add_inertia(&ic, &x, &mut sum_general);
                assert!(sum == sum_general, "axis {a:?}: {sum:?} vs {sum_general:?}");
                let (mut vi, mut ai) = (m, Motion::new(rand3(&mut rng, 2.0), rand3(&mut rng, 2.0)));
                let (mut vg, mut ag) = (vi, ai);
                let kind = JointKind::Revolute { axis: a };
                let (qd, qdd) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
                form.add_joint_motion(&kind, &mut vi, &mut ai, qd, Some(qdd));
                general.add_joint_motion(&kind, &mut vg, &mut ag, qd, Some(qdd));
                assert!(vi == vg && ai == ag, "axis {a:?}: joint terms");
                let c = kind.velocity_product(&vi, qd);
                assert!(c == vi.cross_motion(&Motion::new(a * qd, Vec3::zeros())), "axis {a:?}: velocity product");
            }
        }
    }

    #[test]
    fn a_prismatic_joints_terms_are_those_of_its_subspace() {
        // s = [0; a]: v += s q̇, a += v ×ₘ s q̇ + s q̈, c = v ×ₘ s q̇, sᵀ f, against the 6-vector forms.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for a in axes(&mut rng) {
            let kind = JointKind::Prismatic { axis: a };
            let s = Motion::new(Vec3::zeros(), a);
            let (v0, a0) = (Motion::new(rand3(&mut rng, 2.0), rand3(&mut rng, 2.0)), Motion::new(rand3(&mut rng, 2.0), rand3(&mut rng, 2.0)));
            let (qd, qdd) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
            let (mut vi, mut ai) = (v0, a0);
            JointRotation::General.add_joint_motion(&kind, &mut vi, &mut ai, qd, Some(qdd));
            let v_ref = v0 + s * qd;
            let a_ref = a0 + v_ref.cross_motion(&(s * qd)) + s * qdd;
            assert!((vi - v_ref).to_vec6().amax() < 1e-15 && (ai - a_ref).to_vec6().amax() < 1e-14, "axis {a:?}");
            assert!((kind.velocity_product(&vi, qd) - vi.cross_motion(&(s * qd))).to_vec6().amax() < 1e-14, "axis {a:?}");
            let f = Force::new(rand3(&mut rng, 2.0), rand3(&mut rng, 20.0));
            assert!((kind.project(&f) - s.dot(&f)).abs() < 1e-14, "axis {a:?}");
            let mut m = v0;
            kind.add_motion(&mut m, qd);
            assert!(m == v0 + s * qd, "axis {a:?}");
        }
    }
}
