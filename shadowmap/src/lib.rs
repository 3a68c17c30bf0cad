//! shadowmap
