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
//! The model follows PteraSoftware 5.1.0's unsteady ring VLM (same lattice, time step,
//! wake shedding, Lamb–Oseen/Squire core growth, and its core radius r_c0 = 0.03 × chord
//! on the bound rings as on the wake rings) so that its histories in
//! `shared/reference/ptera` are a direct check; see `tests/panel_method.rs`. What
//! PteraSoftware does, read from its source (`unsteady_ring_vortex_lattice_method.py`,
//! `_aerodynamics_functions.py`, `_core.py`): type-5 symmetry builds a second, "Reflected
//! wing" whose panel corners are the mirror images of the first wing's (nothing is merged or
//! removed near the plane of symmetry, and its induced velocities are summed like any
//! other wing's) — our mirror image; the flapping rotation `angles_Gs_to_Wn_ixyz` is
//! applied intrinsically x then y about the leading-edge root point (rotationPointOffset
//! 0), the root cross section rotating with the wing — our R = Rx(∓δ) Ry(γ) about the root
//! leading edge; every line vortex is regularised as `c = r0² r_c²`,
//! `r_c² = r_c0² + 4 λ (ν + a_s |Γ|) age` (age 0 for bound rings, (c + 1) Δt for wake row c
//! counted from the newest).
//!
//! Validation: steady wing against PteraSoftware's steady solver (0.7 %), static wing
//! against its unsteady solver for root gaps 0.01–5 mm (prescribed wake: four digits),
//! flapping wing with the prescribed wake, 1 mm root gap at 8 and 16 m/s and 5 mm gap: mean
//! CL, first harmonic and mean CD to four digits; with the free wake (below) as ensemble
//! means within the brief's tolerances; mid-span section of an aspect ratio 40
//! wing in plunge against Theodorsen (|L| −0.8 %, phase 0.05 deg), Kelvin's theorem and
//! mirror symmetry to round-off. Details and the benchmark: `docs/panel-method.md`.
//!
//! The free wake with the 1 mm root gap is chaotic: the two wing roots (pitched 10 deg about
//! the leading edge, flapped about the root leading edge) swing through the plane of
//! symmetry near the trailing edge at the bottom of the stroke, the wing and its mirror
//! image interpenetrate there (in PteraSoftware too), and their root wake vertices pass
//! within a core radius of the other wing's root filaments. From step 47 any round-off
//! difference grows tenfold every two or three steps — in PteraSoftware itself, whose
//! reruns with the free stream changed by 1e-12 move its last-cycle mean CL by up to
//! 1.6 % — and the flow breaks the mirror symmetry (PteraSoftware's side force reaches
//! |CY| 0.11). The free-wake tests therefore solve both wings (`mirror = false`) and
//! compare the mean of an ensemble of runs perturbed at round-off level: within 1 % in
//! mean CL, 1.1 % in the first harmonic, 0.0006 in CD (2 cycles, 1 cycle and the whole
//! wake). The mirrored half-solve gives the symmetric flow, whose first harmonic is 5 %
//! lower.
//!
//! Cost: one step evaluates the wake's filaments (each ring's four legs, as PteraSoftware; or,
//! with `PanelConfig::ring_cores = false`, each shared edge once with its net circulation —
//! half as many; mirrored in symmetric flight) at every wake vertex: O(N²) directly, or
//! O(N log N) with the Barnes–Hut tree (`PanelConfig::tree_theta`; multipoles to second
//! order, so θ = [`TREE_THETA`] = 0.4 changes the prescribed-wake loads by 0.01 %), which
//! also carries the bound rings' velocity to the far wake vertices.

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
