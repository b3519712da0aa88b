//! A sub-tree of a model as a model of its own, with its root joint frame as a moving base —
//! the controller's inverse-dynamics model of one limb with the shoulder (or hip) as its base.

use super::{BaseMotion, BodyId, Data, Joint, Model, ModelBuilder};
use crate::error::ModelError;
use crate::math::Mat3;
use crate::spatial::{Motion, SpatialTransform};

/// A sub-tree extracted from a full model.
#[derive(Clone, Debug)]
pub struct SubModel {
    /// The sub-tree as a model. Its base frame is the root joint's frame at q = 0.
    pub model: Model,
    /// Body of the full model for each body of the sub-model.
    pub body_map: Vec<BodyId>,
    /// DOF of the full model for each DOF of the sub-model.
    pub dof_map: Vec<usize>,
    /// The full model's body the base frame is fixed to (`None`: the full model's base).
    pub base_parent: Option<BodyId>,
    /// The base frame in that body's frame (the root joint's placement).
    pub parent_from_base: SpatialTransform,
}

impl Model {
    /// The sub-tree rooted at `root` (that body and all its descendants, with their frames).
    pub fn subtree(&self, root: BodyId) -> Result<SubModel, ModelError> {
        if root.0 >= self.num_bodies() {
            return Err(ModelError::IndexOutOfRange { kind: "body", index: root.0, len: self.num_bodies() });
        }
        let mut b = ModelBuilder::new(format!("{}/{}", self.name, self.body(root).name));
        let mut body_map = Vec::new();
        let mut map = vec![None; self.num_bodies()];
        for (i, body) in self.bodies().iter().enumerate() {
            if !self.is_ancestor(root, BodyId(i)) {
                continue;
            }
            let (parent, joint) = if i == root.0 {
                (None, Joint { parent_from_joint: SpatialTransform::identity(), ..body.joint.clone() })
            } else {
                (body.parent.and_then(|p| map[p.0]), body.joint.clone())
            };
            let id = b.add_body(body.name.clone(), parent, joint, body.inertia)?;
            map[i] = Some(id);
            body_map.push(BodyId(i));
        }
        for f in self.frames() {
            if let Some(id) = map[f.body.0] {
                b.add_frame_of_kind(f.name.clone(), f.kind, id, f.body_from_frame)?;
            }
        }
        let model = b.build()?;
        // The builder keeps a depth-first order, which the source order already is, so
        // body_map stays aligned; check rather than assume.
        debug_assert!(model.bodies().iter().zip(&body_map).all(|(s, f)| s.name == self.body(*f).name));
        let dof_map = body_map.iter().filter_map(|f| self.body(*f).dof).collect();
        let r = self.body(root);
        Ok(SubModel { model, body_map, dof_map, base_parent: r.parent, parent_from_base: r.joint.parent_from_joint })
    }
}

impl SubModel {
    /// The base motion of the sub-model seen in a full model whose `data` holds forward
    /// kinematics up to accelerations (see [`crate::algo::forward_kinematics_acc`]).
    pub fn base_motion(&self, full_base: &BaseMotion, full_data: &Data) -> BaseMotion {
        let x = &self.parent_from_base;
        let (world_from_parent, v, a) = match self.base_parent {
            Some(p) => (&full_data.world_from_body[p.0], &full_data.v[p.0], &full_data.a[p.0]),
            None => (&full_base.world_from_base, &full_base.velocity, &full_base.acceleration),
        };
        if x.rotation == Mat3::identity() {
            // A base frame only offset from its parent (a shoulder's or a hip's joint placement):
            // the products without the factors 1 and the exact zeros of the identity.
            let moved = |m: &Motion| Motion { angular: m.angular, linear: m.linear - x.translation.cross(&m.angular) };
            BaseMotion {
                world_from_base: SpatialTransform::new(world_from_parent.rotation, world_from_parent.transform_point(&x.translation)),
                velocity: moved(v),
                acceleration: moved(a),
            }
        } else {
            BaseMotion { world_from_base: world_from_parent * x, velocity: x.inv_act_motion(v), acceleration: x.inv_act_motion(a) }
        }
    }
    /// Copies the sub-model's entries out of a full-model vector (q, v, τ, …).
    pub fn gather(&self, full: &crate::math::DVec, out: &mut crate::math::DVec) {
        for (k, &i) in self.dof_map.iter().enumerate() {
            out[k] = full[i];
        }
    }
    /// Writes a sub-model vector into the matching entries of a full-model vector.
    pub fn scatter(&self, sub: &crate::math::DVec, full: &mut crate::math::DVec) {
        for (k, &i) in self.dof_map.iter().enumerate() {
            full[i] = sub[k];
        }
    }
}
