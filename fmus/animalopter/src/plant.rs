//! The `Animalopter` plant FMU: the flapping-wing vehicle (paper Sections 2-6) behind the FMI
//! interface of `docs/interface.md`.
//!
//! The variable table below is the complete interface; the physics is [`FlightSim`] (strip
//! theory, 6-DOF with wing inertia, tails), which this file only feeds with parameters and
//! inputs and reads outputs from. The Clark Y section polar is loaded from the FMU's
//! `resources/clarky_polar.csv` at instantiation.

use crate::vehicle::{Vehicle, WingSection, TRIM_FEATHER_AMPLITUDE, TRIM_TAIL_DEFLECTION};
use crate::{model_variables, vehicle_param_list};
use animalopter_fmi::logger::num;
use animalopter_fmi::{
    DefaultExperiment, FmuModel, InstantiateContext, Logger, Phase, Resource, StepResult, Value,
    Values, VarId, Variable, VariableTable,
};
use animalopter_physics::aero::panel::Camber;
use animalopter_physics::aero::polar::{PolarTable, SectionModel};
use animalopter_physics::aero::strip::StripModel as FlightStripModel;
use animalopter_physics::dynamics::Controls;
use animalopter_physics::flight::{
    AeroModel as FlightAero, FlightConfig, FlightError, FlightSim, FlightState, Outputs,
    PanelSettings, StripSettings,
};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

use crate::vehicle::DEG;

animalopter_fmi::fmi_enum! {
    /// The aerodynamic model, as `aeroModel` encodes it.
    pub enum AeroModel: "AeroModel", "Aerodynamic model of the wings" {
        Strip = ("strip", "Modified strip theory (DeLaurier-type, unsteady, with a post-stall branch)"),
        Panel = ("panel", "Unsteady vortex-lattice / panel method with a force-free wake"),
    }
}

animalopter_fmi::fmi_enum! {
    /// The strip theory, as `strip.model` encodes it.
    pub enum StripModel: "StripModel", "Finite-wing strip theory" {
        Classical = ("classical", "Elliptic wing: lift slope 2 pi AR/(AR + 2), Theodorsen lag, flat-plate cross flow past stall"),
        Rectangular = ("rectangular", "Rectangular wing pair: Weissinger's lift slope and spanwise loading, DeLaurier's finite-span lag, the section polar past stall"),
    }
}

impl StripModel {
    /// The encoding of the strip theory's `model`.
    fn of(model: FlightStripModel) -> Self {
        match model {
            FlightStripModel::Classical => Self::Classical,
            FlightStripModel::Rectangular => Self::Rectangular,
        }
    }
}

impl AeroModel {
    /// The encoding of the flight's `model`.
    fn of(model: FlightAero) -> Self {
        match model {
            FlightAero::Strip => Self::Strip,
            FlightAero::Panel => Self::Panel,
        }
    }
}

fn r(name: &'static str, description: &'static str) -> Variable {
    Variable::real(name, description)
}

/// The (right wing's) feathering angle: direct feedthrough from γ0 and Δ alone (kinematics).
const FROM_FEATHER: &[PlantVar] = &[PlantVar::FeatherAmplitude, PlantVar::FeatherDifferential];
/// The wind inputs.
const WIND: [PlantVar; 3] = [PlantVar::WindNorth, PlantVar::WindEast, PlantVar::WindDown];
/// The air data: the wind acts instantly (a gust changes the velocity relative to the air,
/// not the body's over the earth). The velocity over the earth too, but only before the
/// first step, while the initial flight state follows the inputs (it is relative to the air).
const FROM_WIND: &[PlantVar] = &WIND;
/// The longitudinal loads, coefficients, power and specific force: γ0 and δ_H both act
/// instantly (the wings' loads include their apparent mass at the body's accelerations, which
/// the tail's load changes), the wind too, and before the first step the cycle means too (the
/// warm-up follows the inputs, `docs/flight.md`).
const FROM_INPUTS: &[PlantVar] = &[
    PlantVar::FeatherAmplitude,
    PlantVar::TailDeflection,
    PlantVar::RudderDeflection,
    PlantVar::FeatherDifferential,
    PlantVar::WindNorth,
    PlantVar::WindEast,
    PlantVar::WindDown,
];
/// The state: no direct feedthrough, it changes only by integration.
const NONE: &[PlantVar] = &[];
/// What the initial velocity over the earth and relative to the air depend on: the initial
/// condition (relative to the air), the initial wind and whether the body is held in the wind
/// tunnel (where the wind blows across the stream, not into the initial condition).
const INITIAL_VELOCITY: &[PlantVar] = &[
    PlantVar::V0,
    PlantVar::Alpha0,
    PlantVar::Theta0,
    PlantVar::WindTunnel,
    PlantVar::WindNorth,
    PlantVar::WindEast,
    PlantVar::WindDown,
];
/// The initial side velocity over the earth and sideslip: the body starts wings level,
/// heading north, with no sideslip relative to the air, so only the east wind and the wind
/// tunnel reach them (and the airspeed the sideslip's).
const INITIAL_SIDE_VELOCITY: &[PlantVar] = &[
    PlantVar::WindTunnel,
    PlantVar::WindNorth,
    PlantVar::WindEast,
    PlantVar::WindDown,
];
const INITIAL_SIDESLIP: &[PlantVar] = &[
    PlantVar::V0,
    PlantVar::Alpha0,
    PlantVar::WindTunnel,
    PlantVar::WindNorth,
    PlantVar::WindEast,
    PlantVar::WindDown,
];
/// The knowns the initial loads, coefficients and specific force do not depend on: the
/// altitude (flat earth, uniform air), the wake length (the warm-up grows one cycle of wake),
/// the panel method's threads (the same bits on any number) and the thickness (one polar). Every other known enters through the warm-up (a wind
/// across the wind tunnel's stream loads the fin; in free flight the roll and yaw inertias
/// take part once a gust has made the flow asymmetric).
const LOADS_INDEPENDENT_OF: &[PlantVar] = &[
    PlantVar::Altitude0,
    PlantVar::FollowControls,
    PlantVar::PanelWakeCycles,
    PlantVar::PanelThreads,
    PlantVar::WingThickness,
];

/// The library's default flight ([`FlightConfig::trimmed_default`]): the start value of each
/// parameter that sets one of its fields is that field ([`start`]), as the vehicle parameters'
/// are the default vehicle's (`crate::vehicle`), so each default is written once.
fn default_config() -> FlightConfig {
    FlightConfig::trimmed_default()
}

