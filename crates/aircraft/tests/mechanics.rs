//! Mechanics without aerodynamics: torque-free tumbling, gravity drop, seat motion, Euler
//! convention.

use aircraft::{Aircraft, AircraftState, Controls, ModelOptions, Wind};
use nalgebra::{UnitQuaternion, Vector3};

fn bare(gravity: bool) -> Aircraft {
    let mut af = aircraft::Airframe::airplane_a();
    // A product of inertia so that all terms of eq. (13) matter.
    af.mass.inertia_kg_m2[(0, 2)] = -150.0;
    af.mass.inertia_kg_m2[(2, 0)] = -150.0;
    Aircraft::new(af).expect("valid").with_options(ModelOptions { aerodynamics: false, propulsion: false, gravity, ..ModelOptions::default() })
}

#[test]
fn torque_free_tumbling_conserves_angular_momentum_and_energy() {
    let ac = bare(false);
    let inertia = ac.airframe.mass.inertia_kg_m2;
    let mut s = AircraftState::from_euler(0.0, Vector3::zeros(), [0.3, -0.2, 1.0], Vector3::new(5.0, 1.0, -2.0), Vector3::new(0.3, 1.2, -0.4));
    let h0 = s.attitude * (inertia * s.omega_body);
    let e0 = 0.5 * s.omega_body.dot(&(inertia * s.omega_body));
    let w0 = s.omega_body;
    let c = Controls::default();
    let mut max_rate_change: f64 = 0.0;
    for _ in 0..20_000 {
        s = ac.step(1e-3, &s, &c, &Wind::None).expect("step");
        max_rate_change = max_rate_change.max((s.omega_body - w0).norm());
    }
    let h = s.attitude * (inertia * s.omega_body);
    let e = 0.5 * s.omega_body.dot(&(inertia * s.omega_body));
    assert!(max_rate_change > 0.1, "the body must actually tumble");
    assert!((h - h0).norm() < 1e-8 * h0.norm(), "H_ned drift {:?}", h - h0);
    assert!((e - e0).abs() < 1e-8 * e0, "energy drift {}", e - e0);
    // Linear momentum: with no force, the NED velocity is constant.
    let v_ned0 = AircraftState::from_euler(0.0, Vector3::zeros(), [0.3, -0.2, 1.0], Vector3::new(5.0, 1.0, -2.0), w0).velocity_ned();
    assert!((s.velocity_ned() - v_ned0).norm() < 1e-8);
}

#[test]
fn gravity_drop_of_a_tumbling_body_matches_the_closed_form() {
    let ac = bare(true);
    let g = ac.gravity_mps2;
    let r0 = Vector3::new(100.0, -50.0, -1500.0);
    let v0_ned = Vector3::new(10.0, -5.0, 2.0);
    let q0 = UnitQuaternion::from_euler_angles(0.3, 0.2, 1.0);
    let mut s = AircraftState { time_s: 0.0, position_ned: r0, attitude: q0, velocity_body: q0.inverse() * v0_ned, omega_body: Vector3::new(0.2, -0.1, 0.3) };
    let c = Controls::default();
    for _ in 0..500 {
        s = ac.step(0.01, &s, &c, &Wind::None).expect("step");
    }
    let t = s.time_s;
    let r_exact = r0 + v0_ned * t + Vector3::new(0.0, 0.0, 0.5 * g * t * t);
    let v_exact = v0_ned + Vector3::new(0.0, 0.0, g * t);
    assert!((s.position_ned - r_exact).norm() < 1e-6, "position error {:?}", s.position_ned - r_exact);
    assert!((s.velocity_ned() - v_exact).norm() < 1e-8, "velocity error {:?}", s.velocity_ned() - v_exact);
    // Down is +z: after 5 s the body is ~122 m lower (z larger).
    assert!(s.position_ned.z > r0.z + 100.0);
}

#[test]
fn seat_motion_is_proper_acceleration_in_body_axes() {
    // Level trim: at the cg the seat pushes up with ~1 g, i.e. specific force z ≈ −g (FRD).
    let ac = Aircraft::airplane_a();
    let trim = ac.trim_level(1500.0, 67.0).expect("trim");
    let d = ac.derivatives(0.0, &trim.state, &trim.controls, &Wind::None).expect("valid");
    let seat = ac.seat_motion(&trim.state, &d, &Vector3::zeros());
    let th = trim.alpha_rad;
    let expect = Vector3::new(ac.gravity_mps2 * th.sin(), 0.0, -ac.gravity_mps2 * th.cos());
    assert!((seat.specific_force_body - expect).norm() < 1e-8, "{:?}", seat.specific_force_body);
    // Spinning in yaw without gravity: a point 1.5 m ahead feels the centripetal −r² x.
    let bare = bare(false);
    let s = AircraftState::from_euler(0.0, Vector3::zeros(), [0.0; 3], Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0));
    let d = bare.derivatives(0.0, &s, &Controls::default(), &Wind::None).expect("valid");
    let seat = bare.seat_motion(&s, &d, &Vector3::new(1.5, 0.0, 0.0));
    // With Ixz ≠ 0 a pure yaw rate also produces an angular acceleration; account for it.
    let expected = Vector3::new(-6.0, 0.0, 0.0) + d.omega_dot_body.cross(&Vector3::new(1.5, 0.0, 0.0));
    assert!((seat.specific_force_body - expected).norm() < 1e-12, "{:?}", seat.specific_force_body);
    assert_eq!(seat.omega_body, s.omega_body);
}

#[test]
fn euler_angles_follow_the_zyx_body_to_ned_convention() {
    // Nose up by 10°: the body x axis points up, i.e. negative NED z.
    let s = AircraftState::from_euler(0.0, Vector3::zeros(), [0.0, 10f64.to_radians(), 0.0], Vector3::new(50.0, 0.0, 0.0), Vector3::zeros());
    assert!(s.velocity_ned().z < -8.0, "climbing: {:?}", s.velocity_ned());
    // Heading 90° (east): body x along NED y.
    let s = AircraftState::from_euler(0.0, Vector3::zeros(), [0.0, 0.0, 90f64.to_radians()], Vector3::new(50.0, 0.0, 0.0), Vector3::zeros());
    assert!((s.velocity_ned() - Vector3::new(0.0, 50.0, 0.0)).norm() < 1e-9);
    // Right wing down 30°: body y points partly down (+z NED).
    let s = AircraftState::from_euler(0.0, Vector3::zeros(), [30f64.to_radians(), 0.0, 0.0], Vector3::new(0.0, 10.0, 0.0), Vector3::zeros());
    assert!(s.velocity_ned().z > 4.9);
    let e = AircraftState::from_euler(0.0, Vector3::zeros(), [0.1, -0.2, 0.3], Vector3::zeros(), Vector3::zeros()).euler();
    assert!((e[0] - 0.1).abs() < 1e-12 && (e[1] + 0.2).abs() < 1e-12 && (e[2] - 0.3).abs() < 1e-12);
}
