//! Articulated-body algorithm: forward dynamics `q̈ = FD(q, q̇, τ, base, fext)` in O(n)
//! (RBDA Table 7.1).
//!
//! Pass 1: twists `vᵢ`, velocity products `cᵢ = vᵢ × s q̇`, `IAᵢ = Iᵢ`,
//! `pAᵢ = vᵢ ×* Iᵢ vᵢ − fextᵢ`. Pass 2 (leaves to root): `U = IA s`, `D = sᵀU`,
//! `u = τ − sᵀpA`, `Ia = IA − U Uᵀ/D`, `pa = pA + Ia c + U u/D`, accumulated into the parent.
//! Fixed joints pass `IA` and `pA + IA c` on whole. Pass 3: `a = x⁻¹ a_λ + c`,
//! `q̈ = (u − Uᵀa)/D`, `a += s q̈`. Output: `data.ddq` [rad/s² or m/s²].
//!
//! `Ia` moves to the parent in 3×3 blocks (`spatial::articulated`: the symmetric rank-1 update,
//! then cross products for the translation, none for a zero one). For a revolute joint about a
//! coordinate axis `±e_K` (every joint of the built-in human), U is ±column K of IA and D its diagonal
//! entry; if its placement has no rotation either, `parent_from_body` rotates in one coordinate
//! plane, and its transforms of `Ia`, `pa` and `a` touch that plane only (the products of the
//! general forms without their exact zeros).

use super::{check_fext, check_q, check_v, parent_entry};
use crate::error::DimError;
use crate::math::{DVec, Mat6, Real, Vec6};
use crate::model::{coordinate_axis, BaseMotion, Data, JointKind, Model};
use crate::spatial::{ArticulatedBlocks, Force, Motion};

/// Joint accelerations under torques `tau` at `(q, v)`, given the base motion and external
/// wrenches (`fext[i]` on body i, body frame, about its origin). Needs a model whose every DOF
/// moves inertia ([`Model::check_dynamics`]); otherwise the accelerations are not finite.
pub fn aba<'a>(model: &Model, data: &'a mut Data, base: &BaseMotion, q: &DVec, v: &DVec, tau: &DVec, fext: Option<&[Force]>) -> Result<&'a DVec, DimError> {
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_v(model, "tau", tau)?;
    check_fext(model, fext)?;
    let mut last = Motion::zero();
    for (i, b) in model.bodies().iter().enumerate() {
        let x = super::kinematics::pose_body(data, base, i, b, q);
        let vp = parent_entry(&data.v, b.parent, i.wrapping_sub(1), &last, &base.velocity);
        let mut vi = x.inv_act_motion(&vp);
        if let Some(d) = b.dof {
            b.joint.kind.add_motion(&mut vi, v[d]);
        }
        data.v[i] = vi;
        last = vi;
    }
    aba_passes(model, data, base, v, tau, fext);
    Ok(&data.ddq)
}

/// [`aba`] on the poses and twists that forward kinematics left in `data`
/// ([`forward_kinematics_vel`](super::forward_kinematics_vel) or
/// [`forward_kinematics_acc`](super::forward_kinematics_acc) at the same q, v and base motion):
/// the same result without recomputing them. For a caller that needs the kinematics anyway
/// (the human's derivative reads the limb base motions from them before the dynamics).
pub(crate) fn aba_after_kinematics<'a>(
    model: &Model,
    data: &'a mut Data,
    base: &BaseMotion,
    v: &DVec,
    tau: &DVec,
    fext: Option<&[Force]>,
) -> Result<&'a DVec, DimError> {
    check_v(model, "v", v)?;
    check_v(model, "tau", tau)?;
    check_fext(model, fext)?;
    aba_passes(model, data, base, v, tau, fext);
    Ok(&data.ddq)
}

