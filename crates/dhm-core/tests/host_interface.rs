//! The host interface of the `Human`: the wrench the seat transmits (`algo::base_wrench` after ABA
//! against the root force of RNEA; the weight at rest; the momentum balance of a fast reach in
//! zero gravity under both integrators), the read access without stepping (against forward
//! kinematics and finite differences), the standing rest posture from the body data file, and
//! the velocity convention of `SeatMotion`.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm_core::algo;
use dhm_core::anthropometry::{HumanModel, Limb};
use dhm_core::math::{DVec, Mat3, Real, Vec3};
use dhm_core::model::{Data, FrameId, Model};
use dhm_core::spatial::{Force, SpatialTransform};
use dhm_core::{samples, BaseMotion, Human, Integrator, SeatMotion, StepInputs};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const G: Vec3 = Vec3::new(0.0, 0.0, -9.81);
const DT: Real = 1e-3;

fn rand_vec(rng: &mut ChaCha8Rng, n: usize, s: Real) -> DVec {
    DVec::from_fn(n, |_, _| rng.random_range(-s..s))
}
fn rand3(rng: &mut ChaCha8Rng, s: Real) -> Vec3 {
    Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
}

/// The built-in human, reset at rest on a seat in gravity `g`.
fn human(g: Vec3) -> Human {
    let mut h = Human::builtin().unwrap();
    h.reset(&SeatMotion::at_rest(g));
    h
}

/// The four tip poses of a first step (seat frame), as targets that hold the rest posture.
fn rest_targets(h: &mut Human, g: Vec3) -> [Option<SpatialTransform>; 4] {
    let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(g))).unwrap();
    std::array::from_fn(|k| Some(out.limbs[k].tip_pose))
}

