//! Composite rigid-body algorithm: the joint-space mass matrix `M(q)` (RBDA Table 6.2).
//!
//! Backward pass (leaves to root), as Pinocchio's `crba` in its local convention: body i's
//! composite inertia `I^cᵢ = Iᵢ + Σ x I^c_child` is complete when i is reached; its column
//! `Fᵢ = I^cᵢ sᵢ`; row i of M is `M_ij = sᵢᵀ F_j` for every DOF j of i's subtree (those columns
//! are in i's frame by then); then `I^cᵢ` moves to the parent's frame, `x I^cᵢ xᵀ`, and so do the
//! subtree's columns, `x* F_j`, if an ancestor has a DOF. Each (ancestor, descendant) pair is
//! computed once and written to both triangles.
//!
//! The composite inertias are kept about the body origin in the ten numbers that add
//! (`OriginInertia`, as in [`super::composite`]). A joint whose
//! placement has no rotation and whose axis is a coordinate axis (every joint of the built-in
//! human) rotates in one coordinate plane: its transforms touch that plane only, and give the
//! same numbers as the general 3×3 products (whose other terms are exact zeros).
//!
//! | symbol | meaning |
//! | --- | --- |
//! | `ic` | composite inertia about the body origin, body frame |
//! | `f` | `F_j = I^c_j s_j` of DOF j, in the frame of the body being processed |
//! | `s` | the joint's motion subspace (`[axis; 0]` revolute, `[0; axis]` prismatic) |
//! | `x` | `parent_from_body` `(R, t)` |

use super::check_q;
use super::composite::init_bodies;
use crate::error::DimError;
use crate::math::{DMat, DVec};
use crate::model::{BodyId, Data, JointKind, Model};

impl Model {
    /// Whether forward dynamics is defined: every DOF moves inertia, i.e. its mass-matrix diagonal
    /// at the neutral pose is positive (above 1e-12 of the largest). A joint whose subtree has no
    /// mass or rotational inertia about its axis (a URDF link without `<inertial>`, a point mass
    /// on the axis) gives ABA a zero pivot: [`aba`](super::aba()) would return non-finite
    /// accelerations. Kinematics (FK, Jacobians, IK) needs no inertia. Built-in human models pass.
    pub fn check_dynamics(&self) -> Result<(), crate::error::ModelError> {
        let mut data = Data::new(self);
        let invalid = |what: String, why: String| crate::error::ModelError::Invalid { what, why };
        let m = crba(self, &mut data, &self.neutral()).map_err(|e| invalid("the mass matrix".into(), e.to_string()))?;
        let largest = m.diagonal().iter().fold(0.0f64, |a, d| a.max(d.abs()));
        match m.diagonal().iter().position(|d| d.is_nan() || *d <= 1e-12 * largest) {
            Some(k) => {
                let (joint, d) = (self.dof_joint(k), m[(k, k)]);
                let unit = if matches!(joint.kind, JointKind::Prismatic { .. }) { "kg" } else { "kg m²" };
                Err(invalid(
                    format!("joint DOF '{}'", joint.name),
                    format!("moves no inertia (mass-matrix diagonal {d:e} {unit} at the neutral pose), so forward dynamics divides by zero"),
                ))
            }
            None => Ok(()),
        }
    }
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
        let carry = match b.dof {
            Some(d) => {
                let kind = &b.joint.kind;
                data.crb_force[d] = kind.inertia_times_subspace(&ic);
                for (j, f) in dofs.clone().zip(&data.crb_force[dofs.clone()]) {
                    let mij = kind.project(f);
                    mm[d * n + j] = mij;
                    mm[j * n + d] = mij;
                }
                model.dof_parent(d).is_some()
            }
            None => true,
        };
        if let Some(p) = b.parent {
            let x = &data.parent_from_body[i];
            let cols = if carry { dofs } else { dofs.start..dofs.start };
            let form = data.crb_rotation[i];
            form.add_inertia(&ic, x, &mut data.crb_inertia[p.0]);
            form.act_forces(x, &mut data.crb_force[cols]);
        }
    }
    for (c, ic) in data.composite.iter_mut().zip(&data.crb_inertia) {
        *c = ic.to_inertia();
    }
    // Entries between DOFs on different branches are never written: they stay zero from
    // `Data::new`.
    Ok(&data.mass_matrix)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::model::JointRotation;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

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
}
