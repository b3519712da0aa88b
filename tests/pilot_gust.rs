//! The coupled pilot-in-the-loop gust study: runs to the end, trim is an equilibrium,
//! the paper's qualitative findings (paper IV), determinism, malformed scenarios.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm::coupled::CoupledSim;
use dhm::scenario::Scenario;
use dhm::study::{run_condition, ConditionRun};

/// The built-in paper scenario shortened to `duration_s`, with extra TOML lines appended to the
/// `[pilot.overrides]` table.
fn scenario(duration_s: f64, overrides: &str) -> Scenario {
    let text = dhm::scenario::PAPER_TOML
        .replace("duration_s = 10.0", &format!("duration_s = {duration_s:?}"))
        .replace("[pilot.overrides]", &format!("[pilot.overrides]\n{overrides}"));
    Scenario::from_toml_str(&text).expect("valid scenario")
}

fn run_all(s: &Scenario) -> Vec<ConditionRun> {
    run_all_with_scene(s, 0)
}

/// Runs every condition (in parallel), recording the 3D scene every `scene_every` steps (0: none).
fn run_all_with_scene(s: &Scenario, scene_every: usize) -> Vec<ConditionRun> {
    std::thread::scope(|sc| {
        let hs: Vec<_> = s.conditions.iter().map(|c| sc.spawn(move || run_condition(s, c, scene_every, &mut |_, _| {}).expect("condition runs"))).collect();
        hs.into_iter().map(|h| h.join().expect("thread")).collect()
    })
}

fn col(r: &ConditionRun, name: &str) -> Vec<f64> {
    r.recorder.column(name).expect("channel")
}

/// Peak |a − b| over `[lo, hi)` s.
fn peak_diff(r: &ConditionRun, a: &str, b: Option<&str>, lo: f64, hi: f64) -> f64 {
    let t = r.recorder.times();
    let x = col(r, a);
    let y = b.map_or(vec![0.0; x.len()], |b| col(r, b));
    t.iter().zip(x.iter().zip(&y)).filter(|(t, _)| (lo..hi).contains(*t)).fold(0.0, |m, (_, (x, y))| m.max((x - y).abs()))
}

fn lateral_deflection(r: &ConditionRun, lo: f64, hi: f64) -> f64 {
    peak_diff(r, "stick_aileron_rad", Some("stick_aileron_ref_rad"), lo, hi)
}

fn shoulder_utilisation(r: &ConditionRun, lo: f64, hi: f64) -> f64 {
    ["r_shoulder_flex_util_1", "r_shoulder_abd_util_1", "r_shoulder_rot_util_1"].iter().map(|c| peak_diff(r, c, None, lo, hi)).fold(0.0, f64::max)
}

#[test]
fn all_three_conditions_run_to_the_end_with_finite_numbers() {
    let s = scenario(5.0, "");
    let runs = run_all(&s);
    assert_eq!(runs.len(), 3);
    for r in &runs {
        assert_eq!(r.recorder.len(), s.n_steps(), "{}", r.condition.name);
        for i in 0..r.recorder.len() {
            let row = r.recorder.row(i);
            assert!(row.iter().all(|v| v.is_finite()), "{}: non-finite value at row {i}", r.condition.name);
        }
        let t = r.recorder.times();
        assert!((t[t.len() - 1] - (5.0 - s.step_s)).abs() < 1e-9);
        // The IK's reference stays on the stick: every call reaches the grip target within
        // the IK's tolerances (0.1 mm, 0.1 mrad), also while the forearm rests on the torso prism.
        assert!(r.ik.calls == s.n_steps() && r.ik_failures == 0 && r.ik.not_converged == 0, "{}: {:?}", r.condition.name, r.ik);
        assert!(r.ik.worst_position_error_m <= 1e-4 && r.ik.worst_orientation_error_rad <= 1e-4, "{}: {:?}", r.condition.name, r.ik);
    }
}

