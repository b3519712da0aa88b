//! Spatial (6D) algebra in Featherstone's notation, ordered `[angular; linear]`.
//!
//! | type | meaning |
//! | --- | --- |
//! | [`Motion`] | spatial velocity or acceleration `[ω; v]` (v: velocity of the frame's origin point) |
//! | [`Force`] | spatial force (wrench) `[n; f]` (n: moment about the frame's origin) |
//! | [`SpatialTransform`] | rigid transform `a_from_b` acting on points, motions and forces |
//! | [`Inertia`] | rigid-body inertia: mass, centre of mass, rotational inertia about the CoM |
//! | `OriginInertia` | the same about the frame's origin in the ten numbers that add (composite inertias) |
//!
//! Source: R. Featherstone, *Rigid Body Dynamics Algorithms* (2008), ch. 2.

mod articulated;
mod force;
mod inertia;
mod motion;
mod origin_inertia;
mod transform;

pub use articulated::transform_articulated_to_parent;
pub(crate) use articulated::ArticulatedBlocks;
pub use force::Force;
pub use inertia::Inertia;
pub use motion::Motion;
pub(crate) use origin_inertia::OriginInertia;
pub use transform::SpatialTransform;
pub(crate) use transform::{rotate_about, rotation_about};
