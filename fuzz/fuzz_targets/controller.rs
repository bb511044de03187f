//! libFuzzer target: random FMI call sequences on the `Controller` model through the layer's C entry
//! points. The harness (decoding, shadow state machine, checks) is `tests/fmi_calls/mod.rs`,
//! shared with the stable smoke test `tests/fmi_fuzz_smoke.rs`.
#![no_main]

#[path = "../../tests/fmi_calls/mod.rs"]
mod fmi_calls;

use animalopter::models::Controller;
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn target() -> &'static fmi_calls::Target {
    static TARGET: OnceLock<fmi_calls::Target> = OnceLock::new();
    TARGET.get_or_init(|| fmi_calls::controller_target(concat!(env!("CARGO_MANIFEST_DIR"), "/..")))
}

fuzz_target!(|data: &[u8]| {
    fmi_calls::run::<Controller>(target(), data);
});
