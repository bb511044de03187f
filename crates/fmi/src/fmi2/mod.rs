//! The FMI 2.0 co-simulation front end: everything that is particular to FMI 2.0, on top of
//! the standard-neutral model interface ([`crate::FmuModel`]) and variable table
//! ([`crate::variables`]).
//!
//! * [`types`]: the C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`;
//! * [`ffi`]: the generic C entry points (pointer checks, panic containment, the state mask),
//!   which [`export_fmi2!`](crate::export_fmi2) ([`export`]) forwards the 34 `fmi2*` symbols to;
//! * [`state_machine`]: the co-simulation states of §4.2.4, the states each function may be
//!   called in, and those each variable may be set in;
//! * [`instance`]: one instance, the state machine around a model: get, set, step, reset;
//! * [`fmu_state`]: the byte format of `fmi2SerializeFMUstate` (it holds an instance's FMI 2.0
//!   state);
//! * [`description`]: `modelDescription.xml` (fmiVersion 2.0), the documentation and the GUID.

pub mod description;
pub mod export;
pub mod ffi;
pub mod fmu_state;
pub mod instance;
pub mod state_machine;
pub mod types;

#[cfg(test)]
mod tests;
