//! The rigid-body algorithms, Pinocchio-style: a `Model`, its `Data` workspace, a `BaseMotion`,
//! and free functions (`rnea(model, data, q, v, a, base=None, fext=None)`, …). Arrays are NumPy
//! float64; spatial vectors `[angular; linear]`; external wrenches an `(n_bodies, 6)` array in
//! body frames about the body origins.

use crate::convert::{array1, array1_like, array2_like, finite_vector, flat_matrix, motion, pose, pose_array, vec3, wrenches};
use crate::errors::{error, Kind, PyResultExt};
use dhm_core::algo::{self, ReferenceFrame};
use dhm_core::anthropometry::{BodyData, HumanModel, Sex, Subject};
use dhm_core::math::Vec3;
use dhm_core::spatial::Force;
use dhm_core::{FrameId, FrameKind};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// A kinematic tree (immutable): the built-in human of any stature, mass and sex, or a URDF.
#[pyclass(module = "dhm._dhm", frozen)]
#[derive(Clone)]
pub struct Model {
    pub(crate) inner: dhm_core::Model,
    /// The human model, for the built-in human (postures, limbs).
    pub(crate) human: Option<HumanModel>,
}

/// The workspace of the algorithms for one model (`model.create_data()`).
#[pyclass(module = "dhm._dhm")]
pub struct Data {
    pub(crate) inner: dhm_core::Data,
    /// (nv, bodies, frames) of the model it was made for.
    shape: (usize, usize, usize),
}

/// The motion of the base a model is attached to: pose, twist `[ω; v]` and spatial acceleration
/// `[ω̇; v̇ − Rᵀg]` (gravity folded in) in base axes.
#[pyclass(module = "dhm._dhm", frozen)]
#[derive(Clone, Copy)]
pub struct BaseMotion {
    pub(crate) inner: dhm_core::BaseMotion,
}

pub(crate) fn parse_sex(sex: &str) -> PyResult<Sex> {
    match sex {
        "male" => Ok(Sex::Male),
        "female" => Ok(Sex::Female),
        _ => Err(error(Kind::Data, format!("sex: expected 'male' or 'female', got '{sex}'"))),
    }
}

pub(crate) fn sex_name(sex: Sex) -> &'static str {
    match sex {
        Sex::Male => "male",
        Sex::Female => "female",
    }
}

/// The body data: the built-in file or a TOML text.
pub(crate) fn body_data(body_toml: Option<&str>) -> PyResult<BodyData> {
    match body_toml {
        None => BodyData::builtin_male().py(),
        Some(t) => BodyData::from_toml_str(t).py(),
    }
}

/// The subject of `data` with the given stature, mass and sex in place of the file's own.
pub(crate) fn subject(data: &BodyData, stature_m: Option<f64>, mass_kg: Option<f64>, sex: Option<&str>) -> PyResult<Subject> {
    let d = Subject::default_for(data);
    let sex = match sex {
        Some(s) => parse_sex(s)?,
        None => d.sex,
    };
    Ok(Subject { stature_m: stature_m.unwrap_or(d.stature_m), mass_kg: mass_kg.unwrap_or(d.mass_kg), sex })
}

fn human_model(stature_m: Option<f64>, mass_kg: Option<f64>, sex: Option<&str>, body_toml: Option<&str>, rest_posture: Option<&str>) -> PyResult<HumanModel> {
    let data = body_data(body_toml)?;
    let mut hm = HumanModel::build(&data, &subject(&data, stature_m, mass_kg, sex)?).py()?;
    if let Some(p) = rest_posture {
        hm.set_rest_posture(p).py()?;
    }
    Ok(hm)
}