/// A field of [`FlightConfig`] that a parameter sets.
enum Slot<'a> {
    Real(&'a mut f64),
    /// A count (an FMI Integer).
    Count(&'a mut usize),
    Flag(&'a mut bool),
}

impl PlantVar {
    /// The field of `c` this parameter sets: the one place that pairs the plant's flight
    /// parameters with the configuration, for their start values ([`start`]) and for reading
    /// them back ([`config_of`]). `None` for every other variable (the vehicle parameters go
    /// through [`crate::vehicle::VehicleParam::slot`]; `aeroModel` and `wing.section` are
    /// enumerations that [`config_of`] reads).
    fn slot(self, c: &mut FlightConfig) -> Option<Slot<'_>> {
        use PlantVar::*;
        use Slot::*;
        Some(match self {
            WindTunnel => Flag(&mut c.wind_tunnel),
            V0 => Real(&mut c.initial.speed),
            Alpha0 => Real(&mut c.initial.alpha),
            Theta0 => Real(&mut c.initial.theta),
            Q0 => Real(&mut c.initial.pitch_rate),
            Altitude0 => Real(&mut c.initial.altitude),
            AeroViscous => Flag(&mut c.strip.viscous),
            StripCount => Count(&mut c.strip.count),
            StripStallBlend => Real(&mut c.strip.stall_blend),
            PanelChordwise => Count(&mut c.panel.chordwise),
            PanelSpanwise => Count(&mut c.panel.spanwise),
            PanelStepsPerCycle => Count(&mut c.panel.steps_per_cycle),
            PanelWakeCycles => Count(&mut c.panel.wake_cycles),
            PanelFreeWake => Flag(&mut c.panel.free_wake),
            PanelThreads => Count(&mut c.panel.threads),
            IntegratorMaxStepFraction => Real(&mut c.step_fraction),
            _ => return None,
        })
    }
}

/// The start value of a flight parameter: its field of the default flight.
fn start(v: PlantVar) -> Value {
    let mut c = default_config();
    match v.slot(&mut c) {
        Some(Slot::Real(x)) => Value::Real(*x),
        Some(Slot::Count(n)) => Value::Integer(*n as i32),
        Some(Slot::Flag(b)) => Value::Boolean(*b),
        None => panic!("{v:?} sets no field of the flight configuration"),
    }
}

vehicle_param_list!(model_variables! {
    /// The plant's variables; value reference = position.
    pub enum PlantVar {
        // Inputs: the controls. Start values are the (provisional) trim.
        FeatherAmplitude => r("featherAmplitude", "gamma0, feathering amplitude (control)").input(TRIM_FEATHER_AMPLITUDE).angle().range(0.0, 45.0 * DEG),
        TailDeflection => r("tailDeflection", "delta_H, horizontal tail (elevator) deflection, positive trailing edge down (control)").input(TRIM_TAIL_DEFLECTION).angle().range(-30.0 * DEG, 30.0 * DEG),
        // Inputs: the lateral controls (zero: symmetric flight stays exactly symmetric).
        RudderDeflection => r("rudderDeflection", "delta_r, rudder deflection on the fin, positive trailing edge left: a side force to the right on the fin, a yaw to the left (control)").input(0.0).angle().range(-30.0 * DEG, 30.0 * DEG),
        FeatherDifferential => r("featherDifferential", "Delta, differential feathering: the right wing feathers with amplitude featherAmplitude + Delta/2, the left with featherAmplitude - Delta/2; positive rolls to the left (control)").input(0.0).angle().range(-30.0 * DEG, 30.0 * DEG),
        // Inputs: the wind, uniform over the vehicle (connect the Atmosphere FMU's outputs).
        WindNorth => r("wind.north", "Wind: velocity of the air mass over the earth, north component. The initial condition (V0, alpha0) is relative to the air at the start").input(0.0).unit("m/s").range(-60.0, 60.0),
        WindEast => r("wind.east", "Wind: velocity of the air mass over the earth, east component").input(0.0).unit("m/s").range(-60.0, 60.0),
        WindDown => r("wind.down", "Wind: velocity of the air mass over the earth, down component (an updraft is negative)").input(0.0).unit("m/s").range(-60.0, 60.0),

        // Configuration and initial state.
        AeroModel => Variable::enumeration::<self::AeroModel>("aeroModel", "Aerodynamic model: strip (modified strip theory) or panel (unsteady vortex lattice)").parameter(self::AeroModel::of(default_config().aero_model)),
        WindTunnel => Variable::boolean("windTunnel", "true: the body is held fixed in a uniform stream (the paper's wind-tunnel experiment); false: free flight").parameter(start(PlantVar::WindTunnel)),
        V0 => r("V0", "Initial airspeed in free flight; stream speed in the wind tunnel (default: the periodic trim at 10 m/s)").parameter(start(PlantVar::V0)).unit("m/s").range(0.1, 60.0),
        Alpha0 => r("alpha0", "Initial angle of attack; in the wind tunnel, the body's incidence to the stream").parameter(start(PlantVar::Alpha0)).angle().range(-90.0 * DEG, 90.0 * DEG),
        Theta0 => r("theta0", "Initial pitch angle (free flight)").parameter(start(PlantVar::Theta0)).angle().range(-90.0 * DEG, 90.0 * DEG),
        Q0 => r("q0", "Initial pitch rate Q (free flight; the periodic trim's value at t = 0)").parameter(start(PlantVar::Q0)).rate().range(-100.0, 100.0),
        Altitude0 => r("altitude0", "Initial altitude above the flat earth").parameter(start(PlantVar::Altitude0)).unit("m").range(-1.0e4, 1.0e5),
        FollowControls => Variable::boolean("init.followControls", "true: controls set between fmi2ExitInitializationMode and the first step fly the warm-up again, so the flight does not depend on when the master passes them. false: the warm-up keeps the controls held at fmi2ExitInitializationMode").parameter(true),

        // Aerodynamic model options.
        AeroViscous => Variable::boolean("aero.viscous", "false: inviscid (no friction drag, no stall branch, full leading-edge suction), for comparison with potential-flow references").parameter(start(PlantVar::AeroViscous)),
        StripCount => Variable::integer("strip.count", "Strips per wing (strip theory)").parameter(start(PlantVar::StripCount)).range(1.0, 500.0),
        StripModel => Variable::enumeration::<self::StripModel>("strip.model", "Finite-wing strip theory: classical (elliptic wing, 13 % above the panel method's mean lift at the paper's case) or rectangular (the wing pair's own planform, within 1 % of it); the controller's internal model is classical").parameter(self::StripModel::of(default_config().strip.model)),
        StripStallBlend => r("strip.stallBlend", "Half-width of the stall band: within this angle of either static stall angle a strip's loads blend smoothly from attached to DeLaurier's separated flow. 0 gives his sharp switch").parameter(start(PlantVar::StripStallBlend)).angle().range(0.0, 10.0 * DEG),
        PanelChordwise => Variable::integer("panel.chordwise", "Chordwise panels per wing (panel method, uniform spacing)").parameter(start(PlantVar::PanelChordwise)).range(1.0, 50.0),
        PanelSpanwise => Variable::integer("panel.spanwise", "Spanwise panels per wing (panel method, uniform spacing)").parameter(start(PlantVar::PanelSpanwise)).range(1.0, 200.0),
        PanelStepsPerCycle => Variable::integer("panel.stepsPerCycle", "Panel-method time steps per flapping cycle").parameter(start(PlantVar::PanelStepsPerCycle)).range(8.0, 5000.0),
        PanelWakeCycles => Variable::integer("panel.wakeCycles", "Wake kept for this many flapping cycles behind the trailing edge; 0 keeps it all").parameter(start(PlantVar::PanelWakeCycles)).range(0.0, 1000.0),
        PanelFreeWake => Variable::boolean("panel.freeWake", "true: force-free wake convected with the local velocity; false: wake convected with the free stream only (prescribed), cheaper").parameter(start(PlantVar::PanelFreeWake)),
        PanelThreads => Variable::integer("panel.threads", "Threads for the panel method's Biot-Savart sums; the results are the same bits on any number").parameter(start(PlantVar::PanelThreads)).range(1.0, 64.0),
        IntegratorMaxStepFraction => r("integrator.maxStepFraction", "Largest internal integration step as a fraction of the flapping period. A step above the RK4 stability limit of the aerodynamic lag states is shortened to that limit, with a warning in the log").parameter(start(PlantVar::IntegratorMaxStepFraction)).dimensionless().range(1e-4, 0.25),

        // Outputs: flight state (no direct feedthrough).
        V => r("V", "Airspeed: speed of O relative to the air").output(FROM_WIND).unit("m/s").initially(INITIAL_VELOCITY),
        Alpha => r("alpha", "Angle of attack atan2(w_a, u_a) of the velocity relative to the air").output(FROM_WIND).angle().initially(INITIAL_VELOCITY),
        Beta => r("beta", "Sideslip angle asin(v_a / V) of the velocity relative to the air").output(FROM_WIND).angle().initially(INITIAL_SIDESLIP),
        U => r("u", "Velocity of O over the earth, body x component (forward)").output(FROM_WIND).unit("m/s").initially(INITIAL_VELOCITY),
        Vb => r("v", "Velocity of O over the earth, body y component (right)").output(FROM_WIND).unit("m/s").initially(INITIAL_SIDE_VELOCITY),
        W => r("w", "Velocity of O over the earth, body z component (down)").output(FROM_WIND).unit("m/s").initially(INITIAL_VELOCITY),
        P => r("p", "Roll rate P (body x)").output(NONE).rate().initially(NONE),
        Q => r("q", "Pitch rate Q (body y)").output(NONE).rate().initially(&[PlantVar::Q0, PlantVar::WindTunnel]),
        R => r("r", "Yaw rate R (body z)").output(NONE).rate().initially(NONE),
        Phi => r("phi", "Roll angle (Euler 3-2-1)").output(NONE).angle().initially(NONE),
        Theta => r("theta", "Pitch angle (Euler 3-2-1)").output(NONE).angle().initially(&[PlantVar::Alpha0, PlantVar::Theta0, PlantVar::WindTunnel]),
        Psi => r("psi", "Yaw angle (Euler 3-2-1)").output(NONE).angle().initially(NONE),
        X => r("x", "Position north over the flat earth").output(NONE).unit("m").initially(NONE),
        Y => r("y", "Position east over the flat earth").output(NONE).unit("m").initially(NONE),
        Altitude => r("altitude", "Altitude (-z of the north-east-down earth frame)").output(NONE).unit("m").initially(&[PlantVar::Altitude0]),
        GroundSpeed => r("groundSpeed", "Horizontal speed of O over the earth (0 in the wind tunnel)").output(FROM_WIND).unit("m/s").initially(INITIAL_VELOCITY),
        FlightPathAngle => r("flightPathAngle", "Flight-path angle over the earth, atan2(climbRate, groundSpeed)").output(FROM_WIND).angle().initially(INITIAL_VELOCITY),
        ClimbRate => r("climbRate", "Rate of climb over the earth (0 in the wind tunnel)").output(FROM_WIND).unit("m/s").initially(INITIAL_VELOCITY),
        FlapAngle => r("flapAngle", "delta(t), flapping angle of the right wing, positive tip up").output(NONE).angle()
            .initially(NONE),
        FeatherAngle => r("featherAngle", "gamma(t), feathering angle of the right wing, positive leading edge up").output(FROM_FEATHER).angle()
            .initially(&[PlantVar::FeatherAmplitude, PlantVar::FeatherDifferential, PlantVar::FeatherMean, PlantVar::FeatherPhase]),

        // Outputs: loads.
        CL => r("CL", "Instantaneous lift coefficient of both wings (S = 2 wing.span wing.chord, dynamic pressure rho V^2 / 2)").output(FROM_INPUTS).dimensionless().initially_all_but(LOADS_INDEPENDENT_OF),
        CD => r("CD", "Instantaneous drag coefficient of both wings, positive drag (thrust is negative)").output(FROM_INPUTS).dimensionless().initially_all_but(LOADS_INDEPENDENT_OF),
        Cm => r("Cm", "Instantaneous pitching-moment coefficient of both wings about O, reference length wing.chord").output(FROM_INPUTS).dimensionless().initially_all_but(LOADS_INDEPENDENT_OF),
        CLMean => r("CL_mean", "CL averaged over the last complete flapping cycle").output(FROM_INPUTS).dimensionless().initially_all_but(LOADS_INDEPENDENT_OF),
        CDMean => r("CD_mean", "CD averaged over the last complete flapping cycle").output(FROM_INPUTS).dimensionless().initially_all_but(LOADS_INDEPENDENT_OF),
        Fx => r("Fx", "Total aerodynamic force, body x").output(FROM_INPUTS).unit("N").initially_all_but(LOADS_INDEPENDENT_OF),
        Fy => r("Fy", "Total aerodynamic force, body y").output(FROM_INPUTS).unit("N").initially_all_but(LOADS_INDEPENDENT_OF),
        Fz => r("Fz", "Total aerodynamic force, body z").output(FROM_INPUTS).unit("N").initially_all_but(LOADS_INDEPENDENT_OF),
        Mx => r("Mx", "Total aerodynamic moment about O, body x").output(FROM_INPUTS).unit("N.m").initially_all_but(LOADS_INDEPENDENT_OF),
        My => r("My", "Total aerodynamic moment about O, body y").output(FROM_INPUTS).unit("N.m").initially_all_but(LOADS_INDEPENDENT_OF),
        Mz => r("Mz", "Total aerodynamic moment about O, body z").output(FROM_INPUTS).unit("N.m").initially_all_but(LOADS_INDEPENDENT_OF),
        Power => r("power", "Mechanical power the wings' actuators deliver (aerodynamic + inertial)").output(FROM_INPUTS).unit("W").initially_all_but(LOADS_INDEPENDENT_OF),

        // Outputs: sensors.
        AccelX => r("accel.x", "Specific force at O, body x: what an accelerometer fixed at O reads (acceleration over the earth minus gravity; -g in the wind tunnel)").output(FROM_INPUTS).unit("m/s2").initially_all_but(LOADS_INDEPENDENT_OF),
        AccelY => r("accel.y", "Specific force at O, body y").output(FROM_INPUTS).unit("m/s2").initially_all_but(LOADS_INDEPENDENT_OF),
        AccelZ => r("accel.z", "Specific force at O, body z (about -9.81 m/s2 in level flight)").output(FROM_INPUTS).unit("m/s2").initially_all_but(LOADS_INDEPENDENT_OF),
        // ...followed by the shared vehicle parameters (wing.*, flap.*, feather.*, air.density,
        // gravity, body.*, tail.*), appended by `model_variables!`.
    }
});

/// The plant model: the vehicle and section data fixed at instantiation and initialization,
/// and the flight simulation that evolves.
#[derive(Clone, Debug)]
pub struct Plant {
    /// The Clark Y section derived from `resources/clarky_polar.csv` (`None` without a
    /// resource location: only `wing.section = flatPlate` can run then).
    clark_y: Option<SectionModel>,
    /// The simulation, built from the parameters (at the latest in ExitInitializationMode).
    sim: Option<FlightSim>,
    /// The wing section `sim` was built with.
    section: WingSection,
    /// Flapping cycles completed (events in `logEvents`).
    cycles: u64,
}

/// What a serialized FMU state holds: everything the simulation needs to continue
/// bit-identically (the configuration rebuilds the strip theory without a warm-up).
#[derive(Serialize, Deserialize)]
struct Snapshot {
    clark_y: Option<SectionModel>,
    sim: Option<(FlightConfig, FlightState)>,
    section: WingSection,
    cycles: u64,
}

impl Serialize for Plant {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Snapshot {
            clark_y: self.clark_y.clone(),
            sim: self
                .sim
                .as_ref()
                .map(|sim| (sim.config().clone(), sim.state().clone())),
            section: self.section,
            cycles: self.cycles,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Plant {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let snap = Snapshot::deserialize(d)?;
        let clark_y = snap.clark_y;
        let sim = match snap.sim {
            None => None,
            Some((config, state)) => {
                let section =
                    section_for(clark_y.as_ref(), snap.section).map_err(D::Error::custom)?;
                // The state replaces whatever the warm-up would compute: skip it.
                let mut sim = FlightSim::new(
                    FlightConfig {
                        warm_cycles: 0,
                        panel: PanelSettings {
                            warm_cycles: 0,
                            ..config.panel
                        },
                        ..config
                    },
                    section,
                )
                .map_err(D::Error::custom)?;
                sim.set_state(state).map_err(D::Error::custom)?;
                Some(sim)
            }
        };
        Ok(Plant {
            clark_y,
            sim,
            section: snap.section,
            cycles: snap.cycles,
        })
    }
}

/// The section model a configuration asks for.
fn section_for(
    clark_y: Option<&SectionModel>,
    section: WingSection,
) -> Result<SectionModel, String> {
    match section {
        WingSection::FlatPlate => Ok(SectionModel::flat_plate()),
        WingSection::ClarkY => clark_y.cloned().ok_or_else(|| {
            "wing.section = clarkY needs the Clark Y polar from the FMU's resources/, but the \
             master gave no resource location; pass fmuResourceLocation or set wing.section = \
             flatPlate"
                .to_string()
        }),
    }
}

/// The controls the master set (`featherAmplitude`, `tailDeflection`, `rudderDeflection`,
/// `featherDifferential`).
fn controls_of(values: &Values) -> Controls<f64> {
    Controls::new(
        values.real(PlantVar::FeatherAmplitude),
        values.real(PlantVar::TailDeflection),
    )
    .with_lateral(
        values.real(PlantVar::RudderDeflection),
        values.real(PlantVar::FeatherDifferential),
    )
}

/// The wind the master set (`wind.north`, `wind.east`, `wind.down`; m/s).
fn wind_of(values: &Values) -> [f64; 3] {
    WIND.map(|v| values.real(v))
}

/// The flight configuration the parameters and inputs describe.
fn config_of(values: &Values) -> (FlightConfig, WingSection) {
    use PlantVar::*;
    let vehicle = Vehicle::from_values(Plant::table(), values);
    let mut config = FlightConfig {
        vehicle: vehicle.params,
        aero_model: match values.item(AeroModel) {
            Some(self::AeroModel::Panel) => FlightAero::Panel,
            Some(self::AeroModel::Strip) | None => FlightAero::Strip,
        },
        strip: StripSettings {
            model: match values.item(StripModel) {
                Some(self::StripModel::Rectangular) => FlightStripModel::Rectangular,
                Some(self::StripModel::Classical) | None => FlightStripModel::Classical,
            },
            ..default_config().strip
        },
        controls: controls_of(values),
        wind: wind_of(values),
        // A step above the lag states' stability limit is shortened to it (and logged).
        limit_step_to_stability: true,
        panel: PanelSettings {
            camber: match vehicle.section {
                crate::vehicle::WingSection::ClarkY => Camber::ClarkY,
                crate::vehicle::WingSection::FlatPlate => Camber::Flat,
            },
            ..PanelSettings::default()
        },
        ..default_config()
    };
    for &v in PlantVar::all() {
        match v.slot(&mut config) {
            Some(Slot::Real(x)) => *x = values.real(v),
            // The declared ranges keep counts positive (strip.count at least 1).
            Some(Slot::Count(n)) => *n = values.integer(v).max(0) as usize,
            Some(Slot::Flag(b)) => *b = values.boolean(v),
            None => {}
        }
    }
    (config, vehicle.section)
}

impl Plant {
    /// The variable table.
    pub fn table() -> &'static VariableTable {
        static TABLE: OnceLock<VariableTable> = OnceLock::new();
        TABLE.get_or_init(VariableTable::new::<PlantVar>)
    }

    /// The simulation, if built.
    pub fn sim(&self) -> Option<&FlightSim> {
        self.sim.as_ref()
    }

    /// Builds the simulation for `values` unless the current one already has that
    /// configuration (masters read outputs in initialization mode after every set).
    fn ensure_sim(&mut self, values: &Values) -> Result<&mut FlightSim, String> {
        let (config, section) = config_of(values);
        let stale = match &self.sim {
            Some(sim) => *sim.config() != config || self.section != section,
            None => true,
        };
        if stale {
            self.sim = None;
            let model = section_for(self.clark_y.as_ref(), section)?;
            self.sim = Some(FlightSim::new(config, model)?);
            self.section = section;
        }
        Ok(self.sim.as_mut().expect("built above"))
    }

    /// Until the first step the flight's initial state (the warm-up of the lag states and the
    /// cycle means, `docs/flight.md`, and the initial velocity over the earth, which carries
    /// the wind) is that of the inputs the plant holds: if the controls or the wind differ
    /// from those it was built with, it is built again from them (same parameters), so a
    /// master that sets the inputs after ExitInitializationMode starts the flight the one
    /// that sets them before does, bit for bit. `init.followControls = false` turns this off,
    /// for a master that writes placeholder controls before its first step (fmpy's SSP player
    /// writes zeros). `Ok(true)` if it was built again; on `Err` the previous state stays.
    fn follow_controls_until_the_first_step(&mut self, values: &Values) -> Result<bool, String> {
        use PlantVar::*;
        if !values.boolean(FollowControls) {
            return Ok(false);
        }
        let (held, wind) = (controls_of(values), wind_of(values));
        match &self.sim {
            Some(sim)
                if sim.time() == 0.0
                    && (sim.config().controls != held || sim.config().wind != wind) => {}
            _ => return Ok(false),
        }
        let (config, section) = config_of(values);
        let model = section_for(self.clark_y.as_ref(), section)?;
        self.sim = Some(FlightSim::new(config, model)?);
        self.section = section;
        Ok(true)
    }
}

/// One output of the table with the [`Outputs`] quantity it shows.
#[derive(Clone, Copy, Debug)]
struct OutputSlot {
    /// The output's value reference.
    vr: u32,
    /// Its index in [`Outputs::values`].
    index: usize,
    /// Whether the body state alone gives it ([`Outputs::FROM_BODY`]).
    from_body: bool,
}

/// The table's outputs, each paired by name with the physics' quantity of the same name: the
/// outputs are declared once in the physics ([`Outputs`]), and the table gives them their FMI
/// description, unit and dependencies. Every output of the table has its quantity and every
/// quantity but `time` (the FMI time itself) its output; the tests check both.
fn output_slots() -> &'static [OutputSlot] {
    static SLOTS: OnceLock<Vec<OutputSlot>> = OnceLock::new();
    SLOTS.get_or_init(|| {
        let table = Plant::table();
        Outputs::NAMES
            .iter()
            .enumerate()
            .filter_map(|(index, name)| {
                let v = table.by_name(name)?;
                Some(OutputSlot {
                    vr: v.vr,
                    index,
                    from_body: Outputs::FROM_BODY[index],
                })
            })
            .collect()
    })
}

