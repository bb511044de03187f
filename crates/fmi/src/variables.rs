//! The declarative variable table: the single source of truth for a model's FMI interface.
//!
//! A model declares its variables once, as a Rust enum (value reference = discriminant, see
//! [`fmi_variables!`](crate::fmi_variables)) plus one function that maps each variant to a
//! [`Variable`]. Everything else is generated from that: the get/set dispatch and its
//! validation, `modelDescription.xml`, the documentation and the GUID. Models read and write
//! values through [`Values`] by variant, never by a number.

use super::state_machine::State;
use super::units;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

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

/// A variable's value (also its start value). Enumerations are Integers, as in FMI 2.0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// The XML `start` attribute text. Reals use Rust's shortest round-trip representation.
    pub fn to_xml(&self) -> String {
        match self {
            Value::Real(x) => format_real(*x),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
            Value::String(s) => s.clone(),
        }
    }

    /// Whether `self` and `other` are the same value, Reals compared by their bit patterns
    /// (so a change of the sign of zero counts as a change).
    pub fn same_bits(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Real(a), Value::Real(b)) => a.to_bits() == b.to_bits(),
            _ => self == other,
        }
    }

    /// For log messages.
    pub fn describe(&self) -> String {
        match self {
            Value::String(s) => format!("{s:?}"),
            other => other.to_xml(),
        }
    }

    fn zero_of(ty: VarType) -> Value {
        match ty {
            VarType::Real => Value::Real(0.0),
            VarType::Integer | VarType::Enumeration => Value::Integer(0),
            VarType::Boolean => Value::Boolean(false),
            VarType::String => Value::String(String::new()),
        }
    }

    pub(crate) fn fits(&self, ty: VarType) -> bool {
        matches!(
            (self, ty),
            (Value::Real(_), VarType::Real)
                | (Value::Integer(_), VarType::Integer | VarType::Enumeration)
                | (Value::Boolean(_), VarType::Boolean)
                | (Value::String(_), VarType::String)
        )
    }
}

/// Shortest round-trip decimal text of a real, valid as `xs:double`.
pub fn format_real(x: f64) -> String {
    format!("{x}")
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Real(x)
    }
}
impl From<i32> for Value {
    fn from(x: i32) -> Self {
        Value::Integer(x)
    }
}
impl From<bool> for Value {
    fn from(x: bool) -> Self {
        Value::Boolean(x)
    }
}
impl From<&str> for Value {
    fn from(x: &str) -> Self {
        Value::String(x.to_owned())
    }
}

/// One ScalarVariable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    /// Assigned by [`VariableTable::new`] from the enum discriminant.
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
    /// The enumeration type of an Enumeration variable.
    pub declared_type: Option<&'static str>,
    /// For outputs: the inputs it depends on directly at a communication point (direct
    /// feedthrough), by value reference. Required for every output (an honest empty list if
    /// none), `None` for everything else.
    pub feedthrough: Option<Vec<u32>>,
    /// For initial unknowns: the inputs and exact-initial variables it depends on during
    /// initialization. `None` omits the attribute, which means "depends on all of them".
    pub initial_dependencies: Option<Vec<u32>>,
    /// For initial unknowns declared by [`Variable::initially_all_but`]: the knowns it does
    /// not depend on; [`VariableTable::with`] turns them into `initial_dependencies`.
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
    /// An Enumeration of the declared type `declared_type` (an [`EnumerationType`] of the table).
    pub fn enumeration(
        name: &'static str,
        declared_type: &'static str,
        description: &'static str,
    ) -> Self {
        Variable {
            declared_type: Some(declared_type),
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
    /// variable of the table except the listed ones (resolved by [`VariableTable::with`] into
    /// an explicit [`Variable::initially`] list).
    pub fn initially_all_but<V: VarId>(self, independent_of: &[V]) -> Self {
        Variable {
            initial_independent_of: Some(vrs(independent_of)),
            ..self
        }
    }

    /// The unit (must be in [`units::CATALOG`]).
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
    fn initial_is_given(&self) -> bool {
        matches!(self.initial, Some(Initial::Exact | Initial::Approx))
    }

    /// Whether the master may set this variable in `state` (FMI 2.0 §4.2.4); `Err` says why not.
    ///
    /// Outputs, calculated parameters, locals and the independent variable are never set by
    /// the master: the FMU calculates them.
    pub fn settable_in(&self, state: State) -> Result<(), &'static str> {
        match self.causality {
            Causality::Parameter | Causality::Input => {}
            _ => {
                return Err(
                    "only parameters and inputs can be set; this variable is calculated by the FMU",
                )
            }
        }
        if self.variability == Variability::Constant {
            return Err("a constant can never be set");
        }
        let input = self.causality == Causality::Input;
        match state {
            State::Instantiated if input || self.initial_is_given() => Ok(()),
            State::Instantiated => Err("in Instantiated only inputs and variables with initial exact/approx can be set"),
            State::InitializationMode if input || self.initial == Some(Initial::Exact) => Ok(()),
            State::InitializationMode => Err("in InitializationMode only inputs and variables with initial exact can be set"),
            State::StepComplete if input || self.variability == Variability::Tunable => Ok(()),
            State::StepComplete => Err("after initialization only inputs and tunable parameters can be set; this parameter is fixed"),
            _ => Err("no variable can be set in this state"),
        }
    }

    /// Whether this variable is an initial unknown (FMI 2.0 §2.2.8; no states in CS).
    pub fn is_initial_unknown(&self) -> bool {
        (self.causality == Causality::Output
            && matches!(self.initial, Some(Initial::Approx | Initial::Calculated)))
            || self.causality == Causality::CalculatedParameter
    }
}

