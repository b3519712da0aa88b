//! The platform world of `examples/rapier_platform` (its module doc describes it), shared with
//! `benches/rapier.rs` through `#[path = "../examples/rapier_platform/world.rs"] mod world;`:
//! * [`World`]: rapier's own [`PhysicsWorld`] with the ground, the platform on its suspension and
//!   the lever on its hinge, and the ground's bump as its kinematic target;
//! * [`Rig`]: that world with the built-in human seated on the platform at rest, the right hand on
//!   the lever's handle, and the targets of every limb.
// The example uses all of it; the bench only the world and the rig, not the example's read-outs
// (`World::{body, pose, lever_angle, deflection}`, the suspension's values, the seat pose).
#![allow(dead_code)]

use dhm::core::spatial::SpatialTransform;
use dhm::core::{Human, SeatMotion, StepInputs};
use dhm::coupling::Grip;
use dhm::rapier::RapierCoupling;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::{
    ColliderBuilder, ImpulseJointHandle, IntegrationParameters, MotorModel, PhysicsWorld, PrismaticJointBuilder, RevoluteJointBuilder, RigidBody,
    RigidBodyBuilder, RigidBodyHandle, Vector,
};
use std::error::Error;
use std::f64::consts::PI;

/// The world's step (s), set once in its integration parameters: the coupling and the loop read
/// it from there, and the human takes its sub-steps of at most 1 ms within it.
pub const DT: f64 = 1e-3;
/// The world's gravity, world frame (m/s²), set once in the world as its step is.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];
/// The bump: amplitude (m), duration (s), onset (s).
pub const BUMP_M: f64 = 0.05;
pub const BUMP_S: f64 = 0.2;
pub const BUMP_T0_S: f64 = 1.0;
/// Platform box edge lengths (m) and mass (kg).
pub const PLATFORM_SIZE_M: [f64; 3] = [1.2, 0.8, 0.1];
pub const PLATFORM_KG: f64 = 150.0;
/// Suspension natural frequency (Hz) and damping ratio, with the human's mass included.
pub const SUSPENSION_HZ: f64 = 1.5;
pub const SUSPENSION_ZETA: f64 = 0.3;
/// Gap between the ground's top and the platform's bottom with the spring unloaded (m).
pub const UNLOADED_GAP_M: f64 = 0.4;
/// Lever length (pivot to handle, m), mass (kg), capsule radius (m).
pub const LEVER_M: f64 = 0.4;
pub const LEVER_KG: f64 = 1.0;
pub const LEVER_RADIUS_M: f64 = 0.015;
/// The lever's return spring (N·m/rad) and damper (N·m·s/rad).
pub const LEVER_K: f64 = 50.0;
pub const LEVER_C: f64 = 1.0;
/// The lever's target angle (rad, + = top forward) and the time it is ramped in over (s).
pub const LEVER_PUSH_RAD: f64 = 10.0 * PI / 180.0;
pub const LEVER_RAMP_S: f64 = 0.5;
/// Where the pelvis sits on the platform, fore-aft (m, platform frame).
pub const PELVIS_X_M: f64 = -0.25;

/// The ground's rise at time `t` (m): the 1-cosine bump.
pub fn bump(t: f64) -> f64 {
    let s = (t - BUMP_T0_S) / BUMP_S;
    if (0.0..=1.0).contains(&s) {
        0.5 * BUMP_M * (1.0 - (2.0 * PI * s).cos())
    } else {
        0.0
    }
}

/// The lever's target angle at time `t` (rad): a smoothstep from 0 to [`LEVER_PUSH_RAD`].
pub fn lever_target(t: f64) -> f64 {
    let s = (t / LEVER_RAMP_S).clamp(0.0, 1.0);
    LEVER_PUSH_RAD * s * s * (3.0 - 2.0 * s)
}

/// The suspension's spring and damper for a sprung mass (N/m, N·s/m).
pub fn suspension(sprung_kg: f64) -> (f64, f64) {
    let w = 2.0 * PI * SUSPENSION_HZ;
    let k = sprung_kg * w * w;
    (k, 2.0 * SUSPENSION_ZETA * (k * sprung_kg).sqrt())
}

/// The rapier world ([`PhysicsWorld`]) and its three bodies with their joints.
pub struct World {
    /// rapier's world bundle: the sets, the pipeline, gravity and the integration parameters.
    pub physics: PhysicsWorld,
    pub ground: RigidBodyHandle,
    pub platform: RigidBodyHandle,
    pub lever: RigidBodyHandle,
    pub lever_joint: ImpulseJointHandle,
    /// The ground body's origin at rest (world, m).
    pub ground_z0: f64,
    /// The platform's centre with the spring unloaded (world, m).
    pub platform_z_unloaded: f64,
    /// Suspension spring (N/m) and damper (N·s/m).
    pub suspension: (f64, f64),
}

