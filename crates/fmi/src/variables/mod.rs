//! The declarative variable table: the single source of truth for a model's FMI interface.
//!
//! A model declares its variables once, as a Rust enum (value reference = discriminant, see
//! [`fmi_variables!`](crate::fmi_variables)) plus one function that maps each variant to a
//! [`Variable`]. Everything else is generated from that: the get/set dispatch and its
//! validation, `modelDescription.xml`, the documentation and the GUID. Models read and write
//! values through [`Values`] by variant, never by a number.
//!
//! * [`declaration`]: [`Variable`] and its builders, the attributes, [`VarId`] and
//!   [`fmi_variables!`](crate::fmi_variables);
//! * [`table`]: the [`VariableTable`], its lookups and its enumeration types ([`FmiEnum`]);
//! * [`validation`]: the checks of set values and of the table itself;
//! * [`values`]: [`Value`] and the value store [`Values`].

pub mod declaration;
pub mod table;
pub mod validation;
pub mod values;

pub use declaration::{Causality, Initial, VarId, VarType, Variability, Variable};
pub use table::{EnumerationType, FmiEnum, VariableTable};
pub use validation::is_structured_name;
pub use values::{format_real, Value, Values};

#[cfg(test)]
mod tests;
