//! The C entry points, generic over the model. [`export_fmi2!`](crate::export_fmi2) defines the
//! 34 `#[no_mangle]` functions of a cdylib as one-line forwards to these.
//!
//! Every function with a component:
//! 1. checks the component pointer (non-null, aligned, carries our magic number and the tag of
//!    this model) and returns `fmi2Error` if not: there is no logger to tell;
//! 2. checks the state mask ([`Call::allowed`]); a call in the wrong state is logged with the
//!    function name and the state and returns `fmi2Error`;
//! 3. checks every pointer argument for NULL before reading it;
//! 4. runs the body inside `catch_unwind`: a panic becomes `fmi2Fatal`, is logged with its
//!    message, and puts the instance in the Fatal state. Nothing unwinds into C;
//! 5. moves the instance to the Error state whenever it returns `fmi2Error` (FMI 2.0 §2.1.3),
//!    with values and model unchanged: only Reset, SetFMUstate, FreeInstance, SetDebugLogging,
//!    the getters and the FMU-state functions are allowed there.

use super::fmu_state;
use super::hash::fnv1a64;
use super::instance::{Core, Instance};
use super::logger::Logger;
use super::state_machine::{Call, State};
use super::types::fmi2Status::{self, *};
use super::types::*;
use super::uri::file_uri_to_path;
use super::variables::{Value, VarType};
use super::FmuModel;
use libc::{c_char, size_t};
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

const INSTANCE_MAGIC: u64 = 0x414e_494d_494e_5354; // "ANIMINST"
const STATE_MAGIC: u64 = 0x414e_494d_5354_4154; // "ANIMSTAT"

/// What an `fmi2Component` points to.
#[repr(C)]
struct Handle<M: FmuModel> {
    magic: u64,
    tag: u64,
    inst: Instance<M>,
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
struct SavedState<M: FmuModel> {
    magic: u64,
    tag: u64,
    core: Core<M>,
}

/// Distinguishes the models, so that a plant component passed to a controller is refused.
/// A constant of each model (every FMI call checks it).
fn tag<M: FmuModel>() -> u64 {
    struct Tag<M>(std::marker::PhantomData<M>);
    impl<M: FmuModel> Tag<M> {
        const VALUE: u64 = fnv1a64(M::MODEL_IDENTIFIER.as_bytes());
    }
    Tag::<M>::VALUE
}

/// Distinguishes FMU states of different interfaces, even of models with the same identifier.
fn state_tag<M: FmuModel>(inst: &Instance<M>) -> u64 {
    fnv1a64(inst.guid.as_bytes())
}

/// The pointer as a `T` with our magic and tag, or `None`.
///
/// # Safety
/// `p` must be NULL or point to readable memory of at least two `u64`s (anything a master
/// passes as one of our components or states does).
unsafe fn checked<T>(p: *mut libc::c_void, magic: u64, tag: u64) -> Option<*mut T> {
    let p = p as *mut u64;
    if p.is_null() || (p as usize) % std::mem::align_of::<T>() != 0 {
        return None;
    }
    // SAFETY: non-null and aligned; the caller vouches that it is readable.
    let (m, t) = unsafe { (p.read(), p.add(1).read()) };
    (m == magic && t == tag).then_some(p as *mut T)
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Runs `body` on a checked instance in an allowed state, containing panics.
///
/// # Safety
/// `c` must be NULL or a pointer the master got from `fmi2Instantiate` of this library.
unsafe fn with<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: see the function's contract.
    let Some(h) = (unsafe { checked::<Handle<M>>(c, INSTANCE_MAGIC, tag::<M>()) }) else {
        return fmi2Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `h` is a live handle created by `instantiate`; FMI forbids concurrent calls
        // on one instance, so this is the only reference.
        let inst = unsafe { &mut (*h).inst };
        inst.trace(call.name());
        let state = inst.core.state;
        let status = if call.allowed().contains(state) {
            body(inst)
        } else {
            inst.fail(call.name(), &format!("not allowed in state {state:?}"))
        };
        // FMI 2.0 §2.1.3: after fmi2Error "the simulation cannot be continued with this FMU
        // instance" until fmi2SetFMUstate or fmi2Reset: every call that returns it, for any
        // reason, leads to the Error state (fmusdk does the same). The values and the model
        // are left as they were, so a saved state or Reset recovers.
        if status == fmi2Error && inst.core.state != State::Fatal {
            inst.core.state = State::Error;
        }
        status
    }));
    result.unwrap_or_else(|payload| {
        // SAFETY: as above; the panicking borrow has ended.
        let inst = unsafe { &mut (*h).inst };
        inst.core.state = State::Fatal;
        let msg = format!(
            "{}: internal error (panic): {}",
            call.name(),
            panic_message(&*payload)
        );
        let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.status(fmi2Fatal, &msg)));
        fmi2Fatal
    })
}

