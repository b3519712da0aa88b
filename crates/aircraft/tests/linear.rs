//! Linearisation against the nonlinear model, and modes against the classical approximations.

use aircraft::linear::{state_from_vector, vector_from_state, NX};
use aircraft::{modes, Aircraft, ModeKind, Wind};
use nalgebra::SVector;

fn setup() -> (Aircraft, aircraft::Trim, aircraft::StateMatrix, aircraft::InputMatrix) {
    let ac = Aircraft::airplane_a();
    let trim = ac.trim_level(1500.0, 67.0).expect("trim");
    let (a, b) = ac.linearize(&trim).expect("linearize");
    (ac, trim, a, b)
}

#[test]
fn linearisation_matches_forward_differences_of_the_public_derivatives() {
    // Independent path: forward differences (h = 1e-4) of Aircraft::derivatives on states
    // perturbed in body velocity and rate, compared with rows u̇..ṙ of A.
    let (ac, trim, a, b) = setup();
    let d0 = ac.derivatives(0.0, &trim.state, &trim.controls, &Wind::None).expect("valid");
    let f0 = [d0.velocity_dot_body, d0.omega_dot_body];
    for col in 0..6 {
        let mut s = trim.state;
        let h = 1e-4;
        if col < 3 {
            s.velocity_body[col] += h;
        } else {
            s.omega_body[col - 3] += h;
        }
        let d = ac.derivatives(0.0, &s, &trim.controls, &Wind::None).expect("valid");
        let f = [d.velocity_dot_body, d.omega_dot_body];
        for row in 0..6 {
            let fd = (f[row / 3][row % 3] - f0[row / 3][row % 3]) / h;
            let tol = 1e-3 * (1.0 + a[(row, col)].abs());
            assert!((fd - a[(row, col)]).abs() < tol, "A({row},{col}) = {} but finite difference {fd}", a[(row, col)]);
        }
    }
    // B: forward differences in each control (aileron, elevator, rudder [rad]; thrust [N]).
    for col in 0..4 {
        let h = if col == 3 { 1.0 } else { 1e-4 };
        let mut c = trim.controls;
        match col {
            0 => c.aileron += h,
            1 => c.elevator += h,
            2 => c.rudder += h,
            _ => c.thrust += h,
        }
        let d = ac.derivatives(0.0, &trim.state, &c, &Wind::None).expect("valid");
        let f = [d.velocity_dot_body, d.omega_dot_body];
        for row in 0..6 {
            let fd = (f[row / 3][row % 3] - f0[row / 3][row % 3]) / h;
            let tol = 1e-3 * (1.0 + b[(row, col)].abs());
            assert!((fd - b[(row, col)]).abs() < tol, "B({row},{col}) = {} but finite difference {fd}", b[(row, col)]);
        }
    }
    // Elevator column: q̇ per rad of elevator is negative (TE down pitches nose down).
    assert!(b[(4, 1)] < 0.0);
    // Aileron column: ṗ per rad positive (right wing down).
    assert!(b[(3, 0)] > 0.0);
}

#[test]
fn gravity_and_kinematic_entries_have_their_analytic_values() {
    let (ac, trim, a, _) = setup();
    let g = ac.gravity_mps2;
    let th = trim.alpha_rad;
    let close = |x: f64, y: f64, what: &str| assert!((x - y).abs() < 1e-5 * (1.0 + y.abs()), "{what}: {x} vs {y}");
    close(a[(0, 7)], -g * th.cos(), "du/dθ");
    close(a[(2, 7)], -g * th.sin(), "dw/dθ");
    close(a[(1, 6)], g * th.cos(), "dv/dφ");
    close(a[(7, 4)], 1.0, "dθ/dq");
    close(a[(6, 3)], 1.0, "dφ/dp");
    close(a[(11, 2)], th.cos(), "dz/dw");
}

#[test]
fn linear_model_predicts_the_nonlinear_response_to_a_small_perturbation() {
    let (ac, trim, a, _) = setup();
    let x0 = vector_from_state(&trim.state);
    let mut dx = SVector::<f64, NX>::zeros();
    dx[1] = 0.5; // v
    dx[2] = 0.5; // w
    dx[3] = 0.02; // p
    dx[4] = 0.01; // q
    let mut s = state_from_vector(&(x0 + dx));
    let dt = 0.01;
    let mut lin = dx;
    let rk4 = |x: &SVector<f64, NX>| {
        let k1 = a * x;
        let k2 = a * (x + k1 * (dt / 2.0));
        let k3 = a * (x + k2 * (dt / 2.0));
        let k4 = a * (x + k3 * dt);
        x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (dt / 6.0)
    };
    let mut max_dev: f64 = 0.0;
    let mut max_lin: f64 = 0.0;
    for _ in 0..300 {
        s = ac.step(dt, &s, &trim.controls, &Wind::None).expect("step");
        lin = rk4(&lin);
        let nl = vector_from_state(&s) - x0;
        // Compare the dynamic states (velocities, rates, angles); positions grow trivially.
        for k in 0..9 {
            max_dev = max_dev.max((nl[k] - lin[k]).abs() / [1.0, 1.0, 1.0, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02][k]);
            max_lin = max_lin.max(lin[k].abs() / [1.0, 1.0, 1.0, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02][k]);
        }
    }
    assert!(max_lin > 0.1, "the perturbation must excite the model");
    assert!(max_dev < 0.03 * max_lin, "linear vs nonlinear deviation {max_dev} (scale {max_lin})");
}

