//! A rapier rigid body as the human's [`Host`] (feature `rapier`, rapier3d-f64 0.36).
//!
//! [`RapierCoupling::attach`] fixes the human's pelvis (its base, the seat frame) to any body of
//! a rapier [`PhysicsWorld`] — dynamic, kinematic or fixed — at a seat pose;
//! [`RapierCoupling::grip`] holds a hand or foot to a point of another body with the grip
//! spring-damper ([`Grip`]: a lever on a revolute joint, a steering wheel, a handle on a moving
//! platform). Each step, *before* the host steps its world: [`RapierCoupling::step`] reads the
//! world's step (`integration_parameters.dt`) and gravity, steps the human over it and applies
//! the seat reaction and the grip wrenches to the bodies. Any world works as it is, rapier's
//! defaults included (`PhysicsWorld::default()`: 1/60 s, gravity along −y): the seat frame is
//! z up, so a y-up world seats the human with a `body_from_seat` that turns z onto y.
//!
//! # Sub-steps
//! The human's controllers and the grip spring need steps of about a millisecond
//! ([`HUMAN_STEP_S`], [`RapierCoupling::set_human_step`]). A longer host step is split into
//! `n = ⌈dt / human step⌉` equal sub-steps of the human. Over them every body involved (the
//! seat's and the handles') moves as predicted from its state at the start of the host step and
//! its accelerations over the last one (below): centre of mass `c + v s + a s²/2`, rotation
//! `exp(ω s + ω̇ s²/2)`, velocities `v + a s`, `ω + ω̇ s`. A handle on the seat's own body
//! therefore keeps its pose relative to the seat exactly. The wrenches the human exerts in the
//! sub-steps (mapped to the world at the predicted poses) are averaged, and the average is what
//! the bodies get over the host step: the impulse the body receives is the one the human gives up
//! however many sub-steps there are. With `n = 1` (a world at the human's step) the prediction is
//! not used.
//!
//! # The seat's motion
//! ω is the body's angular velocity (at the sub-step, as predicted). ω̇ and the seat origin's
//! acceleration are the finite differences of ω and of the origin's velocity over the **last**
//! rapier step (what the world did with last step's forces): `a ≈ (v_n − v_{n−1})/dt`. That is
//! the mean acceleration over `[t − dt, t]`, applied over `[t, t + dt]`: a lag of one host step,
//! so a seat acceleration that changes at a rate ȧ is off by about `ȧ dt` (for a 2 Hz suspension
//! oscillating at 1 m/s², 1 % of the amplitude at dt = 1 ms, 16 % at 1/60 s). The first step
//! after attaching assumes no acceleration. The lag of the linear acceleration telescopes (its
//! momentum error does not add up); that of the angular acceleration, while the limbs move
//! relative to the seat, leaves an error in the momentum exchanged that grows with the step:
//! in tests/rapier.rs (a 40 kg free-floating body, the arm swung) 0.1 % (linear) and 0.4 %
//! (angular) of the arm's momentum at 1 ms, 1.7 % and 6.3 % at 1/60 s with the human's RK4
//! (Heun's method with the body held: 2.5 % and 4.1 % at 1 ms, 2.4 % and 6.4 % at 1/60 s).
//!
//! # The seat reaction and the human's added mass
//! A lagged acceleration fed back through the reaction alone is unstable when the human is
//! heavier than the body (the body answers last step's reaction, `a_n ≈ −(m_h/m_b) a_{n−1}`).
//! So the body carries the human as a rigid load: a mass-only collider (sensor, no contacts)
//! with the human's mass, centre of mass and inertia in the posture at attachment, which rapier
//! integrates with gravity and its gyroscopic term. The coupling applies the rest: the seat
//! reaction plus the wrench that rigid load needs at the seat's motion the human was given,
//! `I_c a₀ + v₀ ×* I_c v₀` (`a₀ = [ω̇; a − g]`, `v₀ = [ω; 0]`, seat axes, about the seat
//! origin). What remains explicit is only the human's motion relative to that rigid posture,
//! so the scheme is stable for any mass ratio, and the body gets what the human gives up
//! (tests/rapier.rs, Newton's third law, to the bounds of the seat's lag above).
//!
//! # Grips
//! A [`RapierHandle`] is a frame on a rapier body (`body_from_handle`). Its pose and velocity
//! relative to the seat, seat axes, are what the grip spring holds the hand to; the grip wrench
//! on the handle is applied to that body at the handle's origin. rapier integrates the handle's
//! body explicitly over its own step, so a light handle needs a short world step: with the hand
//! held still, the grip's spring-damper on a handle of effective mass `m` is stable under
//! rapier's semi-implicit Euler while `2 c_t dt/m + k_t dt²/m < 4` (the default grip on a 1 kg,
//! 0.4 m lever, `m` = 1/3 kg at its top: dt < 3.7 ms; a seat alone has no such bound).
//!
//! Forces are applied with `add_force`/`add_torque` as the *change* from what this coupling
//! applied last step, so a host's own persistent forces on the same bodies are kept.
//!
//! # Colliders of the person
//! [`RapierCoupling::add_segment_colliders`] gives each massive segment a capsule on a
//! kinematic body that follows the skeleton, so the world's bodies meet the person. Nothing acts
//! back on the human through them: contact forces on kinematic bodies are not measured by
//! rapier, and the human's only inputs from the world are the seat and the grips.

