//! The human on rapier bodies: Newton's third law on a free-floating body, a fixed
//! body reproduces the plain `Human::step` run, a lever held against its return spring, and bad
//! input rejected before anything is stepped.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm::cockpit::Grip;
use dhm::core::algo;
use dhm::core::math::{DVec, Vec3};
use dhm::core::spatial::{Motion, SpatialTransform};
use dhm::core::{BaseMotion, Human, HumanError, Integrator, SeatMotion, StepInputs};
use dhm::rapier::{RapierCoupling, RapierError};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

const DT: f64 = 1e-3;

/// rapier's own world bundle; ForceBased joints need 4 internal PGS iterations to hold a load
/// to 1e-5 (1.8 % off with the default 1).
fn world(gravity: Vector3<f64>) -> PhysicsWorld {
    let mut w = PhysicsWorld::new();
    w.gravity = gravity.into();
    w.integration_parameters.dt = DT;
    w.integration_parameters.num_internal_pgs_iterations = 4;
    w
}

/// The tip poses of the rest posture (seat frame), from a first step on a seat at rest.
fn rest_targets(h: &mut Human, g_seat: Vec3) -> [Option<SpatialTransform>; 4] {
    let out = h.step(DT, &StepInputs::new(SeatMotion::at_rest(g_seat))).unwrap();
    std::array::from_fn(|k| Some(out.limbs[k].tip_pose))
}

/// A world in gravity with the human seated 0.5 m above the origin of a fixed body (upright,
/// world z up), at rest in its rest posture; `rest` are its tips' rest poses (seat frame).
struct Seated {
    w: PhysicsWorld,
    ground: RigidBodyHandle,
    human: Human,
    rest: [Option<SpatialTransform>; 4],
    body_from_seat: Isometry3<f64>,
    c: RapierCoupling,
}

fn seated_on_fixed_ground() -> Seated {
    let mut w = world(Vector3::new(0.0, 0.0, -9.81));
    let ground = w.bodies.insert(RigidBodyBuilder::fixed());
    let mut human = Human::builtin().unwrap();
    let g = Vec3::new(0.0, 0.0, -9.81);
    human.reset(&SeatMotion::at_rest(g));
    let rest = rest_targets(&mut human, g);
    human.reset(&SeatMotion::at_rest(g));
    let body_from_seat = Isometry3::translation(0.0, 0.0, 0.5);
    let c = RapierCoupling::attach(&human, &mut w.bodies, &mut w.colliders, ground, body_from_seat, w.gravity.into()).unwrap();
    Seated { w, ground, human, rest, body_from_seat, c }
}

