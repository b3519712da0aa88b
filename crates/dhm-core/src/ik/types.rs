//! The IK's public values: targets, results and their status, errors, and the QP of one
//! iteration.

use super::qp::{LinearRow, Mat7, QpError, Vec7, MAX_ROWS};
use crate::anthropometry::Limb;
use crate::error::{DimError, NonFiniteError};
use crate::math::{Real, UnitQuat, Vec3};
use crate::spatial::SpatialTransform;
use nalgebra::Quaternion;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The largest accepted target coordinate, in the limb base frame (m). A limb reaches about a
/// metre; beyond 1000 km the squared errors overflow (a target at 1e308 m gave an infinite
/// position error: fuzz regression `fuzz/regressions/ik/target_1e308`).
pub const MAX_TARGET_DISTANCE_M: Real = 1e6;

/// Outcome of a solve (a numerical result, not an error).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum IkStatus {
    /// Position and orientation within tolerance.
    Converged,
    /// The iteration limit was hit before convergence (the target is within the limb's reach).
    IterationLimit,
    /// The target cannot be reached within the limits (beyond the reach sphere, or the
    /// iteration stalled away from it); `q` is the closest pose found.
    OutOfReach,
}

/// A target pose of the tip frame (in the limb base frame for [`LimbIk::solve`](super::LimbIk::solve)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkTarget {
    /// Tip frame origin \[m\].
    pub position: Vec3,
    /// Tip frame orientation; must be unit within `IkSettings::quaternion_norm_tolerance`.
    pub orientation: Quaternion<Real>,
}

impl IkTarget {
    /// From a position and a unit quaternion.
    pub fn new(position: Vec3, orientation: UnitQuat) -> Self {
        Self { position, orientation: orientation.into_inner() }
    }
    /// From a transform (`base_from_tip`).
    pub fn from_transform(x: &SpatialTransform) -> Self {
        Self::new(x.translation, x.quaternion())
    }
}

/// Result of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkResult {
    /// Converged, iteration limit or out of reach.
    pub status: IkStatus,
    /// QP iterations (outer IK iterations) taken.
    pub iterations: usize,
    /// Sum of the QP backend's inner iterations over the call.
    pub qp_iterations: u32,
    /// ‖r_ref − r‖ at `q` \[m\].
    pub position_error: Real,
    /// Rotation angle between target and reached orientation at `q` \[rad\].
    pub orientation_error: Real,
    /// The returned joint angles (the best iterate; = the new q_ref) \[rad\], within the limits.
    pub q: Vec7,
    /// Signed distance of the elbow → wrist segment to the torso prism at `q` (negative
    /// inside) \[m\]; `None` without a prism.
    pub collision_distance: Option<Real>,
}

/// Malformed input to the IK.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IkError {
    /// A NaN or infinite number in an input.
    #[error(transparent)]
    NonFinite(#[from] NonFiniteError),
    /// The target position is farther from the limb base than any meaningful target (its errors
    /// would overflow).
    #[error("target position coordinate {distance} m is beyond {limit} m from the limb base")]
    TargetTooFar {
        /// The largest absolute coordinate (m).
        distance: Real,
        /// [`MAX_TARGET_DISTANCE_M`].
        limit: Real,
    },
    /// The target quaternion is not unit within tolerance.
    #[error("target quaternion has norm {norm}, not 1 within {tolerance}")]
    NonUnitQuaternion {
        /// Its norm.
        norm: Real,
        /// The accepted deviation.
        tolerance: Real,
    },
    /// A vector of the wrong length.
    #[error(transparent)]
    Dim(#[from] DimError),
    /// The tip frame is not in the limb model.
    #[error("frame index {index} not in the limb model (it has {len} frames)")]
    UnknownFrame {
        /// The index.
        index: usize,
        /// Number of frames.
        len: usize,
    },
    /// The model is not a 7-DOF limb of the expected kind.
    #[error("not a {kind:?} limb: {why}")]
    NotALimb {
        /// The kind asked for.
        kind: Limb,
        /// What does not match.
        why: String,
    },
    /// A setting out of its range.
    #[error("IK settings: {key} {why}")]
    Settings {
        /// The setting's key.
        key: &'static str,
        /// What is wrong, with the value.
        why: String,
    },
    /// Settings that are not a valid `[ik]` table.
    #[error("IK settings: {0}")]
    Toml(#[from] toml::de::Error),
    /// The QP backend failed.
    #[error(transparent)]
    Qp(#[from] QpError),
}

/// The QP one IK iteration solves (for tests and alternative backends): min ½xᵀHx + fᵀx,
/// lo ≤ x ≤ hi, rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationQp {
    /// H = RᵀR (symmetric positive definite).
    pub h: Mat7,
    /// f = −Rᵀs.
    pub f: Vec7,
    /// Lower bounds of Δq \[rad\].
    pub lo: Vec7,
    /// Upper bounds of Δq \[rad\].
    pub hi: Vec7,
    /// Collision rows (inactive rows are `0ᵀx ≤ 1`).
    pub rows: [LinearRow; MAX_ROWS],
    /// Whether H and f contain the posture row (a posture target exists and w3 > 0).
    pub has_posture: bool,
}
