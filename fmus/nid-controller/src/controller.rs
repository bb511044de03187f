//! The `NidController` FMU: nonlinear inverse dynamics control of airspeed and pitch attitude
//! (paper Section 7), with an outer loop from altitude error to commanded pitch.
//!
//! The variable table below is the complete interface; the law is
//! [`LongitudinalAutopilot`] (`docs/nid-controller.md`), built at the end of initialization
//! around the internal model [`internal_model`] of the controller's own vehicle parameters.
//!
//! Timing: the controller is sampled at the communication points. At a point t the outputs are
//! the control for the inputs (measurements and commands) set at t — direct feedthrough, so a
//! master must read them after setting the inputs — and `fmi2DoStep(t, h)` commits that sample
//! (filter, integrators, control history) as the one that holds over [t, t + h]. The outputs
//! are computed on a copy of the committed state, so reading them any number of times, with
//! any inputs, changes nothing until the step. The ripple filter and the integrators take every
//! sample; the control itself is updated only at the first sample at or after each instant k·Ts
//! after the first sample (`control.samplePeriod`, default 5 ms) and at a change of the
//! commands, and held in between, as a digital flight controller runs
//! ([`LongitudinalAutopilot::step`]); the held output and the update clock are part of the FMU
//! state.

use animalopter_control::altitude_hold::AltitudeHoldParams;
use animalopter_control::autopilot::{
    AutopilotOutput, AutopilotParams, AutopilotState, LongitudinalAutopilot, Measurement, Reference,
};
use animalopter_control::longitudinal::LongitudinalModel;
use animalopter_control::nid::{ControlLimits, Inversion, SingularityGuard};
use animalopter_control::ripple_filter::RippleFilterKind;
use animalopter_fmi::{
    DefaultExperiment, FmuModel, InstantiateContext, Logger, Phase, Resource, StepResult, Value,
    Values, VarId, Variable, VariableTable,
};
use animalopter_fmu::vehicle::WingSection;
use animalopter_fmu::vehicle::{Vehicle, TRIM_FEATHER_AMPLITUDE, TRIM_TAIL_DEFLECTION};
use animalopter_fmu::{model_variables, vehicle_param_list};
use animalopter_physics::aero::polar::{PolarTable, SectionModel};
use animalopter_physics::aero::strip::DEFAULT_STRIP_COUNT;
use animalopter_physics::flight::{FlightConfig, FlightSim, StripSettings};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};

use animalopter_fmu::vehicle::DEG;

fn r(name: &'static str, description: &'static str) -> Variable {
    Variable::real(name, description)
}

animalopter_fmi::fmi_enum! {
    /// The measurement filter, as the Enumeration `filter.kind` encodes it.
    pub enum FilterKind: "FilterKind", "Measurement filter against the flapping ripple" {
        None = ("none", "Measurements used as they are"),
        FirstOrder = ("firstOrder", "First-order low pass with time constant filter.timeConstant"),
        CycleAverage = ("cycleAverage", "Moving average over one flapping period 1/flap.frequency (removes every harmonic)"),
    }
}

/// The start value of a plant parameter: the controller's measurement inputs start at the
/// plant's initial state and its commands at the plant's initial speed and altitude, so the
/// two FMUs with their defaults begin consistent.
fn plant_start(name: &str) -> f64 {
    match animalopter_fmu::Plant::table()
        .by_name(name)
        .and_then(|v| v.start.clone())
    {
        Some(Value::Real(x)) => x,
        other => panic!("plant parameter {name}: {other:?}"),
    }
}

use ControllerVar as C;

/// The NID law computes both controls from the whole measured state and both commands at the
/// same instant (u = D(x)⁻¹ (ν − L_F h), Eq. 6), so every output depends on every input.
const INPUTS: [ControllerVar; 7] = [
    C::V,
    C::Alpha,
    C::Theta,
    C::Q,
    C::Altitude,
    C::VRef,
    C::AltitudeRef,
];
const ALL_INPUTS: &[ControllerVar] = &INPUTS;
/// The pitch command: altitude loop on the filtered altitude and climb rate V sin(θ − α), plus
/// the speed protection on V − V_ref; the pitch rate does not enter.
const PITCH_COMMAND_INPUTS: &[ControllerVar] = &[
    C::V,
    C::Alpha,
    C::Theta,
    C::Altitude,
    C::VRef,
    C::AltitudeRef,
];

/// The knowns no output of initialization mode depends on, then `extra`: the outputs are
/// computed at the first sample, where the filter starts at the first measurement, the
/// integrators at zero and the sampling clock at that sample; the lateral parameters do not
/// enter the longitudinal model, and `wing.thickness` has one value.
macro_rules! first_sample_independent_of {
    ($($extra:ident),*) => {
        &[
            C::SamplePeriod,
            C::FilterKind,
            C::FilterTimeConstant,
            C::FilterPredict,
            C::AirspeedIntegral,
            C::PitchIntegral,
            C::OuterKi,
            C::OuterAntiWindup,
            C::BodyIxx,
            C::BodyIzz,
            C::FinClMax,
            C::FinLiftSlope,
            C::FinRudderEffectiveness,
            C::WingThickness,
            $(C::$extra,)*
        ]
    };
}
/// The elevator and the flags of the law.
const CONTROL_INITIALLY_INDEPENDENT_OF: &[ControllerVar] = first_sample_independent_of!();
/// The feathering amplitude: also not on the elevator's limits (with the elevator at either
/// limit the feathering does not follow it, `tests/fmi_initialization.rs`).
const FEATHER_INITIALLY_INDEPENDENT_OF: &[ControllerVar] =
    first_sample_independent_of!(TailDeflectionMin, TailDeflectionMax);
/// The pitch command of the outer loop: also not on the pitch rate, the inner law's gains and
/// guard, the elevator's limits and `body.Ixz`.
const PITCH_COMMAND_INITIALLY_INDEPENDENT_OF: &[ControllerVar] = first_sample_independent_of!(
    Q,
    BodyIxz,
    P0V,
    P0Theta,
    P1Theta,
    MinInverseCondition,
    TailDeflectionMin,
    TailDeflectionMax
);

