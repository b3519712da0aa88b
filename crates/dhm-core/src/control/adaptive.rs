//! The PD and adaptive PD laws of one 7-DOF limb (paper eqs. 6–11) and the torque limits.
//!
//! | symbol | meaning |
//! | --- | --- |
//! | ε = q_ref − q, ε̇ = q̇_ref − q̇ | joint tracking errors (eq. 6b) |
//! | τ_PD = K ε + D ε̇ | diagonal PD (eq. 6a) |
//! | ε_track = ε + κ ε̇ | tracking error (eq. 7a) |
//! | τ_aPD = K_a ε + D_a ε̇ | adaptive PD, full 7×7 K_a, D_a (eq. 8) |
//! | K̇_a = Q_P (ε_track εᵀ − γ K_a), Ḋ_a = Q_D (ε_track ε̇ᵀ − γ D_a) | learning and forgetting (eqs. 9, 10) |
//! | γ = a / (1 + b ‖ε_track‖) | forgetting rate (eq. 11) |
//! | `abs(K_a[i,j]) ≤ r √(K_i K_j)` | projection: an entry at its bound does not grow further |
//!
//! The projection and [`freeze_learning`] are ours (the paper is silent): muscles can stiffen a
//! joint only so far by co-contraction, and without a bound a persistent error (a saturated or
//! deflected joint) makes K_a grow as `ε_track εᵀ / γ` without limit.

use crate::math::{Mat7, Real, Vec7};

/// Torques and adaptation rates of one limb for one evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub struct AdaptiveTerms {
    /// τ_PD [N·m].
    pub tau_pd: Vec7,
    /// τ_aPD [N·m].
    pub tau_apd: Vec7,
    /// K̇_a [N·m/(rad·s)].
    pub k_a_rate: Mat7,
    /// Ḋ_a [N·m·s/(rad·s)].
    pub d_a_rate: Mat7,
    /// γ [see eq. 11].
    pub gamma: Real,
}

/// Gains of one limb.
#[derive(Clone, Copy, Debug)]
pub struct LimbGains {
    /// Diagonal of K [N·m/rad].
    pub k: Vec7,
    /// Diagonal of D [N·m·s/rad].
    pub d: Vec7,
    /// Diagonal of Q_P.
    pub q_p: Vec7,
    /// Diagonal of Q_D.
    pub q_d: Vec7,
    /// κ \[s\].
    pub kappa: Real,
    /// a of eq. (11).
    pub a: Real,
    /// b of eq. (11) [1/rad].
    pub b: Real,
    /// Bound of the adaptive matrices relative to the PD gains: `|K_a[i,j]| ≤ r √(K_i K_j)`,
    /// `|D_a[i,j]| ≤ r √(D_i D_j)` (parameter projection).
    pub max_ratio: Real,
}

/// The parameter-projection bounds of one limb (see [`LimbGains::max_ratio`]):
/// `r √(K_i K_j)` and `r √(D_i D_j)`. They depend on the gains only, so a limb computes them once.
#[derive(Clone, Copy, Debug)]
pub struct AdaptiveBounds {
    /// Bound of `abs(K_a[i,j])`.
    pub k_a: Mat7,
    /// Bound of `abs(D_a[i,j])`.
    pub d_a: Mat7,
}

impl AdaptiveBounds {
    /// The bounds of the gains `g`.
    pub fn new(g: &LimbGains) -> Self {
        Self { k_a: Mat7::from_fn(|r, c| g.max_ratio * (g.k[r] * g.k[c]).sqrt()), d_a: Mat7::from_fn(|r, c| g.max_ratio * (g.d[r] * g.d[c]).sqrt()) }
    }
}

/// Evaluates eqs. (6)–(11) for errors `e`, `ed` and the adaptive matrices `k_a`, `d_a`.
pub fn adaptive_terms(g: &LimbGains, e: &Vec7, ed: &Vec7, k_a: &Mat7, d_a: &Mat7) -> AdaptiveTerms {
    adaptive_terms_within(g, &AdaptiveBounds::new(g), e, ed, k_a, d_a)
}

/// [`adaptive_terms`] with the projection bounds of `g` computed beforehand.
pub fn adaptive_terms_within(g: &LimbGains, bounds: &AdaptiveBounds, e: &Vec7, ed: &Vec7, k_a: &Mat7, d_a: &Mat7) -> AdaptiveTerms {
    let tau_pd = g.k.component_mul(e) + g.d.component_mul(ed);
    let tau_apd = k_a * e + d_a * ed;
    let track = e + ed * g.kappa;
    let gamma = g.a / (1.0 + g.b * track.norm());
    // Learning and forgetting, row r scaled by Q_P[r] (Q_D[r]); parameter projection: an entry
    // at its bound stops growing (forgetting still shrinks it).
    let project = |rate: Real, m: Real, bound: Real| if m.abs() >= bound && rate * m > 0.0 { 0.0 } else { rate };
    let k_a_rate = Mat7::from_fn(|r, c| project((track[r] * e[c] - k_a[(r, c)] * gamma) * g.q_p[r], k_a[(r, c)], bounds.k_a[(r, c)]));
    let d_a_rate = Mat7::from_fn(|r, c| project((track[r] * ed[c] - d_a[(r, c)] * gamma) * g.q_d[r], d_a[(r, c)], bounds.d_a[(r, c)]));
    AdaptiveTerms { tau_pd, tau_apd, k_a_rate, d_a_rate, gamma }
}

