//! Rigid-body equations of motion on a flat earth (paper eqs. (12)–(13)), the [`Aircraft`]
//! that assembles the forces, RK4 integration, and the seat motion for the cockpit.
//!
//! # Frames and state
//! Earth frame NED (`n`), body frame FRD (`b`) at the cg. The attitude is the unit quaternion
//! `q_nb` that maps body vectors to NED (`x_n = q_nb x_b`, C_nb); Euler angles (φ, θ, ψ) are the
//! ZYX (yaw–pitch–roll) angles of the same rotation, `C_nb = R_z(ψ) R_y(θ) R_x(φ)`, outputs only.
//!
//! # Equations
//! ```text
//! m (v̇_b + ω_b × v_b) = f_aero + f_prop + f_g,      f_g = m C_bn (0, 0, g)        (12)
//! I ω̇_b + ω_b × I ω_b = m_aero + m_prop                                           (13)
//! ṙ_n = C_nb v_b,        q̇_nb = ½ q_nb ⊗ (0, ω_b)
//! ```
//! `v_b` is the inertial (earth-relative) velocity in body axes; the air-relative velocity is
//! `v_a = v_b − C_bn W_n`.
//!
//! # α̇
//! CLα̇ and Cmα̇ need α̇ = (u_a ẇ_a − w_a u̇_a)/(u_a² + w_a²), which depends on v̇_b through
//! eq. (12). The aerodynamic force is affine in α̇, so the equation is solved exactly, not by
//! iteration or by a lagged value. With [`AlphaDotModel::AirRelative`] (default) α̇ is the rate
//! of the *air-relative* angle of attack, `v̇_a = v̇_b + ω_b × (C_bn W_n) − C_bn Ẇ_n`, so a
//! gust's rate of change Ẇ enters α̇ (the tail's downwash lag then acts on the gust as on any
//! other change of α). [`AlphaDotModel::Inertial`] omits both wind terms, as JSBSim does
//! (reference §4.2).
//!
//! # Seat motion
//! At a body-fixed point `r_b` (m, from the cg), the proper acceleration (specific force) is
//! `f_sp = v̇_b + ω × v_b + ω̇ × r_b + ω × (ω × r_b) − C_bn (0, 0, g)`, in body axes; in steady
//! level flight at the cg it is ≈ (0, 0, −g): the seat pushes the pilot up.

use crate::aero::{aero_forces, hinge_moments, AirData, Controls, HingeMoments};
use crate::airframe::Airframe;
use crate::atmosphere::{Atmosphere, G0};
use crate::error::{check_finite, AircraftError};
use crate::propulsion::propulsion_loads;
pub use crate::state::AircraftState;
use crate::wind::Wind;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Time derivative of an [`AircraftState`], with the air data it was computed from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StateDerivative {
    /// ṙ_n (m/s).
    pub position_dot_ned: Vector3<f64>,
    /// q̇_nb (1/s), components `[x, y, z, w]`.
    pub attitude_dot: Quaternion<f64>,
    /// v̇_b (m/s²), the rate of the body components (not the inertial acceleration).
    pub velocity_dot_body: Vector3<f64>,
    /// ω̇_b (rad/s²).
    pub omega_dot_body: Vector3<f64>,
    /// α̇ used by the aerodynamics (rad/s); 0 without aerodynamics.
    pub alpha_dot_rad_s: f64,
    /// Air data (None when aerodynamics are switched off).
    pub air: Option<AirData>,
}

/// How α̇ is formed for the CLα̇ and Cmα̇ terms (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum AlphaDotModel {
    /// Rate of the air-relative α, including the wind's rate of change (default).
    #[default]
    AirRelative,
    /// From the inertial body accelerations only (JSBSim).
    Inertial,
}

/// Which force contributions are active; all on by default. Switching them off gives the
/// bare rigid body used by the mechanics tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModelOptions {
    /// Aerodynamic forces and moments.
    pub aerodynamics: bool,
    /// Thrust and propeller torque.
    pub propulsion: bool,
    /// Gravity.
    pub gravity: bool,
    /// α̇ definition.
    pub alpha_dot: AlphaDotModel,
    /// Reject controls outside the airframe limits (else they are used as given).
    pub check_control_limits: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self { aerodynamics: true, propulsion: true, gravity: true, alpha_dot: AlphaDotModel::AirRelative, check_control_limits: true }
    }
}

/// Motion of a body-fixed point, in body axes (FRD), for the seat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeatMotion {
    /// Specific force (proper acceleration) at the point, body axes (m/s²).
    pub specific_force_body: Vector3<f64>,
    /// Angular velocity, body axes (rad/s).
    pub omega_body: Vector3<f64>,
    /// Angular acceleration, body axes (rad/s²).
    pub omega_dot_body: Vector3<f64>,
}

