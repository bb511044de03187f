//! The free-flying plant: rigid-body dynamics ([`crate::dynamics`]) driven by the wing
//! aerodynamics ([`crate::aero::strip`] or [`crate::aero::panel`]), the tails and the body
//! drag, integrated on a fixed internal grid. This is the physics the `Animalopter` FMU wraps;
//! it knows nothing of FFI. SI units, angles in rad; loads, velocities and rates in body axes,
//! moments about the body-fixed point O unless said otherwise.
//!
//! # Time grid
//! The internal step is `h0 = T / N`, `N = ceil(1 / step_fraction)` with `T` the flapping period,
//! so the steps divide the period and every cycle boundary is a grid point. [`FlightSim::advance`]
//! steps from grid point to grid point with classic RK4; a communication point that falls
//! between grid points is reached by a shortened step and the next call first completes the
//! interrupted grid interval. Time is kept as (grid index, offset past it), so it never drifts.
//! A communication point within 1e-9·h0 of a grid point snaps onto it: communication steps that
//! are multiples of h0 (1 ms, 10 ms with the default h0 = T/100 = 1 ms at 10 Hz) then see the
//! *same* internal steps and give bit-identical states; other step sizes agree to the
//! integrator's tolerance.
//!
//! # Wind
//! The wind ([`FlightSim::set_wind`]) is the air mass's velocity over the earth, uniform and
//! held over a step. The aerodynamics (wings, panel wake, tails, body drag) sees the body's
//! velocity relative to the air, `v − Cᵀ w_E`; the state keeps the velocity over the earth.
//! The apparent mass acts on the acceleration relative to the air, `v̇ + ω × Cᵀ w_E` in body
//! axes. The initial condition is relative to the air ([`FlightConfig::wind`]).
//!
//! # Apparent mass (algebraic loop)
//! The strip theory's apparent-mass loads depend on the body's accelerations, which the loads
//! determine. The loads are exactly affine in the six accelerations (they enter only the
//! mid-chord upwash rate and the section pitch acceleration; whether a strip is stalled does not
//! depend on them), so at every evaluation the 6×6 added-mass matrix `A` is obtained by
//! summing each strip's rank-one apparent-mass term in the same pass over the strips that gives the
//! loads ([`StripTheory::evaluate_with_added_mass`]; equal to the loads' changes at the six unit
//! accelerations to ~1e-12, the construction [`FlightSim::set_unit_acceleration_added_mass`]
//! selects as the baseline of `examples/bench_plant.rs`), and `(M + A)(v̇, ω̇) = (F', M')` is
//! solved exactly ([`crate::dynamics::eom::accelerations_with_added_mass`]). Lagging the
//! accelerations instead would be cheaper but is unstable in roll: the air's apparent roll
//! inertia of the two wings (2 ∫ρπc²/4 y² dy ≈ 3.3e-5 kg·m²) exceeds the vehicle's own
//! (≈ 2.7e-5 kg·m²), a loop gain above one. So no accelerations are carried in the state: the
//! state is the body, the lag states, the clock and the cycle-mean accumulators.
//!
//! # Tail downwash and cycle means
//! The tail sees the downwash of the wings' mean lift: `CL_mean` of the last complete cycle.
//! `CL_mean`, `CD_mean` (and `Cm_mean`) are trapezoidal integrals of the instantaneous wing
//! coefficients at the internal grid points over a cycle, divided by T (grid points only, so
//! the means, and through the downwash the motion, do not depend on where the communication
//! points fall). At construction the lag states are relaxed over `warm_cycles` cycles from the
//! initial state (see `warm_up`), so that the cycle means exist from t = 0 and the start
//! carries no circulation transient.
//!
//! # Panel method (`aeroModel = panel`)
//! The vortex-lattice solver ([`crate::aero::panel`]) works in body axes; it convects its wake
//! vertices with −(v_O + ω × x) plus the induced velocity, which is the motion of air-fixed
//! points seen from the moving body axes: the wake stays where the air put it. It steps with
//! Δt_p = T/stepsPerCycle at every `panel_substeps`-th grid point (the RK4 grid subdivides the
//! panel step), with the body's motion there; its loads are held over the panel step while RK4
//! integrates the body (explicit, loosely coupled; first order in Δt_p). The panel loads
//! contain the apparent mass of the acceleration the previous step saw (dΓ/dt): one step late,
//! the unstable loop of the previous section. The strip theory therefore serves as a predictor
//! (added-mass partitioning): `L_k + A·â_k − A·a` with A the strip's added-mass matrix and â_k
//! the acceleration the step saw, solved as above, plus `L_qs(m(t)) − L_qs(m_k)`, the
//! quasi-steady change of the loads with the motion since the panel step (the roll damping is
//! as fast as a coarse panel step). The predictor is the *inviscid* strip theory: no stall
//! switching, so the right-hand side stays smooth. `docs/flight.md`, "Panel method", has the
//! analysis and the tests that check it.
//!
//! # Outputs
//! `Fx … Mz` are the total aerodynamic load about O in body axes: both wings (including their
//! apparent mass at the current accelerations), both tails and the body drag; no gravity, no
//! inertial loads. `CL`, `CD`, `Cm` are the wings' alone (`docs/interface.md`). `power` is the
//! wings' aerodynamic power plus the actuators' power against the wings' inertia and weight.
//!
//! # Layout
//! The configuration [`FlightConfig`] and its parts (`config`); the dynamic state
//! [`FlightState`] (`state`); building the plant and its warm-up (`construction`); the RK4
//! stability limit of the internal step (`stability`); stepping and the divergence checks
//! (`stepping`); the right-hand side (`rhs`) and its caches (`caches`); the panel method's
//! coupling (`panel`); the cycle means and cycle averages (`cycle`); the [`Outputs`]
//! (`outputs`).

