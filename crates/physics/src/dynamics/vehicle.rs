//! The free-flying vehicle: parameters, default sizing and the full right-hand side.
//!
//! `docs/vehicle.md` gives the reasoning behind [`VehicleParams::default`].

use super::eom::{state_derivative, Wrench};
use super::mass::{MassModel, PartMass};
use super::state::{RigidBodyState, StateDerivative};
use super::tail::{body_drag, HorizontalTail, VerticalTail};
use crate::kinematics::{Wing, WingKinematics};
use nalgebra::{RealField, Vector3};
use serde::{Deserialize, Serialize};

/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Everything the flight dynamics needs to know about the vehicle. SI units, angles in rad.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleParams {
    /// The wing pair: geometry and prescribed motion (γ0, a control, joins at
    /// [`Self::kinematics`]).
    pub wing: Wing,
    /// Mass of one wing (kg) (`wing.mass`).
    pub wing_mass: f64,
    /// Right wing's mass properties about its pivot in wing axes; `None`: uniform flat plate of
    /// `wing_mass` over the planform ([`PartMass::flat_plate_wing`]).
    pub wing_inertia: Option<PartMass>,
    /// Body without wings: mass, CG from O and inertia about its CG (body axes).
    pub body: PartMass,
    /// Horizontal tail.
    pub htail: HorizontalTail,
    /// Vertical tail.
    pub vtail: VerticalTail,
    /// Body drag area C_D·A (m²), acting at the body's CG.
    pub body_drag_area: f64,
    /// Air density ρ (kg/m³).
    pub air_density: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
}

/// The plant's control inputs, in the plant's state, configuration and equations of motion.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Controls<T> {
    /// γ0, feathering amplitude (rad) (`featherAmplitude`).
    pub feather_amplitude: T,
    /// δ_H, tail deflection (rad), positive trailing edge down (`tailDeflection`).
    pub tail_deflection: T,
    /// δ_r, rudder deflection (rad), positive trailing edge left (`rudderDeflection`): a side
    /// force to the right on the fin, behind the CG a yaw to the left.
    pub rudder_deflection: T,
    /// Δ, differential feathering (rad) (`featherDifferential`): the right wing feathers with
    /// γ0 + Δ/2, the left with γ0 − Δ/2 ([`WingKinematics::feather_differential`]).
    ///
    /// [`WingKinematics::feather_differential`]: crate::kinematics::WingKinematics::feather_differential
    pub feather_differential: T,
}

impl<T: RealField + Copy> Controls<T> {
    /// The longitudinal controls γ0 (rad) and δ_H (rad), the lateral ones zero.
    pub fn new(feather_amplitude: T, tail_deflection: T) -> Self {
        Self {
            feather_amplitude,
            tail_deflection,
            rudder_deflection: T::zero(),
            feather_differential: T::zero(),
        }
    }

    /// The same longitudinal controls with the lateral ones δ_r (rad) and Δ (rad).
    pub fn with_lateral(self, rudder_deflection: T, feather_differential: T) -> Self {
        Self {
            rudder_deflection,
            feather_differential,
            ..self
        }
    }
}

impl Default for VehicleParams {
    /// A 55.5 g MAV around the paper's wing (see `docs/vehicle.md` for every number). The
    /// flapping is 10 Hz, ±30 deg rather than the paper's 5 Hz, ±20 deg, with which no
    /// plausible vehicle of this wing flies level. Its level-flight trim at 10 m/s is
    /// [`crate::trim_point::DEFAULT_TRIM`] (trims at other speeds: `docs/flight.md`).
    fn default() -> Self {
        let wing = Wing {
            frequency: 10.0,
            flap_amplitude: 30f64.to_radians(),
            ..Wing::paper()
        };
        let wing_aspect = 2.0 * wing.span / wing.chord;
        Self {
            wing,
            wing_mass: 0.00025,
            wing_inertia: None,
            body: PartMass {
                mass: 0.055,
                cg: [-0.025, 0.0, 0.010],
                inertia: [[2.0e-5, 0.0, 0.0], [0.0, 4.0e-4, 0.0], [0.0, 0.0, 4.1e-4]],
            },
            htail: HorizontalTail {
                area: 0.006,
                aspect_ratio: 3.0,
                position: [-0.27, 0.0, -0.01],
                lift_slope: 3.5,
                incidence: 6f64.to_radians(),
                elevator_effectiveness: 1.0,
                downwash_per_cl: 2.0 / (std::f64::consts::PI * wing_aspect),
                cl_max: 0.9,
                cd0: 0.02,
                oswald: 0.8,
                efficiency: 0.9,
            },
            vtail: VerticalTail {
                area: 0.003,
                position: [-0.27, 0.0, -0.03],
                lift_slope: 2.5,
                cl_max: 0.8,
                cd0: 0.02,
                efficiency: 0.9,
                rudder_effectiveness: 1.0,
            },
            body_drag_area: 3.0e-4,
            air_density: crate::aero::SEA_LEVEL_DENSITY,
            gravity: STANDARD_GRAVITY,
        }
    }
}