/// A NUL-terminated UTF-8 string from C.
///
/// # Safety
/// `p` must be NULL or a valid C string.
unsafe fn c_str<'a>(p: fmi2String) -> Option<Result<&'a str, std::str::Utf8Error>> {
    // SAFETY: non-null and, by contract, NUL-terminated.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_str())
}

/// A slice from a C array of `n` elements, or `Err` if it is NULL while `n > 0`.
///
/// # Safety
/// Non-null `p` must point to `n` readable `T`s.
unsafe fn slice<'a, T>(p: *const T, n: size_t) -> Result<&'a [T], ()> {
    match (p.is_null(), n) {
        (_, 0) => Ok(&[]),
        (true, _) => Err(()),
        // SAFETY: by contract.
        (false, n) => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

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

/// The common body of the `fmi2Get*` functions: reads `n` values of base type `ty` and writes
/// them with `write` into the master's array.
///
/// # Safety
/// FMI 2.0 pointer contract: `vr` and `out` point to `n` elements.
unsafe fn get_values<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    n: size_t,
    out: *mut T,
    ty: VarType,
    convert: impl Fn(&Value) -> T,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            if n == 0 {
                return fmi2OK;
            }
            let (Ok(vrs), false) = (slice(vr, n), out.is_null()) else {
                return inst.fail(call.name(), "vr or value is NULL");
            };
            // `out` holds n values by contract, and i < n.
            inst.get_each(call.name(), vrs, ty, |i, v| out.add(i).write(convert(v)))
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_values::<M, _>(c, Call::GetReal, vr, n, value, VarType::Real, |v| match v {
            Value::Real(x) => *x,
            _ => unreachable!("resolved as Real"),
        })
    }
}

/// `fmi2GetInteger` (also Enumerations).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_values::<M, _>(
            c,
            Call::GetInteger,
            vr,
            n,
            value,
            VarType::Integer,
            |v| match v {
                Value::Integer(x) => *x,
                _ => unreachable!("resolved as Integer"),
            },
        )
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_values::<M, _>(
            c,
            Call::GetBoolean,
            vr,
            n,
            value,
            VarType::Boolean,
            |v| match v {
                Value::Boolean(b) => *b as fmi2Boolean,
                _ => unreachable!("resolved as Boolean"),
            },
        )
    }
}

/// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on this instance.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::GetString, |inst| {
            if n == 0 {
                return fmi2OK;
            }
            let (Ok(vrs), false) = (slice(vr, n), value.is_null()) else {
                return inst.fail("fmi2GetString", "vr or value is NULL");
            };
            match inst.get_strings(vrs) {
                Ok(ptrs) => {
                    for (i, p) in ptrs.into_iter().enumerate() {
                        value.add(i).write(p);
                    }
                    fmi2OK
                }
                Err(s) => s,
            }
        })
    }
}

/// The common body of the `fmi2Set*` functions.
///
/// # Safety
/// FMI 2.0 pointer contract: `vr` and `input` point to `n` elements.
unsafe fn set_values<M: FmuModel, T: Copy>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    n: size_t,
    input: *const T,
    ty: VarType,
    convert: impl Fn(T) -> Result<Value, &'static str>,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            if n == 0 {
                return fmi2OK;
            }
            let (Ok(vrs), Ok(raw)) = (slice(vr, n), slice(input, n)) else {
                return inst.fail(call.name(), "vr or value is NULL");
            };
            inst.set_each(call.name(), vrs, ty, |i| convert(raw[i]))
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        set_values::<M, _>(c, Call::SetReal, vr, n, value, VarType::Real, |x| {
            Ok(Value::Real(x))
        })
    }
}

/// `fmi2SetInteger` (also Enumerations).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        set_values::<M, _>(c, Call::SetInteger, vr, n, value, VarType::Integer, |x| {
            Ok(Value::Integer(x))
        })
    }
}

/// `fmi2SetBoolean`: any non-zero `int` is true, as in C.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        set_values::<M, _>(c, Call::SetBoolean, vr, n, value, VarType::Boolean, |x| {
            Ok(Value::Boolean(x != FMI2_FALSE))
        })
    }
}

/// `fmi2SetString`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: by contract; each string is checked for NULL before it is read.
    unsafe {
        set_values::<M, _>(
            c,
            Call::SetString,
            vr,
            n,
            value,
            VarType::String,
            |p| match c_str(p) {
                Some(Ok(s)) => Ok(Value::String(s.to_owned())),
                Some(Err(_)) => Err("a string is not UTF-8"),
                None => Err("a string is NULL"),
            },
        )
    }
}