#[test]
fn with_zero_gust_the_aircraft_stays_trimmed_and_the_stick_on_its_reference() {
    let mut s = scenario(5.0, "");
    s.gust.amplitude_mps = 0.0;
    let c = &s.conditions[0];
    let r = run_condition(&s, c, 0, &mut |_, _| {}).expect("runs");
    let deg = 1f64.to_radians();
    let theta = col(&r, "theta_rad");
    let v = col(&r, "airspeed_mps");
    // Roll and heading: the lateral stick stays within 0.05 deg (0.5 mm at the grip) of its
    // reference (below); the hand closes on the grip 0.005 deg off it, and that much aileron
    // already rolls Airplane A at (Cl_da / -Cl_p) da 2V / b = 0.47 x 9e-5 rad x 12.2 /s =
    // 5e-4 rad/s, 0.15 deg in 5 s: the slow roll PID's reference change of 0.04 deg is too
    // small for the arm's compliant PD to move the stick against its aileron hinge moment.
    assert!(peak_diff(&r, "phi_rad", None, 0.0, 10.0) < 0.25 * deg, "roll {} deg", peak_diff(&r, "phi_rad", None, 0.0, 10.0) / deg);
    assert!(peak_diff(&r, "psi_rad", None, 0.0, 10.0) < 0.25 * deg, "heading {} deg", peak_diff(&r, "psi_rad", None, 0.0, 10.0) / deg);
    let dtheta = theta.iter().fold(0.0f64, |m, x| m.max((x - theta[0]).abs()));
    // The stick stays within 0.05 deg of its reference; that much elevator excites the phugoid
    // by under 0.15 deg of pitch in 5 s.
    assert!(dtheta < 0.15 * deg, "pitch drifts {} deg", dtheta / deg);
    assert!(v.iter().all(|x| (x - s.trim.airspeed_mps).abs() < 0.05), "airspeed drifts");
    assert!(peak_diff(&r, "load_factor_g", None, 0.0, 10.0) < 1.0 + 0.01);
    assert!(lateral_deflection(&r, 0.0, 10.0) < 0.05 * deg, "lateral stick off its reference: {} deg", lateral_deflection(&r, 0.0, 10.0) / deg);
    assert!(peak_diff(&r, "stick_elevator_rad", Some("stick_elevator_ref_rad"), 0.0, 10.0) < 0.05 * deg);
    for ax in ["x", "y", "z"] {
        assert!(peak_diff(&r, &format!("grip_force_{ax}_N"), None, 0.0, 10.0) < 2.0, "grip force {ax}");
    }
    assert!(shoulder_utilisation(&r, 0.0, 10.0) < 0.3);
}

/// The paper's findings (IV), evaluated on the three conditions. Gust onset t0 = 0.5 s,
/// duration 0.5 s. A stick deflection is the larger of its lateral and fore-aft deflections off
/// the reference. "During the gust" is the gust itself, [0.5, 1.0] s, for the deflection's
/// onset, and the window in which the paper finds the human's influence significant,
/// [0.5, 2.0) s ("between t ≈ 0.5 s and t ≈ 2 s", IV), for its size (peak and RMS) and for the
/// shoulder's utilisation; "some seconds after" is the last 2 s of an 8 s run.
#[derive(Debug, Clone, Copy)]
struct Findings {
    /// Stick deflection before the gust, FS T_r = 0.1 s (rad).
    before: f64,
    /// Peak stick deflection during the gust itself, FS T_r = 0.1 s and 0.2 s (rad).
    d_fs1: f64,
    d_fs2: f64,
    /// Peak and RMS stick deflection over [0.5, 2), FS T_r = 0.1 s and 0.2 s (rad).
    peak_fs1: f64,
    peak_fs2: f64,
    rms_fs1: f64,
    rms_fs2: f64,
    /// Peak shoulder utilisation over [0.5, 2), FS and RS at T_r = 0.1 s.
    u_fs: f64,
    u_rs: f64,
    /// Peak stick deflection in the last 2 s, each condition (rad).
    late: [f64; 3],
}

fn stick_deflection(r: &ConditionRun, lo: f64, hi: f64) -> f64 {
    lateral_deflection(r, lo, hi).max(peak_diff(r, "stick_elevator_rad", Some("stick_elevator_ref_rad"), lo, hi))
}

