//! The `Human` in closed loop: posture holding, tracking, the reaction-time argument,
//! adaptive impedance in a divergent force field, torque limits, save/restore and bad input, and
//! building it (`Human::builder`).
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm_core::anthropometry::{BodyData, HumanModel, Limb, Subject};
use dhm_core::math::{Real, Vec3};
use dhm_core::spatial::{Force, SpatialTransform};
use dhm_core::{BaseMotion, ControlParams, ExternalWrench, Human, HumanError, IkSettings, Integrator, SeatMotion, StepInputs};

const G: Vec3 = Vec3::new(0.0, 0.0, -9.81);
const DT: Real = 1e-3;

fn human(params: ControlParams) -> Human {
    let mut h = Human::builder().control(params).build().unwrap();
    h.reset(&SeatMotion::at_rest(G));
    h
}

/// Rest targets: where the four tips are in the seated posture (seat frame). The human then
/// settles for 1 s on them (the IK's posture row first moves the arms in their nullspace
/// towards the natural posture).
fn rest_targets(h: &mut Human) -> [Option<SpatialTransform>; 4] {
    let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G))).unwrap();
    let t: Vec<_> = out.limbs.iter().map(|l| Some(l.tip_pose)).collect();
    let t = [t[0], t[1], t[2], t[3]];
    for _ in 0..1000 {
        h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(t)).unwrap();
    }
    t
}

fn arm_dofs(h: &Human) -> [usize; 7] {
    h.human_model().limb(Limb::RightArm).dofs
}

#[test]
fn seated_human_holds_its_posture_for_10_s() {
    let mut h = human(ControlParams::default());
    let targets = rest_targets(&mut h);
    let mut max_drift: Real = 0.0;
    let mut max_defl: Real = 0.0;
    for _ in 0..10_000 {
        let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets)).unwrap();
        for (l, t) in out.limbs.iter().zip(&targets) {
            max_drift = max_drift.max((l.tip_pose.translation - t.unwrap().translation).norm());
        }
        max_defl = max_defl.max(out.deflection.amax());
    }
    // Bound: 5 mm end-effector drift and 0.02 rad joint deflection over 10 s.
    assert!(max_drift < 5e-3, "end-effector drift {max_drift} m");
    assert!(max_defl < 0.02, "joint deflection {max_defl} rad");
}

#[test]
fn hand_follows_a_10_cm_circle_at_half_a_hertz() {
    let mut h = human(ControlParams::default());
    let mut targets = rest_targets(&mut h);
    let centre = targets[0].unwrap();
    let mut max_err: Real = 0.0;
    let mut last_target = centre;
    for k in 0..4000 {
        let t = k as Real * DT;
        let phase = 2.0 * std::f64::consts::PI * 0.5 * t;
        // Circle of radius 0.1 m about the rest point in the seat's y–z plane; the radius is
        // ramped in over 0.5 s so that the target starts at the hand.
        let ramp = (t / 0.5).min(1.0);
        let offset = Vec3::new(0.0, 0.1 * ramp * phase.sin(), 0.1 * ramp * phase.cos());
        let target = SpatialTransform { translation: centre.translation + offset, ..centre };
        targets[0] = Some(target);
        let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets)).unwrap();
        if t > 1.0 {
            max_err = max_err.max((out.limbs[0].tip_pose.translation - last_target.translation).norm());
        }
        last_target = target;
    }
    // Bound: 3 cm, i.e. the hand lags a target moving at 0.31 m/s by less than 0.1 s (the
    // reference filter's 2/ω_r = 50 ms plus the PD loop).
    assert!(max_err < 0.03, "tracking error {max_err} m");
}

/// Peak deflection of the joints that carry the arm against the vertical acceleration
/// (shoulder flexion and elbow flexion) after a step in the seat's acceleration. The other arm
/// joints are left out: as the torso sways, the IK's posture row re-configures the arm in its
/// nullspace, which moves q_ref of shoulder rotation and pronation independently of T_r.
fn peak_arm_deflection_after_seat_step(t_r: Real) -> Real {
    let mut h = human(ControlParams { reaction_time_s: t_r, ..ControlParams::default() });
    let targets = rest_targets(&mut h);
    let dofs = [h.model().dof_index("r_shoulder_flex").unwrap(), h.model().dof_index("r_elbow_flex").unwrap()];
    // The seat accelerates upward by 5 m/s² at t = 0 (specific force 14.81 m/s² up).
    let seat = SeatMotion::from_acceleration(Vec3::zeros(), Vec3::zeros(), Vec3::new(0.0, 0.0, 5.0), G);
    let mut peak: Real = 0.0;
    for _ in 0..800 {
        let out = h.step(DT, &StepInputs::new(seat).with_targets(targets)).unwrap();
        for &d in &dofs {
            peak = peak.max(out.deflection[d].abs());
        }
    }
    peak
}

