//! Building the plant ([`FlightSim::new`]): the parameter checks, the internal grid (flight
//! module docs, "Time grid"; shortened to the lag states' stability limit if asked), the
//! warm-up that relaxes the lag states and the cycle means before t = 0, restarts, and the
//! configuration's accessors.

use super::stability::check_lag_stability;
use super::state::relative_to_air;
use super::{motion_of, AeroModel, CycleMeans, FlightConfig, FlightSim, FlightState};
use crate::aero::polar::SectionModel;
use crate::aero::strip::{StripParams, StripTheory};
use crate::dynamics::{Controls, RigidBodyState};
use std::sync::Arc;

impl FlightSim {
    /// Builds the plant: checks the parameters, runs the lag states to periodicity at the
    /// initial motion and sets the cycle means.
    pub fn new(config: FlightConfig, section: SectionModel) -> Result<Self, String> {
        let f = config.step_fraction;
        if !(f > 0.0 && f <= 0.25) {
            return Err(format!("step fraction must be in (0, 1/4], got {f}"));
        }
        let v = &config.vehicle;
        if !(v.wing.frequency > 0.0 && v.wing.frequency.is_finite()) {
            return Err("flap.frequency must be positive".into());
        }
        let ic = config.initial;
        if !(ic.speed.is_finite() && ic.speed > 0.0) {
            return Err(format!("V0 must be positive, got {}", ic.speed));
        }
        if !config.wind_tunnel && ic.speed < config.min_speed {
            return Err(format!(
                "V0 = {} m/s is below the minimum airspeed {} m/s",
                ic.speed, config.min_speed
            ));
        }
        let mut params = StripParams::new(&v.wing, section);
        params.count = config.strip.count;
        params.viscous = config.strip.viscous;
        params.stall_blend = config.strip.stall_blend;
        params.model = config.strip.model;
        params.density = v.air_density;
        let theory = StripTheory::new(params.clone())?;
        let predictor = StripTheory::new(StripParams {
            viscous: false,
            ..params
        })?;
        let panel = config.aero_model == AeroModel::Panel;
        let mut steps_per_cycle = (1.0 / f).ceil() as u64;
        let mut panel_substeps = 1;
        if panel {
            let p = &config.panel;
            if p.chordwise < 1 || p.spanwise < 1 || p.steps_per_cycle < 4 {
                return Err(format!(
                    "panel method needs chordwise, spanwise >= 1 and stepsPerCycle >= 4, got \
                     {} x {}, {}",
                    p.chordwise, p.spanwise, p.steps_per_cycle
                ));
            }
            // The RK4 grid subdivides the panel step (flight module docs: coupling).
            let sp = p.steps_per_cycle as u64;
            panel_substeps = steps_per_cycle.div_ceil(sp);
            steps_per_cycle = panel_substeps * sp;
        }
        let h0 = 1.0 / v.wing.frequency / steps_per_cycle as f64;
        let body = config.initial_body();
        let kin = v.kinematics_for(&config.controls);
        let motion = motion_of(&relative_to_air(&body, &config.wind));
        let mut h0 = h0;
        let mut step_note = None;
        let lag = if panel {
            vec![]
        } else {
            // With `limit_step_to_stability`, N = ceil(T / limit) steps per cycle, checked
            // again on the finer grid's samples (the fastest rate is sampled at the grid
            // points and midpoints, so a finer grid may find a slightly faster one).
            let asked = h0;
            let mut tries = 0;
            while let Err(e) = check_lag_stability(&theory, &kin, &motion, h0, f, ic.speed) {
                tries += 1;
                if !config.limit_step_to_stability || tries > 8 {
                    return Err(e.message);
                }
                steps_per_cycle = (steps_per_cycle as f64 + 1.0)
                    .max((steps_per_cycle as f64 * h0 / e.limit).ceil())
                    as u64;
                h0 = 1.0 / v.wing.frequency / steps_per_cycle as f64;
                step_note = Some(format!(
                    "integrator.maxStepFraction = {f} gives an internal step of {asked:.4e} s, \
                     above the stability limit {:.4e} s of the aerodynamic lag states at V0 = {} \
                     m/s: the internal step is {h0:.4e} s instead ({steps_per_cycle} per \
                     flapping cycle)",
                    e.limit, ic.speed
                ));
            }
            theory.initial_states(0.0, &kin, &motion)
        };
        let mut sim = Self {
            state: FlightState {
                body,
                lag,
                panel: None,
                step: 0,
                offset: 0.0,
                controls: config.controls,
                wind: config.wind,
                means: CycleMeans::default(),
            },
            config,
            theory: Arc::new(theory),
            predictor: Arc::new(predictor),
            steps_per_cycle,
            panel_substeps,
            h0,
            step_note,
            unit_acceleration_added_mass: false,
            cache: Default::default(),
            times: Default::default(),
            work: Default::default(),
        };
        if panel {
            sim.panel_warm_up();
        } else {
            sim.warm_up();
        }
        // The warm-up runs on the grid without `advance`'s per-step checks: a state it left
        // non-finite (a divergence the stability check above does not foresee) refuses the
        // parameters rather than reach the outputs.
        if let Err(e) = sim.check_finite() {
            return Err(format!(
                "the initialization's warm-up diverged ({e}); lower \
                 integrator.maxStepFraction (now {f}) or check the parameters"
            ));
        }
        Ok(sim)
    }

