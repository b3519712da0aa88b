//! URDF export of any [`Model`] and import of URDF trees of revolute, continuous, prismatic and
//! fixed joints, with a frame of every link and joint.
//!
//! # Mapping
//!
//! | URDF | model |
//! | --- | --- |
//! | `<link>` | a [`Body`](crate::Body); `<inertial>` → mass, CoM (`origin xyz`) and the rotational inertia about the CoM, rotated into the link frame by `origin rpy` (`I = R I' Rᵀ`) |
//! | `<joint type="revolute|continuous">` | a revolute joint: `origin` → `parent_from_joint`, `axis` (default `1 0 0`) in the joint frame; continuous = no position limits |
//! | `<joint type="prismatic">` | a prismatic joint: `origin` → `parent_from_joint`, `axis` (default `1 0 0`) in the joint frame, `<limit>` in m and N |
//! | `<joint type="fixed">` | a fixed joint |
//! | `<limit lower upper effort velocity>` | `q_min`, `q_max`, torque limits `[−effort, effort]`, speed limit; a missing attribute is unlimited |
//! | `<dhm:limits q_min q_max tau_min tau_max velocity>` (extension, namespace [`DHM_NS`]) | the exact limits, asymmetric torque limits included; they take precedence over `<limit>` |
//! | `<dhm:frame name link xyz rpy>` (extension, child of `<robot>`) | an operational [`Frame`](crate::Frame) |
//! | the root link | if it has no `<inertial>` (or zero mass) it is the base frame itself; otherwise it becomes a body welded to the base by a fixed joint `base_to_<link>` |
//!
//! # Frames
//!
//! As Pinocchio's URDF parser makes a BODY frame of every link and a JOINT or FIXED_JOINT frame
//! of every joint, import makes a [`FrameKind::Link`] frame named after every link that is a
//! body, at identity in that body, and a [`FrameKind::Joint`] frame named after every joint, at
//! identity in its child link's body (URDF puts a child link's frame on its joint's frame, so the
//! two coincide at every q). The fixed joint `base_to_<link>` of a root link with mass is a joint
//! frame too, so that an export and re-import keeps every frame. A link on a fixed joint is a
//! body of its own here (not merged into its parent as in Pinocchio), so its frame is at its own
//! placement. The one link that is no frame is a massless root link: it is the base, whose pose
//! is [`BaseMotion::world_from_base`](crate::BaseMotion).
//!
//! The `<dhm:frame>` frames come first, in file order, so a model's operational frames keep their
//! indices through a round trip; then per body, in the order of the bodies, its link frame and its
//! joint frame. A name is unique within a kind: a link and a joint may share one, and so may an
//! operational frame and a link (the built-in human's `head`). [`Model::frame_id`] resolves such
//! a name to the operational frame and refuses a link and a joint of one name, naming both;
//! [`Model::frame_id_of`] looks a name up within one kind. Export writes the operational frames
//! only (the others are the links and joints themselves).
//!
//! Rotations: URDF `rpy = (r, p, y)` means `R = Rz(y) · Ry(p) · Rx(r)` (roll about the fixed x
//! axis first), exactly `nalgebra::Rotation3::from_euler_angles(r, p, y)`. URDF has no
//! quaternions; none are written.
//!
//! Export: a massless root link `base` (renamed `base_` … if a body has that name) carries every
//! root body; massless bodies (the intermediate bodies of multi-axis joints) are written
//! without `<inertial>`, which URDF defines as zero mass and inertia. Revolute joints with both
//! position limits finite are `revolute`, the others `continuous`; prismatic joints `prismatic`
//! (with `lower`/`upper` when finite). `<limit effort>` is
//! `max(|tau_min|, tau_max)`, and `<limit velocity>` the speed limit (`0` if unlimited, the
//! URDF habit); the exact, asymmetric limits go in `<dhm:limits>`. Numbers are written with
//! Rust's shortest round-trip formatting, so a round trip is exact up to the rpy conversion
//! (~1e-15).
//!
//! Import reports, in [`UrdfImport::warnings`], everything the model cannot represent instead of
//! dropping it silently: `<visual>`, `<collision>`, `<mimic>`, `<dynamics>` (damping, friction),
//! `<calibration>`, `<safety_controller>`, `<transmission>`, `<gazebo>` and unknown elements,
//! links with more than one parent joint (closed loops: the extra joints are dropped), links
//! not reachable from a root, and several root links (all attached to the base). Joint types
//! other than revolute, continuous, prismatic and fixed (`floating`, `planar`) are an error
//! naming the joint and its line ([`UrdfError::Unsupported`]).

