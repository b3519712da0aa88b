//! Articulated-body inertias (ABA) in 3×3 blocks.
//!
//! A symmetric 6×6 inertia `[A, B; Bᵀ, C]` (`[angular; linear]` order, A and C symmetric) moves
//! from a child frame c to its parent p, given `p_from_c = (R, t)`, as
//! `I_p = ᵖX_c* I_c ᶜX_p`: first the rotation, `A_r = R A Rᵀ`, `B_r = R B Rᵀ`, `C_r = R C Rᵀ`,
//! then the translation (`X* = [1, [t]×; 0, 1]`, `X⁻¹ = [1, 0; −[t]×, 1]`):
//!
//! `C' = C_r`, `B' = B_r + [t]× C_r`, `A' = A_r + [t]× B_rᵀ + B' [t]×ᵀ`,
//!
//! where column q of `[t]× M` is `t × (column q of M)` and row p of `M [t]×ᵀ` is
//! `t × (row p of M)`: cross products instead of 3×3 products with skew matrices. Only the
//! upper triangles of A' and C' are formed (they are symmetric). For a rotation about a coordinate
//! axis K (rows and columns K of R those of the identity, as in every joint of the built-in human)
//! `R M Rᵀ` mixes only rows and columns of the other two axes.

use super::SpatialTransform;
use crate::math::{Mat3, Mat6, Vec3, Vec6};

/// The three 3×3 blocks `[A, B; Bᵀ, C]` of a symmetric 6×6 (articulated-body) inertia. A and C
/// are kept whole (symmetric up to round-off) for the products.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArticulatedBlocks {
    /// Angular–angular block A [kg·m²].
    pub a: Mat3,
    /// Angular–linear block B [kg·m].
    pub b: Mat3,
    /// Linear–linear block C \[kg\].
    pub c: Mat3,
}

/// `M` with its lower triangle replaced by the mirror of its upper triangle (exactly symmetric).
#[inline]
fn upper_symmetric(m: &Mat3) -> Mat3 {
    Mat3::from_fn(|p, q| m[(p.min(q), p.max(q))])
}

/// `[t]× Mᵀ`: column q is `t × (row q of M)`.
#[inline]
fn cross_rows(t: &Vec3, m: &Mat3) -> Mat3 {
    let row = |q: usize| Vec3::new(m[(q, 0)], m[(q, 1)], m[(q, 2)]);
    Mat3::from_columns(&[t.cross(&row(0)), t.cross(&row(1)), t.cross(&row(2))])
}

/// `[t]× M`: column q is `t × (column q of M)`.
#[inline]
fn cross_columns(t: &Vec3, m: &Mat3) -> Mat3 {
    let col = |q: usize| Vec3::new(m[(0, q)], m[(1, q)], m[(2, q)]);
    Mat3::from_columns(&[t.cross(&col(0)), t.cross(&col(1)), t.cross(&col(2))])
}

/// `R M Rᵀ` for R a rotation about coordinate axis K: rows, then columns, of the other two axes
/// i, j mixed by R's 2×2 block (the products of `R * M * Rᵀ` without its exact zeros).
#[inline]
fn rotate_about<const K: usize>(r: &Mat3, m: &Mat3) -> Mat3 {
    let (i, j) = ((K + 1) % 3, (K + 2) % 3);
    let (rii, rij, rji, rjj) = (r[(i, i)], r[(i, j)], r[(j, i)], r[(j, j)]);
    let mut n = *m;
    for col in 0..3 {
        n[(i, col)] = rii * m[(i, col)] + rij * m[(j, col)];
        n[(j, col)] = rji * m[(i, col)] + rjj * m[(j, col)];
    }
    let mut out = n;
    for row in 0..3 {
        out[(row, i)] = n[(row, i)] * rii + n[(row, j)] * rij;
        out[(row, j)] = n[(row, i)] * rji + n[(row, j)] * rjj;
    }
    out
}

impl ArticulatedBlocks {
    /// The blocks of a 6×6 matrix (its lower-left block is taken to be `Bᵀ`).
    #[inline]
    pub fn from_matrix(m: &Mat6) -> Self {
        Self { a: m.fixed_view::<3, 3>(0, 0).into(), b: m.fixed_view::<3, 3>(0, 3).into(), c: m.fixed_view::<3, 3>(3, 3).into() }
    }

    /// The blocks of `IA − U wᵀ` (in ABA `w = U / D`: `Ia = IA − U Uᵀ / D`), from the upper
    /// triangles of IA's diagonal blocks and of `U wᵀ` (a symmetric rank-1 update for w ∥ U).
    #[inline]
    pub fn rank_one_update(ia: &Mat6, u: &Vec6, w: &Vec6) -> Self {
        let entry = |p: usize, q: usize| ia[(p, q)] - u[p] * w[q];
        Self {
            a: Mat3::from_fn(|p, q| entry(p.min(q), p.max(q))),
            b: Mat3::from_fn(|p, q| entry(p, q + 3)),
            c: Mat3::from_fn(|p, q| entry(p.min(q) + 3, p.max(q) + 3)),
        }
    }

    /// The 6×6 matrix (its diagonal blocks from their upper triangles).
    #[inline]
    pub fn to_matrix(self) -> Mat6 {
        let mut out = Mat6::zeros();
        self.add_to(&mut out);
        out
    }

    /// Adds the 6×6 matrix to `out` (the diagonal blocks from their upper triangles).
    #[inline]
    pub fn add_to(&self, out: &mut Mat6) {
        let (a, c) = (upper_symmetric(&self.a), upper_symmetric(&self.c));
        for q in 0..3 {
            for p in 0..3 {
                out[(p, q)] += a[(p, q)];
                out[(p, q + 3)] += self.b[(p, q)];
                out[(p + 3, q)] += self.b[(q, p)];
                out[(p + 3, q + 3)] += c[(p, q)];
            }
        }
    }

