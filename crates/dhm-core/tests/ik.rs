//! Tests of the limb IK: convergence, limits, reach, nullspace posture, STM natural
//! posture and mirroring, torso collision, continuity, bad input, settings (the QP backends:
//! `ik_qp.rs`).
#![allow(clippy::unwrap_used)] // fixed test data

mod common;

use common::{limbs, random_q, solver, target_at, v7, within_limits};
use dhm_core::ik::{stm, IkSettings, IkStatus, IkTarget, LimbIk, QpBackend, TorsoPrism, Vec7};
use dhm_core::math::{Real, UnitQuat, Vec3};
use dhm_core::spatial::SpatialTransform;
use dhm_core::{samples, FrameId};
use rand::{Rng, SeedableRng};

#[test]
fn random_reachable_targets_converge_within_limits() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    // Both backends: Clarabel (the reference) and the active set (the default).
    for (l, backend) in limbs().into_iter().flat_map(|l| [(l.clone(), QpBackend::Clarabel), (l, QpBackend::ActiveSet)]) {
        let mut ik = solver(&l, IkSettings { qp_backend: backend, ..IkSettings::default() }, None);
        let (n, mut converged, mut max_it) = (60, 0, 0);
        for _ in 0..n {
            let q_true = random_q(&ik, &mut rng, 0.9);
            let target = target_at(&mut ik, &q_true);
            // Start from a random posture about 0.5 rad away (a new target, not a tracking step).
            let start = (q_true + Vec7::from_fn(|_, _| rng.random_range(-0.5..0.5))).as_slice().to_vec();
            let r = ik.solve(&target, Some(&start)).unwrap();
            assert!(within_limits(&ik, &r.q), "{:?}: q left the limits: {:?}", l.kind, r.q);
            if r.status == IkStatus::Converged {
                converged += 1;
                max_it = max_it.max(r.iterations);
                assert!(r.position_error <= 1e-4 && r.orientation_error <= 1e-4);
                // Independent check of the reached pose by forward kinematics.
                let x = ik.forward(&r.q).0;
                assert!((x.translation - target.position).norm() <= 1.0001e-4);
            }
        }
        println!("{:?}: {converged}/{n} converged, max {max_it} iterations", l.kind);
        assert!(converged >= n * 9 / 10, "{:?} {backend:?}: only {converged}/{n} converged", l.kind);
        assert!(max_it <= 50);
    }
}

#[test]
fn out_of_reach_returns_closest_pose_and_status() {
    for l in limbs().into_iter().take(3) {
        let mut ik = solver(&l, IkSettings::default(), None);
        let (lu, lf) = ik.segment_lengths();
        let q0 = Vec7::zeros();
        let x0 = ik.forward(&q0).0;
        // 1.5 × the reach in front (arms) / below-front (legs), orientation as at q = 0.
        let dir = if l.kind.is_arm() { Vec3::new(1.0, 0.0, 0.0) } else { Vec3::new(0.5, 0.0, -1.0).normalize() };
        let target = IkTarget::new(dir * 1.5 * (lu + lf), x0.quaternion());
        let r = ik.solve(&target, Some(&[0.3, 0.1, 0.0, 0.5, 0.0, 0.0, 0.0])).unwrap();
        assert_eq!(r.status, IkStatus::OutOfReach, "{:?}", l.kind);
        assert!(within_limits(&ik, &r.q));
        // Closest pose: the limb is stretched towards the target.
        let (x, _, wrist) = ik.forward(&r.q);
        assert!(wrist.norm() > 0.98 * (lu + lf), "{:?}: not stretched: {}", l.kind, wrist.norm());
        assert!(wrist.normalize().dot(&dir) > 0.98, "{:?}: wrong direction", l.kind);
        let gap = (target.position - x.translation).norm();
        assert!((gap - r.position_error).abs() < 1e-9);
        assert!(gap < 1.5 * (lu + lf) - 0.9 * (lu + lf));
    }
}

fn arm_posture_distance(q: &Vec7, nat: &Vec7) -> Real {
    (0..4).map(|i| (q[i] - nat[i]).powi(2)).sum::<Real>().sqrt()
}

