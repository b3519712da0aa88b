//! Building a [`Human`]: the limb controllers and their gains sized from the body's inertia in
//! the rest posture, the torso and neck posture gains, the passive joint limits, and the torso
//! prism of the arms' IK from the subject's data.

use super::integrate::{Integrator, Stages};
use super::layout::StateLayout;
use super::limb::LimbCtl;
use super::outputs::HumanOutputs;
use super::{Human, HumanError, HumanState, SeatMotion};
use crate::algo;
use crate::anthropometry::{BodyData, HumanModel, Subject};
use crate::control::{ControlParams, LimbGains};
use crate::ik::{IkSettings, LimbIk, TorsoPrism};
use crate::math::{DVec, Real, Vec3, Vec7};
use crate::model::BaseMotion;
use crate::spatial::Force;

impl Human {
    /// The built-in 50th-percentile male with the control and IK parameters of its data file.
    pub fn builtin() -> Result<Self, HumanError> {
        let data = BodyData::builtin_male()?;
        let hm = HumanModel::build(&data, &Subject::default_for(&data))?;
        Self::new(hm, ControlParams::from_table(&data.control)?, IkSettings::from_table(&data.ik).map_err(HumanError::IkSettings)?)
    }

    /// Assembles a human from a built model and parameters; starts at rest in the model's rest
    /// posture ([`HumanModel::q_rest`]) on a seat at rest in gravity −9.81 m/s² along z, with
    /// K_a = D_a = 0 and every filter settled.
    pub fn new(hm: HumanModel, params: ControlParams, ik_settings: IkSettings) -> Result<Self, HumanError> {
        params.validate().map_err(|(key, why)| HumanError::Param { key, why })?;
        let model = &hm.model;
        for name in params.stiffness_nm_per_rad.keys().chain(params.damping_nms_per_rad.keys()) {
            let d = model.dof_index(name)?;
            if !hm.limbs().iter().any(|l| l.dofs.contains(&d)) {
                return Err(HumanError::Param { key: "stiffness_nm_per_rad / damping_nms_per_rad", why: format!("joint '{name}' is not a limb joint") });
            }
        }
        let nv = model.nv();
        let layout = StateLayout::new(nv);
        let mut data = model.make_data();
        let q0 = hm.q_rest.clone();
        // Effective inertias in the rest posture, for the default gains.
        let m_full = algo::crba(model, &mut data, &q0)?.clone();
        let (lo, hi) = model.torque_limits();
        let (tau_lo, tau_hi) = (lo * params.strength, hi * params.strength);
        // The torso prism: the shoulder distance measured on the model, the other dimensions
        // from the subject's data.
        algo::forward_kinematics(model, &mut data, &BaseMotion::fixed(Vec3::zeros()), &DVec::zeros(nv))?;
        algo::update_frame_placements(model, &mut data);
        let shoulder = |n: &str| model.frame_id(n).map(|f| data.world_from_frame[f.0].translation);
        let shoulder_distance = (shoulder("r_shoulder")? - shoulder("l_shoulder")?).norm();
        let mut limbs = Vec::with_capacity(4);
        for (k, chain) in hm.limbs().iter().enumerate() {
            let ik_err = |source| HumanError::Ik { limb: chain.limb, source };
            let sub = model.subtree(chain.root_body)?;
            let tip_frame = model.frame(chain.tip_frame);
            let tip_sub = sub.model.frame_id(&tip_frame.name)?;
            let tip_body_sub = sub.model.frame(tip_sub).body;
            let torso = match (chain.limb.is_arm(), hm.torso) {
                (true, Some(t)) => {
                    Some(TorsoPrism::for_arm(chain.limb, shoulder_distance, t.chest_breadth_m, t.chest_depth_m, t.height_m, t.top_m, t.depth_offset_m))
                }
                _ => None,
            };
            let mut ik = LimbIk::new(&sub.model, tip_sub, chain.limb, ik_settings.clone(), torso).map_err(ik_err)?;
            let q7: [f64; 7] = std::array::from_fn(|j| q0[chain.dofs[j]]);
            ik.set_q_ref(&q7).map_err(ik_err)?;
            let gains = limb_gains(&params, &sub.model, &q7, |j| &model.dof_joint(chain.dofs[j]).name)?;
            let tau = (Vec7::from_fn(|j, _| tau_lo[chain.dofs[j]]), Vec7::from_fn(|j, _| tau_hi[chain.dofs[j]]));
            limbs.push(LimbCtl::new(chain.clone(), sub, tip_frame.body, tip_frame.body_from_frame, tip_body_sub, ik, gains, tau, layout.limbs[k]));
        }
        let posture_dofs: Vec<usize> = (0..nv).filter(|d| !hm.limbs().iter().any(|l| l.dofs.contains(d))).collect();
        let pw = params.posture_natural_frequency_rad_s;
        let posture_k = DVec::from_iterator(posture_dofs.len(), posture_dofs.iter().map(|&d| m_full[(d, d)] * pw * pw));
        let posture_d = DVec::from_iterator(posture_dofs.len(), posture_dofs.iter().map(|&d| m_full[(d, d)] * 2.0 * params.posture_damping_ratio * pw));
        let (q_min, q_max) = model.position_limits();
        let pl = params.passive_limit_frequency_rad_s;
        let passive_k = DVec::from_fn(nv, |d, _| (m_full[(d, d)] * pl * pl).max(params.passive_limit_min_stiffness_nm_per_rad));
        let passive_d = DVec::from_fn(nv, |d, _| 2.0 * (passive_k[d] * m_full[(d, d)].max(params.min_inertia_kg_m2)).sqrt());
        let nb = model.num_bodies();
        let kin = model.make_data();
        let data_ref = model.make_data();
        let mut h = Self {
            data,
            data_ref,
            // Not a posture: the first derivative computes the composite inertias.
            ref_inertia_q: DVec::from_element(nv, Real::NAN),
            kin,
            kin_q: DVec::from_element(nv, Real::NAN),
            limbs,
            posture_dofs,
            posture_k,
            posture_d,
            tau_lo,
            tau_hi,
            q_min,
            q_max,
            passive_k,
            passive_d,
            params,
            integrator: Integrator::Rk4,
            ik_every: 1,
            state: HumanState { t: 0.0, steps: 0, x: DVec::zeros(layout.len), q_ik: q0.clone() },
            layout,
            out: HumanOutputs::zeros(nv),
            stages: Stages::new(layout.len),
            zeros: DVec::zeros(nv),
            tau: DVec::zeros(nv),
            tau_total: DVec::zeros(nv),
            tau_aba: DVec::zeros(nv),
            q_ref_full: q0,
            fext_full: vec![Force::zero(); nb],
            q_s: DVec::zeros(nv),
            q_ik0: DVec::zeros(nv),
            pt1_ranges: layout.limbs.iter().map(|b| b.filtered()).chain(std::iter::once(layout.seat..layout.seat + StateLayout::SEAT_LEN)).collect(),
            reference_filters: layout.limbs.iter().map(|b| (b.r(), b.rd())).collect(),
            v_s: DVec::zeros(nv),
            hm,
        };
        h.reset(&SeatMotion::at_rest(Vec3::new(0.0, 0.0, -9.81)));
        Ok(h)
    }
}

