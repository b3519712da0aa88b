//! The cockpit: layout (seat, pelvis attachment, stick, rest poses, eye point), the centre
//! stick with its cable pulls (paper eqs. (14a–d)); the hand holds the stick with the generic
//! grip spring-damper ([`crate::coupling::Grip`], parameters from the layout's `[grip]`).
//!
//! # Frames
//! * `body`: the aircraft body frame, FRD at the aircraft's cg (the `aircraft` crate's).
//! * `seat`: origin at the seat reference point (SRP), human axes (x forward, y left, z up)
//!   parallel to the aircraft's axes; `body_from_seat` (see [`crate::frames`]).
//! * `pelvis`: the human's root frame, rigidly attached: `seat_from_pelvis`.
//! * the seat back and harness hold the thorax fore and aft ([`restraint`]).
//! * `stick_mount`: at the stick pivot, parallel to `seat`; `stick_shaft`: turns with the
//!   stick, shaft along +z; `stick_grip`: the grip frame on the shaft at the grip point, the
//!   pose the right hand's `r_grip` frame is coupled to (see [`stick`], [`crate::coupling::grip`]).
//!
//! The layout is data: [`CockpitLayout::builtin`] parses the embedded
//! `data/cockpit_centre_stick.toml`, whose comments give the reasoning behind every number.

pub mod forces;
pub mod restraint;
pub mod stick;

pub use forces::{pull_up, PullUp, StickForces};
pub use restraint::{Restraint, RestraintParams};
pub use stick::{Stick, StickInputs, StickLimits, StickParams, StickRates, StickState, StickTrim, TrimDevice};

use crate::coupling::{GripError, GripParams};
use crate::frames;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use serde::Deserialize;
use std::path::Path;

/// The built-in cockpit file.
pub const CENTRE_STICK_TOML: &str = include_str!("../../data/cockpit_centre_stick.toml");

