//! The controller of one 7-DOF limb (paper Fig. 3, eqs. (6)–(11)): its IK, the PT1 filters of
//! its base motion and tip wrench, the reference filter, the inverse-dynamics feed-forward on
//! the limb's own model, the PD and adaptive PD terms, and the torque limits.

use super::layout::LimbBlock;
use super::outputs::HumanOutputs;
use super::HumanError;
use crate::algo;
use crate::anthropometry::LimbChain;
use crate::control::{adaptive_terms, filter, freeze_learning, limit_torque, AdaptiveBounds, LimbGains};
use crate::ik::{IkError, IkResult, IkTarget, LimbIk};
use crate::math::{DVec, Real, Vec3, Vec7};
use crate::model::{BaseMotion, BodyId, Data, SubModel};
use crate::spatial::{Force, Motion, SpatialTransform};
use nalgebra::Vector4;

/// One limb's controller and its workspace.
pub(super) struct LimbCtl {
    pub chain: LimbChain,
    /// The limb alone, its shoulder or hip joint frame as a moving base.
    pub sub: SubModel,
    sub_data: Data,
    tip_body_sub: BodyId,
    tip_in_body: SpatialTransform,
    tip_body_full: BodyId,
    pub ik: LimbIk,
    pub gains: LimbGains,
    /// The projection bounds of `gains` (fixed with them at construction).
    bounds: AdaptiveBounds,
    tau_lo: Vec7,
    tau_hi: Vec7,
    pub block: LimbBlock,
    q7: DVec,
    v7: DVec,
    a7: DVec,
    /// The q7 of the poses in `sub_data` (NaN: none yet).
    posed_at: DVec,
    /// The limb's external wrenches for its RNEA: zero but on the tip body.
    fext: Vec<Force>,
    /// The feed-forward torques of the last evaluation that computed them \[N·m\].
    tau_ff: Vec7,
    /// The PT1 filters' inputs (base pose, twist, acceleration, sensed tip wrench) of the last
    /// evaluation that read them from the skeleton.
    u_in: [Real; LimbBlock::FILTERED],
}

/// What a limb's derivative holds from the last evaluation that computed it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum LimbHold {
    /// Nothing: everything evaluated anew.
    Nothing,
    /// The inverse-dynamics feed-forward (`Stage::LaterHeldFeedForward`).
    FeedForward,
    /// The feed-forward and the PT1 filters' inputs, which the skeleton's kinematics give
    /// (`Stage::LaterHeldBody`).
    Inputs,
}

/// What the skeleton's kinematics give a limb: its base motion, the wrench at its tip (limb base
/// axes, about the tip point) and the tip's pose (seat frame).
struct Measured {
    base: BaseMotion,
    w_tip: Force,
    tip_pose: SpatialTransform,
}

/// What one limb's derivative reads of the whole body.
pub(super) struct LimbEnv<'a> {
    /// The seat's motion (gravity folded in).
    pub seat: &'a BaseMotion,
    /// The whole skeleton's forward kinematics up to accelerations at this stage.
    pub data: &'a Data,
    /// External wrenches per body of the whole skeleton, body frames.
    pub fext: &'a [Force],
    /// The wrench sensed at the tip (seat axes), if the host gives it.
    pub sensed: Option<Force>,
    /// The IK solutions held (full q layout).
    pub q_ik: &'a DVec,
    /// Joint angles of the whole skeleton at this stage.
    pub q: &'a DVec,
    /// Joint rates of the whole skeleton at this stage.
    pub v: &'a DVec,
    /// Reaction time T_r \[s\].
    pub t_r: Real,
    /// Reference filter frequency \[rad/s\].
    pub w_r: Real,
}

