//! Trim of straight and level flight, and its 60 s hold.

use aircraft::{Aircraft, AircraftError, Wind};

#[test]
fn trim_at_1500_m_67_mps_has_tiny_residuals_and_sensible_values() {
    let ac = Aircraft::airplane_a();
    let trim = ac.trim_level(1500.0, 67.0).expect("trim exists");
    assert!(trim.max_residual() < 1e-9, "residuals {:?}", trim.residuals);
    // Same residuals from the public derivative function.
    let d = ac.derivatives(0.0, &trim.state, &trim.controls, &Wind::None).expect("valid");
    assert!(d.velocity_dot_body.amax() < 1e-9 && d.omega_dot_body.amax() < 1e-9);
    // Table B1 cruise: alpha1 = 0, CTx1 = CD1 = 0.032 -> T ~ 1230 N. The small nose-up Cm0 is
    // trimmed with the elevator TE down (+), whose lift lowers alpha slightly below 0.
    assert!(trim.alpha_rad.abs() < 1f64.to_radians(), "alpha {}", trim.alpha_rad);
    assert!(trim.elevator_rad > 0.0 && trim.elevator_rad < 5f64.to_radians(), "elevator {}", trim.elevator_rad);
    assert!((trim.thrust_n - 1230.0).abs() < 30.0, "thrust {}", trim.thrust_n);
    // The propeller's reaction torque rolls left; the aileron must be right-wing-down (+).
    assert!(trim.aileron_rad > 0.0, "aileron {}", trim.aileron_rad);
    // Level: pitch angle equals alpha, climb rate zero.
    let e = trim.state.euler();
    assert!((e[1] - trim.alpha_rad).abs() < 1e-12 && e[0].abs() < 1e-12);
    assert!(trim.state.velocity_ned().z.abs() < 1e-10);
}

#[test]
fn trim_holds_level_flight_for_60_s() {
    let ac = Aircraft::airplane_a();
    let trim = ac.trim_level(1500.0, 67.0).expect("trim exists");
    let dt = 0.01;
    let mut s = trim.state;
    for _ in 0..6000 {
        s = ac.step(dt, &s, &trim.controls, &Wind::None).expect("step");
    }
    assert!((s.time_s - 60.0).abs() < 1e-9);
    // Stated drift bounds over 60 s.
    let dh = s.altitude_m() - 1500.0;
    let dv = s.velocity_body.norm() - 67.0;
    let e = s.euler();
    assert!(dh.abs() < 1e-3, "altitude drift {dh} m");
    assert!(dv.abs() < 1e-4, "airspeed drift {dv} m/s");
    assert!((e[1] - trim.alpha_rad).abs() < 1e-6, "pitch drift {}", e[1] - trim.alpha_rad);
    assert!(e[0].abs() < 1e-6 && e[2].abs() < 1e-6, "roll/yaw drift {:?}", e);
    assert!(s.omega_body.amax() < 1e-6);
    // It has flown 60 s north.
    assert!((s.position_ned.x - 67.0 * 60.0).abs() < 0.1, "north {}", s.position_ned.x);
}

#[test]
fn no_trim_outside_limits_is_a_clear_error() {
    let ac = Aircraft::airplane_a();
    // Too slow: needs more angle of attack than the data allow.
    let err = ac.trim_level(1500.0, 22.0).expect_err("too slow");
    assert!(matches!(err, AircraftError::TrimOutOfLimits { .. }), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("no trim within limits") && (msg.contains("angle of attack") || msg.contains("elevator")), "{msg}");
    // Too fast: needs more than 2700 N.
    let msg = ac.trim_level(1500.0, 125.0).expect_err("too fast").to_string();
    assert!(msg.contains("thrust") && msg.contains("2700"), "{msg}");
    // Garbage input.
    let msg = ac.trim_level(f64::NAN, 67.0).expect_err("nan").to_string();
    assert!(msg.contains("no trim"), "{msg}");
    let msg = ac.trim_level(40_000.0, 67.0).expect_err("too high").to_string();
    assert!(msg.contains("altitude"), "{msg}");
}
