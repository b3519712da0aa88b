//! Rigid-body algorithm benchmarks: `rnea`, `aba`, `crba`, forward kinematics + one frame
//! Jacobian, on the built-in 34-DOF human and on a single 7-DOF arm. Inputs are seeded and built
//! outside the timed closures.

use criterion::{criterion_group, criterion_main, Criterion};
use dhm_core::algo::{self, ReferenceFrame};
use dhm_core::math::{DVec, Vec3};
use dhm_core::{samples, BaseMotion, FrameId, Model};
use rand::{Rng, SeedableRng};
use std::hint::black_box;

fn bench_model(c: &mut Criterion, label: &str, model: &Model, frame: FrameId) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let n = model.nv();
    let mut r = |s: f64| DVec::from_fn(n, |_, _| rng.random_range(-s..s));
    let (q, v, a, tau) = (r(1.0), r(1.0), r(1.0), r(10.0));
    let base = BaseMotion::from_specific_force(
        Default::default(),
        Vec3::new(0.1, 0.2, 0.3),
        Vec3::new(60.0, 0.0, 0.0),
        Vec3::new(0.5, 0.1, 0.0),
        Vec3::new(0.3, 2.0, 9.81),
    );
    let mut data = model.make_data();
    let mut g = c.benchmark_group(format!("dynamics/{label}"));
    g.bench_function("rnea", |b| b.iter(|| algo::rnea(model, &mut data, &base, black_box(&q), &v, &a, None).map(|t| t[0])));
    g.bench_function("aba", |b| b.iter(|| algo::aba(model, &mut data, &base, black_box(&q), &v, &tau, None).map(|t| t[0])));
    g.bench_function("crba", |b| b.iter(|| algo::crba(model, &mut data, black_box(&q)).map(|m| m[(0, 0)])));
    g.bench_function("fk_jacobian", |b| {
        b.iter(|| {
            algo::forward_kinematics(model, &mut data, &base, black_box(&q))
                .map(|_| algo::frame_jacobian(model, &mut data, frame, ReferenceFrame::LocalWorldAligned)[(0, 0)])
        })
    });
    g.finish();
}

/// One step of the unactuated skeleton (no IK, no control), for comparison with MuJoCo's
/// step of a humanoid of the same shape: semi-implicit Euler (1 ABA) and RK4 (4 ABA).
fn bench_skeleton_step(c: &mut Criterion, model: &Model) {
    let n = model.nv();
    let base = BaseMotion::fixed(Vec3::new(0.0, 0.0, -9.81));
    let mut data = model.make_data();
    let tau = DVec::zeros(n);
    let dt = 1e-3;
    let mut g = c.benchmark_group("skeleton/human");
    let (mut q, mut v) = (model.neutral(), DVec::zeros(n));
    g.bench_function("euler_step", |b| {
        b.iter(|| {
            if let Ok(a) = algo::aba(model, &mut data, &base, &q, &v, &tau, None) {
                v.axpy(dt, a, 1.0);
                q.axpy(dt, &v, 1.0);
            }
        })
    });
    let (mut q, mut v) = (model.neutral(), DVec::zeros(n));
    let (mut qt, mut vt) = (q.clone(), v.clone());
    let mut ks: Vec<(DVec, DVec)> = vec![(DVec::zeros(n), DVec::zeros(n)); 4];
    g.bench_function("rk4_step", |b| {
        b.iter(|| {
            for s in 0..4 {
                let h = [0.0, 0.5, 0.5, 1.0][s] * dt;
                qt.copy_from(&q);
                vt.copy_from(&v);
                if s > 0 {
                    qt.axpy(h, &ks[s - 1].0, 1.0);
                    vt.axpy(h, &ks[s - 1].1, 1.0);
                }
                if let Ok(a) = algo::aba(model, &mut data, &base, &qt, &vt, &tau, None) {
                    ks[s].1.copy_from(a);
                }
                ks[s].0.copy_from(&vt);
            }
            for (s, w) in [1.0, 2.0, 2.0, 1.0].iter().enumerate() {
                q.axpy(dt * w / 6.0, &ks[s].0, 1.0);
                v.axpy(dt * w / 6.0, &ks[s].1, 1.0);
            }
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    let human = dhm_core::HumanModel::builtin_male().expect("the built-in human builds");
    let grip = human.model.frame_id("r_grip").expect("the human has r_grip");
    bench_model(c, "human", &human.model, grip);
    bench_skeleton_step(c, &human.model);
    let arm = samples::arm7();
    bench_model(c, "arm7", &arm, arm.frame_id("r_grip").expect("arm7 has r_grip"));
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
