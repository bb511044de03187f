//! The wind-tunnel rig of the strip theory: the wing pair on a fixed body in a uniform stream
//! (or any prescribed body motion), its lag states integrated with classic RK4 at a fixed
//! step, and the last cycle's mean coefficients and first harmonic. For tests, examples and
//! the comparisons with the panel method; the flight dynamics integrates the lag states itself.
//!
//! Units SI (s, m, N, W); loads about O in body axes; coefficients on S = 2·span·chord and the
//! chord (`docs/conventions.md`).

use super::{BodyAcceleration, StripTheory};
use crate::aero::{BodyMotion, Coefficients, Loads};
use crate::kinematics::WingKinematics;

/// Wind-tunnel run of the strip theory: body fixed, stream `v0` at incidence `alpha0`, wings
/// flapping and feathering; classic RK4 with a fixed step, a fraction of the period.
#[derive(Clone, Debug)]
pub struct WindTunnel {
    /// The aerodynamic model.
    pub theory: StripTheory,
    /// Wing geometry and motion.
    pub kin: WingKinematics<f64>,
    /// Stream speed (m/s).
    pub v0: f64,
    /// Body incidence (rad).
    pub alpha0: f64,
}

/// Time histories and last-cycle statistics of a [`WindTunnel`] run.
#[derive(Clone, Debug, Default)]
pub struct WindTunnelResult {
    /// Sample times (s), one per step, including t = 0.
    pub t: Vec<f64>,
    /// Total loads of both wings at the sample times.
    pub loads: Vec<Loads>,
    /// Coefficients (S = 2·span·chord, reference length chord).
    pub coefficients: Vec<Coefficients>,
    /// Mean CL over the last complete cycle.
    pub cl_mean: f64,
    /// Mean CD over the last complete cycle.
    pub cd_mean: f64,
    /// Mean Cm over the last complete cycle.
    pub cm_mean: f64,
    /// Amplitude of the first harmonic of CL over the last cycle.
    pub cl_amplitude: f64,
    /// Mean actuator power of both wings over the last cycle (W).
    pub power_mean: f64,
}

/// Integrates the strip theory's lag states with classic RK4 at the fixed step `h` (s) for
/// `steps` steps from t = 0, the body moving as `motion(t)` prescribes (velocity, rates and
/// their rates for the apparent mass), states starting in equilibrium with the initial flow.
/// Returns the sample times (steps + 1, including both ends) and the loads of both wings.
pub fn simulate(
    theory: &StripTheory,
    kin: &WingKinematics<f64>,
    motion: &dyn Fn(f64) -> (BodyMotion, BodyAcceleration),
    h: f64,
    steps: usize,
) -> (Vec<f64>, Vec<[Loads; 2]>) {
    let (b0, _) = motion(0.0);
    let x0 = theory.initial_states(0.0, kin, &b0);
    simulate_from(theory, kin, motion, x0, h, steps)
}

/// As [`simulate`], from the lag states `x0` (e.g. in equilibrium with an earlier motion:
/// indicial responses).
pub fn simulate_from(
    theory: &StripTheory,
    kin: &WingKinematics<f64>,
    motion: &dyn Fn(f64) -> (BodyMotion, BodyAcceleration),
    x0: Vec<f64>,
    h: f64,
    steps: usize,
) -> (Vec<f64>, Vec<[Loads; 2]>) {
    let n = theory.n_states();
    assert_eq!(x0.len(), n, "initial state length");
    let mut x = x0;
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut tmp = vec![0.0; n];
    let mut ts = Vec::with_capacity(steps + 1);
    let mut out = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let t = i as f64 * h;
        let (b, a) = motion(t);
        out.push(theory.evaluate_accelerating(t, kin, &b, &a, &x, &mut k1));
        ts.push(t);
        if i == steps {
            break;
        }
        let mut stage = |tt: f64, k: &[f64], f: f64, dk: &mut Vec<f64>| {
            for m in 0..n {
                tmp[m] = x[m] + f * k[m];
            }
            let (b, a) = motion(tt);
            theory.evaluate_accelerating(tt, kin, &b, &a, &tmp, dk);
        };
        stage(t + 0.5 * h, &k1, 0.5 * h, &mut k2);
        stage(t + 0.5 * h, &k2, 0.5 * h, &mut k3);
        stage(t + h, &k3, h, &mut k4);
        for m in 0..n {
            x[m] += h / 6.0 * (k1[m] + 2.0 * k2[m] + 2.0 * k3[m] + k4[m]);
        }
    }
    (ts, out)
}

/// Mean and complex first harmonic (c₁ with x ≈ mean + Re(c₁ e^{iωt})) of samples `x` at
/// times `t` covering one period exactly (one end point only).
pub fn first_harmonic(t: &[f64], x: &[f64], omega: f64) -> (f64, (f64, f64)) {
    let m = x.len() as f64;
    let mean = x.iter().sum::<f64>() / m;
    let (re, im) = x.iter().zip(t).fold((0.0, 0.0), |s, (v, t)| {
        (s.0 + v * (omega * t).cos(), s.1 - v * (omega * t).sin())
    });
    (mean, (2.0 * re / m, 2.0 * im / m))
}

impl WindTunnel {
    /// Runs `cycles` flapping periods with `steps_per_cycle` RK4 steps each.
    pub fn run(&self, cycles: usize, steps_per_cycle: usize) -> WindTunnelResult {
        let body = BodyMotion::wind_tunnel(self.v0, self.alpha0);
        let period = 1.0 / self.kin.frequency;
        let h = period / steps_per_cycle as f64;
        let s_ref = 2.0 * self.kin.span * self.kin.chord;
        let rho = self.theory.params().density;
        let total = cycles * steps_per_cycle;
        let still = |_t: f64| (body, BodyAcceleration::default());
        let (t, wings) = simulate(&self.theory, &self.kin, &still, h, total);
        let loads: Vec<Loads> = wings.iter().map(|[r, l]| *r + *l).collect();
        let coefficients = loads
            .iter()
            .map(|l| Coefficients::of(l, &body, rho, s_ref, self.kin.chord))
            .collect();
        let mut res = WindTunnelResult {
            t,
            loads,
            coefficients,
            ..Default::default()
        };
        // Last complete cycle: the last steps_per_cycle samples (one end point; periodic).
        if cycles > 0 {
            let from = total + 1 - steps_per_cycle;
            let cs = &res.coefficients[from..];
            let ts = &res.t[from..];
            let m = cs.len() as f64;
            let cl: Vec<f64> = cs.iter().map(|c| c.cl).collect();
            let (cl_mean, (re, im)) = first_harmonic(ts, &cl, self.kin.omega());
            res.cl_mean = cl_mean;
            res.cl_amplitude = (re * re + im * im).sqrt();
            res.cd_mean = cs.iter().map(|c| c.cd).sum::<f64>() / m;
            res.cm_mean = cs.iter().map(|c| c.cm).sum::<f64>() / m;
            res.power_mean = res.loads[from..].iter().map(|l| l.power).sum::<f64>() / m;
        }
        res
    }
}
