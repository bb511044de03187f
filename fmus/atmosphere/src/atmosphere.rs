//! The `Atmosphere` FMU: the wind over the vehicle's track, for the plant's `wind.*` inputs.
//!
//! The variable table below is the complete interface; the physics is
//! [`animalopter_physics::atmosphere::Atmosphere`]. Timing: the outputs at a communication point
//! are the wind there, from the state alone (no direct feedthrough, so the plant's airspeed,
//! which depends on the wind at once, can feed the Atmosphere's input without an algebraic
//! loop); `fmi2DoStep(t, h)` advances the turbulence by the airspeed at t times h metres along
//! the track the position inputs trace.

use animalopter_fmi::{
    DefaultExperiment, FmuModel, InstantiateContext, Logger, Phase, Resource, StepResult, Values,
    Variable, VariableTable,
};
use animalopter_physics::atmosphere::{
    Atmosphere as Air, AtmosphereConfig, DrydenScales, Gust, Track, Turbulence,
};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

const DEG: f64 = std::f64::consts::PI / 180.0;
/// m/s per knot.
const KNOT: f64 = 1852.0 / 3600.0;

fn r(name: &'static str, description: &'static str) -> Variable {
    Variable::real(name, description)
}

animalopter_fmi::fmi_enum! {
    /// The turbulence's severity, as `turbulence.severity` encodes it.
    pub enum Severity: "TurbulenceSeverity", "Dryden turbulence: none, the low-altitude model at a severity, or given scales" {
        None = ("none", "No turbulence"),
        Light = ("light", "Low-altitude model (MIL-F-8785C) at the vehicle's altitude, wind at 20 ft 15 kt"),
        Moderate = ("moderate", "Low-altitude model, wind at 20 ft 30 kt"),
        Severe = ("severe", "Low-altitude model, wind at 20 ft 45 kt"),
        Given = ("given", "Intensities turbulence.sigma* and scale lengths turbulence.length* as set"),
    }
}

/// The defaults: calm, and a gust of the standard's shape ready to be given an amplitude.
fn defaults() -> AtmosphereConfig {
    AtmosphereConfig::default()
}

/// The outputs have no direct feedthrough.
const NONE: &[AtmosphereVar] = &[];
/// What the initial wind depends on. At the start the track is north, so the turbulence's u,
/// v, w are the north, east and down components: the mean wind, each component's intensity
/// (the first draw is from the stationary distribution, whose shape does not depend on the
/// scale length), the severity, the seed, and the altitude that sets the low-altitude
/// horizontal intensities. The position, the airspeed and the gust (it begins after the
/// start) do not enter.
const INITIAL_NORTH: &[AtmosphereVar] = &[
    AtmosphereVar::Altitude,
    AtmosphereVar::WindSpeed,
    AtmosphereVar::WindFrom,
    AtmosphereVar::TurbulenceSeverity,
    AtmosphereVar::TurbulenceSeed,
    AtmosphereVar::SigmaU,
];
const INITIAL_EAST: &[AtmosphereVar] = &[
    AtmosphereVar::Altitude,
    AtmosphereVar::WindSpeed,
    AtmosphereVar::WindFrom,
    AtmosphereVar::TurbulenceSeverity,
    AtmosphereVar::TurbulenceSeed,
    AtmosphereVar::SigmaV,
];
/// (The low-altitude σ_w = 0.1 W20 does not depend on the altitude.)
const INITIAL_DOWN: &[AtmosphereVar] = &[
    AtmosphereVar::TurbulenceSeverity,
    AtmosphereVar::TurbulenceSeed,
    AtmosphereVar::SigmaW,
];