/// The three passes of ABA from the poses `data.parent_from_body` and twists `data.v`.
///
/// Passes 2 and 3 take the bodies in the tree's level order ([`Model::level_order`]): a body
/// waits on its children's results (pass 2) or its parent's (pass 3), and in the depth-first
/// order of the bodies a chain's bodies follow each other, so each waits on the one before it; in
/// level order the bodies of the limbs' chains alternate and their operations overlap. The
/// same operations on the same numbers: the same results bit for bit (a parent sums its
/// children's contributions in decreasing index order either way).
fn aba_passes(model: &Model, data: &mut Data, base: &BaseMotion, v: &DVec, tau: &DVec, fext: Option<&[Force]>) {
    let bodies = model.bodies();
    // Slices: a DVec's index costs several times a slice's.
    let (v, tau) = (v.as_slice(), tau.as_slice());
    for (i, b) in bodies.iter().enumerate() {
        let vi = data.v[i];
        data.c[i] = match b.dof {
            Some(d) => b.joint.kind.velocity_product(&vi, v[d]),
            None => Motion::zero(),
        };
        // A massless body (the intermediate bodies of a multi-axis joint) starts from zero: the
        // products with its zero inertia left out (only the sign of an exact zero may differ).
        let mut pa = if b.massless {
            data.ia[i] = Mat6::zeros();
            Force::zero()
        } else {
            data.ia[i] = b.inertia.to_matrix();
            vi.cross_force(&b.inertia.mul_motion(&vi))
        };
        if let Some(fe) = fext {
            pa -= fe[i];
        }
        data.pa[i] = pa;
    }
    let order = model.level_order();
    for &i in order.iter().rev() {
        let b = &bodies[i];
        let ia = &data.ia[i];
        let ci = data.c[i].to_vec6();
        let (ia_pass, pa_pass) = match b.dof {
            Some(d) => {
                let (u_vec, dd, uu) = joint_projections(ia, &data.pa[i], &b.joint.kind, tau[d]);
                data.u_vec[i] = u_vec;
                let d_inv = 1.0 / dd;
                data.d[i] = dd;
                data.d_inv[i] = d_inv;
                data.u[i] = uu;
                if b.parent.is_none() {
                    continue;
                }
                // Ia = IA − U Uᵀ/D, pa = pA + Ia c + U u/D = pA + IA c + U (u − Uᵀc)/D.
                let ia_a = ArticulatedBlocks::rank_one_update(ia, &u_vec, &(u_vec * d_inv));
                let pa = data.pa[i].to_vec6() + ia * ci + u_vec * ((uu - u_vec.dot(&ci)) * d_inv);
                (ia_a, pa)
            }
            None => {
                if b.parent.is_none() {
                    continue;
                }
                (ArticulatedBlocks::from_matrix(ia), data.pa[i].to_vec6() + ia * ci)
            }
        };
        if let Some(p) = b.parent {
            let x = &data.parent_from_body[i];
            let pa_pass = Force::from_vec6(&pa_pass);
            b.rotation.add_articulated(&ia_pass, &pa_pass, x, &mut data.ia[p.0], &mut data.pa[p.0]);
        }
    }
    let (mut prev, mut last) = (usize::MAX, Motion::zero());
    for &i in order {
        let b = &bodies[i];
        let ap = parent_entry(&data.a, b.parent, prev, &last, &base.acceleration);
        let mut ai = b.rotation.inv_act_motion(&data.parent_from_body[i], &ap) + data.c[i];
        if let Some(d) = b.dof {
            let qdd = (data.u[i] - data.u_vec[i].dot(&ai.to_vec6())) * data.d_inv[i];
            data.ddq.as_mut_slice()[d] = qdd;
            b.joint.kind.add_motion(&mut ai, qdd);
        }
        data.a[i] = ai;
        (prev, last) = (i, ai);
    }
}

/// Updates the result of the last [`aba`] on `data` for a change `dtau` of its joint torques,
/// everything else of that call held: `data.ddq += M⁻¹ dtau` (M at that call's q), and the
/// roots' accelerations and bias forces with it, so that [`base_wrench`] gives the support under
/// the new torques (the other bodies' `a`, `pa` and `u` stay the last ABA's: nothing reads them,
/// and a further change needs only the factors). ABA is linear in τ: with the factors it left
/// (`U`, `D`, the transforms), the change costs passes 2 and 3 on six-vectors only, a fraction
/// of a whole ABA. `dtau` has length nv (not checked: a crate-internal caller passes its own
/// model's torques).
pub(crate) fn aba_torque_change(model: &Model, data: &mut Data, dtau: &DVec) {
    let bodies = model.bodies();
    let dtau = dtau.as_slice();
    for f in data.dpa.iter_mut() {
        *f = Force::zero();
    }
    // Both passes in the tree's level order, as ABA's passes 2 and 3 (`aba_passes`).
    let order = model.level_order();
    for &i in order.iter().rev() {
        let b = &bodies[i];
        let dpa_i = data.dpa[i];
        let mut dpa = dpa_i.to_vec6();
        if let Some(d) = b.dof {
            let du = dtau[d] - b.joint.kind.project(&dpa_i);
            data.du[i] = du;
            dpa += data.u_vec[i] * (du * data.d_inv[i]);
        }
        if let Some(p) = b.parent {
            data.dpa[p.0] += b.rotation.act_force(&data.parent_from_body[i], &Force::from_vec6(&dpa));
        }
    }
    for &i in order {
        let b = &bodies[i];
        // The base's motion does not change with the torques: a root's change starts from zero.
        let mut da = match b.parent {
            Some(p) => b.rotation.inv_act_motion(&data.parent_from_body[i], &data.da[p.0]),
            None => Motion::zero(),
        };
        if let Some(d) = b.dof {
            let dqdd = (data.du[i] - data.u_vec[i].dot(&da.to_vec6())) * data.d_inv[i];
            data.ddq.as_mut_slice()[d] += dqdd;
            b.joint.kind.add_motion(&mut da, dqdd);
        }
        data.da[i] = da;
        if b.parent.is_none() {
            data.a[i] += da;
            data.pa[i] += data.dpa[i];
        }
    }
}

