//! Cycle means and cycle averages: the wings' coefficient means over the last complete cycle
//! (trapezoids over the grid points, flight module docs, "Tail downwash and cycle means"), and
//! the cycle-averaged model, the means of the free vehicle's derivative over a cycle with the
//! body held ([`CycleAverage`]), whose zeros are the trim.

use super::rhs::Evaluation;
use super::{motion_of, AeroModel, CycleMeans, FlightSim, FlightState};
use crate::aero::{Coefficients, Loads};
use crate::dynamics::eom::Wrench;
use crate::dynamics::{Controls, RigidBodyState};
use nalgebra::Vector3;

/// Cycle averages of the released vehicle's derivative with the body held at one state, over
/// one periodic flapping cycle ([`FlightSim::cycle_average`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleAverage {
    /// Mean body accelerations (u̇, v̇, ẇ, Ṗ, Q̇, Ṙ) the free vehicle would have (m/s², rad/s²).
    pub acceleration: [f64; 6],
    /// Mean total aerodynamic force (wings, tails, body drag), body axes (N).
    pub force: Vector3<f64>,
    /// Mean total aerodynamic moment about the instantaneous system CG, body axes (N·m).
    pub moment_cg: Vector3<f64>,
    /// Wings' CL, CD, Cm (about O) means.
    pub wing_coefficients: [f64; 3],
    /// Mean actuator power, aerodynamic + inertial (W).
    pub power: f64,
}

/// Running sums of the free vehicle's derivative over the samples of a cycle average.
#[derive(Default)]
struct CycleSum {
    acceleration: [f64; 6],
    force: Vector3<f64>,
    moment_cg: Vector3<f64>,
    power: f64,
}

impl CycleSum {
    /// Adds the evaluation `e`, `cg` the instantaneous system CG from O (body axes, m).
    fn add(&mut self, cg: &Vector3<f64>, e: &Evaluation) {
        for (a, b) in self.acceleration.iter_mut().zip(e.acceleration) {
            *a += b;
        }
        let total = Wrench::from(&e.wings) + e.airframe;
        self.force += total.force;
        self.moment_cg += total.moment - cg.cross(&total.force);
        self.power += e.wings.power + e.inertial_power;
    }

    /// The means over `n` samples, with the wings' coefficient means `wing_coefficients`.
    fn average(&self, n: u64, wing_coefficients: [f64; 3]) -> CycleAverage {
        let m = n as f64;
        CycleAverage {
            acceleration: self.acceleration.map(|a| a / m),
            force: self.force / m,
            moment_cg: self.moment_cg / m,
            wing_coefficients,
            power: self.power / m,
        }
    }
}

impl FlightSim {
    /// Recomputes the wing coefficients at the current state (a grid point).
    pub(super) fn refresh_grid_value(&mut self) {
        let e = self.evaluate_cached(
            self.time(),
            &self.state.body,
            &self.state.lag,
            self.state.controls,
            self.config.wind_tunnel,
            None,
        );
        let c = self.coefficients(&e.wings);
        self.state.means.grid = [c.cl, c.cd, c.cm];
    }

    pub(super) fn coefficients(&self, wings: &Loads) -> Coefficients {
        let w = &self.config.vehicle.wing;
        Coefficients::of(
            wings,
            &motion_of(&self.relative_to_air(&self.state.body)),
            self.config.vehicle.air_density,
            2.0 * w.span * w.chord,
            w.chord,
        )
    }

    /// Mean Cm of the wings over the last complete cycle (about O).
    pub fn cm_mean(&self) -> f64 {
        self.state.means.last[2]
    }

    /// Cycle averages with the body held at `body` and the controls `controls`: the lag states
    /// start in equilibrium, run `warm_cycles` periods to periodicity (tail downwash from the
    /// last of them), then one more period is sampled at the internal grid points (the sample
    /// mean of a periodic function on a uniform grid is its trapezoidal mean). The derivative
    /// sampled is the free-flight one (apparent mass included), the body is not integrated:
    /// this is the cycle-averaged model whose zeros are the trim and whose Jacobian is the
    /// cycle-averaged linearization. The plant itself is not changed.
    pub fn cycle_average(
        &self,
        body: &RigidBodyState<f64>,
        controls: Controls<f64>,
    ) -> CycleAverage {
        let mut sim = self.held_at(body, controls, None);
        sim.warm_up();
        let n = sim.steps_per_cycle;
        let mut sum = CycleSum::default();
        let mut dlag = vec![0.0; sim.state.lag.len()];
        for _ in 0..n {
            let s = &sim.state;
            let t = sim.time();
            let e = sim.evaluate(t, &s.body, &s.lag, controls, false, &mut dlag);
            let cg = sim
                .time_point(t, &controls, true)
                .mass
                .expect("requested")
                .sys
                .cg;
            sum.add(&cg, &e);
            sim.grid_step(sim.h0);
        }
        sum.average(n, sim.state.means.last)
    }

