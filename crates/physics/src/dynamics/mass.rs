//! Mass properties of the body and the two wings, and of the whole system at an instant.
//!
//! The system is three rigid parts: the body without wings (fixed in the body axes) and two
//! wings, each turning about its fixed pivot A with the prescribed rotation `R(t)` of
//! [`crate::kinematics`]. For the equations of motion every part is described at each instant
//! by a [`PartMotion`]: its mass, its CG position from O, the CG's velocity and acceleration
//! *relative to the body* (body-frame derivatives), its inertia about its own CG in body axes
//! and its angular velocity and acceleration relative to the body. The system's static moment
//! `S = Σ mᵢ rᵢ`, CG `r_G = S/m` and inertia about O, `I_O = Σ [I_cᵢ + mᵢ(|rᵢ|² E − rᵢ rᵢᵀ)]`,
//! follow from those (paper, Eq. 1: `J_S`, `J_S^w`, `J_B`, `J_B^R`, `J_B^L`).

use crate::kinematics::{Side, Wing, WingPose};
use nalgebra::{Matrix3, RealField, Vector3};
use serde::{Deserialize, Serialize};

/// Mass, CG and inertia of one rigid part, in the part's own axes (f64 parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartMass {
    /// Mass (kg).
    pub mass: f64,
    /// CG position (m) from the part's reference point (O for the body, the pivot A for a
    /// wing), in the part's axes (body axes; wing axes of the right wing).
    pub cg: [f64; 3],
    /// Inertia tensor (kg·m²) in the part's axes, about the point named by the owner
    /// (the CG for the body, the pivot A for a wing). Row-major, symmetric.
    pub inertia: [[f64; 3]; 3],
}

impl PartMass {
    /// CG as a vector in scalar `T`.
    pub fn cg_vec<T: RealField + Copy>(&self) -> Vector3<T> {
        Vector3::from(self.cg.map(nalgebra::convert::<f64, T>))
    }
    /// Inertia as a matrix in scalar `T`.
    pub fn inertia_mat<T: RealField + Copy>(&self) -> Matrix3<T> {
        Matrix3::from_fn(|i, j| nalgebra::convert::<f64, T>(self.inertia[i][j]))
    }

    /// Uniform thin flat rectangular plate of the right wing: mass `mass`, occupying
    /// ξ ∈ [a c − c, a c] (chordwise, wing axes from the pivot), η ∈ [0, b], ζ = 0.
    /// CG and inertia about the pivot A in wing axes. Thickness and camber are neglected (a
    /// 12 % section changes I_ξξ by about t²/b² ≈ 0.2 %).
    pub fn flat_plate_wing(wing: &Wing, mass: f64) -> Self {
        let (b, c, a) = (wing.span, wing.chord, wing.feather_axis);
        let (x0, x1) = (a * c - c, a * c);
        let mean_x = 0.5 * (x0 + x1);
        let mean_x2 = (x1.powi(3) - x0.powi(3)) / (3.0 * c);
        let mean_y = 0.5 * b;
        let mean_y2 = b * b / 3.0;
        let m = mass;
        // I = ∫ (|r|² E − r rᵀ) dm with ζ = 0.
        let ixx = m * mean_y2;
        let iyy = m * mean_x2;
        let ixy = -m * mean_x * mean_y;
        Self {
            mass,
            cg: [mean_x, mean_y, 0.0],
            inertia: [[ixx, ixy, 0.0], [ixy, iyy, 0.0], [0.0, 0.0, ixx + iyy]],
        }
    }

    /// The mirror image in the wing's x-z plane (η → −η): the left wing from the right one.
    pub fn mirrored(&self) -> Self {
        let mut m = *self;
        m.cg[1] = -m.cg[1];
        for (i, j) in [(0, 1), (1, 0), (1, 2), (2, 1)] {
            m.inertia[i][j] = -m.inertia[i][j];
        }
        m
    }
}

/// Mass model of the vehicle: body about its CG, right wing about its pivot (left = mirror).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassModel {
    /// Body without wings: mass, CG from O (body axes), inertia about its CG (body axes).
    pub body: PartMass,
    /// Right wing: mass, CG from the pivot and inertia about the pivot, right-wing axes.
    pub wing: PartMass,
}

