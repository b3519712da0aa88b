//! Recursive Newton–Euler algorithm: inverse dynamics `τ = ID(q, q̇, q̈, base, fext)`
//! (RBDA Table 5.1), and at q̈ = 0 the nonlinear effects `b = C q̇ + g − Jᵀ fext`.
//!
//! Forward pass: body twists and accelerations (with the base's, gravity folded in); body
//! forces `fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ − fextᵢ`. Backward pass: `τᵢ = sᵢᵀ fᵢ`,
//! `f_λ += x fᵢ`. Output: `data.tau`, length nv [N·m or N].
//!
//! The forward pass takes the planar forms of ABA (`algo::aba`): for a revolute joint about a
//! coordinate axis whose placement has no rotation, `x⁻¹` and the joint's terms touch one coordinate plane
//! (the general products without their exact zeros, so the same roundings). A massless body
//! (the intermediate bodies of a multi-axis joint) has `fᵢ = 0` without the products.

use super::kinematics::pose_body;
use super::{check_fext, check_q, check_v, parent_entry};
use crate::error::DimError;
use crate::math::DVec;
use crate::model::{BaseMotion, Data, Model};
use crate::spatial::{Force, Motion};

/// Joint torques that produce accelerations `a` at `(q, v)`, given the base motion and external
/// wrenches (`fext[i]` on body i, body frame, about its origin; `None` for none).
pub fn rnea<'a>(model: &Model, data: &'a mut Data, base: &BaseMotion, q: &DVec, v: &DVec, a: &DVec, fext: Option<&[Force]>) -> Result<&'a DVec, DimError> {
    rnea_impl(model, data, base, q, v, Some(a), fext)
}

