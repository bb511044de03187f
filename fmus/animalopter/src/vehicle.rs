//! The vehicle's parameters, declared once and shared by the plant and by the controller's
//! internal model: the controller's model parameters carry the plant's names and defaults
//! (`docs/interface.md`).
//!
//! Each parameter names one field of [`VehicleParams`] ([`VehicleParam::slot`]); its start
//! value is that field of `VehicleParams::default()`, so the physics' default vehicle
//! (`docs/vehicle.md`) is the only place the numbers live. The wing geometry is the paper's
//! (Section 6); the flapping defaults are the free-flight ones (10 Hz, ±30°): with the paper's
//! 5 Hz, ±20° no plausible vehicle of this wing flies level (`docs/vehicle.md`). Set
//! `flap.frequency = 5` and `flap.amplitude = 20 deg` for the paper's wind-tunnel case.

use animalopter_fmi::{FmiEnum, Resource, Value, Values, Variable, VariableTable};
use animalopter_physics::aero::polar::CLARK_Y_POLAR;
use animalopter_physics::dynamics::VehicleParams;
use animalopter_physics::kinematics::WingKinematics;
use animalopter_physics::trim::DEFAULT_TRIM;
use serde::{Deserialize, Serialize};

/// Trim value of the feathering amplitude γ0 (rad) of the default vehicle: start of the plant
/// input and the controller's output before its first step ([`DEFAULT_TRIM`]).
pub const TRIM_FEATHER_AMPLITUDE: f64 = DEFAULT_TRIM.feather_amplitude;
/// Trim value of the elevator deflection δ_H (rad) of the default vehicle.
pub const TRIM_TAIL_DEFLECTION: f64 = DEFAULT_TRIM.tail_deflection;

animalopter_fmi::fmi_enum! {
    /// The wing section, as the Enumeration `wing.section` encodes it.
    pub enum WingSection: "WingSection", "Wing section: mean surface and section polar" {
        ClarkY = ("clarkY", "Clark Y, cambered, 12 % thick by default (the paper's section)"),
        FlatPlate = ("flatPlate", "Flat plate: no camber, thin-airfoil polar"),
    }
}

/// Calls `$callback! { $($prefix)* [WingSpan, WingChord, ...] }` with the list of shared
/// parameters: the one place that lists them, for [`VehicleParam`] and for the models' tables.
#[macro_export]
macro_rules! vehicle_param_list {
    ($callback:ident ! { $($prefix:tt)* }) => {
        $callback! { $($prefix)* [
            WingSpan, WingChord, WingThickness, WingMass, WingRootOffset, WingSection, FlapFrequency,
            FlapAmplitude, FeatherMean, FeatherPhase, FeatherAxis, AirDensity, Gravity, BodyMass, BodyIxx,
            BodyIyy, BodyIzz, BodyIxz, BodyXcg, BodyZcg, BodyDragArea, TailArea, TailAspectRatio, TailX,
            TailZ, TailLiftSlope, TailIncidence, TailElevatorEffectiveness, TailDownwash, TailClMax,
            TailCd0, TailOswald, TailEfficiency, FinArea, FinX, FinZ, FinLiftSlope, FinClMax, FinCd0,
            FinEfficiency, FinRudderEffectiveness,
        ] }
    };
}

