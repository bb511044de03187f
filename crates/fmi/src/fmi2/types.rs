//! The FMI 2.0 C types (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`) as `#[repr(C)]` Rust
//! definitions on `libc`, for the export side only.
//!
//! Written by hand instead of using `fmi-sys`: that crate runs bindgen on every build, leaks a
//! `callback_log` symbol into the shared object and drags FMI 3 along.
#![allow(non_camel_case_types, non_snake_case)]

use libc::{c_char, c_int, c_uint, c_void, size_t};

/// An instance of the FMU, as the master sees it: opaque.
pub type fmi2Component = *mut c_void;
/// The master's context pointer, handed back to every callback.
pub type fmi2ComponentEnvironment = *mut c_void;
/// An opaque saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// A value reference: the `valueReference` attribute of a ScalarVariable.
pub type fmi2ValueReference = c_uint;
/// `double`.
pub type fmi2Real = f64;
/// `int`.
pub type fmi2Integer = c_int;
/// `int`, `fmi2True` = 1, `fmi2False` = 0.
pub type fmi2Boolean = c_int;
/// `char`.
pub type fmi2Char = c_char;
/// `const char*`, NUL terminated, UTF-8.
pub type fmi2String = *const c_char;
/// `char` used as a byte in serialized FMU states.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// The status every FMI function returns.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

/// Which interface the master asks for in `fmi2Instantiate`.
///
/// Passed by value as a C `enum`, i.e. an `int`: it is received as a raw integer so that a
/// value outside the enumeration cannot produce an invalid Rust enum.
pub type fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;

/// Which status `fmi2Get*Status` asks about (a C `enum`, received as an `int`).
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

/// The master's logger: `printf`-like and variadic. We always call it with the format `"%s"` and
/// the formatted message as the only argument, so a `%` in a message is never interpreted.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// `calloc`-like allocator of the master (ignored: `canNotUseMemoryManagementFunctions`).
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(size_t, size_t) -> *mut c_void>;
/// `free`-like deallocator of the master (ignored).
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// Completion callback for asynchronous steps (ignored: we never return `fmi2Pending`).
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`, passed by pointer to `fmi2Instantiate`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}
