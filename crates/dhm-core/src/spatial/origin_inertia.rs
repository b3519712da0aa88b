//! A rigid-body (or composite) inertia about its frame's origin in the ten numbers that add, the
//! working form of the composite inertias (CRBA).

use super::{rotate_about, Force, Inertia, SpatialTransform};
use crate::math::{Mat3, Real, Vec3};

/// A rigid-body (or composite) inertia about its frame's origin in the ten numbers that add
/// (RBDA §2.13): mass m \[kg\], first moment `h = m c` [kg·m] and rotational inertia about the
/// origin `Ī = I_c + m [c]×[c]×ᵀ` [kg·m²] (symmetric: `[xx, yy, zz, xy, xz, yz]`), all in the
/// body frame. As a 6×6 spatial inertia: `[Ī, [h]×; [h]×ᵀ, m 1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OriginInertia {
    m: Real,
    h: Vec3,
    i: [Real; 6],
}

/// Index of entry (p, q) of a symmetric 3×3 matrix stored `[xx, yy, zz, xy, xz, yz]`.
#[inline]
const fn sym(p: usize, q: usize) -> usize {
    match (p, q) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) | (1, 0) => 3,
        (0, 2) | (2, 0) => 4,
        _ => 5,
    }
}

/// The storage order of [`sym`]: (p, q) of each entry.
const SYM_PQ: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

impl OriginInertia {
    /// From mass, CoM and rotational inertia about the CoM.
    #[inline]
    pub(crate) fn from_inertia(b: &Inertia) -> Self {
        let (m, c, ic) = (b.mass, b.com, &b.inertia_com);
        let h = c * m;
        // I_c + m (|c|² 1 − c cᵀ), I_c symmetrised.
        let (xx, yy, zz) = (c.x * h.x, c.y * h.y, c.z * h.z);
        let i = [
            ic[(0, 0)] + (yy + zz),
            ic[(1, 1)] + (xx + zz),
            ic[(2, 2)] + (xx + yy),
            0.5 * (ic[(0, 1)] + ic[(1, 0)]) - c.x * h.y,
            0.5 * (ic[(0, 2)] + ic[(2, 0)]) - c.x * h.z,
            0.5 * (ic[(1, 2)] + ic[(2, 1)]) - c.y * h.z,
        ];
        Self { m, h, i }
    }

    /// Back to mass, CoM and rotational inertia about the CoM (no mass: the CoM at the origin).
    #[inline]
    pub(crate) fn to_inertia(self) -> Inertia {
        let (m, h, s) = (self.m, &self.h, &self.i);
        let c = if m > 0.0 { h / m } else { Vec3::zeros() };
        let (xx, yy, zz) = (c.x * h.x, c.y * h.y, c.z * h.z);
        let (xy, xz, yz) = (s[3] + c.x * h.y, s[4] + c.x * h.z, s[5] + c.y * h.z);
        Inertia { mass: m, com: c, inertia_com: Mat3::new(s[0] - (yy + zz), xy, xz, xy, s[1] - (xx + zz), yz, xz, yz, s[2] - (xx + yy)) }
    }

    /// `Ī v`.
    #[inline]
    fn rot_mul(&self, v: &Vec3) -> Vec3 {
        let s = &self.i;
        Vec3::new(s[0] * v.x + s[3] * v.y + s[4] * v.z, s[3] * v.x + s[1] * v.y + s[5] * v.z, s[4] * v.x + s[5] * v.y + s[2] * v.z)
    }

    /// `F = I s` for `s = [a; 0]`: `[Ī a; a × h]`.
    #[inline]
    pub(crate) fn mul_angular_axis(&self, a: &Vec3) -> Force {
        Force { angular: self.rot_mul(a), linear: a.cross(&self.h) }
    }

    /// `F = I s` for `s = [0; a]`: `[h × a; m a]`.
    #[inline]
    pub(crate) fn mul_linear_axis(&self, a: &Vec3) -> Force {
        Force { angular: self.h.cross(a), linear: a * self.m }
    }

    /// Adds this inertia, expressed in frame p, to `out`, given `p_from_b = (R, t)` (self in b)
    /// and `R Ī Rᵀ` (upper triangle): with `y = R h`, `h' = y + m t` and
    /// `Ī' = R Ī Rᵀ + 2 (z·t) 1 − (z tᵀ + t zᵀ)`, `z = y + (m/2) t` (from `r' = R r + t` in
    /// `Σ mₖ (|r|² 1 − r rᵀ)`).
    #[inline]
    fn add_moved(&self, rir: [Real; 6], y: Vec3, t: &Vec3, out: &mut OriginInertia) {
        let m = self.m;
        let z = y + t * (0.5 * m);
        let zt2 = 2.0 * z.dot(t);
        let o = &mut out.i;
        o[0] += rir[0] + (zt2 - 2.0 * z.x * t.x);
        o[1] += rir[1] + (zt2 - 2.0 * z.y * t.y);
        o[2] += rir[2] + (zt2 - 2.0 * z.z * t.z);
        o[3] += rir[3] - (z.x * t.y + t.x * z.y);
        o[4] += rir[4] - (z.x * t.z + t.x * z.z);
        o[5] += rir[5] - (z.y * t.z + t.y * z.z);
        out.h += y + t * m;
        out.m += m;
    }

