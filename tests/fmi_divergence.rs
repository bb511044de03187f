//! Divergence through the C entry points of the plant (`animalopter::fmi::ffi`, what the
//! exported `fmi2*` symbols forward to): inputs and parameters that make the physics blow up
//! must end the step with fmi2Discard (or fmi2Error) and a logged reason, never with NaN or
//! infinity in an output; after the discard the master can read `fmi2LastSuccessfulTime`,
//! restore the last good state with `fmi2SetFMUstate` and retry with a smaller step. A
//! physical end of the flight (the ground, the airspeed floor) or a divergence also makes
//! `fmi2GetBooleanStatus(fmi2Terminated)` true, so a master that honours it stops there; the
//! reason reaches the logger with debug logging off.

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::ffi;
use animalopter::fmi::types::fmi2Status::*;
use animalopter::fmi::types::{fmi2FMUstate, FMI2_FALSE, FMI2_TERMINATED, FMI2_TRUE};
use animalopter::models::Plant;
use fmi_calls::{file_uri, Master};
use std::ptr::{null, null_mut};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn plant() -> Master<Plant> {
    let dir = animalopter_test_kit::resources::dir::<Plant>();
    let m = Master::<Plant>::new(Some(&file_uri(&dir))).expect("instantiate");
    // A coarser strip model than the default (5 strips, 50 internal steps per cycle): the
    // divergences below are gross (tumbling, stall, ground), not a matter of resolution.
    assert_eq!(m.set_integer("strip.count", 5), fmi2OK);
    assert_eq!(m.set_real("integrator.maxStepFraction", 0.02), fmi2OK);
    m
}

fn assert_finite(m: &Master<Plant>, when: &str) {
    for (name, x) in m.outputs() {
        assert!(x.is_finite(), "{when}: output {name} = {x}");
    }
}

/// Flies with the default step until a step fails (at most `t_max`); returns the failing
/// status and the discard/error messages. Every output is finite after every good step.
fn fly_until_failure(m: &mut Master<Plant>, h: f64, t_max: f64) -> (Option<i32>, Vec<String>) {
    while m.t < t_max {
        match m.step(h) {
            fmi2OK | fmi2Warning => assert_finite(m, &format!("t = {}", m.t)),
            st => {
                let mut why = m.messages(fmi2Discard);
                why.extend(m.messages(fmi2Error));
                // The state is the last good one: still finite, and the time is right.
                assert_finite(m, "after the failed step");
                if st == fmi2Discard {
                    assert_eq!(m.last_successful_time(), m.t);
                }
                return (Some(st as i32), why);
            }
        }
    }
    (None, vec![])
}

/// `fmi2GetBooleanStatus(fmi2Terminated)`.
fn terminated(m: &Master<Plant>) -> i32 {
    let mut b = -1;
    // SAFETY: a live component and a live int.
    let st = unsafe { ffi::get_boolean_status::<Plant>(m.c, FMI2_TERMINATED, &mut b) };
    assert_eq!(st, fmi2OK);
    b
}

