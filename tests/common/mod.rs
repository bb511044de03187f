//! Helpers shared by the integration tests that load the built FMUs as a C master would.
pub mod fmu_so;
