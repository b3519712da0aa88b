//! Scalar and fixed-size type aliases used throughout the crate (as in rapier's `math`).

use nalgebra as na;

/// The scalar type of every computation: `f64`.
pub type Real = f64;
/// A 3-vector.
pub type Vec3 = na::Vector3<Real>;
/// A 6-vector, in this crate always `[angular; linear]`.
pub type Vec6 = na::Vector6<Real>;
/// A 3×3 matrix.
pub type Mat3 = na::Matrix3<Real>;
/// A 6×6 matrix (spatial inertias, articulated-body inertias).
pub type Mat6 = na::Matrix6<Real>;
/// A unit quaternion (nalgebra stores `[x, y, z, w]`).
pub type UnitQuat = na::UnitQuaternion<Real>;
/// A rigid transform (rotation + translation).
pub type Iso3 = na::Isometry3<Real>;
/// A dynamically sized vector (joint space).
pub type DVec = na::DVector<Real>;
/// A dynamically sized matrix.
pub type DMat = na::DMatrix<Real>;
/// A 6×n matrix (frame Jacobians), rows `[angular; linear]`.
pub type Mat6x = na::Matrix6xX<Real>;
/// A 7-vector: one limb's joint space.
pub type Vec7 = na::SVector<Real, 7>;
/// A 7×7 matrix: one limb's joint space.
pub type Mat7 = na::SMatrix<Real, 7, 7>;

/// The skew-symmetric cross-product matrix `[v]×`, so that `skew(a) * b == a.cross(&b)`.
#[inline]
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// `(L Lᵀ)⁻¹` from a lower-triangular Cholesky factor `l` (its strict upper triangle is not
/// read): `L⁻¹` by forward substitution with one reciprocal per row, then `L⁻ᵀ L⁻¹`, symmetric bit
/// for bit. Seven divisions where solving `L Lᵀ X = I` column by column (nalgebra's
/// `Cholesky::inverse`) takes 98, each on a chain of dependent operations.
pub(crate) fn cholesky_inverse(l: &Mat7) -> Mat7 {
    // m = L⁻¹, lower triangular: row i from rows 0..i.
    let mut m = [[0.0; 7]; 7];
    for i in 0..7 {
        let r = 1.0 / l[(i, i)];
        for j in 0..i {
            let mut s = l[(i, j)] * m[j][j];
            for k in j + 1..i {
                s += l[(i, k)] * m[k][j];
            }
            m[i][j] = -s * r;
        }
        m[i][i] = r;
    }
    // (L⁻ᵀ L⁻¹)[i, j] = Σ_{k ≥ max(i, j)} m[k][i] m[k][j].
    Mat7::from_fn(|i, j| {
        let mut s = m[i.max(j)][i] * m[i.max(j)][j];
        for row in &m[i.max(j) + 1..] {
            s += row[i] * row[j];
        }
        s
    })
}

/// The range a checked parameter must lie in (see [`first_out_of_range`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
}

/// The first `(name, value)` of `fields` that is not finite or outside `bound`, with the reason
/// (`"must be finite and > 0, got -1"`), so that a validation can name the key in its typed error.
pub fn first_out_of_range<'a>(fields: &[(&'a str, Real)], bound: Bound) -> Option<(&'a str, String)> {
    let (ok, op): (fn(Real) -> bool, &str) = match bound {
        Bound::Positive => (|v| v > 0.0, ">"),
        Bound::NonNegative => (|v| v >= 0.0, ">="),
    };
    fields.iter().find(|(_, v)| !(v.is_finite() && ok(*v))).map(|&(k, v)| (k, format!("must be finite and {op} 0, got {v}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_out_of_range_names_the_first_bad_field_and_respects_the_bound() {
        let f = [("a", 1.0), ("b", 0.0), ("c", Real::NAN)];
        assert_eq!(first_out_of_range(&f, Bound::Positive), Some(("b", "must be finite and > 0, got 0".to_string())));
        assert_eq!(first_out_of_range(&f, Bound::NonNegative), Some(("c", "must be finite and >= 0, got NaN".to_string())));
        assert_eq!(first_out_of_range(&[("d", -1e-300)], Bound::NonNegative).map(|b| b.0), Some("d"));
        assert_eq!(first_out_of_range(&[("e", Real::INFINITY)], Bound::Positive).map(|b| b.0), Some("e"));
        assert_eq!(first_out_of_range(&[("a", 1.0), ("b", 0.0)], Bound::NonNegative), None);
    }

    #[test]
    fn cholesky_inverse_inverts_and_is_symmetric() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for scale in [1e-3, 1.0, 1e3] {
            // A = BᵀB + εI, positive definite, with a condition number of up to ~1e6.
            let b = Mat7::from_fn(|_, _| rng.random_range(-1.0..1.0) * scale);
            let a = b.transpose() * b + Mat7::identity() * (1e-6 * scale * scale);
            let c = a.cholesky().expect("positive definite");
            // The strict upper triangle is not read: garbage there must not matter.
            let mut l = c.l();
            for j in 1..7 {
                for i in 0..j {
                    l[(i, j)] = Real::NAN;
                }
            }
            let inv = cholesky_inverse(&l);
            assert_eq!(inv, inv.transpose(), "symmetric bit for bit");
            let reference = c.inverse();
            let rel = (inv - reference).norm() / reference.norm();
            assert!(rel < 1e-9, "scale {scale}: |X − nalgebra's inverse| / |X| = {rel:e}");
            let residual = (a * inv - Mat7::identity()).amax();
            assert!(residual < 1e-7, "scale {scale}: |A X − I| = {residual:e}");
        }
        // An upper triangle that is the transposed factor (a wrong-triangle read) would fail.
        let l = Mat7::from_fn(|i, j| if i >= j { 1.0 + (i + 2 * j) as Real } else { 0.0 });
        let a = l * l.transpose();
        assert!((a * cholesky_inverse(&l) - Mat7::identity()).amax() < 1e-9);
    }
}