/// Writes the outputs in `o` that `keep` selects into `values`.
fn write_outputs(o: &Outputs, values: &mut Values, keep: impl Fn(&OutputSlot) -> bool) {
    let x = o.values();
    for slot in output_slots().iter().filter(|s| keep(s)) {
        values.set(slot.vr, Value::Real(x[slot.index]));
    }
}

impl FmuModel for Plant {
    const MODEL_IDENTIFIER: &'static str = "Animalopter";
    const MODEL_NAME: &'static str = "Animalopter";
    const DESCRIPTION: &'static str =
        "Flapping-wing micro air vehicle (animalopter): rigid flapping and feathering wings, strip theory or panel method, 6-DOF flight";
    const RESOURCES: &'static [Resource] =
        &crate::vehicle::resources(include_bytes!("../resources/README.txt"));
    const DOCUMENTATION: &'static str = "<p>The plant of the animalopter study: a micro air vehicle with two rigid wings \
that flap about hinge lines along the body x-axis (&delta;(t) = &delta;<sub>0</sub> sin &omega;t) and feather about their span axes \
(&gamma;(t) = &gamma;<sub>m</sub> + &gamma;<sub>0</sub> sin(&omega;t + &lambda;)). The wing loads come from a modified strip theory \
or an unsteady panel method (parameter <code>aeroModel</code>); the vehicle moves in six degrees of freedom (Newton-Euler about the \
hinge midpoint O, with the moving wings' static moments and inertia), or is held fixed in a uniform stream (<code>windTunnel</code>, \
the paper's wind-tunnel experiment).</p>\n<p>It implements M. Lasek, J. Pietrucha, K. Sibilski, M. Z&#322;ocka, <em>A study of flight \
dynamics and automatic control of an animalopter</em>. Body axes: x forward, y right, z down; SI units, angles in rad (shown in deg). \
The inputs <code>featherAmplitude</code> and <code>tailDeflection</code> are the controls; connect them to the outputs of the \
<code>NidController</code> FMU, and its inputs to <code>V</code>, <code>alpha</code>, <code>theta</code>, <code>q</code>, \
<code>altitude</code>. The inputs <code>rudderDeflection</code> (on the fin, positive trailing edge left: a yaw to the left) and \
<code>featherDifferential</code> (the right wing feathers with <code>featherAmplitude</code> + &Delta;/2, the left with \
<code>featherAmplitude</code> - &Delta;/2: positive rolls left) are the lateral controls, for a lateral loop of your own. The inputs <code>wind.north</code>, <code>wind.east</code>, <code>wind.down</code> are the air mass's \
velocity over the earth (uniform, held over a step): the air data <code>V</code>, <code>alpha</code>, <code>beta</code> are relative to \
the air, <code>groundSpeed</code>, <code>flightPathAngle</code>, <code>climbRate</code> and the position over the earth, and \
<code>accel.x</code>, <code>accel.y</code>, <code>accel.z</code> read the specific force at O. The defaults are a 55.5 g vehicle flapping at 10 Hz through &plusmn;30 deg, trimmed in level flight at \
10 m/s; for the paper's wind-tunnel case set <code>windTunnel = true</code>, <code>flap.frequency = 5</code>, \
<code>flap.amplitude = 20 deg</code>.</p>";

    fn variables() -> &'static VariableTable {
        Self::table()
    }

    fn guid() -> String {
        animalopter_fmi::cached_guid!()
    }

    fn default_experiment() -> DefaultExperiment {
        // 1 ms resolves the 10 Hz flapping cycle with 100 points.
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 2.0,
            step_size: 1e-3,
            tolerance: None,
        }
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let clark_y = match &ctx.resources {
            Some(dir) => {
                let table = PolarTable::load(&dir.join("clarky_polar.csv"))?;
                Some(SectionModel::from_table(&table).map_err(|e| {
                    format!("resources/clarky_polar.csv is not a usable polar: {e}")
                })?)
            }
            None => {
                ctx.logger.warning(
                    "no fmuResourceLocation: the Clark Y polar cannot be loaded, only \
                     wing.section = flatPlate will initialize",
                );
                None
            }
        };
        Ok(Plant {
            clark_y,
            sim: None,
            section: WingSection::ClarkY,
            cycles: 0,
        })
    }

    fn exit_initialization(
        &mut self,
        _t: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), String> {
        self.cycles = 0;
        let sim = self.ensure_sim(values)?;
        if let Some(note) = sim.step_note() {
            log.warning(note);
        }
        log.event(&format!(
            "initialized: {} strips per wing, internal step {:.3e} s ({} per flapping cycle)",
            sim.config().strip.count,
            sim.internal_step(),
            sim.steps_per_cycle()
        ));
        Ok(())
    }

    fn calculate_outputs(&mut self, phase: Phase, _t: f64, values: &mut Values) {
        use PlantVar::*;
        let sim = match phase {
            // Outputs with initial="calculated" are read before ExitInitializationMode: from
            // the simulation the parameters as they are now describe (built once per change).
            Phase::Initialization => match self.ensure_sim(values) {
                Ok(sim) => sim,
                // ExitInitializationMode will report why; until then show the initial
                // condition and no loads rather than anything made up.
                Err(_) => {
                    let (v0, a0) = (values.real(V0), values.real(Alpha0));
                    values.set_real(V, v0);
                    values.set_real(Alpha, a0);
                    values.set_real(U, v0 * a0.cos());
                    values.set_real(W, v0 * a0.sin());
                    values.set_real(Theta, values.real(Theta0));
                    values.set_real(Altitude, values.real(Altitude0));
                    return;
                }
            },
            Phase::Simulation => {
                // A failure to build it again is reported by the next step.
                let _ = self.follow_controls_until_the_first_step(values);
                match self.sim.as_mut() {
                    Some(sim) => sim,
                    None => return,
                }
            }
        };
        sim.set_controls(controls_of(values));
        sim.set_wind(wind_of(values));
        write_outputs(&sim.outputs(), values, |_| true);
    }

    /// In initialization mode a get of body outputs alone (what a master reads to start a
    /// controller: V, α, θ, q, altitude) is answered from the initial condition, without
    /// building the simulation: the warm-up puts the body back at its initial state, so these
    /// are the values the full calculation gives, bit for bit, and the master that sets the
    /// controller's first controls next costs one warm-up, not two.
    fn calculate_only(&mut self, phase: Phase, _t: f64, values: &mut Values, vrs: &[u32]) -> bool {
        if phase != Phase::Initialization
            || !vrs
                .iter()
                .all(|&vr| output_slots().iter().any(|s| s.vr == vr && s.from_body))
        {
            return false;
        }
        let (config, _) = config_of(values);
        if config.initial.speed.is_nan() || config.initial.speed <= 0.0 {
            // The full calculation shows the initial condition as set (ExitInitializationMode
            // will refuse it).
            return false;
        }
        let o = Outputs::of_body(
            0.0,
            &config.initial_body(),
            &config.wind,
            config.wind_tunnel,
        );
        write_outputs(&o, values, |s| s.from_body);
        true
    }

    fn do_step(&mut self, t: f64, h: f64, values: &Values, log: &Logger) -> StepResult {
        use PlantVar::*;
        match self.follow_controls_until_the_first_step(values) {
            Ok(false) => {}
            Ok(true) => {
                let sim = self.sim.as_ref().expect("built");
                if let Some(note) = sim.step_note() {
                    log.warning(note);
                }
                let [n, e, d] = wind_of(values).map(num);
                log.event(&format!(
                    "initial flight state built again for the inputs set after \
                     initialization: featherAmplitude = {}, tailDeflection = {}, wind (north, \
                     east, down) = ({n}, {e}, {d}) m/s",
                    num(values.real(FeatherAmplitude)),
                    num(values.real(TailDeflection))
                ));
            }
            Err(e) => return StepResult::Error(e),
        }
        let Some(sim) = self.sim.as_mut() else {
            return StepResult::Error("the simulation was not initialized".into());
        };
        sim.set_controls(controls_of(values));
        sim.set_wind(wind_of(values));
        if let Err(e) = sim.advance(h) {
            // The layer restores the state of the step's start and tells the master the flight
            // is over.
            return end_of_flight(&e, sim.config().min_speed);
        }
        let cycles = (sim.time() * sim.config().vehicle.wing.frequency + 1e-9).floor() as u64;
        if cycles > self.cycles {
            self.cycles = cycles;
            let o = sim.outputs();
            log.event(&format!(
                "flapping cycle {cycles} completed at t = {} s: CL_mean {:.4}, CD_mean {:.4}",
                num(t + h),
                o.CL_mean,
                o.CD_mean
            ));
        }
        StepResult::Ok
    }

    /// A step changes the simulation's state, its inputs (controls and wind) and the cycle
    /// count only; the configuration, the strip theory and the polar are fixed after
    /// initialization. A failed [`FlightSim::advance`] already leaves the state as it found
    /// it, so the checkpoint is the inputs before the step and the cycle count: no copy of the
    /// state at every communication point.
    type Checkpoint = (Option<(Controls<f64>, [f64; 3])>, u64);

    fn checkpoint(&self) -> Self::Checkpoint {
        let inputs = self
            .sim
            .as_ref()
            .map(|s| (s.state().controls, s.state().wind));
        (inputs, self.cycles)
    }

    fn restore(&mut self, (inputs, cycles): Self::Checkpoint) {
        if let (Some(sim), Some((controls, wind))) = (self.sim.as_mut(), inputs) {
            sim.set_controls(controls);
            sim.set_wind(wind);
        }
        self.cycles = cycles;
    }
}

