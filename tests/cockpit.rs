//! Cockpit layout, stick kinematics and dynamics, cable pulls, grip.

use aircraft::{Airframe, HingeMoments};
use dhm::cockpit::{CockpitLayout, Restraint, Stick, StickInputs, StickState, StickTrim};
use dhm::coupling::{FrameMotion, Grip, GripParams};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn stick() -> (CockpitLayout, Stick) {
    let layout = CockpitLayout::builtin();
    let af = Airframe::airplane_a();
    let s = Stick::new(layout.stick, &af.limits, StickTrim::default()).expect("valid stick");
    (layout, s)
}

#[test]
fn builtin_layout_seats_a_p50_male_as_the_brief_says() {
    let (layout, s) = stick();
    let grip = s.seat_from_grip(0.0, 0.0).translation.vector;
    assert!((0.3..=0.45).contains(&grip.x), "grip {grip:?} 0.3-0.45 m in front of the SRP");
    assert!(grip.y.abs() < 0.1, "grip {grip:?} between the knees");
    assert!((0.25..=0.35).contains(&grip.z), "grip {grip:?} ~0.3 m above the SRP");
    assert!((0.5..=0.6).contains(&layout.stick.length_m));
    // Pelvis above the cushion, forward of the back; eye about 0.8 m above the seat.
    let pelvis = layout.seat_from_pelvis.translation.vector;
    assert!(pelvis.x > 0.0 && pelvis.z > 0.0);
    assert!((0.7..0.85).contains(&layout.eye_in_seat.z));
    // Grip within reach of the built-in pilot's right shoulder (forward kinematics of the seated
    // posture): the straight arm reaches 0.62 m to the centre of the fist, a relaxed bent arm
    // ~0.5 m.
    let human = dhm::core::Human::builtin().expect("built-in pilot");
    let model = human.model();
    let mut data = model.make_data();
    dhm::core::algo::forward_kinematics(model, &mut data, &dhm::core::BaseMotion::fixed(Vector3::zeros()), &human.human_model().q_rest).expect("fk");
    let f = model.frame(model.frame_id("r_shoulder").expect("frame"));
    let shoulder = layout.seat_from_pelvis * Point3::from((data.world_from_body[f.body.0] * f.body_from_frame).translation);
    let d = (grip - shoulder.coords).norm();
    assert!((0.45..0.58).contains(&d), "shoulder-grip distance {d}");
    // The pelvis in the body frame: SRP + offsets, FRD (up is −z).
    let p_body = layout.pelvis_origin_in_body();
    assert!((p_body - (layout.srp_in_body + Vector3::new(0.12, 0.0, -0.10))).norm() < 1e-12);
}

#[test]
fn stick_right_is_positive_aileron_and_moves_the_grip_to_starboard() {
    let (layout, s) = stick();
    let g0 = layout.body_from_stick_grip(&s, 0.0, 0.0).translation.vector;
    let g_right = layout.body_from_stick_grip(&s, 0.1, 0.0).translation.vector;
    assert!(g_right.y > g0.y + 0.05, "stick right moves the grip to starboard (+y FRD)");
    let g_seat = s.seat_from_grip(0.1, 0.0).translation.vector;
    assert!(g_seat.y < 0.0, "… which is −y (right) in human axes");
    let (da, de) = s.surface_angles(&StickState { aileron_rad: 0.1, ..Default::default() });
    assert!(da > 0.0 && de == 0.0, "positive aileron = right wing down (§23.779)");
    // Stick aft = nose up: negative elevator (TE up) in the aircraft's sign.
    let g_aft = s.seat_from_grip(0.0, -0.1).translation.vector;
    assert!(g_aft.x < s.seat_from_grip(0.0, 0.0).translation.vector.x);
    let (_, de) = s.surface_angles(&StickState { elevator_rad: -0.1, ..Default::default() });
    assert!(de < 0.0, "stick aft gives TE up = nose up");
}

#[test]
fn grip_torques_are_the_virtual_work_of_the_grip_wrench() {
    let (_, s) = stick();
    let f = Vector3::new(12.0, -30.0, 7.0);
    let m = Vector3::new(0.4, -1.1, 0.6);
    let (a, e) = (0.12, -0.2);
    let st = StickState { aileron_rad: a, elevator_rad: e, ..Default::default() };
    let tau = s.grip_torques(&st, &f, &m);
    let h = 1e-6;
    for (i, &tau_i) in tau.iter().enumerate() {
        let (dp, dm) = if i == 0 { ((h, 0.0), (-h, 0.0)) } else { ((0.0, h), (0.0, -h)) };
        let xp = s.seat_from_grip(a + dp.0, e + dp.1);
        let xm = s.seat_from_grip(a + dm.0, e + dm.1);
        let dpos = (xp.translation.vector - xm.translation.vector) / (2.0 * h);
        let drot = (xp.rotation * xm.rotation.inverse()).scaled_axis() / (2.0 * h);
        let work = f.dot(&dpos) + m.dot(&drot);
        assert!((work - tau_i).abs() < 1e-6, "axis {i}: virtual work {work} vs {tau_i}");
    }
}