vehicle_param_list!(model_variables! {
    /// The controller's variables; value reference = position.
    pub enum ControllerVar {
        // Inputs: measurements (start values: the plant's initial state) and commands.
        V => r("V", "Measured airspeed (plant output V)").input(plant_start("V0")).unit("m/s").range(0.0, 100.0),
        Alpha => r("alpha", "Measured angle of attack (plant output alpha)").input(plant_start("alpha0")).angle().range(-180.0 * DEG, 180.0 * DEG),
        Theta => r("theta", "Measured pitch angle (plant output theta)").input(plant_start("theta0")).angle().range(-180.0 * DEG, 180.0 * DEG),
        Q => r("q", "Measured pitch rate (plant output q)").input(0.0).rate(),
        Altitude => r("altitude", "Measured altitude (plant output altitude)").input(plant_start("altitude0")).unit("m"),
        VRef => r("V_ref", "Commanded airspeed").input(plant_start("V0")).unit("m/s").range(0.0, 100.0),
        AltitudeRef => r("altitude_ref", "Commanded altitude").input(plant_start("altitude0")).unit("m"),

        // Outputs: the control vector, and what the law did.
        FeatherAmplitude => r("featherAmplitude", "gamma0, commanded feathering amplitude (to the plant input of the same name)").output(ALL_INPUTS).angle().initially_all_but(FEATHER_INITIALLY_INDEPENDENT_OF),
        TailDeflection => r("tailDeflection", "delta_H, commanded elevator deflection, positive trailing edge down (to the plant input of the same name)").output(ALL_INPUTS).angle().initially_all_but(CONTROL_INITIALLY_INDEPENDENT_OF),
        ThetaRef => r("theta_ref", "Pitch command of the outer altitude loop and the speed protection").output(PITCH_COMMAND_INPUTS).angle().initially_all_but(PITCH_COMMAND_INITIALLY_INDEPENDENT_OF),
        Warning => Variable::boolean("warning", "true: the decoupling matrix D(x) was near-singular (damped inverse) or not finite (control held); logged in logStatusWarning").output(ALL_INPUTS).initially_all_but(CONTROL_INITIALLY_INDEPENDENT_OF),
        SaturatedFeather => Variable::boolean("saturated.featherAmplitude", "true: featherAmplitude is at a limit").output(ALL_INPUTS).initially_all_but(FEATHER_INITIALLY_INDEPENDENT_OF),
        SaturatedTail => Variable::boolean("saturated.tailDeflection", "true: tailDeflection is at a limit").output(ALL_INPUTS).initially_all_but(CONTROL_INITIALLY_INDEPENDENT_OF),
        PitchLimited => Variable::boolean("saturated.theta_ref", "true: the altitude loop's pitch command is at outer.thetaMin or outer.thetaMax").output(PITCH_COMMAND_INPUTS).initially_all_but(PITCH_COMMAND_INITIALLY_INDEPENDENT_OF),

        // Gains of the linear error dynamics, the diagonal P_j of Eq. 8, and integral action.
        P0V => r("nid.P0_V", "Airspeed error dynamics e' + P0_V e = 0 (relative degree 1); 1/P0_V is the time constant").parameter(3.0).unit("1/s").range(1e-3, 1.0e3),
        P0Theta => r("nid.P0_theta", "Pitch error dynamics e'' + P1_theta e' + P0_theta e = 0: stiffness (natural frequency squared)").parameter(36.0).unit("1/s2").range(1e-3, 1.0e5),
        P1Theta => r("nid.P1_theta", "Pitch error dynamics e'' + P1_theta e' + P0_theta e = 0: damping (2 zeta omega)").parameter(9.6).unit("1/s").range(0.0, 1.0e3),
        AirspeedIntegral => r("nid.airspeedIntegralGain", "Integral gain on the airspeed error (beyond Eq. 8, against model mismatch); 0 turns it off").parameter(2.25).unit("1/s2").range(0.0, 1.0e3),
        PitchIntegral => r("nid.pitchIntegralTime", "Integral time T_I of the pitch error (beyond Eq. 8): the pitch setpoint is shifted by the error integral divided by T_I. Stable for T_I above 1/P1_theta; 0 turns it off").parameter(1.8).unit("s").range(0.0, 1.0e5),
        MinInverseCondition => r("nid.minInverseCondition", "Smallest accepted inverse condition number of the row-scaled D(x); below it a damped inverse is used and a warning logged").parameter(1e-3).dimensionless().range(0.0, 1.0),
        TrimV => r("trim.V", "Airspeed of the model trim that gives the pitch feed-forward and where the relative degrees are checked; 0: V_ref at initialization").parameter(0.0).unit("m/s").range(0.0, 100.0),

        // Outer altitude loop and speed protection.
        OuterKp => r("outer.Kp", "Altitude loop: pitch command per metre of altitude error").parameter(0.25).unit("rad/m").range(0.0, 10.0),
        OuterKi => r("outer.Ki", "Altitude loop: integral gain").parameter(0.06).unit("rad/(m.s)").range(0.0, 10.0),
        OuterTd => r("outer.Td", "Altitude loop: derivative time; the climb rate enters the pitch command with the gain outer.Kp times outer.Td").parameter(1.2).unit("s").range(0.0, 10.0),
        OuterThetaMin => r("outer.thetaMin", "Lower limit of the pitch command").parameter(-12.0 * DEG).angle().range(-90.0 * DEG, 90.0 * DEG),
        OuterThetaMax => r("outer.thetaMax", "Upper limit of the pitch command").parameter(12.0 * DEG).angle().range(-90.0 * DEG, 90.0 * DEG),
        OuterAntiWindup => Variable::boolean("outer.antiWindup", "Stop the altitude integrator while the pitch command or the controls are limited").parameter(true),
        SpeedGain => r("speedProtection.speedPerRad", "Speed protection: airspeed error beyond the margin that biases the pitch command by 1 rad (trades climb for airspeed); 0 turns it off").parameter(5.0).unit("m/s").range(0.0, 10.0),
        SpeedMargin => r("speedProtection.margin", "Dead zone of the speed protection").parameter(0.3).unit("m/s").range(0.0, 100.0),

        // Control limits.
        FeatherAmplitudeMin => r("limit.featherAmplitudeMin", "Lower limit of the commanded feathering amplitude").parameter(0.0).angle().range(0.0, 45.0 * DEG),
        FeatherAmplitudeMax => r("limit.featherAmplitudeMax", "Upper limit of the commanded feathering amplitude").parameter(25.0 * DEG).angle().range(0.0, 45.0 * DEG),
        TailDeflectionMin => r("limit.tailDeflectionMin", "Lower limit of the commanded elevator deflection").parameter(-15.0 * DEG).angle().range(-30.0 * DEG, 30.0 * DEG),
        TailDeflectionMax => r("limit.tailDeflectionMax", "Upper limit of the commanded elevator deflection").parameter(15.0 * DEG).angle().range(-30.0 * DEG, 30.0 * DEG),

        // Measurement filter.
        FilterKind => Variable::enumeration::<FilterKind>("filter.kind", "Measurement filter against the flapping ripple").parameter(self::FilterKind::CycleAverage),
        FilterTimeConstant => r("filter.timeConstant", "Time constant of the firstOrder filter").parameter(0.05).unit("s").range(1e-4, 10.0),
        FilterPredict => Variable::boolean("filter.predictDelay", "Predict the present state from the cycle average with the model and the recent controls (compensates the half-period delay)").parameter(true),

        // Sampling of the control law.
        SamplePeriod => r("control.samplePeriod", "Control update period Ts: the control is recomputed at the first communication point at or after each instant k Ts from the first one, or at a command change, and held in between; the filter and integrators take every point. 0: every point").parameter(animalopter_control::autopilot::DEFAULT_SAMPLE_PERIOD).unit("s").range(0.0, 1.0),

        // Resolution of the internal model's strip-theory cycle averages (built at initialization).
        ModelStripCount => Variable::integer("model.stripCount", "Strips per wing of the strip theory whose cycle averages the internal model is fitted to (default: the plant's default); fewer build it faster and coarser").parameter(DEFAULT_MODEL_RESOLUTION.strips as i32).range(1.0, 500.0),
        ModelStepsPerCycle => Variable::integer("model.stepsPerCycle", "Internal RK4 steps per flapping cycle of those cycle averages; too few for the lag states' stability are raised to the fewest stable ones, with a warning").parameter(DEFAULT_MODEL_RESOLUTION.steps_per_cycle as i32).range(8.0, 5000.0),

        // ...followed by the shared vehicle parameters (wing.*, flap.*, feather.*, air.density,
        // gravity, body.*, tail.*), appended by `model_variables!`.
    }
});