impl LimbCtl {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        chain: LimbChain,
        sub: SubModel,
        tip_body_full: BodyId,
        tip_in_body: SpatialTransform,
        tip_body_sub: BodyId,
        ik: LimbIk,
        gains: LimbGains,
        tau: (Vec7, Vec7),
        block: LimbBlock,
    ) -> Self {
        let sub_data = sub.model.make_data();
        let nb = sub.model.num_bodies();
        Self {
            chain,
            sub,
            sub_data,
            tip_body_sub,
            tip_in_body,
            tip_body_full,
            ik,
            bounds: AdaptiveBounds::new(&gains),
            gains,
            tau_lo: tau.0,
            tau_hi: tau.1,
            block,
            q7: DVec::zeros(7),
            v7: DVec::zeros(7),
            a7: DVec::zeros(7),
            posed_at: DVec::from_element(7, Real::NAN),
            fext: vec![Force::zero(); nb],
            tau_ff: Vec7::zeros(),
            u_in: [0.0; LimbBlock::FILTERED],
        }
    }

    /// Solves the IK for `seat_from_target`, warm-started from the held solution, and writes
    /// the solution into `q_ik`. `data` holds the whole skeleton's poses at the current q.
    /// `Ok(None)`: the QP solver did not finish; the limb keeps its last solution.
    pub fn solve_ik(&mut self, data: &Data, seat_from_target: &SpatialTransform, q_ik: &mut DVec) -> Result<Option<IkResult>, IkError> {
        let seat_from_base = match self.sub.base_parent {
            Some(p) => data.world_from_body[p.0] * self.sub.parent_from_base,
            None => self.sub.parent_from_base,
        };
        let base_from_target = seat_from_base.inverse() * *seat_from_target;
        let q7: [Real; 7] = std::array::from_fn(|j| q_ik[self.chain.dofs[j]]);
        let r = match self.ik.solve(&IkTarget::from_transform(&base_from_target), Some(&q7)) {
            Ok(r) => r,
            // A QP solver that does not finish is a numerical outcome, not bad input.
            Err(IkError::Qp(_)) => return Ok(None),
            Err(e) => return Err(e),
        };
        for j in 0..7 {
            q_ik[self.chain.dofs[j]] = r.q[j];
        }
        Ok(Some(r))
    }

    /// The filter states at rest on the seat motion `seat` (the whole skeleton's kinematics in
    /// `data`) with the reference filter at `q` and no tip wrench.
    pub fn rest_state(&self, seat: &BaseMotion, data: &Data, q: &DVec, x: &mut DVec) {
        let bm = self.sub.base_motion(seat, data);
        let o = self.block.off;
        x.fixed_rows_mut::<3>(o).copy_from(&bm.world_from_base.translation);
        x.fixed_rows_mut::<4>(self.block.quat()).copy_from(&bm.world_from_base.quaternion().coords);
        x.fixed_rows_mut::<6>(o + 7).copy_from(&bm.velocity.to_vec6());
        x.fixed_rows_mut::<6>(o + 13).copy_from(&bm.acceleration.to_vec6());
        for j in 0..7 {
            x[self.block.r() + j] = q[self.chain.dofs[j]];
        }
    }

    /// What the skeleton measured for this limb at `env`: its base motion, the wrench at its
    /// tip and the tip's pose; stores the PT1 filters' inputs (`u_in`) from them.
    fn measure(&mut self, env: &LimbEnv<'_>, x: &DVec) -> Measured {
        let bm = self.sub.base_motion(env.seat, env.data);
        let world_from_tip_body = env.data.world_from_body[self.tip_body_full.0];
        let wrench_body = env.fext[self.tip_body_full.0];
        // The wrench on the tip body, moved to the tip point, in limb base axes.
        let base_from_tipbody = bm.world_from_base.inverse() * world_from_tip_body;
        let w_base = base_from_tipbody.act_force(&wrench_body);
        let tip_in_base = base_from_tipbody.transform_point(&self.tip_in_body.translation);
        let w_tip = Force::new(w_base.angular - tip_in_base.cross(&w_base.linear), w_base.linear);
        let w_sensed = match env.sensed {
            Some(w) => Force::new(bm.world_from_base.rotation.tr_mul(&w.angular), bm.world_from_base.rotation.tr_mul(&w.linear)),
            None => w_tip,
        };
        let u_quat = filter::same_hemisphere(&x.fixed_rows::<4>(self.block.quat()).into_owned(), &bm.world_from_base.quaternion().coords);
        let u = &mut self.u_in;
        u[0..3].copy_from_slice(bm.world_from_base.translation.as_slice());
        u[3..7].copy_from_slice(u_quat.as_slice());
        u[7..13].copy_from_slice(bm.velocity.to_vec6().as_slice());
        u[13..19].copy_from_slice(bm.acceleration.to_vec6().as_slice());
        u[19..25].copy_from_slice(w_sensed.to_vec6().as_slice());
        Measured { base: bm, w_tip, tip_pose: world_from_tip_body * self.tip_in_body }
    }

    /// This limb's part of ẋ and of τ at x, holding what `hold` says from the last evaluation
    /// that computed it; with `out`, its outputs too (not with a hold).
    pub fn derivative(
        &mut self,
        env: &LimbEnv<'_>,
        x: &DVec,
        xd: &mut DVec,
        tau: &mut DVec,
        hold: LimbHold,
        out: Option<(&mut HumanOutputs, usize)>,
    ) -> Result<(), HumanError> {
        let b = self.block;
        // Measured inputs: limb base motion and the wrench at the tip point, into the PT1 filters.
        let measured = (hold != LimbHold::Inputs).then(|| self.measure(env, x));
        let mut y = [0.0; LimbBlock::FILTERED];
        filter::pt1_rates_and_outputs(entries(x, b.off), &self.u_in, env.t_r, entries_mut(xd, b.off), &mut y);
        // The filters' outputs feed the feed-forward (and the outputs, at the first stage only).
        let filtered = (hold == LimbHold::Nothing).then(|| {
            let quat_f = filter::normalised(&Vector4::new(y[3], y[4], y[5], y[6]));
            let base_f = BaseMotion {
                world_from_base: SpatialTransform::from_quaternion(&quat_f, Vec3::new(y[0], y[1], y[2])),
                velocity: Motion::new(Vec3::new(y[7], y[8], y[9]), Vec3::new(y[10], y[11], y[12])),
                acceleration: Motion::new(Vec3::new(y[13], y[14], y[15]), Vec3::new(y[16], y[17], y[18])),
            };
            (base_f, Force::new(Vec3::new(y[19], y[20], y[21]), Vec3::new(y[22], y[23], y[24])))
        });
        // Reference filter → q̇_ref, q̈_ref.
        let (r, rd): (&[Real; 7], &[Real; 7]) = (entries(x, b.r()), entries(x, b.rd()));
        let mut qref = Vec7::zeros();
        let qdref = Vec7::from(*rd);
        let mut qddref = Vec7::zeros();
        let mut qm = Vec7::zeros();
        let mut vm = Vec7::zeros();
        // Slices: a DVec's index costs several times a slice's.
        let (q_ik, q, v) = (env.q_ik.as_slice(), env.q.as_slice(), env.v.as_slice());
        for j in 0..7 {
            let d = self.chain.dofs[j];
            qref[j] = q_ik[d];
            qddref[j] = filter::reference_accel(r[j], rd[j], qref[j], env.w_r);
            qm[j] = q[d];
            vm[j] = v[d];
        }
        entries_mut::<7>(xd, b.r()).copy_from_slice(rd);
        entries_mut::<7>(xd, b.rd()).copy_from_slice(qddref.as_slice());
        // Inverse-dynamics feed-forward on the limb's own model.
        if let Some((base_f, w_f)) = filtered {
            self.q7.copy_from_slice(qref.as_slice());
            self.v7.copy_from_slice(qdref.as_slice());
            self.a7.copy_from_slice(qddref.as_slice());
            // The forward pass first: the tip's reference pose, which expresses the filtered tip
            // wrench on the tip body, comes from its poses (limb base at identity; RNEA's torques
            // do not depend on the base's pose, only on its motion).
            // The poses are at q_ik, which the IK changes at most once per step: kept from the last
            // stage while it holds.
            let base_at_identity = BaseMotion { world_from_base: SpatialTransform::identity(), ..base_f };
            if self.posed_at.as_slice() != self.q7.as_slice() {
                // The IK's model is this limb's, its base at identity too: the poses of its last
                // forward kinematics, when at q_ik (its last iterate), are these.
                match self.ik.poses_at(&qref) {
                    Some(ik) => {
                        self.sub_data.parent_from_body.copy_from_slice(&ik.parent_from_body);
                        self.sub_data.world_from_body.copy_from_slice(&ik.world_from_body);
                    }
                    None => algo::forward_kinematics(&self.sub.model, &mut self.sub_data, &base_at_identity, &self.q7)?,
                }
                self.posed_at.copy_from(&self.q7);
            }
            algo::rnea::rnea_forward_on_poses(&self.sub.model, &mut self.sub_data, &base_at_identity, &self.v7, Some(&self.a7))?;
            let base_from_tip_body_ref = self.sub_data.world_from_body[self.tip_body_sub.0];
            let tip_ref = base_from_tip_body_ref.transform_point(&self.tip_in_body.translation);
            let w_about_base = Force::new(w_f.angular + tip_ref.cross(&w_f.linear), w_f.linear);
            self.fext[self.tip_body_sub.0] = base_from_tip_body_ref.inv_act_force(&w_about_base);
            let tau_i = algo::rnea::rnea_backward(&self.sub.model, &mut self.sub_data, Some(&self.fext));
            self.tau_ff = tau_i.fixed_rows::<7>(0).into_owned();
        }
        let tau_i = self.tau_ff;
        // PD and adaptive PD.
        let e = qref - qm;
        let ed = qdref - vm;
        // K_a, D_a and their rates row-major, as the state holds them.
        let adaptive: (&[Real; 49], &[Real; 49]) = (entries(x, b.k_a()), entries(x, b.d_a()));
        let (k_a_rate, d_a_rate) = xd.as_mut_slice()[b.k_a()..b.d_a() + 49].split_at_mut(49);
        let (k_a_rate, d_a_rate): (&mut [Real; 49], &mut [Real; 49]) = (as_array_mut(k_a_rate), as_array_mut(d_a_rate));
        let terms = adaptive_terms(&self.gains, &self.bounds, &e, &ed, adaptive, (&mut *k_a_rate, &mut *d_a_rate));
        let mut util = [0.0; 7];
        for j in 0..7 {
            let raw = tau_i[j] + terms.tau_pd[j] + terms.tau_apd[j];
            let (t, u) = limit_torque(raw, self.tau_lo[j], self.tau_hi[j]);
            if t != raw {
                freeze_learning(j, &self.gains, terms.gamma, adaptive, (&mut *k_a_rate, &mut *d_a_rate));
            }
            tau.as_mut_slice()[self.chain.dofs[j]] = t;
            util[j] = u;
        }
        if let (Some((out, k)), Some(m), Some((base_f, w_f))) = (out, measured, filtered) {
            for j in 0..7 {
                let d = self.chain.dofs[j];
                out.tau_ff.as_mut_slice()[d] = tau_i[j];
                out.tau_pd.as_mut_slice()[d] = terms.tau_pd[j];
                out.tau_apd.as_mut_slice()[d] = terms.tau_apd[j];
                out.utilisation.as_mut_slice()[d] = util[j];
            }
            let lo = &mut out.limbs[k];
            // Row by row: `Mat7::from_row_slice` builds the whole matrix in registers first,
            // spilling most of it to the stack and back.
            for r in 0..7 {
                lo.k_a.row_mut(r).copy_from_slice(&adaptive.0[7 * r..7 * r + 7]);
                lo.d_a.row_mut(r).copy_from_slice(&adaptive.1[7 * r..7 * r + 7]);
            }
            lo.gamma = terms.gamma;
            lo.base_pose = m.base.world_from_base;
            lo.base_pose_filtered = base_f.world_from_base;
            lo.base_velocity_filtered = base_f.velocity;
            lo.base_acceleration_filtered = base_f.acceleration;
            lo.base_acceleration = m.base.acceleration;
            lo.tip_wrench = m.w_tip;
            lo.tip_wrench_filtered = w_f;
            lo.tip_pose = m.tip_pose;
        }
        Ok(())
    }
}

/// The `N` entries of `x` from `at` on.
#[allow(clippy::expect_used)] // internal invariant: a range of N entries has N entries
fn entries<const N: usize>(x: &DVec, at: usize) -> &[Real; N] {
    x.as_slice()[at..at + N].try_into().expect("a range of N entries")
}

/// The `N` entries of `x` from `at` on, to write.
fn entries_mut<const N: usize>(x: &mut DVec, at: usize) -> &mut [Real; N] {
    as_array_mut(&mut x.as_mut_slice()[at..at + N])
}

/// `s` as an array of its length.
#[allow(clippy::expect_used)] // internal invariant: callers pass N entries
fn as_array_mut<const N: usize>(s: &mut [Real]) -> &mut [Real; N] {
    s.try_into().expect("a slice of N entries")
}
