//! The Atmosphere FMU: the wind a vehicle meets ([`animalopter_physics::atmosphere`]: mean
//! wind, Dryden turbulence sampled along its track, a discrete gust) behind the variable table of
//! [`atmosphere`], for the Animalopter plant's `wind.*` inputs.
//!
//! Built as an rlib for the tests and the packager; with the `export` feature (which `fmu-build`
//! turns on when it builds the shared library) the generic layer's `export_fmi2!` defines the
//! FMI 2.0 C functions for [`Atmosphere`].

pub mod atmosphere;

pub use atmosphere::{Atmosphere, AtmosphereVar};

#[cfg(feature = "export")]
animalopter_fmi::export_fmi2!(crate::Atmosphere);
