//! The free-flying plant: rigid-body dynamics ([`crate::dynamics`]) driven by the wing
//! aerodynamics ([`crate::aero::strip`] or [`crate::aero::panel`]), the tails and the body
//! drag, integrated on a fixed internal grid. This is the physics the `Animalopter` FMU wraps; it knows nothing of FFI.
//!
//! # Time grid
//! The internal step is `h0 = T / N`, `N = ceil(1 / step_fraction)` with `T` the flapping period,
//! so the steps divide the period and every cycle boundary is a grid point. [`FlightSim::advance`]
//! steps from grid point to grid point with classic RK4; a communication point that falls
//! between grid points is reached by a shortened step and the next call first completes the
//! interrupted grid interval. Time is kept as (grid index, offset past it), so it never drifts.
//! A communication point within 1e-9·h0 of a grid point snaps onto it: communication steps that
//! are multiples of h0 (1 ms, 10 ms with the default h0 = T/100 = 1 ms at 10 Hz) then see the
//! *same* internal steps and give bit-identical states; other step sizes agree to the
//! integrator's tolerance.
//!
//! # Apparent mass (algebraic loop)
//! The strip theory's apparent-mass loads depend on the body's accelerations, which the loads
//! determine. The loads are exactly affine in the six accelerations (they enter only the
//! mid-chord upwash rate and the section pitch acceleration; whether a strip is stalled does not
//! depend on them), so at every evaluation the 6×6 added-mass matrix `A` is obtained by
//! summing each strip's rank-one apparent-mass term in the same pass over the strips that gives the
//! loads ([`StripTheory::evaluate_with_added_mass`]; equal to the loads' changes at the six unit
//! accelerations to ~1e-12, the construction [`FlightSim::set_unit_acceleration_added_mass`]
//! selects as the baseline of `examples/bench_plant.rs`), and `(M + A)(v̇, ω̇) = (F', M')` is
//! solved exactly ([`crate::dynamics::eom::accelerations_with_added_mass`]). Lagging the
//! accelerations instead would be cheaper but is unstable in roll: the air's apparent roll
//! inertia of the two wings (2 ∫ρπc²/4 y² dy ≈ 3.3e-5 kg·m²) exceeds the vehicle's own
//! (≈ 2.7e-5 kg·m²), a loop gain above one. So no accelerations are carried in the state: the
//! state is the body, the lag states, the clock and the cycle-mean accumulators.
//!
//! # Tail downwash and cycle means
//! The tail sees the downwash of the wings' mean lift: `CL_mean` of the last complete cycle.
//! `CL_mean`, `CD_mean` (and `Cm_mean`) are trapezoidal integrals of the instantaneous wing
//! coefficients at the internal grid points over a cycle, divided by T (grid points only, so
//! the means, and through the downwash the motion, do not depend on where the communication
//! points fall). At construction the lag states are relaxed over `warm_cycles` cycles from the
//! initial state (see `warm_up`), so that the cycle means exist from t = 0 and the start
//! carries no circulation transient.
//!
//! # Panel method (`aeroModel = panel`)
//! The vortex-lattice solver ([`crate::aero::panel`]) works in body axes; it convects its wake
//! vertices with −(v_O + ω × x) plus the induced velocity, which is the motion of air-fixed
//! points seen from the moving body axes: the wake stays where the air put it. It steps with
//! Δt_p = T/stepsPerCycle at every `panel_substeps`-th grid point (the RK4 grid subdivides the
//! panel step), with the body's motion there; its loads are held over the panel step while RK4
//! integrates the body (explicit, loosely coupled; first order in Δt_p). The panel loads
//! contain the apparent mass of the acceleration the previous step saw (dΓ/dt): one step late,
//! the unstable loop of the previous section. The strip theory therefore serves as a predictor
//! (added-mass partitioning): `L_k + A·â_k − A·a` with A the strip's added-mass matrix and â_k
//! the acceleration the step saw, solved as above, plus `L_qs(m(t)) − L_qs(m_k)`, the
//! quasi-steady change of the loads with the motion since the panel step (the roll damping is
//! as fast as a coarse panel step). The predictor is the *inviscid* strip theory: no stall
//! switching, so the right-hand side stays smooth. `docs/flight.md`, "Panel method", has the
//! analysis and the tests that check it.
//!
//! # Outputs
//! `Fx … Mz` are the total aerodynamic load about O in body axes: both wings (including their
//! apparent mass at the current accelerations), both tails and the body drag; no gravity, no
//! inertial loads. `CL`, `CD`, `Cm` are the wings' alone (`docs/interface.md`). `power` is the
//! wings' aerodynamic power plus the actuators' power against the wings' inertia and weight.

use crate::aero::panel::{Camber, PanelConfig, PanelSolver, StepLoads};
use crate::aero::polar::SectionModel;
use crate::aero::strip::{AddedMass, StripParams, StripTheory};
use crate::aero::{BodyMotion, Coefficients, Loads};
use crate::dynamics::eom::{
    accelerations_with_added_mass_of, gravity_body, mass_matrix_of, wing_inertial_power, Wrench,
};
use crate::dynamics::state::{dcm, quaternion_rate};
use crate::dynamics::{PartMotion, RigidBodyState, StateVector, SystemMass, VehicleParams};
use crate::kinematics::{WingKinematics, WingPose};
use nalgebra::{Matrix6, Vector3};
use serde::{Deserialize, Serialize};

/// Which wing aerodynamics drives the plant (`aeroModel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AeroModel {
    /// Modified unsteady strip theory ([`crate::aero::strip`]).
    Strip,
    /// Unsteady vortex-lattice method ([`crate::aero::panel`]); coupling: module docs.
    Panel,
}

/// Panel-method settings that are plant parameters (`panel.*`; density from the vehicle,
/// vortex cores as PteraSoftware: 3 % of the chord).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PanelSettings {
    /// Chordwise panels per wing (`panel.chordwise`).
    pub chordwise: usize,
    /// Spanwise panels per wing (`panel.spanwise`).
    pub spanwise: usize,
    /// Panel time steps per flapping cycle (`panel.stepsPerCycle`).
    pub steps_per_cycle: usize,
    /// Wake kept behind the trailing edge, in cycles; 0 keeps all (`panel.wakeCycles`).
    pub wake_cycles: usize,
    /// Force-free wake (true) or wake convected with the free stream (`panel.freeWake`).
    pub free_wake: bool,
    /// Mean line of the lattice (from `wing.section`: Clark Y or flat plate).
    pub camber: Camber,
    /// Cycles the wake is grown before t = 0 with the body held at its initial motion
    /// (0: impulsive start at t = 0).
    pub warm_cycles: usize,
    /// Move the (strip-theory estimate of the) wings' apparent mass to the left-hand side of
    /// the rigid-body equations (module docs: coupling). Off only to show why it is needed.
    pub apparent_mass_correction: bool,
}

impl Default for PanelSettings {
    /// The lattice, time step, wake and mean line of [`PanelConfig::reference`] (PteraSoftware's
    /// reference case); the wake grown for one cycle before t = 0.
    fn default() -> Self {
        let reference = PanelConfig::reference();
        Self {
            chordwise: reference.chordwise,
            spanwise: reference.spanwise,
            steps_per_cycle: reference.steps_per_cycle,
            wake_cycles: reference.wake_cycles,
            free_wake: reference.free_wake,
            camber: reference.camber,
            warm_cycles: 1,
            apparent_mass_correction: true,
        }
    }
}

impl PanelSettings {
    /// The solver configuration for `vehicle`: PteraSoftware's cores (initial wake core and
    /// bound core 3 % of the chord, ν = 1.5e-5, Squire 1e-4, [`PanelConfig::reference`]), the
    /// vehicle's air density, mirror symmetry while the flight is symmetric.
    pub fn panel_config(&self, vehicle: &VehicleParams) -> PanelConfig {
        let mut c = PanelConfig::reference();
        c.chordwise = self.chordwise;
        c.spanwise = self.spanwise;
        c.steps_per_cycle = self.steps_per_cycle;
        c.wake_cycles = self.wake_cycles;
        c.free_wake = self.free_wake;
        c.camber = self.camber;
        c.rho = vehicle.air_density;
        c.core.initial_radius = 0.03 * vehicle.wing.chord;
        c.bound_core = 0.03 * vehicle.wing.chord;
        c
    }
}

/// Strip-theory settings that are plant parameters (the rest of [`StripParams`] follows from
/// the vehicle: density, section, aspect ratio).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StripSettings {
    /// Strips per wing (`strip.count`).
    pub count: usize,
    /// false: inviscid (`aero.viscous`).
    pub viscous: bool,
    /// Half-width of the stall band (rad, `strip.stallBlend`; [`StripParams::stall_blend`]).
    pub stall_blend: f64,
}

impl Default for StripSettings {
    fn default() -> Self {
        Self {
            count: crate::aero::strip::DEFAULT_STRIP_COUNT,
            viscous: true,
            stall_blend: crate::aero::strip::DEFAULT_STALL_BLEND,
        }
    }
}

