//! The entry points of an instance's life: the platform and version queries,
//! `fmi2Instantiate` and `fmi2FreeInstance`, debug logging, and the calls that move it through
//! the states (setup, initialization, terminate, reset).

use super::guard::{c_str, checked, panic_message, slice, tag, with, Handle, INSTANCE_MAGIC};
use crate::fmi2::instance::Instance;
use crate::fmi2::state_machine::Call;
use crate::fmi2::types::fmi2Status::{self, *};
use crate::fmi2::types::*;
use crate::logger::Logger;
use crate::uri::file_uri_to_path;
use crate::FmuModel;
use libc::{c_char, size_t};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: NULL on a wrong GUID, a wrong fmuType, missing callbacks or instance
/// name, a malformed resource location, or a model that refuses to start; the reason is
/// logged whenever there is a logger.
///
/// # Safety
/// Pointer arguments must be NULL or valid as FMI 2.0 defines them.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return ptr::null_mut();
    }
    // SAFETY: non-null; the master passes a valid struct.
    let functions = unsafe { *functions };
    let Some(logger_fn) = functions.logger else {
        return ptr::null_mut();
    };
    let env = functions.componentEnvironment;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: C strings from the master.
        let name = match unsafe { c_str(instance_name) } {
            Some(Ok(n)) => n,
            Some(Err(_)) => {
                Logger::to_c(logger_fn, env, "?", true)
                    .error("fmi2Instantiate: instanceName is not UTF-8");
                return ptr::null_mut();
            }
            None => {
                Logger::to_c(logger_fn, env, "", true)
                    .error("fmi2Instantiate: instanceName is NULL");
                return ptr::null_mut();
            }
        };
        let logger = Logger::to_c(logger_fn, env, name, logging_on != FMI2_FALSE);
        let fail = |msg: String| {
            logger.error(&format!("fmi2Instantiate: {msg}"));
            ptr::null_mut()
        };
        if fmu_type != FMI2_CO_SIMULATION {
            return fail(format!(
                "{} is a co-simulation FMU only; fmuType {fmu_type} was requested",
                M::MODEL_IDENTIFIER
            ));
        }
        let guid = M::guid();
        // SAFETY: C string from the master.
        match unsafe { c_str(fmu_guid) } {
            Some(Ok(g)) if g == guid => {}
            Some(Ok(g)) => return fail(format!("GUID {g} does not match this FMU's {guid}")),
            _ => {
                return fail(format!(
                    "fmuGUID is NULL or not UTF-8; this FMU's is {guid}"
                ))
            }
        }
        // SAFETY: C string from the master.
        let resources = match unsafe { c_str(resource_location) } {
            None => None,
            Some(Ok("")) => None,
            Some(Ok(uri)) => match file_uri_to_path(uri) {
                Ok(p) => Some(p),
                Err(e) => return fail(e),
            },
            Some(Err(_)) => return fail("fmuResourceLocation is not UTF-8".into()),
        };
        match Instance::<M>::new(logger, guid, resources) {
            Ok(inst) => Box::into_raw(Box::new(Handle {
                magic: INSTANCE_MAGIC,
                tag: tag::<M>(),
                inst,
            })) as fmi2Component,
            Err((logger, e)) => {
                logger.error(&format!("fmi2Instantiate: {e}"));
                ptr::null_mut()
            }
        }
    }));
    result.unwrap_or_else(|payload| {
        let msg = format!(
            "fmi2Instantiate: internal error (panic): {}",
            panic_message(&*payload)
        );
        let _ = catch_unwind(|| Logger::to_c(logger_fn, env, "?", true).status(fmi2Fatal, &msg));
        ptr::null_mut()
    })
}

/// `fmi2FreeInstance`. Also frees an instance in the Fatal state (the call is logged as out of
/// sequence): its memory is intact, and refusing would only leak it.
///
/// # Safety
/// `c` must be NULL or a component of this library that has not been freed.
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    // SAFETY: by contract.
    let Some(h) = (unsafe { checked::<Handle<M>>(c, INSTANCE_MAGIC, tag::<M>()) }) else {
        return;
    };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a live handle from `instantiate`, given up by the master now.
        let state = unsafe { &(*h).inst.core.state };
        if !Call::FreeInstance.allowed().contains(*state) {
            // SAFETY: as above.
            unsafe { &(*h).inst }.fail(
                "fmi2FreeInstance",
                &format!("called in state {state:?}; freeing anyway"),
            );
        }
        // SAFETY: as above; the magic is cleared first so that a second free is refused
        // rather than freeing twice (as long as the memory was not reused).
        unsafe {
            (*h).magic = 0;
            drop(Box::from_raw(h));
        }
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::SetDebugLogging, |inst| {
            let Ok(ptrs) = slice(categories, n) else {
                return inst.fail("fmi2SetDebugLogging", "categories is NULL");
            };
            let mut names = Vec::with_capacity(n);
            for &p in ptrs {
                match c_str(p) {
                    Some(Ok(s)) => names.push(s),
                    _ => {
                        return inst.fail("fmi2SetDebugLogging", "a category is NULL or not UTF-8")
                    }
                }
            }
            inst.set_debug_logging(on != FMI2_FALSE, &names)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let tol = (tolerance_defined != FMI2_FALSE).then_some(tolerance);
    let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::SetupExperiment, |inst| {
            inst.setup_experiment(tol, start_time, stop)
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(
            c,
            Call::EnterInitializationMode,
            Instance::enter_initialization,
        )
    }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(
            c,
            Call::ExitInitializationMode,
            Instance::exit_initialization,
        )
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { with::<M>(c, Call::Terminate, Instance::terminate) }
}

/// `fmi2Reset`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { with::<M>(c, Call::Reset, Instance::reset) }
}
