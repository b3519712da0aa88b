//! URDF export and import: round trips (human, random trees), the rpy convention, the import
//! report, and bad input.

use dhm_core::algo::{forward_kinematics, forward_kinematics_vel, frame_jacobian, frame_velocity, rnea, update_frame_placements, ReferenceFrame};
use dhm_core::anthropometry::HumanModel;
use dhm_core::math::{DVec, Mat3, Vec3};
use dhm_core::samples::{random_mixed_tree, random_tree};
use dhm_core::urdf::{from_urdf_str, matrix_from_rpy, rpy_from_matrix, to_urdf, UrdfError};
use dhm_core::{BaseMotion, FrameKind, JointKind, Model};

fn assert_same(a: &Model, b: &Model) {
    assert_eq!(a.num_bodies(), b.num_bodies());
    assert_eq!(a.nv(), b.nv());
    for ba in a.bodies() {
        let bb = b.body(b.body_id(&ba.name).expect("body survives"));
        let n = &ba.name;
        assert_eq!(ba.parent.map(|p| &a.body(p).name), bb.parent.map(|p| &b.body(p).name), "{n} parent");
        assert_eq!(ba.joint.name, bb.joint.name);
        assert!((ba.inertia.mass - bb.inertia.mass).abs() < 1e-12, "{n} mass");
        assert!((ba.inertia.com - bb.inertia.com).norm() < 1e-12, "{n} com");
        assert!((ba.inertia.inertia_com - bb.inertia.inertia_com).abs().max() < 1e-12, "{n} inertia");
        let (xa, xb) = (&ba.joint.parent_from_joint, &bb.joint.parent_from_joint);
        assert!((xa.rotation - xb.rotation).abs().max() < 1e-12 && (xa.translation - xb.translation).norm() < 1e-12, "{n} placement");
        match (&ba.joint.kind, &bb.joint.kind) {
            (JointKind::Revolute { axis: aa }, JointKind::Revolute { axis: ab }) | (JointKind::Prismatic { axis: aa }, JointKind::Prismatic { axis: ab }) => {
                assert!((aa - ab).norm() < 1e-12, "{n} axis");
                assert_eq!(ba.joint.limits, bb.joint.limits, "{n} limits");
            }
            (JointKind::Fixed, JointKind::Fixed) => {}
            _ => panic!("{n}: joint kind changed"),
        }
    }
    assert_eq!(a.dof_names().collect::<Vec<_>>(), b.dof_names().collect::<Vec<_>>());
    // The operational frames survive with their indices; the import adds link and joint frames.
    let operational = |m: &Model| m.frames().iter().filter(|f| f.kind == FrameKind::Operational).count();
    assert_eq!(operational(b), a.frames().len());
    for (k, fa) in a.frames().iter().enumerate() {
        let id = b.frame_id(&fa.name).expect("frame survives");
        assert_eq!(id.0, k, "frame {} index", fa.name);
        let fb = b.frame(id);
        assert_eq!(fb.kind, FrameKind::Operational);
        assert_eq!(a.body(fa.body).name, b.body(fb.body).name);
        assert!((fa.body_from_frame.translation - fb.body_from_frame.translation).norm() < 1e-12);
        assert!((fa.body_from_frame.rotation - fb.body_from_frame.rotation).abs().max() < 1e-12);
    }
}

#[test]
fn human_round_trip() {
    let h = HumanModel::builtin_male().expect("human");
    let text = to_urdf(&h.model);
    let imp = from_urdf_str(&text).expect("re-import");
    assert!(imp.warnings.is_empty(), "{:?}", imp.warnings);
    assert_same(&h.model, &imp.model);
    // Same dynamics.
    let base = BaseMotion::fixed(Vec3::new(0.0, 0.0, -9.81));
    let z = DVec::zeros(34);
    let t1 = rnea(&h.model, &mut h.model.make_data(), &base, &h.q_rest, &z, &z, None).expect("rnea").clone();
    let t2 = rnea(&imp.model, &mut imp.model.make_data(), &base, &h.q_rest, &z, &z, None).expect("rnea").clone();
    assert!((t1 - t2).amax() < 1e-10);
    // Asymmetric limits are in the extension; effort is the larger magnitude.
    assert!(text.contains("<limit lower=\"0\" upper=\"2.2689280275926285\" effort=\"224\""), "knee limit line");
    assert!(text.contains("tau_min=\"-224\" tau_max=\"120\""));
}

