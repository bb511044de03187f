//! The nonlinear inverse dynamics (NID) law (paper, Section 7, Eqs. 6-9).
//!
//! For outputs with relative degrees r_i, differentiating y_i r_i times gives
//!
//! ```text
//!   y^(r) = N(x) + D(x) u,   N_i = L_F^{r_i} h_i   (Eq. 9),
//!                            D_ij = L_{G_j} L_F^{r_i−1} h_i   (Eq. 7),
//! ```
//!
//! so `u = D⁻¹(x) [v − N(x)]` (Eq. 6) makes every output an independent chain of r_i
//! integrators, `y_i^(r_i) = v_i`. With the diagonal gains of Eq. 8,
//! `v_i = P_0 y_d,i − Σ_{j<r_i} P_j y_i^(j)`, each output error e = y_i − y_d,i (y_d constant)
//! obeys `e^(r) + P_{r−1} e^(r−1) + … + P_0 e = 0`: e.g. `ė = −P_0 e` for r = 1 and
//! `ë + P_1 ė + P_0 e = 0` for r = 2. The derivatives y_i^(j) = L_F^j h_i, j < r_i, come from
//! the model state, not from differentiating measurements.
//!
//! Robustness beyond the paper:
//! * D is inverted through its singular values after scaling its rows to unit length (so the
//!   conditioning does not depend on the outputs' units). Below a threshold on
//!   σ_min/σ_max the inverse is replaced by damped least squares with the damping that makes
//!   the switch continuous, and [`Inversion::Damped`] is reported for the FMU to log.
//! * Control limits: channels that leave their range are clamped, and the remaining free
//!   channels are re-solved for the most important outputs ([`ControlLimits::priority`]), so
//!   e.g. pitch keeps its designed dynamics while the feathering amplitude is saturated.

use super::affine::ControlAffine;
use super::lie::{Lie, RelativeDegreeError, MAX_ORDER};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// Gains P_0 … P_{r−1} of one output's error dynamics (Eq. 8); entries beyond r − 1 unused.
pub type OutputGains = [f64; MAX_ORDER];

/// Gains for `ė = −e/τ` (relative degree 1): P_0 = 1/τ.
pub fn first_order_gains(time_constant: f64) -> OutputGains {
    let mut p = [0.0; MAX_ORDER];
    p[0] = 1.0 / time_constant;
    p
}

/// Gains for `ë + 2ζω ė + ω² e = 0` (relative degree 2): P_0 = ω², P_1 = 2ζω.
pub fn second_order_gains(natural_frequency: f64, damping_ratio: f64) -> OutputGains {
    let mut p = [0.0; MAX_ORDER];
    p[0] = natural_frequency * natural_frequency;
    p[1] = 2.0 * damping_ratio * natural_frequency;
    p
}

/// When the decoupling matrix counts as near-singular.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SingularityGuard {
    /// Smallest accepted σ_min/σ_max of the row-scaled D (inverse condition number); below it
    /// damped least squares takes over.
    pub min_inverse_condition: f64,
}

impl Default for SingularityGuard {
    /// 1e-3: beyond a condition number of 1000, small model errors in D would turn into
    /// control errors three orders of magnitude larger.
    fn default() -> Self {
        Self {
            min_inverse_condition: 1e-3,
        }
    }
}

/// How D was inverted.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Inversion {
    /// Regular inverse; the singular values of the row-scaled D.
    Exact {
        /// Smallest singular value.
        sigma_min: f64,
        /// Largest singular value.
        sigma_max: f64,
    },
    /// Near-singular D: damped least squares (a warning to log).
    Damped {
        /// Smallest singular value.
        sigma_min: f64,
        /// Largest singular value.
        sigma_max: f64,
        /// Damping λ of `(DᵀD + λ²I)⁻¹ Dᵀ`.
        damping: f64,
    },
    /// D or N not finite (e.g. the model evaluated at V = 0): no control computed.
    NonFinite,
}

impl Inversion {
    /// True if the result should be logged as a warning.
    pub fn is_warning(&self) -> bool {
        !matches!(self, Inversion::Exact { .. })
    }
}

/// Control limits and the order in which outputs keep their dynamics when a channel saturates.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControlLimits<const M: usize> {
    /// Lower limits of the controls.
    #[serde(with = "serde_arrays")]
    pub min: [f64; M],
    /// Upper limits of the controls.
    #[serde(with = "serde_arrays")]
    pub max: [f64; M],
    /// Output indices, most important first.
    #[serde(with = "serde_arrays")]
    pub priority: [usize; M],
}