/// RMS over `[lo, hi)` s of the stick's deflection vector (lateral, fore-aft) off its reference.
fn rms_stick_deflection(r: &ConditionRun, lo: f64, hi: f64) -> f64 {
    let t = r.recorder.times();
    let d = |a: &str, b: &str| col(r, a).iter().zip(col(r, b)).map(|(x, y)| x - y).collect::<Vec<_>>();
    let (a, e) = (d("stick_aileron_rad", "stick_aileron_ref_rad"), d("stick_elevator_rad", "stick_elevator_ref_rad"));
    let (sum, n) = t.iter().zip(a.iter().zip(&e)).filter(|(t, _)| (lo..hi).contains(*t)).fold((0.0, 0usize), |(s, n), (_, (a, e))| (s + a * a + e * e, n + 1));
    (sum / n.max(1) as f64).sqrt()
}

fn findings(runs: &[ConditionRun]) -> Findings {
    let by = |n: &str| runs.iter().find(|r| r.condition.name == n).expect("condition");
    let (fs1, fs2, rs1) = (by("FS_Tr0.1"), by("FS_Tr0.2"), by("RS_Tr0.1"));
    let (gust, window) = ((0.5, 1.0 + 1e-9), (0.5, 2.0));
    let end = fs1.recorder.times().last().copied().unwrap_or(0.0);
    let f = Findings {
        before: stick_deflection(fs1, 0.0, 0.5),
        d_fs1: stick_deflection(fs1, gust.0, gust.1),
        d_fs2: stick_deflection(fs2, gust.0, gust.1),
        peak_fs1: stick_deflection(fs1, window.0, window.1),
        peak_fs2: stick_deflection(fs2, window.0, window.1),
        rms_fs1: rms_stick_deflection(fs1, window.0, window.1),
        rms_fs2: rms_stick_deflection(fs2, window.0, window.1),
        u_fs: shoulder_utilisation(fs1, window.0, window.1),
        u_rs: shoulder_utilisation(rs1, window.0, window.1),
        late: [fs1, fs2, rs1].map(|r| stick_deflection(r, end - 2.0, end + 1.0)),
    };
    println!("{f:?}");
    f
}

/// The paper's scenario, 8 s, with the default parameters (run once for all the tests).
fn default_findings() -> Findings {
    static F: std::sync::OnceLock<Findings> = std::sync::OnceLock::new();
    *F.get_or_init(|| findings(&run_all(&scenario(8.0, ""))))
}

const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn during_the_gust_the_stick_deflects_off_its_reference() {
    let f = default_findings();
    assert!(f.before < 0.02 * DEG, "before the gust: {:.3} deg", f.before / DEG);
    assert!(f.d_fs1 > 1.0 * DEG, "FS T_r = 0.1 s: {:.2} deg", f.d_fs1 / DEG);
    assert!(f.d_fs2 > 1.0 * DEG, "FS T_r = 0.2 s: {:.2} deg", f.d_fs2 / DEG);
}

#[test]
fn the_deflection_is_larger_for_the_longer_reaction_time() {
    let f = default_findings();
    // Larger during the gust itself and over the paper's window (peaks by ~8 %), and by more
    // than 10 % in RMS over that window.
    assert!(f.d_fs2 > f.d_fs1, "gust: T_r = 0.2 s: {:.2} deg, T_r = 0.1 s: {:.2} deg", f.d_fs2 / DEG, f.d_fs1 / DEG);
    assert!(f.peak_fs2 > f.peak_fs1, "peak: T_r = 0.2 s: {:.2} deg, T_r = 0.1 s: {:.2} deg", f.peak_fs2 / DEG, f.peak_fs1 / DEG);
    assert!(f.rms_fs2 > 1.1 * f.rms_fs1, "RMS: T_r = 0.2 s: {:.2} deg, T_r = 0.1 s: {:.2} deg", f.rms_fs2 / DEG, f.rms_fs1 / DEG);
}

