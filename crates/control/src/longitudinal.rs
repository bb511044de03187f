//! The controller's internal model of the vehicle: cycle-averaged longitudinal point-mass and
//! pitch dynamics, affine in the controls (paper, Section 7, Eq. 4).
//!
//! Averaged over one flapping cycle, the wings act like a fixed wing whose lift and drag
//! coefficients depend on the feathering amplitude γ0; the paper assumes the forces linear in
//! the feathering angles, and the horizontal tail's lift is linear in δ_H. With wind-axis
//! forces (lift ⊥ and drag ∥ to the stream in the plane of symmetry, as the plant reports
//! `CL_mean`, `CD_mean`) and a flat earth in still air:
//!
//! ```text
//!   q̄  = ½ ρ V²,   γ = θ − α (flight-path angle)
//!   CLw = CL0 + CLα α                                   (control-free lift)
//!   CL  = CLw + CL_γ0 γ0 + CL_δH δH
//!   CD  = CD0 + k CLw² − CT_γ0 γ0                        (CT_γ0: thrust per rad of γ0)
//!   Cm  = Cm0 + Cmα α + Cmq q c/(2V) + Cm_γ0 γ0 + Cm_δH δH   (about the CG, reference c)
//!
//!   V' = −q̄ S CD / m − g sin γ
//!   γ' = (q̄ S CL / m − g cos γ) / V
//!   α' = q − γ'
//!   θ' = q
//!   q' = q̄ S c Cm / I_yy
//!   h' = V sin γ
//! ```
//!
//! State x = (V, α, θ, q, h) — all measured by the plant — controls u = (γ0, δ_H) (rad),
//! outputs y = (V, θ). γ0 reaches V' directly (relative degree 1); δ_H reaches θ only through
//! q' (relative degree 2). Induced drag uses the control-free lift CLw so that the forces stay
//! affine in u (Eq. 4).
//!
//! Every coefficient is a [`Spline`] in airspeed, so cycle-averaged strip-theory runs on a
//! small grid of V can fill the model at initialization ([`crate::cycle_model`]: forward
//! differences at a base point per airspeed). [`fit_affine_in_control`] measures how far
//! coefficients tabulated over γ0 are from the affine-in-γ0 assumption.

use super::affine::{AdScalar, ControlAffine};
use super::spline::{Spline, SplineSet};
use nalgebra::{SMatrix, SVector};

/// Index of V (m/s) in the state.
pub const V: usize = 0;
/// Index of the angle of attack α (rad) in the state.
pub const ALPHA: usize = 1;
/// Index of the pitch angle θ (rad) in the state.
pub const THETA: usize = 2;
/// Index of the pitch rate q (rad/s) in the state.
pub const Q: usize = 3;
/// Index of the altitude h (m, up) in the state.
pub const ALTITUDE: usize = 4;
/// Index of the feathering amplitude γ0 (rad) in the control.
pub const FEATHER: usize = 0;
/// Index of the tail deflection δ_H (rad, trailing edge down) in the control.
pub const TAIL: usize = 1;

/// Cycle-averaged aerodynamic coefficients, each a function of airspeed V (m/s). Reference
/// area S (both wings), reference length c (wing chord), moments about the CG. Slopes per rad.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AeroCoefficients {
    /// Lift at α = γ0 = δ_H = 0.
    pub cl0: Spline,
    /// dCL/dα.
    pub cl_alpha: Spline,
    /// dCL/dγ0.
    pub cl_gamma0: Spline,
    /// dCL/dδ_H (tail lift referred to S).
    pub cl_delta_h: Spline,
    /// Drag at γ0 = 0 and zero control-free lift (profile drag minus the thrust flapping makes
    /// without feathering).
    pub cd0: Spline,
    /// Induced-drag factor k in k·CLw².
    pub k_induced: Spline,
    /// dCT/dγ0 = −dCD/dγ0: thrust from feathering.
    pub ct_gamma0: Spline,
    /// Pitching moment at α = q = γ0 = δ_H = 0.
    pub cm0: Spline,
    /// dCm/dα (< 0: statically stable).
    pub cm_alpha: Spline,
    /// dCm/d(q c / 2V): pitch damping.
    pub cm_q: Spline,
    /// dCm/dγ0.
    pub cm_gamma0: Spline,
    /// dCm/dδ_H (< 0: trailing edge down pitches nose down).
    pub cm_delta_h: Spline,
}

