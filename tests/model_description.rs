//! The committed model descriptions are what the code generates: `modelDescription.xml` at the
//! repository root is the plant's, `fmus/nid-controller/modelDescription.xml` the controller's.
//! After an intended interface change, regenerate them with
//! `ANIMALOPTER_BLESS=1 cargo test --test model_description` and commit the result.

use animalopter::fmi::{guid, model_description_xml};
use animalopter::models::{Controller, Plant};
use std::path::Path;

fn compare(relative: &str, generated: String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    if std::env::var_os("ANIMALOPTER_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &generated)
            .unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (generate it with ANIMALOPTER_BLESS=1)",
            path.display()
        )
    });
    assert!(
        committed == generated,
        "{} differs from the generated description; if the interface change is intended, run \
         ANIMALOPTER_BLESS=1 cargo test --test model_description",
        path.display()
    );
}

#[test]
fn plant_description_is_committed() {
    compare("modelDescription.xml", model_description_xml::<Plant>());
}

#[test]
fn controller_description_is_committed() {
    compare(
        "fmus/nid-controller/modelDescription.xml",
        model_description_xml::<Controller>(),
    );
}

#[test]
fn the_two_fmus_have_different_guids() {
    assert_ne!(guid::<Plant>(), guid::<Controller>());
}
