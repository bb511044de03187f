//! Nonlinear inverse dynamics (NID, feedback linearization) flight controller (paper, Section 7,
//! Eqs. 4-9).
//!
//! * [`affine`]: control-affine systems x' = F(x) + G(x) u, y = h(x) (Eqs. 4-5);
//! * [`lie`]: Lie derivatives by forward-mode AD, relative degree (Eqs. 7, 9);
//! * [`nid`]: the decoupling law u = D⁻¹(v − N) with the linear error dynamics of Eq. 8;
//! * [`longitudinal`]: the controller's cycle-averaged model of the vehicle's longitudinal
//!   motion, affine in (γ0, δ_H), with coefficient tables in airspeed ([`spline`]);
//! * [`ripple_filter`], [`predictor`]: removing the flapping ripple from the measurements and
//!   compensating the delay that costs;
//! * [`altitude_hold`]: the outer altitude → pitch loop with anti-windup;
//! * [`cycle_model`]: that model filled from the plant's cycle averages;
//! * [`autopilot`]: all of it assembled as the `NidController` FMU runs it.
//!
//! The design, the FMU's variables and the tests' numbers: `docs/nid-controller.md`.

pub mod affine;
pub mod altitude_hold;
pub mod autopilot;
pub mod cycle_model;
pub mod lie;
pub mod longitudinal;
pub mod nid;
pub mod predictor;
pub mod ring;
pub mod ripple_filter;
pub mod spline;
#[cfg(test)]
mod test_systems;
