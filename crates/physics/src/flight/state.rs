//! The plant's dynamic state ([`FlightState`]: body, lag states, panel solver, clock,
//! controls, cycle-mean accumulators), the clock's time and save/restore.

use super::{AeroModel, FlightSim};
use crate::aero::panel::{PanelSolver, StepLoads};
use crate::dynamics::{Controls, RigidBodyState};
use serde::{Deserialize, Serialize};

/// Running integrals for the cycle means.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleMeans {
    /// ∫CL dt, ∫CD dt, ∫Cm dt since the start of the current cycle (s).
    pub integral: [f64; 3],
    /// Wing CL, CD, Cm at the last grid point (the left end of the next trapezoid).
    pub grid: [f64; 3],
    /// Means over the last complete cycle: CL, CD, Cm.
    pub last: [f64; 3],
}

/// The panel method's part of the state (`aeroModel = panel`): the solver (lattice, wake,
/// circulations, clock) and the loads it holds over the current panel step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PanelState {
    /// The vortex-lattice solver; its wake vertices are in body axes (flight module docs).
    pub solver: PanelSolver,
    /// Panel steps taken since t = 0 (step k is at t = k·Δt_p).
    pub steps: u64,
    /// Loads of the last panel step, held over the panel step.
    pub loads: StepLoads,
    /// Body (v, ω) at the last panel step (m/s, rad/s, body axes).
    pub motion: [f64; 6],
    /// Body acceleration the last panel step saw through its dΓ/dt term: the backward
    /// difference of (v, ω) over Δt_p (m/s², rad/s²).
    pub seen_acceleration: [f64; 6],
}

/// The complete dynamic state: restoring it (clone or serde) continues bit-identically.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlightState {
    /// Body state.
    pub body: RigidBodyState<f64>,
    /// Strip-theory lag states ([`StripTheory::n_states`] layout; empty with the panel method).
    ///
    /// [`StripTheory::n_states`]: crate::aero::strip::StripTheory::n_states
    pub lag: Vec<f64>,
    /// Panel-method state (`aeroModel = panel` only).
    #[serde(default)]
    pub panel: Option<PanelState>,
    /// Index of the last internal grid point passed; t = step·h0 + offset.
    pub step: u64,
    /// Time past that grid point (s), in [0, h0).
    pub offset: f64,
    /// Controls (γ0, δ_H) (rad).
    pub controls: Controls<f64>,
    /// Wind: the air mass's velocity over the earth, north-east-down (m/s), held like the
    /// controls (uniform over the vehicle).
    pub wind: [f64; 3],
    /// Cycle-mean accumulators.
    pub means: CycleMeans,
}

impl FlightSim {
    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.state.step as f64 * self.h0 + self.state.offset
    }

    /// The state (for save/restore).
    pub fn state(&self) -> &FlightState {
        &self.state
    }

    /// Restores a state from [`Self::state`] of a plant with the same configuration.
    pub fn set_state(&mut self, s: FlightState) -> Result<(), String> {
        let panel = self.config.aero_model == AeroModel::Panel;
        let n_lag = if panel { 0 } else { self.theory.n_states() };
        if s.lag.len() != n_lag {
            return Err(format!(
                "state has {} lag states, the configuration {n_lag}",
                s.lag.len(),
            ));
        }
        if s.panel.is_some() != panel {
            return Err("state and configuration differ in the aerodynamic model".into());
        }
        if let Some(p) = &s.panel {
            if *p.solver.config() != self.config.panel.panel_config(&self.config.vehicle) {
                return Err("state's panel lattice differs from the configuration's".into());
            }
        }
        self.state = s;
        // The panel state is keyed by its step count only: a foreign state may share it.
        self.cache = Default::default();
        Ok(())
    }

    /// Sets the controls γ0 (featherAmplitude) and δ_H (tailDeflection) (rad), held until the
    /// next call.
    pub fn set_controls(&mut self, controls: Controls<f64>) {
        self.state.controls = controls;
    }

    /// Sets the wind, the air mass's velocity over the earth in north-east-down axes (m/s),
    /// held until the next call. The body's velocity over the earth does not change with it:
    /// a change is a sharp-edged gust.
    pub fn set_wind(&mut self, wind: [f64; 3]) {
        self.state.wind = wind;
    }

    /// The body state relative to the air: the velocity of O over the air mass,
    /// `v − Cᵀ w_E` in body axes, everything else as `body` (the same state in still air).
    pub(super) fn relative_to_air(&self, body: &RigidBodyState<f64>) -> RigidBodyState<f64> {
        relative_to_air(body, &self.state.wind)
    }
}

/// [`FlightSim::relative_to_air`] for the wind `wind` (NED, m/s).
pub(super) fn relative_to_air(body: &RigidBodyState<f64>, wind: &[f64; 3]) -> RigidBodyState<f64> {
    if *wind == [0.0; 3] {
        return *body;
    }
    let w = body.body_to_earth().transpose() * nalgebra::Vector3::from(*wind);
    RigidBodyState {
        velocity: (body.velocity() - w).into(),
        ..*body
    }
}
