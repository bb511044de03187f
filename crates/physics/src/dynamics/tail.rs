//! Empennage and body drag: the non-wing aerodynamic loads of the free-flying vehicle.
//!
//! All loads use the exact local air velocity at the surface's aerodynamic centre,
//! `v_t = v + ω × r_t` (body axes, still air), so the pitch-rate term `q l_t / V` of the
//! textbook tail angle of attack, the yaw-rate term `r l_v / V` of the fin and the roll-rate
//! term `p h_v / V` appear to first order automatically. Dynamic pressure at the tail is
//! `η ½ρ|v_t|²` with the tail efficiency η (wake and fuselage losses).
//!
//! Horizontal tail (lift with its own slope, from α, q, δ_H and the wings' downwash):
//! ```text
//! α_t  = atan2(w_t, u_t) + i_t + τ δ_H − ε,     ε = (dε/dC_L) C_L,wing
//! C_Lt = C_L,max tanh(a_t α_t / C_L,max)          (linear for small α_t, bounded in stall)
//! C_Dt = C_D0 + C_Lt² / (π e A_t)
//! ```
//! * `δ_H` (`tailDeflection`) is positive trailing edge down: it raises the tail lift, and as the
//!   tail sits behind the CG that is a **nose-down** pitching moment. τ = dα_t/dδ_H is the
//!   elevator effectiveness (1 for an all-moving tail).
//! * The downwash comes from the wing pair's *mean* lift coefficient (the cycle-averaged
//!   `CL_mean` of the plant, or any low-passed CL the host supplies): the tail of a flapping MAV
//!   sits several chords behind the wing, where the oscillating part of the wake downwash is
//!   largely averaged out. Far behind a wing of aspect ratio A with near-elliptic loading
//!   ε = 2 C_L/(π A): the default `dε/dC_L = 2/(π A_w)` (A_w = 5 for the paper's pair: 0.127 rad).
//! * Lift acts perpendicular to `v_t` in the body x-z plane, upward for upright flight
//!   (direction `(w_t, 0, −u_t)/|v_t,xz|`), drag along `−v_t`.
//!
//! Vertical tail (directional stability, rudder): sideslip at the fin `β_v = atan2(v_t, u_t) − τ_r δ_r`,
//! `C_Y = −C_Y,max tanh(a_v β_v / C_Y,max)` acting perpendicular to `v_t` in the x-y plane
//! (direction `(−v_t, u_t, 0)/|v_t,xy|`, i.e. +y for positive C_Y): a positive sideslip pushes the
//! fin to −y, and a fin behind the CG then yaws the nose into the wind (C_nβ > 0). Drag C_D0.
//!
//! Body drag: `D = ½ρ (C_D A) |v_b| v_b` opposite to the local velocity at the body's CG.

use super::eom::Wrench;
use nalgebra::{RealField, Vector3};
use serde::{Deserialize, Serialize};

fn cv<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

fn vec3<T: RealField + Copy>(a: &[f64; 3]) -> Vector3<T> {
    Vector3::from(a.map(cv::<T>))
}

/// Horizontal tail parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HorizontalTail {
    /// Planform area S_t (m²).
    pub area: f64,
    /// Aspect ratio A_t (for the induced drag).
    pub aspect_ratio: f64,
    /// Aerodynamic centre from O, body axes (m); x < 0 behind O.
    pub position: [f64; 3],
    /// Lift slope a_t (1/rad), finite-span.
    pub lift_slope: f64,
    /// Incidence i_t relative to the body x-axis (rad, positive leading edge up).
    pub incidence: f64,
    /// Elevator effectiveness τ = dα_t/dδ_H (1 for an all-moving tail).
    pub elevator_effectiveness: f64,
    /// Downwash gradient dε/dC_L of the wing pair's mean lift (rad).
    pub downwash_per_cl: f64,
    /// Maximum |C_Lt| (smooth saturation).
    pub cl_max: f64,
    /// Zero-lift (profile) drag coefficient.
    pub cd0: f64,
    /// Oswald factor e for the induced drag.
    pub oswald: f64,
    /// Dynamic-pressure ratio η at the tail.
    pub efficiency: f64,
}

/// Vertical tail (fin) parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerticalTail {
    /// Planform area S_v (m²).
    pub area: f64,
    /// Aerodynamic centre from O, body axes (m); z < 0 above O.
    pub position: [f64; 3],
    /// Side-force slope a_v (1/rad) with respect to the fin's sideslip.
    pub lift_slope: f64,
    /// Maximum |C_Y| (smooth saturation).
    pub cl_max: f64,
    /// Profile drag coefficient.
    pub cd0: f64,
    /// Dynamic-pressure ratio η at the fin.
    pub efficiency: f64,
    /// Rudder effectiveness τ_r = dβ_v/dδ_r (1 for an all-moving fin).
    #[serde(default = "all_moving")]
    pub rudder_effectiveness: f64,
}