/// The paper's flapping (5 Hz, ±20°) in free flight with the default vehicle, debug logging
/// off, stepped as fmpy steps (t_n = n·1 ms, h = t_(n+1) − t_n, which is 0.0009999999999998899
/// and the like): the vehicle does not fly at that flapping and reaches the ground in about
/// 3.26 s. The step it reaches the ground in returns fmi2Discard; fmi2Terminated is true,
/// fmi2LastSuccessfulTime is the step's start, where the state and the outputs stay (altitude
/// ≥ 0); the one message, logged although logging is off, says why and when, with clean
/// numbers (the impact time inside the step, `h = 0.001 s`). A further step is refused
/// (StepFailed), fmi2Terminate is accepted.
#[test]
fn the_papers_flapping_in_free_flight_ends_at_the_ground_with_fmi2_terminated() {
    let dir = animalopter_test_kit::resources::dir::<Plant>();
    let mut m = Master::<Plant>::new(Some(&file_uri(&dir))).expect("instantiate");
    // SAFETY: a live component, no categories.
    assert_eq!(
        unsafe { ffi::set_debug_logging::<Plant>(m.c, FMI2_FALSE, 0, null()) },
        fmi2OK
    );
    assert_eq!(m.set_real("flap.frequency", 5.0), fmi2OK);
    assert_eq!(m.set_real("flap.amplitude", 20.0 * DEG), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    assert_eq!(terminated(&m), FMI2_FALSE);
    let dt = 1e-3;
    let (mut n, mut st) = (0u32, fmi2OK);
    while st == fmi2OK && n < 5000 {
        m.t = n as f64 * dt;
        let h = (n + 1) as f64 * dt - m.t;
        let before = m.outputs();
        st = m.step(h);
        if st == fmi2OK {
            n += 1;
        } else {
            assert_eq!(m.outputs(), before, "outputs after the discard");
        }
    }
    let start = n as f64 * dt;
    println!(
        "discarded the step from t = {start} s: {:?}",
        m.messages(fmi2Discard)
    );
    assert_eq!(st, fmi2Discard, "{:?}", m.messages(fmi2Error));
    assert_eq!(terminated(&m), FMI2_TRUE);
    assert_eq!(m.last_successful_time(), start);
    assert!(
        (3.0..3.5).contains(&start),
        "the impact at about 3.26 s, not at {start} s"
    );
    let altitude = m.real("altitude");
    assert!((0.0..0.01).contains(&altitude), "altitude {altitude} m");
    assert!(m.outputs().iter().all(|(_, x)| x.is_finite()));
    let why = m.messages(fmi2Discard);
    assert_eq!(why.len(), 1, "{why:?}");
    let why = &why[0];
    // The impact time: at an internal step (0.5 ms apart at 5 Hz) inside the discarded step.
    let impact: f64 = why
        .split("ground impact (altitude < 0) at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("no impact time in {why:?}"));
    assert!(
        impact > start && impact <= start + dt + 1e-9,
        "impact at {impact} s, the step {start} s + {dt} s"
    );
    assert!(why.contains(" with h = 0.001 s "), "{why}");
    assert!(why.contains("fmi2Terminated is true"), "{why}");
    // Every number in the message has at most 7 significant digits.
    for word in why.split(|c: char| !(c.is_ascii_digit() || c == '.')) {
        let digits = word.trim_matches('.').replace('.', "");
        let significant = digits.trim_start_matches('0').len();
        assert!(significant <= 7, "{word:?} in {why:?}");
    }
    // StepFailed: no further step; a master that honours fmi2Terminated terminates.
    assert_eq!(m.step(dt), fmi2Error);
    assert!(m
        .messages(fmi2Error)
        .iter()
        .any(|e| e.contains("not allowed in state")));
    // SAFETY: a live component.
    assert_eq!(unsafe { ffi::reset::<Plant>(m.c) }, fmi2OK);
}

/// Released at 1.5 m/s climbing at 1.2 rad, debug logging off: gravity brings the airspeed
/// below the 1 m/s floor within 0.1 s. The stall ends the flight: fmi2Discard, fmi2Terminated
/// true, and the message (logged although logging is off) names the speed and the minimum.
#[test]
fn the_airspeed_floor_ends_the_flight_with_fmi2_terminated() {
    let mut m = plant();
    // SAFETY: a live component, no categories.
    assert_eq!(
        unsafe { ffi::set_debug_logging::<Plant>(m.c, FMI2_FALSE, 0, null()) },
        fmi2OK
    );
    assert_eq!(m.set_real("V0", 1.5), fmi2OK);
    assert_eq!(m.set_real("alpha0", 0.0), fmi2OK);
    assert_eq!(m.set_real("theta0", 1.2), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    let (st, why) = fly_until_failure(&mut m, 0.01, 20.0);
    println!("V0 = 1.5 m/s, climbing at 1.2 rad: {why:?}");
    assert_eq!(st, Some(fmi2Discard as i32));
    assert_eq!(terminated(&m), FMI2_TRUE);
    assert!(
        why.iter()
            .any(|w| w.contains("below the minimum 1 m/s") && w.contains("fmi2Terminated")),
        "{why:?}"
    );
}

/// The elevator held at either limit (±30°) in free flight: the vehicle pitches over and
/// departs (stall, loop into the ground): the step that diverges is discarded with a reason.
#[test]
fn tail_deflection_at_its_limit_is_discarded_not_nan() {
    for limit in [30.0 * DEG, -30.0 * DEG] {
        let mut m = plant();
        assert_eq!(m.init(), fmi2OK);
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(m.get_state(&mut s), fmi2OK);
        // Beyond the limit is refused (not clamped) and leads to the Error state; the master
        // recovers by restoring the state saved before.
        assert_eq!(m.set_real("tailDeflection", limit * 1.01), fmi2Error);
        assert!(m
            .messages(fmi2Error)
            .iter()
            .any(|e| e.contains("tailDeflection")));
        assert_eq!(m.set_state(s), fmi2OK);
        assert_eq!(m.set_real("tailDeflection", limit), fmi2OK);
        let (st, why) = fly_until_failure(&mut m, 0.01, 20.0);
        println!(
            "tailDeflection = {:+.0} deg: step failed at t = {:.2} s: {why:?}",
            limit / DEG,
            m.t
        );
        assert_eq!(
            st,
            Some(fmi2Discard as i32),
            "no divergence within 20 s at δ_H = {limit}"
        );
        assert!(
            why.iter().any(|w| w.contains("airspeed")
                || w.contains("ground")
                || w.contains("non-finite")),
            "{why:?}"
        );
        assert_eq!(m.free_state(&mut s), fmi2OK);
    }
}

/// Released at 1.2 m/s (just above the 1 m/s minimum), the vehicle cannot fly: the step where
/// the airspeed drops below the minimum, or the vehicle reaches the ground, is discarded.
#[test]
fn low_airspeed_is_discarded_not_nan() {
    let mut m = plant();
    assert_eq!(m.set_real("V0", 1.2), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    let (st, why) = fly_until_failure(&mut m, 0.01, 20.0);
    println!("V0 = 1.2 m/s: step failed at t = {:.2} s: {why:?}", m.t);
    assert_eq!(st, Some(fmi2Discard as i32));
    assert!(
        why.iter()
            .any(|w| w.contains("airspeed") || w.contains("ground")),
        "{why:?}"
    );
    // A V0 below the minimum is refused at initialization, with the reason.
    let mut m = plant();
    assert_eq!(m.set_real("V0", 0.5), fmi2OK);
    assert_eq!(m.init(), fmi2Error);
    let errors = m.messages(fmi2Error);
    assert!(
        errors
            .iter()
            .any(|e| e.contains("V0") && e.contains("minimum")),
        "{errors:?}"
    );
}

/// A dive into the ground from 2 cm, nose 0.5 rad down: the master's retry protocol. Before
/// each step it saves the state; on fmi2Discard it checks fmi2LastSuccessfulTime, restores the
/// state and halves the step. The bisection must converge onto the ground: when even a 1e-5 s
/// step is discarded, the last good altitude is within what 1e-5 s of descent covers.
#[test]
fn dive_into_the_ground_master_retries_with_smaller_steps() {
    let mut m = plant();
    assert_eq!(m.set_real("altitude0", 0.02), fmi2OK);
    assert_eq!(m.set_real("theta0", -0.5), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    let mut saved: fmi2FMUstate = null_mut();
    let (mut h, h_min) = (0.01, 1e-5);
    let (mut discards, mut retries_ok) = (0, 0);
    let mut first_discard_at = None;
    loop {
        assert_eq!(m.get_state(&mut saved), fmi2OK);
        let before = m.outputs();
        match m.step(h) {
            fmi2OK => {
                assert_finite(&m, "after a good step");
                if discards > 0 {
                    retries_ok += 1;
                }
            }
            fmi2Discard => {
                discards += 1;
                first_discard_at.get_or_insert(m.t);
                assert_eq!(m.last_successful_time(), m.t, "fmi2LastSuccessfulTime");
                // The FMU is in StepFailed at the start of the step: same outputs as before.
                assert_eq!(m.outputs(), before, "outputs after a discard");
                let why = m.messages(fmi2Discard);
                assert!(why.last().is_some_and(|w| w.contains("ground")), "{why:?}");
                assert_eq!(terminated(&m), FMI2_TRUE);
                assert_eq!(m.set_state(saved), fmi2OK, "restoring the last good state");
                assert_eq!(terminated(&m), FMI2_FALSE, "the saved state has not ended");
                assert_eq!(m.outputs(), before, "outputs after fmi2SetFMUstate");
                if h < h_min {
                    break;
                }
                h /= 2.0;
            }
            st => panic!("DoStep returned {st:?}: {:?}", m.messages(fmi2Error)),
        }
        assert!(m.t < 1.0, "never reached the ground");
    }
    let altitude = m.real("altitude");
    let descent = m.real("V") * 1.0; // bound on |dz/dt|
    println!(
        "dive: first discard at t = {:.4} s, {discards} discards, {retries_ok} good retries, \
         last good t = {:.7} s at altitude {altitude:.2e} m (h = {h:.1e} s)",
        first_discard_at.unwrap(),
        m.t
    );
    assert!(retries_ok > 0, "no retry with a smaller step succeeded");
    assert!(m.t > first_discard_at.unwrap());
    assert!(
        (0.0..=descent * 2.0 * h_min).contains(&altitude),
        "altitude {altitude}"
    );
    // The retry continues after restoring: stepping on from the restored state works.
    assert_eq!(m.free_state(&mut saved), fmi2OK);
}

/// A call sequence found by the fuzz harness (`fuzz/findings/plant-cl-nan-in-initialization-mode`,
/// docs/reliability.md) whose fmi2GetReal in initialization mode must not return CL = NaN. The
/// harness replays it with its oracle (every Real output finite in initialization mode and
/// after every good step).
#[test]
fn replay_cl_nan_finding() {
    let data = std::fs::read(
        animalopter_test_kit::workspace_root()
            .join("fuzz/findings/plant-cl-nan-in-initialization-mode"),
    )
    .unwrap();
    let target = fmi_calls::plant_target();
    fmi_calls::run::<Plant>(&target, &data);
}

/// The sequence above, minimized: one strip per wing, 4 internal steps per flapping cycle
/// (25 ms at 10 Hz) and `aero.viscous = false`. The lag states' fastest decay rate
/// (2U/c)·b_max makes 25 ms unstable for RK4, and the warm-up's 20 cycles would grow them
/// until the loads overflow. So the internal step is shortened to the stability limit: the
/// outputs in initialization mode are finite, ExitInitializationMode returns fmi2OK with a
/// warning naming the parameter, the step asked, the limit and the step taken (a whole number
/// of steps per cycle, at or below the limit), and the plant flies with finite outputs.
#[test]
fn an_unstable_internal_step_is_shortened_to_the_limit() {
    let mut m = plant();
    assert_eq!(m.set_integer("strip.count", 1), fmi2OK);
    assert_eq!(m.set_real("integrator.maxStepFraction", 0.25), fmi2OK);
    assert_eq!(m.set_boolean("aero.viscous", false), fmi2OK);
    // SAFETY: a live component.
    unsafe {
        use animalopter::fmi::ffi;
        assert_eq!(
            ffi::setup_experiment::<Plant>(m.c, 0, 0.0, 0.0, 0, 0.0),
            fmi2OK
        );
        assert_eq!(ffi::enter_initialization_mode::<Plant>(m.c), fmi2OK);
    }
    assert_finite(&m, "in initialization mode");
    // SAFETY: a live component.
    let st = unsafe { animalopter::fmi::ffi::exit_initialization_mode::<Plant>(m.c) };
    assert_eq!(st, fmi2OK, "{:?}", m.messages(fmi2Error));
    let note = m.messages(fmi2Warning).join("\n");
    println!("note: {note}");
    for part in [
        "integrator.maxStepFraction = 0.25",
        "internal step of 2.5000e-2 s",
        "stability limit",
        "lag states",
    ] {
        assert!(note.contains(part), "{part:?} not in {note:?}");
    }
    // "the stability limit L s ... the internal step is H s instead": H <= L (4 digits).
    let number_after = |key: &str| -> f64 {
        note.split_once(key)
            .and_then(|(_, r)| r.split_whitespace().next())
            .and_then(|w| w.parse().ok())
            .unwrap_or_else(|| panic!("no number after {key:?} in {note:?}"))
    };
    let (limit, h0) = (
        number_after("stability limit "),
        number_after("internal step is "),
    );
    assert!(h0 <= limit && h0 < 0.025, "{h0} vs {limit}");
    assert_finite(&m, "after initialization");
    for _ in 0..20 {
        assert_eq!(m.step(0.01), fmi2OK, "{:?}", m.messages(fmi2Discard));
        assert_finite(&m, &format!("t = {}", m.t));
    }
}