#[pymethods]
impl Model {
    /// The built-in human for a subject (defaults: the body file's subject, 1.75 m, 80 kg,
    /// male), from the built-in body data or a body data file's TOML text.
    #[staticmethod]
    #[pyo3(signature = (stature_m=None, mass_kg=None, sex=None, body_toml=None, rest_posture=None))]
    fn human(stature_m: Option<f64>, mass_kg: Option<f64>, sex: Option<&str>, body_toml: Option<&str>, rest_posture: Option<&str>) -> PyResult<Self> {
        let hm = human_model(stature_m, mass_kg, sex, body_toml, rest_posture)?;
        Ok(Self { inner: hm.model.clone(), human: Some(hm) })
    }

    /// A model from URDF text (revolute and fixed joints); warnings (what the model does not
    /// represent) are in `urdf_warnings`.
    #[staticmethod]
    fn from_urdf(xml: &str) -> PyResult<Self> {
        let imp = dhm_core::urdf::from_urdf_str(xml).py()?;
        Ok(Self { inner: imp.model, human: None })
    }

    /// Raises `DataError` naming the first DOF that moves no inertia (forward dynamics, `aba`, is
    /// then undefined: a URDF link without `<inertial>` on a moving joint); kinematics needs none.
    fn check_dynamics(&self) -> PyResult<()> {
        self.inner.check_dynamics().py()
    }

    /// The model as URDF text.
    fn to_urdf(&self) -> String {
        dhm_core::urdf::to_urdf(&self.inner)
    }

    /// A new workspace for this model.
    fn create_data(&self) -> Data {
        Data::for_model(&self.inner)
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }
    /// Number of position coordinates (= nv: revolute joints).
    #[getter]
    fn nq(&self) -> usize {
        self.inner.nq()
    }
    /// Number of DOFs.
    #[getter]
    fn nv(&self) -> usize {
        self.inner.nv()
    }
    /// Number of bodies.
    #[getter]
    fn num_bodies(&self) -> usize {
        self.inner.num_bodies()
    }
    /// Body names, in body order (the rows of `fext`).
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.inner.bodies().iter().map(|b| b.name.clone()).collect()
    }
    /// Joint (DOF) names, in q order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.dof_names().map(str::to_string).collect()
    }
    /// Frame names, in frame order (a URDF link and joint may share one: see `frame_kinds`).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.inner.frames().iter().map(|f| f.name.clone()).collect()
    }
    /// What each frame stands for, in frame order: `"operational"`, `"link"` or `"joint"`.
    #[getter]
    fn frame_kinds(&self) -> Vec<&'static str> {
        self.inner.frames().iter().map(|f| f.kind.as_str()).collect()
    }
    /// The index of a frame; `kind` (`"operational"`, `"link"`, `"joint"`) picks among frames of
    /// one name. Without it an operational frame takes its name, and a link and a joint of one
    /// name are refused.
    #[pyo3(signature = (name, kind=None))]
    fn frame_id(&self, name: &str, kind: Option<&str>) -> PyResult<usize> {
        let id = match kind {
            None => self.inner.frame_id(name),
            Some("operational") => self.inner.frame_id_of(name, FrameKind::Operational),
            Some("link") => self.inner.frame_id_of(name, FrameKind::Link),
            Some("joint") => self.inner.frame_id_of(name, FrameKind::Joint),
            Some(k) => return Err(error(Kind::Data, format!("kind: expected 'operational', 'link' or 'joint', got '{k}'"))),
        };
        Ok(id.py()?.0)
    }
    /// The index of a body.
    fn body_id(&self, name: &str) -> PyResult<usize> {
        Ok(self.inner.body_id(name).py()?.0)
    }
    /// Total mass \[kg\].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }
    /// `(q_min, q_max)` \[rad\].
    fn position_limits<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (lo, hi) = self.inner.position_limits();
        (array1(py, lo.as_slice()), array1(py, hi.as_slice()))
    }
    /// `(tau_min, tau_max)` [N·m].
    fn torque_limits<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (lo, hi) = self.inner.torque_limits();
        (array1(py, lo.as_slice()), array1(py, hi.as_slice()))
    }
    /// The rest posture of the built-in human \[rad\] (`None` for a URDF model).
    #[getter]
    fn q_rest<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.human.as_ref().map(|h| array1(py, h.q_rest.as_slice()))
    }
    /// The named postures of the built-in human's data file \[rad\] (empty for a URDF model).
    #[getter]
    fn postures<'py>(&self, py: Python<'py>) -> Vec<(String, Bound<'py, PyArray1<f64>>)> {
        self.human.iter().flat_map(|h| h.postures.iter()).map(|(n, q)| (n.clone(), array1(py, q.as_slice()))).collect()
    }
    fn __repr__(&self) -> String {
        format!("Model('{}', nv={}, bodies={}, frames={})", self.inner.name, self.inner.nv(), self.inner.num_bodies(), self.inner.frames().len())
    }
}

