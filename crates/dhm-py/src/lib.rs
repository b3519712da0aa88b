//! The Python module `dhm` (its compiled part `dhm._dhm`): a thin layer over `dhm`, `dhm-core`
//! and `aircraft` that converts arrays and errors and holds no physics of its own.
//!
//! | Python | Rust |
//! | --- | --- |
//! | `Model`, `Data`, `BaseMotion`, `rnea`, `aba`, `crba`, … | `dhm_core::{Model, Data, BaseMotion, algo}` |
//! | `Aircraft`, `AircraftState`, `Controls`, `Wind`, `Trim`, `Mode`, … | `aircraft` ([`aircraft`]) |
//! | `Scenario`, `Simulation`, `Run` | `dhm::{scenario, coupled::CoupledSim, study}` ([`study`]) |
//!
//! Errors map to `dhm.errors` in one place ([`errors`]); arrays are NumPy float64, shapes
//! checked ([`convert`]).

mod aircraft;
mod algo;
mod convert;
mod errors;
mod human;
mod study;

use pyo3::prelude::*;

/// The compiled part of the `dhm` package.
#[pymodule]
fn _dhm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    algo::register(m)?;
    human::register(m)?;
    aircraft::register(m)?;
    study::register(m)?;
    Ok(())
}