#[test]
fn posture_row_moves_in_the_nullspace_only() {
    let l = &limbs()[0];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let base = IkSettings { posture_tolerance: Some(1e-7), max_iterations: 400, ..IkSettings::default() };
    let mut with = solver(l, IkSettings { posture_weight: 0.05, ..base.clone() }, None);
    let mut without = solver(l, IkSettings { posture_weight: 0.0, ..base }, None);
    let mut closer = 0;
    let n = 20;
    for _ in 0..n {
        let q_true = random_q(&with, &mut rng, 0.5);
        let target = target_at(&mut with, &q_true);
        let start = (q_true + Vec7::from_fn(|_, _| rng.random_range(-0.1..0.1))).as_slice().to_vec();
        let a = with.solve(&target, Some(&start)).unwrap();
        let b = without.solve(&target, Some(&start)).unwrap();
        assert_ne!(a.status, IkStatus::OutOfReach);
        assert_eq!(b.status, IkStatus::Converged);
        // Same end-effector residual (both within tolerance) …
        assert!(a.position_error <= 1e-4 && b.position_error <= 1e-4 && a.orientation_error <= 1e-4);
        // … while the posture moved towards q_guess.
        let nat = with.natural_posture(&target).unwrap().unwrap();
        let (da, db) = (arm_posture_distance(&a.q, &nat), arm_posture_distance(&b.q, &nat));
        if da < db - 1e-3 {
            closer += 1;
        }
        assert!(da <= db + 1e-6, "posture further from q_guess with w3 > 0: {da} vs {db}");
    }
    assert!(closer >= n * 3 / 4, "posture row moved the posture closer in only {closer}/{n}");
}

#[test]
fn stm_matches_published_sanity_check() {
    // human.md §5.2: L_u = 30 cm, L_f = 27 cm, target R = 50 cm straight ahead.
    let a = stm::stm_angles(stm::StmVariant::PointingInTheDark, &Vec3::new(0.0, 50.0, 0.0));
    let deg = |x: Real| x.to_degrees();
    assert!((deg(a.upper_elevation) - 51.0).abs() < 0.05);
    assert!((deg(a.upper_yaw) - 13.2).abs() < 0.05);
    assert!((deg(a.fore_elevation) - 66.4).abs() < 0.05);
    assert!((deg(a.fore_yaw) + 10.0).abs() < 0.05);
    let w = a.upper_arm_direction() * 30.0 + a.forearm_direction() * 27.0;
    assert!((w.norm() - 47.8).abs() < 0.1, "{}", w.norm());
    assert!((w.z.atan2((w.x * w.x + w.y * w.y).sqrt()).to_degrees() + 9.7).abs() < 0.1);
    assert!((w.x.atan2(w.y).to_degrees() - 1.3).abs() < 0.1);
}

#[test]
fn stm_joint_mapping_reproduces_elbow_and_wrist() {
    // The analytic right-arm angles, run through the model's forward kinematics.
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings::default(), None);
    let (lu, lf) = ik.segment_lengths();
    for w in [Vec3::new(0.4, -0.1, -0.1), Vec3::new(0.3, 0.1, 0.05), Vec3::new(0.2, -0.25, -0.3)] {
        let hint = stm::stm_elbow(stm::StmVariant::PointingInTheDark, &w, lu, lf, 0.6, 1.0);
        if w.y < 0.0 {
            assert!(hint.y < 0.0, "the STM elbow of the right arm must be lateral (−y): {hint:?}");
        }
        let e = stm::swivel_elbow(&w, &hint, lu, lf).unwrap();
        let a = stm::right_arm_angles(&e, &w, lu, lf, 0.0);
        let q = v7([a[0], a[1], a[2], a[3], 0.0, 0.0, 0.0]);
        let (_, elbow, wrist) = ik.forward(&q);
        assert!((elbow - e).norm() < 1e-9, "elbow {elbow:?} vs {e:?}");
        assert!((wrist - w).norm() < 1e-9, "wrist {wrist:?} vs {w:?}");
    }
}