#[test]
fn random_tree_round_trip() {
    for seed in 0..20 {
        for m in [random_tree(12, seed), dhm_core::samples::random_mixed_tree(12, seed)] {
            let imp = from_urdf_str(&to_urdf(&m)).expect("re-import");
            assert_same(&m, &imp.model);
        }
    }
}

#[test]
fn a_prismatic_joint_slides_its_child_along_the_axis_with_its_limits() {
    let xml = r#"<robot name="slider">
  <link name="rail"/>
  <link name="carriage"><inertial><origin xyz="0 0 0"/><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="slide" type="prismatic">
    <parent link="rail"/><child link="carriage"/>
    <origin xyz="0.1 0 0.5" rpy="0 0 1.5707963267948966"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.02" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
</robot>"#;
    let m = from_urdf_str(xml).expect("prismatic URDF").model;
    let j = &m.body(m.body_id("carriage").expect("carriage")).joint;
    assert!(matches!(j.kind, JointKind::Prismatic { axis } if axis == Vec3::x()), "{:?}", j.kind);
    let l = &j.limits;
    assert_eq!((l.q_min, l.q_max, l.tau_min, l.tau_max, l.velocity), (-0.02, 0.04, -20.0, 20.0, 0.2));
    // The joint frame is turned 90° about z: its x axis is the rail's y.
    let mut data = m.make_data();
    let q = DVec::from_element(1, 0.03);
    forward_kinematics(&m, &mut data, &BaseMotion::fixed(Vec3::zeros()), &q).expect("fk");
    let p = data.world_from_body[m.body_id("carriage").expect("carriage").0].translation;
    assert!((p - Vec3::new(0.1, 0.03, 0.5)).norm() < 1e-15, "{p}");
    assert!(to_urdf(&m).contains("type=\"prismatic\""));
}

#[test]
fn rpy_convention_is_urdf() {
    let (r, p, y): (f64, f64, f64) = (0.3, -0.7, 1.1);
    let rx = Mat3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
    let ry = Mat3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
    let rz = Mat3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
    let expected = rz * ry * rx;
    assert!((matrix_from_rpy(&Vec3::new(r, p, y)) - expected).abs().max() < 1e-15);
    assert!((rpy_from_matrix(&expected) - Vec3::new(r, p, y)).norm() < 1e-12);
    // A hand-written URDF: the child is yawed 90° then the tip sits 1 m along the child's x.
    let xml = r#"<robot name="t">
      <link name="world"/>
      <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1"/></inertial></link>
      <joint name="j" type="fixed"><parent link="world"/><child link="a"/><origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/></joint>
      <link name="b"><inertial><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/><mass value="2"/><inertia ixx="1" iyy="2" izz="3"/></inertial></link>
      <joint name="k" type="continuous"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
    </robot>"#;
    let imp = from_urdf_str(xml).expect("import");
    let m = &imp.model;
    let mut d = m.make_data();
    forward_kinematics(m, &mut d, &BaseMotion::fixed(Vec3::zeros()), &DVec::zeros(1)).expect("fk");
    update_frame_placements(m, &mut d);
    let b = m.body_id("b").expect("b");
    assert!((d.world_from_body[b.0].translation - Vec3::new(0.0, 1.0, 1.0)).norm() < 1e-12);
    // Inertial rpy: pitch 90° maps the principal x axis (1) onto −z of the link, z (3) onto x.
    let i = m.body(b).inertia.inertia_com;
    assert!((i[(0, 0)] - 3.0).abs() < 1e-12 && (i[(2, 2)] - 1.0).abs() < 1e-12 && (i[(1, 1)] - 2.0).abs() < 1e-12);
    // Continuous: no position limits; no <limit>: unlimited torque.
    let l = m.dof_limits(0);
    assert!(l.q_min == f64::NEG_INFINITY && l.q_max == f64::INFINITY && l.tau_max == f64::INFINITY);
}

