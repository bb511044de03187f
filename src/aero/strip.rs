//! Modified unsteady strip theory of the flapping wing pair, after DeLaurier (1993), in the
//! time domain (paper, Section 5; `shared/design/strip-theory-notes.md`).
//!
//! Each wing is cut into `strip.count` spanwise strips of equal width (uniform spacing; the
//! strips do not interact, so the span integral is a midpoint rule of a smooth integrand
//! except where the stall boundary crosses a strip). For each strip and any motion:
//!
//! 1. **Relative flow.** The velocity of the strip's ¼-, ½- and ¾-chord points relative to the
//!    air follows from the body's velocity and rates and the wing's flapping and feathering
//!    (`crate::kinematics`). In the strip's own axes (chordwise e_c, upper normal e_n) the
//!    air comes at the section with chordwise speed u and upwash w (normal velocity of the air
//!    relative to the point, positive from below). The section speed is U = (u² + w½²)^½ at
//!    mid-chord (spanwise flow is ignored, as in any strip theory). The pitch rate
//!    θ̇ = (Ω + ω_rel)·e_p, e_p = e_n × e_c, is positive leading edge up.
//! 2. **Quasi-steady angle** at ¾ chord, α¾ = w¾/U (the sine of the flow angle: Γ = πcU sin α
//!    is the exact flat-plate circulation), so y = α¾ − α_L0 is the angle above zero lift.
//!    This is DeLaurier's α + θ̄ + α0 (his α0 = −α_L0) for any motion: pitch-rate, plunge,
//!    body-rate and flapping contributions all come in through w¾.
//! 3. **Circulatory lag**: y passes through the indicial model of [`super::wagner`]
//!    (states per strip, in reduced time of the strip's own U), giving ỹ; the finite-aspect-ratio
//!    factor κ = πAR/(πAR + a) (= AR/(2 + AR) for the lift slope a = 2π) turns it into the
//!    effective angle α_e = κ ỹ. Multiplying the *total* angle by κ is DeLaurier's
//!    AR/(2+AR) factor on the oscillating part together with his mean-downwash term
//!    w0/U = 2(α0 + θ̄)/(2 + AR) on the mean (notes, item 3): the two are the same for a
//!    steady mean plus harmonics, and the product form needs no "mean" in arbitrary motion.
//!    Lag by default: DeLaurier's one-term finite-AR lag (Scherer's fit) for a finite wing,
//!    the four-term fit to Theodorsen for the 2-D limit (`aspect_ratio = None`).
//! 4. **Normal force**: circulatory dNc = ½ρ U V¼ c a α_e dy at ¼ chord, with
//!    V¼ = (u² + (U(α_e + α_L0) − ½cθ̇)²)^½ the relative speed at ¼ chord (notes, item 4);
//!    apparent mass dNa = (ρπc²/4) ẇ½ dy at mid-chord (item 5), ẇ½ the rate of change of
//!    the mid-chord upwash, computed analytically from the kinematics (it contains DeLaurier's
//!    Uα̇ − ¼cθ̈, and Theodorsen's ḧ + Uα̇ − baα̈). Body translational and angular
//!    accelerations enter ẇ½ only when passed ([`BodyAcceleration`]); [`StripTheory::evaluate`]
//!    neglects them (zero in the wind tunnel).
//! 5. **Chordwise force** (positive forward): leading-edge suction
//!    ηs a (α_e + α_L0 − ¼cθ̇/U)² ½ρUV¼ c dy, camber −a α_L0 (α_e + α_L0) ½ρUV¼ c dy and
//!    profile (friction) drag cd0(Re) ½ρu² c dy (item 6).
//! 6. **Moments**: Cm_ac ½ρUV¼c² dy and the apparent-mass couple about mid-chord
//!    −(ρπc³Uθ̇/16 + ρπc⁴θ̈/128) dy (item 7; = Theodorsen's non-circulatory moment).
//! 7. **Stall**: if the flow angle at the leading edge, α_e + α_L0 − ¾cθ̇/U, leaves the
//!    section's static stall range, the strip is separated: normal force
//!    Cd,cf ½ρ V̂ Vn c dy (Cd,cf = 1.98, Vn = w½, V̂ = (u² + Vn²)^½) at mid-chord plus half
//!    the apparent mass, no chordwise force (DeLaurier's separated branch, no dynamic-stall
//!    delay). The lag states keep following y, so reattachment is continuous in them.
//!
//! Forces act in body axes (N along e_n, chordwise force along −e_c) at the points named;
//! moments are summed about O. Power per wing is what the actuators deliver against the air:
//! P = −ω_rel · M_A with M_A the aerodynamic moment about the pivot A (each wing rotates
//! relative to the body about A).
//!
//! `aero.viscous = false` ([`StripParams::viscous`]): section lift slope 2π, the mean line's
//! thin-airfoil α_L0 and Cm_ac, no friction, no stall, ηs = 1.

