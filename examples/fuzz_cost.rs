//! Where a fuzz input's time goes (docs/reliability.md, "Call-sequence fuzzing", cost pins): the harness of
//! `crates/test-kit/src/fmi_calls.rs` over the committed seeds and random inputs, per model, and the
//! parts of a lifecycle timed alone: the GUID, instantiation (the plant's polar load and fit),
//! initialization (the plant's warm-up, the controller's strip-theory model).
//! Run: `cargo run --release --example fuzz_cost` (no sanitizer; libFuzzer's ASan build is
//! several times slower).

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2Status::*;
use animalopter::fmi::{FmuModel, Value};
use animalopter::models::{Controller, Plant};
use fmi_calls::{file_uri, run, Master, Stats, Target};
use std::time::Instant;

fn per_call<F: FnMut()>(n: usize, mut f: F) -> f64 {
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_secs_f64() / n as f64
}

fn inputs(name: &str) -> Vec<Vec<u8>> {
    let dir = animalopter_test_kit::workspace_root()
        .join("fuzz/seeds")
        .join(name);
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| std::fs::read(e.unwrap().path()).unwrap())
        .collect();
    // Plus random byte strings (splitmix64, as the CI smoke).
    let mut s = 0x5EED_u64;
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for _ in 0..200 {
        let len = 8 + (next() % 400) as usize;
        v.push((0..len).map(|_| next() as u8).collect());
    }
    v
}

fn harness<M: FmuModel>(name: &str, target: &Target) {
    let data = inputs(name);
    let t = Instant::now();
    let (mut calls, mut steps, mut refused) = (0, 0, 0);
    for d in &data {
        let s: Stats = run::<M>(target, d);
        calls += s.calls;
        steps += s.steps_ok;
        refused += s.errors;
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{name}: {} inputs ({calls} FMI calls, {steps} steps taken, {refused} refused) in {dt:.2} s: {:.2} ms per input",
        data.len(),
        1e3 * dt / data.len() as f64
    );
}

/// Instantiates `M` with resources, sets `pins`, initializes, frees.
fn init_with<M: FmuModel>(resources: &std::ffi::CStr, pins: &[(&'static str, Value)]) {
    let mut m = Master::<M>::new(Some(resources)).unwrap();
    for (name, v) in pins {
        let st = match v {
            Value::Integer(i) => m.set_integer(name, *i),
            Value::Real(x) => m.set_real(name, *x),
            other => panic!("pin {other:?}"),
        };
        assert_eq!(st, fmi2OK, "{name}");
    }
    assert_eq!(m.init(), fmi2OK, "{:?}", m.messages(fmi2Error));
}

fn main() {
    let plant_res = file_uri(&animalopter_test_kit::resources::dir::<Plant>());
    let ctrl_res = file_uri(&animalopter_test_kit::resources::dir::<Controller>());
    // `fuzz_cost harness plant|controller`: only that harness run (for a profiler).
    match (
        std::env::args().nth(1).as_deref(),
        std::env::args().nth(2).as_deref(),
    ) {
        (Some("harness"), Some("plant")) => {
            return harness::<Plant>("plant", &fmi_calls::plant_target())
        }
        (Some("harness"), Some(_)) => {
            return harness::<Controller>("controller", &fmi_calls::controller_target())
        }
        _ => {}
    }
    // `fuzz_cost init N`: only N controller initializations (for a profiler).
    if let Some(n) = std::env::args()
        .nth(2)
        .filter(|_| std::env::args().nth(1).as_deref() == Some("init"))
    {
        for _ in 0..n.parse().unwrap() {
            let pins = match std::env::args().nth(3).as_deref() {
                Some("pinned") => fmi_calls::controller_target().pins,
                _ => vec![],
            };
            init_with::<Controller>(&ctrl_res, &pins);
        }
        return;
    }
    println!(
        "guid: plant {:.3} ms, controller {:.3} ms",
        1e3 * per_call(20, || drop(animalopter::fmi::description::guid::<Plant>())),
        1e3 * per_call(20, || drop(
            animalopter::fmi::description::guid::<Controller>()
        ))
    );
    println!(
        "Clark Y polar: parse {:.3} ms, parse + fit {:.3} ms",
        1e3 * per_call(50, || drop(
            animalopter::aero::polar::PolarTable::parse(animalopter::aero::polar::CLARK_Y_POLAR)
                .unwrap()
        )),
        1e3 * per_call(50, || drop(
            animalopter::aero::polar::SectionModel::clark_y().unwrap()
        )),
    );
    println!(
        "instantiate + free: plant {:.3} ms (resources), {:.3} ms (none); controller {:.3} ms",
        1e3 * per_call(20, || drop(Master::<Plant>::new(Some(&plant_res)).unwrap())),
        1e3 * per_call(20, || drop(Master::<Plant>::new(None).unwrap())),
        1e3 * per_call(5, || drop(
            Master::<Controller>::new(Some(&ctrl_res)).unwrap()
        )),
    );
    let (plant_pins, ctrl_pins) = (
        fmi_calls::plant_target().pins,
        fmi_calls::controller_target().pins,
    );
    println!(
        "instantiate + init + free: plant {:.3} ms (harness pins), {:.3} ms (defaults); \
         controller {:.3} ms (harness pins), {:.3} ms (defaults)",
        1e3 * per_call(20, || init_with::<Plant>(&plant_res, &plant_pins)),
        1e3 * per_call(3, || init_with::<Plant>(&plant_res, &[])),
        1e3 * per_call(20, || init_with::<Controller>(&ctrl_res, &ctrl_pins)),
        1e3 * per_call(3, || init_with::<Controller>(&ctrl_res, &[])),
    );
    harness::<Plant>("plant", &fmi_calls::plant_target());
    harness::<Controller>("controller", &fmi_calls::controller_target());
}
