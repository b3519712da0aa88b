//! The immutable kinematic tree ([`Model`]), its builder, and the moving base.
//!
//! Topology (as in Pinocchio): every body has exactly one joint to its parent (or to the base,
//! for a root body), so body `i` and joint `i` share the index [`BodyId`]. Revolute and prismatic
//! joints carry one degree of freedom each; fixed joints none. Bodies are stored parents-first.
//!
//! Frames: joint `i` sits at `parent_from_joint` in its parent's body frame; body `i`'s frame is
//! the joint frame rotated by `q` about the joint axis, `parent_from_body(q) = parent_from_joint ·
//! Rot(axis, q)`, or moved by `q` along it, `parent_from_joint · Trans(axis q)` (see
//! [`JointKind`]). A root body's "parent" is the base frame (see [`BaseMotion`]).

mod base;
mod data;
mod joint;
mod state;
mod subtree;

pub use base::BaseMotion;
pub use data::Data;
pub(crate) use joint::{coordinate_axis, joint_transform, JointRotation};
pub use joint::{Joint, JointKind, JointLimits};
pub use state::State;
pub use subtree::SubModel;

use crate::error::{ModelError, NonFiniteError, StateError};
use crate::math::{Mat3, Real};
use crate::spatial::{Inertia, SpatialTransform};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// Index of a body (and of its parent joint).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct BodyId(pub usize);
/// Index of an operational frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct FrameId(pub usize);

/// A rigid body with its parent joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Unique body name.
    pub name: String,
    /// Parent body, or `None` for a body attached to the base.
    pub parent: Option<BodyId>,
    /// The joint to the parent.
    pub joint: Joint,
    /// Inertia in the body frame.
    pub inertia: Inertia,
    /// Index of the joint's DOF in q and v, if revolute or prismatic.
    pub dof: Option<usize>,
    /// The form of `parent_from_body`'s rotation at every finite q, set by the build: about the
    /// coordinate axis K for a revolute joint about `±e_K` whose placement has no rotation (then
    /// `parent_from_body`'s rotation is `Rot(±e_K, q)` itself), general otherwise. A deserialised
    /// body takes the general form, right for any rotation.
    #[serde(skip)]
    pub(crate) rotation: JointRotation,
    /// No mass and no rotational inertia (the intermediate bodies of a multi-axis joint), set by
    /// the build; false for a deserialised body (its zero products are then formed).
    #[serde(skip)]
    pub(crate) massless: bool,
}

/// What a frame stands for. A URDF import makes a [`FrameKind::Link`] frame of every link and a
/// [`FrameKind::Joint`] frame of every joint (Pinocchio's BODY and JOINT / FIXED_JOINT frames);
/// names are unique within a kind, so a link and a joint may share one (see [`Model::frame_id`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FrameKind {
    /// A point of interest the model's author named (a grip, a joint centre, `<dhm:frame>`).
    #[default]
    Operational,
    /// A URDF link's frame: the link's body frame itself.
    Link,
    /// A URDF joint's frame: its child link's body frame, which URDF puts on the joint frame.
    Joint,
}

impl FrameKind {
    /// "operational", "link" or "joint".
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Operational => "operational",
            Self::Link => "link",
            Self::Joint => "joint",
        }
    }
}

/// A frame fixed to a body (a grip point, a joint centre, a URDF link or joint, …).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Frame name, unique among the frames of its kind.
    pub name: String,
    /// The body it is fixed to.
    pub body: BodyId,
    /// Its placement in the body frame.
    pub body_from_frame: SpatialTransform,
    /// What it stands for.
    #[serde(default)]
    pub kind: FrameKind,
}

/// An immutable kinematic tree with inertias, limits and named frames.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Model {
    /// Model name.
    pub name: String,
    bodies: Vec<Body>,
    frames: Vec<Frame>,
    /// Body owning each DOF (length nv).
    dof_body: Vec<BodyId>,
    /// Children of each body.
    children: Vec<Vec<BodyId>>,
    /// For each body, the first DOF index of its subtree and one past the last (DOFs of a
    /// subtree are contiguous because bodies are stored depth-first).
    subtree_dofs: Vec<(usize, usize)>,
    /// For each DOF, the nearest ancestor DOF (`usize::MAX` for none): the sparsity of M.
    dof_parent: Vec<usize>,
    /// The bodies by depth in the tree, then by index (parents first).
    level_order: Vec<usize>,
    body_names: HashMap<String, usize>,
    joint_names: HashMap<String, usize>,
    /// The frames of each name, in frame order (at most one per kind).
    frame_names: HashMap<String, Vec<usize>>,
}