use super::polar::{SectionConstants, SectionModel};
use super::wagner::IndicialLag;
use super::{BodyMotion, Coefficients, Loads};
use crate::kinematics::{WingKinematics, WingPose};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Cross-flow drag coefficient of the separated strip (flat plate, Hoerner; DeLaurier).
const CROSS_FLOW_DRAG: f64 = 1.98;

/// Parameters of the strip theory.
#[derive(Clone, Debug, PartialEq)]
pub struct StripParams {
    /// Strips per wing (`strip.count`).
    pub count: usize,
    /// Air density ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa·s), for the strips' Reynolds numbers ρUc/μ.
    pub viscosity: f64,
    /// Section model (Clark Y polar or flat plate).
    pub section: SectionModel,
    /// false: inviscid (no friction, no stall, ηs = 1, thin-airfoil camber).
    pub viscous: bool,
    /// Leading-edge suction efficiency ηs in viscous flow (DeLaurier's sample value 0.98).
    pub suction_efficiency: f64,
    /// Aspect ratio AR = b²/S of the whole wing for the finite-span correction; `None` is the
    /// 2-D limit ("2-D strip theory": κ = 1, no downwash).
    pub aspect_ratio: Option<f64>,
    /// Circulatory lag; `None` picks DeLaurier's finite-AR lag, or the Theodorsen fit in 2-D.
    pub lag: Option<IndicialLag>,
}

impl StripParams {
    /// Defaults for a wing: 20 strips, sea-level air, viscous, ηs = 0.98, AR of the wing pair
    /// 2·span/chord (DeLaurier's b²/S; the 1 mm root gap is ignored).
    pub fn new(kin: &WingKinematics<f64>, section: SectionModel) -> Self {
        Self {
            count: 20,
            density: 1.225,
            viscosity: 1.789e-5,
            section,
            viscous: true,
            suction_efficiency: 0.98,
            aspect_ratio: Some(2.0 * kin.span / kin.chord),
            lag: None,
        }
    }
}

/// Rates of change of the body motion, for the apparent-mass term.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyAcceleration {
    /// Time derivative of the body-axis components (u, v, w) of O's velocity (m/s²).
    pub linear: Vector3<f64>,
    /// Body angular acceleration (Ṗ, Q̇, Ṙ) (rad/s²).
    pub angular: Vector3<f64>,
}

/// A strip: its span station and width.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Strip {
    /// Span station of the strip centre from the wing root (m).
    y: f64,
    /// Width (m).
    dy: f64,
}

/// The modified strip theory: an ODE right-hand side with lag states per strip.
#[derive(Clone, Debug, PartialEq)]
pub struct StripTheory {
    params: StripParams,
    strips: Vec<Strip>,
    lag: IndicialLag,
    /// Finite-span factor numerator πAR (∞ in 2-D).
    pi_ar: f64,
    /// Section constants of the inviscid section (used when not viscous).
    inviscid: SectionConstants,
}

/// Section-level results of one strip (per unit span, N/m and N).
#[derive(Clone, Copy, Debug, Default)]
struct StripForce {
    /// Normal force at ¼ chord (circulatory), along e_n.
    n_quarter: f64,
    /// Normal force at mid-chord (apparent mass, separated flow), along e_n.
    n_mid: f64,
    /// Chordwise force, positive forward (−e_c).
    fx: f64,
    /// Pitching couple, nose up (about e_p).
    m: f64,
}