/// A model's variable enum ([`fmi_variables!`](crate::fmi_variables)) with its own variables
/// followed by every shared vehicle parameter, each declared by [`VehicleParam::declare`].
/// Use as `vehicle_param_list!(model_variables! { pub enum X { ...own variables, } });`.
#[macro_export]
macro_rules! model_variables {
    ($(#[$m:meta])* $vis:vis enum $name:ident { $($own:tt)* } [$($p:ident),* $(,)?]) => {
        $crate::animalopter_fmi::fmi_variables! {
            $(#[$m])* $vis enum $name {
                $($own)*
                $($p => $crate::vehicle::VehicleParam::$p.declare()),*
            }
        }
    };
}

macro_rules! vehicle_param_enum {
    ([$($p:ident),* $(,)?]) => {
        /// The parameters shared by both models; each model's variable enum has a variant of
        /// the same name (see `model_variables!` in this module).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum VehicleParam { $($p),* }

        impl VehicleParam {
            /// Every parameter, in declaration order.
            pub const ALL: &'static [VehicleParam] = &[$(VehicleParam::$p),*];
        }
    };
}

vehicle_param_list!(vehicle_param_enum! {});

/// The `resources/` of an FMU of this vehicle: its `README.txt` and the Clark Y polar
/// ([`CLARK_Y_POLAR`]) that `wing.section = clarkY` reads at instantiation.
pub const fn resources(readme: &'static [u8]) -> [Resource; 2] {
    [
        Resource {
            path: "README.txt",
            bytes: readme,
        },
        Resource {
            path: "clarky_polar.csv",
            bytes: CLARK_Y_POLAR.as_bytes(),
        },
    ]
}

/// One degree (rad): the variable tables state ranges in degrees.
pub const DEG: f64 = std::f64::consts::PI / 180.0;

/// Relative thickness of the shipped Clark Y polar; the section data are for this thickness
/// only, so `wing.thickness` accepts no other value.
pub const POLAR_THICKNESS: f64 = 0.12;

impl VehicleParam {
    /// The field of [`VehicleParams`] this parameter sets (`None` for the two that are not
    /// vehicle numbers: `wing.section` and `wing.thickness`).
    pub fn slot(self, v: &mut VehicleParams) -> Option<&mut f64> {
        use VehicleParam::*;
        Some(match self {
            WingSpan => &mut v.wing.span,
            WingChord => &mut v.wing.chord,
            WingThickness | WingSection => return None,
            WingMass => &mut v.wing_mass,
            WingRootOffset => &mut v.wing.root_offset,
            FlapFrequency => &mut v.wing.frequency,
            FlapAmplitude => &mut v.wing.flap_amplitude,
            FeatherMean => &mut v.wing.feather_mean,
            FeatherPhase => &mut v.wing.feather_phase,
            FeatherAxis => &mut v.wing.feather_axis,
            AirDensity => &mut v.air_density,
            Gravity => &mut v.gravity,
            BodyMass => &mut v.body.mass,
            BodyIxx => &mut v.body.inertia[0][0],
            BodyIyy => &mut v.body.inertia[1][1],
            BodyIzz => &mut v.body.inertia[2][2],
            // Symmetric tensor: [2][0] follows in `VehicleParam::apply`.
            BodyIxz => &mut v.body.inertia[0][2],
            BodyXcg => &mut v.body.cg[0],
            BodyZcg => &mut v.body.cg[2],
            BodyDragArea => &mut v.body_drag_area,
            TailArea => &mut v.htail.area,
            TailAspectRatio => &mut v.htail.aspect_ratio,
            TailX => &mut v.htail.position[0],
            TailZ => &mut v.htail.position[2],
            TailLiftSlope => &mut v.htail.lift_slope,
            TailIncidence => &mut v.htail.incidence,
            TailElevatorEffectiveness => &mut v.htail.elevator_effectiveness,
            TailDownwash => &mut v.htail.downwash_per_cl,
            TailClMax => &mut v.htail.cl_max,
            TailCd0 => &mut v.htail.cd0,
            TailOswald => &mut v.htail.oswald,
            TailEfficiency => &mut v.htail.efficiency,
            FinArea => &mut v.vtail.area,
            FinX => &mut v.vtail.position[0],
            FinZ => &mut v.vtail.position[2],
            FinLiftSlope => &mut v.vtail.lift_slope,
            FinClMax => &mut v.vtail.cl_max,
            FinCd0 => &mut v.vtail.cd0,
            FinEfficiency => &mut v.vtail.efficiency,
            FinRudderEffectiveness => &mut v.vtail.rudder_effectiveness,
        })
    }

    /// The start value: the field of the default vehicle.
    fn default_value(self) -> f64 {
        let mut v = VehicleParams::default();
        self.slot(&mut v).map_or(POLAR_THICKNESS, |x| *x)
    }

    /// The variable declaration (name, default, unit, limits, description).
    pub fn declare(self) -> Variable {
        use VehicleParam::*;
        let r =
            |name, description| Variable::real(name, description).parameter(self.default_value());
        match self {
            WingSpan => r("wing.span", "Length of one wing, root to tip").unit("m").range(0.01, 2.0),
            WingChord => r("wing.chord", "Wing chord (also the reference length of Cm)").unit("m").range(0.005, 1.0),
            WingThickness => r("wing.thickness", "Relative thickness of the wing section; the shipped Clark Y polar is for 12 % only").dimensionless().range(POLAR_THICKNESS, POLAR_THICKNESS),
            WingMass => r("wing.mass", "Mass of one wing (a uniform thin plate over the planform)").unit("kg").range(0.0, 1.0),
            WingRootOffset => r("wing.rootOffset", "Distance from the plane of symmetry to each wing root; the flapping hinge is the body-x line through the root leading edge").unit("m").range(0.0, 0.5),
            WingSection => Variable::enumeration::<crate::vehicle::WingSection>("wing.section", "Wing section: sets the mean surface and the section polar").parameter(self::WingSection::ClarkY),
            FlapFrequency => r("flap.frequency", "Flapping frequency f = omega/(2 pi); the paper's wind-tunnel value is 5 Hz, the free-flight default 10 Hz").unit("Hz").range(0.1, 100.0),
            FlapAmplitude => r("flap.amplitude", "Flapping amplitude delta0: the wing flaps through +-delta0 (paper: 20 deg; free-flight default 30 deg)").angle().range(0.0, 80.0 * DEG),
            FeatherMean => r("feather.mean", "Mean feathering angle gamma_m, positive leading edge up").angle().range(-45.0 * DEG, 45.0 * DEG),
            FeatherPhase => r("feather.phase", "Phase lambda of feathering ahead of flapping").angle().range(-360.0 * DEG, 360.0 * DEG),
            FeatherAxis => r("feather.axis", "Chordwise position of the feathering (pitch) axis, fraction of chord behind the leading edge").dimensionless().range(0.0, 1.0),
            AirDensity => r("air.density", "Air density rho; positive (the strip theory's Reynolds number and the coefficients' dynamic pressure need air)").unit("kg/m3").range(1e-3, 10.0),
            Gravity => r("gravity", "Gravitational acceleration g (0 switches gravity off)").unit("m/s2").range(0.0, 100.0),
            BodyMass => r("body.mass", "Mass of the body without the wings").unit("kg").range(1e-4, 10.0),
            BodyIxx => r("body.Ixx", "Body moment of inertia about body x through the body CG, wings excluded").unit("kg.m2").range(0.0, 10.0),
            BodyIyy => r("body.Iyy", "Body moment of inertia about body y through the body CG, wings excluded").unit("kg.m2").range(0.0, 10.0),
            BodyIzz => r("body.Izz", "Body moment of inertia about body z through the body CG, wings excluded").unit("kg.m2").range(0.0, 10.0),
            BodyIxz => r("body.Ixz", "Body product of inertia Ixz through the body CG, wings excluded").unit("kg.m2").range(-10.0, 10.0),
            BodyXcg => r("body.xcg", "Body CG position along body x from O (positive forward)").unit("m").range(-1.0, 1.0),
            BodyZcg => r("body.zcg", "Body CG position along body z from O (positive down)").unit("m").range(-1.0, 1.0),
            BodyDragArea => r("body.dragArea", "Body (fuselage) drag area CD*S, acting at the body CG").unit("m2").range(0.0, 1.0),
            TailArea => r("tail.area", "Horizontal tail area").unit("m2").range(0.0, 1.0),
            TailAspectRatio => r("tail.aspectRatio", "Horizontal tail aspect ratio (induced drag)").dimensionless().range(0.1, 50.0),
            TailX => r("tail.x", "Horizontal tail aerodynamic centre along body x from O (negative: behind O; the tail arm is -tail.x)").unit("m").range(-2.0, 2.0),
            TailZ => r("tail.z", "Horizontal tail aerodynamic centre along body z from O (negative: above O)").unit("m").range(-1.0, 1.0),
            TailLiftSlope => r("tail.liftSlope", "Lift-curve slope of the horizontal tail (finite span)").unit("1/rad").range(0.0, 6.3),
            TailIncidence => r("tail.incidence", "Tail setting angle relative to body x, positive leading edge up").angle().range(-20.0 * DEG, 20.0 * DEG),
            TailElevatorEffectiveness => r("tail.elevatorEffectiveness", "Elevator effectiveness d(alpha_t)/d(delta_H); 1 for an all-moving tail").dimensionless().range(0.0, 1.0),
            TailDownwash => r("tail.downwashPerCL", "Downwash angle at the tail per unit cycle-mean wing CL").angle().range(0.0, 1.0),
            TailClMax => r("tail.CLmax", "Largest tail lift coefficient (smooth saturation)").dimensionless().range(0.01, 3.0),
            TailCd0 => r("tail.CD0", "Horizontal tail profile drag coefficient").dimensionless().range(0.0, 1.0),
            TailOswald => r("tail.oswald", "Horizontal tail Oswald factor (induced drag)").dimensionless().range(0.1, 1.0),
            TailEfficiency => r("tail.efficiency", "Dynamic-pressure ratio at the horizontal tail").dimensionless().range(0.0, 2.0),
            FinArea => r("fin.area", "Vertical tail (fin) area").unit("m2").range(0.0, 1.0),
            FinX => r("fin.x", "Fin aerodynamic centre along body x from O (negative: behind O)").unit("m").range(-2.0, 2.0),
            FinZ => r("fin.z", "Fin aerodynamic centre along body z from O (negative: above O)").unit("m").range(-1.0, 1.0),
            FinLiftSlope => r("fin.liftSlope", "Side-force slope of the fin with respect to its sideslip").unit("1/rad").range(0.0, 6.3),
            FinClMax => r("fin.CYmax", "Largest fin side-force coefficient (smooth saturation)").dimensionless().range(0.01, 3.0),
            FinCd0 => r("fin.CD0", "Fin profile drag coefficient").dimensionless().range(0.0, 1.0),
            FinEfficiency => r("fin.efficiency", "Dynamic-pressure ratio at the fin").dimensionless().range(0.0, 2.0),
            FinRudderEffectiveness => r("fin.rudderEffectiveness", "Rudder effectiveness d(beta_fin)/d(rudderDeflection); 1 for an all-moving fin").dimensionless().range(0.0, 1.0),
        }
    }
}

/// The vehicle as a model's parameters describe it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Geometry, kinematics, masses, tails, air (SI, rad).
    pub params: VehicleParams,
    /// The wing section (`wing.section`).
    pub section: WingSection,
}