/// Initial condition of the body (`V0`, `alpha0`, `theta0`, `altitude0`); in the wind tunnel
/// `V0` is the stream speed and `alpha0` the body's incidence.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InitialCondition {
    /// Airspeed (m/s).
    pub speed: f64,
    /// Angle of attack (rad).
    pub alpha: f64,
    /// Pitch angle (rad).
    pub theta: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// Pitch rate Q (rad/s) (`q0`; the periodic trim's is the pitch ripple's value at t = 0).
    #[serde(default)]
    pub pitch_rate: f64,
}

/// Everything that defines a plant run (all parameters of the FMU). SI units, rad.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlightConfig {
    /// Vehicle (wing geometry and kinematics, masses, tails, air).
    pub vehicle: VehicleParams,
    /// Strip-theory settings.
    pub strip: StripSettings,
    /// Panel-method settings.
    #[serde(default)]
    pub panel: PanelSettings,
    /// Wing aerodynamics.
    pub aero_model: AeroModel,
    /// true: body held fixed in the stream, only the lag states integrate.
    pub wind_tunnel: bool,
    /// Initial body state.
    pub initial: InitialCondition,
    /// Initial controls (γ0, δ_H) (rad).
    pub controls: [f64; 2],
    /// Upper bound of the internal RK4 step as a fraction of the flapping period. Default
    /// 1/100 (1 ms at 10 Hz): with the strip theory's stall band the right-hand side is smooth
    /// and RK4 fourth order; `examples/step_fraction.rs` measures T/50 … T/400 against T/800
    /// (`docs/flight.md`, "Internal step").
    pub step_fraction: f64,
    /// What a `step_fraction` whose step is above the RK4 stability limit of the strip
    /// theory's lag states at the initial motion gets: true, the internal step is shortened
    /// to the limit (the smallest number of steps per cycle that is stable,
    /// [`FlightSim::step_note`] says so); false, the configuration is refused with the limit.
    /// The plant FMU shortens (`docs/flight.md`, "Internal step"); the library default
    /// refuses, so a run asked for at a given grid gets that grid or an error.
    #[serde(default)]
    pub limit_step_to_stability: bool,
    /// Cycles over which the lag states and the downwash mean are relaxed before t = 0
    /// (`warm_up`). At a periodic trim point the relaxation converges to the orbit's lag
    /// states; the slowest lag term decays over several cycles, so too few cycles start the
    /// plant off its orbit (a kick in Q at t = 0).
    pub warm_cycles: usize,
    /// Airspeed below which free flight is declared divergent (m/s).
    pub min_speed: f64,
}

impl FlightConfig {
    /// The body state at t = 0: level symmetric flight at the initial condition (in the wind
    /// tunnel pitched by α, and not rotating). The warm-up puts the body back here.
    pub fn initial_body(&self) -> RigidBodyState<f64> {
        let ic = &self.initial;
        if self.wind_tunnel {
            RigidBodyState::symmetric_flight(ic.altitude, ic.speed, ic.alpha, ic.alpha)
        } else {
            let mut b = RigidBodyState::symmetric_flight(ic.altitude, ic.speed, ic.alpha, ic.theta);
            b.rates[1] = ic.pitch_rate;
            b
        }
    }

    /// Default vehicle at the committed trim start values ([`crate::trim_point::DEFAULT_TRIM`]).
    pub fn trimmed_default() -> Self {
        let t = crate::trim_point::DEFAULT_TRIM;
        Self {
            vehicle: VehicleParams::default(),
            strip: StripSettings::default(),
            panel: PanelSettings::default(),
            aero_model: AeroModel::Strip,
            wind_tunnel: false,
            initial: InitialCondition {
                speed: t.initial_speed,
                alpha: t.alpha,
                theta: t.theta,
                altitude: 10.0,
                pitch_rate: t.pitch_rate,
            },
            controls: [t.feather_amplitude, t.tail_deflection],
            step_fraction: 1.0 / 100.0,
            limit_step_to_stability: false,
            warm_cycles: 20,
            min_speed: 1.0,
        }
    }
}

/// Running integrals for the cycle means.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleMeans {
    /// ∫CL dt, ∫CD dt, ∫Cm dt since the start of the current cycle (s).
    pub integral: [f64; 3],
    /// Wing CL, CD, Cm at the last grid point (the left end of the next trapezoid).
    pub grid: [f64; 3],
    /// Means over the last complete cycle: CL, CD, Cm.
    pub last: [f64; 3],
}

/// The panel method's part of the state (`aeroModel = panel`): the solver (lattice, wake,
/// circulations, clock) and the loads it holds over the current panel step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PanelState {
    /// The vortex-lattice solver; its wake vertices are in body axes (module docs).
    pub solver: PanelSolver,
    /// Panel steps taken since t = 0 (step k is at t = k·Δt_p).
    pub steps: u64,
    /// Loads of the last panel step, held over the panel step.
    pub loads: StepLoads,
    /// Body (v, ω) at the last panel step (m/s, rad/s, body axes).
    pub motion: [f64; 6],
    /// Body acceleration the last panel step saw through its dΓ/dt term: the backward
    /// difference of (v, ω) over Δt_p (m/s², rad/s²).
    pub seen_acceleration: [f64; 6],
}

/// The complete dynamic state: restoring it (clone or serde) continues bit-identically.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlightState {
    /// Body state.
    pub body: RigidBodyState<f64>,
    /// Strip-theory lag states ([`StripTheory::n_states`] layout; empty with the panel method).
    pub lag: Vec<f64>,
    /// Panel-method state (`aeroModel = panel` only).
    #[serde(default)]
    pub panel: Option<PanelState>,
    /// Index of the last internal grid point passed; t = step·h0 + offset.
    pub step: u64,
    /// Time past that grid point (s), in [0, h0).
    pub offset: f64,
    /// Controls (γ0, δ_H) (rad).
    pub controls: [f64; 2],
    /// Cycle-mean accumulators.
    pub means: CycleMeans,
}

/// Why free flight stopped; the state stays at the last good value.
#[derive(Clone, Debug, PartialEq)]
pub enum FlightError {
    /// A state component became NaN or infinite.
    NonFinite {
        /// Time of the failed step (s).
        time: f64,
    },
    /// Airspeed fell below the minimum.
    Stall {
        /// Time (s).
        time: f64,
        /// Airspeed (m/s).
        speed: f64,
    },
    /// The vehicle hit the ground.
    GroundImpact {
        /// Time (s).
        time: f64,
    },
    /// `advance` called with a non-positive or non-finite step.
    BadStep(f64),
    /// The state is finite but an output at it is not (the state is left there).
    NonFiniteOutput {
        /// Time (s).
        time: f64,
    },
}

impl std::fmt::Display for FlightError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NonFinite { time } => write!(f, "non-finite state at t = {time} s"),
            Self::NonFiniteOutput { time } => {
                write!(f, "non-finite output at t = {time} s (the state is finite)")
            }
            Self::Stall { time, speed } => write!(
                f,
                "airspeed {speed:.3} m/s below the minimum at t = {time} s: the vehicle departed"
            ),
            Self::GroundImpact { time } => {
                write!(f, "ground impact (altitude < 0) at t = {time} s")
            }
            Self::BadStep(h) => {
                write!(f, "communication step must be positive and finite, got {h}")
            }
        }
    }
}

impl std::error::Error for FlightError {}

/// The plant outputs of `docs/interface.md` (SI, rad).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs, non_snake_case)]
pub struct Outputs {
    pub time: f64,
    pub V: f64,
    pub alpha: f64,
    pub beta: f64,
    pub u: f64,
    pub v: f64,
    pub w: f64,
    pub p: f64,
    pub q: f64,
    pub r: f64,
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
    pub x: f64,
    pub y: f64,
    pub altitude: f64,
    pub flapAngle: f64,
    pub featherAngle: f64,
    pub CL: f64,
    pub CD: f64,
    pub Cm: f64,
    pub CL_mean: f64,
    pub CD_mean: f64,
    pub Fx: f64,
    pub Fy: f64,
    pub Fz: f64,
    pub Mx: f64,
    pub My: f64,
    pub Mz: f64,
    pub power: f64,
}

impl Outputs {
    /// The outputs that are functions of the body state alone (airspeed, angles, rates,
    /// position) at time `t`; the loads, coefficients and wing angles zero.
    pub fn of_body(t: f64, body: &RigidBodyState<f64>) -> Outputs {
        let (speed, alpha, beta) = body.air_data();
        let eu = body.euler();
        Outputs {
            time: t,
            V: speed,
            alpha,
            beta,
            u: body.velocity[0],
            v: body.velocity[1],
            w: body.velocity[2],
            p: body.rates[0],
            q: body.rates[1],
            r: body.rates[2],
            phi: eu.phi,
            theta: eu.theta,
            psi: eu.psi,
            x: body.position[0],
            y: body.position[1],
            altitude: body.altitude(),
            ..Outputs::default()
        }
    }

    /// All values, in declaration order.
    pub fn values(&self) -> [f64; 30] {
        let o = self;
        [
            o.time,
            o.V,
            o.alpha,
            o.beta,
            o.u,
            o.v,
            o.w,
            o.p,
            o.q,
            o.r,
            o.phi,
            o.theta,
            o.psi,
            o.x,
            o.y,
            o.altitude,
            o.flapAngle,
            o.featherAngle,
            o.CL,
            o.CD,
            o.Cm,
            o.CL_mean,
            o.CD_mean,
            o.Fx,
            o.Fy,
            o.Fz,
            o.Mx,
            o.My,
            o.Mz,
            o.power,
        ]
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        self.values().iter().all(|x| x.is_finite())
    }
}