/// Targets whose natural (STM) posture has the forearm and wrist at 0: their orientation is
/// consistent with the STM swivel.
fn natural_targets(ik: &mut LimbIk) -> Vec<(IkTarget, Vec3)> {
    let (lu, lf) = ik.segment_lengths();
    let mut out = Vec::new();
    for x in [0.25, 0.35, 0.45] {
        for y in [-0.15, 0.0, 0.1] {
            for z in [-0.25, -0.1, 0.05] {
                let w = Vec3::new(x, y, z);
                let hint = stm::stm_elbow(stm::StmVariant::PointingInTheDark, &w, lu, lf, 0.6, 1.0);
                let e = stm::swivel_elbow(&w, &hint, lu, lf).unwrap();
                let a = stm::right_arm_angles(&e, &w, lu, lf, 0.0);
                let q = v7([a[0], a[1], a[2], a[3], 0.0, 0.0, 0.0]);
                if !within_limits(ik, &q) {
                    continue;
                }
                out.push((target_at(ik, &q), hint));
            }
        }
    }
    out
}

#[test]
fn natural_posture_follows_stm_and_mirrors() {
    let ls = limbs();
    let settings = IkSettings { posture_weight: 0.05, posture_tolerance: Some(1e-6), max_iterations: 400, ..IkSettings::default() };
    let mut right = solver(&ls[0], settings.clone(), None);
    let mut left = solver(&ls[1], settings, None);
    let targets = natural_targets(&mut right);
    assert!(targets.len() >= 20, "grid too small: {}", targets.len());
    let start = [0.6, 0.4, 0.3, 1.0, 0.0, 0.0, 0.0];
    let (mut worst, mut worst_raw): (Real, Real) = (0.0, 0.0);
    for (t, hint) in &targets {
        let r = right.solve(t, Some(&start)).unwrap();
        assert_eq!(r.status, IkStatus::Converged);
        let (_, elbow, _) = right.forward(&r.q);
        let stm_elbow = right.stm_elbow(t).unwrap().unwrap();
        assert!((stm_elbow - hint).norm() < 1e-12);
        // The STM elbow moved onto the circle of elbows that reach the wrist exactly.
        let (lu, lf) = right.segment_lengths();
        let wrist = right.forward(&r.q).2;
        let on_circle = stm::swivel_elbow(&wrist, &stm_elbow, lu, lf).unwrap();
        let d = (elbow - on_circle).norm();
        worst = worst.max(d);
        assert!(d < 0.02, "elbow {d} m from the STM swivel elbow");
        let raw = (elbow - stm_elbow).norm();
        worst_raw = worst_raw.max(raw);
        assert!(raw < 0.10, "elbow {raw} m from the STM elbow");
        // Mirrored target → mirrored posture: equal joint angles, mirrored elbow.
        let mt = IkTarget {
            position: Vec3::new(t.position.x, -t.position.y, t.position.z),
            orientation: nalgebra::Quaternion::new(t.orientation.w, -t.orientation.i, t.orientation.j, -t.orientation.k),
        };
        let rl = left.solve(&mt, Some(&start)).unwrap();
        assert_eq!(rl.status, IkStatus::Converged);
        assert!((rl.q - r.q).amax() < 2e-3, "left {:?} vs right {:?}", rl.q, r.q);
        let (_, el, _) = left.forward(&rl.q);
        assert!((el - Vec3::new(elbow.x, -elbow.y, elbow.z)).norm() < 2e-3);
    }
    println!("natural posture: {} targets, worst elbow distance to the STM swivel elbow {worst:.4} m, to the raw STM elbow {worst_raw:.4} m", targets.len());
}

/// Signed distance of a point to the box, written independently of the crate's.
fn box_distance(b: &TorsoPrism, p: &Vec3) -> Real {
    let d = (p - b.centre).abs() - b.half_extents;
    let outside = d.map(|v| v.max(0.0)).norm();
    outside + d.max().min(0.0)
}