#[test]
fn import_report_lists_what_is_dropped() {
    let xml = r#"<robot name="t">
      <link name="base"/>
      <link name="a"><visual><geometry><box size="1 1 1"/></geometry></visual><collision/></link>
      <link name="b"/>
      <link name="c"/>
      <link name="island"/>
      <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/><dynamics damping="0.5" friction="0.1"/></joint>
      <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="10" velocity="2"/><mimic joint="ja"/></joint>
      <joint name="loop" type="fixed"><parent link="b"/><child link="a"/></joint>
      <transmission name="tr"/>
    </robot>"#;
    let imp = from_urdf_str(xml).expect("import");
    let w = imp.warnings.join("\n");
    for needle in ["<visual>", "<collision>", "damping=\"0.5\"", "<mimic>", "loop", "<transmission>", "several root links", "island"] {
        assert!(w.contains(needle), "report lacks {needle}:\n{w}");
    }
    assert_eq!(imp.model.nv(), 2);
    let l = imp.model.dof_limits(0);
    assert_eq!((l.q_min, l.q_max, l.tau_min, l.tau_max, l.velocity), (-1.0, 1.0, -10.0, 10.0, 2.0));
}

#[test]
fn a_urdf_error_stays_the_typed_source_of_the_model_error() {
    use std::error::Error as _;
    let xml = "<robot><link name=\"a\"/><link name=\"b\"/>\n<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"1 x 0\"/></joint></robot>";
    let e = dhm_core::ModelError::from(err(xml));
    let source = e.source().and_then(|s| s.downcast_ref::<UrdfError>()).unwrap_or_else(|| panic!("no typed source: {e:?}"));
    assert!(matches!(source, UrdfError::Malformed { line: 2, what, .. } if what.contains("joint 'j'")), "{source:?}");
    // The message is the URDF error's, said once.
    assert_eq!(e.to_string(), source.to_string());
    assert_eq!(e.to_string().matches("URDF").count(), 1, "{e}");
    // Not well-formed XML keeps the parser's error, with its position, as the source.
    let e = err("<robot>\n<link name=\"a\"></robot>");
    let xml_error = e.source().and_then(|s| s.downcast_ref::<roxmltree::Error>()).unwrap_or_else(|| panic!("{e:?}"));
    assert_eq!(xml_error.pos().row, 2, "{xml_error}");
}

fn err(xml: &str) -> UrdfError {
    match from_urdf_str(xml) {
        Ok(_) => panic!("accepted bad URDF"),
        Err(e) => e,
    }
}

#[test]
fn bad_urdf_gives_typed_errors() {
    let e = err("<robot name=\"t\"><link name=\"a\"></robot>");
    assert!(matches!(e, UrdfError::Xml(_)) && e.to_string().contains("1:"), "{e}");
    for ty in ["floating", "planar"] {
        let e = err(&format!(
            "<robot><link name=\"a\"/><link name=\"b\"/>\n<joint name=\"free\" type=\"{ty}\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>"
        ));
        assert!(matches!(&e, UrdfError::Unsupported { joint, joint_type, line: 2 } if joint == "free" && joint_type == ty), "{e}");
        assert!(e.to_string().contains("unsupported") && e.to_string().contains("'free'") && e.to_string().contains("line 2"), "{e}");
    }
    let e = err("<robot><link name=\"a\"/><link name=\"b\"/><joint name=\"slide\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>");
    assert!(e.to_string().contains("'slide'") && e.to_string().contains("needs <limit>"), "{e}");
    let e = err("<robot><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"nowhere\"/></joint></robot>");
    assert!(e.to_string().contains("nowhere") && e.to_string().contains("joint 'j'"), "{e}");
    let e = err("<robot><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"1 x 0\"/></joint></robot>");
    assert!(e.to_string().contains("axis") && e.to_string().contains("'1 x 0'"), "{e}");
    let e = err("<robot><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/></joint></robot>");
    assert!(matches!(e, UrdfError::Model(_)) && e.to_string().contains("'j' axis"), "{e}");
    let e = err("<model/>");
    assert!(e.to_string().contains("<robot>"), "{e}");
    let e = err("<robot><link name=\"a\"><inertial><mass value=\"-1\"/></inertial></link><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>");
    assert!(e.to_string().contains("negative mass") && e.to_string().contains("'a'"), "{e}");
    let e: dhm_core::ModelError = err("<robot").into();
    assert!(e.to_string().starts_with("URDF"));
}

