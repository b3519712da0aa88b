//! Error types. Numerical outcomes (an IK that does not converge) are statuses, not errors.

use std::borrow::Cow;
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
    /// A malformed TOML data file read from `path`.
    #[error("body data file '{path}': {source}")]
    TomlFile {
        /// The path.
        path: String,
        /// The parser's error (line, column, key); boxed to keep the error small.
        source: Box<toml::de::Error>,
    },
    /// A malformed URDF file: the URDF error (its element and line) as the source.
    #[error("{0}")]
    Urdf(#[from] crate::urdf::UrdfError),
    /// Reading a file failed.
    #[error("reading '{path}': {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
}

/// A non-finite number (NaN or ±∞) where a finite one is required: the one error every dhm-core
/// error wraps for it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("non-finite value in {quantity} at index {index}{}", entry_suffix(entry))]
pub struct NonFiniteError {
    /// The quantity (an argument, an input or the state), e.g. `seat specific force`.
    pub quantity: Cow<'static, str>,
    /// The first offending index within it.
    pub index: usize,
    /// What that index is, where the quantity has named entries (e.g. `joint 'r_elbow_flex'`).
    pub entry: Option<String>,
}

fn entry_suffix(entry: &Option<String>) -> String {
    entry.as_ref().map(|e| format!(" ({e})")).unwrap_or_default()
}

impl NonFiniteError {
    /// The error for entry `index` of `quantity`.
    pub fn new(quantity: impl Into<Cow<'static, str>>, index: usize) -> Self {
        Self { quantity: quantity.into(), index, entry: None }
    }

    /// The same error naming what its index is.
    #[must_use]
    pub fn entry(mut self, entry: impl Into<String>) -> Self {
        self.entry = Some(entry.into());
        self
    }
}

/// Returns an error naming the first non-finite entry of `x`.
pub fn check_finite<'a>(quantity: impl Into<Cow<'static, str>>, x: impl IntoIterator<Item = &'a f64>) -> Result<(), NonFiniteError> {
    match first_non_finite(x) {
        Some(index) => Err(NonFiniteError::new(quantity, index)),
        None => Ok(()),
    }
}

/// The index of the first non-finite entry of `x` (for a quantity whose name is built only
/// when there is one).
pub fn first_non_finite<'a>(x: impl IntoIterator<Item = &'a f64>) -> Option<usize> {
    x.into_iter().position(|v| !v.is_finite())
}

/// An argument outside what the function accepts (a time step that is not positive, a count
/// of zero, a bound the other way round), naming the argument and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{argument}: {why}")]
pub struct InvalidInput {
    /// The argument, e.g. `dt`.
    pub argument: Cow<'static, str>,
    /// What is wrong with it, with the value received.
    pub why: String,
}

impl InvalidInput {
    /// The error for `argument`.
    pub fn new(argument: impl Into<Cow<'static, str>>, why: impl Into<String>) -> Self {
        Self { argument: argument.into(), why: why.into() }
    }
}

/// Checks a time step, the value of `argument`: finite and > 0.
pub fn check_dt(argument: impl Into<Cow<'static, str>>, dt: f64) -> Result<(), InvalidInput> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(InvalidInput::new(argument, format!("the time step must be finite and > 0 s, got {dt}")))
    }
}

/// A state that cannot enter the algorithms: wrong size or non-finite.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StateError {
    /// Wrong length.
    #[error(transparent)]
    Dim(#[from] DimError),
    /// A NaN or infinite entry (its entry names the joint).
    #[error(transparent)]
    NonFinite(#[from] NonFiniteError),
}
