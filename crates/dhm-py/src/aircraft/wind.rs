//! `Wind`: the velocity of the air mass (none, constant, the paper's 1-cosine gust eq. (15),
//! Dryden turbulence), stateful over a run.

use super::{opt_vec3, vec3_array, AircraftState};
use crate::convert::{finite, vec3};
use crate::errors::{error, Kind, PyResultExt};
use aircraft::{DrydenParams, DrydenTurbulence, GustFrame, OneMinusCosineGust};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::prelude::*;

/// The velocity of the air mass at the aircraft: none, constant, the 1-cosine gust of the
/// paper's eq. (15), or Dryden turbulence. Stateful: `Aircraft.step` advances it (freezes a
/// body-frame gust's direction at its onset, propagates the turbulence); `copy()` for a fresh
/// run from the same state.
#[pyclass(module = "dhm._dhm")]
#[derive(Clone)]
pub struct Wind {
    pub(crate) inner: aircraft::Wind,
}

fn gust_frame(frame: &str) -> PyResult<GustFrame> {
    match frame {
        "body_frozen_at_onset" => Ok(GustFrame::BodyFrozenAtOnset { frozen: None }),
        "earth" => Ok(GustFrame::Earth),
        _ => Err(error(Kind::Data, format!("frame: expected 'body_frozen_at_onset' or 'earth', got '{frame}'"))),
    }
}

#[pymethods]
impl Wind {
    /// Still air.
    #[staticmethod]
    fn none() -> Self {
        Self { inner: aircraft::Wind::None }
    }

    /// A constant wind `velocity_ned` \[m/s\] (NED; where the air moves to).
    #[staticmethod]
    fn constant(velocity_ned: PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<Self> {
        Ok(Self { inner: aircraft::Wind::Constant(vec3("velocity_ned", &velocity_ned)?) })
    }

    /// The 1-cosine gust of eq. (15), `v(t) = A (1 − cos(2π (t − t0)/Δt))` for
    /// `t0 ≤ t ≤ t0 + Δt` (it peaks at 2A), along the unit vector of `direction` in `frame`:
    /// `"body_frozen_at_onset"` (body axes at the onset, then fixed in the earth frame) or
    /// `"earth"` (NED).
    #[staticmethod]
    #[pyo3(signature = (amplitude_mps, onset_s, duration_s, direction, frame="body_frozen_at_onset"))]
    fn gust(amplitude_mps: f64, onset_s: f64, duration_s: f64, direction: PyArrayLike1<'_, f64, AllowTypeChange>, frame: &str) -> PyResult<Self> {
        let d = vec3("direction", &direction)?;
        let g = OneMinusCosineGust::new(amplitude_mps, onset_s, duration_s, d, gust_frame(frame)?).py()?;
        Ok(Self { inner: aircraft::Wind::Gust(g) })
    }

    /// The paper's gust: A = 28 m/s, t0 = 0.5 s, Δt = 0.5 s, direction [0, 1, 1] in body axes
    /// frozen at the onset.
    #[staticmethod]
    fn paper_gust() -> Self {
        Self { inner: aircraft::Wind::paper_gust() }
    }

    /// Dryden turbulence (MIL-F-8785C scales and intensities at `altitude_m` \[m\] above
    /// ground: from the wind speed at 20 ft `w20_mps` below 1000 ft, the intensity
    /// `sigma_high_mps` above 2000 ft), seeded, on top of a constant wind `mean_ned` \[m/s\]
    /// (zero).
    #[staticmethod]
    #[pyo3(signature = (altitude_m, w20_mps, sigma_high_mps, seed=0, mean_ned=None))]
    fn dryden(altitude_m: f64, w20_mps: f64, sigma_high_mps: f64, seed: u64, mean_ned: Option<PyArrayLike1<'_, f64, AllowTypeChange>>) -> PyResult<Self> {
        let params = DrydenParams::mil_f_8785c(altitude_m, w20_mps, sigma_high_mps, seed).py()?;
        let turbulence = Box::new(DrydenTurbulence::new(params).py()?);
        Ok(Self { inner: aircraft::Wind::Dryden { turbulence, mean_ned: opt_vec3("mean_ned", mean_ned)? } })
    }

    /// `"none"`, `"constant"`, `"gust"` or `"dryden"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            aircraft::Wind::None => "none",
            aircraft::Wind::Constant(_) => "constant",
            aircraft::Wind::Gust(_) => "gust",
            aircraft::Wind::Dryden { .. } => "dryden",
        }
    }

    /// The air mass's velocity at the aircraft in NED \[m/s\] at time `t` \[s\], shape (3,).
    fn velocity_ned<'py>(&self, py: Python<'py>, t: f64, state: &AircraftState) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.velocity_ned(t, &state.inner))
    }

    /// Its time derivative in NED \[m/s²\] (zero for Dryden, held over a step), shape (3,).
    fn acceleration_ned<'py>(&self, py: Python<'py>, t: f64, state: &AircraftState) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.acceleration_ned(t, &state.inner))
    }

    /// Advances the wind's own state over the step `[t, t + dt]` that starts at `state` (what
    /// `Aircraft.step` does first).
    fn advance(&mut self, t: f64, dt: f64, state: &AircraftState) -> PyResult<()> {
        finite("t, dt", &[t, dt])?;
        self.inner.advance(t, dt, &state.inner);
        Ok(())
    }

    /// An independent copy (same parameters and state).
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        match &self.inner {
            aircraft::Wind::Gust(g) => format!(
                "Wind.gust(amplitude_mps={}, onset_s={}, duration_s={}, direction={:?})",
                g.amplitude_mps,
                g.onset_s,
                g.duration_s,
                g.direction.as_slice()
            ),
            _ => format!("Wind.{}()", self.kind()),
        }
    }
}