pub use rapier3d_f64;

use crate::coupling::{Coupling, FrameMotion, Grip, GripLink, GripWrench, Host};
use dhm_core::error::{check_dt, check_finite, first_non_finite, InvalidInput, NonFiniteError};
use dhm_core::spatial::{Force, Inertia, Motion, SpatialTransform};
use dhm_core::{ExternalWrench, FrameKey, Human, HumanError, HumanOutputs, SeatMotion};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ColliderBuilder, ColliderHandle, InteractionGroups, MassProperties, PhysicsWorld, RigidBody, RigidBodyBuilder, RigidBodyHandle,
    RigidBodySet,
};

/// The human's default longest step (s): a host step longer than this is split into sub-steps.
pub const HUMAN_STEP_S: f64 = 1e-3;

/// Errors of the rapier coupling. Nothing is stepped when one is returned.
#[derive(Debug, thiserror::Error)]
pub enum RapierError {
    /// A body handle is not (or no longer) in the rapier set.
    #[error("rapier body {what} ({handle:?}) is not in the rigid-body set")]
    MissingBody {
        /// Which body (`seat`, `handle 0`, …).
        what: String,
        /// Its handle.
        handle: RigidBodyHandle,
    },
    /// A pose, point or the world's gravity is not finite (a pose's entries: translation, then
    /// the rotation quaternion [x, y, z, w]).
    #[error(transparent)]
    NonFinite(#[from] NonFiniteError),
    /// A setting of the world or of the coupling that cannot be used (the world's
    /// `integration_parameters.dt`, the human's step).
    #[error(transparent)]
    InvalidInput(#[from] InvalidInput),
    /// A handle index out of range.
    #[error("handle {index}: the coupling has {len} handle(s)")]
    Handle {
        /// The index.
        index: usize,
        /// Number of handles.
        len: usize,
    },
    /// The human rejected an input or failed.
    #[error("human: {0}")]
    Human(#[from] HumanError),
}

/// A frame on a rapier body that a hand or foot holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RapierHandle {
    /// The body.
    pub body: RigidBodyHandle,
    /// The handle frame in the body's local frame.
    pub body_from_handle: Isometry3<f64>,
}

fn finite_iso(what: &str, x: &Isometry3<f64>) -> Result<(), RapierError> {
    match first_non_finite(x.translation.vector.iter().chain(x.rotation.coords.iter())) {
        Some(i) => Err(NonFiniteError::new(what.to_string(), i).into()),
        None => Ok(()),
    }
}

/// The body of `h`, or an error naming it (`what`, built only when it is missing).
fn body(bodies: &RigidBodySet, h: RigidBodyHandle, what: impl FnOnce() -> String) -> Result<&RigidBody, RapierError> {
    bodies.get(h).ok_or_else(|| RapierError::MissingBody { what: what(), handle: h })
}

fn world_from_body(rb: &RigidBody) -> Isometry3<f64> {
    (*rb.position()).into()
}

/// The velocity of the point of `rb` at `p_world` (rapier's `velocity_at_point`), world frame.
fn velocity_at(rb: &RigidBody, p_world: &Vector3<f64>) -> Vector3<f64> {
    rb.velocity_at_point((*p_world).into()).into()
}

/// A body's velocities at the start of a step: centre-of-mass velocity and angular velocity,
/// world frame.
type BodyVelocity = (Vector3<f64>, Vector3<f64>);

/// A body's motion over a host step (module doc, "Sub-steps"): its state at the start and its
/// accelerations over the last step, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Predicted {
    world_from_body: Isometry3<f64>,
    com: Vector3<f64>,
    v: Vector3<f64>,
    w: Vector3<f64>,
    a: Vector3<f64>,
    w_dot: Vector3<f64>,
}

/// A body's pose, centre of mass, centre-of-mass velocity and angular velocity at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BodyAt {
    world_from_body: Isometry3<f64>,
    com: Vector3<f64>,
    v: Vector3<f64>,
    w: Vector3<f64>,
}