    /// A strip-theory copy of the plant for cycle averages: held in the wind tunnel at `body`
    /// and `controls`, at t = 0, with the lag states `lag` (None: in equilibrium with the
    /// flow at t = 0) and no cycle means yet.
    fn held_at(
        &self,
        body: &RigidBodyState<f64>,
        controls: Controls<f64>,
        lag: Option<Vec<f64>>,
    ) -> FlightSim {
        let mut sim = self.clone();
        sim.config.wind_tunnel = true;
        // The cycle-averaged model is the strip theory's (the trim's), whatever drives the plant.
        sim.config.aero_model = AeroModel::Strip;
        sim.cache = Default::default();
        sim.times = Default::default();
        let lag = lag.unwrap_or_else(|| {
            let kin = sim.config.vehicle.kinematics_for(&controls);
            sim.theory.initial_states(0.0, &kin, &motion_of(body))
        });
        sim.state = FlightState {
            panel: None,
            body: *body,
            lag,
            step: 0,
            offset: 0.0,
            controls,
            // The cycle-averaged model flies in still air: `body` is relative to the air.
            wind: [0.0; 3],
            means: CycleMeans::default(),
        };
        sim
    }

    /// The strip theory's lag states over one flapping cycle with the body held at `body`
    /// and the feathering amplitude `feather_amplitude` (rad), from `lag` at t = 0 (layout of
    /// [`StripTheory::n_states`]): the states at the `steps_per_cycle + 1` grid points
    /// t = 0, h0, …, T, integrated as [`Self::cycle_average`] integrates them. Their
    /// right-hand side is affine in them, one decoupled equation per state
    /// ([`crate::aero::wagner`]: dxᵢ/dt = (2U/c) bᵢ (Aᵢ y − xᵢ), U and y set by the motion
    /// alone), and RK4 keeps this: every state at every grid point is an affine function of its
    /// own value at t = 0 alone, which is what makes the periodic orbit one linear solve per
    /// state (`crate::controller_model`). The tail does not enter.
    ///
    /// [`StripTheory::n_states`]: crate::aero::strip::StripTheory::n_states
    pub fn held_lag_cycle(
        &self,
        body: &RigidBodyState<f64>,
        feather_amplitude: f64,
        lag: Vec<f64>,
    ) -> Result<Vec<Vec<f64>>, String> {
        if lag.len() != self.theory.n_states() {
            return Err(format!(
                "{} lag states given, the strip theory has {}",
                lag.len(),
                self.theory.n_states()
            ));
        }
        let mut sim = self.held_at(body, Controls::new(feather_amplitude, 0.0), Some(lag));
        sim.refresh_grid_value();
        let mut out = Vec::with_capacity(sim.steps_per_cycle as usize + 1);
        out.push(sim.state.lag.clone());
        for _ in 0..sim.steps_per_cycle {
            sim.grid_step(sim.h0);
            out.push(sim.state.lag.clone());
        }
        Ok(out)
    }

    /// [`Self::cycle_average`] on a given periodic cycle of the lag states, `lags` at the grid
    /// points t = 0, h0, …, (N − 1)·h0 (N = steps per cycle; e.g. from [`Self::held_lag_cycle`]
    /// made periodic), with the body held at `body` and the feathering amplitude
    /// `feather_amplitude`, for each tail deflection of `tail_deflections` (rad). The
    /// wings' loads do not depend on the tail (nor the tail's downwash, their mean CL over
    /// the cycle: the periodic orbit's, from the grid points given), so they are evaluated
    /// once for all deflections and only the airframe and the free vehicle's response per
    /// deflection. The same sampling and sums as [`Self::cycle_average`]: on the orbit that
    /// run converges to, this is its result to rounding.
    pub fn cycle_averages_along(
        &self,
        body: &RigidBodyState<f64>,
        feather_amplitude: f64,
        lags: &[Vec<f64>],
        tail_deflections: &[f64],
    ) -> Result<Vec<CycleAverage>, String> {
        let n = self.steps_per_cycle;
        let n_lag = self.theory.n_states();
        if lags.len() as u64 != n || lags.iter().any(|x| x.len() != n_lag) {
            return Err(format!(
                "need the {n_lag} lag states at the {n} grid points of a cycle, got {} points",
                lags.len()
            ));
        }
        let sim = self.held_at(
            body,
            Controls::new(feather_amplitude, 0.0),
            Some(lags[0].clone()),
        );
        let motion = motion_of(body);
        let mut dlag = vec![0.0; n_lag];
        // The wings at zero acceleration (their added mass alongside) and the mass properties
        // at the grid points, and the wings' coefficient means over the cycle (the trapezoids
        // of a periodic function).
        let mut samples = Vec::with_capacity(lags.len());
        let mut means = [0.0; 3];
        for (k, lag) in lags.iter().enumerate() {
            let t = k as f64 * sim.h0;
            let tp = sim.time_point(t, &Controls::new(feather_amplitude, 0.0), true);
            let (l, added) = sim
                .theory
                .evaluate_with_added_mass_at(&tp.kin, &tp.poses, &motion, lag, &mut dlag);
            let w = l[0] + l[1];
            let c = sim.coefficients(&w);
            for (m, x) in means.iter_mut().zip([c.cl, c.cd, c.cm]) {
                *m += x;
            }
            samples.push((w, added, tp.mass.expect("requested")));
        }
        let means = means.map(|x| x / n as f64);
        let p = &sim.config.vehicle;
        Ok(tail_deflections
            .iter()
            .map(|&dh| {
                let mut sum = CycleSum::default();
                for (w, added, mass) in &samples {
                    let airframe = p.airframe_loads(body, dh, means[0]);
                    let e = sim.released(mass, body, *w, &added.matrix, &added.power, airframe);
                    sum.add(&mass.sys.cg, &e);
                }
                sum.average(n, means)
            })
            .collect())
    }
}