/// Minimum-jerk profile s(τ) ∈ [0, 1] for τ = t/T ∈ [0, 1] (zero velocity and acceleration at both
/// ends), clamped outside.
fn min_jerk(tau: Real) -> Real {
    let s = tau.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// The right hand's target `t` seconds into a reach of 0.2 m forward and up (0.14 m each way) in
/// 0.3 s from `start`, orientation kept: peak speed 1.25 m/s, peak acceleration 12.8 m/s².
fn reach_target(start: &SpatialTransform, t: Real) -> SpatialTransform {
    let dir = Vec3::new(1.0, 0.0, 1.0).normalize();
    SpatialTransform { translation: start.translation + dir * (0.2 * min_jerk(t / 0.3)), ..*start }
}

/// Linear momentum and angular momentum about the seat origin of the whole body (seat frame,
/// relative to the seat), from q and v by forward kinematics and the bodies' inertias alone:
/// `P = Σ mᵢ ċᵢ`, `L = Σ (cᵢ × mᵢ ċᵢ + Rᵢ I_cᵢ ωᵢ)` with ωᵢ in body axes.
fn momentum(model: &Model, data: &mut Data, q: &DVec, v: &DVec) -> (Vec3, Vec3) {
    algo::forward_kinematics_vel(model, data, &BaseMotion::fixed(Vec3::zeros()), q, v).unwrap();
    let (mut p, mut l) = (Vec3::zeros(), Vec3::zeros());
    for (i, b) in model.bodies().iter().enumerate() {
        let x = &data.world_from_body[i];
        let tw = &data.v[i];
        let c = x.transform_point(&b.inertia.com);
        let cdot = x.rotation * (tw.linear + tw.angular.cross(&b.inertia.com));
        p += cdot * b.inertia.mass;
        l += c.cross(&(cdot * b.inertia.mass)) + x.rotation * (b.inertia.inertia_com * tw.angular);
    }
    (p, l)
}

fn momentum_of(h: &Human, data: &mut Data) -> (Vec3, Vec3) {
    momentum(h.model(), data, &h.q().into_owned(), &h.v().into_owned())
}

/// The RNEA root force moved to the base: Σ over root bodies of `parent_from_body · fᵢ`.
fn rnea_root_force(model: &Model, data: &Data) -> Force {
    let mut w = Force::zero();
    for (i, b) in model.bodies().iter().enumerate() {
        if b.parent.is_none() {
            w += data.parent_from_body[i].act_force(&data.f[i]);
        }
    }
    w
}

#[test]
fn base_wrench_after_aba_equals_the_rnea_root_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut models: Vec<Model> = (0..6).map(|s| samples::random_tree(3 + 5 * s as usize, 100 + s)).collect();
    models.push(HumanModel::builtin_male().unwrap().model);
    let mut worst: Real = 0.0;
    for model in &models {
        let roots = model.bodies().iter().filter(|b| b.parent.is_none()).count();
        let mut data = model.make_data();
        let n = model.nv();
        for _ in 0..5 {
            let (q, v, tau) = (rand_vec(&mut rng, n, 2.0), rand_vec(&mut rng, n, 2.0), rand_vec(&mut rng, n, 20.0));
            // A moving, rotated base: twist [ω; v] and acceleration both nonzero, gravity along
            // the world's −z seen in base axes.
            let rot = nalgebra::Rotation3::new(rand3(&mut rng, 2.0)).into_inner();
            let base = BaseMotion::from_classical(
                SpatialTransform::new(rot, rand3(&mut rng, 1.0)),
                rand3(&mut rng, 1.0),
                rand3(&mut rng, 2.0),
                rand3(&mut rng, 3.0),
                rand3(&mut rng, 5.0),
                G,
            );
            // External wrenches on a few bodies (body frames, about their origins).
            let mut fext = vec![Force::zero(); model.num_bodies()];
            for _ in 0..3 {
                let i = rng.random_range(0..model.num_bodies());
                fext[i] = Force::new(rand3(&mut rng, 5.0), rand3(&mut rng, 50.0));
            }
            let ddq = algo::aba(model, &mut data, &base, &q, &v, &tau, Some(&fext)).unwrap().clone();
            let w_aba = algo::base_wrench(model, &data);
            let tau_rnea = algo::rnea(model, &mut data, &base, &q, &v, &ddq, Some(&fext)).unwrap().clone();
            let w_rnea = rnea_root_force(model, &data);
            // Both are sums of the same O(n) products of O(1..100) numbers: rounding is
            // ~1e-14 relative; 1e-9 leaves room for the ill-conditioned joint spaces of the
            // massless intermediate bodies, while a sign, a missing transform to the base or a
            // force about the wrong point changes the wrench by O(1) relative.
            let scale = w_rnea.to_vec6().amax().max(1.0);
            let err = (w_aba - w_rnea).to_vec6().amax() / scale;
            worst = worst.max(err);
            assert!(err < 1e-9, "{} ({roots} roots): base_wrench {:?} vs RNEA root force {:?}, relative error {err:e}", model.name, w_aba, w_rnea);
            // The ABA/RNEA pair itself is consistent (else the comparison means nothing).
            assert!((&tau_rnea - &tau).amax() < 1e-8 * (1.0 + tau.amax()), "{}: rnea(aba(τ)) ≠ τ", model.name);
        }
    }
    // At least one random tree has several roots, so that the sum over roots is exercised.
    assert!(models.iter().any(|m| m.bodies().iter().filter(|b| b.parent.is_none()).count() > 1), "no tree with several roots");
    eprintln!("base_wrench vs RNEA root force: worst relative error {worst:e}");
}