animalopter_fmi::fmi_variables! {
    /// The Atmosphere's variables; value reference = position.
    pub enum AtmosphereVar {
        // Inputs: the vehicle's track (connect the plant's outputs of the same names).
        X => r("x", "Vehicle position north (the plant's x)").input(0.0).unit("m").range(-1.0e7, 1.0e7),
        Y => r("y", "Vehicle position east (the plant's y)").input(0.0).unit("m").range(-1.0e7, 1.0e7),
        Altitude => r("altitude", "Vehicle altitude (the plant's altitude): sets the low-altitude turbulence scales").input(10.0).unit("m").range(-1.0e4, 1.0e5),
        V => r("V", "Vehicle airspeed (the plant's V): the turbulence is frozen in the air and flown through at this speed").input(10.0).unit("m/s").range(0.0, 200.0),

        // Mean wind.
        WindSpeed => r("wind.speed", "Mean wind speed, uniform").parameter(defaults().mean_speed).unit("m/s").range(0.0, 50.0),
        WindFrom => r("wind.fromDirection", "Direction the mean wind blows from, clockwise from north (meteorological: 0 = a north wind, moving the air south)").parameter(defaults().mean_from).angle().range(-360.0 * DEG, 360.0 * DEG),

        // Turbulence.
        TurbulenceSeverity => Variable::enumeration::<Severity>("turbulence.severity", "Dryden turbulence: none, light / moderate / severe (MIL-F-8785C low-altitude model at the vehicle's altitude, clamped to 10 ... 1000 ft) or given (turbulence.sigma*, turbulence.length*)").parameter(Severity::None),
        TurbulenceSeed => Variable::integer("turbulence.seed", "Seed of the turbulence's random series: the same seed gives the same series").parameter(defaults().seed as i32).range(0.0, i32::MAX as f64),
        SigmaU => r("turbulence.sigmaU", "Given intensity of the longitudinal component (along the track through the air)").parameter(1.0).unit("m/s").range(0.0, 30.0),
        SigmaV => r("turbulence.sigmaV", "Given intensity of the lateral component").parameter(1.0).unit("m/s").range(0.0, 30.0),
        SigmaW => r("turbulence.sigmaW", "Given intensity of the vertical component").parameter(1.0).unit("m/s").range(0.0, 30.0),
        LengthU => r("turbulence.lengthU", "Given scale length of the longitudinal component").parameter(200.0).unit("m").range(0.1, 1.0e5),
        LengthV => r("turbulence.lengthV", "Given scale length of the lateral component").parameter(100.0).unit("m").range(0.1, 1.0e5),
        LengthW => r("turbulence.lengthW", "Given scale length of the vertical component").parameter(50.0).unit("m").range(0.1, 1.0e5),

        // Discrete gust.
        GustStart => r("gust.start", "Time the vehicle enters the 1 - cos gust").parameter(defaults().gust.start).unit("s").range(0.0, 1.0e7),
        GustLength => r("gust.length", "Length of the gust along the track through the air (full wave: up and back to 0)").parameter(defaults().gust.length).unit("m").range(0.01, 1.0e5),
        GustAmplitude => r("gust.amplitude", "Peak velocity of the gust (0: no gust)").parameter(defaults().gust.amplitude).unit("m/s").range(-50.0, 50.0),
        GustAzimuth => r("gust.azimuth", "Direction the gust's air moves toward, clockwise from north").parameter(defaults().gust.azimuth).angle().range(-360.0 * DEG, 360.0 * DEG),
        GustElevation => r("gust.elevation", "Elevation of the gust's direction above the horizon: 90 deg is an updraft, -90 deg a downdraft").parameter(defaults().gust.elevation).angle().range(-90.0 * DEG, 90.0 * DEG),

        // Outputs: the wind (connect to the plant's inputs of the same names).
        WindNorth => r("wind.north", "Wind: velocity of the air over the earth, north component (mean, turbulence, gust)").output(NONE).unit("m/s").initially(INITIAL_NORTH),
        WindEast => r("wind.east", "Wind: velocity of the air over the earth, east component").output(NONE).unit("m/s").initially(INITIAL_EAST),
        WindDown => r("wind.down", "Wind: velocity of the air over the earth, down component (an updraft is negative)").output(NONE).unit("m/s").initially(INITIAL_DOWN),
    }
}