/// One evaluation of the right-hand side and what the outputs need from it (the lag-state
/// derivatives go to a buffer the caller passes: no allocation per evaluation).
#[derive(Clone, Copy, Debug)]
struct Evaluation {
    /// Body-state derivative (zero in the wind tunnel).
    pub body: RigidBodyState<f64>,
    /// Both wings' loads at the actual accelerations.
    pub wings: Loads,
    /// Tails and body drag.
    pub airframe: Wrench<f64>,
    /// Accelerations (v̇, ω̇).
    pub acceleration: [f64; 6],
    /// Actuator power against the wings' inertia and weight (W).
    pub inertial_power: f64,
}

/// The last right-hand side evaluated at the start of an internal step, for the outputs or for
/// the cycle means, with everything it was computed from (time, body, lag states, controls,
/// wind tunnel or free, the tail's downwash mean, the panel step count; the configuration is
/// fixed). At a grid point the same evaluation is wanted up to three times — the cycle-mean
/// sample closing a grid step, the outputs a master reads, the first RK4 stage of the next
/// step — and a hit returns the identical computation's result: arguments are compared by
/// their bit patterns (so 0.0 and −0.0 differ, and NaN never hits), results stay
/// bit-identical.
#[derive(Clone, Debug, Default)]
struct EvaluationCache {
    /// t, the downwash mean CL, the two controls, then the body state vector.
    scalars: [u64; 17],
    /// Wind tunnel; panel step count (u64::MAX with the strip theory).
    flags: (bool, u64),
    lag: Vec<u64>,
    evaluation: Option<Evaluation>,
    /// The evaluation's lag-state derivatives.
    dlag: Vec<f64>,
    /// The outputs derived from `evaluation` and the state it was keyed by, with the bit
    /// pattern of the one input of theirs outside the key (the last cycle's mean CD): a master
    /// reads them more than once per communication point.
    outputs: Option<(u64, Outputs)>,
}

impl EvaluationCache {
    /// Whether the stored evaluation was computed from these arguments, by bit patterns.
    fn holds(&self, scalars: &[u64; 17], flags: (bool, u64), lag: &[f64]) -> bool {
        self.evaluation.is_some()
            && self.scalars == *scalars
            && self.flags == flags
            && self.lag.len() == lag.len()
            // No early exit: a hit compares everything anyway, and this vectorizes.
            && self
                .lag
                .iter()
                .zip(lag)
                .fold(true, |same, (a, b)| same & (*a == b.to_bits()))
    }

    /// Records the key of the evaluation about to be written into `evaluation`, `dlag`.
    fn key(&mut self, scalars: [u64; 17], flags: (bool, u64), lag: &[f64]) {
        self.scalars = scalars;
        self.flags = flags;
        self.lag.clear();
        self.lag.extend(lag.iter().map(|x| x.to_bits()));
        self.dlag.resize(lag.len(), 0.0);
        self.outputs = None;
    }
}

/// What depends on the time and the feathering amplitude γ0 only — the wings' poses (their
/// sines and cosines) and the mass properties of the moving wings (paper, Eq. 1: `J_S`, `J_B`
/// and their wing parts) — computed once per time point and shared by every evaluation there:
/// RK4's second and third stages share t + h/2, its fourth stage and the grid point's
/// cycle-mean sample share t + h. Keyed by the bit patterns of (t, γ0) (the configuration is
/// fixed), so results are bit-identical to computing them afresh.
#[derive(Clone, Debug)]
struct TimePoint {
    key: [u64; 2],
    kin: WingKinematics<f64>,
    poses: [WingPose<f64>; 2],
    /// The mass properties, computed when first needed (the held body needs none).
    mass: Option<TimeMass>,
}

/// The mass properties of a [`TimePoint`].
#[derive(Clone, Copy, Debug)]
struct TimeMass {
    parts: [PartMotion<f64>; 3],
    sys: SystemMass<f64>,
    /// [`crate::dynamics::eom::mass_matrix_of`] `sys`.
    mass_matrix: Matrix6<f64>,
}

/// The last two [`TimePoint`]s (an RK4 step visits t, t + h/2 twice, t + h twice).
#[derive(Clone, Debug, Default)]
struct TimePoints {
    slots: [Option<TimePoint>; 2],
    /// Slot the next new time point replaces (the older one).
    next: usize,
}

/// Reused buffers of an RK4 step: no allocation per step. Not state: their contents between
/// steps mean nothing.
#[derive(Clone, Debug, Default)]
struct RkWork {
    /// Lag states of the current stage, then of the step's end.
    stage: Vec<f64>,
    /// Lag-state derivatives of the four stages.
    k: [Vec<f64>; 4],
    /// The state before the step (restored on a divergence).
    saved: Option<FlightState>,
}

/// Cycle averages of the released vehicle's derivative with the body held at one state, over
/// one periodic flapping cycle ([`FlightSim::cycle_average`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleAverage {
    /// Mean body accelerations (u̇, v̇, ẇ, Ṗ, Q̇, Ṙ) the free vehicle would have (m/s², rad/s²).
    pub acceleration: [f64; 6],
    /// Mean total aerodynamic force (wings, tails, body drag), body axes (N).
    pub force: Vector3<f64>,
    /// Mean total aerodynamic moment about the instantaneous system CG, body axes (N·m).
    pub moment_cg: Vector3<f64>,
    /// Wings' CL, CD, Cm (about O) means.
    pub wing_coefficients: [f64; 3],
    /// Mean actuator power, aerodynamic + inertial (W).
    pub power: f64,
}

/// Running sums of the free vehicle's derivative over the samples of a cycle average.
#[derive(Default)]
struct CycleSum {
    acceleration: [f64; 6],
    force: Vector3<f64>,
    moment_cg: Vector3<f64>,
    power: f64,
}

impl CycleSum {
    /// Adds the evaluation `e`, `cg` the instantaneous system CG from O (body axes, m).
    fn add(&mut self, cg: &Vector3<f64>, e: &Evaluation) {
        for (a, b) in self.acceleration.iter_mut().zip(e.acceleration) {
            *a += b;
        }
        let total = Wrench::from(&e.wings) + e.airframe;
        self.force += total.force;
        self.moment_cg += total.moment - cg.cross(&total.force);
        self.power += e.wings.power + e.inertial_power;
    }

    /// The means over `n` samples, with the wings' coefficient means `wing_coefficients`.
    fn average(&self, n: u64, wing_coefficients: [f64; 3]) -> CycleAverage {
        let m = n as f64;
        CycleAverage {
            acceleration: self.acceleration.map(|a| a / m),
            force: self.force / m,
            moment_cg: self.moment_cg / m,
            wing_coefficients,
            power: self.power / m,
        }
    }
}

/// The free-flying (or wind-tunnel-held) plant.
#[derive(Clone, Debug)]
pub struct FlightSim {
    config: FlightConfig,
    theory: StripTheory,
    /// Inviscid strip theory: the panel method's predictor (module docs).
    predictor: StripTheory,
    steps_per_cycle: u64,
    /// Internal grid steps per panel step (panel method; 1 otherwise).
    panel_substeps: u64,
    h0: f64,
    /// Why the internal step is shorter than `step_fraction` asks, if it is
    /// ([`FlightConfig::limit_step_to_stability`]).
    step_note: Option<String>,
    state: FlightState,
    /// The added mass from six more strip evaluations at unit accelerations instead of the
    /// one-pass analytic one: the baseline of `examples/bench_plant.rs`.
    unit_acceleration_added_mass: bool,
    /// The last evaluation at a step start ([`EvaluationCache`]); interior mutability because
    /// [`Self::outputs`] takes `&self`.
    cache: std::cell::RefCell<EvaluationCache>,
    /// The mass properties and poses of the last time points ([`TimePoints`]).
    times: std::cell::RefCell<TimePoints>,
    /// RK4 buffers ([`RkWork`]).
    work: RkWork,
}

