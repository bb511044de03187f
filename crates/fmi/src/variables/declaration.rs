//! The declaration of a variable: [`Variable`] and its builder methods, its attributes
//! ([`VarType`], [`Causality`], [`Variability`], [`Initial`]), and a model's variable enum
//! ([`VarId`], declared with [`fmi_variables!`](crate::fmi_variables)).

use super::table::{EnumerationType, FmiEnum};
use super::values::Value;

/// A model's variable enum: `Copy`, one variant per variable, value reference = discriminant.
pub trait VarId: Copy + std::fmt::Debug + 'static {
    /// The value reference.
    fn vr(self) -> u32;
    /// Every variant, in value-reference order.
    fn all() -> &'static [Self];
    /// The variable's declaration (its value reference is filled in by the table).
    fn declare(self) -> Variable;
}

/// Declares a model's variable enum together with each variable's declaration:
/// `#[repr(u32)]`, value references 0, 1, 2, ... in declaration order, and the [`VarId`] impl.
///
/// ```ignore
/// animalopter::fmi_variables! {
///     pub enum MyVar {
///         Gain => Variable::real("gain", "Gain").parameter(2.0).dimensionless(),
///         Y => Variable::real("y", "Output").output(&[MyVar::U]).unit("m"),
///         U => Variable::real("u", "Input").input(0.0).unit("m"),
///     }
/// }
/// ```
#[macro_export]
macro_rules! fmi_variables {
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($(#[$vmeta:meta])* $var:ident => $decl:expr),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u32)]
        $vis enum $name { $($(#[$vmeta])* $var),* }

        impl $crate::VarId for $name {
            fn vr(self) -> u32 {
                self as u32
            }
            fn all() -> &'static [Self] {
                &[$($name::$var),*]
            }
            fn declare(self) -> $crate::Variable {
                match self {
                    $($name::$var => $decl),*
                }
            }
        }
    };
}

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    /// An Integer whose values are the items of a declared enumeration type.
    Enumeration,
}

/// `causality` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Causality {
    /// The XML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

impl Variability {
    /// The XML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl Initial {
    /// The XML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One ScalarVariable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    /// Assigned by [`VariableTable::new`](crate::VariableTable::new) from the enum
    /// discriminant.
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` omits the attribute (required for inputs and the independent variable).
    pub initial: Option<Initial>,
    pub start: Option<Value>,
    /// Limits (also the limits of Integers; enumerations are limited by their items).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The enumeration type of an Enumeration variable (its `declaredType`, and the items the
    /// table declares in `TypeDefinitions`).
    pub declared_type: Option<EnumerationType>,
    /// For outputs: the inputs it depends on directly at a communication point (direct
    /// feedthrough), by value reference. Required for every output (an honest empty list if
    /// none), `None` for everything else.
    pub feedthrough: Option<Vec<u32>>,
    /// For initial unknowns: the inputs and exact-initial variables it depends on during
    /// initialization. `None` omits the attribute, which means "depends on all of them".
    pub initial_dependencies: Option<Vec<u32>>,
    /// For initial unknowns declared by [`Variable::initially_all_but`]: the knowns it does
    /// not depend on; [`VariableTable::with`](crate::VariableTable::with) turns them into
    /// `initial_dependencies`.
    pub initial_independent_of: Option<Vec<u32>>,
}

fn vrs<V: VarId>(vars: &[V]) -> Vec<u32> {
    vars.iter().map(|v| v.vr()).collect()
}

impl Variable {
    fn new(ty: VarType, name: &'static str, description: &'static str) -> Self {
        Variable {
            name,
            vr: u32::MAX,
            ty,
            causality: Causality::Local,
            variability: if ty == VarType::Real {
                Variability::Continuous
            } else {
                Variability::Discrete
            },
            initial: Some(Initial::Calculated),
            start: None,
            min: None,
            max: None,
            unit: None,
            display_unit: None,
            description,
            declared_type: None,
            feedthrough: None,
            initial_dependencies: None,
            initial_independent_of: None,
        }
    }

    /// A Real.
    pub fn real(name: &'static str, description: &'static str) -> Self {
        Self::new(VarType::Real, name, description)
    }
    /// An Integer.
    pub fn integer(name: &'static str, description: &'static str) -> Self {
        Self::new(VarType::Integer, name, description)
    }
    /// A Boolean.
    pub fn boolean(name: &'static str, description: &'static str) -> Self {
        Self::new(VarType::Boolean, name, description)
    }
    /// A String.
    pub fn string(name: &'static str, description: &'static str) -> Self {
        Self::new(VarType::String, name, description)
    }
    /// An Enumeration over the Rust enum `E`: its declared type is `E::TYPE`, which the table
    /// then declares (so a type is written once, with its enum).
    pub fn enumeration<E: FmiEnum>(name: &'static str, description: &'static str) -> Self {
        Variable {
            declared_type: Some(E::TYPE),
            ..Self::new(VarType::Enumeration, name, description)
        }
    }

    /// A fixed parameter (initial exact) with this start (default) value.
    pub fn parameter(self, start: impl Into<Value>) -> Self {
        Variable {
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            start: Some(start.into()),
            ..self
        }
    }

    /// Makes a parameter tunable: settable between steps.
    pub fn tunable(self) -> Self {
        Variable {
            variability: Variability::Tunable,
            ..self
        }
    }

    /// An input (continuous if Real, discrete otherwise) with this start value.
    pub fn input(self, start: impl Into<Value>) -> Self {
        Variable {
            causality: Causality::Input,
            initial: None,
            start: Some(start.into()),
            ..self
        }
    }

    /// An output calculated by the model (initial calculated, no start), depending directly
    /// on the listed inputs (`&[]` when it has no direct feedthrough).
    pub fn output<V: VarId>(self, feedthrough: &[V]) -> Self {
        Variable {
            causality: Causality::Output,
            initial: Some(Initial::Calculated),
            start: None,
            feedthrough: Some(vrs(feedthrough)),
            ..self
        }
    }

    /// The inputs and parameters an initial unknown depends on during initialization.
    pub fn initially<V: VarId>(self, dependencies: &[V]) -> Self {
        Variable {
            initial_dependencies: Some(vrs(dependencies)),
            ..self
        }
    }

    /// An initial unknown that depends during initialization on every input and exact-initial
    /// variable of the table except the listed ones (resolved by
    /// [`VariableTable::with`](crate::VariableTable::with) into an explicit
    /// [`Variable::initially`] list).
    pub fn initially_all_but<V: VarId>(self, independent_of: &[V]) -> Self {
        Variable {
            initial_independent_of: Some(vrs(independent_of)),
            ..self
        }
    }

    /// The unit (must be in [`units::CATALOG`](crate::units::CATALOG)).
    pub fn unit(self, unit: &'static str) -> Self {
        Variable {
            unit: Some(unit),
            ..self
        }
    }

    /// An angle: unit rad, displayed in deg.
    pub fn angle(self) -> Self {
        Variable {
            unit: Some("rad"),
            display_unit: Some("deg"),
            ..self
        }
    }

    /// An angular rate: unit rad/s, displayed in deg/s.
    pub fn rate(self) -> Self {
        Variable {
            unit: Some("rad/s"),
            display_unit: Some("deg/s"),
            ..self
        }
    }

    /// A dimensionless quantity (unit "1").
    pub fn dimensionless(self) -> Self {
        self.unit("1")
    }

    /// Lower and upper limit.
    pub fn range(self, min: f64, max: f64) -> Self {
        Variable {
            min: Some(min),
            max: Some(max),
            ..self
        }
    }

    /// Lower limit only.
    pub fn min(self, min: f64) -> Self {
        Variable {
            min: Some(min),
            ..self
        }
    }

    /// Whether `initial` is exact or approx (the variable has a start value the master may set
    /// before initialization).
    pub(crate) fn initial_is_given(&self) -> bool {
        matches!(self.initial, Some(Initial::Exact | Initial::Approx))
    }

    /// Whether this variable is an initial unknown (FMI 2.0 §2.2.8; no states in CS).
    pub fn is_initial_unknown(&self) -> bool {
        (self.causality == Causality::Output
            && matches!(self.initial, Some(Initial::Approx | Initial::Calculated)))
            || self.causality == Causality::CalculatedParameter
    }
}
