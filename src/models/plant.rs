//! The `Animalopter` plant FMU: the flapping-wing vehicle (paper Sections 2-6) behind the FMI
//! interface of `shared/design/interface.md`.
//!
//! The variable table below is the complete interface. The physics is not wired yet: the
//! kinematic outputs (`flapAngle`, `featherAngle`) are real (from [`crate::kinematics`]); the
//! state is held at its initial value and the loads are zero.
//! `// physics wired by the lead after the aero/EOM branches land`

use super::vehicle::{
    model_variables, vehicle_param_list, Vehicle, TRIM_FEATHER_AMPLITUDE, TRIM_TAIL_DEFLECTION,
    WING_SECTION,
};
use crate::fmi::{
    DefaultExperiment, EnumerationType, FmuModel, InstantiateContext, Logger, Phase, StepResult,
    Values, Variable, VariableTable,
};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// `aeroModel` items, values 1 and 2.
pub const AERO_MODEL: EnumerationType = EnumerationType {
    name: "AeroModel",
    description: "Aerodynamic model of the wings",
    items: &[
        (
            "strip",
            "Modified strip theory (DeLaurier-type, unsteady, with a post-stall branch)",
        ),
        (
            "panel",
            "Unsteady vortex-lattice / panel method with a force-free wake",
        ),
    ],
};

/// The aerodynamic model, as `aeroModel` encodes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AeroModel {
    Strip = 1,
    Panel = 2,
}

fn r(name: &'static str, description: &'static str) -> Variable {
    Variable::real(name, description)
}

/// Outputs with direct feedthrough from the wings' control, γ0: everything the instantaneous
/// wing loads or the feathering angle determine.
const FROM_FEATHER: &[PlantVar] = &[PlantVar::FeatherAmplitude];
/// Outputs of the total loads (wings and tail): γ0 and δ_H both act instantly.
const FROM_CONTROLS: &[PlantVar] = &[PlantVar::FeatherAmplitude, PlantVar::TailDeflection];
/// Outputs of the state: no direct feedthrough (they change only by integration).
const NONE: &[PlantVar] = &[];

