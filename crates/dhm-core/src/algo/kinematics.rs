//! Forward kinematics: poses, twists and spatial accelerations of all bodies and frames.
//!
//! `parent_from_body = parent_from_joint · Rot(axis, q)`, `world_from_body = world_from_parent ·
//! parent_from_body`; `v_i = x_i⁻¹ v_λ + s q̇`, `a_i = x_i⁻¹ a_λ + s q̈ + v_i × s q̇`
//! (RBDA eq. 3.23 / Table 5.1 forward pass). Inputs: q, q̇, q̈ of length nv.

use super::{axis_motion, check_q, check_v, joint_axis};
use crate::error::DimError;
use crate::math::{DVec, Mat3, Vec3};
use crate::model::{BaseMotion, Body, Data, FrameId, Model};
use crate::spatial::{Motion, SpatialTransform};

/// Joint transform `parent_from_body` at angle `q`: `placement · Rot(axis, q)`, with Rodrigues'
/// `1 + [a]× sin q + [a]×² (1 − cos q)` term by term instead of two 3×3 products (the same
/// roundings as `rotation_about`'s products; only the sign of an exact zero may differ), and
/// without the placement's rotation when it is the identity (as in every joint of the built-in
/// human).
#[inline]
pub(crate) fn joint_transform(placement: &SpatialTransform, axis: Option<&Vec3>, q: f64) -> SpatialTransform {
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
    let rotation = if placement.rotation == Mat3::identity() { rot } else { placement.rotation * rot };
    SpatialTransform { rotation, translation: placement.translation }
}

/// Pose of body `i` (parents first): writes and returns `parent_from_body[i]`, and writes
/// `world_from_body[i]`. The forward pass shared by FK, RNEA and ABA.
#[inline]
pub(crate) fn update_body_pose(data: &mut Data, base: &BaseMotion, i: usize, b: &Body, q: &DVec) -> SpatialTransform {
    let qi = b.dof.map_or(0.0, |d| q[d]);
    let x = joint_transform(&b.joint.parent_from_joint, joint_axis(&b.joint.kind), qi);
    data.parent_from_body[i] = x;
    data.world_from_body[i] = match b.parent {
        Some(p) => data.world_from_body[p.0] * x,
        None => base.world_from_base * x,
    };
    x
}

/// Poses: fills `data.parent_from_body`, `data.world_from_body`.
pub fn forward_kinematics(model: &Model, data: &mut Data, base: &BaseMotion, q: &DVec) -> Result<(), DimError> {
    check_q(model, q)?;
    for (i, b) in model.bodies().iter().enumerate() {
        update_body_pose(data, base, i, b, q);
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
    forward_kinematics_vel(model, data, base, q, v)?;
    accelerations(model, data, base, v, a);
    Ok(())
}

/// [`forward_kinematics_acc`] on the poses already in `data` (at the same q and base pose):
/// twists and accelerations only.
pub(crate) fn forward_kinematics_acc_on_poses(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec, a: &DVec) -> Result<(), DimError> {
    check_v(model, "v", v)?;
    check_v(model, "a", a)?;
    twists(model, data, base, v);
    accelerations(model, data, base, v, a);
    Ok(())
}

/// `data.v` from the poses `data.parent_from_body`.
fn twists(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec) {
    for (i, b) in model.bodies().iter().enumerate() {
        let vp = match b.parent {
            Some(p) => data.v[p.0],
            None => base.velocity,
        };
        let mut vi = data.parent_from_body[i].inv_act_motion(&vp);
        if let (Some(d), Some(ax)) = (b.dof, joint_axis(&b.joint.kind)) {
            vi.angular += ax * v[d];
        }
        data.v[i] = vi;
    }
}

/// `data.a` from the poses and twists.
fn accelerations(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec, a: &DVec) {
    for (i, b) in model.bodies().iter().enumerate() {
        let ap = match b.parent {
            Some(p) => data.a[p.0],
            None => base.acceleration,
        };
        let mut ai = data.parent_from_body[i].inv_act_motion(&ap);
        if let (Some(d), Some(ax)) = (b.dof, joint_axis(&b.joint.kind)) {
            ai += axis_motion(ax, a[d]) + data.v[i].cross_motion(&axis_motion(ax, v[d]));
        }
        data.a[i] = ai;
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
