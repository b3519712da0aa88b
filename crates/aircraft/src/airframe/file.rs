//! The airframe file: its schema as written, the units it accepts and their conversion to SI,
//! and reading it from disk.

use super::*;

/// Physical dimension of a quantity, with its accepted units and SI factors.
#[derive(Clone, Copy)]
enum Dim {
    Length,
    Area,
    Mass,
    Inertia,
    Angle,
    Force,
    Speed,
}

impl Dim {
    fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Dim::Length => &[("m", 1.0), ("ft", 0.3048), ("in", 0.0254)],
            Dim::Area => &[("m2", 1.0), ("m^2", 1.0), ("ft2", 0.092_903_04), ("ft^2", 0.092_903_04)],
            Dim::Mass => &[("kg", 1.0), ("slug", 14.593_902_937_206_364), ("lb", 0.453_592_37)],
            Dim::Inertia => &[("kg*m2", 1.0), ("kg*m^2", 1.0), ("slug*ft2", 1.355_817_948_331_400_4), ("slug*ft^2", 1.355_817_948_331_400_4)],
            Dim::Angle => &[("rad", 1.0), ("deg", std::f64::consts::PI / 180.0)],
            Dim::Force => &[("N", 1.0), ("lbf", 4.448_221_615_260_5)],
            Dim::Speed => &[("m/s", 1.0), ("ft/s", 0.3048), ("kt", 1852.0 / 3600.0)],
        }
    }
    fn expected(self) -> String {
        self.units().iter().map(|(u, _)| *u).collect::<Vec<_>>().join(", ")
    }
    fn factor(self, field: &str, unit: Option<&str>) -> Result<f64, AircraftError> {
        let unit = unit.ok_or_else(|| AircraftError::MissingUnit { field: field.into(), expected: self.expected() })?;
        self.units().iter().find(|(u, _)| *u == unit.trim()).map(|(_, f)| *f).ok_or_else(|| AircraftError::BadUnit {
            field: field.into(),
            unit: unit.into(),
            expected: self.expected(),
        })
    }
}

fn derivative_factor(field: &str, unit: Option<&str>) -> Result<f64, AircraftError> {
    let expected = "1/rad, 1/deg";
    match unit.map(str::trim) {
        None => Err(AircraftError::MissingUnit { field: field.into(), expected: expected.into() }),
        Some("1/rad") => Ok(1.0),
        Some("1/deg") => Ok(180.0 / std::f64::consts::PI),
        Some(u) => Err(AircraftError::BadUnit { field: field.into(), unit: u.into(), expected: expected.into() }),
    }
}

/// The file schema, as written (units not yet applied).
pub(super) mod raw {
    use super::*;

    /// `{ value, unit }`, or a bare number (which is then a missing unit). Kept as a TOML value
    /// so that every error can name the field.
    #[derive(Deserialize)]
    #[serde(transparent)]
    pub(super) struct Quantity(toml::Value);

    fn number(field: &str, v: &toml::Value) -> Result<f64, AircraftError> {
        match v {
            toml::Value::Float(x) => Ok(*x),
            toml::Value::Integer(i) => Ok(*i as f64),
            other => {
                Err(AircraftError::InvalidValue { field: field.into(), value: f64::NAN, reason: format!("expected a number, found {}", other.type_str()) })
            }
        }
    }

    impl Quantity {
        pub(super) fn si(&self, field: &str, dim: Dim) -> Result<f64, AircraftError> {
            let (value, unit) = match &self.0 {
                toml::Value::Table(t) => {
                    if let Some(k) = t.keys().find(|k| *k != "value" && *k != "unit") {
                        return Err(AircraftError::Parse { origin: field.into(), message: format!("unknown field `{k}`, expected `value` or `unit`") });
                    }
                    let value = t.get("value").ok_or_else(|| AircraftError::Parse { origin: field.into(), message: "missing field `value`".into() })?;
                    let unit = match t.get("unit") {
                        None => None,
                        Some(toml::Value::String(u)) => Some(u.as_str()),
                        Some(other) => return Err(AircraftError::BadUnit { field: field.into(), unit: other.to_string(), expected: dim.expected() }),
                    };
                    (number(field, value)?, unit)
                }
                other => (number(field, other)?, None),
            };
            let v = value * dim.factor(field, unit)?;
            if !v.is_finite() {
                return Err(AircraftError::InvalidValue { field: field.into(), value: v, reason: "must be finite".into() });
            }
            Ok(v)
        }
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(super) struct Range {
        min: f64,
        max: f64,
        unit: Option<String>,
    }

