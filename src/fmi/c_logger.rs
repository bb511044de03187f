//! A real C master's logger for the tests: variadic, `printf`-like, compiled from C at test time.
//!
//! Stable Rust cannot define a variadic function, and calling a non-variadic one through a
//! variadic pointer is undefined behaviour, so the tests compile these few lines of C with the
//! system C compiler (the one cargo links with) into a small shared library and `dlopen` it. The
//! C logger formats with `vsnprintf`, exactly as a master does, so a message that reached it as
//! a format string would be mangled (or crash on `%n`): the tests see what a master would show.

use super::logger::CLoggerFn;
use super::types::{fmi2ComponentEnvironment, fmi2Status};
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::path::PathBuf;
use std::sync::OnceLock;

const SOURCE: &str = r#"
#include <stdarg.h>
#include <stdio.h>
typedef void (*sink_t)(void *rust, int status, const char *category, const char *message);
struct env { sink_t sink; void *rust; };
void test_logger(void *env, const char *name, int status, const char *category, const char *fmt, ...) {
    char buf[16384];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    struct env *e = env;
    e->sink(e->rust, status, category, buf);
}
"#;

/// The messages one logger received: (status, category, formatted message).
pub type Records = RefCell<Vec<(fmi2Status, String, String)>>;

/// What `componentEnvironment` points to.
#[repr(C)]
pub struct Env {
    sink: unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char),
    rust: *const Records,
}

unsafe extern "C" fn sink(
    rust: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `rust` is the `Records` of an `Env` that outlives the instance using it; the C
    // strings are the logger's, valid for this call.
    let records = unsafe { &*(rust as *const Records) };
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
    static LIB: OnceLock<usize> = OnceLock::new();
    let f = *LIB.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("animalopter-c-logger-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let (c, so): (PathBuf, PathBuf) = (dir.join("logger.c"), dir.join("liblogger.so"));
        std::fs::write(&c, SOURCE).expect("write logger.c");
        let out = std::process::Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
            .args(["-shared", "-fPIC", "-O1", "-o"])
            .arg(&so)
            .arg(&c)
            .output()
            .expect("the tests need a C compiler (cc) to build a variadic logger");
        assert!(
            out.status.success(),
            "cc failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let path = std::ffi::CString::new(so.to_str().unwrap()).unwrap();
        // SAFETY: loading a library we just built; the symbol has the logger's C signature.
        unsafe {
            let h = libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
            assert!(!h.is_null(), "dlopen failed");
            let sym = libc::dlsym(h, c"test_logger".as_ptr());
            assert!(!sym.is_null(), "dlsym failed");
            let _ = std::fs::remove_dir_all(&dir);
            sym as usize
        }
    });
    // SAFETY: `f` is the address of `test_logger`, defined in C with exactly this signature.
    unsafe { std::mem::transmute::<usize, CLoggerFn>(f) }
}
