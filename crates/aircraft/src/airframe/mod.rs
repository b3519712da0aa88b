//! Airframe data: geometry, mass and inertia, aerodynamic derivatives, propulsion, control
//! limits and hinge-moment data — loaded from TOML, converted to SI at load.
//!
//! # File format
//!
//! A dimensional quantity is a table `{ value = 174.0, unit = "ft2" }`; a range is
//! `{ min = -28.0, max = 23.0, unit = "deg" }`. A bare number where a unit is needed is a
//! [`AircraftError::MissingUnit`]; an unknown or wrong-dimension unit is
//! [`AircraftError::BadUnit`]; unknown keys are rejected ([`AircraftError::Parse`]). The
//! non-dimensional derivatives of `[aero]` and `[hinge]` are per `derivative_unit`
//! (`"1/rad"` or `"1/deg"`). The built-in file `data/airplane_a.toml` documents every number and
//! every choice made where the sources disagree.
//!
//! Accepted units: length `m, ft, in`; area `m2, ft2` (also `m^2, ft^2`); mass `kg, slug, lb`;
//! inertia `kg*m2, slug*ft2`; angle `rad, deg`; force `N, lbf`; speed `m/s, ft/s, kt`.

use crate::error::AircraftError;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};
use std::path::Path;

mod file;

/// The built-in Airplane A data file (embedded).
pub const AIRPLANE_A_TOML: &str = include_str!("../../data/airplane_a.toml");

/// Minimum airspeed accepted by the aerodynamic model, and the floor of the airspeed that
/// propulsion divides by (m/s).
pub const MIN_AIRSPEED_MPS: f64 = 1.0;

/// A closed interval `[min, max]` in SI units (rad or N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

impl Limits {
    /// Whether `x` lies in the interval, with an absolute tolerance `tol`.
    pub fn contains(&self, x: f64, tol: f64) -> bool {
        x >= self.min - tol && x <= self.max + tol
    }
    /// `x` clamped to the interval.
    pub fn clamp(&self, x: f64) -> f64 {
        x.clamp(self.min, self.max)
    }
}

/// The flight condition the derivatives were tabulated at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceCondition {
    /// Altitude (m).
    pub altitude_m: f64,
    /// True airspeed (m/s).
    pub airspeed_mps: f64,
}

/// Wing reference geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Wing reference area S (m²).
    pub wing_area_m2: f64,
    /// Wing span b (m).
    pub span_m: f64,
    /// Mean aerodynamic chord c̄ (m).
    pub chord_m: f64,
}

/// Mass and inertia about the cg (the body origin), body axes FRD.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// Mass m (kg).
    pub mass_kg: f64,
    /// Inertia tensor about the cg in body axes (kg·m²); `I[(0,2)] = I[(2,0)] = −Ixz`.
    pub inertia_kg_m2: Matrix3<f64>,
}

/// How the drag coefficient is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DragModel {
    /// `CD = cd0 + k_induced · CL_s² + cd_de · |δe|`, with the static lift coefficient
    /// `CL_s = cl0 + cl_alpha α + cl_de δe` (rate terms excluded, so that CD is linear in α̇).
    Polar,
    /// `CD = cd0 + cd_alpha α + cd_de δe` (Table B1 form).
    Linear,
}

/// Non-dimensional aerodynamic derivatives (per rad), stability axes, rates scaled with
/// c̄/(2V) (pitch, α̇) and b/(2V) (roll, yaw). Field `x_y` is ∂C_x/∂y; `de, da, dr` are the
/// elevator, aileron and rudder angles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct AeroCoefficients {
    /// Drag model used.
    pub drag_model: DragModel,
    pub cd0: f64,
    /// Induced-drag factor k of the polar.
    pub k_induced: f64,
    pub cd_alpha: f64,
    pub cd_de: f64,
    pub cl0: f64,
    pub cl_alpha: f64,
    pub cl_alpha_dot: f64,
    pub cl_q: f64,
    pub cl_de: f64,
    pub cm0: f64,
    pub cm_alpha: f64,
    pub cm_alpha_dot: f64,
    pub cm_q: f64,
    pub cm_de: f64,
    pub cy_beta: f64,
    pub cy_p: f64,
    pub cy_r: f64,
    pub cy_da: f64,
    pub cy_dr: f64,
    pub cl_beta: f64,
    pub cl_p: f64,
    pub cl_r: f64,
    pub cl_da: f64,
    pub cl_dr: f64,
    pub cn_beta: f64,
    pub cn_p: f64,
    pub cn_r: f64,
    pub cn_da: f64,
    pub cn_dr: f64,
}

