//! The torso as a prism (an axis-aligned box in the limb base frame) and the signed distance of
//! the elbow → wrist segment to it.
//!
//! Written by hand rather than with parry3d-f64: one box and one segment need a 15-line
//! point–box signed distance and its minimum along the segment in closed form (piecewise, see
//! [`TorsoPrism::segment_distance`]), with no new dependency and nothing allocated. The
//! distance is signed (negative inside), which a penetration query would otherwise need
//! separately, and its gradient gives the QP's linear constraint row.

use crate::anthropometry::Limb;
use crate::math::{Real, Vec3};
use serde::{Deserialize, Serialize};

/// An axis-aligned box (the torso prism) in a limb's base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TorsoPrism {
    /// Box centre in the limb base frame \[m\].
    pub centre: Vec3,
    /// Half extents along the base frame's x (depth), y (breadth), z (height) \[m\].
    pub half_extents: Vec3,
}

impl TorsoPrism {
    /// The torso of a subject seen from one arm's shoulder (base frame x forward, y left, z up,
    /// origin at the shoulder joint centre):
    /// - `shoulder_distance`: distance between the two shoulder joint centres \[m\];
    /// - `chest_breadth`, `chest_depth`: the torso's breadth and depth \[m\];
    /// - `height`: from `top` above the shoulder centre down to the bottom of the trunk \[m\];
    /// - `depth_offset`: the torso centre's x relative to the shoulder centres \[m\].
    ///
    /// The box is centred between the shoulders (medially: +y for the right arm, −y for the left).
    pub fn for_arm(kind: Limb, shoulder_distance: Real, chest_breadth: Real, chest_depth: Real, height: Real, top: Real, depth_offset: Real) -> Self {
        let medial = kind.side_sign();
        Self {
            centre: Vec3::new(depth_offset, medial * shoulder_distance / 2.0, top - height / 2.0),
            half_extents: Vec3::new(chest_depth / 2.0, chest_breadth / 2.0, height / 2.0),
        }
    }

    /// A 50th-percentile male torso (1.75 m): shoulder centres 0.38 m apart, chest 0.32 m broad
    /// and 0.22 m deep (centre 2 cm behind the shoulders), from 5 cm above the shoulder down
    /// 0.60 m.
    pub fn default_for(kind: Limb) -> Self {
        Self::for_arm(kind, 0.38, 0.32, 0.22, 0.60, 0.05, -0.02)
    }

    /// Signed distance of point `p` to the box (negative inside) and its outward unit gradient.
    pub fn signed_distance(&self, p: &Vec3) -> (Real, Vec3) {
        let r = p - self.centre;
        let q = r.abs() - self.half_extents;
        let sign = r.map(|v| if v >= 0.0 { 1.0 } else { -1.0 });
        let out = q.map(|v| v.max(0.0));
        let n_out = out.norm();
        if n_out > 0.0 {
            (n_out, out.component_mul(&sign) / n_out)
        } else {
            let i = q.imax();
            let mut g = Vec3::zeros();
            g[i] = sign[i];
            (q[i], g)
        }
    }

    /// Minimum signed distance of the segment a → b to the box: `(distance, t, gradient)` with
    /// the closest point a + t (b − a).
    ///
    /// In closed form, exact to round-off: along the segment, r(t) = a + t (b − a) − centre has
    /// components linear in t, so between the breakpoints where a component crosses 0 or
    /// ±half_extent each |rᵢ| − hᵢ is linear (αᵢ + βᵢ t) and of fixed sign. On such a piece the
    /// signed distance is √(Σ over the positive ones (αᵢ + βᵢ t)²) outside, minimal at
    /// t = −Σαβ / Σβ² (clamped to the piece), or maxᵢ (αᵢ + βᵢ t) inside, minimal at an end or
    /// where two lines cross. The distance is convex in t, so the pieces' minima fall and then
    /// rise: the pieces are taken in order until one's is above the best so far by more than
    /// round-off (1e-12 m; a piece a few ulp long, next to an end point on a face's plane, is
    /// as likely above as below). A tie keeps the earlier (smaller) t.
    pub fn segment_distance(&self, a: &Vec3, b: &Vec3) -> (Real, Real, Vec3) {
        let (r0, d, h) = (a - self.centre, b - a, self.half_extents);
        // The breakpoints in (0, 1), then t = 1, in increasing order.
        let mut ends = [1.0; 10];
        let mut n = 0;
        for i in 0..3 {
            if d[i] != 0.0 {
                for v in [-h[i], 0.0, h[i]] {
                    let t = (v - r0[i]) / d[i];
                    if t > 0.0 && t < 1.0 {
                        ends[n] = t;
                        n += 1;
                    }
                }
            }
        }
        let ends = &mut ends[..=n];
        for i in 1..ends.len() {
            let mut j = i;
            while j > 0 && ends[j - 1] > ends[j] {
                ends.swap(j - 1, j);
                j -= 1;
            }
        }
        // From the start point (what non-finite input returns).
        let (d0, n0) = self.signed_distance(a);
        let (mut best_t, mut best, mut best_n) = (0.0, d0, n0);
        let mut lo = 0.0;
        for &hi in ends.iter() {
            // |rᵢ| − hᵢ = αᵢ + βᵢ t on the piece, with the signs at its middle.
            let mid = 0.5 * (lo + hi);
            let sign = (r0 + d * mid).map(|v| if v >= 0.0 { 1.0 } else { -1.0 });
            let alpha = r0.component_mul(&sign) - h;
            let beta = d.component_mul(&sign);
            let outside = (alpha + beta * mid).map(|v| v > 0.0);
            let t = if outside.iter().any(|&o| o) {
                let (mut num, mut den) = (0.0, 0.0);
                for i in (0..3).filter(|&i| outside[i]) {
                    num -= alpha[i] * beta[i];
                    den += beta[i] * beta[i];
                }
                if den > 0.0 {
                    (num / den).clamp(lo, hi)
                } else {
                    lo
                }
            } else {
                let inside = |t: Real| (alpha + beta * t).max();
                let mut piece = (lo, inside(lo));
                for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                    let slope = beta[i] - beta[j];
                    if slope != 0.0 {
                        let t = (alpha[j] - alpha[i]) / slope;
                        if t > lo && t < hi && inside(t) < piece.1 {
                            piece = (t, inside(t));
                        }
                    }
                }
                if inside(hi) < piece.1 {
                    piece.0 = hi;
                }
                piece.0
            };
            let (v, n) = self.signed_distance(&(a + d * t));
            if v < best {
                (best_t, best, best_n) = (t, v, n);
            } else if v > best + 1e-12 {
                break;
            }
            lo = hi;
        }
        (best, best_t, best_n)
    }
}