use crate::error::ModelError;
use crate::math::{Mat3, Real, Vec3};
use crate::model::{BodyId, FrameKind, Joint, JointKind, JointLimits, Model, ModelBuilder};
use crate::spatial::{Inertia, SpatialTransform};
use nalgebra as na;
use std::collections::HashMap;
use std::fmt::Write as _;
use thiserror::Error;

/// XML namespace of the `dhm:` extension elements.
pub const DHM_NS: &str = "https://github.com/dhm-rs/dhm/urdf";

/// Errors reading a URDF.
#[derive(Debug, Error)]
pub enum UrdfError {
    /// Not well-formed XML.
    #[error("URDF: malformed XML: {0}")]
    Xml(#[from] roxmltree::Error),
    /// Well-formed XML but not a valid URDF (a missing attribute, a bad number, an undefined link).
    #[error("URDF: {what} (line {line}): {why}")]
    Malformed {
        /// The element, e.g. `joint 'elbow' <origin>`.
        what: String,
        /// 1-based line of the element.
        line: u32,
        /// What is wrong.
        why: String,
    },
    /// A joint type the model cannot represent.
    #[error("URDF: joint '{joint}' (line {line}): type '{joint_type}' is unsupported (only revolute, continuous, prismatic and fixed)")]
    Unsupported {
        /// Joint name.
        joint: String,
        /// Its type.
        joint_type: String,
        /// 1-based line.
        line: u32,
    },
    /// The URDF describes a tree that the model builder rejects (e.g. a zero axis); boxed, as a
    /// model error may hold a URDF error.
    #[error("URDF: {0}")]
    Model(#[source] Box<ModelError>),
    /// Reading the file failed.
    #[error("reading '{path}': {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
}

impl From<ModelError> for UrdfError {
    fn from(e: ModelError) -> Self {
        UrdfError::Model(Box::new(e))
    }
}

/// An imported model and the import report.
#[derive(Clone, Debug)]
pub struct UrdfImport {
    /// The model (its base frame is the URDF root link's frame).
    pub model: Model,
    /// Everything the URDF holds that the model does not represent, one line each.
    pub warnings: Vec<String>,
}

fn num(x: Real) -> String {
    if x == 0.0 {
        "0".into() // also −0
    } else if x.is_finite() {
        format!("{x}")
    } else if x > 0.0 {
        "inf".into()
    } else if x < 0.0 {
        "-inf".into()
    } else {
        "nan".into()
    }
}

fn vec3(v: &Vec3) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// URDF roll-pitch-yaw of a rotation matrix: `R = Rz(y) Ry(p) Rx(r)`.
pub fn rpy_from_matrix(r: &Mat3) -> Vec3 {
    let (roll, pitch, yaw) = na::Rotation3::from_matrix_unchecked(*r).euler_angles();
    Vec3::new(roll, pitch, yaw)
}

/// The rotation matrix of URDF roll-pitch-yaw angles: `R = Rz(y) Ry(p) Rx(r)`.
pub fn matrix_from_rpy(rpy: &Vec3) -> Mat3 {
    na::Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z).into_inner()
}

fn origin(x: &SpatialTransform) -> String {
    format!("<origin xyz=\"{}\" rpy=\"{}\"/>", vec3(&x.translation), vec3(&rpy_from_matrix(&x.rotation)))
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Writes `model` as URDF (see the module doc for the mapping).
pub fn to_urdf(model: &Model) -> String {
    let mut base = String::from("base");
    while model.body_id(&base).is_ok() {
        base.push('_');
    }
    let mut s = String::new();
    let e = xml_escape;
    // Writing to a String cannot fail.
    let _ = writeln!(s, "<?xml version=\"1.0\"?>\n<robot name=\"{}\" xmlns:dhm=\"{DHM_NS}\">", e(&model.name));
    let _ = writeln!(s, "  <!-- Written by dhm-core. Massless links have no <inertial> (zero mass). <dhm:limits> holds the exact, asymmetric limits; <limit effort> = max(|tau_min|, tau_max). -->");
    let _ = writeln!(s, "  <link name=\"{}\"/>", e(&base));
    for b in model.bodies() {
        let _ = writeln!(s, "  <link name=\"{}\">", e(&b.name));
        let i = &b.inertia;
        if i.mass != 0.0 || i.inertia_com.iter().any(|&x| x != 0.0) {
            let m = &i.inertia_com;
            let _ = writeln!(
                s,
                "    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>",
                vec3(&i.com),
                num(i.mass),
                num(m[(0, 0)]),
                num(m[(0, 1)]),
                num(m[(0, 2)]),
                num(m[(1, 1)]),
                num(m[(1, 2)]),
                num(m[(2, 2)])
            );
        }
        let _ = writeln!(s, "  </link>");
    }
    for b in model.bodies() {
        let j = &b.joint;
        let parent = b.parent.map_or(base.as_str(), |p| model.body(p).name.as_str());
        let (ty, axis) = match &j.kind {
            JointKind::Revolute { axis } => (if j.limits.q_min.is_finite() && j.limits.q_max.is_finite() { "revolute" } else { "continuous" }, Some(axis)),
            JointKind::Prismatic { axis } => ("prismatic", Some(axis)),
            JointKind::Fixed => ("fixed", None),
        };
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"{ty}\">", e(&j.name));
        let _ = writeln!(s, "    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    {}", e(parent), e(&b.name), origin(&j.parent_from_joint));
        if let Some(axis) = axis {
            let l = &j.limits;
            let _ = writeln!(s, "    <axis xyz=\"{}\"/>", vec3(axis));
            let effort = l.tau_min.abs().max(l.tau_max);
            let velocity = if l.velocity.is_finite() { l.velocity } else { 0.0 };
            let bounded = ty == "revolute" || (ty == "prismatic" && l.q_min.is_finite() && l.q_max.is_finite());
            let pos = if bounded { format!("lower=\"{}\" upper=\"{}\" ", num(l.q_min), num(l.q_max)) } else { String::new() };
            let _ = writeln!(s, "    <limit {pos}effort=\"{}\" velocity=\"{}\"/>", num(effort), num(velocity));
            let _ = writeln!(
                s,
                "    <dhm:limits q_min=\"{}\" q_max=\"{}\" tau_min=\"{}\" tau_max=\"{}\" velocity=\"{}\"/>",
                num(l.q_min),
                num(l.q_max),
                num(l.tau_min),
                num(l.tau_max),
                num(l.velocity)
            );
        }
        let _ = writeln!(s, "  </joint>");
    }
    for f in model.frames().iter().filter(|f| f.kind == FrameKind::Operational) {
        let x = &f.body_from_frame;
        let _ = writeln!(
            s,
            "  <dhm:frame name=\"{}\" link=\"{}\" xyz=\"{}\" rpy=\"{}\"/>",
            e(&f.name),
            e(&model.body(f.body).name),
            vec3(&x.translation),
            vec3(&rpy_from_matrix(&x.rotation))
        );
    }
    s.push_str("</robot>\n");
    s
}

struct Ctx<'a, 'i> {
    doc: &'a roxmltree::Document<'i>,
}

impl Ctx<'_, '_> {
    fn line(&self, n: roxmltree::Node) -> u32 {
        self.doc.text_pos_at(n.range().start).row
    }
    fn malformed(&self, what: impl Into<String>, n: roxmltree::Node, why: impl Into<String>) -> UrdfError {
        UrdfError::Malformed { what: what.into(), line: self.line(n), why: why.into() }
    }
    fn parse_num(&self, what: &str, n: roxmltree::Node, attr: &str, s: &str) -> Result<Real, UrdfError> {
        let v = match s.trim() {
            "inf" => Real::INFINITY,
            "-inf" => -Real::INFINITY,
            t => t.parse::<Real>().map_err(|_| self.malformed(what, n, format!("attribute '{attr}' = '{s}' is not a number")))?,
        };
        if v.is_nan() {
            return Err(self.malformed(what, n, format!("attribute '{attr}' is NaN")));
        }
        Ok(v)
    }
    fn attr_num(&self, what: &str, n: roxmltree::Node, attr: &str) -> Result<Option<Real>, UrdfError> {
        n.attribute(attr).map(|s| self.parse_num(what, n, attr, s)).transpose()
    }
    fn attr_vec3(&self, what: &str, n: roxmltree::Node, attr: &str, default: Vec3) -> Result<Vec3, UrdfError> {
        let Some(s) = n.attribute(attr) else { return Ok(default) };
        let parts: Vec<&str> = s.split_whitespace().collect();
        if parts.len() != 3 {
            return Err(self.malformed(what, n, format!("attribute '{attr}' = '{s}' needs three numbers")));
        }
        let mut v = Vec3::zeros();
        for (k, p) in parts.iter().enumerate() {
            v[k] = self.parse_num(what, n, attr, p).map_err(|_| self.malformed(what, n, format!("attribute '{attr}' = '{s}' is not three numbers")))?;
            if !v[k].is_finite() {
                return Err(self.malformed(what, n, format!("attribute '{attr}' must be finite")));
            }
        }
        Ok(v)
    }
    fn origin(&self, what: &str, parent: roxmltree::Node) -> Result<SpatialTransform, UrdfError> {
        match parent.children().find(|c| c.has_tag_name("origin")) {
            None => Ok(SpatialTransform::identity()),
            Some(o) => {
                let w = format!("{what} <origin>");
                let xyz = self.attr_vec3(&w, o, "xyz", Vec3::zeros())?;
                let rpy = self.attr_vec3(&w, o, "rpy", Vec3::zeros())?;
                Ok(SpatialTransform::new(matrix_from_rpy(&rpy), xyz))
            }
        }
    }
}

/// Reads a URDF file; see [`from_urdf_str`].
pub fn from_urdf_file(path: impl AsRef<std::path::Path>) -> Result<UrdfImport, UrdfError> {
    let path = path.as_ref();
    let s = crate::files::read_text(path).map_err(|source| UrdfError::Io { path: path.display().to_string(), source })?;
    from_urdf_str(&s)
}

struct UJoint<'a, 'i> {
    node: roxmltree::Node<'a, 'i>,
    name: String,
    parent: String,
}

/// Parses a URDF (see the module doc for the mapping and the report).
pub fn from_urdf_str(xml: &str) -> Result<UrdfImport, UrdfError> {
    let doc = roxmltree::Document::parse(xml)?;
    let cx = Ctx { doc: &doc };
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(cx.malformed("root element", robot, format!("expected <robot>, found <{}>", robot.tag_name().name())));
    }
    let name = robot.attribute("name").unwrap_or("urdf").to_string();
    let mut warnings = Vec::new();
    let mut links: Vec<(String, roxmltree::Node)> = Vec::new();
    let mut link_index: HashMap<String, usize> = HashMap::new();
    let mut joints = Vec::new();
    let mut frames = Vec::new();
    for n in robot.children().filter(|n| n.is_element()) {
        let tag = n.tag_name();
        let is_dhm = tag.namespace() == Some(DHM_NS);
        match (is_dhm, tag.name()) {
            (false, "link") => {
                let ln = n.attribute("name").ok_or_else(|| cx.malformed("<link>", n, "missing attribute 'name'"))?.to_string();
                if link_index.insert(ln.clone(), links.len()).is_some() {
                    return Err(cx.malformed(format!("link '{ln}'"), n, "duplicate link name"));
                }
                for c in n.children().filter(|c| c.is_element()) {
                    match c.tag_name().name() {
                        "inertial" => {}
                        other => warnings.push(format!("link '{ln}' (line {}): <{other}> ignored (the model has no geometry)", cx.line(c))),
                    }
                }
                links.push((ln, n));
            }
            (false, "joint") => joints.push(n),
            (true, "frame") => frames.push(n),
            (_, other) => warnings.push(format!("<{other}> (line {}) ignored: not representable in the model", cx.line(n))),
        }
    }
    // Joints: type check, parent/child, tree check.
    let mut parent_joint: Vec<Option<UJoint>> = (0..links.len()).map(|_| None).collect();
    for n in joints {
        let jn = n.attribute("name").ok_or_else(|| cx.malformed("<joint>", n, "missing attribute 'name'"))?.to_string();
        let ty = n.attribute("type").ok_or_else(|| cx.malformed(format!("joint '{jn}'"), n, "missing attribute 'type'"))?;
        if !matches!(ty, "revolute" | "continuous" | "prismatic" | "fixed") {
            return Err(UrdfError::Unsupported { joint: jn, joint_type: ty.into(), line: cx.line(n) });
        }
        let link_of = |tag: &str| -> Result<String, UrdfError> {
            let c = n.children().find(|c| c.has_tag_name(tag)).ok_or_else(|| cx.malformed(format!("joint '{jn}'"), n, format!("missing <{tag}>")))?;
            let l = c.attribute("link").ok_or_else(|| cx.malformed(format!("joint '{jn}' <{tag}>"), c, "missing attribute 'link'"))?;
            if !link_index.contains_key(l) {
                return Err(cx.malformed(format!("joint '{jn}' <{tag}>"), c, format!("undefined link '{l}'")));
            }
            Ok(l.to_string())
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        for c in n.children().filter(|c| c.is_element()) {
            let t = c.tag_name();
            match (t.namespace() == Some(DHM_NS), t.name()) {
                (false, "parent" | "child" | "origin" | "axis" | "limit") | (true, "limits") => {}
                (false, "mimic") => warnings.push(format!("joint '{jn}' (line {}): <mimic> ignored (the model has no coupled joints)", cx.line(c))),
                (false, "dynamics") => warnings.push(format!(
                    "joint '{jn}' (line {}): <dynamics damping=\"{}\" friction=\"{}\"> ignored (the model has no joint damping or friction)",
                    cx.line(c),
                    c.attribute("damping").unwrap_or("0"),
                    c.attribute("friction").unwrap_or("0")
                )),
                (_, other) => warnings.push(format!("joint '{jn}' (line {}): <{other}> ignored", cx.line(c))),
            }
        }
        let ci = link_index[&child];
        if parent_joint[ci].is_some() {
            warnings.push(format!("joint '{jn}' (line {}): link '{child}' already has a parent joint; this joint closes a loop and is dropped", cx.line(n)));
            continue;
        }
        parent_joint[ci] = Some(UJoint { node: n, name: jn, parent });
    }
    let roots: Vec<usize> = (0..links.len()).filter(|&i| parent_joint[i].is_none()).collect();
    if roots.is_empty() && !links.is_empty() {
        return Err(cx.malformed("<robot>", robot, "no root link (every link has a parent joint: the joints form a loop)"));
    }
    if roots.len() > 1 {
        let names: Vec<&str> = roots.iter().map(|&i| links[i].0.as_str()).collect();
        warnings.push(format!("several root links ({}); each is attached to the base", names.join(", ")));
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (i, pj) in parent_joint.iter().enumerate() {
        if let Some(pj) = pj {
            children[link_index[&pj.parent]].push(i);
        }
    }
    let mut b = ModelBuilder::new(name);
    let mut body_of: Vec<Option<BodyId>> = vec![None; links.len()];
    let mut reached = vec![false; links.len()];
    // The links that became bodies, in the order they were added (depth first, as the build keeps).
    let mut body_order: Vec<usize> = Vec::new();
    for &r in &roots {
        let (ln, node) = &links[r];
        let inertia = read_inertial(&cx, ln, *node)?;
        let mut stack: Vec<usize> = Vec::new();
        if inertia.mass != 0.0 || inertia.inertia_com.iter().any(|&x| x != 0.0) {
            let id = b.add_body(ln.clone(), None, Joint::fixed(format!("base_to_{ln}"), SpatialTransform::identity()), inertia)?;
            body_of[r] = Some(id);
            body_order.push(r);
        }
        reached[r] = true;
        stack.extend(children[r].iter().rev());
        while let Some(i) = stack.pop() {
            if reached[i] {
                continue;
            }
            reached[i] = true;
            let (ln, node) = &links[i];
            let Some(pj) = &parent_joint[i] else { continue };
            let joint = read_joint(&cx, pj)?;
            let inertia = read_inertial(&cx, ln, *node)?;
            let parent_body = body_of[link_index[&pj.parent]];
            body_of[i] = Some(b.add_body(ln.clone(), parent_body, joint, inertia)?);
            body_order.push(i);
            stack.extend(children[i].iter().rev());
        }
    }
    for (i, r) in reached.iter().enumerate() {
        if !r {
            warnings.push(format!("link '{}' is not reachable from a root link (part of a loop) and is dropped", links[i].0));
        }
    }
    for f in frames {
        let fname = f.attribute("name").ok_or_else(|| cx.malformed("<dhm:frame>", f, "missing attribute 'name'"))?;
        let w = format!("dhm:frame '{fname}'");
        let link = f.attribute("link").ok_or_else(|| cx.malformed(&w, f, "missing attribute 'link'"))?;
        let li = *link_index.get(link).ok_or_else(|| cx.malformed(&w, f, format!("undefined link '{link}'")))?;
        let Some(body) = body_of[li] else {
            warnings.push(format!("{w} (line {}): on the massless root link '{link}', which is the base; dropped", cx.line(f)));
            continue;
        };
        let xyz = cx.attr_vec3(&w, f, "xyz", Vec3::zeros())?;
        let rpy = cx.attr_vec3(&w, f, "rpy", Vec3::zeros())?;
        b.add_frame(fname, body, SpatialTransform::new(matrix_from_rpy(&rpy), xyz))?;
    }
    for &i in &body_order {
        let Some(body) = body_of[i] else { continue };
        let link = &links[i].0;
        let joint = parent_joint[i].as_ref().map_or_else(|| format!("base_to_{link}"), |pj| pj.name.clone());
        b.add_frame_of_kind(link.clone(), FrameKind::Link, body, SpatialTransform::identity())?;
        b.add_frame_of_kind(joint, FrameKind::Joint, body, SpatialTransform::identity())?;
    }
    let model = b.build()?;
    if let Err(e) = model.check_dynamics() {
        warnings.push(format!("{e}: the model serves kinematics, not forward dynamics"));
    }
    Ok(UrdfImport { model, warnings })
}

fn read_inertial(cx: &Ctx, link: &str, node: roxmltree::Node) -> Result<Inertia, UrdfError> {
    let Some(inn) = node.children().find(|c| c.has_tag_name("inertial")) else { return Ok(Inertia::zero()) };
    let what = format!("link '{link}' <inertial>");
    let x = cx.origin(&what, inn)?;
    let mass = match inn.children().find(|c| c.has_tag_name("mass")) {
        Some(m) => cx.attr_num(&what, m, "value")?.ok_or_else(|| cx.malformed(&what, m, "<mass> needs attribute 'value'"))?,
        None => 0.0,
    };
    let mut i = Mat3::zeros();
    if let Some(t) = inn.children().find(|c| c.has_tag_name("inertia")) {
        let g = |a: &str| -> Result<Real, UrdfError> { Ok(cx.attr_num(&what, t, a)?.unwrap_or(0.0)) };
        let (xx, xy, xz, yy, yz, zz) = (g("ixx")?, g("ixy")?, g("ixz")?, g("iyy")?, g("iyz")?, g("izz")?);
        i = Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
    }
    let r = x.rotation;
    Ok(Inertia::new(mass, x.translation, r * i * r.transpose()))
}

fn read_joint(cx: &Ctx, pj: &UJoint) -> Result<Joint, UrdfError> {
    let n = pj.node;
    let what = format!("joint '{}'", pj.name);
    let placement = cx.origin(&what, n)?;
    let ty = n.attribute("type").unwrap_or("fixed");
    if ty == "fixed" {
        return Ok(Joint::fixed(pj.name.clone(), placement));
    }
    let axis = match n.children().find(|c| c.has_tag_name("axis")) {
        Some(a) => cx.attr_vec3(&format!("{what} <axis>"), a, "xyz", Vec3::x())?,
        None => Vec3::x(),
    };
    let mut l = JointLimits::default();
    if let Some(lim) = n.children().find(|c| c.has_tag_name("limit")) {
        let w = format!("{what} <limit>");
        if ty == "revolute" || ty == "prismatic" {
            l.q_min = cx.attr_num(&w, lim, "lower")?.unwrap_or(0.0);
            l.q_max = cx.attr_num(&w, lim, "upper")?.unwrap_or(0.0);
        }
        if let Some(e) = cx.attr_num(&w, lim, "effort")? {
            if e > 0.0 {
                l.tau_min = -e;
                l.tau_max = e;
            }
        }
        if let Some(v) = cx.attr_num(&w, lim, "velocity")? {
            if v > 0.0 {
                l.velocity = v;
            }
        }
    } else if ty == "revolute" || ty == "prismatic" {
        return Err(cx.malformed(&what, n, format!("a {ty} joint needs <limit> (URDF spec)")));
    }
    if let Some(d) = n.children().find(|c| c.tag_name().namespace() == Some(DHM_NS) && c.tag_name().name() == "limits") {
        let w = format!("{what} <dhm:limits>");
        for (attr, slot) in
            [("q_min", &mut l.q_min), ("q_max", &mut l.q_max), ("tau_min", &mut l.tau_min), ("tau_max", &mut l.tau_max), ("velocity", &mut l.velocity)]
        {
            if let Some(v) = cx.attr_num(&w, d, attr)? {
                *slot = v;
            }
        }
    }
    let kind = if ty == "prismatic" { JointKind::Prismatic { axis } } else { JointKind::Revolute { axis } };
    Ok(Joint { name: pj.name.clone(), kind, parent_from_joint: placement, limits: l })
}
