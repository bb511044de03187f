//! The free-flying vehicle: parameters, default sizing and the full right-hand side.
//!
//! `docs/vehicle.md` gives the reasoning behind [`VehicleParams::default`].

use super::eom::{state_derivative, Wrench};
use super::mass::{MassModel, PartMass};
use super::state::{RigidBodyState, StateDerivative};
use super::tail::{body_drag, HorizontalTail, VerticalTail};
use crate::kinematics::WingKinematics;
use nalgebra::{RealField, Vector3};
use serde::{Deserialize, Serialize};

/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Everything the flight dynamics needs to know about the vehicle. SI units, angles in rad.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleParams {
    /// Wing geometry and kinematics. Its `feather_amplitude` is the default of the control γ0.
    pub wing: WingKinematics<f64>,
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

/// The plant's control inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controls<T> {
    /// γ0, feathering amplitude (rad) (`featherAmplitude`).
    pub feather_amplitude: T,
    /// δ_H, tail deflection (rad), positive trailing edge down (`tailDeflection`).
    pub tail_deflection: T,
}

impl Default for VehicleParams {
    /// A ~56 g MAV around the paper's wing (see `docs/vehicle.md` for every number). The
    /// flapping is 10 Hz, ±30 deg rather than the paper's 5 Hz, ±20 deg: a first estimate of
    /// what level flight needs (Strouhal number ≈ 0.25 at 8 m/s instead of 0.09), to be
    /// confirmed against the strip-theory thrust.
    fn default() -> Self {
        let wing = WingKinematics {
            frequency: 10.0,
            flap_amplitude: 30f64.to_radians(),
            ..WingKinematics::paper()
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
                incidence: 0.0,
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
            },
            body_drag_area: 3.0e-4,
            air_density: 1.225,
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
        let w = &self.wing;
        WingKinematics {
            flap_amplitude: cv(w.flap_amplitude),
            frequency: cv(w.frequency),
            feather_mean: cv(w.feather_mean),
            feather_amplitude: gamma0,
            feather_phase: cv(w.feather_phase),
            feather_axis: cv(w.feather_axis),
            root_offset: cv(w.root_offset),
            span: cv(w.span),
            chord: cv(w.chord),
        }
    }

    /// Loads of the tails and the body drag about O, body axes.
    pub fn airframe_loads<T: RealField + Copy>(
        &self,
        state: &RigidBodyState<T>,
        tail_deflection: T,
        wing_cl_mean: T,
    ) -> Wrench<T> {
        let (v, w) = (state.velocity(), state.rates());
        let rho = cv::<T>(self.air_density);
        let r_b = Vector3::from(self.body.cg.map(cv::<T>));
        self.htail.loads(&v, &w, rho, tail_deflection, wing_cl_mean)
            + self.vtail.loads(&v, &w, rho)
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
        let poses = self.kinematics(controls.feather_amplitude).poses(t);
        let parts = self.mass_model().parts(&poses);
        let ext = *wing_loads + self.airframe_loads(state, controls.tail_deflection, wing_cl_mean);
        state_derivative(&parts, state, &ext, cv(self.gravity))
    }

    /// Total mass, body plus both wings (kg).
    pub fn total_mass(&self) -> f64 {
        self.body.mass + 2.0 * self.mass_model().wing.mass
    }
}
