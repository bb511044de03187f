//! A real C master's logger for the unit tests: the test masters' variadic C logger
//! (`animalopter_test_kit::c_logger`, the one source for every test master). It formats with `vsnprintf`, exactly as a master does, so a message
//! that reached it as a format string would be mangled (or crash on `%n`): the tests see what a
//! master would show.

use super::logger::CLoggerFn;
use crate::fmi2::types::{fmi2ComponentEnvironment, fmi2Status};
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr};

use animalopter_test_kit::c_logger as shared;

/// The messages one logger received: (status, category, formatted message).
pub type Records = RefCell<Vec<(fmi2Status, String, String)>>;

/// What `componentEnvironment` points to (`sink` first, for the C logger).
#[repr(C)]
pub struct Env {
    sink: shared::Sink,
    rust: *const Records,
}

extern "C" fn sink(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is an `Env` whose `Records` outlive the instance using it; the C strings
    // are the logger's, valid for this call.
    let records = unsafe { &*(*(env as *const Env)).rust };
    let s = |p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    let status = match status {
        0 => fmi2Status::fmi2OK,
        1 => fmi2Status::fmi2Warning,
        2 => fmi2Status::fmi2Discard,
        3 => fmi2Status::fmi2Error,
        4 => fmi2Status::fmi2Fatal,
        _ => fmi2Status::fmi2Pending,
    };
    records.borrow_mut().push((status, s(category), s(message)));
}

/// Keeps the records and the environment at fixed addresses.
pub struct CapturingEnv {
    pub records: Box<Records>,
    env: Box<Env>,
}

impl CapturingEnv {
    pub fn new() -> Self {
        let records: Box<Records> = Box::default();
        let env = Box::new(Env {
            sink,
            rust: &*records as *const Records,
        });
        CapturingEnv { records, env }
    }

    /// The `componentEnvironment` pointer.
    pub fn env(&self) -> fmi2ComponentEnvironment {
        &*self.env as *const Env as fmi2ComponentEnvironment
    }
}

impl std::ops::Deref for CapturingEnv {
    type Target = Records;
    fn deref(&self) -> &Records {
        &self.records
    }
}

/// The compiled C logger (built once per test process).
pub fn logger() -> CLoggerFn {
    // SAFETY: the address of `animalopter_test_logger`, defined in C with exactly this signature.
    unsafe { std::mem::transmute::<*const c_void, CLoggerFn>(shared::address()) }
}
