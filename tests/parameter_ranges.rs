//! Every declared range holds: each Real parameter of the three FMUs, set to its declared min and
//! then to its declared max with every other variable at its start value, initializes and
//! steps with finite outputs, through the FMI entry points (`animalopter::fmi::ffi`, what the
//! exported `fmi2*` symbols forward to; `crates/test-kit/src/fmi_calls.rs`). The plant runs in the wind
//! tunnel (`windTunnel = true`): a free flight from an extreme vehicle may depart or hit the
//! ground, which the step reports (`tests/fmi_divergence.rs`) and is not a range violation.
//!
//! What a point needs: fmi2OK from SetupExperiment, Enter- and ExitInitializationMode and from
//! each of [`STEPS`] steps of [`H`], and every Real output finite after initialization and after
//! each step. The variables come from the variable tables, which the committed
//! modelDescription files are generated from (`tests/model_description.rs`), so a range added
//! to either table is walked without editing this file.
//!
//! Run: `cargo test --release --test parameter_ranges -- --nocapture` (prints each point, the
//! internal step the plant chose, and the notes it logged).

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2Status::*;
use animalopter::fmi::VarId;
use animalopter::fmi::{Causality, FmuModel, VarType};
use animalopter::models::{Atmosphere, Controller, ControllerVar, Plant};
use fmi_calls::Master;

/// Communication step (s): the FMUs' default (1 ms).
const H: f64 = 1e-3;
/// Steps per point: enough for the plant to cross several internal steps at the coarsest
/// grid a range allows and for the controller to update its held control (5 ms) twice.
const STEPS: usize = 12;

fn resources<M: FmuModel>() -> std::ffi::CString {
    std::ffi::CString::new(animalopter_test_kit::resources::uri::<M>()).unwrap()
}

/// The Real parameters of `M` with their declared (min, max).
fn ranged<M: FmuModel>() -> Vec<(&'static str, f64, f64)> {
    M::variables()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.ty == VarType::Real)
        .map(|v| {
            let (lo, hi) = (v.min, v.max);
            let (lo, hi) = (
                lo.unwrap_or_else(|| panic!("{} has no min", v.name)),
                hi.unwrap_or_else(|| panic!("{} has no max", v.name)),
            );
            (v.name, lo, hi)
        })
        .collect()
}

/// One point: `name` = `x`, the rest at the start values (plus `setup`); `Err` says what failed.
fn fly<M: FmuModel>(
    res: &std::ffi::CStr,
    setup: impl Fn(&Master<M>),
    name: &str,
    x: f64,
) -> Result<Vec<String>, String> {
    let mut m = Master::<M>::new(Some(res))?;
    setup(&m);
    let errors = |m: &Master<M>| {
        [fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal]
            .iter()
            .flat_map(|&s| m.messages(s))
            .collect::<Vec<_>>()
            .join(" | ")
    };
    if m.set_real(name, x) != fmi2OK {
        return Err(format!("set refused: {}", errors(&m)));
    }
    let st = m.init();
    if st != fmi2OK {
        return Err(format!("initialization {st:?}: {}", errors(&m)));
    }
    let finite =
        |m: &Master<M>, when: &str| match m.outputs().into_iter().find(|(_, y)| !y.is_finite()) {
            Some((out, y)) => Err(format!("{out} = {y} {when}")),
            None => Ok(()),
        };
    finite(&m, "after initialization")?;
    for k in 0..STEPS {
        let st = m.step(H);
        if st != fmi2OK {
            return Err(format!("step {k} {st:?}: {}", errors(&m)));
        }
        finite(&m, &format!("after step {k}"))?;
    }
    // The notes the model logged about the point (e.g. a reduced internal step).
    Ok(m.messages(fmi2Warning)
        .into_iter()
        .chain(
            m.messages(fmi2OK)
                .into_iter()
                .filter(|s| s.contains("internal step")),
        )
        .collect())
}

/// The partner of a bound parameter `xMin`/`xMax` (`xMax`/`xMin`), if `name` is one.
fn partner(name: &str) -> Option<String> {
    name.strip_suffix("Min")
        .map(|x| format!("{x}Max"))
        .or_else(|| name.strip_suffix("Max").map(|x| format!("{x}Min")))
}

/// Walks every Real parameter of `M` at min and at max; panics listing every failure. A
/// lower bound `xMin` set above its partner `xMax`'s default (or `xMax` below `xMin`'s) may
/// be refused, with a message naming both: the relation xMin <= xMax, not a range.
fn walk<M: FmuModel>(model: &str, setup: impl Fn(&Master<M>) + Copy) {
    let res = resources::<M>();
    let mut failed = Vec::new();
    let params = ranged::<M>();
    for &(name, lo, hi) in &params {
        for (which, x) in [("min", lo), ("max", hi)] {
            match fly::<M>(&res, setup, name, x) {
                Ok(notes) => println!("{model} {name} = {x} ({which}): ok. {}", notes.join(" | ")),
                Err(e) if partner(name).is_some_and(|p| e.contains(name) && e.contains(&p)) => {
                    println!("{model} {name} = {x} ({which}): refused as a relation: {e}")
                }
                Err(e) => {
                    println!("{model} {name} = {x} ({which}): FAILED {e}");
                    failed.push(format!("{name} = {x} ({which}): {e}"));
                }
            }
        }
    }
    println!(
        "{model}: {} Real parameters, {} points",
        params.len(),
        2 * params.len()
    );
    println!("how the ranges were made to hold (docs/interface.md, \"Ranges\"):");
    for (what, how) in FIXES {
        println!("  {what}: {how}");
    }
    assert!(
        failed.is_empty(),
        "{} points fail:\n{}",
        failed.len(),
        failed.join("\n")
    );
}

