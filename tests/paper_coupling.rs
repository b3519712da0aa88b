//! The paper's stick coupling: the stick follows the hand's grip point, the
//! hand receives only the hinge torques' force through the lever arm, and the keys that choose
//! the coupling (and the trim device) refuse unknown values naming the key and the accepted ones.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm::cockpit::{CockpitLayout, Stick};
use dhm::coupled::CoupledSim;
use dhm::scenario::{Scenario, StickCoupling};
use nalgebra::Vector3;

fn scenario(coupling: &str) -> Scenario {
    let text = dhm::scenario::PAPER_TOML
        .replace("stick_coupling = \"grip\"", &format!("stick_coupling = \"{coupling}\""))
        .replace("compare_stick_couplings = [\"paper\"]", "compare_stick_couplings = []");
    Scenario::from_toml_str(&text).unwrap()
}

/// What one step of `sim` used and produced, taken around `sim.step()`.
struct Step {
    t: f64,
    /// The hand's grasp point and its velocity at the step's start (seat frame).
    grasp: Vector3<f64>,
    grasp_velocity: Vector3<f64>,
    /// The hand's `r_grip` origin at the step's start (seat frame).
    tip: Vector3<f64>,
    sample: dhm::coupled::Sample,
    /// The stick torques of the hinge moments (and trim tabs) in the sample (N m).
    hinge_torque: [f64; 2],
}

fn run(coupling: &str, steps: usize) -> (CoupledSim, Vec<Step>) {
    let s = scenario(coupling);
    let mut sim = CoupledSim::new(&s, &s.conditions[2]).unwrap();
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let g = sim.grasp_motion().unwrap();
        let seat_from_pelvis = sim.cockpit.layout.seat_from_pelvis;
        let tip = (seat_from_pelvis * sim.human.frame_pose("r_grip").unwrap().to_isometry()).translation.vector;
        let sample = *sim.step().unwrap();
        let hinge_torque = sim.cockpit.stick.hinge_torques(&sample.hinge, sample.air.dynamic_pressure_pa);
        out.push(Step { t: sample.t, grasp: g.pose.translation.vector, grasp_velocity: g.linear_velocity, tip, sample, hinge_torque });
    }
    (sim, out)
}

/// The stick angles that point the shaft at `p` (seat frame), written independently of
/// `Stick::state_from_point`: the shaft direction is `Rx(φ*_ail) Ry(φ*_ele) z`.
fn angles_towards(stick: &Stick, p: &Vector3<f64>) -> (f64, f64) {
    let d = (p - stick.params.pivot_in_seat).normalize();
    let elevator = d.x.asin();
    let aileron = (-d.y / elevator.cos()).atan2(d.z / elevator.cos());
    (aileron, elevator)
}

#[test]
fn in_the_paper_coupling_the_stick_follows_the_hand_and_the_pivot_transmits_no_force() {
    // RS_Tr0.1 through the gust and 0.5 s after it.
    let (sim, steps) = run("paper", 1500);
    let stick = &sim.cockpit.stick;
    let mut peak_force: f64 = 0.0;
    for st in &steps {
        let s = &st.sample;
        // The stick's angles are the ones the hand's pose gives, to round-off.
        let (a, e) = angles_towards(stick, &st.grasp);
        assert!((s.stick.aileron_rad - a).abs() < 1e-12 && (s.stick.elevator_rad - e).abs() < 1e-12, "t = {}: {:?} vs ({a}, {e})", st.t, s.stick);
        let f = s.grip.force_on_hand;
        peak_force = peak_force.max(f.norm());
        // No force along the shaft (the pivot carries nothing of the arm) and no moment about
        // the grip point (m¹ = 0): the torque about the hand's tip frame is that of f at the grasp.
        let shaft = (st.grasp - stick.params.pivot_in_seat).normalize();
        assert!(f.dot(&shaft).abs() <= 1e-9 * (1.0 + f.norm()), "t = {}: axial {} N", st.t, f.dot(&shaft));
        let m = (st.grasp - st.tip).cross(&f);
        assert!((s.grip.torque_on_hand - m).norm() <= 1e-9 * (1.0 + m.norm()), "t = {}: {:?} vs {m:?}", st.t, s.grip.torque_on_hand);
        // The force the hand exerts on the stick balances the hinge torques about both axes.
        let r = st.grasp - stick.params.pivot_in_seat;
        let axes = Stick::axes_in_seat(s.stick.aileron_rad);
        for (i, axis) in axes.iter().enumerate() {
            let tau = axis.dot(&r.cross(&s.grip.force_on_handle));
            assert!((tau + st.hinge_torque[i]).abs() <= 1e-9 * (1.0 + st.hinge_torque[i].abs()), "t = {}, axis {i}: {tau} vs {}", st.t, st.hinge_torque[i]);
        }
    }
    assert!(peak_force > 10.0, "the gust's hinge moments reach the hand: peak {peak_force} N");
    // After the last step the stick is where the hand has moved it.
    let g = sim.grasp_motion().unwrap();
    let (a, e) = angles_towards(stick, &g.pose.translation.vector);
    assert!((sim.cockpit.stick_state.aileron_rad - a).abs() < 1e-12 && (sim.cockpit.stick_state.elevator_rad - e).abs() < 1e-12);
}

