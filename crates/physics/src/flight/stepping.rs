//! Stepping the plant: [`FlightSim::advance`] over the internal grid (flight module docs,
//! "Time grid"), the classic RK4 step with its reused buffers, and the divergence checks that
//! end a free flight ([`FlightError`]).

use super::{FlightSim, FlightState};
use crate::dynamics::{RigidBodyState, StateVector};

/// Why free flight stopped; the state stays at the last good value.
#[derive(Clone, Debug, PartialEq)]
pub enum FlightError {
    /// A state component became NaN or infinite.
    NonFinite {
        /// Time of the failed step (s).
        time: f64,
    },
    /// Airspeed fell below the minimum.
    Stall {
        /// Time (s).
        time: f64,
        /// Airspeed (m/s).
        speed: f64,
    },
    /// The vehicle hit the ground.
    GroundImpact {
        /// Time (s).
        time: f64,
    },
    /// `advance` called with a non-positive or non-finite step.
    BadStep(f64),
    /// The state is finite but an output at it is not (the state is left there).
    NonFiniteOutput {
        /// Time (s).
        time: f64,
    },
}

impl std::fmt::Display for FlightError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NonFinite { time } => write!(f, "non-finite state at t = {time} s"),
            Self::NonFiniteOutput { time } => {
                write!(f, "non-finite output at t = {time} s (the state is finite)")
            }
            Self::Stall { time, speed } => write!(
                f,
                "airspeed {speed:.3} m/s below the minimum at t = {time} s: the vehicle departed"
            ),
            Self::GroundImpact { time } => {
                write!(f, "ground impact (altitude < 0) at t = {time} s")
            }
            Self::BadStep(h) => {
                write!(f, "communication step must be positive and finite, got {h}")
            }
        }
    }
}

impl std::error::Error for FlightError {}

/// Reused buffers of an RK4 step: no allocation per step. Not state: their contents between
/// steps mean nothing.
#[derive(Clone, Debug, Default)]
pub(super) struct RkWork {
    /// Lag states of the current stage, then of the step's end.
    stage: Vec<f64>,
    /// Lag-state derivatives of the four stages.
    k: [Vec<f64>; 4],
    /// The state before the step (restored on a divergence).
    saved: Option<FlightState>,
}