/// The segment's distance to the box by brute force: a grid along the segment, then a ternary
/// search in the cells either side of the best grid point (the distance is convex along it).
fn brute_segment_distance(b: &TorsoPrism, p: &Vec3, q: &Vec3) -> Real {
    let f = |t: Real| box_distance(b, &(p + (q - p) * t));
    let m = 2000;
    let k = (0..=m).min_by(|&i, &j| f(i as Real / m as Real).total_cmp(&f(j as Real / m as Real))).unwrap();
    let (mut lo, mut hi) = (((k as Real - 1.0) / m as Real).max(0.0), ((k as Real + 1.0) / m as Real).min(1.0));
    for _ in 0..100 {
        let (t1, t2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if f(t1) <= f(t2) {
            hi = t2;
        } else {
            lo = t1;
        }
    }
    f(0.5 * (lo + hi)).min(f(k as Real / m as Real))
}

/// The closed-form segment–box distance against brute force, on random segments around the
/// torso: general ones, parallel to a face or an axis, in a face's plane, degenerate (a point),
/// inside, and crossing the box.
#[test]
fn segment_distance_matches_brute_force() {
    let b = TorsoPrism::default_for(dhm_core::Limb::RightArm);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let around = |rng: &mut rand_chacha::ChaCha8Rng, s: Real| b.centre + Vec3::from_fn(|i, _| s * rng.random_range(-1.0..1.0) * (b.half_extents[i] + 0.3));
    let mut worst: Real = 0.0;
    for k in 0..3000 {
        let (mut p, mut q) = (around(&mut rng, 1.0), around(&mut rng, 1.0));
        let i = (k / 8) % 3;
        match k % 8 {
            1 => q[i] = p[i],
            2 => q = p,
            3 => (q[i], q[(i + 1) % 3]) = (p[i], p[(i + 1) % 3]),
            4 => (p[i], q[i]) = (b.centre[i] + b.half_extents[i], b.centre[i] + b.half_extents[i]),
            5 => (p, q) = (around(&mut rng, 0.2), around(&mut rng, 0.2)),
            6 => (p[i], q[i]) = (b.centre[i] - b.half_extents[i], b.centre[i] + b.half_extents[i] + 0.01),
            _ => {}
        }
        let (d, t, n) = b.segment_distance(&p, &q);
        let reference = brute_segment_distance(&b, &p, &q);
        let c = p + (q - p) * t;
        assert!((0.0..=1.0).contains(&t), "segment {k}: t = {t}");
        assert!((d - box_distance(&b, &c)).abs() < 1e-15, "segment {k}: distance {d} is not the closest point's");
        assert_eq!((d, n), b.signed_distance(&c), "segment {k}: gradient");
        assert!((d - reference).abs() < 1e-12, "segment {k} {p:?} → {q:?}: {d} (t = {t}), brute force {reference}");
        worst = worst.max((d - reference).abs());
    }
    println!("segment distance: worst difference to brute force {worst:.1e} m");
}

fn forearm_distance(ik: &mut LimbIk, q: &Vec7, b: &TorsoPrism) -> Real {
    let (_, e, w) = ik.forward(q);
    (0..=50).map(|i| box_distance(b, &(e + (w - e) * (i as Real / 50.0)))).fold(Real::INFINITY, Real::min)
}

fn collision_sweep(with_torso: bool) -> (Real, usize) {
    let l = &limbs()[0];
    let torso = TorsoPrism::default_for(dhm_core::Limb::RightArm);
    let mut ik = solver(l, IkSettings::default(), with_torso.then_some(torso));
    let x0 = ik.forward(&v7([0.3, 0.0, 0.8, 1.2, 0.0, 0.0, 0.0])).0;
    let mut min_d = Real::INFINITY;
    let mut n = 0;
    // Hand targets across the body and behind the torso, visited as a warm-started sweep.
    for zi in 0..4 {
        for yi in 0..8 {
            for xi in 0..6 {
                let p = Vec3::new(-0.25 + 0.1 * xi as Real, -0.05 + 0.06 * yi as Real, -0.45 + 0.12 * zi as Real);
                let r = ik.solve(&IkTarget::new(p, x0.quaternion()), None).unwrap();
                assert!(within_limits(&ik, &r.q));
                let d = forearm_distance(&mut ik, &r.q, &torso);
                min_d = min_d.min(d);
                n += 1;
            }
        }
    }
    (min_d, n)
}

/// The solver keeps the kinematics of its last evaluation for the next one at the same q (a
/// warm-started call starts where the last ended): a warm-started sweep, with `forward` at
/// other postures in between, gives exactly what a fresh solver gives from the same start.
#[test]
fn warm_started_solves_equal_fresh_solves() {
    for l in limbs() {
        let torso = l.kind.is_arm().then(|| TorsoPrism::default_for(l.kind));
        let mut ik = solver(&l, IkSettings::default(), torso);
        let x0 = ik.forward(&v7([0.3, 0.0, 0.8, 1.2, 0.0, 0.0, 0.0])).0;
        let mut q = *ik.q_ref();
        for i in 0..24 {
            let s = i as Real / 24.0;
            let p = x0.translation + Vec3::new(0.1 * (6.0 * s).sin(), 0.15 * s, -0.1 * (4.0 * s).cos());
            let target = IkTarget::new(p, x0.quaternion());
            if i % 5 == 4 {
                ik.forward(&v7([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]));
            }
            let warm = ik.solve(&target, Some(q.as_slice())).unwrap();
            let fresh = solver(&l, IkSettings::default(), torso).solve(&target, Some(q.as_slice())).unwrap();
            assert_eq!(warm, fresh, "{:?}, target {i}", l.kind);
            q = warm.q;
        }
    }
}

#[test]
fn collision_sweep_never_enters_the_torso() {
    let (min_d, n) = collision_sweep(true);
    println!("collision sweep: {n} targets, minimum elbow/forearm distance to the torso {min_d:.4} m");
    assert!(min_d >= 0.0, "elbow or forearm inside the torso prism: {min_d} m");
    // The sweep does press against the torso.
    assert!(min_d < 0.05, "sweep never came close to the torso ({min_d} m)");
    // Without the prism the same sweep penetrates, so the test can fail.
    let (free, _) = collision_sweep(false);
    assert!(free < 0.0, "sweep without collision avoidance did not penetrate ({free} m)");
}

#[test]
fn circle_tracking_is_continuous() {
    // A 0.05 m circle in the frontal plane at 1 Hz, sampled at 1 kHz, warm started.
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings::default(), Some(TorsoPrism::default_for(dhm_core::Limb::RightArm)));
    // Centre and hand orientation from the natural (STM) posture with the wrist at 0.
    let (lu, lf) = ik.segment_lengths();
    let w = Vec3::new(0.35, -0.1, -0.15);
    let e = stm::swivel_elbow(&w, &stm::stm_elbow(stm::StmVariant::PointingInTheDark, &w, lu, lf, 0.6, 1.0), lu, lf).unwrap();
    let a = stm::right_arm_angles(&e, &w, lu, lf, 0.0);
    let q0 = [a[0], a[1], a[2], a[3], 0.0, 0.0, 0.0];
    let x0 = ik.forward(&v7(q0)).0;
    let centre = x0.translation;
    let at = |t: Real| {
        let (s, c) = (2.0 * std::f64::consts::PI * t).sin_cos();
        IkTarget::new(centre + Vec3::new(0.0, 0.05 * (c - 1.0), 0.05 * s), x0.quaternion())
    };
    let mut prev = ik.solve(&at(0.0), Some(&q0)).unwrap().q;
    let (mut max_jump, mut max_it): (Real, usize) = (0.0, 0);
    for k in 1..=2000 {
        let r = ik.solve(&at(k as Real * 1e-3), None).unwrap();
        assert_eq!(r.status, IkStatus::Converged, "step {k}: {r:?}");
        max_jump = max_jump.max((r.q - prev).amax());
        max_it = max_it.max(r.iterations);
        prev = r.q;
    }
    println!("circle: max joint step {max_jump:.5} rad per ms, max {max_it} iterations");
    // Hand speed 0.31 m/s; bound 5 mrad per 1 ms step (5 rad/s).
    assert!(max_jump < 5e-3, "jump of {max_jump} rad between steps");
}

