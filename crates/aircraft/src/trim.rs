//! Trim of steady, straight, wings-level flight at a given altitude and true airspeed.
//!
//! Unknowns `x = (α, δe, T, β, δa, δr)` (T the thrust; the control is the setting that gives it,
//! [`Propulsion::setting_for`](crate::Propulsion::setting_for)); the state is built with φ = 0, θ = α (level flight:
//! ḣ = u sin θ − w cos θ = 0 for φ = 0), ψ = 0, ω = 0,
//! `v_b = V (cos α cos β, sin β, sin α cos β)`. Residuals `r = (u̇, v̇, ẇ, ṗ, q̇, ṙ)` of the
//! full nonlinear model (m/s², rad/s²). Newton's method with a central-difference Jacobian,
//! from α = 0, δe = 0, T = q̄ S CD0, until `max |r| < 1e-12`. The lateral unknowns are needed
//! because the propeller torque must be balanced by aileron (and the resulting adverse yaw
//! and side force by rudder and sideslip).
//!
//! The trim fails with [`AircraftError::NoTrim`] if Newton does not converge, and with
//! [`AircraftError::TrimOutOfLimits`] if the solution needs α outside the airframe's
//! `alpha_trim_range`, or a control outside its limits.

use crate::aero::Controls;
use crate::eom::{Aircraft, AircraftState};
use crate::error::AircraftError;
use crate::wind::Wind;
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A trimmed flight condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trim {
    /// Altitude (m).
    pub altitude_m: f64,
    /// True airspeed (m/s).
    pub airspeed_mps: f64,
    /// Angle of attack α (rad) = pitch angle θ.
    pub alpha_rad: f64,
    /// Sideslip β (rad).
    pub beta_rad: f64,
    /// Elevator (rad).
    pub elevator_rad: f64,
    /// Aileron (rad).
    pub aileron_rad: f64,
    /// Rudder (rad).
    pub rudder_rad: f64,
    /// Thrust (N) delivered at the trim (the thrust setting is `controls.thrust`; they are equal at
    /// the propulsion's reference airspeed or with constant thrust).
    pub thrust_n: f64,
    /// Residual accelerations `[u̇, v̇, ẇ] (m/s²), [ṗ, q̇, ṙ] (rad/s²)` at the solution.
    pub residuals: [f64; 6],
    /// Newton iterations used.
    pub iterations: usize,
    /// Trimmed state (time 0, at north = east = 0).
    pub state: AircraftState,
    /// Trimmed controls.
    pub controls: Controls,
}

impl Trim {
    /// Largest absolute residual.
    pub fn max_residual(&self) -> f64 {
        self.residuals.iter().fold(0.0, |m, r| m.max(r.abs()))
    }
}

fn trim_state(alt: f64, v: f64, alpha: f64, beta: f64) -> AircraftState {
    AircraftState {
        time_s: 0.0,
        position_ned: Vector3::new(0.0, 0.0, -alt),
        attitude: UnitQuaternion::from_euler_angles(0.0, alpha, 0.0),
        velocity_body: Vector3::new(v * alpha.cos() * beta.cos(), v * beta.sin(), v * alpha.sin() * beta.cos()),
        omega_body: Vector3::zeros(),
    }
}

impl Aircraft {
    /// The controls of the unknowns `x` (`x[2]` the thrust, converted to its setting).
    fn trim_controls(&self, v: f64, x: &SVector<f64, 6>) -> Controls {
        let thrust = self.airframe.propulsion.setting_for(x[2], v * x[0].cos() * x[3].cos());
        Controls { aileron: x[4], elevator: x[1], rudder: x[5], thrust }
    }

    /// The residuals at `x`; `self` has an unbounded thrust range (so that Newton's iterates
    /// past the thrust limit keep a Jacobian; the limit is checked at the solution).
    fn trim_residual(&self, alt: f64, v: f64, x: &SVector<f64, 6>) -> Result<SVector<f64, 6>, AircraftError> {
        let s = trim_state(alt, v, x[0], x[3]);
        let c = self.trim_controls(v, x);
        let d = self.derivatives_unchecked(0.0, &s, &c, &Wind::None)?;
        let a = d.velocity_dot_body;
        let w = d.omega_dot_body;
        Ok(SVector::<f64, 6>::from([a.x, a.y, a.z, w.x, w.y, w.z]))
    }

