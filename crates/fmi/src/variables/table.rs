//! The [`VariableTable`] of a model, built from its variable enum: lookups by value reference
//! and name, the start values, and the declared enumeration types ([`EnumerationType`], with
//! [`FmiEnum`] for the Rust enum over one).

use super::declaration::{Causality, Initial, VarId, Variable};
use super::values::{Value, Values};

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

/// Declares a Rust enum over the items of an FMI Enumeration type and its [`FmiEnum`] impl in
/// one list, so the items, their values and the variants cannot drift apart: item values 1, 2,
/// 3, ... in order.
///
/// ```ignore
/// animalopter_fmi::fmi_enum! {
///     /// How the thing runs.
///     pub enum Mode: "Mode", "How the thing runs" {
///         Fast = ("fast", "Quickly"),
///         Slow = ("slow", "Carefully"),
///     }
/// }
/// ```
#[macro_export]
macro_rules! fmi_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident: $type_name:literal, $type_description:literal {
            $( $(#[$vmeta:meta])* $var:ident = ($item:literal, $item_description:literal) ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        $vis enum $name { $( $(#[$vmeta])* $var ),+ }

        impl $crate::FmiEnum for $name {
            const TYPE: $crate::EnumerationType = $crate::EnumerationType {
                name: $type_name,
                description: $type_description,
                items: &[ $( ($item, $item_description) ),+ ],
            };
            const ALL: &'static [Self] = &[ $( $name::$var ),+ ];
        }
    };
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
    pub fn new<V: VarId>() -> Self {
        Self::with(V::declare)
    }

    /// Builds the table from the variants of `V` and a declaration function (tests use this to
    /// alter one declaration).
    pub fn with<V: VarId>(declare: impl Fn(V) -> Variable) -> Self {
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
        // The declared types, each once, by name: from the variables that use them.
        let mut enumerations: Vec<EnumerationType> = Vec::new();
        for t in variables.iter().filter_map(|v| v.declared_type.as_ref()) {
            if !enumerations.iter().any(|e| e.name == t.name) {
                enumerations.push(t.clone());
            }
        }
        enumerations.sort_by_key(|e| e.name);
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
            .as_ref()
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
}
