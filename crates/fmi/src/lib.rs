//! The generic FMI co-simulation layer: the only place in the project with `unsafe`.
//!
//! A model implements [`FmuModel`] (its variable table, its start-up and its step) and a cdylib
//! crate exports it with one line, `animalopter_fmi::export_fmi2!(crate::Model);`, which defines exactly
//! the 34 `fmi2*` C functions of FMI 2.0 CS. Everything an FMU must get right regardless of the
//! model (docs/fmi-layer.md, "FMI 2.0 rules the layer enforces") lives here once.
//!
//! At the crate root, the parts a front end for any version of the standard builds on:
//! * [`FmuModel`] and its types: what a model is, its start-up, its step, its checkpoint;
//! * [`variables`]: the declarative variable table and the value store;
//! * [`logger`], [`uri`], [`hash`], [`units`]: the parts.
//!
//! Under [`fmi2`], the FMI 2.0 front end: its C types, its entry points and the
//! [`export_fmi2!`] macro, its state machine, the instance around a model, the serialized FMU
//! state and the `modelDescription.xml` writer. Its modules are re-exported here at the paths
//! the FMU crates and tests use (`animalopter_fmi::ffi`, `animalopter_fmi::types`, ...).
//!
//! A front end for FMI 3.0 would be a sibling module `fmi3/` with its own C types, entry
//! points, export macro, state machine, instance and description writer, on the same
//! [`FmuModel`] and [`VariableTable`], so the models would not change. Of the root parts,
//! [`logger`] is written in FMI 2.0's terms (its statuses are `fmi2Status`, its sink the FMI
//! 2.0 logger callback), and [`FmuModel::guid`] defaults to the FMI 2.0 description's hash.

pub mod fmi2;
pub mod hash;
pub mod logger;
pub mod units;
pub mod uri;
pub mod variables;

pub use fmi2::description::{documentation_html, guid, model_description_xml};
pub use fmi2::state_machine::State;
pub use fmi2::{description, ffi, fmu_state, instance, state_machine, types};
pub use logger::{Category, Logger};
pub use variables::{
    Causality, EnumerationType, FmiEnum, Initial, Value, Values, VarId, VarType, Variability,
    Variable, VariableTable,
};

/// Re-exported for [`export_fmi2!`]: the FMU crates need the C types without depending on libc
/// themselves.
#[doc(hidden)]
pub use libc;

use serde::{de::DeserializeOwned, Serialize};
use std::path::PathBuf;

/// `DefaultExperiment` of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// s
    pub start_time: f64,
    /// s
    pub stop_time: f64,
    /// Communication step size the model is meant for (s).
    pub step_size: f64,
    /// Relative tolerance of internal solvers, if it matters.
    pub tolerance: Option<f64>,
}

/// One file of an FMU's `resources/` folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Resource {
    /// Path below `resources/`, `/`-separated.
    pub path: &'static str,
    pub bytes: &'static [u8],
}

/// What `fmi2Instantiate` knows, handed to [`FmuModel::instantiate`].
pub struct InstantiateContext<'a> {
    pub instance_name: &'a str,
    /// The unpacked `resources/` directory, if the master gave a resource location.
    pub resources: Option<PathBuf>,
    /// For messages during instantiation.
    pub logger: &'a Logger,
}

/// Whether outputs are asked for during initialization (from start values and parameters) or
/// during the simulation (from the model's state).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Initialization,
    Simulation,
}

/// The outcome of one communication step.
#[derive(Clone, Debug, PartialEq)]
pub enum StepResult {
    Ok,
    /// The step was taken, but something is doubtful.
    Warning(String),
    /// The step could not be taken (the state is left at the start of the step); the master may
    /// retry with a smaller step or stop. Leads to StepFailed.
    Discard(String),
    /// The simulation has ended inside the step (the vehicle hit the ground, a divergence no
    /// smaller step avoids): discarded like [`Self::Discard`] (the state is left at the start
    /// of the step, StepFailed), and `fmi2GetBooleanStatus(fmi2Terminated)` is true, so a
    /// master stops there (FMI 2.0 §4.2.3).
    Terminate(String),
    /// The model cannot continue. Leads to the Error state.
    Error(String),
}

