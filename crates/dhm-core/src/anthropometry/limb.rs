//! The four 7-DOF limbs of the built-in human and where each is in the model.

use super::data::JOINT_NAMES;
use crate::math::Real;
use crate::model::{BodyId, FrameId};
use serde::{Deserialize, Serialize};

/// One of the four 7-DOF limbs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Limb {
    /// Right arm (`r_shoulder_1` … `r_hand`).
    RightArm,
    /// Left arm.
    LeftArm,
    /// Right leg (`r_hip_1` … `r_foot`).
    RightLeg,
    /// Left leg.
    LeftLeg,
}

impl Limb {
    /// All four, in q order.
    pub const ALL: [Limb; 4] = [Limb::RightArm, Limb::LeftArm, Limb::RightLeg, Limb::LeftLeg];
    /// `"r_"` or `"l_"`.
    pub fn prefix(self) -> &'static str {
        match self {
            Limb::RightArm | Limb::RightLeg => "r_",
            Limb::LeftArm | Limb::LeftLeg => "l_",
        }
    }
    /// True for the arms.
    pub fn is_arm(self) -> bool {
        matches!(self, Limb::RightArm | Limb::LeftArm)
    }
    /// +1 for the right side, −1 for the left (the mirroring of axes and of the natural posture).
    pub fn side_sign(self) -> Real {
        match self {
            Limb::RightArm | Limb::RightLeg => 1.0,
            Limb::LeftArm | Limb::LeftLeg => -1.0,
        }
    }
    /// Name of the limb's first (root) body: `r_shoulder_1`, `l_shoulder_1`, `r_hip_1`, `l_hip_1`.
    pub fn root_body_name(self) -> String {
        format!("{}{}", self.prefix(), if self.is_arm() { "shoulder_1" } else { "hip_1" })
    }
    /// Name of the end-effector frame: `r_grip`, `l_grip`, `r_sole`, `l_sole`.
    pub fn tip_frame_name(self) -> String {
        format!("{}{}", self.prefix(), if self.is_arm() { "grip" } else { "sole" })
    }
    /// Name of the frame at the limb's base joint centre: `r_shoulder`, …, `l_hip`.
    pub fn base_frame_name(self) -> String {
        format!("{}{}", self.prefix(), if self.is_arm() { "shoulder" } else { "hip" })
    }
    /// The limb's 7 DOF names in q order.
    pub fn dof_names(self) -> [String; 7] {
        let j = if self.is_arm() { &JOINT_NAMES[6..13] } else { &JOINT_NAMES[13..20] };
        std::array::from_fn(|i| format!("{}{}", self.prefix(), j[i]))
    }
}

/// Where a limb is in the model.
#[derive(Clone, Debug, PartialEq)]
pub struct LimbChain {
    /// Which limb.
    pub limb: Limb,
    /// Its root body (use with [`Model::subtree`](crate::Model::subtree) for the limb alone).
    pub root_body: BodyId,
    /// The end-effector frame (`r_grip`, …).
    pub tip_frame: FrameId,
    /// The frame at the base joint centre (`r_shoulder`, …), fixed to the thorax or pelvis.
    pub base_frame: FrameId,
    /// The 7 DOF indices in q, proximal first.
    pub dofs: [usize; 7],
}