/// A declared enumeration type (`TypeDefinitions/SimpleType/Enumeration`). Item values are
/// 1, 2, 3, ... in order.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    /// (name, description) of each item.
    pub items: &'static [(&'static str, &'static str)],
}

impl EnumerationType {
    /// Whether `value` is one of the item values.
    pub fn contains(&self, value: i32) -> bool {
        value >= 1 && (value as usize) <= self.items.len()
    }

    /// The value of the item called `item` (1 for the first).
    pub fn value_of(&self, item: &str) -> Option<i32> {
        let i = self.items.iter().position(|(n, _)| *n == item)?;
        Some(i as i32 + 1)
    }

    /// The name of the item of value `value`.
    pub fn item_name(&self, value: i32) -> Option<&'static str> {
        let i = usize::try_from(value).ok()?.checked_sub(1)?;
        self.items.get(i).map(|(n, _)| *n)
    }
}

/// A Rust enum whose variants are the items of an [`EnumerationType`], in item order: the
/// variant `ALL[i]` is the item of value i + 1. Models read and write their Enumeration
/// variables through it, by item, never by bare integer.
pub trait FmiEnum: Copy + PartialEq + std::fmt::Debug + 'static {
    /// The declared type (`TypeDefinitions`) of the variables of this enum.
    const TYPE: EnumerationType;
    /// Every variant, in item order (as many as `TYPE.items`).
    const ALL: &'static [Self];

    /// The item value, as an FMI Integer.
    fn as_fmi(self) -> i32 {
        let i = Self::ALL.iter().position(|&v| v == self);
        i.expect("FmiEnum::ALL lists every variant") as i32 + 1
    }

    /// The variant of item value `value`; `None` if it is not an item.
    fn from_fmi(value: i32) -> Option<Self> {
        let i = usize::try_from(value).ok()?.checked_sub(1)?;
        Self::ALL.get(i).copied()
    }

    /// The item name (as in the modelDescription), e.g. `"panel"`.
    fn item_name(self) -> &'static str {
        Self::TYPE.items[self.as_fmi() as usize - 1].0
    }

    /// The variant of the item called `name`; `None` if there is none.
    fn from_name(name: &str) -> Option<Self> {
        Self::from_fmi(Self::TYPE.value_of(name)?)
    }
}

impl<E: FmiEnum> From<E> for Value {
    fn from(e: E) -> Self {
        Value::Integer(e.as_fmi())
    }
}

/// All variables of a model, in value-reference order (value reference = position).
#[derive(Clone, Debug, PartialEq)]
pub struct VariableTable {
    pub variables: Vec<Variable>,
    pub enumerations: Vec<EnumerationType>,
}

impl VariableTable {
    /// Builds the table from the declarations of the enum `V`.
    pub fn new<V: VarId>(enumerations: Vec<EnumerationType>) -> Self {
        Self::with(V::declare, enumerations)
    }