    /// [`Self::add_moved`] for any rotation: `R Ī Rᵀ` entry (p, q) as `r_p · (Ī r_q)` with `r_p`
    /// row p of R.
    #[inline]
    pub(crate) fn add_transformed_to(&self, x: &SpatialTransform, out: &mut OriginInertia) {
        let r = &x.rotation;
        let rows = [r.row(0).transpose(), r.row(1).transpose(), r.row(2).transpose()];
        let a = [self.rot_mul(&rows[0]), self.rot_mul(&rows[1]), self.rot_mul(&rows[2])];
        let rir = SYM_PQ.map(|(p, q)| rows[p].dot(&a[q]));
        self.add_moved(rir, r * self.h, &x.translation, out);
    }

    /// [`Self::add_transformed_to`] for R a rotation about coordinate axis K (rows and columns K
    /// of R are those of the identity): the same products without the exact zeros.
    #[inline]
    pub(crate) fn add_transformed_about<const K: usize>(&self, x: &SpatialTransform, out: &mut OriginInertia) {
        let (i, j) = ((K + 1) % 3, (K + 2) % 3);
        let r = &x.rotation;
        let s = &self.i;
        // Ī r_q: column K of Ī for q = K, else the terms of columns i and j.
        let col = |q: usize| {
            if q == K {
                Vec3::new(s[sym(0, K)], s[sym(1, K)], s[sym(2, K)])
            } else {
                let (ri, rj) = (r[(q, i)], r[(q, j)]);
                Vec3::new(s[sym(0, i)] * ri + s[sym(0, j)] * rj, s[sym(1, i)] * ri + s[sym(1, j)] * rj, s[sym(2, i)] * ri + s[sym(2, j)] * rj)
            }
        };
        let a = [col(0), col(1), col(2)];
        let rir = SYM_PQ.map(|(p, q)| if p == K { a[q][K] } else { r[(p, i)] * a[q][i] + r[(p, j)] * a[q][j] });
        self.add_moved(rir, rotate_about::<K>(r, &self.h), &x.translation, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Mat6;
    use crate::spatial::{rotation_about, Motion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rand3(rng: &mut ChaCha8Rng, s: Real) -> Vec3 {
        Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
    }

    /// The 6×6 spatial inertia `[Ī, [h]×; [h]×ᵀ, m 1]`.
    fn spatial(o: &OriginInertia) -> Mat6 {
        let s = &o.i;
        let ib = Mat3::new(s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2]);
        let hx = crate::math::skew(&o.h);
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&ib);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Mat3::identity() * o.m));
        m
    }

    /// A random physical body inertia (principal moments of a box, rotated).
    fn rand_inertia(rng: &mut ChaCha8Rng) -> Inertia {
        let d = rand3(rng, 0.1).abs() + Vec3::repeat(0.01);
        let r = rotation_about(&rand3(rng, 1.0).normalize(), rng.random_range(-3.0..3.0));
        let ic = r * Mat3::from_diagonal(&Vec3::new(d.y * d.y + d.z * d.z, d.x * d.x + d.z * d.z, d.x * d.x + d.y * d.y)) * r.transpose();
        Inertia::new(rng.random_range(0.1..5.0), rand3(rng, 0.3), ic)
    }

    #[test]
    fn origin_inertia_moves_and_adds_as_the_spatial_inertia() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..100 {
            let body = rand_inertia(&mut rng);
            let o = OriginInertia::from_inertia(&body);
            assert!((spatial(&o) - body.to_matrix()).amax() < 1e-14, "from_inertia");
            assert!((o.to_inertia().to_matrix() - body.to_matrix()).amax() < 1e-14, "to_inertia");
            let x = SpatialTransform::new(rotation_about(&rand3(&mut rng, 1.0).normalize(), rng.random_range(-4.0..4.0)), rand3(&mut rng, 0.5));
            let other = OriginInertia::from_inertia(&rand_inertia(&mut rng));
            let mut sum = other;
            o.add_transformed_to(&x, &mut sum);
            // I_p = ᵖX_b* I_b ᵇX_p, plus the other inertia.
            let expected = x.force_matrix() * body.to_matrix() * x.inverse().motion_matrix() + spatial(&other);
            assert!((spatial(&sum) - expected).amax() < 1e-13, "{:e}", (spatial(&sum) - expected).amax());
            // I s for s = [a; 0] and [0; a].
            let a = rand3(&mut rng, 1.0).normalize();
            for (f, s) in [(o.mul_angular_axis(&a), Motion::new(a, Vec3::zeros())), (o.mul_linear_axis(&a), Motion::new(Vec3::zeros(), a))] {
                let expected = body.to_matrix() * s.to_vec6();
                assert!((f.to_vec6() - expected).amax() < 1e-14, "I s for s = {s:?}");
            }
        }
    }
}