/// serde for const-generic arrays (serde derives only fixed lengths up to 32 without this).
mod serde_arrays {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, T: Serialize, const M: usize>(
        a: &[T; M],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        a.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>, T: Deserialize<'de>, const M: usize>(
        d: D,
    ) -> Result<[T; M], D::Error> {
        let v = Vec::<T>::deserialize(d)?;
        let n = v.len();
        v.try_into()
            .map_err(|_| serde::de::Error::invalid_length(n, &"an array of the control dimension"))
    }
}

/// N(x), D(x) and the lower output derivatives at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization<const M: usize> {
    /// N(x) (Eq. 9).
    pub n: SVector<f64, M>,
    /// D(x) (Eq. 7).
    pub d: SMatrix<f64, M, M>,
    /// `y[i][j]` = y_i^(j) = L_F^j h_i for j < r_i.
    pub y: [OutputGains; M],
}

/// One evaluation of the law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NidCommand<const M: usize> {
    /// The control, within the limits if limits were given.
    pub u: SVector<f64, M>,
    /// The control of Eq. 6 before limiting.
    pub u_unlimited: SVector<f64, M>,
    /// The virtual control v of Eq. 8.
    pub v: SVector<f64, M>,
    /// How D was inverted.
    pub inversion: Inversion,
    /// Which channels sit at a limit.
    pub saturated: [bool; M],
}

/// The NID law for a square (M outputs, M controls) control-affine system.
#[derive(Clone, Debug)]
pub struct NidLaw<S, const N: usize, const M: usize> {
    system: S,
    relative_degree: [usize; M],
    gains: [OutputGains; M],
    /// Near-singularity threshold.
    pub guard: SingularityGuard,
}

