//! The panel method's coupling to the rigid body (flight module docs, "Panel method"): the
//! wake grown before t = 0, a panel step at every `panel_substeps`-th grid point with the
//! acceleration it saw, and its held loads corrected by the strip theory's added mass and
//! quasi-steady drift. The solver works in body axes.

use super::{motion6, motion_of, FlightSim, PanelState};
use crate::aero::panel::PanelSolver;
use crate::aero::strip::AddedMass;
use crate::aero::{BodyMotion, Loads};
use crate::kinematics::WingKinematics;
use nalgebra::{Matrix6, Vector3};

impl FlightSim {
    /// Panel method: grows the wake over `panel.warm_cycles` cycles before t = 0 with the body
    /// held at its initial motion (the solver starts at t = −warm_cycles·T, so the flapping
    /// phase is that of t = 0 at the end), takes the panel step at t = 0 and sets the cycle
    /// means: CL_mean, CD_mean, Cm_mean from the last warm-up cycle (the sample mean over
    /// the panel steps of a cycle), or the values at t = 0 without warm-up.
    pub(super) fn panel_warm_up(&mut self) {
        let v = &self.config.vehicle;
        let settings = self.config.panel;
        let kin = v.kinematics_for(&self.state.controls);
        let period = 1.0 / v.wing.frequency;
        let warm = settings.warm_cycles;
        let mut solver = PanelSolver::new(settings.panel_config(v), kin, -(warm as f64) * period);
        let motion = motion_of(&self.relative_to_air(&self.state.body));
        let mut sum = [0.0; 3];
        let n = settings.steps_per_cycle;
        for k in 0..warm * n {
            let l = solver.step(&motion);
            if k >= (warm - 1) * n {
                let c = solver.coefficients(&l.total(), &motion);
                sum = [sum[0] + c.cl, sum[1] + c.cd, sum[2] + c.cm];
            }
        }
        let loads = solver.step(&motion);
        self.state.panel = Some(PanelState {
            solver,
            steps: 1,
            loads,
            motion: motion6(&motion),
            seen_acceleration: [0.0; 6],
        });
        self.refresh_grid_value();
        self.state.means.last = if warm > 0 {
            sum.map(|s| s / n as f64)
        } else {
            self.state.means.grid
        };
    }

    /// Panel method: takes the panel step due at the current time, if any — at every
    /// `panel_substeps`-th grid point, with the body's motion there (explicit coupling,
    /// flight module docs) and the current controls.
    pub(super) fn panel_catch_up(&mut self) {
        let (m, dt_body) = (self.panel_substeps, self.h0 * self.panel_substeps as f64);
        let due = self.state.step / m + 1;
        let motion = motion_of(&self.relative_to_air(&self.state.body));
        let kin = self.config.vehicle.kinematics_for(&self.state.controls);
        if let Some(p) = &mut self.state.panel {
            while p.steps < due {
                debug_assert!(self.state.offset == 0.0 && self.state.step % m == 0);
                let now = motion6(&motion);
                p.seen_acceleration = std::array::from_fn(|i| (now[i] - p.motion[i]) / dt_body);
                p.motion = now;
                *p.solver.kinematics_mut() = kin;
                p.loads = p.solver.step(&motion);
                p.steps += 1;
            }
        }
    }

    /// The panel method's wing loads for the rigid-body solve (flight module docs: coupling), with
    /// the strip theory's added-mass matrix A as the estimate of the panel's own apparent mass:
    /// the held loads contain the apparent mass of the acceleration the panel step saw (its
    /// dΓ/dt term); that is added back, so that only the current acceleration's enters through
    /// `(M + A) a = F`. The strip theory's quasi-steady loads also predict how the body's
    /// motion since the panel step changes the loads (roll damping is faster than a coarse
    /// panel step): `L_held + L_qs(t, m(t)) − L_qs(t, m_k)`. The predictor is the *inviscid*
    /// strip theory: no stall switching, so the right-hand side stays smooth within the panel
    /// step and RK4 keeps its order. Returns (A, the power's gradient, the loads at a = 0).
    pub(super) fn panel_loads(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        motion: &BodyMotion,
        ps: &PanelState,
        wings_held: Loads,
    ) -> (Matrix6<f64>, nalgebra::Vector6<f64>, Loads) {
        if !self.config.panel.apparent_mass_correction {
            return (Matrix6::zeros(), nalgebra::Vector6::zeros(), wings_held);
        }
        let th = &self.predictor;
        let sum = |l: [Loads; 2]| l[0] + l[1];
        // A does not depend on the lag states: evaluate at the quasi-steady ones.
        let strip_lag = th.initial_states(t, kin, motion);
        let mut scratch = vec![0.0; th.n_states()];
        let (
            l,
            AddedMass {
                matrix: added,
                power: dpower,
            },
        ) = th.evaluate_with_added_mass(t, kin, motion, &strip_lag, &mut scratch);
        let base = sum(l);
        let seen = nalgebra::Vector6::from_column_slice(&ps.seen_acceleration);
        let back = added * seen;
        let m = &ps.motion;
        let then = BodyMotion {
            velocity: Vector3::new(m[0], m[1], m[2]),
            rates: Vector3::new(m[3], m[4], m[5]),
        };
        let drift = if motion6(motion) == *m {
            Loads::default()
        } else {
            let lag_then = th.initial_states(t, kin, &then);
            let l = sum(th.evaluate(t, kin, &then, &lag_then, &mut scratch));
            Loads {
                force: base.force - l.force,
                moment: base.moment - l.moment,
                power: base.power - l.power,
            }
        };
        let loads = Loads {
            force: wings_held.force + drift.force + Vector3::new(back[0], back[1], back[2]),
            moment: wings_held.moment + drift.moment + Vector3::new(back[3], back[4], back[5]),
            power: wings_held.power + drift.power - dpower.dot(&seen),
        };
        (added, dpower, loads)
    }

    /// The panel solver (lattice and wake at the last panel step, body axes), with
    /// `aeroModel = panel`.
    pub fn panel_solver(&self) -> Option<&PanelSolver> {
        self.state.panel.as_ref().map(|p| &p.solver)
    }

    /// Writes lattice and wake of the last panel step (at the latest panel-step time not
    /// after [`Self::time`]) as VTK PolyData (`.vtp`, [`crate::aero::panel::vtk`]), body
    /// axes, ring strengths Γ as cell data. Fails without the panel method.
    pub fn write_wake_vtp(&self, path: &std::path::Path) -> std::io::Result<()> {
        match self.panel_solver() {
            Some(s) => crate::aero::panel::vtk::write_vtp(s, path),
            None => Err(std::io::Error::other("aeroModel is not panel: no wake")),
        }
    }
}
