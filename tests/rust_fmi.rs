//! The three FMUs through an independent FMI 2.0 importer, rust-fmi (`fmi` 0.8): it unzips the .fmu,
//! parses modelDescription.xml with its own schema, loads the .so, instantiates for co-simulation,
//! steps, reads outputs, and round-trips FMU states (get/set, and serialize/deserialize into a second
//! instance). The FMU states must reproduce the trajectory exactly: the same computation from the same
//! state on the same machine is bitwise deterministic, so the tolerance is zero.
//!
//! The FMUs come from `fmu-build` (`$ANIMALOPTER_FMU_DIR`, default `<workspace>/target/fmu`).

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiStatus};

fn fmu_path(id: &str) -> PathBuf {
    let dir = match std::env::var_os("ANIMALOPTER_FMU_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => animalopter_test_kit::target_dir().join("fmu"),
    };
    let path = dir.join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} not found: build the FMUs with `cargo run --release -p fmu-build`",
        path.display()
    );
    path
}

struct Run {
    id: String,
    names: Vec<String>,
    vrs: Vec<u32>,
    t0: f64,
    h: f64,
}

impl Run {
    fn read(&self, inst: &mut InstanceCS) -> Vec<f64> {
        let mut y = vec![f64::NAN; self.vrs.len()];
        inst.get_real(&self.vrs, &mut y).expect("fmi2GetReal");
        y
    }

    /// Right after restoring the state saved at `t` (outputs `y_saved`), the outputs equal `y_saved`
    /// and the next steps repeat `reference` exactly.
    fn assert_replays(
        &self,
        inst: &mut InstanceCS,
        t: f64,
        y_saved: &[f64],
        reference: &[Vec<f64>],
        what: &str,
    ) {
        assert_eq!(self.read(inst), y_saved, "{}: outputs {what}", self.id);
        assert_eq!(
            self.steps(inst, t, reference.len()),
            reference,
            "{}: trajectory {what}",
            self.id
        );
    }

    /// Steps `n` times from `t` and returns the outputs after each step.
    fn steps(&self, inst: &mut InstanceCS, t: f64, n: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| {
                inst.do_step(t + k as f64 * self.h, self.h, true)
                    .expect("fmi2DoStep");
                let y = self.read(inst);
                assert!(
                    y.iter().all(|v| v.is_finite()),
                    "non-finite outputs after step {k}: {:?}",
                    self.names.iter().zip(&y).collect::<Vec<_>>()
                );
                y
            })
            .collect()
    }
}

/// `integers`: Integer or Enumeration parameters set on the first instance before its
/// initialization (the second takes everything from the serialized state).
fn round_trip(id: &str, integers: &[(&str, i32)]) {
    let import: Fmi2Import = fmi::import::from_path(fmu_path(id)).expect("rust-fmi import");
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(
        md.co_simulation
            .as_ref()
            .expect("CoSimulation")
            .model_identifier,
        id
    );
    let outputs: Vec<_> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| {
            v.causality == Causality::Output && matches!(v.elem, ScalarVariableElement::Real(_))
        })
        .collect();
    let experiment = md.default_experiment.as_ref().expect("DefaultExperiment");
    let run = Run {
        id: id.to_owned(),
        names: outputs.iter().map(|v| v.name.clone()).collect(),
        vrs: outputs.iter().map(|v| v.value_reference).collect(),
        t0: experiment.start_time.unwrap_or(0.0),
        h: experiment.step_size.expect("DefaultExperiment stepSize"),
    };
    assert!(!run.vrs.is_empty(), "{id} has no Real outputs");

    let mut inst = import
        .instantiate_cs("first", false, true)
        .expect("instantiate");
    assert_eq!(inst.get_version(), "2.0");
    inst.setup_experiment(None, run.t0, None).unwrap();
    for (name, value) in integers {
        let vr = md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == *name)
            .unwrap_or_else(|| panic!("{id} has no {name}"))
            .value_reference;
        assert!(inst.set_integer(&[vr], &[*value]).is_ok(), "{name}");
    }
    inst.enter_initialization_mode().unwrap();
    let y_init = run.read(&mut inst);
    inst.exit_initialization_mode().unwrap();
    assert!(y_init.iter().all(|v| v.is_finite()), "{id}: {y_init:?}");

    let (n1, n2) = (5, 20);
    let _ = run.steps(&mut inst, run.t0, n1);
    let t_saved = run.t0 + n1 as f64 * run.h;
    let y_saved = run.read(&mut inst);
    let saved = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let reference = run.steps(&mut inst, t_saved, n2);

    // Restore in the same instance: outputs at once equal those at the save point, and the next n2
    // steps repeat the reference exactly.
    inst.set_fmu_state(&saved).ok().expect("fmi2SetFMUstate");
    run.assert_replays(
        &mut inst,
        t_saved,
        &y_saved,
        &reference,
        "after SetFMUstate",
    );

    // Serialize, deserialize into a second instance of the same FMU, and repeat there.
    let bytes = inst
        .serialize_fmu_state(&saved)
        .expect("fmi2SerializeFMUstate");
    let mut other = import
        .instantiate_cs("second", false, true)
        .expect("instantiate");
    other.setup_experiment(None, run.t0, None).unwrap();
    other.enter_initialization_mode().unwrap();
    other.exit_initialization_mode().unwrap();
    let restored = other
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    other
        .set_fmu_state(&restored)
        .ok()
        .expect("fmi2SetFMUstate");
    run.assert_replays(
        &mut other,
        t_saved,
        &y_saved,
        &reference,
        "in a second instance, from the serialized state",
    );

    // The round trip is only meaningful if the state moved: report which outputs changed.
    let moved: Vec<&String> = run
        .names
        .iter()
        .enumerate()
        .filter(|(i, _)| reference.last().unwrap()[*i] != y_saved[*i])
        .map(|(_, n)| n)
        .collect();
    println!(
        "{id}: {} bytes of serialized state; {}/{} outputs moved over {n2} steps of {} s: {moved:?}",
        bytes.len(),
        moved.len(),
        run.names.len(),
        run.h
    );
    // The wings flap whatever the inputs, so the plant's state certainly moved; the
    // Atmosphere's turbulence moves the wind.
    let must_move = match id {
        "Animalopter" => Some("flapAngle"),
        "Atmosphere" => Some("wind.down"),
        _ => None,
    };
    if let Some(name) = must_move {
        assert!(
            moved.iter().any(|n| *n == name),
            "{id}: {name} did not move"
        );
    }
    inst.terminate().unwrap();
    other.terminate().unwrap();
}

#[test]
fn plant_steps_and_round_trips_fmu_state() {
    round_trip("Animalopter", &[]);
}

#[test]
fn controller_steps_and_round_trips_fmu_state() {
    round_trip("NidController", &[]);
}

/// In moderate turbulence (`turbulence.severity` = 3), so the series and its generator are in
/// the state.
#[test]
fn atmosphere_steps_and_round_trips_fmu_state() {
    round_trip("Atmosphere", &[("turbulence.severity", 3)]);
}
