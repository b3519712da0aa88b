//! Human-inspired motor control of the limbs (paper II-C, Fig. 3, eqs. 6–11): PT1 reaction-time
//! filters, inverse-dynamics feed-forward, PD, adaptive PD and torque limits. The state that
//! these laws integrate lives in [`crate::human::HumanState`]; the laws themselves are here.

pub mod adaptive;
pub mod filter;
pub mod params;

pub use adaptive::{adaptive_terms, freeze_learning, limit_torque, AdaptiveBounds, AdaptiveTerms, LimbGains, RowMajor7};
pub use params::ControlParams;
