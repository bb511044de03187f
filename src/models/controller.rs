//! The `NidController` FMU: nonlinear inverse dynamics control of airspeed and pitch attitude
//! (paper Section 7), with an outer loop from altitude error to commanded pitch.
//!
//! The variable table below is the complete interface. The NID law itself is not wired yet:
//! the outputs are the provisional trim controls, clamped to the control limits.
//! `// physics wired by the lead after the NID branch lands`

use super::vehicle::{
    model_variables, vehicle_param_list, Vehicle, TRIM_FEATHER_AMPLITUDE, TRIM_TAIL_DEFLECTION,
    WING_SECTION,
};
use crate::fmi::{
    DefaultExperiment, FmuModel, InstantiateContext, Logger, Phase, StepResult, Values, Variable,
    VariableTable,
};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn r(name: &'static str, description: &'static str) -> Variable {
    Variable::real(name, description)
}

/// The NID law computes both controls from the whole measured state and both commands at the
/// same instant (u = D(x)⁻¹ (ν − L_F h), Eq. 6), so every output depends on every input.
const ALL_INPUTS: &[ControllerVar] = &[
    ControllerVar::V,
    ControllerVar::Alpha,
    ControllerVar::Theta,
    ControllerVar::Q,
    ControllerVar::Altitude,
    ControllerVar::VRef,
    ControllerVar::AltitudeRef,
];

vehicle_param_list!(model_variables! {
    /// The controller's variables; value reference = position.
    pub enum ControllerVar {
        // Inputs: measurements (start values: the plant's initial state) and commands.
        V => r("V", "Measured airspeed (plant output V)").input(8.0).unit("m/s").range(0.0, 100.0),
        Alpha => r("alpha", "Measured angle of attack (plant output alpha)").input(0.05).angle().range(-180.0 * DEG, 180.0 * DEG),
        Theta => r("theta", "Measured pitch angle (plant output theta)").input(0.05).angle().range(-180.0 * DEG, 180.0 * DEG),
        Q => r("q", "Measured pitch rate (plant output q)").input(0.0).rate(),
        Altitude => r("altitude", "Measured altitude (plant output altitude)").input(10.0).unit("m"),
        VRef => r("V_ref", "Commanded airspeed").input(8.0).unit("m/s").range(0.0, 100.0),
        AltitudeRef => r("altitude_ref", "Commanded altitude").input(10.0).unit("m"),

        // Outputs: the control vector.
        FeatherAmplitude => r("featherAmplitude", "gamma0, commanded feathering amplitude (to the plant input of the same name)").output(ALL_INPUTS).angle(),
        TailDeflection => r("tailDeflection", "delta_H, commanded elevator deflection, positive trailing edge down (to the plant input of the same name)").output(ALL_INPUTS).angle(),
        ThetaRef => r("theta_ref", "Pitch command of the outer altitude loop").output(&[ControllerVar::Altitude, ControllerVar::AltitudeRef]).angle(),

        // Gains of the linear error dynamics (diagonal P_j of Eq. 8) and of the outer loop.
        P0V => r("nid.P0_V", "Airspeed error dynamics e' + P0_V e = 0 (relative degree 1)").parameter(2.0).unit("1/s").range(0.0, 1.0e3).tunable(),
        P0Theta => r("nid.P0_theta", "Pitch error dynamics e'' + P1_theta e' + P0_theta e = 0: stiffness").parameter(16.0).unit("1/s2").range(0.0, 1.0e5).tunable(),
        P1Theta => r("nid.P1_theta", "Pitch error dynamics e'' + P1_theta e' + P0_theta e = 0: damping").parameter(8.0).unit("1/s").range(0.0, 1.0e3).tunable(),
        OuterKp => r("outer.Kp", "Altitude loop: pitch command per metre of altitude error").parameter(0.05).unit("rad/m").range(0.0, 10.0).tunable(),
        OuterKi => r("outer.Ki", "Altitude loop: integral gain").parameter(0.005).unit("rad/(m.s)").range(0.0, 10.0).tunable(),
        OuterThetaMax => r("outer.thetaMax", "Limit of the pitch command of the altitude loop").parameter(20.0 * DEG).angle().range(0.0, 90.0 * DEG).tunable(),

        // Control limits.
        FeatherAmplitudeMin => r("limit.featherAmplitudeMin", "Lower limit of the commanded feathering amplitude").parameter(0.0).angle().range(0.0, 45.0 * DEG),
        FeatherAmplitudeMax => r("limit.featherAmplitudeMax", "Upper limit of the commanded feathering amplitude").parameter(25.0 * DEG).angle().range(0.0, 45.0 * DEG),
        TailDeflectionMax => r("limit.tailDeflectionMax", "Limit of the commanded elevator deflection, +-").parameter(15.0 * DEG).angle().range(0.0, 30.0 * DEG),

        // ...followed by the shared vehicle parameters (wing.*, flap.*, feather.*, air.density,
        // gravity, body.*, tail.*), appended by `model_variables!`.
    }
});

/// The controller: its internal vehicle model and the outer loop's integrator.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Controller {
    pub vehicle: Vehicle,
    /// ∫ (altitude_ref − altitude) dt of the outer loop (m·s).
    pub altitude_error_integral: f64,
}