#[test]
fn seat_reaction_at_rest_is_the_weight() {
    let mut h = human(G);
    let targets = rest_targets(&mut h, G);
    let model = h.model().clone();
    let mut data = model.make_data();
    let mass = model.total_mass();
    let weight = G * mass;
    let mut worst_lin: Real = 0.0;
    let mut worst_ang: Real = 0.0;
    let mut worst_dp: Real = 0.0;
    let mut worst_dl: Real = 0.0;
    for k in 0..2000 {
        let (r_com, m) = h.center_of_mass();
        let (p0, l0) = momentum_of(&h, &mut data);
        let reaction = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets)).unwrap().seat_reaction;
        let (p1, l1) = momentum_of(&h, &mut data);
        assert!((m - mass).abs() < 1e-12 * mass, "center_of_mass mass {m} vs model {mass}");
        // The body presses down on its seat: the force is downward, about its weight.
        assert!(reaction.linear.z < -0.9 * mass * 9.81, "step {k}: seat reaction {:?} N is not the weight pressing down", reaction.linear);
        // The first second may still settle (the IK's posture row can move the arms in their
        // nullspace); the second is compared.
        if k < 1000 {
            continue;
        }
        worst_lin = worst_lin.max((reaction.linear - weight).norm());
        worst_ang = worst_ang.max((reaction.angular - r_com.cross(&weight)).norm());
        worst_dp = worst_dp.max((p1 - p0).norm() / DT);
        worst_dl = worst_dl.max((l1 - l0).norm() / DT);
    }
    eprintln!(
        "at rest: |R_lin − m g| ≤ {worst_lin:e} N (|ΔP/dt| ≤ {worst_dp:e}), |R_ang − r_com × m g| ≤ {worst_ang:e} N·m (|ΔL/dt| ≤ {worst_dl:e}), m g = {} N",
        mass * 9.81
    );
    // Momentum balance: R = m g − Ṗ and R_ang = r_com × m g − L̇ (fixed seat, about its origin),
    // so the residual motion bounds the difference; the comparison is meaningful because that
    // motion is small (Ṗ below 0.5 % of the weight) while a wrong sign or the moment about the
    // pelvis origin instead of the seat's is off by m g or m g · 0.1 m.
    assert!(worst_dp < 5e-3 * mass * 9.81, "residual motion too large for the comparison: |ΔP/dt| = {worst_dp} N");
    assert!(worst_lin <= 2.0 * worst_dp + 1e-9 * mass * 9.81, "|seat_reaction.linear − (0, 0, −m g)| = {worst_lin} N, residual |ΔP/dt| = {worst_dp} N");
    assert!(worst_ang <= 2.0 * worst_dl + 1e-9 * mass * 9.81, "|seat_reaction.angular − r_com × m g| = {worst_ang} N·m, residual |ΔL/dt| = {worst_dl} N·m");
}

/// A fast reach of the right hand in zero gravity on a fixed seat, the other limbs holding their
/// rest targets: for each step, (ΔP + dt R_lin, ΔL + dt R_ang, dt |R_lin|, dt |R_ang|).
fn reach_momentum_run(integrator: Integrator) -> Vec<(Real, Real, Real, Real)> {
    let zero = Vec3::zeros();
    let mut h = Human::builder().integrator(integrator).build().unwrap();
    h.reset(&SeatMotion::at_rest(zero));
    let mut targets = rest_targets(&mut h, zero);
    let start = targets[0].unwrap();
    let model = h.model().clone();
    let mut data = model.make_data();
    let mut rows = Vec::new();
    for k in 0..600 {
        targets[0] = Some(reach_target(&start, k as Real * DT));
        let (p0, l0) = momentum_of(&h, &mut data);
        let r = h.step(DT, &StepInputs::new(SeatMotion::at_rest(zero)).with_targets(targets)).unwrap().seat_reaction;
        let (p1, l1) = momentum_of(&h, &mut data);
        // The seat pushes the body with −R, the only external wrench in zero gravity.
        rows.push(((p1 - p0 + r.linear * DT).norm(), (l1 - l0 + r.angular * DT).norm(), DT * r.linear.norm(), DT * r.angular.norm()));
    }
    rows
}