impl<S, const N: usize, const M: usize> NidLaw<S, N, M>
where
    S: ControlAffine<N, M, M>,
{
    /// Detect the relative degrees at the operating point `x0` (threshold as in
    /// [`Lie::relative_degree`]), check them against `expected` if given, and set the gains.
    pub fn new(
        system: S,
        x0: &SVector<f64, N>,
        gains: [OutputGains; M],
        expected: Option<[usize; M]>,
        threshold: f64,
    ) -> Result<Self, RelativeDegreeError> {
        let r = Lie::new(&system).relative_degree(x0, threshold)?;
        if let Some(e) = expected {
            if e != r {
                return Err(RelativeDegreeError::Unexpected {
                    detected: r.to_vec(),
                    expected: e.to_vec(),
                });
            }
        }
        Ok(Self {
            system,
            relative_degree: r,
            gains,
            guard: SingularityGuard::default(),
        })
    }

    /// The internal model.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Relative degrees r_i found at initialization.
    pub fn relative_degree(&self) -> [usize; M] {
        self.relative_degree
    }

    /// The gains P_j of each output.
    pub fn gains(&self) -> &[OutputGains; M] {
        &self.gains
    }

    /// N(x), D(x) and y^(j), j < r_i, by the Lie derivatives of the model.
    pub fn linearize(&self, x: &SVector<f64, N>) -> Linearization<M> {
        let lie = Lie::new(&self.system);
        let r_max = self.relative_degree.iter().copied().max().unwrap_or(0);
        let mut lin = Linearization {
            n: SVector::zeros(),
            d: SMatrix::zeros(),
            y: [[0.0; MAX_ORDER]; M],
        };
        for k in 0..=r_max {
            let lf = lie.drift(k, x);
            for (i, &r) in self.relative_degree.iter().enumerate() {
                if k < r {
                    lin.y[i][k] = lf[i];
                } else if k == r {
                    lin.n[i] = lf[i];
                }
            }
        }
        for k in 0..r_max {
            if !self.relative_degree.contains(&(k + 1)) {
                continue;
            }
            let lg = lie.input(k, x);
            for (i, &r) in self.relative_degree.iter().enumerate() {
                if r == k + 1 {
                    lin.d.set_row(i, &lg.row(i));
                }
            }
        }
        lin
    }

    /// The virtual control of Eq. 8, `v_i = P_0 y_d,i − Σ_{j<r_i} P_j y_i^(j)`.
    pub fn virtual_control(
        &self,
        lin: &Linearization<M>,
        y_d: &SVector<f64, M>,
    ) -> SVector<f64, M> {
        SVector::from_fn(|i, _| {
            let p = &self.gains[i];
            let feedback: f64 = (0..self.relative_degree[i])
                .map(|j| p[j] * lin.y[i][j])
                .sum();
            p[0] * y_d[i] - feedback
        })
    }

    /// The control `u = D⁻¹(x)[v − N(x)]` (Eq. 6) for the setpoint `y_d`, guarded against a
    /// near-singular D and, if `limits` are given, limited as described in the module docs.
    /// With [`Inversion::NonFinite`] the returned control is zero and must not be applied.
    pub fn control(
        &self,
        x: &SVector<f64, N>,
        y_d: &SVector<f64, M>,
        limits: Option<&ControlLimits<M>>,
    ) -> NidCommand<M> {
        let lin = self.linearize(x);
        let v = self.virtual_control(&lin, y_d);
        let rhs = v - lin.n;
        let mut cmd = NidCommand {
            u: SVector::zeros(),
            u_unlimited: SVector::zeros(),
            v,
            inversion: Inversion::NonFinite,
            saturated: [false; M],
        };
        if !(lin.d.iter().all(|e| e.is_finite()) && rhs.iter().all(|e| e.is_finite())) {
            return cmd;
        }
        let d = DMatrix::from_fn(M, M, |i, j| lin.d[(i, j)]);
        let (u, inversion) = guarded_solve(&d, &DVector::from_fn(M, |i, _| rhs[i]), &self.guard);
        cmd.u_unlimited = SVector::from_fn(|i, _| u[i]);
        cmd.u = cmd.u_unlimited;
        cmd.inversion = inversion;
        if let Some(limits) = limits {
            self.limit(&mut cmd, &lin.d, &rhs, limits);
        }
        cmd
    }

    /// Clamp saturated channels and re-solve the free ones for the most important outputs.
    fn limit(
        &self,
        cmd: &mut NidCommand<M>,
        d: &SMatrix<f64, M, M>,
        rhs: &SVector<f64, M>,
        limits: &ControlLimits<M>,
    ) {
        // Each pass fixes at least one more channel, so M passes suffice.
        for _ in 0..M {
            let mut newly = false;
            for j in 0..M {
                if !cmd.saturated[j] && (cmd.u[j] < limits.min[j] || cmd.u[j] > limits.max[j]) {
                    cmd.u[j] = cmd.u[j].clamp(limits.min[j], limits.max[j]);
                    cmd.saturated[j] = true;
                    newly = true;
                }
            }
            if !newly {
                return;
            }
            let free: Vec<usize> = (0..M).filter(|&j| !cmd.saturated[j]).collect();
            if free.is_empty() {
                return;
            }
            let rows = rows_for(d, &free, &limits.priority);
            let sub = DMatrix::from_fn(rows.len(), free.len(), |a, b| d[(rows[a], free[b])]);
            let sub_rhs = DVector::from_fn(rows.len(), |a, _| {
                let i = rows[a];
                let fixed: f64 = (0..M)
                    .filter(|j| cmd.saturated[*j])
                    .map(|j| d[(i, j)] * cmd.u[j])
                    .sum();
                rhs[i] - fixed
            });
            let (u_free, inversion) = guarded_solve(&sub, &sub_rhs, &self.guard);
            if inversion.is_warning() {
                cmd.inversion = inversion;
            }
            for (b, &j) in free.iter().enumerate() {
                cmd.u[j] = u_free[b];
            }
        }
    }
}

/// The outputs the `free` controls should serve: in priority order, those over which the free
/// controls have real authority (the part of the output's D row in the free columns is at
/// least [`AUTHORITY_FRACTION`] of the whole row), topped up in priority order. Without the
/// authority test a saturated tail would hand the pitch output to the feathering, which
/// barely moves it, and drive the feathering into its limit too.
fn rows_for<const M: usize>(
    d: &SMatrix<f64, M, M>,
    free: &[usize],
    priority: &[usize; M],
) -> Vec<usize> {
    let authority = |i: usize| {
        let total = d.row(i).norm();
        let part = free.iter().map(|&j| d[(i, j)].powi(2)).sum::<f64>().sqrt();
        total > 0.0 && part >= AUTHORITY_FRACTION * total
    };
    let mut rows: Vec<usize> = priority
        .iter()
        .copied()
        .filter(|&i| authority(i))
        .take(free.len())
        .collect();
    for &i in priority {
        if rows.len() == free.len() {
            break;
        }
        if !rows.contains(&i) {
            rows.push(i);
        }
    }
    rows
}

