//! Composite rigid-body algorithm: the joint-space mass matrix `M(q)` (RBDA Table 6.2), and the
//! nonlinear effects `b(q, q̇) = C(q, q̇) q̇ + g(q) − Jᵀ fext` (RNEA with q̈ = 0), so that
//! `M q̈ + b = τ`.
//!
//! Backward pass: composite inertia `I^cᵢ = Iᵢ + Σ x I^c_child`; column i: `F = I^cᵢ sᵢ`,
//! `M_ii = sᵢᵀF`, then `F` is carried to each ancestor j with a DOF: `M_ij = M_ji = sⱼᵀ F`.

use super::{check_fext, check_q, check_v, joint_axis};
use crate::error::DimError;
use crate::math::{DMat, DVec, Vec3};
use crate::model::{BaseMotion, Data, Model};
use crate::spatial::{Force, Motion};

/// Fills `data.mass_matrix` (both triangles) at `q` and returns it. Updates
/// `data.parent_from_body` only (not the world poses).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &DVec) -> Result<&'a DMat, DimError> {
    check_q(model, q)?;
    let bodies = model.bodies();
    for (i, b) in bodies.iter().enumerate() {
        let qi = b.dof.map_or(0.0, |d| q[d]);
        data.parent_from_body[i] = super::kinematics::joint_transform(&b.joint.parent_from_joint, joint_axis(&b.joint.kind), qi);
        data.composite[i] = b.inertia;
    }
    for i in (0..bodies.len()).rev() {
        let b = &bodies[i];
        if let (Some(d), Some(ax)) = (b.dof, joint_axis(&b.joint.kind)) {
            let mut f: Force = data.composite[i].mul_motion(&Motion::new(*ax, Vec3::zeros()));
            data.mass_matrix[(d, d)] = ax.dot(&f.angular);
            let mut j = i;
            while let Some(p) = bodies[j].parent {
                f = data.parent_from_body[j].act_force(&f);
                j = p.0;
                if let (Some(dj), Some(axj)) = (bodies[j].dof, joint_axis(&bodies[j].joint.kind)) {
                    let mij = axj.dot(&f.angular);
                    data.mass_matrix[(d, dj)] = mij;
                    data.mass_matrix[(dj, d)] = mij;
                }
            }
        }
        if let Some(p) = b.parent {
            let ci = data.composite[i].transformed(&data.parent_from_body[i]);
            data.composite[p.0] = data.composite[p.0] + ci;
        }
    }
    // Entries between DOFs on different branches are never written: they stay zero from
    // `Data::new`.
    Ok(&data.mass_matrix)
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
