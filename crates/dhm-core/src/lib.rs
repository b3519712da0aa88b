//! # dhm-core — the human
//!
//! Spatial algebra ([`spatial`]), the kinematic tree ([`Model`], [`Data`], [`State`]), the
//! rigid-body algorithms ([`algo`]: forward kinematics, Jacobians, RNEA, ABA, CRBA, energy), the
//! built-in human ([`anthropometry`]) and URDF import/export ([`urdf`]).
//!
//! Conventions: SI units and radians; spatial vectors `[angular; linear]`; transforms named
//! `a_from_b`; human frames x forward, y left, z up in the upright reference posture.
#![warn(missing_docs)]
// No `expect` in library code either: a panic only for a broken internal invariant,
// allowed where it is one, with the reason beside it. Unit tests may expect.
#![cfg_attr(not(test), deny(clippy::expect_used))]

pub mod algo;
pub mod anthropometry;
pub mod control;
pub mod error;
pub mod files;
pub mod human;
pub mod ik;
pub mod math;
pub mod model;
pub mod samples;
pub mod spatial;
pub mod urdf;

pub use anthropometry::{BodyData, HumanModel, Limb, LimbChain, Sex, Subject, TorsoDims};
pub use control::ControlParams;
pub use error::{DimError, InvalidInput, ModelError, NonFiniteError, StateError};
pub use human::{ExternalWrench, FrameKey, Human, HumanBuilder, HumanError, HumanOutputs, HumanState, Integrator, LimbOutputs, SeatMotion, StepInputs};
pub use ik::{IkError, IkResult, IkSettings, IkStatus, IkTarget, LimbIk, TorsoPrism};
pub use model::{BaseMotion, Body, BodyId, Data, Frame, FrameId, FrameKind, Joint, JointKind, JointLimits, Model, ModelBuilder, State, SubModel};
