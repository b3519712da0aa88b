//! The torso as a prism (an axis-aligned box in the limb base frame) and the signed distance of
//! the elbow → wrist segment to it.
//!
//! Written by hand rather than with parry3d-f64: one box and one segment need a 15-line
//! point–box signed distance and a golden-section search along the segment (the signed distance
//! to a convex set is convex, so the search finds the global minimum), with no new dependency
//! and nothing allocated. The distance is signed (negative inside), which a penetration query
//! would otherwise need separately, and its gradient gives the QP's linear constraint row.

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
    pub fn segment_distance(&self, a: &Vec3, b: &Vec3) -> (Real, Real, Vec3) {
        let f = |t: Real| self.signed_distance(&(a + (b - a) * t)).0;
        let g = 0.618_033_988_749_894_9;
        let (mut lo, mut hi) = (0.0, 1.0);
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..40 {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2);
            }
        }
        // Compare with the end points (the minimum may sit exactly there).
        let mut best = (0.5 * (lo + hi), 0.0);
        best.1 = f(best.0);
        for t in [0.0, 1.0] {
            let d = f(t);
            if d < best.1 {
                best = (t, d);
            }
        }
        let (d, n) = self.signed_distance(&(a + (b - a) * best.0));
        (d, best.0, n)
    }
}