#[test]
fn deflection_after_a_seat_step_grows_with_reaction_time() {
    let d: Vec<Real> = [0.2, 0.1, 0.05, 0.0].iter().map(|&t| peak_arm_deflection_after_seat_step(t)).collect();
    assert!(d[0] > d[1] && d[1] > d[2] && d[2] > d[3], "peaks for T_r = 0.2, 0.1, 0.05, 0: {d:?}");
    assert!(d[3] < 0.25 * d[1], "T_r → 0 removes most of the deflection: {d:?}");
}

/// Divergent field: F = k (p − p_ref) at the grip, for `field_s` seconds, then off.
fn divergent_field_run(params: ControlParams, k_field: Real, field_s: Real, total_s: Real) -> (Real, (Real, Real), (Real, Real)) {
    let mut h = human(params);
    let targets = rest_targets(&mut h);
    let grip = h.model().frame_id("r_grip").unwrap();
    let p_ref = targets[0].unwrap().translation;
    let mut max_dev_field: Real = 0.0;
    let mut ka_at_off = (0.0, 0.0);
    let mut ka_end = (0.0, 0.0);
    let mut p = p_ref;
    let n = (total_s / DT) as usize;
    for k in 0..n {
        let t = k as Real * DT;
        let on = t < field_s;
        // A tiny push starts the divergence deterministically.
        // The field acts within 0.1 m of the reference; beyond, its force stays at k·0.1 m.
        let mut dev = p - p_ref + Vec3::new(0.0, 0.0, 1e-3);
        if dev.norm() > 0.1 {
            dev *= 0.1 / dev.norm();
        }
        let w = if on { vec![ExternalWrench { frame: grip, wrench: Force::new(Vec3::zeros(), dev * k_field) }] } else { vec![] };
        let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets).with_wrenches(&w)).unwrap();
        p = out.limbs[0].tip_pose.translation;
        let ka = (out.limbs[0].k_a.norm(), out.limbs[0].d_a.norm());
        if on {
            max_dev_field = max_dev_field.max((p - p_ref).norm());
            ka_at_off = ka;
        }
        ka_end = ka;
    }
    (max_dev_field, ka_at_off, ka_end)
}

#[test]
fn adaptive_impedance_holds_the_hand_in_a_divergent_field_and_forgets_afterwards() {
    let k_field = 400.0; // N/m, above the fixed PD's end-point stiffness
    let fixed = ControlParams { learning_p: 0.0, learning_d: 0.0, ..ControlParams::default() };
    let (dev_fixed, _, _) = divergent_field_run(fixed, k_field, 3.0, 3.0);
    let (dev_adapt, ka_off, ka_end) = divergent_field_run(ControlParams::default(), k_field, 3.0, 9.0);
    assert!(dev_fixed > 0.05, "fixed PD should let the hand drift away: {dev_fixed} m");
    // The adaptive controller keeps the hand inside the field's 0.1 m radius, at a quarter of
    // the fixed PD's excursion at most.
    assert!(dev_adapt < 0.25 * dev_fixed && dev_adapt < 0.1, "adaptive: {dev_adapt} m vs fixed {dev_fixed} m");
    assert!(ka_off.0 > 0.0 && ka_end.0 < 0.5 * ka_off.0, "K_a should decay after the field: {} → {}", ka_off.0, ka_end.0);
    // D_a forgets more slowly: Q_D ∝ D = (2ζ/ω) K, a sixth of Q_P at the default gains.
    assert!(ka_off.1 > 0.0 && ka_end.1 < 0.8 * ka_off.1, "D_a should decay after the field: {} → {}", ka_off.1, ka_end.1);
}

