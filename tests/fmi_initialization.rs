//! Initialization as generic FMI masters do it, through the layer's entry points
//! (`crates/test-kit/src/fmi_calls.rs`):
//!
//! - the `ModelStructure` dependencies of both FMUs are those the models show: every known
//!   (input and exact parameter) is perturbed in initialization mode and the initial unknowns
//!   that change are recorded; every input is perturbed after initialization, before the
//!   first step and later, and the outputs that change are recorded. What changes must be
//!   declared, and for every Real unknown what is declared must change in at least one of the
//!   base configurations (free flight, wind tunnel, panel method), so the declarations can
//!   neither miss a dependency nor carry a stale one;
//! - the plant's flight does not depend on whether the master sets its controls before or
//!   after `fmi2ExitInitializationMode`: alone with fixed controls and in the closed loop with
//!   the controller, both orders give bit-identical trajectories.

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2Status::*;
use animalopter::fmi::{Causality, FmuModel, Initial, Value, VarType, Variable};
use animalopter::models::plant::AeroModel;
use animalopter::models::{Atmosphere, Controller, Plant};
use fmi_calls::Master;
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::CString;

type Deps = BTreeMap<&'static str, BTreeSet<&'static str>>;

fn master<M: FmuModel>(setup: &[(&str, Value)]) -> Master<M> {
    let uri = CString::new(animalopter_test_kit::resources::uri::<M>()).unwrap();
    let m = Master::<M>::new(Some(&uri)).expect("instantiate");
    for (name, x) in setup {
        let vr = M::variables().by_name(name).expect(name).vr;
        assert_eq!(m.set_value(vr, x), fmi2OK, "{name}");
    }
    m
}

/// The knowns of initialization (FMI 2.0 §2.2.8): inputs and parameters with initial exact.
fn knowns<M: FmuModel>() -> Vec<&'static Variable> {
    M::variables()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input || v.initial == Some(Initial::Exact))
        .collect()
}

fn initial_unknowns<M: FmuModel>() -> Vec<&'static Variable> {
    M::variables()
        .variables
        .iter()
        .filter(|v| v.is_initial_unknown())
        .collect()
}

fn outputs<M: FmuModel>() -> Vec<&'static Variable> {
    M::variables()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect()
}

/// Changes of `x` inside the variable's limits: for Reals 10⁻³ and 5·10⁻² relative (of the
/// range, at most the same absolute size, at zero), the larger for dependencies that are
/// piecewise constant (`integrator.maxStepFraction` sets a whole number of steps per cycle);
/// the next Integer, the other Boolean, another item. Empty where the limits allow no other
/// value (`wing.thickness`).
fn perturbations(v: &Variable, x: &Value) -> Vec<Value> {
    let inside = |y: f64| v.min.is_none_or(|m| y >= m) && v.max.is_none_or(|m| y <= m);
    match *x {
        Value::Real(x) => [1e-3, 5e-2]
            .into_iter()
            .filter_map(|rel| {
                let d = if x != 0.0 {
                    rel * x.abs()
                } else {
                    match (v.min, v.max) {
                        (Some(lo), Some(hi)) => (rel * (hi - lo)).min(rel),
                        _ => rel,
                    }
                };
                [x + d, x - d]
                    .into_iter()
                    .find(|&y| y != x && inside(y))
                    .map(Value::Real)
            })
            .collect(),
        Value::Integer(i) if v.ty == VarType::Enumeration => {
            vec![Value::Integer(if i == 1 { 2 } else { 1 })]
        }
        Value::Integer(i) => [i + 1, i - 1]
            .into_iter()
            .find(|&j| inside(j as f64))
            .map(Value::Integer)
            .into_iter()
            .collect(),
        Value::Boolean(b) => vec![Value::Boolean(!b)],
        Value::String(_) => vec![],
    }
}

/// The bits of every variable in `vars` (Reals and Booleans).
fn read<M: FmuModel>(m: &Master<M>, vars: &[&Variable]) -> Vec<u64> {
    let reals: BTreeMap<_, _> = m.outputs().into_iter().collect();
    vars.iter()
        .map(|v| match v.ty {
            VarType::Real => reals[v.name].to_bits(),
            VarType::Boolean => m.boolean(v.name) as u64,
            other => panic!("{}: {other:?}", v.name),
        })
        .collect()
}