/// The vehicle parameters whose range in the controller is narrower than in the plant: the
/// internal model must have a level trim at the default `V_ref` and elevator authority (NID
/// inverts D(x)), which a plant in the wind tunnel does not need. Each bound is inside what
/// works with every other parameter at its default, with a margin
/// (`cargo test --release --test parameter_ranges -- --nocapture` checks 20 values
/// from each bound to the default, and that the plant's bound is refused): the model has no
/// level trim from wing.span 0.040 m down and at 0.055 m (the edge is not monotonic), above
/// feather.mean 40.0 deg and below air.density 0.177 kg/m3, and no elevator authority at 0 of
/// tail.area, tail.liftSlope, tail.efficiency and below 1.2e-4 of tail.elevatorEffectiveness.
const MODEL_RANGES: &[(ControllerVar, f64, f64, &str)] = &[
    (C::WingSpan, 0.1, 2.0, "Length of one wing, root to tip (controller's model: below 0.1 m it may have no level trim at the default V_ref)"),
    (C::FeatherMean, -45.0 * DEG, 35.0 * DEG, "Mean feathering angle gamma_m, positive leading edge up (controller's model: above 35 deg it has no level trim at the default V_ref)"),
    (C::AirDensity, 0.2, 10.0, "Air density rho (controller's model: below 0.2 kg/m3 it has no level trim at the default V_ref)"),
    (C::TailArea, 1e-4, 1.0, "Horizontal tail area (controller's model: positive, the elevator must act for the NID law)"),
    (C::TailLiftSlope, 0.01, 6.3, "Lift-curve slope of the horizontal tail (finite span) (controller's model: positive, the elevator must act for the NID law)"),
    (C::TailElevatorEffectiveness, 0.01, 1.0, "Elevator effectiveness d(alpha_t)/d(delta_H); 1 for an all-moving tail (controller's model: positive, the elevator must act for the NID law)"),
    (C::TailEfficiency, 0.01, 2.0, "Dynamic-pressure ratio at the horizontal tail (controller's model: positive, the elevator must act for the NID law)"),
];

/// `declared` with the controller's own range of [`MODEL_RANGES`], if it has one.
fn model_range(v: ControllerVar, declared: Variable) -> Variable {
    match MODEL_RANGES.iter().find(|(p, ..)| *p == v) {
        Some(&(_, min, max, description)) => Variable {
            description,
            ..declared.range(min, max)
        },
        None => declared,
    }
}

/// Airspeeds (m/s) at which [`internal_model`] fits the coefficients: the trimmable range of
/// the default vehicle and a margin (`examples/trim_table.rs`).
pub const MODEL_SPEEDS: [f64; 5] = [8.0, 9.5, 11.0, 12.5, 14.0];

/// Resolution of the strip theory the internal model is fitted to (`model.stripCount`,
/// `model.stepsPerCycle`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModelResolution {
    /// Strips per wing.
    pub strips: usize,
    /// RK4 steps per flapping cycle.
    pub steps_per_cycle: usize,
}

/// The default: the plant's default strips ([`DEFAULT_STRIP_COUNT`]) and
/// [`animalopter_control::cycle_model::STEPS_PER_CYCLE`].
pub const DEFAULT_MODEL_RESOLUTION: ModelResolution = ModelResolution {
    strips: DEFAULT_STRIP_COUNT,
    steps_per_cycle: animalopter_control::cycle_model::STEPS_PER_CYCLE,
};

impl ModelResolution {
    /// From the parameters.
    pub fn of(values: &Values) -> Self {
        Self {
            strips: values.integer(ControllerVar::ModelStripCount).max(1) as usize,
            steps_per_cycle: values.integer(ControllerVar::ModelStepsPerCycle).max(1) as usize,
        }
    }
}

/// The controller's internal model of the vehicle from its own copy of the vehicle parameters:
/// the cycle-averaged strip-theory coefficients of that vehicle
/// ([`animalopter_control::cycle_model::build`]) on [`MODEL_SPEEDS`], with
/// [`model_steps_per_cycle`] steps per cycle. `clark_y` is the Clark Y section (from the FMU's
/// resources), needed unless `wing.section` is `flatPlate`.
pub fn internal_model(
    vehicle: &Vehicle,
    resolution: ModelResolution,
    clark_y: Option<&SectionModel>,
) -> Result<LongitudinalModel, String> {
    let (sim, steps) = model_plant(vehicle, resolution, clark_y)?;
    animalopter_control::cycle_model::build_at(&sim, &MODEL_SPEEDS, steps)
}

/// The RK4 steps per flapping cycle the internal model's cycle averages take:
/// `model.stepsPerCycle`, or more where that step is above the RK4 stability limit of the lag
/// states at the fastest of [`MODEL_SPEEDS`] (the fewest that are stable there).
pub fn model_steps_per_cycle(
    vehicle: &Vehicle,
    resolution: ModelResolution,
    clark_y: Option<&SectionModel>,
) -> Result<usize, String> {
    model_plant(vehicle, resolution, clark_y).map(|(_, steps)| steps)
}