/// τ of an all-moving surface.
fn all_moving() -> f64 {
    1.0
}

/// Local air velocity at `r`, its dynamic pressure (with ratio `eta`) and the drag direction
/// `−v_t/|v_t|` (zero without flow).
fn local_flow<T: RealField + Copy>(
    v: &Vector3<T>,
    omega: &Vector3<T>,
    r: &Vector3<T>,
    rho: T,
    eta: T,
) -> (Vector3<T>, T, Vector3<T>) {
    let vt = v + omega.cross(r);
    let q = cv::<T>(0.5) * rho * eta * vt.norm_squared();
    let speed = vt.norm();
    let drag_dir = if speed > T::zero() {
        -vt / speed
    } else {
        Vector3::zeros()
    };
    (vt, q, drag_dir)
}

/// Unit vector of `(a, b)` in a plane, or zero if both vanish (no flow, no load).
fn unit2<T: RealField + Copy>(a: T, b: T) -> (T, T) {
    let n = (a * a + b * b).sqrt();
    if n > T::zero() {
        (a / n, b / n)
    } else {
        (T::zero(), T::zero())
    }
}

impl HorizontalTail {
    /// Tail angle of attack α_t (rad) for the local flow `vt`.
    pub fn angle_of_attack<T: RealField + Copy>(
        &self,
        vt: &Vector3<T>,
        delta_h: T,
        wing_cl: T,
    ) -> T {
        let eps = cv::<T>(self.downwash_per_cl) * wing_cl;
        vt.z.atan2(vt.x) + cv::<T>(self.incidence) + cv::<T>(self.elevator_effectiveness) * delta_h
            - eps
    }

    /// Lift coefficient for α_t.
    pub fn lift_coefficient<T: RealField + Copy>(&self, alpha_t: T) -> T {
        let cmax = cv::<T>(self.cl_max);
        cmax * (cv::<T>(self.lift_slope) * alpha_t / cmax).tanh()
    }

    /// Loads about O (body axes) for the body motion `(v, ω)`, air density `rho`, elevator
    /// `delta_h` (rad, positive trailing edge down) and the wings' mean lift coefficient.
    pub fn loads<T: RealField + Copy>(
        &self,
        v: &Vector3<T>,
        omega: &Vector3<T>,
        rho: T,
        delta_h: T,
        wing_cl: T,
    ) -> Wrench<T> {
        let r = vec3::<T>(&self.position);
        let (vt, q, drag_dir) = local_flow(v, omega, &r, rho, cv(self.efficiency));
        let cl = self.lift_coefficient(self.angle_of_attack(&vt, delta_h, wing_cl));
        let k = cv::<T>(1.0) / (T::pi() * cv::<T>(self.oswald * self.aspect_ratio));
        let cd = cv::<T>(self.cd0) + k * cl * cl;
        let (ex, ez) = unit2(vt.x, vt.z);
        let lift_dir = Vector3::new(ez, T::zero(), -ex);
        let qs = q * cv::<T>(self.area);
        Wrench::force_at(lift_dir * (qs * cl) + drag_dir * (qs * cd), &r)
    }
}

impl VerticalTail {
    /// Loads about O (body axes) for the body motion `(v, ω)`, air density `rho` and rudder
    /// `rudder` (rad, positive trailing edge left: it acts as a sideslip −τ_r δ_r at the fin).
    pub fn loads<T: RealField + Copy>(
        &self,
        v: &Vector3<T>,
        omega: &Vector3<T>,
        rho: T,
        rudder: T,
    ) -> Wrench<T> {
        let r = vec3::<T>(&self.position);
        let (vt, q, drag_dir) = local_flow(v, omega, &r, rho, cv(self.efficiency));
        let beta_v = vt.y.atan2(vt.x) - cv::<T>(self.rudder_effectiveness) * rudder;
        let cmax = cv::<T>(self.cl_max);
        let cy = -cmax * (cv::<T>(self.lift_slope) * beta_v / cmax).tanh();
        let (ex, ey) = unit2(vt.x, vt.y);
        let side_dir = Vector3::new(-ey, ex, T::zero());
        let qs = q * cv::<T>(self.area);
        Wrench::force_at(
            side_dir * (qs * cy) + drag_dir * (qs * cv::<T>(self.cd0)),
            &r,
        )
    }
}

