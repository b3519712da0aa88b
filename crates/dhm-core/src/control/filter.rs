//! First-order lags (PT1) that model the reaction time, and the critically damped reference
//! filter that turns the stream of IK solutions into reference rates and accelerations.
//!
//! PT1 (paper Fig. 3): `ẏ = (u − y) / T_r`. With `T_r = 0` the filter is a pass-through.
//! Orientations are filtered component-wise as quaternions and renormalised on output (as the
//! paper does); the input is first flipped into the state's hemisphere so that `q` and `−q`
//! (the same rotation) do not make the filter swing through zero.
//!
//! Reference filter (per joint): `r̈ = ω_r² (q_ik − r) − 2 ω_r ṙ`, a critically damped second-order
//! system. The controller uses `q_ref = q_ik` itself (the intended motion is not delayed, as the
//! paper says), `q̇_ref = ṙ` and `q̈_ref = r̈`: for a reference that moves slowly compared with
//! ω_r these are the derivatives of q_ik lagged by about `2/ω_r`.

use crate::math::{Real, UnitQuat};
use nalgebra::{Quaternion, Vector4};

/// The derivative of a PT1 state `y` with input `u` and time constant `t_r` [s] (0 if `t_r = 0`).
#[inline]
pub fn pt1_rate(y: Real, u: Real, t_r: Real) -> Real {
    if t_r > 0.0 {
        (u - y) / t_r
    } else {
        0.0
    }
}

/// The PT1's output: its state, or the input itself when `t_r = 0`.
#[inline]
pub fn pt1_output(y: Real, u: Real, t_r: Real) -> Real {
    if t_r > 0.0 {
        y
    } else {
        u
    }
}

/// The input quaternion `u` (xyzw components) flipped into the hemisphere of the state `y`.
#[inline]
pub fn same_hemisphere(y: &Vector4<Real>, u: &Vector4<Real>) -> Vector4<Real> {
    if y.dot(u) < 0.0 {
        -u
    } else {
        *u
    }
}

/// The normalised rotation of a quaternion filter state (xyzw); identity if it degenerates.
pub fn normalised(y: &Vector4<Real>) -> UnitQuat {
    let n = y.norm();
    if n > 1e-12 && n.is_finite() {
        UnitQuat::new_unchecked(Quaternion::from(*y / n))
    } else {
        UnitQuat::identity()
    }
}

/// Second derivative of the critically damped reference filter.
#[inline]
pub fn reference_accel(r: Real, rd: Real, q_ik: Real, omega_r: Real) -> Real {
    omega_r * omega_r * (q_ik - r) - 2.0 * omega_r * rd
}