/// See [`rows_for`].
const AUTHORITY_FRACTION: f64 = 0.1;

/// Solve the square system `d u = rhs` through the SVD of the row-scaled matrix; below the
/// guard's inverse condition number use damped least squares with `λ² = τ²σ_max² − σ_min²`
/// (τ the threshold), which equals the exact inverse at the threshold, so the control is
/// continuous where the fallback engages.
fn guarded_solve(
    d: &DMatrix<f64>,
    rhs: &DVector<f64>,
    guard: &SingularityGuard,
) -> (DVector<f64>, Inversion) {
    // Row scaling: D u = b  ⇔  (S D) u = S b with S = diag(1/|row_i|).
    let mut ds = d.clone();
    let mut bs = rhs.clone();
    for i in 0..d.nrows() {
        let norm = d.row(i).norm();
        if norm > 0.0 {
            ds.row_mut(i).scale_mut(1.0 / norm);
            bs[i] /= norm;
        }
    }
    let svd = ds.svd(true, true);
    let (u_mat, v_t) = (svd.u.as_ref().expect("U"), svd.v_t.as_ref().expect("Vt"));
    let sigma = &svd.singular_values;
    let sigma_max = sigma.max();
    let sigma_min = sigma.min();
    let threshold = guard.min_inverse_condition * sigma_max;
    let damped = !(sigma_min >= threshold && sigma_min > 0.0);
    let damping2 = if damped {
        (threshold * threshold - sigma_min * sigma_min).max(f64::MIN_POSITIVE)
    } else {
        0.0
    };
    // u = Σ_k σ_k / (σ_k² + λ²) v_k (u_kᵀ b)
    let mut u = DVector::zeros(d.ncols());
    for k in 0..sigma.len() {
        let s = sigma[k];
        if s == 0.0 && damping2 == 0.0 {
            continue;
        }
        let w = s / (s * s + damping2) * u_mat.column(k).dot(&bs);
        u += v_t.row(k).transpose() * w;
    }
    let inversion = if damped {
        Inversion::Damped {
            sigma_min,
            sigma_max,
            damping: damping2.sqrt(),
        }
    } else {
        Inversion::Exact {
            sigma_min,
            sigma_max,
        }
    };
    (u, inversion)
}

#[cfg(test)]
mod tests {
    use super::super::affine::ControlAffine;
    use super::super::longitudinal::{
        LongitudinalModel, ALPHA, ALTITUDE, FEATHER, Q, TAIL, THETA, V,
    };
    use super::super::test_systems::{Crossed, Pendulum};
    use super::*;

    /// Closed loop x' = F(x) + G(x) u(x) with the law evaluated at every RK4 stage
    /// (continuous feedback, so the only discretization error is RK4's, O(dt⁴)).
    fn simulate<S: ControlAffine<N, M, M>, const N: usize, const M: usize>(
        law: &NidLaw<S, N, M>,
        x0: SVector<f64, N>,
        y_d: &SVector<f64, M>,
        limits: Option<&ControlLimits<M>>,
        dt: f64,
        steps: usize,
        mut record: impl FnMut(f64, &SVector<f64, N>, &NidCommand<M>),
    ) {
        let s = law.system();
        let rhs = |x: &SVector<f64, N>| s.rhs(x, &law.control(x, y_d, limits).u);
        let mut x = x0;
        for k in 0..=steps {
            record(k as f64 * dt, &x, &law.control(&x, y_d, limits));
            let k1 = rhs(&x);
            let k2 = rhs(&(x + k1 * (0.5 * dt)));
            let k3 = rhs(&(x + k2 * (0.5 * dt)));
            let k4 = rhs(&(x + k3 * dt));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
    }

    /// Analytic solution of ë + 2ζω ė + ω² e = 0 (ζ < 1).
    fn second_order(e0: f64, de0: f64, omega: f64, zeta: f64, t: f64) -> f64 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let b = (de0 + zeta * omega * e0) / wd;
        (-zeta * omega * t).exp() * (e0 * (wd * t).cos() + b * (wd * t).sin())
    }

