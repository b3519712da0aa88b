//! The Python module `dhm` (its compiled part `dhm._dhm`): a thin layer over `dhm`, `dhm-core`
//! and `aircraft` that converts arrays and errors and holds no physics of its own.
//!
//! | Python | Rust |
//! | --- | --- |
//! | `Model`, `Data`, `BaseMotion`, `rnea`, `aba`, `crba`, … | `dhm_core::{Model, Data, BaseMotion, algo}` |
//!
//! Errors map to `dhm.errors` in one place ([`errors`]); arrays are NumPy float64, shapes
//! checked ([`convert`]).

mod algo;
mod convert;
mod errors;

use pyo3::prelude::*;

/// The compiled part of the `dhm` package.
#[pymodule]
fn _dhm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    algo::register(m)?;
    Ok(())
}