/// Perturbs each of `vars` in turn on `m` and records which of `watched` change (and sets it
/// back). Returns the dependencies seen and the variables that could not be perturbed.
fn perturb_each<M: FmuModel>(
    m: &Master<M>,
    setup: &[(&str, Value)],
    vars: &[&'static Variable],
    watched: &[&'static Variable],
    seen: &mut Deps,
) -> Vec<&'static str> {
    let base = read(m, watched);
    let mut fixed = vec![];
    for k in vars {
        let x0 = setup
            .iter()
            .find(|(n, _)| *n == k.name)
            .map(|(_, x)| x.clone())
            .or_else(|| k.start.clone())
            .expect("knowns have a start value");
        let changes = perturbations(k, &x0);
        if changes.is_empty() {
            fixed.push(k.name);
        }
        for x1 in changes {
            assert_eq!(m.set_value(k.vr, &x1), fmi2OK, "{} = {x1:?}", k.name);
            let now = read(m, watched);
            assert_eq!(m.set_value(k.vr, &x0), fmi2OK, "{}", k.name);
            for (i, u) in watched.iter().enumerate() {
                if now[i] != base[i] {
                    seen.entry(u.name).or_default().insert(k.name);
                }
            }
        }
    }
    assert_eq!(
        read(m, watched),
        base,
        "setting the knowns back restores the unknowns"
    );
    fixed
}

/// Compares what the table declares with what was seen: everything seen must be declared;
/// for Reals everything declared must have been seen (Booleans, which a small perturbation
/// rarely flips, only the first), unless `masked` says the (unknown, known) dependency is
/// structural but hidden at every base point. Panics with the whole list of differences.
fn compare(
    what: &str,
    unknowns: &[&'static Variable],
    declared: impl Fn(&Variable) -> BTreeSet<&'static str>,
    seen: &Deps,
    masked: impl Fn(&str, &str) -> bool,
) {
    let mut problems = vec![];
    for u in unknowns {
        let d = declared(u);
        let s = seen.get(u.name).cloned().unwrap_or_default();
        let missing: Vec<_> = s.difference(&d).collect();
        let stale: Vec<_> = d.difference(&s).filter(|k| !masked(u.name, k)).collect();
        if !missing.is_empty() {
            problems.push(format!("{what} {}: undeclared {missing:?}", u.name));
        }
        if u.ty == VarType::Real && !stale.is_empty() {
            problems.push(format!("{what} {}: declared, never seen {stale:?}", u.name));
        }
    }
    if !problems.is_empty() {
        for u in unknowns {
            eprintln!(
                "SEEN {} {:?}",
                u.name,
                seen.get(u.name).cloned().unwrap_or_default()
            );
        }
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// The declared initial dependencies of `u` by name (omitted: every known).
fn declared_initially<M: FmuModel>(u: &Variable) -> BTreeSet<&'static str> {
    match &u.initial_dependencies {
        Some(vrs) => vrs
            .iter()
            .map(|&vr| M::variables().get(vr).unwrap().name)
            .collect(),
        None => knowns::<M>().iter().map(|k| k.name).collect(),
    }
}

fn declared_feedthrough<M: FmuModel>(u: &Variable) -> BTreeSet<&'static str> {
    u.feedthrough
        .as_deref()
        .unwrap_or_default()
        .iter()
        .map(|&vr| M::variables().get(vr).unwrap().name)
        .collect()
}

/// The base configurations of the plant: free flight, the wind tunnel, and the panel method
/// (on the cheap lattice of `tests/flight_panel.rs`), each on a coarser strip model than the
/// default so that the ~60 warm-ups per configuration stay fast.
fn plant_setups() -> Vec<Vec<(&'static str, Value)>> {
    let cheap = || {
        vec![
            ("strip.count", Value::Integer(8)),
            ("integrator.maxStepFraction", Value::Real(0.02)),
        ]
    };
    let mut tunnel = cheap();
    tunnel.push(("windTunnel", Value::Boolean(true)));
    let mut panel = cheap();
    panel.extend([
        ("aeroModel", AeroModel::Panel.into()),
        ("panel.chordwise", Value::Integer(2)),
        ("panel.spanwise", Value::Integer(6)),
        ("panel.stepsPerCycle", Value::Integer(20)),
        ("panel.wakeCycles", Value::Integer(2)),
    ]);
    // In a wind from an oblique direction: the initial velocity over the earth carries it in
    // free flight; in the wind tunnel it blows across the stream, so the flow is asymmetric
    // from the start and the lateral loads depend on what the symmetric points mask.
    let wind = [
        ("wind.north", Value::Real(-1.5)),
        ("wind.east", Value::Real(1.0)),
        ("wind.down", Value::Real(0.5)),
    ];
    let mut free_in_wind = cheap();
    free_in_wind.extend(wind.clone());
    let mut tunnel_in_wind = tunnel.clone();
    tunnel_in_wind.extend(wind);
    vec![cheap(), tunnel, panel, free_in_wind, tunnel_in_wind]
}

/// Each known of `M` perturbed in initialization mode at each base configuration: the initial
/// unknowns that change are those declared in `<InitialUnknowns>` (`masked`: structural ones no
/// base point shows). `fixed`: the knowns whose limits allow no other value.
fn initial_unknowns_depend_on_what_is_declared<M: FmuModel>(
    setups: Vec<Vec<(&'static str, Value)>>,
    fixed: &[&str],
    masked: impl Fn(&str, &str) -> bool,
) {
    let (knowns, unknowns) = (knowns::<M>(), initial_unknowns::<M>());
    let mut seen = Deps::new();
    for setup in setups {
        let mut m = master::<M>(&setup);
        assert_eq!(m.enter_initialization(), fmi2OK);
        assert_eq!(
            perturb_each(&m, &setup, &knowns, &unknowns, &mut seen),
            fixed
        );
    }
    compare(
        "initial unknown",
        &unknowns,
        declared_initially::<M>,
        &seen,
        masked,
    );
}

#[test]
fn plant_initial_unknowns_depend_on_what_is_declared() {
    initial_unknowns_depend_on_what_is_declared::<Plant>(
        plant_setups(),
        &["wing.thickness"],
        plant_masked,
    );
}

/// The plant's structural dependencies that its base points hide. They all fly wings level,
/// heading north, and start without sideslip relative to the air:
/// - an east wind has no body x or z component there, a north or down wind no y component;
/// - the lateral loads and the side specific force are non-zero at the start only in the wind
///   tunnel with a wind across it, where the body is held: no inertia, mass or attitude of
///   free flight reaches them there;
/// - the roll and yaw inertias and the fin's lift reach the other loads only in free flight
///   with sideslip, which no start has (a gust after it does); the rudder's effectiveness
///   only with the rudder deflected, which no base point is.
fn plant_masked(unknown: &str, known: &str) -> bool {
    let longitudinal = ["alpha", "u", "w", "climbRate", "accel.x", "accel.z"];
    let lateral = ["Fy", "Mx", "Mz", "accel.y"];
    let lateral_knowns = [
        "body.Ixx",
        "body.Ixz",
        "body.Izz",
        "fin.CYmax",
        "fin.liftSlope",
        "fin.rudderEffectiveness",
    ];
    (longitudinal.contains(&unknown) && known == "wind.east")
        || (["v", "accel.y"].contains(&unknown) && ["wind.north", "wind.down"].contains(&known))
        || lateral.contains(&unknown)
        || (LONGITUDINAL_LOADS.contains(&unknown) && lateral_knowns.contains(&known))
}

/// The plant's longitudinal loads, coefficients, power and specific force.
const LONGITUDINAL_LOADS: [&str; 11] = [
    "CL", "CD", "Cm", "CL_mean", "CD_mean", "Fx", "Fz", "My", "power", "accel.x", "accel.z",
];

/// Each input of `M` perturbed at each base configuration, before the first step (the plant's
/// initial flight state still follows its controls) and after 30 ms: the outputs that change
/// are those declared in `<Outputs>`.
fn outputs_depend_on_the_declared_inputs<M: FmuModel>(
    setups: Vec<Vec<(&'static str, Value)>>,
    masked: fn(&str, &str) -> bool,
) {
    let inputs: Vec<_> = knowns::<M>()
        .into_iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let outs = outputs::<M>();
    let mut seen = Deps::new();
    for setup in setups {
        for steps in [0, 30] {
            let mut m = master::<M>(&setup);
            assert_eq!(m.init(), fmi2OK);
            for _ in 0..steps {
                assert_eq!(m.step(1e-3), fmi2OK);
            }
            perturb_each(&m, &setup, &inputs, &outs, &mut seen);
        }
    }
    compare("output", &outs, declared_feedthrough::<M>, &seen, masked);
}

#[test]
fn plant_outputs_depend_on_the_declared_inputs() {
    outputs_depend_on_the_declared_inputs::<Plant>(plant_setups(), plant_masked);
}

/// The base configurations of the controller: its defaults (at the trim: no errors), off the
/// trim (errors in speed, pitch rate and altitude, the speed protection active, the pitch
/// command at its upper limit; and the same below: at its lower limit), a damped inverse of
/// D(x) (`nid.minInverseCondition` = 1), and each control at each of its limits.
fn controller_setups() -> Vec<Vec<(&'static str, Value)>> {
    let off = |v_ref: f64, altitude_ref: f64| {
        vec![
            ("V", Value::Real(9.6)),
            ("alpha", Value::Real(-0.15)),
            ("theta", Value::Real(-0.12)),
            ("q", Value::Real(0.05)),
            ("V_ref", Value::Real(v_ref)),
            ("altitude_ref", Value::Real(altitude_ref)),
        ]
    };
    let mut damped = off(10.05, 10.3);
    damped.push(("nid.minInverseCondition", Value::Real(1.0)));
    // One control at one limit at a time: the other is solved again for its channel.
    let limited = |name: &'static str, x: f64| {
        let mut c = off(10.05, 10.3);
        c.push((name, Value::Real(x)));
        c
    };
    vec![
        vec![],
        off(10.4, 13.0),
        off(9.0, 8.5),
        damped,
        limited("limit.featherAmplitudeMax", 0.1),
        limited("limit.tailDeflectionMax", 0.01),
        limited("limit.featherAmplitudeMin", 0.43),
        limited("limit.tailDeflectionMin", 0.2),
    ]
}
#[test]
fn controller_initial_unknowns_depend_on_what_is_declared() {
    // Declared on the structure (γ0 follows θ_ref, which outer.thetaMax is seen to limit; θ_ref
    // follows limit.featherAmplitudeMin), not shown at any base point: another limit masks
    // them there.
    let unseen = [
        ("featherAmplitude", "outer.thetaMin"),
        ("theta_ref", "limit.featherAmplitudeMax"),
    ];
    initial_unknowns_depend_on_what_is_declared::<Controller>(
        controller_setups(),
        &["wing.thickness"],
        |u, k| unseen.contains(&(u, k)),
    );
}

#[test]
fn controller_outputs_depend_on_the_declared_inputs() {
    outputs_depend_on_the_declared_inputs::<Controller>(controller_setups(), |_, _| false);
}

/// When a master sets the plant's controls.
#[derive(Clone, Copy, Debug)]
enum Order {
    /// In initialization mode, before fmi2ExitInitializationMode (the Rust and fmpy masters).
    BeforeExit,
    /// After it, before the first step (libecos-based engines); the master reads the plant's
    /// outputs first, as it does to feed a controller.
    AfterExit,
    /// After it, with no read of the plant until after the first step: the state is built
    /// again by the step, not by a read.
    AfterExitUnread,
}

/// Every Real output of the plant at every communication point of 0.2 s in 1 ms steps, with
/// the controls `u` set in `order`, from a start off the trim (so that the warm-up differs
/// from the start values' one).
fn plant_with_fixed_controls(order: Order, u: [f64; 2]) -> Vec<Vec<u64>> {
    let setup = [("V0", Value::Real(9.6)), ("alpha0", Value::Real(-0.1))];
    let mut m = master::<Plant>(&setup);
    let set = |m: &Master<Plant>| {
        assert_eq!(m.set_real("featherAmplitude", u[0]), fmi2OK);
        assert_eq!(m.set_real("tailDeflection", u[1]), fmi2OK);
    };
    assert_eq!(m.enter_initialization(), fmi2OK);
    let _ = m.outputs();
    if let Order::BeforeExit = order {
        set(&m);
    }
    assert_eq!(m.exit_initialization(), fmi2OK);
    match order {
        Order::BeforeExit => {}
        Order::AfterExit => {
            let _ = m.outputs();
            set(&m);
        }
        Order::AfterExitUnread => set(&m),
    }
    let mut rows = vec![];
    for k in 0..200 {
        rows.push(match (order, k) {
            (Order::AfterExitUnread, 0) => vec![],
            _ => m.outputs().iter().map(|(_, x)| x.to_bits()).collect(),
        });
        assert_eq!(m.step(1e-3), fmi2OK);
    }
    rows.push(m.outputs().iter().map(|(_, x)| x.to_bits()).collect());
    rows
}

/// The plant alone with fixed controls: the flight does not depend on whether they were set
/// before or after ExitInitializationMode, bit for bit, from the first point (the outputs at
/// t = 0 included) to the last, whether a read at t = 0 or the first step builds the state. Against the flight warmed up at the start values and then
/// given the controls after the first step, it differs: the test can fail.
#[test]
fn the_plant_flies_the_same_whenever_the_controls_are_set() {
    let u = [0.25, 0.05];
    let before = plant_with_fixed_controls(Order::BeforeExit, u);
    let after = plant_with_fixed_controls(Order::AfterExit, u);
    assert_eq!(before.len(), after.len());
    for (k, (a, b)) in before.iter().zip(&after).enumerate() {
        assert_eq!(a, b, "outputs at point {k}");
    }
    let unread = plant_with_fixed_controls(Order::AfterExitUnread, u);
    for (k, (a, b)) in before.iter().zip(&unread).enumerate().skip(1) {
        assert_eq!(
            a, b,
            "outputs at point {k}, the state built by the first step"
        );
    }
    // Warmed up at the start values: the controls reach the plant only after the first step.
    let mut m = master::<Plant>(&[("V0", Value::Real(9.6)), ("alpha0", Value::Real(-0.1))]);
    assert_eq!(m.init(), fmi2OK);
    assert_eq!(m.step(1e-3), fmi2OK);
    assert_eq!(m.set_real("featherAmplitude", u[0]), fmi2OK);
    assert_eq!(m.set_real("tailDeflection", u[1]), fmi2OK);
    for _ in 1..200 {
        assert_eq!(m.step(1e-3), fmi2OK);
    }
    let iv = m.outputs().iter().position(|(n, _)| *n == "V").unwrap();
    let (late, right) = (m.real("V"), f64::from_bits(before[200][iv]));
    assert!(
        (late - right).abs() > 1e-4,
        "the warm-up at other controls flies differently: {late} vs {right}"
    );
}

/// The closed loop of plant and controller, 0.3 s at 1 ms: at every communication point the
/// master reads the plant's measurements, sets them on the controller, reads its controls and
/// sets them on the plant, then steps both. With `BeforeExit` it also does this exchange once
/// in initialization mode (the Rust and fmpy masters); with `AfterExit` the first exchange is
/// at t = 0 after ExitInitializationMode. Returns the plant's V, θ, altitude and the controls
/// at every point.
fn closed_loop(order: Order) -> Vec<[u64; 5]> {
    let mut plant = master::<Plant>(&[("V0", Value::Real(9.6))]);
    let mut nid = master::<Controller>(&[
        ("V_ref", Value::Real(10.5)),
        ("altitude_ref", Value::Real(11.0)),
    ]);
    let exchange = |plant: &Master<Plant>, nid: &Master<Controller>| {
        for name in ["V", "alpha", "theta", "q", "altitude"] {
            assert_eq!(nid.set_real(name, plant.real(name)), fmi2OK);
        }
        let u = [nid.real("featherAmplitude"), nid.real("tailDeflection")];
        assert_eq!(plant.set_real("featherAmplitude", u[0]), fmi2OK);
        assert_eq!(plant.set_real("tailDeflection", u[1]), fmi2OK);
        u
    };
    assert_eq!(plant.enter_initialization(), fmi2OK);
    assert_eq!(nid.enter_initialization(), fmi2OK);
    if let Order::BeforeExit = order {
        exchange(&plant, &nid);
    }
    assert_eq!(plant.exit_initialization(), fmi2OK);
    assert_eq!(nid.exit_initialization(), fmi2OK);
    let mut rows = vec![];
    for _ in 0..300 {
        let u = exchange(&plant, &nid);
        rows.push([
            plant.real("V").to_bits(),
            plant.real("theta").to_bits(),
            plant.real("altitude").to_bits(),
            u[0].to_bits(),
            u[1].to_bits(),
        ]);
        assert_eq!(plant.step(1e-3), fmi2OK);
        assert_eq!(nid.step(1e-3), fmi2OK);
    }
    rows
}

/// The closed loop flies bit-identically whether the controller's first controls reach the
/// plant before or after ExitInitializationMode.
#[test]
fn the_closed_loop_flies_the_same_whenever_the_controls_are_set() {
    let (before, after) = (
        closed_loop(Order::BeforeExit),
        closed_loop(Order::AfterExit),
    );
    // The controller's first controls are not the plant's start values.
    let start = Plant::variables()
        .by_name("featherAmplitude")
        .unwrap()
        .start
        .clone();
    assert_ne!(Some(Value::Real(f64::from_bits(before[0][3]))), start);
    for (k, (a, b)) in before.iter().zip(&after).enumerate() {
        assert_eq!(a, b, "point {k}");
    }
}

/// The closed loop's connections (`docs/interface.md`, "Connecting them"): (plant output,
/// controller input) and (controller output, plant input), each by the same name.
const MEASUREMENTS: [&str; 5] = ["V", "alpha", "theta", "q", "altitude"];
const CONTROLS: [&str; 2] = ["featherAmplitude", "tailDeflection"];

/// Whether the connections and `depends(plant, output)` (the inputs an output of the plant,
/// or of the controller, depends on) make a cycle: the algebraic loop a master finds in the
/// declared `ModelStructure` (OMSimulator reports one in initialization when the initial
/// unknowns declare no dependencies). The nodes are the connected outputs, the plant's
/// measurements and the controller's controls; an output depends on the other FMU's output
/// connected to one of its inputs.
fn has_loop(depends: impl Fn(bool, &str) -> BTreeSet<&'static str>) -> bool {
    let nodes: Vec<(bool, &str)> = MEASUREMENTS
        .iter()
        .map(|&y| (true, y))
        .chain(CONTROLS.iter().map(|&u| (false, u)))
        .collect();
    let next = |(plant, name): (bool, &str)| -> Vec<(bool, &'static str)> {
        let others: &[&'static str] = if plant { &CONTROLS } else { &MEASUREMENTS };
        let d = depends(plant, name);
        others
            .iter()
            .filter(|o| d.contains(*o))
            .map(|&o| (!plant, o))
            .collect()
    };
    // Depth-first search from every node, looking for a path back to it.
    nodes.iter().any(|&start| {
        let mut stack = next(start);
        let mut seen = BTreeSet::new();
        while let Some(n) = stack.pop() {
            if n == start {
                return true;
            }
            if seen.insert(n) {
                stack.extend(next(n));
            }
        }
        false
    })
}

/// With the declared dependencies the closed loop has no algebraic loop, in initialization
/// (`InitialUnknowns`) nor after it (`Outputs`); with the initial unknowns declaring none
/// (every known) it would have one, so the check can fail.
#[test]
fn the_closed_loop_has_no_algebraic_loop() {
    let by_name = |plant: bool, name: &str| -> &'static Variable {
        let t = if plant {
            Plant::variables()
        } else {
            Controller::variables()
        };
        t.by_name(name).unwrap()
    };
    let initially = |plant: bool, name: &str| {
        let v = by_name(plant, name);
        if plant {
            declared_initially::<Plant>(v)
        } else {
            declared_initially::<Controller>(v)
        }
    };
    let feedthrough = |plant: bool, name: &str| {
        let v = by_name(plant, name);
        if plant {
            declared_feedthrough::<Plant>(v)
        } else {
            declared_feedthrough::<Controller>(v)
        }
    };
    assert!(!has_loop(initially));
    assert!(!has_loop(feedthrough));
    let everything = |plant: bool, _: &str| {
        if plant {
            knowns::<Plant>().iter().map(|k| k.name).collect()
        } else {
            knowns::<Controller>().iter().map(|k| k.name).collect()
        }
    };
    assert!(has_loop(everything));
}

/// The Atmosphere's base points: calm with a mean wind and given turbulence scales, and the
/// low-altitude model at moderate severity (its scales from the altitude input).
fn atmosphere_setups() -> Vec<Vec<(&'static str, Value)>> {
    vec![
        vec![
            ("wind.speed", Value::Real(3.0)),
            ("wind.fromDirection", Value::Real(0.5)),
            ("turbulence.severity", Value::Integer(5)),
        ],
        vec![("turbulence.severity", Value::Integer(3))],
    ]
}

#[test]
fn atmosphere_initial_unknowns_depend_on_what_is_declared() {
    initial_unknowns_depend_on_what_is_declared::<Atmosphere>(atmosphere_setups(), &[], |_, _| {
        false
    });
}

#[test]
fn atmosphere_outputs_depend_on_the_declared_inputs() {
    outputs_depend_on_the_declared_inputs::<Atmosphere>(atmosphere_setups(), |_, _| false);
}