    fn vehicle_law() -> (
        NidLaw<LongitudinalModel, 5, 2>,
        SVector<f64, 5>,
        SVector<f64, 2>,
    ) {
        let model = LongitudinalModel::placeholder();
        let (x_trim, u_trim) = model.trim(8.0, 10.0).expect("trim");
        let gains = [first_order_gains(0.5), second_order_gains(6.0, 0.7)];
        let law = NidLaw::new(model, &x_trim, gains, Some([1, 2]), 1e-9).expect("law");
        (law, x_trim, u_trim)
    }

    /// Exact linearization of the vehicle model: closing the law around its own model, the
    /// airspeed error follows ė = −P_0 e and the pitch error ë + P_1 ė + P_0 e = 0. The law is
    /// applied continuously (at every RK4 stage), so the only error is RK4's (O(dt⁴) ≈ 1e-12
    /// here): tolerance 1e-6 of each error's peak, far inside 1 %, so that any slip in a Lie
    /// derivative, a relative degree or D⁻¹ shows.
    #[test]
    fn vehicle_errors_follow_the_designed_linear_dynamics() {
        let (law, x_trim, _) = vehicle_law();
        let mut x0 = x_trim;
        x0[V] += 1.2;
        x0[THETA] += 0.12;
        x0[Q] = -0.5;
        let y_d = SVector::from([8.0, x_trim[THETA] + 0.03]);
        let (p_v, p_t) = (law.gains()[0], law.gains()[1]);
        let omega = p_t[0].sqrt();
        let zeta = p_t[1] / (2.0 * omega);
        let (e_v0, e_t0, de_t0) = (x0[V] - y_d[0], x0[THETA] - y_d[1], x0[Q]);
        let (mut dev_v, mut dev_t, mut peak_t) = (0.0f64, 0.0f64, 0.0f64);
        simulate(&law, x0, &y_d, None, 1e-3, 3000, |t, x, cmd| {
            assert!(matches!(cmd.inversion, Inversion::Exact { .. }));
            let e_v = e_v0 * (-p_v[0] * t).exp();
            let e_t = second_order(e_t0, de_t0, omega, zeta, t);
            dev_v = dev_v.max((x[V] - y_d[0] - e_v).abs());
            dev_t = dev_t.max((x[THETA] - y_d[1] - e_t).abs());
            peak_t = peak_t.max(e_t.abs());
            assert!(x[ALPHA].abs() < 0.5 && x[ALTITUDE].is_finite());
        });
        println!(
            "vehicle NID: max |e_V − analytic| = {dev_v:.2e} m/s (of {e_v0}), \
             max |e_θ − analytic| = {dev_t:.2e} rad (of {peak_t:.3})"
        );
        assert!(dev_v < 1e-6 * e_v0.abs());
        assert!(dev_t < 1e-6 * peak_t);
    }

    /// As sampled by an FMU master: the law evaluated every 1 ms and held (zero-order hold)
    /// while RK4 integrates the model in 0.1 ms steps. The hold delays the control by half a
    /// sample, which matters in proportion to the fastest dynamics the law cancels: the
    /// placeholder's pitch damping (Cmq q̄Sc²/(2V I_yy) ≈ 40 1/s) gives ≈ 40·dt/2 ≈ 2 % of the
    /// control's transient, ≈ 0.9 % of the pitch error (printed). The bound, 1 % of each
    /// error's peak, holds at 1 ms; a lighter or faster vehicle needs a shorter step.
    #[test]
    fn sampled_law_follows_the_designed_dynamics_within_one_percent() {
        let (law, x_trim, _) = vehicle_law();
        let mut x = x_trim;
        x[V] += 1.2;
        x[THETA] += 0.12;
        x[Q] = -0.5;
        let y_d = SVector::from([8.0, x_trim[THETA] + 0.03]);
        let (p_v, p_t) = (law.gains()[0], law.gains()[1]);
        let omega = p_t[0].sqrt();
        let zeta = p_t[1] / (2.0 * omega);
        let (e_v0, e_t0, de_t0) = (x[V] - y_d[0], x[THETA] - y_d[1], x[Q]);
        let (mut dev_v, mut dev_t, mut peak_t) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..=3000 {
            let t = k as f64 * 1e-3;
            let e_t = second_order(e_t0, de_t0, omega, zeta, t);
            dev_v = dev_v.max((x[V] - y_d[0] - e_v0 * (-p_v[0] * t).exp()).abs());
            dev_t = dev_t.max((x[THETA] - y_d[1] - e_t).abs());
            peak_t = peak_t.max(e_t.abs());
            let u = law.control(&x, &y_d, None).u;
            for _ in 0..10 {
                x = super::super::affine::rk4_step(law.system(), &x, &u, 1e-4);
            }
        }
        println!(
            "sampled NID (1 ms hold): max deviation {:.3} % (V), {:.3} % (θ) of the peak error",
            100.0 * dev_v / e_v0.abs(),
            100.0 * dev_t / peak_t
        );
        assert!(dev_v < 0.01 * e_v0.abs() && dev_t < 0.01 * peak_t);
    }