#[test]
fn seat_reaction_is_the_momentum_the_seat_gives_up() {
    for (integrator, tol) in [
        // RK4: the reaction is the stages' wrenches with RK4's weights, i.e. the quadrature of
        // Ṗ = −R that RK4 applies to v; P is nonlinear in q only through the body poses, so
        // ΔP differs from it by RK4's local error O(dt⁵/T⁴) with T ≈ 0.05 s the fastest
        // time scale of the reach (the PD loop's 1/ω = 83 ms, the reference filter's 25 ms):
        // (dt/T)⁴ ≈ 2e-7 of the peak momentum step; 1e-5 allows for the kinks of the torque
        // limits and passive limits inside a step (their local error is O(dt²) but they
        // are rare in this reach).
        (Integrator::Rk4, 1e-5),
        // Heun: the reaction is the two stages' mean, the trapezoidal quadrature Heun applies to
        // v; the local error is O(dt³/T²), at most (dt/T)² ≈ 4e-4 of the momentum step on the
        // fastest time scale, 1e-5 measured on this reach; 1e-4 bounds it (and fails with the
        // first stage's wrench alone, which is off by O(dt/T)).
        (Integrator::Heun, 1e-4),
        // Heun with the body held: the second stage's reaction is the first's plus the support
        // of its torque change under the first stage's inertia (`algo::aba`'s linear update), so
        // the rigid body's own change over the step (poses, bias forces) is first order, as in
        // semi-implicit Euler: O(dt/T) ≈ 2e-2 at the peak of the reach, 1.2e-2 measured.
        (Integrator::HeunHeldBody, 2.5e-2),
        // Semi-implicit Euler: the reaction is the first stage's, and q moves with the new v:
        // the local error is O(dt²) · d/dt(R), i.e. (dt/T) ≈ 2e-2 of the momentum step at the
        // peak of the reach; 5e-2 bounds it.
        (Integrator::SemiImplicitEuler, 5e-2),
        // Split: the skeleton steps as semi-implicit Euler does (the filters do not enter P).
        (Integrator::Split, 5e-2),
    ] {
        let rows = reach_momentum_run(integrator);
        let peak_lin = rows.iter().map(|r| r.2).fold(0.0, Real::max);
        let peak_ang = rows.iter().map(|r| r.3).fold(0.0, Real::max);
        let (k_lin, err_lin) = rows.iter().enumerate().map(|(k, r)| (k, r.0)).fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let (k_ang, err_ang) = rows.iter().enumerate().map(|(k, r)| (k, r.1)).fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let (rel_lin, rel_ang) = (err_lin / peak_lin, err_ang / peak_ang);
        eprintln!(
            "{integrator:?}: peak dt|R| = {peak_lin:e} N·s, {peak_ang:e} N·m·s; worst |ΔP + dt R| = {err_lin:e} (step {k_lin}, {rel_lin:e} of peak), |ΔL + dt R_ang| = {err_ang:e} (step {k_ang}, {rel_ang:e} of peak)"
        );
        // The reach is fast: the seat's reaction peaks at tens of newtons.
        assert!(peak_lin / DT > 20.0, "{integrator:?}: the reach loads the seat with only {} N", peak_lin / DT);
        assert!(rel_lin < tol, "{integrator:?}: |ΔP + dt·R_lin| = {err_lin:e} N·s at step {k_lin}, {rel_lin:e} of the peak {peak_lin:e} (bound {tol:e})");
        assert!(rel_ang < tol, "{integrator:?}: |ΔL + dt·R_ang| = {err_ang:e} N·m·s at step {k_ang}, {rel_ang:e} of the peak {peak_ang:e} (bound {tol:e})");
    }
}

