//! The preallocated workspace of the algorithms (Pinocchio's `Data`, MuJoCo's `mjData`).

use super::{JointRotation, Model};
use crate::math::{DMat, DVec, Mat6, Mat6x, Real, Vec6};
use crate::spatial::{Force, Inertia, Motion, OriginInertia, SpatialTransform};

/// Workspace and results of the algorithms. Made once by [`Model::make_data`]; no algorithm
/// allocates afterwards. Per-body vectors have one entry per body, in the model's body order.
#[derive(Clone, Debug)]
pub struct Data {
    /// `parent_from_body` at the current q (root bodies: `base_from_body`).
    pub parent_from_body: Vec<SpatialTransform>,
    /// `world_from_body` at the current q and base pose.
    pub world_from_body: Vec<SpatialTransform>,
    /// `world_from_frame` of each operational frame (after [`crate::algo::update_frame_placements`]).
    pub world_from_frame: Vec<SpatialTransform>,
    /// Body twists in body frames [rad/s, m/s], base motion included.
    pub v: Vec<Motion>,
    /// Body spatial accelerations in body frames, base acceleration and gravity included.
    pub a: Vec<Motion>,
    /// Body forces (RNEA) in body frames [N·m, N].
    pub f: Vec<Force>,
    /// Velocity-product accelerations `c = v × s q̇` (ABA), body frames.
    pub c: Vec<Motion>,
    /// Articulated-body inertias (ABA), body frames.
    pub ia: Vec<Mat6>,
    /// Articulated bias forces (ABA), body frames.
    pub pa: Vec<Force>,
    /// `U = IA s` per body (ABA).
    pub u_vec: Vec<Vec6>,
    /// `D = sᵀ U` per body (ABA).
    pub d: Vec<Real>,
    /// `1/D` per body (ABA): its passes multiply by it (a division per use costs several
    /// multiplications and, in the accelerations' pass, waits in the chain from root to leaf).
    pub d_inv: Vec<Real>,
    /// `u = τ − sᵀ pA` per body (ABA).
    pub u: Vec<Real>,
    /// Changes of `pA`, `u` and the body accelerations for a change of the torques after an
    /// ABA (its linear update, `algo::aba`).
    pub(crate) dpa: Vec<Force>,
    pub(crate) du: Vec<Real>,
    pub(crate) da: Vec<Motion>,
    /// Composite rigid-body inertias (CRBA), body frames.
    pub composite: Vec<Inertia>,
    /// Composite inertias about the body origins (CRBA's working form), body frames.
    pub(crate) crb_inertia: Vec<OriginInertia>,
    /// `F_j = I^c_j s_j` of each DOF j (CRBA), in the frame of the body last processed, length nv.
    pub(crate) crb_force: Vec<Force>,
    /// The form of each body's `parent_from_body` rotation (CRBA).
    pub(crate) crb_rotation: Vec<JointRotation>,
    /// Per body, whether its pose and whether its composite inertia changed in the last
    /// incremental update of the composite inertias.
    pub(crate) crb_posed: Vec<bool>,
    pub(crate) crb_dirty: Vec<bool>,
    /// Joint torques [N·m] (forces \[N\] at prismatic joints; RNEA output), length nv.
    pub tau: DVec,
    /// Joint accelerations [rad/s² or m/s²] (ABA output), length nv.
    pub ddq: DVec,
    /// Joint-space mass matrix M [kg·m²], nv×nv, both triangles filled (CRBA output).
    pub mass_matrix: DMat,
    /// Nonlinear effects b = C q̇ + g [N·m], length nv.
    pub nle: DVec,
    /// A frame Jacobian, 6×nv, rows `[angular; linear]`.
    pub jacobian: Mat6x,
}

impl Data {
    /// Allocates a workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.num_bodies();
        let nv = model.nv();
        Self {
            parent_from_body: vec![SpatialTransform::identity(); nb],
            world_from_body: vec![SpatialTransform::identity(); nb],
            world_from_frame: vec![SpatialTransform::identity(); model.frames().len()],
            v: vec![Motion::zero(); nb],
            a: vec![Motion::zero(); nb],
            f: vec![Force::zero(); nb],
            c: vec![Motion::zero(); nb],
            ia: vec![Mat6::zeros(); nb],
            pa: vec![Force::zero(); nb],
            u_vec: vec![Vec6::zeros(); nb],
            d: vec![0.0; nb],
            d_inv: vec![0.0; nb],
            u: vec![0.0; nb],
            dpa: vec![Force::zero(); nb],
            du: vec![0.0; nb],
            da: vec![Motion::zero(); nb],
            composite: vec![Inertia::zero(); nb],
            crb_inertia: vec![OriginInertia::default(); nb],
            crb_force: vec![Force::zero(); nv],
            crb_rotation: vec![JointRotation::General; nb],
            crb_posed: vec![false; nb],
            crb_dirty: vec![false; nb],
            tau: DVec::zeros(nv),
            ddq: DVec::zeros(nv),
            mass_matrix: DMat::zeros(nv, nv),
            nle: DVec::zeros(nv),
            jacobian: Mat6x::zeros(nv),
        }
    }
}
