//! Where the shared reference data are: `../shared/reference` beside the checkout (as in CI),
//! else the workplace's `/work/shared/reference`.

use std::path::PathBuf;

/// The reference data directory (`shared/reference`, read-only).
pub fn reference_dir() -> PathBuf {
    let local = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference");
    if local.exists() {
        local
    } else {
        PathBuf::from("/work/shared/reference")
    }
}