/// The plant the internal model is fitted on, and [`model_steps_per_cycle`].
fn model_plant(
    vehicle: &Vehicle,
    resolution: ModelResolution,
    clark_y: Option<&SectionModel>,
) -> Result<(FlightSim, usize), String> {
    let section = match vehicle.section {
        WingSection::FlatPlate => SectionModel::flat_plate(),
        WingSection::ClarkY => clark_y.cloned().ok_or(
            "the controller's model with wing.section = clarkY needs the Clark Y polar from the \
             FMU's resources/ (pass fmuResourceLocation) or wing.section = flatPlate",
        )?,
    };
    // Only the configuration and the section are used (`internal_model` sets its own
    // states): no warm-up (at the plant's resolution it would cost more than the model), and
    // its own step, which the fit replaces, is shortened rather than refused.
    let config = FlightConfig {
        vehicle: vehicle.params,
        warm_cycles: 0,
        strip: StripSettings {
            count: resolution.strips,
            // The model is fitted with the sharp stall switch, not the plant's stall band:
            // the default gains are chosen on this model, and a model fitted to the band
            // differs enough to need other gains (docs/nid-controller.md, "Internal model").
            stall_blend: 0.0,
            ..FlightConfig::trimmed_default().strip
        },
        limit_step_to_stability: true,
        ..FlightConfig::trimmed_default()
    };
    // The stable number of steps at the fastest model speed, in the wind tunnel as the fit
    // holds the body.
    let mut initial = config.initial;
    initial.speed = MODEL_SPEEDS[MODEL_SPEEDS.len() - 1];
    let probe = FlightSim::new(
        FlightConfig {
            step_fraction: 1.0 / resolution.steps_per_cycle.max(1) as f64,
            wind_tunnel: true,
            initial,
            ..config.clone()
        },
        section.clone(),
    )?;
    let steps = resolution
        .steps_per_cycle
        .max(probe.steps_per_cycle() as usize);
    Ok((FlightSim::new(config, section)?, steps))
}

/// The Clark Y section from a resources directory (`clarky_polar.csv`).
pub fn load_clark_y(resources: &std::path::Path) -> Result<SectionModel, String> {
    let table = PolarTable::load(&resources.join("clarky_polar.csv"))?;
    SectionModel::from_table(&table)
        .map_err(|e| format!("resources/clarky_polar.csv is not a usable polar: {e}"))
}

/// The last model built, for the vehicle it was built for (building takes a few tenths of a
/// second and masters read outputs after every set in initialization mode).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ModelCache(Option<(Vehicle, ModelResolution, LongitudinalModel)>);

impl ModelCache {
    /// The model of `vehicle` at `resolution`, built unless cached.
    pub fn get(
        &mut self,
        vehicle: &Vehicle,
        resolution: ModelResolution,
        clark_y: Option<&SectionModel>,
    ) -> Result<LongitudinalModel, String> {
        match &self.0 {
            Some((v, r, m)) if v == vehicle && *r == resolution => Ok(m.clone()),
            _ => {
                let m = internal_model(vehicle, resolution, clark_y)?;
                self.0 = Some((vehicle.clone(), resolution, m.clone()));
                Ok(m)
            }
        }
    }
}

/// Everything the autopilot is built from, read from the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Design {
    pub model: LongitudinalModel,
    pub params: AutopilotParams,
    /// Trim speed of the feed-forward and the relative-degree check (m/s).
    pub trim_airspeed: f64,
}

impl Design {
    /// From the current parameter values (and V_ref, when trim.V is 0), with the internal
    /// model from `model` (normally a [`ModelCache`]).
    pub fn from_values(
        values: &Values,
        model: impl FnOnce(&Vehicle) -> Result<LongitudinalModel, String>,
    ) -> Result<Self, String> {
        use ControllerVar::*;
        let vehicle = Vehicle::from_values(Controller::table(), values);
        let (feather, tail) = (
            [
                values.real(FeatherAmplitudeMin),
                values.real(FeatherAmplitudeMax),
            ],
            [
                values.real(TailDeflectionMin),
                values.real(TailDeflectionMax),
            ],
        );
        for (lo, hi, what) in [
            (feather[0], feather[1], "limit.featherAmplitude"),
            (tail[0], tail[1], "limit.tailDeflection"),
            (
                values.real(OuterThetaMin),
                values.real(OuterThetaMax),
                "outer.theta",
            ),
        ] {
            if lo > hi {
                return Err(format!("{what}Min {lo} exceeds {what}Max {hi}"));
            }
        }
        let omega = values.real(P0Theta).sqrt();
        let mut params = AutopilotParams::defaults(vehicle.flap_frequency());
        params.airspeed_time_constant = 1.0 / values.real(P0V);
        params.airspeed_integral_gain = values.real(AirspeedIntegral);
        params.pitch_frequency = omega;
        params.pitch_damping = values.real(P1Theta) / (2.0 * omega);
        // θ_d = θ_ref + (k_Iθ/ω²) ∫e_θ (autopilot), so 1/T_I = k_Iθ/ω².
        params.pitch_integral_gain = match values.real(PitchIntegral) {
            t_i if t_i > 0.0 => omega * omega / t_i,
            _ => 0.0,
        };
        params.guard = SingularityGuard {
            min_inverse_condition: values.real(MinInverseCondition),
        };
        params.altitude = AltitudeHoldParams {
            kp: values.real(OuterKp),
            ki: values.real(OuterKi),
            kd: values.real(OuterKp) * values.real(OuterTd),
            theta_min: values.real(OuterThetaMin),
            theta_max: values.real(OuterThetaMax),
            anti_windup: values.boolean(OuterAntiWindup),
        };
        params.speed_protection_gain = match values.real(SpeedGain) {
            v if v > 0.0 => 1.0 / v,
            _ => 0.0,
        };
        params.speed_margin = values.real(SpeedMargin);
        params.limits = ControlLimits {
            min: [feather[0], tail[0]],
            max: [feather[1], tail[1]],
            ..params.limits
        };
        params.filter = match values.item(FilterKind) {
            Some(self::FilterKind::None) => RippleFilterKind::None,
            Some(self::FilterKind::FirstOrder) => RippleFilterKind::FirstOrder {
                time_constant: values.real(FilterTimeConstant),
            },
            Some(self::FilterKind::CycleAverage) | None => RippleFilterKind::CycleAverage {
                period: 1.0 / vehicle.flap_frequency(),
            },
        };
        params.predict_filter_delay = values.boolean(FilterPredict);
        params.sample_period = values.real(SamplePeriod);
        let trim_airspeed = match values.real(TrimV) {
            v if v > 0.0 => v,
            _ => values.real(VRef),
        };
        Ok(Design {
            model: model(&vehicle)?,
            params,
            trim_airspeed,
        })
    }

    /// The autopilot with an empty state.
    pub fn build(&self) -> Result<LongitudinalAutopilot, String> {
        LongitudinalAutopilot::new(self.model.clone(), self.params, self.trim_airspeed)
            .map_err(|e| format!("NID controller: {e}"))
    }
}

