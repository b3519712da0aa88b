//! Airplane A, the `aircraft` crate's 6-DOF flight model: `Aircraft` (built in, or an airframe
//! TOML), its `AircraftState` (NED earth frame, FRD body frame, attitude body→NED), `Controls`,
//! `Wind` (none, constant, the paper's 1-cosine gust eq. (15), Dryden turbulence), trim,
//! numerical linearisation and the classical modes. SI units and radians; quaternions
//! `[x, y, z, w]`.
//!
//! | Python | Rust |
//! | --- | --- |
//! | `Aircraft.airplane_a()`, `Aircraft.from_toml(text)` | `Aircraft::airplane_a`, `Aircraft::new(Airframe::from_toml_str(..))` |
//! | `trim`, `step`, `derivatives`, `air_data`, `hinge_moments` | `trim_level`, `step` (after `Wind::advance`), … |
//! | `linearize(trim)`, `Aircraft.modes(a)` | `Aircraft::linearize`, `linear::modes` |

use crate::convert::{array1, finite, finite_vector, flat_matrix, vec3};
use crate::errors::{error, Kind, PyResultExt};
use aircraft::linear::{self, INPUT_NAMES, NU, NX, STATE_NAMES};
use aircraft::Airframe;
use nalgebra::{Quaternion, SMatrix, SVector, UnitQuaternion, Vector3};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict};

mod wind;
pub use wind::Wind;

/// A rigid aircraft in the ISA atmosphere (immutable): Roskam's Airplane A or an airframe file.
#[pyclass(module = "dhm._dhm", frozen)]
#[derive(Clone)]
pub struct Aircraft {
    pub(crate) inner: aircraft::Aircraft,
}

/// The integrated state of the aircraft (a value; build a new one to change it).
#[pyclass(module = "dhm._dhm", frozen)]
#[derive(Clone)]
pub struct AircraftState {
    pub(crate) inner: aircraft::AircraftState,
}

/// The pilot's inputs: surface angles \[rad\] and thrust setting \[N\].
#[pyclass(module = "dhm._dhm")]
#[derive(Clone)]
pub struct Controls {
    /// Aileron angle δa \[rad\]; + = right wing down.
    #[pyo3(get, set)]
    aileron: f64,
    /// Elevator angle δe \[rad\]; + = trailing edge down (nose down).
    #[pyo3(get, set)]
    elevator: f64,
    /// Rudder angle δr \[rad\]; + = trailing edge left (nose left).
    #[pyo3(get, set)]
    rudder: f64,
    /// Thrust setting \[N\]: the thrust at the propulsion's reference airspeed (constant power,
    /// the default: T·u = setting·V_ref), or the thrust itself (`model = "constant_thrust"`).
    #[pyo3(get, set)]
    thrust: f64,
}

/// A trimmed straight and level flight condition.
#[pyclass(module = "dhm._dhm", frozen)]
pub struct Trim {
    pub(crate) inner: aircraft::Trim,
}

/// The time derivative of an `AircraftState`, with the air data it was computed from.
#[pyclass(module = "dhm._dhm", frozen)]
pub struct StateDerivative {
    inner: aircraft::StateDerivative,
}

/// Air data of a state: air-relative velocity, airspeed, α, β, q̄, Mach, density.
#[pyclass(module = "dhm._dhm", frozen)]
pub struct AirData {
    inner: aircraft::AirData,
}

/// One classical rigid-body mode of the linear model (`Aircraft.modes`).
#[pyclass(module = "dhm._dhm", frozen)]
pub struct Mode {
    inner: aircraft::Mode,
}

/// The `(A, B)` pair of the linear model.
type LinearModel<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

fn vec3_array<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    array1(py, v.as_slice())
}

fn opt_vec3(name: &str, a: Option<PyArrayLike1<'_, f64, AllowTypeChange>>) -> PyResult<Vector3<f64>> {
    a.map_or(Ok(Vector3::zeros()), |a| vec3(name, &a))
}