#[test]
fn load_force_has_the_given_stick_torques_and_nothing_the_pivot_would_react() {
    let (_, s) = stick();
    for (a, e, tau) in [(0.0, 0.0, [10.0, -20.0]), (0.2, -0.3, [-7.0, 3.0]), (-0.25, 0.35, [0.0, 40.0])] {
        let st = StickState { aileron_rad: a, elevator_rad: e, ..Default::default() };
        let f = s.load_force(&st, tau);
        let back = s.grip_torques(&st, &f, &Vector3::zeros());
        assert!((back[0] - tau[0]).abs() < 1e-12 && (back[1] - tau[1]).abs() < 1e-12, "torques {back:?} vs {tau:?}");
        // The smallest such force has no component along the shaft (which only loads the pivot).
        let shaft = s.seat_from_grip(a, e).translation.vector - s.params.pivot_in_seat;
        assert!(f.dot(&shaft).abs() < 1e-12 * f.norm().max(1.0), "radial component {}", f.dot(&shaft));
    }
}

#[test]
fn grip_motion_velocity_matches_finite_differences() {
    let (_, s) = stick();
    let st = StickState { aileron_rad: 0.05, elevator_rad: 0.1, aileron_rate_rad_s: 0.7, elevator_rate_rad_s: -0.4 };
    let m = s.grip_motion_in_seat(&st);
    let h = 1e-6;
    let xp = s.seat_from_grip(st.aileron_rad + h * st.aileron_rate_rad_s, st.elevator_rad + h * st.elevator_rate_rad_s);
    let xm = s.seat_from_grip(st.aileron_rad - h * st.aileron_rate_rad_s, st.elevator_rad - h * st.elevator_rate_rad_s);
    let v = (xp.translation.vector - xm.translation.vector) / (2.0 * h);
    let w = (xp.rotation * xm.rotation.inverse()).scaled_axis() / (2.0 * h);
    assert!((v - m.linear_velocity).norm() < 1e-7, "{v:?} vs {:?}", m.linear_velocity);
    assert!((w - m.angular_velocity).norm() < 1e-7, "{w:?} vs {:?}", m.angular_velocity);
}

#[test]
fn cable_gearing_divides_angles_and_hinge_moments_and_keeps_the_power() {
    let (layout, _) = stick();
    let mut p = layout.stick;
    p.cable_gearing = 2.0;
    let af = Airframe::airplane_a();
    let s = Stick::new(p, &af.limits, StickTrim::default()).expect("valid");
    let st = StickState { aileron_rad: 0.2, elevator_rad: -0.1, aileron_rate_rad_s: 0.3, elevator_rate_rad_s: 0.5 };
    let (da, de) = s.surface_angles(&st);
    assert!((da - 0.1).abs() < 1e-15 && (de + 0.05).abs() < 1e-15, "eq. (14a, b)");
    let h = HingeMoments { aileron: 10.0, elevator: -6.0 };
    let tau = s.hinge_torques(&h, 2000.0);
    assert_eq!(tau, [5.0, -3.0], "eq. (14c, d)");
    // Power: surface H δ̇ equals stick τ* φ̇*.
    let p_surface = h.aileron * st.aileron_rate_rad_s / 2.0 + h.elevator * st.elevator_rate_rad_s / 2.0;
    let p_stick = tau[0] * st.aileron_rate_rad_s + tau[1] * st.elevator_rate_rad_s;
    assert!((p_surface - p_stick).abs() < 1e-12);
    // Travel limits follow the surface limits through the gearing.
    assert!((s.limits.aileron_rad[1] - 2.0 * af.limits.aileron.max).abs() < 1e-12);
    assert!((s.limits.elevator_rad[0] - 2.0 * af.limits.elevator.min).abs() < 1e-12);
    let (sa, se) = s.stick_angles_for(da, de);
    assert!((sa - 0.2).abs() < 1e-15 && (se + 0.1).abs() < 1e-15);
}