/// Cycle-averaged longitudinal model of the vehicle (see the module docs). SI units.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LongitudinalModel {
    /// Total mass m (kg).
    pub mass: f64,
    /// Pitch moment of inertia about the CG, I_yy (kg m²).
    pub iyy: f64,
    /// Reference area S = 2 · span · chord (m²).
    pub s_ref: f64,
    /// Reference length: the wing chord c (m).
    pub chord: f64,
    /// Air density ρ (kg/m³).
    pub rho: f64,
    /// Gravitational acceleration g (m/s²).
    pub gravity: f64,
    /// The aerodynamic coefficients.
    pub aero: AeroCoefficients,
}

impl LongitudinalModel {
    /// A placeholder vehicle around the paper's wing (0.2 m × 0.08 m per wing): 30 g,
    /// I_yy = 1e-4 kg m² (a 0.2 m body), aspect ratio 5 lift slope, tail-sized stability and
    /// control derivatives, with a trim near 8 m/s at γ0 ≈ 14 deg. **Not** from strip theory:
    /// the test vehicle of the control library; the FMU's model is filled from cycle-averaged
    /// strip theory ([`crate::cycle_model`]).
    pub fn placeholder() -> Self {
        let k = Spline::constant;
        Self {
            mass: 0.03,
            iyy: 1.0e-4,
            s_ref: 2.0 * 0.2 * 0.08,
            chord: 0.08,
            rho: animalopter_physics::aero::SEA_LEVEL_DENSITY,
            gravity: 9.81,
            aero: AeroCoefficients {
                cl0: k(0.05),
                cl_alpha: k(3.5),
                cl_gamma0: k(0.1),
                cl_delta_h: k(0.3),
                cd0: k(0.05),
                k_induced: k(0.08),
                ct_gamma0: k(0.22),
                cm0: k(0.02),
                cm_alpha: k(-0.5),
                cm_q: k(-8.0),
                cm_gamma0: k(-0.02),
                cm_delta_h: k(-0.6),
            },
        }
    }

    /// Dynamic pressure times S, and the control-free coefficients at the state `x` from the
    /// coefficient values `c` at its airspeed.
    fn at<T: AdScalar>(&self, x: &SVector<T, 5>, c: &Coefficients<T>) -> Forces<T> {
        let v = x[V];
        let qs = v * v * (0.5 * self.rho * self.s_ref);
        let clw = c.cl0 + c.cl_alpha * x[ALPHA];
        let cd = c.cd0 + c.k_induced * clw * clw;
        let cm = c.cm0 + c.cm_alpha * x[ALPHA] + c.cm_q * x[Q] * self.chord / (v * 2.0);
        Forces { qs, clw, cd, cm }
    }

    /// F(x) (Eq. 4) from the coefficient values `c` at x's airspeed (only the control-free
    /// ones are read).
    fn drift<T: AdScalar>(&self, x: &SVector<T, 5>, c: &Coefficients<T>) -> SVector<T, 5> {
        let Forces { qs, clw, cd, cm } = self.at(x, c);
        let (v, g) = (x[V], self.gravity);
        let path = x[THETA] - x[ALPHA];
        let (sin_p, cos_p) = path.sin_cos();
        let v_dot = -qs * cd / self.mass - sin_p * g;
        let path_dot = (qs * clw / self.mass - cos_p * g) / v;
        SVector::from([
            v_dot,
            x[Q] - path_dot,
            x[Q],
            qs * cm * (self.chord / self.iyy),
            v * sin_p,
        ])
    }

    /// G(x) (Eq. 4) from the coefficient values `c` at x's airspeed (only the control
    /// derivatives are read).
    fn input<T: AdScalar>(&self, x: &SVector<T, 5>, c: &Coefficients<T>) -> SMatrix<T, 5, 2> {
        let v = x[V];
        let qs = v * v * (0.5 * self.rho * self.s_ref);
        let z = T::zero();
        let feather = [
            qs * c.ct_gamma0 / self.mass,
            -qs * c.cl_gamma0 / (v * self.mass),
            z,
            qs * c.cm_gamma0 * (self.chord / self.iyy),
            z,
        ];
        let tail = [
            z,
            -qs * c.cl_delta_h / (v * self.mass),
            z,
            qs * c.cm_delta_h * (self.chord / self.iyy),
            z,
        ];
        SMatrix::from([feather, tail])
    }