/// A finite `rows × cols` matrix.
fn fixed_matrix<const R: usize, const C: usize>(name: &str, a: &PyArrayLike2<'_, f64, AllowTypeChange>) -> PyResult<SMatrix<f64, R, C>> {
    let shape = a.shape();
    if shape != [R, C] {
        return Err(error(Kind::Shape, format!("{name}: expected shape ({R}, {C}), got ({}, {})", shape[0], shape[1])));
    }
    let view = a.as_array();
    let m = SMatrix::<f64, R, C>::from_fn(|i, j| view[(i, j)]);
    finite(name, m.transpose().as_slice())?;
    Ok(m)
}

fn matrix_of<'py, const R: usize, const C: usize>(py: Python<'py>, m: &SMatrix<f64, R, C>) -> Bound<'py, PyArray2<f64>> {
    flat_matrix(py, m.transpose().as_slice().to_vec(), R, C)
}

#[pymethods]
impl Aircraft {
    /// Roskam's Airplane A (Cessna 182 class, Table B1 cruise), the built-in airframe.
    #[staticmethod]
    fn airplane_a() -> Self {
        Self { inner: aircraft::Aircraft::airplane_a() }
    }

    /// An aircraft from an airframe file's TOML text (the format of the built-in
    /// `crates/aircraft/data/airplane_a.toml`: quantities as `{ value, unit }`, unknown keys
    /// rejected).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let airframe = Airframe::from_toml_str(text).py()?;
        Ok(Self { inner: aircraft::Aircraft::new(airframe).py()? })
    }

    /// An aircraft from an airframe file.
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        let airframe = Airframe::from_file(path).py()?;
        Ok(Self { inner: aircraft::Aircraft::new(airframe).py()? })
    }

    /// The airframe's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.airframe.name.clone()
    }

    /// Gravitational acceleration \[m/s²\].
    #[getter]
    fn gravity_mps2(&self) -> f64 {
        self.inner.gravity_mps2
    }

    /// The airframe data in SI units as a dict (geometry, mass, aero coefficients per rad,
    /// propulsion, limits, hinge data); `mass.inertia_kg_m2` is a 3×3 nested list (body axes).
    #[getter]
    fn airframe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let af = &self.inner.airframe;
        let mut v = serde_json::to_value(af).map_err(|e| error(Kind::Data, format!("airframe: {e}")))?;
        let i = &af.mass.inertia_kg_m2;
        let rows: Vec<Vec<f64>> = (0..3).map(|r| (0..3).map(|c| i[(r, c)]).collect()).collect();
        v["mass"]["inertia_kg_m2"] = serde_json::json!(rows);
        py.import("json")?.call_method1("loads", (v.to_string(),))
    }

    /// The ISA air at `altitude_m` \[m\]: `temperature_k`, `pressure_pa`, `density_kg_m3`,
    /// `speed_of_sound_mps`.
    fn atmosphere<'py>(&self, py: Python<'py>, altitude_m: f64) -> PyResult<Bound<'py, PyDict>> {
        let a = self.inner.atmosphere.at(altitude_m).py()?;
        let d = PyDict::new(py);
        d.set_item("temperature_k", a.temperature_k)?;
        d.set_item("pressure_pa", a.pressure_pa)?;
        d.set_item("density_kg_m3", a.density_kg_m3)?;
        d.set_item("speed_of_sound_mps", a.speed_of_sound_mps)?;
        Ok(d)
    }

    /// Trims straight, wings-level flight at `altitude_m` \[m\] and true airspeed `airspeed_mps`
    /// \[m/s\] in still air (Newton on the full nonlinear model).
    fn trim(&self, altitude_m: f64, airspeed_mps: f64) -> PyResult<Trim> {
        Ok(Trim { inner: self.inner.trim_level(altitude_m, airspeed_mps).py()? })
    }

    /// One RK4 step of `dt` \[s\] from `state` with `controls` held: first the wind is advanced
    /// over the step (`Wind.advance`), then the aircraft. Returns the new state; on an error the
    /// wind is left as it was.
    fn step(&self, dt: f64, state: &AircraftState, controls: &Controls, mut wind: PyRefMut<'_, Wind>) -> PyResult<AircraftState> {
        let s = &state.inner;
        let mut w = wind.inner.clone();
        w.advance(s.time_s, dt, s);
        let next = self.inner.step(dt, s, &controls.to_rust(), &w).py()?;
        wind.inner = w;
        Ok(AircraftState { inner: next })
    }

    /// The state derivative at time `t` \[s\] (default: the state's time) for `controls` and
    /// `wind` (evaluated at `t`, not advanced).
    #[pyo3(signature = (state, controls, wind, t=None))]
    fn derivatives(&self, state: &AircraftState, controls: &Controls, wind: &Wind, t: Option<f64>) -> PyResult<StateDerivative> {
        let t = t.unwrap_or(state.inner.time_s);
        Ok(StateDerivative { inner: self.inner.derivatives(t, &state.inner, &controls.to_rust(), &wind.inner).py()? })
    }

    /// Air data at `state` in `wind` at time `t` \[s\] (default: the state's time).
    #[pyo3(signature = (state, wind, t=None))]
    fn air_data(&self, state: &AircraftState, wind: &Wind, t: Option<f64>) -> PyResult<AirData> {
        state.inner.check().py()?;
        let t = t.unwrap_or(state.inner.time_s);
        finite("t", &[t])?;
        Ok(AirData { inner: self.inner.air_data(t, &state.inner, &wind.inner).py()? })
    }

    /// Hinge moments `(aileron, elevator)` \[N·m\], conjugate to the surface angles (positive
    /// drives the angle positive), at `state` in `wind`.
    fn hinge_moments(&self, state: &AircraftState, controls: &Controls, wind: &Wind) -> PyResult<(f64, f64)> {
        let h = self.inner.hinge_moments(&state.inner, &controls.to_rust(), &wind.inner).py()?;
        Ok((h.aileron, h.elevator))
    }

    /// `(A, B)` of `ẋ = A x + B u` about `trim` by central differences: x =
    /// `Aircraft.state_names` (12), u = `Aircraft.input_names` (4).
    fn linearize<'py>(&self, py: Python<'py>, trim: &Trim) -> PyResult<LinearModel<'py>> {
        let (a, b) = self.inner.linearize(&trim.inner).py()?;
        Ok((matrix_of(py, &a), matrix_of(py, &b)))
    }

    /// The classical modes of a 12×12 state matrix from `linearize`: short period and phugoid
    /// (longitudinal block), Dutch roll, roll subsidence and spiral (lateral block); a complex
    /// pair is one mode (Im λ > 0).
    #[staticmethod]
    fn modes(a: PyArrayLike2<'_, f64, AllowTypeChange>) -> PyResult<Vec<Mode>> {
        let a: SMatrix<f64, NX, NX> = fixed_matrix("a", &a)?;
        Ok(linear::modes(&a).into_iter().map(|m| Mode { inner: m }).collect())
    }

    /// Names (with units) of the linear model's states, in x order.
    #[classattr]
    fn state_names() -> Vec<&'static str> {
        STATE_NAMES.to_vec()
    }

    /// Names (with units) of the linear model's inputs, in u order.
    #[classattr]
    fn input_names() -> Vec<&'static str> {
        INPUT_NAMES.to_vec()
    }

    fn __repr__(&self) -> String {
        format!("Aircraft('{}')", self.inner.airframe.name)
    }
}