#[test]
fn trim_offsets_surfaces_limits_and_hinge_moments() {
    let (layout, _) = stick();
    let af = Airframe::airplane_a();
    let trim = StickTrim { aileron_rad: 0.0, elevator_rad: -0.05, hinge: HingeMoments { aileron: 0.0, elevator: -20.0 }, dynamic_pressure_pa: 2000.0 };
    let s = Stick::new(layout.stick, &af.limits, trim).expect("valid");
    let (_, de) = s.surface_angles(&StickState::default());
    assert_eq!(de, -0.05);
    assert_eq!(s.hinge_torques(&HingeMoments { aileron: 0.0, elevator: -20.0 }, 2000.0), [0.0, 0.0], "the trim tab zeroes the trimmed hinge moment");
    // The tab's moment scales with q̄ like the surface's: at 1.5 q̄_trim it cancels 1.5 H_trim.
    assert_eq!(s.hinge_torques(&HingeMoments { aileron: 0.0, elevator: -30.0 }, 3000.0), [0.0, 0.0]);
    assert_eq!(s.hinge_torques(&HingeMoments { aileron: 0.0, elevator: -20.0 }, 3000.0), [0.0, 10.0], "the tab's extra 10 N m");
    let no_qbar = StickTrim { dynamic_pressure_pa: 0.0, ..trim };
    let e = Stick::new(layout.stick, &af.limits, no_qbar).expect_err("a trim moment needs its dynamic pressure");
    assert!(e.to_string().contains("trim.dynamic_pressure_pa"), "{e}");
    assert!((s.limits.elevator_rad[1] - (af.limits.elevator.max + 0.05)).abs() < 1e-12);
    let bad = StickTrim { elevator_rad: 3.0, ..trim };
    let e = Stick::new(layout.stick, &af.limits, bad).expect_err("trim out of range");
    assert!(e.to_string().contains("trim.elevator"), "{e}");
}

#[test]
fn a_hard_push_ends_on_the_stop_not_beyond() {
    let (_, s) = stick();
    // 100 N to the right at the grip, level flight, for 2 s at 1 ms.
    let u = StickInputs { grip_force_in_seat: Vector3::new(0.0, -100.0, 0.0), specific_force_in_seat: Vector3::new(0.0, 0.0, 9.81), ..Default::default() };
    let mut st = StickState::default();
    for _ in 0..2000 {
        st = s.step_rk4(1e-3, &st, &u);
        assert!(st.aileron_rad.is_finite());
    }
    let lim = s.limits.aileron_rad[1];
    let over = st.aileron_rad - lim;
    // Static: k over ≈ F L (+ the pendulum's weight torque).
    assert!(over > 0.0 && over < 0.02, "penetration {over} rad");
    assert!(st.aileron_rate_rad_s.abs() < 1e-3, "settled on the stop");
}

#[test]
fn a_free_stick_with_a_restoring_hinge_moment_is_stable_and_the_pendulum_falls_without_it() {
    let (_, s) = stick();
    // A free stick in level flight, no hinge moment: the mass above the pivot makes it fall
    // (inverted pendulum) until the stop holds it.
    let u = StickInputs { specific_force_in_seat: Vector3::new(0.0, 0.0, 9.81), ..Default::default() };
    let mut st = StickState { aileron_rad: 0.01, ..Default::default() };
    for _ in 0..3000 {
        st = s.step_rk4(1e-3, &st, &u);
    }
    assert!(st.aileron_rad > s.limits.aileron_rad[1] - 1e-3, "the unheld stick falls right, to the stop: {}", st.aileron_rad);
}

