//! Resident memory over many instance lifecycles through the C entry points: 5000 plant and
//! Atmosphere lifecycles and one controller lifecycle in every [`CONTROLLER_EVERY`] of them
//! (instantiate /
//! initialize / step / get / FMU state / free; the plant loads its polar from resources/ in
//! every tenth cycle and runs the flat plate without resources in the others, for time), and
//! the resident set (`/proc/self/statm`) must not grow. One test in its own binary, so that no
//! other test's allocations run in parallel with the measurement.
//!
//! Threshold: growth below 2 MiB over the measured cycles, after a warm-up of 200 plant cycles
//! (allocator pools and one-time tables such as the variable tables settle there). Losing the
//! value store of each plant instance (~80 values of 32 bytes) would add over 12 MiB, and even
//! one lost 512-byte allocation per plant cycle 2.4 MiB; the allocator's own drift between
//! equal cycles is far below that (see the printout).

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2FMUstate;
use animalopter::fmi::types::fmi2Status::*;
use animalopter::fmi::{FmuModel, Value};
use animalopter::models::vehicle::WingSection;
use animalopter::models::{Atmosphere, Controller, Plant};
use fmi_calls::{file_uri, Master};
use std::ffi::CString;
use std::ptr::null_mut;

/// Plant lifecycles measured (and CYCLES / CONTROLLER_EVERY controller lifecycles).
const CYCLES: usize = 5_000;
const WARM_UP: usize = 200;
/// One controller lifecycle in this many plant lifecycles (see the loop).
const CONTROLLER_EVERY: usize = 5;
const THRESHOLD: usize = 2 << 20;

fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as usize
}

/// One lifecycle: instantiate, cheap parameters, initialize, two steps, read the outputs,
/// save / serialize / deserialize / restore / free FMU states, one rejected call, free.
fn cycle<M: FmuModel>(resources: Option<&CString>, pins: &[(&str, Value)], h: f64) {
    let mut m = Master::<M>::new(resources.map(|r| r.as_c_str())).expect("instantiate");
    for (name, x) in pins {
        let vr = M::variables().by_name(name).expect("a variable").vr;
        assert_eq!(m.set_value(vr, x), fmi2OK, "{name}");
    }
    assert_eq!(m.init(), fmi2OK);
    assert_eq!(m.step(h), fmi2OK);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(m.get_state(&mut s), fmi2OK);
    let bytes = m.serialize(s);
    let mut d: fmi2FMUstate = null_mut();
    assert_eq!(m.deserialize(&bytes, &mut d), fmi2OK);
    assert_eq!(m.deserialize(&bytes[..bytes.len() / 2], &mut d), fmi2Error);
    assert_eq!(m.set_state(d), fmi2OK);
    assert_eq!(m.step(h), fmi2OK);
    assert!(m.outputs().iter().all(|(_, x)| x.is_finite()));
    assert_eq!(m.free_state(&mut s), fmi2OK);
    assert_eq!(m.free_state(&mut d), fmi2OK);
    // Master's Drop frees the instance.
}

#[test]
fn lifecycles_do_not_grow_resident_memory() {
    let plant_res = file_uri(&animalopter_test_kit::resources::dir::<Plant>());
    let ctrl_res = file_uri(&animalopter_test_kit::resources::dir::<Controller>());
    let air_res = file_uri(&animalopter_test_kit::resources::dir::<Atmosphere>());
    // The Atmosphere with turbulence, so that its series and generator are in every state.
    let turbulent = [("turbulence.severity", Value::Integer(3))];
    // The plant at its cheapest (1 strip, 8 internal steps per cycle; 4 are unstable on the lag
    // states and shortened to 7, tests/fmi_divergence.rs): the memory an instance
    // owns does not depend on the resolution except for the strip arrays, which are freed the
    // same way.
    let pins = [
        ("strip.count", Value::Integer(1)),
        ("integrator.maxStepFraction", Value::Real(0.125)),
    ];
    // Loading and fitting the Clark Y polar is slow next to a cheap plant cycle: every tenth
    // cycle loads it from resources/, the others run the flat plate without a resource
    // location (the instance then owns the same structures minus the polar).
    let flat = [
        pins[0].clone(),
        pins[1].clone(),
        ("wing.section", WingSection::FlatPlate.into()),
    ];
    let run = |n: usize| {
        for k in 0..n {
            if k % 10 == 0 {
                cycle::<Plant>(Some(&plant_res), &pins, 1e-3);
            } else {
                cycle::<Plant>(None, &flat, 1e-3);
            }
            // The controller's initialization builds its cycle-averaged strip-theory model:
            // at the fuzz harness's coarse resolution (a few ms; ≈ 0.1 s at the default),
            // one lifecycle in CONTROLLER_EVERY, and every tenth of those at the default.
            if k % CONTROLLER_EVERY == 0 {
                let coarse = [
                    ("model.stripCount", Value::Integer(1)),
                    ("model.stepsPerCycle", Value::Integer(20)),
                ];
                let pins: &[_] = if k % (10 * CONTROLLER_EVERY) == 0 {
                    &[]
                } else {
                    &coarse
                };
                cycle::<Controller>(Some(&ctrl_res), pins, 1e-3);
            }
            cycle::<Atmosphere>(Some(&air_res), &turbulent, 1e-3);
        }
    };
    run(WARM_UP);
    let before = resident_bytes();
    let t = std::time::Instant::now();
    run(CYCLES);
    let after = resident_bytes();
    let growth = after.saturating_sub(before);
    println!(
        "{CYCLES} plant and {} controller lifecycles in {:.1} s: resident {} KiB -> {} KiB (growth {} KiB, threshold {} KiB)",
        CYCLES / CONTROLLER_EVERY,
        t.elapsed().as_secs_f64(),
        before >> 10,
        after >> 10,
        growth >> 10,
        THRESHOLD >> 10
    );
    assert!(growth < THRESHOLD, "resident memory grew by {growth} bytes");
}
