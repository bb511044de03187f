//! Aerodynamics of the flapping wing pair: the types both methods share.
//!
//! Two methods compute the wing loads from the instantaneous motion:
//! * `strip`: the modified (unsteady) strip theory, an ODE with circulatory-lag states per strip;
//! * `panel`: the unsteady vortex-lattice method, a time-stepping solver with a free wake.
//!
//! Both report [`Loads`] per wing about O in body axes, so the flight dynamics, the wind-tunnel
//! mode and the comparisons treat them alike. Beside them: `polar` (section data), `wagner`
//! (the circulatory lags) and `lifting_line` (Weissinger's steady solution of the rectangular
//! wing, for the strip theory's rectangular model).

/// Air density of the ISA standard atmosphere at sea level (kg/m³): the default of every
/// aerodynamic model and vehicle.
pub const SEA_LEVEL_DENSITY: f64 = 1.225;

pub mod lifting_line;
pub mod panel;
pub mod polar;
pub mod serde_vec3;
pub mod strip;
pub mod wagner;

use nalgebra::Vector3;
use std::ops::{Add, AddAssign};

/// Motion of the body relative to still air, as the aerodynamics sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// Velocity of O relative to the air, body axes (m/s): (u, v, w).
    pub velocity: Vector3<f64>,
    /// Body angular velocity (P, Q, R), body axes (rad/s).
    pub rates: Vector3<f64>,
}

impl BodyMotion {
    /// The wind-tunnel condition: body fixed, stream of speed `v0` at incidence `alpha0`
    /// (rad, positive nose up into the stream), no sideslip.
    pub fn wind_tunnel(v0: f64, alpha0: f64) -> Self {
        Self {
            velocity: Vector3::new(v0 * alpha0.cos(), 0.0, v0 * alpha0.sin()),
            rates: Vector3::zeros(),
        }
    }
}

/// Aerodynamic loads of one wing (or a sum of wings).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Loads {
    /// Force, body axes (N).
    #[serde(with = "serde_vec3")]
    pub force: Vector3<f64>,
    /// Moment about O, body axes (N·m).
    #[serde(with = "serde_vec3")]
    pub moment: Vector3<f64>,
    /// Aerodynamic power the wing's actuators deliver to the air (W): the rate of work the
    /// wing's motion relative to the body does against the aerodynamic loads.
    pub power: f64,
}

impl Add for Loads {
    type Output = Loads;
    fn add(self, o: Loads) -> Loads {
        Loads {
            force: self.force + o.force,
            moment: self.moment + o.moment,
            power: self.power + o.power,
        }
    }
}

impl AddAssign for Loads {
    fn add_assign(&mut self, o: Loads) {
        *self = *self + o;
    }
}

/// Lift, drag and pitching-moment coefficients in the paper's Eq. 3 form, as defined in
/// `docs/conventions.md`: reference area `s_ref` (both wings at rest), dynamic pressure ½ρV²,
/// lift ⟂ and drag ∥ to the free stream in the plane of symmetry (CD > 0 is drag), Cm about O
/// with reference length `c_ref`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient (negative: net thrust).
    pub cd: f64,
    /// Pitching-moment coefficient about O, positive nose up.
    pub cm: f64,
}

impl Coefficients {
    /// Coefficients of `loads` for the body moving with `body` through air of density `rho`.
    pub fn of(loads: &Loads, body: &BodyMotion, rho: f64, s_ref: f64, c_ref: f64) -> Self {
        let v = body.velocity;
        // The air streams past the body along −v; drag is the force component along −v̂
        // (projected on the plane of symmetry), lift the component perpendicular to it.
        let vxz = (v.x * v.x + v.z * v.z).sqrt();
        let speed2 = v.norm_squared();
        let q = 0.5 * rho * speed2;
        if q <= 0.0 || vxz <= 0.0 {
            return Self::default();
        }
        // Unit vectors in the x-z plane: drag along −v̂, lift perpendicular, pointing "up"
        // (−z for level flight at zero α).
        let (ex, ez) = (v.x / vxz, v.z / vxz);
        let drag = -(loads.force.x * ex + loads.force.z * ez);
        let lift = loads.force.x * ez - loads.force.z * ex;
        Self {
            cl: lift / (q * s_ref),
            cd: drag / (q * s_ref),
            cm: loads.moment.y / (q * s_ref * c_ref),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficient_axes_follow_interface_definition() {
        // Body at incidence α: stream comes from ahead and below. A force straight "up" in the
        // stream frame is pure lift, one along the stream pure drag.
        let a = 0.2f64;
        let body = BodyMotion::wind_tunnel(10.0, a);
        let q = 0.5 * 1.2 * 100.0;
        let up = Vector3::new(a.sin(), 0.0, -a.cos());
        let aft = Vector3::new(-a.cos(), 0.0, -a.sin());
        let l = Loads {
            force: up * q,
            ..Default::default()
        };
        let c = Coefficients::of(&l, &body, 1.2, 1.0, 1.0);
        assert!((c.cl - 1.0).abs() < 1e-12 && c.cd.abs() < 1e-12);
        let d = Loads {
            force: aft * q,
            ..Default::default()
        };
        let c = Coefficients::of(&d, &body, 1.2, 1.0, 1.0);
        assert!((c.cd - 1.0).abs() < 1e-12 && c.cl.abs() < 1e-12);
    }
}