impl BodyAt {
    /// The velocity of the body's point at `p` (world).
    fn velocity_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(&(p - self.com))
    }
}

impl Predicted {
    /// From `rb` now and its velocities `last` one step of `last_dt` earlier (none: at rest).
    fn new(rb: &RigidBody, last: Option<(BodyVelocity, f64)>) -> Self {
        let (v, w): BodyVelocity = (rb.linvel().into(), rb.angvel().into());
        let (a, w_dot) = match last {
            Some(((v0, w0), dt)) => ((v - v0) / dt, (w - w0) / dt),
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        Self { world_from_body: world_from_body(rb), com: rb.center_of_mass().into(), v, w, a, w_dot }
    }

    /// The body `s` seconds into the step (exactly its state now at `s = 0`).
    fn at(&self, s: f64) -> BodyAt {
        if s == 0.0 {
            return BodyAt { world_from_body: self.world_from_body, com: self.com, v: self.v, w: self.w };
        }
        let turn = UnitQuaternion::from_scaled_axis(self.w * s + self.w_dot * (0.5 * s * s));
        let com = self.com + self.v * s + self.a * (0.5 * s * s);
        let origin = com + turn * (self.world_from_body.translation.vector - self.com);
        BodyAt {
            world_from_body: Isometry3::from_parts(Translation3::from(origin), turn * self.world_from_body.rotation),
            com,
            v: self.v + self.a * s,
            w: self.w + self.w_dot * s,
        }
    }
}

/// A body's entry in the step's bookkeeping: its prediction and the wrench this step adds to it
/// (sums over the sub-steps: force, and torque about its centre of mass at the start; world).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pushed {
    body: RigidBodyHandle,
    motion: Predicted,
    force: Vector3<f64>,
    torque: Vector3<f64>,
}

/// The rapier side of the coupling: the seat body, the handles, the rigid load, the bodies'
/// last velocities and what was applied.
#[derive(Debug, Clone)]
struct RapierSide {
    seat_body: RigidBodyHandle,
    body_from_seat: Isometry3<f64>,
    handles: Vec<RapierHandle>,
    /// The human as a rigid load on the seat body: composite inertia in the seat frame.
    rigid_load: Inertia,
    /// The seat origin's velocity (world) at the start of the last step, and that step's length.
    last_seat_velocity: Option<(Vector3<f64>, f64)>,
    /// Each body's velocities at the start of the last step (its length: `last_seat_velocity`).
    last_velocities: Vec<(RigidBodyHandle, BodyVelocity)>,
    /// The seat's motion the human was given in the last (sub-)step.
    last_seat: Option<SeatMotion>,
    /// What this coupling added to each body last step: (body, force, torque about its centre
    /// of mass), world frame.
    applied: Vec<(RigidBodyHandle, Vector3<f64>, Vector3<f64>)>,
    /// This step's bodies (the seat's first), reused step to step.
    pushed: Vec<Pushed>,
}

impl RapierSide {
    fn world_from_seat(&self, bodies: &RigidBodySet) -> Result<Isometry3<f64>, RapierError> {
        Ok(world_from_body(body(bodies, self.seat_body, || "seat".into())?) * self.body_from_seat)
    }

