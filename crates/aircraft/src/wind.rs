//! Wind: the velocity `W_n` (m/s, NED) of the air mass at the aircraft — none, constant, the
//! paper's 1-cosine gust (eq. (15)), or Dryden turbulence (MIL-F-8785C).
//!
//! The wind enters only through the air-relative velocity `v_a = v_b − C_bn W_n` (JSBSim
//! convention, reference §4.2): the vector points where the air moves *to*, so a +z (down)
//! component is a downdraft (α decreases) and +y air moving toward the right wing gives β < 0.
//! No rotational gust (p_g, q_g, r_g) is modelled.
//!
//! # 1-cosine gust, eq. (15), exactly as written
//! ```text
//! v_gust(t) = A (1 − cos(2π (t − t0)/Δt))   for t0 ≤ t ≤ t0 + Δt,   0 otherwise,
//! W = v_gust(t) · r̂,   r̂ = r/|r|
//! ```
//! with the paper's A = 28 m/s, t0 = 0.5 s, Δt = 0.5 s, r = [0, 1, 1]. **Taken literally the
//! profile peaks at 2A = 56 m/s at t = t0 + Δt/2** (reference §5 item 2); the formula is kept
//! as written and A is a parameter. Frame: [`GustFrame::Earth`] (r in NED) or
//! [`GustFrame::BodyFrozenAtOnset`] (r in body axes at the onset, then fixed in the earth
//! frame, as JSBSim freezes the direction at gust start). The gust is uniform in space (no
//! penetration effect).
//!
//! # Dryden turbulence (MIL-F-8785C)
//! Body-axis components with the spectra' shaping filters (T = L/V):
//! `H_u = σ_u √(2L_u/(πV)) / (1 + T_u s)`,
//! `H_v = σ_v √(L_v/(πV)) (1 + √3 T_v s)/(1 + T_v s)²`, likewise `H_w`.
//! Scales and intensities: below 1000 ft `L_w = h`, `L_u = L_v = h/(0.177 + 0.000823 h)^1.2`
//! (ft), `σ_w = 0.1 W20`, `σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4`; above 2000 ft
//! `L = 1750 ft` and `σ_u = σ_v = σ_w` (given); linear in between ([`DrydenParams::mil_f_8785c`]).
//! Discretisation: the first-order states are propagated exactly as Ornstein–Uhlenbeck
//! processes, the second stage of the v, w filters by a zero-order hold, once per
//! [`Wind::advance`] call (the turbulence is held within an RK4 step). Random numbers come from
//! a seeded ChaCha8 generator, so a run is reproducible.

use crate::error::AircraftError;
use crate::state::AircraftState;
use nalgebra::{UnitQuaternion, Vector3};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

const FT: f64 = 0.3048;

/// Frame of the gust direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum GustFrame {
    /// Direction given in the NED earth frame.
    Earth,
    /// Direction given in body axes at the gust onset; it is frozen there (fixed in the earth
    /// frame afterwards). `frozen` is the body→NED attitude at onset, set by [`Wind::advance`]
    /// (or by the user); while it is `None` the current attitude is used.
    BodyFrozenAtOnset {
        /// Body→NED attitude at onset, once frozen.
        frozen: Option<UnitQuaternion<f64>>,
    },
}

/// The 1-cosine gust of eq. (15).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OneMinusCosineGust {
    /// A (m/s); the profile peaks at 2A. Paper: 28.
    pub amplitude_mps: f64,
    /// t0 (s). Paper: 0.5.
    pub onset_s: f64,
    /// Δt (s). Paper: 0.5.
    pub duration_s: f64,
    /// Unit direction r̂ (normalised at construction). Paper: [0, 1, 1]/√2.
    pub direction: Vector3<f64>,
    /// Frame of `direction`.
    pub frame: GustFrame,
}