/// Saturation-aware learning (anti-windup): for a joint whose torque is at its limit, the
/// learning term of its rows of K̇_a and Ḋ_a is dropped and only forgetting remains,
/// `K̇_a[j,:] = −Q_P[j] γ K_a[j,:]`. The paper is silent here; without it a saturated joint's
/// persistent error makes K_a grow without bound (`ε_track εᵀ / γ` with γ → a/(1 + b‖ε‖)) and the
/// limb cannot let go after the load is gone. Physiologically: stiffness beyond what the
/// saturated muscles can deliver is not learnt.
pub fn freeze_learning(terms: &mut AdaptiveTerms, j: usize, g: &LimbGains, k_a: &Mat7, d_a: &Mat7) {
    for c in 0..7 {
        terms.k_a_rate[(j, c)] = -g.q_p[j] * terms.gamma * k_a[(j, c)];
        terms.d_a_rate[(j, c)] = -g.q_d[j] * terms.gamma * d_a[(j, c)];
    }
}

/// Clamps `tau` into `[lo, hi]` and returns the utilisation τ/τ_limit: `τ/hi` for τ ≥ 0 and
/// `τ/|lo|` for τ < 0, so it lies in [−1, 1] and reaches ±1 when the joint saturates.
#[inline]
pub fn limit_torque(tau: Real, lo: Real, hi: Real) -> (Real, Real) {
    let t = tau.clamp(lo, hi);
    let util = if t >= 0.0 {
        if hi > 0.0 {
            t / hi
        } else {
            0.0
        }
    } else if lo < 0.0 {
        t / -lo
    } else {
        0.0
    };
    (t, util)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains() -> LimbGains {
        let k = Vec7::from_fn(|i, _| 10.0 + i as Real);
        let d = k * 0.2;
        LimbGains { k, d, q_p: k * 3.0, q_d: d * 3.0, kappa: 0.1, a: 0.01, b: 5.0, max_ratio: 1e9 }
    }

    #[test]
    fn learning_law_settles_at_the_outer_product_over_gamma() {
        // Constant errors: K_a → ε_track εᵀ / γ and D_a → ε_track ε̇ᵀ / γ (eqs. 9–11).
        let g = gains();
        let e = Vec7::from_fn(|i, _| 0.01 * (i as Real - 3.0));
        let ed = Vec7::from_fn(|i, _| 0.02 * (1.0 - i as Real * 0.3));
        let (mut k_a, mut d_a) = (Mat7::zeros(), Mat7::zeros());
        for _ in 0..200_000 {
            let t = adaptive_terms(&g, &e, &ed, &k_a, &d_a);
            k_a += t.k_a_rate * 1e-3;
            d_a += t.d_a_rate * 1e-3;
        }
        let track = e + ed * g.kappa;
        let gamma = g.a / (1.0 + g.b * track.norm());
        let (k_ss, d_ss) = (track * e.transpose() / gamma, track * ed.transpose() / gamma);
        assert!((k_a - k_ss).amax() < 1e-4 * k_ss.amax(), "{}", (k_a - k_ss).amax());
        assert!((d_a - d_ss).amax() < 1e-3 * d_ss.amax(), "{}", (d_a - d_ss).amax());
        // The learnt stiffness acts against the error (a positive-definite part along ε).
        let t = adaptive_terms(&g, &e, &Vec7::zeros(), &k_a, &d_a);
        assert!(e.dot(&t.tau_apd) > 0.0 && e.dot(&t.tau_pd) > 0.0);
    }

    #[test]
    fn adaptive_matrices_stop_at_their_bound() {
        let g = LimbGains { max_ratio: 2.0, ..gains() };
        let e = Vec7::repeat(0.5);
        let mut ka = Mat7::zeros();
        for _ in 0..200_000 {
            ka += adaptive_terms(&g, &e, &Vec7::zeros(), &ka, &Mat7::zeros()).k_a_rate * 1e-3;
        }
        for r in 0..7 {
            for c in 0..7 {
                assert!(ka[(r, c)].abs() <= 2.0 * (g.k[r] * g.k[c]).sqrt() * 1.01);
            }
        }
        assert!(ka[(0, 0)] > 1.9 * g.k[0], "reaches the bound: {}", ka[(0, 0)]);
    }

    #[test]
    fn a_saturated_joint_only_forgets() {
        let g = gains();
        let e = Vec7::repeat(0.1);
        let ka = Mat7::repeat(2.0);
        let mut t = adaptive_terms(&g, &e, &Vec7::zeros(), &ka, &Mat7::zeros());
        assert!(t.k_a_rate[(2, 0)] > 0.0, "learning while unsaturated");
        freeze_learning(&mut t, 2, &g, &ka, &Mat7::zeros());
        assert!(t.k_a_rate.row(2).iter().all(|&r| r < 0.0), "only forgetting on the saturated row");
        assert!(t.k_a_rate[(1, 0)] > 0.0, "other rows keep learning");
    }

    #[test]
    fn torque_limits_are_per_direction() {
        assert_eq!(limit_torque(120.0, -50.0, 100.0), (100.0, 1.0));
        assert_eq!(limit_torque(-80.0, -50.0, 100.0), (-50.0, -1.0));
        assert_eq!(limit_torque(25.0, -50.0, 100.0), (25.0, 0.25));
        assert_eq!(limit_torque(-25.0, -50.0, 100.0), (-25.0, -0.5));
    }
}
