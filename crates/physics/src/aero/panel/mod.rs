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
//! The model follows PteraSoftware 5.1.0's unsteady ring VLM (same lattice, time step, wake
//! shedding, Lamb–Oseen/Squire core growth, and its core radius r_c0 = 0.03 × chord on the
//! bound rings as on the wake rings), so that its histories in `tests/reference/ptera/` are a
//! direct check (`tests/panel_method.rs`). Every line vortex is regularised with
//! `r_c² = r_c0² + 4 λ (ν + a_s |Γ|) age` (age 0 for bound rings, (c + 1) Δt for wake row c
//! counted from the newest). The left wing is either solved (as PteraSoftware's "Reflected
//! wing", whose panel corners are the mirror images of the right wing's) or, in symmetric
//! flight, taken as the right wing's mirror image (`PanelConfig::mirror`).
//!
//! With the paper's 1 mm root gap the wing roots (pitched 10 deg about the leading edge,
//! flapped about the root leading edge) swing through the plane of symmetry near the trailing
//! edge at the bottom of the stroke: the two wings interpenetrate there, in PteraSoftware too,
//! and with a free wake their root wake vertices pass within a core radius of the other wing's
//! root filaments. That flow is chaotic (round-off differences grow by orders of magnitude
//! within tens of steps) and breaks the mirror symmetry, so the free-wake comparisons solve
//! both wings and compare ensemble means (`docs/panel-method.md`). The plant instead joins the
//! two roots' wakes into one sheet (`PanelConfig::joined_root_wake`), which makes the flow
//! regular and removes the load spikes the roots' vortex pair causes.
//!
//! Cost: one step evaluates the wake's filaments (each ring's four legs, as PteraSoftware; or,
//! with `PanelConfig::ring_cores = false`, each shared edge once with its net circulation —
//! half as many; mirrored in symmetric flight) at every wake vertex: O(N²) directly, or
//! O(N log N) with the Barnes–Hut tree (`PanelConfig::tree_theta`; multipoles to second
//! order), which also carries the bound rings' velocity to the far wake vertices.

pub mod biot_savart;
pub mod camber;
pub mod lattice;
pub mod solver;
pub mod tree;
pub mod vtk;

pub use biot_savart::CoreModel;
pub use camber::Camber;
pub use solver::{PanelConfig, PanelSolver, StepLoads};
pub use tree::TREE_THETA;