    /// The same for the pendulum, whose output y = x1 + x1³/3 is nonlinear: its error obeys
    /// ë + P_1 ė + P_0 e = 0 exactly, with ė(0) = L_F h(x0).
    #[test]
    fn pendulum_error_follows_the_designed_linear_dynamics() {
        let s = Pendulum {
            a: 9.81,
            b: 0.3,
            k: 1.7,
        };
        let x0 = SVector::from([1.0, -0.5]);
        let law = NidLaw::new(s, &x0, [second_order_gains(4.0, 0.5)], Some([2]), 1e-9).unwrap();
        let y0 = law.system().h(&x0)[0];
        let dy0 = Lie::new(law.system()).drift(1, &x0)[0];
        let y_d = SVector::from([0.2]);
        let mut dev = 0.0f64;
        simulate(&law, x0, &y_d, None, 1e-3, 4000, |t, x, _| {
            let e = law.system().h(x)[0] - y_d[0];
            dev = dev.max((e - second_order(y0 - y_d[0], dy0, 4.0, 0.5, t)).abs());
        });
        println!(
            "pendulum NID: max |e − analytic| = {dev:.2e} (of {:.3})",
            y0 - y_d[0]
        );
        assert!(dev < 1e-6 * (y0 - y_d[0]).abs());
    }

    #[test]
    fn unexpected_relative_degree_is_rejected() {
        let model = LongitudinalModel::placeholder();
        let (x, _) = model.trim(8.0, 10.0).unwrap();
        let gains = [first_order_gains(0.5), second_order_gains(6.0, 0.7)];
        let err = NidLaw::new(model, &x, gains, Some([2, 2]), 1e-9).unwrap_err();
        assert_eq!(
            err,
            RelativeDegreeError::Unexpected {
                detected: vec![1, 2],
                expected: vec![2, 2]
            }
        );
    }

    /// Near the singular D = [[1, 1], [1, 1]] the fallback engages, stays finite and bounded
    /// (|u| ≤ |b_scaled|/(2λ) for damped least squares), is continuous where it switches on,
    /// and far from it the control solves D u = v − N exactly.
    #[test]
    fn near_singular_decoupling_matrix_falls_back_to_damped_least_squares() {
        let x0 = SVector::from([0.0, 0.0, 3.0]);
        let gains = [first_order_gains(1.0), first_order_gains(1.0)];
        let law = NidLaw::new(Crossed, &x0, gains, None, 1e-9).unwrap();
        let y_d = SVector::from([1.0, -2.0]);

        let far = law.control(&x0, &y_d, None);
        assert!(matches!(far.inversion, Inversion::Exact { .. }));
        let lin = law.linearize(&x0);
        assert!((lin.d * far.u - (far.v - lin.n)).amax() < 1e-12);

        let tau = law.guard.min_inverse_condition;
        for x3 in [1.0, 1.0 + 1e-9, 1.0 - 1e-6, -1.0] {
            let cmd = law.control(&SVector::from([0.3, -0.2, x3]), &y_d, None);
            assert!(cmd.inversion.is_warning(), "x3 = {x3}: {:?}", cmd.inversion);
            assert!(cmd.u.iter().all(|u| u.is_finite()));
            // N = 0 here, so b = v; the scaled rhs has norm ≤ |v| (rows have norm ≥ 1) and
            // λ ≥ τσ_max/2 with σ_max ≥ 1, so |u| ≤ |v|/(2λ) ≤ |v|/τ.
            let bound = cmd.v.norm() / tau;
            assert!(cmd.u.norm() < bound, "x3 = {x3}: |u| = {}", cmd.u.norm());
        }
        // Switching point: |x3 − 1|/(x3 + 1) = τ.
        let x3c = (1.0 + tau) / (1.0 - tau);
        let below = law.control(&SVector::from([0.3, -0.2, x3c - 1e-9]), &y_d, None);
        let above = law.control(&SVector::from([0.3, -0.2, x3c + 1e-9]), &y_d, None);
        assert!(below.inversion.is_warning() && !above.inversion.is_warning());
        assert!(
            (below.u - above.u).norm() < 1e-4 * above.u.norm(),
            "{} {}",
            below.u,
            above.u
        );
    }

