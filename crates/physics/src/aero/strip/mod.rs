//! Modified unsteady strip theory of the flapping wing pair (the paper's Section 4 method,
//! compared with the panel method in Section 5): DeLaurier's (1993) model written in the time
//! domain, so that it holds for any motion (free flight, closed loop). The derivation, the
//! equations (S1)-(S12) that the code cites, the section data, the verification and the limits
//! are in `docs/strip-theory.md`.
//!
//! Each wing is cut into `strip.count` spanwise strips of equal width that do not interact.
//! A strip's attached loads are thin-airfoil loads at its ¾-chord flow angle, passed through
//! a circulatory lag ([`super::wagner`]) and a finite-span factor, plus apparent mass; past
//! static stall (smoothly over a band of angles) a cross-flow branch takes over.
//!
//! State: the lag states, `n_lag` per strip (4 for the default lag), of both wings, right wing
//! first ([`StripTheory::n_states`]). [`StripTheory::evaluate`] and its variants are the ODE's
//! right-hand side: the loads of both wings and the states' derivatives.
//!
//! Units SI (m, s, rad, N, N·m, W). Frames: the body's motion relative to still air is given in
//! body axes ([`BodyMotion`], optionally [`BodyAcceleration`]); each strip works in its own axes
//! (chordwise e_c from leading to trailing edge, upper normal e_n, pitch axis e_p = e_n × e_c);
//! the loads of each wing are the force and the moment about O in body axes and the power its
//! actuators deliver against the air.
//!
//! The wind-tunnel rig that runs the model on its own ([`WindTunnel`], [`simulate`]) is in
//! [`wind_tunnel`].

pub mod wind_tunnel;

pub use wind_tunnel::{first_harmonic, simulate, simulate_from, WindTunnel, WindTunnelResult};

use super::lifting_line;
use super::polar::CROSS_FLOW_DRAG;
use super::polar::{SectionConstants, SectionLookup, SectionModel};
use super::wagner::IndicialLag;
use super::{BodyMotion, Loads};
use crate::kinematics::{Wing, WingKinematics, WingPose};
use nalgebra::{Matrix6, Vector3, Vector6};
use std::f64::consts::PI;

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
    /// Leading-edge suction efficiency ηs in viscous flow, (S7) (DeLaurier's sample value
    /// 0.98).
    pub suction_efficiency: f64,
    /// Aspect ratio AR = b²/S of the whole wing for the finite-span correction; `None` is the
    /// 2-D limit ("2-D strip theory": κ = 1, no downwash).
    pub aspect_ratio: Option<f64>,
    /// Which finite-wing theory: (S3), the default lag and (S11) (the finite span is ignored
    /// in 2-D, where both are Theodorsen's theory).
    pub model: StripModel,
    /// Circulatory lag (S2); `None` is the default: the four-term fit to Theodorsen's C(k),
    /// and for [`StripModel::Rectangular`] with a finite aspect ratio DeLaurier's finite-span
    /// lag (R.T. Jones's finite-wing function in Scherer's fit, [`IndicialLag::scherer`])
    /// (`docs/strip-theory.md`, "Circulatory lag").
    pub lag: Option<IndicialLag>,
    /// Half-width w of the stall band (rad, `strip.stallBlend`): within w of either static
    /// stall angle the strip's loads are a smooth blend of the attached and the separated
    /// branch (S12). 0 is DeLaurier's sharp switch.
    pub stall_blend: f64,
}

/// Which finite-wing strip theory (`strip.model`; `docs/strip-theory.md`, (S3) and (S11)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StripModel {
    /// The elliptic wing: κ = πAR/(πAR + a) on every strip (Prandtl's lifting line;
    /// DeLaurier's AR/(2 + AR)), the Theodorsen-fit lag, and past stall DeLaurier's flat plate
    /// in cross flow. The plant's default, on which the controller's tuning and the
    /// closed-loop results rest; 13 % above the panel method's mean lift at the paper's case.
    #[default]
    Classical,
    /// The rectangular wing pair by Weissinger's ¾-chord lifting line
    /// ([`crate::aero::lifting_line`]): κ = πAR/(πAR + ηa) with the lifting-surface factor
    /// η, on strip j the section slope ηλ_j·a with λ_j the strip's share of the rectangular
    /// wing's loading; DeLaurier's finite-span lag ([`IndicialLag::scherer`]); and past stall
    /// the section polar's own forces. Within 1 % of the panel method's mean lift at the
    /// paper's case (`tests/strip_vs_panel.rs`).
    Rectangular,
}

/// Default half-width of the stall band (rad): 1.5°, in the middle of the physically
/// plausible 1–3° (a real section's lift curve rounds off over a few degrees before CL_max).
/// A narrower band is crossed within one or two internal steps and RK4 loses its order again;
/// `examples/step_fraction.rs -- --stall-blend DEG` measures the step error for any width.
/// 1.5° leaves the strip theory's validation cases (attached flow, or fully separated at 20°)
/// untouched.
pub const DEFAULT_STALL_BLEND: f64 = 1.5 * PI / 180.0;

/// Default number of strips per wing (`strip.count`): doubling it changes the cycle means by
/// less than 0.5 % (`cargo test --release --test strip_theory doubling_strip_count`).
pub const DEFAULT_STRIP_COUNT: usize = 20;

impl StripParams {
    /// Defaults for a wing: 20 strips, sea-level air, viscous, ηs = 0.98, AR of the wing pair
    /// 2·span/chord (DeLaurier's b²/S; the root gap is ignored), the classical model.
    pub fn new(wing: &Wing, section: SectionModel) -> Self {
        let aspect_ratio = 2.0 * wing.span / wing.chord;
        Self {
            count: DEFAULT_STRIP_COUNT,
            density: crate::aero::SEA_LEVEL_DENSITY,
            viscosity: 1.789e-5,
            section,
            viscous: true,
            suction_efficiency: 0.98,
            aspect_ratio: Some(aspect_ratio),
            model: StripModel::Classical,
            lag: None,
            stall_blend: DEFAULT_STALL_BLEND,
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

/// The apparent-mass loads' dependence on the body accelerations a = (u̇, v̇, ẇ, Ṗ, Q̇, Ṙ)
/// (body axes, about O): the loads of both wings are exactly affine in a (the accelerations
/// enter only the mid-chord upwash rate ẇ½ and the section pitch acceleration θ̈, and whether a
/// strip is stalled does not depend on them), so that at acceleration a
/// `(F, M)(a) = (F, M)(0) − matrix · a` and `P(a) = P(0) + power · a`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AddedMass {
    /// Added-mass matrix A (kg, kg·m, kg·m²), symmetric positive semi-definite.
    pub matrix: Matrix6<f64>,
    /// Gradient of the wings' actuator power P with respect to a (W per unit acceleration).
    pub power: Vector6<f64>,
}

impl AddedMass {
    /// No added mass: the sums' starting value.
    fn zero() -> Self {
        Self {
            matrix: Matrix6::zeros(),
            power: Vector6::zeros(),
        }
    }
}

/// No body acceleration: the apparent mass of [`StripTheory::evaluate`] and the wind tunnel.
const AT_REST: BodyAcceleration = BodyAcceleration {
    linear: Vector3::new(0.0, 0.0, 0.0),
    angular: Vector3::new(0.0, 0.0, 0.0),
};

/// What one pass over the strips evaluates at: the wing geometry and motion, both wings' poses
/// at the time of evaluation (`kin.poses(t)`), and the body's motion relative to the air and
/// its accelerations (body axes; zero where the apparent mass neglects them).
#[derive(Clone, Copy)]
struct Condition<'a> {
    kin: &'a WingKinematics<f64>,
    poses: &'a [WingPose<f64>; 2],
    body: &'a BodyMotion,
    acc: &'a BodyAcceleration,
}

/// A strip: its span station and width as fractions of the wing length, so that the strips
/// follow `WingKinematics::span` at evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Strip {
    /// Span station of the strip centre from the wing root, fraction of the span.
    eta: f64,
    /// Width, fraction of the span.
    width: f64,
    /// ηλ_j: the lifting-surface factor η times the strip's share λ_j of the planform's
    /// loading at uniform incidence (shares of mean 1 over the strips); the factor on the
    /// section's lift slope (1 for the classical model and in 2-D).
    loading: f64,
}