impl Data {
    pub(crate) fn for_model(m: &dhm_core::Model) -> Self {
        Self { inner: m.make_data(), shape: (m.nv(), m.num_bodies(), m.frames().len()) }
    }
    fn check(&self, m: &dhm_core::Model) -> PyResult<()> {
        let want = (m.nv(), m.num_bodies(), m.frames().len());
        if self.shape != want {
            return Err(error(Kind::Shape, format!("data: made for a model with (nv, bodies, frames) = {:?}, not {want:?}", self.shape)));
        }
        Ok(())
    }
}

#[pymethods]
impl Data {
    /// `world_from_body` of body `body` (index) after `forward_kinematics`, 4×4.
    fn body_pose<'py>(&self, py: Python<'py>, body: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = self.inner.world_from_body.get(body).ok_or_else(|| error(Kind::OutOfRange, format!("body {body}: the model has {} bodies", self.shape.1)))?;
        Ok(pose_array(py, x))
    }
    /// Joint torques of the last `rnea` [N·m].
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.tau.as_slice())
    }
    /// Joint accelerations of the last `aba` [rad/s²].
    #[getter]
    fn ddq<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.ddq.as_slice())
    }
    fn __repr__(&self) -> String {
        let (nv, bodies, frames) = self.shape;
        format!("Data(nv={nv}, bodies={bodies}, frames={frames})")
    }
}

#[pymethods]
impl BaseMotion {
    /// A base with pose `world_from_base` (4×4; identity), twist `velocity` `[ω; v]` (base
    /// axes; zero) and spatial acceleration `acceleration` `[ω̇; v̇ − Rᵀg]` (gravity folded in;
    /// zero).
    #[new]
    #[pyo3(signature = (world_from_base=None, velocity=None, acceleration=None))]
    fn new(world_from_base: Option<&Bound<'_, PyAny>>, velocity: Option<&Bound<'_, PyAny>>, acceleration: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let mut b = dhm_core::BaseMotion::fixed(Vec3::zeros());
        if let Some(x) = world_from_base {
            b.world_from_base = pose("world_from_base", &array2_like("world_from_base", x)?)?;
        }
        if let Some(v) = velocity {
            b.velocity = motion("velocity", &array1_like("velocity", v)?)?;
        }
        if let Some(a) = acceleration {
            b.acceleration = motion("acceleration", &array1_like("acceleration", a)?)?;
        }
        Ok(Self { inner: b })
    }
    /// A base at rest at `world_from_base` (identity) in gravity `gravity` (world frame, m/s²).
    #[staticmethod]
    #[pyo3(signature = (gravity, world_from_base=None))]
    fn fixed(gravity: &Bound<'_, PyAny>, world_from_base: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let g = vec3("gravity", &array1_like("gravity", gravity)?)?;
        let x = match world_from_base {
            Some(x) => pose("world_from_base", &array2_like("world_from_base", x)?)?,
            None => dhm_core::spatial::SpatialTransform::identity(),
        };
        Ok(Self { inner: dhm_core::BaseMotion::fixed_at(x, g) })
    }
    /// Pose 4×4.
    #[getter]
    fn world_from_base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        pose_array(py, &self.inner.world_from_base)
    }
    /// Twist `[ω; v]`.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.velocity.to_vec6().as_slice())
    }
    /// Spatial acceleration, gravity folded in.
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, self.inner.acceleration.to_vec6().as_slice())
    }
    fn __repr__(&self) -> String {
        let b = &self.inner;
        format!(
            "BaseMotion(translation={:?}, rotation_xyzw={:?}, velocity={:?}, acceleration={:?})",
            b.world_from_base.translation.as_slice(),
            b.world_from_base.quaternion().coords.as_slice(),
            b.velocity.to_vec6().as_slice(),
            b.acceleration.to_vec6().as_slice()
        )
    }
}