    /// Handle `index`, or an error naming the count.
    fn handle(&self, index: usize) -> Result<&RapierHandle, RapierError> {
        self.handles.get(index).ok_or(RapierError::Handle { index, len: self.handles.len() })
    }

    /// Handle `index`'s pose and velocity relative to the seat, seat axes, with the seat's and
    /// the handle's bodies as given.
    fn relative_motion(&self, seat: &BodyAt, handle: &BodyAt, index: usize) -> Result<FrameMotion, RapierError> {
        let h = self.handle(index)?;
        let world_from_seat = seat.world_from_body * self.body_from_seat;
        let world_from_handle = handle.world_from_body * h.body_from_handle;
        let (p, ps) = (world_from_handle.translation.vector, world_from_seat.translation.vector);
        let v_rel = handle.velocity_at(&p) - (seat.velocity_at(&ps) + seat.w.cross(&(p - ps)));
        let seat_from_world = world_from_seat.rotation.inverse();
        Ok(FrameMotion {
            pose: world_from_seat.inverse() * world_from_handle,
            linear_velocity: seat_from_world * v_rel,
            angular_velocity: seat_from_world * (handle.w - seat.w),
        })
    }

    /// Checks that every body is there and every pose finite, before anything is stepped.
    fn check(&self, bodies: &RigidBodySet) -> Result<(), RapierError> {
        let seat = self.world_from_seat(bodies)?;
        finite_iso("seat pose in the world", &seat)?;
        for (k, h) in self.handles.iter().enumerate() {
            let x = world_from_body(body(bodies, h.body, || format!("handle {k}"))?) * h.body_from_handle;
            finite_iso(&format!("handle {k} pose in the world"), &x)?;
        }
        Ok(())
    }

    /// This step's bookkeeping: the seat's body and every handle's body once, each with its
    /// prediction from its last velocities.
    fn begin(&mut self, bodies: &RigidBodySet) -> Result<(), RapierError> {
        self.pushed.clear();
        let last_dt = self.last_seat_velocity.map(|(_, dt)| dt);
        let targets = std::iter::once((self.seat_body, usize::MAX)).chain(self.handles.iter().enumerate().map(|(k, h)| (h.body, k)));
        for (b, k) in targets {
            if self.pushed.iter().any(|p| p.body == b) {
                continue;
            }
            let rb = body(bodies, b, || if k == usize::MAX { "seat".into() } else { format!("handle {k}") })?;
            let last = self.last_velocities.iter().find(|e| e.0 == b).map(|e| e.1).zip(last_dt);
            self.pushed.push(Pushed { body: b, motion: Predicted::new(rb, last), force: Vector3::zeros(), torque: Vector3::zeros() });
        }
        Ok(())
    }

    /// Body `b`'s entry of this step.
    fn pushed(&mut self, b: RigidBodyHandle) -> Option<&mut Pushed> {
        self.pushed.iter_mut().find(|p| p.body == b)
    }
}

/// The human's pelvis on a rapier body and its hands or feet on others: the [`Coupling`] with
/// a rapier world as the host (module doc). `Clone` snapshots it with the world.
#[derive(Debug, Clone)]
pub struct RapierCoupling {
    /// The grip links (limb, grasp, spring-damper, engagement), handle k = link k.
    pub coupling: Coupling,
    side: RapierSide,
    load_collider: ColliderHandle,
    segments: Vec<(usize, RigidBodyHandle)>,
    human_step: f64,
    substeps: usize,
    seat_reaction: Force,
    mean_grips: Vec<GripWrench>,
}

/// The rapier world as the coupling's host during one sub-step `s` seconds into the host step.
struct RapierHost<'a> {
    side: &'a mut RapierSide,
    /// Gravity, world frame (m/s²).
    gravity: Vector3<f64>,
    /// The seat origin's acceleration over the last host step (world, m/s²).
    seat_acceleration: Vector3<f64>,
    s: f64,
    seat: SeatMotion,
}

