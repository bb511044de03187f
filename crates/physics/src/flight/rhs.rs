//! The right-hand side: the wings' loads (strip theory with its added mass, or the panel
//! method's held loads), the tails and the body drag, and the free vehicle's accelerations
//! from `(M + A) a = F` (flight module docs, "Apparent mass"). Body axes, SI units.

use super::caches::TimeMass;
use super::{motion_of, AeroModel, FlightSim};
use crate::aero::strip::AddedMass;
use crate::aero::Loads;
use crate::dynamics::eom::{
    accelerations_with_added_mass, gravity_body, wing_inertial_power, Wrench,
};
use crate::dynamics::state::{dcm, quaternion_rate};
use crate::dynamics::{Controls, RigidBodyState};
use nalgebra::{Matrix6, Vector3};
use std::sync::Arc;

/// One evaluation of the right-hand side and what the outputs need from it (the lag-state
/// derivatives go to a buffer the caller passes: no allocation per evaluation).
#[derive(Clone, Copy, Debug)]
pub(super) struct Evaluation {
    /// Body-state derivative (zero in the wind tunnel).
    pub body: RigidBodyState<f64>,
    /// Both wings' loads at the actual accelerations.
    pub wings: Loads,
    /// Tails and body drag.
    pub airframe: Wrench<f64>,
    /// Accelerations (v̇, ω̇).
    pub acceleration: [f64; 6],
    /// Actuator power against the wings' inertia and weight (W).
    pub inertial_power: f64,
}

impl FlightSim {
    /// true: the baseline evaluation of `examples/bench_plant.rs`: the added-mass matrix by
    /// six extra strip evaluations at unit body accelerations (7 evaluations per right-hand
    /// side) instead of in the one pass of [`StripTheory::evaluate_with_added_mass`], and both
    /// wings evaluated also in symmetric flight ([`StripTheory::set_mirror`]). Equal to
    /// round-off (≈1e-12 relative); not a model option.
    ///
    /// [`StripTheory::evaluate_with_added_mass`]: crate::aero::strip::StripTheory::evaluate_with_added_mass
    /// [`StripTheory::set_mirror`]: crate::aero::strip::StripTheory::set_mirror
    pub fn set_unit_acceleration_added_mass(&mut self, on: bool) {
        self.unit_acceleration_added_mass = on;
        self.cache = Default::default();
        Arc::make_mut(&mut self.theory).set_mirror(!on);
    }

    /// Right-hand side at time `t` for the body state `body`, lag states `lag`, controls; in
    /// the wind tunnel the body derivative is zero and the accelerations too. The lag-state
    /// derivatives go to `dlag` (length of `lag`).
    pub(super) fn evaluate(
        &self,
        t: f64,
        body: &RigidBodyState<f64>,
        lag: &[f64],
        controls: Controls<f64>,
        held: bool,
        dlag: &mut [f64],
    ) -> Evaluation {
        let p = &self.config.vehicle;
        // Poses and mass properties, shared with the other evaluations at this time.
        let tp = self.time_point(t, &controls, !held);
        let (kin, poses) = (&tp.kin, &tp.poses);
        // The aerodynamics sees the body's motion relative to the air.
        let air = self.relative_to_air(body);
        let motion = motion_of(&air);
        let sum = |l: [Loads; 2]| l[0] + l[1];
        let panel = self
            .state
            .panel
            .as_ref()
            .filter(|_| self.config.aero_model == AeroModel::Panel);
        // Strip theory: the loads at zero body acceleration and the added-mass matrix, in one
        // pass (or, as the benchmark baseline, by six more evaluations at unit accelerations).
        // Panel method: the loads held over the panel step, no lag states.
        let (wings_held, strip_added) = match panel {
            Some(ps) => (ps.loads.total(), None),
            None if held => (
                sum(self.theory.evaluate_at(kin, poses, &motion, lag, dlag)),
                None,
            ),
            None if self.unit_acceleration_added_mass => {
                let w = sum(self.theory.evaluate(t, kin, &motion, lag, dlag));
                let a = self
                    .theory
                    .added_mass_by_unit_accelerations(t, kin, &motion, lag, &w);
                (w, Some(a))
            }
            None => {
                let (l, a) = self
                    .theory
                    .evaluate_with_added_mass_at(kin, poses, &motion, lag, dlag);
                (sum(l), Some(a))
            }
        };
        let airframe = p.airframe_loads_for(&air, &controls, self.state.means.last[0]);
        if held {
            return Evaluation {
                body: RigidBodyState::from_vector(&crate::dynamics::StateVector::zeros()),
                wings: wings_held,
                airframe,
                acceleration: [0.0; 6],
                inertial_power: 0.0,
            };
        }
        let (added, dpower, mut wings0) = match (panel, strip_added) {
            (None, Some(AddedMass { matrix, power })) => (matrix, power, wings_held),
            (None, None) => unreachable!("the strip theory always gives its added mass"),
            (Some(ps), _) => self.panel_loads(t, kin, &motion, ps, wings_held),
        };
        // The apparent mass acts on the acceleration relative to the air. In body axes the
        // air's velocity −Cᵀw_E turns with the body: d/dt(v − Cᵀw_E) = v̇ + ω × Cᵀw_E, so
        // the loads at zero body acceleration carry the added mass of ω × Cᵀw_E.
        if self.state.wind != [0.0; 3] {
            let turning = body.rates().cross(&(body.velocity() - air.velocity()));
            let c = nalgebra::Vector6::new(turning.x, turning.y, turning.z, 0.0, 0.0, 0.0);
            let ac = added * c;
            wings0.force -= Vector3::new(ac[0], ac[1], ac[2]);
            wings0.moment -= Vector3::new(ac[3], ac[4], ac[5]);
            wings0.power += dpower.dot(&c);
        }
        let mass = tp.mass.as_ref().expect("requested when not held");
        self.released(mass, body, wings0, &added, &dpower, airframe)
    }

