//! The configuration of a plant run ([`FlightConfig`]): vehicle, wing aerodynamics (strip
//! theory or panel method) and their settings, initial condition, controls, internal step.
//! SI units, rad.

use crate::aero::panel::{Camber, PanelConfig};
use crate::dynamics::{Controls, RigidBodyState, VehicleParams};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which wing aerodynamics drives the plant (`aeroModel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AeroModel {
    /// Modified unsteady strip theory ([`crate::aero::strip`]).
    Strip,
    /// Unsteady vortex-lattice method ([`crate::aero::panel`]); coupling: flight module docs.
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
    /// Threads for the Biot–Savart sums (`panel.threads`; [`PanelConfig::threads`]: the same
    /// bits on any number).
    #[serde(default = "one_thread")]
    pub threads: usize,
    /// Move the (strip-theory estimate of the) wings' apparent mass to the left-hand side of
    /// the rigid-body equations (flight module docs: coupling). Off only to show why it is needed.
    pub apparent_mass_correction: bool,
}

/// The default of [`PanelSettings::threads`] (and of states saved without it): the reference
/// configuration's.
fn one_thread() -> usize {
    PanelConfig::reference().threads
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
            threads: one_thread(),
            apparent_mass_correction: true,
        }
    }
}

impl PanelSettings {
    /// The solver configuration for `vehicle`: PteraSoftware's cores (initial wake core and
    /// bound core 3 % of the chord, ν = 1.5e-5, Squire 1e-4, [`PanelConfig::reference`]), the
    /// vehicle's air density, mirror symmetry while the flight is symmetric, the two roots'
    /// wakes joined ([`PanelConfig::joined_root_wake`]: no free-wake force spikes) and the
    /// Barnes–Hut far wake ([`crate::aero::panel::TREE_THETA`]; `tests/flight_panel.rs`
    /// checks it against direct sums).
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
        c.joined_root_wake = true;
        c.tree_theta = crate::aero::panel::TREE_THETA;
        c.threads = self.threads;
        c
    }
}

/// Strip-theory settings that are plant parameters (the rest of [`StripParams`] follows from
/// the vehicle: density, section, aspect ratio).
///
/// [`StripParams`]: crate::aero::strip::StripParams
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StripSettings {
    /// Strips per wing (`strip.count`).
    pub count: usize,
    /// false: inviscid (`aero.viscous`).
    pub viscous: bool,
    /// Half-width of the stall band (rad, `strip.stallBlend`; [`StripParams::stall_blend`]).
    ///
    /// [`StripParams::stall_blend`]: crate::aero::strip::StripParams::stall_blend
    pub stall_blend: f64,
    /// Which finite-wing strip theory (`strip.model`; [`StripModel`]).
    ///
    /// [`StripModel`]: crate::aero::strip::StripModel
    #[serde(default)]
    pub model: crate::aero::strip::StripModel,
}

impl Default for StripSettings {
    fn default() -> Self {
        Self {
            count: crate::aero::strip::DEFAULT_STRIP_COUNT,
            viscous: true,
            stall_blend: crate::aero::strip::DEFAULT_STALL_BLEND,
            model: crate::aero::strip::StripModel::Classical,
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
    pub controls: Controls<f64>,
    /// Wind at t = 0: the air mass's velocity over the earth, north-east-down (m/s)
    /// (`wind.north`, `wind.east`, `wind.down` when the flight starts). The initial condition
    /// is relative to this air: in free flight the body's velocity over the earth is the
    /// initial airspeed plus the wind.
    #[serde(default)]
    pub wind: [f64; 3],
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
    ///
    /// [`FlightSim::step_note`]: super::FlightSim::step_note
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
    /// The body state at t = 0: level symmetric flight at the initial condition relative to
    /// the air (in the wind tunnel pitched by α, and not rotating). In free flight the body
    /// moves over the earth at that velocity plus the initial [`Self::wind`]; in the wind
    /// tunnel the body's velocity is the stream's, and a wind blows on top of it. The warm-up
    /// puts the body back here.
    pub fn initial_body(&self) -> RigidBodyState<f64> {
        let ic = &self.initial;
        if self.wind_tunnel {
            RigidBodyState::symmetric_flight(ic.altitude, ic.speed, ic.alpha, ic.alpha)
        } else {
            let mut b = RigidBodyState::symmetric_flight(ic.altitude, ic.speed, ic.alpha, ic.theta);
            b.rates[1] = ic.pitch_rate;
            if self.wind != [0.0; 3] {
                let wind = b.body_to_earth().transpose() * Vector3::from(self.wind);
                b.velocity = (b.velocity() + wind).into();
            }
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
            controls: t.controls(),
            wind: [0.0; 3],
            step_fraction: 1.0 / 100.0,
            limit_step_to_stability: false,
            warm_cycles: 20,
            min_speed: 1.0,
        }
    }
}
