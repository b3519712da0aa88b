//! International Standard Atmosphere (ISO 2533 / US Standard Atmosphere 1976), troposphere and
//! lower stratosphere.
//!
//! With geopotential altitude `h` (m, positive up), sea-level values `T0 = 288.15 K`,
//! `p0 = 101 325 Pa`, lapse rate `L = 0.0065 K/m`, gas constant `R = 287.052 87 J/(kg K)`,
//! `γ = 1.4`, `g0 = 9.806 65 m/s²`:
//!
//! - troposphere (`h ≤ 11 000 m`): `T = T0 − L h`, `p = p0 (T/T0)^(g0/(L R))`;
//! - lower stratosphere (`11 000 m < h ≤ 20 000 m`): `T = 216.65 K`,
//!   `p = p11 exp(−g0 (h − 11 000)/(R T))`;
//! - `ρ = p/(R T)`, `a = √(γ R T)`.
//!
//! The flat-earth model takes the altitude `h = −z_NED` as geopotential (the difference from
//! geometric altitude is 0.35 m at 1500 m). At 1500 m: T = 278.40 K, p = 84 556 Pa,
//! ρ = 1.058 07 kg/m³, a = 334.49 m/s (checked in the unit tests against
//! `reference/airplane_a.md` §4.3).

use crate::error::AircraftError;
use serde::{Deserialize, Serialize};

/// Sea-level standard temperature (K).
pub const T0_K: f64 = 288.15;
/// Sea-level standard pressure (Pa).
pub const P0_PA: f64 = 101_325.0;
/// Tropospheric lapse rate (K/m).
pub const LAPSE_K_PER_M: f64 = 0.0065;
/// Specific gas constant of dry air (J/(kg K)).
pub const R_AIR: f64 = 287.052_87;
/// Ratio of specific heats of air.
pub const GAMMA_AIR: f64 = 1.4;
/// Standard gravity (m/s²).
pub const G0: f64 = 9.806_65;
/// Altitude of the tropopause (m).
pub const TROPOPAUSE_M: f64 = 11_000.0;

/// Air properties at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirState {
    /// Static temperature (K).
    pub temperature_k: f64,
    /// Static pressure (Pa).
    pub pressure_pa: f64,
    /// Density (kg/m³).
    pub density_kg_m3: f64,
    /// Speed of sound (m/s).
    pub speed_of_sound_mps: f64,
}

/// The ISA model with an optional temperature offset (ISA + ΔT, pressure unchanged).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Atmosphere {
    /// Temperature offset from ISA (K); default 0.
    pub temperature_offset_k: f64,
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self::isa()
    }
}

impl Atmosphere {
    /// Lowest altitude supported (m).
    pub const MIN_ALTITUDE_M: f64 = -1_000.0;
    /// Highest altitude supported (m).
    pub const MAX_ALTITUDE_M: f64 = 20_000.0;

    /// The standard atmosphere (ΔT = 0).
    pub fn isa() -> Self {
        Self { temperature_offset_k: 0.0 }
    }

    /// Air properties at geopotential altitude `altitude_m` (m, positive up).
    ///
    /// Errors with [`AircraftError::AltitudeOutOfRange`] outside [−1 km, 20 km] or for NaN.
    pub fn at(&self, altitude_m: f64) -> Result<AirState, AircraftError> {
        if !(Self::MIN_ALTITUDE_M..=Self::MAX_ALTITUDE_M).contains(&altitude_m) {
            return Err(AircraftError::AltitudeOutOfRange { altitude_m, min_m: Self::MIN_ALTITUDE_M, max_m: Self::MAX_ALTITUDE_M });
        }
        let exponent = G0 / (LAPSE_K_PER_M * R_AIR);
        let (t_isa, p) = if altitude_m <= TROPOPAUSE_M {
            let t = T0_K - LAPSE_K_PER_M * altitude_m;
            (t, P0_PA * (t / T0_K).powf(exponent))
        } else {
            let t11 = T0_K - LAPSE_K_PER_M * TROPOPAUSE_M;
            let p11 = P0_PA * (t11 / T0_K).powf(exponent);
            (t11, p11 * (-G0 * (altitude_m - TROPOPAUSE_M) / (R_AIR * t11)).exp())
        };
        let t = t_isa + self.temperature_offset_k;
        Ok(AirState { temperature_k: t, pressure_pa: p, density_kg_m3: p / (R_AIR * t), speed_of_sound_mps: (GAMMA_AIR * R_AIR * t).sqrt() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isa_at_1500_m_matches_reference_table() {
        let air = Atmosphere::isa().at(1500.0).expect("in range");
        assert!((air.temperature_k - 278.40).abs() < 0.01);
        assert!((air.pressure_pa - 84_556.0).abs() < 2.0);
        assert!((air.density_kg_m3 - 1.05807).abs() < 2e-5);
        assert!((air.speed_of_sound_mps - 334.49).abs() < 0.01);
        let sl = Atmosphere::isa().at(0.0).expect("in range");
        assert!((sl.density_kg_m3 - 1.225).abs() < 1e-3);
        let strat = Atmosphere::isa().at(15_000.0).expect("in range");
        assert!((strat.temperature_k - 216.65).abs() < 1e-9);
        assert!((strat.pressure_pa - 12_044.6).abs() < 5.0);
    }

    #[test]
    fn out_of_range_is_an_error() {
        let err = Atmosphere::isa().at(f64::NAN).expect_err("NaN");
        assert!(err.to_string().contains("altitude"));
        assert!(Atmosphere::isa().at(30_000.0).is_err());
    }
}
