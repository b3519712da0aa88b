//! NumPy arrays in and out, shapes checked with a message that names the argument; nalgebra
//! values are copied through slices (numpy's nalgebra feature may lag the nalgebra we use).

use crate::errors::{error, Kind};
use dhm_core::math::{DVec, Mat3, Vec3};
use dhm_core::spatial::{Force, Motion, SpatialTransform};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A 1-D float64 array (any strides) of length `n` (`None`: any length) as a vector; NaN is the
/// caller's to check where it matters.
pub fn vector(name: &str, a: &PyReadonlyArray1<'_, f64>, n: Option<usize>) -> PyResult<DVec> {
    let len = a.len();
    if let Some(n) = n {
        if len != n {
            return Err(error(Kind::Shape, format!("{name}: expected shape ({n},), got ({len},)")));
        }
    }
    Ok(match a.as_slice() {
        Ok(s) => DVec::from_column_slice(s),
        Err(_) => DVec::from_iterator(len, a.as_array().iter().copied()),
    })
}

/// The first non-finite entry of `v`, as a `NonFiniteError` naming `name` and the index.
pub fn finite(name: &str, v: &[f64]) -> PyResult<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(error(Kind::NonFinite, format!("{name}: non-finite value {} at index {i}", v[i]))),
        None => Ok(()),
    }
}

/// A finite 1-D array of length `n`.
pub fn finite_vector(name: &str, a: &PyReadonlyArray1<'_, f64>, n: usize) -> PyResult<DVec> {
    let v = vector(name, a, Some(n))?;
    finite(name, v.as_slice())?;
    Ok(v)
}

/// A finite 3-vector.
pub fn vec3(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec3> {
    let v = finite_vector(name, a, 3)?;
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// A finite 6-vector `[angular; linear]` as a motion.
pub fn motion(name: &str, a: &PyReadonlyArray1<'_, f64>) -> PyResult<Motion> {
    let v = finite_vector(name, a, 6)?;
    Ok(Motion::new(Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5])))
}

/// `obj` as a C-contiguous float64 array (any array-like: list, tuple, integer array, …).
fn float_array<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyUntypedArray>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let kw = PyDict::new(py);
    kw.set_item("dtype", "float64")?;
    let a = np.call_method("ascontiguousarray", (obj,), Some(&kw)).map_err(|e| error(Kind::Data, format!("{name}: expected an array of numbers ({e})")))?;
    a.cast_into::<PyUntypedArray>().map_err(|_| error(Kind::Data, format!("{name}: expected an array of numbers")))
}

/// A 1-D float64 array-like (a float64 array of any strides is taken as it is).
pub fn array1_like<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray1<'py, f64>> {
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        return Ok(a.readonly());
    }
    let a = float_array(name, obj)?;
    if a.ndim() != 1 {
        return Err(error(Kind::Shape, format!("{name}: expected a 1-D array, got shape {:?}", a.shape())));
    }
    Ok(a.cast_into::<PyArray1<f64>>().map_err(PyErr::from)?.readonly())
}

/// A 2-D float64 array-like (a float64 array of any strides is taken as it is).
pub fn array2_like<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray2<'py, f64>> {
    if let Ok(a) = obj.cast::<PyArray2<f64>>() {
        return Ok(a.readonly());
    }
    let a = float_array(name, obj)?;
    if a.ndim() != 2 {
        return Err(error(Kind::Shape, format!("{name}: expected a 2-D array, got shape {:?}", a.shape())));
    }
    Ok(a.cast_into::<PyArray2<f64>>().map_err(PyErr::from)?.readonly())
}

/// A 2-D array's shape and row-major entries.
fn matrix(name: &str, a: &PyReadonlyArray2<'_, f64>, rows: Option<usize>, cols: usize) -> PyResult<(usize, Vec<f64>)> {
    let shape = a.shape();
    let (r, c) = (shape[0], shape[1]);
    if c != cols || rows.is_some_and(|n| n != r) {
        let want = rows.map_or("n".to_string(), |n| n.to_string());
        return Err(error(Kind::Shape, format!("{name}: expected shape ({want}, {cols}), got ({r}, {c})")));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    finite(name, &v)?;
    Ok((r, v))
}

/// An `(n_bodies, 6)` array of wrenches `[moment; force]`, one per body (body frame, about its
/// origin), as forces.
pub fn wrenches(name: &str, a: &PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<Vec<Force>> {
    let (_, v) = matrix(name, a, Some(n), 6)?;
    Ok(v.chunks(6).map(|w| Force::new(Vec3::new(w[0], w[1], w[2]), Vec3::new(w[3], w[4], w[5]))).collect())
}

/// A 4×4 homogeneous transform (rotation a proper orthonormal matrix to 1e-6, last row
/// `[0, 0, 0, 1]`).
pub fn pose(name: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<SpatialTransform> {
    let (_, m) = matrix(name, a, Some(4), 4)?;
    let r = Mat3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
    let err = (r.transpose() * r - Mat3::identity()).amax();
    if err > 1e-6 || r.determinant() < 0.0 {
        return Err(error(Kind::Data, format!("{name}: the rotation block is not a proper rotation (|RᵀR − I| = {err:e})")));
    }
    if (m[12], m[13], m[14], m[15]) != (0.0, 0.0, 0.0, 1.0) {
        return Err(error(Kind::Data, format!("{name}: the last row must be [0, 0, 0, 1], got {:?}", &m[12..16])));
    }
    Ok(SpatialTransform { rotation: r, translation: Vec3::new(m[3], m[7], m[11]) })
}

/// A 1-D array.
pub fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A transform as a 4×4 homogeneous matrix.
pub fn pose_array<'py>(py: Python<'py>, x: &SpatialTransform) -> Bound<'py, PyArray2<f64>> {
    let r = &x.rotation;
    let t = &x.translation;
    let rows = vec![
        vec![r[(0, 0)], r[(0, 1)], r[(0, 2)], t.x],
        vec![r[(1, 0)], r[(1, 1)], r[(1, 2)], t.y],
        vec![r[(2, 0)], r[(2, 1)], r[(2, 2)], t.z],
        vec![0.0, 0.0, 0.0, 1.0],
    ];
    matrix_array(py, &rows)
}

/// Rows as a 2-D array (all rows of one length).
pub fn matrix_array<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> Bound<'py, PyArray2<f64>> {
    let (r, c) = (rows.len(), rows.first().map_or(0, Vec::len));
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    flat_matrix(py, flat, r, c)
}

/// A row-major buffer as an `(r, c)` array.
pub fn flat_matrix<'py>(py: Python<'py>, flat: Vec<f64>, r: usize, c: usize) -> Bound<'py, PyArray2<f64>> {
    let a = PyArray1::from_vec(py, flat);
    match a.reshape([r, c]) {
        Ok(m) => m,
        // r·c equals the buffer's length by construction.
        Err(_) => unreachable!("reshape of {r}×{c}"),
    }
}

/// A 6-vector `[angular; linear]`.
pub fn motion_array<'py>(py: Python<'py>, m: &Motion) -> Bound<'py, PyArray1<f64>> {
    array1(py, m.to_vec6().as_slice())
}

/// A 6-vector `[moment; force]`.
pub fn force_array<'py>(py: Python<'py>, f: &Force) -> Bound<'py, PyArray1<f64>> {
    array1(py, f.to_vec6().as_slice())
}