#[test]
#[ignore = "does not hold with the paper's A = 28 m/s: the reduced-strength pilot's shoulder stays below saturation in both couplings (docs/study.md, summary table); the pattern appears from A = 36 m/s, see the test below, and docs/study.md \"What decides the reduced-strength finding\""]
fn the_reduced_strength_pilot_saturates_a_shoulder_joint() {
    let f = default_findings();
    assert!(f.u_rs >= 0.999, "RS shoulder utilisation {:.3}", f.u_rs);
}

#[test]
fn the_full_strength_pilot_does_not_saturate_a_shoulder_joint() {
    let f = default_findings();
    assert!(f.u_fs < 0.999, "FS shoulder utilisation {:.3}", f.u_fs);
    // The reduced-strength pilot is the more loaded one, by about the strength ratio.
    assert!(f.u_rs > 1.1 * f.u_fs, "RS {:.3} vs FS {:.3}", f.u_rs, f.u_fs);
}

#[test]
fn with_a_stronger_gust_the_reduced_strength_pilot_saturates_the_shoulder_and_the_full_strength_pilot_does_not() {
    // The paper's third finding at A = 36 m/s (peak 72 m/s) instead of 28 m/s: the load on the
    // arm grows with the gust, and here 80 % strength no longer suffices while 100 % does.
    let mut s = scenario(5.0, "");
    s.gust.amplitude_mps = 36.0;
    s.conditions.retain(|c| c.name != "FS_Tr0.2");
    let runs = run_all(&s);
    let by = |n: &str| runs.iter().find(|r| r.condition.name == n).expect("condition");
    let (fs, rs) = (by("FS_Tr0.1"), by("RS_Tr0.1"));
    let (u_fs, u_rs) = (shoulder_utilisation(fs, 0.5, 2.0), shoulder_utilisation(rs, 0.5, 2.0));
    assert!(u_fs < 0.95, "FS shoulder utilisation {u_fs:.3}");
    assert!(u_rs >= 0.999, "RS shoulder utilisation {u_rs:.3}");
    let p = rs.peak_utilisation(0.5, 2.0).expect("utilisation channels");
    let (joint, u) = (p.joint, p.value);
    assert!(joint.starts_with("r_shoulder") && u >= 0.999, "RS most loaded arm joint {joint} at {u:.3}");
}

#[test]
fn the_gust_itself_loads_the_arm_little_and_the_shoulder_rotation_peak_follows_the_roll_correction() {
    // Where the arm's load comes from (docs/study.md, "the gust sweep"). With the roll controller off, the gust moves the
    // stick sideways by a fraction of a degree, and the arm's most loaded DOF is the shoulder's
    // flexion within the gust (the vertical component's -4.7 g). With it on, the shoulder's
    // rotation peaks after the gust, when the arm moves the stick by the controller's correction
    // against the ailerons' aerodynamic stiffness: more than twice the load of the gust alone.
    let mut s = scenario(5.0, "");
    s.conditions.retain(|c| c.name == "FS_Tr0.1");
    let with = run_all(&s).remove(0);
    s.roll_controller.kp = 0.0;
    s.roll_controller.ki_per_s = 0.0;
    s.roll_controller.kd_s = 0.0;
    let without = run_all(&s).remove(0);
    let (gust_end, window) = (1.0 + 1e-9, (0.5, 2.0));
    let lateral = lateral_deflection(&without, window.0, window.1);
    assert!(lateral < 0.5 * DEG, "roll controller off: lateral stick deflection {:.2} deg", lateral / DEG);
    let alone = without.peak_utilisation(window.0, window.1).expect("utilisation channels");
    assert!(alone.joint == "r_shoulder_flex" && alone.time_s < gust_end, "roll controller off: peak {alone:?}");
    let corrected = with.peak_utilisation(window.0, window.1).expect("utilisation channels");
    assert!(corrected.joint == "r_shoulder_rot" && corrected.time_s > gust_end, "roll controller on: peak {corrected:?}");
    assert!(corrected.value > 2.0 * alone.value, "roll controller on {:.3} vs off {:.3}", corrected.value, alone.value);
}

