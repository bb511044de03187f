//! # animalopter-physics
//!
//! The physics of a flapping-wing micro air vehicle ("animalopter") after Lasek, Pietrucha,
//! Sibilski & Złocka, *A study of flight dynamics and automatic control of an animalopter*:
//!
//! * [`kinematics`]: the prescribed wing motion, flapping δ = δ0 sin ωt and feathering
//!   γ = γm + γ0 sin(ωt + λ);
//! * [`aero`]: the two aerodynamic methods, the modified strip theory ([`aero::strip`]) and the
//!   unsteady vortex-lattice method ([`aero::panel`]), and the section polars;
//! * [`dynamics`]: the 6-DOF equations of motion about O with the wings' static moments and
//!   inertia in their relative motion (the paper's Eq. 1), gravity and the horizontal tail;
//! * [`flight`]: the vehicle in flight: configuration, state, stepping, outputs;
//! * [`trim`], [`trim_point`]: periodic level-flight trims and the default trim point;
//! * [`atmosphere`]: the wind: mean wind, Dryden turbulence frozen in the air and sampled along
//!   the track, a discrete gust.
//!
//! It knows nothing of FMI, C or file formats beyond its data tables. Conventions
//! (`docs/conventions.md`): SI units everywhere, angles in radians; body axes x forward, y to the
//! right wing, z down; O is the midpoint of the two flapping hinge lines at the root leading
//! edge.

pub mod aero;
pub mod atmosphere;
pub mod dynamics;
pub mod flight;
pub mod kinematics;
pub mod trim;
pub mod trim_point;
