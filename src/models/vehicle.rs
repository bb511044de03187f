//! The vehicle's parameters, declared once and shared by the plant and by the controller's
//! internal model (`shared/design/interface.md`: the controller's model parameters are "named as
//! in the plant, with the plant's defaults").
//!
//! The wing and kinematics defaults are the paper's (Section 6). The body and tail defaults are
//! a provisional light MAV of about 20 g around that wing (model.md, "The default vehicle"),
//! to be replaced by the trim study when the physics is wired.

use crate::fmi::{EnumerationType, Values, Variable, VariableTable};
use crate::kinematics::WingKinematics;
use serde::{Deserialize, Serialize};

/// Provisional trim value of the feathering amplitude γ0 (rad): start of the plant input and
/// the controller's placeholder output until the trim study lands.
pub const TRIM_FEATHER_AMPLITUDE: f64 = 0.174_532_925_199_432_95; // 10 deg
/// Provisional trim value of the elevator deflection δ_H (rad).
pub const TRIM_TAIL_DEFLECTION: f64 = 0.0;

/// `wing.section` items, values 1 and 2.
pub const WING_SECTION: EnumerationType = EnumerationType {
    name: "WingSection",
    description: "Wing section: mean surface and section polar",
    items: &[
        (
            "clarkY",
            "Clark Y, cambered, 12 % thick by default (the paper's section)",
        ),
        ("flatPlate", "Flat plate: no camber, thin-airfoil polar"),
    ],
};

/// The wing section, as the Enumeration `wing.section` encodes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum WingSection {
    ClarkY = 1,
    FlatPlate = 2,
}

/// Calls `$callback! { $($prefix)* [WingSpan, WingChord, ...] }` with the list of shared
/// parameters: the one place that lists them, for [`VehicleParam`] and for the models' tables.
macro_rules! vehicle_param_list {
    ($callback:ident ! { $($prefix:tt)* }) => {
        $callback! { $($prefix)* [
            WingSpan, WingChord, WingThickness, WingMass, WingRootOffset, WingSection, FlapFrequency,
            FlapAmplitude, FeatherMean, FeatherPhase, FeatherAxis, AirDensity, Gravity, BodyMass, BodyIxx,
            BodyIyy, BodyIzz, BodyIxz, BodyXcg, BodyZcg, BodyDragArea, TailArea, TailArm, TailLiftSlope,
            TailIncidence, TailDownwash,
        ] }
    };
}