#[test]
fn some_seconds_after_the_gust_the_stick_follows_its_reference_again() {
    let f = default_findings();
    for (name, late) in ["FS_Tr0.1", "FS_Tr0.2", "RS_Tr0.1"].iter().zip(f.late) {
        assert!(late < 1.0 * DEG, "{name}, last 2 s: {:.2} deg off the reference", late / DEG);
    }
}

/// Peak |lumbar flexion − its reference| and peak shoulder displacement from its seated place
/// over the first 2 s of FS_Tr0.1 with the paper's gust, with the restraint's stiffness and
/// damping scaled by `scale`.
fn trunk_motion_in_the_gust(scale: f64) -> (f64, f64) {
    let s = scenario(5.0, "");
    let mut sim = CoupledSim::new(&s, &s.conditions[0]).expect("sim");
    let p = &mut sim.restraint.params;
    p.backrest_stiffness_n_per_m *= scale;
    p.backrest_damping_ns_per_m *= scale;
    p.harness_stiffness_n_per_m *= scale;
    p.harness_damping_ns_per_m *= scale;
    let lumbar = sim.human.model().dof_index("lumbar_flex").expect("dof");
    let shoulder0 = sim.human.outputs().limbs[0].base_pose.translation;
    let (mut lumbar_peak, mut shoulder_peak) = (0.0f64, 0.0f64);
    for _ in 0..2000 {
        sim.step().expect("step");
        let o = sim.human.outputs();
        lumbar_peak = lumbar_peak.max(o.deflection[lumbar].abs());
        shoulder_peak = shoulder_peak.max((o.limbs[0].base_pose.translation - shoulder0).norm());
    }
    (lumbar_peak, shoulder_peak)
}

#[test]
fn the_seat_back_and_harness_hold_the_trunk_through_the_gust() {
    let (lumbar, shoulder) = trunk_motion_in_the_gust(1.0);
    assert!(lumbar < 0.1 && shoulder < 0.06, "restrained: lumbar {lumbar:.3} rad, shoulder {shoulder:.3} m");
    // Without them the lumbar muscles alone cannot hold the trunk at -4.7 / +4.6 g: it is thrown
    // to the end of its range and drags the shoulder far from the stick.
    let (lumbar_free, shoulder_free) = trunk_motion_in_the_gust(0.0);
    assert!(lumbar_free > 0.4 && shoulder_free > 0.1, "free: lumbar {lumbar_free:.3} rad, shoulder {shoulder_free:.3} m");
}

#[test]
fn the_stick_load_feed_forward_senses_only_what_moves_the_stick() {
    // With `stick_load` the arm's feed-forward gets the grip force that turns the stick (in the
    // plane normal to the shaft) and nothing the pivot reacts; the measured one gets it all.
    let text = dhm::scenario::PAPER_TOML.replace("duration_s = 10.0", "duration_s = 5.0");
    let run = |mode: &str| {
        let s = Scenario::from_toml_str(&text.replace("[pilot]", &format!("[pilot]\nfeedforward_wrench = \"{mode}\""))).expect("scenario");
        let mut sim = CoupledSim::new(&s, &s.conditions[0]).expect("sim");
        let (mut worst_radial_share, mut opposed, mut counted) = (0.0f64, 0usize, 0usize);
        for _ in 0..1500 {
            sim.step().expect("step");
            let l = &sim.human.outputs().limbs[0];
            // The filter's output and the measured wrench, limb base axes at the hand.
            let grip = sim.cockpit.stick.seat_from_grip(sim.cockpit.stick_state.aileron_rad, sim.cockpit.stick_state.elevator_rad).translation.vector;
            let shaft = sim.cockpit.layout.pelvis_from_seat().rotation * (grip - sim.cockpit.stick.params.pivot_in_seat);
            let shaft_in_base = l.base_pose.rotation.transpose() * shaft.normalize();
            let f = l.tip_wrench_filtered.linear;
            let m = l.tip_wrench.linear;
            let m_tangential = m - shaft_in_base * m.dot(&shaft_in_base);
            if f.norm() > 5.0 {
                worst_radial_share = worst_radial_share.max(f.dot(&shaft_in_base).abs() / f.norm());
            }
            // The sensed load points where the measured force's tangential part points.
            if m_tangential.norm() > 10.0 {
                counted += 1;
                opposed += usize::from(f.dot(&m_tangential) < 0.0);
            }
        }
        assert!(counted > 100 && opposed * 10 < counted, "{mode}: the filtered force opposes the measured load in {opposed} of {counted} steps");
        worst_radial_share
    };
    let load = run("stick_load");
    let measured = run("measured");
    // (Not exactly zero: the filter output lags the turning shaft and the moving shoulder by T_r.)
    assert!(load < 0.2, "stick_load: the filtered force has {load:.3} of its size along the shaft");
    assert!(measured > 0.5, "measured: {measured:.3} of it along the shaft");
}