#[test]
fn meaningless_urdf_values_are_rejected_naming_the_element() {
    // One revolute joint `j` from `base` to `a`; `link_a` and `joint_extra` are spliced in.
    let urdf = |link_a: &str, joint_extra: &str| {
        format!(
            "<robot name=\"t\"><link name=\"base\"/><link name=\"a\">{link_a}</link>\
             <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>{joint_extra}</joint></robot>"
        )
    };
    let inertial = |mass: &str, ixx: &str| format!("<inertial><mass value=\"{mass}\"/><inertia ixx=\"{ixx}\" iyy=\"1\" izz=\"1\"/></inertial>");
    let limit = "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>";
    // Sanity: the template imports.
    from_urdf_str(&urdf(&inertial("1", "1"), limit)).expect("valid template");
    for (what, xml, needle) in [
        ("NaN mass", urdf(&inertial("nan", "1"), limit), "'a'"),
        ("infinite mass", urdf(&inertial("inf", "1"), limit), "'a'"),
        ("negative mass", urdf(&inertial("-2", "1"), limit), "negative mass"),
        ("inertia not positive semi-definite", urdf(&inertial("1", "-1"), limit), "'a' inertia"),
        ("inertia violating the triangle inequality", urdf(&inertial("1", "5"), limit), "triangle"),
        ("limits reversed", urdf(&inertial("1", "1"), "<limit lower=\"1\" upper=\"-1\" effort=\"10\" velocity=\"2\"/>"), "'j' position limits"),
        ("NaN limit", urdf(&inertial("1", "1"), "<limit lower=\"nan\" upper=\"1\" effort=\"10\" velocity=\"2\"/>"), "'j'"),
        ("NaN origin", urdf(&inertial("1", "1"), "<origin xyz=\"0 nan 0\"/>"), "'j'"),
        ("infinite axis", urdf(&inertial("1", "1"), "<axis xyz=\"inf 0 0\"/>"), "'j'"),
    ] {
        let e = err(&xml).to_string();
        assert!(e.contains(needle), "{what}: {e}");
    }
}

#[test]
fn a_joint_that_moves_no_inertia_is_reported_and_fails_the_dynamics_check() {
    // Kinematic URDFs (no <inertial>) import, for FK and IK; forward dynamics on them would divide
    // by zero (ABA's pivot S^T I^A S = 0), which the report and Model::check_dynamics say.
    let urdf = |link_a: &str| {
        format!(
            "<robot name=\"t\"><link name=\"base\"/><link name=\"a\">{link_a}</link>\
             <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>\
             <link name=\"imu\"/><joint name=\"f\" type=\"fixed\"><parent link=\"a\"/><child link=\"imu\"/></joint></robot>"
        )
    };
    let point_mass = |x: f64| format!("<inertial><origin xyz=\"{x} 0 0\"/><mass value=\"3\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\"/></inertial>");
    for (what, link_a) in [("no <inertial>", String::new()), ("a point mass on the axis", point_mass(0.0))] {
        let imp = from_urdf_str(&urdf(&link_a)).expect("imports for kinematics");
        let e = imp.model.check_dynamics().expect_err(what).to_string();
        assert!(e.contains("'j'") && e.contains("moves no inertia"), "{what}: {e}");
        assert!(imp.warnings.iter().any(|w| w.contains("'j'") && w.contains("not forward dynamics")), "{what}: {:?}", imp.warnings);
    }
    // Off the axis the same point mass moves inertia (3 kg × 0.1² m²); a massless link on a fixed
    // joint (a sensor frame) is fine, and so is the built-in human.
    let imp = from_urdf_str(&urdf(&point_mass(0.1))).expect("import");
    imp.model.check_dynamics().expect("point mass off the axis");
    assert!(imp.warnings.iter().all(|w| !w.contains("moves no inertia")), "{:?}", imp.warnings);
    HumanModel::builtin_male().expect("human").model.check_dynamics().expect("the built-in human");
}