/// Peak |utilisation| of each arm joint, its peak |deflection| [rad] while the full load is held
/// (t ≥ 1.1 s), and the worst excess over a limit, under a
/// downward hand load of `load_n` ramped in from t = 0.1 s to 1.1 s and held to 3 s.
fn hand_load_run(strength: Real, load_n: Real) -> ([Real; 7], [Real; 7], Real) {
    let mut h = human(ControlParams { strength, ..ControlParams::default() });
    let targets = rest_targets(&mut h);
    // The load acts on the hand through the wrist centre (the hand body's origin, on the
    // forearm axis), so that it loads the shoulder and elbow rather than the weak forearm
    // rotation: a force at r_grip with the moment that moves its line of action to the wrist.
    let grip = h.model().frame_id("r_grip").unwrap();
    let gf = h.model().frame(grip).body_from_frame;
    let wrist_in_grip = -(gf.rotation.transpose() * gf.translation);
    let dofs = arm_dofs(&h);
    let (lo, hi) = h.model().torque_limits();
    let mut util = [0.0; 7];
    let mut defl = [0.0; 7];
    let mut worst_excess: Real = Real::NEG_INFINITY;
    let mut tip_rot = targets[0].unwrap().rotation;
    for k in 0..3000 {
        // Ramped in over 1 s from t = 0.1 s, so that the reaction-time transient stays small.
        let f = load_n * ((k as Real * DT - 0.1) / 1.0).clamp(0.0, 1.0);
        let force = Vec3::new(0.0, 0.0, -f);
        let r = tip_rot * wrist_in_grip;
        let w = [ExternalWrench { frame: grip, wrench: Force::new(r.cross(&force), force) }];
        let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets).with_wrenches(&w)).unwrap();
        tip_rot = out.limbs[0].tip_pose.rotation;
        for (j, &d) in dofs.iter().enumerate() {
            util[j] = Real::max(util[j], out.utilisation[d].abs());
            if k as Real * DT >= 1.1 {
                defl[j] = Real::max(defl[j], out.deflection[d].abs());
            }
            worst_excess = worst_excess.max(out.tau[d] - strength * hi[d]).max(strength * lo[d] - out.tau[d]);
        }
    }
    (util, defl, worst_excess)
}