/// The PD gains of one limb: K = ω² M_jj, D = 2ζω M_jj with M_jj the joint's effective inertia
/// in the rest posture (the limb's own mass matrix, floored at `min_inertia_kg_m2`), unless the
/// parameters give the joint's value; Q_P, Q_D in the same proportion (paper eq. (10)).
fn limb_gains<'a>(params: &ControlParams, limb_model: &crate::Model, q7: &[f64; 7], dof_name: impl Fn(usize) -> &'a String) -> Result<LimbGains, HumanError> {
    let mut limb_data = limb_model.make_data();
    let m_limb = algo::crba(limb_model, &mut limb_data, &DVec::from_column_slice(q7))?;
    let w = params.natural_frequency_rad_s;
    let inertia = Vec7::from_fn(|j, _| m_limb[(j, j)].max(params.min_inertia_kg_m2));
    let mut k = inertia * (w * w);
    let mut d = inertia * (2.0 * params.damping_ratio * w);
    for j in 0..7 {
        let name = dof_name(j);
        if let Some(&v) = params.stiffness_nm_per_rad.get(name) {
            k[j] = v;
        }
        if let Some(&v) = params.damping_nms_per_rad.get(name) {
            d[j] = v;
        }
    }
    Ok(LimbGains {
        k,
        d,
        q_p: k * params.learning_p,
        q_d: d * params.learning_d,
        kappa: params.kappa_s,
        a: params.forgetting_a,
        b: params.forgetting_b,
        max_ratio: params.max_adaptive_ratio,
    })
}

impl ControlParams {
    /// Reads the `[control]` table of a body data file (empty table → defaults).
    pub fn from_table(t: &toml::Table) -> Result<Self, HumanError> {
        let p: ControlParams = toml::Value::Table(t.clone()).try_into()?;
        p.validate().map_err(|(key, why)| HumanError::Param { key, why })?;
        Ok(p)
    }
}
