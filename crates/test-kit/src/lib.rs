//! What the animalopter's tests, fuzz targets and examples share, written once:
//!
//! * [`c_logger`]: the variadic C logger a real FMI master passes (compiled at run time);
//! * [`fmi_calls`]: random FMI call sequences through the generic layer's entry points, with a
//!   shadow of the FMI 2.0 state machine as the oracle (the fuzz targets and their smoke test);
//! * [`fmu_so`]: where `fmu-build` put the FMUs, and the facts of their `modelDescription.xml`
//!   the C-level tests read;
//! * [`states`]: the FMI 2.0 co-simulation state table the masters' oracles check against;
//! * [`reference`]: the reference data of `tests/reference/`, read at test time;
//! * [`resources`]: an FMU model's declared resources as a folder, as a master unpacks them;
//! * [`master`] (feature `master`): the fixed-step closed-loop master on rust-fmi.

pub mod c_logger;
pub mod fmi_calls;
pub mod fmu_so;
#[cfg(feature = "master")]
pub mod master;
pub mod reference;
pub mod resources;
pub mod states;

pub use reference::reference_dir;

use std::path::{Path, PathBuf};

/// The workspace's root folder (this crate is `crates/test-kit` below it).
pub fn workspace_root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The workspace's target folder (`$CARGO_TARGET_DIR`, else `<workspace>/target`).
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => workspace_root().join(dir),
        None => workspace_root().join("target"),
    }
}