impl FlightSim {
    /// Builds the plant: checks the parameters, runs the lag states to periodicity at the
    /// initial motion and sets the cycle means.
    pub fn new(config: FlightConfig, section: SectionModel) -> Result<Self, String> {
        let f = config.step_fraction;
        if !(f > 0.0 && f <= 0.25) {
            return Err(format!("step fraction must be in (0, 1/4], got {f}"));
        }
        let v = &config.vehicle;
        if !(v.wing.frequency > 0.0 && v.wing.frequency.is_finite()) {
            return Err("flap.frequency must be positive".into());
        }
        let ic = config.initial;
        if !(ic.speed.is_finite() && ic.speed > 0.0) {
            return Err(format!("V0 must be positive, got {}", ic.speed));
        }
        if !config.wind_tunnel && ic.speed < config.min_speed {
            return Err(format!(
                "V0 = {} m/s is below the minimum airspeed {} m/s",
                ic.speed, config.min_speed
            ));
        }
        let mut params = StripParams::new(&v.wing, section);
        params.count = config.strip.count;
        params.viscous = config.strip.viscous;
        params.stall_blend = config.strip.stall_blend;
        params.density = v.air_density;
        let theory = StripTheory::new(params.clone())?;
        let predictor = StripTheory::new(StripParams {
            viscous: false,
            ..params
        })?;
        let panel = config.aero_model == AeroModel::Panel;
        let mut steps_per_cycle = (1.0 / f).ceil() as u64;
        let mut panel_substeps = 1;
        if panel {
            let p = &config.panel;
            if p.chordwise < 1 || p.spanwise < 1 || p.steps_per_cycle < 4 {
                return Err(format!(
                    "panel method needs chordwise, spanwise >= 1 and stepsPerCycle >= 4, got \
                     {} x {}, {}",
                    p.chordwise, p.spanwise, p.steps_per_cycle
                ));
            }
            // The RK4 grid subdivides the panel step (module docs: coupling).
            let sp = p.steps_per_cycle as u64;
            panel_substeps = steps_per_cycle.div_ceil(sp);
            steps_per_cycle = panel_substeps * sp;
        }
        let h0 = 1.0 / v.wing.frequency / steps_per_cycle as f64;
        let body = config.initial_body();
        let kin = v.kinematics(config.controls[0]);
        let motion = motion_of(&body);
        let mut h0 = h0;
        let mut step_note = None;
        let lag = if panel {
            vec![]
        } else {
            // With `limit_step_to_stability`, N = ceil(T / limit) steps per cycle, checked
            // again on the finer grid's samples (the fastest rate is sampled at the grid
            // points and midpoints, so a finer grid may find a slightly faster one).
            let asked = h0;
            let mut tries = 0;
            while let Err(e) = check_lag_stability(&theory, &kin, &motion, h0, f, ic.speed) {
                tries += 1;
                if !config.limit_step_to_stability || tries > 8 {
                    return Err(e.message);
                }
                steps_per_cycle = (steps_per_cycle as f64 + 1.0)
                    .max((steps_per_cycle as f64 * h0 / e.limit).ceil())
                    as u64;
                h0 = 1.0 / v.wing.frequency / steps_per_cycle as f64;
                step_note = Some(format!(
                    "integrator.maxStepFraction = {f} gives an internal step of {asked:.4e} s, \
                     above the stability limit {:.4e} s of the aerodynamic lag states at V0 = {} \
                     m/s: the internal step is {h0:.4e} s instead ({steps_per_cycle} per \
                     flapping cycle)",
                    e.limit, ic.speed
                ));
            }
            theory.initial_states(0.0, &kin, &motion)
        };
        let mut sim = Self {
            state: FlightState {
                body,
                lag,
                panel: None,
                step: 0,
                offset: 0.0,
                controls: config.controls,
                means: CycleMeans::default(),
            },
            config,
            theory,
            predictor,
            steps_per_cycle,
            panel_substeps,
            h0,
            step_note,
            unit_acceleration_added_mass: false,
            cache: Default::default(),
            times: Default::default(),
            work: Default::default(),
        };
        if panel {
            sim.panel_warm_up();
        } else {
            sim.warm_up();
        }
        // The warm-up runs on the grid without `advance`'s per-step checks: a state it left
        // non-finite (a divergence the stability check above does not foresee) refuses the
        // parameters rather than reach the outputs.
        if let Err(e) = sim.check_finite() {
            return Err(format!(
                "the initialization's warm-up diverged ({e}); lower \
                 integrator.maxStepFraction (now {f}) or check the parameters"
            ));
        }
        Ok(sim)
    }

    /// Panel method: grows the wake over `panel.warm_cycles` cycles before t = 0 with the body
    /// held at its initial motion (the solver starts at t = −warm_cycles·T, so the flapping
    /// phase is that of t = 0 at the end), takes the panel step at t = 0 and sets the cycle
    /// means: CL_mean, CD_mean, Cm_mean from the last warm-up cycle (the sample mean over
    /// the panel steps of a cycle), or the values at t = 0 without warm-up.
    fn panel_warm_up(&mut self) {
        let v = &self.config.vehicle;
        let settings = self.config.panel;
        let kin = v.kinematics(self.state.controls[0]);
        let period = 1.0 / v.wing.frequency;
        let warm = settings.warm_cycles;
        let mut solver = PanelSolver::new(settings.panel_config(v), kin, -(warm as f64) * period);
        let motion = motion_of(&self.state.body);
        let mut sum = [0.0; 3];
        let n = settings.steps_per_cycle;
        for k in 0..warm * n {
            let l = solver.step(&motion);
            if k >= (warm - 1) * n {
                let c = solver.coefficients(&l.total(), &motion);
                sum = [sum[0] + c.cl, sum[1] + c.cd, sum[2] + c.cm];
            }
        }
        let loads = solver.step(&motion);
        self.state.panel = Some(PanelState {
            solver,
            steps: 1,
            loads,
            motion: motion6(&motion),
            seen_acceleration: [0.0; 6],
        });
        self.refresh_grid_value();
        self.state.means.last = if warm > 0 {
            sum.map(|s| s / n as f64)
        } else {
            self.state.means.grid
        };
    }

    /// Panel method: takes the panel step due at the current time, if any — at every
    /// `panel_substeps`-th grid point, with the body's motion there (explicit coupling,
    /// module docs) and the current controls.
    fn panel_catch_up(&mut self) {
        let (m, dt_body) = (self.panel_substeps, self.h0 * self.panel_substeps as f64);
        let due = self.state.step / m + 1;
        let motion = motion_of(&self.state.body);
        let kin = self.config.vehicle.kinematics(self.state.controls[0]);
        if let Some(p) = &mut self.state.panel {
            while p.steps < due {
                debug_assert!(self.state.offset == 0.0 && self.state.step % m == 0);
                let now = motion6(&motion);
                p.seen_acceleration = std::array::from_fn(|i| (now[i] - p.motion[i]) / dt_body);
                p.motion = now;
                *p.solver.kinematics_mut() = kin;
                p.loads = p.solver.step(&motion);
                p.steps += 1;
            }
        }
    }

    /// Relaxes the lag states and the cycle means: `warm_cycles` times, one flapping cycle
    /// from the initial body state (free flight, or held in the wind tunnel), the body put
    /// back at the start of each. At a periodic trim point this converges to the periodic
    /// orbit's lag states (the fixed point of the trim's shooting, `crate::trim`), so the plant
    /// starts on the orbit; elsewhere it removes the circulation's starting transient.
    fn warm_up(&mut self) {
        let body0 = self.state.body;
        self.refresh_grid_value();
        // First guess of the tail's downwash mean: the instantaneous lift.
        self.state.means.last = self.state.means.grid;
        for _ in 0..self.config.warm_cycles {
            self.rewind(body0);
            for _ in 0..self.steps_per_cycle {
                self.grid_step(self.h0);
            }
        }
        self.rewind(body0);
    }

    /// Back to t = 0 at the body state `body`, keeping the lag states and the last cycle mean.
    fn rewind(&mut self, body: RigidBodyState<f64>) {
        self.state.body = body;
        self.state.step = 0;
        self.state.offset = 0.0;
        self.state.means.integral = [0.0; 3];
        self.refresh_grid_value();
    }

    /// Restarts at t = 0 from the body state `body`, controls `controls`, with the given lag
    /// states and last-cycle means (CL, CD, Cm) (shooting for periodic orbits: `crate::trim`).
    pub fn restart_from(
        &mut self,
        body: RigidBodyState<f64>,
        controls: [f64; 2],
        lag: Vec<f64>,
        last_means: [f64; 3],
    ) -> Result<(), String> {
        if self.config.aero_model == AeroModel::Panel {
            return Err("restart_from is for the strip theory's periodic shooting".into());
        }
        self.set_state(FlightState {
            body,
            lag,
            panel: None,
            step: 0,
            offset: 0.0,
            controls,
            means: CycleMeans {
                last: last_means,
                ..Default::default()
            },
        })?;
        self.refresh_grid_value();
        Ok(())
    }

    /// The same plant with `warm_cycles` for the warm-ups to come ([`Self::cycle_average`]),
    /// the current state kept. A plant built only to take cycle averages (whose states it sets
    /// itself) is built with `warm_cycles = 0`, skipping a warm-up it would discard.
    pub fn with_warm_cycles(mut self, warm_cycles: usize) -> Self {
        self.config.warm_cycles = warm_cycles;
        self
    }

