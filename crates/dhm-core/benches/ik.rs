//! IK benchmarks: `ik/arm_warm` (one call tracking a slowly moving target, warm
//! started — the pilot's case), `ik/arm_cold` (a far new target), `ik/all_limbs` (one warm call
//! on each of four limbs), for both QP backends. Iterations per call are printed.

use criterion::{criterion_group, criterion_main, Criterion};
use dhm_core::ik::{IkSettings, IkTarget, LimbIk, QpBackend, TorsoPrism, Vec7};
use dhm_core::math::{Mat3, Real, Vec3};
use dhm_core::spatial::{Inertia, SpatialTransform};
use dhm_core::{samples, JointKind, Limb, Model, ModelBuilder};
use std::hint::black_box;

fn mirrored(model: &Model) -> Model {
    let m = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0));
    let mv = |v: &Vec3| Vec3::new(v.x, -v.y, v.z);
    let name = |s: &str| s.replacen("r_", "l_", 1);
    let mx = |x: &SpatialTransform| SpatialTransform::new(m * x.rotation * m, mv(&x.translation));
    let mut b = ModelBuilder::new("mirrored");
    for body in model.bodies() {
        let mut joint = body.joint.clone();
        joint.name = name(&joint.name);
        joint.parent_from_joint = mx(&joint.parent_from_joint);
        if let JointKind::Revolute { axis } = joint.kind {
            joint.kind = JointKind::Revolute { axis: Vec3::new(-axis.x, axis.y, -axis.z) };
        }
        let i = body.inertia;
        b.add_body(name(&body.name), body.parent, joint, Inertia::new(i.mass, mv(&i.com), m * i.inertia_com * m)).expect("valid");
    }
    for f in model.frames() {
        b.add_frame(name(&f.name), f.body, mx(&f.body_from_frame)).expect("valid");
    }
    b.build().expect("valid")
}

fn leg() -> Model {
    let mut b = ModelBuilder::new("leg7");
    let t = SpatialTransform::from_translation;
    let z = Vec3::zeros();
    let j = |n: &str, p: Vec3, ax: Vec3, lo: Real, hi: Real| dhm_core::Joint::revolute(n, t(p), ax).with_position_limits(lo.to_radians(), hi.to_radians());
    let m = Inertia::new(1.0, Vec3::new(0.0, 0.0, -0.1), Mat3::identity() * 0.01);
    let h1 = b.add_body("r_hip_1", None, j("r_hip_flex", z, -Vec3::y(), -30.0, 120.0), Inertia::zero()).expect("ok");
    let h2 = b.add_body("r_hip_2", Some(h1), j("r_hip_abd", z, -Vec3::x(), -30.0, 45.0), Inertia::zero()).expect("ok");
    let th = b.add_body("r_thigh", Some(h2), j("r_hip_rot", z, Vec3::z(), -45.0, 45.0), m).expect("ok");
    let kn = b.add_body("r_knee", Some(th), j("r_knee_flex", Vec3::new(0.0, 0.0, -0.43), Vec3::y(), 0.0, 140.0), Inertia::zero()).expect("ok");
    let sh = b.add_body("r_shank", Some(kn), j("r_knee_rot", z, Vec3::z(), -30.0, 30.0), m).expect("ok");
    let a1 = b.add_body("r_ankle_1", Some(sh), j("r_ankle_flex", Vec3::new(0.0, 0.0, -0.43), -Vec3::y(), -45.0, 25.0), Inertia::zero()).expect("ok");
    let ft = b.add_body("r_foot", Some(a1), j("r_ankle_inv", z, Vec3::x(), -25.0, 35.0), m).expect("ok");
    b.add_frame("r_sole", ft, t(Vec3::new(0.05, 0.0, -0.08))).expect("ok");
    b.build().expect("ok")
}

fn arm(backend: QpBackend, kind: Limb) -> LimbIk {
    let model = if kind == Limb::LeftArm { mirrored(&samples::arm7()) } else { samples::arm7() };
    let tip = model.frame_id(if kind == Limb::LeftArm { "l_grip" } else { "r_grip" }).expect("frame");
    LimbIk::new(&model, tip, kind, IkSettings { qp_backend: backend, ..IkSettings::default() }, Some(TorsoPrism::default_for(kind))).expect("arm")
}

fn v7(a: [Real; 7]) -> Vec7 {
    Vec7::from_column_slice(&a)
}

