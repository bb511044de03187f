//! The two FMU models on the generic FMI layer: thin adapters from the variable table to the
//! physics.

pub mod controller;
pub mod plant;
pub mod vehicle;

pub use controller::{Controller, ControllerVar};
pub use plant::{Plant, PlantVar};