    /// The configuration.
    pub fn config(&self) -> &FlightConfig {
        &self.config
    }
    /// Internal step h0 (s).
    pub fn internal_step(&self) -> f64 {
        self.h0
    }
    /// Why the internal step is shorter than the configuration's `step_fraction` asks (the
    /// lag states' stability limit, [`FlightConfig::limit_step_to_stability`]), if it is.
    pub fn step_note(&self) -> Option<&str> {
        self.step_note.as_deref()
    }
    /// Internal steps per flapping cycle.
    pub fn steps_per_cycle(&self) -> u64 {
        self.steps_per_cycle
    }
    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.state.step as f64 * self.h0 + self.state.offset
    }
    /// The state (for save/restore).
    pub fn state(&self) -> &FlightState {
        &self.state
    }
    /// Restores a state from [`Self::state`] of a plant with the same configuration.
    pub fn set_state(&mut self, s: FlightState) -> Result<(), String> {
        let panel = self.config.aero_model == AeroModel::Panel;
        let n_lag = if panel { 0 } else { self.theory.n_states() };
        if s.lag.len() != n_lag {
            return Err(format!(
                "state has {} lag states, the configuration {n_lag}",
                s.lag.len(),
            ));
        }
        if s.panel.is_some() != panel {
            return Err("state and configuration differ in the aerodynamic model".into());
        }
        if let Some(p) = &s.panel {
            if *p.solver.config() != self.config.panel.panel_config(&self.config.vehicle) {
                return Err("state's panel lattice differs from the configuration's".into());
            }
        }
        self.state = s;
        // The panel state is keyed by its step count only: a foreign state may share it.
        self.cache = Default::default();
        Ok(())
    }
    /// Sets the controls γ0 (featherAmplitude) and δ_H (tailDeflection) (rad), held until the
    /// next call.
    pub fn set_controls(&mut self, feather_amplitude: f64, tail_deflection: f64) {
        self.state.controls = [feather_amplitude, tail_deflection];
    }
    /// true: the baseline evaluation of `examples/bench_plant.rs`: the added-mass matrix by
    /// six extra strip evaluations at unit body accelerations (7 evaluations per right-hand
    /// side) instead of in the one pass of [`StripTheory::evaluate_with_added_mass`], and both
    /// wings evaluated also in symmetric flight ([`StripTheory::set_mirror`]). Equal to
    /// round-off (≈1e-12 relative); not a model option.
    pub fn set_unit_acceleration_added_mass(&mut self, on: bool) {
        self.unit_acceleration_added_mass = on;
        self.cache = Default::default();
        self.theory.set_mirror(!on);
    }
    /// The strip theory.
    pub fn theory(&self) -> &StripTheory {
        &self.theory
    }

    /// The panel solver (lattice and wake at the last panel step, body axes), with
    /// `aeroModel = panel`.
    pub fn panel_solver(&self) -> Option<&PanelSolver> {
        self.state.panel.as_ref().map(|p| &p.solver)
    }

    /// Writes lattice and wake of the last panel step (at the latest panel-step time not
    /// after [`Self::time`]) as VTK PolyData (`.vtp`, [`crate::aero::panel::vtk`]), body
    /// axes, ring strengths Γ as cell data. Fails without the panel method.
    pub fn write_wake_vtp(&self, path: &std::path::Path) -> std::io::Result<()> {
        match self.panel_solver() {
            Some(s) => crate::aero::panel::vtk::write_vtp(s, path),
            None => Err(std::io::Error::other("aeroModel is not panel: no wake")),
        }
    }

    /// Advances by `h` > 0 (s), internal RK4 steps on the grid of the module docs. A step
    /// either completes or, on a divergence, changes nothing: the state is left where this
    /// call found it (the last good communication point) and the error says why.
    pub fn advance(&mut self, h: f64) -> Result<(), FlightError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(FlightError::BadStep(h));
        }
        // Target as (grid index, offset), snapped onto a grid point within 1e-9 h0.
        let target = self.time() + h;
        let mut k = (target / self.h0).floor();
        let mut off = target - k * self.h0;
        if self.h0 - off < 1e-9 * self.h0 {
            k += 1.0;
            off = 0.0;
        } else if off < 1e-9 * self.h0 {
            off = 0.0;
        }
        let (k_end, off_end) = (k as u64, off);
        // A target inside the current grid interval but not after now (round-off): done.
        if (k_end, off_end) <= (self.state.step, self.state.offset) {
            return Ok(());
        }
        let saved = self.save();
        let result = self.advance_to(k_end, off_end);
        match result {
            Ok(()) => self.work.saved = Some(saved),
            Err(_) => {
                self.state = saved;
                // The panel evaluations are keyed by the panel step count only.
                self.cache = Default::default();
            }
        }
        result
    }

    /// A copy of the state, into the buffer of the last one where it can (a closed loop
    /// advances at every communication point: no allocation for the strip theory's lag
    /// states; the panel state has no cheap copy).
    fn save(&mut self) -> FlightState {
        match (self.work.saved.take(), &self.state.panel) {
            (Some(mut s), None) => {
                s.body = self.state.body;
                s.lag.clone_from(&self.state.lag);
                s.panel = None;
                s.step = self.state.step;
                s.offset = self.state.offset;
                s.controls = self.state.controls;
                s.means = self.state.means;
                s
            }
            _ => self.state.clone(),
        }
    }

    /// The internal steps of [`Self::advance`] up to grid index `k_end` plus `off_end`, each
    /// checked, then the outputs there.
    fn advance_to(&mut self, k_end: u64, off_end: f64) -> Result<(), FlightError> {
        while (self.state.step, self.state.offset) < (k_end, off_end) {
            let dt = if self.state.step < k_end {
                self.h0 - self.state.offset
            } else {
                off_end - self.state.offset
            };
            self.grid_step(dt);
            self.check()?;
        }
        // A finite state can still give non-finite loads (an overflowing product): no step
        // ends with an output a master cannot use. The evaluation behind them stays in the
        // cache, so the master's `outputs` after the step costs no second evaluation.
        if !self.outputs().is_finite() {
            return Err(FlightError::NonFiniteOutput { time: self.time() });
        }
        Ok(())
    }

    /// Divergence checks of the current state.
    fn check(&self) -> Result<(), FlightError> {
        self.check_finite()?;
        let s = &self.state;
        let time = self.time();
        if self.config.wind_tunnel {
            return Ok(());
        }
        let (speed, _, _) = s.body.air_data();
        if speed < self.config.min_speed {
            return Err(FlightError::Stall { time, speed });
        }
        if s.body.altitude() < 0.0 {
            return Err(FlightError::GroundImpact { time });
        }
        Ok(())
    }

    /// Whether every state component and the grid point's coefficients are finite.
    fn check_finite(&self) -> Result<(), FlightError> {
        let s = &self.state;
        let time = self.time();
        let finite = s.body.to_vector().iter().all(|x| x.is_finite())
            // No early exit: it vectorizes.
            && s.lag.iter().fold(true, |ok, x| ok & x.is_finite())
            && s.means.grid.iter().all(|x| x.is_finite())
            && s.panel.as_ref().is_none_or(|p| {
                let l = p.loads.total();
                l.force.iter().chain(l.moment.iter()).all(|x| x.is_finite())
            });
        if !finite {
            return Err(FlightError::NonFinite { time });
        }
        Ok(())
    }

    /// One RK4 step of length `dt` from the current time, ending at or before the next grid
    /// point; updates the grid position and the cycle means.
    fn grid_step(&mut self, dt: f64) {
        let t = self.time();
        let held = self.config.wind_tunnel;
        let controls = self.state.controls;
        // Body and lag parts of the RK4 stages kept apart: the body on the stack, the lag
        // states and their derivatives in buffers kept between steps (`RkWork`).
        let mut w = std::mem::take(&mut self.work);
        let n = self.state.lag.len();
        w.stage.resize(n, 0.0);
        for k in &mut w.k {
            k.resize(n, 0.0);
        }
        let (b0, lag0) = (self.state.body.to_vector(), &self.state.lag);
        let [kl1, kl2, kl3, kl4] = &mut w.k;
        let e1 = self.evaluate_cached(t, &self.state.body, lag0, controls, held, Some(kl1));
        let kb1 = e1.body.to_vector();
        let stage_lag = &mut w.stage;
        let mut stage = |tt: f64, kb: &StateVector<f64>, kl: &[f64], f: f64, out: &mut [f64]| {
            for ((y, a), k) in stage_lag.iter_mut().zip(lag0).zip(kl) {
                *y = a + f * k;
            }
            let body = RigidBodyState::from_vector(&(b0 + kb * f));
            self.evaluate(tt, &body, stage_lag, controls, held, out)
                .body
                .to_vector()
        };
        let kb2 = stage(t + 0.5 * dt, &kb1, kl1, 0.5 * dt, kl2);
        let kb3 = stage(t + 0.5 * dt, &kb2, kl2, 0.5 * dt, kl3);
        let kb4 = stage(t + dt, &kb3, kl3, dt, kl4);
        let rk4 = |y0: f64, k1: f64, k2: f64, k3: f64, k4: f64| {
            y0 + dt / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        };
        let b1 = StateVector::from_fn(|i, _| rk4(b0[i], kb1[i], kb2[i], kb3[i], kb4[i]));
        // Zipped, not indexed: no bounds checks, so it vectorizes.
        let ks = kl1.iter().zip(kl2.iter()).zip(kl3.iter().zip(kl4.iter()));
        for ((y, y0), ((k1, k2), (k3, k4))) in w.stage.iter_mut().zip(lag0).zip(ks) {
            *y = rk4(*y0, *k1, *k2, *k3, *k4);
        }
        self.state.body = RigidBodyState::from_vector(&b1);
        // The new lag states into the state, the old buffer back to the work space.
        std::mem::swap(&mut self.state.lag, &mut w.stage);
        self.work = w;
        // Advance the clock: a step ends on the next grid point or short of it.
        let end = self.state.offset + dt;
        if self.h0 - end <= 1e-9 * self.h0 {
            self.state.step += 1;
            self.state.offset = 0.0;
        } else {
            self.state.offset = end;
        }
        // Trapezoid of the wing coefficients over the grid intervals (values at grid points
        // only, so the means do not depend on the communication steps); close the cycle at its
        // boundary.
        self.panel_catch_up();
        if self.state.offset == 0.0 {
            let before = self.state.means.grid;
            self.refresh_grid_value();
            let after = self.state.means.grid;
            for i in 0..3 {
                self.state.means.integral[i] += 0.5 * self.h0 * (before[i] + after[i]);
            }
            if self.state.step % self.steps_per_cycle == 0 {
                let period = self.h0 * self.steps_per_cycle as f64;
                self.state.means.last = self.state.means.integral.map(|x| x / period);
                self.state.means.integral = [0.0; 3];
            }
        }
    }

    /// Recomputes the wing coefficients at the current state (a grid point).
    fn refresh_grid_value(&mut self) {
        let e = self.evaluate_cached(
            self.time(),
            &self.state.body,
            &self.state.lag,
            self.state.controls,
            self.config.wind_tunnel,
            None,
        );
        let c = self.coefficients(&e.wings);
        self.state.means.grid = [c.cl, c.cd, c.cm];
    }

    fn coefficients(&self, wings: &Loads) -> Coefficients {
        let w = &self.config.vehicle.wing;
        Coefficients::of(
            wings,
            &motion_of(&self.state.body),
            self.config.vehicle.air_density,
            2.0 * w.span * w.chord,
            w.chord,
        )
    }

    /// The panel method's wing loads for the rigid-body solve (module docs: coupling), with
    /// the strip theory's added-mass matrix A as the estimate of the panel's own apparent mass:
    /// the held loads contain the apparent mass of the acceleration the panel step saw (its
    /// dΓ/dt term); that is added back, so that only the current acceleration's enters through
    /// `(M + A) a = F`. The strip theory's quasi-steady loads also predict how the body's
    /// motion since the panel step changes the loads (roll damping is faster than a coarse
    /// panel step): `L_held + L_qs(t, m(t)) − L_qs(t, m_k)`. The predictor is the *inviscid*
    /// strip theory: no stall switching, so the right-hand side stays smooth within the panel
    /// step and RK4 keeps its order. Returns (A, the power's gradient, the loads at a = 0).
    fn panel_loads(
        &self,
        t: f64,
        kin: &WingKinematics<f64>,
        motion: &BodyMotion,
        ps: &PanelState,
        wings_held: Loads,
    ) -> (Matrix6<f64>, nalgebra::Vector6<f64>, Loads) {
        if !self.config.panel.apparent_mass_correction {
            return (Matrix6::zeros(), nalgebra::Vector6::zeros(), wings_held);
        }
        let th = &self.predictor;
        let sum = |l: [Loads; 2]| l[0] + l[1];
        // A does not depend on the lag states: evaluate at the quasi-steady ones.
        let strip_lag = th.initial_states(t, kin, motion);
        let mut scratch = vec![0.0; th.n_states()];
        let (
            l,
            AddedMass {
                matrix: added,
                power: dpower,
            },
        ) = th.evaluate_with_added_mass(t, kin, motion, &strip_lag, &mut scratch);
        let base = sum(l);
        let seen = nalgebra::Vector6::from_column_slice(&ps.seen_acceleration);
        let back = added * seen;
        let m = &ps.motion;
        let then = BodyMotion {
            velocity: Vector3::new(m[0], m[1], m[2]),
            rates: Vector3::new(m[3], m[4], m[5]),
        };
        let drift = if motion6(motion) == *m {
            Loads::default()
        } else {
            let lag_then = th.initial_states(t, kin, &then);
            let l = sum(th.evaluate(t, kin, &then, &lag_then, &mut scratch));
            Loads {
                force: base.force - l.force,
                moment: base.moment - l.moment,
                power: base.power - l.power,
            }
        };
        let loads = Loads {
            force: wings_held.force + drift.force + Vector3::new(back[0], back[1], back[2]),
            moment: wings_held.moment + drift.moment + Vector3::new(back[3], back[4], back[5]),
            power: wings_held.power + drift.power - dpower.dot(&seen),
        };
        (added, dpower, loads)
    }

    /// [`Self::evaluate`] through the [`EvaluationCache`]: the stored result if it was computed
    /// from bit-identical arguments and state, else a fresh one, stored; the lag-state
    /// derivatives copied to `dlag` if given.
    fn evaluate_cached(
        &self,
        t: f64,
        body: &RigidBodyState<f64>,
        lag: &[f64],
        controls: [f64; 2],
        held: bool,
        dlag: Option<&mut [f64]>,
    ) -> Evaluation {
        let b = body.to_vector();
        let mut scalars = [0u64; 17];
        let head = [t, self.state.means.last[0], controls[0], controls[1]];
        for (k, x) in scalars.iter_mut().zip(head.iter().chain(b.iter())) {
            *k = x.to_bits();
        }
        let flags = (
            held,
            self.state.panel.as_ref().map_or(u64::MAX, |p| p.steps),
        );
        let mut cache = self.cache.borrow_mut();
        if !cache.holds(&scalars, flags, lag) {
            cache.key(scalars, flags, lag);
            let e = self.evaluate(t, body, lag, controls, held, &mut cache.dlag);
            cache.evaluation = Some(e);
        }
        if let Some(d) = dlag {
            d.copy_from_slice(&cache.dlag);
        }
        cache.evaluation.expect("stored above")
    }

    /// The [`TimePoint`] at time `t` and feathering amplitude `gamma0`, from the last two or
    /// computed (replacing the older); with its mass properties if `mass`.
    fn time_point(&self, t: f64, gamma0: f64, mass: bool) -> std::cell::Ref<'_, TimePoint> {
        let key = [t.to_bits(), gamma0.to_bits()];
        let find = |c: &TimePoints| {
            c.slots
                .iter()
                .position(|s| s.as_ref().is_some_and(|s| s.key == key))
        };
        let slot = {
            let mut c = self.times.borrow_mut();
            let slot = match find(&c) {
                Some(i) => i,
                None => {
                    let kin: WingKinematics<f64> = self.config.vehicle.kinematics(gamma0);
                    let poses = kin.poses(t);
                    let i = c.next;
                    c.slots[i] = Some(TimePoint {
                        key,
                        kin,
                        poses,
                        mass: None,
                    });
                    c.next = 1 - i;
                    i
                }
            };
            let tp = c.slots[slot].as_mut().expect("filled above");
            if mass && tp.mass.is_none() {
                let parts = self.config.vehicle.mass_model().parts(&tp.poses);
                let sys = SystemMass::of(&parts);
                tp.mass = Some(TimeMass {
                    parts,
                    sys,
                    mass_matrix: mass_matrix_of(&sys),
                });
            }
            slot
        };
        std::cell::Ref::map(self.times.borrow(), |c| {
            c.slots[slot].as_ref().expect("filled above")
        })
    }

    /// Right-hand side at time `t` for the body state `body`, lag states `lag`, controls; in
    /// the wind tunnel the body derivative is zero and the accelerations too. The lag-state
    /// derivatives go to `dlag` (length of `lag`).
    fn evaluate(
        &self,
        t: f64,
        body: &RigidBodyState<f64>,
        lag: &[f64],
        controls: [f64; 2],
        held: bool,
        dlag: &mut [f64],
    ) -> Evaluation {
        let p = &self.config.vehicle;
        // Poses and mass properties, shared with the other evaluations at this time.
        let tp = self.time_point(t, controls[0], !held);
        let (kin, poses) = (&tp.kin, &tp.poses);
        let motion = motion_of(body);
        let sum = |l: [Loads; 2]| l[0] + l[1];
        let panel = self
            .state
            .panel
            .as_ref()
            .filter(|_| self.config.aero_model == AeroModel::Panel);
        // Strip theory: the loads at zero body acceleration and the added-mass matrix, in one
        // pass (or, as the benchmark baseline, by six more evaluations at unit accelerations).
        // Panel method: the loads held over the panel step, no lag states.
        let (wings_held, strip_added) = match panel {
            Some(ps) => (ps.loads.total(), None),
            None if held => (
                sum(self.theory.evaluate_at(kin, poses, &motion, lag, dlag)),
                None,
            ),
            None if self.unit_acceleration_added_mass => {
                let w = sum(self.theory.evaluate(t, kin, &motion, lag, dlag));
                let a = self
                    .theory
                    .added_mass_by_unit_accelerations(t, kin, &motion, lag, &w);
                (w, Some(a))
            }
            None => {
                let (l, a) = self
                    .theory
                    .evaluate_with_added_mass_at(kin, poses, &motion, lag, dlag);
                (sum(l), Some(a))
            }
        };
        let airframe = p.airframe_loads(body, controls[1], self.state.means.last[0]);
        if held {
            return Evaluation {
                body: RigidBodyState::from_vector(&crate::dynamics::StateVector::zeros()),
                wings: wings_held,
                airframe,
                acceleration: [0.0; 6],
                inertial_power: 0.0,
            };
        }
        let (added, dpower, wings0) = match (panel, strip_added) {
            (None, Some(AddedMass { matrix, power })) => (matrix, power, wings_held),
            (None, None) => unreachable!("the strip theory always gives its added mass"),
            (Some(ps), _) => self.panel_loads(t, kin, &motion, ps, wings_held),
        };
        let mass = tp.mass.as_ref().expect("requested when not held");
        self.released(mass, body, wings0, &added, &dpower, airframe)
    }

    /// The free vehicle's response at one time point to the wing loads at zero acceleration
    /// `wings0`, with their added-mass matrix `added` and power gradient `dpower`, and the
    /// airframe loads `airframe`: the accelerations from `(M + A) a = F` (module docs), the
    /// wings' loads at them, the state derivative. The part of [`Self::evaluate`] after the
    /// aerodynamics (so a caller with the aerodynamics at hand can vary the airframe alone).
    fn released(
        &self,
        mass: &TimeMass,
        body: &RigidBodyState<f64>,
        wings0: Loads,
        added: &Matrix6<f64>,
        dpower: &nalgebra::Vector6<f64>,
        airframe: Wrench<f64>,
    ) -> Evaluation {
        let p = &self.config.vehicle;
        let parts = &mass.parts;
        let q = body.quaternion();
        let (v, w) = (body.velocity(), body.rates());
        let g = gravity_body(&q, p.gravity);
        let ext = Wrench::from(&wings0) + airframe;
        let (v_dot, w_dot) = accelerations_with_added_mass_of(
            parts,
            &mass.sys,
            &mass.mass_matrix,
            &v,
            &w,
            &g,
            &ext,
            added,
        );
        let a6 = nalgebra::Vector6::new(v_dot.x, v_dot.y, v_dot.z, w_dot.x, w_dot.y, w_dot.z);
        let extra = -(added * a6);
        let wings = Loads {
            force: wings0.force + Vector3::new(extra[0], extra[1], extra[2]),
            moment: wings0.moment + Vector3::new(extra[3], extra[4], extra[5]),
            power: wings0.power + dpower.dot(&a6),
        };
        let inertial_power = wing_inertial_power(parts, &v, &w, &v_dot, &w_dot, &g);
        let x_dot = dcm(&q) * v;
        let q_dot = quaternion_rate(&q, &w);
        Evaluation {
            body: RigidBodyState {
                position: x_dot.into(),
                attitude: [q_dot.w, q_dot.i, q_dot.j, q_dot.k],
                velocity: v_dot.into(),
                rates: w_dot.into(),
            },
            wings,
            airframe,
            acceleration: [v_dot.x, v_dot.y, v_dot.z, w_dot.x, w_dot.y, w_dot.z],
            inertial_power,
        }
    }

    /// The plant outputs at the current time (`docs/interface.md`; module docs for Fx … Mz,
    /// power).
    pub fn outputs(&self) -> Outputs {
        let s = &self.state;
        let t = self.time();
        let e = self.evaluate_cached(
            t,
            &s.body,
            &s.lag,
            s.controls,
            self.config.wind_tunnel,
            None,
        );
        let cd_mean = s.means.last[1].to_bits();
        if let Some((bits, o)) = self.cache.borrow().outputs {
            if bits == cd_mean {
                return o;
            }
        }
        let c = self.coefficients(&e.wings);
        let angles = self.config.vehicle.kinematics(s.controls[0]).angles(t);
        let total = Wrench::from(&e.wings) + e.airframe;
        let o = Outputs {
            flapAngle: angles.flap,
            featherAngle: angles.feather,
            CL: c.cl,
            CD: c.cd,
            Cm: c.cm,
            CL_mean: s.means.last[0],
            CD_mean: s.means.last[1],
            Fx: total.force.x,
            Fy: total.force.y,
            Fz: total.force.z,
            Mx: total.moment.x,
            My: total.moment.y,
            Mz: total.moment.z,
            power: e.wings.power + e.inertial_power,
            ..Outputs::of_body(t, &s.body)
        };
        self.cache.borrow_mut().outputs = Some((cd_mean, o));
        o
    }

    /// Cycle averages with the body held at `body` and the controls `controls`: the lag states
    /// start in equilibrium, run `warm_cycles` periods to periodicity (tail downwash from the
    /// last of them), then one more period is sampled at the internal grid points (the sample
    /// mean of a periodic function on a uniform grid is its trapezoidal mean). The derivative
    /// sampled is the free-flight one (apparent mass included), the body is not integrated:
    /// this is the cycle-averaged model whose zeros are the trim and whose Jacobian is the
    /// cycle-averaged linearization. The plant itself is not changed.
    pub fn cycle_average(&self, body: &RigidBodyState<f64>, controls: [f64; 2]) -> CycleAverage {
        let mut sim = self.held_at(body, controls, None);
        sim.warm_up();
        let n = sim.steps_per_cycle;
        let mut sum = CycleSum::default();
        let mut dlag = vec![0.0; sim.state.lag.len()];
        for _ in 0..n {
            let s = &sim.state;
            let t = sim.time();
            let e = sim.evaluate(t, &s.body, &s.lag, controls, false, &mut dlag);
            let cg = sim
                .time_point(t, controls[0], true)
                .mass
                .expect("requested")
                .sys
                .cg;
            sum.add(&cg, &e);
            sim.grid_step(sim.h0);
        }
        sum.average(n, sim.state.means.last)
    }

    /// A strip-theory copy of the plant for cycle averages: held in the wind tunnel at `body`
    /// and `controls`, at t = 0, with the lag states `lag` (None: in equilibrium with the
    /// flow at t = 0) and no cycle means yet.
    fn held_at(
        &self,
        body: &RigidBodyState<f64>,
        controls: [f64; 2],
        lag: Option<Vec<f64>>,
    ) -> FlightSim {
        let mut sim = self.clone();
        sim.config.wind_tunnel = true;
        // The cycle-averaged model is the strip theory's (the trim's), whatever drives the plant.
        sim.config.aero_model = AeroModel::Strip;
        sim.cache = Default::default();
        sim.times = Default::default();
        let lag = lag.unwrap_or_else(|| {
            let kin = sim.config.vehicle.kinematics(controls[0]);
            sim.theory.initial_states(0.0, &kin, &motion_of(body))
        });
        sim.state = FlightState {
            panel: None,
            body: *body,
            lag,
            step: 0,
            offset: 0.0,
            controls,
            means: CycleMeans::default(),
        };
        sim
    }

    /// The strip theory's lag states over one flapping cycle with the body held at `body`
    /// and the feathering amplitude `feather_amplitude` (rad), from `lag` at t = 0 (layout of
    /// [`StripTheory::n_states`]): the states at the `steps_per_cycle + 1` grid points
    /// t = 0, h0, …, T, integrated as [`Self::cycle_average`] integrates them. Their
    /// right-hand side is affine in them, one decoupled equation per state
    /// ([`crate::aero::wagner`]: dxᵢ/dt = (2U/c) bᵢ (Aᵢ y − xᵢ), U and y set by the motion
    /// alone), and RK4 keeps this: every state at every grid point is an affine function of its
    /// own value at t = 0 alone, which is what makes the periodic orbit one linear solve per
    /// state (`crate::controller_model`). The tail does not enter.
    pub fn held_lag_cycle(
        &self,
        body: &RigidBodyState<f64>,
        feather_amplitude: f64,
        lag: Vec<f64>,
    ) -> Result<Vec<Vec<f64>>, String> {
        if lag.len() != self.theory.n_states() {
            return Err(format!(
                "{} lag states given, the strip theory has {}",
                lag.len(),
                self.theory.n_states()
            ));
        }
        let mut sim = self.held_at(body, [feather_amplitude, 0.0], Some(lag));
        sim.refresh_grid_value();
        let mut out = Vec::with_capacity(sim.steps_per_cycle as usize + 1);
        out.push(sim.state.lag.clone());
        for _ in 0..sim.steps_per_cycle {
            sim.grid_step(sim.h0);
            out.push(sim.state.lag.clone());
        }
        Ok(out)
    }

    /// [`Self::cycle_average`] on a given periodic cycle of the lag states, `lags` at the grid
    /// points t = 0, h0, …, (N − 1)·h0 (N = steps per cycle; e.g. from [`Self::held_lag_cycle`]
    /// made periodic), with the body held at `body` and the feathering amplitude
    /// `feather_amplitude`, for each tail deflection of `tail_deflections` (rad). The
    /// wings' loads do not depend on the tail (nor the tail's downwash, their mean CL over
    /// the cycle: the periodic orbit's, from the grid points given), so they are evaluated
    /// once for all deflections and only the airframe and the free vehicle's response per
    /// deflection. The same sampling and sums as [`Self::cycle_average`]: on the orbit that
    /// run converges to, this is its result to rounding.
    pub fn cycle_averages_along(
        &self,
        body: &RigidBodyState<f64>,
        feather_amplitude: f64,
        lags: &[Vec<f64>],
        tail_deflections: &[f64],
    ) -> Result<Vec<CycleAverage>, String> {
        let n = self.steps_per_cycle;
        let n_lag = self.theory.n_states();
        if lags.len() as u64 != n || lags.iter().any(|x| x.len() != n_lag) {
            return Err(format!(
                "need the {n_lag} lag states at the {n} grid points of a cycle, got {} points",
                lags.len()
            ));
        }
        let sim = self.held_at(body, [feather_amplitude, 0.0], Some(lags[0].clone()));
        let motion = motion_of(body);
        let mut dlag = vec![0.0; n_lag];
        // The wings at zero acceleration (their added mass alongside) and the mass properties
        // at the grid points, and the wings' coefficient means over the cycle (the trapezoids
        // of a periodic function).
        let mut samples = Vec::with_capacity(lags.len());
        let mut means = [0.0; 3];
        for (k, lag) in lags.iter().enumerate() {
            let t = k as f64 * sim.h0;
            let tp = sim.time_point(t, feather_amplitude, true);
            let (l, added) = sim
                .theory
                .evaluate_with_added_mass_at(&tp.kin, &tp.poses, &motion, lag, &mut dlag);
            let w = l[0] + l[1];
            let c = sim.coefficients(&w);
            for (m, x) in means.iter_mut().zip([c.cl, c.cd, c.cm]) {
                *m += x;
            }
            samples.push((w, added, tp.mass.expect("requested")));
        }
        let means = means.map(|x| x / n as f64);
        let p = &sim.config.vehicle;
        Ok(tail_deflections
            .iter()
            .map(|&dh| {
                let mut sum = CycleSum::default();
                for (w, added, mass) in &samples {
                    let airframe = p.airframe_loads(body, dh, means[0]);
                    let e = sim.released(mass, body, *w, &added.matrix, &added.power, airframe);
                    sum.add(&mass.sys.cg, &e);
                }
                sum.average(n, means)
            })
            .collect())
    }

    /// Mean Cm of the wings over the last complete cycle (about O).
    pub fn cm_mean(&self) -> f64 {
        self.state.means.last[2]
    }
}