/// The rotation vector θ (seat axes) with `R₁ = exp([θ]×) R₀`, from the axial vector
/// `sin|θ| θ/|θ|` of the skew part of `R₁R₀ᵀ` and `atan2`: accurate for tiny angles too (an `acos` of
/// the trace loses half the digits there).
fn rotation_vector(r1: &Mat3, r0: &Mat3) -> Vec3 {
    let r = r1 * r0.transpose();
    let s = Vec3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5;
    let angle = s.norm().atan2(0.5 * (r.trace() - 1.0));
    if s.norm() > 0.0 {
        s * (angle / s.norm())
    } else {
        Vec3::zeros()
    }
}

/// What [`read_access_matches_forward_kinematics`] measures on the reach at step `dt`.
struct ReadAccess {
    /// max |frame_pose − FK|, |CoM − algo::center_of_mass| (entries).
    pose: Real,
    com: Real,
    /// max |frame_velocity − central difference of FK along q̇| (h = 1e-6), linear and angular.
    twist_fk: (Real, Real),
    /// max |mean of the twists at a step's ends − pose difference over the step / dt|.
    twist_step: (Real, Real),
    /// Peak speed [m/s] and angular speed [rad/s] of r_grip.
    peak: (Real, Real),
    /// The human after the run, for the bad-input checks.
    human: Human,
}

fn read_access_on_the_reach(dt: Real) -> ReadAccess {
    // RK4, whose step follows the trapezoid of the end twists within the bound below; the
    // default integrator's held rigid body adds an error of the same order in dt with a larger
    // constant (3.5e-3 rad/s at 1 ms, against the bound's 2e-3).
    let mut h = Human::builder().integrator(Integrator::Rk4).build().unwrap();
    h.reset(&SeatMotion::at_rest(G));
    let out = h.step(dt, &StepInputs::new(SeatMotion::at_rest(G))).unwrap();
    let mut targets: [Option<SpatialTransform>; 4] = std::array::from_fn(|k| Some(out.limbs[k].tip_pose));
    let start = targets[0].unwrap();
    let model = h.model().clone();
    let mut data = model.make_data();
    let grip = model.frame_id("r_grip").unwrap();
    let f = model.frame(grip).clone();
    let fk_pose = |data: &mut Data, q: &DVec| {
        algo::forward_kinematics(&model, data, &BaseMotion::fixed(G), q).unwrap();
        data.world_from_body[f.body.0] * f.body_from_frame
    };
    let mut r = ReadAccess { pose: 0.0, com: 0.0, twist_fk: (0.0, 0.0), twist_step: (0.0, 0.0), peak: (0.0, 0.0), human: Human::builtin().unwrap() };
    // (pose, twist) of r_grip after each step of the reach.
    let mut hist: Vec<(SpatialTransform, dhm_core::spatial::Motion)> = Vec::new();
    for k in 0..(0.4 / dt).round() as usize {
        targets[0] = Some(reach_target(&start, k as Real * dt));
        h.step(dt, &StepInputs::new(SeatMotion::at_rest(G)).with_targets(targets)).unwrap();
        let (q, v) = (h.q().into_owned(), h.v().into_owned());
        // Pose: FK at q() and the frame's placement on its body.
        let fk = fk_pose(&mut data, &q);
        let pose = h.frame_pose("r_grip").unwrap();
        r.pose = r.pose.max((pose.rotation - fk.rotation).amax()).max((pose.translation - fk.translation).amax());
        // By id and by name: the same.
        assert_eq!(h.frame_pose(grip).unwrap(), pose);
        let tw = h.frame_velocity("r_grip").unwrap();
        assert_eq!(h.frame_velocity(grip).unwrap(), tw);
        // The twist against FK moved along q̇ at a frozen instant: x(q ± h q̇), central.
        let hh = 1e-6;
        let (xp, xm) = (fk_pose(&mut data, &(&q + &v * hh)), fk_pose(&mut data, &(&q - &v * hh)));
        let v_fk = (xp.translation - xm.translation) / (2.0 * hh);
        let w_fk = rotation_vector(&xp.rotation, &xm.rotation) / (2.0 * hh);
        r.twist_fk = (r.twist_fk.0.max((tw.linear - v_fk).norm()), r.twist_fk.1.max((tw.angular - w_fk).norm()));
        let (c, m) = h.center_of_mass();
        let (c_ref, m_ref) = algo::center_of_mass(&model, &mut data, &BaseMotion::fixed(G), &q).unwrap();
        r.com = r.com.max((c - c_ref).amax()).max((m - m_ref).abs());
        r.peak = (r.peak.0.max(tw.linear.norm()), r.peak.1.max(tw.angular.norm()));
        hist.push((pose, tw));
    }
    for k in 0..hist.len() - 1 {
        let ((x0, t0), (x1, t1)) = (&hist[k], &hist[k + 1]);
        let v_fd = (x1.translation - x0.translation) / dt;
        let w_fd = rotation_vector(&x1.rotation, &x0.rotation) / dt;
        r.twist_step.0 = r.twist_step.0.max(((t0.linear + t1.linear) * 0.5 - v_fd).norm());
        r.twist_step.1 = r.twist_step.1.max(((t0.angular + t1.angular) * 0.5 - w_fd).norm());
    }
    r.human = h;
    r
}

