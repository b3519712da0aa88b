//! # aircraft — a 6-DOF flight model of Roskam's Airplane A
//!
//! A rigid aircraft on a flat earth (the paper's eqs. (12)–(13)) with the Table B1 cruise
//! aerodynamics of Roskam's Airplane A (Cessna 182 class), propulsion along body x with the
//! propeller torque `C_q T`, the ISA atmosphere, wind (constant, the paper's 1-cosine gust
//! eq. (15), Dryden turbulence), control-surface hinge moments, trim, numerical
//! linearisation and modal analysis. It knows nothing of the human model.
//!
//! Conventions: SI units and radians inside (data files may use other units and say so);
//! earth frame NED, body frame FRD at the cg; attitude a body→NED unit quaternion, Euler angles
//! (φ, θ, ψ) as outputs.
//!
//! ```
//! use aircraft::{Aircraft, Wind};
//! let ac = Aircraft::airplane_a();
//! let trim = ac.trim_level(1500.0, 67.0)?;
//! let mut wind = Wind::paper_gust();
//! let mut s = trim.state;
//! for _ in 0..100 {
//!     wind.advance(s.time_s, 0.01, &s);
//!     s = ac.step(0.01, &s, &trim.controls, &wind)?;
//! }
//! let hinge = ac.hinge_moments(&s, &trim.controls, &wind)?;
//! # let _ = hinge;
//! # Ok::<(), aircraft::AircraftError>(())
//! ```
#![warn(missing_docs)]
// No `expect` in library code either: a panic only for a broken internal invariant,
// allowed where it is one, with the reason beside it. Unit tests may expect.
#![cfg_attr(not(test), deny(clippy::expect_used))]

pub mod aero;
pub mod airframe;
pub mod atmosphere;
pub mod eom;
pub mod error;
pub mod linear;
pub mod propulsion;
pub mod state;
pub mod trim;
pub mod wind;

pub use aero::{AirData, Controls, HingeMoments};
pub use airframe::{Airframe, ControlLimits, Limits, Propulsion, PropulsionModel};
pub use atmosphere::{AirState, Atmosphere};
pub use eom::{Aircraft, AlphaDotModel, ModelOptions, SeatMotion, StateDerivative};
pub use error::AircraftError;
pub use linear::{modes, InputMatrix, Mode, ModeKind, StateMatrix};
pub use state::AircraftState;
pub use trim::Trim;
pub use wind::{DrydenParams, DrydenTurbulence, GustFrame, OneMinusCosineGust, TurbulenceSeverity, Wind};