/// A model's variable enum ([`fmi_variables!`](crate::fmi_variables)) with its own variables
/// followed by every shared vehicle parameter, each declared by [`VehicleParam::declare`].
/// Use as `vehicle_param_list!(model_variables! { pub enum X { ...own variables, } });`.
macro_rules! model_variables {
    ($(#[$m:meta])* $vis:vis enum $name:ident { $($own:tt)* } [$($p:ident),* $(,)?]) => {
        $crate::fmi_variables! {
            $(#[$m])* $vis enum $name {
                $($own)*
                $($p => $crate::models::vehicle::VehicleParam::$p.declare()),*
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
pub(crate) use {model_variables, vehicle_param_list};

const DEG: f64 = std::f64::consts::PI / 180.0;

impl VehicleParam {
    /// The variable declaration (name, default, unit, limits, description).
    pub fn declare(self) -> Variable {
        use VehicleParam::*;
        let r = Variable::real;
        match self {
            WingSpan => r("wing.span", "Length of one wing, root to tip").parameter(0.2).unit("m").range(0.01, 2.0),
            WingChord => r("wing.chord", "Wing chord (also the reference length of Cm)").parameter(0.08).unit("m").range(0.005, 1.0),
            WingThickness => r("wing.thickness", "Relative thickness of the wing section").parameter(0.12).dimensionless().range(0.0, 0.3),
            WingMass => r("wing.mass", "Mass of one wing").parameter(0.00025).unit("kg").range(0.0, 1.0),
            WingRootOffset => r("wing.rootOffset", "Distance from the plane of symmetry to each wing root; the flapping hinge is the body-x line through the root leading edge").parameter(0.001).unit("m").range(0.0, 0.5),
            WingSection => Variable::enumeration("wing.section", "WingSection", "Wing section: sets the mean surface and the section polar").parameter(1),
            FlapFrequency => r("flap.frequency", "Flapping frequency f = omega/(2 pi)").parameter(5.0).unit("Hz").range(0.1, 100.0),
            FlapAmplitude => r("flap.amplitude", "Flapping amplitude delta0: the wing flaps through +-delta0").parameter(20.0 * DEG).angle().range(0.0, 80.0 * DEG),
            FeatherMean => r("feather.mean", "Mean feathering angle gamma_m, positive leading edge up").parameter(10.0 * DEG).angle().range(-45.0 * DEG, 45.0 * DEG),
            FeatherPhase => r("feather.phase", "Phase lambda of feathering ahead of flapping").parameter(90.0 * DEG).angle().range(-360.0 * DEG, 360.0 * DEG),
            FeatherAxis => r("feather.axis", "Chordwise position of the feathering (pitch) axis, fraction of chord behind the leading edge").parameter(0.25).dimensionless().range(0.0, 1.0),
            AirDensity => r("air.density", "Air density rho (0 for vacuum)").parameter(1.225).unit("kg/m3").range(0.0, 10.0),
            Gravity => r("gravity", "Gravitational acceleration g (0 switches gravity off)").parameter(9.80665).unit("m/s2").range(0.0, 100.0),
            BodyMass => r("body.mass", "Mass of the body without the wings (provisional sizing)").parameter(0.02).unit("kg").range(1e-4, 10.0),
            BodyIxx => r("body.Ixx", "Body moment of inertia about body x through the body CG, wings excluded").parameter(1.0e-5).unit("kg.m2").range(0.0, 10.0),
            BodyIyy => r("body.Iyy", "Body moment of inertia about body y through the body CG, wings excluded").parameter(1.5e-4).unit("kg.m2").range(0.0, 10.0),
            BodyIzz => r("body.Izz", "Body moment of inertia about body z through the body CG, wings excluded").parameter(1.5e-4).unit("kg.m2").range(0.0, 10.0),
            BodyIxz => r("body.Ixz", "Body product of inertia Ixz through the body CG, wings excluded").parameter(0.0).unit("kg.m2").range(-10.0, 10.0),
            BodyXcg => r("body.xcg", "Body CG position along body x from O (positive forward)").parameter(-0.015).unit("m").range(-1.0, 1.0),
            BodyZcg => r("body.zcg", "Body CG position along body z from O (positive down)").parameter(0.01).unit("m").range(-1.0, 1.0),
            BodyDragArea => r("body.dragArea", "Body (fuselage) drag area CD*S").parameter(3.0e-4).unit("m2").range(0.0, 1.0),
            TailArea => r("tail.area", "Horizontal tail area").parameter(0.006).unit("m2").range(0.0, 1.0),
            TailArm => r("tail.arm", "Distance from O aft to the tail's aerodynamic centre").parameter(0.18).unit("m").range(0.0, 2.0),
            TailLiftSlope => r("tail.liftSlope", "Lift-curve slope of the horizontal tail").parameter(3.5).unit("1/rad").range(0.0, 6.3),
            TailIncidence => r("tail.incidence", "Tail setting angle relative to body x, positive leading edge up").parameter(0.0).angle().range(-20.0 * DEG, 20.0 * DEG),
            TailDownwash => r("tail.downwashGradient", "Downwash gradient d(epsilon)/d(alpha) of the wings at the tail").parameter(0.3).dimensionless().range(0.0, 1.0),
        }
    }
}

/// The vehicle parameters as numbers, read from a model's values by name (so both models share
/// one reader even though their value references differ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    pub wing_span: f64,
    pub wing_chord: f64,
    pub wing_thickness: f64,
    pub wing_mass: f64,
    pub wing_root_offset: f64,
    pub wing_section: WingSection,
    pub flap_frequency: f64,
    pub flap_amplitude: f64,
    pub feather_mean: f64,
    pub feather_phase: f64,
    pub feather_axis: f64,
    pub air_density: f64,
    pub gravity: f64,
    pub body_mass: f64,
    /// (Ixx, Iyy, Izz, Ixz) of the body about its own CG (kg·m²).
    pub body_inertia: [f64; 4],
    /// Body CG (x, z) from O in body axes (m).
    pub body_cg: [f64; 2],
    pub body_drag_area: f64,
    pub tail_area: f64,
    pub tail_arm: f64,
    pub tail_lift_slope: f64,
    pub tail_incidence: f64,
    pub tail_downwash_gradient: f64,
}

impl Vehicle {
    /// Reads every [`VehicleParam`] from `values` of a model with variable table `table`.
    pub fn from_values(table: &VariableTable, values: &Values) -> Self {
        let get = |p: VehicleParam| {
            let name = p.declare().name;
            let var = table
                .by_name(name)
                .unwrap_or_else(|| panic!("vehicle parameter {name} not in the table"));
            values.get(var.vr).cloned().expect("table and store agree")
        };
        let real = |p| match get(p) {
            crate::fmi::Value::Real(x) => x,
            other => panic!("{p:?} is not a Real: {other:?}"),
        };
        use VehicleParam::*;
        Vehicle {
            wing_span: real(WingSpan),
            wing_chord: real(WingChord),
            wing_thickness: real(WingThickness),
            wing_mass: real(WingMass),
            wing_root_offset: real(WingRootOffset),
            wing_section: match get(WingSection) {
                crate::fmi::Value::Integer(2) => self::WingSection::FlatPlate,
                _ => self::WingSection::ClarkY,
            },
            flap_frequency: real(FlapFrequency),
            flap_amplitude: real(FlapAmplitude),
            feather_mean: real(FeatherMean),
            feather_phase: real(FeatherPhase),
            feather_axis: real(FeatherAxis),
            air_density: real(AirDensity),
            gravity: real(Gravity),
            body_mass: real(BodyMass),
            body_inertia: [real(BodyIxx), real(BodyIyy), real(BodyIzz), real(BodyIxz)],
            body_cg: [real(BodyXcg), real(BodyZcg)],
            body_drag_area: real(BodyDragArea),
            tail_area: real(TailArea),
            tail_arm: real(TailArm),
            tail_lift_slope: real(TailLiftSlope),
            tail_incidence: real(TailIncidence),
            tail_downwash_gradient: real(TailDownwash),
        }
    }

    /// The wing kinematics with feathering amplitude `feather_amplitude` (rad, the control).
    pub fn kinematics(&self, feather_amplitude: f64) -> WingKinematics<f64> {
        WingKinematics {
            flap_amplitude: self.flap_amplitude,
            frequency: self.flap_frequency,
            feather_mean: self.feather_mean,
            feather_amplitude,
            feather_phase: self.feather_phase,
            feather_axis: self.feather_axis,
            root_offset: self.wing_root_offset,
            span: self.wing_span,
            chord: self.wing_chord,
        }
    }

    /// Reference area of the coefficients: both wings at rest, S = 2 · span · chord (m²).
    pub fn reference_area(&self) -> f64 {
        2.0 * self.wing_span * self.wing_chord
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults are the paper's wing (via `WingKinematics::paper`, written independently).
    #[test]
    fn wing_defaults_are_the_papers() {
        let table = crate::models::Plant::table();
        let v = Vehicle::from_values(table, &table.start_values());
        let k = v.kinematics(0.0);
        let p = WingKinematics::paper();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
        assert!(close(k.flap_amplitude, p.flap_amplitude) && close(k.frequency, p.frequency));
        assert!(close(k.feather_mean, p.feather_mean) && close(k.feather_phase, p.feather_phase));
        assert!(
            close(k.span, p.span)
                && close(k.chord, p.chord)
                && close(k.feather_axis, p.feather_axis)
        );
        assert!(close(k.root_offset, p.root_offset));
        assert_eq!(v.wing_section, WingSection::ClarkY);
    }
}