fn base_or_rest(base: Option<&BaseMotion>) -> dhm_core::BaseMotion {
    base.map_or(dhm_core::BaseMotion::fixed(Vec3::zeros()), |b| b.inner)
}

fn fext_of(model: &dhm_core::Model, fext: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<Force>>> {
    fext.map(|f| wrenches("fext", &array2_like("fext", f)?, model.num_bodies())).transpose()
}

fn frame_of(model: &dhm_core::Model, frame: &Bound<'_, PyAny>) -> PyResult<FrameId> {
    if let Ok(i) = frame.extract::<usize>() {
        if i >= model.frames().len() {
            return Err(error(Kind::OutOfRange, format!("frame {i}: the model has {} frames", model.frames().len())));
        }
        return Ok(FrameId(i));
    }
    let name: String = frame.extract().map_err(|_| error(Kind::Data, "frame: expected a frame name (str) or index (int)"))?;
    model.frame_id(&name).py()
}

/// Forward kinematics: body poses in `data` (see `Data.body_pose`, `frame_pose`).
#[pyfunction]
#[pyo3(signature = (model, data, q, base=None))]
fn forward_kinematics(model: &Model, mut data: PyRefMut<'_, Data>, q: &Bound<'_, PyAny>, base: Option<&BaseMotion>) -> PyResult<()> {
    data.check(&model.inner)?;
    let q = finite_vector("q", &array1_like("q", q)?, model.inner.nv())?;
    algo::forward_kinematics(&model.inner, &mut data.inner, &base_or_rest(base), &q).py()?;
    algo::update_frame_placements(&model.inner, &mut data.inner);
    Ok(())
}

/// `world_from_frame` of a frame (name or index) after `forward_kinematics`, 4×4.
#[pyfunction]
fn frame_pose<'py>(py: Python<'py>, model: &Model, data: PyRef<'_, Data>, frame: &Bound<'_, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    data.check(&model.inner)?;
    let f = frame_of(&model.inner, frame)?;
    Ok(pose_array(py, &data.inner.world_from_frame[f.0]))
}

/// The 6×nv Jacobian of a frame at q (rows `[angular; linear]`): `reference` is `"world"`
/// (spatial, about the world origin), `"local"` (frame axes) or `"local_world_aligned"` (frame
/// origin, world axes; the default).
#[pyfunction]
#[pyo3(signature = (model, data, q, frame, reference="local_world_aligned", base=None))]
fn frame_jacobian<'py>(
    py: Python<'py>,
    model: &Model,
    mut data: PyRefMut<'_, Data>,
    q: &Bound<'_, PyAny>,
    frame: &Bound<'_, PyAny>,
    reference: &str,
    base: Option<&BaseMotion>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let f = frame_of(m, frame)?;
    let r = reference_of(reference)?;
    let q = finite_vector("q", &array1_like("q", q)?, m.nv())?;
    algo::forward_kinematics(m, &mut data.inner, &base_or_rest(base), &q).py()?;
    let j = algo::frame_jacobian(m, &mut data.inner, f, r);
    let flat: Vec<f64> = (0..6).flat_map(|i| (0..m.nv()).map(move |k| (i, k))).map(|(i, k)| j[(i, k)]).collect();
    Ok(flat_matrix(py, flat, 6, m.nv()))
}