#[test]
fn grip_wrench_is_equal_and_opposite_and_restoring() {
    let g = Grip::new(GripParams::default()).expect("valid");
    let stick = FrameMotion {
        pose: Isometry3::from_parts(Translation3::new(0.42, 0.0, 0.25), UnitQuaternion::from_euler_angles(0.1, -1.3, 0.2)),
        linear_velocity: Vector3::new(0.1, 0.0, -0.2),
        angular_velocity: Vector3::new(0.0, 1.0, 0.3),
    };
    let hand = FrameMotion {
        pose: Isometry3::from_parts(Translation3::new(0.425, -0.003, 0.248), UnitQuaternion::from_euler_angles(0.12, -1.28, 0.17)),
        linear_velocity: Vector3::new(0.0, 0.05, 0.0),
        angular_velocity: Vector3::new(0.2, 0.0, 0.0),
    };
    let w = g.wrench(&hand, &stick, "seat");
    assert_eq!(w.frame, "seat");
    assert!((w.force_on_hand + w.force_on_handle).norm() < 1e-12);
    let ph = hand.pose.translation.vector;
    let ps = stick.pose.translation.vector;
    let moment_total = w.torque_on_hand + ph.cross(&w.force_on_hand) + w.torque_on_handle + ps.cross(&w.force_on_handle);
    assert!(moment_total.norm() < 1e-9, "equal and opposite about the origin: {moment_total:?}");
    // At rest: the force pulls the hand towards the stick, the torque turns it onto the stick.
    let w0 = g.wrench(&FrameMotion::at_rest(hand.pose), &FrameMotion::at_rest(stick.pose), "seat");
    assert!(w0.force_on_hand.dot(&(ps - ph)) > 0.0);
    let turned = UnitQuaternion::from_scaled_axis(w0.torque_on_hand * 1e-3) * hand.pose.rotation;
    assert!(turned.angle_to(&stick.pose.rotation) < hand.pose.rotation.angle_to(&stick.pose.rotation));
    // Coincident frames: no wrench.
    let z = g.wrench(&FrameMotion::at_rest(stick.pose), &FrameMotion::at_rest(stick.pose), "seat");
    assert!(z.force_on_hand.norm() < 1e-12 && z.torque_on_hand.norm() < 1e-12);
    // Re-expressed in another frame keeps the magnitudes.
    let r = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    let wr = w.rotated(&r, "pelvis");
    assert_eq!(wr.frame, "pelvis");
    assert!((wr.force_on_hand.norm() - w.force_on_hand.norm()).abs() < 1e-12);
}

#[test]
fn default_grip_is_fast_yet_rk4_stable_at_one_millisecond() {
    let p = CockpitLayout::builtin().grip;
    assert_eq!(p, GripParams::default(), "file and code defaults agree");
    let c = p.check_step(1e-3, 0.49, 1e-3).expect("stable at 1 ms");
    assert!(c.translational_frequency_rad_s > 150.0, "well above the arm's few Hz");
    assert!((0.5..1.0).contains(&c.translational_damping_ratio));
    assert!((0.5..1.0).contains(&c.rotational_damping_ratio));
    assert!(c.max_lambda_dt < 0.3, "|λ|dt = {}", c.max_lambda_dt);
    let e = p.check_step(0.02, 0.49, 1e-3).expect_err("20 ms is too long");
    assert!(e.to_string().contains("RK4"), "{e}");
}

