//! Joint-limited inverse kinematics of the four 7-DOF limbs (paper §II-B, eqs. 1–5).
//!
//! One [`LimbIk`] per limb, built once on the limb's own model (a [`SubModel`](crate::SubModel)
//! with the shoulder or hip as base). Each [`LimbIk::solve`] iterates k = 1, 2, … from the last
//! call's q_ref (or a given start), solving the bounded least-squares problem
//!
//! ```text
//! min ½‖R Δq − s‖²   s.t.  q_min − q ≤ Δq ≤ q_max − q  (2a, 2b; also |Δq| ≤ max_step),
//!                          collision rows aᵀΔq ≤ b
//! R = [w1 J_pos; w2 J_or; λ I; w3 P],  s = [w1 e_pos; w2 e_or; 0; w3 P q_guess]        (3a, 3b)
//! e_pos = r_ref − r (4),   e_or = Q_ref − Q (5, Q_ref flipped to Q's hemisphere)
//! ```
//!
//! in the *step* Δq = qᵏ − qᵏ⁻¹ (the paper writes the cumulative change; its rows
//! `e + J Δqᵏ⁻¹` and `λ Δqᵏ⁻¹` are the same problem in the step variable) as a QP with
//! H = RᵀR, f = −Rᵀs through the [`qp::BoxQp`] trait (Clarabel or a dense active-set method).
//!
//! | symbol | meaning | size |
//! | --- | --- | --- |
//! | `J_pos` | tip position Jacobian, base axes | 3×7 |
//! | `J_or` | Jacobian of the tip quaternion `[x y z w]`: `½ [w I − [v]×; −vᵀ] J_ω` | 4×7 |
//! | `P` | damped nullspace projector `μ² (AᵀA + μ² I)⁻¹`, `A = [w1 J_pos; w2 J_or]` | 7×7 |
//! | `q_guess` | natural posture minus current q (STM for arms, ankle/knee for legs) | 7 |
//!
//! **Frames.** Targets are the pose of the tip frame in the **limb base frame** (the frame of
//! the limb's root joint at q = 0: x forward, y left, z up, origin at the shoulder or hip
//! centre); [`LimbIk::solve_in_world`] converts from world coordinates given the base pose.
//!
//! **Collision** (arms, if a [`TorsoPrism`] is given): rather than adapting joint limits, the
//! signed distance d of the elbow → wrist segment to the prism is linearised at its closest
//! point c and enters the same QP as `−nᵀ J_c Δq ≤ max(d − margin, 0)` (plus a second row at the
//! segment's other end), once the segment is within `collision_activation_distance`. This is
//! the limit adaptation the paper describes, written in Cartesian form: it binds exactly the
//! joint combinations that move the forearm into the torso instead of shrinking each joint's
//! range, and keeps Δq = 0 feasible. An iterate with the segment inside the prism is never
//! returned when a start outside was given.
//!
//! **Priority of the pose.** `P` keeps the posture row off the pose to first order, and the
//! posture's target `P q_guess` is shortened to what the bounds (joint limits, trust region) and
//! the collision rows admit: `α P q_guess` with the largest `α ≤ 1` that satisfies them in the
//! linearisation. A posture pulling the forearm into the torso therefore moves it up to the
//! margin and no further, instead of making the QP give up pose for posture against a binding
//! row. Second-order effects of a large posture move can still raise the pose's error; a call
//! that stalls off a target within the reach sphere with the posture row on therefore continues
//! without it from the iterate it reached: the posture progress is kept, and a reachable pose is
//! closed. The pose has priority, as in the paper, where the posture is the secondary criterion.

pub mod collision;
pub mod qp;
pub mod settings;
pub mod stm;
mod types;

pub use collision::TorsoPrism;
pub use qp::{ActiveSetQp, BoxQp, ClarabelQp, LinearRow, Mat7, QpError, Vec7, MAX_ROWS};
pub use settings::{IkSettings, QpBackend};
pub use stm::{StmAngles, StmVariant};
pub use types::{IkError, IkResult, IkStatus, IkTarget, IterationQp, MAX_TARGET_DISTANCE_M};