fn smooth(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

/// The human's linear momentum and angular momentum about the world origin, world axes, from
/// its joint state and the seat's pose and velocity: forward kinematics with the seat's motion
/// as the base (shares no code with the coupling).
fn human_momentum(h: &Human, world_from_seat: &Isometry3<f64>, v_seat: &Vector3<f64>, w_seat: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let model = h.model();
    let r_inv = world_from_seat.rotation.inverse();
    let base = BaseMotion {
        world_from_base: SpatialTransform::from_isometry(world_from_seat),
        velocity: Motion::new(r_inv * w_seat, r_inv * v_seat),
        acceleration: Motion::zero(),
    };
    let mut data = model.make_data();
    let (q, v): (DVec, DVec) = (h.q().into_owned(), h.v().into_owned());
    algo::forward_kinematics_vel(model, &mut data, &base, &q, &v).unwrap();
    let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
    for (i, b) in model.bodies().iter().enumerate() {
        let hw = data.world_from_body[i].act_force(&b.inertia.mul_motion(&data.v[i]));
        p += hw.linear;
        l += hw.angular;
    }
    (p, l)
}

/// Newton's third law: in zero gravity a free-floating dynamic body of 40 kg (half the human's
/// mass) carries the seated human, who swings the right arm 0.3 m forward and up and back in
/// 0.8 s. Nothing outside acts, so the linear momentum of body + human and the angular momentum
/// about the common centre of mass stay zero. Tolerance: the coupling exchanges momentum
/// exactly up to the one-step lag of the seat's acceleration, whose error telescopes (it does not
/// grow with time; module doc of dhm::rapier), and rapier's and RK4's integration errors over a
/// step; 1 % of the largest momentum the arm carries bounds both (measured: 0.1 % linear, 0.4 %
/// angular), while a reaction applied with the wrong sign or at the wrong point breaks the
/// balance by 100 %.
#[test]
fn momentum_of_body_and_human_is_conserved_in_zero_gravity() {
    let mut w = world(Vector3::zeros());
    let (m_b, half) = (40.0, Vector3::new(0.5, 0.3, 0.1));
    let pose = Isometry3::from_parts(Translation3::new(0.3, -0.2, 1.0), UnitQuaternion::from_euler_angles(0.1, -0.05, 0.3));
    let body = w.bodies.insert(RigidBodyBuilder::dynamic().pose(pose.into()).can_sleep(false));
    w.colliders.insert_with_parent(ColliderBuilder::cuboid(half.x, half.y, half.z).mass(m_b), body, &mut w.bodies);
    let i_b = Matrix3::from_diagonal(&Vector3::new(half.y * half.y + half.z * half.z, half.x * half.x + half.z * half.z, half.x * half.x + half.y * half.y))
        * (m_b / 3.0);
    // RK4: the default integrator's held rigid body leaves an O(dt/T) error in the reaction over
    // a step (2.5 % of the peak here; crates/dhm-core/tests/host_interface.rs).
    let mut human = Human::builder().integrator(Integrator::Rk4).build().unwrap();
    human.reset(&SeatMotion::at_rest(Vec3::zeros()));
    let rest = rest_targets(&mut human, Vec3::zeros());
    human.reset(&SeatMotion::at_rest(Vec3::zeros()));
    let body_from_seat = Isometry3::translation(0.1, 0.0, half.z);
    let mut c = RapierCoupling::attach(&human, &mut w.bodies, &mut w.colliders, body, body_from_seat, Vector3::zeros()).unwrap();
    let hand0 = rest[0].unwrap();
    let (mut worst_p, mut worst_l, mut peak_human_p, mut peak_human_l) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..1500 {
        let t = k as f64 * DT;
        let s = smooth(t / 0.4) - smooth((t - 0.4) / 0.4);
        let mut targets = rest;
        targets[0] = Some(SpatialTransform { translation: hand0.translation + Vector3::new(0.25, 0.0, 0.15) * s, ..hand0 });
        c.step(&mut human, &mut w.bodies, DT, targets, &[]).unwrap();
        w.step();
        if k == 0 {
            // The body carries the human as a rigid load (module doc): its mass is both.
            let m = w.bodies[body].mass();
            assert!((m - (m_b + 80.0)).abs() < 1e-9, "body mass with the rigid load: {m} kg");
        }
        let rb = &w.bodies[body];
        let world_from_body: Isometry3<f64> = (*rb.position()).into();
        let omega: Vector3<f64> = rb.angvel().into();
        let own_com = world_from_body.translation.vector;
        let v_own: Vector3<f64> = rb.velocity_at_point(own_com.into()).into();
        let r = world_from_body.rotation.to_rotation_matrix();
        let p_b = v_own * m_b;
        let l_b = r * i_b * r.transpose() * omega + own_com.cross(&p_b);
        let world_from_seat = world_from_body * body_from_seat;
        let v_seat: Vector3<f64> = rb.velocity_at_point(world_from_seat.translation.vector.into()).into();
        let (p_h, l_h) = human_momentum(&human, &world_from_seat, &v_seat, &omega);
        let (c_h, m_h) = human.center_of_mass();
        let c_tot = (own_com * m_b + world_from_seat.transform_point(&c_h.into()).coords * m_h) / (m_b + m_h);
        let p = p_b + p_h;
        let l = l_b + l_h - c_tot.cross(&p);
        worst_p = worst_p.max(p.norm());
        worst_l = worst_l.max(l.norm());
        peak_human_p = peak_human_p.max(p_h.norm());
        peak_human_l = peak_human_l.max((l_h - c_tot.cross(&p_h)).norm());
    }
    println!("linear momentum: worst {worst_p:.3e} N s of the human's peak {peak_human_p:.3} N s; angular: worst {worst_l:.3e} of {peak_human_l:.3} N m s");
    assert!(peak_human_p > 2.0, "the arm moves: peak human momentum {peak_human_p} N s");
    assert!(worst_p < 0.01 * peak_human_p, "linear momentum drifts to {worst_p:.3e} N s (human's peak {peak_human_p:.3})");
    assert!(worst_l < 0.01 * peak_human_l, "angular momentum about the common CoM drifts to {worst_l:.3e} N m s (human's peak {peak_human_l:.3})");
}

/// A fixed rapier body (tilted, so that gravity has three components in seat axes) is a seat at
/// rest: the coupled run and the plain `Human::step` run with `SeatMotion::at_rest` of the same
/// gravity give the same state bit for bit.
#[test]
fn a_fixed_body_reproduces_the_plain_human_run_bit_for_bit() {
    let mut w = world(Vector3::new(0.0, 0.0, -9.81));
    let pose = Isometry3::from_parts(Translation3::new(1.0, 2.0, 0.5), UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7));
    let ground = w.bodies.insert(RigidBodyBuilder::fixed().pose(pose.into()));
    let body_from_seat = Isometry3::translation(0.0, 0.0, 0.4);
    let mut a = Human::builtin().unwrap();
    let c0 = RapierCoupling::attach(&a, &mut w.bodies, &mut w.colliders, ground, body_from_seat, w.gravity.into()).unwrap();
    let g_seat = c0.gravity_in_seat(&w.bodies).unwrap();
    let mut c = c0;
    a.reset(&SeatMotion::at_rest(g_seat));
    let mut b = Human::builtin().unwrap();
    b.reset(&SeatMotion::at_rest(g_seat));
    let rest = rest_targets(&mut a, g_seat);
    rest_targets(&mut b, g_seat);
    let hand0 = rest[0].unwrap();
    for k in 0..400 {
        let mut targets = rest;
        targets[0] = Some(SpatialTransform { translation: hand0.translation + Vector3::new(0.1, 0.05, 0.0) * smooth(k as f64 / 300.0), ..hand0 });
        c.step(&mut a, &mut w.bodies, DT, targets, &[]).unwrap();
        w.step();
        b.step(DT, &StepInputs::new(SeatMotion::at_rest(g_seat)).with_targets(targets)).unwrap();
        let bits = |h: &Human| h.state().x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert!(bits(&a) == bits(&b), "the states differ at step {k}");
    }
    assert!(a.q().iter().zip(b.q().iter()).all(|(x, y)| x == y));
}