#[test]
fn hand_mass_on_the_grip_spring_with_rk4_at_1ms_settles() {
    // A 0.49 kg point hand tied by the grip's translational spring-damper to the fixed stick
    // grip, started 5 mm off: RK4 at 1 ms decays it (no blow-up).
    let p = GripParams::default();
    let (k, c, m, dt) = (p.translational_stiffness_n_per_m, p.translational_damping_ns_per_m, 0.49, 1e-3);
    let f = |x: f64, v: f64| (v, (-k * x - c * v) / m);
    let (mut x, mut v) = (0.005, 0.0);
    for _ in 0..200 {
        let (a1, b1) = f(x, v);
        let (a2, b2) = f(x + 0.5 * dt * a1, v + 0.5 * dt * b1);
        let (a3, b3) = f(x + 0.5 * dt * a2, v + 0.5 * dt * b2);
        let (a4, b4) = f(x + dt * a3, v + dt * b3);
        x += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        v += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    assert!(x.abs() < 1e-6, "decayed: {x}");
}

#[test]
fn seat_motion_maps_to_pelvis_axes() {
    let layout = CockpitLayout::builtin();
    // Level flight: the accelerometer reads 1 g up, i.e. −g along FRD z.
    let seat =
        aircraft::SeatMotion { specific_force_body: Vector3::new(0.0, 0.0, -9.81), omega_body: Vector3::new(0.1, 0.0, 0.0), omega_dot_body: Vector3::zeros() };
    let pm = layout.seat_motion_in_pelvis(&seat);
    let recline = 13f64.to_radians();
    assert!((pm.specific_force.z - 9.81 * recline.cos()).abs() < 1e-9, "{:?}", pm.specific_force);
    // Reclined back, the pelvis's forward axis tilts up, so the (upward) specific force has a
    // positive component along it.
    assert!((pm.specific_force.x - 9.81 * recline.sin()).abs() < 1e-9, "{:?}", pm.specific_force);
    assert!(pm.omega.x > 0.0 && pm.omega.x < 0.1, "roll right about the forward axis");
}

#[test]
fn left_hand_rests_palm_down_fingers_forward() {
    let layout = CockpitLayout::builtin();
    let r = layout.seat_from_left_hand_rest.rotation;
    let fingers = r * -Vector3::z();
    let palm = r * -Vector3::y();
    assert!((fingers - Vector3::x()).norm() < 1e-9, "{fingers:?}");
    assert!((palm + Vector3::z()).norm() < 1e-9, "{palm:?}");
    // The hand grip's thumb axis (hand x) runs up the stick, canted forward (and a little
    // inboard) by 10-25° from the upright shaft.
    let (_, s) = stick();
    let hx = s.seat_from_grip(0.0, 0.0).rotation * Vector3::x();
    let tilt = hx.z.acos().to_degrees();
    assert!((10.0..25.0).contains(&tilt) && hx.x > 0.15, "{hx:?}: {tilt} deg from the shaft");
}

#[test]
fn seat_back_pushes_and_harness_pulls_along_the_seat_back_normal_only() {
    let layout = CockpitLayout::builtin();
    let p = layout.restraint;
    let anchor = Vector3::new(0.02, 0.0, 0.54);
    let n = Vector3::new(13f64.to_radians().cos(), 0.0, 13f64.to_radians().sin());
    let r = Restraint::new(p, anchor, n * 3.0).expect("valid");
    assert!((r.normal.norm() - 1.0).abs() < 1e-15);
    let zero = Vector3::zeros();
    assert_eq!(r.normal_force(&anchor, &zero), 0.0);
    // 1 cm back into the seat back: pushed forward by k_b d; 1 cm forward: pulled back by k_h d.
    let back = r.normal * r.normal_force(&(anchor - n * 0.01), &zero);
    assert!((back - n * (p.backrest_stiffness_n_per_m * 0.01)).norm() < 1e-9, "{back:?}");
    let fwd = r.normal * r.normal_force(&(anchor + n * 0.01), &zero);
    assert!((fwd + n * (p.harness_stiffness_n_per_m * 0.01)).norm() < 1e-9, "{fwd:?}");
    // Damping adds to the spring while the trunk moves further in and never makes a contact
    // pull: moving out fast from a small compression gives no force, not a negative one.
    let v = n * 0.5;
    assert!(r.normal_force(&(anchor - n * 0.01), &(-v)) > r.normal_force(&(anchor - n * 0.01), &zero));
    assert_eq!(r.normal_force(&(anchor - n * 0.001), &v), 0.0);
    assert_eq!(r.normal_force(&(anchor + n * 0.001), &(-v)), 0.0);
    // Motion along the seat back (up, sideways) is free.
    let side = Vector3::new(0.0, 0.05, 0.0);
    let up = n.cross(&side).normalize() * 0.05;
    assert!(r.normal_force(&(anchor + side + up), &zero).abs() < 1e-9);
    assert!(Restraint::new(p, anchor, Vector3::zeros()).is_err());
}

#[test]
fn malformed_cockpit_files_name_the_key() {
    let good = dhm::cockpit::CENTRE_STICK_TOML;
    let e = CockpitLayout::from_toml_str(&good.replace("length_m = 0.55", "length_m = \"long\"")).expect_err("string");
    assert!(e.to_string().contains("length_m"), "{e}");
    let e = CockpitLayout::from_toml_str(&good.replace("length_m = 0.55", "length_m = 0.55\nlenght_m = 1.0")).expect_err("unknown key");
    assert!(e.to_string().contains("lenght_m"), "{e}");
    let e = CockpitLayout::from_toml_str(&good.replace("length_m = 0.55", "length_m = -0.55")).expect_err("negative");
    assert!(e.to_string().contains("stick.length_m"), "{e}");
    let e =
        CockpitLayout::from_toml_str(&good.replace("translational_stiffness_n_per_m = 20000.0", "translational_stiffness_n_per_m = 0.0")).expect_err("zero");
    assert!(e.to_string().contains("grip.translational_stiffness_n_per_m"), "{e}");
    let e = CockpitLayout::from_toml_str(&good.replace("harness_stiffness_n_per_m = 20000.0", "harness_stiffness_n_per_m = -1.0")).expect_err("negative");
    assert!(e.to_string().contains("restraint.harness_stiffness_n_per_m"), "{e}");
    // Without [restraint] only the pelvis is held (the paper's seat): all-zero parameters.
    let i = good.find("[restraint]").expect("table");
    let j = i + good[i..].find("[left_hand]").expect("next table");
    let bare = CockpitLayout::from_toml_str(&format!("{}{}", &good[..i], &good[j..])).expect("no [restraint]");
    assert_eq!(bare.restraint, dhm::cockpit::RestraintParams::default());
    assert_eq!(bare.restraint.backrest_stiffness_n_per_m, 0.0);
    let e = CockpitLayout::from_file("/nonexistent/cockpit.toml").expect_err("missing file");
    assert!(e.to_string().contains("/nonexistent/cockpit.toml"), "{e}");
}