    /// `R X Rᵀ` for each block X, any rotation R.
    #[inline]
    pub fn rotated(&self, r: &Mat3) -> Self {
        let rt = r.transpose();
        Self { a: r * self.a * rt, b: r * self.b * rt, c: r * self.c * rt }
    }

    /// [`Self::rotated`] for R a rotation about coordinate axis K.
    #[inline]
    pub fn rotated_about<const K: usize>(&self, r: &Mat3) -> Self {
        Self { a: rotate_about::<K>(r, &self.a), b: rotate_about::<K>(r, &self.b), c: rotate_about::<K>(r, &self.c) }
    }

    /// The inertia moved by the pure translation t (the position of the old origin in the new
    /// frame, same axes): `C' = C`, `B' = B + [t]× C`, `A' = A + [t]× Bᵀ + B' [t]×ᵀ` (see the
    /// module doc).
    #[inline]
    pub fn translated(&self, t: &Vec3) -> Self {
        let b = self.b + cross_columns(t, &upper_symmetric(&self.c));
        let a = self.a + cross_rows(t, &self.b) + cross_rows(t, &b).transpose();
        Self { a, b, c: self.c }
    }

    /// Adds the inertia, expressed in the parent frame p, to `out`, given `p_from_c` (self in
    /// c): `ᵖX_c* I ᶜX_p` (without the translation's terms when it is zero, as for the
    /// intermediate bodies of a multi-axis joint).
    #[inline]
    pub fn add_moved(&self, p_from_c: &SpatialTransform, out: &mut Mat6) {
        self.rotated(&p_from_c.rotation).add_translated(&p_from_c.translation, out);
    }

    /// [`Self::add_moved`] for a rotation about coordinate axis K.
    #[inline]
    pub fn add_moved_about<const K: usize>(&self, p_from_c: &SpatialTransform, out: &mut Mat6) {
        self.rotated_about::<K>(&p_from_c.rotation).add_translated(&p_from_c.translation, out);
    }

    /// `self.translated(t).add_to(out)`, skipping a zero translation.
    #[inline]
    fn add_translated(&self, t: &Vec3, out: &mut Mat6) {
        if *t == Vec3::zeros() {
            self.add_to(out);
        } else {
            self.translated(t).add_to(out);
        }
    }
}

/// Transforms a symmetric 6×6 (articulated) inertia from a child frame c to its parent p,
/// `I_p = ᵖX_c* I_c ᶜX_p`, given `p_from_c` — in 3×3 blocks, without forming 6×6 products
/// (the rotation, then the translation, with cross products; see the module doc).
#[inline]
pub fn transform_articulated_to_parent(i_c: &Mat6, p_from_c: &SpatialTransform) -> Mat6 {
    ArticulatedBlocks::from_matrix(i_c).rotated(&p_from_c.rotation).translated(&p_from_c.translation).to_matrix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::rotation_about;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rand3(rng: &mut ChaCha8Rng, s: f64) -> Vec3 {
        Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
    }

    #[test]
    fn blocks_move_as_the_6x6_congruence_and_the_planar_forms_agree() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for k in 0..3 {
            for _ in 0..50 {
                let w = Mat6::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let ia = w * w.transpose();
                let u = ia.column(k).into_owned();
                let dd = ia[(k, k)];
                let blocks = ArticulatedBlocks::rank_one_update(&ia, &u, &(u / dd));
                let ia_a = ia - u * u.transpose() / dd;
                assert!((blocks.to_matrix() - ia_a).amax() < 1e-13);
                let t = if rng.random_bool(0.3) { Vec3::zeros() } else { rand3(&mut rng, 0.5) };
                let x = SpatialTransform::new(rotation_about(&Vec3::ith(k, 1.0), rng.random_range(-4.0..4.0)), t);
                // I_p = ᵖX_c* I_c ᶜX_p.
                let expected = x.force_matrix() * ia_a * x.inverse().motion_matrix();
                let mut general = Mat6::identity();
                blocks.add_moved(&x, &mut general);
                assert!((general - Mat6::identity() - expected).amax() < 1e-12, "general, axis {k}");
                let mut planar = Mat6::identity();
                match k {
                    0 => blocks.add_moved_about::<0>(&x, &mut planar),
                    1 => blocks.add_moved_about::<1>(&x, &mut planar),
                    _ => blocks.add_moved_about::<2>(&x, &mut planar),
                }
                assert!((planar - general).amax() < 1e-13, "planar, axis {k}");
                assert!(planar == planar.transpose() && general == general.transpose());
                let (f, m) = (
                    crate::spatial::Force::new(rand3(&mut rng, 2.0), rand3(&mut rng, 20.0)),
                    crate::spatial::Motion::new(rand3(&mut rng, 2.0), rand3(&mut rng, 2.0)),
                );
                let (fp, mc) = match k {
                    0 => (x.act_force_about::<0>(&f), x.inv_act_motion_about::<0>(&m)),
                    1 => (x.act_force_about::<1>(&f), x.inv_act_motion_about::<1>(&m)),
                    _ => (x.act_force_about::<2>(&f), x.inv_act_motion_about::<2>(&m)),
                };
                assert!((fp - x.act_force(&f)).to_vec6().amax() < 1e-13 && (mc - x.inv_act_motion(&m)).to_vec6().amax() < 1e-13, "axis {k}");
            }
        }
    }
}