/// `U = IA s`, `D = sᵀ U` and `u = τ − sᵀ pA`: for `s = [a; 0]` (revolute) the angular columns
/// of IA times a; for `a = ±e_K`, ±column K of IA, its diagonal entry and `τ ∓ pA.angular[K]` (the
/// same numbers without the products with zeros, the sign exact); for `s = [0; a]` (prismatic)
/// the linear columns times a.
#[inline]
fn joint_projections(ia: &Mat6, pa: &Force, kind: &JointKind, tau: Real) -> (Vec6, Real, Real) {
    match kind {
        JointKind::Revolute { axis: a } => match coordinate_axis(a) {
            Some(k) => {
                let sign = a[k];
                (ia.column(k) * sign, ia[(k, k)], tau - sign * pa.angular[k])
            }
            None => {
                let u_vec: Vec6 = ia.fixed_columns::<3>(0) * a;
                (u_vec, a.dot(&u_vec.fixed_rows::<3>(0)), tau - a.dot(&pa.angular))
            }
        },
        JointKind::Prismatic { axis: a } => {
            let u_vec: Vec6 = ia.fixed_columns::<3>(3) * a;
            (u_vec, a.dot(&u_vec.fixed_rows::<3>(3)), tau - a.dot(&pa.linear))
        }
        JointKind::Fixed => (Vec6::zeros(), 0.0, tau),
    }
}

/// The wrench the base exerts on the tree, base frame, about the base origin [N·m, N], from the
/// quantities of the last [`aba`] call on `data`: for each root body i (parent: the base), the
/// force its joint transmits, `fᵢ = IAᵢ aᵢ + pAᵢ` (RBDA §7.3), moved to the base. With gravity
/// folded into the base acceleration it is the whole support: the body's weight, its inertial
/// load and the external wrenches it passes on. The body exerts the opposite on the base.
pub fn base_wrench(model: &Model, data: &Data) -> Force {
    let mut w = Force::zero();
    for (i, b) in model.bodies().iter().enumerate() {
        if b.parent.is_none() {
            let f = Force::from_vec6(&(data.ia[i] * data.a[i].to_vec6() + data.pa[i].to_vec6()));
            w += data.parent_from_body[i].act_force(&f);
        }
    }
    w
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::samples;
    use crate::spatial::SpatialTransform;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_torque_change_after_aba_is_the_aba_of_the_changed_torques() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut r = |n: usize, s: Real| DVec::from_fn(n, |_, _| rng.random_range(-s..s));
        let models = [samples::random_tree(12, 3), samples::random_mixed_tree(12, 3), samples::arm7(), crate::HumanModel::builtin_male().unwrap().model];
        for model in &models {
            let n = model.nv();
            let (mut d1, mut d2) = (model.make_data(), model.make_data());
            for _ in 0..4 {
                let (q, v, tau1, tau2) = (r(n, 2.0), r(n, 2.0), r(n, 20.0), r(n, 20.0));
                let w = r(12, 3.0);
                let base = BaseMotion {
                    world_from_base: SpatialTransform::identity(),
                    velocity: Motion::from_vec6(&w.fixed_rows::<6>(0).into_owned()),
                    acceleration: Motion::from_vec6(&w.fixed_rows::<6>(6).into_owned()),
                };
                let fext: Vec<Force> = (0..model.num_bodies()).map(|_| Force::from_vec6(&Vec6::from_iterator(r(6, 5.0).iter().copied()))).collect();
                aba(model, &mut d1, &base, &q, &v, &tau1, Some(&fext)).unwrap();
                aba_torque_change(model, &mut d1, &(&tau2 - &tau1));
                let direct = aba(model, &mut d2, &base, &q, &v, &tau2, Some(&fext)).unwrap().clone();
                let err = (&d1.ddq - &direct).amax();
                assert!(err < 1e-9 * (1.0 + direct.amax()), "{}: q̈ after the torque change off ABA's by {err:e}", model.name);
                let (w1, w2) = (base_wrench(model, &d1).to_vec6(), base_wrench(model, &d2).to_vec6());
                assert!((w1 - w2).amax() < 1e-9 * (1.0 + w2.amax()), "{}: base wrench {w1} vs {w2}", model.name);
                // The change is not zero: without it, q̈ stays τ1's.
                assert!((&tau2 - &tau1).amax() > 1.0 && (&direct - &aba(model, &mut d2, &base, &q, &v, &tau1, Some(&fext)).unwrap().clone()).amax() > 1e-3);
            }
        }
    }
}