fn reference_of(reference: &str) -> PyResult<ReferenceFrame> {
    match reference {
        "world" => Ok(ReferenceFrame::World),
        "local" => Ok(ReferenceFrame::Local),
        "local_world_aligned" => Ok(ReferenceFrame::LocalWorldAligned),
        _ => Err(error(Kind::Data, format!("reference: expected 'world', 'local' or 'local_world_aligned', got '{reference}'"))),
    }
}

/// The twist `[ω; v]` of a frame at (q, v), the base's motion included: `"local"` (frame axes,
/// about the frame origin), `"local_world_aligned"` (world axes, about the frame origin; the
/// default, `frame_jacobian(...) @ v` on a base at rest) or `"world"` (world axes, about the
/// world origin) [rad/s, m/s].
#[pyfunction]
#[pyo3(signature = (model, data, q, v, frame, reference="local_world_aligned", base=None))]
#[allow(clippy::too_many_arguments)]
fn frame_velocity<'py>(
    py: Python<'py>,
    model: &Model,
    mut data: PyRefMut<'_, Data>,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    frame: &Bound<'_, PyAny>,
    reference: &str,
    base: Option<&BaseMotion>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let f = frame_of(m, frame)?;
    let r = reference_of(reference)?;
    let (q, v) = (finite_vector("q", &array1_like("q", q)?, m.nv())?, finite_vector("v", &array1_like("v", v)?, m.nv())?);
    algo::forward_kinematics_vel(m, &mut data.inner, &base_or_rest(base), &q, &v).py()?;
    algo::update_frame_placements(m, &mut data.inner);
    let t = algo::frame_velocity_in(m, &data.inner, f, r);
    let (w, lin) = (t.angular, t.linear);
    Ok(array1(py, &[w.x, w.y, w.z, lin.x, lin.y, lin.z]))
}

/// Inverse dynamics: τ such that (q, v) accelerates at `a` [N·m].
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, base=None, fext=None))]
#[allow(clippy::too_many_arguments)]
fn rnea<'py>(
    py: Python<'py>,
    model: &Model,
    mut data: PyRefMut<'_, Data>,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    a: &Bound<'_, PyAny>,
    base: Option<&BaseMotion>,
    fext: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let (q, v, a) = (
        finite_vector("q", &array1_like("q", q)?, m.nv())?,
        finite_vector("v", &array1_like("v", v)?, m.nv())?,
        finite_vector("a", &array1_like("a", a)?, m.nv())?,
    );
    let fext = fext_of(m, fext)?;
    let tau = algo::rnea(m, &mut data.inner, &base_or_rest(base), &q, &v, &a, fext.as_deref()).py()?;
    Ok(array1(py, tau.as_slice()))
}

/// Forward dynamics: the joint accelerations under τ [rad/s²].
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, base=None, fext=None))]
#[allow(clippy::too_many_arguments)]
fn aba<'py>(
    py: Python<'py>,
    model: &Model,
    mut data: PyRefMut<'_, Data>,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    tau: &Bound<'_, PyAny>,
    base: Option<&BaseMotion>,
    fext: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let (q, v, tau) = (
        finite_vector("q", &array1_like("q", q)?, m.nv())?,
        finite_vector("v", &array1_like("v", v)?, m.nv())?,
        finite_vector("tau", &array1_like("tau", tau)?, m.nv())?,
    );
    let fext = fext_of(m, fext)?;
    let ddq = algo::aba(m, &mut data.inner, &base_or_rest(base), &q, &v, &tau, fext.as_deref()).py()?;
    if ddq.iter().any(|x| !x.is_finite()) {
        let why = m.check_dynamics().err().map_or_else(String::new, |e| format!(": {e}"));
        return Err(error(Kind::NonFinite, format!("aba: non-finite joint accelerations{why}")));
    }
    Ok(array1(py, ddq.as_slice()))
}