/// `fmi2GetFMUstate`: a boxed copy of the instance's state; an existing state in `*state` is
/// overwritten in place, as FMI allows.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::GetFMUstate, |inst| {
            if state.is_null() {
                return inst.fail("fmi2GetFMUstate", "FMUstate is NULL");
            }
            store_state(inst, "fmi2GetFMUstate", state, inst.core.clone())
        })
    }
}

/// Puts `core` into `*state`: in place if it already holds one of our states, else new.
///
/// # Safety
/// `state` is non-null and writable; `*state` is NULL or a state of this library.
unsafe fn store_state<M: FmuModel>(
    inst: &Instance<M>,
    func: &str,
    state: *mut fmi2FMUstate,
    core: Core<M>,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        let old = *state;
        if old.is_null() {
            *state = Box::into_raw(Box::new(SavedState {
                magic: STATE_MAGIC,
                tag: state_tag(inst),
                core,
            })) as fmi2FMUstate;
            return fmi2OK;
        }
        match checked::<SavedState<M>>(old, STATE_MAGIC, state_tag(inst)) {
            Some(s) => {
                (*s).core = core;
                fmi2OK
            }
            None => inst.fail(func, "*FMUstate is neither NULL nor a state of this FMU"),
        }
    }
}

/// A reference to one of our states, or a logged error.
///
/// # Safety
/// `state` is NULL or a pointer the master got from this library.
unsafe fn saved<'a, M: FmuModel>(
    inst: &Instance<M>,
    func: &str,
    state: fmi2FMUstate,
) -> Result<&'a mut SavedState<M>, fmi2Status> {
    // SAFETY: by contract.
    match unsafe { checked::<SavedState<M>>(state, STATE_MAGIC, state_tag(inst)) } {
        // SAFETY: a live state created by this library.
        Some(s) => Ok(unsafe { &mut *s }),
        None => Err(inst.fail(func, "FMUstate is NULL or not a state of this FMU")),
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::SetFMUstate, |inst| {
            match saved::<M>(inst, "fmi2SetFMUstate", state) {
                Ok(s) => {
                    inst.core = s.core.clone();
                    fmi2OK
                }
                Err(e) => e,
            }
        })
    }
}

/// `fmi2FreeFMUstate`: `*state` = NULL is a no-op, as FMI says.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::FreeFMUstate, |inst| {
            if state.is_null() {
                return inst.fail("fmi2FreeFMUstate", "FMUstate is NULL");
            }
            if (*state).is_null() {
                return fmi2OK;
            }
            match saved::<M>(inst, "fmi2FreeFMUstate", *state) {
                Ok(s) => {
                    s.magic = 0;
                    drop(Box::from_raw(s as *mut SavedState<M>));
                    *state = ptr::null_mut();
                    fmi2OK
                }
                Err(e) => e,
            }
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::SerializedFMUstateSize, |inst| {
            let f = "fmi2SerializedFMUstateSize";
            if size.is_null() {
                return inst.fail(f, "size is NULL");
            }
            let s = match saved::<M>(inst, f, state) {
                Ok(s) => s,
                Err(e) => return e,
            };
            match fmu_state::serialize(&s.core, &inst.guid) {
                Ok(bytes) => {
                    *size = bytes.len();
                    fmi2OK
                }
                Err(e) => inst.fail(f, &e),
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// FMI 2.0 pointer contract: `bytes` has room for `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::SerializeFMUstate, |inst| {
            let f = "fmi2SerializeFMUstate";
            if bytes.is_null() {
                return inst.fail(f, "serializedState is NULL");
            }
            let s = match saved::<M>(inst, f, state) {
                Ok(s) => s,
                Err(e) => return e,
            };
            match fmu_state::serialize(&s.core, &inst.guid) {
                Ok(data) if data.len() <= size => {
                    ptr::copy_nonoverlapping(data.as_ptr(), bytes as *mut u8, data.len());
                    fmi2OK
                }
                Ok(data) => inst.fail(
                    f,
                    &format!(
                        "size {size} is less than the {} bytes the state needs",
                        data.len()
                    ),
                ),
                Err(e) => inst.fail(f, &e),
            }
        })
    }
}

/// `fmi2DeSerializeFMUstate`: foreign, truncated or corrupt bytes are refused with a logged
/// reason; the instance itself is never touched.
///
/// # Safety
/// FMI 2.0 pointer contract: `bytes` holds `size` readable bytes.
pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: size_t,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::DeSerializeFMUstate, |inst| {
            let f = "fmi2DeSerializeFMUstate";
            let (Ok(data), false) = (slice(bytes as *const u8, size), state.is_null()) else {
                return inst.fail(f, "serializedState or FMUstate is NULL");
            };
            match fmu_state::deserialize::<M>(data, &inst.guid) {
                Ok(core) => store_state(inst, f, state, core),
                Err(e) => inst.fail(f, &e),
            }
        })
    }
}

