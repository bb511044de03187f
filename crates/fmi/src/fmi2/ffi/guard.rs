//! The machinery every C entry point runs through: the handles behind `fmi2Component` and
//! `fmi2FMUstate` (magic number and model tag), the pointer checks, the state mask and panic
//! containment ([`with`]), and the conversions of C strings and arrays.

use crate::fmi2::instance::{Core, Instance};
use crate::fmi2::state_machine::{Call, State};
use crate::fmi2::types::fmi2Status::{self, *};
use crate::fmi2::types::*;
use crate::hash::fnv1a64;
use crate::FmuModel;
use libc::size_t;
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

pub(super) const INSTANCE_MAGIC: u64 = 0x414e_494d_494e_5354; // "ANIMINST"
pub(super) const STATE_MAGIC: u64 = 0x414e_494d_5354_4154; // "ANIMSTAT"

/// What an `fmi2Component` points to.
#[repr(C)]
pub(super) struct Handle<M: FmuModel> {
    pub(super) magic: u64,
    pub(super) tag: u64,
    pub(super) inst: Instance<M>,
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
pub(super) struct SavedState<M: FmuModel> {
    pub(super) magic: u64,
    pub(super) tag: u64,
    pub(super) core: Core<M>,
}

/// Distinguishes the models, so that a plant component passed to a controller is refused.
/// A constant of each model (every FMI call checks it).
pub(super) fn tag<M: FmuModel>() -> u64 {
    struct Tag<M>(std::marker::PhantomData<M>);
    impl<M: FmuModel> Tag<M> {
        const VALUE: u64 = fnv1a64(M::MODEL_IDENTIFIER.as_bytes());
    }
    Tag::<M>::VALUE
}

/// Distinguishes FMU states of different interfaces, even of models with the same identifier.
pub(super) fn state_tag<M: FmuModel>(inst: &Instance<M>) -> u64 {
    fnv1a64(inst.guid.as_bytes())
}

/// The pointer as a `T` with our magic and tag, or `None`.
///
/// # Safety
/// `p` must be NULL or point to readable memory of at least two `u64`s (anything a master
/// passes as one of our components or states does).
pub(super) unsafe fn checked<T>(p: *mut libc::c_void, magic: u64, tag: u64) -> Option<*mut T> {
    let p = p as *mut u64;
    if p.is_null() || (p as usize) % std::mem::align_of::<T>() != 0 {
        return None;
    }
    // SAFETY: non-null and aligned; the caller vouches that it is readable.
    let (m, t) = unsafe { (p.read(), p.add(1).read()) };
    (m == magic && t == tag).then_some(p as *mut T)
}

pub(super) fn panic_message(payload: &(dyn Any + Send)) -> String {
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
pub(super) unsafe fn with<M: FmuModel>(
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
pub(super) unsafe fn c_str<'a>(p: fmi2String) -> Option<Result<&'a str, std::str::Utf8Error>> {
    // SAFETY: non-null and, by contract, NUL-terminated.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_str())
}

/// A slice from a C array of `n` elements, or `Err` if it is NULL while `n > 0`.
///
/// # Safety
/// Non-null `p` must point to `n` readable `T`s.
pub(super) unsafe fn slice<'a, T>(p: *const T, n: size_t) -> Result<&'a [T], ()> {
    match (p.is_null(), n) {
        (_, 0) => Ok(&[]),
        (true, _) => Err(()),
        // SAFETY: by contract.
        (false, n) => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}
