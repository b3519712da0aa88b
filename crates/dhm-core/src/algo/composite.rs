//! Composite rigid-body inertias: the inertia of each body's subtree in the body's frame (CRBA's
//! backward pass without the mass matrix), in full or updated for the DOFs that changed (the
//! human's torso feed-forward).

use super::check_q;
use crate::error::DimError;
use crate::math::DVec;
use crate::model::{joint_transform, Data, JointRotation, Model};
use crate::spatial::{OriginInertia, SpatialTransform};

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
            data.crb_rotation[i].add_inertia(&ic, &data.parent_from_body[i], &mut data.crb_inertia[p.0]);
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
        let moved = match b.dof {
            Some(d) if q[d] != q_prev[d] => {
                data.parent_from_body[i] = joint_transform(&b.joint.parent_from_joint, b.rotation == JointRotation::General, &b.joint.kind, q[d]);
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
                data.crb_rotation[i].add_inertia(&ic, &data.parent_from_body[i], &mut data.crb_inertia[p.0]);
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

/// The first pass of CRBA and [`composite_inertias`]: each body's `parent_from_body` at `q`,
/// the form of its rotation (`planar: false` takes the general 3×3 path for every joint) and its
/// own inertia as the start of its composite.
pub(super) fn init_bodies(model: &Model, data: &mut Data, q: &DVec, planar: bool) {
    for (i, b) in model.bodies().iter().enumerate() {
        data.parent_from_body[i] = match b.dof {
            Some(d) => joint_transform(&b.joint.parent_from_joint, b.rotation == JointRotation::General, &b.joint.kind, q[d]),
            None => b.joint.parent_from_joint,
        };
        data.crb_rotation[i] = if planar { b.rotation } else { JointRotation::General };
        data.crb_inertia[i] = OriginInertia::from_inertia(&b.inertia);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::math::{Real, Vec3};
    use crate::model::{BaseMotion, BodyId};
    use crate::spatial::{rotation_about, Inertia};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn composites_are_the_subtrees_inertias_in_the_body_frame() {
        // Reference: Σ over the subtree of the body inertias moved by `Inertia::transformed` and
        // added with `Inertia`'s `+`, poses from forward kinematics.
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for model in [crate::HumanModel::builtin_male().unwrap().model, crate::samples::random_tree(15, 5), crate::samples::random_mixed_tree(15, 5)] {
            let mut data = model.make_data();
            let q = DVec::from_fn(model.nv(), |_, _| rng.random_range(-3.0..3.0));
            crate::algo::crba(&model, &mut data, &q).unwrap();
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
    fn the_incremental_composites_are_the_full_ones_bit_for_bit() {
        // A sequence of postures, each changing a random subset of the DOFs (one, a few, all,
        // none), from a random base pose: the update equals a full pass at every posture.
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for model in [crate::HumanModel::builtin_male().unwrap().model, crate::samples::random_tree(15, 7), crate::samples::random_mixed_tree(15, 7)] {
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
