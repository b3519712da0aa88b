//! Thrust that varies with speed: the constant-power propeller of Table B1 (`C_Tx_u = −3 C_Tx1`)
//! against the paper's constant thrust, in the thrust law, the trim, the linearisation and the
//! phugoid.

use aircraft::{modes, Aircraft, Airframe, ModeKind, PropulsionModel, Trim};

fn with_model(model: PropulsionModel) -> Aircraft {
    let mut af = Airframe::airplane_a();
    af.propulsion.model = model;
    Aircraft::new(af).expect("valid airframe")
}

/// Body-x component of the trim's air-relative velocity (still air).
fn axial_airspeed(trim: &Trim) -> f64 {
    trim.state.velocity_body.x
}

#[test]
fn the_built_in_propeller_is_at_constant_power_and_a_setting_is_the_thrust_at_the_reference_speed() {
    let af = Airframe::airplane_a();
    let p = af.propulsion;
    assert_eq!(p.model, PropulsionModel::ConstantPower);
    assert!((p.reference_airspeed_mps - af.reference.airspeed_mps).abs() < 1e-12, "V_ref defaults to the [reference] airspeed");
    let setting = 1200.0;
    assert!((p.thrust(setting, p.reference_airspeed_mps) - setting).abs() < 1e-9);
    for u in [40.0, 55.0, 67.09, 80.0, 95.0] {
        let t = p.thrust(setting, u);
        assert!((t * u - setting * p.reference_airspeed_mps).abs() < 1e-6 * setting * u, "T u = const at u = {u}: T = {t}");
    }
    // Slower than P / T_max the thrust is held at the paper's 2700 N.
    assert_eq!(p.thrust(setting, 20.0), 2700.0);
    assert_eq!(p.thrust(0.0, 60.0), 0.0);
    let constant = aircraft::Propulsion { model: PropulsionModel::ConstantThrust, ..p };
    for u in [20.0, 67.09, 95.0] {
        assert_eq!(constant.thrust(setting, u), setting);
    }
}

#[test]
fn both_models_trim_to_the_same_flight_and_differ_only_in_the_setting() {
    let power = with_model(PropulsionModel::ConstantPower);
    let thrust = with_model(PropulsionModel::ConstantThrust);
    let v_ref = power.airframe.propulsion.reference_airspeed_mps;
    for v in [50.0, v_ref, 80.0] {
        let tp = power.trim_level(1500.0, v).expect("trim, constant power");
        let tt = thrust.trim_level(1500.0, v).expect("trim, constant thrust");
        // The same delivered thrust balances the same drag: α, δe and T agree.
        assert!((tp.alpha_rad - tt.alpha_rad).abs() < 1e-9, "α at {v} m/s");
        assert!((tp.elevator_rad - tt.elevator_rad).abs() < 1e-9, "δe at {v} m/s");
        assert!((tp.thrust_n - tt.thrust_n).abs() < 1e-6, "T at {v} m/s: {} vs {}", tp.thrust_n, tt.thrust_n);
        assert!((tt.controls.thrust - tt.thrust_n).abs() < 1e-9, "constant thrust: the setting is the thrust");
        // Constant power: the setting is the thrust the same power gives at V_ref.
        let expected_setting = tp.thrust_n * axial_airspeed(&tp) / v_ref;
        assert!((tp.controls.thrust - expected_setting).abs() < 1e-6, "setting at {v} m/s: {} vs {expected_setting}", tp.controls.thrust);
        assert!(tp.max_residual() < 1e-10);
    }
}

