//! CI smoke of the call-sequence fuzzer (`fuzz/`, docs/reliability.md) on stable Rust: the
//! harness of `crates/test-kit/src/fmi_calls.rs` runs over the committed corpus seeds
//! (`fuzz/seeds/<target>/`) and over random byte strings from a fixed-seed PRNG, through the
//! same `animalopter::fmi::ffi` entry points the exported C symbols forward to. Any finding is
//! a panic with the reason. No nightly toolchain, no cargo-fuzz.

use animalopter_test_kit::fmi_calls;

use animalopter::models::{Atmosphere, Controller, Plant};
use fmi_calls::{atmosphere_target, controller_target, plant_target, run, Stats, Target};

/// Random sequences per model. Each is up to `MAX_CALLS` calls. 1000 keep CI's smoke near
/// 20 s (a controller initialization builds its cycle-averaged strip-theory model, a few ms at
/// the harness's pinned resolution); `ANIMALOPTER_FUZZ_SECONDS` runs a longer campaign.
const RANDOM_INPUTS: usize = 1000;

/// splitmix64: a fixed-seed, dependency-free PRNG, so every CI run tries the same sequences.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn seeds(name: &str) -> Vec<(String, Vec<u8>)> {
    let dir = animalopter_test_kit::workspace_root()
        .join("fuzz/seeds")
        .join(name);
    let mut out: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

fn smoke(name: &str, target: &Target, one: fn(&Target, &[u8]) -> Stats) {
    let seeds = seeds(name);
    assert!(
        seeds.len() >= 4,
        "{name}: only {} committed seeds",
        seeds.len()
    );
    let mut total = Stats::default();
    let mut add = |s: Stats| {
        total.calls += s.calls;
        total.steps_ok += s.steps_ok;
        total.discards += s.discards;
        total.errors += s.errors;
    };
    for (file, data) in &seeds {
        let s = std::panic::catch_unwind(|| one(target, data))
            .unwrap_or_else(|_| panic!("{name}: seed {file} is a finding"));
        add(s);
    }
    // ANIMALOPTER_FUZZ_SECONDS=N turns the smoke into a longer campaign (docs/reliability.md):
    // random inputs from the same PRNG until N seconds have passed.
    let campaign = std::env::var("ANIMALOPTER_FUZZ_SECONDS")
        .ok()
        .map(|s| std::time::Duration::from_secs(s.parse().expect("seconds")));
    let started = std::time::Instant::now();
    let mut rng = 0x5EED_0000_0000_0000 ^ name.len() as u64;
    let mut inputs = 0;
    for k in 0.. {
        let more = match campaign {
            Some(d) => started.elapsed() < d,
            None => k < RANDOM_INPUTS,
        };
        if !more {
            break;
        }
        inputs += 1;
        let len = 8 + (splitmix(&mut rng) % 400) as usize;
        let data: Vec<u8> = (0..len).map(|_| splitmix(&mut rng) as u8).collect();
        let s = std::panic::catch_unwind(|| one(target, &data))
            .unwrap_or_else(|_| panic!("{name}: random input {k} is a finding: {data:02x?}"));
        add(s);
    }
    println!(
        "{name}: {} seeds + {inputs} random sequences: {} FMI calls, {} steps taken, {} discarded, {} refused",
        seeds.len(),
        total.calls,
        total.steps_ok,
        total.discards,
        total.errors
    );
    // The sequences must reach the interesting places, or the smoke is a no-op.
    assert!(
        total.steps_ok > 300,
        "{name}: too few steps taken: {total:?}"
    );
    assert!(
        total.errors > 100,
        "{name}: too few refused calls: {total:?}"
    );
}

#[test]
fn plant_call_sequences() {
    let target = plant_target();
    smoke("plant", &target, run::<Plant>);
}

#[test]
fn controller_call_sequences() {
    let target = controller_target();
    smoke("controller", &target, run::<Controller>);
}

#[test]
fn atmosphere_call_sequences() {
    let target = atmosphere_target();
    smoke("atmosphere", &target, run::<Atmosphere>);
}