#[test]
fn malformed_input_is_an_error() {
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings::default(), None);
    let good = target_at(&mut ik, &v7([0.5, 0.2, 0.0, 1.0, 0.0, 0.0, 0.0]));
    let nan = IkTarget { position: Vec3::new(0.1, Real::NAN, 0.0), ..good };
    let e = ik.solve(&nan, None).unwrap_err();
    assert!(e.to_string().contains("target position at index 1"), "{e}");
    let bad_q = IkTarget { orientation: good.orientation * 1.01, ..good };
    let e = ik.solve(&bad_q, None).unwrap_err();
    assert!(e.to_string().contains("quaternion has norm"), "{e}");
    let e = ik.solve(&good, Some(&[0.0; 6])).unwrap_err();
    assert!(e.to_string().contains("expected length 7, got 6"), "{e}");
    let e = ik.solve(&good, Some(&[0.0, 0.0, Real::INFINITY, 0.0, 0.0, 0.0, 0.0])).unwrap_err();
    assert!(e.to_string().contains("q_start at index 2"), "{e}");
    let e = LimbIk::new(&l.model, FrameId(99), dhm_core::Limb::RightArm, IkSettings::default(), None).err().unwrap();
    assert!(e.to_string().contains("frame index 99"), "{e}");
    let e = LimbIk::new(&l.model, l.tip, dhm_core::Limb::LeftArm, IkSettings::default(), None).err().unwrap();
    assert!(e.to_string().contains("CONVENTIONS.md"), "{e}");
    let tree = samples::random_tree(5, 1);
    let e = LimbIk::new(&tree, FrameId(0), dhm_core::Limb::RightArm, IkSettings::default(), None).err().unwrap();
    assert!(e.to_string().contains("expected length 7"), "{e}");
    let e = LimbIk::new(&l.model, l.tip, dhm_core::Limb::RightArm, IkSettings { damping: -1.0, ..IkSettings::default() }, None).err().unwrap();
    assert!(e.to_string().contains("damping must be"), "{e}");
    // A slightly non-unit quaternion within tolerance is accepted.
    let ok = IkTarget { orientation: good.orientation * (1.0 + 1e-8), ..good };
    assert!(ik.solve(&ok, None).is_ok());
}