impl RapierHost<'_> {
    /// The seat's body `s` into the step.
    fn seat_body(&self) -> Result<BodyAt, RapierError> {
        let b = self.side.seat_body;
        self.side.pushed.iter().find(|p| p.body == b).map(|p| p.motion.at(self.s)).ok_or(RapierError::MissingBody { what: "seat".into(), handle: b })
    }

    /// Body `b` `s` into the step.
    fn body_at(&self, b: RigidBodyHandle, index: usize) -> Result<BodyAt, RapierError> {
        self.side
            .pushed
            .iter()
            .find(|p| p.body == b)
            .map(|p| p.motion.at(self.s))
            .ok_or(RapierError::MissingBody { what: format!("handle {index}"), handle: b })
    }

    /// The seat's motion `s` into the step (module doc).
    fn seat_motion_now(&self) -> Result<SeatMotion, RapierError> {
        let seat = self.seat_body()?;
        let seat_from_world = (seat.world_from_body * self.side.body_from_seat).rotation.inverse();
        let w_dot = self.side.pushed.first().map_or(Vector3::zeros(), |p| p.motion.w_dot);
        Ok(SeatMotion {
            angular_velocity: seat_from_world * seat.w,
            angular_acceleration: seat_from_world * w_dot,
            specific_force: seat_from_world * (self.seat_acceleration - self.gravity),
        })
    }
}

impl Host for RapierHost<'_> {
    type Error = RapierError;

    fn seat_motion(&self) -> Result<SeatMotion, RapierError> {
        Ok(self.seat)
    }

    fn handle_motion(&self, handle: usize) -> Result<FrameMotion, RapierError> {
        let h = self.side.handle(handle)?;
        self.side.relative_motion(&self.seat_body()?, &self.body_at(h.body, handle)?, handle)
    }

    /// Adds this sub-step's wrenches to the step's sums (applied to the bodies after the last).
    fn apply(&mut self, links: &[GripLink], grips: &[GripWrench], seat_reaction: &Force) -> Result<(), RapierError> {
        let seat = self.seat_body()?;
        let world_from_seat = seat.world_from_body * self.side.body_from_seat;
        let r = world_from_seat.rotation;
        // The seat: the reaction plus the rigid load's own wrench at the motion the human saw.
        let v0 = Motion::new(self.seat.angular_velocity, Vector3::zeros());
        let a0 = Motion::new(self.seat.angular_acceleration, self.seat.specific_force);
        let i = &self.side.rigid_load;
        let w = *seat_reaction + i.mul_motion(&a0) + v0.cross_force(&i.mul_motion(&v0));
        let seat_body = self.side.seat_body;
        let add = |e: &mut Pushed, p: Vector3<f64>, f: Vector3<f64>, t: Vector3<f64>| {
            e.force += f;
            e.torque += t + (p - e.motion.com).cross(&f);
        };
        let e = self.side.pushed(seat_body).ok_or(RapierError::MissingBody { what: "seat".into(), handle: seat_body })?;
        add(e, world_from_seat.translation.vector, r * w.linear, r * w.angular);
        for (l, g) in links.iter().zip(grips) {
            let h = *self.side.handle(l.handle)?;
            let at = self.body_at(h.body, l.handle)?;
            let p = (at.world_from_body * h.body_from_handle).translation.vector;
            let e = self.side.pushed(h.body).ok_or(RapierError::MissingBody { what: format!("handle {}", l.handle), handle: h.body })?;
            add(e, p, r * g.force_on_handle, r * g.torque_on_handle);
        }
        Ok(())
    }
}

/// The world's step and gravity, checked.
fn world_step(world: &PhysicsWorld) -> Result<(f64, Vector3<f64>), RapierError> {
    let dt = world.integration_parameters.dt;
    check_dt("the world's integration_parameters.dt", dt)?;
    let gravity: Vector3<f64> = world.gravity.into();
    check_finite("the world's gravity", gravity.iter())?;
    Ok((dt, gravity))
}

