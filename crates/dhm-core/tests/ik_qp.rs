//! Tests of the IK's QP backends: the active-set solver and Clarabel against an
//! independent projected-gradient solver and each other, with bounds and collision rows.
#![allow(clippy::unwrap_used)] // fixed test data

mod common;

use common::{limbs, random_q, solver, target_at, v7};
use dhm_core::ik::{ActiveSetQp, BoxQp, ClarabelQp, IkSettings, IkStatus, IkTarget, LinearRow, Mat7, QpBackend, TorsoPrism, Vec7, MAX_ROWS};
use dhm_core::math::{Real, UnitQuat, Vec3};
use rand::SeedableRng;

/// Projected gradient on the box, independent of both backends.
fn projected_gradient(h: &Mat7, f: &Vec7, lo: &Vec7, hi: &Vec7) -> Vec7 {
    let step = 1.0 / h.symmetric_eigenvalues().max();
    let mut x = Vec7::zeros();
    for _ in 0..200_000 {
        let xn = (x - (h * x + f) * step).sup(lo).inf(hi);
        if (xn - x).amax() < 1e-15 {
            break;
        }
        x = xn;
    }
    x
}

#[test]
fn clarabel_iteration_matches_projected_gradient_and_active_set() {
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings { max_step: 0.2, ..IkSettings::default() }, None);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut clarabel = ClarabelQp::new().unwrap();
    let mut active = ActiveSetQp::new();
    let mut active_bounds = 0;
    for _ in 0..10 {
        let q_target = random_q(&ik, &mut rng, 1.0);
        let target = target_at(&mut ik, &q_target);
        let start = random_q(&ik, &mut rng, 1.0);
        let qp = ik.iteration_qp(&target, start.as_slice()).unwrap();
        let a = clarabel.solve(&qp.h, &qp.f, &qp.lo, &qp.hi, &qp.rows).unwrap();
        let b = projected_gradient(&qp.h, &qp.f, &qp.lo, &qp.hi);
        let c = active.solve(&qp.h, &qp.f, &qp.lo, &qp.hi, &qp.rows).unwrap();
        assert!((a - b).amax() < 5e-5, "clarabel {a:?} vs projected gradient {b:?}");
        assert!((c - b).amax() < 1e-8, "active set {c:?} vs projected gradient {b:?}");
        active_bounds += (0..7).filter(|&i| (b[i] - qp.lo[i]).abs() < 1e-9 || (b[i] - qp.hi[i]).abs() < 1e-9).count();
    }
    assert!(active_bounds > 5, "no bounds active: the test would not see a bound error");
}

#[test]
fn qp_backends_agree_with_collision_rows() {
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings::default(), Some(TorsoPrism::default_for(dhm_core::Limb::RightArm)));
    let mut clarabel = ClarabelQp::new().unwrap();
    let mut active = ActiveSetQp::new();
    // Forearm near the chest, target across the body.
    let q = [0.2, -0.3, 1.0, 1.6, 0.0, 0.0, 0.0];
    let target = IkTarget::new(Vec3::new(0.1, 0.35, -0.3), UnitQuat::identity());
    let qp = ik.iteration_qp(&target, &q).unwrap();
    assert!(qp.rows[0].a.norm() > 0.0, "collision row not active");
    let a = clarabel.solve(&qp.h, &qp.f, &qp.lo, &qp.hi, &qp.rows).unwrap();
    let c = active.solve(&qp.h, &qp.f, &qp.lo, &qp.hi, &qp.rows).unwrap();
    assert!((a - c).amax() < 1e-6, "{a:?} vs {c:?}");
    for r in &qp.rows {
        assert!(r.a.dot(&a) <= r.b + 1e-7);
    }
}