impl Vehicle {
    /// Reads every [`VehicleParam`] from `values` of a model with variable table `table` (by
    /// name, so both models share one reader although their value references differ).
    pub fn from_values(table: &VariableTable, values: &Values) -> Self {
        let get = |p: VehicleParam| {
            let name = p.declare().name;
            let var = table
                .by_name(name)
                .unwrap_or_else(|| panic!("vehicle parameter {name} not in the table"));
            values.get(var.vr).cloned().expect("table and store agree")
        };
        let mut params = VehicleParams::default();
        for &p in VehicleParam::ALL {
            if let (Some(slot), Value::Real(x)) = (p.slot(&mut params), get(p)) {
                *slot = x;
            }
        }
        params.body.inertia[2][0] = params.body.inertia[0][2];
        let section = match get(VehicleParam::WingSection) {
            Value::Integer(i) => self::WingSection::from_fmi(i),
            _ => None,
        }
        .unwrap_or(self::WingSection::ClarkY);
        Vehicle { params, section }
    }

    /// The wing kinematics with feathering amplitude `feather_amplitude` (rad, the control).
    pub fn kinematics(&self, feather_amplitude: f64) -> WingKinematics<f64> {
        self.params.kinematics(feather_amplitude)
    }

    /// Flapping frequency (Hz).
    pub fn flap_frequency(&self) -> f64 {
        self.params.wing.frequency
    }

    /// Reference area of the coefficients: both wings at rest, S = 2 · span · chord (m²).
    pub fn reference_area(&self) -> f64 {
        2.0 * self.params.wing.span * self.params.wing.chord
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wing geometry is the paper's (via `WingKinematics::paper`, written independently);
    /// the flapping is the free-flight default vehicle's.
    #[test]
    fn wing_geometry_is_the_papers() {
        let table = crate::Plant::table();
        let v = Vehicle::from_values(table, &table.start_values());
        let k = v.kinematics(0.0);
        let p = WingKinematics::paper();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
        assert!(close(k.feather_mean, p.feather_mean) && close(k.feather_phase, p.feather_phase));
        assert!(close(k.span, p.span) && close(k.chord, p.chord));
        assert!(close(k.feather_axis, p.feather_axis) && close(k.root_offset, p.root_offset));
        assert_eq!(v.section, WingSection::ClarkY);
    }
}
