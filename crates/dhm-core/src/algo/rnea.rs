//! Recursive Newton–Euler algorithm: inverse dynamics `τ = ID(q, q̇, q̈, base, fext)`
//! (RBDA Table 5.1).
//!
//! Forward pass: body twists and accelerations (with the base's, gravity folded in); body
//! forces `fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ − fextᵢ`. Backward pass: `τᵢ = sᵢᵀ fᵢ`,
//! `f_λ += x fᵢ`. Output: `data.tau`, length nv [N·m].
//!
//! The forward pass takes the planar forms of ABA (`algo::aba`): for a joint about a coordinate
//! axis whose placement has no rotation, `x⁻¹` and the joint's terms touch one coordinate plane
//! (the general products without their exact zeros, so the same roundings). A massless body
//! (the intermediate bodies of a multi-axis joint) has `fᵢ = 0` without the products.

use super::crba::{rotation_form, JointRotation};
use super::kinematics::{add_joint_motion_about, pose_body};
use super::{check_fext, check_q, check_v, joint_axis};
use crate::error::DimError;
use crate::math::DVec;
use crate::model::{BaseMotion, Data, Model};
use crate::spatial::Force;

/// Joint torques that produce accelerations `a` at `(q, v)`, given the base motion and external
/// wrenches (`fext[i]` on body i, body frame, about its origin; `None` for none).
pub fn rnea<'a>(model: &Model, data: &'a mut Data, base: &BaseMotion, q: &DVec, v: &DVec, a: &DVec, fext: Option<&[Force]>) -> Result<&'a DVec, DimError> {
    rnea_impl(model, data, base, q, v, Some(a), fext)
}

/// RNEA with `a = 0` when `a` is `None` (nonlinear effects), without allocating a zero vector.
pub(crate) fn rnea_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    base: &BaseMotion,
    q: &DVec,
    v: &DVec,
    a: Option<&DVec>,
    fext: Option<&[Force]>,
) -> Result<&'a DVec, DimError> {
    check_fext(model, fext)?;
    rnea_forward(model, data, base, q, v, a)?;
    Ok(rnea_backward(model, data, fext))
}

/// The forward pass of RNEA: poses, twists, accelerations and the bodies' inertial forces
/// `data.f` without external wrenches. A caller that needs the poses to express the external
/// wrenches (in body frames) reads them from `data` before [`rnea_backward`].
pub(crate) fn rnea_forward(model: &Model, data: &mut Data, base: &BaseMotion, q: &DVec, v: &DVec, a: Option<&DVec>) -> Result<(), DimError> {
    check_q(model, q)?;
    forward_pass(model, data, base, Some(q), v, a)
}

/// [`rnea_forward`] on the poses a previous call left in `data` (at the same q and base pose):
/// twists, accelerations and inertial forces only.
pub(crate) fn rnea_forward_on_poses(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec, a: Option<&DVec>) -> Result<(), DimError> {
    forward_pass(model, data, base, None, v, a)
}

fn forward_pass(model: &Model, data: &mut Data, base: &BaseMotion, q: Option<&DVec>, v: &DVec, a: Option<&DVec>) -> Result<(), DimError> {
    check_v(model, "v", v)?;
    if let Some(a) = a {
        check_v(model, "a", a)?;
    }
    for (i, b) in model.bodies().iter().enumerate() {
        let ax = joint_axis(&b.joint.kind);
        let (x, form) = match q {
            Some(q) => pose_body(data, base, i, b, q),
            None => (data.parent_from_body[i], rotation_form(ax, &data.parent_from_body[i].rotation)),
        };
        let (vp, ap) = match b.parent {
            Some(p) => (data.v[p.0], data.a[p.0]),
            None => (base.velocity, base.acceleration),
        };
        let (mut vi, mut ai) = match form {
            JointRotation::AboutX => (x.inv_act_motion_about::<0>(&vp), x.inv_act_motion_about::<0>(&ap)),
            JointRotation::AboutY => (x.inv_act_motion_about::<1>(&vp), x.inv_act_motion_about::<1>(&ap)),
            JointRotation::AboutZ => (x.inv_act_motion_about::<2>(&vp), x.inv_act_motion_about::<2>(&ap)),
            JointRotation::General => (x.inv_act_motion(&vp), x.inv_act_motion(&ap)),
        };
        if let (Some(d), Some(ax)) = (b.dof, ax) {
            let qdd = a.map(|a| a[d]);
            match form {
                JointRotation::AboutX => add_joint_motion_about::<0>(&mut vi, &mut ai, ax[0], v[d], qdd),
                JointRotation::AboutY => add_joint_motion_about::<1>(&mut vi, &mut ai, ax[1], v[d], qdd),
                JointRotation::AboutZ => add_joint_motion_about::<2>(&mut vi, &mut ai, ax[2], v[d], qdd),
                JointRotation::General => {
                    // s q̇ = [axis q̇; 0]: vᵢ += s q̇ and aᵢ += vᵢ ×ₘ s q̇ without the zero linear
                    // part's products.
                    let w = ax * v[d];
                    vi.angular += w;
                    ai.angular += vi.angular.cross(&w);
                    ai.linear += vi.linear.cross(&w);
                    if let Some(qdd) = qdd {
                        ai.angular += ax * qdd;
                    }
                }
            }
        }
        data.v[i] = vi;
        data.a[i] = ai;
        let inertia = &b.inertia;
        data.f[i] = if inertia.is_massless() { Force::zero() } else { inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi)) };
    }
    Ok(())
}

/// The backward pass of RNEA after [`rnea_forward`]: subtracts the external wrenches (one per
/// body, checked by the caller), then `τᵢ = sᵢᵀ fᵢ`, `f_λ += x fᵢ`.
pub(crate) fn rnea_backward<'a>(model: &Model, data: &'a mut Data, fext: Option<&[Force]>) -> &'a DVec {
    if let Some(fe) = fext {
        for (f, e) in data.f.iter_mut().zip(fe) {
            *f -= *e;
        }
    }
    let bodies = model.bodies();
    for i in (0..bodies.len()).rev() {
        let b = &bodies[i];
        let fi = data.f[i];
        if let (Some(d), Some(ax)) = (b.dof, joint_axis(&b.joint.kind)) {
            data.tau[d] = ax.dot(&fi.angular);
        }
        if let Some(p) = b.parent {
            let fp = data.parent_from_body[i].act_force(&fi);
            data.f[p.0] += fp;
        }
    }
    &data.tau
}
