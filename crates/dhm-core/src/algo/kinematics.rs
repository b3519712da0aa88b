//! Forward kinematics: poses, twists and spatial accelerations of all bodies and frames.
//!
//! `parent_from_body = parent_from_joint · Rot(axis, q)`, `world_from_body = world_from_parent ·
//! parent_from_body`; `v_i = x_i⁻¹ v_λ + s q̇`, `a_i = x_i⁻¹ a_λ + s q̈ + v_i × s q̇`
//! (RBDA eq. 3.23 / Table 5.1 forward pass). Inputs: q, q̇, q̈ of length nv.
//!
//! For a joint about a coordinate axis `±e_K` whose placement has no rotation (every joint of
//! the built-in human), `parent_from_body` rotates in one coordinate plane
//! (`crba::rotation_form`, which the model's build fixes per body from the placement): the world pose, `x⁻¹` and the joint's terms then take the products
//! of that plane only, the general products without their exact zeros (the same roundings; only
//! the sign of an exact zero may differ).

use super::crba::JointRotation;
use super::{axis_motion, check_q, check_v, joint_axis, parent_entry};
use crate::error::DimError;
use crate::math::{DVec, Mat3, Real, Vec3};
use crate::model::{BaseMotion, Body, Data, FrameId, Model};
use crate::spatial::{Motion, SpatialTransform};