impl World {
    /// The world with the suspension sized for `suspension_kg` and the platform where it carries
    /// `carried_kg` at rest (the example: both the sprung mass), the lever's pivot at
    /// `pivot_in_platform`.
    pub fn new(suspension_kg: f64, carried_kg: f64, pivot_in_platform: Vector3<f64>) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector3::from(GRAVITY).into();
        // Joints solved accurately under load (one PGS sweep per substep leaves a bias).
        physics.integration_parameters = IntegrationParameters { dt: DT, num_internal_pgs_iterations: 4, ..Default::default() };
        let [lx, ly, lz] = PLATFORM_SIZE_M;
        // Ground: a slab whose top is at z = 0 at rest.
        let ground_z0 = -0.05;
        let (ground, _) =
            physics.insert(RigidBodyBuilder::kinematic_position_based().translation(Vector::new(0.0, 0.0, ground_z0)), ColliderBuilder::cuboid(1.0, 0.7, 0.05));
        // Platform on its suspension, placed at the static sag of the carried mass.
        let suspension = suspension(suspension_kg);
        let platform_z_unloaded = UNLOADED_GAP_M + 0.5 * lz;
        let sag = carried_kg * GRAVITY[2] / suspension.0;
        let (platform, _) = physics.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, platform_z_unloaded + sag)).can_sleep(false),
            ColliderBuilder::cuboid(0.5 * lx, 0.5 * ly, 0.5 * lz).mass(PLATFORM_KG),
        );
        let spring = PrismaticJointBuilder::new(Vector::Z)
            .local_anchor1(Vector::new(0.0, 0.0, platform_z_unloaded - ground_z0))
            .local_anchor2(Vector::ZERO)
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, suspension.0, suspension.1)
            .build();
        physics.insert_impulse_joint(ground, platform, spring);
        // Lever: body origin at the pivot, shaft along +z.
        let pivot = Vector3::new(0.0, 0.0, platform_z_unloaded + sag) + pivot_in_platform;
        let (lever, _) = physics.insert(
            RigidBodyBuilder::dynamic().translation(pivot.into()).can_sleep(false),
            ColliderBuilder::capsule_from_endpoints(Vector::ZERO, Vector::new(0.0, 0.0, LEVER_M), LEVER_RADIUS_M).mass(LEVER_KG),
        );
        let hinge = RevoluteJointBuilder::new(Vector::Y)
            .local_anchor1(pivot_in_platform.into())
            .local_anchor2(Vector::ZERO)
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, LEVER_K, LEVER_C)
            .build();
        let lever_joint = physics.insert_impulse_joint(platform, lever, hinge);
        World { physics, ground, platform, lever, lever_joint, ground_z0, platform_z_unloaded, suspension }
    }

    /// Moves the ground to its pose at `t_end` and steps the world to it (one rapier step of its
    /// `integration_parameters.dt`).
    pub fn step(&mut self, t_end: f64) {
        if let Some(g) = self.physics.bodies.get_mut(self.ground) {
            g.set_next_kinematic_translation(Vector::new(0.0, 0.0, self.ground_z0 + bump(t_end)));
        }
        self.physics.step();
    }

    /// Body `h`, or an error naming it (`what`) if it has left the world.
    pub fn body(&self, h: RigidBodyHandle, what: &str) -> Result<&RigidBody, String> {
        self.physics.bodies.get(h).ok_or_else(|| format!("rapier body '{what}' is missing"))
    }

    /// The pose of body `h` (world).
    pub fn pose(&self, h: RigidBodyHandle, what: &str) -> Result<Isometry3<f64>, String> {
        Ok((*self.body(h, what)?.position()).into())
    }

    /// The lever's angle about the pivot (rad, + = top forward) and its rate relative to the
    /// platform (rad/s).
    pub fn lever_angle(&self) -> Result<(f64, f64), String> {
        let (p, l) = (self.body(self.platform, "platform")?, self.body(self.lever, "lever")?);
        let joint = self.physics.impulse_joints.get(self.lever_joint).ok_or("the lever's joint is missing")?;
        let rev = joint.data.as_revolute().ok_or("the lever's joint is not revolute")?;
        Ok((rev.angle(p.rotation(), l.rotation()), l.angvel().y - p.angvel().y))
    }

    /// The suspension's displacement from its unloaded length (m, + = extended).
    pub fn deflection(&self) -> Result<f64, String> {
        let (g, p) = (self.body(self.ground, "ground")?, self.body(self.platform, "platform")?);
        Ok(p.translation().z - g.translation().z - (self.platform_z_unloaded - self.ground_z0))
    }
}