/// One rigid part at an instant, as the equations of motion need it (body axes, scalar `T`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartMotion<T: RealField + Copy> {
    /// Mass (kg).
    pub mass: T,
    /// Point, fixed in the body, about which the part turns relative to the body (m, from O):
    /// the pivot A of a wing; O for the body itself.
    pub pivot: Vector3<T>,
    /// CG position from O (m).
    pub r: Vector3<T>,
    /// CG velocity relative to the body, `ṙ` (m/s).
    pub r_dot: Vector3<T>,
    /// CG acceleration relative to the body, `r̈` (m/s²).
    pub r_ddot: Vector3<T>,
    /// Inertia about the part's own CG, body axes (kg·m²).
    pub inertia_cg: Matrix3<T>,
    /// Angular velocity relative to the body (rad/s).
    pub omega_rel: Vector3<T>,
    /// Body-frame derivative of `omega_rel` (rad/s²).
    pub alpha_rel: Vector3<T>,
}

/// The system's total mass properties at an instant (body axes, about O).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SystemMass<T: RealField + Copy> {
    /// Total mass m (kg).
    pub mass: T,
    /// Static moment S = Σ mᵢ rᵢ about O (kg·m).
    pub static_moment: Vector3<T>,
    /// System CG from O, r_G = S/m (m).
    pub cg: Vector3<T>,
    /// Inertia about O (kg·m²).
    pub inertia_o: Matrix3<T>,
    /// Inertia about the system CG: `I_G = I_O + m [r_G]×²` (kg·m²).
    pub inertia_cg: Matrix3<T>,
}

/// `|r|² E − r rᵀ`: the inertia of a unit point mass at `r`.
pub fn point_inertia<T: RealField + Copy>(r: &Vector3<T>) -> Matrix3<T> {
    Matrix3::identity() * r.norm_squared() - r * r.transpose()
}

impl MassModel {
    /// The body and both wings at the given wing poses `[right, left]`.
    pub fn parts<T: RealField + Copy>(&self, poses: &[WingPose<T>; 2]) -> [PartMotion<T>; 3] {
        let body = PartMotion {
            mass: nalgebra::convert(self.body.mass),
            pivot: Vector3::zeros(),
            r: self.body.cg_vec(),
            r_dot: Vector3::zeros(),
            r_ddot: Vector3::zeros(),
            inertia_cg: self.body.inertia_mat(),
            omega_rel: Vector3::zeros(),
            alpha_rel: Vector3::zeros(),
        };
        [body, self.wing_part(&poses[0]), self.wing_part(&poses[1])]
    }

    /// One wing at its pose: CG `r = A + R ρ`; `ṙ = ω_rel × Rρ`;
    /// `r̈ = α_rel × Rρ + ω_rel × (ω_rel × Rρ)` (A is fixed in the body);
    /// inertia about the CG `R (I_A − m[|ρ|²E − ρρᵀ]) Rᵀ`.
    pub fn wing_part<T: RealField + Copy>(&self, pose: &WingPose<T>) -> PartMotion<T> {
        let w = match pose.side {
            Side::Right => self.wing,
            Side::Left => self.wing.mirrored(),
        };
        let m: T = nalgebra::convert(w.mass);
        let rho_w = w.cg_vec::<T>();
        let i_cg_w = w.inertia_mat::<T>() - point_inertia(&rho_w) * m;
        let rot = pose.rotation;
        let d = rot * rho_w;
        let wr = pose.omega_rel;
        PartMotion {
            mass: m,
            pivot: pose.pivot,
            r: pose.pivot + d,
            r_dot: wr.cross(&d),
            r_ddot: pose.alpha_rel.cross(&d) + wr.cross(&wr.cross(&d)),
            inertia_cg: rot * i_cg_w * rot.transpose(),
            omega_rel: wr,
            alpha_rel: pose.alpha_rel,
        }
    }
}