fn rot(axis: Vec3, angle: f64) -> Mat3 {
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle).into_inner()
}

/// A chain on a massless root link `world`: revolute `shoulder` (z, 1 m up) to `upper`, revolute
/// `elbow` (y, 0.4 m along x) to `fore`, fixed `tool_mount` (0.3 m along x, yawed 90°) to `tool`,
/// fixed `cam_mount` on `upper` to the massless `camera`; a `<dhm:frame>` `tip` on `tool`.
const CHAIN: &str = r#"<robot name="chain" xmlns:dhm="https://github.com/dhm-rs/dhm/urdf">
  <link name="world"/>
  <link name="upper"><inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.05" izz="0.05"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.15 0 0"/><mass value="1"/><inertia ixx="0.005" iyy="0.02" izz="0.02"/></inertial></link>
  <link name="tool"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001"/></inertial></link>
  <link name="camera"/>
  <joint name="shoulder" type="continuous"><parent link="world"/><child link="upper"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="fore"/><child link="tool"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="cam_mount" type="fixed"><parent link="upper"/><child link="camera"/><origin xyz="0.1 0 0.05" rpy="0.2 0 0"/></joint>
  <dhm:frame name="tip" link="tool" xyz="0 0.05 0" rpy="0 0 0"/>
</robot>"#;

#[test]
fn every_link_but_a_massless_root_and_every_joint_is_a_named_frame() {
    let m = from_urdf_str(CHAIN).expect("import").model;
    // The <dhm:frame> first, then a link and a joint frame per body; `world` is the base.
    let names: Vec<(&str, FrameKind)> = m.frames().iter().map(|f| (f.name.as_str(), f.kind)).collect();
    assert_eq!(names[0], ("tip", FrameKind::Operational));
    assert_eq!(m.frames().len(), 1 + 2 * 4);
    for link in ["upper", "fore", "tool", "camera"] {
        let f = m.frame(m.frame_id(link).expect(link));
        assert_eq!((f.kind, m.body(f.body).name.as_str()), (FrameKind::Link, link));
    }
    for (joint, child) in [("shoulder", "upper"), ("elbow", "fore"), ("tool_mount", "tool"), ("cam_mount", "camera")] {
        let f = m.frame(m.frame_id(joint).expect(joint));
        assert_eq!((f.kind, m.body(f.body).name.as_str()), (FrameKind::Joint, child));
    }
    let e = m.frame_id("world").expect_err("the massless root is the base");
    assert!(e.to_string().contains("unknown frame 'world'"), "{e}");
    // A root link with mass is a body on a fixed joint of the import's: a link and a joint frame.
    let xml =
        CHAIN.replace("<link name=\"world\"/>", "<link name=\"world\"><inertial><mass value=\"9\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/></inertial></link>");
    let m = from_urdf_str(&xml).expect("import").model;
    assert_eq!(m.frame(m.frame_id("world").expect("a body now")).kind, FrameKind::Link);
    let f = m.frame(m.frame_id("base_to_world").expect("its joint"));
    assert_eq!((f.kind, m.body(f.body).name.as_str()), (FrameKind::Joint, "world"));
    // Exported, the root link is `base` and `world` a link on the joint `base_to_world`: the same frames.
    let again = from_urdf_str(&to_urdf(&m)).expect("re-import").model;
    let frames = |m: &Model| m.frames().iter().map(|f| (f.name.clone(), f.kind, m.body(f.body).name.clone())).collect::<Vec<_>>();
    assert_eq!(frames(&m), frames(&again));
}