/// An airframe flying in an atmosphere: the complete 6-DOF model.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    /// Airframe data.
    pub airframe: Airframe,
    /// Atmosphere.
    pub atmosphere: Atmosphere,
    /// Gravitational acceleration (m/s²); default g0 = 9.806 65.
    pub gravity_mps2: f64,
    /// Force contributions and α̇ model.
    pub options: ModelOptions,
    inertia_inv: Matrix3<f64>,
}

impl Aircraft {
    /// An aircraft with the ISA atmosphere and default options.
    pub fn new(airframe: Airframe) -> Result<Self, AircraftError> {
        airframe.validate()?;
        let inertia_inv = airframe.mass.inertia_kg_m2.try_inverse().ok_or_else(|| AircraftError::InvalidValue {
            field: "mass.inertia".into(),
            value: airframe.mass.inertia_kg_m2.determinant(),
            reason: "inertia tensor is singular".into(),
        })?;
        Ok(Self { airframe, atmosphere: Atmosphere::isa(), gravity_mps2: G0, options: ModelOptions::default(), inertia_inv })
    }

    /// The built-in Airplane A.
    pub fn airplane_a() -> Self {
        // The built-in airframe is validated by the tests.
        #[allow(clippy::expect_used)]
        Self::new(Airframe::airplane_a()).expect("built-in airframe is valid")
    }

    /// The same aircraft with other options.
    pub fn with_options(mut self, options: ModelOptions) -> Self {
        self.options = options;
        self
    }

    /// Air data at `state` for wind `wind` at time `t`.
    pub fn air_data(&self, t: f64, state: &AircraftState, wind: &Wind) -> Result<AirData, AircraftError> {
        self.air_data_with(state, &(state.attitude.inverse() * wind.velocity_ned(t, state)))
    }

    /// [`Aircraft::air_data`] for the wind `w_b` already in body axes (m/s).
    fn air_data_with(&self, state: &AircraftState, w_b: &Vector3<f64>) -> Result<AirData, AircraftError> {
        let air = self.atmosphere.at(state.altitude_m())?;
        AirData::new(state.velocity_body - w_b, air.density_kg_m3, air.speed_of_sound_mps)
    }

    /// State derivative at time `t` (s; the wind is evaluated at `t`, normally `state.time_s`).
    pub fn derivatives(&self, t: f64, state: &AircraftState, controls: &Controls, wind: &Wind) -> Result<StateDerivative, AircraftError> {
        state.check()?;
        check_finite("t", &[t])?;
        if self.options.check_control_limits {
            controls.check(&self.airframe.limits)?;
        } else {
            check_finite("controls", &controls.to_array())?;
        }
        wind.check()?;
        self.derivatives_unchecked(t, state, controls, wind)
    }

    pub(crate) fn derivatives_unchecked(&self, t: f64, state: &AircraftState, controls: &Controls, wind: &Wind) -> Result<StateDerivative, AircraftError> {
        let m = self.airframe.mass.mass_kg;
        let inertia = &self.airframe.mass.inertia_kg_m2;
        let q_nb = &state.attitude;
        let v = &state.velocity_body;
        let w = &state.omega_body;
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        // The wind in body axes, once: the propeller's and the aerodynamics' airspeed, α̇'s terms.
        let w_b = q_nb.inverse() * wind.velocity_ned(t, state);
        if self.options.gravity {
            force += q_nb.inverse() * Vector3::new(0.0, 0.0, m * self.gravity_mps2);
        }
        if self.options.propulsion {
            let thrust = self.airframe.propulsion.thrust(controls.thrust, v.x - w_b.x);
            let (f, mo) = propulsion_loads(&self.airframe.propulsion, thrust);
            force += f;
            moment += mo;
        }
        let coriolis = w.cross(v);
        let mut alpha_dot = 0.0;
        let mut air_out = None;
        if self.options.aerodynamics {
            let air = self.air_data_with(state, &w_b)?;
            let loads = aero_forces(&self.airframe, &air, w, controls);
            force += loads.force_body;
            moment += loads.moment_body;
            // v̇_a = b + f α̇ (x and z components), b without the α̇ term.
            let mut b = force / m - coriolis;
            if self.options.alpha_dot == AlphaDotModel::AirRelative {
                b += w.cross(&w_b) - q_nb.inverse() * wind.acceleration_ned(t, state);
            }
            let f = loads.force_per_alpha_dot / m;
            let (ua, wa) = (air.v_air_body.x, air.v_air_body.z);
            let den = ua * ua + wa * wa - ua * f.z + wa * f.x;
            if den.abs() < 1e-9 {
                return Err(AircraftError::AirspeedTooLow { airspeed_mps: (ua * ua + wa * wa).sqrt(), min_mps: crate::airframe::MIN_AIRSPEED_MPS });
            }
            alpha_dot = (ua * b.z - wa * b.x) / den;
            force += loads.force_per_alpha_dot * alpha_dot;
            moment += loads.moment_per_alpha_dot * alpha_dot;
            air_out = Some(air);
        }
        let velocity_dot_body = force / m - coriolis;
        let omega_dot_body = self.inertia_inv * (moment - w.cross(&(inertia * w)));
        let attitude_dot = q_nb.quaternion() * Quaternion::from_parts(0.0, *w) * 0.5;
        Ok(StateDerivative { position_dot_ned: q_nb * v, attitude_dot, velocity_dot_body, omega_dot_body, alpha_dot_rad_s: alpha_dot, air: air_out })
    }