/// The sample the outputs were computed for: committed by the next step if its inputs are
/// still the same.
#[derive(Clone, Debug)]
struct Pending {
    t: f64,
    inputs: [f64; 7],
    state: AutopilotState,
    out: AutopilotOutput,
}

/// The controller: its autopilot, and the time of the last committed sample.
///
/// Serialized as a [`Snapshot`] (design and autopilot state); the autopilot is rebuilt from
/// the design on deserialization, which is deterministic.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(into = "Snapshot", try_from = "Snapshot")]
pub struct Controller {
    // Shared (`Arc`): fmi2GetFMUstate and the instance's pristine copy for fmi2Reset clone the
    // controller, and the polar and the models are large and fixed after initialization.
    /// The Clark Y section from the resources (`None` without a resource location).
    clark_y: Option<Arc<SectionModel>>,
    models: Arc<ModelCache>,
    design: Option<Arc<Design>>,
    autopilot: Option<LongitudinalAutopilot>,
    /// Time of the last committed sample (s); `None` before the first step.
    last_sample: Option<f64>,
    /// Whether the last committed sample was a D(x) warning (warnings are logged on change).
    warned: bool,
    /// Committed samples with a D(x) warning.
    warnings: u64,
    pending: Option<Pending>,
    /// A spent autopilot state kept for its buffers (the filter window, the control history):
    /// the trial sample of every output calculation copies the committed state into it
    /// instead of allocating. Not part of the state.
    spare: Option<AutopilotState>,
}

/// The serialized form of [`Controller`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot {
    clark_y: Option<SectionModel>,
    models: ModelCache,
    design: Option<Design>,
    state: Option<AutopilotState>,
    last_sample: Option<f64>,
    warned: bool,
    warnings: u64,
}

impl From<Controller> for Snapshot {
    fn from(c: Controller) -> Self {
        Snapshot {
            clark_y: c.clark_y.map(|a| (*a).clone()),
            models: (*c.models).clone(),
            design: c.design.map(|d| (*d).clone()),
            state: c.autopilot.map(|a| a.state().clone()),
            last_sample: c.last_sample,
            warned: c.warned,
            warnings: c.warnings,
        }
    }
}

impl TryFrom<Snapshot> for Controller {
    type Error = String;
    fn try_from(s: Snapshot) -> Result<Self, String> {
        let autopilot = match (&s.design, s.state) {
            (Some(d), Some(state)) => {
                let mut a = d.build()?;
                a.set_state(state);
                Some(a)
            }
            _ => None,
        };
        Ok(Controller {
            clark_y: s.clark_y.map(Arc::new),
            models: Arc::new(s.models),
            design: s.design.map(Arc::new),
            autopilot,
            last_sample: s.last_sample,
            warned: s.warned,
            warnings: s.warnings,
            pending: None,
            spare: None,
        })
    }
}

/// The measurement and commands in `values`, in the order of [`ALL_INPUTS`].
fn inputs(values: &Values) -> [f64; 7] {
    INPUTS.map(|v| values.real(v))
}

impl Controller {
    /// The variable table.
    pub fn table() -> &'static VariableTable {
        static TABLE: OnceLock<VariableTable> = OnceLock::new();
        TABLE.get_or_init(|| VariableTable::with(|v: ControllerVar| model_range(v, v.declare())))
    }

    /// The design the autopilot was built from (after initialization).
    pub fn design(&self) -> Option<&Design> {
        self.design.as_deref()
    }

    /// The control for the sample `x` = [`inputs`] at time `t`, and the autopilot state after
    /// committing it, computed on a copy of the committed state.
    fn sample(&mut self, t: f64, x: [f64; 7]) -> Option<Pending> {
        let autopilot = self.autopilot.as_mut()?;
        let dt = self.last_sample.map_or(0.0, |t0| (t - t0).max(0.0));
        let committed = match self.spare.take() {
            Some(mut s) => {
                s.clone_from(autopilot.state());
                s
            }
            None => autopilot.state().clone(),
        };
        let out = autopilot.step(
            &Measurement {
                v: x[0],
                alpha: x[1],
                theta: x[2],
                q: x[3],
                altitude: x[4],
            },
            &Reference {
                airspeed: x[5],
                altitude: x[6],
            },
            dt,
        );
        let state = autopilot.replace_state(committed);
        Some(Pending {
            t,
            inputs: x,
            state,
            out,
        })
    }
}

/// Writes an autopilot output into the values.
fn write_outputs(values: &mut Values, out: &AutopilotOutput) {
    use ControllerVar::*;
    values.set_real(FeatherAmplitude, out.feather_amplitude);
    values.set_real(TailDeflection, out.tail_deflection);
    values.set_real(ThetaRef, out.theta_ref);
    values.set_boolean(Warning, out.inversion.is_warning());
    values.set_boolean(SaturatedFeather, out.saturated[0]);
    values.set_boolean(SaturatedTail, out.saturated[1]);
    values.set_boolean(PitchLimited, out.pitch_limited);
}

impl FmuModel for Controller {
    const MODEL_IDENTIFIER: &'static str = "NidController";
    const MODEL_NAME: &'static str = "NidController";
    const DESCRIPTION: &'static str =
        "Nonlinear inverse dynamics (NID) controller of the animalopter: airspeed by feathering amplitude, pitch attitude by elevator, altitude by an outer loop";
    const RESOURCES: &'static [Resource] =
        &animalopter_fmu::vehicle::resources(include_bytes!("../resources/README.txt"));
    const DOCUMENTATION: &'static str = "<p>The controller of the animalopter study (paper Section 7). It owns a \
control-affine model x' = F(x) + G(x) u (Eq. 4) of the vehicle's cycle-averaged longitudinal motion, computes the Lie derivatives \
(Eqs. 7, 9) and relative degrees of the tracked outputs y = h(x) (Eq. 5), inverts the decoupling matrix D(x) (Eq. 7) in the law \
u = D<sup>-1</sup>(v - N) (Eq. 6) and imposes linear error dynamics with the diagonal gains P<sub>j</sub> (Eq. 8), with integral \
action against model mismatch. Tracked: airspeed through \
the feathering amplitude, pitch attitude through the elevator; an outer loop turns altitude error into the pitch command \
<code>theta_ref</code>. By default the measurements are averaged over one flapping cycle and the half-period delay of the \
average is predicted with the model.</p>\n<p>It implements M. Lasek, J. Pietrucha, K. Sibilski, M. Z&#322;ocka, <em>A study of flight \
dynamics and automatic control of an animalopter</em>. Its vehicle parameters carry the plant's names and defaults, so a \
controller whose model differs from the plant can be studied. Connect <code>V</code>, <code>alpha</code>, <code>theta</code>, \
<code>q</code>, <code>altitude</code> to the <code>Animalopter</code> outputs of the same names, and \
<code>featherAmplitude</code>, <code>tailDeflection</code> to its inputs.</p>\n<p>Timing: the outputs at a communication point \
are the control for the inputs set at that point (direct feedthrough: set the inputs, then read the outputs); \
<code>fmi2DoStep</code> commits that sample, which holds over the step. The measurement filter and the integrators take every communication point; \
the control is recomputed at the first communication point at or after each instant k \
<code>control.samplePeriod</code> after the first communication point (default 0.005 s; 0: at every point) and held in between \
(zero-order hold); a change of the commands updates at once. D(x) warnings are logged in \
<code>logStatusWarning</code> when they begin and end.</p>\n<p>The internal model is built at the end of initialization \
from cycle-averaged strip-theory runs of the controller's own vehicle parameters (resolution <code>model.stripCount</code>, \
<code>model.stepsPerCycle</code>), with the Clark Y polar of the FMU's <code>resources/</code>.</p>";

