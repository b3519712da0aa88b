//! The crate's error type, [`AircraftError`].
//!
//! Every entry point that takes user input (a data file, a state, controls, a trim request)
//! returns `Result<_, AircraftError>`. Each variant says *what* went wrong and *where*: the dotted
//! path of a data-file field (`geometry.wing_area`), the name and index of a state component
//! (`velocity_body[2]`), or the control that left its limits.

use thiserror::Error;

/// Errors of the aircraft crate.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AircraftError {
    /// The airframe file could not be read.
    #[error("cannot read airframe file `{path}`: {message}")]
    Io {
        /// Path of the file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The airframe file is not valid TOML or does not match the schema (this includes unknown
    /// keys, which are rejected, and missing required keys).
    #[error("malformed airframe data ({origin}): {message}")]
    Parse {
        /// Where the text came from (a path, or `<string>`).
        origin: String,
        /// The TOML parser's message, with line and column.
        message: String,
    },
    /// A dimensional quantity has no `unit`.
    #[error("missing unit for `{field}`: write it as {{ value = ..., unit = \"{expected}\" }}")]
    MissingUnit {
        /// Dotted path of the field.
        field: String,
        /// The kind of unit expected (e.g. `m, ft, in`).
        expected: String,
    },
    /// A unit that is not known, or not of the right dimension, for the field.
    #[error("unit `{unit}` is not valid for `{field}` (expected one of: {expected})")]
    BadUnit {
        /// Dotted path of the field.
        field: String,
        /// The unit found in the file.
        unit: String,
        /// The accepted units.
        expected: String,
    },
    /// A key whose value must be one of a few names.
    #[error("`{field}` = \"{value}\" is not one of the accepted values: {accepted}")]
    UnknownChoice {
        /// Dotted path of the field.
        field: String,
        /// The value found in the file.
        value: String,
        /// The accepted values.
        accepted: String,
    },
    /// A value in the airframe data is out of its physical range (non-finite, negative mass, …).
    #[error("invalid value for `{field}` = {value}: {reason}")]
    InvalidValue {
        /// Dotted path of the field.
        field: String,
        /// The offending value (SI).
        value: f64,
        /// Why it is invalid.
        reason: String,
    },
    /// A state, control or wind quantity is NaN or infinite.
    #[error("non-finite {what}[{index}] = {value}")]
    NonFinite {
        /// The quantity (e.g. `velocity_body`, `controls`).
        what: &'static str,
        /// Component index within the quantity.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A control input outside the airframe's limits.
    #[error("control `{what}` = {value} is outside its limits [{min}, {max}] (rad or N)")]
    ControlOutOfRange {
        /// Which control (`aileron`, `elevator`, `rudder`, `thrust`).
        what: &'static str,
        /// The value (rad, or N for thrust).
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// The altitude is outside the range of the atmosphere model.
    #[error("altitude {altitude_m} m is outside the atmosphere model's range [{min_m}, {max_m}] m")]
    AltitudeOutOfRange {
        /// Altitude (m, positive up).
        altitude_m: f64,
        /// Lowest altitude supported (m).
        min_m: f64,
        /// Highest altitude supported (m).
        max_m: f64,
    },
    /// The air-relative speed is too low for the aerodynamic model (α, β and the rate
    /// non-dimensionalisation divide by it).
    #[error("airspeed {airspeed_mps} m/s is below the aerodynamic model's minimum of {min_mps} m/s")]
    AirspeedTooLow {
        /// Air-relative speed (m/s).
        airspeed_mps: f64,
        /// Minimum supported (m/s).
        min_mps: f64,
    },
    /// A wind or gust definition is invalid.
    #[error("invalid wind: {0}")]
    InvalidWind(String),
    /// Trim did not converge, or its Jacobian was singular.
    #[error("no trim at altitude {altitude_m} m and airspeed {airspeed_mps} m/s: {reason}")]
    NoTrim {
        /// Requested altitude (m).
        altitude_m: f64,
        /// Requested true airspeed (m/s).
        airspeed_mps: f64,
        /// What went wrong.
        reason: String,
    },
    /// Trim converged, but only with a variable outside its limits.
    #[error(
        "no trim within limits at altitude {altitude_m} m and airspeed {airspeed_mps} m/s: \
         {what} would be {value}, outside [{min}, {max}]"
    )]
    TrimOutOfLimits {
        /// Requested altitude (m).
        altitude_m: f64,
        /// Requested true airspeed (m/s).
        airspeed_mps: f64,
        /// The variable (`angle of attack`, `elevator`, `thrust`, …).
        what: &'static str,
        /// Its trimmed value (rad or N).
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
}

/// Check that every component of a slice is finite.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), AircraftError> {
    for (index, &value) in values.iter().enumerate() {
        if !value.is_finite() {
            return Err(AircraftError::NonFinite { what, index, value });
        }
    }
    Ok(())
}