impl OneMinusCosineGust {
    /// A gust with the given parameters; `direction` is normalised.
    pub fn new(amplitude_mps: f64, onset_s: f64, duration_s: f64, direction: Vector3<f64>, frame: GustFrame) -> Result<Self, AircraftError> {
        if !(amplitude_mps.is_finite() && onset_s.is_finite() && duration_s.is_finite() && duration_s > 0.0) {
            return Err(AircraftError::InvalidWind(format!(
                "gust needs finite amplitude and onset and a duration > 0 (got A = {amplitude_mps}, t0 = {onset_s}, dt = {duration_s})"
            )));
        }
        let n = direction.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(AircraftError::InvalidWind(format!("gust direction {direction:?} has no direction")));
        }
        Ok(Self { amplitude_mps, onset_s, duration_s, direction: direction / n, frame })
    }

    /// The paper's gust: A = 28 m/s, t0 = 0.5 s, Δt = 0.5 s, direction [0, 1, 1] in body axes
    /// frozen at onset.
    pub fn paper() -> Self {
        Self {
            amplitude_mps: 28.0,
            onset_s: 0.5,
            duration_s: 0.5,
            direction: Vector3::new(0.0, 1.0, 1.0) / 2f64.sqrt(),
            frame: GustFrame::BodyFrozenAtOnset { frozen: None },
        }
    }

    /// Scalar profile v_gust(t) of eq. (15) (m/s).
    pub fn profile(&self, t: f64) -> f64 {
        if t < self.onset_s || t > self.onset_s + self.duration_s {
            0.0
        } else {
            self.amplitude_mps * (1.0 - (2.0 * PI * (t - self.onset_s) / self.duration_s).cos())
        }
    }

    /// Time derivative of the profile (m/s²).
    pub fn profile_rate(&self, t: f64) -> f64 {
        if t < self.onset_s || t > self.onset_s + self.duration_s {
            0.0
        } else {
            let w = 2.0 * PI / self.duration_s;
            self.amplitude_mps * w * (w * (t - self.onset_s)).sin()
        }
    }

    fn direction_ned(&self, state: &AircraftState) -> Vector3<f64> {
        match self.frame {
            GustFrame::Earth => self.direction,
            GustFrame::BodyFrozenAtOnset { frozen } => frozen.unwrap_or(state.attitude) * self.direction,
        }
    }
}

/// Parameters of the Dryden model (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DrydenParams {
    /// σ_u, σ_v, σ_w (m/s).
    pub sigma_mps: Vector3<f64>,
    /// L_u, L_v, L_w (m).
    pub scale_m: Vector3<f64>,
    /// RNG seed.
    pub seed: u64,
}

impl DrydenParams {
    /// MIL-F-8785C scales and intensities at altitude `altitude_m` (m above ground). Below
    /// 1000 ft they follow from the wind speed at 20 ft, `w20_mps`; above 2000 ft the
    /// intensity `sigma_high_mps` is used for all three axes (e.g. from the standard's
    /// probability-of-exceedance chart); in between, linear interpolation.
    pub fn mil_f_8785c(altitude_m: f64, w20_mps: f64, sigma_high_mps: f64, seed: u64) -> Result<Self, AircraftError> {
        if !(altitude_m.is_finite() && altitude_m > 0.0 && w20_mps.is_finite() && w20_mps >= 0.0 && sigma_high_mps.is_finite() && sigma_high_mps >= 0.0) {
            return Err(AircraftError::InvalidWind(format!(
                "Dryden needs altitude > 0 and intensities >= 0 (got h = {altitude_m} m, W20 = {w20_mps}, sigma = {sigma_high_mps})"
            )));
        }
        let low = |h_ft: f64| {
            let h = h_ft.max(10.0);
            let k = 0.177 + 0.000823 * h;
            let l_uv = h / k.powf(1.2) * FT;
            let sw = 0.1 * w20_mps;
            let suv = sw / k.powf(0.4);
            (Vector3::new(suv, suv, sw), Vector3::new(l_uv, l_uv, h * FT))
        };
        let high = (Vector3::repeat(sigma_high_mps), Vector3::repeat(1750.0 * FT));
        let h_ft = altitude_m / FT;
        let (sigma_mps, scale_m) = if h_ft <= 1000.0 {
            low(h_ft)
        } else if h_ft >= 2000.0 {
            high
        } else {
            let (s0, l0) = low(1000.0);
            let f = (h_ft - 1000.0) / 1000.0;
            (s0 + (high.0 - s0) * f, l0 + (high.1 - l0) * f)
        };
        Ok(Self { sigma_mps, scale_m, seed })
    }
}