impl RapierCoupling {
    /// Fixes the human's base (its seat frame) to `seat_body` of `world` at `body_from_seat`.
    /// Adds to the body a mass-only collider that carries the human's inertia in its current
    /// posture (module doc). The world's step and gravity are read at every [`Self::step`].
    pub fn attach(human: &Human, world: &mut PhysicsWorld, seat_body: RigidBodyHandle, body_from_seat: Isometry3<f64>) -> Result<Self, RapierError> {
        finite_iso("seat pose body_from_seat", &body_from_seat)?;
        body(&world.bodies, seat_body, || "seat".into())?;
        // The composite inertia of the body in its current posture, seat frame.
        let mut rigid_load = Inertia::zero();
        for (b, x) in human.model().bodies().iter().zip(&human.kinematics().world_from_body) {
            rigid_load = rigid_load + b.inertia.transformed(x);
        }
        let point_mass = Inertia::new(rigid_load.mass, rigid_load.com, Matrix3::zeros());
        let about_com = rigid_load.inertia_about_origin() - point_mass.inertia_about_origin();
        let mprops = MassProperties::with_inertia_matrix(rigid_load.com.into(), rigid_load.mass, about_com.into());
        let carrier = ColliderBuilder::ball(1e-3)
            .sensor(true)
            .collision_groups(InteractionGroups::none())
            .active_collision_types(ActiveCollisionTypes::empty())
            .position(body_from_seat.into())
            .mass_properties(mprops)
            .build();
        let load_collider = world.colliders.insert_with_parent(carrier, seat_body, &mut world.bodies);
        let side = RapierSide {
            seat_body,
            body_from_seat,
            handles: Vec::new(),
            rigid_load,
            last_seat_velocity: None,
            last_velocities: Vec::new(),
            last_seat: None,
            applied: Vec::new(),
            pushed: Vec::new(),
        };
        Ok(Self {
            coupling: Coupling::default(),
            side,
            load_collider,
            segments: Vec::new(),
            human_step: HUMAN_STEP_S,
            substeps: 0,
            seat_reaction: Force::zero(),
            mean_grips: Vec::new(),
        })
    }

    /// Sets the human's longest step (s; default [`HUMAN_STEP_S`]): a world step longer than it
    /// is split into equal sub-steps no longer than it (module doc).
    pub fn set_human_step(&mut self, dt: f64) -> Result<(), RapierError> {
        check_dt("the human's step", dt)?;
        self.human_step = dt;
        Ok(())
    }
    /// The human's longest step (s).
    pub fn human_step(&self) -> f64 {
        self.human_step
    }
    /// The number of human steps in a world step of `dt` (s): `⌈dt / human step⌉`, at least 1.
    pub fn substeps_for(&self, dt: f64) -> usize {
        // A world step equal to the human's up to rounding is one step.
        ((dt / self.human_step) * (1.0 - 1e-12)).ceil().max(1.0) as usize
    }
    /// The number of human steps in the last world step (0 before the first).
    pub fn substeps(&self) -> usize {
        self.substeps
    }
    /// The body the seat is fixed to.
    pub fn seat_body(&self) -> RigidBodyHandle {
        self.side.seat_body
    }
    /// The seat frame (the human's base) in the seat body's local frame.
    pub fn body_from_seat(&self) -> Isometry3<f64> {
        self.side.body_from_seat
    }
    /// The frames the limbs hold, by handle index (= link index).
    pub fn handles(&self) -> &[RapierHandle] {
        &self.side.handles
    }
    /// The mass-only collider that carries the human's inertia on the seat body.
    pub fn load_collider(&self) -> ColliderHandle {
        self.load_collider
    }
    /// The human's composite inertia in the posture at attachment, seat frame: the rigid load
    /// the seat body carries.
    pub fn rigid_load(&self) -> &Inertia {
        &self.side.rigid_load
    }
    /// `world_from_seat` now.
    pub fn world_from_seat(&self, world: &PhysicsWorld) -> Result<Isometry3<f64>, RapierError> {
        self.side.world_from_seat(&world.bodies)
    }
    /// The world's gravity in seat axes now [m/s²] (a seat at rest: `SeatMotion::at_rest` of it).
    pub fn gravity_in_seat(&self, world: &PhysicsWorld) -> Result<Vector3<f64>, RapierError> {
        let (_, gravity) = world_step(world)?;
        Ok(self.side.world_from_seat(&world.bodies)?.rotation.inverse() * gravity)
    }
    /// The seat's motion the human was given in the last sub-step (`None` before the first step).
    pub fn last_seat_motion(&self) -> Option<SeatMotion> {
        self.side.last_seat
    }
    /// The seat reaction of the last world step: the mean over its sub-steps of the wrench the
    /// body exerts on its seat (seat axes, about the seat origin; each sub-step's in its own seat
    /// axes). With one sub-step it is [`HumanOutputs::seat_reaction`].
    pub fn seat_reaction(&self) -> Force {
        self.seat_reaction
    }
    /// The grip wrenches of the last world step, in link order: the mean over its sub-steps
    /// (seat axes, as [`Coupling::grip_wrenches`]).
    pub fn grip_wrenches(&self) -> &[GripWrench] {
        &self.mean_grips
    }
    /// Handle `index`'s pose and velocity relative to the seat, seat axes, now.
    pub fn handle_motion(&self, world: &PhysicsWorld, index: usize) -> Result<FrameMotion, RapierError> {
        let h = self.side.handle(index)?;
        let now =
            |b: RigidBodyHandle, what: &dyn Fn() -> String| -> Result<BodyAt, RapierError> { Ok(Predicted::new(body(&world.bodies, b, what)?, None).at(0.0)) };
        let seat = now(self.side.seat_body, &|| "seat".into())?;
        self.side.relative_motion(&seat, &now(h.body, &|| format!("handle {index}"))?, index)
    }