#[test]
fn active_set_ends_when_the_step_is_at_round_off() {
    // An IK iteration QP without the posture row (H = AᵀA + λ²I, cond ~3e3) from the collision
    // sweep: from the working set's minimiser the KKT step is 1e-13, round-off, not zero. The
    // active-set solver must stop there (it looped to its iteration limit when it waited for a
    // step below 1e-13 · (1 + |x|)) and agree with Clarabel.
    let h_cols: [[Real; 7]; 7] = [
        [0.0744059572938752, -0.04234046222585067, -0.04996038792191161, 0.046066688131675, 0.0160281746149455, -0.011534811829016726, 0.013216956894434835],
        [
            -0.04234046222585067,
            0.15184257582306865,
            -0.028356800579528284,
            -0.10106815716464704,
            -0.0033581413437093113,
            0.020162795255519585,
            -0.014456209001499824,
        ],
        [
            -0.04996038792191161,
            -0.028356800579528284,
            0.12739703746910483,
            -0.002050315784720969,
            0.01425094711924297,
            0.01809500473437951,
            0.03440496154745145,
        ],
        [0.046066688131675, -0.10106815716464704, -0.002050315784720969, 0.13237527987395448, 0.008884419159215342, -0.040587257001167165, 0.01709853177735591],
        [
            0.0160281746149455,
            -0.0033581413437093113,
            0.01425094711924297,
            0.008884419159215342,
            0.025822533398531296,
            -0.0002730793299650892,
            0.022215474442777418,
        ],
        [
            -0.011534811829016726,
            0.020162795255519585,
            0.01809500473437951,
            -0.040587257001167165,
            -0.0002730793299650892,
            0.029077246962510402,
            -4.7700144118874414e-5,
        ],
        [
            0.013216956894434835,
            -0.014456209001499824,
            0.03440496154745145,
            0.01709853177735591,
            0.022215474442777418,
            -4.7700144118874414e-5,
            0.029000000000000012,
        ],
    ];
    let h = Mat7::from_fn(|i, j| h_cols[j][i]);
    let f = Vec7::from_row_slice(&[
        -0.04784073357458147,
        0.05595330775082712,
        0.028702080724434226,
        -0.05354620109935648,
        -2.339518512298312e-5,
        -0.00031200458305920796,
        -4.370306724413932e-5,
    ]);
    let lo = Vec7::from_row_slice(&[-0.0075622240047823475, -0.3, -0.3, -0.3, -0.3, -0.3, -0.3]);
    let hi = Vec7::from_row_slice(&[0.3, 0.3, 0.002616700655102777, 0.3, 0.2394987404160751, 0.3, 0.3]);
    let mut rows = [LinearRow::INACTIVE; MAX_ROWS];
    rows[0] = LinearRow {
        a: Vec7::from_row_slice(&[0.20136613330392183, -0.23640367227700265, -0.12137300267032054, 0.2263120930348684, 6.938893903907228e-18, -0.0, -0.0]),
        b: 0.0,
    };
    rows[1] = LinearRow { a: Vec7::from_row_slice(&[0.14273283425360184, -0.035705164879926546, -0.0, -0.0, -0.0, -0.0, -0.0]), b: 0.08347026625242504 };
    let a = ClarabelQp::new().unwrap().solve(&h, &f, &lo, &hi, &rows).unwrap();
    let mut active = ActiveSetQp::new();
    let c = active.solve(&h, &f, &lo, &hi, &rows).unwrap();
    assert!((a - c).amax() < 1e-8, "{a:?} vs {c:?}");
    assert!(active.last_iterations() < 10, "{} active-set iterations", active.last_iterations());
}

#[test]
fn both_backends_solve_the_same() {
    let l = &limbs()[0];
    let mut a = solver(l, IkSettings { qp_backend: QpBackend::Clarabel, ..IkSettings::default() }, None);
    let mut b = solver(l, IkSettings { qp_backend: QpBackend::ActiveSet, ..IkSettings::default() }, None);
    let target = target_at(&mut a, &v7([0.9, 0.3, 0.2, 1.0, 0.3, 0.2, -0.1]));
    let ra = a.solve(&target, None).unwrap();
    let rb = b.solve(&target, None).unwrap();
    assert_eq!(ra.status, IkStatus::Converged);
    assert_eq!(rb.status, IkStatus::Converged);
    assert!((ra.q - rb.q).amax() < 1e-4);
}