/// Nonlinear effects `b(q, q̇) = C(q, q̇) q̇ + g(q) − Jᵀ fext` (RNEA at q̈ = 0) into `data.nle`,
/// so that `M q̈ + b = τ` always holds (M from [`crba`](super::crba())).
pub fn nonlinear_effects<'a>(model: &Model, data: &'a mut Data, base: &BaseMotion, q: &DVec, v: &DVec, fext: Option<&[Force]>) -> Result<&'a DVec, DimError> {
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_fext(model, fext)?;
    rnea_impl(model, data, base, q, v, None, fext)?;
    data.nle.copy_from(&data.tau);
    Ok(&data.nle)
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
    // Slices: a DVec's index costs several times a slice's.
    let (v, a) = (v.as_slice(), a.map(|a| a.as_slice()));
    let (mut last_v, mut last_a) = (Motion::zero(), Motion::zero());
    for (i, b) in model.bodies().iter().enumerate() {
        let x = match q {
            Some(q) => pose_body(data, base, i, b, q),
            None => data.parent_from_body[i],
        };
        let vp = parent_entry(&data.v, b.parent, i.wrapping_sub(1), &last_v, &base.velocity);
        let ap = parent_entry(&data.a, b.parent, i.wrapping_sub(1), &last_a, &base.acceleration);
        let (mut vi, mut ai) = b.rotation.inv_act_motions(&x, &vp, &ap);
        if let Some(d) = b.dof {
            b.rotation.add_joint_motion(&b.joint.kind, &mut vi, &mut ai, v[d], a.map(|a| a[d]));
        }
        data.v[i] = vi;
        data.a[i] = ai;
        (last_v, last_a) = (vi, ai);
        let inertia = &b.inertia;
        data.f[i] = if b.massless { Force::zero() } else { inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi)) };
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
    // The force a body passes to its parent, when that is the next body of the pass (a chain),
    // stays in a register: through memory, the parent's load would follow the child's stores at
    // once and wait for them to retire. The same sums in the same order.
    let mut carry = None;
    for i in (0..bodies.len()).rev() {
        let b = &bodies[i];
        // Summed in registers and stored whole (a load right after a partial store waits too).
        let fi = match carry.take() {
            Some(f) => data.f[i] + f,
            None => data.f[i],
        };
        data.f[i] = fi;
        if let Some(d) = b.dof {
            data.tau[d] = b.joint.kind.project(&fi);
        }
        if let Some(p) = b.parent {
            let fp = data.parent_from_body[i].act_force(&fi);
            if p.0 + 1 == i {
                carry = Some(fp);
            } else {
                data.f[p.0] += fp;
            }
        }
    }
    &data.tau
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::math::{skew, Mat6, Real, Vec3, Vec6};
    use crate::model::JointKind;
    use crate::spatial::{rotation_about, Motion, SpatialTransform};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rand_vec(rng: &mut ChaCha8Rng, n: usize, s: Real) -> DVec {
        DVec::from_fn(n, |_, _| rng.random_range(-s..s))
    }
    fn rand3(rng: &mut ChaCha8Rng, s: Real) -> Vec3 {
        Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
    }

    /// Featherstone's `crm(v)`: `[[ω]×, 0; [v]×, [ω]×]`.
    fn crm(m: &Vec6) -> Mat6 {
        let (w, v) = (skew(&Vec3::new(m[0], m[1], m[2])), skew(&Vec3::new(m[3], m[4], m[5])));
        let mut x = Mat6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&v);
        x
    }

    /// RNEA in Featherstone's 6×6 matrix form (RBDA Table 5.1), with the joint transforms from
    /// Rodrigues' 3×3 products: the twists, accelerations and torques, sharing no code with the
    /// passes under test but the 6×6 matrices of transforms and inertias.
    fn reference(model: &Model, base: &BaseMotion, [q, v, a]: [&DVec; 3], fext: &[Force]) -> (Vec<Vec6>, Vec<Vec6>, DVec) {
        let bodies = model.bodies();
        let (mut vs, mut as_, mut fs) = (Vec::<Vec6>::new(), Vec::<Vec6>::new(), Vec::<Vec6>::new());
        let mut xs = Vec::new();
        let mut ss = Vec::new();
        for b in bodies {
            let p = &b.joint.parent_from_joint;
            let z = Vec3::zeros();
            // The motion subspace and parent_from_body.
            let (s, qd, qdd, x) = match (&b.joint.kind, b.dof) {
                (JointKind::Revolute { axis }, Some(d)) => (
                    Vec6::new(axis.x, axis.y, axis.z, z.x, z.y, z.z),
                    v[d],
                    a[d],
                    SpatialTransform::new(p.rotation * rotation_about(axis, q[d]), p.translation),
                ),
                (JointKind::Prismatic { axis }, Some(d)) => (
                    Vec6::new(z.x, z.y, z.z, axis.x, axis.y, axis.z),
                    v[d],
                    a[d],
                    SpatialTransform::new(p.rotation, p.translation + p.rotation * (axis * q[d])),
                ),
                _ => (Vec6::zeros(), 0.0, 0.0, *p),
            };
            ss.push(s);
            let xup = x.inverse().motion_matrix();
            let (vp, ap) = match b.parent {
                Some(pa) => (vs[pa.0], as_[pa.0]),
                None => (base.velocity.to_vec6(), base.acceleration.to_vec6()),
            };
            let vi = xup * vp + s * qd;
            let ai = xup * ap + s * qdd + crm(&vi) * s * qd;
            let ii = b.inertia.to_matrix();
            fs.push(ii * ai - crm(&vi).transpose() * ii * vi - fext[fs.len()].to_vec6());
            vs.push(vi);
            as_.push(ai);
            xs.push(x);
        }
        let mut tau = DVec::zeros(model.nv());
        for i in (0..bodies.len()).rev() {
            if let Some(d) = bodies[i].dof {
                tau[d] = ss[i].dot(&fs[i]);
            }
            if let Some(p) = bodies[i].parent {
                let fp = xs[i].force_matrix() * fs[i];
                fs[p.0] += fp;
            }
        }
        (vs, as_, tau)
    }

    #[test]
    fn rnea_and_the_kinematics_passes_match_the_matrix_form_on_planar_and_general_joints() {
        // The human and the arm take the planar paths (coordinate axes, placements without
        // rotation, massless intermediate bodies); the random trees the general ones, and
        // prismatic joints among them.
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut models: Vec<Model> = (0..3).map(|s| crate::samples::random_tree(4 + 5 * s as usize, s)).collect();
        models.extend((0..3).map(|s| crate::samples::random_mixed_tree(4 + 5 * s as usize, s)));
        models.push(crate::samples::arm7());
        models.push(crate::HumanModel::builtin_male().unwrap().model);
        for model in &models {
            let n = model.nv();
            let (q, v, a) = (rand_vec(&mut rng, n, 1.5), rand_vec(&mut rng, n, 2.0), rand_vec(&mut rng, n, 3.0));
            let base = BaseMotion {
                world_from_base: SpatialTransform::new(rotation_about(&Vec3::new(0.3, -0.5, 0.8).normalize(), 0.7), rand3(&mut rng, 1.0)),
                velocity: Motion::new(rand3(&mut rng, 1.0), rand3(&mut rng, 2.0)),
                acceleration: Motion::new(rand3(&mut rng, 3.0), rand3(&mut rng, 10.0)),
            };
            let fext: Vec<Force> = (0..model.num_bodies()).map(|_| Force::new(rand3(&mut rng, 2.0), rand3(&mut rng, 20.0))).collect();
            let (v_ref, a_ref, tau_ref) = reference(model, &base, [&q, &v, &a], &fext);
            let close = |x: &Vec6, y: &Vec6| (x - y).amax() <= 1e-10 * (1.0 + y.amax());
            let mut data = model.make_data();
            let tau = rnea(model, &mut data, &base, &q, &v, &a, Some(&fext)).unwrap().clone();
            let err = (&tau - &tau_ref).amax();
            assert!(err <= 1e-10 * (1.0 + tau_ref.amax()), "{}: |τ − τ_ref| = {err:e}", model.name);
            // The same torques on the poses the first call left.
            rnea_forward_on_poses(model, &mut data, &base, &v, Some(&a)).unwrap();
            assert_eq!(rnea_backward(model, &mut data, Some(&fext)), &tau, "{}", model.name);
            let mut fk = model.make_data();
            crate::algo::forward_kinematics_acc(model, &mut fk, &base, &q, &v, &a).unwrap();
            let mut fk_vel = model.make_data();
            crate::algo::forward_kinematics_vel(model, &mut fk_vel, &base, &q, &v).unwrap();
            let mut world_from_body = Vec::<SpatialTransform>::new();
            for (i, b) in model.bodies().iter().enumerate() {
                for (what, d) in [("RNEA", &data), ("FK", &fk)] {
                    assert!(close(&d.v[i].to_vec6(), &v_ref[i]), "{} body {i}: {what} twist", model.name);
                    assert!(close(&d.a[i].to_vec6(), &a_ref[i]), "{} body {i}: {what} acceleration", model.name);
                }
                assert!(close(&fk_vel.v[i].to_vec6(), &v_ref[i]), "{} body {i}: FK twist", model.name);
                let parent = b.parent.map_or(base.world_from_base, |p| world_from_body[p.0]);
                let x = &fk.parent_from_body[i];
                let expect = SpatialTransform::new(parent.rotation * x.rotation, parent.rotation * x.translation + parent.translation);
                assert_eq!(fk.world_from_body[i], expect, "{} body {i}: world pose", model.name);
                world_from_body.push(expect);
            }
        }
    }
}
