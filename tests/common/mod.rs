//! Helpers shared by the integration tests that load the built FMUs as a C master would.
pub mod c_logger;
pub mod fmu_so;
