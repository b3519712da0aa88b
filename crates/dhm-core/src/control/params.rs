//! Parameters of the motor controller (paper II-C), read from the `[control]` table of the
//! human's data file. Every field has a default; units are in the names.

use crate::math::{first_out_of_range, Bound, Real};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Controller parameters shared by the four limbs, with torso/neck posture gains.
///
/// Default gains: the paper tunes K and D "for a good guidance behaviour without interaction".
/// We make that rule explicit: each joint's K and D give the joint, with the effective inertia
/// `M_jj` of the limb's mass matrix in the rest posture, the natural frequency
/// `natural_frequency_rad_s` and the damping ratio `damping_ratio`: `K = ω² M_jj`,
/// `D = 2 ζ ω M_jj`. The learning weights of the adaptive part are in the same proportion,
/// `Q_P = learning_p · K`, `Q_D = learning_d · D` (paper: "in the same proportion to each other
/// as the constants of the PD controller").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControlParams {
    /// Reaction time T_r \[s\]: time constant of the PT1 filters of base motion and end-effector
    /// wrench. Default 0.1 s (the paper's full-strength pilot).
    pub reaction_time_s: Real,
    /// Strength factor scaling every torque limit. Default 1.0 (the paper's weak pilot: 0.8).
    pub strength: Real,
    /// Natural frequency ω of the limb joints' PD loop [rad/s]. Default 12 rad/s, close to the
    /// neuromuscular natural frequency of pilot models (≈ 10.5 rad/s, human.md §7).
    pub natural_frequency_rad_s: Real,
    /// Damping ratio ζ of the PD loop [-]. Default 1.0.
    pub damping_ratio: Real,
    /// Minimum effective inertia used to size K and D [kg·m²], so that the distal joints keep a
    /// usable stiffness. Default 0.01 kg·m² (K ≥ 1.4 N·m/rad at 12 rad/s). Stiffer distal
    /// joints (0.05) fight the stick grip's rotational spring in the pilot study and leave a
    /// standing grip force of ~30 N at trim.
    pub min_inertia_kg_m2: Real,
    /// Natural frequency of the reference filter that yields q̇_ref and q̈_ref [rad/s].
    /// Default 40 rad/s (lag ≈ 2/ω = 50 ms on q̇_ref).
    pub reference_filter_rad_s: Real,
    /// κ of eq. (7a): ε_track = ε + κ ε̇ \[s\]. Default 0.1 s.
    pub kappa_s: Real,
    /// Q_P = learning_p · K (eq. 9) [1/(rad²·s)]. Default 60.
    pub learning_p: Real,
    /// Q_D = learning_d · D (eq. 10) [1/(rad²)]. Default 60.
    pub learning_d: Real,
    /// a of the forgetting rate γ = a / (1 + b ‖ε_track‖) (eq. 11) [rad²·rad/(N·m)]. Default 2e-4.
    pub forgetting_a: Real,
    /// b of eq. (11) [1/rad]. Default 10.
    pub forgetting_b: Real,
    /// Bound of K_a and D_a relative to K and D: `|K_a[i,j]| ≤ r √(K_i K_j)` (parameter
    /// projection; a limit to stiffening by co-contraction) [-]. Default 3.
    pub max_adaptive_ratio: Real,
    /// Natural frequency of the torso and neck posture loops [rad/s]. Default 10 rad/s.
    pub posture_natural_frequency_rad_s: Real,
    /// Damping ratio of the torso and neck posture loops [-]. Default 1.0.
    pub posture_damping_ratio: Real,
    /// Passive joint limits: beyond its range of motion each joint meets a spring-damper of
    /// natural frequency `passive_limit_frequency_rad_s` on its rest-posture effective inertia (the
    /// ligaments and tissues; not subject to the torque limits) [rad/s]. Default 30 rad/s.
    pub passive_limit_frequency_rad_s: Real,
    /// Lowest stiffness of a passive joint limit [N·m/rad]. Default 20 N·m/rad.
    pub passive_limit_min_stiffness_nm_per_rad: Real,
    /// Per-joint stiffness K [N·m/rad] by DOF name, replacing the ω²·M_jj rule for that joint
    /// (and Q_P with it). Default: none.
    pub stiffness_nm_per_rad: BTreeMap<String, Real>,
    /// Per-joint damping D [N·m·s/rad] by DOF name, replacing 2ζω·M_jj (and Q_D). Default: none.
    pub damping_nms_per_rad: BTreeMap<String, Real>,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self {
            reaction_time_s: 0.1,
            strength: 1.0,
            natural_frequency_rad_s: 12.0,
            damping_ratio: 1.0,
            min_inertia_kg_m2: 0.01,
            reference_filter_rad_s: 40.0,
            kappa_s: 0.1,
            learning_p: 60.0,
            learning_d: 60.0,
            forgetting_a: 2e-4,
            forgetting_b: 10.0,
            max_adaptive_ratio: 3.0,
            posture_natural_frequency_rad_s: 10.0,
            posture_damping_ratio: 1.0,
            passive_limit_frequency_rad_s: 30.0,
            passive_limit_min_stiffness_nm_per_rad: 20.0,
            stiffness_nm_per_rad: BTreeMap::new(),
            damping_nms_per_rad: BTreeMap::new(),
        }
    }
}

impl ControlParams {
    /// Checks signs and finiteness; returns the name of the first bad field and why.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let nonneg = [
            ("reaction_time_s", self.reaction_time_s),
            ("kappa_s", self.kappa_s),
            ("learning_p", self.learning_p),
            ("learning_d", self.learning_d),
            ("forgetting_b", self.forgetting_b),
            ("damping_ratio", self.damping_ratio),
            ("posture_damping_ratio", self.posture_damping_ratio),
        ];
        if let Some(bad) = first_out_of_range(&nonneg, Bound::NonNegative) {
            return Err(bad);
        }
        let pos = [
            ("strength", self.strength),
            ("natural_frequency_rad_s", self.natural_frequency_rad_s),
            ("min_inertia_kg_m2", self.min_inertia_kg_m2),
            ("reference_filter_rad_s", self.reference_filter_rad_s),
            ("forgetting_a", self.forgetting_a),
            ("max_adaptive_ratio", self.max_adaptive_ratio),
            ("passive_limit_frequency_rad_s", self.passive_limit_frequency_rad_s),
            ("passive_limit_min_stiffness_nm_per_rad", self.passive_limit_min_stiffness_nm_per_rad),
            ("posture_natural_frequency_rad_s", self.posture_natural_frequency_rad_s),
        ];
        if let Some(bad) = first_out_of_range(&pos, Bound::Positive) {
            return Err(bad);
        }
        for (k, v) in self.stiffness_nm_per_rad.iter().chain(&self.damping_nms_per_rad) {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(("stiffness_nm_per_rad / damping_nms_per_rad", format!("joint '{k}': must be finite and ≥ 0, got {v}")));
            }
        }
        Ok(())
    }
}