use crate::algo::forward_kinematics;
use crate::anthropometry::Limb;
use crate::error::{DimError, NonFiniteError};
use crate::math::{DVec, Real, UnitQuat, Vec3};
use crate::model::{BaseMotion, BodyId, Data, FrameId, JointKind, Model};
use crate::spatial::{Motion, SpatialTransform};
use nalgebra::{SMatrix, SVector};

/// The joint axes of CONVENTIONS.md, in DOF order (sets the natural posture and the mirroring).
fn limb_axes(limb: Limb) -> [Vec3; 7] {
    let (x, y, z) = (Vec3::x(), Vec3::y(), Vec3::z());
    let right = if limb.is_arm() { [-y, -x, z, -y, z, x, -y] } else { [-y, -x, z, y, z, -y, x] };
    if limb.side_sign() > 0.0 {
        right
    } else {
        right.map(|a| Vec3::new(-a.x, a.y, -a.z))
    }
}

enum Backend {
    Clarabel(Box<ClarabelQp>),
    ActiveSet(ActiveSetQp),
}

/// Everything evaluated at one iterate.
#[derive(Clone, Copy)]
struct Eval {
    e_pos: Vec3,
    e_or: SVector<Real, 4>,
    quat: UnitQuat,
    pos_err: Real,
    or_err: Real,
    collision: Option<(Real, Real, Vec3)>,
}

/// The part of an evaluation that depends on q alone (not on the target), kept for the next
/// evaluation at the same q: a call's last evaluation and the next call's first, which starts
/// from the returned q.
#[derive(Clone, Copy)]
struct Kinematics {
    /// The q it was computed at (compared bit for bit).
    q: Vec7,
    tip_position: Vec3,
    quat: UnitQuat,
    collision: Option<(Real, Real, Vec3)>,
}

/// Per-call constants derived from the target.
#[derive(Clone, Copy)]
struct Goal {
    position: Vec3,
    orientation: UnitQuat,
    /// The humeral rotation q\[2\] the call started from (the STM's fallback for the posture).
    rot_fallback: Real,
    /// Natural posture of the shoulder/elbow (arms; NaN entries = no target), computed when the
    /// first iteration needs it: a call that converges at its start needs none.
    posture: Option<Vec7>,
}

/// The IK solver of one limb, with its preallocated workspace.
pub struct LimbIk {
    model: Model,
    data: Data,
    tip: FrameId,
    kind: Limb,
    settings: IkSettings,
    torso: Option<TorsoPrism>,
    backend: Backend,
    q_min: Vec7,
    q_max: Vec7,
    dof_body: [BodyId; 7],
    axes: [Vec3; 7],
    shoulder: Vec3,
    l_upper: Real,
    l_fore: Real,
    wrist_in_tip: Vec3,
    q_ref: Vec7,
    q_buf: DVec,
    base: BaseMotion,
    /// The q `data` holds the forward kinematics of (`None`: unknown).
    fk_q: Option<Vec7>,
    /// The q-dependent part of the last evaluation.
    kinematics: Option<Kinematics>,
}

/// Whether two joint vectors are the same bit for bit (so that the kinematics at one are the
/// kinematics at the other, signed zeros included).
fn same_q(a: &Vec7, b: &Vec7) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| x.to_bits() == y.to_bits())
}

const NONE_POSTURE: Real = Real::NAN;

