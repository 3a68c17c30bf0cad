//! Shared scenes of the integration tests.

pub mod fig02;