impl Model {
    /// Number of bodies.
    pub fn num_bodies(&self) -> usize {
        self.bodies.len()
    }
    /// Number of degrees of freedom (nq = nv; all joints are revolute, prismatic or fixed).
    pub fn nv(&self) -> usize {
        self.dof_body.len()
    }
    /// Configuration size (= nv).
    pub fn nq(&self) -> usize {
        self.dof_body.len()
    }
    /// All bodies, parents first.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    /// The bodies' indices by depth in the tree, then by index: parents first, as in
    /// [`Self::bodies`], but the bodies of one depth (of the limbs' chains, side by side) next to
    /// each other, so that a recursive pass in this order works on several chains at once
    /// instead of waiting on each body's parent (ABA's passes 2 and 3).
    pub fn level_order(&self) -> &[usize] {
        &self.level_order
    }
    /// One body.
    pub fn body(&self, id: BodyId) -> &Body {
        &self.bodies[id.0]
    }
    /// All operational frames.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }
    /// One frame.
    pub fn frame(&self, id: FrameId) -> &Frame {
        &self.frames[id.0]
    }
    /// Children of a body.
    pub fn children(&self, id: BodyId) -> &[BodyId] {
        &self.children[id.0]
    }
    /// The body that owns DOF `i`.
    pub fn dof_body(&self, i: usize) -> BodyId {
        self.dof_body[i]
    }
    /// The nearest ancestor DOF of DOF `i`, if any.
    pub fn dof_parent(&self, i: usize) -> Option<usize> {
        let p = self.dof_parent[i];
        (p != usize::MAX).then_some(p)
    }
    /// DOF range `[start, end)` of the subtree rooted at `id` (contiguous).
    pub fn subtree_dofs(&self, id: BodyId) -> std::ops::Range<usize> {
        let (a, b) = self.subtree_dofs[id.0];
        a..b
    }
    /// The joint of DOF `i`.
    pub fn dof_joint(&self, i: usize) -> &Joint {
        &self.bodies[self.dof_body[i].0].joint
    }
    /// Names of the DOFs (their joints' names), in q order.
    pub fn dof_names(&self) -> impl Iterator<Item = &str> {
        self.dof_body.iter().map(|b| self.bodies[b.0].joint.name.as_str())
    }
    /// Position and torque limits of DOF `i`.
    pub fn dof_limits(&self, i: usize) -> &JointLimits {
        &self.dof_joint(i).limits
    }
    /// Total mass \[kg\].
    pub fn total_mass(&self) -> Real {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }
    /// Looks up a body by name.
    pub fn body_id(&self, name: &str) -> Result<BodyId, ModelError> {
        self.body_names.get(name).map(|&i| BodyId(i)).ok_or_else(|| ModelError::UnknownName { kind: "body", name: name.into() })
    }
    /// Looks up a DOF index by its joint's name (fixed joints have none).
    pub fn dof_index(&self, joint_name: &str) -> Result<usize, ModelError> {
        let b = self.joint_names.get(joint_name).ok_or_else(|| ModelError::UnknownName { kind: "joint", name: joint_name.into() })?;
        self.bodies[*b].dof.ok_or_else(|| ModelError::Invalid { what: format!("joint '{joint_name}'"), why: "is fixed and has no DOF".into() })
    }
    /// Looks up the body of a joint by the joint's name.
    pub fn joint_body(&self, joint_name: &str) -> Result<BodyId, ModelError> {
        self.joint_names.get(joint_name).map(|&i| BodyId(i)).ok_or_else(|| ModelError::UnknownName { kind: "joint", name: joint_name.into() })
    }
    /// Looks up a frame by name. Where an operational frame shares its name with a link or joint
    /// frame, the name means the operational frame (the one the model's author named, as in the
    /// model before a URDF round trip added link frames); a link and a joint of one name, and no
    /// operational frame, are ambiguous: an error naming both; [`Self::frame_id_of`] picks one.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, ModelError> {
        let unknown = || ModelError::UnknownName { kind: "frame", name: name.into() };
        let ids = self.frame_names.get(name).ok_or_else(unknown)?;
        match ids.as_slice() {
            [] => Err(unknown()),
            [i] => Ok(FrameId(*i)),
            _ => match ids.iter().find(|&&i| self.frames[i].kind == FrameKind::Operational) {
                Some(&i) => Ok(FrameId(i)),
                None => {
                    let kinds: Vec<&str> = ids.iter().map(|&i| self.frames[i].kind.as_str()).collect();
                    Err(ModelError::Invalid {
                        what: format!("frame '{name}'"),
                        why: format!("names a {} frame; look it up with its kind", kinds.join(" and a ")),
                    })
                }
            },
        }
    }
    /// Looks up the frame of a kind by name (a URDF link's or joint's frame where both share a name).
    pub fn frame_id_of(&self, name: &str, kind: FrameKind) -> Result<FrameId, ModelError> {
        let found = self.frame_names.get(name).and_then(|ids| ids.iter().find(|&&i| self.frames[i].kind == kind));
        found.map(|&i| FrameId(i)).ok_or_else(|| ModelError::UnknownName { kind: kind_name(kind), name: name.into() })
    }
    /// Lower and upper position limits as vectors.
    pub fn position_limits(&self) -> (crate::math::DVec, crate::math::DVec) {
        let n = self.nv();
        (
            crate::math::DVec::from_iterator(n, (0..n).map(|i| self.dof_limits(i).q_min)),
            crate::math::DVec::from_iterator(n, (0..n).map(|i| self.dof_limits(i).q_max)),
        )
    }
    /// Lower and upper torque limits as vectors.
    pub fn torque_limits(&self) -> (crate::math::DVec, crate::math::DVec) {
        let n = self.nv();
        (
            crate::math::DVec::from_iterator(n, (0..n).map(|i| self.dof_limits(i).tau_min)),
            crate::math::DVec::from_iterator(n, (0..n).map(|i| self.dof_limits(i).tau_max)),
        )
    }
    /// The neutral configuration: zero, clamped into the position limits.
    pub fn neutral(&self) -> crate::math::DVec {
        let n = self.nv();
        crate::math::DVec::from_iterator(
            n,
            (0..n).map(|i| {
                let l = self.dof_limits(i);
                0.0_f64.clamp(l.q_min, l.q_max)
            }),
        )
    }
    /// Checks a state (q, v) before it enters the algorithms, which check sizes only: lengths,
    /// and that every entry is finite (the error names the quantity, index and joint).
    pub fn check_state(&self, q: &crate::math::DVec, v: &crate::math::DVec) -> Result<(), StateError> {
        crate::error::check_len("q", self.nq(), q.len())?;
        crate::error::check_len("v", self.nv(), v.len())?;
        for (what, x) in [("q", q), ("v", v)] {
            if let Some(index) = x.iter().position(|x| !x.is_finite()) {
                return Err(NonFiniteError::new(what, index).entry(format!("joint '{}'", self.dof_joint(index).name)).into());
            }
        }
        Ok(())
    }
    /// A preallocated workspace for the algorithms.
    pub fn make_data(&self) -> Data {
        Data::new(self)
    }
    /// True if `ancestor` is `body` or one of its ancestors.
    pub fn is_ancestor(&self, ancestor: BodyId, body: BodyId) -> bool {
        let mut b = Some(body);
        while let Some(id) = b {
            if id == ancestor {
                return true;
            }
            b = self.bodies[id.0].parent;
        }
        false
    }
}