/// The joint-space mass matrix M(q) [kg·m²], nv×nv.
#[pyfunction]
fn crba<'py>(py: Python<'py>, model: &Model, mut data: PyRefMut<'_, Data>, q: &Bound<'_, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let q = finite_vector("q", &array1_like("q", q)?, m.nv())?;
    let mm = algo::crba(m, &mut data.inner, &q).py()?;
    let n = m.nv();
    let flat: Vec<f64> = (0..n * n).map(|k| mm[(k / n, k % n)]).collect();
    Ok(flat_matrix(py, flat, n, n))
}

/// Nonlinear effects b = C(q, v) v + g(q) (and the external wrenches) [N·m].
#[pyfunction]
#[pyo3(signature = (model, data, q, v, base=None, fext=None))]
fn nonlinear_effects<'py>(
    py: Python<'py>,
    model: &Model,
    mut data: PyRefMut<'_, Data>,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    base: Option<&BaseMotion>,
    fext: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let (q, v) = (finite_vector("q", &array1_like("q", q)?, m.nv())?, finite_vector("v", &array1_like("v", v)?, m.nv())?);
    let fext = fext_of(m, fext)?;
    let b = algo::nonlinear_effects(m, &mut data.inner, &base_or_rest(base), &q, &v, fext.as_deref()).py()?;
    Ok(array1(py, b.as_slice()))
}

/// Kinetic energy [J] (the base's motion included).
#[pyfunction]
#[pyo3(signature = (model, data, q, v, base=None))]
fn kinetic_energy(model: &Model, mut data: PyRefMut<'_, Data>, q: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>, base: Option<&BaseMotion>) -> PyResult<f64> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let (q, v) = (finite_vector("q", &array1_like("q", q)?, m.nv())?, finite_vector("v", &array1_like("v", v)?, m.nv())?);
    algo::kinetic_energy(m, &mut data.inner, &base_or_rest(base), &q, &v).py()
}

/// Potential energy −Σ mᵢ gᵀ cᵢ [J] in gravity `gravity` (world frame).
#[pyfunction]
#[pyo3(signature = (model, data, q, gravity, base=None))]
fn potential_energy(model: &Model, mut data: PyRefMut<'_, Data>, q: &Bound<'_, PyAny>, gravity: &Bound<'_, PyAny>, base: Option<&BaseMotion>) -> PyResult<f64> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let q = finite_vector("q", &array1_like("q", q)?, m.nv())?;
    let g = vec3("gravity", &array1_like("gravity", gravity)?)?;
    algo::potential_energy(m, &mut data.inner, &base_or_rest(base), &q, &g).py()
}

/// The centre of mass (world frame) \[m\] and the total mass \[kg\].
#[pyfunction]
#[pyo3(signature = (model, data, q, base=None))]
fn center_of_mass<'py>(
    py: Python<'py>,
    model: &Model,
    mut data: PyRefMut<'_, Data>,
    q: &Bound<'_, PyAny>,
    base: Option<&BaseMotion>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
    data.check(&model.inner)?;
    let m = &model.inner;
    let q = finite_vector("q", &array1_like("q", q)?, m.nv())?;
    let (c, mass) = algo::center_of_mass(m, &mut data.inner, &base_or_rest(base), &q).py()?;
    Ok((array1(py, c.as_slice()), mass))
}

/// Registers the classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_class::<Data>()?;
    m.add_class::<BaseMotion>()?;
    m.add_function(wrap_pyfunction!(forward_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(frame_pose, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(frame_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(rnea, m)?)?;
    m.add_function(wrap_pyfunction!(aba, m)?)?;
    m.add_function(wrap_pyfunction!(crba, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(center_of_mass, m)?)?;
    Ok(())
}