#[test]
fn read_access_matches_forward_kinematics() {
    let r = read_access_on_the_reach(DT);
    let r2 = read_access_on_the_reach(DT / 2.0);
    eprintln!(
        "read access: |pose − FK| ≤ {:e}, |CoM − algo| ≤ {:e}; twist vs FK along q̇: {:e} m/s, {:e} rad/s; \
         vs one step at dt: {:e} m/s, {:e} rad/s, at dt/2: {:e} m/s, {:e} rad/s (peaks {} m/s, {} rad/s)",
        r.pose, r.com, r.twist_fk.0, r.twist_fk.1, r.twist_step.0, r.twist_step.1, r2.twist_step.0, r2.twist_step.1, r.peak.0, r.peak.1
    );
    // Same products as FK: equal to rounding.
    assert!(r.pose < 1e-12, "frame_pose vs FK: {:e}", r.pose);
    assert!(r.com < 1e-12, "center_of_mass vs algo::center_of_mass: {:e}", r.com);
    assert!(r.peak.0 > 0.5 && r.peak.1 > 0.5, "the reach moves the hand: peak speeds {:?}", r.peak);
    // At a frozen instant: a central difference with h = 1e-6 has error h²/6 |x⃛| ≈ 1e-12 plus
    // rounding 1e-16 / h ≈ 1e-10. A twist in the frame's own axes instead of the seat's, or
    // about the body origin instead of the frame's, is off by O(1) of the peak.
    assert!(r.twist_fk.0 < 1e-8 && r.twist_fk.1 < 1e-8, "frame_velocity vs FK along q̇: {:?}", r.twist_fk);
    // Over one step: the pose difference against the mean of the twists at the step's two ends
    // (trapezoidal rule). Within a step the inputs are held and the motion is smooth; across a
    // boundary the joint accelerations jump (q_ik, hence the reference filter's acceleration,
    // changes each step), which would put an O(dt·Δq̈) error into a central difference over two
    // steps. The trapezoid's error is dt²/12 |x⃛| with x⃛ the jerk within a step: the reference
    // filter's r⃛ = −ω_r² ṙ − 2ω_r r̈ between IK updates (ω_r = 40 rad/s, ṙ up to ~3 rad/s, r̈
    // up to ~50 rad/s² at the reach's start: ~1e4 rad/s³ per joint) summed over the arm's
    // joints, ≲ 2.4e4 rad/s³ (m/s³ with the ~0.6 m arm): 2e-3 rad/s (m/s) at dt = 1e-3. That it
    // is this quadrature error and no convention error is checked by halving dt: the error
    // falls fourfold (O(dt²)), where an error of frame or point would not fall at all.
    assert!(r.twist_step.0 < 2e-3 && r.twist_step.1 < 2e-3, "frame_velocity vs pose difference over one step: {:?} (m/s, rad/s)", r.twist_step);
    for (a, b, what) in [(r.twist_step.0, r2.twist_step.0, "linear"), (r.twist_step.1, r2.twist_step.1, "angular")] {
        assert!(b < a / 3.0, "{what}: the one-step error does not fall as dt²: {a:e} at dt, {b:e} at dt/2");
    }
    // Bad frames: an error naming what is wrong, no panic.
    let h = &r.human;
    let e = h.frame_pose("r_gripp").unwrap_err().to_string();
    assert!(e.contains("r_gripp") && e.contains("frame"), "{e}");
    let e = h.frame_velocity("no_such_frame").unwrap_err().to_string();
    assert!(e.contains("no_such_frame"), "{e}");
    let n = h.model().frames().len();
    let e = h.frame_pose(FrameId(n)).unwrap_err().to_string();
    assert!(e.contains("out of range") && e.contains(&n.to_string()), "{e}");
    let e = h.frame_velocity(FrameId(usize::MAX)).unwrap_err().to_string();
    assert!(e.contains("out of range"), "{e}");
}