/// Body (fuselage, payload) drag with drag area `cd_area` (m²) acting at `r_cg` (from O).
pub fn body_drag<T: RealField + Copy>(
    v: &Vector3<T>,
    omega: &Vector3<T>,
    r_cg: &Vector3<T>,
    rho: T,
    cd_area: f64,
) -> Wrench<T> {
    let vb = v + omega.cross(r_cg);
    let f = vb * (-cv::<T>(0.5) * rho * cv::<T>(cd_area) * vb.norm());
    Wrench::force_at(f, r_cg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn htail() -> HorizontalTail {
        HorizontalTail {
            area: 0.006,
            aspect_ratio: 3.0,
            position: [-0.25, 0.0, 0.0],
            lift_slope: 3.5,
            incidence: 0.0,
            elevator_effectiveness: 1.0,
            downwash_per_cl: 0.127,
            cl_max: 0.9,
            cd0: 0.02,
            oswald: 0.8,
            efficiency: 0.9,
        }
    }

    #[test]
    fn elevator_down_gives_more_tail_lift_and_nose_down_moment() {
        let t = htail();
        let v = Vector3::new(8.0, 0.0, 0.0);
        let w0: Vector3<f64> = Vector3::zeros();
        let l0 = t.loads(&v, &w0, 1.225, 0.0, 0.0);
        let l1 = t.loads(&v, &w0, 1.225, 0.05, 0.0);
        assert!(l1.force.z < l0.force.z, "more upward (−z) lift");
        assert!(l1.moment.y < l0.moment.y, "nose-down moment");
        // Small-angle check against the linear formula L = η q S a_t δ (tanh ≈ linear to
        // (aα/CLmax)²/3 ≈ 1 % here).
        let lin = 0.9 * 0.5 * 1.225 * 64.0 * 0.006 * 3.5 * 0.05;
        assert!(((l0.force.z - l1.force.z) / lin - 1.0).abs() < 0.02);
    }

    #[test]
    fn pitch_rate_and_downwash_enter_the_tail_angle_of_attack() {
        let t = htail();
        let v = Vector3::new(8.0, 0.0, 0.0);
        let q = 0.4;
        let vt = v + Vector3::new(0.0, q, 0.0).cross(&Vector3::from(t.position));
        // Textbook first-order term q l_t / V, l_t = 0.25 m; exact atan differs at O(x³).
        let a = t.angle_of_attack(&vt, 0.0, 0.0);
        assert!((a - q * 0.25 / 8.0).abs() < 1e-5);
        let a_dw = t.angle_of_attack(&v, 0.0, 0.8);
        assert!((a_dw + 0.127 * 0.8).abs() < 1e-15);
        // Pitch damping: nose-up rate gives a nose-down moment.
        let m = t
            .loads(&v, &Vector3::new(0.0, q, 0.0), 1.225, 0.0, 0.0)
            .moment
            .y;
        assert!(m < 0.0);
    }

    #[test]
    fn fin_is_weathercock_stable_and_body_drag_opposes_motion() {
        let f = VerticalTail {
            area: 0.003,
            position: [-0.25, 0.0, -0.02],
            lift_slope: 2.5,
            cl_max: 0.8,
            cd0: 0.02,
            efficiency: 0.9,
            rudder_effectiveness: 1.0,
        };
        // Sideslip to the right (v > 0): side force to −y, nose-right yawing moment (+z).
        let z: Vector3<f64> = Vector3::zeros();
        let l = f.loads(&Vector3::new(8.0, 0.5, 0.0), &z, 1.225, 0.0);
        assert!(l.force.y < 0.0 && l.moment.z > 0.0);
        // Yaw rate r > 0 moves the fin to −y: its sideslip is negative, force +y, moment −z.
        let l = f.loads(
            &Vector3::new(8.0, 0.0, 0.0),
            &Vector3::new(0.0, 0.0, 1.0),
            1.225,
            0.0,
        );
        assert!(l.force.y > 0.0 && l.moment.z < 0.0);
        // Rudder trailing edge left: side force +y on the fin, behind O a yaw to the left (−z);
        // the same as a sideslip of −τ_r δ_r.
        let rudder = f.loads(&Vector3::new(8.0, 0.0, 0.0), &z, 1.225, 0.1);
        assert!(rudder.force.y > 0.0 && rudder.moment.z < 0.0);
        let slip = f.loads(&Vector3::new(8.0, -8.0 * 0.1f64.tan(), 0.0), &z, 1.225, 0.0);
        assert!((rudder.force.y / slip.force.y - 1.0).abs() < 0.02);
        let v = Vector3::new(8.0, 1.0, -2.0);
        let z: Vector3<f64> = Vector3::zeros();
        let d = body_drag(&v, &z, &z, 1.225, 1e-3);
        let expect = -v * (0.5 * 1.225 * 1e-3 * v.norm());
        assert!((d.force - expect).norm() < 1e-15);
    }
}