fn cv<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

impl VehicleParams {
    /// Mass model: the body, and the right wing's plate (or the given) properties.
    pub fn mass_model(&self) -> MassModel {
        MassModel {
            body: self.body,
            wing: self
                .wing_inertia
                .unwrap_or_else(|| PartMass::flat_plate_wing(&self.wing, self.wing_mass)),
        }
    }

    /// The wing kinematics in scalar `T` with feathering amplitude `gamma0`.
    pub fn kinematics<T: RealField + Copy>(&self, gamma0: T) -> WingKinematics<T> {
        self.wing.kinematics(gamma0)
    }

    /// The wing pair's kinematics under the controls `c`: γ0 and the differential Δ.
    pub fn kinematics_for<T: RealField + Copy>(&self, c: &Controls<T>) -> WingKinematics<T> {
        WingKinematics {
            feather_differential: c.feather_differential,
            ..self.wing.kinematics(c.feather_amplitude)
        }
    }

    /// Loads of the tails and the body drag about O, body axes, with the elevator at
    /// `tail_deflection` and the rudder at zero.
    pub fn airframe_loads<T: RealField + Copy>(
        &self,
        state: &RigidBodyState<T>,
        tail_deflection: T,
        wing_cl_mean: T,
    ) -> Wrench<T> {
        let controls = Controls::new(T::zero(), tail_deflection);
        self.airframe_loads_for(state, &controls, wing_cl_mean)
    }

    /// Loads of the tails (elevator and rudder of `controls`) and the body drag about O, body
    /// axes, for the body's motion relative to the air `state`.
    pub fn airframe_loads_for<T: RealField + Copy>(
        &self,
        state: &RigidBodyState<T>,
        controls: &Controls<T>,
        wing_cl_mean: T,
    ) -> Wrench<T> {
        let (tail_deflection, rudder_deflection) =
            (controls.tail_deflection, controls.rudder_deflection);
        let (v, w) = (state.velocity(), state.rates());
        let rho = cv::<T>(self.air_density);
        let r_b = Vector3::from(self.body.cg.map(cv::<T>));
        self.htail.loads(&v, &w, rho, tail_deflection, wing_cl_mean)
            + self.vtail.loads(&v, &w, rho, rudder_deflection)
            + body_drag(&v, &w, &r_b, rho, self.body_drag_area)
    }

    /// Full right-hand side at time `t`: wing poses from the kinematics with the control γ0,
    /// the wings' aerodynamic loads `wing_loads` (from the aerodynamic model, about O), the
    /// airframe loads (tails with δ_H and the downwash of `wing_cl_mean`, body drag), gravity.
    pub fn derivative<T: RealField + Copy>(
        &self,
        t: T,
        state: &RigidBodyState<T>,
        controls: &Controls<T>,
        wing_loads: &Wrench<T>,
        wing_cl_mean: T,
    ) -> StateDerivative<T> {
        let poses = self.kinematics_for(controls).poses(t);
        let parts = self.mass_model().parts(&poses);
        let ext = *wing_loads + self.airframe_loads_for(state, controls, wing_cl_mean);
        state_derivative(&parts, state, &ext, cv(self.gravity))
    }

    /// Total mass, body plus both wings (kg).
    pub fn total_mass(&self) -> f64 {
        self.body.mass + 2.0 * self.mass_model().wing.mass
    }
}

#[cfg(test)]
mod tests {
    //! Design checks of the default vehicle with a *stand-in* quasi-steady wing (the real wing
    //! aerodynamics is the strip theory / panel method): they size the airframe, they do not
    //! validate aerodynamics.
    use super::*;
    use crate::dynamics::SystemMass;