vehicle_param_list!(model_variables! {
    /// The plant's variables; value reference = position.
    pub enum PlantVar {
        // Inputs: the controls. Start values are the (provisional) trim.
        FeatherAmplitude => r("featherAmplitude", "gamma0, feathering amplitude (control)").input(TRIM_FEATHER_AMPLITUDE).angle().range(0.0, 45.0 * DEG),
        TailDeflection => r("tailDeflection", "delta_H, horizontal tail (elevator) deflection, positive trailing edge down (control)").input(TRIM_TAIL_DEFLECTION).angle().range(-30.0 * DEG, 30.0 * DEG),

        // Configuration and initial state.
        AeroModel => Variable::enumeration("aeroModel", "AeroModel", "Aerodynamic model: strip (modified strip theory) or panel (unsteady vortex lattice)").parameter(1),
        WindTunnel => Variable::boolean("windTunnel", "true: the body is held fixed in a uniform stream (the paper's wind-tunnel experiment); false: free flight").parameter(false),
        V0 => r("V0", "Initial airspeed in free flight; stream speed in the wind tunnel").parameter(8.0).unit("m/s").range(0.1, 60.0),
        Alpha0 => r("alpha0", "Initial angle of attack; in the wind tunnel, the body's incidence to the stream").parameter(0.05).angle().range(-90.0 * DEG, 90.0 * DEG),
        Theta0 => r("theta0", "Initial pitch angle (free flight)").parameter(0.05).angle().range(-90.0 * DEG, 90.0 * DEG),
        Altitude0 => r("altitude0", "Initial altitude above the flat earth").parameter(10.0).unit("m").range(-1.0e4, 1.0e5),

        // Aerodynamic model options.
        AeroViscous => Variable::boolean("aero.viscous", "false: inviscid (no friction drag, no stall branch, full leading-edge suction), for comparison with potential-flow references").parameter(true),
        AeroSuctionEfficiency => r("aero.suctionEfficiency", "Fraction of the ideal leading-edge suction recovered (strip theory's eta_s); 1 when aero.viscous is false").parameter(1.0).dimensionless().range(0.0, 1.0),
        StripCount => Variable::integer("strip.count", "Strips per wing (strip theory)").parameter(20).range(1.0, 500.0),
        PanelChordwise => Variable::integer("panel.chordwise", "Chordwise panels per wing (panel method, uniform spacing)").parameter(4).range(1.0, 50.0),
        PanelSpanwise => Variable::integer("panel.spanwise", "Spanwise panels per wing (panel method, uniform spacing)").parameter(12).range(1.0, 200.0),
        PanelStepsPerCycle => Variable::integer("panel.stepsPerCycle", "Panel-method time steps per flapping cycle").parameter(80).range(8.0, 5000.0),
        PanelWakeCycles => Variable::integer("panel.wakeCycles", "Wake kept for this many flapping cycles behind the trailing edge; 0 keeps it all").parameter(0).range(0.0, 1000.0),
        PanelFreeWake => Variable::boolean("panel.freeWake", "true: force-free wake convected with the local velocity; false: wake convected with the free stream only (prescribed), cheaper").parameter(true),
        IntegratorMaxStepFraction => r("integrator.maxStepFraction", "Largest internal integration step as a fraction of the flapping period").parameter(0.01).dimensionless().range(1e-5, 0.5),

        // Outputs: flight state (no direct feedthrough).
        V => r("V", "Airspeed").output(NONE).unit("m/s"),
        Alpha => r("alpha", "Angle of attack atan2(w, u)").output(NONE).angle(),
        Beta => r("beta", "Sideslip angle asin(v / V)").output(NONE).angle(),
        U => r("u", "Body-axis velocity of O, x component (forward)").output(NONE).unit("m/s"),
        Vb => r("v", "Body-axis velocity of O, y component (right)").output(NONE).unit("m/s"),
        W => r("w", "Body-axis velocity of O, z component (down)").output(NONE).unit("m/s"),
        P => r("p", "Roll rate P (body x)").output(NONE).rate(),
        Q => r("q", "Pitch rate Q (body y)").output(NONE).rate(),
        R => r("r", "Yaw rate R (body z)").output(NONE).rate(),
        Phi => r("phi", "Roll angle (Euler 3-2-1)").output(NONE).angle(),
        Theta => r("theta", "Pitch angle (Euler 3-2-1)").output(NONE).angle(),
        Psi => r("psi", "Yaw angle (Euler 3-2-1)").output(NONE).angle(),
        X => r("x", "Position north over the flat earth").output(NONE).unit("m"),
        Y => r("y", "Position east over the flat earth").output(NONE).unit("m"),
        Altitude => r("altitude", "Altitude (-z of the north-east-down earth frame)").output(NONE).unit("m"),
        FlapAngle => r("flapAngle", "delta(t), flapping angle of the right wing, positive tip up").output(NONE).angle()
            .initially(&[PlantVar::FlapAmplitude, PlantVar::FlapFrequency]),
        FeatherAngle => r("featherAngle", "gamma(t), feathering angle of the right wing, positive leading edge up").output(FROM_FEATHER).angle()
            .initially(&[PlantVar::FeatherAmplitude, PlantVar::FeatherMean, PlantVar::FeatherPhase, PlantVar::FlapFrequency]),

        // Outputs: loads.
        CL => r("CL", "Instantaneous lift coefficient of both wings (S = 2 wing.span wing.chord, dynamic pressure rho V^2 / 2)").output(FROM_FEATHER).dimensionless(),
        CD => r("CD", "Instantaneous drag coefficient of both wings, positive drag (thrust is negative)").output(FROM_FEATHER).dimensionless(),
        Cm => r("Cm", "Instantaneous pitching-moment coefficient of both wings about O, reference length wing.chord").output(FROM_FEATHER).dimensionless(),
        CLMean => r("CL_mean", "CL averaged over the last complete flapping cycle").output(NONE).dimensionless(),
        CDMean => r("CD_mean", "CD averaged over the last complete flapping cycle").output(NONE).dimensionless(),
        Fx => r("Fx", "Total aerodynamic force, body x").output(FROM_CONTROLS).unit("N"),
        Fy => r("Fy", "Total aerodynamic force, body y").output(FROM_CONTROLS).unit("N"),
        Fz => r("Fz", "Total aerodynamic force, body z").output(FROM_CONTROLS).unit("N"),
        Mx => r("Mx", "Total aerodynamic moment about O, body x").output(FROM_CONTROLS).unit("N.m"),
        My => r("My", "Total aerodynamic moment about O, body y").output(FROM_CONTROLS).unit("N.m"),
        Mz => r("Mz", "Total aerodynamic moment about O, body z").output(FROM_CONTROLS).unit("N.m"),
        Power => r("power", "Mechanical power the wings' actuators deliver (aerodynamic + inertial)").output(FROM_FEATHER).unit("W"),
        // ...followed by the shared vehicle parameters (wing.*, flap.*, feather.*, air.density,
        // gravity, body.*, tail.*), appended by `model_variables!`.
    }
});

/// Rigid-body state of the vehicle: velocity and rates of O in body axes, Euler angles and
/// position over the flat earth (model.md, "Frames and signs"). SI units, rad.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodyState {
    /// (u, v, w), m/s.
    pub velocity: [f64; 3],
    /// (p, q, r), rad/s.
    pub rates: [f64; 3],
    /// (φ, θ, ψ), rad.
    pub euler: [f64; 3],
    /// (north, east, altitude), m.
    pub position: [f64; 3],
}

