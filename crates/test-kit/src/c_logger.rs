//! The test masters' FMI logger, `c_logger.c` next to this file, built and loaded once per
//! process. fmi2CallbackLogger is a C variadic function and stable Rust cannot define one
//! (`c_variadic` is unstable); calling a non-variadic Rust fn through a variadic pointer is
//! undefined behaviour. So the C source is compiled with the system C compiler (`$CC`, else
//! `cc`, which cargo's linker needs anyway) into a small shared library that stays loaded.
//!
//! Every test master uses it: the misuse suite over the built `.so` files, the call harness
//! [`crate::fmi_calls`] (so the fuzz targets), the FMI layer's unit tests and the valgrind
//! driver (`scripts/valgrind_driver.c` includes the C file); it knows nothing of the models.

use std::cell::{Cell, RefCell};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::OnceLock;

/// The C source (one file for every master: `scripts/valgrind_driver.c` includes it too).
pub const SOURCE: &str = include_str!("c_logger.c");

/// What the logger calls with the formatted message: `animalopter_logger_sink_t`, the first
/// member of the `repr(C)` struct that componentEnvironment points at.
pub type Sink = extern "C" fn(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// The address of `animalopter_test_logger`, a C function with fmi2CallbackLogger's
/// signature (`void (*)(void *, const char *, int, const char *, const char *, ...)`).
/// Compiled and loaded on the first call; later calls return the same address.
pub fn address() -> *const c_void {
    static LOGGER: OnceLock<usize> = OnceLock::new();
    *LOGGER.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("animalopter-c-logger-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir for the C logger");
        let (source, library) = (dir.join("c_logger.c"), dir.join("libc_logger.so"));
        std::fs::write(&source, SOURCE).expect("writing c_logger.c");
        let out = std::process::Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
            .args(["-shared", "-fPIC", "-O1", "-o"])
            .arg(&library)
            .arg(&source)
            .output()
            .expect("the tests need a C compiler (`cc`) to build the variadic FMI logger");
        assert!(
            out.status.success(),
            "compiling the C logger failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let path = CString::new(library.to_str().unwrap()).unwrap();
        // SAFETY: loading the library just built and looking up its one function.
        let f = unsafe {
            let handle = libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
            assert!(!handle.is_null(), "dlopen of the C logger failed");
            let f = libc::dlsym(handle, c"animalopter_test_logger".as_ptr());
            assert!(!f.is_null(), "dlsym of animalopter_test_logger failed");
            f
        };
        let _ = std::fs::remove_dir_all(&dir);
        f as usize
    }) as *const c_void
}

/// fmi2Error's value: messages at or above it count as errors.
const FMI2_ERROR: c_int = 3;

/// One message the logger passed on.
#[derive(Clone, Debug)]
pub struct Record {
    /// The fmi2Status of the message, as the C int the logger received.
    pub status: c_int,
    pub category: String,
    /// The formatted message.
    pub message: String,
}

/// What a test master's `componentEnvironment` points at: the sink the C logger calls first
/// (hence `repr(C)`), then what it keeps. It counts every message and the errors, keeps the
/// last error's text, and while `keep` is on every message (the fuzzer keeps none, to stay
/// fast).
#[repr(C)]
pub struct Recorder {
    sink: Sink,
    /// Messages so far.
    pub messages: Cell<usize>,
    /// Messages with status ≥ fmi2Error since [`Self::take_errors`].
    pub errors: Cell<usize>,
    /// The last error's message.
    pub last_error: RefCell<String>,
    /// Whether to keep every message in `records`.
    pub keep: Cell<bool>,
    pub records: RefCell<Vec<Record>>,
}

impl Recorder {
    /// A recorder at a fixed address, keeping every message if `keep`.
    pub fn new(keep: bool) -> Box<Recorder> {
        Box::new(Recorder {
            sink: record,
            messages: Cell::new(0),
            errors: Cell::new(0),
            last_error: RefCell::default(),
            keep: Cell::new(keep),
            records: RefCell::default(),
        })
    }

    /// The `componentEnvironment` pointer for the C logger.
    pub fn env(&self) -> *mut c_void {
        self as *const Recorder as *mut c_void
    }

    /// The errors since the last call.
    pub fn take_errors(&self) -> usize {
        self.errors.replace(0)
    }

    /// The kept messages, emptying the list.
    pub fn take_records(&self) -> Vec<Record> {
        std::mem::take(&mut *self.records.borrow_mut())
    }
}

/// The sink of a [`Recorder`]. Nothing in it may panic (it runs inside the C logger, called
/// from the FMU): a borrow in use is skipped rather than taken.
extern "C" fn record(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is a Recorder a test master passed as componentEnvironment; the strings are
    // the C logger's NUL-terminated buffers, valid for this call.
    let rec = unsafe { &*(env as *const Recorder) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    rec.messages.set(rec.messages.get() + 1);
    if rec.keep.get() {
        if let Ok(mut records) = rec.records.try_borrow_mut() {
            records.push(Record {
                status,
                category: text(category),
                message: text(message),
            });
        }
    }
    if status >= FMI2_ERROR {
        rec.errors.set(rec.errors.get() + 1);
        if let Ok(mut last) = rec.last_error.try_borrow_mut() {
            *last = text(message);
        }
    }
}