#[test]
fn a_frames_pose_is_its_parent_bodys_pose_times_its_placement() {
    // On random trees of revolute, prismatic and fixed joints through URDF: each joint frame at
    // its parent's link frame (or the base) times the joint's placement and motion (a rotation
    // about or a translation along its axis), built here from the model's joints; each link frame
    // on its joint frame; and every frame at its body's pose times its placement.
    let mut prismatic = 0;
    for seed in 0..10 {
        let m = from_urdf_str(&to_urdf(&random_mixed_tree(12, seed))).expect("import").model;
        prismatic += m.bodies().iter().filter(|b| matches!(b.joint.kind, JointKind::Prismatic { .. })).count();
        let mut d = m.make_data();
        let world_from_base = dhm_core::spatial::SpatialTransform::new(rot(Vec3::new(0.3, -1.0, 0.4), 0.8), Vec3::new(0.5, -0.2, 1.5));
        let q = DVec::from_fn(m.nv(), |i, _| (1.7 * i as f64 + seed as f64).sin() * 2.0);
        forward_kinematics(&m, &mut d, &BaseMotion::fixed_at(world_from_base, Vec3::zeros()), &q).expect("fk");
        update_frame_placements(&m, &mut d);
        for (k, f) in m.frames().iter().enumerate() {
            let want = d.world_from_body[f.body.0] * f.body_from_frame;
            let got = &d.world_from_frame[k];
            assert!((got.rotation - want.rotation).abs().max() < 1e-14 && (got.translation - want.translation).norm() < 1e-14, "{}", f.name);
        }
        for b in m.bodies() {
            let j = &b.joint;
            let parent = match b.parent {
                Some(p) => d.world_from_frame[m.frame_id_of(&m.body(p).name, FrameKind::Link).expect("link frame").0],
                None => world_from_base,
            };
            let motion = match (&j.kind, b.dof) {
                (JointKind::Revolute { axis }, Some(i)) => dhm_core::spatial::SpatialTransform::new(rot(*axis, q[i]), Vec3::zeros()),
                (JointKind::Prismatic { axis }, Some(i)) => dhm_core::spatial::SpatialTransform::from_translation(axis * q[i]),
                _ => dhm_core::spatial::SpatialTransform::identity(),
            };
            let want = parent * j.parent_from_joint * motion;
            let id = m.frame_id_of(&j.name, FrameKind::Joint).expect("joint frame");
            for (what, got) in [("joint", &d.world_from_frame[id.0]), ("link", &d.world_from_frame[m.frame_id_of(&b.name, FrameKind::Link).expect("link").0])] {
                assert!((got.rotation - want.rotation).abs().max() < 1e-13, "seed {seed}: {what} frame of {} rotation", j.name);
                assert!((got.translation - want.translation).norm() < 1e-13, "seed {seed}: {what} frame of {} position", j.name);
            }
        }
    }
    assert!(prismatic > 5, "{prismatic} prismatic joints");
}

#[test]
fn a_link_on_a_fixed_joint_is_a_frame_at_its_own_placement_by_hand() {
    let m = from_urdf_str(CHAIN).expect("import").model;
    let mut d = m.make_data();
    let (q1, q2) = (0.7_f64, -0.4_f64);
    let (v1, v2) = (1.5, -2.0);
    let q = DVec::from_vec(vec![q1, q2]);
    let v = DVec::from_vec(vec![v1, v2]);
    assert_eq!(m.dof_names().collect::<Vec<_>>(), ["shoulder", "elbow"]);
    forward_kinematics_vel(&m, &mut d, &BaseMotion::fixed(Vec3::zeros()), &q, &v).expect("fk");
    update_frame_placements(&m, &mut d);
    // tool = Rz(q1) [0.4 x] · Ry(q2) [0.3 x] · Rz(90°); the elbow at (0, 0, 1) + Rz(q1) 0.4 x.
    let (c1, s1, c2, s2) = (q1.cos(), q1.sin(), q2.cos(), q2.sin());
    let elbow = Vec3::new(0.4 * c1, 0.4 * s1, 1.0);
    let arm = Vec3::new(0.3 * c1 * c2, 0.3 * s1 * c2, -0.3 * s2);
    let tool_rot = rot(Vec3::z(), q1) * rot(Vec3::y(), q2) * rot(Vec3::z(), std::f64::consts::FRAC_PI_2);
    for name in ["tool", "tool_mount"] {
        let x = &d.world_from_frame[m.frame_id(name).expect(name).0];
        assert!((x.translation - (elbow + arm)).norm() < 1e-14, "{name}: {:?}", x.translation);
        assert!((x.rotation - tool_rot).abs().max() < 1e-14, "{name}");
    }
    // The camera, on the upper arm: Rz(q1) (0.1, 0, 0.05) + (0, 0, 1), rolled 0.2 rad.
    let cam = &d.world_from_frame[m.frame_id("camera").expect("camera").0];
    assert!((cam.translation - Vec3::new(0.1 * c1, 0.1 * s1, 1.05)).norm() < 1e-14);
    assert!((cam.rotation - rot(Vec3::z(), q1) * rot(Vec3::x(), 0.2)).abs().max() < 1e-14);
    // Jacobian (world axes at the tool): shoulder z × (p − (0,0,1)), elbow y' = Rz(q1) y at the elbow.
    let p = elbow + arm;
    let y1 = Vec3::new(-s1, c1, 0.0);
    let j_sh = [Vec3::z(), Vec3::z().cross(&(p - Vec3::new(0.0, 0.0, 1.0)))];
    let j_el = [y1, y1.cross(&arm)];
    let tool = m.frame_id("tool").expect("tool");
    let jac = frame_jacobian(&m, &mut d, tool, ReferenceFrame::LocalWorldAligned).clone();
    for (col, [w, lin]) in [(0, j_sh), (1, j_el)] {
        assert!((jac.fixed_view::<3, 1>(0, col) - w).norm() < 1e-14, "column {col} angular");
        assert!((jac.fixed_view::<3, 1>(3, col) - lin).norm() < 1e-14, "column {col} linear");
    }
    // Its velocity in its own axes: the world twist rotated in.
    let (w, lin) = (j_sh[0] * v1 + j_el[0] * v2, j_sh[1] * v1 + j_el[1] * v2);
    let tw = frame_velocity(&m, &d, tool);
    assert!((tw.angular - tool_rot.transpose() * w).norm() < 1e-14);
    assert!((tw.linear - tool_rot.transpose() * lin).norm() < 1e-14);
}