/// The model: the wind history, built from the parameters at the latest in
/// ExitInitializationMode.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Atmosphere {
    air: Option<Air>,
}

/// The wind history the parameters describe.
fn config_of(values: &Values) -> AtmosphereConfig {
    use AtmosphereVar::*;
    let low = |knots: f64| Turbulence::LowAltitude { w20: knots * KNOT };
    let turbulence = match values.item(TurbulenceSeverity) {
        Some(Severity::None) | None => Turbulence::None,
        Some(Severity::Light) => low(15.0),
        Some(Severity::Moderate) => low(30.0),
        Some(Severity::Severe) => low(45.0),
        Some(Severity::Given) => Turbulence::Given(DrydenScales {
            sigma: [SigmaU, SigmaV, SigmaW].map(|v| values.real(v)),
            length: [LengthU, LengthV, LengthW].map(|v| values.real(v)),
        }),
    };
    AtmosphereConfig {
        mean_speed: values.real(WindSpeed),
        mean_from: values.real(WindFrom),
        turbulence,
        seed: values.integer(TurbulenceSeed).max(0) as u64,
        gust: Gust {
            start: values.real(GustStart),
            length: values.real(GustLength),
            amplitude: values.real(GustAmplitude),
            azimuth: values.real(GustAzimuth),
            elevation: values.real(GustElevation),
        },
    }
}

/// The vehicle's track as the inputs give it.
fn track_of(values: &Values) -> Track {
    use AtmosphereVar::*;
    Track {
        north: values.real(X),
        east: values.real(Y),
        altitude: values.real(Altitude),
        airspeed: values.real(V),
    }
}

impl Atmosphere {
    /// The variable table.
    pub fn table() -> &'static VariableTable {
        static TABLE: OnceLock<VariableTable> = OnceLock::new();
        TABLE.get_or_init(VariableTable::new::<AtmosphereVar>)
    }

    /// The wind history, if built.
    pub fn air(&self) -> Option<&Air> {
        self.air.as_ref()
    }

    /// Builds the wind history for `values` (masters read outputs in initialization mode after
    /// every set; building one is a few draws of the generator). On `Err` the previous stays.
    fn ensure_air(&mut self, values: &Values) -> Result<&Air, String> {
        let air = Air::new(config_of(values), &track_of(values))?;
        Ok(self.air.insert(air))
    }
}

/// Writes the wind of `air` into the outputs.
fn write_wind(air: &Air, values: &mut Values) {
    use AtmosphereVar::*;
    let [n, e, d] = air.wind();
    values.set_real(WindNorth, n);
    values.set_real(WindEast, e);
    values.set_real(WindDown, d);
}