impl LimbIk {
    /// Builds the solver for `limb_model` (7 revolute DOF in a chain ending at the body of
    /// `tip`, axes as in CONVENTIONS.md for `kind`), e.g. `human.subtree(root)?.model`.
    /// `torso`: the collision prism in the limb base frame (arms only; ignored for legs).
    /// The initial q_ref is the reference posture q = 0 clamped into the limits.
    pub fn new(limb_model: &Model, tip: FrameId, kind: Limb, settings: IkSettings, torso: Option<TorsoPrism>) -> Result<Self, IkError> {
        settings.validate()?;
        let not = |why: String| IkError::NotALimb { kind, why };
        if tip.0 >= limb_model.frames().len() {
            return Err(IkError::UnknownFrame { index: tip.0, len: limb_model.frames().len() });
        }
        if limb_model.nv() != 7 {
            return Err(IkError::Dim(DimError { what: "limb model DOF", expected: 7, got: limb_model.nv() }));
        }
        let tip_body = limb_model.frame(tip).body;
        let expected = limb_axes(kind);
        let mut dof_body = [BodyId(0); 7];
        let mut axes = [Vec3::zeros(); 7];
        let (mut q_min, mut q_max) = (Vec7::zeros(), Vec7::zeros());
        for k in 0..7 {
            let b = limb_model.dof_body(k);
            if !limb_model.is_ancestor(b, tip_body) {
                return Err(not(format!("DOF {k} is not on the chain to the tip frame")));
            }
            if k > 0 && !limb_model.is_ancestor(dof_body[k - 1], b) {
                return Err(not(format!("DOF {k} does not follow DOF {} in the chain", k - 1)));
            }
            dof_body[k] = b;
            let ax = match limb_model.body(b).joint.kind {
                JointKind::Revolute { axis } => axis,
                JointKind::Prismatic { .. } | JointKind::Fixed => return Err(not(format!("DOF {k} is not revolute"))),
            };
            if (ax - expected[k]).norm() > 1e-6 {
                return Err(not(format!(
                    "DOF {k} ('{}') has axis {:?}, CONVENTIONS.md says {:?}",
                    limb_model.body(b).joint.name,
                    ax.as_slice(),
                    expected[k].as_slice()
                )));
            }
            axes[k] = ax;
            let l = limb_model.dof_limits(k);
            if !(l.q_min.is_finite() && l.q_max.is_finite() && l.q_min <= l.q_max) {
                return Err(not(format!("DOF {k} needs finite position limits")));
            }
            q_min[k] = l.q_min;
            q_max[k] = l.q_max;
        }
        let mut data = limb_model.make_data();
        let base = BaseMotion { world_from_base: SpatialTransform::identity(), velocity: Motion::zero(), acceleration: Motion::zero() };
        let zeros = DVec::zeros(7);
        forward_kinematics(limb_model, &mut data, &base, &zeros)?;
        let origin = |k: usize| data.world_from_body[dof_body[k].0].translation;
        let (shoulder, elbow, wrist) = (origin(0), origin(3), origin(5));
        if (origin(6) - wrist).norm() > 1e-9 {
            return Err(not("the two wrist (ankle) joints must share a centre".into()));
        }
        let (l_upper, l_fore) = ((elbow - shoulder).norm(), (wrist - elbow).norm());
        if kind.is_arm() {
            let down = |v: Vec3| v.norm() > 1e-3 && (v.normalize() + Vec3::z()).norm() < 1e-3;
            if !(down(elbow - shoulder) && down(wrist - elbow)) {
                return Err(not("at q = 0 the upper arm and forearm must hang along −z".into()));
            }
        }
        let f = limb_model.frame(tip);
        let wrist_in_tip = if f.body == dof_body[6] {
            f.body_from_frame.inverse_transform_point(&Vec3::zeros())
        } else {
            let x = data.world_from_body[f.body.0] * f.body_from_frame;
            x.inverse_transform_point(&wrist)
        };
        let backend = match settings.qp_backend {
            QpBackend::Clarabel => Backend::Clarabel(Box::new(ClarabelQp::new()?)),
            QpBackend::ActiveSet => Backend::ActiveSet(ActiveSetQp::new()),
        };
        let q_ref = Vec7::zeros().sup(&q_min).inf(&q_max);
        Ok(Self {
            model: limb_model.clone(),
            data,
            tip,
            kind,
            settings,
            torso: if kind.is_arm() { torso } else { None },
            backend,
            q_min,
            q_max,
            dof_body,
            axes,
            shoulder,
            l_upper,
            l_fore,
            wrist_in_tip,
            q_ref,
            q_buf: zeros,
            base,
            fk_q: None,
            kinematics: None,
        })
    }