impl StripTheory {
    /// Builds the strip theory for a wing of `span` (m), given the parameters.
    pub fn new(params: StripParams, span: f64) -> Result<Self, String> {
        if params.count == 0 {
            return Err("strip.count must be at least 1".into());
        }
        if span.is_nan() || span <= 0.0 {
            return Err(format!("wing.span must be positive, got {span}"));
        }
        if params.density.is_nan()
            || params.viscosity.is_nan()
            || params.density <= 0.0
            || params.viscosity <= 0.0
        {
            return Err("air density and viscosity must be positive".into());
        }
        if let Some(ar) = params.aspect_ratio {
            if ar.is_nan() || ar <= 0.0 {
                return Err(format!("aspect ratio must be positive, got {ar}"));
            }
        }
        if !(0.0..=1.0).contains(&params.suction_efficiency) {
            return Err("leading-edge suction efficiency must be in [0, 1]".into());
        }
        let dy = span / params.count as f64;
        let strips = (0..params.count)
            .map(|j| Strip {
                y: (j as f64 + 0.5) * dy,
                dy,
            })
            .collect();
        let lag = params.lag.unwrap_or(match params.aspect_ratio {
            Some(ar) => IndicialLag::scherer(ar),
            None => IndicialLag::theodorsen_fit(),
        });
        let pi_ar = params.aspect_ratio.map_or(f64::INFINITY, |ar| PI * ar);
        let inviscid = params.section.inviscid();
        Ok(Self {
            params,
            strips,
            lag,
            pi_ar,
            inviscid,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &StripParams {
        &self.params
    }

    /// Number of ODE states: lag states per strip, both wings (right wing first).
    pub fn n_states(&self) -> usize {
        2 * self.strips.len() * self.lag.n
    }

    /// States in equilibrium with the flow at time `t`: as if the instantaneous flow had
    /// lasted forever (no starting transient of the circulation).
    pub fn initial_states(&self, t: f64, kin: &WingKinematics<f64>, body: &BodyMotion) -> Vec<f64> {
        let mut x = vec![0.0; self.n_states()];
        let mut d = vec![0.0; self.n_states()];
        self.visit(
            t,
            kin,
            body,
            &BodyAcceleration::default(),
            &x.clone(),
            &mut d,
            |k, y| {
                let n = self.lag.n;
                self.lag.equilibrium(y, &mut x[k * n..(k + 1) * n]);
            },
        );
        x
    }

    /// Loads of the right and left wing at time `t`, and the lag-state derivatives
    /// `dstates` (same layout as `states`). Body accelerations are neglected in the apparent
    /// mass (see [`Self::evaluate_accelerating`]).
    pub fn evaluate(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        body: &BodyMotion,
        states: &[f64],
        dstates: &mut [f64],
    ) -> [Loads; 2] {
        self.evaluate_accelerating(t, kin, body, &BodyAcceleration::default(), states, dstates)
    }

    /// As [`Self::evaluate`], with the body's accelerations in the apparent-mass term.
    pub fn evaluate_accelerating(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        body: &BodyMotion,
        acc: &BodyAcceleration,
        states: &[f64],
        dstates: &mut [f64],
    ) -> [Loads; 2] {
        self.visit(t, kin, body, acc, states, dstates, |_, _| {})
    }

    /// The strip loop; `seen(k, y)` receives each strip's (global index, lag input y).
    #[allow(clippy::too_many_arguments)]
    fn visit(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        body: &BodyMotion,
        acc: &BodyAcceleration,
        states: &[f64],
        dstates: &mut [f64],
        mut seen: impl FnMut(usize, f64),
    ) -> [Loads; 2] {
        assert_eq!(states.len(), self.n_states(), "state vector length");
        assert_eq!(dstates.len(), self.n_states(), "state derivative length");
        let poses = kin.poses(t);
        let nl = self.lag.n;
        let mut out = [Loads::default(); 2];
        for (w, pose) in poses.iter().enumerate() {
            let mut loads = Loads::default();
            let e_c = pose.chordwise();
            let e_n = pose.upper_normal();
            let e_p = e_n.cross(&e_c);
            let omega = body.rates + pose.omega_rel;
            let theta_dot = omega.dot(&e_p);
            // dθ̇/dt: body-frame derivative of (Ω + ω_rel)·e_p, e_p turning with ω_rel.
            let theta_ddot =
                (acc.angular + pose.alpha_rel).dot(&e_p) + omega.dot(&pose.omega_rel.cross(&e_p));
            for (j, strip) in self.strips.iter().enumerate() {
                let k = w * self.strips.len() + j;
                let at = |s: f64| pose.position(&kin.wing_point(pose.side, s, strip.y, 0.0));
                let c = kin.chord;
                let (p_q, p_m, p_t) = (at(0.25 * c), at(0.5 * c), at(0.75 * c));
                let v_m = pose.inertial_velocity(&p_m, &body.velocity, &body.rates);
                let v_t = pose.inertial_velocity(&p_t, &body.velocity, &body.rates);
                let u = -v_m.dot(&e_c);
                let w_mid = -v_m.dot(&e_n);
                let w_34 = -v_t.dot(&e_n);
                let w_mid_dot = -upwash_rate(pose, body, acc, &p_m, &v_m, &e_n);
                let x = &states[k * nl..(k + 1) * nl];
                let flow = SectionFlow {
                    u,
                    w_mid,
                    w_34,
                    w_mid_dot,
                    theta_dot,
                    theta_ddot,
                };
                let (f, y, rate) = self.section(&flow, c, x);
                seen(k, y);
                self.lag
                    .derivatives(y, rate, x, &mut dstates[k * nl..(k + 1) * nl]);
                let force_q = e_n * f.n_quarter - e_c * f.fx;
                let force_m = e_n * f.n_mid;
                let couple = e_p * f.m;
                let force = (force_q + force_m) * strip.dy;
                loads.force += force;
                loads.moment += (p_q.cross(&force_q) + p_m.cross(&force_m) + couple) * strip.dy;
            }
            // Power the actuators deliver: −ω_rel · M_A, M_A = M_O − A × F.
            let m_a = loads.moment - pose.pivot.cross(&loads.force);
            loads.power = -pose.omega_rel.dot(&m_a);
            out[w] = loads;
        }
        out
    }

    /// Section forces of one strip per unit span, the lag input y = α¾ − α_L0 and the
    /// reduced-time rate 2U/c.
    fn section(&self, f: &SectionFlow, c: f64, x: &[f64]) -> (StripForce, f64, f64) {
        let p = &self.params;
        let rho = p.density;
        let big_u = (f.u * f.u + f.w_mid * f.w_mid).sqrt().max(1e-9);
        let sec = if p.viscous {
            p.section.at(rho * big_u * c / p.viscosity)
        } else {
            self.inviscid
        };
        let eta_s = if p.viscous { p.suction_efficiency } else { 1.0 };
        let a = sec.lift_slope;
        let a0 = sec.zero_lift_angle;
        let y = f.w_34 / big_u - a0;
        let kappa = self.pi_ar / (self.pi_ar + a);
        let kappa = if kappa.is_finite() { kappa } else { 1.0 };
        let alpha_e = kappa * self.lag.output(y, x);
        // Effective geometric angle at ¾ chord: DeLaurier's α′ + θ̄.
        let g = alpha_e + a0;
        let apparent = rho * PI * c * c / 4.0 * f.w_mid_dot;
        let le_angle = g - 0.75 * c * f.theta_dot / big_u;
        let attached = le_angle >= sec.stall_min && le_angle <= sec.stall_max;
        let force = if attached {
            let v14 = (f.u * f.u + (big_u * g - 0.5 * c * f.theta_dot).powi(2)).sqrt();
            let q_uv = 0.5 * rho * big_u * v14 * c;
            let suction = eta_s * a * (g - 0.25 * c * f.theta_dot / big_u).powi(2) * q_uv;
            let camber = -a * a0 * g * q_uv;
            let friction = sec.cd0 * 0.5 * rho * f.u * f.u * c;
            let m_ac = sec.cm_ac * q_uv * c;
            let m_app = -(rho * PI * c.powi(3) * big_u * f.theta_dot / 16.0
                + rho * PI * c.powi(4) * f.theta_ddot / 128.0);
            StripForce {
                n_quarter: q_uv * a * alpha_e,
                n_mid: apparent,
                fx: suction + camber - friction,
                m: m_ac + m_app,
            }
        } else {
            let v_hat = (f.u * f.u + f.w_mid * f.w_mid).sqrt();
            StripForce {
                n_quarter: 0.0,
                n_mid: CROSS_FLOW_DRAG * 0.5 * rho * v_hat * f.w_mid * c + 0.5 * apparent,
                fx: 0.0,
                m: 0.0,
            }
        };
        (force, y, 2.0 * big_u / c)
    }
}

/// The flow one strip sees (module docs, item 1): m/s, rad/s, m/s², rad/s².
#[derive(Clone, Copy, Debug)]
struct SectionFlow {
    /// Chordwise air speed, positive from leading to trailing edge.
    u: f64,
    /// Upwash at mid-chord (air relative to the section, along e_n).
    w_mid: f64,
    /// Upwash at ¾ chord.
    w_34: f64,
    /// Time derivative of the mid-chord upwash.
    w_mid_dot: f64,
    /// Pitch rate, leading edge up.
    theta_dot: f64,
    /// Pitch acceleration.
    theta_ddot: f64,
}

/// d/dt (v·e_n) of a wing point `p` (body axes), analytic: body-frame derivatives of the
/// point's inertial velocity v = v_O + Ω×p + ω_rel×(p − A) and of the wing normal
/// (ė_n = ω_rel × e_n); the scalar product is frame independent.
fn upwash_rate(
    pose: &WingPose<f64>,
    body: &BodyMotion,
    acc: &BodyAcceleration,
    p: &Vector3<f64>,
    v: &Vector3<f64>,
    e_n: &Vector3<f64>,
) -> f64 {
    let r = p - pose.pivot;
    let p_dot = pose.omega_rel.cross(&r);
    let v_dot = acc.linear
        + acc.angular.cross(p)
        + body.rates.cross(&p_dot)
        + pose.alpha_rel.cross(&r)
        + pose.omega_rel.cross(&p_dot);
    v_dot.dot(e_n) + v.dot(&pose.omega_rel.cross(e_n))
}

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
        let rho = self.theory.params.density;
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
