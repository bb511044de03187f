//! The C entry points, generic over the model. [`export_fmi2!`](crate::export_fmi2) defines the
//! 34 `#[no_mangle]` functions of a cdylib as one-line forwards to these.
//!
//! Every function with a component:
//! 1. checks the component pointer (non-null, aligned, carries our magic number and the tag of
//!    this model) and returns `fmi2Error` if not: there is no logger to tell;
//! 2. checks the state mask ([`Call::allowed`](super::state_machine::Call::allowed)); a call
//!    in the wrong state is logged with the function name and the state and returns
//!    `fmi2Error`;
//! 3. checks every pointer argument for NULL before reading it;
//! 4. runs the body inside `catch_unwind`: a panic becomes `fmi2Fatal`, is logged with its
//!    message, and puts the instance in the Fatal state. Nothing unwinds into C;
//! 5. moves the instance to the Error state whenever it returns `fmi2Error` (FMI 2.0 §2.1.3),
//!    with values and model unchanged: only Reset, SetFMUstate, FreeInstance, SetDebugLogging,
//!    the getters and the FMU-state functions are allowed there.
//!
//! Steps 1, 2, 4 and 5 are `with` of `guard.rs`; the entry points are grouped by what they
//! do: `lifecycle.rs` (instantiate, free, setup, initialization, terminate, reset, debug
//! logging), `values.rs` (get and set), `states.rs` (FMU states), `stepping.rs` (step, status
//! queries, unsupported functions).

mod guard;
mod lifecycle;
mod states;
mod stepping;
mod values;

pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, free_instance, get_types_platform,
    get_version, instantiate, reset, set_debug_logging, setup_experiment, terminate,
};
pub use states::{
    de_serialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use stepping::{
    do_step, get_boolean_status, get_integer_status, get_real_status, get_status,
    get_string_status, unsupported,
};
pub use values::{
    get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string,
};
