//! dhm-core