/// A lever on a revolute joint (axis y, upright, ForceBased return spring k) on a fixed base; the
/// seated human's right hand grips its top and is told to hold it tilted by 0.12 rad. At rest
/// the spring torque k θ (less the lever's weight, an inverted pendulum: m g l_c sin θ) is what
/// the grip wrench exerts about the pivot. Then the hand lets go (the grip's engagement to 0)
/// and the lever swings back as the free damped oscillator I θ̈ + c θ̇ + (k − m g l_c) θ = 0
/// predicts from the angle and rate at release (within 1 % of the release angle: the small-angle
/// linearisation of the weight's torque is 0.2 % at 0.12 rad; measured 0.3 %).
#[test]
fn the_hand_holds_a_lever_against_its_spring_and_lets_it_go() {
    let Seated { mut w, ground, mut human, rest, body_from_seat, mut c } = seated_on_fixed_ground();
    // The lever's top at the resting hand's grip frame; its pivot 0.35 m below.
    let (len, m, k, damping) = (0.35, 0.5, 8.0, 0.3);
    let world_from_hand = body_from_seat * rest[0].unwrap().to_isometry();
    let top = world_from_hand.translation.vector;
    let pivot = top - Vector3::new(0.0, 0.0, len);
    let lever = w.bodies.insert(RigidBodyBuilder::dynamic().translation((pivot + Vector3::new(0.0, 0.0, len / 2.0)).into()).can_sleep(false));
    w.colliders.insert_with_parent(ColliderBuilder::cuboid(0.01, 0.01, len / 2.0).mass(m), lever, &mut w.bodies);
    let joint = RevoluteJointBuilder::new(Vector::Y)
        .local_anchor1(pivot.into())
        .local_anchor2(Vector::new(0.0, 0.0, -len / 2.0))
        .motor_model(MotorModel::ForceBased)
        .motor_position(0.0, k, damping)
        .build();
    let jh = w.impulse_joints.insert(ground, lever, joint, true);
    let body_from_handle = Isometry3::from_parts(Translation3::new(0.0, 0.0, len / 2.0), world_from_hand.rotation);
    let link = c.grip(&human, &w.bodies, "r_grip", lever, body_from_handle, Grip::default()).unwrap();
    let angle = |w: &PhysicsWorld| w.impulse_joints.get(jh).unwrap().data.as_revolute().unwrap().angle(w.bodies[ground].rotation(), w.bodies[lever].rotation());
    // Target: the handle turned by θ* about the pivot (about +y: the top moves forward, +x).
    let theta_star = 0.12;
    let turn = Isometry3::from_parts(Translation3::from(pivot), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta_star))
        * Isometry3::translation(-pivot.x, -pivot.y, -pivot.z);
    let seat_from_target = body_from_seat.inverse() * turn * world_from_hand;
    let mut targets = rest;
    targets[0] = Some(SpatialTransform::from_isometry(&seat_from_target));
    for _ in 0..4000 {
        c.step(&mut human, &mut w.bodies, DT, targets, &[]).unwrap();
        w.step();
    }
    let theta = angle(&w);
    // The grip wrench on the lever, about the pivot, world y (the seat's axes are the world's).
    let gw = c.coupling.grip_wrenches()[link];
    let p_handle = (Isometry3::from(*w.bodies[lever].position()) * body_from_handle).translation.vector;
    let tau_grip = (gw.torque_on_stick + (p_handle - pivot).cross(&gw.force_on_stick)).y;
    let l_c = len / 2.0;
    let tau_spring = k * theta - m * 9.81 * l_c * theta.sin();
    println!("lever held at {theta:.4} rad (target {theta_star}); grip torque {tau_grip:.4} N m, spring less weight {tau_spring:.4} N m");
    assert!(theta > 0.5 * theta_star && theta < 1.2 * theta_star, "the hand tilts the lever: {theta} rad");
    assert!((tau_grip - tau_spring).abs() < 0.02 * tau_spring.abs(), "grip torque {tau_grip} vs spring torque {tau_spring}");
    // Let go: the free lever against the analytic damped oscillator.
    c.coupling.links[link].engagement = 0.0;
    let i_pivot = m * (0.02 * 0.02 + len * len) / 12.0 + m * l_c * l_c;
    let k_eff = k - m * 9.81 * l_c;
    let (wn, zeta) = ((k_eff / i_pivot).sqrt(), damping / (2.0 * (k_eff * i_pivot).sqrt()));
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let th0 = angle(&w);
    let rate0 = w.bodies[lever].angvel().y;
    let predicted = |t: f64| (-zeta * wn * t).exp() * (th0 * (wd * t).cos() + (rate0 + zeta * wn * th0) / wd * (wd * t).sin());
    let mut worst = 0.0_f64;
    for n in 1..=1000 {
        c.step(&mut human, &mut w.bodies, DT, targets, &[]).unwrap();
        w.step();
        worst = worst.max((angle(&w) - predicted(n as f64 * DT)).abs());
    }
    println!("released lever: worst deviation from the damped oscillator {worst:.2e} rad over 1 s (θ0 = {th0:.4})");
    assert!(worst < 0.01 * th0.abs(), "the released lever follows the oscillator within 1 % of θ0: worst {worst}");
}

