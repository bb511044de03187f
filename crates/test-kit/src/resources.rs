//! An FMU model's resources ([`FmuModel::RESOURCES`]) written out as the folder a master
//! unpacks, so that tests instantiate the models in-process exactly as from the `.fmu`.

use animalopter_fmi::FmuModel;
use std::path::PathBuf;

/// `<target>/test-resources/<modelIdentifier>/resources`, holding exactly `M::RESOURCES`.
/// Written when missing or different; safe for test processes running at the same time (each
/// file is written to a private name, then renamed into place).
pub fn dir<M: FmuModel>() -> PathBuf {
    let dir = super::target_dir()
        .join("test-resources")
        .join(M::MODEL_IDENTIFIER)
        .join("resources");
    std::fs::create_dir_all(&dir).expect("create the test resources folder");
    for resource in M::RESOURCES {
        let path = dir.join(resource.path);
        if std::fs::read(&path).ok().as_deref() == Some(resource.bytes) {
            continue;
        }
        // Private to this thread: tests of one process may write the same resource at once.
        let private = dir.join(format!(
            ".{}.{}.{:?}",
            resource.path,
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::write(&private, resource.bytes).expect("write a test resource");
        std::fs::rename(&private, &path).expect("move a test resource into place");
    }
    dir
}

/// [`dir`] as the `fmuResourceLocation` URI a master passes to `fmi2Instantiate`.
pub fn uri<M: FmuModel>() -> String {
    file_uri(&dir::<M>())
}

/// A `file://` URI of a folder, with `%` and space percent-encoded (RFC 3986), as masters
/// write them.
pub fn file_uri(dir: &std::path::Path) -> String {
    let path = dir
        .to_string_lossy()
        .replace('%', "%25")
        .replace(' ', "%20");
    format!("file://{path}")
}
