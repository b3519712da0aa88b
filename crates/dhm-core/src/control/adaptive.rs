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
//!
//! K_a, D_a and their rates are held row-major (`k_a[7 r + c] = K_a[r, c]`), as the human's state
//! holds them ([`RowMajor7`]).

use crate::math::{Mat7, Real, Vec7};

/// A 7×7 matrix stored row-major: entry (r, c) at `7 r + c`.
pub type RowMajor7 = [Real; 49];

/// The torques and γ of one evaluation of the law (the rates go to the caller's arrays).
#[derive(Clone, Copy, Debug, Default)]
pub struct AdaptiveTerms {
    /// τ_PD [N·m].
    pub tau_pd: Vec7,
    /// τ_aPD [N·m].
    pub tau_apd: Vec7,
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

/// Evaluates eqs. (6)–(11) for errors `e`, `ed` and the adaptive matrices `k_a`, `d_a`, with the
/// projection bounds of the gains `g`, writing K̇_a [N·m/(rad·s)] and Ḋ_a [N·m·s/(rad·s)] into
/// `k_a_rate` and `d_a_rate`. The products `K_a ε` are summed over the columns left to right.
#[inline]
pub fn adaptive_terms(
    g: &LimbGains,
    bounds: &AdaptiveBounds,
    e: &Vec7,
    ed: &Vec7,
    (k_a, d_a): (&RowMajor7, &RowMajor7),
    (k_a_rate, d_a_rate): (&mut RowMajor7, &mut RowMajor7),
) -> AdaptiveTerms {
    let tau_pd = g.k.component_mul(e) + g.d.component_mul(ed);
    let track = e + ed * g.kappa;
    let gamma = g.a / (1.0 + g.b * track.norm());
    let mut tau_apd = Vec7::zeros();
    for r in 0..7 {
        let (k_row, d_row) = (&k_a[7 * r..7 * r + 7], &d_a[7 * r..7 * r + 7]);
        let (mut k_e, mut d_ed) = (k_row[0] * e[0], d_row[0] * ed[0]);
        for c in 1..7 {
            k_e += k_row[c] * e[c];
            d_ed += d_row[c] * ed[c];
        }
        tau_apd[r] = k_e + d_ed;
        // Row r of the bounds is their column r (they are symmetric bit for bit: `√(K_r K_c)`),
        // contiguous in nalgebra's column-major storage.
        let (k_bound, d_bound) = (&bounds.k_a.as_slice()[7 * r..7 * r + 7], &bounds.d_a.as_slice()[7 * r..7 * r + 7]);
        let (k_rate, d_rate) = (&mut k_a_rate[7 * r..7 * r + 7], &mut d_a_rate[7 * r..7 * r + 7]);
        for c in 0..7 {
            k_rate[c] = projected_rate(track[r] * e[c], k_row[c], gamma, g.q_p[r], k_bound[c]);
            d_rate[c] = projected_rate(track[r] * ed[c], d_row[c], gamma, g.q_d[r], d_bound[c]);
        }
    }
    AdaptiveTerms { tau_pd, tau_apd, gamma }
}

/// The rate of one entry `m` of K_a (D_a) in row r (eqs. 9, 10): learning `learn = ε_track[r] ε[c]`
/// (`ε_track[r] ε̇[c]`) and forgetting, scaled by Q_P[r] (Q_D[r]); parameter projection: an entry
/// at its bound stops growing (forgetting still shrinks it).
#[inline(always)]
fn projected_rate(learn: Real, m: Real, gamma: Real, q_r: Real, bound: Real) -> Real {
    let rate = (learn - m * gamma) * q_r;
    // `&`, not `&&`: both tests always, a select rather than a branch (the same value).
    if (m.abs() >= bound) & (rate * m > 0.0) {
        0.0
    } else {
        rate
    }
}

/// Saturation-aware learning (anti-windup): for a joint j whose torque is at its limit, the
/// learning term of its rows of K̇_a and Ḋ_a is dropped and only forgetting remains,
/// `K̇_a[j,:] = −Q_P[j] γ K_a[j,:]` (γ of [`adaptive_terms`]). The paper is silent here; without it
/// a saturated joint's persistent error makes K_a grow without bound (`ε_track εᵀ / γ` with
/// γ → a/(1 + b‖ε‖)) and the limb cannot let go after the load is gone. Physiologically:
/// stiffness beyond what the saturated muscles can deliver is not learnt.
pub fn freeze_learning(j: usize, g: &LimbGains, gamma: Real, (k_a, d_a): (&RowMajor7, &RowMajor7), (k_a_rate, d_a_rate): (&mut RowMajor7, &mut RowMajor7)) {
    for c in 0..7 {
        k_a_rate[7 * j + c] = -g.q_p[j] * gamma * k_a[7 * j + c];
        d_a_rate[7 * j + c] = -g.q_d[j] * gamma * d_a[7 * j + c];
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
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn gains() -> LimbGains {
        let k = Vec7::from_fn(|i, _| 10.0 + i as Real);
        let d = k * 0.2;
        LimbGains { k, d, q_p: k * 3.0, q_d: d * 3.0, kappa: 0.1, a: 0.01, b: 5.0, max_ratio: 1e9 }
    }

    fn rows(m: &Mat7) -> RowMajor7 {
        std::array::from_fn(|k| m[(k / 7, k % 7)])
    }
    fn matrix(a: &RowMajor7) -> Mat7 {
        Mat7::from_fn(|r, c| a[7 * r + c])
    }

    /// The law on K_a, D_a: τ's and γ, and the rates as matrices.
    fn evaluate(g: &LimbGains, e: &Vec7, ed: &Vec7, k_a: &Mat7, d_a: &Mat7) -> (AdaptiveTerms, Mat7, Mat7) {
        let (mut k_rate, mut d_rate) = ([0.0; 49], [0.0; 49]);
        let t = adaptive_terms(g, &AdaptiveBounds::new(g), e, ed, (&rows(k_a), &rows(d_a)), (&mut k_rate, &mut d_rate));
        (t, matrix(&k_rate), matrix(&d_rate))
    }

    #[test]
    fn learning_law_settles_at_the_outer_product_over_gamma() {
        // Constant errors: K_a → ε_track εᵀ / γ and D_a → ε_track ε̇ᵀ / γ (eqs. 9–11).
        let g = gains();
        let e = Vec7::from_fn(|i, _| 0.01 * (i as Real - 3.0));
        let ed = Vec7::from_fn(|i, _| 0.02 * (1.0 - i as Real * 0.3));
        let (mut k_a, mut d_a) = (Mat7::zeros(), Mat7::zeros());
        for _ in 0..200_000 {
            let (_, k_rate, d_rate) = evaluate(&g, &e, &ed, &k_a, &d_a);
            k_a += k_rate * 1e-3;
            d_a += d_rate * 1e-3;
        }
        let track = e + ed * g.kappa;
        let gamma = g.a / (1.0 + g.b * track.norm());
        let (k_ss, d_ss) = (track * e.transpose() / gamma, track * ed.transpose() / gamma);
        assert!((k_a - k_ss).amax() < 1e-4 * k_ss.amax(), "{}", (k_a - k_ss).amax());
        assert!((d_a - d_ss).amax() < 1e-3 * d_ss.amax(), "{}", (d_a - d_ss).amax());
        // The learnt stiffness acts against the error (a positive-definite part along ε).
        let (t, _, _) = evaluate(&g, &e, &Vec7::zeros(), &k_a, &d_a);
        assert!(e.dot(&t.tau_apd) > 0.0 && e.dot(&t.tau_pd) > 0.0);
    }

    #[test]
    fn adaptive_matrices_stop_at_their_bound() {
        let g = LimbGains { max_ratio: 2.0, ..gains() };
        let e = Vec7::repeat(0.5);
        let mut ka = Mat7::zeros();
        for _ in 0..200_000 {
            ka += evaluate(&g, &e, &Vec7::zeros(), &ka, &Mat7::zeros()).1 * 1e-3;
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
        let (k_a, d_a) = (rows(&ka), [0.0; 49]);
        let (mut k_rate, mut d_rate) = ([0.0; 49], [0.0; 49]);
        let t = adaptive_terms(&g, &AdaptiveBounds::new(&g), &e, &Vec7::zeros(), (&k_a, &d_a), (&mut k_rate, &mut d_rate));
        assert!(k_rate[7 * 2] > 0.0, "learning while unsaturated");
        freeze_learning(2, &g, t.gamma, (&k_a, &d_a), (&mut k_rate, &mut d_rate));
        assert!(k_rate[14..21].iter().all(|&r| r < 0.0), "only forgetting on the saturated row");
        assert!(k_rate[7] > 0.0, "other rows keep learning");
    }

    #[test]
    fn the_law_is_eqs_6_to_11_with_the_projection_bit_for_bit() {
        // Reference: the equations in nalgebra's matrix form (K_a ε as a matrix-vector product,
        // the rates entry by entry), on errors and matrices of mixed signs, some entries at their
        // bounds (projection active), zeros (signed zeros in the products), and two saturated
        // rows.
        let g = LimbGains { max_ratio: 0.5, ..gains() };
        let bounds = AdaptiveBounds::new(&g);
        let wave = |i: usize, f: Real| (f * (i as Real + 1.0)).sin();
        let e = Vec7::from_fn(|i, _| if i == 3 { 0.0 } else { 0.2 * wave(i, 1.3) });
        let ed = Vec7::from_fn(|i, _| if i == 5 { -0.0 } else { 0.5 * wave(i, 2.1) });
        let k_a = Mat7::from_fn(|r, c| if (r + c) % 5 == 0 { bounds.k_a[(r, c)] * wave(r, 0.7).signum() } else { 4.0 * wave(7 * r + c, 0.37) });
        let d_a = Mat7::from_fn(|r, c| {
            if r == 2 {
                0.0
            } else if (r * c) % 4 == 1 {
                -bounds.d_a[(r, c)]
            } else {
                wave(7 * c + r, 0.53)
            }
        });
        let tau_pd = g.k.component_mul(&e) + g.d.component_mul(&ed);
        let tau_apd = k_a * e + d_a * ed;
        let track = e + ed * g.kappa;
        let gamma = g.a / (1.0 + g.b * track.norm());
        let rate = |learn: Real, m: Real, q: Real, bound: Real| {
            let r = (learn - m * gamma) * q;
            if m.abs() >= bound && r * m > 0.0 {
                0.0
            } else {
                r
            }
        };
        let mut k_want = Mat7::from_fn(|r, c| rate(track[r] * e[c], k_a[(r, c)], g.q_p[r], bounds.k_a[(r, c)]));
        let mut d_want = Mat7::from_fn(|r, c| rate(track[r] * ed[c], d_a[(r, c)], g.q_d[r], bounds.d_a[(r, c)]));
        let (k_rows, d_rows) = (rows(&k_a), rows(&d_a));
        let (mut k_rate, mut d_rate) = ([0.0; 49], [0.0; 49]);
        let got = adaptive_terms(&g, &bounds, &e, &ed, (&k_rows, &d_rows), (&mut k_rate, &mut d_rate));
        for j in [1, 4] {
            for c in 0..7 {
                k_want[(j, c)] = -g.q_p[j] * gamma * k_a[(j, c)];
                d_want[(j, c)] = -g.q_d[j] * gamma * d_a[(j, c)];
            }
            freeze_learning(j, &g, got.gamma, (&k_rows, &d_rows), (&mut k_rate, &mut d_rate));
        }
        let bits = |v: &[Real]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(got.tau_pd.as_slice()), bits(tau_pd.as_slice()));
        assert_eq!(bits(got.tau_apd.as_slice()), bits(tau_apd.as_slice()));
        assert_eq!(got.gamma.to_bits(), gamma.to_bits());
        assert_eq!(bits(&k_rate), bits(&rows(&k_want)));
        assert_eq!(bits(&d_rate), bits(&rows(&d_want)));
        assert!(k_want.iter().any(|&r| r == 0.0), "the projection is active somewhere");
    }

    #[test]
    fn torque_limits_are_per_direction() {
        assert_eq!(limit_torque(120.0, -50.0, 100.0), (100.0, 1.0));
        assert_eq!(limit_torque(-80.0, -50.0, 100.0), (-50.0, -1.0));
        assert_eq!(limit_torque(25.0, -50.0, 100.0), (25.0, 0.25));
        assert_eq!(limit_torque(-25.0, -50.0, 100.0), (-25.0, -0.5));
    }
}
