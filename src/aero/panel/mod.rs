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
//! The model follows PteraSoftware's unsteady ring VLM (same lattice, time step, wake
//! shedding, Lamb–Oseen/Squire core growth) so that its histories in
//! `shared/reference/ptera` are a direct check; see `tests/panel_method.rs`. Validation:
//! steady wing against PteraSoftware's steady solver (0.2 %), static wing against its
//! unsteady solver for root gaps 0.01–5 mm (≤ 1.6 %), flapping wing with a 5 mm root gap
//! (mean CL −1.5 %, first harmonic −0.8 %, CD −0.001), mid-span section of an aspect
//! ratio 40 wing in plunge against Theodorsen (|L| −0.8 %, phase 0.05 deg), Kelvin's
//! theorem and mirror symmetry to round-off.
//!
//! Known limitation: with the reference case's 1 mm root gap the two wing roots (pitched
//! 10 deg about the leading edge, flapped about the body x axis) swing through the plane of
//! symmetry near the trailing edge at the bottom of the stroke, so the wings interpenetrate
//! there. This lattice then develops large root circulations and root-filament forces (mean
//! CD 0.066 against PteraSoftware's 0.048 with the prescribed wake), which PteraSoftware's
//! histories do not show; the cause of the difference is not identified.
//!
//! Cost: one step evaluates the wake's filaments (each shared ring edge once, with its net
//! circulation; mirrored in symmetric flight) at every wake vertex: O(N²) directly, or
//! O(N log N) with the Barnes–Hut tree (`PanelConfig::tree_theta`, θ = 0.2–0.3 changes the
//! loads by < 0.1 %).

pub mod biot_savart;
pub mod camber;
pub mod lattice;
pub mod solver;
pub mod tree;
pub mod vtk;

pub use biot_savart::CoreModel;
pub use camber::Camber;
pub use solver::{PanelConfig, PanelSolver, StepLoads};
