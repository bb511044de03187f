//! The FMU-state entry points (FMI 2.0 §2.1.8): get, set and free a saved state, and its
//! serialization ([`crate::fmi2::fmu_state`] is the byte format).

use super::guard::{checked, slice, state_tag, with, SavedState, STATE_MAGIC};
use crate::fmi2::fmu_state;
use crate::fmi2::instance::{Core, Instance};
use crate::fmi2::state_machine::Call;
use crate::fmi2::types::fmi2Status::{self, *};
use crate::fmi2::types::*;
use crate::FmuModel;
use libc::size_t;
use std::ptr;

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