/// The downward hand load that needs the fraction `util` of full strength at the most loaded arm joint to be
/// held statically in the rest posture (RNEA with the load as an external wrench).
fn load_for_static_utilisation(util: Real) -> Real {
    let mut h = human(ControlParams::default());
    rest_targets(&mut h);
    let q = h.state().x.rows(0, h.model().nv()).into_owned();
    let model = h.model().clone();
    let dofs = arm_dofs(&h);
    let grip = model.frame_id("r_grip").unwrap();
    let mut data = model.make_data();
    let base = BaseMotion::fixed(G);
    let z = dhm_core::math::DVec::zeros(model.nv());
    dhm_core::algo::forward_kinematics(&model, &mut data, &base, &q).unwrap();
    let fr = model.frame(grip);
    let world_from_body = data.world_from_body[fr.body.0];
    // Through the wrist centre, the hand body's origin (as in `hand_load_run`).
    let grip_in_world = world_from_body.translation;
    let (lo, hi) = model.torque_limits();
    let mut max_util = |f: Real| {
        let mut fext = vec![Force::zero(); model.num_bodies()];
        fext[fr.body.0] = world_from_body.inv_act_force(&Force::at_point(Vec3::new(0.0, 0.0, -f), grip_in_world));
        let tau = dhm_core::algo::rnea(&model, &mut data, &base, &q, &z, &z, Some(&fext)).unwrap();
        dofs.iter().map(|&d| if tau[d] >= 0.0 { tau[d] / hi[d] } else { tau[d] / lo[d] }).fold(0.0, Real::max)
    };
    let (mut a, mut b) = (0.0, 1000.0);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if max_util(m) < util {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

#[test]
fn reduced_strength_saturates_under_a_load_full_strength_holds() {
    let load = load_for_static_utilisation(0.9);
    let (u_full, d_full, x_full) = hand_load_run(1.0, load);
    let (u_weak, d_weak, x_weak) = hand_load_run(0.8, load);
    let max = |u: &[Real; 7]| u.iter().copied().fold(0.0, Real::max);
    assert!(max(&u_full) < 1.0, "full strength holds the load: utilisation {u_full:?}");
    // A joint saturates at strength 0.8, and it is deflected further than at full strength.
    let j = (0..7).find(|&j| (u_weak[j] - 1.0).abs() < 1e-12).expect("a joint saturates at strength 0.8");
    assert!(d_weak[j] > 1.25 * d_full[j], "joint {j}: deflection {} rad vs {} rad", d_weak[j], d_full[j]);
    assert!(x_full <= 1e-12 && x_weak <= 1e-12, "limits never exceeded");
}

#[test]
fn restored_state_reproduces_the_run_bit_for_bit() {
    let mut h = human(ControlParams::default());
    let targets = rest_targets(&mut h);
    let seat =
        SeatMotion { angular_velocity: Vec3::new(0.1, -0.2, 0.05), angular_acceleration: Vec3::new(1.0, 0.5, 0.0), specific_force: Vec3::new(0.5, 3.0, 9.81) };
    for _ in 0..100 {
        h.step(DT, &StepInputs::new(seat).with_targets(targets)).unwrap();
    }
    let saved = serde_json::to_string(h.state()).unwrap();
    let bits = |h: &Human| h.state().x.iter().chain(h.state().q_ik.iter()).map(|x| x.to_bits()).collect::<Vec<_>>();
    let mut a = Vec::new();
    for _ in 0..200 {
        let tau = h.step(DT, &StepInputs::new(seat).with_targets(targets)).unwrap().tau.clone();
        a.push((bits(&h), tau));
    }
    let mut h2 = human(ControlParams::default());
    h2.set_state(serde_json::from_str(&saved).unwrap()).unwrap();
    for (k, (state_a, tau_a)) in a.iter().enumerate() {
        let tau_b = h2.step(DT, &StepInputs::new(seat).with_targets(targets)).unwrap().tau.clone();
        assert!(tau_a.iter().zip(tau_b.iter()).all(|(x, y)| x.to_bits() == y.to_bits()), "τ differs at step {k}");
        assert!(*state_a == bits(&h2), "the whole state (q, v, filters, K_a, D_a, q_ik) differs at step {k}");
    }
}

/// Where the right hand is relative to its target after 4 s under a 30 N force to its left
/// (+y, ramped in over the first second), with the feed-forward sensing `sensed(force)` instead
/// of the measured wrench when `Some` (seat axes, m).
fn sideways_load_hand_offset(sensed: impl Fn(&Force) -> Option<Force>) -> Vec3 {
    let mut h = human(ControlParams::default());
    let targets = rest_targets(&mut h);
    let grip = h.model().frame_id("r_grip").unwrap();
    let mut offset = Vec3::zeros();
    for k in 0..4000 {
        let f = Force::new(Vec3::zeros(), Vec3::new(0.0, 30.0 * (k as Real * DT).min(1.0), 0.0));
        let w = [ExternalWrench { frame: grip, wrench: f }];
        let out =
            h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets).with_wrenches(&w).with_sensed([sensed(&f), None, None, None])).unwrap();
        offset = out.limbs[0].tip_pose.translation - targets[0].unwrap().translation;
    }
    offset
}

#[test]
fn the_feed_forward_compensates_the_wrench_it_senses() {
    // Measured, or the same wrench given as sensed (seat axes, about the tip): the feed-forward
    // cancels the load and the arm holds its pose.
    let measured = sideways_load_hand_offset(|_| None);
    let given = sideways_load_hand_offset(|f| Some(*f));
    // (The same up to rounding, carried through 4000 closed-loop steps.)
    assert!((measured - given).norm() < 1e-7, "measured {measured:?} m vs given {given:?} m");
    assert!(measured.norm() < 0.005, "compensated load: the hand is {} m off", measured.norm());
    // Sensing nothing leaves the load to the PD and adaptive terms: the arm gives way, to the left.
    let unsensed = sideways_load_hand_offset(|_| Some(Force::zero()));
    assert!(unsensed.y > 0.02 && unsensed.y > 10.0 * measured.norm(), "uncompensated: {unsensed:?} m");
    // Sensing twice the load over-compensates: the arm pushes the hand to the right, against it.
    let twice = sideways_load_hand_offset(|f| Some(*f * 2.0));
    assert!(twice.y < -0.02, "over-compensated: {twice:?} m");
}