    /// Holds the human's `frame` (a tip frame such as `r_grip`, by name or id) to the frame
    /// `body_from_handle` of `handle_body` with `grip`, closing the grasp where the two are now
    /// (no load at the start). Returns the handle's (and link's) index.
    pub fn grip(
        &mut self,
        human: &Human,
        world: &PhysicsWorld,
        frame: impl FrameKey,
        handle_body: RigidBodyHandle,
        body_from_handle: Isometry3<f64>,
        grip: Grip,
    ) -> Result<usize, RapierError> {
        finite_iso("grip point body_from_handle", &body_from_handle)?;
        body(&world.bodies, handle_body, || "grip".into())?;
        let index = self.side.handles.len();
        let mut link = GripLink::new(human, frame, index, grip)?;
        self.side.handles.push(RapierHandle { body: handle_body, body_from_handle });
        let hand = human.frame_pose(link.frame)?.to_isometry();
        match self.handle_motion(world, index) {
            Ok(m) => link.grasp = hand.inverse() * m.pose,
            Err(e) => {
                self.side.handles.pop();
                return Err(e);
            }
        }
        self.coupling.links.push(link);
        Ok(index)
    }

    /// Gives each massive segment of the human a capsule collider (`radius_m`) on a kinematic
    /// body that follows the skeleton (module doc: nothing acts back on the human through them).
    pub fn add_segment_colliders(&mut self, human: &Human, world: &mut PhysicsWorld, radius_m: f64) -> Result<(), RapierError> {
        let world_from_seat = self.side.world_from_seat(&world.bodies)?;
        for (i, b) in human.model().bodies().iter().enumerate() {
            if b.inertia.mass <= 0.0 {
                continue;
            }
            // From the body's origin to twice its centre of mass: the segment's extent.
            let pose = world_from_seat * human.kinematics().world_from_body[i].to_isometry();
            let h = world.bodies.insert(RigidBodyBuilder::kinematic_position_based().pose(pose.into()));
            let end = b.inertia.com * 2.0;
            world.colliders.insert_with_parent(
                ColliderBuilder::capsule_from_endpoints(Vector3::zeros().into(), end.into(), radius_m).density(0.0),
                h,
                &mut world.bodies,
            );
            self.segments.push((i, h));
        }
        Ok(())
    }

    /// The kinematic bodies of [`Self::add_segment_colliders`]: (human body index, rapier body).
    pub fn segment_bodies(&self) -> &[(usize, RigidBodyHandle)] {
        &self.segments
    }