/// The coupled system at t = 0: the human in its seated rest posture on the platform (soles on
/// its top, pelvis upright), the right hand holding the lever's handle, the suspension sized for
/// the sprung mass (platform + human + lever) and the platform at its sag.
pub struct Rig {
    pub human: Human,
    pub world: World,
    pub coupling: RapierCoupling,
    /// The limbs' rest tip poses (seat frame): those of a first step at rest.
    pub rest_tips: Vec<SpatialTransform>,
    pub platform_from_seat: Isometry3<f64>,
    /// The right hand's grip frame at rest (seat frame).
    pub seat_from_grip: Isometry3<f64>,
    /// The lever's pivot, [`LEVER_M`] below the handle (platform frame, seat frame).
    pub pivot_in_platform: Vector3<f64>,
    pub pivot_in_seat: Vector3<f64>,
    /// Platform + human + lever (kg).
    pub sprung_kg: f64,
}

impl Rig {
    /// The rig at rest (t = 0).
    pub fn new() -> Result<Rig, Box<dyn Error>> {
        let gravity = Vector3::from(GRAVITY);
        let mut human = Human::builtin()?;
        // The rest tip poses: those of a first step at rest; then back to rest at t = 0.
        let at_rest = SeatMotion::at_rest(gravity);
        let rest_tips: Vec<SpatialTransform> = human.step(DT, &StepInputs::new(at_rest))?.limbs.iter().map(|l| l.tip_pose).collect();
        human.reset(&at_rest);
        // The seat: soles on the platform's top, pelvis upright.
        let lz = PLATFORM_SIZE_M[2];
        let sole_z = human.frame_pose("r_sole")?.translation.z.min(human.frame_pose("l_sole")?.translation.z);
        let platform_from_seat = Isometry3::translation(PELVIS_X_M, 0.0, 0.5 * lz - sole_z);
        // The lever's handle at the right hand's grip frame, its pivot LEVER_M below it.
        let seat_from_grip = human.frame_pose("r_grip")?.to_isometry();
        let grip_in_platform = (platform_from_seat * seat_from_grip).translation.vector;
        let pivot_in_platform = grip_in_platform - Vector3::new(0.0, 0.0, LEVER_M);
        let sprung_kg = PLATFORM_KG + human.model().total_mass() + LEVER_KG;
        let mut world = World::new(sprung_kg, sprung_kg, pivot_in_platform);
        let mut coupling = RapierCoupling::attach(&human, &mut world.physics, world.platform, platform_from_seat)?;
        // The handle frame on the lever (body origin at the pivot, axes as the platform's at rest).
        let lever_from_handle = Isometry3::from_parts(Translation3::new(0.0, 0.0, LEVER_M), seat_from_grip.rotation);
        coupling.grip(&human, &world.physics, "r_grip", world.lever, lever_from_handle, Grip::default())?;
        let pivot_in_seat = platform_from_seat.inverse_transform_point(&pivot_in_platform.into()).coords;
        Ok(Rig { human, world, coupling, rest_tips, platform_from_seat, seat_from_grip, pivot_in_platform, pivot_in_seat, sprung_kg })
    }

    /// The targets at time `t`: the right hand at the handle's rest pose turned about the pivot by
    /// [`lever_target`] (seat axes are the platform's), the other limbs at their rest tip poses.
    pub fn targets(&self, t: f64) -> Result<[Option<SpatialTransform>; 4], String> {
        let p = self.pivot_in_seat;
        let turn = Isometry3::from_parts(Translation3::from(p), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), lever_target(t)))
            * Isometry3::from_parts(Translation3::from(-p), UnitQuaternion::identity());
        let right = SpatialTransform::from_isometry(&(turn * self.seat_from_grip));
        let rest = |k: usize| self.rest_tips.get(k).copied().ok_or_else(|| format!("the human reports no tip pose for limb {k}"));
        Ok([Some(right), Some(rest(1)?), Some(rest(2)?), Some(rest(3)?)])
    }

    /// The world's step (s).
    pub fn dt(&self) -> f64 {
        self.world.physics.integration_parameters.dt
    }

    /// One coupled step from `t`: [`RapierCoupling::step`] with the targets at `t` (over the
    /// world's step, in its gravity), then the world's step. The human's outputs are
    /// [`Human::outputs`], the mean seat reaction and grip wrenches the coupling's.
    pub fn step(&mut self, t: f64) -> Result<(), Box<dyn Error>> {
        let targets = self.targets(t)?;
        self.coupling.step(&mut self.human, &mut self.world.physics, targets, &[])?;
        self.world.step(t + self.dt());
        Ok(())
    }
}