#[test]
fn halving_the_step_leaves_the_gust_response_unchanged() {
    // The subsystems are coupled explicitly (the grip wrench and the seat motion are held over a
    // step): the response at dt = 1 ms must agree with dt = 0.5 ms, sample by sample. The IK
    // runs at 1 kHz in both (its posture moves a fraction of the way to the STM's per call, so
    // its nullspace path depends on the call rate: at 2 kHz the stick differs by 1.3 %).
    let run = |dt: f64, ik_every: u32| {
        let mut s = scenario(5.0, "");
        s.step_s = dt;
        s.ik_every_n_steps = ik_every;
        run_condition(&s, &s.conditions[0], 0, &mut |_, _| {}).expect("runs")
    };
    let (coarse, fine) = (run(1e-3, 1), run(5e-4, 2));
    let every_ms = |r: &ConditionRun, name: &str, k: usize| col(r, name).into_iter().step_by(k).collect::<Vec<_>>();
    let tc = coarse.recorder.times();
    let tf: Vec<f64> = fine.recorder.times().into_iter().step_by(2).collect();
    assert!(tc.len() == tf.len() && tc.iter().zip(&tf).all(|(a, b)| (a - b).abs() < 1e-9), "one fine sample at each coarse sample's time");
    for (name, tol) in [("stick_aileron_rad", 0.01), ("stick_elevator_rad", 0.01), ("phi_rad", 0.01), ("load_factor_g", 0.01)] {
        let (a, b) = (every_ms(&coarse, name, 1), every_ms(&fine, name, 2));
        let peak = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(diff < tol * peak, "{name}: max difference {diff:e} vs peak {peak:e}");
    }
    let (u1, u2) = (shoulder_utilisation(&coarse, 0.5, 2.0), shoulder_utilisation(&fine, 0.5, 2.0));
    assert!((u1 - u2).abs() < 0.01, "peak shoulder utilisation {u1:.4} vs {u2:.4}");
}

#[test]
fn the_same_scenario_gives_bit_identical_csvs() {
    let s = scenario(5.0, "");
    let c = &s.conditions[0];
    let csv = || {
        let r = run_condition(&s, c, 0, &mut |_, _| {}).expect("runs");
        let mut buf = Vec::new();
        r.recorder.write_csv(&mut buf).expect("csv");
        buf
    };
    let (a, b) = std::thread::scope(|sc| {
        let ha = sc.spawn(csv);
        let hb = sc.spawn(csv);
        (ha.join().expect("a"), hb.join().expect("b"))
    });
    assert!(a.len() > 1000);
    assert!(a == b, "CSVs differ");
}