    /// Builds the table from the variants of `V` and a declaration function (tests use this to
    /// alter one declaration).
    pub fn with<V: VarId>(
        declare: impl Fn(V) -> Variable,
        enumerations: Vec<EnumerationType>,
    ) -> Self {
        let mut variables: Vec<Variable> = V::all()
            .iter()
            .map(|&v| Variable {
                vr: v.vr(),
                ..declare(v)
            })
            .collect();
        let knowns: Vec<u32> = variables
            .iter()
            .filter(|v| v.causality == Causality::Input || v.initial == Some(Initial::Exact))
            .map(|v| v.vr)
            .collect();
        for v in &mut variables {
            if let Some(but) = &v.initial_independent_of {
                v.initial_dependencies = Some(
                    knowns
                        .iter()
                        .copied()
                        .filter(|k| !but.contains(k))
                        .collect(),
                );
            }
        }
        VariableTable {
            variables,
            enumerations,
        }
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize).filter(|v| v.vr == vr)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The 1-based `index` of a variable in `ModelVariables`, used by `ModelStructure`.
    pub fn index_of(&self, vr: u32) -> Option<usize> {
        self.variables
            .iter()
            .position(|v| v.vr == vr)
            .map(|i| i + 1)
    }

    /// The enumeration type called `name`.
    pub fn enumeration(&self, name: &str) -> Option<&EnumerationType> {
        self.enumerations.iter().find(|e| e.name == name)
    }

    /// The value of the item called `item` of the Enumeration variable `variable`. `Err` says
    /// why there is none and lists the items.
    pub fn item_value(&self, variable: &str, item: &str) -> Result<i32, String> {
        let et = self
            .by_name(variable)
            .ok_or_else(|| format!("no variable `{variable}`"))?
            .declared_type
            .and_then(|t| self.enumeration(t))
            .ok_or_else(|| format!("`{variable}` is not an Enumeration"))?;
        et.value_of(item).ok_or_else(|| {
            let items: Vec<&str> = et.items.iter().map(|(n, _)| *n).collect();
            format!(
                "`{item}` is not an item of {variable} ({}: {})",
                et.name,
                items.join(", ")
            )
        })
    }

    /// The start values; variables without a start (calculated) hold the zero of their type
    /// until the model calculates them.
    pub fn start_values(&self) -> Values {
        Values(
            self.variables
                .iter()
                .map(|v| v.start.clone().unwrap_or_else(|| Value::zero_of(v.ty)))
                .collect(),
        )
    }

    /// Checks a value the master wants to store against the variable's type, limits and
    /// items. `Err` is the rule it breaks.
    pub fn check_value(&self, var: &Variable, value: &Value) -> Result<(), String> {
        if !value.fits(var.ty) {
            return Err(format!("the variable is of type {:?}", var.ty));
        }
        let x = match value {
            Value::Real(x) if !x.is_finite() => return Err("the value is not finite".into()),
            Value::Real(x) => *x,
            Value::Integer(i) => *i as f64,
            _ => return Ok(()),
        };
        if let Some(et) = var.declared_type.and_then(|t| self.enumeration(t)) {
            if !et.contains(x as i32) {
                let items: Vec<String> = et
                    .items
                    .iter()
                    .enumerate()
                    .map(|(i, (n, _))| format!("{}={n}", i + 1))
                    .collect();
                return Err(format!("not an item of {} ({})", et.name, items.join(", ")));
            }
        }
        if var.min.is_some_and(|m| x < m) || var.max.is_some_and(|m| x > m) {
            return Err(format!(
                "outside [{}, {}]",
                var.min.map_or("-inf".into(), format_real),
                var.max.map_or("inf".into(), format_real)
            ));
        }
        Ok(())
    }