#[pymethods]
impl AircraftState {
    /// A state: time \[s\], cg position in NED \[m\] (altitude = −down), attitude as Euler
    /// angles `euler = [φ, θ, ψ]` \[rad\] (ZYX) or as the body→NED unit quaternion `attitude`
    /// `[x, y, z, w]` (not both; default level, heading north), inertial cg velocity in body
    /// axes `[u, v, w]` \[m/s\] and body rates `[p, q, r]` \[rad/s\] (zeros by default).
    #[new]
    #[pyo3(signature = (position_ned=None, velocity_body=None, euler=None, omega_body=None, time_s=0.0, attitude=None))]
    fn new(
        position_ned: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        velocity_body: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        euler: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        omega_body: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
        time_s: f64,
        attitude: Option<PyArrayLike1<'_, f64, AllowTypeChange>>,
    ) -> PyResult<Self> {
        finite("time_s", &[time_s])?;
        let attitude = match (euler, attitude) {
            (Some(_), Some(_)) => return Err(error(Kind::Data, "attitude: give euler or attitude, not both")),
            (Some(e), None) => {
                let e = vec3("euler", &e)?;
                UnitQuaternion::from_euler_angles(e.x, e.y, e.z)
            }
            (None, Some(q)) => {
                let q = finite_vector("attitude", &q, 4)?;
                let q = Quaternion::new(q[3], q[0], q[1], q[2]);
                if q.norm() < 1e-9 {
                    return Err(error(Kind::Data, "attitude: the quaternion [x, y, z, w] must not be zero"));
                }
                UnitQuaternion::from_quaternion(q)
            }
            (None, None) => UnitQuaternion::identity(),
        };
        let inner = aircraft::AircraftState {
            time_s,
            position_ned: opt_vec3("position_ned", position_ned)?,
            attitude,
            velocity_body: opt_vec3("velocity_body", velocity_body)?,
            omega_body: opt_vec3("omega_body", omega_body)?,
        };
        Ok(Self { inner })
    }

