//! Thread safety through the C entry points: 8 instances of each FMU, each on its own thread
//! (FMI allows concurrent calls on different instances), must give results bit-identical to
//! the same 8 runs one after the other. Every instance has different parameters and inputs,
//! so a shared mutable anything (a cache, a buffer, a global logger state) would mix them up.

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2FMUstate;
use animalopter::fmi::types::fmi2Status::*;
use animalopter::fmi::FmuModel;
use animalopter::models::{Atmosphere, Controller, Plant};
use fmi_calls::{file_uri, Master};
use std::ptr::null_mut;

const INSTANCES: usize = 8;
const STEPS: usize = 100;

/// Everything one run produces: every Real output after every step (as bits), and the
/// serialized final state.
type Trace = (Vec<Vec<u64>>, Vec<u8>);

fn plant_run(k: usize) -> Trace {
    let dir = animalopter_test_kit::resources::dir::<Plant>();
    let mut m = Master::<Plant>::new(Some(&file_uri(&dir))).unwrap();
    assert_eq!(m.set_integer("strip.count", 4), fmi2OK);
    assert_eq!(m.set_real("integrator.maxStepFraction", 0.02), fmi2OK);
    assert_eq!(m.set_real("V0", 9.0 + 0.25 * k as f64), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    run(&mut m, |m, i| {
        let d = 0.01 * ((i + k) as f64 * 0.1).sin();
        assert_eq!(m.set_real("tailDeflection", d), fmi2OK);
    })
}

fn controller_run(k: usize) -> Trace {
    let dir = animalopter_test_kit::resources::dir::<Controller>();
    let mut m = Master::<Controller>::new(Some(&file_uri(&dir))).unwrap();
    assert_eq!(m.set_real("altitude_ref", 10.0 + k as f64), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    run(&mut m, |m, i| {
        assert_eq!(m.set_real("altitude", 10.0 + 0.01 * (i * k) as f64), fmi2OK);
        assert_eq!(
            m.set_real("theta", 0.001 * i as f64 + 0.01 * k as f64),
            fmi2OK
        );
    })
}

fn atmosphere_run(k: usize) -> Trace {
    let dir = animalopter_test_kit::resources::dir::<Atmosphere>();
    let mut m = Master::<Atmosphere>::new(Some(&file_uri(&dir))).unwrap();
    assert_eq!(m.set_integer("turbulence.severity", 3), fmi2OK);
    assert_eq!(m.set_integer("turbulence.seed", k as i32), fmi2OK);
    assert_eq!(m.set_real("wind.speed", k as f64), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    run(&mut m, |m, i| {
        assert_eq!(m.set_real("x", 0.01 * (i * (k + 1)) as f64), fmi2OK);
        assert_eq!(m.set_real("altitude", 10.0 + k as f64), fmi2OK);
    })
}

fn run<M: FmuModel>(m: &mut Master<M>, inputs: impl Fn(&Master<M>, usize)) -> Trace {
    let mut trace = Vec::with_capacity(STEPS);
    for i in 0..STEPS {
        inputs(m, i);
        assert_eq!(m.step(1e-3), fmi2OK);
        trace.push(m.outputs().iter().map(|(_, x)| x.to_bits()).collect());
    }
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(m.get_state(&mut s), fmi2OK);
    let bytes = m.serialize(s);
    assert_eq!(m.free_state(&mut s), fmi2OK);
    (trace, bytes)
}

fn compare(name: &str, f: fn(usize) -> Trace) {
    let serial: Vec<Trace> = (0..INSTANCES).map(f).collect();
    let parallel: Vec<Trace> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..INSTANCES).map(|k| scope.spawn(move || f(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    // The runs differ from each other (else the comparison proves little).
    for k in 1..INSTANCES {
        assert_ne!(
            serial[k].0, serial[0].0,
            "{name}: runs 0 and {k} are the same"
        );
    }
    for k in 0..INSTANCES {
        assert!(
            serial[k] == parallel[k],
            "{name}: instance {k} on its own thread differs from the serial run"
        );
    }
    println!("{name}: {INSTANCES} threads x {STEPS} steps bit-identical to serial runs (outputs and serialized states)");
}

#[test]
fn plants_on_eight_threads_match_serial_runs() {
    compare("Animalopter", plant_run);
}

#[test]
fn controllers_on_eight_threads_match_serial_runs() {
    compare("NidController", controller_run);
}

#[test]
fn atmospheres_on_eight_threads_match_serial_runs() {
    compare("Atmosphere", atmosphere_run);
}
