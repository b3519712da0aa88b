//! A rapier rigid body as the human's [`Host`] (feature `rapier`, rapier3d-f64 0.36).
//!
//! [`RapierCoupling::attach`] fixes the human's pelvis (its base, the seat frame) to any rapier
//! body — dynamic, kinematic or fixed — at a seat pose; [`RapierCoupling::grip`] holds a hand
//! or foot to a point of another body with the grip spring-damper the stick uses (a lever on a
//! revolute joint, a steering wheel, a handle on a moving platform). Each step, *before* the
//! host steps its rapier world: [`RapierCoupling::step`] reads the seat's motion from the body,
//! steps the human and applies the seat reaction and the grip wrenches to the bodies.
//!
//! # The seat's motion
//! ω is the body's angular velocity now. ω̇ and the seat origin's acceleration are the finite
//! differences of ω and of the origin's velocity over the **last** rapier step (what the world
//! did with last step's forces): `a ≈ (v_n − v_{n−1})/dt`. That is the mean acceleration over
//! `[t − dt, t]`, applied over `[t, t + dt]`: a lag of one step, so a seat acceleration that
//! changes at a rate ȧ is off by about `ȧ dt` (for a 2 Hz suspension oscillating at 1 m/s², 1 %
//! of the amplitude at dt = 1 ms). The first step after attaching assumes no acceleration.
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
//! so the scheme is stable for any mass ratio, and momentum is exchanged exactly: the body gets
//! what the human gives up (tests/rapier.rs, Newton's third law).
//!
//! # Grips
//! A [`RapierHandle`] is a frame on a rapier body (`body_from_handle`). Its pose and velocity
//! relative to the seat, seat axes, are what the grip spring holds the hand to; the grip wrench
//! on the handle is applied to that body at the handle's origin.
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