/// Turbulence severity of MIL-F-8785C / MIL-HDBK-1797: the wind at 20 ft below 1000 ft and
/// the probability-of-exceedance curve of the medium/high-altitude intensities above 2000 ft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceSeverity {
    /// W20 = 15 kt; exceedance probability 10⁻².
    Light,
    /// W20 = 30 kt; exceedance probability 10⁻³.
    Moderate,
    /// W20 = 45 kt; exceedance probability 10⁻⁵.
    Severe,
}

/// Altitudes (ft) of the medium/high-altitude intensity table (MIL-F-8785C Fig. 7,
/// MIL-HDBK-1797 Fig. 258).
const POE_ALTITUDE_FT: [f64; 12] = [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0];

impl TurbulenceSeverity {
    /// W20, the wind speed at 20 ft (m/s).
    pub fn w20_mps(self) -> f64 {
        let kt = match self {
            TurbulenceSeverity::Light => 15.0,
            TurbulenceSeverity::Moderate => 30.0,
            TurbulenceSeverity::Severe => 45.0,
        };
        kt * 1852.0 / 3600.0
    }

    /// The medium/high-altitude intensity σ (m/s) at `altitude_m`, linear in the table between
    /// its altitudes, held outside them.
    pub fn sigma_high_mps(self, altitude_m: f64) -> f64 {
        let sigma_ft_s: [f64; 12] = match self {
            TurbulenceSeverity::Light => [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
            TurbulenceSeverity::Moderate => [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
            TurbulenceSeverity::Severe => [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
        };
        let h = (altitude_m / FT).clamp(POE_ALTITUDE_FT[0], POE_ALTITUDE_FT[11]);
        let k = POE_ALTITUDE_FT.windows(2).position(|w| h <= w[1]).unwrap_or(10);
        let f = (h - POE_ALTITUDE_FT[k]) / (POE_ALTITUDE_FT[k + 1] - POE_ALTITUDE_FT[k]);
        (sigma_ft_s[k] + (sigma_ft_s[k + 1] - sigma_ft_s[k]) * f) * FT
    }
}

impl DrydenParams {
    /// [`DrydenParams::mil_f_8785c`] with the severity's W20 and high-altitude intensity, e.g.
    /// moderate turbulence at 1500 m: σ = 10.44 ft/s = 3.18 m/s on every axis, L = 1750 ft.
    pub fn with_severity(altitude_m: f64, severity: TurbulenceSeverity, seed: u64) -> Result<Self, AircraftError> {
        Self::mil_f_8785c(altitude_m, severity.w20_mps(), severity.sigma_high_mps(altitude_m), seed)
    }
}

/// Dryden turbulence state (filter states and RNG).
#[derive(Debug, Clone)]
pub struct DrydenTurbulence {
    /// Parameters.
    pub params: DrydenParams,
    rng: ChaCha8Rng,
    /// First-stage states (u, v, w), m/s.
    x1: Vector3<f64>,
    /// Second-stage states (v, w), m/s.
    x2: Vector3<f64>,
    /// Current gust velocity in body axes (m/s).
    velocity_body: Vector3<f64>,
}

impl DrydenTurbulence {
    /// Turbulence at rest (zero velocity) with the given parameters.
    pub fn new(params: DrydenParams) -> Result<Self, AircraftError> {
        let ok = params.sigma_mps.iter().all(|s| s.is_finite() && *s >= 0.0) && params.scale_m.iter().all(|l| l.is_finite() && *l > 0.0);
        if !ok {
            return Err(AircraftError::InvalidWind(format!("Dryden needs sigma >= 0 and L > 0, got {params:?}")));
        }
        Ok(Self { params, rng: ChaCha8Rng::seed_from_u64(params.seed), x1: Vector3::zeros(), x2: Vector3::zeros(), velocity_body: Vector3::zeros() })
    }

    /// The current turbulence velocity in body axes (m/s).
    pub fn velocity_body(&self) -> Vector3<f64> {
        self.velocity_body
    }

    fn normal(&mut self) -> f64 {
        // Box–Muller from two uniforms in (0, 1].
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }

    /// Advance the filters by `dt` (s) at airspeed `airspeed_mps`.
    pub fn advance(&mut self, dt: f64, airspeed_mps: f64) {
        let v = airspeed_mps.max(1.0);
        let s3 = 3f64.sqrt();
        for i in 0..3 {
            let tau = self.params.scale_m[i] / v;
            let phi = (-dt / tau).exp();
            let sigma = self.params.sigma_mps[i];
            // u: OU with variance σ². v, w: first stage OU with variance σ²/2 so that the
            // output √3 x1 + (1 − √3) x2 of (1 + √3 T s)/(1 + T s)² has variance σ².
            let var1 = if i == 0 { sigma * sigma } else { 0.5 * sigma * sigma };
            let n = self.normal();
            let x1_old = self.x1[i];
            self.x1[i] = phi * x1_old + (var1 * (1.0 - phi * phi)).sqrt() * n;
            if i == 0 {
                self.velocity_body[0] = self.x1[0];
            } else {
                self.x2[i] = phi * self.x2[i] + (1.0 - phi) * x1_old;
                self.velocity_body[i] = s3 * self.x1[i] + (1.0 - s3) * self.x2[i];
            }
        }
    }
}

/// Wind model passed to [`crate::Aircraft::derivatives`].
#[derive(Debug, Clone, Default)]
pub enum Wind {
    /// Still air.
    #[default]
    None,
    /// Constant wind, NED (m/s).
    Constant(Vector3<f64>),
    /// The 1-cosine gust of eq. (15).
    Gust(OneMinusCosineGust),
    /// Dryden turbulence (body axes), optionally on top of a constant NED wind.
    Dryden {
        /// Turbulence state.
        turbulence: Box<DrydenTurbulence>,
        /// Mean wind, NED (m/s).
        mean_ned: Vector3<f64>,
    },
}

impl Wind {
    /// The paper's gust ([`OneMinusCosineGust::paper`]).
    pub fn paper_gust() -> Self {
        Wind::Gust(OneMinusCosineGust::paper())
    }

    /// Velocity of the air mass at the aircraft, NED (m/s), at time `t` (s).
    pub fn velocity_ned(&self, t: f64, state: &AircraftState) -> Vector3<f64> {
        match self {
            Wind::None => Vector3::zeros(),
            Wind::Constant(w) => *w,
            Wind::Gust(g) => g.direction_ned(state) * g.profile(t),
            Wind::Dryden { turbulence, mean_ned } => mean_ned + state.attitude * turbulence.velocity_body(),
        }
    }

    /// Time derivative of the air-mass velocity at the aircraft, NED (m/s²). Zero for Dryden
    /// (held over a step) and for a gust whose body direction is not yet frozen.
    pub fn acceleration_ned(&self, t: f64, state: &AircraftState) -> Vector3<f64> {
        match self {
            Wind::Gust(g) => g.direction_ned(state) * g.profile_rate(t),
            _ => Vector3::zeros(),
        }
    }

    /// Advance the wind's own state over the step `[t, t + dt]` that starts at `state`. Call it
    /// before [`crate::Aircraft::step`]: it freezes a body-frame gust direction in the step that
    /// contains the onset, and propagates Dryden turbulence.
    pub fn advance(&mut self, t: f64, dt: f64, state: &AircraftState) {
        match self {
            Wind::Gust(g) => {
                if let GustFrame::BodyFrozenAtOnset { frozen } = &mut g.frame {
                    if frozen.is_none() && t + dt >= g.onset_s {
                        *frozen = Some(state.attitude);
                    }
                }
            }
            Wind::Dryden { turbulence, mean_ned } => {
                let v_air = state.velocity_body - state.attitude.inverse() * (*mean_ned);
                turbulence.advance(dt, v_air.norm());
            }
            _ => {}
        }
    }

    /// Error if a wind parameter is non-finite.
    pub fn check(&self) -> Result<(), AircraftError> {
        let bad = |v: &Vector3<f64>| v.iter().any(|x| !x.is_finite());
        match self {
            Wind::Constant(w) if bad(w) => Err(AircraftError::InvalidWind(format!("constant wind {w:?} is not finite"))),
            Wind::Gust(g) if bad(&g.direction) || !g.amplitude_mps.is_finite() => Err(AircraftError::InvalidWind("gust parameters are not finite".into())),
            _ => Ok(()),
        }
    }
}