/// Real stability limit of classic RK4, rounded inwards: |R(z)| ≤ 1 on the negative real
/// axis for z ∈ [−2.78529…, 0] (R(z) = 1 + z + z²/2 + z³/6 + z⁴/24).
pub const RK4_REAL_STABILITY: f64 = 2.785;

/// Refuses an internal step `h0` on which RK4 is unstable for the strip theory's lag states
/// (eigenvalues −(2U/c)·bᵢ, real; `StripTheory::n_states` on their stiffness) at the initial
/// motion: the fastest rate over one flapping cycle, sampled at the grid points and midpoints
/// where RK4 evaluates. Without this the warm-up's 20 cycles amplify the lag states by
/// |R(z)| > 1 per step until they overflow. [`FlightSim::new`] shortens the step to the limit
/// or refuses the parameters with the fix named ([`FlightConfig::limit_step_to_stability`]).
/// Along the flight the speed may grow past the limit; `advance`'s per-step checks discard
/// such a step.
fn check_lag_stability(
    theory: &StripTheory,
    kin: &WingKinematics<f64>,
    motion: &BodyMotion,
    h0: f64,
    step_fraction: f64,
    speed: f64,
) -> Result<(), UnstableStep> {
    let period = 1.0 / kin.frequency;
    let samples = 2 * (period / h0).round().max(1.0) as usize;
    let fastest = (0..samples)
        .map(|k| theory.fastest_lag_rate(k as f64 * period / samples as f64, kin, motion))
        .fold(0.0_f64, f64::max);
    let limit = RK4_REAL_STABILITY / fastest;
    if h0 <= limit {
        return Ok(());
    }
    Err(UnstableStep {
        limit,
        message: format!(
            "integrator.maxStepFraction = {step_fraction} gives an internal step of {h0:.4e} s, \
             above the stability limit {limit:.4e} s of the aerodynamic lag states at V0 = \
             {speed} m/s (their fastest decay rate over the flapping cycle is {fastest:.1} 1/s, \
             2U/c times the lag's largest b, U the local air speed of the fastest strip, c = \
             wing.chord); lower integrator.maxStepFraction below {:.4} (the limit times \
             flap.frequency)",
            limit / period
        ),
    })
}