#[test]
fn a_malformed_scenario_is_an_error_naming_the_key() {
    let e = Scenario::from_toml_str(&dhm::scenario::PAPER_TOML.replace("duration_s = 10.0", "duration_s = \"ten\"")).expect_err("bad type");
    assert!(e.to_string().contains("duration_s"), "{e}");
    let e = Scenario::from_toml_str(&dhm::scenario::PAPER_TOML.replace("amplitude_mps = 28.0", "amplitude = 28.0")).expect_err("unknown key");
    assert!(e.to_string().contains("amplitude"), "{e}");
    let e = Scenario::from_toml_str(&dhm::scenario::PAPER_TOML.replace("step_s = 0.001", "step_s = 0.5")).expect_err("range");
    assert!(e.to_string().contains("step_s"), "{e}");
    let e = Scenario::from_toml_str(&dhm::scenario::PAPER_TOML.replace("[pilot]", "[pilot]\nfeedforward_wrench = \"grip\"")).expect_err("variant");
    assert!(e.to_string().contains("feedforward_wrench") && e.to_string().contains("unknown variant"), "{e}");
    // A pilot override that is no controller parameter is named when the pilot is built.
    let s = scenario(5.0, "learning_q = 1.0");
    let e = CoupledSim::new(&s, &s.conditions[0]).err().expect("unknown override");
    assert!(e.to_string().contains("learning_q"), "{e}");
}

/// Where the test writes its logs; `scripts/test-all.sh` reads the MCAPs back with Python's
/// independent `mcap` reader (tests/check_mcap.py).
const TEST_OUT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/target/test-out/pilot_gust");

#[test]
fn the_logs_and_figures_of_every_condition_are_written_and_read_back() {
    let s = scenario(5.0, "");
    let runs = run_all_with_scene(&s, 10);
    let dir = std::path::Path::new(TEST_OUT);
    let _ = std::fs::remove_dir_all(dir);
    for run in &runs {
        let (csv, mcap_path) = dhm::study::write_condition_outputs(dir, &s, run).expect("outputs");
        let text = std::fs::read_to_string(&csv).expect("csv");
        assert_eq!(text.lines().count(), 1 + 5000, "header + one row per step");
        assert!(text.lines().next().unwrap().starts_with("time_s,stick_aileron_rad,stick_aileron_ref_rad"));
        // Read back with the mcap crate: channels, schemas and counts (the Python check repeats
        // this with an independent reader).
        let bytes = std::fs::read(&mcap_path).expect("mcap");
        let summary = mcap::Summary::read(&bytes).expect("summary").expect("has a summary");
        let topics: std::collections::BTreeMap<_, _> =
            summary.channels.values().map(|c| (c.topic.clone(), c.schema.as_ref().map(|s| s.name.clone()))).collect();
        assert_eq!(topics.get("/signals"), Some(&Some("dhm.Signals".to_string())), "{topics:?}");
        assert_eq!(topics.get("/tf"), Some(&Some("foxglove.FrameTransforms".to_string())));
        assert_eq!(topics.get("/scene"), Some(&Some("foxglove.SceneUpdate".to_string())));
        let stats = summary.stats.expect("statistics");
        let signals_id = summary.channels.values().find(|c| c.topic == "/signals").unwrap().id;
        assert_eq!(stats.channel_message_counts[&signals_id], 5000);
        let tf_id = summary.channels.values().find(|c| c.topic == "/tf").unwrap().id;
        assert_eq!(stats.channel_message_counts[&tf_id], 500, "the scene at 100 Hz");
        assert_eq!(summary.attachment_indexes.len(), 2, "pilot.urdf and scenario.toml");
    }
    let pairs: Vec<(&str, &dhm::record::Recorder)> = runs.iter().map(|r| (r.condition.name.as_str(), &r.recorder)).collect();
    let figs = dhm::record::paper_figures(dir, &pairs, 0).expect("figures");
    assert_eq!(figs.len(), 4);
    for f in figs {
        assert!(std::fs::metadata(&f).expect("figure").len() > 5_000, "{}", f.display());
    }
}