    /// The model is undefined at V = 0 (γ' divides by V): the law reports it instead of
    /// returning NaN.
    #[test]
    fn non_finite_model_is_reported() {
        let (law, mut x, _) = vehicle_law();
        x[V] = 0.0;
        let cmd = law.control(&x, &SVector::from([8.0, 0.0]), None);
        assert_eq!(cmd.inversion, Inversion::NonFinite);
        assert!(cmd.u.iter().all(|u| *u == 0.0));
    }

    /// With the tail saturated (limits tighter than a pitch command needs), the feathering
    /// keeps serving the airspeed, over which it has the authority, instead of the higher-
    /// priority pitch: the airspeed error follows ė = −P_0 e (to 1e-6 of its initial value)
    /// and the feathering never saturates.
    #[test]
    fn airspeed_keeps_its_dynamics_while_the_tail_saturates() {
        let (law, x_trim, u_trim) = vehicle_law();
        let limits = ControlLimits {
            min: [0.0, u_trim[TAIL] - 0.002],
            max: [25f64.to_radians(), u_trim[TAIL] + 0.002],
            priority: [1, 0],
        };
        let mut x0 = x_trim;
        x0[V] += 0.5;
        let y_d = SVector::from([8.0, x_trim[THETA] + 0.2]);
        let p0 = law.gains()[0][0];
        let (mut dev, mut tail_sat) = (0.0f64, 0);
        simulate(&law, x0, &y_d, Some(&limits), 1e-3, 1000, |t, x, cmd| {
            tail_sat += usize::from(cmd.saturated[TAIL]);
            assert!(!cmd.saturated[FEATHER], "t = {t}: {cmd:?}");
            dev = dev.max((x[V] - y_d[0] - 0.5 * (-p0 * t).exp()).abs());
        });
        println!("saturated tail: {tail_sat} of 1001 samples, max |e_V − analytic| = {dev:.2e}");
        assert!(tail_sat > 500 && dev < 1e-6 * 0.5);
    }

    /// With the feathering amplitude saturated (a speed command beyond its authority), pitch,
    /// the priority output, keeps its designed dynamics (within 1e-6 of its peak error, as in
    /// the unlimited case), and the airspeed loop does what the limited thrust allows.
    #[test]
    fn pitch_keeps_its_dynamics_while_feathering_saturates() {
        let (law, x_trim, u_trim) = vehicle_law();
        let limits = ControlLimits {
            min: [0.0, -15f64.to_radians()],
            max: [u_trim[FEATHER] + 0.02, 15f64.to_radians()],
            priority: [1, 0],
        };
        let mut x0 = x_trim;
        x0[THETA] += 0.1;
        let y_d = SVector::from([12.0, x_trim[THETA]]);
        let p = law.gains()[1];
        let omega = p[0].sqrt();
        let zeta = p[1] / (2.0 * omega);
        let (mut dev, mut saturated_steps) = (0.0f64, 0);
        simulate(&law, x0, &y_d, Some(&limits), 1e-3, 2000, |t, x, cmd| {
            if cmd.saturated[FEATHER] {
                saturated_steps += 1;
                assert_eq!(cmd.u[FEATHER], limits.max[FEATHER]);
            }
            assert!(!cmd.saturated[TAIL]);
            let e = second_order(x0[THETA] - y_d[1], 0.0, omega, zeta, t);
            dev = dev.max((x[THETA] - y_d[1] - e).abs());
        });
        println!("saturated feathering: {saturated_steps} of 2001 samples, max |e_θ − analytic| = {dev:.2e}");
        assert_eq!(saturated_steps, 2001);
        assert!(dev < 1e-6 * 0.1);
    }
}