    /// One coupled step over the world's step (`world.integration_parameters.dt`, which the host
    /// takes right after with `world.step()`), in the world's gravity: the seat's motion from the
    /// seat body, the grip wrenches, the human's sub-steps with `targets` and the other
    /// `wrenches` (seat axes), then the mean seat reaction and grip wrenches applied to the
    /// bodies (module doc). Bad input is rejected before the human or any body changes; a
    /// sub-step the human fails leaves it at the sub-step before and no body pushed.
    pub fn step<'h>(
        &mut self,
        human: &'h mut Human,
        world: &mut PhysicsWorld,
        targets: [Option<SpatialTransform>; 4],
        wrenches: &[ExternalWrench],
    ) -> Result<&'h HumanOutputs, RapierError> {
        let (dt, gravity) = world_step(world)?;
        let bodies = &mut world.bodies;
        self.side.check(bodies)?;
        self.side.begin(bodies)?;
        let n = self.substeps_for(dt);
        let h = dt / n as f64;
        // The seat origin's velocity now and its acceleration over the last step (world).
        let seat_rb = body(bodies, self.side.seat_body, || "seat".into())?;
        let v_seat = velocity_at(seat_rb, &(world_from_body(seat_rb) * self.side.body_from_seat).translation.vector);
        let seat_acceleration = self.side.last_seat_velocity.map_or(Vector3::zeros(), |(v0, dt0)| (v_seat - v0) / dt0);
        self.seat_reaction = Force::zero();
        self.mean_grips.clear();
        for j in 0..n {
            let s = j as f64 * h;
            let mut host = RapierHost { side: &mut self.side, gravity, seat_acceleration, s, seat: SeatMotion::at_rest(gravity) };
            host.seat = host.seat_motion_now()?;
            let seat = host.seat;
            let out = self.coupling.step(human, &mut host, h, targets, wrenches)?;
            self.seat_reaction += out.seat_reaction;
            self.side.last_seat = Some(seat);
            let grips = self.coupling.grip_wrenches();
            if j == 0 {
                self.mean_grips.extend_from_slice(grips);
            } else {
                for (m, g) in self.mean_grips.iter_mut().zip(grips) {
                    m.force_on_hand += g.force_on_hand;
                    m.torque_on_hand += g.torque_on_hand;
                    m.force_on_handle += g.force_on_handle;
                    m.torque_on_handle += g.torque_on_handle;
                }
            }
        }
        let inv_n = 1.0 / n as f64;
        if n > 1 {
            self.seat_reaction = self.seat_reaction * inv_n;
            for m in &mut self.mean_grips {
                m.force_on_hand *= inv_n;
                m.torque_on_hand *= inv_n;
                m.force_on_handle *= inv_n;
                m.torque_on_handle *= inv_n;
            }
        }
        self.substeps = n;
        // The means over the sub-steps; add the change from last step, and take back the last
        // wrench of bodies no longer pushed.
        let side = &mut self.side;
        for p in &side.pushed {
            let (f, t) = if n > 1 { (p.force * inv_n, p.torque * inv_n) } else { (p.force, p.torque) };
            let (f0, t0) = side.applied.iter().find(|e| e.0 == p.body).map_or((Vector3::zeros(), Vector3::zeros()), |e| (e.1, e.2));
            if let Some(rb) = bodies.get_mut(p.body) {
                rb.add_force((f - f0).into(), true);
                rb.add_torque((t - t0).into(), true);
            }
        }
        for (b, f0, t0) in &side.applied {
            if !side.pushed.iter().any(|p| p.body == *b) {
                if let Some(rb) = bodies.get_mut(*b) {
                    rb.add_force((-f0).into(), true);
                    rb.add_torque((-t0).into(), true);
                }
            }
        }
        side.applied.clear();
        side.applied.extend(side.pushed.iter().map(|p| if n > 1 { (p.body, p.force * inv_n, p.torque * inv_n) } else { (p.body, p.force, p.torque) }));
        // The velocities the next step's accelerations are differences from.
        side.last_seat_velocity = Some((v_seat, dt));
        side.last_velocities.clear();
        side.last_velocities.extend(side.pushed.iter().map(|p| (p.body, (p.motion.v, p.motion.w))));
        // The person's colliders follow the skeleton (at the seat's pose at the start of the step).
        if !self.segments.is_empty() {
            let world_from_seat = side.world_from_seat(bodies)?;
            for (i, h) in &self.segments {
                let pose = world_from_seat * human.kinematics().world_from_body[*i].to_isometry();
                if let Some(rb) = bodies.get_mut(*h) {
                    rb.set_next_kinematic_position(pose.into());
                }
            }
        }
        Ok(human.outputs())
    }
}
