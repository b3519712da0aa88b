//! The trim tabs' hinge moment scales with dynamic pressure, and the stick
//! forces at trim (part 3): the static gradients against the hinge-moment formula, the pull-up
//! that the elevator force per g is taken from.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use aircraft::{Aircraft, AircraftState, Trim, Wind};
use dhm::cockpit::{pull_up, CockpitLayout, Stick, StickForces, StickParams, StickTrim, TrimDevice};

/// The paper's trim (1500 m, 67.09 m/s) and the built-in stick zeroed there, as `CoupledSim` does.
fn trimmed(params: StickParams) -> (Aircraft, Trim, Stick) {
    let ac = Aircraft::airplane_a();
    let trim = ac.trim_level(1500.0, 67.09).unwrap();
    let hinge = ac.hinge_moments(&trim.state, &trim.controls, &Wind::None).unwrap();
    let qbar = ac.air_data(0.0, &trim.state, &Wind::None).unwrap().dynamic_pressure_pa;
    let st = StickTrim { aileron_rad: trim.controls.aileron, elevator_rad: trim.controls.elevator, hinge, dynamic_pressure_pa: qbar };
    let stick = Stick::new(params, &ac.airframe.limits, st).unwrap();
    (ac, trim, stick)
}

/// The trimmed state flown at `k` times the airspeed: same α, β, attitude and rates, q̄ · k².
fn faster(trim: &Trim, k: f64) -> AircraftState {
    AircraftState { velocity_body: trim.state.velocity_body * k, ..trim.state }
}