/// The modified strip theory: an ODE right-hand side with lag states per strip.
#[derive(Clone, Debug, PartialEq)]
pub struct StripTheory {
    params: StripParams,
    strips: Vec<Strip>,
    lag: IndicialLag,
    /// Finite-span factor numerator over the lifting-surface factor, πAR/η (∞ in 2-D; η = 1
    /// for the classical model).
    pi_ar: f64,
    /// The lifting-surface factor η (1 for the classical model and in 2-D).
    lifting_surface: f64,
    /// Section constants of the inviscid section (used when not viscous).
    inviscid: SectionConstants,
    /// The viscous section, prepared for one lookup per strip and evaluation.
    lookup: SectionLookup,
    /// Whether exactly symmetric motion evaluates one wing and mirrors it (default true).
    mirror: bool,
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
    /// Share of the full apparent mass in `n_mid` (1 attached, ½ separated).
    apparent_share: f64,
    /// Share of the apparent-mass couple (θ̈ term of `m`) that acts (1 attached, 0 separated).
    couple_share: f64,
}

impl StripForce {
    /// `s` of `attached` plus `1 − s` of `separated`: every load and share is linear in the
    /// branch weights, so the blend is the loads of a strip that is a fraction s attached.
    fn blend(attached: &Self, separated: &Self, s: f64) -> Self {
        let mix = |a: f64, b: f64| s * a + (1.0 - s) * b;
        Self {
            n_quarter: mix(attached.n_quarter, separated.n_quarter),
            n_mid: mix(attached.n_mid, separated.n_mid),
            fx: mix(attached.fx, separated.fx),
            m: mix(attached.m, separated.m),
            apparent_share: mix(attached.apparent_share, separated.apparent_share),
            couple_share: mix(attached.couple_share, separated.couple_share),
        }
    }
}

/// Attached share s ∈ [0, 1] of a strip whose leading-edge flow angle is `angle` (rad), for
/// the static stall range [`lo`, `hi`] and the band half-width `w` ((S12);
/// `inv_band` = 1/(2w), precomputed):
/// the product of a rise from 0 at lo − w to 1 at lo + w and a fall from 1 at hi − w to 0 at
/// hi + w, each the quintic smootherstep (C², so that RK4's local error where a strip
/// crosses a band edge is O(h⁴) and the global error stays fourth order). `w = 0` is the sharp
/// switch: 1 inside the closed range, 0 outside (NaN separates in either form).
fn attached_share(angle: f64, lo: f64, hi: f64, w: f64, inv_band: f64) -> f64 {
    if w == 0.0 {
        return if angle >= lo && angle <= hi { 1.0 } else { 0.0 };
    }
    let (rise, fall) = ((angle - lo + w) * inv_band, (hi + w - angle) * inv_band);
    // Inside the band's inner edges (most strips, attached): 1 at once. Infinite stall angles
    // (inviscid section) give ±∞ arguments, i.e. the share 1.
    if rise >= 1.0 && fall >= 1.0 {
        return 1.0;
    }
    let step = |x: f64| {
        if x.is_nan() || x <= 0.0 {
            0.0
        } else if x >= 1.0 {
            1.0
        } else {
            x * x * x * (10.0 + x * (6.0 * x - 15.0))
        }
    };
    step(rise) * step(fall)
}

