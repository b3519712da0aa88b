//! `human/step`: one step of the whole `Human` (IK, motor control, skeleton; RK4 unless named) at dt = 1 ms,
//! with the IK every step and every 10 steps, while the right hand tracks a slowly moving
//! target (the pilot's case) and the other limbs hold their rest targets. The real-time factor
//! is 1 ms divided by the time per step.

use criterion::{criterion_group, criterion_main, Criterion};
use dhm_core::math::Vec3;
use dhm_core::spatial::SpatialTransform;
use dhm_core::{Human, Integrator, SeatMotion, StepInputs};

fn bench(c: &mut Criterion) {
    let g = Vec3::new(0.0, 0.0, -9.81);
    let mut group = c.benchmark_group("human");
    for (name, ik_every, integrator) in [
        ("step_ik_every_step", 1, Integrator::Rk4),
        ("step_ik_every_10", 10, Integrator::Rk4),
        ("step_ik_every_step_euler", 1, Integrator::SemiImplicitEuler),
        ("step_ik_every_step_split", 1, Integrator::Split),
        ("step_ik_every_step_heun", 1, Integrator::Heun),
    ] {
        let mut h = Human::builder().ik_every(ik_every).integrator(integrator).build().expect("the built-in human builds");
        let seat = SeatMotion::at_rest(g);
        let out = h.step(1e-3, &StepInputs::new(seat)).expect("first step");
        let rest: Vec<_> = out.limbs.iter().map(|l| Some(l.tip_pose)).collect();
        let mut targets = [rest[0], rest[1], rest[2], rest[3]];
        let centre = rest[0].expect("right hand pose");
        let mut k = 0u64;
        group.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                // 2 cm circle at 0.5 Hz: a slowly moving stick.
                let phase = k as f64 * 1e-3 * std::f64::consts::PI;
                targets[0] =
                    Some(SpatialTransform { translation: centre.translation + Vec3::new(0.0, 0.02 * phase.sin(), 0.02 * (phase.cos() - 1.0)), ..centre });
                h.step(1e-3, &StepInputs::new(seat).with_targets(targets)).map(|o| o.tau[0])
            })
        });
    }
    group.finish();
}

criterion_group!(human, bench);
criterion_main!(human);