    /// Checks the table against FMI 2.0 (§2.2.7 and §2.2.8): legal causality / variability /
    /// initial combinations, start values present exactly where required, unique structured
    /// names, declared units and types, limits that contain the start values, and dependency
    /// lists that reference legal variables. Returns every problem found.
    pub fn validate(&self) -> Result<(), Vec<String>> {
        let mut problems = Vec::new();
        let mut names = HashSet::new();
        let mut independents = 0;
        for (i, v) in self.variables.iter().enumerate() {
            let mut bad = |msg: String| problems.push(format!("`{}`: {msg}", v.name));
            if v.vr as usize != i {
                bad(format!("value reference {} at position {i}", v.vr));
            }
            if !names.insert(v.name) {
                bad("duplicate name".into());
            }
            if !is_structured_name(v.name) {
                bad("not a legal structured name".into());
            }
            if v.description.trim().is_empty() {
                bad("no description".into());
            }
            if let Err(e) = legal_combination(v) {
                bad(e);
            }
            if v.causality == Causality::Independent {
                independents += 1;
            }
            if v.ty != VarType::Real && v.variability == Variability::Continuous {
                bad("only Reals can be continuous".into());
            }
            let start_required = v.initial_is_given() || v.causality == Causality::Input;
            match (&v.start, start_required) {
                (None, true) => bad("a start value is required".into()),
                (Some(_), false) => bad("a start value is forbidden here".into()),
                (Some(s), true) => {
                    if let Err(e) = self.check_value(v, s) {
                        bad(format!("start {}: {e}", s.describe()));
                    }
                }
                (None, false) => {}
            }
            if let (Some(lo), Some(hi)) = (v.min, v.max) {
                if lo.is_nan() || hi.is_nan() || lo > hi {
                    bad(format!("min {lo} > max {hi}"));
                }
            }
            match (v.ty, v.unit) {
                (VarType::Real, None) => bad("a Real needs a unit (\"1\" if dimensionless)".into()),
                (VarType::Real, Some(u)) => match units::lookup(u) {
                    None => bad(format!("unit `{u}` is not in the unit catalog")),
                    Some(def) => {
                        if let Some(d) = v.display_unit {
                            if !def.display.iter().any(|du| du.name == d) {
                                bad(format!("`{d}` is not a display unit of `{u}`"));
                            }
                        }
                    }
                },
                (_, Some(_)) => bad("only Reals have units".into()),
                _ => {}
            }
            match (v.ty, v.declared_type) {
                (VarType::Enumeration, Some(t)) if self.enumeration(t).is_none() => {
                    bad(format!("enumeration type `{t}` is not declared"))
                }
                (VarType::Enumeration, None) => bad("an Enumeration needs a declaredType".into()),
                (VarType::Enumeration, Some(_)) | (_, None) => {}
                (_, Some(_)) => bad("declaredType is only supported on Enumerations".into()),
            }
            match (v.causality, &v.feedthrough) {
                (Causality::Output, None) => {
                    bad("an output must declare its direct feedthrough".into())
                }
                (Causality::Output, Some(deps)) => {
                    for &d in deps {
                        if self.get(d).map(|x| x.causality) != Some(Causality::Input) {
                            bad(format!(
                                "feedthrough on value reference {d}, which is not an input"
                            ));
                        }
                    }
                }
                (_, Some(_)) => bad("only outputs have a feedthrough list".into()),
                (_, None) => {}
            }
            if let Some(but) = &v.initial_independent_of {
                for &d in but {
                    let known = self.get(d).is_some_and(|x| {
                        x.causality == Causality::Input || x.initial == Some(Initial::Exact)
                    });
                    if !known {
                        bad(format!("initially_all_but names value reference {d}, which is neither an input nor exact"));
                    }
                }
            }
            if let Some(deps) = &v.initial_dependencies {
                if !v.is_initial_unknown() {
                    bad("initial dependencies on a variable that is not an initial unknown".into());
                }
                for &d in deps {
                    let ok = self.get(d).is_some_and(|x| {
                        x.causality == Causality::Input || x.initial == Some(Initial::Exact)
                    });
                    if !ok {
                        bad(format!("initial dependency on value reference {d}, which is neither an input nor exact"));
                    }
                }
            }
        }
        if independents > 1 {
            problems.push("more than one independent variable".into());
        }
        let mut enum_names = HashSet::new();
        for e in &self.enumerations {
            if !enum_names.insert(e.name) || e.items.is_empty() {
                problems.push(format!(
                    "enumeration type `{}` is duplicated or empty",
                    e.name
                ));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }
}

/// FMI 2.0's table of legal causality / variability / initial combinations (§2.2.7).
fn legal_combination(v: &Variable) -> Result<(), String> {
    use Causality as C;
    use Initial as I;
    use Variability as Va;
    let ok = match (v.causality, v.variability, v.initial) {
        (C::Parameter, Va::Fixed | Va::Tunable, Some(I::Exact)) => true,
        (C::CalculatedParameter, Va::Fixed | Va::Tunable, Some(I::Calculated | I::Approx)) => true,
        (C::Input, Va::Discrete | Va::Continuous, None) => true,
        (C::Output, Va::Constant, Some(I::Exact)) => true,
        (C::Output, Va::Discrete | Va::Continuous, Some(_)) => true,
        (C::Local, Va::Constant, Some(I::Exact)) => true,
        (C::Local, Va::Fixed | Va::Tunable, Some(I::Calculated | I::Approx)) => true,
        (C::Local, Va::Discrete | Va::Continuous, Some(_)) => true,
        (C::Independent, Va::Continuous, None) => v.ty == VarType::Real,
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "illegal combination causality={} variability={} initial={}",
            v.causality.as_str(),
            v.variability.as_str(),
            v.initial.map_or("(none)", Initial::as_str)
        ))
    }
}