/// How the thrust depends on the airspeed at a fixed throttle (`[propulsion] model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PropulsionModel {
    /// A propeller at constant power: `T · u_a = T_set · V_ref` (u_a the airspeed along body x),
    /// so `∂T/∂u = −T/u_a`, Roskam's `C_Tx_u = −3 C_Tx1` for Airplane A. The thrust setting
    /// `T_set` is the thrust at the reference airspeed `V_ref`; the thrust is clamped to the
    /// thrust range.
    #[default]
    ConstantPower,
    /// The thrust equals the setting at every airspeed (`C_Tx_u = −2 C_Tx1`), the paper's model.
    ConstantThrust,
}

/// Propulsion: thrust along body +x through the cg, propeller torque `torque_sign · C_q · T`
/// about body x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Propulsion {
    /// How the thrust varies with airspeed at a fixed setting.
    pub model: PropulsionModel,
    /// `V_ref` (m/s): the true airspeed at which a thrust setting gives its own value in thrust
    /// ([`PropulsionModel::ConstantPower`]); by default the `[reference]` airspeed.
    pub reference_airspeed_mps: f64,
    /// Thrust range (N); the paper: [0, 2700].
    pub thrust_n: Limits,
    /// C_q (m); the paper: 0.1.
    pub torque_coefficient_m: f64,
    /// +1 or −1: sign of the rolling moment (−1: the reaction torque of a propeller turning
    /// clockwise seen from the cockpit rolls the airframe left).
    pub torque_sign: f64,
}

impl Propulsion {
    /// Thrust (N) for the setting `setting_n` (N) at the air-relative velocity's body-x
    /// component `axial_airspeed_mps` (m/s; held at ≥ 1 m/s in the constant-power model).
    pub fn thrust(&self, setting_n: f64, axial_airspeed_mps: f64) -> f64 {
        match self.model {
            PropulsionModel::ConstantThrust => setting_n,
            PropulsionModel::ConstantPower => {
                let t = setting_n * self.reference_airspeed_mps / axial_airspeed_mps.max(MIN_AIRSPEED_MPS);
                self.thrust_n.clamp(t)
            }
        }
    }

    /// The setting (N) that gives thrust `thrust_n` (N, inside the thrust range) at axial airspeed
    /// `axial_airspeed_mps` (m/s): the inverse of [`Propulsion::thrust`].
    pub fn setting_for(&self, thrust_n: f64, axial_airspeed_mps: f64) -> f64 {
        match self.model {
            PropulsionModel::ConstantThrust => thrust_n,
            PropulsionModel::ConstantPower => thrust_n * axial_airspeed_mps.max(MIN_AIRSPEED_MPS) / self.reference_airspeed_mps,
        }
    }
}

/// Control-surface deflection limits (rad) and thrust-setting limits (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlLimits {
    /// Aileron (rad, + = right wing down).
    pub aileron: Limits,
    /// Elevator (rad, + = TE down).
    pub elevator: Limits,
    /// Rudder (rad, + = TE left).
    pub rudder: Limits,
    /// Thrust (N).
    pub thrust: Limits,
}

/// Hinge-moment data of one control surface: `H = η q̄ S c (Ch0 + Chα α_local + Chδ δ)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceHinge {
    /// Ch0.
    pub ch0: f64,
    /// Chα (per rad).
    pub ch_alpha: f64,
    /// Chδ (per rad).
    pub ch_delta: f64,
    /// Surface area aft of the hinge line (m²); for the aileron, of one side.
    pub area_m2: f64,
    /// Surface chord aft of the hinge line (m).
    pub chord_m: f64,
    /// Elevator: tail arm from the cg (m), for `q l_t / V`. Aileron: spanwise station of the
    /// aileron's centre from the symmetry plane (m), for `p y_a / V`.
    pub arm_m: f64,
    /// η = q̄_surface / q̄.
    pub dynamic_pressure_ratio: f64,
    /// dε/dα at the surface (elevator: downwash of the wing at the tail).
    pub downwash_gradient: f64,
}

/// Hinge data of the two surfaces the stick moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HingeData {
    /// Elevator (both halves together).
    pub elevator: SurfaceHinge,
    /// Aileron (per side).
    pub aileron: SurfaceHinge,
}

