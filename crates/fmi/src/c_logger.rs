//! A real C master's logger for the unit tests: the test kit's variadic C logger and its
//! message recorder (`animalopter_test_kit::c_logger`, the one source for every test master),
//! with the statuses read back as [`fmi2Status`]. It formats with `vsnprintf`, exactly as a
//! master does, so a message that reached it as a format string would be mangled (or crash on
//! `%n`): the tests see what a master would show.

use super::logger::CLoggerFn;
use super::types::{fmi2ComponentEnvironment, fmi2Status};
use animalopter_test_kit::c_logger::{self as kit, Recorder};
use std::ffi::c_void;

/// One message: (status, category, formatted message).
pub type Record = (fmi2Status, String, String);

/// The recorder a test instance logs to, at a fixed address.
pub struct CapturingEnv {
    recorder: Box<Recorder>,
}

impl CapturingEnv {
    pub fn new() -> Self {
        CapturingEnv {
            recorder: Recorder::new(true),
        }
    }

    /// The `componentEnvironment` pointer.
    pub fn env(&self) -> fmi2ComponentEnvironment {
        self.recorder.env()
    }

    /// The messages so far.
    pub fn borrow(&self) -> Vec<Record> {
        self.recorder
            .records
            .borrow()
            .iter()
            .map(|r| (status(r.status), r.category.clone(), r.message.clone()))
            .collect()
    }

    /// Forgets the messages so far.
    pub fn clear(&self) {
        self.recorder.records.borrow_mut().clear();
    }
}

/// The fmi2Status of the C int the logger received (FMI 2.0's numbering).
fn status(s: i32) -> fmi2Status {
    use fmi2Status::*;
    [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal]
        .into_iter()
        .find(|&x| x as i32 == s)
        .unwrap_or(fmi2Pending)
}

/// The compiled C logger (built once per test process).
pub fn logger() -> CLoggerFn {
    // SAFETY: the address of `animalopter_test_logger`, defined in C with exactly this signature.
    unsafe { std::mem::transmute::<*const c_void, CLoggerFn>(kit::address()) }
}