    /// One classical Runge–Kutta (RK4) step of length `dt` (s) from `state` (at
    /// `state.time_s`) with controls held; the quaternion is renormalised at the end. Call
    /// [`Wind::advance`] before it for stateful winds.
    pub fn step(&self, dt: f64, state: &AircraftState, controls: &Controls, wind: &Wind) -> Result<AircraftState, AircraftError> {
        check_finite("dt", &[dt])?;
        if dt <= 0.0 {
            return Err(AircraftError::InvalidValue { field: "dt".into(), value: dt, reason: "the step must be positive".into() });
        }
        let t = state.time_s;
        let k1 = self.derivatives(t, state, controls, wind)?;
        let s2 = advance(state, &k1, 0.5 * dt);
        let k2 = self.derivatives(t + 0.5 * dt, &s2, controls, wind)?;
        let s3 = advance(state, &k2, 0.5 * dt);
        let k3 = self.derivatives(t + 0.5 * dt, &s3, controls, wind)?;
        let s4 = advance(state, &k3, dt);
        let k4 = self.derivatives(t + dt, &s4, controls, wind)?;
        let h = dt / 6.0;
        let q = state.attitude.quaternion() + (k1.attitude_dot + k2.attitude_dot * 2.0 + k3.attitude_dot * 2.0 + k4.attitude_dot) * h;
        Ok(AircraftState {
            time_s: t + dt,
            position_ned: state.position_ned + (k1.position_dot_ned + 2.0 * k2.position_dot_ned + 2.0 * k3.position_dot_ned + k4.position_dot_ned) * h,
            attitude: UnitQuaternion::new_normalize(q),
            velocity_body: state.velocity_body + (k1.velocity_dot_body + 2.0 * k2.velocity_dot_body + 2.0 * k3.velocity_dot_body + k4.velocity_dot_body) * h,
            omega_body: state.omega_body + (k1.omega_dot_body + 2.0 * k2.omega_dot_body + 2.0 * k3.omega_dot_body + k4.omega_dot_body) * h,
        })
    }

    /// Hinge moments of aileron and elevator (N·m) at `state` (wind at `state.time_s`); sign
    /// convention in [`crate::aero`].
    pub fn hinge_moments(&self, state: &AircraftState, controls: &Controls, wind: &Wind) -> Result<HingeMoments, AircraftError> {
        state.check()?;
        check_finite("controls", &controls.to_array())?;
        let air = self.air_data(state.time_s, state, wind)?;
        Ok(hinge_moments(&self.airframe, &air, &state.omega_body, controls))
    }

    /// Specific force, angular velocity and angular acceleration at the body-fixed point
    /// `point_body` (m from the cg, body axes), from a state and its derivative.
    pub fn seat_motion(&self, state: &AircraftState, deriv: &StateDerivative, point_body: &Vector3<f64>) -> SeatMotion {
        let w = &state.omega_body;
        let wd = &deriv.omega_dot_body;
        let accel = deriv.velocity_dot_body + w.cross(&state.velocity_body) + wd.cross(point_body) + w.cross(&w.cross(point_body));
        let g = if self.options.gravity { self.gravity_mps2 } else { 0.0 };
        let g_b = state.attitude.inverse() * Vector3::new(0.0, 0.0, g);
        SeatMotion { specific_force_body: accel - g_b, omega_body: *w, omega_dot_body: *wd }
    }
}

/// `state + h · deriv` (quaternion renormalised), time advanced by `h`.
fn advance(state: &AircraftState, d: &StateDerivative, h: f64) -> AircraftState {
    AircraftState {
        time_s: state.time_s + h,
        position_ned: state.position_ned + d.position_dot_ned * h,
        attitude: UnitQuaternion::new_normalize(state.attitude.quaternion() + d.attitude_dot * h),
        velocity_body: state.velocity_body + d.velocity_dot_body * h,
        omega_body: state.omega_body + d.omega_dot_body * h,
    }
}