impl Controller {
    /// The variable table.
    pub fn table() -> &'static VariableTable {
        static TABLE: OnceLock<VariableTable> = OnceLock::new();
        TABLE.get_or_init(|| VariableTable::new::<ControllerVar>(vec![WING_SECTION]))
    }
}

impl FmuModel for Controller {
    const MODEL_IDENTIFIER: &'static str = "NidController";
    const MODEL_NAME: &'static str = "NidController";
    const DESCRIPTION: &'static str =
        "Nonlinear inverse dynamics (NID) controller of the animalopter: airspeed by feathering amplitude, pitch attitude by elevator, altitude by an outer loop";
    const DOCUMENTATION: &'static str = "<p>The controller of the animalopter study (paper Section 7). It owns a \
control-affine model x' = F(x) + G(x) u of the vehicle's cycle-averaged longitudinal motion, computes the Lie derivatives and \
relative degrees of the tracked outputs (Eqs. 7, 9), inverts the decoupling matrix D(x) (Eq. 6) and imposes linear error \
dynamics with the diagonal gains P<sub>j</sub> (Eq. 8). Tracked: airspeed through the feathering amplitude, pitch attitude through \
the elevator; an outer loop turns altitude error into the pitch command <code>theta_ref</code>.</p>\n<p>It implements M. Lasek, \
J. Pietrucha, K. Sibilski, M. Z&#322;ocka, <em>A study of flight dynamics and automatic control of an animalopter</em>. Its vehicle \
parameters carry the plant's names and defaults, so a controller whose model differs from the plant can be studied. Connect \
<code>V</code>, <code>alpha</code>, <code>theta</code>, <code>q</code>, <code>altitude</code> to the <code>Animalopter</code> outputs \
of the same names, and <code>featherAmplitude</code>, <code>tailDeflection</code> to its inputs.</p>";

    fn variables() -> &'static VariableTable {
        Self::table()
    }

    fn default_experiment() -> DefaultExperiment {
        // Coupled with the plant at the plant's communication step.
        crate::models::Plant::default_experiment()
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        let table = Self::table();
        Ok(Controller {
            vehicle: Vehicle::from_values(table, &table.start_values()),
            altitude_error_integral: 0.0,
        })
    }

    fn exit_initialization(
        &mut self,
        _t: f64,
        values: &Values,
        _log: &Logger,
    ) -> Result<(), String> {
        use ControllerVar::*;
        if values.real(FeatherAmplitudeMin) > values.real(FeatherAmplitudeMax) {
            return Err(format!(
                "limit.featherAmplitudeMin {} exceeds limit.featherAmplitudeMax {}",
                values.real(FeatherAmplitudeMin),
                values.real(FeatherAmplitudeMax)
            ));
        }
        self.vehicle = Vehicle::from_values(Self::table(), values);
        self.altitude_error_integral = 0.0;
        Ok(())
    }

    fn calculate_outputs(&mut self, _phase: Phase, _t: f64, values: &mut Values) {
        use ControllerVar::*;
        // physics wired by the lead after the NID branch lands: until then the controls are
        // the provisional trim, clamped to the limits, and the pitch command is the trim pitch.
        let (lo, hi) = (
            values.real(FeatherAmplitudeMin),
            values.real(FeatherAmplitudeMax),
        );
        let tail_max = values.real(TailDeflectionMax);
        values.set_real(
            FeatherAmplitude,
            TRIM_FEATHER_AMPLITUDE.clamp(lo, hi.max(lo)),
        );
        values.set_real(
            TailDeflection,
            TRIM_TAIL_DEFLECTION.clamp(-tail_max, tail_max),
        );
        values.set_real(ThetaRef, values.real(Theta));
    }

    fn do_step(&mut self, _t: f64, h: f64, values: &Values, _log: &Logger) -> StepResult {
        use ControllerVar::*;
        self.altitude_error_integral += h * (values.real(AltitudeRef) - values.real(Altitude));
        StepResult::Ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::{Causality, VarId};
    use crate::models::vehicle::VehicleParam;

    /// Inconsistent limits are refused at the end of initialization, with the reason.
    #[test]
    fn crossed_limits_are_refused() {
        let log = Logger::memory("c", false);
        let ctx = InstantiateContext {
            instance_name: "c",
            resources: None,
            logger: &log,
        };
        let mut c = Controller::instantiate(&ctx).unwrap();
        let mut values = Controller::table().start_values();
        assert!(c.exit_initialization(0.0, &values, &log).is_ok());
        let max = values.real(ControllerVar::FeatherAmplitudeMax);
        values.set(ControllerVar::FeatherAmplitudeMin.vr(), (max + 0.01).into());
        let err = c.exit_initialization(0.0, &values, &log).unwrap_err();
        assert!(err.contains("limit.featherAmplitudeMin"), "{err}");
    }

    #[test]
    fn the_table_is_valid_fmi() {
        Controller::table()
            .validate()
            .unwrap_or_else(|p| panic!("{}", p.join("\n")));
    }

    /// The controller's measured inputs are plant outputs of the same name and unit, and its
    /// outputs are plant inputs of the same name and unit (interface.md, "Wiring a closed loop").
    #[test]
    fn it_wires_to_the_plant() {
        let (c, p) = (Controller::table(), crate::models::Plant::table());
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