#[test]
fn a_nan_seat_acceleration_names_the_quantity_and_index_and_a_bad_dt_names_dt() {
    let mut h = human(ControlParams::default());
    let before = h.state().clone();
    let mut seat = SeatMotion::at_rest(G);
    seat.angular_acceleration.y = f64::NAN;
    match h.step(DT, &StepInputs::new(seat)).unwrap_err() {
        HumanError::NonFinite(e) => {
            assert_eq!((e.quantity.as_ref(), e.index, &e.entry), ("seat angular acceleration", 1, &None), "{e}");
            assert_eq!(e.to_string(), "non-finite value in seat angular acceleration at index 1");
        }
        e => panic!("not a non-finite error: {e:?}"),
    }
    for dt in [0.0, -DT, f64::NAN, f64::INFINITY] {
        match h.step(dt, &StepInputs::new(SeatMotion::at_rest(G))).unwrap_err() {
            HumanError::InvalidInput(e) => {
                assert_eq!(e.argument, "dt", "{e}");
                assert!(e.to_string().starts_with("dt: the time step must be finite and > 0") && e.to_string().ends_with(&format!("got {dt}")), "{e}");
            }
            e => panic!("dt = {dt}: not an invalid-input error: {e:?}"),
        }
    }
    assert_eq!(h.state(), &before);
    // A state entry is named beside its index.
    let mut bad = before.clone();
    let i = bad.x.len() / 2;
    bad.x[i] = f64::NEG_INFINITY;
    match h.set_state(bad).unwrap_err() {
        HumanError::NonFinite(e) => assert_eq!((e.quantity.as_ref(), e.index, e.entry), ("state.x", i, Some(h.state_name(i)))),
        e => panic!("not a non-finite error: {e:?}"),
    }
}

#[test]
fn non_finite_inputs_stop_the_step_with_the_quantity_named() {
    let mut h = human(ControlParams::default());
    let mut seat = SeatMotion::at_rest(G);
    seat.specific_force.z = f64::NAN;
    let e = h.step(DT, &StepInputs::new(seat)).unwrap_err();
    assert!(matches!(e, HumanError::NonFinite { .. }) && e.to_string().contains("seat specific force"), "{e}");
    let grip = h.model().frame_id("r_grip").unwrap();
    let w = [ExternalWrench { frame: grip, wrench: Force::new(Vec3::new(f64::INFINITY, 0.0, 0.0), Vec3::zeros()) }];
    let e = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_wrenches(&w)).unwrap_err();
    assert!(e.to_string().contains("external wrench"), "{e}");
    let sensed = [None, Some(Force::new(Vec3::zeros(), Vec3::new(0.0, f64::NAN, 0.0))), None, None];
    let e = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_sensed(sensed)).unwrap_err();
    assert!(e.to_string().contains("sensed tip wrench of LeftArm") && e.to_string().contains("index 4"), "{e}");
    let mut t = [None; 4];
    t[0] = Some(SpatialTransform { translation: Vec3::new(0.3, f64::NAN, 0.0), ..SpatialTransform::identity() });
    let e = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(t)).unwrap_err();
    assert!(e.to_string().contains("target of RightArm") && e.to_string().contains("index 10"), "{e}");
    t[0] = Some(SpatialTransform::new(dhm_core::math::Mat3::identity() * 2.0, Vec3::new(0.3, 0.0, 0.0)));
    let e = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(t)).unwrap_err();
    assert!(e.to_string().contains("not a proper rotation"), "{e}");
    // A finite but absurd wrench (1e308 N: the hand's acceleration overflows under any
    // integrator) drives the state to infinity: the step fails, naming the state
    // entry, and leaves the state as it was, the IK solutions of a moved target included
    // (regression: they were kept).
    // The arm moves for a while first, so that the read-access poses are not the last stage's.
    let mut moved = h.outputs().limbs[0].tip_pose;
    moved.translation.x += 0.05;
    for _ in 0..20 {
        h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets([Some(moved), None, None, None])).unwrap();
    }
    moved.translation.x += 0.05;
    let before = h.state().clone();
    let kinematics_before = h.kinematics().clone();
    let w = [ExternalWrench { frame: grip, wrench: Force::new(Vec3::zeros(), Vec3::new(0.0, 0.0, 1e308)) }];
    let inputs = StepInputs::new(SeatMotion::at_rest(G)).with_wrenches(&w).with_targets([Some(moved), None, None, None]);
    let e = h.step(DT, &inputs).unwrap_err();
    assert!(e.to_string().contains("non-finite value in state"), "{e}");
    assert_eq!(h.state(), &before);
    // The read-access kinematics too (the step's first stage works on them in place).
    let k = h.kinematics();
    assert_eq!(
        (&k.world_from_body, &k.parent_from_body, &k.v),
        (&kinematics_before.world_from_body, &kinematics_before.parent_from_body, &kinematics_before.v)
    );
    let mut bad = h.state().clone();
    bad.x[40] = f64::NAN;
    let e = h.set_state(bad).unwrap_err();
    assert!(e.to_string().contains("v[") && e.to_string().contains("index 40"), "{e}");
    let e = ControlParams::from_table(&toml::from_str("reaction_time_s = -1.0").unwrap()).unwrap_err();
    assert!(e.to_string().contains("reaction_time_s"), "{e}");
    let e = ControlParams::from_table(&toml::from_str("reaction_tme_s = 0.1").unwrap()).unwrap_err();
    assert!(e.to_string().contains("reaction_tme_s"), "{e}");
}

