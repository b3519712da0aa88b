//! `dhm` — a digital human model for the dynamic analysis of human–machine interaction.
//!
//! This facade re-exports the human (`dhm_core`); the pilot-in-the-loop coupling with the
//! aircraft lands here with its issue.

pub use dhm_core as core;

pub mod cockpit;
pub mod coupled;
pub mod frames;
pub mod pilot;
pub mod record;
pub mod scenario;