    /// The state of the linear model's vector x (`Aircraft.state_names`), at time 0.
    #[staticmethod]
    fn from_vector(x: PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<Self> {
        let x = finite_vector("x", &x, NX)?;
        Ok(Self { inner: linear::state_from_vector(&SVector::<f64, NX>::from_column_slice(x.as_slice())) })
    }

    /// The linear model's state vector x (`Aircraft.state_names`), shape (12,).
    fn to_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, linear::vector_from_state(&self.inner).as_slice())
    }

    /// Simulation time \[s\].
    #[getter]
    fn time_s(&self) -> f64 {
        self.inner.time_s
    }
    /// Position of the cg in NED \[m\], shape (3,).
    #[getter]
    fn position_ned<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.position_ned)
    }
    /// Body→NED attitude quaternion `[x, y, z, w]`, shape (4,).
    #[getter]
    fn attitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.attitude.coords.as_slice())
    }
    /// Euler angles `[φ, θ, ψ]` (roll, pitch, yaw; ZYX) \[rad\], shape (3,).
    #[getter]
    fn euler<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.euler())
    }
    /// Inertial velocity of the cg in body axes `[u, v, w]` \[m/s\], shape (3,).
    #[getter]
    fn velocity_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.velocity_body)
    }
    /// Angular velocity in body axes `[p, q, r]` \[rad/s\], shape (3,).
    #[getter]
    fn omega_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.omega_body)
    }
    /// Inertial velocity in NED \[m/s\], shape (3,).
    #[getter]
    fn velocity_ned<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.velocity_ned())
    }
    /// Altitude above the datum \[m\] (= −down).
    #[getter]
    fn altitude_m(&self) -> f64 {
        self.inner.altitude_m()
    }
    fn __repr__(&self) -> String {
        let s = &self.inner;
        let e = s.euler();
        format!(
            "AircraftState(t={} s, altitude={:.3} m, euler=[{:.6}, {:.6}, {:.6}] rad, velocity_body=[{:.4}, {:.4}, {:.4}] m/s)",
            s.time_s,
            s.altitude_m(),
            e[0],
            e[1],
            e[2],
            s.velocity_body.x,
            s.velocity_body.y,
            s.velocity_body.z
        )
    }
}

impl Controls {
    fn to_rust(&self) -> aircraft::Controls {
        aircraft::Controls { aileron: self.aileron, elevator: self.elevator, rudder: self.rudder, thrust: self.thrust }
    }
    fn from_rust(c: &aircraft::Controls) -> Self {
        Self { aileron: c.aileron, elevator: c.elevator, rudder: c.rudder, thrust: c.thrust }
    }
}