    /// Stand-in cycle-averaged wing: CL = a_w (α + γm + α0), a_w = 2πA/(A+2) (A = 5), camber
    /// α0 = 1.7° (Clark Y at Re 8e4, `tests/reference/polar/clarky_polar_summary.csv`),
    /// CD = 0.03 + CL²/(0.9πA), Cm,c/4 = −0.05; force at the quarter chord.
    fn stand_in_wing(p: &VehicleParams, v: &Vector3<f64>) -> (Wrench<f64>, f64, f64) {
        let aspect = 2.0 * p.wing.span / p.wing.chord;
        let a_w = 2.0 * std::f64::consts::PI * aspect / (aspect + 2.0);
        let (speed, alpha) = (v.norm(), v.z.atan2(v.x));
        let s = 2.0 * p.wing.span * p.wing.chord;
        let q = 0.5 * p.air_density * speed * speed;
        let cl = a_w * (alpha + p.wing.feather_mean + 1.7f64.to_radians());
        let cd = 0.03 + cl * cl / (0.9 * std::f64::consts::PI * aspect);
        let (sa, ca) = alpha.sin_cos();
        let f = (Vector3::new(sa, 0.0, -ca) * cl - Vector3::new(ca, 0.0, sa) * cd) * (q * s);
        let mut w = Wrench::force_at(f, &Vector3::new(-0.25 * p.wing.chord, 0.0, 0.0));
        w.moment.y += q * s * p.wing.chord * -0.05;
        (w, cl, cd)
    }

    /// Pitching moment about the system CG (rest pose) and the vertical force balance (earth
    /// z, + down) in level flight at speed `speed`, angle of attack = pitch angle `alpha`,
    /// elevator `dh`; also the required thrust (drag along the flight path).
    fn level_flight(p: &VehicleParams, speed: f64, alpha: f64, dh: f64) -> (f64, f64, f64) {
        let s = RigidBodyState::symmetric_flight(0.0, speed, alpha, alpha);
        let v = s.velocity();
        let (wing, cl, _) = stand_in_wing(p, &v);
        let total = wing + p.airframe_loads(&s, dh, cl);
        let parts = p.mass_model().parts(&p.kinematics(0.0).poses(0.0));
        let sys = SystemMass::of(&parts);
        let m_cg = total.moment.y - (sys.cg.cross(&total.force)).y;
        let f_e = s.body_to_earth() * total.force;
        let weight = sys.mass * p.gravity;
        (m_cg, f_e.z + weight, -f_e.x)
    }

    /// Newton on (α, δ_H) for Z = 0, M = 0, with finite-difference Jacobian.
    fn trim(p: &VehicleParams, speed: f64) -> (f64, f64, f64) {
        let (mut a, mut d) = (0.0, 0.0);
        for _ in 0..30 {
            let (m, z, _) = level_flight(p, speed, a, d);
            let h = 1e-6;
            let (ma, za, _) = level_flight(p, speed, a + h, d);
            let (md, zd, _) = level_flight(p, speed, a, d + h);
            let j = nalgebra::Matrix2::new((ma - m) / h, (md - m) / h, (za - z) / h, (zd - z) / h);
            let step = j.try_inverse().unwrap() * nalgebra::Vector2::new(m, z);
            a -= step[0];
            d -= step[1];
            if step.norm() < 1e-12 {
                break;
            }
        }
        let (_, _, thrust) = level_flight(p, speed, a, d);
        (a, d, thrust)
    }

    #[test]
    fn default_vehicle_trims_inside_the_control_limits_and_is_statically_stable() {
        // Design targets (`docs/vehicle.md`): level trim between 6 and 12 m/s with |δ_H| ≤ 15°,
        // and dCm/dα < 0 about the CG. With the stand-in wing; the thrust printed is what the
        // flapping must deliver.
        let p = VehicleParams::default();
        println!("total mass {:.4} kg", p.total_mass());
        for speed in [6.0, 7.0, 8.0, 10.0, 12.0] {
            let (a, d, thrust) = trim(&p, speed);
            let (m0, _, _) = level_flight(&p, speed, a, d);
            let (m1, _, _) = level_flight(&p, speed, a + 1e-4, d);
            let q_s_c = 0.5 * p.air_density * speed * speed * 0.032 * p.wing.chord;
            let cm_alpha = (m1 - m0) / 1e-4 / q_s_c;
            println!(
                "V {speed:4.1} m/s: α = θ = {:6.2}°, δ_H = {:6.2}°, dCm/dα = {cm_alpha:.3}/rad, \
                 thrust needed {thrust:.4} N (CT {:.4})",
                a.to_degrees(),
                d.to_degrees(),
                thrust / (q_s_c / p.wing.chord)
            );
            assert!(m0.abs() < 1e-9, "trimmed");
            assert!(cm_alpha < 0.0, "statically stable at {speed} m/s");
            if (6.0..=10.0).contains(&speed) {
                assert!(
                    d.abs() <= 15f64.to_radians(),
                    "δ_H within limits at {speed} m/s"
                );
            }
        }
    }
}