    /// The limb kind.
    pub fn kind(&self) -> Limb {
        self.kind
    }
    /// The settings.
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }
    /// The torso prism (arms), limb base frame.
    pub fn torso(&self) -> Option<&TorsoPrism> {
        self.torso.as_ref()
    }
    /// Position limits `(q_min, q_max)` \[rad\].
    pub fn limits(&self) -> (Vec7, Vec7) {
        (self.q_min, self.q_max)
    }
    /// Upper-arm (thigh) and forearm (shank) lengths from the model at q = 0 \[m\].
    pub fn segment_lengths(&self) -> (Real, Real) {
        (self.l_upper, self.l_fore)
    }
    /// The current q_ref (start of the next [`solve`](Self::solve) without `q_start`).
    pub fn q_ref(&self) -> &Vec7 {
        &self.q_ref
    }
    /// Sets q_ref (clamped into the limits).
    pub fn set_q_ref(&mut self, q: &[Real]) -> Result<(), IkError> {
        self.q_ref = self.checked_q(q)?;
        Ok(())
    }

    fn checked_q(&self, q: &[Real]) -> Result<Vec7, IkError> {
        crate::error::check_len("q_start", 7, q.len())?;
        crate::error::check_finite("q_start", q)?;
        Ok(Vec7::from_column_slice(q).sup(&self.q_min).inf(&self.q_max))
    }

    /// Forward kinematics into `data`, unless it already holds them at `q`.
    fn fk(&mut self, q: &Vec7) {
        if self.fk_q.is_some_and(|p| same_q(&p, q)) {
            return;
        }
        self.fk_q = Some(*q);
        self.q_buf.copy_from(q);
        // Sizes are fixed at construction, so this cannot fail.
        let _ = forward_kinematics(&self.model, &mut self.data, &self.base, &self.q_buf);
    }

    /// The poses of the limb model (base at identity) at `q`, if the last forward kinematics
    /// was at `q` bit for bit (after a call, at its result when its last iterate was that).
    pub(crate) fn poses_at(&self, q: &Vec7) -> Option<&Data> {
        self.fk_q.is_some_and(|p| same_q(&p, q)).then_some(&self.data)
    }

    fn tip_pose(&self) -> SpatialTransform {
        let f = self.model.frame(self.tip);
        self.data.world_from_body[f.body.0] * f.body_from_frame
    }

    fn origin(&self, k: usize) -> Vec3 {
        self.data.world_from_body[self.dof_body[k].0].translation
    }

    /// Forward kinematics: the tip pose in the limb base frame, and the elbow (knee) and wrist
    /// (ankle) joint centres, at `q`.
    pub fn forward(&mut self, q: &Vec7) -> (SpatialTransform, Vec3, Vec3) {
        self.fk(q);
        (self.tip_pose(), self.origin(3), self.origin(5))
    }

    /// The joint axes in base axes at the q of `data` (the angular Jacobian's columns).
    fn axes_in_base(&self) -> [Vec3; 7] {
        std::array::from_fn(|k| self.data.world_from_body[self.dof_body[k].0].rotation * self.axes[k])
    }

    /// Position Jacobian (3×7, base axes) of a point `p` moving with the body of DOF `last`,
    /// given [`axes_in_base`](Self::axes_in_base).
    fn point_jacobian(&self, axes_in_base: &[Vec3; 7], p: &Vec3, last: usize) -> SMatrix<Real, 3, 7> {
        let mut j = SMatrix::<Real, 3, 7>::zeros();
        for (k, w) in axes_in_base.iter().enumerate().take(last + 1) {
            j.set_column(k, &w.cross(&(p - self.origin(k))));
        }
        j
    }

    fn validate_target(&self, t: &IkTarget) -> Result<(Vec3, UnitQuat), IkError> {
        crate::error::check_finite("target position", t.position.iter())?;
        let distance = t.position.amax();
        if distance > MAX_TARGET_DISTANCE_M {
            return Err(IkError::TargetTooFar { distance, limit: MAX_TARGET_DISTANCE_M });
        }
        crate::error::check_finite("target orientation [x, y, z, w]", t.orientation.coords.iter())?;
        let norm = t.orientation.norm();
        let tolerance = self.settings.quaternion_norm_tolerance;
        if (norm - 1.0).abs() > tolerance {
            return Err(IkError::NonUnitQuaternion { norm, tolerance });
        }
        Ok((t.position, UnitQuat::new_normalize(t.orientation)))
    }

    /// The wrist (ankle) centre the target implies, relative to the shoulder (hip), base frame.
    fn goal_wrist(&self, position: &Vec3, orientation: &UnitQuat) -> Vec3 {
        position + orientation * self.wrist_in_tip - self.shoulder
    }

    /// The STM elbow (relative to the limb base frame origin... i.e. absolute, base frame) for
    /// a target, before projection onto the exact-solution circle; `None` for legs.
    pub fn stm_elbow(&self, target: &IkTarget) -> Result<Option<Vec3>, IkError> {
        let (p, r) = self.validate_target(target)?;
        if !self.kind.is_arm() {
            return Ok(None);
        }
        let w = self.goal_wrist(&p, &r);
        let s = &self.settings;
        Ok(Some(self.shoulder + stm::stm_elbow(s.stm_variant, &w, self.l_upper, self.l_fore, s.stm_reference_arm_length, self.kind.side_sign())))
    }

    /// The arm's natural posture for a target: shoulder and elbow angles from the STM (see
    /// [`stm`]), entries 4..7 NaN (no target). `None` for legs or degenerate geometry.
    pub fn natural_posture(&self, target: &IkTarget) -> Result<Option<Vec7>, IkError> {
        let (p, r) = self.validate_target(target)?;
        Ok(self.arm_posture(&p, &r, self.q_ref[2]))
    }

    fn arm_posture(&self, p: &Vec3, r: &UnitQuat, rot_fallback: Real) -> Option<Vec7> {
        if !self.kind.is_arm() {
            return None;
        }
        let s = &self.settings;
        let sign = self.kind.side_sign();
        let w = self.goal_wrist(p, r);
        let e_stm = stm::stm_elbow(s.stm_variant, &w, self.l_upper, self.l_fore, s.stm_reference_arm_length, sign);
        let e = stm::swivel_elbow(&w, &e_stm, self.l_upper, self.l_fore)?;
        // Mirror the left arm into a right arm (y → −y): equal angles by convention.
        let m = |v: Vec3| Vec3::new(v.x, sign * v.y, v.z);
        let w_in = w * ((self.l_upper + self.l_fore - 1e-9) / w.norm()).min(1.0);
        let a = stm::right_arm_angles(&m(e), &m(w_in), self.l_upper, self.l_fore, rot_fallback);
        let mut out = Vec7::repeat(NONE_POSTURE);
        for k in 0..4 {
            out[k] = a[k].clamp(self.q_min[k], self.q_max[k]);
        }
        Some(out)
    }

    /// The q-dependent part of an evaluation, from the last one if it was at the same q.
    fn kinematics(&mut self, q: &Vec7) -> Kinematics {
        if let Some(k) = self.kinematics.filter(|k| same_q(&k.q, q)) {
            return k;
        }
        self.fk(q);
        let x = self.tip_pose();
        let collision = self.torso.map(|t| t.segment_distance(&self.origin(3), &self.origin(5)));
        let k = Kinematics { q: *q, tip_position: x.translation, quat: x.quaternion(), collision };
        self.kinematics = Some(k);
        k
    }

    /// Evaluates the iterate `q` against the goal.
    fn evaluate(&mut self, q: &Vec7, goal: &Goal) -> Eval {
        let Kinematics { quat, tip_position, collision, .. } = self.kinematics(q);
        let e_pos = goal.position - tip_position;
        let mut q_goal = goal.orientation.into_inner().coords;
        if q_goal.dot(&quat.coords) < 0.0 {
            q_goal = -q_goal;
        }
        let e_or = q_goal - quat.coords;
        Eval { e_pos, e_or, quat, pos_err: e_pos.norm(), or_err: quat.angle_to(&goal.orientation), collision }
    }

    /// Builds the QP of one iteration at `q` (`ev` evaluated at `q`; `posture`: the goal's).
    fn build_qp(&mut self, q: &Vec7, ev: &Eval, posture: &Vec7, with_posture: bool) -> IterationQp {
        self.fk(q);
        let s = &self.settings;
        // The tip's Jacobian (frame_jacobian's, LocalWorldAligned) from the axes the collision
        // rows' point Jacobians share.
        let axes = self.axes_in_base();
        let j_ang = SMatrix::<Real, 3, 7>::from_columns(&axes);
        let j_pos = self.point_jacobian(&axes, &self.tip_pose().translation, 6);
        let (v, w) = (ev.quat.imag(), ev.quat.w);
        let mut m = SMatrix::<Real, 4, 3>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&((nalgebra::Matrix3::identity() * w - crate::math::skew(&v)) * 0.5));
        m.fixed_view_mut::<1, 3>(3, 0).copy_from(&(v.transpose() * -0.5));
        let j_or = m * j_ang;
        let (w1, w2, lam, w3, mu) = (s.position_weight, s.orientation_weight, s.damping, s.posture_weight, s.nullspace_damping);
        let a = j_pos.transpose() * j_pos * (w1 * w1) + j_or.transpose() * j_or * (w2 * w2);
        let mut h = a + Mat7::identity() * (lam * lam);
        let mut f = -(j_pos.transpose() * ev.e_pos * (w1 * w1) + j_or.transpose() * ev.e_or * (w2 * w2));
        // Posture target.
        let mut g = Vec7::zeros();
        if self.kind.is_arm() {
            for k in 0..7 {
                if posture[k].is_finite() {
                    g[k] = posture[k] - q[k];
                }
            }
        } else {
            g[4] = -q[4];
            g[5] = s.leg_ankle_posture[0].clamp(self.q_min[5], self.q_max[5]) - q[5];
            g[6] = s.leg_ankle_posture[1].clamp(self.q_min[6], self.q_max[6]) - q[6];
        }
        let step = Vec7::repeat(s.max_step);
        let lo = (self.q_min - q).sup(&-step).inf(&Vec7::zeros());
        let hi = (self.q_max - q).inf(&step).sup(&Vec7::zeros());
        let mut rows = [LinearRow::INACTIVE; MAX_ROWS];
        if let (Some(torso), Some((d, t, n))) = (self.torso, ev.collision) {
            let act = s.collision_activation_distance;
            let margin = s.collision_margin;
            let (pe, pw) = (self.origin(3), self.origin(5));
            let je = self.point_jacobian(&axes, &pe, 3);
            let jw = self.point_jacobian(&axes, &pw, 5);
            if d < act {
                let jc = je * (1.0 - t) + jw * t;
                rows[0] = LinearRow { a: -(jc.transpose() * n), b: (d - margin).max(0.0) };
            }
            let t2: Real = if t < 0.5 { 1.0 } else { 0.0 };
            let (d2, n2) = torso.signed_distance(&(pe + (pw - pe) * t2));
            if d2 < act && (t2 - t).abs() > 0.2 {
                let jc = je * (1.0 - t2) + jw * t2;
                rows[1] = LinearRow { a: -(jc.transpose() * n2), b: (d2 - margin).max(0.0) };
            }
        }
        let mut has_posture = with_posture && w3 > 0.0 && g.amax() > 0.0;
        if has_posture {
            // The posture moves in the nullspace of the pose and of the joints not at a limit
            // (a posture move of a blocked joint would be clipped by the bounds and leak into
            // the pose), ...
            // With D = diag(free) (0 or 1), D X D keeps the entries of X in free rows and
            // columns and zeroes the others: a mask rather than two matrix products.
            let free: [bool; 7] = std::array::from_fn(|i| q[i] > self.q_min[i] + 1e-9 && q[i] < self.q_max[i] - 1e-9);
            let all_free = free.iter().all(|&f| f);
            let mask = |x: Mat7| if all_free { x } else { Mat7::from_fn(|i, j| if free[i] && free[j] { x[(i, j)] } else { 0.0 }) };
            let p = match (mask(a) + Mat7::identity() * (mu * mu)).cholesky() {
                Some(c) => mask(crate::math::cholesky_inverse(c.l_dirty())) * (mu * mu),
                None => Mat7::zeros(),
            };
            // ... and only as far as the bounds and the collision rows let it (module doc): a
            // posture target beyond a binding row or bound would make the QP give up pose for it.
            let pg = p * g;
            let mut reach: Real = 1.0;
            for r in &rows {
                let ap = r.a.dot(&pg);
                if ap > r.b {
                    reach = reach.min(r.b / ap);
                }
            }
            for i in 0..7 {
                if pg[i] > hi[i] {
                    reach = reach.min(hi[i] / pg[i]);
                } else if pg[i] < lo[i] {
                    reach = reach.min(lo[i] / pg[i]);
                }
            }
            // A posture move below the stall tolerance is none: no posture row.
            has_posture = reach * pg.amax() > s.stall_tolerance;
            if has_posture {
                let pp = p.tr_mul(&p) * (w3 * w3);
                h += pp;
                f -= pp * (g * reach);
            }
        }
        IterationQp { h, f, lo, hi, rows, has_posture }
    }

    /// The QP the first iteration from `q` towards `target` would solve (for tests and for
    /// checking other QP backends).
    pub fn iteration_qp(&mut self, target: &IkTarget, q: &[Real]) -> Result<IterationQp, IkError> {
        let q = self.checked_q(q)?;
        let mut goal = self.goal(target, &q)?;
        let ev = self.evaluate(&q, &goal);
        let posture = self.posture(&mut goal);
        Ok(self.build_qp(&q, &ev, &posture, true))
    }

    fn goal(&self, target: &IkTarget, q: &Vec7) -> Result<Goal, IkError> {
        let (position, orientation) = self.validate_target(target)?;
        Ok(Goal { position, orientation, rot_fallback: q[2], posture: None })
    }

    /// The goal's natural posture, computed at the first call.
    fn posture(&self, goal: &mut Goal) -> Vec7 {
        *goal.posture.get_or_insert_with(|| self.arm_posture(&goal.position, &goal.orientation, goal.rot_fallback).unwrap_or(Vec7::repeat(NONE_POSTURE)))
    }

    /// Solves for `target` (tip pose in the **limb base frame**), starting from `q_start`
    /// (clamped into the limits) or, if `None`, from the last call's q_ref. The returned `q`
    /// becomes the new q_ref. Errors only for malformed input.
    pub fn solve(&mut self, target: &IkTarget, q_start: Option<&[Real]>) -> Result<IkResult, IkError> {
        let mut q = match q_start {
            Some(qs) => self.checked_q(qs)?,
            None => self.q_ref,
        };
        let mut goal = self.goal(target, &q)?;
        let s = self.settings.clone();
        let w1 = s.position_weight;
        let w2 = s.orientation_weight;
        let beyond_reach = self.goal_wrist(&goal.position, &goal.orientation).norm() > self.l_upper + self.l_fore + s.position_tolerance;
        let mut best: Option<(Real, Vec7, Eval)> = None;
        let mut iterations = 0usize;
        let mut qp_iterations = 0u32;
        let mut last_step = Real::INFINITY;
        let mut polishing = false;
        let mut had_posture = false;
        let mut slow = 0u32;
        let mut prev_cost = Real::INFINITY;
        let (status, q_out, ev_out) = loop {
            let ev = self.evaluate(&q, &goal);
            let cost = w1 * w1 * ev.e_pos.norm_squared() + w2 * w2 * ev.e_or.norm_squared();
            let admissible = ev.collision.is_none_or(|c| c.0 >= 0.0);
            let better = match &best {
                None => true,
                Some((c, _, b)) => {
                    let b_adm = b.collision.is_none_or(|c| c.0 >= 0.0);
                    (admissible && !b_adm) || (admissible == b_adm && cost < *c)
                }
            };
            if better {
                best = Some((cost, q, ev));
            }
            // Stalled, judged on the step that led here: a vanishing step, or three steps each
            // improving the cost by < 0.1 %, or — with the posture row on, under which the pose's
            // cost only falls while the nullspace projector keeps the posture off the pose — a
            // step that raised it (pose given up to posture against a binding row or bound).
            let known = prev_cost < Real::INFINITY;
            if known {
                slow = if cost > (1.0 - 1e-3) * prev_cost { slow + 1 } else { 0 };
            } else if iterations == 0 && ev.collision.is_some_and(|c| (c.0 - s.collision_margin).abs() <= s.position_tolerance) {
                // A start held on the torso prism's margin (the last call's end, stalled there
                // while the target moves into the prism): one step without progress is a stall,
                // not three. A function of the start, so a warm-started call is a fresh one.
                slow = 2;
            }
            let stalled = last_step < s.stall_tolerance || slow >= 3 || (known && had_posture && !polishing && cost > prev_cost);
            prev_cost = cost;
            let pose_ok = ev.pos_err <= s.position_tolerance && ev.or_err <= s.orientation_tolerance;
            let posture_ok = s.posture_tolerance.is_none_or(|t| last_step <= t);
            if pose_ok && posture_ok && admissible {
                break (IkStatus::Converged, q, ev);
            }
            let (status, bq, bev) = match &best {
                Some((_, bq, bev)) => (if beyond_reach { IkStatus::OutOfReach } else { IkStatus::IterationLimit }, *bq, *bev),
                None => (IkStatus::IterationLimit, q, ev),
            };
            if stalled && !pose_ok && !polishing && had_posture && !beyond_reach {
                // Off a target within the reach sphere, with the posture row on: it may pull against
                // a binding collision row or bound, for which the QP gives up a little of the
                // pose. The pose has priority: go on without the posture row from here (its
                // progress is kept).
                polishing = true;
                slow = 0;
                prev_cost = Real::INFINITY;
            } else if stalled {
                // Converged only if the pose is reached without collision; otherwise the target
                // cannot be reached within the limits: the best (admissible first) iterate.
                break if pose_ok && admissible { (IkStatus::Converged, q, ev) } else { (IkStatus::OutOfReach, bq, bev) };
            }
            if iterations >= s.max_iterations {
                // A call that stalled once (and was polishing) ends as a stall does.
                break (if polishing { IkStatus::OutOfReach } else { status }, bq, bev);
            }
            let posture = self.posture(&mut goal);
            let qp = self.build_qp(&q, &ev, &posture, !polishing);
            had_posture = qp.has_posture;
            let (dq, it) = match &mut self.backend {
                Backend::Clarabel(b) => (b.solve(&qp.h, &qp.f, &qp.lo, &qp.hi, &qp.rows)?, b.last_iterations()),
                Backend::ActiveSet(b) => (b.solve(&qp.h, &qp.f, &qp.lo, &qp.hi, &qp.rows)?, b.last_iterations()),
            };
            qp_iterations += it;
            iterations += 1;
            q = (q + dq).sup(&self.q_min).inf(&self.q_max);
            last_step = dq.amax();
        };
        self.q_ref = q_out;
        Ok(IkResult {
            status,
            iterations,
            qp_iterations,
            position_error: ev_out.pos_err,
            orientation_error: ev_out.or_err,
            q: q_out,
            collision_distance: ev_out.collision.map(|c| c.0),
        })
    }

    /// As [`solve`](Self::solve), with the target in world coordinates and the limb base pose
    /// `world_from_base` (e.g. [`SubModel::base_motion`](crate::SubModel::base_motion)`.world_from_base`).
    pub fn solve_in_world(&mut self, world_from_base: &SpatialTransform, target_in_world: &IkTarget, q_start: Option<&[Real]>) -> Result<IkResult, IkError> {
        if !world_from_base.is_finite() {
            return Err(NonFiniteError::new("world_from_base", 0).into());
        }
        let (p, r) = self.validate_target(target_in_world)?;
        let base_from_world = world_from_base.inverse();
        let target = IkTarget::new(base_from_world.transform_point(&p), base_from_world.quaternion() * r);
        self.solve(&target, q_start)
    }
}
