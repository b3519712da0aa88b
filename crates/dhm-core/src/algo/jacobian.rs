//! Frame Jacobians `J(q)` (6×nv, rows `[angular; linear]`) such that the twist of a frame
//! relative to the base is `J q̇`. The base's own motion is not included.
//!
//! Column k for a revolute DOF on the path from the base to the frame, with world axis
//! `ωₖ = world_R_body · axis` and joint origin `pₖ` (RBDA §4.2):
//! - [`ReferenceFrame::LocalWorldAligned`]: `[ωₖ; ωₖ × (p − pₖ)]`, the frame origin's velocity
//!   in world axes — the position rows (3..6) and orientation rows (0..3) the IK uses;
//! - [`ReferenceFrame::World`]: `[ωₖ; pₖ × ωₖ]`, the spatial twist at the world origin;
//! - [`ReferenceFrame::Local`]: the `LocalWorldAligned` column rotated into the frame's axes.
//!
//! A prismatic DOF moves every point alike: its column is `[0; world_R_body · axis]` in world
//! axes (`World` and `LocalWorldAligned`), rotated into the frame's axes for `Local`.
//!
//! Requires [`forward_kinematics`](super::forward_kinematics) at the same q first.

use crate::math::Vec3;
use crate::model::{Data, FrameId, JointKind, Model};

/// In which frame a Jacobian is expressed (Pinocchio's `ReferenceFrame`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Spatial twist about the world origin, world axes.
    World,
    /// Frame origin velocity and angular velocity, frame axes.
    Local,
    /// Frame origin velocity and angular velocity, world axes.
    LocalWorldAligned,
}

/// Fills `data.jacobian` with the Jacobian of `frame` and returns it.
pub fn frame_jacobian<'a>(model: &Model, data: &'a mut Data, frame: FrameId, reference: ReferenceFrame) -> &'a crate::math::Mat6x {
    let f = model.frame(frame);
    let world_from_frame = data.world_from_body[f.body.0] * f.body_from_frame;
    let p = world_from_frame.translation;
    data.jacobian.fill(0.0);
    let mut b = Some(f.body);
    while let Some(id) = b {
        let body = model.body(id);
        if let (Some(d), Some(ax)) = (body.dof, body.joint.kind.axis()) {
            let x = &data.world_from_body[id.0];
            let w = x.rotation * ax;
            let (w, lin): (Vec3, Vec3) = match (&body.joint.kind, reference) {
                (JointKind::Prismatic { .. }, _) => (Vec3::zeros(), w),
                (_, ReferenceFrame::World) => (w, x.translation.cross(&w)),
                _ => (w, w.cross(&(p - x.translation))),
            };
            let (w, lin) = match reference {
                ReferenceFrame::Local => (world_from_frame.rotation.tr_mul(&w), world_from_frame.rotation.tr_mul(&lin)),
                _ => (w, lin),
            };
            let mut col = data.jacobian.column_mut(d);
            col.fixed_rows_mut::<3>(0).copy_from(&w);
            col.fixed_rows_mut::<3>(3).copy_from(&lin);
        }
        b = body.parent;
    }
    &data.jacobian
}