/// Bad input gets a typed error naming what is wrong, and neither the human nor the rapier world
/// is changed.
#[test]
fn bad_handles_poses_and_frames_are_rejected_before_stepping() {
    let mut w = world(Vector3::new(0.0, 0.0, -9.81));
    let platform = w.bodies.insert(RigidBodyBuilder::dynamic().can_sleep(false));
    w.colliders.insert_with_parent(ColliderBuilder::cuboid(0.5, 0.5, 0.05).mass(100.0), platform, &mut w.bodies);
    let handle = w.bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.4, -0.1, 0.6)));
    w.colliders.insert_with_parent(ColliderBuilder::ball(0.02).mass(0.2), handle, &mut w.bodies);
    let mut human = Human::builtin().unwrap();
    let seat = Isometry3::translation(0.0, 0.0, 0.05);
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    let e = RapierCoupling::attach(&human, &mut w.bodies, &mut w.colliders, platform, nan, w.gravity.into()).err().unwrap();
    assert!(matches!(e, RapierError::NonFinite { .. }) && e.to_string().contains("seat pose"), "{e}");
    // The entry: translation x, the first of the pose's seven numbers.
    assert!(matches!(&e, RapierError::NonFinite(n) if n.index == 0), "{e}");
    let e = RapierCoupling::attach(&human, &mut w.bodies, &mut w.colliders, platform, seat, Vector3::new(0.0, f64::NAN, -9.81)).err().unwrap();
    assert!(matches!(&e, RapierError::NonFinite(n) if n.quantity == "gravity" && n.index == 1), "{e}");
    let mut c = RapierCoupling::attach(&human, &mut w.bodies, &mut w.colliders, platform, seat, w.gravity.into()).unwrap();
    let e = c.grip(&human, &w.bodies, "r_gripp", handle, Isometry3::identity(), Grip::default()).err().unwrap();
    assert!(matches!(e, RapierError::Human(HumanError::Model(_))) && e.to_string().contains("r_gripp"), "{e}");
    let e = c.grip(&human, &w.bodies, "r_grip", handle, nan, Grip::default()).err().unwrap();
    assert!(matches!(e, RapierError::NonFinite { .. }) && e.to_string().contains("grip point"), "{e}");
    c.grip(&human, &w.bodies, "r_grip", handle, Isometry3::identity(), Grip::default()).unwrap();
    for _ in 0..5 {
        c.step(&mut human, &mut w.bodies, DT, [None; 4], &[]).unwrap();
        w.step();
    }
    // The handle's body leaves the world: the next step names it and changes nothing.
    let state = human.state().clone();
    let force = w.bodies[platform].user_force();
    w.remove_body(handle);
    let e = c.step(&mut human, &mut w.bodies, DT, [None; 4], &[]).err().unwrap();
    assert!(matches!(e, RapierError::MissingBody { .. }) && e.to_string().contains("handle 0"), "{e}");
    assert!(*human.state() == state, "the human was stepped");
    assert!(w.bodies[platform].user_force() == force, "the seat body was pushed");
    // A step that the human rejects (a non-finite target) leaves the world alone too.
    let mut c = RapierCoupling::attach(&human, &mut w.bodies, &mut w.colliders, platform, seat, w.gravity.into()).unwrap();
    for dt in [0.0, -DT, f64::NAN] {
        let e = c.step(&mut human, &mut w.bodies, dt, [None; 4], &[]).err().unwrap();
        assert!(matches!(&e, RapierError::InvalidInput(i) if i.argument == "dt") && e.to_string().starts_with("dt: "), "{e}");
    }
    assert!(*human.state() == state && w.bodies[platform].user_force() == force);
    let bad = SpatialTransform::from_translation(Vec3::new(f64::NAN, 0.0, 0.0));
    let e = c.step(&mut human, &mut w.bodies, DT, [Some(bad), None, None, None], &[]).err().unwrap();
    assert!(matches!(e, RapierError::Human(HumanError::NonFinite { .. })), "{e}");
    assert!(*human.state() == state && w.bodies[platform].user_force() == force);
    // The seat's body gone.
    w.remove_body(platform);
    let e = c.step(&mut human, &mut w.bodies, DT, [None; 4], &[]).err().unwrap();
    assert!(matches!(e, RapierError::MissingBody { .. }) && e.to_string().contains("seat"), "{e}");
    assert!(*human.state() == state);
}