#[test]
fn energy_flows_between_hand_and_stick_only_through_the_hinge_torques() {
    let (sim, steps) = run("paper", 1500);
    let dt = sim.dt();
    // The power the stick puts into the hand, f·v at the grasp point, against the power of
    // the hinge torques at the stick's rates taken by central differences of its recorded
    // angles (no use of the coupling's own rate formula).
    let (mut w_hand, mut w_hinge, mut w_abs, mut worst, mut p_max) = (0.0, 0.0, 0.0, 0.0f64, 0.0f64);
    for k in 1..steps.len() - 1 {
        let s = &steps[k];
        let rate = |f: fn(&dhm::cockpit::StickState) -> f64| (f(&steps[k + 1].sample.stick) - f(&steps[k - 1].sample.stick)) / (2.0 * dt);
        let rates = [rate(|x| x.aileron_rad), rate(|x| x.elevator_rad)];
        let p_hand = s.sample.grip.force_on_hand.dot(&s.grasp_velocity);
        let p_hinge = s.hinge_torque[0] * rates[0] + s.hinge_torque[1] * rates[1];
        w_hand += p_hand * dt;
        w_hinge += p_hinge * dt;
        w_abs += p_hand.abs() * dt;
        worst = worst.max((p_hand - p_hinge).abs());
        p_max = p_max.max(p_hand.abs());
    }
    assert!(p_max > 1.0, "the hinge torques do work on the hand in the gust: peak {p_max} W");
    assert!(worst < 0.02 * p_max, "power: worst difference {worst} W of a peak {p_max} W");
    assert!((w_hand - w_hinge).abs() < 0.01 * w_abs, "work: hand {w_hand} J, hinge {w_hinge} J (of {w_abs} J moved)");
}

#[test]
fn in_the_grip_coupling_the_shaft_carries_the_arm_in_the_gust() {
    // The difference the paper's coupling removes: with the grip spring-damper the stick's
    // shaft pushes along itself on the hand under the gust's vertical load.
    let (sim, steps) = run("grip", 1000);
    let stick = &sim.cockpit.stick;
    let axial = steps
        .iter()
        .filter(|s| (0.5..1.0).contains(&s.t))
        .map(|s| {
            let shaft = Stick::shaft_rotation(s.sample.stick.aileron_rad, s.sample.stick.elevator_rad) * Vector3::z();
            s.sample.grip.force_on_hand.dot(&shaft).abs()
        })
        .fold(0.0, f64::max);
    assert!(axial > 20.0, "peak axial grip force in the gust {axial} N");
    assert_eq!(stick.params.trim_device, dhm::cockpit::TrimDevice::Tab);
}

#[test]
fn the_keys_refuse_unknown_couplings_and_trim_devices_naming_the_accepted_values() {
    let text = dhm::scenario::PAPER_TOML.replace("stick_coupling = \"grip\"", "stick_coupling = \"rigid\"");
    let e = Scenario::from_toml_str(&text).unwrap_err().to_string();
    assert!(e.contains("stick_coupling") && e.contains("grip") && e.contains("paper"), "{e}");
    let text = dhm::scenario::PAPER_TOML.replace("compare_stick_couplings = [\"paper\"]", "compare_stick_couplings = [\"grip\"]");
    let e = Scenario::from_toml_str(&text).unwrap_err().to_string();
    assert!(e.contains("compare_stick_couplings[0]") && e.contains("already"), "{e}");
    let s = Scenario::builtin();
    assert_eq!(s.stick_couplings(), vec![StickCoupling::Grip, StickCoupling::Paper], "the built-in study runs both");
    let text = dhm::cockpit::CENTRE_STICK_TOML.replace("trim_device = \"tab\"", "trim_device = \"servo\"");
    assert_ne!(text, dhm::cockpit::CENTRE_STICK_TOML, "fixture: the key is in the built-in file");
    let e = CockpitLayout::from_toml_str(&text).unwrap_err().to_string();
    assert!(e.contains("trim_device") && e.contains("tab") && e.contains("spring"), "{e}");
}

#[test]
fn the_papers_findings_that_hold_in_its_coupling() {
    // The three conditions in the paper's coupling, 5 s; windows as tests/pilot_gust.rs.
    let mut s = scenario("paper");
    s.duration_s = 5.0;
    let runs: Vec<_> = std::thread::scope(|sc| {
        let hs: Vec<_> = s.conditions.iter().map(|c| sc.spawn(|| dhm::study::run_condition(&s, c, 0, &mut |_, _| {}).unwrap())).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let by = |n: &str| runs.iter().find(|r| r.condition.name == n).unwrap();
    let (fs1, fs2, rs) = (by("FS_Tr0.1"), by("FS_Tr0.2"), by("RS_Tr0.1"));
    let deflection = |r: &dhm::study::ConditionRun| {
        let [a, e] = r.peak_stick_deflection(0.5, 2.0).unwrap();
        a.value.max(e.value)
    };
    // The longer reaction time deflects the stick more (paper Fig. 6).
    assert!(deflection(fs2) > 1.1 * deflection(fs1), "T_r = 0.2 s: {} rad, 0.1 s: {} rad", deflection(fs2), deflection(fs1));
    // Within the gust the most loaded arm DOF is the shoulder's rotation (paper Fig. 7), which
    // in the grip coupling it is not (the shoulder's flexion, tests/pilot_gust.rs).
    let in_gust = rs.peak_utilisation(0.5, 1.0).unwrap();
    assert_eq!(in_gust.joint, "r_shoulder_rot", "{in_gust:?}");
    // The full-strength pilot does not saturate; the reduced-strength one is the more loaded.
    let (u_fs, u_rs) = (fs1.peak_utilisation(0.5, 2.0).unwrap().value, rs.peak_utilisation(0.5, 2.0).unwrap().value);
    assert!(u_fs < 0.999 && u_rs > 1.1 * u_fs, "FS {u_fs:.3}, RS {u_rs:.3}");
}