    fn variables() -> &'static VariableTable {
        Self::table()
    }

    fn guid() -> String {
        animalopter_fmi::cached_guid!()
    }

    fn default_experiment() -> DefaultExperiment {
        // Coupled with the plant at the plant's communication step.
        animalopter_fmu::Plant::default_experiment()
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let clark_y = match &ctx.resources {
            Some(dir) => Some(load_clark_y(dir)?),
            None => {
                ctx.logger.warning(
                    "no fmuResourceLocation: the Clark Y polar cannot be loaded, the controller's \
                     model needs wing.section = flatPlate",
                );
                None
            }
        };
        Ok(Controller {
            clark_y: clark_y.map(Arc::new),
            models: Arc::default(),
            design: None,
            autopilot: None,
            last_sample: None,
            warned: false,
            warnings: 0,
            pending: None,
            spare: None,
        })
    }

    fn exit_initialization(
        &mut self,
        _t: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), String> {
        let (models, clark_y) = (Arc::make_mut(&mut self.models), self.clark_y.as_deref());
        let design = Design::from_values(values, |v| {
            models.get(v, ModelResolution::of(values), clark_y)
        })?;
        self.autopilot = Some(design.build()?);
        let resolution = ModelResolution::of(values);
        let vehicle = Vehicle::from_values(Controller::table(), values);
        let steps = model_steps_per_cycle(&vehicle, resolution, self.clark_y.as_deref())?;
        if steps > resolution.steps_per_cycle {
            log.warning(&format!(
                "model.stepsPerCycle = {} gives a step above the RK4 stability limit of the \
                 aerodynamic lag states at {} m/s: the internal model's cycle averages take \
                 {steps} steps per flapping cycle instead",
                resolution.steps_per_cycle,
                MODEL_SPEEDS[MODEL_SPEEDS.len() - 1]
            ));
        }
        log.event(&format!(
            "NID controller built around the model trim at {} m/s",
            design.trim_airspeed
        ));
        self.design = Some(Arc::new(design));
        self.last_sample = None;
        self.warned = false;
        self.warnings = 0;
        self.pending = None;
        Ok(())
    }

    fn calculate_outputs(&mut self, phase: Phase, t: f64, values: &mut Values) {
        if phase == Phase::Initialization {
            // From the parameters as they are now: the autopilot they would build, sampled at
            // the current inputs. Parameters that build none give the provisional trim (the
            // end of initialization then fails with the reason).
            let (models, clark_y) = (Arc::make_mut(&mut self.models), self.clark_y.as_deref());
            match Design::from_values(values, |v| {
                models.get(v, ModelResolution::of(values), clark_y)
            })
            .and_then(|d| d.build())
            {
                Ok(autopilot) => {
                    self.autopilot = Some(autopilot);
                    self.last_sample = None;
                }
                Err(_) => {
                    self.autopilot = None;
                    values.set_real(ControllerVar::FeatherAmplitude, TRIM_FEATHER_AMPLITUDE);
                    values.set_real(ControllerVar::TailDeflection, TRIM_TAIL_DEFLECTION);
                    values.set_real(ControllerVar::ThetaRef, values.real(ControllerVar::Theta));
                    return;
                }
            }
        }
        if let Some(p) = self.sample(t, inputs(values)) {
            write_outputs(values, &p.out);
            self.spare = self.pending.replace(p).map(|old| old.state);
        }
    }

    fn do_step(&mut self, t: f64, _h: f64, values: &Values, log: &Logger) -> StepResult {
        let x = inputs(values);
        let sample = match self.pending.take() {
            Some(p) if p.t == t && p.inputs == x => Some(p),
            other => {
                self.spare = other.map(|old| old.state).or(self.spare.take());
                self.sample(t, x)
            }
        };
        let Some(Pending { state, out, .. }) = sample else {
            return StepResult::Error("the controller was not initialized".into());
        };
        if let Some(a) = self.autopilot.as_mut() {
            self.spare = Some(a.replace_state(state));
        }
        self.last_sample = Some(t);
        let warning = out.inversion.is_warning();
        if warning {
            self.warnings += 1;
        }
        if warning != self.warned {
            log.warning(&match out.inversion {
                Inversion::Damped {
                    sigma_min,
                    sigma_max,
                    damping,
                } => format!(
                    "t = {t}: D(x) near-singular (sigma_min/sigma_max = {:.3e}), damped inverse with lambda = {damping:.3e}",
                    sigma_min / sigma_max
                ),
                Inversion::NonFinite => {
                    format!("t = {t}: D(x) or the measurements not finite, control held")
                }
                Inversion::Exact { .. } => format!(
                    "t = {t}: D(x) regular again after {} samples with warnings",
                    self.warnings
                ),
            });
            self.warned = warning;
        }
        StepResult::Ok
    }

    /// Nothing to keep: the step above never discards (it commits its sample and returns Ok, or
    /// Error before changing anything but `pending`), so [`FmuModel::restore`] is never called
    /// for the controller. A discarding path added to `do_step` must checkpoint the autopilot
    /// state, `last_sample`, the warning counters and `pending` here.
    type Checkpoint = ();

    fn checkpoint(&self) {}

    fn restore(&mut self, (): ()) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use animalopter_fmi::{Causality, VarId};
    use animalopter_fmu::vehicle::VehicleParam;

    // The two tables share the vehicle parameters and enumerations of `animalopter_fmu::vehicle`;
    // these tests see both.

    /// Each model's Rust enum lists the items of its declared type in order (the variant of
    /// value i is item i), and each model's table declares exactly that type.
    #[test]
    fn the_enums_are_their_declared_types() {
        use animalopter_fmi::FmiEnum;
        use animalopter_fmu::plant::AeroModel;
        use animalopter_fmu::vehicle::WingSection;
        fn check<E: FmiEnum>(tables: &[&VariableTable]) {
            assert_eq!(E::ALL.len(), E::TYPE.items.len(), "{}", E::TYPE.name);
            for (i, &e) in E::ALL.iter().enumerate() {
                let value = i as i32 + 1;
                assert_eq!(e.as_fmi(), value, "{e:?}");
                assert_eq!(E::from_fmi(value), Some(e));
                assert_eq!(E::from_name(E::TYPE.items[i].0), Some(e));
            }
            for t in tables {
                assert_eq!(t.enumeration(E::TYPE.name), Some(&E::TYPE));
            }
        }
        let (plant, controller) = (animalopter_fmu::Plant::table(), Controller::table());
        check::<AeroModel>(&[plant]);
        check::<WingSection>(&[plant, controller]);
        check::<FilterKind>(&[controller]);
        assert_eq!(
            plant.item_value("aeroModel", "panel"),
            Ok(AeroModel::Panel.as_fmi())
        );
        assert_eq!(
            controller.item_value("filter.kind", "firstOrder"),
            Ok(FilterKind::FirstOrder.as_fmi())
        );
    }

    /// Reading the start values back gives exactly the physics' default vehicle: every
    /// parameter reaches its field, and no field is left to a default the table doesn't show.
    #[test]
    fn start_values_are_the_default_vehicle() {
        for table in [animalopter_fmu::Plant::table(), Controller::table()] {
            let v = animalopter_fmu::vehicle::Vehicle::from_values(table, &table.start_values());
            assert_eq!(
                v.params,
                animalopter_physics::dynamics::VehicleParams::default()
            );
        }
        // Each parameter moves its own field.
        for &p in VehicleParam::ALL {
            let mut v = animalopter_physics::dynamics::VehicleParams::default();
            let Some(slot) = p.slot(&mut v) else { continue };
            *slot += 1.0;
            assert_ne!(
                v,
                animalopter_physics::dynamics::VehicleParams::default(),
                "{p:?}"
            );
        }
    }

    /// The Clark Y polar of the FMUs' resources.
    fn test_resources() -> std::path::PathBuf {
        animalopter_test_kit::resources::dir::<Controller>()
    }

    /// A controller instantiated with the FMUs' resources, and its memory logger.
    fn instantiated(debug: bool) -> (Controller, Logger) {
        let log = Logger::memory("c", debug);
        let ctx = InstantiateContext {
            instance_name: "c",
            resources: Some(test_resources()),
            logger: &log,
        };
        (Controller::instantiate(&ctx).unwrap(), log)
    }

    /// Inconsistent limits are refused at the end of initialization, with the reason.
    #[test]
    fn crossed_limits_are_refused() {
        let (mut c, log) = instantiated(false);
        let mut values = Controller::table().start_values();
        assert!(c.exit_initialization(0.0, &values, &log).is_ok());
        let max = values.real(ControllerVar::FeatherAmplitudeMax);
        values.set(ControllerVar::FeatherAmplitudeMin.vr(), (max + 0.01).into());
        let err = c.exit_initialization(0.0, &values, &log).unwrap_err();
        assert!(err.contains("limit.featherAmplitudeMin"), "{err}");
    }

    /// Too few model.stepsPerCycle for the lag states' stability are raised to the fewest that
    /// are stable at the fastest model speed, with a warning naming the controller's own
    /// parameter; the model is then the one built with that many steps asked for directly.
    #[test]
    fn unstable_model_steps_are_raised_with_a_warning() {
        let (mut c, log) = instantiated(true);
        let mut values = Controller::table().start_values();
        // Half the default chord doubles the lag states' fastest rate (2U/c): T/8 is then
        // above their RK4 stability limit (it is just below it with the default chord).
        values.set(ControllerVar::ModelStepsPerCycle.vr(), Value::Integer(8));
        values.set(ControllerVar::WingChord.vr(), Value::Real(0.04));
        c.exit_initialization(0.0, &values, &log).unwrap();
        let warning = log
            .records()
            .into_iter()
            .find(|r| r.status == animalopter_fmi::types::fmi2Status::fmi2Warning)
            .expect("a warning")
            .message;
        println!("{warning}");
        assert!(warning.contains("model.stepsPerCycle = 8"), "{warning}");
        assert!(!warning.contains("maxStepFraction"), "{warning}");
        let steps: usize = warning
            .split_once(" take ")
            .and_then(|(_, r)| r.split_whitespace().next()?.parse().ok())
            .unwrap_or_else(|| panic!("no step count in {warning}"));
        assert!(steps > 8, "{steps}");
        let model = |steps: i32| {
            let mut v = values.clone();
            v.set(
                ControllerVar::ModelStepsPerCycle.vr(),
                Value::Integer(steps),
            );
            let vehicle = Vehicle::from_values(Controller::table(), &v);
            internal_model(&vehicle, ModelResolution::of(&v), c.clark_y.as_deref()).unwrap()
        };
        assert_eq!(c.design().unwrap().model, model(steps as i32));
        assert_eq!(model(8), model(steps as i32));
    }

    /// A controller after initialization with the start values changed by `edit`.
    fn initialized(edit: impl FnOnce(&mut Values)) -> (Controller, Values, Logger) {
        let (mut c, log) = instantiated(true);
        let mut values = Controller::table().start_values();
        edit(&mut values);
        c.exit_initialization(0.0, &values, &log).unwrap();
        (c, values, log)
    }

    /// A measurement sequence off the model trim: airspeed 0.5 m/s low, nose 2 deg up, some
    /// pitch rate, 1 m below the commanded altitude, with a flapping-like ripple.
    fn measurement(k: usize, h: f64) -> [f64; 5] {
        let t = k as f64 * h;
        let ripple = (2.0 * std::f64::consts::PI * 10.0 * t).sin();
        [
            9.5 + 0.1 * t + 0.2 * ripple,
            0.02 + 0.01 * ripple,
            0.05 - 0.01 * t,
            0.1 * ripple,
            9.0 + 0.2 * t,
        ]
    }

    fn set_measurement(values: &mut Values, m: [f64; 5]) {
        for (var, x) in INPUTS.iter().zip(m) {
            values.set(var.vr(), x.into());
        }
    }

    /// Driven through the FMU calls (set inputs, read outputs, step), the controller is the
    /// autopilot of `docs/nid-controller.md` sampled at the communication points: the same
    /// outputs, bit for bit, as `LongitudinalAutopilot::step` called directly with the same
    /// measurements and dt = time since the previous sample (0 at the first). Reading the
    /// outputs twice, or with other inputs first, changes nothing.
    #[test]
    fn outputs_are_the_sampled_autopilot() {
        let h = 1e-3;
        let (mut c, mut values, log) = initialized(|v| {
            v.set(ControllerVar::VRef.vr(), 10.0.into());
            v.set(ControllerVar::AltitudeRef.vr(), 10.0.into());
        });
        let design = c.design().unwrap().clone();
        assert_eq!(design.trim_airspeed, 10.0, "trim.V = 0 takes V_ref");
        let mut reference = design.build().unwrap();
        for k in 0..400 {
            let t = k as f64 * h;
            // A stale read with other inputs first, as a Jacobi master would make.
            set_measurement(&mut values, [7.0, 0.3, -0.2, 1.0, 3.0]);
            c.calculate_outputs(Phase::Simulation, t, &mut values);
            let m = measurement(k, h);
            set_measurement(&mut values, m);
            c.calculate_outputs(Phase::Simulation, t, &mut values);
            c.calculate_outputs(Phase::Simulation, t, &mut values);
            let expected = reference.step(
                &Measurement {
                    v: m[0],
                    alpha: m[1],
                    theta: m[2],
                    q: m[3],
                    altitude: m[4],
                },
                &Reference {
                    airspeed: 10.0,
                    altitude: 10.0,
                },
                // The FMU's dt: the difference of the communication points.
                if k == 0 { 0.0 } else { t - (k - 1) as f64 * h },
            );
            assert_eq!(
                values.real(ControllerVar::FeatherAmplitude),
                expected.feather_amplitude,
                "k = {k}"
            );
            assert_eq!(
                values.real(ControllerVar::TailDeflection),
                expected.tail_deflection,
                "k = {k}"
            );
            assert_eq!(
                values.real(ControllerVar::ThetaRef),
                expected.theta_ref,
                "k = {k}"
            );
            assert_eq!(c.do_step(t, h, &values, &log), StepResult::Ok);
        }
        // The loop acted: the controls moved away from the model trim.
        let (_, u_trim) = design.model.trim(10.0, 0.0).unwrap();
        assert!((values.real(ControllerVar::FeatherAmplitude) - u_trim[0]).abs() > 1e-3);
    }

    /// The FMU state survives a postcard round trip (what fmi2SerializeFMUstate does): the
    /// restored controller continues bit-identically.
    #[test]
    fn serialized_state_continues_identically() {
        let h = 1e-3;
        let (mut a, mut values, log) = initialized(|_| {});
        for k in 0..150 {
            set_measurement(&mut values, measurement(k, h));
            a.do_step(k as f64 * h, h, &values, &log);
        }
        let bytes = postcard::to_allocvec(&a).unwrap();
        let mut b: Controller = postcard::from_bytes(&bytes).unwrap();
        for k in 150..300 {
            set_measurement(&mut values, measurement(k, h));
            let t = k as f64 * h;
            let mut vb = values.clone();
            a.calculate_outputs(Phase::Simulation, t, &mut values);
            b.calculate_outputs(Phase::Simulation, t, &mut vb);
            for var in [
                ControllerVar::FeatherAmplitude,
                ControllerVar::TailDeflection,
            ] {
                assert_eq!(values.real(var), vb.real(var), "k = {k}");
            }
            a.do_step(t, h, &values, &log);
            b.do_step(t, h, &vb, &log);
        }
    }

    /// A near-singular D(x) (here: every D counts as near-singular, threshold 1) is logged once
    /// in logStatusWarning when it begins, and flagged on the `warning` output.
    #[test]
    fn inversion_warnings_are_logged_once() {
        let h = 1e-3;
        let (mut c, mut values, log) = initialized(|v| {
            v.set(ControllerVar::MinInverseCondition.vr(), 1.0.into());
        });
        for k in 0..50 {
            set_measurement(&mut values, measurement(k, h));
            c.calculate_outputs(Phase::Simulation, k as f64 * h, &mut values);
            assert!(values.boolean(ControllerVar::Warning));
            c.do_step(k as f64 * h, h, &values, &log);
        }
        let warnings: Vec<_> = log
            .records()
            .into_iter()
            .filter(|r| r.category == "logStatusWarning")
            .collect();
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0].message.contains("near-singular"),
            "{}",
            warnings[0].message
        );
    }

    /// The default gains are the autopilot's defaults (P0 = 1/tau, omega^2, 2 zeta omega),
    /// except the altitude loop's: tuned through the FMUs for the flying vehicle
    /// (docs/nid-controller.md, "Default gains"), where the library's are for the placeholder.
    #[test]
    fn default_parameters_are_the_autopilot_defaults() {
        let values = Controller::table().start_values();
        let d = Design::from_values(&values, |_| Ok(LongitudinalModel::placeholder())).unwrap();
        let f = values.real(ControllerVar::FlapFrequency);
        let mut expected = AutopilotParams::defaults(f);
        expected.altitude = AltitudeHoldParams {
            kp: 0.25,
            ki: 0.06,
            kd: 0.25 * 1.2,
            ..expected.altitude
        };
        // Computed through sqrt and divisions: equal to rounding.
        let p = &d.params;
        for (a, b) in [
            (p.pitch_frequency, expected.pitch_frequency),
            (p.pitch_damping, expected.pitch_damping),
            (p.pitch_integral_gain, expected.pitch_integral_gain),
            (p.speed_protection_gain, expected.speed_protection_gain),
        ] {
            assert!((a - b).abs() < 1e-12 * b.abs(), "{a} vs {b}");
        }
        expected.pitch_frequency = p.pitch_frequency;
        expected.pitch_damping = p.pitch_damping;
        expected.pitch_integral_gain = p.pitch_integral_gain;
        expected.speed_protection_gain = p.speed_protection_gain;
        assert_eq!(d.params, expected);
    }

    #[test]
    fn the_table_is_valid_fmi() {
        Controller::table()
            .validate()
            .unwrap_or_else(|p| panic!("{}", p.join("\n")));
    }

    /// The controller's measured inputs are plant outputs of the same name and unit, and its
    /// outputs are plant inputs of the same name and unit (docs/interface.md).
    #[test]
    fn it_wires_to_the_plant() {
        let (c, p) = (Controller::table(), animalopter_fmu::Plant::table());
        for (name, mine, theirs) in [
            ("V", Causality::Input, Causality::Output),
            ("alpha", Causality::Input, Causality::Output),
            ("theta", Causality::Input, Causality::Output),
            ("q", Causality::Input, Causality::Output),
            ("altitude", Causality::Input, Causality::Output),
            ("featherAmplitude", Causality::Output, Causality::Input),
            ("tailDeflection", Causality::Output, Causality::Input),
        ] {
            let (a, b) = (c.by_name(name).unwrap(), p.by_name(name).unwrap());
            assert_eq!((a.causality, b.causality), (mine, theirs), "{name}");
            assert_eq!(a.unit, b.unit, "{name}");
        }
        for param in VehicleParam::ALL {
            let name = param.declare().name;
            assert_eq!(
                c.by_name(name).unwrap().start,
                p.by_name(name).unwrap().start,
                "{name}"
            );
        }
    }
}