/// A failed [`FlightSim::advance`] as the outcome of an FMI step, its reason with clean
/// numbers. A ground impact and an airspeed below `min_speed` are the physical end of the
/// flight; a non-finite state or output is a divergence that no shorter communication step
/// avoids (the internal steps lie on a grid of their own): both end the simulation
/// ([`StepResult::Terminate`]). A bad step size cannot come from the layer, which refuses it
/// first.
fn end_of_flight(e: &FlightError, min_speed: f64) -> StepResult {
    match *e {
        FlightError::GroundImpact { time } => StepResult::Terminate(format!(
            "ground impact (altitude < 0) at t = {} s",
            num(time)
        )),
        FlightError::Stall { time, speed } => StepResult::Terminate(format!(
            "airspeed {} m/s below the minimum {} m/s at t = {} s: the vehicle departed",
            num(speed),
            num(min_speed),
            num(time)
        )),
        FlightError::NonFinite { time } => StepResult::Terminate(format!(
            "numerical divergence: non-finite state at t = {} s",
            num(time)
        )),
        FlightError::NonFiniteOutput { time } => StepResult::Terminate(format!(
            "numerical divergence: non-finite output at t = {} s (the state is finite)",
            num(time)
        )),
        FlightError::BadStep(_) => StepResult::Error(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use animalopter_fmi::{Causality, VarId};

    #[test]
    fn the_table_is_valid_fmi() {
        Plant::table()
            .validate()
            .unwrap_or_else(|p| panic!("{}", p.join("\n")));
    }

    /// The start values describe the library's default flight, field for field and bit for
    /// bit (the plant shortens a step above the stability limit instead of refusing it).
    #[test]
    fn the_start_values_are_the_library_defaults() {
        let (config, section) = config_of(&Plant::table().start_values());
        let expected = FlightConfig {
            limit_step_to_stability: true,
            ..FlightConfig::trimmed_default()
        };
        assert_eq!(config, expected);
        assert_eq!(section, WingSection::ClarkY);
    }

    /// Every name of the interface (`docs/interface.md`) is in the table with the causality it
    /// promises.
    #[test]
    fn the_interface_contract_is_declared() {
        let t = Plant::table();
        let has = |names: &str, c: Causality| {
            for n in names.split_whitespace() {
                let v = t.by_name(n).unwrap_or_else(|| panic!("{n} missing"));
                assert_eq!(v.causality, c, "{n}");
            }
        };
        has(
            "featherAmplitude tailDeflection wind.north wind.east wind.down",
            Causality::Input,
        );
        has("V alpha beta u v w p q r phi theta psi x y altitude groundSpeed flightPathAngle climbRate \
             flapAngle featherAngle CL CD Cm CL_mean CD_mean Fx Fy Fz Mx My Mz power accel.x accel.y accel.z", Causality::Output);
        has("aeroModel windTunnel V0 alpha0 theta0 altitude0 wing.span wing.chord wing.thickness wing.mass \
             flap.frequency flap.amplitude feather.mean feather.phase air.density feather.axis wing.rootOffset \
             wing.section aero.viscous strip.model strip.count strip.stallBlend panel.chordwise panel.spanwise panel.stepsPerCycle \
             panel.wakeCycles panel.freeWake panel.threads", Causality::Parameter);
        let outputs = t
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(outputs, 35);
        for v in &t.variables {
            if v.unit == Some("rad") {
                assert_eq!(v.display_unit, Some("deg"), "{}", v.name);
            }
        }
    }

    /// A plant as `fmi2Instantiate` makes it from its declared resources, and a memory
    /// logger.
    fn fresh() -> (Plant, Logger) {
        let log = Logger::memory("t", false);
        let ctx = InstantiateContext {
            instance_name: "t",
            resources: Some(animalopter_test_kit::resources::dir::<Plant>()),
            logger: &log,
        };
        (Plant::instantiate(&ctx).unwrap(), log)
    }

    /// The FMU is a thin shell: stepping it gives exactly what the simulation gives on its own.
    #[test]
    fn the_plant_is_the_flight_simulation() {
        let (mut plant, log) = fresh();
        let values = Plant::table().start_values();
        plant.exit_initialization(0.0, &values, &log).unwrap();
        let (config, _) = config_of(&values);
        let mut sim = FlightSim::new(config, SectionModel::clark_y().unwrap()).unwrap();
        let mut out = values.clone();
        for k in 0..50 {
            assert_eq!(
                plant.do_step(k as f64 * 2e-3, 2e-3, &values, &log),
                StepResult::Ok
            );
            sim.advance(2e-3).unwrap();
        }
        plant.calculate_outputs(Phase::Simulation, 0.1, &mut out);
        let o = sim.outputs();
        assert_eq!(out.real(PlantVar::V), o.V);
        assert_eq!(out.real(PlantVar::Theta), o.theta);
        assert_eq!(out.real(PlantVar::CL), o.CL);
        assert_eq!(out.real(PlantVar::Power), o.power);
    }

    /// The table's outputs and the physics' quantities pair up by name, one to one: every
    /// output shows a quantity, and every quantity but the time is shown.
    #[test]
    fn every_output_is_a_physics_quantity_and_back() {
        let table = Plant::table();
        let outputs: Vec<&str> = table
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.name)
            .collect();
        let shown: Vec<&str> = output_slots()
            .iter()
            .map(|s| Outputs::NAMES[s.index])
            .collect();
        assert_eq!(outputs, shown);
        let unshown: Vec<&str> = Outputs::NAMES
            .iter()
            .copied()
            .filter(|n| !shown.contains(n))
            .collect();
        assert_eq!(unshown, ["time"]);
    }

    /// In initialization mode a get of body outputs alone is answered from the initial
    /// condition without the warm-up, with the values the full calculation gives afterwards,
    /// bit for bit (from a start off the trim: pitch rate, α and θ apart); a get that includes
    /// a load is not answered partially.
    #[test]
    fn initial_body_outputs_alone_are_those_of_the_full_calculation() {
        let (mut plant, _log) = fresh();
        let mut values = Plant::table().start_values();
        values.set_real(PlantVar::V0, 9.3);
        values.set_real(PlantVar::Alpha0, 0.07);
        values.set_real(PlantVar::Theta0, 0.11);
        values.set_real(PlantVar::Q0, -0.2);
        let body: Vec<u32> = output_slots()
            .iter()
            .filter(|s| s.from_body)
            .map(|s| s.vr)
            .collect();
        assert_eq!(body.len(), 18);
        let mut alone = values.clone();
        assert!(plant.calculate_only(Phase::Initialization, 0.0, &mut alone, &body));
        assert!(plant.sim.is_none(), "no simulation built for them");
        let mut with_loads = body.clone();
        with_loads.push(PlantVar::Fx.vr());
        assert!(!plant.calculate_only(Phase::Initialization, 0.0, &mut alone, &with_loads));
        assert!(!plant.calculate_only(Phase::Simulation, 0.0, &mut alone, &body));
        let mut full = values.clone();
        plant.calculate_outputs(Phase::Initialization, 0.0, &mut full);
        assert!(plant.sim.is_some());
        for &vr in &body {
            let bits = |values: &Values| match values.get(vr) {
                Some(Value::Real(x)) => x.to_bits(),
                other => panic!("{vr}: {other:?}"),
            };
            assert_eq!(bits(&alone), bits(&full), "vr {vr}");
        }
        assert_ne!(full.real(PlantVar::Q), 0.0);
    }

    /// Flying into the ground is not a result: the step is discarded with the reason.
    #[test]
    fn ground_impact_ends_the_flight_and_keeps_the_state() {
        let (mut plant, log) = fresh();
        let mut values = Plant::table().start_values();
        values.set_real(PlantVar::Altitude0, 0.01);
        values.set_real(PlantVar::Theta0, -0.6);
        plant.exit_initialization(0.0, &values, &log).unwrap();
        let mut t = 0.0;
        loop {
            let before = plant.sim.as_ref().unwrap().state().clone();
            match plant.do_step(t, 0.01, &values, &log) {
                StepResult::Ok => t += 0.01,
                StepResult::Terminate(why) => {
                    assert!(why.contains("ground"), "{why}");
                    // The layer keeps no copy of the state: the failed step itself left it
                    // as it found it (several internal steps in, at the 1 ms default).
                    assert_eq!(plant.sim.as_ref().unwrap().state(), &before);
                    break;
                }
                other => panic!("{other:?}"),
            }
            assert!(t < 2.0, "never hit the ground");
        }
    }

    /// Without a resource location the Clark Y wing cannot initialize, and says how to fix it;
    /// the flat plate can.
    #[test]
    fn clark_y_needs_the_resources() {
        let log = Logger::memory("t", false);
        let ctx = InstantiateContext {
            instance_name: "t",
            resources: None,
            logger: &log,
        };
        let mut plant = Plant::instantiate(&ctx).unwrap();
        let mut values = Plant::table().start_values();
        let err = plant.exit_initialization(0.0, &values, &log).unwrap_err();
        assert!(err.contains("fmuResourceLocation"), "{err}");
        values.set(PlantVar::WingSection.vr(), WingSection::FlatPlate.into());
        plant.exit_initialization(0.0, &values, &log).unwrap();
    }

    /// A corrupt polar in resources/ makes instantiation fail with a message naming the file.
    #[test]
    fn a_corrupt_polar_refuses_instantiation() {
        let dir =
            std::env::temp_dir().join(format!("animalopter-bad-polar-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("clarky_polar.csv"),
            "Re,alpha_deg,CL,CD,CM_c4\n4e4,zero,1,2,3\n",
        )
        .unwrap();
        let log = Logger::memory("t", false);
        let ctx = InstantiateContext {
            instance_name: "t",
            resources: Some(dir.clone()),
            logger: &log,
        };
        let err = Plant::instantiate(&ctx).unwrap_err();
        std::fs::remove_dir_all(&dir).ok();
        assert!(
            err.contains("clarky_polar.csv") || err.contains("line"),
            "{err}"
        );
    }

    /// The feathering angle output follows the kinematics with the current input: at
    /// t = 1/(4f) the flapping phase is 90 deg, so γ = γm + γ0 sin(90° + λ).
    #[test]
    fn feather_angle_output_uses_the_input() {
        let (mut plant, log) = fresh();
        let mut values = Plant::table().start_values();
        values.set(PlantVar::FeatherAmplitude.vr(), 0.3.into());
        values.set(PlantVar::WindTunnel.vr(), true.into());
        plant.exit_initialization(0.0, &values, &log).unwrap();
        let t = 0.25 / values.real(PlantVar::FlapFrequency);
        plant.do_step(0.0, t, &values, &log);
        plant.calculate_outputs(Phase::Simulation, t, &mut values);
        let lambda = values.real(PlantVar::FeatherPhase);
        let expected =
            values.real(PlantVar::FeatherMean) + 0.3 * (std::f64::consts::FRAC_PI_2 + lambda).sin();
        assert!((values.real(PlantVar::FeatherAngle) - expected).abs() < 1e-12);
        assert!(
            (values.real(PlantVar::FlapAngle) - values.real(PlantVar::FlapAmplitude)).abs() < 1e-12
        );
        assert!((values.real(PlantVar::V) - values.real(PlantVar::V0)).abs() < 1e-12);
    }

    /// The plant through the C entry points: initialize, step with a varying control, save and
    /// serialize its state, and check that restoring (in memory, and deserialized into a
    /// second instance) reproduces the outputs bit for bit.
    #[test]
    fn the_plant_restores_bit_identically() {
        use animalopter_fmi::types::{fmi2FMUstate, fmi2Status::fmi2OK};
        use animalopter_test_kit::fmi_calls::Master;
        let outs = ["flapAngle", "featherAngle", "V", "alpha"];
        let uri = std::ffi::CString::new(animalopter_test_kit::resources::uri::<Plant>()).unwrap();
        let run = |m: &mut Master<Plant>, n: usize| -> Vec<u64> {
            let mut bits = Vec::new();
            for i in 0..n {
                let gamma0 = 0.2 + 0.1 * (i as f64).sin();
                assert_eq!(m.set_real("featherAmplitude", gamma0), fmi2OK);
                assert_eq!(m.step(1e-3), fmi2OK, "{:?}", m.messages(fmi2OK));
                bits.extend(outs.iter().map(|name| m.real(name).to_bits()));
            }
            bits
        };
        let mut f = Master::<Plant>::new(Some(&uri)).unwrap();
        assert_eq!(f.init(), fmi2OK);
        run(&mut f, 50);
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(f.get_state(&mut st), fmi2OK);
        let bytes = f.serialize(st);
        let t_saved = f.t;
        let first = run(&mut f, 250);
        assert_eq!(f.set_state(st), fmi2OK);
        f.t = t_saved;
        assert_eq!(run(&mut f, 250), first);
        let mut g = Master::<Plant>::new(Some(&uri)).unwrap();
        let mut st2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(g.deserialize(&bytes, &mut st2), fmi2OK);
        assert_eq!(g.set_state(st2), fmi2OK);
        g.t = t_saved;
        assert_eq!(run(&mut g, 250), first);
        // The outputs did move (the feathering angle follows the kinematics), so the
        // comparison above compared something.
        let feather: std::collections::HashSet<_> =
            first.chunks(outs.len()).map(|c| c[1]).collect();
        assert!(feather.len() > 100);
        assert_eq!(f.free_state(&mut st), fmi2OK);
        assert_eq!(g.free_state(&mut st2), fmi2OK);
    }
}
