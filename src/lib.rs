//! # animalopter
//!
//! A flapping-wing micro air vehicle ("animalopter") flight simulator after Lasek, Pietrucha,
//! Sibilski & Złocka, *A study of flight dynamics and automatic control of an animalopter*,
//! shipped as two FMI 2.0 co-simulation FMUs.
//!
//! This crate is the project under one name: it re-exports the workspace's layers
//! (`docs/architecture.md`), bottom up:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`kinematics`], [`aero`], [`dynamics`], [`flight`], [`trim`], [`trim_point`] | `animalopter-physics` | the physics |
//! | [`control`] | `animalopter-control` | the NID controller and its cycle-averaged model |
//! | [`fmi`] | `animalopter-fmi` | the generic FMI 2.0 export layer |
//! | [`models`] | `animalopter-fmu`, `nid-controller-fmu` | the two FMU models on that layer |
//!
//! Conventions (`docs/conventions.md`): SI units everywhere inside, angles in radians; body
//! axes x forward, y to the right wing, z down; O is the midpoint of the two flapping hinge
//! lines at the root leading edge.

pub use animalopter_control as control;
pub use animalopter_fmi as fmi;
pub use animalopter_physics::{aero, atmosphere, dynamics, flight, kinematics, trim, trim_point};

/// The two FMU models: the plant ([`Plant`]) and the controller ([`Controller`]).
pub mod models {
    pub use animalopter_fmu::{plant, vehicle, Plant, PlantVar};
    pub use atmosphere_fmu::{atmosphere, Atmosphere, AtmosphereVar};
    pub use nid_controller_fmu::{controller, Controller, ControllerVar};
}
