//! Placeholder; the aircraft crate is being written.