    /// Trim straight and level flight at altitude `altitude_m` (m) and true airspeed
    /// `airspeed_mps` (m/s), in still air (module doc).
    pub fn trim_level(&self, altitude_m: f64, airspeed_mps: f64) -> Result<Trim, AircraftError> {
        let no_trim = |reason: String| AircraftError::NoTrim { altitude_m, airspeed_mps, reason };
        if !altitude_m.is_finite() || !airspeed_mps.is_finite() || airspeed_mps <= crate::airframe::MIN_AIRSPEED_MPS {
            return Err(no_trim("altitude and airspeed must be finite, airspeed above 1 m/s".into()));
        }
        let air = self.atmosphere.at(altitude_m)?;
        let af = &self.airframe;
        let mut unbounded = self.clone();
        unbounded.airframe.propulsion.thrust_n = crate::airframe::Limits { min: f64::NEG_INFINITY, max: f64::INFINITY };
        let qbar = 0.5 * air.density_kg_m3 * airspeed_mps * airspeed_mps;
        let mut x = SVector::<f64, 6>::zeros();
        x[2] = qbar * af.geometry.wing_area_m2 * af.aero.cd0;
        // Central-difference steps: angles (rad), thrust (N).
        let h = SVector::<f64, 6>::from([1e-6, 1e-6, 1e-3, 1e-6, 1e-6, 1e-6]);
        let mut r = unbounded.trim_residual(altitude_m, airspeed_mps, &x)?;
        let mut iterations = 0;
        while r.amax() >= 1e-12 {
            if iterations >= 50 {
                if r.amax() < 1e-10 {
                    break; // converged to round-off
                }
                return Err(no_trim(format!("Newton did not converge in 50 iterations (max residual {:.3e})", r.amax())));
            }
            let mut jac = SMatrix::<f64, 6, 6>::zeros();
            for k in 0..6 {
                let mut xp = x;
                let mut xm = x;
                xp[k] += h[k];
                xm[k] -= h[k];
                let col = (unbounded.trim_residual(altitude_m, airspeed_mps, &xp)? - unbounded.trim_residual(altitude_m, airspeed_mps, &xm)?) / (2.0 * h[k]);
                jac.set_column(k, &col);
            }
            let dx = jac.lu().solve(&(-r)).ok_or_else(|| no_trim("singular trim Jacobian".into()))?;
            // Limit the angle update to 0.2 rad to stay in the model's domain.
            let scale = (0.2 / dx.fixed_rows::<2>(0).amax().max(dx[3].abs()).max(dx[4].abs()).max(dx[5].abs())).min(1.0);
            x += dx * scale;
            if x.iter().any(|v| !v.is_finite()) || x[0].abs() > 1.5 {
                return Err(no_trim("Newton diverged".into()));
            }
            r = unbounded.trim_residual(altitude_m, airspeed_mps, &x)?;
            iterations += 1;
        }
        let controls = self.trim_controls(airspeed_mps, &x);
        let checks = [
            ("angle of attack", x[0], af.alpha_trim_range),
            ("elevator", x[1], af.limits.elevator),
            ("thrust", x[2], af.propulsion.thrust_n),
            ("thrust setting", controls.thrust, af.limits.thrust),
            ("aileron", x[4], af.limits.aileron),
            ("rudder", x[5], af.limits.rudder),
        ];
        for (what, value, l) in checks {
            if !l.contains(value, 0.0) {
                return Err(AircraftError::TrimOutOfLimits { altitude_m, airspeed_mps, what, value, min: l.min, max: l.max });
            }
        }
        Ok(Trim {
            altitude_m,
            airspeed_mps,
            alpha_rad: x[0],
            beta_rad: x[3],
            elevator_rad: x[1],
            aileron_rad: x[4],
            rudder_rad: x[5],
            thrust_n: x[2],
            residuals: [r[0], r[1], r[2], r[3], r[4], r[5]],
            iterations,
            state: trim_state(altitude_m, airspeed_mps, x[0], x[3]),
            controls,
        })
    }
}
