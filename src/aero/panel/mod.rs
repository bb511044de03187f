//! Unsteady vortex-lattice method (ring vortices) with a force-free wake (paper, Section 5).
//!
//! * [`biot_savart`]: induced velocity of straight filaments with a growing viscous core;
//! * [`lattice`]: ring lattices on vertex grids, each shared edge once with its net Γ;
//! * [`camber`]: the mean line the lattice lies on (Clark Y or flat plate);
//! * [`solver`]: the time stepping — no penetration, unsteady Bernoulli loads, shedding and
//!   force-free convection of the wake;
//! * [`tree`]: Barnes–Hut approximation of the far wake;
//! * [`vtk`]: `.vtp` output of lattice and wake for ParaView (the paper's Fig. 5).
//!
//! The model reproduces PteraSoftware's unsteady ring VLM (same lattice, time step, wake
//! shedding and core model) so that its histories in `shared/reference/ptera` are a direct
//! check; see `tests/panel_method.rs`.

pub mod biot_savart;
pub mod camber;
pub mod lattice;
pub mod solver;
pub mod tree;
pub mod vtk;

pub use biot_savart::CoreModel;
pub use camber::Camber;
pub use solver::{PanelConfig, PanelSolver, StepLoads};