impl StripTheory {
    /// Builds the strip theory from the parameters. The wing's span and chord are read from
    /// the `WingKinematics` passed at each evaluation.
    pub fn new(params: StripParams) -> Result<Self, String> {
        if params.count == 0 {
            return Err("strip.count must be at least 1".into());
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
        if !(0.0..=0.5).contains(&params.stall_blend) {
            return Err(format!(
                "strip.stallBlend must be in [0, 0.5] rad, got {}",
                params.stall_blend
            ));
        }
        let width = 1.0 / params.count as f64;
        // (S3): the planform's lift-slope factor and spanwise shares.
        let (eta, shares) = match (params.aspect_ratio, params.model) {
            (Some(ar), StripModel::Rectangular) => {
                lifting_line::RectangularWing::new(ar).factor_and_shares(params.count)
            }
            _ => (1.0, vec![1.0; params.count]),
        };
        let strips = shares
            .into_iter()
            .enumerate()
            .map(|(j, share)| Strip {
                eta: (j as f64 + 0.5) * width,
                width,
                loading: eta * share,
            })
            .collect();
        let lag = params
            .lag
            .unwrap_or_else(|| match (params.model, params.aspect_ratio) {
                (StripModel::Rectangular, Some(ar)) => IndicialLag::scherer(ar),
                _ => IndicialLag::theodorsen_fit(),
            });
        // πAR/η (∞ in 2-D).
        let pi_ar = params
            .aspect_ratio
            .map_or(f64::INFINITY, |ar| PI * ar / eta);
        let inviscid = params.section.inviscid();
        let lookup = params.section.lookup();
        Ok(Self {
            params,
            strips,
            lag,
            pi_ar,
            lifting_surface: eta,
            inviscid,
            lookup,
            mirror: true,
        })
    }

    /// false: always evaluate both wings, also in exactly symmetric motion where the left is
    /// otherwise the mirrored right (bit-identical either way; for benchmarks and tests).
    pub fn set_mirror(&mut self, on: bool) {
        self.mirror = on;
    }

    /// The parameters.
    pub fn params(&self) -> &StripParams {
        &self.params
    }

    /// Number of ODE states: lag states per strip, both wings (right wing first; strip j of
    /// wing w holds states `(w·count + j)·n_lag ..` with n_lag = 4 for the default lag, 1 for
    /// the rectangular model's).
    ///
    /// Stiffness: the fastest state decays at (2U/c)·b_max (b_max = 0.679 for the default
    /// lag, 0.181 + 0.772/AR = 0.335 at AR 5 for the rectangular model's): 272 s⁻¹ at 16 m/s
    /// for the 0.08 m chord, so explicit RK4 needs h < 2.78/272 s ≈ 10 ms there (h ∝ c/U); the
    /// wind-tunnel runner's 1/400 of a period is far inside.
    pub fn n_states(&self) -> usize {
        2 * self.strips.len() * self.lag.n
    }

    /// States in equilibrium with the flow at time `t`: as if the instantaneous flow had
    /// lasted forever (no starting transient of the circulation).
    pub fn initial_states(&self, t: f64, kin: &WingKinematics<f64>, body: &BodyMotion) -> Vec<f64> {
        let mut x = vec![0.0; self.n_states()];
        let mut d = vec![0.0; self.n_states()];
        let at = Condition {
            kin,
            poses: &kin.poses(t),
            body,
            acc: &AT_REST,
        };
        self.visit(at, &x.clone(), &mut d, None, false, |k, y, _| {
            let n = self.lag.n;
            self.lag.equilibrium(y, &mut x[k * n..(k + 1) * n]);
        });
        x
    }

    /// The fastest decay rate of the lag states at time `t` (1/s): max over the strips of
    /// (2U/c)·b_max, U the strip's local air speed (body motion and flapping, as the lag
    /// derivatives use it; module [`super::wagner`]). The lag states are linear in
    /// themselves with these real eigenvalues, so an explicit integrator is stable on them
    /// only while its step times this rate stays inside its real stability interval.
    pub fn fastest_lag_rate(&self, t: f64, kin: &WingKinematics<f64>, body: &BodyMotion) -> f64 {
        let x = vec![0.0; self.n_states()];
        let mut d = vec![0.0; self.n_states()];
        let b_max = self.lag.b[..self.lag.n]
            .iter()
            .fold(0.0_f64, |m, &b| m.max(b));
        let mut fastest = 0.0_f64;
        let at = Condition {
            kin,
            poses: &kin.poses(t),
            body,
            acc: &AT_REST,
        };
        self.visit(at, &x, &mut d, None, true, |_, _, rate| {
            fastest = fastest.max(rate * b_max)
        });
        fastest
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
        self.evaluate_at(kin, &kin.poses(t), body, states, dstates)
    }

    /// [`Self::evaluate`] with the wings' poses at time t already computed (`kin.poses(t)`).
    pub fn evaluate_at(
        &self,
        kin: &WingKinematics<f64>,
        poses: &[WingPose<f64>; 2],
        body: &BodyMotion,
        states: &[f64],
        dstates: &mut [f64],
    ) -> [Loads; 2] {
        let at = Condition {
            kin,
            poses,
            body,
            acc: &AT_REST,
        };
        self.loads(at, states, dstates, None)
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
        let at = Condition {
            kin,
            poses: &kin.poses(t),
            body,
            acc,
        };
        self.loads(at, states, dstates, None)
    }

    /// As [`Self::evaluate`] (loads at zero body acceleration), and in the same pass over the
    /// strips the added-mass matrix of both wings: the loads at body acceleration a are
    /// `(F, M)(a) = (F, M) − A·a`, the power `P(a) = P + p·a` ([`AddedMass`]).
    ///
    /// Per strip, the apparent-mass normal force s·(ρπc²/4)ẇ½ dy at mid-chord p (s = 1
    /// attached, ½ separated, blended in the stall band: (S6), (S11), (S12)) depends
    /// on a through
    /// ẇ½ = … − (a_O + ω̇ × p)·e_n = … − Jᵀa with J = (e_n, p × e_n), and its load on the body
    /// is J times the force: a rank-one term s(ρπc²/4)dy J Jᵀ of A. Attached strips (in the
    /// stall band, their attached share) add the couple −(ρπc⁴/128)θ̈ dy about e_p,
    /// θ̈ = … + ω̇·e_p: (ρπc⁴/128)dy E Eᵀ with E = (0, e_p).
    /// Power per wing is −ω_rel·(M − A_pivot × F) = G·(F, M), G = (ω_rel × A_pivot, −ω_rel),
    /// so its gradient is −A_wing G.
    pub fn evaluate_with_added_mass(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        body: &BodyMotion,
        states: &[f64],
        dstates: &mut [f64],
    ) -> ([Loads; 2], AddedMass) {
        self.evaluate_with_added_mass_at(kin, &kin.poses(t), body, states, dstates)
    }

    /// [`Self::evaluate_with_added_mass`] with the wings' poses at time t already computed
    /// (`kin.poses(t)`; the flight dynamics needs them too, and their sines and cosines are a
    /// noticeable part of an evaluation).
    pub fn evaluate_with_added_mass_at(
        &self,
        kin: &WingKinematics<f64>,
        poses: &[WingPose<f64>; 2],
        body: &BodyMotion,
        states: &[f64],
        dstates: &mut [f64],
    ) -> ([Loads; 2], AddedMass) {
        let mut added = AddedMass::zero();
        let at = Condition {
            kin,
            poses,
            body,
            acc: &AT_REST,
        };
        let loads = self.loads(at, states, dstates, Some(&mut added));
        (loads, added)
    }

    /// The added mass by its definition: the loads' change at the six unit body accelerations
    /// (six more evaluations of [`Self::evaluate_accelerating`]), `loads0` being those at zero
    /// acceleration. The reference for [`Self::evaluate_with_added_mass`] (tests, benchmark);
    /// exact up to the round-off of the differences since the loads are affine in a.
    pub fn added_mass_by_unit_accelerations(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        body: &BodyMotion,
        states: &[f64],
        loads0: &Loads,
    ) -> AddedMass {
        let mut added = AddedMass::zero();
        let mut scratch = vec![0.0; self.n_states()];
        for k in 0..6 {
            let mut acc = BodyAcceleration::default();
            if k < 3 {
                acc.linear[k] = 1.0;
            } else {
                acc.angular[k - 3] = 1.0;
            }
            let [r, l] = self.evaluate_accelerating(t, kin, body, &acc, states, &mut scratch);
            let sum = r + l;
            let df = sum.force - loads0.force;
            let dm = sum.moment - loads0.moment;
            for i in 0..3 {
                added.matrix[(i, k)] = -df[i];
                added.matrix[(i + 3, k)] = -dm[i];
            }
            added.power[k] = sum.power - loads0.power;
        }
        added
    }

    /// The loads of both wings and the lag-state derivatives at `at`, with the added mass
    /// when `added` is given: the strip loop of every `evaluate*` (any symmetric motion
    /// mirrored, no per-strip observer).
    ///
    /// Inlined, with [`Self::visit`], into each `evaluate*`, so that each gets its own copy of
    /// the loop with its constant arguments folded in (no added mass, the body at rest): one
    /// shared copy that tests them at run time costs 15 % per evaluation
    /// (`cargo run --release --example bench_strip`).
    #[inline(always)]
    fn loads(
        &self,
        at: Condition,
        states: &[f64],
        dstates: &mut [f64],
        added: Option<&mut AddedMass>,
    ) -> [Loads; 2] {
        self.visit(at, states, dstates, added, true, |_, _, _| {})
    }

    /// The strip loop at `at`; `seen(k, y, r)` receives each strip's (global index, lag input
    /// y, reduced-time rate r = 2U/c in 1/s). `mirror_ok = false` evaluates the left wing also
    /// in exactly symmetric motion (every strip seen). Inlined into its callers, see
    /// [`Self::loads`].
    #[inline(always)]
    fn visit(
        &self,
        at: Condition,
        states: &[f64],
        dstates: &mut [f64],
        mut added: Option<&mut AddedMass>,
        mirror_ok: bool,
        mut seen: impl FnMut(usize, f64, f64),
    ) -> [Loads; 2] {
        let Condition {
            kin,
            poses,
            body,
            acc,
        } = at;
        assert_eq!(states.len(), self.n_states(), "state vector length");
        assert_eq!(dstates.len(), self.n_states(), "state derivative length");
        let nl = self.lag.n;
        let mut out = [Loads::default(); 2];
        let c = kin.chord;
        let factors = SectionFactors::new(&self.params, c);
        // Mirror symmetry: in exactly symmetric motion (no sideslip, roll or yaw rate or their
        // rates, equal lag states on both wings) the left wing's evaluation is the right one's
        // mirror image, operation by operation (the left pose is built with the signs flipped,
        // and negation is exact), so it is copied instead of computed: bit-identical
        // (`tests::mirrored_evaluation_is_bit_identical`), and the state stays exactly symmetric.
        let half = self.strips.len() * nl;
        let mirrored = mirror_ok
            && self.mirror
            && kin.feather_differential == 0.0
            && body.velocity.y == 0.0
            && body.rates.x == 0.0
            && body.rates.z == 0.0
            && acc.linear.y == 0.0
            && acc.angular.x == 0.0
            && acc.angular.z == 0.0
            // Compared in full, no early exit: it vectorizes (an element-by-element `==` of
            // the two halves cost a tenth of an evaluation).
            && states[..half]
                .iter()
                .zip(&states[half..])
                .fold(true, |same, (r, l)| same & (r == l));
        for (w, pose) in poses.iter().enumerate() {
            if mirrored && w == 1 {
                let r = out[0];
                let (fo, mo) = (r.force, r.moment);
                out[1] = Loads {
                    force: Vector3::new(fo.x, -fo.y, fo.z),
                    moment: Vector3::new(-mo.x, mo.y, -mo.z),
                    power: r.power,
                };
                dstates.copy_within(..half, half);
                if let Some(added) = added.as_deref_mut() {
                    let right = added.matrix;
                    let s = Vector6::new(1.0, -1.0, 1.0, -1.0, 1.0, -1.0);
                    let left = Matrix6::from_fn(|i, j| s[i] * s[j] * right[(i, j)]);
                    added.matrix += left;
                    added.power += added.power.component_mul(&s);
                }
                break;
            }
            let mut loads = Loads::default();
            let e_c = pose.chordwise();
            let e_n = pose.upper_normal();
            let e_p = e_n.cross(&e_c);
            let (theta_dot, theta_ddot) = pitch_rate(pose, body, acc, &e_p);
            // A chord point s at span station y is p = p0(s) + y e_s (p0 on the root chord,
            // e_s spanwise), and the velocities, upwashes and upwash rate are affine in p: the
            // flow of every strip is a value at the root plus y times a slope, computed once per
            // wing. Likewise the strips' loads about O need only span sums of the section
            // forces and of their first moments in y (assembled after the loop).
            let e_s = pose.spanwise();
            let root = |s: f64| pose.pivot + e_c * (s - kin.feather_axis * c);
            let (q0, m0, t0) = (root(0.25 * c), root(0.5 * c), root(0.75 * c));
            let v_m0 = pose.inertial_velocity(&m0, &body.velocity, &body.rates);
            let v_t0 = pose.inertial_velocity(&t0, &body.velocity, &body.rates);
            let v_1 = (body.rates + pose.omega_rel).cross(&e_s);
            let affine = |v0: &Vector3<f64>, e: &Vector3<f64>| (-v0.dot(e), -v_1.dot(e));
            let (u0, u1) = affine(&v_m0, &e_c);
            let (w_mid0, w_mid1) = affine(&v_m0, &e_n);
            let (w_340, w_341) = (-v_t0.dot(&e_n), -v_1.dot(&e_n));
            let w_dot0 = -upwash_rate(pose, body, acc, &m0, &v_m0, &e_n);
            let w_dot1 = -upwash_rate_slope(pose, body, acc, &e_s, &v_1, &e_n);
            // Span sums (× dy): normal forces at ¼ and ½ chord, chordwise force, couple, and
            // the first three times y; apparent-mass factors Σk, Σky, Σky² and the couple's.
            let (mut nq, mut nm, mut fx, mut m) = (0.0, 0.0, 0.0, 0.0);
            let (mut nq_y, mut nm_y, mut fx_y) = (0.0, 0.0, 0.0);
            let (mut k0, mut k1, mut k2, mut k_couple) = (0.0, 0.0, 0.0, 0.0);
            let wing_states = &states[w * half..(w + 1) * half];
            let wing_dstates = &mut dstates[w * half..(w + 1) * half];
            let flow_of = |strip: &Strip| {
                let y = strip.eta * kin.span;
                SectionFlow {
                    u: u0 + y * u1,
                    w_mid: w_mid0 + y * w_mid1,
                    w_34: w_340 + y * w_341,
                    w_mid_dot: w_dot0 + y * w_dot1,
                    theta_dot,
                    theta_ddot,
                }
            };
            // In groups of strips, first the head of each strip's computation (a square root,
            // the section lookup, a division, the lag: a long dependency chain), then the
            // rest: the processor overlaps the group's chains.
            let mut ahead = [StripHead::default(); AHEAD];
            let groups = self
                .strips
                .chunks(AHEAD)
                .zip(wing_states.chunks(AHEAD * nl))
                .zip(wing_dstates.chunks_mut(AHEAD * nl));
            for (g, ((group, xs), dxs)) in groups.enumerate() {
                let lagged = group
                    .iter()
                    .zip(xs.chunks_exact(nl))
                    .zip(dxs.chunks_exact_mut(nl));
                for (head, ((strip, x), dx)) in ahead.iter_mut().zip(lagged) {
                    let flow = flow_of(strip);
                    let speed = self.speed_terms(&factors, &flow, strip.loading);
                    // (S1); the lag (S2) below, then κ (S3).
                    let y = flow.w_34 * speed.inv_u - speed.sec.zero_lift_angle;
                    let rate = factors.rate_per_speed * speed.big_u;
                    // The default lags unrolled (the Theodorsen fit's four terms, DeLaurier's
                    // one of the rectangular model); any other through the generic loops.
                    let out = if let (Ok(x4), Ok(dx4)) = (
                        <&[f64; 4]>::try_from(x),
                        <&mut [f64; 4]>::try_from(&mut *dx),
                    ) {
                        self.lag.output_and_derivatives(y, rate, x4, dx4)
                    } else if let (Ok(x1), Ok(dx1)) = (
                        <&[f64; 1]>::try_from(x),
                        <&mut [f64; 1]>::try_from(&mut *dx),
                    ) {
                        self.lag.output_and_derivatives(y, rate, x1, dx1)
                    } else {
                        self.lag.derivatives(y, rate, x, dx);
                        self.lag.output(y, x)
                    };
                    *head = StripHead {
                        flow,
                        speed,
                        lag_in: y,
                        rate,
                        alpha_e: speed.kappa * out,
                    };
                }
                for (i, (strip, head)) in group.iter().zip(&ahead).enumerate() {
                    let (y, dy) = (strip.eta * kin.span, strip.width * kin.span);
                    let f = self.section(
                        &factors,
                        &head.flow,
                        &head.speed,
                        head.alpha_e,
                        strip.loading,
                    );
                    seen(
                        w * self.strips.len() + g * AHEAD + i,
                        head.lag_in,
                        head.rate,
                    );
                    let (q, n, ch) = (f.n_quarter * dy, f.n_mid * dy, f.fx * dy);
                    nq += q;
                    nm += n;
                    fx += ch;
                    m += f.m * dy;
                    nq_y += q * y;
                    nm_y += n * y;
                    fx_y += ch * y;
                    if added.is_some() {
                        let kn = f.apparent_share * factors.k_apparent * dy;
                        k0 += kn;
                        k1 += kn * y;
                        k2 += kn * y * y;
                        k_couple += f.couple_share * factors.k_pitch * dy;
                    }
                }
            }
            // Σ (p_q × F_q + p_m × F_m + e_p m) dy with p = p0 + y e_s, F_q = e_n nq − e_c fx.
            loads.force = e_n * (nq + nm) - e_c * fx;
            loads.moment = q0.cross(&(e_n * nq - e_c * fx))
                + e_s.cross(&(e_n * (nq_y + nm_y) - e_c * fx_y))
                + m0.cross(&e_n) * nm
                + e_p * m;
            // Power the actuators deliver: −ω_rel · M_A, M_A = M_O − A × F.
            let m_a = loads.moment - pose.pivot.cross(&loads.force);
            loads.power = -pose.omega_rel.dot(&m_a);
            if let Some(added) = added.as_deref_mut() {
                // This wing's A: Σ k J Jᵀ with J = J0 + y J1 (J0 = (e_n, p0 × e_n),
                // J1 = (0, e_s × e_n)), and Σ k_couple E Eᵀ, E = (0, e_p).
                let (r0, r1) = (m0.cross(&e_n), e_s.cross(&e_n));
                let j0 = Vector6::new(e_n.x, e_n.y, e_n.z, r0.x, r0.y, r0.z);
                let j1 = Vector6::new(0.0, 0.0, 0.0, r1.x, r1.y, r1.z);
                let e = Vector6::new(0.0, 0.0, 0.0, e_p.x, e_p.y, e_p.z);
                let mut a_wing = Matrix6::zeros();
                a_wing.ger(k0, &j0, &j0, 1.0);
                a_wing.ger(k1, &j0, &j1, 1.0);
                a_wing.ger(k1, &j1, &j0, 1.0);
                a_wing.ger(k2, &j1, &j1, 1.0);
                a_wing.ger(k_couple, &e, &e, 1.0);
                let o = &pose.omega_rel;
                let r = o.cross(&pose.pivot);
                let g = Vector6::new(r.x, r.y, r.z, -o.x, -o.y, -o.z);
                added.power -= a_wing * g;
                added.matrix += a_wing;
            }
            out[w] = loads;
        }
        out
    }

    /// Section forces of one strip per unit span from its flow `f`, its [`SpeedTerms`] and
    /// its effective angle α_e = κ·(lagged y), y = α¾ − α_L0 (the strip loop computes those
    /// ahead). Inlined into the strip loop (the plant's innermost loop); the factors that do
    /// not depend on the strip are in `k`.
    #[inline(always)]
    fn section(
        &self,
        k: &SectionFactors,
        f: &SectionFlow,
        speed: &SpeedTerms,
        alpha_e: f64,
        loading: f64,
    ) -> StripForce {
        let p = &self.params;
        let c = k.c;
        let SpeedTerms {
            v_hat,
            big_u,
            inv_u,
            sec,
            ..
        } = *speed;
        let a = sec.lift_slope;
        let a0 = sec.zero_lift_angle;
        // Effective geometric angle at ¾ chord: DeLaurier's α′ + θ̄.
        let g = alpha_e + a0;
        let apparent = k.k_apparent * f.w_mid_dot;
        // θ̇ c / U: the pitch rate's angle change across the chord.
        let pitch = f.theta_dot * c * inv_u;
        // (S10): the flow angle at the leading edge decides attachment.
        let le_angle = g - 0.75 * pitch;
        let s_att = attached_share(
            le_angle,
            sec.stall_min,
            sec.stall_max,
            p.stall_blend,
            k.inv_band,
        );
        // (S4)-(S8).
        let attached = || {
            let v14 = (f.u * f.u + (big_u * (g - 0.5 * pitch)).powi(2)).sqrt();
            let q_uv = k.half_rho_c * big_u * v14;
            let suction = k.eta_s * a * (g - 0.25 * pitch).powi(2) * q_uv;
            let camber = -a * a0 * g * q_uv;
            // Opposes the chordwise flow, also when it reverses (u < 0).
            let friction = sec.cd0 * k.half_rho_c * f.u * f.u.abs();
            let m_ac = sec.cm_ac * q_uv * c;
            let m_app = -(k.couple_rate * big_u * f.theta_dot + k.k_pitch * f.theta_ddot);
            StripForce {
                n_quarter: q_uv * a * alpha_e,
                n_mid: apparent,
                fx: suction + camber - friction,
                m: m_ac + m_app,
                apparent_share: 1.0,
                couple_share: 1.0,
            }
        };
        // (S11): the section's own separated forces (the rectangular model with a polar: the
        // polar at the effective angle, times the strip's loading share; else DeLaurier's
        // cross-flow drag) and half the apparent mass at mid-chord.
        let separated = || {
            let polar = if p.model == StripModel::Rectangular {
                polar_separated(&p.section, sec.re, g)
            } else {
                None
            };
            let (n_sep, fx) = match polar {
                Some((cn, ct)) => {
                    // λ_j = (ηλ_j)/η: the share, without the attached flow's η.
                    let q = k.half_rho_c * v_hat * v_hat * loading / self.lifting_surface;
                    (q * cn, q * ct)
                }
                None => (CROSS_FLOW_DRAG * k.half_rho_c * v_hat * f.w_mid, 0.0),
            };
            StripForce {
                n_quarter: 0.0,
                n_mid: n_sep + 0.5 * apparent,
                fx,
                m: 0.0,
                apparent_share: 0.5,
                couple_share: 0.0,
            }
        };
        // (S12). Outside the band one branch alone, exactly as the sharp switch computes it.
        if s_att == 1.0 {
            attached()
        } else if s_att == 0.0 {
            separated()
        } else {
            StripForce::blend(&attached(), &separated(), s_att)
        }
    }
}

/// The section polar's separated forces at the effective angle `g` (S11′), out of the strip
/// loop's line: only separated strips of the rectangular model reach it.
#[cold]
#[inline(never)]
fn polar_separated(section: &SectionModel, re: f64, g: f64) -> Option<(f64, f64)> {
    section.separated(re, g.clamp(-1.0, 1.0).asin())
}

/// Strips whose head ([`SpeedTerms`], lag) the strip loop computes ahead of the rest of
/// their sections.
const AHEAD: usize = 4;

/// The part of a strip's section computation that depends on its air speed alone
/// ([`StripTheory::speed_terms`]).
#[derive(Clone, Copy, Debug, Default)]
struct SpeedTerms {
    /// Air speed |(u, w½)| (m/s), and the same floored at 1e-9 m/s.
    v_hat: f64,
    big_u: f64,
    /// 1 / big_u (s/m).
    inv_u: f64,
    /// Section constants at the strip's Reynolds number, the lift slope times ηλ_j.
    sec: SectionConstants,
    /// Finite-span factor κ = πAR / (πAR + ηa) (1 in 2-D).
    kappa: f64,
}

/// A strip's head as the strip loop computes it ahead of the rest of its section: its flow,
/// [`SpeedTerms`], the lag's input y = α¾ − α_L0 and rate 2U/c, and the effective angle
/// α_e = κ·(lagged y).
#[derive(Clone, Copy, Debug, Default)]
struct StripHead {
    flow: SectionFlow,
    speed: SpeedTerms,
    lag_in: f64,
    rate: f64,
    alpha_e: f64,
}

impl StripTheory {
    /// A strip's [`SpeedTerms`] for its flow `f`.
    #[inline(always)]
    fn speed_terms(&self, k: &SectionFactors, f: &SectionFlow, loading: f64) -> SpeedTerms {
        let v_hat = (f.u * f.u + f.w_mid * f.w_mid).sqrt();
        let big_u = v_hat.max(1e-9);
        let mut sec = if self.params.viscous {
            self.lookup.at(k.re_per_speed * big_u)
        } else {
            self.inviscid
        };
        // (S3): Prandtl's induced angle for the wing's mean section slope ηa, κ = πAR/(πAR + ηa)
        // = (πAR/η)/(πAR/η + a), then the strip's slope ηλ_j·a.
        let kappa = self.pi_ar / (self.pi_ar + sec.lift_slope);
        sec.lift_slope *= loading;
        SpeedTerms {
            v_hat,
            big_u,
            inv_u: 1.0 / big_u,
            sec,
            kappa: if kappa.is_finite() { kappa } else { 1.0 },
        }
    }
}

/// What the strips of one evaluation share (chord c, air density ρ, viscosity μ): the
/// factors of [`StripTheory::section`]'s loads, computed once per call instead of per strip.
#[derive(Clone, Copy, Debug)]
struct SectionFactors {
    /// Chord (m).
    c: f64,
    /// ρc/μ: Reynolds number per unit air speed (s/m).
    re_per_speed: f64,
    /// 2/c: reduced-time rate per unit air speed (1/m).
    rate_per_speed: f64,
    /// ½ρc (kg/m²).
    half_rho_c: f64,
    /// ρπc²/4: apparent mass per unit span (kg/m).
    k_apparent: f64,
    /// ρπc³/16: the apparent-mass couple per unit span and unit U·θ̇ (kg·m).
    couple_rate: f64,
    /// ρπc⁴/128: the apparent-mass couple per unit span and unit θ̈ (kg·m²).
    k_pitch: f64,
    /// Leading-edge suction efficiency ηs (1 inviscid).
    eta_s: f64,
    /// 1/(2w), w the stall band's half-width (∞ for the sharp switch, unused then).
    inv_band: f64,
}

impl SectionFactors {
    fn new(p: &StripParams, c: f64) -> Self {
        let rho = p.density;
        Self {
            c,
            re_per_speed: rho * c / p.viscosity,
            rate_per_speed: 2.0 / c,
            half_rho_c: 0.5 * rho * c,
            k_apparent: rho * PI * c * c / 4.0,
            couple_rate: rho * PI * c.powi(3) / 16.0,
            k_pitch: rho * PI * c.powi(4) / 128.0,
            eta_s: if p.viscous { p.suction_efficiency } else { 1.0 },
            inv_band: 1.0 / (2.0 * p.stall_blend),
        }
    }
}

/// The flow one strip sees (`docs/strip-theory.md`, "Strips and their flow"): m/s, rad/s,
/// m/s², rad/s².
#[derive(Clone, Copy, Debug, Default)]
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

/// Pitch rate θ̇ = (Ω + ω_rel)·e_p of the wing's sections (leading edge up) and its rate:
/// the body-frame derivative of the product, e_p turning with ω_rel (rad/s, rad/s²).
fn pitch_rate(
    pose: &WingPose<f64>,
    body: &BodyMotion,
    acc: &BodyAcceleration,
    e_p: &Vector3<f64>,
) -> (f64, f64) {
    let omega = body.rates + pose.omega_rel;
    let rate = (acc.angular + pose.alpha_rel).dot(e_p) + omega.dot(&pose.omega_rel.cross(e_p));
    (omega.dot(e_p), rate)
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

/// The part of [`upwash_rate`] proportional to a displacement `e` of the point along the wing
/// (body axes), its velocity changing by `v1`: the slope of the upwash rate along the span.
fn upwash_rate_slope(
    pose: &WingPose<f64>,
    body: &BodyMotion,
    acc: &BodyAcceleration,
    e: &Vector3<f64>,
    v1: &Vector3<f64>,
    e_n: &Vector3<f64>,
) -> f64 {
    let p_dot = pose.omega_rel.cross(e);
    let v_dot = acc.angular.cross(e)
        + body.rates.cross(&p_dot)
        + pose.alpha_rel.cross(e)
        + pose.omega_rel.cross(&p_dot);
    v_dot.dot(e_n) + v1.dot(&pose.omega_rel.cross(e_n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::polar::SectionModel;

    /// The plant's wing (Clark Y polar) at its trim feathering amplitude.
    fn plant_wing_at_trim() -> (WingKinematics<f64>, StripTheory) {
        let kin = crate::dynamics::VehicleParams::default()
            .kinematics(crate::trim_point::DEFAULT_TRIM.feather_amplitude);
        let section = SectionModel::clark_y().unwrap();
        let theory = StripTheory::new(StripParams::new(&kin.wing(), section)).unwrap();
        (kin, theory)
    }

    /// Still wings (no flapping, no feathering) in a uniform stream: every strip's chordwise
    /// and normal air speed make up the stream speed V, so the fastest lag rate is
    /// (2V/c)·b_max of the theory's lag, to round-off; flapping only adds speed.
    #[test]
    fn fastest_lag_rate_of_still_wings_is_the_streams() {
        let mut kin = WingKinematics::paper();
        kin.flap_amplitude = 0.0;
        kin.feather_amplitude = 0.0;
        let theory =
            StripTheory::new(StripParams::new(&kin.wing(), SectionModel::flat_plate())).unwrap();
        let v = 10.0;
        let body = BodyMotion::wind_tunnel(v, 0.05);
        let lag = theory.lag;
        let b_max = lag.b[..lag.n].iter().fold(0.0_f64, |m, &b| m.max(b));
        let still = theory.fastest_lag_rate(0.03, &kin, &body);
        assert!(
            (still / (2.0 * v / kin.chord * b_max) - 1.0).abs() < 1e-12,
            "{still}"
        );
        let flapping = WingKinematics {
            flap_amplitude: 0.5,
            ..kin
        };
        // t = 0: mid-stroke, the fastest flapping.
        assert!(theory.fastest_lag_rate(0.0, &flapping, &body) > 1.01 * still);
    }

    #[test]
    fn stall_band_makes_the_loads_continuous_through_stall() {
        // A still 2-D flat plate (stall at a leading-edge angle of ±10°) in a steady stream,
        // lag states in equilibrium, swept through stall in steps of 0.001°. Sharp switch: the
        // normal force jumps by the difference of the attached and separated branches. Band
        // ±w: s·N_att + (1 − s)·N_sep changes per step by at most (max |N′| + |N_att − N_sep|
        // · max s′)·Δα, smootherstep's largest slope being 15/8 over its width 2w (10 %
        // margin for the branches' curvature over a step). Outside the band the loads are the
        // sharp switch's, bit for bit.
        let kin = WingKinematics {
            flap_amplitude: 0.0,
            feather_amplitude: 0.0,
            ..WingKinematics::paper()
        };
        let normal = |w: f64, deg: f64| {
            let mut p = StripParams::new(&kin.wing(), SectionModel::flat_plate());
            p.aspect_ratio = None;
            p.count = 1;
            p.stall_blend = w;
            let theory = StripTheory::new(p).unwrap();
            let kin = WingKinematics {
                feather_mean: deg.to_radians(),
                ..kin
            };
            let body = BodyMotion::wind_tunnel(8.0, 0.0);
            let x = theory.initial_states(0.0, &kin, &body);
            let mut d = vec![0.0; x.len()];
            let [r, _] = theory.evaluate(0.0, &kin, &body, &x, &mut d);
            r.force.z
        };
        let step = 0.001;
        let angles: Vec<f64> = (0..=6000).map(|i| 7.0 + step * i as f64).collect();
        let jump = |w: f64| {
            let n: Vec<f64> = angles.iter().map(|&a| normal(w, a)).collect();
            let d = n
                .windows(2)
                .map(|p| (p[1] - p[0]).abs())
                .fold(0.0, f64::max);
            (n, d)
        };
        let (sharp, sharp_jump) = jump(0.0);
        let w = DEFAULT_STALL_BLEND;
        let (band, band_jump) = jump(w);
        // Branch difference at the stall angle and the branches' own largest change per step,
        // from the sharp run away from the switch.
        let i_stall = (1..sharp.len())
            .max_by(|&i, &j| {
                let di = (sharp[i] - sharp[i - 1]).abs();
                di.total_cmp(&(sharp[j] - sharp[j - 1]).abs())
            })
            .unwrap();
        let gap = (sharp[i_stall] - sharp[i_stall - 1]).abs();
        let smooth = sharp
            .windows(2)
            .enumerate()
            .filter(|(i, _)| *i + 1 != i_stall)
            .map(|(_, p)| (p[1] - p[0]).abs())
            .fold(0.0, f64::max);
        let bound = 1.1 * (smooth + gap * 15.0 / 8.0 * step.to_radians() / (2.0 * w));
        println!(
            "stall at {:.3}°: sharp jump {sharp_jump:.3e} N (gap {gap:.3e}), band ±{:.1}°: \
             largest step {band_jump:.3e} N, bound {bound:.3e}",
            angles[i_stall],
            w.to_degrees()
        );
        assert!(gap > 0.1 * sharp.iter().fold(0.0, |m: f64, x| m.max(x.abs())));
        assert!(
            band_jump < bound && band_jump < 0.01 * gap,
            "{band_jump} vs {bound}"
        );
        // Outside the band (more than w plus a margin for sin α ≠ α from the switch):
        let far = w.to_degrees() + 0.1;
        for (k, a) in angles.iter().enumerate() {
            if (a - angles[i_stall]).abs() > far {
                assert_eq!(sharp[k].to_bits(), band[k].to_bits(), "at {a}°");
            }
        }
    }

    #[test]
    fn mirrored_evaluation_is_bit_identical() {
        // Symmetric flight at the trim's feathering: the mirrored left wing against its full
        // evaluation, bit for bit (loads, lag derivatives, added mass and power gradient), over
        // a cycle with attached and separated strips; and an asymmetric state is not mirrored.
        let (kin, theory) = plant_wing_at_trim();
        let body = BodyMotion {
            velocity: Vector3::new(9.7, 0.0, 0.83),
            rates: Vector3::new(0.0, -0.31, 0.0),
        };
        let n = theory.n_states();
        let zero = BodyAcceleration::default();
        let full = |t: f64, body: &BodyMotion, x: &[f64], d: &mut [f64]| {
            let mut a = AddedMass::zero();
            let at = Condition {
                kin: &kin,
                poses: &kin.poses(t),
                body,
                acc: &zero,
            };
            let l = theory.visit(at, x, d, Some(&mut a), false, |_, _, _| {});
            (l, a)
        };
        let (mut d, mut d_full) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..20 {
            let t = 0.005 * i as f64;
            // Lag states in equilibrium at a neighbouring time: symmetric, not trivial.
            let x = theory.initial_states(t + 0.01, &kin, &body);
            let (l, a) = theory.evaluate_with_added_mass(t, &kin, &body, &x, &mut d);
            let (l_full, a_full) = full(t, &body, &x, &mut d_full);
            assert_eq!(l, l_full, "loads at t = {t}");
            assert_eq!(a, a_full, "added mass at t = {t}");
            assert_eq!(d, d_full, "lag derivatives at t = {t}");
        }
        // Asymmetric (sideslip): the full path runs and the wings differ.
        let skew = BodyMotion {
            velocity: Vector3::new(9.7, 0.2, 0.83),
            ..body
        };
        let x = theory.initial_states(0.0, &kin, &skew);
        let (l, _) = theory.evaluate_with_added_mass(0.03, &kin, &skew, &x, &mut d);
        let (l_full, _) = full(0.03, &skew, &x, &mut d_full);
        assert_eq!(l, l_full);
        assert_ne!(l[0].force.y, -l[1].force.y);
    }

    #[test]
    fn one_pass_added_mass_equals_unit_acceleration_differences() {
        // Second method: the loads' changes at the six unit accelerations (the definition).
        // Both are exact for affine loads, so they differ by the round-off of the differences:
        // loads of O(1 N) lose ~1e-16 N each against entries of A of O(1e-3 kg), hence the
        // 1e-12 relative to the norm of A (and of the power gradient).
        // The plant's wing at its trim feathering.
        let (kin, theory) = plant_wing_at_trim();
        let cases = [
            (BodyMotion::wind_tunnel(10.0, 0.05), 0.0),
            // Mostly separated (45°): separated strips halve their k_n and lose the couple.
            (BodyMotion::wind_tunnel(6.0, 0.8), 0.0),
            (BodyMotion::wind_tunnel(10.0, 0.05), 0.013),
            (BodyMotion::wind_tunnel(8.0, 0.25), 0.031),
            (
                BodyMotion {
                    velocity: Vector3::new(9.0, 1.3, 1.8),
                    rates: Vector3::new(2.1, -0.7, 0.9),
                },
                0.047,
            ),
        ];
        let mut d = vec![0.0; theory.n_states()];
        let mut matrices = Vec::new();
        for (body, t) in cases {
            // Lag states in equilibrium with the flow (so that 45° is separated).
            let states = theory.initial_states(t, &kin, &body);
            let (loads, one) = theory.evaluate_with_added_mass(t, &kin, &body, &states, &mut d);
            let mut d0 = vec![0.0; theory.n_states()];
            let plain = theory.evaluate(t, &kin, &body, &states, &mut d0);
            assert_eq!(loads, plain, "loads at zero acceleration");
            assert_eq!(d, d0, "lag derivatives");
            let sum = loads[0] + loads[1];
            let reference = theory.added_mass_by_unit_accelerations(t, &kin, &body, &states, &sum);
            let err = (one.matrix - reference.matrix).norm() / reference.matrix.norm();
            let perr = (one.power - reference.power).norm() / reference.power.norm();
            println!(
                "t = {t}: |A| = {:.4e}, rel. err A {err:.2e}, power {perr:.2e}",
                reference.matrix.norm()
            );
            assert!(err < 1e-12 && perr < 1e-12, "{err} {perr}");
            let asym = (one.matrix - one.matrix.transpose()).norm() / one.matrix.norm();
            assert!(asym < 1e-15, "A symmetric to round-off: {asym}");
            matrices.push(one.matrix);
        }
        // Same wing geometry at t = 0 (cases 0 and 1): only the stall state differs.
        let change = (matrices[1] - matrices[0]).norm() / matrices[0].norm();
        println!("separated strips change A by {change:.3}");
        assert!(change > 0.2, "separated strips change A by {change}");
    }

    #[test]
    fn upwash_and_pitch_rates_match_finite_differences_of_the_kinematics() {
        // Flapping, feathering, body rates and an accelerating body: the analytic d/dt of
        // −v·e_n at a wing point against a central difference of the same expression.
        let kin = WingKinematics {
            feather_amplitude: 15f64.to_radians(),
            ..WingKinematics::paper()
        };
        let acc = BodyAcceleration {
            linear: Vector3::new(0.3, -0.2, 1.1),
            angular: Vector3::new(0.5, -0.7, 0.2),
        };
        let body_at = |t: f64| BodyMotion {
            velocity: Vector3::new(9.0, 0.4, 1.0) + acc.linear * t,
            rates: Vector3::new(0.3, -0.2, 0.1) + acc.angular * t,
        };
        let upwash = |t: f64, side: usize| {
            let pose = kin.poses(t)[side];
            let b = body_at(t);
            let p = pose.position(&kin.wing_point(pose.side, 0.04, 0.13, 0.0));
            let v = pose.inertial_velocity(&p, &b.velocity, &b.rates);
            (-v.dot(&pose.upper_normal()), pose, b, p, v)
        };
        let (t, h) = (0.0371, 1e-6);
        for side in 0..2 {
            let fd = (upwash(t + h, side).0 - upwash(t - h, side).0) / (2.0 * h);
            let (_, pose, b, p, v) = upwash(t, side);
            let an = -upwash_rate(&pose, &b, &acc, &p, &v, &pose.upper_normal());
            assert!((fd - an).abs() < 1e-6 * an.abs().max(1.0), "{fd} vs {an}");
            // Its span slope: the difference of the rates at two points 1 m apart along e_s
            // (exact for the affine rate up to round-off of values O(100)).
            let (e_s, e_n) = (pose.spanwise(), pose.upper_normal());
            let v1 = (b.rates + pose.omega_rel).cross(&e_s);
            let p1 = p + e_s;
            let v_p1 = pose.inertial_velocity(&p1, &b.velocity, &b.rates);
            assert!((v_p1 - v - v1).norm() < 1e-13 * v.norm());
            let diff = upwash_rate(&pose, &b, &acc, &p1, &v_p1, &e_n)
                - upwash_rate(&pose, &b, &acc, &p, &v, &e_n);
            let slope = upwash_rate_slope(&pose, &b, &acc, &e_s, &v1, &e_n);
            assert!(
                (diff - slope).abs() < 1e-12 * slope.abs().max(1.0),
                "{diff} vs {slope}"
            );
            let rate = |t: f64| {
                let (_, pose, b, _, _) = upwash(t, side);
                let e_p = pose.upper_normal().cross(&pose.chordwise());
                pitch_rate(&pose, &b, &acc, &e_p)
            };
            let fd = (rate(t + h).0 - rate(t - h).0) / (2.0 * h);
            let an = rate(t).1;
            assert!((fd - an).abs() < 1e-6 * an.abs().max(1.0), "{fd} vs {an}");
        }
    }
}
