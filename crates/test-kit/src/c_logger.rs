//! The test masters' FMI logger, `c_logger.c` next to this file, built and loaded once per
//! process. fmi2CallbackLogger is a C variadic function and stable Rust cannot define one
//! (`c_variadic` is unstable); calling a non-variadic Rust fn through a variadic pointer is
//! undefined behaviour. So the C source is compiled with the system C compiler (`$CC`, else
//! `cc`, which cargo's linker needs anyway) into a small shared library that stays loaded.
//!
//! Every test master uses it: the misuse suite over the built `.so` files, the call harness
//! [`crate::fmi_calls`] (so the fuzz targets), the FMI layer's unit tests and the valgrind
//! driver (`scripts/valgrind_driver.c` includes the C file); it knows nothing of the models.

use std::ffi::{c_char, c_int, c_void, CString};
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
