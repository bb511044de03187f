//! The reference data of `tests/reference/` (see its README): results of PteraSoftware,
//! Theodorsen/Garrick, NeuralFoil/XFOIL and SHARPy that the physics tests compare against.

use std::path::PathBuf;

/// The folder `tests/reference` of this repository.
pub fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference")
}