/// A target on a 5 cm, 1 Hz circle at time t around the grip pose at q0.
fn circle(ik: &mut LimbIk, q0: &Vec7, t: Real) -> IkTarget {
    let x0 = ik.forward(q0).0;
    let (s, c) = (2.0 * std::f64::consts::PI * t).sin_cos();
    IkTarget::new(x0.translation + Vec3::new(0.0, 0.05 * (c - 1.0), 0.05 * s), x0.quaternion())
}

fn bench(c: &mut Criterion) {
    let q0 = v7([0.9, 0.3, 0.2, 1.2, 0.1, 0.1, 0.0]);
    for (backend, label) in [(QpBackend::ActiveSet, "active_set"), (QpBackend::Clarabel, "clarabel")] {
        let mut g = c.benchmark_group("ik");
        // Warm: 1 kHz tracking of the circle; targets precomputed outside the timed closure.
        let mut ik = arm(backend, Limb::RightArm);
        let targets: Vec<IkTarget> = (0..1000).map(|k| circle(&mut ik, &q0, k as Real * 1e-3)).collect();
        ik.solve(&targets[0], Some(q0.as_slice())).expect("solve");
        let (mut k, mut calls, mut its, mut qp_its) = (0usize, 0usize, 0usize, 0u64);
        g.bench_function(format!("arm_warm/{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                let r = ik.solve(black_box(&targets[k]), None).expect("solve");
                calls += 1;
                its += r.iterations;
                qp_its += r.qp_iterations as u64;
                r
            })
        });
        println!("ik/arm_warm/{label}: {:.2} iterations/call, {:.1} QP iterations/call", its as f64 / calls as f64, qp_its as f64 / calls as f64);
        // Cold: alternate between two far-apart targets, each solved from the other's q.
        let mut ik = arm(backend, Limb::RightArm);
        let qa = v7([0.3, 0.2, 0.0, 0.6, 0.0, 0.0, 0.0]);
        let qb = v7([1.6, 0.9, -0.4, 1.6, 0.5, 0.3, -0.2]);
        let ta = IkTarget::from_transform(&ik.forward(&qa).0);
        let tb = IkTarget::from_transform(&ik.forward(&qb).0);
        let (mut flip, mut calls, mut its) = (false, 0usize, 0usize);
        g.bench_function(format!("arm_cold/{label}"), |b| {
            b.iter(|| {
                flip = !flip;
                let (t, s) = if flip { (&tb, &qa) } else { (&ta, &qb) };
                let r = ik.solve(black_box(t), Some(s.as_slice())).expect("solve");
                calls += 1;
                its += r.iterations;
                r
            })
        });
        println!("ik/arm_cold/{label}: {:.2} iterations/call", its as f64 / calls as f64);
        // All limbs: one warm tracking call each.
        let lm = leg();
        let llm = mirrored(&lm);
        let settings = IkSettings { qp_backend: backend, ..IkSettings::default() };
        let mut legs = [
            LimbIk::new(&lm, lm.frame_id("r_sole").expect("f"), Limb::RightLeg, settings.clone(), None).expect("leg"),
            LimbIk::new(&llm, llm.frame_id("l_sole").expect("f"), Limb::LeftLeg, settings, None).expect("leg"),
        ];
        let mut arms = [arm(backend, Limb::RightArm), arm(backend, Limb::LeftArm)];
        let ql = v7([0.9, 0.3, 0.2, 1.2, 0.1, 0.1, 0.0]);
        let qleg = v7([1.2, 0.1, 0.0, 1.3, 0.0, -0.1, 0.0]);
        let mut all: Vec<(usize, Vec<IkTarget>)> = Vec::new();
        for (i, ik) in arms.iter_mut().enumerate() {
            all.push((i, (0..1000).map(|k| circle(ik, &ql, k as Real * 1e-3)).collect()));
            ik.solve(&all[i].1[0], Some(ql.as_slice())).expect("solve");
        }
        for (i, ik) in legs.iter_mut().enumerate() {
            all.push((2 + i, (0..1000).map(|k| circle(ik, &qleg, k as Real * 1e-3)).collect()));
            ik.solve(&all[2 + i].1[0], Some(qleg.as_slice())).expect("solve");
        }
        let (mut k, mut calls, mut its) = (0usize, 0usize, 0usize);
        g.bench_function(format!("all_limbs/{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % 1000;
                for (i, ik) in arms.iter_mut().chain(legs.iter_mut()).enumerate() {
                    let r = ik.solve(black_box(&all[i].1[k]), None).expect("solve");
                    its += r.iterations;
                }
                calls += 1;
            })
        });
        println!("ik/all_limbs/{label}: {:.2} iterations per limb call", its as f64 / (4.0 * calls as f64));
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
