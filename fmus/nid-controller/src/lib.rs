//! The NidController FMU: the nonlinear inverse dynamics autopilot
//! ([`animalopter_control::autopilot`]) behind the variable table of [`controller`]. Its copy of
//! the airframe parameters is declared by the plant FMU's crate ([`animalopter_fmu::vehicle`]),
//! so both FMUs name, describe and bound them alike.
//!
//! Built as an rlib for the tests and the packager; with the `export` feature (which `fmu-build`
//! turns on when it builds the shared library) the generic layer's `export_fmi2!` defines the
//! FMI 2.0 C functions for [`Controller`].

pub mod controller;

pub use controller::{Controller, ControllerVar};

#[cfg(feature = "export")]
animalopter_fmi::export_fmi2!(crate::Controller);
