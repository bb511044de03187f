//! libFuzzer target: random FMI call sequences on the `Atmosphere` model through the layer's C
//! entry points. The harness (decoding, shadow state machine, checks) is the test kit's
//! `fmi_calls` (`crates/test-kit/src/fmi_calls.rs`), shared with the stable smoke test
//! `tests/fmi_fuzz_smoke.rs`.
#![no_main]

use animalopter_test_kit::fmi_calls;

use animalopter::models::Atmosphere;
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn target() -> &'static fmi_calls::Target {
    static TARGET: OnceLock<fmi_calls::Target> = OnceLock::new();
    TARGET.get_or_init(fmi_calls::atmosphere_target)
}

fuzz_target!(|data: &[u8]| {
    fmi_calls::run::<Atmosphere>(target(), data);
});
