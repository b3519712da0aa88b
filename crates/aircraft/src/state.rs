//! The integrated state of the aircraft: time, position and attitude in the earth frame (NED),
//! velocities in body axes (FRD); see [`crate::eom`] for the frames.

use crate::error::{check_finite, AircraftError};
use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// The integrated state of the aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AircraftState {
    /// Simulation time (s).
    pub time_s: f64,
    /// Position of the cg in NED (m); altitude = −z.
    pub position_ned: Vector3<f64>,
    /// Attitude, body→NED unit quaternion (stored `[x, y, z, w]`).
    pub attitude: UnitQuaternion<f64>,
    /// Inertial velocity of the cg in body axes (u, v, w), m/s.
    pub velocity_body: Vector3<f64>,
    /// Angular velocity in body axes (p, q, r), rad/s.
    pub omega_body: Vector3<f64>,
}

impl AircraftState {
    /// A state from Euler angles (φ, θ, ψ) in rad.
    pub fn from_euler(time_s: f64, position_ned: Vector3<f64>, euler: [f64; 3], velocity_body: Vector3<f64>, omega_body: Vector3<f64>) -> Self {
        Self { time_s, position_ned, attitude: UnitQuaternion::from_euler_angles(euler[0], euler[1], euler[2]), velocity_body, omega_body }
    }

    /// Euler angles `[φ, θ, ψ]` (rad): roll, pitch, yaw (ZYX).
    pub fn euler(&self) -> [f64; 3] {
        let (r, p, y) = self.attitude.euler_angles();
        [r, p, y]
    }

    /// Altitude above the datum (m) = −z_NED.
    pub fn altitude_m(&self) -> f64 {
        -self.position_ned.z
    }

    /// Inertial velocity in NED (m/s).
    pub fn velocity_ned(&self) -> Vector3<f64> {
        self.attitude * self.velocity_body
    }

    /// Error naming the first non-finite component.
    pub fn check(&self) -> Result<(), AircraftError> {
        check_finite("time_s", &[self.time_s])?;
        check_finite("position_ned", self.position_ned.as_slice())?;
        check_finite("attitude", self.attitude.coords.as_slice())?;
        check_finite("velocity_body", self.velocity_body.as_slice())?;
        check_finite("omega_body", self.omega_body.as_slice())?;
        Ok(())
    }
}
