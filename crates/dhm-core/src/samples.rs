//! Sample models for tests and benchmarks: random trees (of revolute joints, or of revolute and
//! prismatic ones) and a 7-DOF arm with the human's joint conventions (see
//! [`crate::anthropometry`]).
// Fixed models built from constants (the random trees are physical by construction): an `expect`
// here fails only for a broken build, never for user data.
#![allow(clippy::expect_used)]

use crate::math::{Mat3, Real, Vec3};
use crate::model::{BodyId, Joint, Model, ModelBuilder};
use crate::spatial::{Inertia, SpatialTransform};
use rand::{Rng, SeedableRng};

/// A random tree of `n` bodies: each body's parent is a random earlier body (or the base with
/// probability 1/n), joints are revolute about random axes (one in five fixed), placements and
/// inertias random but physical. A frame `tip_k` is attached to every body k.
pub fn random_tree(n: usize, seed: u64) -> Model {
    random_tree_of(n, seed, false)
}

/// [`random_tree`] with one joint in three (of those with a DOF) prismatic along its random axis,
/// position limits ±0.3 m.
pub fn random_mixed_tree(n: usize, seed: u64) -> Model {
    random_tree_of(n, seed, true)
}

fn random_tree_of(n: usize, seed: u64, prismatic: bool) -> Model {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let name = if prismatic { "random_mixed_tree" } else { "random_tree" };
    let mut b = ModelBuilder::new(format!("{name}_{n}_{seed}"));
    for k in 0..n {
        let parent = if k == 0 || rng.random_range(0..n) == 0 { None } else { Some(BodyId(rng.random_range(0..k))) };
        let axis = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) + Vec3::new(0.0, 0.0, 0.1);
        let rot_axis = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 1.0).normalize();
        let placement = SpatialTransform::new(
            crate::spatial::rotation_about(&rot_axis, rng.random_range(-3.0..3.0)),
            Vec3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)),
        );
        let joint = if k > 0 && rng.random_range(0..5) == 0 {
            Joint::fixed(format!("joint_{k}"), placement)
        } else if prismatic && rng.random_range(0..3) == 0 {
            Joint::prismatic(format!("joint_{k}"), placement, axis).with_position_limits(-0.3, 0.3).with_torque_limits(-200.0, 200.0)
        } else {
            Joint::revolute(format!("joint_{k}"), placement, axis).with_position_limits(-2.0, 2.0).with_torque_limits(-50.0, 60.0)
        };
        let d = Vec3::new(rng.random_range(0.01..0.1), rng.random_range(0.01..0.1), rng.random_range(0.01..0.1));
        // Principal moments from a box, so the triangle inequality holds.
        let m: Real = rng.random_range(0.5..5.0);
        let ic = Mat3::from_diagonal(&Vec3::new(d.y * d.y + d.z * d.z, d.x * d.x + d.z * d.z, d.x * d.x + d.y * d.y)) * (m / 12.0);
        let r = crate::spatial::rotation_about(&rot_axis, rng.random_range(-3.0..3.0));
        let com = Vec3::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1));
        let id = b.add_body(format!("body_{k}"), parent, joint, Inertia::new(m, com, r * ic * r.transpose())).expect("valid parent");
        b.add_frame(format!("tip_{k}"), id, SpatialTransform::new(r, com * 2.0)).expect("valid body");
    }
    b.build().expect("random trees are valid")
}

/// A right arm of 7 revolute DOF with the human's joint axes and the de Leva segment data of an
/// 80 kg, 1.75 m male, hanging from a base at the shoulder centre: shoulder flexion (−y),
/// abduction (−x), internal rotation (+z), elbow flexion (−y), pronation (+z), wrist flexion
/// (+x), radial deviation (−y). Frame `r_grip` at the grip point.
pub fn arm7() -> Model {
    let mut b = ModelBuilder::new("arm7");
    let lim = |j: Joint, lo: Real, hi: Real, tmin: Real, tmax: Real| j.with_position_limits(lo.to_radians(), hi.to_radians()).with_torque_limits(tmin, tmax);
    let t = SpatialTransform::from_translation;
    let z = Vec3::zeros();
    let s1 =
        b.add_body("r_shoulder_1", None, lim(Joint::revolute("r_shoulder_flex", t(z), -Vec3::y()), -60.0, 180.0, -90.0, 70.0), Inertia::zero()).expect("ok");
    let s2 =
        b.add_body("r_shoulder_2", Some(s1), lim(Joint::revolute("r_shoulder_abd", t(z), -Vec3::x()), -45.0, 180.0, -48.0, 24.0), Inertia::zero()).expect("ok");
    let ua = Inertia::new(2.17, Vec3::new(0.0, 0.0, -0.1634), Mat3::from_diagonal(&Vec3::new(0.0141, 0.0126, 0.00434)));
    let s3 = b.add_body("r_upper_arm", Some(s2), lim(Joint::revolute("r_shoulder_rot", t(z), Vec3::z()), -90.0, 70.0, -30.0, 40.0), ua).expect("ok");
    let el = b
        .add_body(
            "r_elbow",
            Some(s3),
            lim(Joint::revolute("r_elbow_flex", t(Vec3::new(0.0, 0.0, -0.2832)), -Vec3::y()), 0.0, 145.0, -54.0, 62.0),
            Inertia::zero(),
        )
        .expect("ok");
    let fa = Inertia::new(1.30, Vec3::new(0.0, 0.0, -0.1236), Mat3::from_diagonal(&Vec3::new(0.0072, 0.0066, 0.00139)));
    let fr = b.add_body("r_forearm", Some(el), lim(Joint::revolute("r_forearm_pro", t(z), Vec3::z()), -85.0, 80.0, -3.4, 3.4), fa).expect("ok");
    let w1 = b
        .add_body(
            "r_wrist_1",
            Some(fr),
            lim(Joint::revolute("r_wrist_flex", t(Vec3::new(0.0, 0.0, -0.2703)), Vec3::x()), -70.0, 80.0, -7.1, 12.2),
            Inertia::zero(),
        )
        .expect("ok");
    let ha = Inertia::new(0.49, Vec3::new(0.0, 0.0, -0.0685), Mat3::from_diagonal(&Vec3::new(0.0014, 0.0010, 0.00059)));
    let h = b.add_body("r_hand", Some(w1), lim(Joint::revolute("r_wrist_dev", t(z), -Vec3::y()), -40.0, 20.0, -9.5, 11.0), ha).expect("ok");
    b.add_frame("r_grip", h, t(Vec3::new(0.0, 0.01, -0.08))).expect("ok");
    b.add_frame("r_wrist", w1, t(z)).expect("ok");
    b.add_frame("r_elbow", el, t(z)).expect("ok");
    b.build().expect("arm7 is valid")
}