    /// The level-flight trim at airspeed `v` (m/s): state (V, α, θ = α, q = 0, h) and controls
    /// (γ0, δ_H) with V' = γ' = q' = 0, by Newton's method on (α, γ0, δ_H) with an AD Jacobian.
    /// `None` if Newton does not converge.
    pub fn trim(&self, v: f64, altitude: f64) -> Option<(SVector<f64, 5>, SVector<f64, 2>)> {
        let residual = |z: SVector<num_dual::DualSVec64<3>, 3>| {
            let x = SVector::from([
                num_dual::DualSVec64::<3>::from(v),
                z[0],
                z[0],
                num_dual::DualSVec64::<3>::from(0.0),
                num_dual::DualSVec64::<3>::from(altitude),
            ]);
            let u = SVector::from([z[1], z[2]]);
            let xd = self.f(&x) + self.g(&x) * u;
            SVector::from([xd[V], xd[ALPHA], xd[Q]])
        };
        let mut z = SVector::<f64, 3>::zeros();
        for _ in 0..50 {
            let (r, j) = num_dual::jacobian(residual, &z);
            let step = j.lu().solve(&r)?;
            z -= step;
            if step.amax() < 1e-13 {
                let x = SVector::from([v, z[0], z[0], 0.0, altitude]);
                return Some((x, SVector::from([z[1], z[2]])));
            }
        }
        None
    }
}

/// The values of the [`AeroCoefficients`] at one airspeed (same names). Those the caller's
/// vector field does not read are zero.
#[derive(Clone, Copy)]
struct Coefficients<T> {
    cl0: T,
    cl_alpha: T,
    cl_gamma0: T,
    cl_delta_h: T,
    cd0: T,
    k_induced: T,
    ct_gamma0: T,
    cm0: T,
    cm_alpha: T,
    cm_q: T,
    cm_gamma0: T,
    cm_delta_h: T,
}

impl<T: AdScalar> Coefficients<T> {
    /// In the order of [`AeroCoefficients::splines`].
    fn from_array(c: [T; 12]) -> Self {
        let [cl0, cl_alpha, cl_gamma0, cl_delta_h, cd0, k_induced, ct_gamma0, cm0, cm_alpha, cm_q, cm_gamma0, cm_delta_h] =
            c;
        Self {
            cl0,
            cl_alpha,
            cl_gamma0,
            cl_delta_h,
            cd0,
            k_induced,
            ct_gamma0,
            cm0,
            cm_alpha,
            cm_q,
            cm_gamma0,
            cm_delta_h,
        }
    }
}

impl AeroCoefficients {
    /// The twelve splines in field order (the order of the fit's columns,
    /// [`crate::cycle_model::coefficient_columns`]).
    pub fn splines(&self) -> [&Spline; 12] {
        [
            &self.cl0,
            &self.cl_alpha,
            &self.cl_gamma0,
            &self.cl_delta_h,
            &self.cd0,
            &self.k_induced,
            &self.ct_gamma0,
            &self.cm0,
            &self.cm_alpha,
            &self.cm_q,
            &self.cm_gamma0,
            &self.cm_delta_h,
        ]
    }

    /// The control-free coefficients at airspeed `v` (the others zero): what F reads.
    fn drift_at<T: AdScalar>(&self, v: T) -> Coefficients<T> {
        let z = T::zero();
        Coefficients {
            cl0: self.cl0.eval(v),
            cl_alpha: self.cl_alpha.eval(v),
            cd0: self.cd0.eval(v),
            k_induced: self.k_induced.eval(v),
            cm0: self.cm0.eval(v),
            cm_alpha: self.cm_alpha.eval(v),
            cm_q: self.cm_q.eval(v),
            ..Coefficients::from_array([z; 12])
        }
    }

    /// The control derivatives at airspeed `v` (the others zero): what G reads.
    fn input_at<T: AdScalar>(&self, v: T) -> Coefficients<T> {
        let z = T::zero();
        Coefficients {
            cl_gamma0: self.cl_gamma0.eval(v),
            cl_delta_h: self.cl_delta_h.eval(v),
            ct_gamma0: self.ct_gamma0.eval(v),
            cm_gamma0: self.cm_gamma0.eval(v),
            cm_delta_h: self.cm_delta_h.eval(v),
            ..Coefficients::from_array([z; 12])
        }
    }
}