#[test]
fn the_data_file_control_table_is_the_default_and_overrides_apply() {
    let data = BodyData::builtin_male().unwrap();
    assert_eq!(ControlParams::from_table(&data.control).unwrap(), ControlParams::default());
    let mut p = ControlParams::default();
    p.stiffness_nm_per_rad.insert("r_elbow_flex".into(), 77.0);
    let hm = HumanModel::build(&data, &Subject::default_for(&data)).unwrap();
    let h = Human::builder().human_model(hm.clone()).control(p.clone()).build().unwrap();
    assert_eq!(h.limb_gains(Limb::RightArm).k[3], 77.0);
    p.stiffness_nm_per_rad.insert("lumbar_flex".into(), 1.0);
    let err = |r: Result<Human, HumanError>| r.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err(Human::builder().human_model(hm.clone()).control(p.clone()).build()).contains("lumbar_flex"));
    p.stiffness_nm_per_rad.clear();
    p.damping_nms_per_rad.insert("r_elbo".into(), 1.0);
    assert!(err(Human::builder().human_model(hm).control(p).build()).contains("r_elbo"));
}

fn table(text: &str) -> toml::Table {
    toml::from_str(text).unwrap()
}

#[test]
fn the_builder_defaults_are_the_built_in_human_with_the_default_integrator() {
    let h = Human::builder().build().unwrap();
    assert_eq!((h.integrator(), h.ik_every()), (Integrator::HeunHeldBody, 1));
    assert_eq!(h.integrator(), Integrator::default());
    assert_eq!(h.params(), &ControlParams::default());
    let data = BodyData::builtin_male().unwrap();
    assert_eq!(h.human_model().subject, Subject::default_for(&data));
    assert_eq!(h.human_model().rest_posture, "seated");
    assert_eq!(h.q().into_owned(), h.human_model().q_rest);
    // The shorthand is the same human, state for state.
    let b = Human::builtin().unwrap();
    assert_eq!((b.integrator(), b.ik_every(), b.params(), b.state()), (h.integrator(), h.ik_every(), h.params(), h.state()));
}