impl FmuModel for Atmosphere {
    const MODEL_IDENTIFIER: &'static str = "Atmosphere";
    const MODEL_NAME: &'static str = "Atmosphere";
    const DESCRIPTION: &'static str =
        "Wind for the animalopter: mean wind, Dryden turbulence sampled along the vehicle's track, a discrete 1 - cos gust";
    const RESOURCES: &'static [Resource] = &[Resource {
        path: "README.txt",
        bytes: include_bytes!("../resources/README.txt"),
    }];
    const DOCUMENTATION: &'static str = "<p>The air the <code>Animalopter</code> plant flies through. Its outputs \
<code>wind.north</code>, <code>wind.east</code>, <code>wind.down</code> (the air's velocity over the earth, m/s) go to the plant's \
inputs of the same names; its inputs <code>x</code>, <code>y</code>, <code>altitude</code>, <code>V</code> come from the plant's \
outputs. The wind is the sum of a uniform mean wind (<code>wind.speed</code> from <code>wind.fromDirection</code>), Dryden \
turbulence (MIL-F-8785C, MIL-HDBK-1797: longitudinal spectrum &sigma;&sup2; 2L/&pi; / (1 + (L&Omega;)&sup2;), transverse \
&sigma;&sup2; L/&pi; (1 + 3(L&Omega;)&sup2;) / (1 + (L&Omega;)&sup2;)&sup2;) and a discrete gust A/2 (1 - cos 2&pi;s/d).</p>\n\
<p>The turbulence is frozen in the air mass and sampled along the distance the vehicle flies through it (airspeed times \
time), in axes along its horizontal track through the air, to its right and down; its shaping filters are discretized \
exactly for any step, and its random series is seeded (<code>turbulence.seed</code>): the same seed gives the same series, \
and the FMU state holds the generator, so a restored state continues it bit for bit. The outputs have no direct \
feedthrough: the step advances the series with the inputs at its start.</p>";

    fn variables() -> &'static VariableTable {
        Self::table()
    }

    fn guid() -> String {
        animalopter_fmi::cached_guid!()
    }

    fn default_experiment() -> DefaultExperiment {
        // The plant's communication step.
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-3,
            tolerance: None,
        }
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Atmosphere { air: None })
    }

    fn exit_initialization(
        &mut self,
        _t: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), String> {
        let air = self.ensure_air(values)?;
        log.event(&format!(
            "initialized: turbulence {:?}, seed {}",
            air.config().turbulence,
            air.config().seed
        ));
        Ok(())
    }

    fn calculate_outputs(&mut self, phase: Phase, _t: f64, values: &mut Values) {
        match phase {
            Phase::Initialization => match self.ensure_air(values) {
                Ok(air) => write_wind(air, values),
                // ExitInitializationMode will report why; until then no wind is shown.
                Err(_) => {
                    for v in [
                        AtmosphereVar::WindNorth,
                        AtmosphereVar::WindEast,
                        AtmosphereVar::WindDown,
                    ] {
                        values.set_real(v, 0.0);
                    }
                }
            },
            Phase::Simulation => {
                if let Some(air) = &self.air {
                    write_wind(air, values);
                }
            }
        }
    }

    fn do_step(&mut self, _t: f64, h: f64, values: &Values, _log: &Logger) -> StepResult {
        let Some(air) = self.air.as_mut() else {
            return StepResult::Error("the wind was not initialized".into());
        };
        match air.advance(h, &track_of(values)) {
            Ok(()) => StepResult::Ok,
            Err(e) => StepResult::Error(e),
        }
    }

    /// A step changes the wind history only, and a refused one changes nothing.
    type Checkpoint = ();

    fn checkpoint(&self) -> Self::Checkpoint {}

    fn restore(&mut self, _checkpoint: Self::Checkpoint) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_valid_fmi() {
        Atmosphere::table()
            .validate()
            .unwrap_or_else(|p| panic!("{}", p.join("\n")));
    }

    /// The start values are the physics' calm default.
    #[test]
    fn the_start_values_are_the_library_defaults() {
        assert_eq!(
            config_of(&Atmosphere::table().start_values()),
            AtmosphereConfig::default()
        );
    }

    /// The outputs are the plant's wind inputs by name, and the inputs its outputs.
    #[test]
    fn it_connects_to_the_plant_by_name() {
        let t = Atmosphere::table();
        for (name, causality) in [
            ("wind.north", animalopter_fmi::Causality::Output),
            ("wind.east", animalopter_fmi::Causality::Output),
            ("wind.down", animalopter_fmi::Causality::Output),
            ("x", animalopter_fmi::Causality::Input),
            ("y", animalopter_fmi::Causality::Input),
            ("altitude", animalopter_fmi::Causality::Input),
            ("V", animalopter_fmi::Causality::Input),
        ] {
            assert_eq!(t.by_name(name).expect(name).causality, causality, "{name}");
        }
    }
}
