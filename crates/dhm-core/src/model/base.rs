//! The moving base a model is attached to (a seat, a vehicle, a shoulder).
//!
//! Gravity is folded into the base acceleration (Featherstone §5.3): a base at rest in gravity
//! `g` has the acceleration `a₀ = [0; −g]`. All quantities are in the **base frame**; the linear
//! parts refer to the base frame's origin.

use crate::math::Vec3;
use crate::spatial::{Motion, SpatialTransform};
use serde::{Deserialize, Serialize};

/// Pose, twist and spatial acceleration of the base frame, gravity folded in.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseMotion {
    /// Pose of the base frame in the world.
    pub world_from_base: SpatialTransform,
    /// Base twist `[ω; v]` in the base frame [rad/s, m/s]; v is the velocity of its origin.
    pub velocity: Motion,
    /// Base spatial acceleration minus gravity, base frame: `[ω̇; v̇ − Rᵀg]` where `v̇` is the
    /// time derivative of the base-frame components of `v` [rad/s², m/s²]. Its linear part is
    /// the specific force at the origin minus `ω × v`.
    pub acceleration: Motion,
}

impl BaseMotion {
    /// A base at rest at the world origin, with gravity `gravity_in_world` [m/s²].
    pub fn fixed(gravity_in_world: Vec3) -> Self {
        Self::fixed_at(SpatialTransform::identity(), gravity_in_world)
    }
    /// A base at rest at `world_from_base`, with gravity `gravity_in_world` [m/s²].
    pub fn fixed_at(world_from_base: SpatialTransform, gravity_in_world: Vec3) -> Self {
        let g_b = world_from_base.rotation.tr_mul(&gravity_in_world);
        Self { world_from_base, velocity: Motion::zero(), acceleration: Motion::new(Vec3::zeros(), -g_b) }
    }
    /// From what a vehicle's accelerometers and gyros measure at the base origin, all in base
    /// axes: angular rate ω, origin velocity v, angular acceleration ω̇, and specific force
    /// `f = a − g` (the proper acceleration, a = classical acceleration of the origin).
    pub fn from_specific_force(world_from_base: SpatialTransform, omega: Vec3, v: Vec3, omega_dot: Vec3, specific_force: Vec3) -> Self {
        Self { world_from_base, velocity: Motion::new(omega, v), acceleration: Motion::new(omega_dot, specific_force - omega.cross(&v)) }
    }
    /// From the classical acceleration `accel` of the base origin (base axes) and gravity.
    pub fn from_classical(world_from_base: SpatialTransform, omega: Vec3, v: Vec3, omega_dot: Vec3, accel: Vec3, gravity_in_world: Vec3) -> Self {
        let g_b = world_from_base.rotation.tr_mul(&gravity_in_world);
        Self::from_specific_force(world_from_base, omega, v, omega_dot, accel - g_b)
    }
    /// The specific force (proper acceleration) at the base origin, base axes [m/s²].
    pub fn specific_force(&self) -> Vec3 {
        self.acceleration.linear + self.velocity.angular.cross(&self.velocity.linear)
    }
    /// True if every number is finite.
    pub fn is_finite(&self) -> bool {
        self.world_from_base.is_finite() && self.velocity.to_vec6().iter().chain(self.acceleration.to_vec6().iter()).all(|x| x.is_finite())
    }
}