#[test]
fn settings_load_from_toml() {
    let s = IkSettings::from_toml_str("position_tolerance = 5e-5\nstm_variant = \"accurate_pointing\"\nqp_backend = \"clarabel\"").unwrap();
    assert_eq!(s.position_tolerance, 5e-5);
    assert_eq!(s.stm_variant, stm::StmVariant::AccuratePointing);
    assert_eq!(s.qp_backend, QpBackend::Clarabel);
    assert_eq!(s.damping, IkSettings::default().damping);
    let e = IkSettings::from_toml_str("posture_wieght = 1.0").unwrap_err();
    assert!(e.to_string().contains("unknown field"), "{e}");
    let f = IkSettings::from_data_file_str("[subject]\nmass = 80.0\n[ik]\nmax_iterations = 7\n").unwrap();
    assert_eq!(f.max_iterations, 7);
    let rt = IkSettings::from_toml_str(&toml::to_string(&IkSettings::default()).unwrap()).unwrap();
    assert_eq!(rt, IkSettings::default());
}

#[test]
fn solve_in_world_matches_base_frame() {
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings::default(), None);
    let t = target_at(&mut ik, &v7([0.7, 0.3, 0.1, 1.1, 0.2, 0.1, 0.0]));
    let world_from_base = SpatialTransform::from_quaternion(&UnitQuat::from_euler_angles(0.1, -0.2, 0.3), Vec3::new(0.2, -0.1, 1.2));
    let tw = IkTarget::new(world_from_base.transform_point(&t.position), world_from_base.quaternion() * UnitQuat::new_normalize(t.orientation));
    let start = [0.0; 7];
    let a = ik.solve(&t, Some(&start)).unwrap();
    let b = ik.solve_in_world(&world_from_base, &tw, Some(&start)).unwrap();
    assert_eq!(a.status, IkStatus::Converged);
    assert!((a.q - b.q).amax() < 1e-6);
}

#[test]
fn human_limbs_reach_random_targets() {
    use dhm_core::anthropometry::HumanModel;
    let human = HumanModel::builtin_male().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
    for chain in human.limbs() {
        let sub = human.model.subtree(chain.root_body).unwrap();
        let tip_name = &human.model.frames()[chain.tip_frame.0].name;
        let tip = sub.model.frame_id(tip_name).unwrap();
        let kind = chain.limb;
        let torso = kind.is_arm().then(|| TorsoPrism::default_for(kind));
        let mut ik = LimbIk::new(&sub.model, tip, kind, IkSettings::default(), torso).unwrap();
        let (n, mut converged) = (30, 0);
        for _ in 0..n {
            let q_true = random_q(&ik, &mut rng, 0.8);
            let target = target_at(&mut ik, &q_true);
            let start = (q_true + Vec7::from_fn(|_, _| rng.random_range(-0.3..0.3))).as_slice().to_vec();
            let r = ik.solve(&target, Some(&start)).unwrap();
            assert!(within_limits(&ik, &r.q));
            converged += usize::from(r.status == IkStatus::Converged);
        }
        println!("human {kind:?}: {converged}/{n} converged");
        assert!(converged >= n * 8 / 10, "{kind:?}: {converged}/{n}");
    }
}