mod caches;
mod config;
mod construction;
mod cycle;
mod outputs;
mod panel;
mod rhs;
mod stability;
mod state;
mod stepping;

pub use config::{AeroModel, FlightConfig, InitialCondition, PanelSettings, StripSettings};
pub use cycle::CycleAverage;
pub use outputs::Outputs;
pub use stability::RK4_REAL_STABILITY;
pub use state::{CycleMeans, FlightState, PanelState};
pub use stepping::FlightError;

use crate::aero::strip::StripTheory;
use crate::aero::BodyMotion;
use crate::dynamics::RigidBodyState;
use caches::{EvaluationCache, TimePoints};
use std::sync::Arc;
use stepping::RkWork;

/// The free-flying (or wind-tunnel-held) plant.
#[derive(Clone, Debug)]
pub struct FlightSim {
    config: FlightConfig,
    /// The strip theory, shared (never changed after construction but by the benchmark's
    /// [`Self::set_unit_acceleration_added_mass`]): the copies the cycle averages make of the
    /// plant, at every control update of the controller's model, share its section tables.
    theory: Arc<StripTheory>,
    /// Inviscid strip theory: the panel method's predictor (module docs).
    predictor: Arc<StripTheory>,
    steps_per_cycle: u64,
    /// Internal grid steps per panel step (panel method; 1 otherwise).
    panel_substeps: u64,
    h0: f64,
    /// Why the internal step is shorter than `step_fraction` asks, if it is
    /// ([`FlightConfig::limit_step_to_stability`]).
    step_note: Option<String>,
    state: FlightState,
    /// The added mass from six more strip evaluations at unit accelerations instead of the
    /// one-pass analytic one: the baseline of `examples/bench_plant.rs`.
    unit_acceleration_added_mass: bool,
    /// The last evaluation at a step start ([`EvaluationCache`]); interior mutability because
    /// [`Self::outputs`] takes `&self`.
    cache: std::cell::RefCell<EvaluationCache>,
    /// The mass properties and poses of the last time points ([`TimePoints`]).
    times: std::cell::RefCell<TimePoints>,
    /// RK4 buffers ([`RkWork`]).
    work: RkWork,
}

/// (v, ω) of a motion as one array (m/s, rad/s).
fn motion6(m: &BodyMotion) -> [f64; 6] {
    let (v, w) = (m.velocity, m.rates);
    [v.x, v.y, v.z, w.x, w.y, w.z]
}

/// The body's motion relative to still air.
fn motion_of(b: &RigidBodyState<f64>) -> BodyMotion {
    BodyMotion {
        velocity: b.velocity(),
        rates: b.rates(),
    }
}
