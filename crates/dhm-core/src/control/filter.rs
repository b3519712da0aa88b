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

/// The derivative of a PT1 state `y` with input `u` and time constant `t_r` \[s\] (0 if `t_r = 0`).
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

/// [`pt1_rate`] and [`pt1_output`] of `N` filters with one time constant `t_r` \[s\]: states
/// `y`, inputs `u`, their rates into `rate` and their outputs into `out`.
#[inline]
pub(crate) fn pt1_rates_and_outputs<const N: usize>(y: &[Real; N], u: &[Real; N], t_r: Real, rate: &mut [Real; N], out: &mut [Real; N]) {
    if t_r > 0.0 {
        for i in 0..N {
            rate[i] = (u[i] - y[i]) / t_r;
        }
        *out = *y;
    } else {
        *rate = [0.0; N];
        *out = *u;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn pt1_step_response_reaches_63_percent_after_one_time_constant() {
        let (t_r, dt) = (0.1, 1e-4);
        let mut y = 0.0;
        for _ in 0..(t_r / dt) as usize {
            y += dt * pt1_rate(y, 1.0, t_r);
        }
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-3, "{y}");
        assert_eq!(pt1_output(0.3, 0.7, 0.0), 0.7);
        assert_eq!(pt1_rate(0.3, 0.7, 0.0), 0.0);
    }

    #[test]
    fn a_block_of_pt1_filters_is_each_filter() {
        let (y, u) = ([0.3, -0.2, 0.0], [0.7, 0.1, -0.5]);
        for t_r in [0.1, 0.0] {
            let (mut rate, mut out) = ([Real::NAN; 3], [Real::NAN; 3]);
            pt1_rates_and_outputs(&y, &u, t_r, &mut rate, &mut out);
            for i in 0..3 {
                assert_eq!(rate[i].to_bits(), pt1_rate(y[i], u[i], t_r).to_bits());
                assert_eq!(out[i].to_bits(), pt1_output(y[i], u[i], t_r).to_bits());
            }
        }
    }

    #[test]
    fn reference_filter_recovers_rate_and_acceleration_of_a_slow_reference() {
        // q_ik = A sin(ωt), ω = 2 rad/s, ω_r = 40 rad/s: after the transient ṙ and r̈ follow
        // the true derivatives delayed by 2/ω_r (critically damped second-order lag).
        let (a, w, wr, dt) = (0.3, 2.0, 40.0, 1e-4);
        let (mut r, mut rd) = (0.0, a * w);
        let lag = 2.0 / wr;
        let (mut err_v, mut err_a): (f64, f64) = (0.0, 0.0);
        for k in 0..40_000 {
            let t = k as f64 * dt;
            let rdd = reference_accel(r, rd, a * (w * t).sin(), wr);
            if t > 1.0 {
                err_v = err_v.max((rd - a * w * (w * (t - lag)).cos()).abs());
                err_a = err_a.max((rdd + a * w * w * (w * (t - lag)).sin()).abs());
            }
            rd += dt * rdd;
            r += dt * rd;
        }
        assert!(err_v < 0.02 * a * w, "q̇_ref error {err_v}");
        assert!(err_a < 0.03 * a * w * w, "q̈_ref error {err_a}");
    }

    #[test]
    fn quaternion_filter_takes_the_short_way_and_stays_unit() {
        let y = UnitQuat::from_scaled_axis(Vec3::new(0.0, 0.0, 0.1)).coords;
        let u = -UnitQuat::from_scaled_axis(Vec3::new(0.0, 0.0, 0.2)).coords; // same rotation as +q
        let uf = same_hemisphere(&y, &u);
        assert!(uf.dot(&y) > 0.0);
        let mid = normalised(&((y + uf) * 0.5));
        assert!((mid.angle() - 0.15).abs() < 1e-3, "{}", mid.angle());
        assert!((mid.coords.norm() - 1.0).abs() < 1e-15);
        assert_eq!(normalised(&Vector4::zeros()), UnitQuat::identity());
    }
}