/// Aerodynamic terms without the controls at one state.
struct Forces<T> {
    qs: T,
    clw: T,
    cd: T,
    cm: T,
}

impl ControlAffine<5, 2, 2> for LongitudinalModel {
    fn f<T: AdScalar>(&self, x: &SVector<T, 5>) -> SVector<T, 5> {
        self.drift(x, &self.aero.drift_at(x[V]))
    }

    fn g<T: AdScalar>(&self, x: &SVector<T, 5>) -> SMatrix<T, 5, 2> {
        self.input(x, &self.aero.input_at(x[V]))
    }

    fn h<T: AdScalar>(&self, x: &SVector<T, 5>) -> SVector<T, 2> {
        SVector::from([x[V], x[THETA]])
    }
}

/// A [`LongitudinalModel`] whose twelve coefficients are one [`SplineSet`] (they share the
/// airspeed grid the controller's model is fitted on): F, G and x' = F + G u bit for bit
/// those of the model, with the airspeed's interval located once per evaluation instead of
/// once per coefficient. For the loops that evaluate the model most (the autopilot's delay
/// prediction).
#[derive(Clone, Debug, PartialEq)]
pub struct FusedLongitudinalModel {
    model: LongitudinalModel,
    coefficients: SplineSet<12>,
}

impl FusedLongitudinalModel {
    /// `None` if the coefficients do not share their knots.
    pub fn new(model: &LongitudinalModel) -> Option<Self> {
        Some(Self {
            coefficients: SplineSet::new(model.aero.splines())?,
            model: model.clone(),
        })
    }
}

impl ControlAffine<5, 2, 2> for FusedLongitudinalModel {
    fn f<T: AdScalar>(&self, x: &SVector<T, 5>) -> SVector<T, 5> {
        let c = Coefficients::from_array(self.coefficients.eval(x[V]));
        self.model.drift(x, &c)
    }

    fn g<T: AdScalar>(&self, x: &SVector<T, 5>) -> SMatrix<T, 5, 2> {
        let c = Coefficients::from_array(self.coefficients.eval(x[V]));
        self.model.input(x, &c)
    }

    fn h<T: AdScalar>(&self, x: &SVector<T, 5>) -> SVector<T, 2> {
        self.model.h(x)
    }

    fn rhs(&self, x: &SVector<f64, 5>, u: &SVector<f64, 2>) -> SVector<f64, 5> {
        let c = Coefficients::from_array(self.coefficients.eval(x[V]));
        self.model.drift(x, &c) + self.model.input(x, &c) * u
    }
}

/// Fit a coefficient tabulated on a grid of airspeeds × feathering amplitudes,
/// `table[i][j]` at (`v_grid[i]`, `gamma0_grid[j]`), by a straight line in γ0 at each airspeed
/// (least squares): returns splines in V of the intercept and the slope, and the largest
/// residual, which measures how far the plant is from the affine-in-γ0 assumption.
///
/// # Panics
/// If the table's shape does not match the grids or fewer than two γ0 values are given.
pub fn fit_affine_in_control(
    v_grid: &[f64],
    gamma0_grid: &[f64],
    table: &[Vec<f64>],
) -> (Spline, Spline, f64) {
    assert!(
        gamma0_grid.len() >= 2,
        "need at least two feathering amplitudes"
    );
    assert_eq!(table.len(), v_grid.len(), "one table row per airspeed");
    let n = gamma0_grid.len() as f64;
    let mean_g = gamma0_grid.iter().sum::<f64>() / n;
    let sgg: f64 = gamma0_grid.iter().map(|g| (g - mean_g).powi(2)).sum();
    let mut intercepts = Vec::with_capacity(v_grid.len());
    let mut slopes = Vec::with_capacity(v_grid.len());
    let mut worst: f64 = 0.0;
    for row in table {
        assert_eq!(
            row.len(),
            gamma0_grid.len(),
            "one table column per feathering amplitude"
        );
        let mean_y = row.iter().sum::<f64>() / n;
        let sgy: f64 = gamma0_grid
            .iter()
            .zip(row)
            .map(|(g, y)| (g - mean_g) * (y - mean_y))
            .sum();
        let slope = sgy / sgg;
        let intercept = mean_y - slope * mean_g;
        for (g, y) in gamma0_grid.iter().zip(row) {
            worst = worst.max((y - intercept - slope * g).abs());
        }
        intercepts.push(intercept);
        slopes.push(slope);
    }
    (
        Spline::natural(v_grid, &intercepts),
        Spline::natural(v_grid, &slopes),
        worst,
    )
}