/// The name of a frame kind in an error ("frame", "link frame", "joint frame").
fn kind_name(kind: FrameKind) -> &'static str {
    match kind {
        FrameKind::Operational => "frame",
        FrameKind::Link => "link frame",
        FrameKind::Joint => "joint frame",
    }
}

/// Builds a [`Model`] body by body; `build` validates it.
#[derive(Clone, Debug, Default)]
pub struct ModelBuilder {
    name: String,
    bodies: Vec<Body>,
    frames: Vec<Frame>,
}

impl ModelBuilder {
    /// A new, empty model.
    pub fn new(name: impl Into<String>) -> Self {
        Self { name: name.into(), bodies: Vec::new(), frames: Vec::new() }
    }
    /// Adds a body attached to `parent` (or to the base) by `joint`. Returns its id.
    pub fn add_body(&mut self, name: impl Into<String>, parent: Option<BodyId>, joint: Joint, inertia: Inertia) -> Result<BodyId, ModelError> {
        let name = name.into();
        if let Some(p) = parent {
            if p.0 >= self.bodies.len() {
                return Err(ModelError::IndexOutOfRange { kind: "parent body", index: p.0, len: self.bodies.len() });
            }
        }
        self.bodies.push(Body { name, parent, joint, inertia, dof: None, rotation: JointRotation::General, massless: false });
        Ok(BodyId(self.bodies.len() - 1))
    }
    /// Adds an operational frame fixed to `body`.
    pub fn add_frame(&mut self, name: impl Into<String>, body: BodyId, body_from_frame: SpatialTransform) -> Result<FrameId, ModelError> {
        self.add_frame_of_kind(name, FrameKind::Operational, body, body_from_frame)
    }
    /// Adds a frame of `kind` fixed to `body` (names are unique within a kind).
    pub fn add_frame_of_kind(
        &mut self,
        name: impl Into<String>,
        kind: FrameKind,
        body: BodyId,
        body_from_frame: SpatialTransform,
    ) -> Result<FrameId, ModelError> {
        if body.0 >= self.bodies.len() {
            return Err(ModelError::IndexOutOfRange { kind: "body", index: body.0, len: self.bodies.len() });
        }
        self.frames.push(Frame { name: name.into(), body, body_from_frame, kind });
        Ok(FrameId(self.frames.len() - 1))
    }
    /// Looks up a body added so far.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name).map(BodyId)
    }
    /// Validates and freezes the model. Bodies are reordered depth-first (parents first, each
    /// subtree contiguous); frames follow their bodies.
    pub fn build(self) -> Result<Model, ModelError> {
        let n = self.bodies.len();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut roots = Vec::new();
        for (i, b) in self.bodies.iter().enumerate() {
            match b.parent {
                Some(p) => children[p.0].push(i),
                None => roots.push(i),
            }
        }
        // Depth-first order so that every subtree is contiguous.
        let mut order = Vec::with_capacity(n);
        let mut stack: Vec<usize> = roots.iter().rev().copied().collect();
        while let Some(i) = stack.pop() {
            order.push(i);
            stack.extend(children[i].iter().rev());
        }
        let mut new_index = vec![0usize; n];
        for (k, &i) in order.iter().enumerate() {
            new_index[i] = k;
        }
        let mut bodies: Vec<Body> = order.iter().map(|&i| self.bodies[i].clone()).collect();
        for b in &mut bodies {
            b.parent = b.parent.map(|p| BodyId(new_index[p.0]));
        }
        let mut frames = self.frames;
        for f in &mut frames {
            f.body = BodyId(new_index[f.body.0]);
        }

        let mut body_names = HashMap::new();
        let mut joint_names = HashMap::new();
        let mut dof_body = Vec::new();
        for (i, b) in bodies.iter_mut().enumerate() {
            if body_names.insert(b.name.clone(), i).is_some() {
                return Err(ModelError::DuplicateName { kind: "body", name: b.name.clone() });
            }
            if joint_names.insert(b.joint.name.clone(), i).is_some() {
                return Err(ModelError::DuplicateName { kind: "joint", name: b.joint.name.clone() });
            }
            let jn = &b.joint.name;
            b.inertia.check().map_err(|why| ModelError::Invalid { what: format!("body '{}' inertia", b.name), why })?;
            if !b.joint.parent_from_joint.is_finite() {
                return Err(ModelError::Invalid { what: format!("joint '{jn}' placement"), why: "non-finite".into() });
            }
            let r = &b.joint.parent_from_joint.rotation;
            if (r.transpose() * r - crate::math::Mat3::identity()).abs().max() > 1e-6 || r.determinant() < 0.0 {
                return Err(ModelError::Invalid { what: format!("joint '{jn}' placement"), why: "rotation is not orthonormal with det +1".into() });
            }
            if let JointKind::Revolute { axis } | JointKind::Prismatic { axis } = &mut b.joint.kind {
                let norm = axis.norm();
                if !norm.is_finite() || norm < 1e-9 {
                    return Err(ModelError::Invalid { what: format!("joint '{jn}' axis"), why: format!("must be a non-zero finite vector, got {axis:?}") });
                }
                *axis /= norm;
                let l = &b.joint.limits;
                if l.q_min.is_nan() || l.q_max.is_nan() || l.q_min > l.q_max {
                    return Err(ModelError::Invalid {
                        what: format!("joint '{jn}' position limits"),
                        why: format!("need q_min ≤ q_max, got [{}, {}]", l.q_min, l.q_max),
                    });
                }
                if l.tau_min.is_nan() || l.tau_max.is_nan() || l.tau_min > l.tau_max {
                    return Err(ModelError::Invalid {
                        what: format!("joint '{jn}' torque limits"),
                        why: format!("need tau_min ≤ tau_max, got [{}, {}]", l.tau_min, l.tau_max),
                    });
                }
                if l.velocity.is_nan() || l.velocity <= 0.0 {
                    return Err(ModelError::Invalid { what: format!("joint '{jn}' velocity limit"), why: format!("must be positive, got {}", l.velocity) });
                }
                b.dof = Some(dof_body.len());
                dof_body.push(BodyId(i));
            }
            b.rotation = match &b.joint.kind {
                JointKind::Revolute { axis } if b.joint.parent_from_joint.rotation == Mat3::identity() => JointRotation::of_axis(axis),
                _ => JointRotation::General,
            };
            b.massless = b.inertia.is_massless();
        }
        let mut frame_names: HashMap<String, Vec<usize>> = HashMap::new();
        for (i, f) in frames.iter().enumerate() {
            if !f.body_from_frame.is_finite() {
                return Err(ModelError::Invalid { what: format!("frame '{}' placement", f.name), why: "non-finite".into() });
            }
            let same = frame_names.entry(f.name.clone()).or_default();
            if same.iter().any(|&k| frames[k].kind == f.kind) {
                return Err(ModelError::DuplicateName { kind: kind_name(f.kind), name: f.name.clone() });
            }
            same.push(i);
        }
        let mut children_ids = vec![Vec::new(); n];
        for (i, b) in bodies.iter().enumerate() {
            if let Some(p) = b.parent {
                children_ids[p.0].push(BodyId(i));
            }
        }
        // Subtree DOF ranges: in depth-first order the subtree of body i is the body range
        // [i, i + size_i), and DOFs are numbered in body order.
        let mut size = vec![1usize; n];
        for i in (0..n).rev() {
            if let Some(p) = bodies[i].parent {
                size[p.0] += size[i];
            }
        }
        let mut dofs_before = vec![0usize; n + 1];
        for i in 0..n {
            dofs_before[i + 1] = dofs_before[i] + usize::from(bodies[i].dof.is_some());
        }
        let subtree_dofs = (0..n).map(|i| (dofs_before[i], dofs_before[i + size[i]])).collect();
        let dof_parent = dof_body
            .iter()
            .map(|b| {
                let mut p = bodies[b.0].parent;
                while let Some(id) = p {
                    if let Some(d) = bodies[id.0].dof {
                        return d;
                    }
                    p = bodies[id.0].parent;
                }
                usize::MAX
            })
            .collect();
        let mut depth = vec![0usize; bodies.len()];
        for (i, b) in bodies.iter().enumerate() {
            depth[i] = b.parent.map_or(0, |p| depth[p.0] + 1);
        }
        let mut level_order: Vec<usize> = (0..bodies.len()).collect();
        level_order.sort_by_key(|&i| (depth[i], i));
        Ok(Model {
            name: self.name,
            bodies,
            frames,
            dof_body,
            children: children_ids,
            subtree_dofs,
            dof_parent,
            level_order,
            body_names,
            joint_names,
            frame_names,
        })
    }
}