/// The person's segment colliders (kinematic capsules that follow the skeleton) are seen by the
/// world: a ball dropped onto the right thigh comes to rest on it instead of falling through
/// (the seat body has no collider of its own).
#[test]
fn a_ball_dropped_on_the_lap_rests_on_the_thigh() {
    let Seated { mut w, mut human, rest, body_from_seat, mut c, .. } = seated_on_fixed_ground();
    c.add_segment_colliders(&human, &mut w.bodies, &mut w.colliders, 0.06).unwrap();
    let thigh = human.model().body_id("r_thigh").unwrap();
    let x = body_from_seat * human.kinematics().world_from_body[thigh.0].to_isometry();
    let mid = x.transform_point(&(human.model().body(thigh).inertia.com).into()).coords;
    let ball = w.bodies.insert(RigidBodyBuilder::dynamic().translation((mid + Vector3::new(0.0, 0.0, 0.3)).into()));
    w.colliders.insert_with_parent(ColliderBuilder::ball(0.04).mass(0.5), ball, &mut w.bodies);
    for _ in 0..1500 {
        c.step(&mut human, &mut w.bodies, DT, rest, &[]).unwrap();
        w.step();
    }
    let z = w.bodies[ball].translation().z;
    println!("ball at z = {z:.3} m, thigh axis at {:.3} m", mid.z);
    assert!(z > mid.z + 0.05 && z < mid.z + 0.15, "the ball rests on the thigh (z = {z}, thigh at {})", mid.z);
    assert!(w.bodies[ball].linvel().length() < 0.05, "at rest");
}