impl BodyState {
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        [self.velocity, self.rates, self.euler, self.position]
            .iter()
            .flatten()
            .all(|x| x.is_finite())
    }

    /// The initial state from the parameters: speed V0 at incidence alpha0, pitch theta0
    /// (alpha0 in the wind tunnel, where the stream is horizontal), wings level, at altitude0.
    pub fn initial(values: &Values) -> Self {
        use PlantVar::*;
        let (v0, a0) = (values.real(V0), values.real(Alpha0));
        let theta = if values.boolean(WindTunnel) {
            a0
        } else {
            values.real(Theta0)
        };
        BodyState {
            velocity: [v0 * a0.cos(), 0.0, v0 * a0.sin()],
            rates: [0.0; 3],
            euler: [0.0, theta, 0.0],
            position: [0.0, 0.0, values.real(Altitude0)],
        }
    }
}

/// The plant model: parameters read at initialization, plus the state that evolves.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    pub vehicle: Vehicle,
    pub body: BodyState,
    /// Flapping cycles completed (events in `logEvents`).
    pub cycles: u64,
    /// Resources directory given at instantiation (the section polars will be loaded from it).
    pub resources: Option<std::path::PathBuf>,
}

impl Plant {
    /// The variable table.
    pub fn table() -> &'static VariableTable {
        static TABLE: OnceLock<VariableTable> = OnceLock::new();
        TABLE.get_or_init(|| VariableTable::new::<PlantVar>(vec![AERO_MODEL, WING_SECTION]))
    }
}