    /// Relaxes the lag states and the cycle means: `warm_cycles` times, one flapping cycle
    /// from the initial body state (free flight, or held in the wind tunnel), the body put
    /// back at the start of each. At a periodic trim point this converges to the periodic
    /// orbit's lag states (the fixed point of the trim's shooting, `crate::trim`), so the plant
    /// starts on the orbit; elsewhere it removes the circulation's starting transient.
    pub(super) fn warm_up(&mut self) {
        let body0 = self.state.body;
        self.refresh_grid_value();
        // First guess of the tail's downwash mean: the instantaneous lift.
        self.state.means.last = self.state.means.grid;
        for _ in 0..self.config.warm_cycles {
            self.rewind(body0);
            for _ in 0..self.steps_per_cycle {
                self.grid_step(self.h0);
            }
        }
        self.rewind(body0);
    }

    /// Back to t = 0 at the body state `body`, keeping the lag states and the last cycle mean.
    fn rewind(&mut self, body: RigidBodyState<f64>) {
        self.state.body = body;
        self.state.step = 0;
        self.state.offset = 0.0;
        self.state.means.integral = [0.0; 3];
        self.refresh_grid_value();
    }

    /// Restarts at t = 0 from the body state `body`, controls `controls`, with the given lag
    /// states and last-cycle means (CL, CD, Cm) (shooting for periodic orbits: `crate::trim`).
    pub fn restart_from(
        &mut self,
        body: RigidBodyState<f64>,
        controls: Controls<f64>,
        lag: Vec<f64>,
        last_means: [f64; 3],
    ) -> Result<(), String> {
        if self.config.aero_model == AeroModel::Panel {
            return Err("restart_from is for the strip theory's periodic shooting".into());
        }
        self.set_state(FlightState {
            body,
            lag,
            panel: None,
            step: 0,
            offset: 0.0,
            controls,
            wind: self.config.wind,
            means: CycleMeans {
                last: last_means,
                ..Default::default()
            },
        })?;
        self.refresh_grid_value();
        Ok(())
    }

    /// The same plant with `warm_cycles` for the warm-ups to come ([`Self::cycle_average`]),
    /// the current state kept. A plant built only to take cycle averages (whose states it sets
    /// itself) is built with `warm_cycles = 0`, skipping a warm-up it would discard.
    pub fn with_warm_cycles(mut self, warm_cycles: usize) -> Self {
        self.config.warm_cycles = warm_cycles;
        self
    }

    /// The configuration.
    pub fn config(&self) -> &FlightConfig {
        &self.config
    }

    /// Internal step h0 (s).
    pub fn internal_step(&self) -> f64 {
        self.h0
    }

    /// Why the internal step is shorter than the configuration's `step_fraction` asks (the
    /// lag states' stability limit, [`FlightConfig::limit_step_to_stability`]), if it is.
    pub fn step_note(&self) -> Option<&str> {
        self.step_note.as_deref()
    }

    /// Internal steps per flapping cycle.
    pub fn steps_per_cycle(&self) -> u64 {
        self.steps_per_cycle
    }

    /// The strip theory.
    pub fn theory(&self) -> &StripTheory {
        &self.theory
    }
}
