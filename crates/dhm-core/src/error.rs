//! Error types. Numerical outcomes (an IK that does not converge) are statuses, not errors.

use thiserror::Error;

/// A vector or matrix of the wrong size was passed to an algorithm.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{what}: expected length {expected}, got {got}")]
pub struct DimError {
    /// Which argument.
    pub what: &'static str,
    /// Expected length.
    pub expected: usize,
    /// Length received.
    pub got: usize,
}

/// Checks a length, naming the argument.
#[inline]
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), DimError> {
    if expected == got {
        Ok(())
    } else {
        Err(DimError { what, expected, got })
    }
}

/// Errors building, loading or querying a model.
#[derive(Debug, Error)]
pub enum ModelError {
    /// Two bodies, joints or frames share a name.
    #[error("duplicate {kind} name '{name}'")]
    DuplicateName {
        /// "body", "joint" or "frame".
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A name that the model does not have.
    #[error("unknown {kind} '{name}'")]
    UnknownName {
        /// "body", "joint", "frame" or "segment".
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// An index out of range.
    #[error("{kind} index {index} out of range (model has {len})")]
    IndexOutOfRange {
        /// What kind of index.
        kind: &'static str,
        /// The index.
        index: usize,
        /// How many there are.
        len: usize,
    },
    /// An invalid value in the model description.
    #[error("{what}: {why}")]
    Invalid {
        /// Where (e.g. `joint 'r_elbow_flex' limits`).
        what: String,
        /// What is wrong.
        why: String,
    },
    /// A malformed TOML data file.
    #[error("malformed body data file: {0}")]
    Toml(#[from] toml::de::Error),
    /// A malformed URDF file.
    #[error("URDF: {0}")]
    Urdf(String),
    /// Reading a file failed.
    #[error("reading '{path}': {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
}

/// A non-finite number where a finite one is required.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("non-finite value in {what} at index {index}")]
pub struct NonFiniteError {
    /// The quantity.
    pub what: &'static str,
    /// The first offending index.
    pub index: usize,
}

/// Returns an error naming the first non-finite entry of `x`.
pub fn check_finite<'a>(what: &'static str, x: impl IntoIterator<Item = &'a f64>) -> Result<(), NonFiniteError> {
    match x.into_iter().position(|v| !v.is_finite()) {
        Some(index) => Err(NonFiniteError { what, index }),
        None => Ok(()),
    }
}

/// A state that cannot enter the algorithms: wrong size or non-finite.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StateError {
    /// Wrong length.
    #[error(transparent)]
    Dim(#[from] DimError),
    /// A NaN or infinite entry.
    #[error("non-finite value in {what} at index {index} (joint '{joint}')")]
    NonFinite {
        /// "q" or "v".
        what: &'static str,
        /// The entry.
        index: usize,
        /// Its joint's name.
        joint: String,
    },
}