impl FmuModel for Plant {
    const MODEL_IDENTIFIER: &'static str = "Animalopter";
    const MODEL_NAME: &'static str = "Animalopter";
    const DESCRIPTION: &'static str =
        "Flapping-wing micro air vehicle (animalopter): rigid flapping and feathering wings, strip theory or panel method, 6-DOF flight";
    const DOCUMENTATION: &'static str = "<p>The plant of the animalopter study: a micro air vehicle with two rigid wings \
that flap about hinge lines along the body x-axis (&delta;(t) = &delta;<sub>0</sub> sin &omega;t) and feather about their span axes \
(&gamma;(t) = &gamma;<sub>m</sub> + &gamma;<sub>0</sub> sin(&omega;t + &lambda;)). The wing loads come from a modified strip theory \
or an unsteady panel method (parameter <code>aeroModel</code>); the vehicle moves in six degrees of freedom (Newton-Euler about the \
hinge midpoint O, with the moving wings' static moments and inertia), or is held fixed in a uniform stream (<code>windTunnel</code>, \
the paper's wind-tunnel experiment).</p>\n<p>It implements M. Lasek, J. Pietrucha, K. Sibilski, M. Z&#322;ocka, <em>A study of flight \
dynamics and automatic control of an animalopter</em>. Body axes: x forward, y right, z down; SI units, angles in rad (shown in deg). \
The inputs <code>featherAmplitude</code> and <code>tailDeflection</code> are the controls; connect them to the outputs of the \
<code>NidController</code> FMU, and its inputs to <code>V</code>, <code>alpha</code>, <code>theta</code>, <code>q</code>, \
<code>altitude</code>.</p>";

    fn variables() -> &'static VariableTable {
        Self::table()
    }

    fn default_experiment() -> DefaultExperiment {
        // 1 ms resolves the 5 Hz flapping cycle with 200 points.
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 2.0,
            step_size: 1e-3,
            tolerance: None,
        }
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let table = Self::table();
        let values = table.start_values();
        Ok(Plant {
            vehicle: Vehicle::from_values(table, &values),
            body: BodyState::initial(&values),
            cycles: 0,
            resources: ctx.resources.clone(),
        })
    }

    fn exit_initialization(
        &mut self,
        _t: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), String> {
        self.vehicle = Vehicle::from_values(Self::table(), values);
        self.body = BodyState::initial(values);
        self.cycles = 0;
        if values.integer(PlantVar::AeroModel) == AeroModel::Panel as i32 {
            log.event("aeroModel = panel");
        }
        // physics wired by the lead after the aero/EOM branches land
        Ok(())
    }

    fn calculate_outputs(&mut self, phase: Phase, t: f64, values: &mut Values) {
        use PlantVar::*;
        if phase == Phase::Initialization {
            // Outputs with initial="calculated" are read before ExitInitializationMode: derive
            // them from the parameters as they are now.
            self.vehicle = Vehicle::from_values(Self::table(), values);
            self.body = BodyState::initial(values);
        }
        let b = self.body;
        let [u, v, w] = b.velocity;
        let speed = (u * u + v * v + w * w).sqrt();
        values.set_real(V, speed);
        values.set_real(Alpha, w.atan2(u));
        values.set_real(Beta, if speed > 0.0 { (v / speed).asin() } else { 0.0 });
        for (var, x) in [(U, u), (Vb, v), (W, w)]
            .into_iter()
            .chain([P, Q, R].into_iter().zip(b.rates))
            .chain([Phi, Theta, Psi].into_iter().zip(b.euler))
            .chain([X, Y, Altitude].into_iter().zip(b.position))
        {
            values.set_real(var, x);
        }
        let angles = self
            .vehicle
            .kinematics(values.real(FeatherAmplitude))
            .angles(t);
        values.set_real(FlapAngle, angles.flap);
        values.set_real(FeatherAngle, angles.feather);
        // physics wired by the lead after the aero/EOM branches land: the loads, coefficients
        // and power stay at zero until then.
        for var in [CL, CD, Cm, CLMean, CDMean, Fx, Fy, Fz, Mx, My, Mz, Power] {
            values.set_real(var, 0.0);
        }
    }

    fn do_step(&mut self, t: f64, h: f64, _values: &Values, log: &Logger) -> StepResult {
        // physics wired by the lead after the aero/EOM branches land: for now the body state
        // is held; only the flapping cycle count advances.
        let f = self.vehicle.flap_frequency;
        let cycles = ((t + h) * f).floor().max(0.0) as u64;
        if cycles > self.cycles {
            self.cycles = cycles;
            log.event(&format!(
                "flapping cycle {cycles} completed at t = {}",
                t + h
            ));
        }
        // A state the integrator could not keep finite is not a result: refuse the step
        // (the layer restores the state of the step's start) so the master can retry shorter.
        if !self.body.is_finite() {
            return StepResult::Discard(format!(
                "the body state became non-finite: {:?}",
                self.body
            ));
        }
        StepResult::Ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::{Causality, VarId};

    #[test]
    fn the_table_is_valid_fmi() {
        Plant::table()
            .validate()
            .unwrap_or_else(|p| panic!("{}", p.join("\n")));
    }

    /// Every name of interface.md is in the table with the causality it promises.
    #[test]
    fn the_interface_contract_is_declared() {
        let t = Plant::table();
        let has = |names: &str, c: Causality| {
            for n in names.split_whitespace() {
                let v = t.by_name(n).unwrap_or_else(|| panic!("{n} missing"));
                assert_eq!(v.causality, c, "{n}");
            }
        };
        has("featherAmplitude tailDeflection", Causality::Input);
        has("V alpha beta u v w p q r phi theta psi x y altitude flapAngle featherAngle CL CD Cm CL_mean CD_mean \
             Fx Fy Fz Mx My Mz power", Causality::Output);
        has("aeroModel windTunnel V0 alpha0 theta0 altitude0 wing.span wing.chord wing.thickness wing.mass \
             flap.frequency flap.amplitude feather.mean feather.phase air.density feather.axis wing.rootOffset \
             wing.section aero.viscous strip.count panel.chordwise panel.spanwise panel.stepsPerCycle \
             panel.wakeCycles panel.freeWake", Causality::Parameter);
        let outputs = t
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(outputs, 29);
        for v in &t.variables {
            if v.unit == Some("rad") {
                assert_eq!(v.display_unit, Some("deg"), "{}", v.name);
            }
        }
    }

    /// A plant as `fmi2Instantiate` makes it, and a memory logger.
    fn fresh() -> (Plant, Logger) {
        let log = Logger::memory("t", false);
        let ctx = InstantiateContext {
            instance_name: "t",
            resources: None,
            logger: &log,
        };
        (Plant::instantiate(&ctx).unwrap(), log)
    }

    #[test]
    fn a_non_finite_state_discards_the_step() {
        let (mut plant, log) = fresh();
        let values = Plant::table().start_values();
        assert_eq!(plant.do_step(0.0, 1e-3, &values, &log), StepResult::Ok);
        plant.body.rates[1] = f64::NAN;
        assert!(matches!(
            plant.do_step(1e-3, 1e-3, &values, &log),
            StepResult::Discard(_)
        ));
    }

    /// The feathering angle output follows the kinematics with the current input: at
    /// t = 1/(4f) the flapping phase is 90 deg, so γ = γm + γ0 sin(90° + λ).
    #[test]
    fn feather_angle_output_uses_the_input() {
        let (mut plant, log) = fresh();
        let mut values = Plant::table().start_values();
        values.set(PlantVar::FeatherAmplitude.vr(), 0.3.into());
        plant.exit_initialization(0.0, &values, &log).unwrap();
        let t = 0.25 / values.real(PlantVar::FlapFrequency);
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
}