/// A model the layer can export as an FMI 2.0 co-simulation FMU.
///
/// The layer owns time, the state machine and the value store ([`Values`], indexed by the
/// variable table); the model owns its physical state. The model's struct is cloned for
/// `fmi2GetFMUstate` and serialized with postcard for `fmi2SerializeFMUstate`, so everything it
/// needs to continue bit-identically must be in it.
pub trait FmuModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// `CoSimulation/@modelIdentifier`, also the name of the shared library.
    const MODEL_IDENTIFIER: &'static str;
    /// `fmiModelDescription/@modelName`.
    const MODEL_NAME: &'static str;
    /// `fmiModelDescription/@description`: one sentence.
    const DESCRIPTION: &'static str;
    /// An HTML fragment for `documentation/index.html`: what the model is and the paper it
    /// implements. (The variable table is appended by [`documentation_html`].)
    const DOCUMENTATION: &'static str;

    /// The files of the FMU's `resources/` folder, which the packager writes and the model may
    /// read at instantiation ([`InstantiateContext::resources`]). Default: none.
    const RESOURCES: &'static [Resource] = &[];

    /// The variable table, built once (a `OnceLock` of immutable data is fine).
    fn variables() -> &'static VariableTable;

    /// `DefaultExperiment`.
    fn default_experiment() -> DefaultExperiment;

    /// The GUID, [`description::guid`], which `fmi2Instantiate` checks. Computing it renders
    /// the whole model description, so models cache it: [`cached_guid!`] is the body that does
    /// (an immutable value computed once per model, like [`Self::variables`]).
    fn guid() -> String {
        description::guid::<Self>()
    }

    /// Creates the model (e.g. loads data from the resources). `Err` makes `fmi2Instantiate`
    /// return NULL, with the message logged.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String>;

    /// `fmi2EnterInitializationMode`: parameters and inputs have their start values or what the
    /// master set in Instantiated.
    fn enter_initialization(
        &mut self,
        _t: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), String> {
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: fix the initial state from the final parameters and inputs.
    fn exit_initialization(&mut self, t: f64, values: &Values, log: &Logger) -> Result<(), String>;

    /// Writes the outputs (and other calculated variables) into `values`. Called lazily, before
    /// a `fmi2Get*` when something changed (a step, a set input): in
    /// [`Phase::Initialization`] from parameters and inputs (outputs with initial=calculated are
    /// read there), in [`Phase::Simulation`] from the state at time `t` and the current inputs.
    fn calculate_outputs(&mut self, phase: Phase, t: f64, values: &mut Values);

    /// A partial [`Self::calculate_outputs`] for a get of the value references `vrs` alone,
    /// for models that can bring those up to date for much less than all of them (the plant's
    /// initial airspeed and attitude are its initial condition, its initial loads need the
    /// warm-up). Returns whether it did; the other calculated variables then stay stale and
    /// the next get asks again. Default: never.
    fn calculate_only(
        &mut self,
        _phase: Phase,
        _t: f64,
        _values: &mut Values,
        _vrs: &[u32],
    ) -> bool {
        false
    }

    /// Advances the model from `t` to `t + h` with the inputs in `values`. `t` is the
    /// instance's time, the same `t` the outputs since the last step were calculated at (the
    /// master's communication point agrees with it within the layer's tolerance).
    fn do_step(&mut self, t: f64, h: f64, values: &Values, log: &Logger) -> StepResult;

    /// What [`Self::restore`] needs to undo a step ending in [`StepResult::Discard`] or
    /// [`StepResult::Terminate`]: taken
    /// before every `fmi2DoStep`, so it should be the part of the model a step changes, not
    /// the fixed data (a clone of the whole model is always correct, but a model with large
    /// fixed data pays for it on every step).
    type Checkpoint: Send;

    /// The checkpoint of the model as it is now (before a step).
    fn checkpoint(&self) -> Self::Checkpoint;

    /// Puts the model back to `checkpoint` after a discarded step: afterwards it must behave
    /// exactly as before the step (the next step, `fmi2GetFMUstate`, outputs).
    fn restore(&mut self, checkpoint: Self::Checkpoint);
}

/// Body of [`FmuModel::guid`] that computes the GUID once, in a `static` of the calling
/// (non-generic) impl: `fn guid() -> String { crate::cached_guid!() }`.
#[macro_export]
macro_rules! cached_guid {
    () => {{
        static GUID: std::sync::OnceLock<String> = std::sync::OnceLock::new();
        GUID.get_or_init($crate::fmi2::description::guid::<Self>)
            .clone()
    }};
}

#[cfg(test)]
mod c_logger;