#[pymethods]
impl Controls {
    /// Controls: aileron, elevator, rudder \[rad\] and thrust \[N\] (all zero by default).
    #[new]
    #[pyo3(signature = (aileron=0.0, elevator=0.0, rudder=0.0, thrust=0.0))]
    fn new(aileron: f64, elevator: f64, rudder: f64, thrust: f64) -> Self {
        Self { aileron, elevator, rudder, thrust }
    }
    /// `[aileron, elevator, rudder, thrust]`, shape (4,) (the linear model's u).
    fn to_array<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.to_rust().to_array())
    }
    /// Controls from `[aileron, elevator, rudder, thrust]`.
    #[staticmethod]
    fn from_array(u: PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<Self> {
        let u = finite_vector("u", &u, NU)?;
        Ok(Self { aileron: u[0], elevator: u[1], rudder: u[2], thrust: u[3] })
    }
    fn __repr__(&self) -> String {
        format!("Controls(aileron={}, elevator={}, rudder={}, thrust={})", self.aileron, self.elevator, self.rudder, self.thrust)
    }
}

#[pymethods]
impl Trim {
    /// Altitude \[m\].
    #[getter]
    fn altitude_m(&self) -> f64 {
        self.inner.altitude_m
    }
    /// True airspeed \[m/s\].
    #[getter]
    fn airspeed_mps(&self) -> f64 {
        self.inner.airspeed_mps
    }
    /// Angle of attack α \[rad\] (= pitch angle θ).
    #[getter]
    fn alpha_rad(&self) -> f64 {
        self.inner.alpha_rad
    }
    /// Sideslip β \[rad\] (balances the propeller torque).
    #[getter]
    fn beta_rad(&self) -> f64 {
        self.inner.beta_rad
    }
    /// Elevator \[rad\].
    #[getter]
    fn elevator_rad(&self) -> f64 {
        self.inner.elevator_rad
    }
    /// Aileron \[rad\].
    #[getter]
    fn aileron_rad(&self) -> f64 {
        self.inner.aileron_rad
    }
    /// Rudder \[rad\].
    #[getter]
    fn rudder_rad(&self) -> f64 {
        self.inner.rudder_rad
    }
    /// Thrust delivered at the trim \[N\] (the setting is `controls.thrust`).
    #[getter]
    fn thrust_n(&self) -> f64 {
        self.inner.thrust_n
    }
    /// Residual accelerations at the solution `[u̇, v̇, ẇ]` \[m/s²\], `[ṗ, q̇, ṙ]` \[rad/s²\].
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.residuals)
    }
    /// The largest absolute residual.
    #[getter]
    fn max_residual(&self) -> f64 {
        self.inner.max_residual()
    }
    /// Newton iterations used.
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations
    }
    /// The trimmed state (time 0, north = east = 0).
    #[getter]
    fn state(&self) -> AircraftState {
        AircraftState { inner: self.inner.state }
    }
    /// The trimmed controls (a new object on every access).
    #[getter]
    fn controls(&self) -> Controls {
        Controls::from_rust(&self.inner.controls)
    }
    fn __repr__(&self) -> String {
        let t = &self.inner;
        format!(
            "Trim(altitude_m={}, airspeed_mps={}, alpha_rad={:.6}, elevator_rad={:.6}, aileron_rad={:.6}, rudder_rad={:.6}, thrust_n={:.2})",
            t.altitude_m, t.airspeed_mps, t.alpha_rad, t.elevator_rad, t.aileron_rad, t.rudder_rad, t.thrust_n
        )
    }
}

#[pymethods]
impl StateDerivative {
    /// ṙ in NED \[m/s\], shape (3,).
    #[getter]
    fn position_dot_ned<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.position_dot_ned)
    }
    /// q̇ of the body→NED quaternion `[x, y, z, w]` \[1/s\], shape (4,).
    #[getter]
    fn attitude_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.attitude_dot.coords.as_slice())
    }
    /// v̇ of the body-axis velocity components \[m/s²\], shape (3,).
    #[getter]
    fn velocity_dot_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.velocity_dot_body)
    }
    /// ω̇ in body axes \[rad/s²\], shape (3,).
    #[getter]
    fn omega_dot_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.omega_dot_body)
    }
    /// α̇ used by the CLα̇ and Cmα̇ terms \[rad/s\].
    #[getter]
    fn alpha_dot_rad_s(&self) -> f64 {
        self.inner.alpha_dot_rad_s
    }
    /// The air data (None when the aerodynamics are off).
    #[getter]
    fn air(&self) -> Option<AirData> {
        self.inner.air.map(|a| AirData { inner: a })
    }
    fn __repr__(&self) -> String {
        let d = &self.inner;
        format!(
            "StateDerivative(position_dot_ned={:?} m/s, velocity_dot_body={:?} m/s², omega_dot_body={:?} rad/s², alpha_dot={} rad/s)",
            d.position_dot_ned.as_slice(),
            d.velocity_dot_body.as_slice(),
            d.omega_dot_body.as_slice(),
            d.alpha_dot_rad_s
        )
    }
}

