//! The grip: a stiff 6-DOF spring-damper between a limb's grasp frame (on a hand or a foot)
//! and the grip frame of a handle the limb holds (a stick, a lever, a wheel, a pedal). In the
//! pilot study its wrench is the paper's `f¹, m¹` (Fig. 5) between the hand and the stick.
//!
//! # Law
//! Both frames are given in one common frame `C` (pose `C_from_frame`, linear velocity of the
//! origin and angular velocity, all in `C` axes; the seat or the pelvis frame serve, since
//! only relative motion enters). With `p_h, p_s` the origins of the hand's and the handle's
//! frames and `R_h, R_s` their orientations:
//! * position error `e_p = p_s − p_h`, rotation error `e_r = R_h log(R_hᵀ R_s)` (the rotation
//!   vector that turns the hand onto the handle, in `C` axes);
//! * on the hand, at its grip point: `f_h = k_t e_p + c_t (v_s − v_h)`,
//!   `m_h = k_r e_r + c_r (ω_s − ω_h)`;
//! * on the handle, at its grip point: `f_s = −f_h`, `m_s = −m_h + (p_s − p_h) × f_h`, so that
//!   the two wrenches are equal and opposite about any point (momentum is conserved).
//!
//! # Parameters and the step-size check
//! Defaults (also the cockpit file's `[grip]`): `k_t = 2·10⁴ N/m`, `c_t = 140 N s/m`,
//! `k_r = 50 N m/rad`, `c_r = 0.31 N m s/rad`. With the hand's mass 0.49 kg the translational
//! natural frequency is `√(k_t/m) = 202 rad/s` (32 Hz), about ten times the arm's controlled
//! dynamics; with the hand's inertia about the grip (~1·10⁻³ kg m²) the rotational one is
//! 224 rad/s; damping ratios ≈ 0.7. The largest eigenvalue magnitude times the step,
//! `|λ| dt ≈ 0.2–0.25` at dt = 1 ms, lies well inside classical RK4's stability region (≈ 2.8
//! on the real and imaginary axes); [`GripParams::check_step`] computes it. The same bound
//! holds for the handle's side: a host that integrates a light handle explicitly needs
//! `√(k_t/m_handle) dt` small too.

use dhm_core::math::{first_out_of_range, Bound};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use serde::Deserialize;

/// A grip parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {why}")]
pub struct GripError {
    /// The parameter (`grip.translational_stiffness_n_per_m`, `grip step check`, …).
    pub key: String,
    /// What is wrong.
    pub why: String,
}

/// Pose and velocity of a frame in a common frame `C`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameMotion {
    /// `C_from_frame`.
    pub pose: Isometry3<f64>,
    /// Velocity of the frame's origin, `C` axes (m/s).
    pub linear_velocity: Vector3<f64>,
    /// Angular velocity, `C` axes (rad/s).
    pub angular_velocity: Vector3<f64>,
}

impl FrameMotion {
    /// A frame at rest.
    pub fn at_rest(pose: Isometry3<f64>) -> Self {
        Self { pose, linear_velocity: Vector3::zeros(), angular_velocity: Vector3::zeros() }
    }
}

/// Stiffness and damping of the grip (a cockpit file's `[grip]` table).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripParams {
    /// `k_t` (N/m). Default 2·10⁴.
    pub translational_stiffness_n_per_m: f64,
    /// `c_t` (N s/m). Default 140.
    pub translational_damping_ns_per_m: f64,
    /// `k_r` (N m/rad). Default 50.
    pub rotational_stiffness_nm_per_rad: f64,
    /// `c_r` (N m s/rad). Default 0.31.
    pub rotational_damping_nms_per_rad: f64,
}

impl Default for GripParams {
    fn default() -> Self {
        Self {
            translational_stiffness_n_per_m: 2.0e4,
            translational_damping_ns_per_m: 140.0,
            rotational_stiffness_nm_per_rad: 50.0,
            rotational_damping_nms_per_rad: 0.31,
        }
    }
}

/// The outcome of [`GripParams::check_step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripStepCheck {
    /// `√(k_t/m)` (rad/s).
    pub translational_frequency_rad_s: f64,
    /// `c_t / (2 √(k_t m))`.
    pub translational_damping_ratio: f64,
    /// `√(k_r/I)` (rad/s).
    pub rotational_frequency_rad_s: f64,
    /// `c_r / (2 √(k_r I))`.
    pub rotational_damping_ratio: f64,
    /// The largest `|λ| dt` of the two oscillators.
    pub max_lambda_dt: f64,
}

/// `|λ|` of the fastest eigenvalue of `m ẍ + c ẋ + k x = 0`.
fn max_eigen_magnitude(k: f64, c: f64, m: f64) -> f64 {
    let w = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    if z <= 1.0 {
        w
    } else {
        w * (z + (z * z - 1.0).sqrt())
    }
}

/// `|λ| dt` below which a fixed RK4 step is accepted (RK4's region reaches ≈ 2.8 on both axes).
pub const RK4_LAMBDA_DT_LIMIT: f64 = 2.5;