use crate::cockpit::{FrameMotion, Grip, GripWrench};
use crate::coupling::{Coupling, GripLink, Host};
use dhm_core::error::{check_dt, check_finite, InvalidInput, NonFiniteError};
use dhm_core::spatial::{Force, Inertia, Motion, SpatialTransform};
use dhm_core::{ExternalWrench, FrameKey, Human, HumanError, HumanOutputs, SeatMotion};
use nalgebra::{Isometry3, Matrix3, Vector3};
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ColliderBuilder, ColliderHandle, ColliderSet, InteractionGroups, MassProperties, RigidBody, RigidBodyBuilder, RigidBodyHandle,
    RigidBodySet,
};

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
    /// A pose, point or gravity is not finite (a pose's entries: translation, then the
    /// rotation quaternion [x, y, z, w]).
    #[error(transparent)]
    NonFinite(#[from] NonFiniteError),
    /// An argument out of range (`dt`).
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
    Ok(check_finite(what.to_string(), x.translation.vector.iter().chain(x.rotation.coords.iter()))?)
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

/// The seat origin's velocity and the seat body's angular velocity, world frame.
type SeatVelocity = (Vector3<f64>, Vector3<f64>);

/// The rapier side of the coupling: the seat body, the handles, the rigid load, the seat-motion
/// estimate and what was applied.
#[derive(Debug, Clone)]
struct RapierSide {
    seat_body: RigidBodyHandle,
    body_from_seat: Isometry3<f64>,
    gravity: Vector3<f64>,
    handles: Vec<RapierHandle>,
    /// The human as a rigid load on the seat body: composite inertia in the seat frame.
    rigid_load: Inertia,
    /// Seat origin velocity and seat body angular velocity at the start of the last step.
    last_velocity: Option<SeatVelocity>,
    /// The seat's motion the human was given in the last step.
    last_seat: Option<SeatMotion>,
    /// What this coupling added to each body last step: (body, force, torque about its centre
    /// of mass), world frame.
    applied: Vec<(RigidBodyHandle, Vector3<f64>, Vector3<f64>)>,
    /// The buffer of this step's wrenches (swapped with `applied`).
    next: Vec<(RigidBodyHandle, Vector3<f64>, Vector3<f64>)>,
}

impl RapierSide {
    fn world_from_seat(&self, bodies: &RigidBodySet) -> Result<Isometry3<f64>, RapierError> {
        Ok(world_from_body(body(bodies, self.seat_body, || "seat".into())?) * self.body_from_seat)
    }

    /// The seat's motion from the last step's finite differences (module doc), and the seat
    /// origin's velocity and the body's angular velocity now (world) for the next ones.
    fn seat_motion(&self, bodies: &RigidBodySet, dt: f64) -> Result<(SeatMotion, SeatVelocity), RapierError> {
        let rb = body(bodies, self.seat_body, || "seat".into())?;
        let world_from_seat = world_from_body(rb) * self.body_from_seat;
        let v = velocity_at(rb, &world_from_seat.translation.vector);
        let w: Vector3<f64> = rb.angvel().into();
        let (a, w_dot) = match self.last_velocity {
            Some((v0, w0)) => ((v - v0) / dt, (w - w0) / dt),
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        let seat_from_world = world_from_seat.rotation.inverse();
        let seat = SeatMotion {
            angular_velocity: seat_from_world * w,
            angular_acceleration: seat_from_world * w_dot,
            specific_force: seat_from_world * (a - self.gravity),
        };
        Ok((seat, (v, w)))
    }

    /// Handle `index`'s pose and velocity relative to the seat, seat axes.
    fn handle_motion(&self, bodies: &RigidBodySet, index: usize) -> Result<FrameMotion, RapierError> {
        let h = self.handles.get(index).ok_or(RapierError::Handle { index, len: self.handles.len() })?;
        let rb = body(bodies, h.body, || format!("handle {index}"))?;
        let seat_rb = body(bodies, self.seat_body, || "seat".into())?;
        let world_from_seat = world_from_body(seat_rb) * self.body_from_seat;
        let world_from_handle = world_from_body(rb) * h.body_from_handle;
        let (p, ps) = (world_from_handle.translation.vector, world_from_seat.translation.vector);
        let ws: Vector3<f64> = seat_rb.angvel().into();
        let wh: Vector3<f64> = rb.angvel().into();
        let v_rel = velocity_at(rb, &p) - (velocity_at(seat_rb, &ps) + ws.cross(&(p - ps)));
        let seat_from_world = world_from_seat.rotation.inverse();
        Ok(FrameMotion {
            pose: world_from_seat.inverse() * world_from_handle,
            linear_velocity: seat_from_world * v_rel,
            angular_velocity: seat_from_world * (wh - ws),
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
}

/// The human's pelvis on a rapier body and its hands or feet on others: the [`Coupling`] with
/// a rapier world as the host (module doc). `Clone` snapshots it with the world's sets.
#[derive(Debug, Clone)]
pub struct RapierCoupling {
    /// The grip links (limb, grasp, spring-damper, engagement), handle k = link k.
    pub coupling: Coupling,
    side: RapierSide,
    load_collider: ColliderHandle,
    segments: Vec<(usize, RigidBodyHandle)>,
}

/// The rapier world as the coupling's host during one step.
struct RapierHost<'a> {
    bodies: &'a mut RigidBodySet,
    side: &'a mut RapierSide,
    seat: SeatMotion,
}

impl Host for RapierHost<'_> {
    type Error = RapierError;

    fn seat_motion(&self) -> Result<SeatMotion, RapierError> {
        Ok(self.seat)
    }

    fn handle_motion(&self, handle: usize) -> Result<FrameMotion, RapierError> {
        self.side.handle_motion(self.bodies, handle)
    }

    fn apply(&mut self, links: &[GripLink], grips: &[GripWrench], seat_reaction: &Force) -> Result<(), RapierError> {
        let side = &mut *self.side;
        let world_from_seat = side.world_from_seat(self.bodies)?;
        let r = world_from_seat.rotation;
        // The seat: the reaction plus the rigid load's own wrench at the motion the human saw.
        let v0 = Motion::new(self.seat.angular_velocity, Vector3::zeros());
        let a0 = Motion::new(self.seat.angular_acceleration, self.seat.specific_force);
        let i = &side.rigid_load;
        let w = *seat_reaction + i.mul_motion(&a0) + v0.cross_force(&i.mul_motion(&v0));
        // Per body: force, and torque about its centre of mass (buffers reused step to step).
        let mut next = std::mem::take(&mut side.next);
        next.clear();
        let mut add = |b: RigidBodyHandle, p: Vector3<f64>, f: Vector3<f64>, t: Vector3<f64>| -> Result<(), RapierError> {
            let com: Vector3<f64> = body(self.bodies, b, || "wrench target".into())?.center_of_mass().into();
            let t_com = t + (p - com).cross(&f);
            match next.iter_mut().find(|e| e.0 == b) {
                Some(e) => {
                    e.1 += f;
                    e.2 += t_com;
                }
                None => next.push((b, f, t_com)),
            }
            Ok(())
        };
        add(side.seat_body, world_from_seat.translation.vector, r * w.linear, r * w.angular)?;
        for (l, g) in links.iter().zip(grips) {
            let h = side.handles.get(l.handle).ok_or(RapierError::Handle { index: l.handle, len: side.handles.len() })?;
            let rb = body(self.bodies, h.body, || format!("handle {}", l.handle))?;
            let p = (world_from_body(rb) * h.body_from_handle).translation.vector;
            add(h.body, p, r * g.force_on_stick, r * g.torque_on_stick)?;
        }
        // Add the change from last step; bodies no longer pushed get their last wrench taken back.
        for (b, f, t) in &next {
            let (f0, t0) = side.applied.iter().find(|e| e.0 == *b).map_or((Vector3::zeros(), Vector3::zeros()), |e| (e.1, e.2));
            if let Some(rb) = self.bodies.get_mut(*b) {
                rb.add_force((f - f0).into(), true);
                rb.add_torque((t - t0).into(), true);
            }
        }
        for (b, f0, t0) in &side.applied {
            if !next.iter().any(|e| e.0 == *b) {
                if let Some(rb) = self.bodies.get_mut(*b) {
                    rb.add_force((-f0).into(), true);
                    rb.add_torque((-t0).into(), true);
                }
            }
        }
        side.next = std::mem::replace(&mut side.applied, next);
        Ok(())
    }
}

impl RapierCoupling {
    /// Fixes the human's base (its seat frame) to `seat_body` at `body_from_seat`, in a world
    /// with `gravity` [m/s², world frame]. Adds to the body a mass-only collider that carries the
    /// human's inertia in its current posture (module doc).
    pub fn attach(
        human: &Human,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        seat_body: RigidBodyHandle,
        body_from_seat: Isometry3<f64>,
        gravity: Vector3<f64>,
    ) -> Result<Self, RapierError> {
        finite_iso("seat pose body_from_seat", &body_from_seat)?;
        check_finite("gravity", gravity.iter())?;
        body(bodies, seat_body, || "seat".into())?;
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
        let load_collider = colliders.insert_with_parent(carrier, seat_body, bodies);
        let side = RapierSide {
            seat_body,
            body_from_seat,
            gravity,
            handles: Vec::new(),
            rigid_load,
            last_velocity: None,
            last_seat: None,
            applied: Vec::new(),
            next: Vec::new(),
        };
        Ok(Self { coupling: Coupling::default(), side, load_collider, segments: Vec::new() })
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
    pub fn world_from_seat(&self, bodies: &RigidBodySet) -> Result<Isometry3<f64>, RapierError> {
        self.side.world_from_seat(bodies)
    }
    /// Gravity in seat axes now [m/s²] (a seat at rest: `SeatMotion::at_rest` of it).
    pub fn gravity_in_seat(&self, bodies: &RigidBodySet) -> Result<Vector3<f64>, RapierError> {
        Ok(self.side.world_from_seat(bodies)?.rotation.inverse() * self.side.gravity)
    }
    /// The seat's motion the human was given in the last step (`None` before the first).
    pub fn last_seat_motion(&self) -> Option<SeatMotion> {
        self.side.last_seat
    }
    /// Handle `index`'s pose and velocity relative to the seat, seat axes, now.
    pub fn handle_motion(&self, bodies: &RigidBodySet, index: usize) -> Result<FrameMotion, RapierError> {
        self.side.handle_motion(bodies, index)
    }

    /// Holds the human's `frame` (a tip frame such as `r_grip`, by name or id) to the frame
    /// `body_from_handle` of `handle_body` with `grip`, closing the grasp where the two are now
    /// (no load at the start). Returns the handle's (and link's) index.
    pub fn grip(
        &mut self,
        human: &Human,
        bodies: &RigidBodySet,
        frame: impl FrameKey,
        handle_body: RigidBodyHandle,
        body_from_handle: Isometry3<f64>,
        grip: Grip,
    ) -> Result<usize, RapierError> {
        finite_iso("grip point body_from_handle", &body_from_handle)?;
        body(bodies, handle_body, || "grip".into())?;
        let index = self.side.handles.len();
        let mut link = GripLink::new(human, frame, index, grip)?;
        self.side.handles.push(RapierHandle { body: handle_body, body_from_handle });
        let hand = human.frame_pose(link.frame)?.to_isometry();
        link.grasp = hand.inverse() * self.side.handle_motion(bodies, index)?.pose;
        self.coupling.links.push(link);
        Ok(index)
    }

    /// Gives each massive segment of the human a capsule collider (`radius_m`) on a kinematic
    /// body that follows the skeleton (module doc: nothing acts back on the human through them).
    pub fn add_segment_colliders(&mut self, human: &Human, bodies: &mut RigidBodySet, colliders: &mut ColliderSet, radius_m: f64) -> Result<(), RapierError> {
        let world_from_seat = self.side.world_from_seat(bodies)?;
        for (i, b) in human.model().bodies().iter().enumerate() {
            if b.inertia.mass <= 0.0 {
                continue;
            }
            // From the body's origin to twice its centre of mass: the segment's extent.
            let pose = world_from_seat * human.kinematics().world_from_body[i].to_isometry();
            let h = bodies.insert(RigidBodyBuilder::kinematic_position_based().pose(pose.into()));
            let end = b.inertia.com * 2.0;
            colliders.insert_with_parent(ColliderBuilder::capsule_from_endpoints(Vector3::zeros().into(), end.into(), radius_m).density(0.0), h, bodies);
            self.segments.push((i, h));
        }
        Ok(())
    }

    /// The kinematic bodies of [`Self::add_segment_colliders`]: (human body index, rapier body).
    pub fn segment_bodies(&self) -> &[(usize, RigidBodyHandle)] {
        &self.segments
    }

    /// One coupled step over `dt` (the rapier world's step, which the host takes right after):
    /// the seat's motion from the seat body, the grip wrenches, the human's step with `targets`
    /// and the other `wrenches` (seat axes), then the seat reaction and the grip wrenches applied
    /// to the bodies (module doc). Bad input is rejected before the human or any body changes.
    pub fn step<'h>(
        &mut self,
        human: &'h mut Human,
        bodies: &mut RigidBodySet,
        dt: f64,
        targets: [Option<SpatialTransform>; 4],
        wrenches: &[ExternalWrench],
    ) -> Result<&'h HumanOutputs, RapierError> {
        check_dt(dt)?;
        self.side.check(bodies)?;
        let (seat, velocity) = self.side.seat_motion(bodies, dt)?;
        let mut host = RapierHost { bodies, side: &mut self.side, seat };
        self.coupling.step(human, &mut host, dt, targets, wrenches)?;
        self.side.last_velocity = Some(velocity);
        self.side.last_seat = Some(seat);
        // The person's colliders follow the skeleton (at the seat's pose at the start of the step).
        if !self.segments.is_empty() {
            let world_from_seat = self.side.world_from_seat(bodies)?;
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
