//! Flight dynamics of the animalopter (paper, Section 3, Eq. 1).
//!
//! * [`mass`]: mass properties of the body and the wings, and of the system at an instant;
//! * [`eom`]: Newton–Euler equations of body plus wings in prescribed relative motion;
//! * [`state`]: the rigid-body state (NED position, quaternion, body velocity and rates);
//! * [`tail`]: horizontal and vertical tail, body drag;
//! * [`vehicle`]: vehicle parameters, default sizing and the full right-hand side;
//! * [`integrator`]: RK4 and Dormand–Prince 5(4).
//!
//! The derivation is in `docs/dynamics.md`. Everything that enters the right-hand side is
//! generic over the scalar (`T: RealField + Copy`), so automatic differentiation with
//! `num_dual` runs through the same equations.

pub mod eom;
pub mod integrator;
pub mod mass;
pub mod state;
pub mod tail;
pub mod vehicle;

#[cfg(test)]
mod tests;

pub use eom::{accelerations, momenta, state_derivative, Momenta, Wrench};
pub use mass::{MassModel, PartMass, PartMotion, SystemMass};
pub use state::{EulerAngles, RigidBodyState, StateDerivative, StateVector, STATE_LEN};
pub use vehicle::{Controls, VehicleParams};