/// The FMI 2.0 structured naming grammar (§2.2.9), restricted to B-names (no quoted names):
/// `name = identifier | "der(" identifier ["," n] ")"`,
/// `identifier = bname ["[" n {"," n} "]"] {"." bname ["[" ... "]"]}`.
pub fn is_structured_name(name: &str) -> bool {
    if let Some(inner) = name.strip_prefix("der(").and_then(|s| s.strip_suffix(')')) {
        let (id, order) = match inner.split_once(',') {
            Some((id, n)) => (id, Some(n)),
            None => (inner, None),
        };
        return is_identifier(id) && order.is_none_or(is_unsigned);
    }
    is_identifier(name)
}

fn is_identifier(s: &str) -> bool {
    !s.is_empty()
        && s.split('.').all(|part| {
            let (bname, index) = match part.split_once('[') {
                Some((b, rest)) => match rest.strip_suffix(']') {
                    Some(idx) => (b, Some(idx)),
                    None => return false,
                },
                None => (part, None),
            };
            let mut chars = bname.chars();
            let first_ok = chars
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
            first_ok
                && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
                && index.is_none_or(|idx| idx.split(',').all(is_unsigned))
        })
}

fn is_unsigned(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_digit())
}

/// The current values of all variables, indexed by value reference. Serializable: it is part
/// of the FMU state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values(pub(crate) Vec<Value>);