#[pymethods]
impl AirData {
    /// Air-relative velocity in body axes \[m/s\], shape (3,).
    #[getter]
    fn v_air_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, &self.inner.v_air_body)
    }
    /// True airspeed \[m/s\].
    #[getter]
    fn airspeed_mps(&self) -> f64 {
        self.inner.airspeed_mps
    }
    /// Angle of attack α \[rad\].
    #[getter]
    fn alpha_rad(&self) -> f64 {
        self.inner.alpha_rad
    }
    /// Sideslip β \[rad\].
    #[getter]
    fn beta_rad(&self) -> f64 {
        self.inner.beta_rad
    }
    /// Dynamic pressure q̄ \[Pa\].
    #[getter]
    fn dynamic_pressure_pa(&self) -> f64 {
        self.inner.dynamic_pressure_pa
    }
    /// Mach number.
    #[getter]
    fn mach(&self) -> f64 {
        self.inner.mach
    }
    /// Air density \[kg/m³\].
    #[getter]
    fn density_kg_m3(&self) -> f64 {
        self.inner.density_kg_m3
    }
    fn __repr__(&self) -> String {
        let a = &self.inner;
        format!(
            "AirData(airspeed={:.4} m/s, alpha={:.6} rad, beta={:.6} rad, dynamic_pressure={:.2} Pa, mach={:.4}, density={:.5} kg/m³)",
            a.airspeed_mps, a.alpha_rad, a.beta_rad, a.dynamic_pressure_pa, a.mach, a.density_kg_m3
        )
    }
}

#[pymethods]
impl Mode {
    /// `"short period"`, `"phugoid"`, `"Dutch roll"`, `"roll subsidence"` or `"spiral"`.
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.kind.name()
    }
    /// The eigenvalue λ \[1/s\] (for a complex pair the one with Im λ > 0).
    #[getter]
    fn eigenvalue<'py>(&self, py: Python<'py>) -> Bound<'py, PyComplex> {
        PyComplex::from_doubles(py, self.inner.eigenvalue.re, self.inner.eigenvalue.im)
    }
    /// Natural frequency ω_n = |λ| \[rad/s\].
    #[getter]
    fn natural_frequency_rad_s(&self) -> f64 {
        self.inner.natural_frequency_rad_s
    }
    /// Damping ratio ζ = −Re λ/|λ|.
    #[getter]
    fn damping_ratio(&self) -> f64 {
        self.inner.damping_ratio
    }
    /// Time constant τ = −1/Re λ \[s\] (negative for an unstable mode).
    #[getter]
    fn time_constant_s(&self) -> f64 {
        self.inner.time_constant_s
    }
    /// Period 2π/Im λ \[s\] of an oscillatory mode, else None.
    #[getter]
    fn period_s(&self) -> Option<f64> {
        self.inner.period_s
    }
    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "Mode('{}', eigenvalue={}{:+}j, natural_frequency_rad_s={:.5}, damping_ratio={:.5}, time_constant_s={:.4})",
            m.kind.name(),
            m.eigenvalue.re,
            m.eigenvalue.im,
            m.natural_frequency_rad_s,
            m.damping_ratio,
            m.time_constant_s
        )
    }
}

/// Registers the classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Aircraft>()?;
    m.add_class::<AircraftState>()?;
    m.add_class::<Controls>()?;
    m.add_class::<Wind>()?;
    m.add_class::<Trim>()?;
    m.add_class::<StateDerivative>()?;
    m.add_class::<AirData>()?;
    m.add_class::<Mode>()?;
    Ok(())
}
