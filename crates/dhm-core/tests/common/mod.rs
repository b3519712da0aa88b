//! Fixtures shared by the IK tests (`ik.rs`, `ik_qp.rs`): the four test limbs and helpers.
#![allow(dead_code)] // each test crate uses a part of them
#![allow(clippy::unwrap_used)] // fixed test data

use dhm_core::ik::{IkSettings, IkTarget, LimbIk, TorsoPrism, Vec7};
use dhm_core::math::{Mat3, Real, Vec3};
use dhm_core::spatial::{Inertia, SpatialTransform};
use dhm_core::{samples, FrameId, Joint, JointKind, Model, ModelBuilder};
use rand::Rng;

/// The mirror image (y → −y) of a right-limb model: rotation axes flip their x and z
/// components (pseudovectors), translations flip y, names r_ → l_ (CONVENTIONS.md).
pub fn mirrored(model: &Model) -> Model {
    let m = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0));
    let mv = |v: &Vec3| Vec3::new(v.x, -v.y, v.z);
    let name = |s: &str| s.replacen("r_", "l_", 1);
    let mx = |x: &SpatialTransform| SpatialTransform::new(m * x.rotation * m, mv(&x.translation));
    let mut b = ModelBuilder::new(format!("{}_mirrored", model.name));
    for body in model.bodies() {
        let mut joint: Joint = body.joint.clone();
        joint.name = name(&joint.name);
        joint.parent_from_joint = mx(&joint.parent_from_joint);
        if let JointKind::Revolute { axis } = joint.kind {
            joint.kind = JointKind::Revolute { axis: Vec3::new(-axis.x, axis.y, -axis.z) };
        }
        let i = body.inertia;
        let inertia = Inertia::new(i.mass, mv(&i.com), m * i.inertia_com * m);
        b.add_body(name(&body.name), body.parent, joint, inertia).unwrap();
    }
    for f in model.frames() {
        b.add_frame(name(&f.name), f.body, mx(&f.body_from_frame)).unwrap();
    }
    b.build().unwrap()
}

/// A right leg with the human's conventions: hip 3 (−y, −x, +z), knee flexion (+y), knee
/// axial rotation (+z), ankle (−y, +x); thigh and shank 0.43 m; sole frame below the ankle.
pub fn right_leg() -> Model {
    let mut b = ModelBuilder::new("leg7");
    let t = SpatialTransform::from_translation;
    let z = Vec3::zeros();
    let d = |deg: Real| deg.to_radians();
    let j = |n: &str, p: Vec3, ax: Vec3, lo: Real, hi: Real| Joint::revolute(n, t(p), ax).with_position_limits(d(lo), d(hi));
    let m = Inertia::new(1.0, Vec3::new(0.0, 0.0, -0.1), Mat3::identity() * 0.01);
    let h1 = b.add_body("r_hip_1", None, j("r_hip_flex", z, -Vec3::y(), -30.0, 120.0), Inertia::zero()).unwrap();
    let h2 = b.add_body("r_hip_2", Some(h1), j("r_hip_abd", z, -Vec3::x(), -30.0, 45.0), Inertia::zero()).unwrap();
    let th = b.add_body("r_thigh", Some(h2), j("r_hip_rot", z, Vec3::z(), -45.0, 45.0), m).unwrap();
    let kn = b.add_body("r_knee", Some(th), j("r_knee_flex", Vec3::new(0.0, 0.0, -0.43), Vec3::y(), 0.0, 140.0), Inertia::zero()).unwrap();
    let sh = b.add_body("r_shank", Some(kn), j("r_knee_rot", z, Vec3::z(), -30.0, 30.0), m).unwrap();
    let a1 = b.add_body("r_ankle_1", Some(sh), j("r_ankle_flex", Vec3::new(0.0, 0.0, -0.43), -Vec3::y(), -45.0, 25.0), Inertia::zero()).unwrap();
    let ft = b.add_body("r_foot", Some(a1), j("r_ankle_inv", z, Vec3::x(), -25.0, 35.0), m).unwrap();
    b.add_frame("r_sole", ft, t(Vec3::new(0.05, 0.0, -0.08))).unwrap();
    b.build().unwrap()
}

#[derive(Clone)]
pub struct TestLimb {
    pub model: Model,
    pub tip: FrameId,
    pub kind: dhm_core::Limb,
}

pub fn limbs() -> Vec<TestLimb> {
    let arm = samples::arm7();
    let left = mirrored(&arm);
    let leg = right_leg();
    let left_leg = mirrored(&leg);
    let mk = |model: Model, tip: &str, kind| {
        let tip = model.frame_id(tip).unwrap();
        TestLimb { model, tip, kind }
    };
    vec![
        mk(arm, "r_grip", dhm_core::Limb::RightArm),
        mk(left, "l_grip", dhm_core::Limb::LeftArm),
        mk(leg, "r_sole", dhm_core::Limb::RightLeg),
        mk(left_leg, "l_sole", dhm_core::Limb::LeftLeg),
    ]
}

pub fn solver(l: &TestLimb, settings: IkSettings, torso: Option<TorsoPrism>) -> LimbIk {
    LimbIk::new(&l.model, l.tip, l.kind, settings, torso).unwrap()
}

pub fn random_q(ik: &LimbIk, rng: &mut impl Rng, shrink: Real) -> Vec7 {
    let (lo, hi) = ik.limits();
    Vec7::from_fn(|i, _| {
        let (a, b) = (lo[i], hi[i]);
        let c = 0.5 * (a + b);
        let h = 0.5 * (b - a) * shrink;
        rng.random_range(c - h..c + h)
    })
}

pub fn within_limits(ik: &LimbIk, q: &Vec7) -> bool {
    let (lo, hi) = ik.limits();
    (0..7).all(|i| q[i] >= lo[i] - 1e-12 && q[i] <= hi[i] + 1e-12)
}

pub fn target_at(ik: &mut LimbIk, q: &Vec7) -> IkTarget {
    IkTarget::from_transform(&ik.forward(q).0)
}

pub fn v7(a: [Real; 7]) -> Vec7 {
    Vec7::from_column_slice(&a)
}