impl Values {
    /// The value with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Value> {
        self.0.get(vr as usize)
    }

    /// Sets the value with value reference `vr` as it is: what a master sets is validated by
    /// the layer before it gets here; a model's own outputs need no check. Panics if `vr` is
    /// not in the table.
    pub fn set(&mut self, vr: u32, value: Value) {
        self.0[vr as usize] = value;
    }

    /// A Real variable. Panics if `v` is not a Real (a table/model mismatch, a bug).
    pub fn real<V: VarId>(&self, v: V) -> f64 {
        match self.0[v.vr() as usize] {
            Value::Real(x) => x,
            ref other => panic!("{v:?} is not a Real: {other:?}"),
        }
    }

    /// An Integer or Enumeration variable. Panics on a type mismatch.
    pub fn integer<V: VarId>(&self, v: V) -> i32 {
        match self.0[v.vr() as usize] {
            Value::Integer(x) => x,
            ref other => panic!("{v:?} is not an Integer: {other:?}"),
        }
    }

    /// An Enumeration variable as the variant of its Rust enum `E`; `None` if the value is
    /// not an item (the table's checks of every value set keep it one). Panics if `v` is not
    /// an Enumeration of the type `E::TYPE`.
    pub fn item<E: FmiEnum>(&self, v: impl VarId) -> Option<E> {
        let declared = v.declare().declared_type;
        assert_eq!(
            declared,
            Some(E::TYPE.name),
            "{v:?} is not of type {}",
            E::TYPE.name
        );
        E::from_fmi(self.integer(v))
    }

    /// A Boolean variable. Panics on a type mismatch.
    pub fn boolean<V: VarId>(&self, v: V) -> bool {
        match self.0[v.vr() as usize] {
            Value::Boolean(x) => x,
            ref other => panic!("{v:?} is not a Boolean: {other:?}"),
        }
    }

    /// A String variable. Panics on a type mismatch.
    pub fn string<V: VarId>(&self, v: V) -> &str {
        match &self.0[v.vr() as usize] {
            Value::String(x) => x,
            other => panic!("{v:?} is not a String: {other:?}"),
        }
    }

    /// Stores a calculated Real (outputs). Panics on a type mismatch.
    pub fn set_real<V: VarId>(&mut self, v: V, x: f64) {
        let slot = &mut self.0[v.vr() as usize];
        assert!(matches!(slot, Value::Real(_)), "{v:?} is not a Real");
        *slot = Value::Real(x);
    }

    /// Stores a calculated Integer. Panics on a type mismatch.
    pub fn set_integer<V: VarId>(&mut self, v: V, x: i32) {
        let slot = &mut self.0[v.vr() as usize];
        assert!(matches!(slot, Value::Integer(_)), "{v:?} is not an Integer");
        *slot = Value::Integer(x);
    }

    /// Stores a calculated Boolean. Panics on a type mismatch.
    pub fn set_boolean<V: VarId>(&mut self, v: V, x: bool) {
        let slot = &mut self.0[v.vr() as usize];
        assert!(matches!(slot, Value::Boolean(_)), "{v:?} is not a Boolean");
        *slot = Value::Boolean(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::fmi_variables! {
        enum T {
            P => Variable::real("a.p", "a parameter").parameter(1.0).unit("m").range(0.0, 2.0),
            I => Variable::real("u", "an input").input(0.5).angle(),
            O => Variable::real("y[1]", "an output").output(&[T::I]).unit("N"),
            E => Variable::enumeration("mode", "Mode", "an enum").parameter(2),
            Bad => Variable::boolean("der(a.p)", "a flag").parameter(false),
        }
    }

    fn good(v: T) -> Variable {
        v.declare()
    }

    fn enums() -> Vec<EnumerationType> {
        vec![EnumerationType {
            name: "Mode",
            description: "modes",
            items: &[("one", "first"), ("two", "second")],
        }]
    }

    fn problems_with(f: impl Fn(T) -> Option<Variable>) -> Vec<String> {
        let table = VariableTable::with(|v| f(v).unwrap_or_else(|| good(v)), enums());
        table.validate().err().unwrap_or_default()
    }

    #[test]
    fn a_legal_table_validates() {
        assert_eq!(problems_with(|_| None), Vec::<String>::new());
    }

    /// `initially_all_but` becomes the list of every known (inputs and exact parameters) but
    /// the named ones; naming an output there is refused.
    #[test]
    fn initially_all_but_lists_the_other_knowns() {
        let table = VariableTable::with(
            |v| match v {
                T::O => good(T::O).initially_all_but(&[T::E]),
                _ => good(v),
            },
            enums(),
        );
        let o = table.get(T::O.vr()).unwrap();
        assert_eq!(
            o.initial_dependencies,
            Some(vec![T::P.vr(), T::I.vr(), T::Bad.vr()])
        );
        assert!(table.validate().is_ok());
        let problems =
            problems_with(|v| (v == T::O).then(|| good(T::O).initially_all_but(&[T::O])));
        assert!(
            problems.iter().any(|p| p.contains("initially_all_but")),
            "{problems:?}"
        );
    }

    /// Each rule of that table is enforced: break one at a time and the validator names it.
    #[test]
    fn illegal_tables_are_rejected() {
        type Alteration = Box<dyn Fn(T) -> Option<Variable>>;
        let cases: Vec<(&str, Alteration)> = vec![
            (
                "illegal combination",
                Box::new(|v| {
                    (v == T::P).then(|| Variable {
                        variability: Variability::Continuous,
                        ..good(T::P)
                    })
                }),
            ),
            (
                "illegal combination",
                Box::new(|v| {
                    (v == T::I).then(|| Variable {
                        initial: Some(Initial::Exact),
                        ..good(T::I)
                    })
                }),
            ),
            (
                "start value is forbidden",
                Box::new(|v| {
                    (v == T::O).then(|| Variable {
                        start: Some(1.0.into()),
                        ..good(T::O)
                    })
                }),
            ),
            (
                "start value is required",
                Box::new(|v| {
                    (v == T::P).then(|| Variable {
                        start: None,
                        ..good(T::P)
                    })
                }),
            ),
            (
                "duplicate name",
                Box::new(|v| {
                    (v == T::O).then(|| Variable {
                        name: "u",
                        ..good(T::O)
                    })
                }),
            ),
            (
                "structured name",
                Box::new(|v| {
                    (v == T::O).then(|| Variable {
                        name: "1y",
                        ..good(T::O)
                    })
                }),
            ),
            (
                "unit catalog",
                Box::new(|v| (v == T::O).then(|| good(T::O).unit("furlong"))),
            ),
            (
                "needs a unit",
                Box::new(|v| {
                    (v == T::O).then(|| Variable {
                        unit: None,
                        ..good(T::O)
                    })
                }),
            ),
            (
                "outside",
                Box::new(|v| (v == T::P).then(|| good(T::P).parameter(3.0))),
            ),
            (
                "not an item",
                Box::new(|v| (v == T::E).then(|| good(T::E).parameter(3))),
            ),
            (
                "not declared",
                Box::new(|v| {
                    (v == T::E).then(|| Variable::enumeration("mode", "Nope", "x").parameter(1))
                }),
            ),
            (
                "not an input",
                Box::new(|v| (v == T::O).then(|| good(T::O).output(&[T::P]))),
            ),
            (
                "must declare its direct feedthrough",
                Box::new(|v| {
                    (v == T::O).then(|| Variable {
                        feedthrough: None,
                        ..good(T::O)
                    })
                }),
            ),
            (
                "only Reals can be continuous",
                Box::new(|v| {
                    (v == T::Bad)
                        .then(|| Variable::boolean("b", "b").input(true).tunable_continuous())
                }),
            ),
            (
                "no description",
                Box::new(|v| {
                    (v == T::P).then(|| Variable {
                        description: " ",
                        ..good(T::P)
                    })
                }),
            ),
        ];
        for (expected, case) in cases {
            let problems = problems_with(case);
            assert!(
                problems.iter().any(|p| p.contains(expected)),
                "expected a problem containing {expected:?}, got {problems:?}"
            );
        }
    }

    impl Variable {
        fn tunable_continuous(self) -> Self {
            Variable {
                variability: Variability::Continuous,
                ..self
            }
        }
    }

    #[test]
    fn structured_names() {
        for ok in [
            "a",
            "a.b",
            "a_1.b[2]",
            "x[1,2].y",
            "der(x)",
            "der(a.b,2)",
            "_x",
        ] {
            assert!(is_structured_name(ok), "{ok}");
        }
        for bad in [
            "", "1a", "a..b", "a.", "a[x]", "a[1", "a b", "der(1x)", "a-b",
        ] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }

    #[test]
    fn settability_follows_the_state() {
        let t = VariableTable::new::<T>(enums());
        let (p, i, o) = (&t.variables[0], &t.variables[1], &t.variables[2]);
        assert!(p.settable_in(State::Instantiated).is_ok());
        assert!(p.settable_in(State::InitializationMode).is_ok());
        assert!(
            p.settable_in(State::StepComplete).is_err(),
            "fixed parameter"
        );
        assert!(Variable {
            variability: Variability::Tunable,
            ..p.clone()
        }
        .settable_in(State::StepComplete)
        .is_ok());
        for s in [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
        ] {
            assert!(i.settable_in(s).is_ok());
            assert!(o.settable_in(s).is_err());
        }
        assert!(i.settable_in(State::Terminated).is_err());
    }

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Mode {
        One,
        Two,
    }

    impl FmiEnum for Mode {
        const TYPE: EnumerationType = EnumerationType {
            name: "Mode",
            description: "modes",
            items: &[("one", "first"), ("two", "second")],
        };
        const ALL: &'static [Self] = &[Mode::One, Mode::Two];
    }

    /// Items by name and by value agree both ways, and what is not an item is `None`.
    #[test]
    fn enumerations_by_item_name() {
        assert_eq!((Mode::One.as_fmi(), Mode::Two.as_fmi()), (1, 2));
        assert_eq!(Mode::from_name("two"), Some(Mode::Two));
        assert_eq!(Mode::Two.item_name(), "two");
        assert_eq!(Value::from(Mode::Two), Value::Integer(2));
        for bad in [0, 3, -1, i32::MIN] {
            assert_eq!(Mode::from_fmi(bad), None, "{bad}");
            assert_eq!(Mode::TYPE.item_name(bad), None, "{bad}");
        }
        assert_eq!(Mode::from_name("Two"), None);
        let t = VariableTable::new::<T>(enums());
        assert_eq!(t.item_value("mode", "one"), Ok(1));
        let err = t.item_value("mode", "three").unwrap_err();
        assert!(err.contains("one, two"), "{err}");
        assert!(t.item_value("a.p", "one").is_err());
        assert!(t.item_value("nope", "one").is_err());
        let mut values = t.start_values();
        assert_eq!(values.item::<Mode>(T::E), Some(Mode::Two));
        values.set(T::E.vr(), Mode::One.into());
        assert_eq!(values.item::<Mode>(T::E), Some(Mode::One));
    }
}