impl GripParams {
    /// Checks the ranges (finite, > 0).
    pub fn validate(&self) -> Result<(), GripError> {
        let fields = [
            ("translational_stiffness_n_per_m", self.translational_stiffness_n_per_m),
            ("translational_damping_ns_per_m", self.translational_damping_ns_per_m),
            ("rotational_stiffness_nm_per_rad", self.rotational_stiffness_nm_per_rad),
            ("rotational_damping_nms_per_rad", self.rotational_damping_nms_per_rad),
        ];
        match first_out_of_range(&fields, Bound::Positive) {
            Some((k, why)) => Err(GripError { key: format!("grip.{k}"), why }),
            None => Ok(()),
        }
    }

    /// Frequencies, damping ratios and `|λ| dt` of the grip acting on a hand of mass
    /// `hand_mass_kg` and inertia `hand_inertia_kg_m2` (about the grip), with an error if the
    /// step `dt` is too long for RK4 ([`RK4_LAMBDA_DT_LIMIT`]).
    pub fn check_step(&self, dt: f64, hand_mass_kg: f64, hand_inertia_kg_m2: f64) -> Result<GripStepCheck, GripError> {
        if !(dt > 0.0 && hand_mass_kg > 0.0 && hand_inertia_kg_m2 > 0.0) {
            return Err(GripError {
                key: "grip step check".into(),
                why: format!("dt, mass and inertia must be > 0 (got {dt}, {hand_mass_kg}, {hand_inertia_kg_m2})"),
            });
        }
        let (kt, ct, kr, cr) = (
            self.translational_stiffness_n_per_m,
            self.translational_damping_ns_per_m,
            self.rotational_stiffness_nm_per_rad,
            self.rotational_damping_nms_per_rad,
        );
        let check = GripStepCheck {
            translational_frequency_rad_s: (kt / hand_mass_kg).sqrt(),
            translational_damping_ratio: ct / (2.0 * (kt * hand_mass_kg).sqrt()),
            rotational_frequency_rad_s: (kr / hand_inertia_kg_m2).sqrt(),
            rotational_damping_ratio: cr / (2.0 * (kr * hand_inertia_kg_m2).sqrt()),
            max_lambda_dt: dt * max_eigen_magnitude(kt, ct, hand_mass_kg).max(max_eigen_magnitude(kr, cr, hand_inertia_kg_m2)),
        };
        if check.max_lambda_dt >= RK4_LAMBDA_DT_LIMIT {
            return Err(GripError {
                key: "grip".into(),
                why: format!(
                    "|lambda| dt = {:.3} at dt = {dt} s exceeds the RK4 limit {RK4_LAMBDA_DT_LIMIT}; reduce the stiffness or the step",
                    check.max_lambda_dt
                ),
            });
        }
        Ok(check)
    }
}

/// The grip wrench: on the hand (or foot) and, equal and opposite, on the handle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripWrench {
    /// Name of the frame whose axes the vectors are given in (`"seat"`, `"pelvis"`, …).
    pub frame: &'static str,
    /// `f¹`: force on the hand at the hand's grip point (N).
    pub force_on_hand: Vector3<f64>,
    /// `m¹`: torque on the hand about the hand's grip point (N m).
    pub torque_on_hand: Vector3<f64>,
    /// Force on the handle at the handle's grip point (N), `−f¹`.
    pub force_on_handle: Vector3<f64>,
    /// Torque on the handle about the handle's grip point (N m).
    pub torque_on_handle: Vector3<f64>,
}

impl GripWrench {
    /// The same wrench in the axes of another frame `B`, given `R_B_from_C`.
    pub fn rotated(&self, b_from_c: &UnitQuaternion<f64>, frame: &'static str) -> GripWrench {
        GripWrench {
            frame,
            force_on_hand: b_from_c * self.force_on_hand,
            torque_on_hand: b_from_c * self.torque_on_hand,
            force_on_handle: b_from_c * self.force_on_handle,
            torque_on_handle: b_from_c * self.torque_on_handle,
        }
    }
}

/// The spring-damper that holds a limb to a handle (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Grip {
    /// Stiffness and damping.
    pub params: GripParams,
}

impl Grip {
    /// A grip with the given parameters.
    pub fn new(params: GripParams) -> Result<Grip, GripError> {
        params.validate()?;
        Ok(Grip { params })
    }

    /// The wrench between the hand's grip frame and the handle's grip frame, both given in the
    /// common frame named `frame` (module doc).
    pub fn wrench(&self, hand: &FrameMotion, handle: &FrameMotion, frame: &'static str) -> GripWrench {
        let p = &self.params;
        let dp = handle.pose.translation.vector - hand.pose.translation.vector;
        let dv = handle.linear_velocity - hand.linear_velocity;
        let hand_from_handle = hand.pose.rotation.inverse() * handle.pose.rotation;
        let e_r = hand.pose.rotation * hand_from_handle.scaled_axis();
        let dw = handle.angular_velocity - hand.angular_velocity;
        let f_h = dp * p.translational_stiffness_n_per_m + dv * p.translational_damping_ns_per_m;
        let m_h = e_r * p.rotational_stiffness_nm_per_rad + dw * p.rotational_damping_nms_per_rad;
        GripWrench { frame, force_on_hand: f_h, torque_on_hand: m_h, force_on_handle: -f_h, torque_on_handle: -m_h + dp.cross(&f_h) }
    }
}