/// An internal step above the lag states' stability limit ([`check_lag_stability`]).
struct UnstableStep {
    /// The stability limit (s).
    limit: f64,
    /// The refusal, with the limit and the largest fraction that works.
    message: String,
}

/// (v, ω) of a motion as one array (m/s, rad/s).
fn motion6(m: &BodyMotion) -> [f64; 6] {
    let (v, w) = (m.velocity, m.rates);
    [v.x, v.y, v.z, w.x, w.y, w.z]
}

/// The body's motion relative to still air.
fn motion_of(b: &RigidBodyState<f64>) -> BodyMotion {
    BodyMotion {
        velocity: b.velocity(),
        rates: b.rates(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::strip::BodyAcceleration;
    use crate::dynamics::eom::accelerations;

    /// With `limit_step_to_stability` the default configuration keeps its grid and warm-up bit
    /// for bit (no note); an unstable fraction (T/4, 25 ms at 10 Hz, against a limit of
    /// 12.9 ms) gets the fewest steps per cycle that are stable, with a note, and one step per
    /// cycle fewer is refused; without the flag T/4 is refused with the limit.
    #[test]
    fn an_unstable_step_is_shortened_when_asked_and_the_default_grid_is_kept() {
        let section = SectionModel::clark_y().unwrap();
        let base = FlightConfig::trimmed_default();
        let limited = |c: &FlightConfig| FlightConfig {
            limit_step_to_stability: true,
            ..c.clone()
        };
        let default = FlightSim::new(base.clone(), section.clone()).unwrap();
        let same = FlightSim::new(limited(&base), section.clone()).unwrap();
        assert_eq!(same.steps_per_cycle(), 100);
        assert_eq!(
            same.internal_step().to_bits(),
            default.internal_step().to_bits()
        );
        assert!(same.step_note().is_none());
        assert_eq!(same.state(), default.state());

        let coarse = FlightConfig {
            step_fraction: 0.25,
            ..base
        };
        let err = FlightSim::new(coarse.clone(), section.clone()).unwrap_err();
        assert!(err.contains("stability limit"), "{err}");
        let sim = FlightSim::new(limited(&coarse), section.clone()).unwrap();
        let n = sim.steps_per_cycle();
        let note = sim.step_note().expect("a note");
        assert!(n > 4, "{n}");
        assert!(
            note.contains("integrator.maxStepFraction = 0.25")
                && note.contains(&format!("{n} per")),
            "{note}"
        );
        assert!(sim.state().lag.iter().all(|x| x.is_finite()));
        // 1/f just above n - 1, so ceil(1/f) = n - 1.
        let fewer = FlightConfig {
            step_fraction: (1.0 + 1e-12) / (n - 1) as f64,
            ..coarse
        };
        let err = FlightSim::new(fewer, section).unwrap_err();
        assert!(err.contains("stability limit"), "{err}");
    }

    /// The limit against RK4's amplification factor for dy/dt = λy (what `grid_step` does to
    /// a lag state, λ = −rate): one grid step at h·rate just inside the limit does not grow
    /// a lag state, 1e-3 beyond it does.
    #[test]
    fn rk4_real_stability_limit_is_the_amplification_factors() {
        let r = |z: f64| 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        assert!(r(-RK4_REAL_STABILITY).abs() <= 1.0);
        assert!(r(-RK4_REAL_STABILITY - 1e-3).abs() > 1.0);
    }

    #[test]
    fn apparent_mass_loop_is_solved_consistently() {
        // The accelerations from (M + A) a = F' must reproduce themselves when the strip loads
        // are evaluated directly at them (the loop's fixed point), to round-off: this checks
        // both that the loads are affine in the accelerations and the assembled solve.
        let mut cfg = FlightConfig::trimmed_default();
        cfg.warm_cycles = 1;
        let sim = FlightSim::new(cfg, SectionModel::flat_plate()).unwrap();
        let mut body = sim.state().body;
        body.rates = [0.4, -0.7, 0.2];
        body.velocity[1] = 0.8;
        for &t in &[0.013, 0.047, 0.081] {
            let s = sim.state();
            let mut dlag = vec![0.0; s.lag.len()];
            let e = sim.evaluate(t, &body, &s.lag, s.controls, false, &mut dlag);
            let [ax, ay, az, px, py, pz] = e.acceleration;
            let acc = BodyAcceleration {
                linear: Vector3::new(ax, ay, az),
                angular: Vector3::new(px, py, pz),
            };
            let p = &sim.config.vehicle;
            let kin = p.kinematics(s.controls[0]);
            let mut d = vec![0.0; sim.theory.n_states()];
            let direct =
                sim.theory
                    .evaluate_accelerating(t, &kin, &motion_of(&body), &acc, &s.lag, &mut d);
            let direct = direct[0] + direct[1];
            let scale = direct.force.norm() + direct.moment.norm();
            assert!((direct.force - e.wings.force).norm() < 1e-12 * scale);
            assert!((direct.moment - e.wings.moment).norm() < 1e-12 * scale);
            assert!((direct.power - e.wings.power).abs() < 1e-12 * direct.power.abs().max(1.0));
            // The rigid-body EOM with these loads as plain external loads gives back `acc`.
            let parts = p.mass_model().parts(&kin.poses(t));
            let g = gravity_body(&body.quaternion(), p.gravity);
            let ext = Wrench::from(&direct) + e.airframe;
            let (vd, wd) = accelerations(&parts, &body.velocity(), &body.rates(), &g, &ext);
            let a_norm = acc.linear.norm() + acc.angular.norm();
            assert!(
                (vd - acc.linear).norm() + (wd - acc.angular).norm() < 1e-10 * a_norm,
                "{vd} {wd} vs {acc:?}"
            );
        }
    }
}