#[test]
fn a_standing_human_holds_its_standing_rest_posture() {
    let mut hm = HumanModel::builtin_male().unwrap();
    assert_eq!(hm.rest_posture, "seated");
    let seated = hm.postures["seated"].clone();
    assert_eq!(hm.q_rest, seated);
    hm.set_rest_posture("standing").unwrap();
    let standing = hm.postures["standing"].clone();
    assert_eq!(hm.rest_posture, "standing");
    assert_eq!(hm.q_rest, standing);
    let e = hm.clone().set_rest_posture("kneeling").unwrap_err().to_string();
    assert!(e.contains("kneeling") && e.contains("seated") && e.contains("standing"), "{e}");
    let mut h = Human::builder().human_model(hm).build().unwrap();
    h.reset(&SeatMotion::at_rest(G));
    assert_eq!(h.q().into_owned(), standing, "after reset q is the standing posture");
    let model = h.model().clone();
    let limb_dofs: Vec<usize> = h.human_model().limbs().iter().flat_map(|l| l.dofs).collect();
    let posture_dofs: Vec<usize> = (0..model.nv()).filter(|d| !limb_dofs.contains(d)).collect();
    assert!(posture_dofs.len() >= 6, "torso and neck DOFs: {posture_dofs:?}");
    let hip = [model.dof_index("r_hip_flex").unwrap(), model.dof_index("l_hip_flex").unwrap()];
    let knee = [model.dof_index("r_knee_flex").unwrap(), model.dof_index("l_knee_flex").unwrap()];
    let (mut worst_posture, mut worst_hip, mut worst_limb): (Real, Real, Real) = (0.0, 0.0, 0.0);
    let mut worst_name = String::new();
    let (r_com, mass) = h.center_of_mass();
    let mut reaction = Force::zero();
    for _ in 0..1000 {
        let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(G))).unwrap();
        reaction = out.seat_reaction;
        for &d in &posture_dofs {
            let e = (out.q[d] - standing[d]).abs();
            if e > worst_posture {
                worst_posture = e;
                worst_name = model.dof_joint(d).name.clone();
            }
        }
        for &d in hip.iter().chain(&knee) {
            worst_hip = worst_hip.max((out.q[d] - standing[d]).abs());
        }
        for &d in &limb_dofs {
            worst_limb = worst_limb.max((out.q[d] - standing[d]).abs());
        }
    }
    let q = h.q().into_owned();
    eprintln!(
        "standing: worst torso/neck deviation {:.4} deg ({worst_name}), hips/knees {:.4} deg, any limb joint {:.4} deg; r_hip_flex {:.3} deg (seated {:.1} deg)",
        worst_posture.to_degrees(),
        worst_hip.to_degrees(),
        worst_limb.to_degrees(),
        q[hip[0]].to_degrees(),
        seated[hip[0]].to_degrees()
    );
    // 1 deg: reset settles every filter on the seat at rest and the gravity feed-forward is
    // RNEA at the standing q_ref, so a human built for this posture stays in it (the measured
    // deviation is at rounding level); one whose controllers still aimed at the seated posture
    // would swing its legs up by 90 deg at the hips and knees.
    assert!(worst_posture < 1f64.to_radians(), "{worst_name} left the standing posture by {} deg", worst_posture.to_degrees());
    assert!(worst_hip < 1f64.to_radians(), "hips and knees left the standing posture by {} deg", worst_hip.to_degrees());
    for d in hip {
        assert!(q[d].abs() < 1f64.to_radians() && (q[d] - seated[d]).abs() > 80f64.to_radians(), "hip flexion {} deg", q[d].to_degrees());
    }
    // The seat carries the standing body's weight, whose centre of mass is lower and further
    // back than the seated one's (legs hanging, not forward): [r_com × m g; m g] to rounding.
    let w = G * mass;
    assert!((reaction.linear - w).norm() < 1e-9 * mass * 9.81, "standing seat reaction {:?} N vs weight {w:?} N", reaction.linear);
    assert!(
        (reaction.angular - r_com.cross(&w)).norm() < 1e-9 * mass * 9.81,
        "standing seat moment {:?} vs r_com × m g {:?}",
        reaction.angular,
        r_com.cross(&w)
    );
    // The legs hang: the right foot is below the pelvis by about a leg length, not in front of it.
    let foot = h.frame_pose(h.human_model().limb(Limb::RightLeg).tip_frame).unwrap().translation;
    let hip_c = h.frame_pose("r_hip").unwrap().translation;
    assert!(hip_c.z - foot.z > 0.7 && (foot.x - hip_c.x).abs() < 0.2, "right foot at {foot:?}, hip at {hip_c:?}");
}