    impl Range {
        pub(super) fn si(&self, field: &str, dim: Dim) -> Result<Limits, AircraftError> {
            let f = dim.factor(field, self.unit.as_deref())?;
            Ok(Limits { min: self.min * f, max: self.max * f })
        }
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(in crate::airframe) struct File {
        name: String,
        reference: Reference,
        geometry: GeometryRaw,
        mass: MassRaw,
        aero: AeroRaw,
        propulsion: PropulsionRaw,
        limits: LimitsRaw,
        hinge: HingeRaw,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Reference {
        altitude: Quantity,
        airspeed: Quantity,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct GeometryRaw {
        wing_area: Quantity,
        span: Quantity,
        chord: Quantity,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct MassRaw {
        mass: Quantity,
        ixx: Quantity,
        iyy: Quantity,
        izz: Quantity,
        ixz: Quantity,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct AeroRaw {
        derivative_unit: Option<String>,
        alpha_trim_range: Range,
        drag_model: DragModel,
        cd0: f64,
        k_induced: f64,
        cd_alpha: f64,
        cd_de: f64,
        cl0: f64,
        cl_alpha: f64,
        cl_alpha_dot: f64,
        cl_q: f64,
        cl_de: f64,
        cm0: f64,
        cm_alpha: f64,
        cm_alpha_dot: f64,
        cm_q: f64,
        cm_de: f64,
        cy_beta: f64,
        cy_p: f64,
        cy_r: f64,
        cy_da: f64,
        cy_dr: f64,
        cl_beta: f64,
        cl_p: f64,
        cl_r: f64,
        cl_da: f64,
        cl_dr: f64,
        cn_beta: f64,
        cn_p: f64,
        cn_r: f64,
        cn_da: f64,
        cn_dr: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct PropulsionRaw {
        model: Option<String>,
        reference_airspeed: Option<Quantity>,
        thrust_range: Range,
        torque_coefficient: Quantity,
        torque_sign: f64,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct LimitsRaw {
        elevator: Range,
        aileron: Range,
        rudder: Range,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct HingeRaw {
        derivative_unit: Option<String>,
        elevator: SurfaceRaw,
        aileron: SurfaceRaw,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct SurfaceRaw {
        ch0: f64,
        ch_alpha: f64,
        ch_delta: f64,
        area: Quantity,
        chord: Quantity,
        arm: Quantity,
        dynamic_pressure_ratio: f64,
        downwash_gradient: f64,
    }

    impl SurfaceRaw {
        fn si(&self, name: &str, per: f64) -> Result<SurfaceHinge, AircraftError> {
            Ok(SurfaceHinge {
                ch0: self.ch0,
                ch_alpha: self.ch_alpha * per,
                ch_delta: self.ch_delta * per,
                area_m2: self.area.si(&format!("hinge.{name}.area"), Dim::Area)?,
                chord_m: self.chord.si(&format!("hinge.{name}.chord"), Dim::Length)?,
                arm_m: self.arm.si(&format!("hinge.{name}.arm"), Dim::Length)?,
                dynamic_pressure_ratio: self.dynamic_pressure_ratio,
                downwash_gradient: self.downwash_gradient,
            })
        }
    }

    impl File {
        pub(in crate::airframe) fn into_si(self) -> Result<Airframe, AircraftError> {
            let per = derivative_factor("aero.derivative_unit", self.aero.derivative_unit.as_deref())?;
            let c = &self.aero;
            let aero = AeroCoefficients {
                drag_model: c.drag_model,
                cd0: c.cd0,
                k_induced: c.k_induced,
                cd_alpha: c.cd_alpha * per,
                cd_de: c.cd_de * per,
                cl0: c.cl0,
                cl_alpha: c.cl_alpha * per,
                cl_alpha_dot: c.cl_alpha_dot * per,
                cl_q: c.cl_q * per,
                cl_de: c.cl_de * per,
                cm0: c.cm0,
                cm_alpha: c.cm_alpha * per,
                cm_alpha_dot: c.cm_alpha_dot * per,
                cm_q: c.cm_q * per,
                cm_de: c.cm_de * per,
                cy_beta: c.cy_beta * per,
                cy_p: c.cy_p * per,
                cy_r: c.cy_r * per,
                cy_da: c.cy_da * per,
                cy_dr: c.cy_dr * per,
                cl_beta: c.cl_beta * per,
                cl_p: c.cl_p * per,
                cl_r: c.cl_r * per,
                cl_da: c.cl_da * per,
                cl_dr: c.cl_dr * per,
                cn_beta: c.cn_beta * per,
                cn_p: c.cn_p * per,
                cn_r: c.cn_r * per,
                cn_da: c.cn_da * per,
                cn_dr: c.cn_dr * per,
            };
            let ixx = self.mass.ixx.si("mass.ixx", Dim::Inertia)?;
            let iyy = self.mass.iyy.si("mass.iyy", Dim::Inertia)?;
            let izz = self.mass.izz.si("mass.izz", Dim::Inertia)?;
            let ixz = self.mass.ixz.si("mass.ixz", Dim::Inertia)?;
            let thrust = self.propulsion.thrust_range.si("propulsion.thrust_range", Dim::Force)?;
            let hinge_per = derivative_factor("hinge.derivative_unit", self.hinge.derivative_unit.as_deref())?;
            let reference = ReferenceCondition {
                altitude_m: self.reference.altitude.si("reference.altitude", Dim::Length)?,
                airspeed_mps: self.reference.airspeed.si("reference.airspeed", Dim::Speed)?,
            };
            let reference_airspeed_mps = match &self.propulsion.reference_airspeed {
                Some(q) => q.si("propulsion.reference_airspeed", Dim::Speed)?,
                None => reference.airspeed_mps,
            };
            let airframe = Airframe {
                name: self.name,
                reference,
                geometry: Geometry {
                    wing_area_m2: self.geometry.wing_area.si("geometry.wing_area", Dim::Area)?,
                    span_m: self.geometry.span.si("geometry.span", Dim::Length)?,
                    chord_m: self.geometry.chord.si("geometry.chord", Dim::Length)?,
                },
                mass: MassProperties {
                    mass_kg: self.mass.mass.si("mass.mass", Dim::Mass)?,
                    inertia_kg_m2: Matrix3::new(ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz),
                },
                aero,
                alpha_trim_range: self.aero.alpha_trim_range.si("aero.alpha_trim_range", Dim::Angle)?,
                propulsion: Propulsion {
                    model: match self.propulsion.model.as_deref() {
                        None | Some("constant_power") => PropulsionModel::ConstantPower,
                        Some("constant_thrust") => PropulsionModel::ConstantThrust,
                        Some(other) => {
                            return Err(AircraftError::UnknownChoice {
                                field: "propulsion.model".into(),
                                value: other.into(),
                                accepted: "\"constant_power\" (the default), \"constant_thrust\"".into(),
                            })
                        }
                    },
                    reference_airspeed_mps,
                    thrust_n: thrust,
                    torque_coefficient_m: self.propulsion.torque_coefficient.si("propulsion.torque_coefficient", Dim::Length)?,
                    torque_sign: self.propulsion.torque_sign,
                },
                limits: ControlLimits {
                    aileron: self.limits.aileron.si("limits.aileron", Dim::Angle)?,
                    elevator: self.limits.elevator.si("limits.elevator", Dim::Angle)?,
                    rudder: self.limits.rudder.si("limits.rudder", Dim::Angle)?,
                    thrust,
                },
                hinge: HingeData { elevator: self.hinge.elevator.si("elevator", hinge_per)?, aileron: self.hinge.aileron.si("aileron", hinge_per)? },
            };
            airframe.validate()?;
            Ok(airframe)
        }
    }
}

/// Reads a data file that must be a regular file of at most 64 MiB (a device such as `/dev/zero`
/// or a FIFO would never end or block; the same rule as `dhm_core::files::read_text`, which this
/// crate does not depend on).
pub(super) fn read_text(path: &Path) -> std::io::Result<String> {
    use std::io::Read;
    const MAX_BYTES: u64 = 64 << 20;
    // Checked before opening: opening a FIFO blocks until a writer comes.
    if !std::fs::metadata(path)?.is_file() {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file"));
    }
    let file = std::fs::File::open(path)?;
    let mut text = String::new();
    file.take(MAX_BYTES + 1).read_to_string(&mut text)?;
    if text.len() as u64 > MAX_BYTES {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("larger than {MAX_BYTES} bytes")));
    }
    Ok(text)
}