#[test]
fn a_link_and_a_joint_of_one_name_are_looked_up_by_kind() {
    // The joint `elbow` named `upper`, as its parent link: two frames of one name, not one pose.
    let xml = CHAIN.replace("joint name=\"elbow\"", "joint name=\"upper\"");
    let m = from_urdf_str(&xml).expect("a link and a joint may share a name").model;
    let e = m.frame_id("upper").expect_err("ambiguous").to_string();
    assert!(e.contains("'upper'") && e.contains("link") && e.contains("joint"), "{e}");
    let link = m.frame(m.frame_id_of("upper", FrameKind::Link).expect("link"));
    let joint = m.frame(m.frame_id_of("upper", FrameKind::Joint).expect("joint"));
    assert_eq!((m.body(link.body).name.as_str(), m.body(joint.body).name.as_str()), ("upper", "fore"));
    assert!(m.frame_id_of("tip", FrameKind::Link).is_err());
    // An operational frame of a link's name takes the name (a round trip keeps what it meant).
    let xml = CHAIN.replace("<dhm:frame name=\"tip\"", "<dhm:frame name=\"tool\"");
    let m = from_urdf_str(&xml).expect("import").model;
    let f = m.frame(m.frame_id("tool").expect("tool"));
    assert_eq!(f.kind, FrameKind::Operational);
    assert!((f.body_from_frame.translation - Vec3::new(0.0, 0.05, 0.0)).norm() < 1e-15);
    assert_eq!(m.frame(m.frame_id_of("tool", FrameKind::Link).expect("link")).body_from_frame.translation, Vec3::zeros());
    // Two operational frames of one name are still refused.
    let xml = CHAIN.replace("</robot>", "<dhm:frame name=\"tip\" link=\"fore\"/></robot>");
    assert!(err(&xml).to_string().contains("duplicate frame name 'tip'"));
}

#[test]
fn export_writes_the_operational_frames_only() {
    let m = from_urdf_str(CHAIN).expect("import").model;
    let text = to_urdf(&m);
    assert_eq!(text.matches("<dhm:frame").count(), 1, "{text}");
    let again = from_urdf_str(&text).expect("re-import").model;
    // The base link `world` becomes `base` on export; the rest is the same frame for frame.
    let frames = |m: &Model| m.frames().iter().map(|f| (f.name.clone(), f.kind, m.body(f.body).name.clone())).collect::<Vec<_>>();
    assert_eq!(frames(&m), frames(&again));
}