#[test]
fn modes_agree_with_the_classical_approximations() {
    let (ac, trim, a, _) = setup();
    let m = modes(&a);
    let get = |k: ModeKind| *m.iter().find(|x| x.kind == k).unwrap_or_else(|| panic!("mode {k:?} missing in {m:?}"));
    for k in [ModeKind::ShortPeriod, ModeKind::Phugoid, ModeKind::DutchRoll, ModeKind::RollSubsidence, ModeKind::Spiral] {
        let _ = get(k);
    }
    let af = &ac.airframe;
    let air = ac.atmosphere.at(1500.0).expect("atm");
    let u = trim.airspeed_mps;
    let qs = 0.5 * air.density_kg_m3 * u * u * af.geometry.wing_area_m2;
    let (c, b, mass) = (af.geometry.chord_m, af.geometry.span_m, af.mass.mass_kg);
    let (ixx, iyy, izz) = (af.mass.inertia_kg_m2[(0, 0)], af.mass.inertia_kg_m2[(1, 1)], af.mass.inertia_kg_m2[(2, 2)]);
    let co = &af.aero;
    let cd1 = co.cd0 + co.k_induced * (co.cl0 + co.cl_alpha * trim.alpha_rad + co.cl_de * trim.elevator_rad).powi(2);
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();

    // Two-DOF short period (Nelson/Roskam): ωn² = Zα Mq/U − Mα, 2ζωn = −(Mq + Mα̇ + Zα/U).
    let z_a = -qs * (co.cl_alpha + cd1) / mass;
    let m_a = qs * c * co.cm_alpha / iyy;
    let m_q = qs * c * c * co.cm_q / (2.0 * u * iyy);
    let m_ad = qs * c * c * co.cm_alpha_dot / (2.0 * u * iyy);
    let wn = (z_a * m_q / u - m_a).sqrt();
    let zeta = -(m_q + m_ad + z_a / u) / (2.0 * wn);
    let sp = get(ModeKind::ShortPeriod);
    assert!(rel(sp.natural_frequency_rad_s, wn) < 0.10, "short period wn {} vs {wn}", sp.natural_frequency_rad_s);
    assert!(rel(sp.damping_ratio, zeta) < 0.10, "short period zeta {} vs {zeta}", sp.damping_ratio);

    // Roll subsidence: λ = Lp = q̄ S b² Clp / (2 U Ixx).
    let lp = qs * b * b * co.cl_p / (2.0 * u * ixx);
    let roll = get(ModeKind::RollSubsidence);
    assert!(rel(roll.eigenvalue.re, lp) < 0.10, "roll {} vs Lp {lp}", roll.eigenvalue.re);
    assert!(rel(roll.time_constant_s, -1.0 / lp) < 0.10);

    // Two-DOF Dutch roll (β, r): ωn² = Nβ + Yβ Nr/U, Re λ = (Yβ/U + Nr)/2.
    let y_b = qs * co.cy_beta / mass;
    let n_b = qs * b * co.cn_beta / izz;
    let n_r = qs * b * b * co.cn_r / (2.0 * u * izz);
    let wn_dr = (n_b + y_b * n_r / u).sqrt();
    let re_dr = 0.5 * (y_b / u + n_r);
    let dr = get(ModeKind::DutchRoll);
    assert!(rel(dr.natural_frequency_rad_s, wn_dr) < 0.10, "Dutch roll wn {} vs {wn_dr}", dr.natural_frequency_rad_s);
    assert!(rel(dr.eigenvalue.re, re_dr) < 0.10, "Dutch roll Re {} vs {re_dr}", dr.eigenvalue.re);

    // Phugoid (Lanchester): ωn ≈ √2 g/U; lightly damped.
    let ph = get(ModeKind::Phugoid);
    let wn_ph = 2f64.sqrt() * ac.gravity_mps2 / u;
    assert!(rel(ph.natural_frequency_rad_s, wn_ph) < 0.20, "phugoid wn {} vs {wn_ph}", ph.natural_frequency_rad_s);
    assert!(ph.damping_ratio > 0.0 && ph.damping_ratio < 0.2);
    // Spiral: slow real root.
    let sp = get(ModeKind::Spiral);
    assert!(sp.eigenvalue.re.abs() < 0.1 && sp.eigenvalue.im == 0.0);
}