    /// The free vehicle's response at one time point to the wing loads at zero acceleration
    /// `wings0`, with their added-mass matrix `added` and power gradient `dpower`, and the
    /// airframe loads `airframe`: the accelerations from `(M + A) a = F` (flight module docs), the
    /// wings' loads at them, the state derivative. The part of [`Self::evaluate`] after the
    /// aerodynamics (so a caller with the aerodynamics at hand can vary the airframe alone).
    pub(super) fn released(
        &self,
        mass: &TimeMass,
        body: &RigidBodyState<f64>,
        wings0: Loads,
        added: &Matrix6<f64>,
        dpower: &nalgebra::Vector6<f64>,
        airframe: Wrench<f64>,
    ) -> Evaluation {
        let p = &self.config.vehicle;
        let parts = &mass.parts;
        let q = body.quaternion();
        let (v, w) = (body.velocity(), body.rates());
        let g = gravity_body(&q, p.gravity);
        let ext = Wrench::from(&wings0) + airframe;
        let (v_dot, w_dot) = accelerations_with_added_mass(
            parts,
            &mass.sys,
            &mass.mass_matrix,
            &v,
            &w,
            &g,
            &ext,
            added,
        );
        let a6 = nalgebra::Vector6::new(v_dot.x, v_dot.y, v_dot.z, w_dot.x, w_dot.y, w_dot.z);
        let extra = -(added * a6);
        let wings = Loads {
            force: wings0.force + Vector3::new(extra[0], extra[1], extra[2]),
            moment: wings0.moment + Vector3::new(extra[3], extra[4], extra[5]),
            power: wings0.power + dpower.dot(&a6),
        };
        let inertial_power = wing_inertial_power(parts, &v, &w, &v_dot, &w_dot, &g);
        let x_dot = dcm(&q) * v;
        let q_dot = quaternion_rate(&q, &w);
        Evaluation {
            body: RigidBodyState {
                position: x_dot.into(),
                attitude: [q_dot.w, q_dot.i, q_dot.j, q_dot.k],
                velocity: v_dot.into(),
                rates: w_dot.into(),
            },
            wings,
            airframe,
            acceleration: [v_dot.x, v_dot.y, v_dot.z, w_dot.x, w_dot.y, w_dot.z],
            inertial_power,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::polar::SectionModel;
    use crate::aero::strip::BodyAcceleration;
    use crate::dynamics::eom::accelerations;
    use crate::flight::{motion_of, FlightConfig};

    #[test]
    fn apparent_mass_loop_is_solved_consistently() {
        // The accelerations from (M + A) a = F' must reproduce themselves when the strip loads
        // are evaluated directly at them (the loop's fixed point), to round-off: this checks
        // both that the loads are affine in the accelerations and the assembled solve.
        let mut cfg = FlightConfig::trimmed_default();
        cfg.warm_cycles = 1;
        let sim = FlightSim::new(cfg, SectionModel::flat_plate()).unwrap();
        let mut body = sim.state().body;
        body.rates = [0.4, -0.7, 0.2];
        body.velocity[1] = 0.8;
        for &t in &[0.013, 0.047, 0.081] {
            let s = sim.state();
            let mut dlag = vec![0.0; s.lag.len()];
            let e = sim.evaluate(t, &body, &s.lag, s.controls, false, &mut dlag);
            let [ax, ay, az, px, py, pz] = e.acceleration;
            let acc = BodyAcceleration {
                linear: Vector3::new(ax, ay, az),
                angular: Vector3::new(px, py, pz),
            };
            let p = &sim.config.vehicle;
            let kin = p.kinematics(s.controls.feather_amplitude);
            let mut d = vec![0.0; sim.theory.n_states()];
            let direct =
                sim.theory
                    .evaluate_accelerating(t, &kin, &motion_of(&body), &acc, &s.lag, &mut d);
            let direct = direct[0] + direct[1];
            let scale = direct.force.norm() + direct.moment.norm();
            assert!((direct.force - e.wings.force).norm() < 1e-12 * scale);
            assert!((direct.moment - e.wings.moment).norm() < 1e-12 * scale);
            assert!((direct.power - e.wings.power).abs() < 1e-12 * direct.power.abs().max(1.0));
            // The rigid-body EOM with these loads as plain external loads gives back `acc`.
            let parts = p.mass_model().parts(&kin.poses(t));
            let g = gravity_body(&body.quaternion(), p.gravity);
            let ext = Wrench::from(&direct) + e.airframe;
            let (vd, wd) = accelerations(&parts, &body.velocity(), &body.rates(), &g, &ext);
            let a_norm = acc.linear.norm() + acc.angular.norm();
            assert!(
                (vd - acc.linear).norm() + (wd - acc.angular).norm() < 1e-10 * a_norm,
                "{vd} {wd} vs {acc:?}"
            );
        }
    }
}