#[test]
fn pose_has_priority_over_a_posture_that_presses_against_a_constraint() {
    // Reachable targets (from arm poses clear of the prism by more than its margin) whose
    // natural posture puts the forearm inside the prism: the posture row then pulls the arm
    // against a binding collision row (or a bound). Warm-started calls, as a pilot tracking a
    // stick, must still end Converged, with the pose within tolerance and the forearm outside
    // the prism; most end pressed onto the prism's margin, so the posture row did act, and
    // without an iteration spent undoing a posture move into the row.
    let l = &limbs()[0];
    let torso = TorsoPrism::default_for(dhm_core::Limb::RightArm);
    let s = IkSettings::default();
    let mut ik = solver(l, s.clone(), Some(torso));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut cases, mut pressed, mut calls, mut iterations) = (0, 0, 0, 0);
    for _ in 0..40000 {
        if cases == 25 {
            break;
        }
        let q_true = random_q(&ik, &mut rng, 0.8);
        let d0 = forearm_distance(&mut ik, &q_true, &torso);
        if !(s.collision_margin + 0.002..s.collision_margin + 0.02).contains(&d0) {
            continue;
        }
        let target = target_at(&mut ik, &q_true);
        let Some(nat) = ik.natural_posture(&target).unwrap() else { continue };
        if forearm_distance(&mut ik, &nat, &torso) > 0.0 {
            continue;
        }
        cases += 1;
        let mut r = ik.solve(&target, Some(q_true.as_slice())).unwrap();
        for call in 0..300 {
            // The hand drifts by up to 1 mm, so that every call iterates (and the posture row acts).
            let drift = Vec3::new(1e-3 * (0.1 * call as Real).sin(), 0.0, 0.0);
            r = ik.solve(&IkTarget { position: target.position + drift, ..target }, None).unwrap();
            calls += 1;
            iterations += r.iterations;
            assert_eq!(r.status, IkStatus::Converged, "case {cases}, call {call}: {r:?}");
            assert!(r.position_error <= s.position_tolerance && r.orientation_error <= s.orientation_tolerance);
            assert!(forearm_distance(&mut ik, &r.q, &torso) >= 0.0, "case {cases}: forearm inside the prism");
        }
        // The posture was pulled until the collision row held it (at the margin).
        if forearm_distance(&mut ik, &r.q, &torso) < s.collision_margin + 2e-3 {
            pressed += 1;
        }
    }
    let per_call = iterations as Real / calls as Real;
    println!("posture blocked by the torso: {cases} targets, {pressed} ended on the prism's margin, {per_call:.2} iterations per call");
    assert!(cases >= 10, "only {cases} targets with the natural posture inside the prism");
    assert!(pressed * 2 >= cases, "the posture row pressed the forearm onto the margin in only {pressed}/{cases}");
    // The posture's move stops where the row binds, so a call does not give up pose for
    // posture and then close it again (0.78 iterations per call when it did, 0.43 now).
    assert!(per_call < 0.6, "{per_call:.2} iterations per call: the posture row pulls against the binding row");
}

#[test]
fn a_target_beyond_any_reach_is_an_error_not_an_infinite_error() {
    // Fuzz regression fuzz/regressions/ik/target_1e308: a finite target at ~1e308 m gave a result
    // with position_error = inf. Targets farther than MAX_TARGET_DISTANCE_M are rejected.
    let l = &limbs()[0];
    let mut ik = solver(l, IkSettings::default(), None);
    for p in [Vec3::new(1e308, -1e308, 0.0), Vec3::new(0.0, 0.0, 2.0 * dhm_core::ik::MAX_TARGET_DISTANCE_M)] {
        let e = ik.solve(&IkTarget::new(p, UnitQuat::identity()), None).unwrap_err();
        assert!(matches!(e, dhm_core::IkError::TargetTooFar { .. }) && e.to_string().contains("beyond"), "{e}");
    }
    // A far but representable target is still a status, with finite errors.
    let r = ik.solve(&IkTarget::new(Vec3::new(0.0, 0.0, 1e3), UnitQuat::identity()), None).unwrap();
    assert_eq!(r.status, IkStatus::OutOfReach);
    assert!(r.position_error.is_finite() && r.position_error > 900.0);
}