#[cfg(test)]
mod tests {
    use super::super::lie::Lie;
    use super::super::test_systems::fd_lie;
    use super::*;

    fn state() -> SVector<f64, 5> {
        SVector::from([8.5, 0.06, 0.11, 0.4, 10.0])
    }

    /// The trim really is an equilibrium of the full x' = F + G u, level (θ = α), with the
    /// controls inside the controller's default limits (γ0 ≤ 25 deg, |δ_H| ≤ 15 deg).
    #[test]
    fn placeholder_trims_in_level_flight() {
        let m = LongitudinalModel::placeholder();
        let (x, u) = m.trim(8.0, 10.0).expect("trim");
        let xd = m.rhs(&x, &u);
        assert!(xd.amax() < 1e-10, "{xd}");
        assert!(u[FEATHER] > 0.0 && u[FEATHER] < 25f64.to_radians(), "{u}");
        assert!(u[TAIL].abs() < 15f64.to_radians(), "{u}");
        println!(
            "trim at 8 m/s: alpha = {:.2} deg, gamma0 = {:.2} deg, deltaH = {:.2} deg",
            x[ALPHA].to_degrees(),
            u[FEATHER].to_degrees(),
            u[TAIL].to_degrees()
        );
    }

    /// Relative degrees (1, 2) for y = (V, θ), and the decoupling matrix by AD equals the hand
    /// derivation D = [[q̄S CT_γ0/m, 0], [q̄Sc Cm_γ0/I, q̄Sc Cm_δH/I]] to rounding.
    #[test]
    fn vehicle_relative_degree_and_decoupling_matrix() {
        let m = LongitudinalModel::placeholder();
        let x = state();
        let lie = Lie::new(&m);
        assert_eq!(lie.relative_degree(&x, 1e-9), Ok([1, 2]));
        let qs = 0.5 * m.rho * x[V] * x[V] * m.s_ref;
        let a = &m.aero;
        let d_v = lie.input(0, &x).row(0).into_owned();
        let d_theta = lie.input(1, &x).row(1).into_owned();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(d_v[0], qs * a.ct_gamma0.eval(x[V]) / m.mass));
        assert_eq!(d_v[1], 0.0);
        assert!(close(
            d_theta[0],
            qs * m.chord * a.cm_gamma0.eval(x[V]) / m.iyy
        ));
        assert!(close(
            d_theta[1],
            qs * m.chord * a.cm_delta_h.eval(x[V]) / m.iyy
        ));
    }

    /// The fused model is the model, bit for bit: F, G, x' = F + G u and (through nested
    /// dual numbers) the Lie derivatives, inside and outside the airspeed grid.
    #[test]
    fn fused_model_is_the_model_bit_for_bit() {
        let mut m = LongitudinalModel::placeholder();
        let vg = [5.0, 8.0, 11.0, 14.0];
        let values = |k: usize| -> Vec<f64> {
            let base = m.aero.splines()[k].eval(8.0);
            (0..4)
                .map(|i| base * (1.0 + 0.1 * (i as f64 - 1.5) * (k as f64 + 1.0) / 12.0))
                .collect()
        };
        let splines: Vec<Spline> = (0..12).map(|k| Spline::natural(&vg, &values(k))).collect();
        let a = &mut m.aero;
        [
            a.cl0,
            a.cl_alpha,
            a.cl_gamma0,
            a.cl_delta_h,
            a.cd0,
            a.k_induced,
            a.ct_gamma0,
            a.cm0,
            a.cm_alpha,
            a.cm_q,
            a.cm_gamma0,
            a.cm_delta_h,
        ] = splines.try_into().unwrap();
        let fused = FusedLongitudinalModel::new(&m).expect("one airspeed grid");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let u = SVector::from([0.2, -0.05]);
        for speed in [3.0, 5.0, 9.3, 12.0, 16.0] {
            let mut x = state();
            x[V] = speed;
            assert_eq!(
                bits(m.f(&x).as_slice()),
                bits(fused.f(&x).as_slice()),
                "F at {speed}"
            );
            assert_eq!(
                bits(m.g(&x).as_slice()),
                bits(fused.g(&x).as_slice()),
                "G at {speed}"
            );
            assert_eq!(
                bits(m.rhs(&x, &u).as_slice()),
                bits(fused.rhs(&x, &u).as_slice())
            );
            let (lm, lf) = (Lie::new(&m), Lie::new(&fused));
            assert_eq!(
                bits(lm.drift(2, &x).as_slice()),
                bits(lf.drift(2, &x).as_slice())
            );
        }
        // Constant coefficients (the placeholder) fuse too; mixed grids do not.
        assert!(FusedLongitudinalModel::new(&LongitudinalModel::placeholder()).is_some());
        m.aero.cd0 = Spline::natural(&[6.0, 9.0, 12.0], &[0.06, 0.05, 0.045]);
        assert!(FusedLongitudinalModel::new(&m).is_none());
    }

    /// AD Lie derivatives of the vehicle model against nested central differences, with
    /// V-dependent spline coefficients so that the V derivatives are exercised. Tolerance 1e-6
    /// relative: FD truncation O(eps²) ≈ 1e-8–1e-6 per level.
    #[test]
    fn vehicle_lie_derivatives_match_finite_differences() {
        let mut m = LongitudinalModel::placeholder();
        let vg = [5.0, 8.0, 11.0, 14.0];
        m.aero.ct_gamma0 = Spline::natural(&vg, &[0.30, 0.22, 0.17, 0.14]);
        m.aero.cd0 = Spline::natural(&vg, &[0.06, 0.05, 0.045, 0.043]);
        m.aero.cm_delta_h = Spline::natural(&vg, &[-0.55, -0.6, -0.62, -0.63]);
        let x = state();
        let lie = Lie::new(&m);
        let f = |x: &SVector<f64, 5>| m.f(x);
        let h = |x: &SVector<f64, 5>| m.h(x);
        let lf1 = |x: &SVector<f64, 5>| fd_lie(&h, &f(x), x, 1e-5);
        let lf2 = |x: &SVector<f64, 5>| fd_lie(&lf1, &f(x), x, 1e-3);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1.0);
        let (ad1, ad2) = (lie.drift(1, &x), lie.drift(2, &x));
        let (fd1, fd2) = (lf1(&x), lf2(&x));
        for i in 0..2 {
            assert!(
                close(ad1[i], fd1[i]),
                "L_F h[{i}]: {} vs {}",
                ad1[i],
                fd1[i]
            );
            assert!(
                close(ad2[i], fd2[i]),
                "L_F² h[{i}]: {} vs {}",
                ad2[i],
                fd2[i]
            );
        }
        for j in 0..2 {
            let gj = m.g(&x).column(j).into_owned();
            let fd = fd_lie(&lf1, &gj, &x, 1e-3);
            let ad = lie.input(1, &x).column(j).into_owned();
            for i in 0..2 {
                assert!(
                    close(ad[i], fd[i]),
                    "L_G{j} L_F h[{i}]: {} vs {}",
                    ad[i],
                    fd[i]
                );
            }
        }
    }

    /// The affine fit recovers intercept and slope of data that are affine in γ0, and reports
    /// the curvature of data that are not.
    #[test]
    fn affine_fit_of_a_grid() {
        let vg = [6.0, 9.0, 12.0];
        let gg = [0.0, 0.1, 0.2, 0.3];
        let affine: Vec<Vec<f64>> = vg
            .iter()
            .map(|v| gg.iter().map(|g| 0.01 * v - (0.5 - 0.01 * v) * g).collect())
            .collect();
        let (b, s, res) = fit_affine_in_control(&vg, &gg, &affine);
        assert!(res < 1e-15);
        assert!((b.eval(7.5f64) - 0.075).abs() < 1e-14 && (s.eval(7.5f64) + 0.425).abs() < 1e-14);
        let curved: Vec<Vec<f64>> = vg
            .iter()
            .map(|_| gg.iter().map(|g| g * g).collect())
            .collect();
        let (_, _, res) = fit_affine_in_control(&vg, &gg, &curved);
        // The best line through g² on {0, .1, .2, .3} is 0.3 g − 0.01: residuals ±0.01.
        assert!((res - 0.01).abs() < 1e-12, "{res}");
    }
}