/// A complete airframe in SI units. Immutable once built.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Airframe {
    /// Human-readable name.
    pub name: String,
    /// Flight condition of the tabulated derivatives.
    pub reference: ReferenceCondition,
    /// Wing geometry.
    pub geometry: Geometry,
    /// Mass and inertia.
    pub mass: MassProperties,
    /// Aerodynamic derivatives.
    pub aero: AeroCoefficients,
    /// Range of α in which trim is accepted (rad).
    pub alpha_trim_range: Limits,
    /// Propulsion.
    pub propulsion: Propulsion,
    /// Control limits.
    pub limits: ControlLimits,
    /// Hinge-moment data.
    pub hinge: HingeData,
}

impl Airframe {
    /// Roskam's Airplane A (Table B1 cruise), from the embedded `data/airplane_a.toml`.
    pub fn airplane_a() -> Airframe {
        // The embedded file is tested (`every shipped data file loads`); failure here is a
        // broken build, not bad user input.
        #[allow(clippy::expect_used)]
        Self::parse(AIRPLANE_A_TOML, "data/airplane_a.toml").expect("built-in airplane_a.toml is valid")
    }

    /// Parse an airframe from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Airframe, AircraftError> {
        Self::parse(text, "<string>")
    }

    /// Read and parse an airframe file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Airframe, AircraftError> {
        let path = path.as_ref();
        let text = file::read_text(path).map_err(|e| AircraftError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::parse(&text, &path.display().to_string())
    }

    fn parse(text: &str, origin: &str) -> Result<Airframe, AircraftError> {
        let raw: file::raw::File = toml::from_str(text).map_err(|e| AircraftError::Parse { origin: origin.to_string(), message: e.to_string() })?;
        raw.into_si()
    }

    /// Check physical plausibility of an airframe built in code.
    pub fn validate(&self) -> Result<(), AircraftError> {
        let pos = |field: &str, v: f64| -> Result<(), AircraftError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(AircraftError::InvalidValue { field: field.into(), value: v, reason: "must be finite and > 0".into() })
            }
        };
        pos("geometry.wing_area", self.geometry.wing_area_m2)?;
        pos("geometry.span", self.geometry.span_m)?;
        pos("geometry.chord", self.geometry.chord_m)?;
        pos("mass.mass", self.mass.mass_kg)?;
        let i = &self.mass.inertia_kg_m2;
        for (k, v) in i.iter().enumerate() {
            if !v.is_finite() {
                return Err(AircraftError::InvalidValue { field: format!("mass.inertia[{k}]"), value: *v, reason: "must be finite".into() });
            }
        }
        if i.cholesky().is_none() {
            return Err(AircraftError::InvalidValue {
                field: "mass.ixx/iyy/izz/ixz".into(),
                value: i[(0, 0)],
                reason: "inertia tensor must be positive definite".into(),
            });
        }
        // A rigid body's principal moments obey the triangle inequality (I1 + I2 >= I3).
        let eig = i.symmetric_eigenvalues();
        let tol = 1e-9 * eig.amax();
        if eig[0] + eig[1] < eig[2] - tol || eig[0] + eig[2] < eig[1] - tol || eig[1] + eig[2] < eig[0] - tol {
            return Err(AircraftError::InvalidValue {
                field: "mass.ixx/iyy/izz/ixz".into(),
                value: i[(0, 0)],
                reason: format!("principal moments {:?} violate the triangle inequality (no rigid body has them)", eig.as_slice()),
            });
        }
        if !self.reference.altitude_m.is_finite() {
            return Err(AircraftError::InvalidValue { field: "reference.altitude".into(), value: self.reference.altitude_m, reason: "must be finite".into() });
        }
        pos("reference.airspeed", self.reference.airspeed_mps)?;
        if !(self.propulsion.reference_airspeed_mps.is_finite() && self.propulsion.reference_airspeed_mps >= MIN_AIRSPEED_MPS) {
            return Err(AircraftError::InvalidValue {
                field: "propulsion.reference_airspeed".into(),
                value: self.propulsion.reference_airspeed_mps,
                reason: format!("must be finite and >= {} m/s", MIN_AIRSPEED_MPS),
            });
        }
        if !self.propulsion.torque_coefficient_m.is_finite() {
            return Err(AircraftError::InvalidValue {
                field: "propulsion.torque_coefficient".into(),
                value: self.propulsion.torque_coefficient_m,
                reason: "must be finite".into(),
            });
        }
        let a = &self.aero;
        let coeffs = [
            ("aero.cd0", a.cd0),
            ("aero.k_induced", a.k_induced),
            ("aero.cd_alpha", a.cd_alpha),
            ("aero.cd_de", a.cd_de),
            ("aero.cl0", a.cl0),
            ("aero.cl_alpha", a.cl_alpha),
            ("aero.cl_alpha_dot", a.cl_alpha_dot),
            ("aero.cl_q", a.cl_q),
            ("aero.cl_de", a.cl_de),
            ("aero.cm0", a.cm0),
            ("aero.cm_alpha", a.cm_alpha),
            ("aero.cm_alpha_dot", a.cm_alpha_dot),
            ("aero.cm_q", a.cm_q),
            ("aero.cm_de", a.cm_de),
            ("aero.cy_beta", a.cy_beta),
            ("aero.cy_p", a.cy_p),
            ("aero.cy_r", a.cy_r),
            ("aero.cy_da", a.cy_da),
            ("aero.cy_dr", a.cy_dr),
            ("aero.cl_beta", a.cl_beta),
            ("aero.cl_p", a.cl_p),
            ("aero.cl_r", a.cl_r),
            ("aero.cl_da", a.cl_da),
            ("aero.cl_dr", a.cl_dr),
            ("aero.cn_beta", a.cn_beta),
            ("aero.cn_p", a.cn_p),
            ("aero.cn_r", a.cn_r),
            ("aero.cn_da", a.cn_da),
            ("aero.cn_dr", a.cn_dr),
        ];
        for (field, v) in coeffs {
            if !v.is_finite() {
                return Err(AircraftError::InvalidValue { field: field.into(), value: v, reason: "must be finite".into() });
            }
        }
        // Drag never pulls the aircraft forward: CD0 and the induced-drag factor are >= 0.
        for (field, v) in [("aero.cd0", a.cd0), ("aero.k_induced", a.k_induced)] {
            if v < 0.0 {
                return Err(AircraftError::InvalidValue { field: field.into(), value: v, reason: "must be >= 0".into() });
            }
        }
        let ranges = [
            ("limits.elevator", self.limits.elevator),
            ("limits.aileron", self.limits.aileron),
            ("limits.rudder", self.limits.rudder),
            ("propulsion.thrust_range", self.limits.thrust),
            ("aero.alpha_trim_range", self.alpha_trim_range),
        ];
        for (field, r) in ranges {
            if !(r.min.is_finite() && r.max.is_finite() && r.min <= r.max) {
                return Err(AircraftError::InvalidValue {
                    field: field.into(),
                    value: r.min,
                    reason: format!("need finite min <= max, got [{}, {}]", r.min, r.max),
                });
            }
        }
        if self.propulsion.torque_sign.abs() != 1.0 {
            return Err(AircraftError::InvalidValue {
                field: "propulsion.torque_sign".into(),
                value: self.propulsion.torque_sign,
                reason: "must be +1 or -1".into(),
            });
        }
        for (name, h) in [("hinge.elevator", &self.hinge.elevator), ("hinge.aileron", &self.hinge.aileron)] {
            pos(&format!("{name}.area"), h.area_m2)?;
            pos(&format!("{name}.chord"), h.chord_m)?;
            pos(&format!("{name}.dynamic_pressure_ratio"), h.dynamic_pressure_ratio)?;
            for (f, v) in [("ch0", h.ch0), ("ch_alpha", h.ch_alpha), ("ch_delta", h.ch_delta), ("arm", h.arm_m), ("downwash_gradient", h.downwash_gradient)] {
                if !v.is_finite() {
                    return Err(AircraftError::InvalidValue { field: format!("{name}.{f}"), value: v, reason: "must be finite".into() });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_converts_to_si() {
        let a = Airframe::airplane_a();
        assert!((a.geometry.wing_area_m2 - 16.165).abs() < 1e-3);
        assert!((a.geometry.span_m - 10.9728).abs() < 1e-4);
        assert!((a.mass.mass_kg - 1202.0).abs() < 0.1);
        assert!((a.mass.inertia_kg_m2[(0, 0)] - 1285.3).abs() < 0.1);
        assert!((a.reference.airspeed_mps - 67.086).abs() < 1e-3);
        assert!((a.limits.elevator.min + 28f64.to_radians()).abs() < 1e-12);
    }
}
