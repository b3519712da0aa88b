//! Propulsion (paper Sec. III-A): thrust `T ∈ [0, 2700] N` along body +x through the cg and a
//! propeller torque `τ = C_q T` (C_q = 0.1 m) about body x.
//!
//! Force `f_prop = (T, 0, 0)`, moment `m_prop = (s C_q T, 0, 0)` in body axes, where
//! `s = torque_sign` of the airframe (−1 for Airplane A: the reaction torque of a propeller
//! turning clockwise seen from the cockpit rolls the airframe left; the paper does not state the
//! sign).
//!
//! The thrust `T` follows from the thrust setting (the control) and the airspeed by the
//! airframe's [`PropulsionModel`](crate::PropulsionModel): by default a constant-power propeller
//! (`T u_a = T_set V_ref`, Roskam's `C_Tx_u = −3 C_Tx1` for Airplane A), or the paper's constant
//! thrust.

use crate::airframe::Propulsion;
use nalgebra::Vector3;

/// Propulsive force (N) and moment (N·m) in body axes for thrust `thrust_n` (N, as delivered:
/// [`Propulsion::thrust`] gives it from the setting).
pub fn propulsion_loads(propulsion: &Propulsion, thrust_n: f64) -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(thrust_n, 0.0, 0.0), Vector3::new(propulsion.torque_sign * propulsion.torque_coefficient_m * thrust_n, 0.0, 0.0))
}
