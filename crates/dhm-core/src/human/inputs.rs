//! What a host gives a [`super::Human`] for one step.

use crate::error::ModelError;
use crate::math::Vec3;
use crate::model::{BaseMotion, FrameId, Model};
use crate::spatial::{Force, SpatialTransform};
use serde::{Deserialize, Serialize};

/// The seat's motion as the human needs it: what an inertial measurement unit fixed to the
/// seat measures at the seat origin, in **seat axes** (x forward, y left, z up).
///
/// # Velocity convention
/// The human is simulated in the frame that moves with the seat origin without rotating with it
/// (a translating frame). Its dynamics there need the seat's angular velocity ω, its angular
/// acceleration ω̇ and the **specific force** `f = a − g` at the seat origin (the proper
/// acceleration: the origin's classical acceleration `a` minus gravity; `[0, 0, 9.81]` for a seat
/// at rest on earth with z up). The seat's linear velocity does not enter and is therefore not
/// an input: a host moving at 67 m/s and one at rest with the same `f`, ω, ω̇ give the same
/// human motion. Poses and twists the human reports are relative to the seat.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeatMotion {
    /// Angular velocity ω of the seat, seat axes [rad/s].
    pub angular_velocity: Vec3,
    /// Angular acceleration ω̇ of the seat, seat axes [rad/s²].
    pub angular_acceleration: Vec3,
    /// Specific force `a − g` at the seat origin, seat axes [m/s²].
    pub specific_force: Vec3,
}

impl SeatMotion {
    /// A seat at rest (or in uniform straight motion) in gravity `gravity_in_seat` [m/s²], e.g.
    /// `[0, 0, −9.81]` for an upright seat on earth.
    pub fn at_rest(gravity_in_seat: Vec3) -> Self {
        Self { angular_velocity: Vec3::zeros(), angular_acceleration: Vec3::zeros(), specific_force: -gravity_in_seat }
    }
    /// From a rigid body's kinematics at the seat origin, all in seat axes: angular velocity
    /// ω, angular acceleration ω̇, the origin's classical acceleration and gravity [m/s²].
    pub fn from_acceleration(angular_velocity: Vec3, angular_acceleration: Vec3, acceleration: Vec3, gravity_in_seat: Vec3) -> Self {
        Self { angular_velocity, angular_acceleration, specific_force: acceleration - gravity_in_seat }
    }
    /// The [`BaseMotion`] of the rigid-body algorithms: identity pose, twist `[ω; 0]`,
    /// acceleration `[ω̇; f]` (gravity folded in).
    pub fn base_motion(&self) -> BaseMotion {
        BaseMotion::from_specific_force(SpatialTransform::identity(), self.angular_velocity, Vec3::zeros(), self.angular_acceleration, self.specific_force)
    }
    /// The first non-finite entry: (which, index).
    pub(super) fn first_non_finite(&self) -> Option<(&'static str, usize)> {
        [
            ("seat angular velocity", &self.angular_velocity),
            ("seat angular acceleration", &self.angular_acceleration),
            ("seat specific force", &self.specific_force),
        ]
        .into_iter()
        .find_map(|(what, v)| v.iter().position(|x| !x.is_finite()).map(|i| (what, i)))
    }
}

/// An external wrench on the body of `frame`, about the frame's origin, in **seat axes**
/// [N·m, N].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench {
    /// The frame (its body carries the wrench; its origin is the point of application).
    pub frame: FrameId,
    /// Moment about the frame origin and force, seat axes.
    pub wrench: Force,
}

/// Everything a host gives the human for one step, held constant over the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInputs<'a> {
    /// The seat's motion (see [`SeatMotion`] for the velocity convention).
    pub seat: SeatMotion,
    /// `seat_from_tip` pose wanted for each limb, in [`crate::Limb`] order; `None` keeps the last
    /// IK solution.
    pub targets: [Option<SpatialTransform>; 4],
    /// Wrenches acting on the skeleton (grips, restraints, contacts).
    pub wrenches: &'a [ExternalWrench],
    /// The tip wrench each limb's feed-forward senses, seat axes, about the tip frame's origin
    /// [N·m, N]; `None` senses what `wrenches` apply at that tip. A host sets it when a limb
    /// holds a mechanism: the CNS anticipates the *load* force, the part of the interaction
    /// that moves the object, and sets the *grip* (internal) force apart (Johansson & Westling
    /// 1984; Flanagan & Wing 1997). Feeding the whole measured wrench forward also feeds back
    /// the force a mechanism's bearings react; with a stiff grasp that force has almost no
    /// restoring dynamics and drifts.
    pub sensed: [Option<Force>; 4],
}

impl<'a> StepInputs<'a> {
    /// The seat's motion alone: no new targets, no wrenches, the measured tip wrenches sensed.
    pub fn new(seat: SeatMotion) -> Self {
        Self { seat, targets: [None; 4], wrenches: &[], sensed: [None; 4] }
    }
    /// With limb targets.
    pub fn with_targets(self, targets: [Option<SpatialTransform>; 4]) -> Self {
        Self { targets, ..self }
    }
    /// With external wrenches.
    pub fn with_wrenches(self, wrenches: &'a [ExternalWrench]) -> Self {
        Self { wrenches, ..self }
    }
    /// With sensed tip wrenches.
    pub fn with_sensed(self, sensed: [Option<Force>; 4]) -> Self {
        Self { sensed, ..self }
    }
}

/// A frame of the human given by id or by name.
pub trait FrameKey {
    /// The frame's id in `model`, or an error naming what is not there.
    fn frame_id(&self, model: &Model) -> Result<FrameId, ModelError>;
}

impl FrameKey for FrameId {
    fn frame_id(&self, model: &Model) -> Result<FrameId, ModelError> {
        match self.0 < model.frames().len() {
            true => Ok(*self),
            false => Err(ModelError::IndexOutOfRange { kind: "frame", index: self.0, len: model.frames().len() }),
        }
    }
}

impl FrameKey for &str {
    fn frame_id(&self, model: &Model) -> Result<FrameId, ModelError> {
        model.frame_id(self)
    }
}

impl FrameKey for String {
    fn frame_id(&self, model: &Model) -> Result<FrameId, ModelError> {
        model.frame_id(self)
    }
}