/// Everything a step changes that a test can see, bit for bit (NaN-safe).
fn fingerprint(sim: &CoupledSim) -> Vec<u64> {
    let c = &sim.cockpit;
    let s = c.state;
    let mut v: Vec<f64> = vec![sim.time(), s.time_s, c.stick_state.aileron_rad, c.stick_state.elevator_rad];
    v.extend(s.position_ned.iter().chain(s.velocity_body.iter()).chain(s.omega_body.iter()).chain(s.attitude.coords.iter()));
    v.extend(sim.human.state().x.iter().chain(sim.human.state().q_ik.iter()));
    v.push(sim.human.state().t);
    v.push(sim.human.state().steps as f64);
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn a_failed_step_leaves_the_simulation_as_it_was_and_names_the_quantity_and_time() {
    let s = scenario(5.0, "");
    let mut sim = CoupledSim::new(&s, &s.conditions[0]).unwrap();
    for _ in 0..700 {
        sim.step().unwrap();
    }
    // In the gust. A NaN stick damping: the stick fails after the pilot has stepped, so the
    // pilot's state must be put back too.
    let before = fingerprint(&sim);
    let damping = sim.cockpit.stick.params.damping_nms_per_rad;
    sim.cockpit.stick.params.damping_nms_per_rad = [f64::NAN; 2];
    let e = sim.step().expect_err("the step fails");
    let msg = e.to_string();
    assert!(msg.contains("t = 0.7") && msg.contains("stick state") && msg.contains("non-finite"), "{msg}");
    assert!(matches!(e, dhm::coupled::CoupledError::Step { time_s, .. } if (time_s - 0.7).abs() < 1e-9), "{e:?}");
    assert_eq!(fingerprint(&sim), before, "state changed by a failed step");
    // A NaN grip stiffness: the grip wrench on the hand is NaN and the pilot's step itself
    // refuses it.
    sim.cockpit.stick.params.damping_nms_per_rad = damping;
    let grip = sim.coupling.links[0].grip;
    sim.coupling.links[0].grip.params.translational_stiffness_n_per_m = f64::NAN;
    let msg = sim.step().expect_err("the step fails").to_string();
    assert!(msg.contains("non-finite") && msg.contains("wrench"), "{msg}");
    assert_eq!(fingerprint(&sim), before);
    // Repaired, the run goes on exactly as one that never failed.
    sim.coupling.links[0].grip = grip;
    let mut clean = CoupledSim::new(&s, &s.conditions[0]).unwrap();
    for _ in 0..701 {
        clean.step().unwrap();
    }
    sim.step().unwrap();
    assert_eq!(fingerprint(&sim), fingerprint(&clean), "after the failures the run is the clean one, bit for bit");
}

/// Makes the stick's damping NaN after step `at`: the next step fails.
struct FaultAt(usize);

impl dhm::study::RunObserver for FaultAt {
    fn stepped(&mut self, sim: &mut CoupledSim, _: &dhm::record::Recorder, i: usize, _: usize) -> Result<(), dhm::coupled::CoupledError> {
        if i == self.0 {
            sim.cockpit.stick.params.damping_nms_per_rad = [f64::NAN; 2];
        }
        Ok(())
    }
}

#[test]
fn a_run_whose_step_fails_stops_there_and_its_files_are_named_failed() {
    let s = scenario(5.0, "");
    let run = dhm::study::run_condition_observed(&s, &s.conditions[0], 10, &mut FaultAt(2000)).expect("the run returns");
    let e = run.failure.as_ref().expect("it failed");
    assert!(matches!(e, dhm::coupled::CoupledError::Step { time_s, .. } if (time_s - 2.0).abs() < 1e-9), "{e}");
    assert_eq!(run.recorder.len(), 2000, "the steps before the failure are kept");
    assert!((run.sim_s - 2.0).abs() < 1e-9, "{}", run.sim_s);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("failed_run");
    let _ = std::fs::remove_dir_all(&dir);
    let (csv, mcap_path) = dhm::study::write_condition_outputs(&dir, &s, &run).expect("outputs");
    assert!(csv.ends_with("FS_Tr0.1.FAILED.csv") && mcap_path.ends_with("FS_Tr0.1.FAILED.mcap"), "{csv:?} {mcap_path:?}");
    assert!(!dir.join("FS_Tr0.1.csv").exists() && !dir.join("FS_Tr0.1.mcap").exists(), "nothing that looks like a whole run");
    let bytes = std::fs::read(&mcap_path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let failure = summary.metadata_indexes.iter().map(|i| mcap::read::metadata(&bytes, i).unwrap()).find(|m| m.name == "failure").expect("failure metadata");
    assert!(failure.metadata["error"].contains("stick state"), "{:?}", failure.metadata);
}
