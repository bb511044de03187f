//! The Animalopter plant FMU: the vehicle in flight ([`animalopter_physics::flight`]) behind the
//! variable table of [`plant`], with the airframe parameters it shares with the NidController
//! FMU declared once in [`vehicle`].
//!
//! Built as an rlib for the tests and the packager; with the `export` feature (which `fmu-build`
//! turns on when it builds the shared library) the generic layer's `export_fmi2!` defines the
//! FMI 2.0 C functions for [`Plant`].

pub mod plant;
pub mod vehicle;

pub use plant::{Plant, PlantVar};

/// For the macros of [`vehicle`] expanded in another FMU crate.
#[doc(hidden)]
pub use animalopter_fmi;

#[cfg(feature = "export")]
animalopter_fmi::export_fmi2!(crate::Plant);
