//! [`IkSettings`]: every weight, tolerance and margin of the limb IK, with units and defaults,
//! loadable from TOML (the `[ik]` table of the human's data file).

use super::stm::StmVariant;
use super::IkError;
use crate::math::{first_out_of_range, Bound, Real};
use serde::{Deserialize, Serialize};

/// Which bounded least-squares (box-QP) solver runs each IK iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum QpBackend {
    /// Clarabel's interior-point solver (the reference backend), built once and updated in place.
    Clarabel,
    /// The dedicated dense primal active-set solver of [`crate::ik::qp::ActiveSetQp`] (checked
    /// against Clarabel in the tests); the default, being about 20× faster on these 7-variable QPs.
    #[default]
    ActiveSet,
}

/// Parameters of the limb IK (paper eqs. 1–5). All fields have defaults; a TOML table may set
/// any subset (unknown keys are an error).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IkSettings {
    /// w1, weight of the position rows [1/m]. Default 1.0.
    pub position_weight: Real,
    /// w2, weight of the orientation rows (quaternion difference, eq. 5) \[1\]. A quaternion
    /// difference of norm ε is an angle of about 2ε. Default 0.3 (1 rad ≈ 15 cm of position).
    pub orientation_weight: Real,
    /// λ, damping of the joint step Δq per iteration [1/rad]. Default 0.01.
    pub damping: Real,
    /// w3, weight of the nullspace posture row P·q_guess [1/rad]. Default 0.01.
    pub posture_weight: Real,
    /// Damping of the nullspace projector P = Σ μ²/(σᵢ²+μ²) vᵢvᵢᵀ of the weighted
    /// [w1 J_pos; w2 J_or] (its SVD), μ in the same units as σ. μ → 0 gives I − J⁺J.
    /// Default 1e-5.
    pub nullspace_damping: Real,
    /// Position tolerance of convergence \[m\]. Default 1e-4 (0.1 mm).
    pub position_tolerance: Real,
    /// Orientation tolerance of convergence (rotation angle between target and reached) \[rad\].
    /// Default 1e-4 (0.1 mrad).
    pub orientation_tolerance: Real,
    /// Optional extra convergence condition \[rad\]: also iterate until the largest joint step is
    /// below this, so the posture settles in the same call (unless the call had to finish
    /// without the posture row, module doc of [`crate::ik`]). `None` (default): stop as soon as
    /// the pose is within tolerance, as the paper does; the posture then settles over calls.
    pub posture_tolerance: Option<Real>,
    /// Iteration limit (QP solves per call). Default 50.
    pub max_iterations: usize,
    /// Trust region: largest change of any joint in one iteration \[rad\]. Default 0.3.
    pub max_step: Real,
    /// Stall detection: a step whose largest entry is below this (or three iterations that each
    /// improve the weighted pose cost by less than 0.1 %), without convergence, ends the
    /// call with [`IkStatus::OutOfReach`](super::IkStatus::OutOfReach) \[rad\]; the first such
    /// stall with the posture row on continues without it (module doc of [`crate::ik`]).
    /// Default 1e-6.
    pub stall_tolerance: Real,
    /// Largest accepted deviation of the target quaternion's norm from 1 \[1\]; within it the
    /// quaternion is normalised, beyond it the call is an error. Default 1e-6.
    pub quaternion_norm_tolerance: Real,
    /// Minimum distance of the elbow and forearm segment (elbow → wrist joint centre) to the
    /// torso prism, standing for the limb's radius \[m\]. Default 0.03.
    pub collision_margin: Real,
    /// A collision constraint row is added to the QP when the segment is closer than this to
    /// the prism \[m\]. Default 0.15.
    pub collision_activation_distance: Real,
    /// Which Soechting–Flanders coefficient set gives the arms' natural posture.
    /// Default `pointing_in_the_dark`.
    pub stm_variant: StmVariant,
    /// The regression subjects' arm length (upper arm + forearm) the STM inputs are scaled to
    /// \[m\]: R_stm = R · L_ref / (L_upper + L_fore). Default 0.60 (human.md §5.2).
    pub stm_reference_arm_length: Real,
    /// Comfortable ankle posture of the legs' q_guess, [ankle_flex, ankle_inv] \[rad\]; the knee
    /// axial rotation is pulled to 0. Default [0, 0].
    pub leg_ankle_posture: [Real; 2],
    /// The QP solver. Default `active_set`.
    pub qp_backend: QpBackend,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            position_weight: 1.0,
            orientation_weight: 0.3,
            damping: 0.01,
            posture_weight: 0.01,
            nullspace_damping: 1e-5,
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-4,
            posture_tolerance: None,
            max_iterations: 50,
            max_step: 0.3,
            stall_tolerance: 1e-6,
            quaternion_norm_tolerance: 1e-6,
            collision_margin: 0.03,
            collision_activation_distance: 0.15,
            stm_variant: StmVariant::PointingInTheDark,
            stm_reference_arm_length: 0.60,
            leg_ankle_posture: [0.0, 0.0],
            qp_backend: QpBackend::default(),
        }
    }
}

impl IkSettings {
    /// Parses the settings from the *contents* of a TOML table (`position_weight = 1.0` …).
    pub fn from_toml_str(s: &str) -> Result<Self, IkError> {
        let settings: Self = toml::from_str(s)?;
        settings.validate()?;
        Ok(settings)
    }

    /// From an already parsed `[ik]` table (an empty table gives the defaults).
    pub fn from_table(t: &toml::Table) -> Result<Self, IkError> {
        let settings: Self = toml::Value::Table(t.clone()).try_into()?;
        settings.validate()?;
        Ok(settings)
    }

    /// Parses the `[ik]` table of a whole data file (other tables are ignored; a file without
    /// `[ik]` gives the defaults).
    pub fn from_data_file_str(s: &str) -> Result<Self, IkError> {
        #[derive(Deserialize)]
        struct File {
            #[serde(default)]
            ik: IkSettings,
        }
        let f: File = toml::from_str(s)?;
        f.ik.validate()?;
        Ok(f.ik)
    }

    /// Checks signs and finiteness of every field.
    pub fn validate(&self) -> Result<(), IkError> {
        let positive = [
            ("position_weight", self.position_weight),
            ("orientation_weight", self.orientation_weight),
            ("damping", self.damping),
            ("position_tolerance", self.position_tolerance),
            ("orientation_tolerance", self.orientation_tolerance),
            ("max_step", self.max_step),
            ("quaternion_norm_tolerance", self.quaternion_norm_tolerance),
            ("stm_reference_arm_length", self.stm_reference_arm_length),
            ("nullspace_damping", self.nullspace_damping),
        ];
        let non_negative = [
            ("posture_weight", self.posture_weight),
            ("stall_tolerance", self.stall_tolerance),
            ("collision_margin", self.collision_margin),
            ("collision_activation_distance", self.collision_activation_distance),
            ("posture_tolerance", self.posture_tolerance.unwrap_or(0.0)),
            ("leg_ankle_posture[0]", self.leg_ankle_posture[0].abs()),
            ("leg_ankle_posture[1]", self.leg_ankle_posture[1].abs()),
        ];
        let bad = first_out_of_range(&positive, Bound::Positive).or_else(|| first_out_of_range(&non_negative, Bound::NonNegative));
        if let Some((name, why)) = bad {
            return Err(IkError::Settings { key: name, why });
        }
        if self.max_iterations == 0 {
            return Err(IkError::Settings { key: "max_iterations", why: "must be >= 1, got 0".into() });
        }
        Ok(())
    }
}
