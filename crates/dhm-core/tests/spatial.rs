//! Property tests of the spatial algebra: group laws of transforms, duality of motion and force,
//! inertia transforms, and agreement of the block formulas with the 6×6 matrices.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm_core::math::{Mat3, Vec3, Vec6};
use dhm_core::spatial::{transform_articulated_to_parent, Force, Inertia, Motion, SpatialTransform};
use proptest::prelude::*;

fn vec3() -> impl Strategy<Value = Vec3> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}
fn transform() -> impl Strategy<Value = SpatialTransform> {
    (vec3(), vec3()).prop_map(|(rv, t)| SpatialTransform::new(nalgebra::Rotation3::new(rv).into_inner(), t))
}
fn motion() -> impl Strategy<Value = Motion> {
    (vec3(), vec3()).prop_map(|(a, l)| Motion::new(a, l))
}
fn force() -> impl Strategy<Value = Force> {
    (vec3(), vec3()).prop_map(|(a, l)| Force::new(a, l))
}
fn inertia() -> impl Strategy<Value = Inertia> {
    (0.1..10.0f64, vec3(), (0.01..1.0f64, 0.01..1.0f64, 0.01..1.0f64), vec3()).prop_map(|(m, c, (a, b, d), rv)| {
        let r = nalgebra::Rotation3::new(rv).into_inner();
        let ic = Mat3::from_diagonal(&Vec3::new(b * b + d * d, a * a + d * d, a * a + b * b)) * (m / 12.0);
        Inertia::new(m, c * 0.3, r * ic * r.transpose())
    })
}

fn close6(a: &Vec6, b: &Vec6, tol: f64) -> bool {
    (a - b).amax() <= tol * (1.0 + b.amax())
}

proptest! {
    #[test]
    fn composition_is_associative_and_matches_matrices(a in transform(), b in transform(), c in transform(), m in motion()) {
        let ab_c = (a * b) * c;
        let a_bc = a * (b * c);
        prop_assert!((ab_c.rotation - a_bc.rotation).amax() < 1e-12);
        prop_assert!((ab_c.translation - a_bc.translation).amax() < 1e-12);
        // Acting with a composition = acting in turn; and the 6×6 matrix agrees.
        let lhs = (a * b).act_motion(&m).to_vec6();
        let rhs = a.act_motion(&b.act_motion(&m)).to_vec6();
        prop_assert!(close6(&lhs, &rhs, 1e-12));
        prop_assert!(close6(&((a * b).motion_matrix() * m.to_vec6()), &lhs, 1e-12));
    }

    #[test]
    fn inverse_undoes(a in transform(), m in motion(), f in force(), p in vec3()) {
        let id = a * a.inverse();
        prop_assert!((id.rotation - Mat3::identity()).amax() < 1e-12 && id.translation.amax() < 1e-12);
        prop_assert!(close6(&a.inv_act_motion(&a.act_motion(&m)).to_vec6(), &m.to_vec6(), 1e-12));
        prop_assert!(close6(&a.inv_act_force(&a.act_force(&f)).to_vec6(), &f.to_vec6(), 1e-12));
        prop_assert!((a.inverse_transform_point(&a.transform_point(&p)) - p).amax() < 1e-12);
        prop_assert!(close6(&a.inverse().act_motion(&m).to_vec6(), &a.inv_act_motion(&m).to_vec6(), 1e-12));
    }

    #[test]
    fn motion_and_force_are_dual(a in transform(), m in motion(), f in force()) {
        // Power is frame independent: (X m)·(X* f) = m·f, and X* = X⁻ᵀ.
        prop_assert!((a.act_motion(&m).dot(&a.act_force(&f)) - m.dot(&f)).abs() < 1e-10 * (1.0 + m.dot(&f).abs()));
        let xf = a.force_matrix();
        let xm_inv_t = a.inverse().motion_matrix().transpose();
        prop_assert!((xf - xm_inv_t).amax() < 1e-12);
        // crf(v) = −crm(v)ᵀ: m2 · (v ×* f) = −(v ×ₘ m2) · f
        let v = Motion::new(f.linear, m.angular);
        prop_assert!((m.dot(&v.cross_force(&f)) + v.cross_motion(&m).dot(&f)).abs() < 1e-10);
    }

    #[test]
    fn inertia_transform_and_products(i in inertia(), a in transform(), v in motion(), w in motion()) {
        // The 6×6 form agrees with the compact product.
        prop_assert!(close6(&(i.to_matrix() * v.to_vec6()), &i.mul_motion(&v).to_vec6(), 1e-12));
        // Transforming the inertia = congruence with the motion transform: I_a = X* I_b X⁻¹.
        let ia = i.transformed(&a).to_matrix();
        let ref_ia = a.force_matrix() * i.to_matrix() * a.inverse().motion_matrix();
        prop_assert!((ia - ref_ia).amax() < 1e-10 * (1.0 + ref_ia.amax()));
        // The block formula for articulated inertias agrees too (on a general symmetric matrix).
        let mut sym = i.to_matrix() + (w.to_vec6() * w.to_vec6().transpose());
        sym = (sym + sym.transpose()) * 0.5;
        let blk = transform_articulated_to_parent(&sym, &a);
        let ref_blk = a.force_matrix() * sym * a.inverse().motion_matrix();
        prop_assert!((blk - ref_blk).amax() < 1e-10 * (1.0 + ref_blk.amax()));
        // Kinetic energy is invariant under a change of frame.
        let ke_b = i.kinetic_energy(&v);
        let ke_a = i.transformed(&a).kinetic_energy(&a.act_motion(&v));
        prop_assert!((ke_a - ke_b).abs() < 1e-10 * (1.0 + ke_b));
        prop_assert!(ke_b >= 0.0);
    }

    #[test]
    fn inertia_sum_is_momentum_sum(i in inertia(), j in inertia(), v in motion()) {
        let sum = (i + j).mul_motion(&v).to_vec6();
        let parts = (i.mul_motion(&v) + j.mul_motion(&v)).to_vec6();
        prop_assert!(close6(&sum, &parts, 1e-10));
        prop_assert!(((i + j).mass - i.mass - j.mass).abs() < 1e-12);
    }
}

#[test]
fn rodrigues_matches_nalgebra_and_isometry_round_trips() {
    let axis = Vec3::new(0.3, -0.5, 0.8).normalize();
    let x = SpatialTransform::from_axis_angle(&axis, 0.7);
    let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 0.7);
    assert!((x.rotation - r.into_inner()).amax() < 1e-14);
    let y = SpatialTransform::new(r.into_inner(), Vec3::new(1.0, 2.0, 3.0));
    let back = SpatialTransform::from_isometry(&y.to_isometry());
    assert!((back.rotation - y.rotation).amax() < 1e-12 && (back.translation - y.translation).amax() < 1e-12);
}

#[test]
fn inconsistent_inertia_is_reported() {
    let bad = Inertia::new(1.0, Vec3::zeros(), Mat3::from_diagonal(&Vec3::new(1.0, 0.1, 0.1)));
    let msg = bad.check().unwrap_err();
    assert!(msg.contains("triangle"), "{msg}");
    let neg = Inertia::new(-1.0, Vec3::zeros(), Mat3::identity());
    assert!(neg.check().unwrap_err().contains("negative mass"));
}