/// A function this FMU declares unsupported (`providesDirectionalDerivative="false"`, no
/// input/output derivatives, no asynchronous steps): `fmi2Error` with the reason.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn unsupported<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    reason: &'static str,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            inst.fail(call.name(), &format!("not supported: {reason}"))
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { with::<M>(c, Call::DoStep, |inst| inst.do_step(t, h)) }
}

/// The common body of the `fmi2Get*Status` functions; `answer` returns the value for the
/// kinds this FMU knows, `None` for the others. A defined kind this FMU cannot give returns
/// `fmi2Discard` (FMI 2.0 §4.2.3: "If a status is required which cannot be retrieved by the
/// slave it returns fmi2Discard"); a kind outside the enumeration is an `fmi2Error`.
///
/// # Safety
/// FMI 2.0 pointer contract.
unsafe fn get_status_of<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            if value.is_null() {
                return inst.fail(call.name(), "value is NULL");
            }
            if !(FMI2_DO_STEP_STATUS..=FMI2_TERMINATED).contains(&kind) {
                return inst.fail(call.name(), &format!("{kind} is not an fmi2StatusKind"));
            }
            match answer(inst, kind) {
                Some(v) => {
                    value.write(v);
                    fmi2OK
                }
                None => {
                    inst.logger.status(
                        fmi2Discard,
                        &format!(
                            "{}: status kind {kind} is not available from this FMU (it never runs a step asynchronously)",
                            call.name()
                        ),
                    );
                    fmi2Discard
                }
            }
        })
    }
}

/// `fmi2GetStatus`: no kind applies (only asynchronous steps have a do-step status).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { get_status_of::<M, _>(c, Call::GetStatus, kind, value, |_, _| None) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_status_of::<M, _>(c, Call::GetRealStatus, kind, value, |inst, k| {
            (k == FMI2_LAST_SUCCESSFUL_TIME).then_some(inst.core.last_successful_time)
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status kind exists in FMI 2.0.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { get_status_of::<M, _>(c, Call::GetIntegerStatus, kind, value, |_, _| None) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is true after a step the model ended the
/// simulation in ([`crate::StepResult::Terminate`]: a ground impact, a divergence), so the
/// master stops at `fmi2LastSuccessfulTime`; false otherwise (a plain discard can be retried
/// with a smaller step).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_status_of::<M, _>(c, Call::GetBooleanStatus, kind, value, |inst, k| {
            (k == FMI2_TERMINATED).then_some(if inst.core.terminated {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            })
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` only exists for asynchronous steps.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { get_status_of::<M, _>(c, Call::GetStringStatus, kind, value, |_, _| None) }
}

/// Defines the 34 FMI 2.0 co-simulation functions of a cdylib for the model type given, and
/// nothing else. Invoke once in the FMU's crate, with the model's full path:
/// `animalopter_fmi::export_fmi2!(crate::Plant);`
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use $crate::ffi as f;
            use $crate::state_machine::Call;
            use $crate::types::*;
            use $crate::libc::size_t;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                f::get_types_platform()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> fmi2String {
                f::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: size_t,
                cats: *const fmi2String,
            ) -> fmi2Status {
                unsafe { f::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                fns: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { f::instantiate::<M>(name, ty, guid, res, fns, visible, logging) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { f::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_def: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_def: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe { f::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { f::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { f::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { f::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { f::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { f::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { f::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: size_t,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { f::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut size_t,
            ) -> fmi2Status {
                unsafe { f::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                size: size_t,
            ) -> fmi2Status {
                unsafe { f::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                size: size_t,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::de_serialize_fmu_state::<M>(c, b, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: size_t,
                _k: *const fmi2ValueReference,
                _nk: size_t,
                _dk: *const fmi2Real,
                _du: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    f::unsupported::<M>(
                        c,
                        Call::GetDirectionalDerivative,
                        "providesDirectionalDerivative is false",
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: size_t,
                _o: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    f::unsupported::<M>(
                        c,
                        Call::SetRealInputDerivatives,
                        "canInterpolateInputs is false (maxOutputDerivativeOrder 0)",
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: size_t,
                _o: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    f::unsupported::<M>(
                        c,
                        Call::GetRealOutputDerivatives,
                        "maxOutputDerivativeOrder is 0",
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::do_step::<M>(c, t, h, no_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe {
                    f::unsupported::<M>(c, Call::CancelStep, "steps never run asynchronously")
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { f::get_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::get_integer_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::get_boolean_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { f::get_string_status::<M>(c, k, v) }
            }
        }
    };
}