#[test]
fn seat_motion_velocity_convention() {
    let (w, wdot, a, g) = (Vec3::new(0.3, -0.2, 0.5), Vec3::new(1.0, 2.0, -0.5), Vec3::new(2.0, -1.0, 4.0), Vec3::new(1.0, 0.5, -9.81));
    let s = SeatMotion::from_acceleration(w, wdot, a, g);
    assert_eq!(s.specific_force, a - g);
    assert_eq!(s.angular_velocity, w);
    assert_eq!(s.angular_acceleration, wdot);
    // At rest on earth, z up: the seat pushes up, f = −g = (0, 0, +9.81).
    let r = SeatMotion::at_rest(G);
    assert_eq!(r.specific_force, -G);
    assert!(r.specific_force.z > 0.0);
    assert_eq!(r.angular_velocity, Vec3::zeros());
    assert_eq!(r.angular_acceleration, Vec3::zeros());
    // Free fall: no specific force.
    assert_eq!(SeatMotion::from_acceleration(Vec3::zeros(), Vec3::zeros(), G, G).specific_force, Vec3::zeros());
    let b = s.base_motion();
    assert_eq!(b.world_from_base, SpatialTransform::identity());
    assert_eq!(b.velocity.angular, w);
    assert_eq!(b.velocity.linear, Vec3::zeros(), "the seat's linear velocity is no input");
    assert_eq!(b.acceleration.angular, wdot);
    assert_eq!(b.acceleration.linear, a - g);
    assert_eq!(b.specific_force(), a - g);
    // The same base motion from the classical acceleration (a second constructor).
    let c = BaseMotion::from_classical(SpatialTransform::identity(), w, Vec3::zeros(), wdot, a, g);
    assert!((c.acceleration.to_vec6() - b.acceleration.to_vec6()).amax() < 1e-15 && c.velocity == b.velocity);
}