/// The elevator angle at which the stick's elevator torque is zero, for `state` (secant).
fn zero_force_elevator(ac: &Aircraft, stick: &Stick, state: &AircraftState, trim: &Trim) -> f64 {
    let qbar = ac.air_data(0.0, state, &Wind::None).unwrap().dynamic_pressure_pa;
    let torque = |de: f64| {
        let c = aircraft::Controls { elevator: de, ..trim.controls };
        let h = ac.hinge_moments(state, &c, &Wind::None).unwrap();
        stick.hinge_torques(&h, qbar)[1]
    };
    let (mut a, mut b) = (trim.controls.elevator - 0.1, trim.controls.elevator + 0.1);
    for _ in 0..50 {
        let (fa, fb) = (torque(a), torque(b));
        if fb == fa {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        a = b;
        b = c;
    }
    b
}

#[test]
fn the_trim_tab_keeps_the_zero_force_point_at_the_trim_deflection_as_dynamic_pressure_changes() {
    let (ac, trim, stick) = trimmed(CockpitLayout::builtin().stick);
    assert_eq!(stick.params.trim_device, TrimDevice::Tab, "the built-in cockpit's trim");
    let mut spring = CockpitLayout::builtin().stick;
    spring.trim_device = TrimDevice::Spring;
    let (_, _, spring) = trimmed(spring);
    let h0 = stick.trim.hinge;
    // The trimmed elevator hinge moment is what the tab has to cancel: not a negligible one.
    assert!(h0.elevator.abs() > 1.0, "trimmed elevator hinge moment {} N m", h0.elevator);
    for k in [0.7, 0.9, 1.1, 1.3] {
        let s = faster(&trim, k);
        let de = zero_force_elevator(&ac, &stick, &s, &trim);
        assert!((de - trim.controls.elevator).abs() < 1e-9, "k = {k}: zero-force elevator {de} rad vs trim {} rad", trim.controls.elevator);
        // A trim spring's constant moment moves the zero-force point by
        // (1/k² − 1) H_trim / (dH/dδe): more than 0.1° here for these speeds.
        let ds = zero_force_elevator(&ac, &spring, &s, &trim) - trim.controls.elevator;
        let want = (1.0 / (k * k) - 1.0) * h0.elevator
            / (ac.airframe.hinge.elevator.ch_delta
                * stick.trim.dynamic_pressure_pa
                * ac.airframe.hinge.elevator.dynamic_pressure_ratio
                * ac.airframe.hinge.elevator.area_m2
                * ac.airframe.hinge.elevator.chord_m);
        assert!(ds.abs() > 0.1f64.to_radians() && (ds / want - 1.0).abs() < 1e-6, "k = {k}: a trim spring leaves it {ds} rad off trim, want {want}");
        // The aileron's too: zero stick torque at the trimmed aileron at any q̄.
        let h = ac.hinge_moments(&s, &trim.controls, &Wind::None).unwrap();
        let q = ac.air_data(0.0, &s, &Wind::None).unwrap().dynamic_pressure_pa;
        assert!(stick.hinge_torques(&h, q)[0].abs() < 1e-9 * (1.0 + h0.aileron.abs()), "k = {k}");
    }
}

#[test]
fn static_stick_force_gradients_follow_the_hinge_moment_formula_and_the_gearing() {
    let layout = CockpitLayout::builtin();
    let (ac, trim, stick) = trimmed(layout.stick);
    let f = StickForces::at_trim(&ac, &trim, &stick).unwrap();
    // A second formulation from the airframe data: H = η q̄ S c Ch_δ δ (the aileron: both
    // sides, 2×), the grip force |H'| / (n_G L) per radian of surface angle.
    let qbar = ac.air_data(0.0, &trim.state, &Wind::None).unwrap().dynamic_pressure_pa;
    let (a, e) = (&ac.airframe.hinge.aileron, &ac.airframe.hinge.elevator);
    let l = layout.stick.length_m;
    let want_a = -2.0 * a.dynamic_pressure_ratio * qbar * a.area_m2 * a.chord_m * a.ch_delta / l * 1f64.to_radians();
    let want_e = -e.dynamic_pressure_ratio * qbar * e.area_m2 * e.chord_m * e.ch_delta / l * 1f64.to_radians();
    assert!((f.aileron_n_per_deg / want_a - 1.0).abs() < 1e-3, "{} vs {want_a} N/deg", f.aileron_n_per_deg);
    assert!((f.elevator_n_per_deg / want_e - 1.0).abs() < 1e-3, "{} vs {want_e} N/deg", f.elevator_n_per_deg);
    // Restoring (the air pushes the stick back to trim), and the full aileron is the gradient
    // times the larger travel from trim, within the lever's cos of the small elevator angle.
    assert!(f.aileron_n_per_deg > 0.0 && f.elevator_n_per_deg > 0.0);
    let travel = (ac.airframe.limits.aileron.max - trim.controls.aileron).max(trim.controls.aileron - ac.airframe.limits.aileron.min);
    assert!((f.full_aileron_n / (want_a * travel.to_degrees()) - 1.0).abs() < 1e-2, "{} N", f.full_aileron_n);
    // A gearing of 2 halves the force per degree of surface (τ* = H / n_G at the same lever).
    let mut p2 = layout.stick;
    p2.cable_gearing = 2.0;
    let (_, _, stick2) = trimmed(p2);
    let f2 = StickForces::at_trim(&ac, &trim, &stick2).unwrap();
    assert!((f2.aileron_n_per_deg / f.aileron_n_per_deg - 0.5).abs() < 1e-6);
    assert!((f2.elevator_n_per_g / f.elevator_n_per_g - 0.5).abs() < 1e-6);
}

#[test]
fn the_pull_up_has_the_load_factor_it_was_solved_for_and_needs_a_pull() {
    let (ac, trim, stick) = trimmed(CockpitLayout::builtin().stick);
    let mut last_de = f64::INFINITY;
    for n in [1.0, 2.0, 3.8] {
        let p = pull_up(&ac, &trim, n).unwrap();
        let alpha = p.state.euler()[1];
        // q = (n − 1) g / V and θ = α give n cos α at the cg: a wrong sign of q or of the body z
        // axis would give 2 − n or −n.
        assert!((p.load_factor - n * alpha.cos()).abs() < 1e-6, "n = {n}: {} at α = {alpha}", p.load_factor);
        // More load factor needs more nose-up (more negative) elevator.
        assert!(p.controls.elevator < last_de, "n = {n}: δe = {}", p.controls.elevator);
        last_de = p.controls.elevator;
    }
    let at1 = pull_up(&ac, &trim, 1.0).unwrap();
    assert!((at1.controls.elevator - trim.controls.elevator).abs() < 1e-6, "n = 1 is the trim");
    let f = StickForces::at_trim(&ac, &trim, &stick).unwrap();
    assert!(f.elevator_n_per_g > 0.0, "a pull-up needs a pull: {} N/g", f.elevator_n_per_g);
}