/// How the points that were refused were fixed, printed with the walk.
const FIXES: &[(&str, &str)] = &[
    (
        "plant and controller flap.frequency = 0.1, wing.chord = 0.005; plant integrator.maxStepFraction = 0.25",
        "the internal step is the smaller of the asked one and the RK4 stability limit of the lag \
         states, with a warning (plant: integrator.maxStepFraction; controller: model.stepsPerCycle)",
    ),
    (
        "air.density = 0 (both)",
        "declared positive: plant min 1e-3 kg/m3, controller min 0.2 kg/m3 (no level trim below)",
    ),
    (
        "controller wing.span (min 0.1 m), feather.mean (max 35 deg), tail.area, tail.liftSlope, tail.elevatorEffectiveness, tail.efficiency",
        "the controller's copy declares the range its internal model trims and inverts in (MODEL_RANGES)",
    ),
];

/// The controller's narrowed vehicle ranges (`MODEL_RANGES` in fmus/nid-controller/src/controller.rs) are
/// needed and hold inside: for each bound that differs from the plant's, the plant's bound is
/// refused by the controller, and 20 evenly spaced values from the declared bound to the
/// default all initialize and step (the trim's existence is not monotonic near the edge, e.g.
/// wing.span 0.055 m has none while 0.05 m and 0.06 m have one, so a bisection would not do).
#[test]
fn the_controllers_vehicle_ranges_are_needed_and_hold_inside() {
    let res = resources::<Controller>();
    let controller = Controller::variables();
    for v in &controller.variables {
        let Some(plant) = Plant::variables().by_name(v.name) else {
            continue;
        };
        let Some(animalopter::fmi::Value::Real(def)) = v.start.clone() else {
            continue;
        };
        for (declared, plant_bound) in [(v.min, plant.min), (v.max, plant.max)] {
            let (Some(declared), Some(plant_bound)) = (declared, plant_bound) else {
                continue;
            };
            if declared == plant_bound {
                continue;
            }
            let refused = controller_at_plant_bound(v.name, plant_bound);
            let bad: Vec<f64> = (0..20)
                .map(|k| declared + (def - declared) * k as f64 / 20.0)
                .filter(|&x| fly::<Controller>(&res, |_| {}, v.name, x).is_err())
                .collect();
            println!(
                "controller {}: declared {declared} (plant {plant_bound}: {refused}); failing in between: {bad:?}",
                v.name
            );
            assert!(bad.is_empty(), "{}: {bad:?}", v.name);
        }
    }
}

/// What the controller says at the plant's bound `x` of `name`, through the library (the
/// FMU refuses to set a value outside the controller's range).
fn controller_at_plant_bound(name: &str, x: f64) -> String {
    use animalopter::models::controller::{internal_model, load_clark_y, Design, ModelResolution};
    let table = Controller::variables();
    let mut values = table.start_values();
    let vr = table.by_name(name).unwrap().vr;
    let var = *<ControllerVar as VarId>::all()
        .iter()
        .find(|v| v.vr() == vr)
        .unwrap();
    values.set_real(var, x);
    let clark_y = load_clark_y(&animalopter_test_kit::resources::dir::<Controller>()).unwrap();
    let resolution = ModelResolution::of(&values);
    match Design::from_values(&values, |v| internal_model(v, resolution, Some(&clark_y)))
        .and_then(|d| d.build())
    {
        Ok(_) => {
            panic!("{name} = {x}: the controller works at the plant's bound, no need to narrow")
        }
        Err(e) => format!("refused: {e}"),
    }
}

#[test]
fn every_plant_parameter_works_at_its_declared_min_and_max() {
    walk::<Plant>("animalopter", |m| {
        assert_eq!(m.set_boolean("windTunnel", true), fmi2OK);
    });
}

#[test]
fn every_controller_parameter_works_at_its_declared_min_and_max() {
    walk::<Controller>("nid-controller", |_| {});
}

/// With given turbulence scales and a gust from the start, so that every parameter acts.
#[test]
fn every_atmosphere_parameter_works_at_its_declared_min_and_max() {
    walk::<Atmosphere>("atmosphere", |m| {
        assert_eq!(m.set_integer("turbulence.severity", 5), fmi2OK);
        assert_eq!(m.set_real("gust.start", 0.0), fmi2OK);
        assert_eq!(m.set_real("gust.length", 0.05), fmi2OK);
        assert_eq!(m.set_real("gust.amplitude", 3.0), fmi2OK);
    });
}
