//! Values: one variable's [`Value`] (also its start value) and the store of all of them,
//! [`Values`], indexed by value reference, which models read and write by variant.

use super::declaration::{VarId, VarType};
use super::table::FmiEnum;
use serde::{Deserialize, Serialize};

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

    pub(super) fn zero_of(ty: VarType) -> Value {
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
        let declared = v.declare().declared_type.map(|t| t.name);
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