#[test]
fn every_builder_setting_reaches_the_human() {
    // Subject: the body's mass is the subject's.
    let data = BodyData::builtin_male().unwrap();
    let small = Subject { stature_m: 1.62, mass_kg: 58.0, ..Subject::default_for(&data) };
    let h = Human::builder().body_data(data.clone()).subject(small).build().unwrap();
    assert_eq!(h.human_model().subject, small);
    assert!((h.center_of_mass().1 - 58.0).abs() < 1e-9, "mass {}", h.center_of_mass().1);
    // Control: keys merged over the file's table, nested tables too, and over typed parameters.
    let h = Human::builder()
        .control_table(table("reaction_time_s = 0.15\n[stiffness_nm_per_rad]\nr_elbow_flex = 50.0"))
        .control_table(table("[stiffness_nm_per_rad]\nr_wrist_flex = 5.0"))
        .build()
        .unwrap();
    assert_eq!(h.params().reaction_time_s, 0.15);
    assert_eq!(h.params().strength, ControlParams::default().strength);
    assert_eq!((h.limb_gains(Limb::RightArm).k[3], h.limb_gains(Limb::RightArm).k[5]), (50.0, 5.0));
    let typed = ControlParams { strength: 0.8, ..ControlParams::default() };
    let h = Human::builder().control(typed).control_table(table("reaction_time_s = 0.2")).build().unwrap();
    assert_eq!((h.params().strength, h.params().reaction_time_s), (0.8, 0.2));
    // Rest posture: the human starts in it.
    let h = Human::builder().rest_posture("standing").build().unwrap();
    assert_eq!(h.q().into_owned(), h.human_model().postures["standing"]);
    // Integrator and IK rate: the IK runs on steps 0, 3, 6, … only.
    let mut h = Human::builder().integrator(Integrator::Rk4).ik_every(3).build().unwrap();
    assert_eq!((h.integrator(), h.ik_every()), (Integrator::Rk4, 3));
    let targets = [Some(h.frame_pose("r_grip").unwrap()), None, None, None];
    let ran: Vec<bool> = (0..7).map(|_| h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets)).unwrap().limbs[0].ik.is_some()).collect();
    assert_eq!(ran, [true, false, false, true, false, false, true]);
    // The integrator changes the run: RK4 and the default part after a few steps of a reach.
    let reach = |integrator: Integrator| {
        let mut h = Human::builder().integrator(integrator).build().unwrap();
        let mut t = h.frame_pose("r_grip").unwrap();
        t.translation.x += 0.05;
        for _ in 0..20 {
            h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets([Some(t), None, None, None])).unwrap();
        }
        h.q().into_owned()
    };
    let (rk4, default) = (reach(Integrator::Rk4), reach(Integrator::default()));
    let diff = (&rk4 - &default).amax();
    assert!(rk4 != default && diff < 1e-2, "|q_rk4 − q_default| = {diff} rad");
    // IK settings: the keys are read and checked.
    assert!(Human::builder().ik_table(table("max_iterations = 7")).build().is_ok());
    assert!(Human::builder().ik(IkSettings { max_iterations: 7, ..IkSettings::default() }).ik_table(table("damping = 0.02")).build().is_ok());
}

#[test]
fn bad_builder_settings_are_refused_naming_the_setting() {
    let err = |b: dhm_core::HumanBuilder| b.build().err().map(|e| e.to_string()).unwrap_or_default();
    let e = err(Human::builder().ik_every(0));
    assert_eq!(e, "ik_every: must be >= 1, got 0");
    let e = err(Human::builder().control_table(table("reaction_tme_s = 0.1")));
    assert!(e.contains("[control]") && e.contains("reaction_tme_s"), "{e}");
    let e = err(Human::builder().control_table(table("reaction_time_s = -1.0")));
    assert!(e.contains("reaction_time_s"), "{e}");
    let e = err(Human::builder().ik_table(table("max_iteration = 7")));
    assert!(e.contains("[ik]") && e.contains("max_iteration"), "{e}");
    let e = err(Human::builder().ik_table(table("position_tolerance = -1.0")));
    assert!(e.contains("position_tolerance"), "{e}");
    let e = err(Human::builder().rest_posture("kneeling"));
    assert!(e.contains("kneeling") && e.contains("standing"), "{e}");
    let data = BodyData::builtin_male().unwrap();
    let e = err(Human::builder().subject(Subject { stature_m: 3.0, ..Subject::default_for(&data) }));
    assert!(e.contains("stature"), "{e}");
}

#[test]
fn a_joint_pushed_past_its_range_is_stopped_by_its_passive_limit() {
    // 0.3 strength and a 150 N pull down at the hand: the arm cannot hold and is driven down,
    // but no joint ends far beyond its range and the state stays finite.
    let mut h = human(ControlParams { strength: 0.3, ..ControlParams::default() });
    let targets = rest_targets(&mut h);
    let grip = h.model().frame_id("r_grip").unwrap();
    let (q_min, q_max) = h.model().position_limits();
    let w = [ExternalWrench { frame: grip, wrench: Force::new(Vec3::zeros(), Vec3::new(0.0, 0.0, -150.0)) }];
    let mut worst: Real = 0.0;
    let mut passive_seen = false;
    let dofs = arm_dofs(&h);
    for _ in 0..3000 {
        let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets).with_wrenches(&w)).unwrap();
        for d in dofs {
            worst = worst.max(out.q[d] - q_max[d]).max(q_min[d] - out.q[d]);
            passive_seen |= out.tau_passive[d] != 0.0;
        }
    }
    assert!(passive_seen, "the load drives a joint to its limit");
    assert!(worst < 0.35, "overshoot beyond the range of motion {worst} rad");
}