/// Errors of the cockpit (a malformed layout file, bad parameters, bad inputs).
#[derive(Debug, thiserror::Error)]
pub enum CockpitError {
    /// The file could not be read.
    #[error("cockpit file {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML did not parse or did not match the schema (the parser's error has the line and
    /// the key).
    #[error("cockpit file {origin}: {source}")]
    Parse {
        /// Where the text came from.
        origin: String,
        /// The parser's error (boxed to keep the error small).
        source: Box<toml::de::Error>,
    },
    /// A value is out of its valid range.
    #[error("cockpit {key}: {why}")]
    Invalid {
        /// The key (`stick.length_m`, …).
        key: String,
        /// What is wrong.
        why: String,
    },
    /// The `[grip]` table's parameters are out of range.
    #[error("cockpit {0}")]
    Grip(#[from] GripError),
}

/// A pose given in the seat frame: `seat_from_x`.
pub type PoseInSeat = Isometry3<f64>;

/// The cockpit layout in SI units (parsed from a data file).
#[derive(Debug, Clone, PartialEq)]
pub struct CockpitLayout {
    /// Name of the layout.
    pub name: String,
    /// Seat reference point in the aircraft body frame (FRD, m, relative to the cg).
    pub srp_in_body: Vector3<f64>,
    /// Pose of the pelvis frame in the seat frame (`seat_from_pelvis`).
    pub seat_from_pelvis: PoseInSeat,
    /// Pilot eye point in the seat frame (m).
    pub eye_in_seat: Vector3<f64>,
    /// The stick's geometry and dynamic parameters.
    pub stick: StickParams,
    /// The parameters of the grip that holds the right hand to the stick.
    pub grip: GripParams,
    /// The seat back's and harness's parameters.
    pub restraint: RestraintParams,
    /// Rest pose of the left hand's `l_grip` frame in the seat frame.
    pub seat_from_left_hand_rest: PoseInSeat,
    /// Rest pose of the right foot's `r_sole` frame in the seat frame.
    pub seat_from_right_foot_rest: PoseInSeat,
    /// Rest pose of the left foot's `l_sole` frame in the seat frame.
    pub seat_from_left_foot_rest: PoseInSeat,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLayout {
    name: String,
    seat: RawSeat,
    pelvis: RawPose,
    eye: RawPoint,
    stick: RawStick,
    grip: GripParams,
    #[serde(default)]
    restraint: RestraintParams,
    left_hand: RawPose,
    right_foot: RawPose,
    left_foot: RawPose,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSeat {
    reference_point_in_body_m: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPose {
    position_in_seat_m: [f64; 3],
    rpy_in_seat_deg: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    position_in_seat_m: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStick {
    pivot_in_seat_m: [f64; 3],
    length_m: f64,
    grip_rpy_in_shaft_deg: [f64; 3],
    cable_gearing: f64,
    inertia_aileron_kg_m2: f64,
    inertia_elevator_kg_m2: f64,
    damping_aileron_nms_per_rad: f64,
    damping_elevator_nms_per_rad: f64,
    mass_kg: f64,
    cg_from_pivot_m: f64,
    end_stop_stiffness_nm_per_rad: f64,
    end_stop_damping_nms_per_rad: f64,
    #[serde(default)]
    trim_device: stick::TrimDevice,
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn check_finite3(key: &str, a: &[f64; 3]) -> Result<(), CockpitError> {
    if a.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(CockpitError::Invalid { key: key.into(), why: format!("must be finite, got {a:?}") })
    }
}

fn pose(section: &str, p: &RawPose) -> Result<PoseInSeat, CockpitError> {
    check_finite3(&format!("{section}.position_in_seat_m"), &p.position_in_seat_m)?;
    check_finite3(&format!("{section}.rpy_in_seat_deg"), &p.rpy_in_seat_deg)?;
    Ok(frames::pose_from_xyz_rpy(&v3(p.position_in_seat_m), &v3(p.rpy_in_seat_deg).map(f64::to_radians)))
}

impl CockpitLayout {
    /// The built-in centre-stick layout (`data/cockpit_centre_stick.toml`).
    pub fn builtin() -> CockpitLayout {
        // The embedded file is tested (tests/cockpit.rs); failing here is a broken build.
        #[allow(clippy::expect_used)]
        Self::parse(CENTRE_STICK_TOML, "data/cockpit_centre_stick.toml").expect("built-in cockpit file is valid")
    }

    /// Parses a layout from TOML text.
    pub fn from_toml_str(text: &str) -> Result<CockpitLayout, CockpitError> {
        Self::parse(text, "<string>")
    }

    /// Reads and parses a layout file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<CockpitLayout, CockpitError> {
        let path = path.as_ref();
        let text = dhm_core::files::read_text(path).map_err(|source| CockpitError::Io { path: path.display().to_string(), source })?;
        Self::parse(&text, &path.display().to_string())
    }

    fn parse(text: &str, origin: &str) -> Result<CockpitLayout, CockpitError> {
        let raw: RawLayout = toml::from_str(text).map_err(|source| CockpitError::Parse { origin: origin.into(), source: Box::new(source) })?;
        check_finite3("seat.reference_point_in_body_m", &raw.seat.reference_point_in_body_m)?;
        check_finite3("eye.position_in_seat_m", &raw.eye.position_in_seat_m)?;
        let s = &raw.stick;
        check_finite3("stick.pivot_in_seat_m", &s.pivot_in_seat_m)?;
        check_finite3("stick.grip_rpy_in_shaft_deg", &s.grip_rpy_in_shaft_deg)?;
        let stick = StickParams {
            pivot_in_seat: v3(s.pivot_in_seat_m),
            length_m: s.length_m,
            shaft_from_grip_rotation: UnitQuaternion::from_euler_angles(
                s.grip_rpy_in_shaft_deg[0].to_radians(),
                s.grip_rpy_in_shaft_deg[1].to_radians(),
                s.grip_rpy_in_shaft_deg[2].to_radians(),
            ),
            cable_gearing: s.cable_gearing,
            inertia_kg_m2: [s.inertia_aileron_kg_m2, s.inertia_elevator_kg_m2],
            damping_nms_per_rad: [s.damping_aileron_nms_per_rad, s.damping_elevator_nms_per_rad],
            mass_kg: s.mass_kg,
            cg_from_pivot_m: s.cg_from_pivot_m,
            end_stop_stiffness_nm_per_rad: s.end_stop_stiffness_nm_per_rad,
            end_stop_damping_nms_per_rad: s.end_stop_damping_nms_per_rad,
            trim_device: s.trim_device,
        };
        stick.validate()?;
        raw.grip.validate()?;
        raw.restraint.validate()?;
        Ok(CockpitLayout {
            name: raw.name,
            srp_in_body: v3(raw.seat.reference_point_in_body_m),
            seat_from_pelvis: pose("pelvis", &raw.pelvis)?,
            eye_in_seat: v3(raw.eye.position_in_seat_m),
            stick,
            grip: raw.grip,
            restraint: raw.restraint,
            seat_from_left_hand_rest: pose("left_hand", &raw.left_hand)?,
            seat_from_right_foot_rest: pose("right_foot", &raw.right_foot)?,
            seat_from_left_foot_rest: pose("left_foot", &raw.left_foot)?,
        })
    }

    /// `body_from_seat`: the seat frame in the aircraft body frame (FRD at the cg).
    pub fn body_from_seat(&self) -> Isometry3<f64> {
        frames::body_from_human_axes_at(&self.srp_in_body)
    }

    /// `body_from_pelvis`: the pelvis frame in the aircraft body frame.
    pub fn body_from_pelvis(&self) -> Isometry3<f64> {
        self.body_from_seat() * self.seat_from_pelvis
    }

    /// `pelvis_from_seat`: the inverse of the rigid attachment.
    pub fn pelvis_from_seat(&self) -> Isometry3<f64> {
        self.seat_from_pelvis.inverse()
    }

    /// The pelvis origin in the aircraft body frame (FRD, m): the point at which to evaluate
    /// the aircraft's seat motion (`aircraft::Aircraft::seat_motion`).
    pub fn pelvis_origin_in_body(&self) -> Vector3<f64> {
        self.body_from_pelvis().translation.vector
    }

    /// The pilot eye point in the aircraft body frame (FRD, m).
    pub fn eye_in_body(&self) -> Vector3<f64> {
        (self.body_from_seat() * Point3::from(self.eye_in_seat)).coords
    }

    /// A pose given in the seat frame, expressed in the pelvis frame (`pelvis_from_x`), as the
    /// human's IK targets are.
    pub fn in_pelvis(&self, seat_from_x: &PoseInSeat) -> Isometry3<f64> {
        self.pelvis_from_seat() * seat_from_x
    }

    /// The aircraft's seat motion (body axes, FRD, evaluated at the pelvis origin) re-expressed
    /// in the pelvis frame's axes, as the human's base motion needs it.
    pub fn seat_motion_in_pelvis(&self, seat: &aircraft::SeatMotion) -> PelvisMotion {
        // pelvis_from_body rotation = (body_from_pelvis)^-1.
        let r = self.body_from_pelvis().rotation.inverse();
        PelvisMotion { specific_force: r * seat.specific_force_body, omega: r * seat.omega_body, omega_dot: r * seat.omega_dot_body }
    }
}

/// The motion of the pelvis (which is rigidly attached to the seat), in pelvis axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PelvisMotion {
    /// Specific force (proper acceleration, what an accelerometer reads) at the pelvis origin,
    /// pelvis axes (m/s²). About (0, 0, +9.81) rotated by the recline in level flight.
    pub specific_force: Vector3<f64>,
    /// Angular velocity of the pelvis (= the aircraft's), pelvis axes (rad/s).
    pub omega: Vector3<f64>,
    /// Angular acceleration, pelvis axes (rad/s²).
    pub omega_dot: Vector3<f64>,
}

impl CockpitLayout {
    /// The stick's grip frame in the pelvis frame (`pelvis_from_grip`): the right hand's
    /// reference pose for the IK when the stick is at `(φ*_ail, φ*_ele)`.
    pub fn pelvis_from_stick_grip(&self, stick: &Stick, aileron_rad: f64, elevator_rad: f64) -> Isometry3<f64> {
        self.pelvis_from_seat() * stick.seat_from_grip(aileron_rad, elevator_rad)
    }

    /// The stick's grip frame in the aircraft body frame (`body_from_grip`).
    pub fn body_from_stick_grip(&self, stick: &Stick, aileron_rad: f64, elevator_rad: f64) -> Isometry3<f64> {
        self.body_from_seat() * stick.seat_from_grip(aileron_rad, elevator_rad)
    }
}