impl FlightSim {
    /// Advances by `h` > 0 (s), internal RK4 steps on the grid of the flight module docs. A step
    /// either completes or, on a divergence, changes nothing: the state is left where this
    /// call found it (the last good communication point) and the error says why.
    pub fn advance(&mut self, h: f64) -> Result<(), FlightError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(FlightError::BadStep(h));
        }
        // Target as (grid index, offset), snapped onto a grid point within 1e-9 h0.
        let target = self.time() + h;
        let mut k = (target / self.h0).floor();
        let mut off = target - k * self.h0;
        if self.h0 - off < 1e-9 * self.h0 {
            k += 1.0;
            off = 0.0;
        } else if off < 1e-9 * self.h0 {
            off = 0.0;
        }
        let (k_end, off_end) = (k as u64, off);
        // A target inside the current grid interval but not after now (round-off): done.
        if (k_end, off_end) <= (self.state.step, self.state.offset) {
            return Ok(());
        }
        let saved = self.save();
        let result = self.advance_to(k_end, off_end);
        match result {
            Ok(()) => self.work.saved = Some(saved),
            Err(_) => {
                self.state = saved;
                // The panel evaluations are keyed by the panel step count only.
                self.cache = Default::default();
            }
        }
        result
    }

    /// A copy of the state, into the buffer of the last one where it can (a closed loop
    /// advances at every communication point: no allocation for the strip theory's lag
    /// states; the panel state has no cheap copy).
    fn save(&mut self) -> FlightState {
        match (self.work.saved.take(), &self.state.panel) {
            (Some(mut s), None) => {
                s.body = self.state.body;
                s.lag.clone_from(&self.state.lag);
                s.panel = None;
                s.step = self.state.step;
                s.offset = self.state.offset;
                s.controls = self.state.controls;
                s.means = self.state.means;
                s
            }
            _ => self.state.clone(),
        }
    }

    /// The internal steps of [`Self::advance`] up to grid index `k_end` plus `off_end`, each
    /// checked, then the outputs there.
    fn advance_to(&mut self, k_end: u64, off_end: f64) -> Result<(), FlightError> {
        while (self.state.step, self.state.offset) < (k_end, off_end) {
            let dt = if self.state.step < k_end {
                self.h0 - self.state.offset
            } else {
                off_end - self.state.offset
            };
            self.grid_step(dt);
            self.check()?;
        }
        // A finite state can still give non-finite loads (an overflowing product): no step
        // ends with an output a master cannot use. The evaluation behind them stays in the
        // cache, so the master's `outputs` after the step costs no second evaluation.
        if !self.outputs().is_finite() {
            return Err(FlightError::NonFiniteOutput { time: self.time() });
        }
        Ok(())
    }

    /// Divergence checks of the current state.
    fn check(&self) -> Result<(), FlightError> {
        self.check_finite()?;
        let s = &self.state;
        let time = self.time();
        if self.config.wind_tunnel {
            return Ok(());
        }
        let (speed, _, _) = self.relative_to_air(&s.body).air_data();
        if speed < self.config.min_speed {
            return Err(FlightError::Stall { time, speed });
        }
        if s.body.altitude() < 0.0 {
            return Err(FlightError::GroundImpact { time });
        }
        Ok(())
    }

    /// Whether every state component and the grid point's coefficients are finite.
    pub(super) fn check_finite(&self) -> Result<(), FlightError> {
        let s = &self.state;
        let time = self.time();
        let finite = s.body.to_vector().iter().all(|x| x.is_finite())
            // No early exit: it vectorizes.
            && s.lag.iter().fold(true, |ok, x| ok & x.is_finite())
            && s.means.grid.iter().all(|x| x.is_finite())
            && s.panel.as_ref().is_none_or(|p| {
                let l = p.loads.total();
                l.force.iter().chain(l.moment.iter()).all(|x| x.is_finite())
            });
        if !finite {
            return Err(FlightError::NonFinite { time });
        }
        Ok(())
    }

    /// One RK4 step of length `dt` from the current time, ending at or before the next grid
    /// point; updates the grid position and the cycle means.
    pub(super) fn grid_step(&mut self, dt: f64) {
        let t = self.time();
        let held = self.config.wind_tunnel;
        let controls = self.state.controls;
        // Body and lag parts of the RK4 stages kept apart: the body on the stack, the lag
        // states and their derivatives in buffers kept between steps (`RkWork`).
        let mut w = std::mem::take(&mut self.work);
        let n = self.state.lag.len();
        w.stage.resize(n, 0.0);
        for k in &mut w.k {
            k.resize(n, 0.0);
        }
        let (b0, lag0) = (self.state.body.to_vector(), &self.state.lag);
        let [kl1, kl2, kl3, kl4] = &mut w.k;
        let e1 = self.evaluate_cached(t, &self.state.body, lag0, controls, held, Some(kl1));
        let kb1 = e1.body.to_vector();
        let stage_lag = &mut w.stage;
        let mut stage = |tt: f64, kb: &StateVector<f64>, kl: &[f64], f: f64, out: &mut [f64]| {
            for ((y, a), k) in stage_lag.iter_mut().zip(lag0).zip(kl) {
                *y = a + f * k;
            }
            let body = RigidBodyState::from_vector(&(b0 + kb * f));
            self.evaluate(tt, &body, stage_lag, controls, held, out)
                .body
                .to_vector()
        };
        let kb2 = stage(t + 0.5 * dt, &kb1, kl1, 0.5 * dt, kl2);
        let kb3 = stage(t + 0.5 * dt, &kb2, kl2, 0.5 * dt, kl3);
        let kb4 = stage(t + dt, &kb3, kl3, dt, kl4);
        let rk4 = |y0: f64, k1: f64, k2: f64, k3: f64, k4: f64| {
            y0 + dt / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        };
        let b1 = StateVector::from_fn(|i, _| rk4(b0[i], kb1[i], kb2[i], kb3[i], kb4[i]));
        // Zipped, not indexed: no bounds checks, so it vectorizes.
        let ks = kl1.iter().zip(kl2.iter()).zip(kl3.iter().zip(kl4.iter()));
        for ((y, y0), ((k1, k2), (k3, k4))) in w.stage.iter_mut().zip(lag0).zip(ks) {
            *y = rk4(*y0, *k1, *k2, *k3, *k4);
        }
        self.state.body = RigidBodyState::from_vector(&b1);
        // The new lag states into the state, the old buffer back to the work space.
        std::mem::swap(&mut self.state.lag, &mut w.stage);
        self.work = w;
        // Advance the clock: a step ends on the next grid point or short of it.
        let end = self.state.offset + dt;
        if self.h0 - end <= 1e-9 * self.h0 {
            self.state.step += 1;
            self.state.offset = 0.0;
        } else {
            self.state.offset = end;
        }
        // Trapezoid of the wing coefficients over the grid intervals (values at grid points
        // only, so the means do not depend on the communication steps); close the cycle at its
        // boundary.
        self.panel_catch_up();
        if self.state.offset == 0.0 {
            let before = self.state.means.grid;
            self.refresh_grid_value();
            let after = self.state.means.grid;
            for i in 0..3 {
                self.state.means.integral[i] += 0.5 * self.h0 * (before[i] + after[i]);
            }
            if self.state.step % self.steps_per_cycle == 0 {
                let period = self.h0 * self.steps_per_cycle as f64;
                self.state.means.last = self.state.means.integral.map(|x| x / period);
                self.state.means.integral = [0.0; 3];
            }
        }
    }
}