impl<T: RealField + Copy> SystemMass<T> {
    /// Sum of the parts.
    pub fn of(parts: &[PartMotion<T>]) -> Self {
        let mut mass = T::zero();
        let mut s = Vector3::zeros();
        let mut i_o = Matrix3::zeros();
        for p in parts {
            mass += p.mass;
            s += p.r * p.mass;
            i_o += p.inertia_cg + point_inertia(&p.r) * p.mass;
        }
        let cg = s / mass;
        let i_g = i_o - point_inertia(&cg) * mass;
        Self {
            mass,
            static_moment: s,
            cg,
            inertia_o: i_o,
            inertia_cg: i_g,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::WingKinematics;

    fn kin() -> WingKinematics<f64> {
        WingKinematics {
            feather_amplitude: 0.3,
            ..WingKinematics::paper()
        }
    }

    fn model() -> MassModel {
        let k = kin();
        MassModel {
            body: PartMass {
                mass: 0.05,
                cg: [-0.03, 0.0, 0.01],
                inertia: [[2e-5, 0.0, 1e-6], [0.0, 6e-5, 0.0], [1e-6, 0.0, 7e-5]],
            },
            wing: PartMass::flat_plate_wing(&k.wing(), 0.00025),
        }
    }

    /// Point-mass grid over one wing's plate, in body axes at time `t` (independent of the
    /// closed-form plate inertia): midpoint rule, n × n cells.
    fn grid_wing(k: &WingKinematics<f64>, side: Side, t: f64, m: f64, n: usize) -> SystemMass<f64> {
        let pose = k.pose(side, &k.angles_of(side, t));
        let dm = m / (n * n) as f64;
        let mut pts = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let s = (i as f64 + 0.5) / n as f64 * k.chord;
                let y = (j as f64 + 0.5) / n as f64 * k.span;
                let p = pose.position(&k.wing_point(side, s, y, 0.0));
                pts.push(PartMotion {
                    mass: dm,
                    pivot: Vector3::zeros(),
                    r: p,
                    r_dot: Vector3::zeros(),
                    r_ddot: Vector3::zeros(),
                    inertia_cg: Matrix3::zeros(),
                    omega_rel: Vector3::zeros(),
                    alpha_rel: Vector3::zeros(),
                });
            }
        }
        SystemMass::of(&pts)
    }

    #[test]
    fn flat_plate_wing_matches_a_point_mass_grid() {
        // Midpoint rule on n × n cells: CG exact, second moments in error by
        // m(c² + b²)/(12 n²) relative ~ 1/(12 n²) ≈ 2e-6 for n = 200: tolerance 1e-5.
        let k = kin();
        let mm = model();
        for side in Side::BOTH {
            let t = 0.0137;
            let grid = grid_wing(&k, side, t, mm.wing.mass, 200);
            let part = mm.wing_part(&k.pose(side, &k.angles_of(side, t)));
            let sys = SystemMass::of(&[part]);
            assert!((sys.cg - grid.cg).norm() < 1e-12, "{side:?} cg");
            let rel = (sys.inertia_o - grid.inertia_o).norm() / grid.inertia_o.norm();
            assert!(rel < 1e-5, "{side:?} inertia rel err {rel}");
        }
    }

    #[test]
    fn relative_cg_motion_matches_finite_differences() {
        // Central differences, h = 1e-5 s: truncation ~ h² r⃛ ≈ 1e-10·ω³·|r| — tolerance 1e-6
        // relative covers it and round-off (1e-16·|r|/h²·… for the second difference).
        let k = kin();
        let mm = model();
        let (t, h) = (0.031, 1e-5);
        for (idx, side) in Side::BOTH.into_iter().enumerate() {
            let r = |t: f64| mm.parts(&k.poses(t))[1 + idx].r;
            let p = mm.wing_part(&k.pose(side, &k.angles_of(side, t)));
            let v_fd = (r(t + h) - r(t - h)) / (2.0 * h);
            let a_fd = (r(t + h) - r(t) * 2.0 + r(t - h)) / (h * h);
            assert!(
                (v_fd - p.r_dot).norm() < 1e-6 * p.r_dot.norm(),
                "{side:?} v"
            );
            assert!(
                (a_fd - p.r_ddot).norm() < 1e-4 * p.r_ddot.norm(),
                "{side:?} a"
            );
        }
    }

    #[test]
    fn system_inertia_parallel_axis_is_consistent() {
        // I_G from the parts must equal Σ over parts of inertia about the system CG directly.
        let k = kin();
        let parts = model().parts(&k.poses(0.02));
        let sys = SystemMass::of(&parts);
        let direct: Matrix3<f64> = parts
            .iter()
            .map(|p| p.inertia_cg + point_inertia(&(p.r - sys.cg)) * p.mass)
            .sum();
        assert!((direct - sys.inertia_cg).norm() < 1e-15);
        assert!((sys.mass - 0.0505).abs() < 1e-15);
    }
}
