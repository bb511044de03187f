//! # animalopter
//!
//! A flapping-wing micro air vehicle ("animalopter") flight simulator after Lasek, Pietrucha,
//! Sibilski & Złocka, *A study of flight dynamics and automatic control of an animalopter*.
//!
//! The crate is the physics core and the generic FMI 2.0 co-simulation layer. The two FMUs
//! (`Animalopter`, the plant, and `NidController`) are thin cdylib shells in `fmus/` over the
//! models in [`models`].
//!
//! Conventions (see `docs/conventions.md`): SI units everywhere inside, angles in radians;
//! body axes x forward, y to the right wing, z down; O is the midpoint of the two flapping hinge
//! lines at the root leading edge.

pub mod aero;
pub mod control;
pub mod controller_model;
pub mod dynamics;
pub mod flight;
pub mod fmi;
pub mod kinematics;
pub mod models;
pub mod trim;
pub mod trim_point;

/// Re-exported for [`export_fmi2!`]: the cdylib shells need the C types without depending on
/// libc themselves.
#[doc(hidden)]
pub use libc;