/// Joint transform `parent_from_body` at angle `q`: `placement · Rot(axis, q)`, with Rodrigues'
/// `1 + [a]× sin q + [a]×² (1 − cos q)` term by term instead of two 3×3 products (the same
/// roundings as `rotation_about`'s products; only the sign of an exact zero may differ), and
/// without the placement's rotation unless `placement_rotates` (false for a placement without
/// rotation, as in every joint of the built-in human: the product by the identity has the
/// same values).
#[inline]
pub(crate) fn joint_transform(placement: &SpatialTransform, placement_rotates: bool, axis: Option<&Vec3>, q: f64) -> SpatialTransform {
    let Some(a) = axis else { return *placement };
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

/// Pose of body `i` (parents first): writes and returns `parent_from_body[i]`, and writes
/// `world_from_body[i]`. The forward pass shared by FK, RNEA and ABA. For a rotation about a
/// coordinate axis (`Body::rotation`), `world_from_parent · parent_from_body` takes column K of
/// the parent's rotation as it is and the other two columns from two products each (the same
/// roundings as the 3×3 product's: only its exact zeros left out).
#[inline]
pub(crate) fn pose_body(data: &mut Data, base: &BaseMotion, i: usize, b: &Body, q: &DVec) -> SpatialTransform {
    let axis = joint_axis(&b.joint.kind);
    let qi = b.dof.map_or(0.0, |d| q[d]);
    let x = joint_transform(&b.joint.parent_from_joint, b.rotation == JointRotation::General, axis, qi);
    data.parent_from_body[i] = x;
    let world_from_parent = match b.parent {
        Some(p) => &data.world_from_body[p.0],
        None => &base.world_from_base,
    };
    data.world_from_body[i] = match b.rotation {
        JointRotation::AboutX => compose_about::<0>(world_from_parent, &x),
        JointRotation::AboutY => compose_about::<1>(world_from_parent, &x),
        JointRotation::AboutZ => compose_about::<2>(world_from_parent, &x),
        JointRotation::General => world_from_parent * &x,
    };
    x
}

/// `a_from_b · b_from_c` for `b_from_c` rotating about coordinate axis K (row and column K of
/// its rotation those of the identity); when `b_from_c` has no translation (the intermediate
/// bodies of a multi-axis joint), the translation is `a_from_b`'s.
#[inline]
fn compose_about<const K: usize>(a_from_b: &SpatialTransform, b_from_c: &SpatialTransform) -> SpatialTransform {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let (ra, rb) = (&a_from_b.rotation, &b_from_c.rotation);
    let mut rotation = *ra;
    for c in [i, j] {
        let (bi, bj) = (rb[(i, c)], rb[(j, c)]);
        for r in 0..3 {
            rotation[(r, c)] = ra[(r, i)] * bi + ra[(r, j)] * bj;
        }
    }
    let t = &b_from_c.translation;
    let translation = if *t == Vec3::zeros() { a_from_b.translation } else { ra * t + a_from_b.translation };
    SpatialTransform { rotation, translation }
}

/// Poses: fills `data.parent_from_body`, `data.world_from_body`.
pub fn forward_kinematics(model: &Model, data: &mut Data, base: &BaseMotion, q: &DVec) -> Result<(), DimError> {
    check_q(model, q)?;
    for (i, b) in model.bodies().iter().enumerate() {
        pose_body(data, base, i, b, q);
    }
    Ok(())
}

/// Poses and twists: also fills `data.v`.
pub fn forward_kinematics_vel(model: &Model, data: &mut Data, base: &BaseMotion, q: &DVec, v: &DVec) -> Result<(), DimError> {
    check_v(model, "v", v)?;
    forward_kinematics(model, data, base, q)?;
    twists(model, data, base, v);
    Ok(())
}

/// Poses, twists and spatial accelerations (base acceleration, hence gravity, included): also
/// fills `data.a`. The classical acceleration of a point p of body i is
/// `a.linear + a.angular × p + v.angular × (v.linear + v.angular × p)` (body frame).
pub fn forward_kinematics_acc(model: &Model, data: &mut Data, base: &BaseMotion, q: &DVec, v: &DVec, a: &DVec) -> Result<(), DimError> {
    check_v(model, "a", a)?;
    check_v(model, "v", v)?;
    forward_kinematics(model, data, base, q)?;
    twists_and_accelerations(model, data, base, v, a);
    Ok(())
}

/// [`forward_kinematics_acc`] on the poses already in `data` (at the same q and base pose):
/// twists and accelerations only.
pub(crate) fn forward_kinematics_acc_on_poses(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec, a: &DVec) -> Result<(), DimError> {
    check_v(model, "v", v)?;
    check_v(model, "a", a)?;
    twists_and_accelerations(model, data, base, v, a);
    Ok(())
}

/// `data.v` from the poses `data.parent_from_body`.
fn twists(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec) {
    let v = v.as_slice();
    let mut last = Motion::zero();
    for (i, b) in model.bodies().iter().enumerate() {
        let axis = joint_axis(&b.joint.kind);
        let x = &data.parent_from_body[i];
        let vp = parent_entry(&data.v, b.parent, i.wrapping_sub(1), &last, &base.velocity);
        let mut vi = b.rotation.inv_act_motion(x, &vp);
        if let (Some(d), Some(ax)) = (b.dof, axis) {
            vi.angular += ax * v[d];
        }
        data.v[i] = vi;
        last = vi;
    }
}

/// `data.v` and `data.a` from the poses `data.parent_from_body`, in one pass over the bodies.
fn twists_and_accelerations(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec, a: &DVec) {
    // Slices: a DVec's index costs several times a slice's.
    let (v, a) = (v.as_slice(), a.as_slice());
    let (mut last_v, mut last_a) = (Motion::zero(), Motion::zero());
    for (i, b) in model.bodies().iter().enumerate() {
        let axis = joint_axis(&b.joint.kind);
        let x = &data.parent_from_body[i];
        let vp = &parent_entry(&data.v, b.parent, i.wrapping_sub(1), &last_v, &base.velocity);
        let ap = &parent_entry(&data.a, b.parent, i.wrapping_sub(1), &last_a, &base.acceleration);
        let form = b.rotation;
        let (mut vi, mut ai) = match form {
            JointRotation::AboutX => (x.inv_act_motion_about::<0>(vp), x.inv_act_motion_about::<0>(ap)),
            JointRotation::AboutY => (x.inv_act_motion_about::<1>(vp), x.inv_act_motion_about::<1>(ap)),
            JointRotation::AboutZ => (x.inv_act_motion_about::<2>(vp), x.inv_act_motion_about::<2>(ap)),
            JointRotation::General => (x.inv_act_motion(vp), x.inv_act_motion(ap)),
        };
        if let (Some(d), Some(ax)) = (b.dof, axis) {
            match form {
                JointRotation::AboutX => add_joint_motion_about::<0>(&mut vi, &mut ai, ax[0], v[d], Some(a[d])),
                JointRotation::AboutY => add_joint_motion_about::<1>(&mut vi, &mut ai, ax[1], v[d], Some(a[d])),
                JointRotation::AboutZ => add_joint_motion_about::<2>(&mut vi, &mut ai, ax[2], v[d], Some(a[d])),
                JointRotation::General => {
                    vi.angular += ax * v[d];
                    ai += axis_motion(ax, a[d]) + vi.cross_motion(&axis_motion(ax, v[d]));
                }
            }
        }
        data.v[i] = vi;
        data.a[i] = ai;
        (last_v, last_a) = (vi, ai);
    }
}

/// The joint's terms of the forward pass, `vᵢ += s q̇` and `aᵢ += vᵢ ×ₘ s q̇ + s q̈` (`q̈` when
/// given), for the axis `sign · e_K` of a joint whose rotation is about K: the general form's
/// products without their exact zeros. Each component takes one term, so the roundings are
/// those of the general form in either order of its terms (only the sign of an exact zero may
/// differ).
#[inline]
pub(crate) fn add_joint_motion_about<const K: usize>(vi: &mut Motion, ai: &mut Motion, sign: Real, qd: Real, qdd: Option<Real>) {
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

/// Fills `data.world_from_frame` from `data.world_from_body` (call after forward kinematics).
pub fn update_frame_placements(model: &Model, data: &mut Data) {
    for (k, f) in model.frames().iter().enumerate() {
        data.world_from_frame[k] = data.world_from_body[f.body.0] * f.body_from_frame;
    }
}

/// The twist of a frame in its own axes, about its origin (after [`forward_kinematics_vel`]).
pub fn frame_velocity(model: &Model, data: &Data, frame: FrameId) -> Motion {
    let f = model.frame(frame);
    f.body_from_frame.inv_act_motion(&data.v[f.body.0])
}

/// The spatial acceleration of a frame in its own axes (after [`forward_kinematics_acc`]);
/// gravity is folded in, as for the base.
pub fn frame_acceleration(model: &Model, data: &Data, frame: FrameId) -> Motion {
    let f = model.frame(frame);
    f.body_from_frame.inv_act_motion(&data.a[f.body.0])
}