#[test]
fn the_linearisation_carries_the_propeller_speed_derivative() {
    let power = with_model(PropulsionModel::ConstantPower);
    let thrust = with_model(PropulsionModel::ConstantThrust);
    let tp = power.trim_level(1500.0, 67.09).expect("trim");
    let tt = thrust.trim_level(1500.0, 67.09).expect("trim");
    let (ap, bp) = power.linearize(&tp).expect("linearise");
    let (at, bt) = thrust.linearize(&tt).expect("linearise");
    let af = &power.airframe;
    let (m, ixx) = (af.mass.mass_kg, af.mass.inertia_kg_m2[(0, 0)]);
    let u = axial_airspeed(&tp);
    // ∂T/∂u = −T/u for T u = const: X_u gains −T/(m u), L_u gains s C_q (−T/u)/Ixx (Ixz = 0).
    let dt_du = -tp.thrust_n / u;
    let d_xu = ap[(0, 0)] - at[(0, 0)];
    assert!((d_xu - dt_du / m).abs() < 1e-3 * (dt_du / m).abs(), "ΔX_u {d_xu} vs {}", dt_du / m);
    let p = &af.propulsion;
    let d_lu = ap[(3, 0)] - at[(3, 0)];
    let expected_lu = p.torque_sign * p.torque_coefficient_m * dt_du / ixx;
    assert!((d_lu - expected_lu).abs() < 1e-3 * expected_lu.abs(), "ΔL_u {d_lu} vs {expected_lu}");
    // ẇ and q̇ see ΔX_u only through α̇ = (u ẇ − w u̇)/V² (the CL_α̇ and Cm_α̇ terms), a
    // fraction of order w/u = tan α; nothing else in the state matrix depends on the model
    // (w does not enter T).
    for i in [2, 4] {
        let d = (ap[(i, 0)] - at[(i, 0)]).abs();
        assert!(d < 0.05 * d_xu.abs(), "A[{i},0] changed by {d}, ΔX_u = {d_xu}");
    }
    for i in 0..12 {
        for j in 0..12 {
            if ![(0, 0), (2, 0), (3, 0), (4, 0)].contains(&(i, j)) {
                assert!((ap[(i, j)] - at[(i, j)]).abs() < 1e-6 * (1.0 + at[(i, j)].abs()), "A[{i},{j}]: {} vs {}", ap[(i, j)], at[(i, j)]);
            }
        }
    }
    // At V_ref the setting's input column is the same (∂T/∂T_set = V_ref/u ≈ 1/cos α).
    assert!((bp[(0, 3)] - bt[(0, 3)] * af.propulsion.reference_airspeed_mps / u).abs() < 1e-6 * bt[(0, 3)].abs());
}

#[test]
fn the_phugoid_damps_as_the_classical_approximation_with_roskams_c_tx_u_says() {
    // Two-DOF phugoid (u, θ) of Roskam Part I §5.2 / Nelson §4.5: λ² − X_u λ − g Z_u / U = 0,
    // so Re λ = X_u/2 with X_u = −q̄S (C_Du + 2 C_D1)/(m U) + q̄S (C_Tx_u + 2 C_Tx1)/(m U).
    // C_Tx_u = −3 C_Tx1 (constant power, Table B1's −0.096) or −2 C_Tx1 (constant thrust); C_Du = 0.
    let mut re = [0.0; 2];
    let mut xu = [0.0; 2];
    for (k, model) in [PropulsionModel::ConstantPower, PropulsionModel::ConstantThrust].into_iter().enumerate() {
        let ac = with_model(model);
        let trim = ac.trim_level(1500.0, 67.09).expect("trim");
        let (a, _) = ac.linearize(&trim).expect("linearise");
        let ph = *modes(&a).iter().find(|x| x.kind == ModeKind::Phugoid).expect("phugoid");
        let af = &ac.airframe;
        let air = ac.atmosphere.at(1500.0).expect("atmosphere");
        let u = trim.airspeed_mps;
        let qs = 0.5 * air.density_kg_m3 * u * u * af.geometry.wing_area_m2;
        let c_tx1 = trim.thrust_n / qs;
        let c_d1 = c_tx1; // level flight at α1 ≈ 0: drag = thrust
        let c_tx_u = match model {
            PropulsionModel::ConstantPower => -3.0 * c_tx1,
            PropulsionModel::ConstantThrust => -2.0 * c_tx1,
        };
        xu[k] = -qs * 2.0 * c_d1 / (af.mass.mass_kg * u) + qs * (c_tx_u + 2.0 * c_tx1) / (af.mass.mass_kg * u);
        re[k] = ph.eigenvalue.re;
        assert!(re[k] < 0.0, "{model:?}: phugoid stable");
        assert!((re[k] - xu[k] / 2.0).abs() < 0.25 * (xu[k] / 2.0).abs(), "{model:?}: phugoid Re λ {} vs X_u/2 = {}", re[k], xu[k] / 2.0);
    }
    // Constant power damps the phugoid more, by about the ratio of the X_u's (3/2).
    let ratio = re[0] / re[1];
    assert!(ratio > 1.2, "constant power must damp the phugoid more: ratio {ratio}");
    assert!((ratio - xu[0] / xu[1]).abs() < 0.15 * xu[0] / xu[1], "damping ratio {ratio} vs X_u ratio {}", xu[0] / xu[1]);
}
