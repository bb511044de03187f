//! Tests of the layer through its C entry points, with a small probe model whose behaviour is
//! known exactly (so every expected value below is derived from its definition, not copied
//! from a run).

use super::ffi::*;
use super::state_machine::{Call, State};
use super::types::fmi2Status::{self, *};
use super::types::*;
use crate::*;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------------
// The probe model: x' = k·u integrated exactly over each step (x += k·u·h), y = gain·u.
// u = 13 makes a step Discard, u = 14 Terminate, u = 666 Error, u = 999 panic.

fn r(name: &'static str, d: &'static str) -> Variable {
    Variable::real(name, d)
}

crate::fmi_variables! {
    pub enum PV {
        K => r("k", "rate constant").parameter(2.0).dimensionless().range(0.0, 10.0),
        Gain => r("gain", "feedthrough gain").parameter(3.0).dimensionless().range(-5.0, 5.0).tunable(),
        U => r("u", "input").input(1.0).angle().range(-1000.0, 1000.0),
        Mode => Variable::enumeration::<ModeItem>("mode", "a mode").parameter(1),
        Flag => Variable::boolean("flag", "a flag").parameter(false),
        Label => Variable::string("label", "a label").parameter("start"),
        Count => Variable::integer("count", "a count").parameter(4).range(1.0, 9.0),
        Y => r("y", "gain * u").output(&[PV::U]).angle(),
        X => r("x", "integral of k u").output(&[] as &[PV]).angle().initially(&[PV::K]),
    }
}

crate::fmi_enum! {
    enum ModeItem: "Mode", "modes" {
        A = ("a", "A"),
        B = ("b", "B"),
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Probe<const V: u8> {
    x: f64,
    /// Calls of `calculate_outputs` (not state).
    #[serde(skip)]
    calculations: u64,
}

impl<const V: u8> FmuModel for Probe<V> {
    /// `Probe<2>` is another model, with another identifier (the tag of its components).
    const MODEL_IDENTIFIER: &'static str = if V == 2 { "OtherProbe" } else { "Probe" };
    const MODEL_NAME: &'static str = "Probe";
    const DESCRIPTION: &'static str = "test model";
    const DOCUMENTATION: &'static str = "<p>probe</p>";

    /// `Probe<0>` and `Probe<1>` differ in one attribute (the max of `k`), nothing else.
    fn variables() -> &'static VariableTable {
        static T0: OnceLock<VariableTable> = OnceLock::new();
        static T1: OnceLock<VariableTable> = OnceLock::new();
        match V {
            0 => T0.get_or_init(VariableTable::new::<PV>),
            _ => T1.get_or_init(|| {
                VariableTable::with(|v: PV| {
                    if v == PV::K {
                        Variable {
                            max: Some(11.0),
                            ..v.declare()
                        }
                    } else {
                        v.declare()
                    }
                })
            }),
        }
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.1,
            tolerance: None,
        }
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        if ctx.instance_name == "refuse" {
            return Err("asked to refuse".into());
        }
        if let Some(p) = &ctx.resources {
            ctx.logger.event(&format!("resources at {}", p.display()));
        }
        Ok(Probe {
            x: 0.0,
            calculations: 0,
        })
    }

    fn exit_initialization(
        &mut self,
        _t: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), String> {
        Ok(())
    }

    fn calculate_outputs(&mut self, _phase: Phase, _t: f64, values: &mut Values) {
        self.calculations += 1;
        values.set_real(PV::Y, values.real(PV::Gain) * values.real(PV::U));
        values.set_real(PV::X, self.x);
    }

    fn do_step(&mut self, _t: f64, h: f64, values: &Values, _log: &Logger) -> StepResult {
        let u = values.real(PV::U);
        self.x += values.real(PV::K) * u * h;
        match u {
            13.0 => StepResult::Discard("thirteen".into()),
            14.0 => StepResult::Terminate("fourteen ends the run".into()),
            666.0 => StepResult::Error("the beast".into()),
            999.0 => panic!("probe panics on purpose"),
            _ => StepResult::Ok,
        }
    }

    type Checkpoint = Self;
    fn checkpoint(&self) -> Self {
        self.clone()
    }
    fn restore(&mut self, checkpoint: Self) {
        *self = checkpoint;
    }
}

type P0 = Probe<0>;

// ---------------------------------------------------------------------------------------------
// A minimal master: the C calls, with the log captured.

use crate::c_logger::CapturingEnv;

fn callbacks(env: &CapturingEnv) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(crate::c_logger::logger()),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env.env(),
    }
}

struct Fmu<M: FmuModel> {
    c: fmi2Component,
    log: CapturingEnv,
    _m: std::marker::PhantomData<M>,
}

fn cs(s: &str) -> CString {
    CString::new(s).unwrap()
}

impl<M: FmuModel> Fmu<M> {
    fn try_new(
        name: &str,
        guid: &str,
        ty: fmi2Type,
        resources: Option<&str>,
    ) -> (fmi2Component, CapturingEnv) {
        let log = CapturingEnv::new();
        let f = callbacks(&log);
        let (n, g) = (cs(name), cs(guid));
        let res = resources.map(cs);
        let c = unsafe {
            instantiate::<M>(
                n.as_ptr(),
                ty,
                g.as_ptr(),
                res.as_ref().map_or(null(), |r| r.as_ptr()),
                &f,
                0,
                1,
            )
        };
        (c, log)
    }

    fn new() -> Self {
        // An existing folder as the resources (the probes read none), as a percent-encoded
        // file URI.
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src");
        let uri = format!("file://{}/", dir.replace('%', "%25").replace(' ', "%20"));
        let (c, log) = Self::try_new("probe", &guid::<M>(), FMI2_CO_SIMULATION, Some(&uri));
        assert!(!c.is_null(), "{:?}", log.borrow());
        Fmu {
            c,
            log,
            _m: std::marker::PhantomData,
        }
    }

    /// Instantiated, set up and (if `to` is later) initialized and stepped into `to`.
    fn in_state(to: State) -> Self {
        let f = Self::new();
        assert_eq!(f.setup(0.0), fmi2OK);
        match to {
            State::Instantiated => {}
            State::InitializationMode => assert_eq!(f.enter(), fmi2OK),
            _ => {
                assert_eq!(f.enter(), fmi2OK);
                assert_eq!(f.exit(), fmi2OK);
                match to {
                    State::StepComplete => {}
                    State::StepFailed => {
                        f.set_r(PV::U.vr(), 13.0);
                        assert_eq!(f.step(0.0, 0.1), fmi2Discard);
                    }
                    State::Terminated => assert_eq!(unsafe { terminate::<M>(f.c) }, fmi2OK),
                    State::Error => {
                        f.set_r(PV::U.vr(), 666.0);
                        assert_eq!(f.step(0.0, 0.1), fmi2Error);
                    }
                    State::Fatal => {
                        f.set_r(PV::U.vr(), 999.0);
                        assert_eq!(f.step(0.0, 0.1), fmi2Fatal);
                    }
                    // Unreachable without asynchronous steps: forced for the mask test.
                    State::StepInProgress | State::StepCanceled => f.force(to),
                    State::StartAndEnd | State::Instantiated | State::InitializationMode => {
                        unreachable!()
                    }
                }
            }
        }
        assert_eq!(f.state(), to);
        f.log.clear();
        f
    }

    // Test-only peek behind the C pointer (the master owns the instance, as in C).
    #[allow(clippy::mut_from_ref)]
    fn handle(&self) -> &mut instance::Instance<M> {
        // The layout of the handle behind a component (ffi/guard.rs): two u64 then the instance
        // (repr(C)).
        unsafe { &mut *((self.c as *mut u8).add(16) as *mut instance::Instance<M>) }
    }
    fn state(&self) -> State {
        self.handle().core.state
    }
    fn force(&self, s: State) {
        self.handle().core.state = s;
    }
    fn setup(&self, t0: f64) -> fmi2Status {
        unsafe { setup_experiment::<M>(self.c, 0, 0.0, t0, 0, 0.0) }
    }
    fn enter(&self) -> fmi2Status {
        unsafe { enter_initialization_mode::<M>(self.c) }
    }
    fn exit(&self) -> fmi2Status {
        unsafe { exit_initialization_mode::<M>(self.c) }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { do_step::<M>(self.c, t, h, 1) }
    }
    fn set_r(&self, vr: u32, x: f64) -> fmi2Status {
        unsafe { set_real::<M>(self.c, &vr, 1, &x) }
    }
    fn get_r(&self, vr: u32) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        (unsafe { get_real::<M>(self.c, &vr, 1, &mut x) }, x)
    }
    fn messages(&self) -> String {
        self.log
            .borrow()
            .iter()
            .map(|(_, _, m)| m.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }
    fn last_discard(&self) -> String {
        self.log
            .borrow()
            .iter()
            .rev()
            .find(|(s, _, _)| *s == fmi2Discard)
            .map(|(_, _, m)| m.clone())
            .unwrap_or_default()
    }
    fn last_error(&self) -> String {
        self.log
            .borrow()
            .iter()
            .rev()
            .find(|(s, _, _)| *s >= fmi2Error)
            .map(|(_, _, m)| m.clone())
            .unwrap_or_default()
    }
}

impl<M: FmuModel> Drop for Fmu<M> {
    fn drop(&mut self) {
        unsafe { free_instance::<M>(self.c) }
    }
}

/// Calls `call` on `f` with harmless, valid arguments.
fn invoke<M: FmuModel>(f: &Fmu<M>, call: Call) -> fmi2Status {
    let c = f.c;
    let vr = [PV::U.vr()];
    let (mut r, mut i, mut b, mut s) = (0.0, 0, 0, null());
    let mut st: fmi2FMUstate = null_mut();
    let mut status = fmi2OK;
    let mut size = 0usize;
    unsafe {
        match call {
            Call::GetTypesPlatform | Call::GetVersion | Call::Instantiate | Call::FreeInstance => {
                fmi2OK
            }
            Call::SetDebugLogging => set_debug_logging::<M>(c, 1, 0, null()),
            Call::SetupExperiment => setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            Call::EnterInitializationMode => enter_initialization_mode::<M>(c),
            Call::ExitInitializationMode => exit_initialization_mode::<M>(c),
            Call::Terminate => terminate::<M>(c),
            Call::Reset => reset::<M>(c),
            Call::GetReal => get_real::<M>(c, vr.as_ptr(), 1, &mut r),
            Call::GetInteger => get_integer::<M>(c, &PV::Count.vr(), 1, &mut i),
            Call::GetBoolean => get_boolean::<M>(c, &PV::Flag.vr(), 1, &mut b),
            Call::GetString => get_string::<M>(c, &PV::Label.vr(), 1, &mut s),
            Call::SetReal => set_real::<M>(c, vr.as_ptr(), 1, &0.5),
            Call::SetInteger => set_integer::<M>(c, &PV::Count.vr(), 1, &5),
            Call::SetBoolean => set_boolean::<M>(c, &PV::Flag.vr(), 1, &1),
            Call::SetString => set_string::<M>(c, &PV::Label.vr(), 1, &c"x".as_ptr()),
            Call::GetFMUstate => {
                let s = get_fmu_state::<M>(c, &mut st);
                if !st.is_null() {
                    f.force_free(st);
                }
                s
            }
            Call::SetFMUstate => set_fmu_state::<M>(c, f.saved_state()),
            Call::FreeFMUstate => free_fmu_state::<M>(c, &mut st),
            Call::SerializedFMUstateSize => {
                serialized_fmu_state_size::<M>(c, f.saved_state(), &mut size)
            }
            Call::SerializeFMUstate => {
                let mut buf = vec![0 as fmi2Byte; 1 << 16];
                serialize_fmu_state::<M>(c, f.saved_state(), buf.as_mut_ptr(), buf.len())
            }
            Call::DeSerializeFMUstate => {
                let st2 = de_serialize_fmu_state::<M>(c, [0 as fmi2Byte; 4].as_ptr(), 4, &mut st);
                assert!(st.is_null());
                st2
            }
            Call::GetDirectionalDerivative => unsupported::<M>(c, call, "test"),
            Call::SetRealInputDerivatives => unsupported::<M>(c, call, "test"),
            Call::GetRealOutputDerivatives => unsupported::<M>(c, call, "test"),
            Call::DoStep => do_step::<M>(c, f.handle().core.time, 0.1, 1),
            Call::CancelStep => unsupported::<M>(c, call, "test"),
            Call::GetStatus => get_status::<M>(c, FMI2_DO_STEP_STATUS, &mut status),
            Call::GetRealStatus => get_real_status::<M>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut r),
            Call::GetIntegerStatus => get_integer_status::<M>(c, FMI2_DO_STEP_STATUS, &mut i),
            Call::GetBooleanStatus => get_boolean_status::<M>(c, FMI2_TERMINATED, &mut b),
            Call::GetStringStatus => get_string_status::<M>(c, FMI2_PENDING_STATUS, &mut s),
        }
    }
}

thread_local! {
    /// States made by `saved_state` (one per test thread), freed with their instance.
    static SAVED: RefCell<Vec<(usize, fmi2FMUstate)>> = const { RefCell::new(Vec::new()) };
}

impl<M: FmuModel> Fmu<M> {
    /// A valid FMU state of this instance, taken with the state temporarily StepComplete so
    /// that the mask allows it.
    fn saved_state(&self) -> fmi2FMUstate {
        let real = self.state();
        self.force(State::StepComplete);
        let mut st = null_mut();
        assert_eq!(unsafe { get_fmu_state::<M>(self.c, &mut st) }, fmi2OK);
        self.force(real);
        self.log.clear();
        SAVED.with(|s| s.borrow_mut().push((self.c as usize, st)));
        st
    }
    fn force_free(&self, mut st: fmi2FMUstate) {
        let real = self.state();
        self.force(State::StepComplete);
        assert_eq!(unsafe { free_fmu_state::<M>(self.c, &mut st) }, fmi2OK);
        self.force(real);
    }
}

// ---------------------------------------------------------------------------------------------

const MASK_MSG: &str = "not allowed in state";

/// FMI 2.0 §4.2.4: every entry point, called in every state, is refused exactly when its mask
/// says so (fmi2Error with the function and state named, then the Error state), and runs
/// otherwise.
#[test]
fn every_call_in_every_state_follows_the_mask() {
    // Every state an instance can be in: all but StartAndEnd, the state before one exists.
    let mut checked = 0;
    for state in State::ALL.into_iter().filter(|&s| s != State::StartAndEnd) {
        for call in Call::ALL {
            if matches!(
                call,
                Call::GetTypesPlatform | Call::GetVersion | Call::Instantiate | Call::FreeInstance
            ) {
                continue;
            }
            let f = Fmu::<P0>::in_state(state);
            let status = invoke(&f, call);
            let refused = f
                .messages()
                .contains(&format!("{}: {MASK_MSG} {state:?}", call.name()));
            if call.allowed().contains(state) {
                assert!(
                    !refused,
                    "{} refused in {state:?}: {}",
                    call.name(),
                    f.messages()
                );
                assert_ne!(status, fmi2Fatal, "{} in {state:?}", call.name());
            } else {
                assert_eq!(status, fmi2Error, "{} in {state:?}", call.name());
                assert!(
                    refused,
                    "{} in {state:?} did not log the mask: {}",
                    call.name(),
                    f.messages()
                );
                let after = if state == State::Fatal {
                    State::Fatal
                } else {
                    State::Error
                };
                assert_eq!(f.state(), after, "an fmi2Error leads to Error");
            }
            checked += 1;
            let saved: Vec<_> = SAVED.with(|s| s.borrow_mut().drain(..).collect());
            for (c, st) in saved {
                assert_eq!(c, f.c as usize);
                f.force_free(st);
            }
        }
    }
    assert_eq!(checked, 9 * 30);
}

#[test]
fn the_constant_queries() {
    assert_eq!(unsafe { CStr::from_ptr(get_types_platform()) }, c"default");
    assert_eq!(unsafe { CStr::from_ptr(get_version()) }, c"2.0");
}

/// The transitions of a normal run, a discarded step, Reset and Terminate.
#[test]
fn a_run_through_the_state_machine() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    // x' = k u with k = 2, u = 1: after 3 steps of 0.1, x = 0.6 (exact: the probe integrates
    // a constant rate exactly). y = gain u = 3.
    for n in 0..3 {
        assert_eq!(f.step(n as f64 * 0.1, 0.1), fmi2OK);
    }
    assert!((f.get_r(PV::X.vr()).1 - 0.6).abs() < 1e-15);
    assert_eq!(f.get_r(PV::Y.vr()).1, 3.0);
    // Feedthrough is computed on demand after a set.
    assert_eq!(f.set_r(PV::U.vr(), -2.0), fmi2OK);
    assert_eq!(f.get_r(PV::Y.vr()).1, -6.0);
    // A discard restores the model and keeps the time; LastSuccessfulTime says where it is.
    let x_before = f.get_r(PV::X.vr()).1;
    let t = f.handle().core.time;
    assert_eq!(f.set_r(PV::U.vr(), 13.0), fmi2OK);
    assert_eq!(f.step(t, 0.1), fmi2Discard);
    assert_eq!(f.state(), State::StepFailed);
    assert_eq!(f.get_r(PV::X.vr()).1, x_before);
    let mut last = 0.0;
    assert_eq!(
        unsafe { get_real_status::<P0>(f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut last) },
        fmi2OK
    );
    assert_eq!(last, t);
    let mut term = 7;
    assert_eq!(
        unsafe { get_boolean_status::<P0>(f.c, FMI2_TERMINATED, &mut term) },
        fmi2OK
    );
    assert_eq!(term, FMI2_FALSE);
    assert_eq!(unsafe { terminate::<P0>(f.c) }, fmi2OK);
    assert_eq!(f.state(), State::Terminated);
    // Reset: Instantiated, start values back.
    assert_eq!(unsafe { reset::<P0>(f.c) }, fmi2OK);
    assert_eq!(f.state(), State::Instantiated);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.get_r(PV::U.vr()).1, 1.0);
    assert_eq!(f.get_r(PV::X.vr()).1, 0.0);
}

/// A step the model ends the simulation in (`StepResult::Terminate`, the plant's ground
/// impact): fmi2Discard, the model back at the step's start, StepFailed,
/// `fmi2GetBooleanStatus(fmi2Terminated)` true and `fmi2LastSuccessfulTime` the step's start;
/// the reason reaches the logger with debug logging off, its times without float noise. A plain
/// discard leaves fmi2Terminated false; a state saved before, and Reset, bring it back to false.
#[test]
fn a_step_that_ends_the_simulation_discards_with_terminated() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    let terminated = || {
        let mut b = 7;
        assert_eq!(
            unsafe { get_boolean_status::<P0>(f.c, FMI2_TERMINATED, &mut b) },
            fmi2OK
        );
        b
    };
    let last_successful = || {
        let mut t = f64::NAN;
        assert_eq!(
            unsafe { get_real_status::<P0>(f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
            fmi2OK
        );
        t
    };
    assert_eq!(
        unsafe { set_debug_logging::<P0>(f.c, FMI2_FALSE, 0, null()) },
        fmi2OK
    );
    // 0.0 + 0.1, + 0.1, + 0.1 is 0.30000000000000004 in f64: the time the messages must show as
    // 0.3.
    for n in 0..3 {
        assert_eq!(f.step(n as f64 * 0.1, 0.1), fmi2OK);
    }
    let t = f.handle().core.time;
    assert_eq!(format!("{t}"), "0.30000000000000004");
    assert_eq!(terminated(), FMI2_FALSE);
    let mut saved = null_mut();
    assert_eq!(unsafe { get_fmu_state::<P0>(f.c, &mut saved) }, fmi2OK);
    let x_before = f.get_r(PV::X.vr()).1;
    assert_eq!(f.set_r(PV::U.vr(), 14.0), fmi2OK);
    f.log.clear();
    assert_eq!(f.step(t, 0.1), fmi2Discard);
    assert_eq!(f.state(), State::StepFailed);
    assert_eq!(terminated(), FMI2_TRUE);
    assert_eq!(last_successful(), t);
    assert_eq!(
        f.get_r(PV::X.vr()).1,
        x_before,
        "the model is at the step's start"
    );
    let log = f.log.borrow().clone();
    assert_eq!(log.len(), 1, "{log:?}");
    let (status, category, message) = &log[0];
    assert_eq!(
        (*status, category.as_str()),
        (fmi2Discard, "logStatusDiscard")
    );
    assert_eq!(
        message,
        "fmi2DoStep from t = 0.3 s with h = 0.1 s discarded, the simulation has ended: fourteen \
         ends the run; the state stays at t = 0.3 s (fmi2LastSuccessfulTime), fmi2Terminated is \
         true"
    );
    // A master that honours fmi2Terminated reads the outputs there and terminates.
    assert_eq!(unsafe { terminate::<P0>(f.c) }, fmi2OK);
    assert_eq!(terminated(), FMI2_TRUE);
    // The state saved before the step has not ended.
    assert_eq!(unsafe { set_fmu_state::<P0>(f.c, saved) }, fmi2OK);
    assert_eq!((f.state(), terminated()), (State::StepComplete, FMI2_FALSE));
    // A plain discard may be retried: fmi2Terminated stays false; logged with logging off too.
    assert_eq!(f.set_r(PV::U.vr(), 13.0), fmi2OK);
    f.log.clear();
    assert_eq!(f.step(t, 0.1), fmi2Discard);
    assert_eq!((f.state(), terminated()), (State::StepFailed, FMI2_FALSE));
    assert_eq!(last_successful(), t);
    assert!(
        f.last_discard().contains("discarded: thirteen"),
        "{:?}",
        f.log.borrow()
    );
    assert_eq!(unsafe { free_fmu_state::<P0>(f.c, &mut saved) }, fmi2OK);
    // Reset starts over, not terminated.
    assert_eq!(
        f.set_r(PV::U.vr(), 14.0),
        fmi2Error,
        "inputs are not settable in StepFailed"
    );
    assert_eq!(unsafe { reset::<P0>(f.c) }, fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.set_r(PV::U.vr(), 14.0), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2Discard);
    assert_eq!(terminated(), FMI2_TRUE);
    assert_eq!(unsafe { reset::<P0>(f.c) }, fmi2OK);
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(terminated(), FMI2_FALSE);
}

/// Errors, fatals and discards reach the logger whatever fmi2SetDebugLogging says; debug
/// messages (events, warnings, calls) follow loggingOn and the categories.
#[test]
fn errors_and_discards_are_always_logged() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    let statuses = || f.log.borrow().iter().map(|r| r.0).collect::<Vec<_>>();
    // Off entirely, and on with only logCalls: neither silences a discard or an error.
    for (on, categories) in [(FMI2_FALSE, vec![]), (FMI2_TRUE, vec![cs("logCalls")])] {
        let ptrs: Vec<_> = categories.iter().map(|c| c.as_ptr()).collect();
        assert_eq!(
            unsafe {
                set_debug_logging::<P0>(
                    f.c,
                    on,
                    ptrs.len(),
                    if ptrs.is_empty() {
                        null()
                    } else {
                        ptrs.as_ptr()
                    },
                )
            },
            fmi2OK
        );
        let t = f.handle().core.time;
        let mut saved = null_mut();
        assert_eq!(unsafe { get_fmu_state::<P0>(f.c, &mut saved) }, fmi2OK);
        f.log.clear();
        // A tunable parameter set in StepComplete is an event (debug only).
        assert_eq!(f.set_r(PV::Gain.vr(), 1.5 + on as f64), fmi2OK);
        assert_eq!(f.set_r(PV::U.vr(), 13.0), fmi2OK);
        assert_eq!(f.step(t, 0.1), fmi2Discard);
        assert_eq!(unsafe { set_fmu_state::<P0>(f.c, saved) }, fmi2OK);
        assert_eq!(f.step(t, -1.0), fmi2Error);
        assert_eq!(unsafe { set_fmu_state::<P0>(f.c, saved) }, fmi2OK);
        assert_eq!(unsafe { free_fmu_state::<P0>(f.c, &mut saved) }, fmi2OK);
        let got: Vec<_> = statuses().into_iter().filter(|s| *s != fmi2OK).collect();
        assert_eq!(
            got,
            [fmi2Discard, fmi2Error],
            "loggingOn {on}, {categories:?}"
        );
        let events = f.log.borrow().iter().filter(|r| r.1 == "logEvents").count();
        assert_eq!(events, 0, "no debug message: {:?}", f.log.borrow());
        // With logCalls on, the calls are traced (debug messages follow the categories).
        let calls = f.log.borrow().iter().filter(|r| r.1 == "logCalls").count();
        assert_eq!(calls > 0, on == FMI2_TRUE, "{:?}", f.log.borrow());
    }
    // With debug logging on (default categories) the event is logged too.
    assert_eq!(
        unsafe { set_debug_logging::<P0>(f.c, FMI2_TRUE, 0, null()) },
        fmi2OK
    );
    f.log.clear();
    assert_eq!(f.set_r(PV::Gain.vr(), -1.0), fmi2OK);
    assert!(
        f.messages().contains("tunable parameter `gain` set to"),
        "{:?}",
        f.log.borrow()
    );
}

/// Setting an input to the value it has, bit for bit, leaves the calculated outputs valid (a
/// master sets its inputs at every communication point, mostly unchanged: no recalculation);
/// any other value, also the other zero, makes the next get recalculate.
#[test]
fn unchanged_inputs_keep_the_outputs_valid() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    let calculations = || f.handle().core.model.calculations;
    assert_eq!(f.set_r(PV::U.vr(), 0.0), fmi2OK);
    assert_eq!(f.get_r(PV::Y.vr()).1, 0.0);
    let n = calculations();
    assert_eq!(f.set_r(PV::U.vr(), 0.0), fmi2OK);
    assert_eq!(f.get_r(PV::Y.vr()), (fmi2OK, 0.0));
    assert_eq!(calculations(), n, "same value: no recalculation");
    assert_eq!(f.set_r(PV::U.vr(), -0.0), fmi2OK);
    assert_eq!(f.get_r(PV::Y.vr()).1, -0.0);
    assert_eq!(calculations(), n + 1, "−0 is another value");
    assert_eq!(f.set_r(PV::U.vr(), 2.0), fmi2OK);
    assert_eq!(f.get_r(PV::Y.vr()).1, 6.0);
    assert_eq!(calculations(), n + 2);
    // A step makes them stale whatever the inputs.
    assert_eq!(f.step(f.handle().core.time, 0.1), fmi2OK);
    assert_eq!(f.get_r(PV::Y.vr()).1, 6.0);
    assert_eq!(calculations(), n + 3);
}

/// Bad step arguments are refused with a reason; the instance goes to Error (FMI 2.0 §2.1.3)
/// with its time and values intact, and SetFMUstate recovers it.
#[test]
fn bad_step_arguments_are_refused_and_change_nothing() {
    for (t, h, why) in [
        (0.1, 0.0, "not a finite positive"),
        (0.1, -0.1, "not a finite positive"),
        (0.1, f64::NAN, "not a finite positive"),
        (0.1, f64::INFINITY, "not a finite positive"),
        (0.3, 0.1, "is not the current time"),
        (f64::NAN, 0.1, "is not the current time"),
    ] {
        let f = Fmu::<P0>::in_state(State::StepComplete);
        assert_eq!(f.step(0.0, 0.1), fmi2OK);
        let mut st = null_mut();
        assert_eq!(unsafe { get_fmu_state::<P0>(f.c, &mut st) }, fmi2OK);
        let x = f.get_r(PV::X.vr()).1;
        assert_eq!(f.step(t, h), fmi2Error);
        assert!(f.last_error().contains(why), "{}", f.last_error());
        assert_eq!(f.state(), State::Error);
        assert_eq!(
            f.get_r(PV::X.vr()).1,
            x,
            "readable for debugging, unchanged"
        );
        assert_eq!(f.handle().core.time, 0.1);
        assert_eq!(unsafe { set_fmu_state::<P0>(f.c, st) }, fmi2OK);
        assert_eq!(f.state(), State::StepComplete);
        assert_eq!(f.step(0.1, 0.1), fmi2OK);
        assert_eq!(unsafe { free_fmu_state::<P0>(f.c, &mut st) }, fmi2OK);
    }
    // A master's accumulated time, off by an ulp or so, is accepted.
    let f = Fmu::<P0>::in_state(State::StepComplete);
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_eq!(f.step(0.1f64 + 1e-17, 0.1), fmi2OK);
}

#[test]
fn a_model_error_and_a_panic() {
    let f = Fmu::<P0>::in_state(State::Error);
    assert!(f.last_error().is_empty(), "log cleared by in_state");
    let f = Fmu::<P0>::new();
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.set_r(PV::U.vr(), 999.0), fmi2OK);
    assert_eq!(f.step(0.0, 0.1), fmi2Fatal);
    assert_eq!(f.state(), State::Fatal);
    let fatal = f
        .log
        .borrow()
        .iter()
        .find(|(s, _, _)| *s == fmi2Fatal)
        .cloned()
        .unwrap();
    assert!(fatal.2.contains("probe panics on purpose"), "{fatal:?}");
    assert_eq!(fatal.1, "logStatusFatal");
    assert_eq!(f.step(0.0, 0.1), fmi2Error, "nothing more after Fatal");
}

#[test]
fn set_validation_refuses_and_keeps_the_value() {
    let k = PV::K.vr();
    for (vr, x, why) in [
        (k, f64::NAN, "not finite"),
        (k, f64::INFINITY, "not finite"),
        (k, 10.5, "outside [0, 10]"),
        (k, -1e-300, "outside"),
        (PV::Y.vr(), 1.0, "calculated by the FMU"),
        (PV::Count.vr(), 1.0, "is a Integer, not a Real"),
        (4711, 1.0, "unknown value reference 4711"),
    ] {
        let f = Fmu::<P0>::in_state(State::InitializationMode);
        assert_eq!(f.set_r(vr, x), fmi2Error, "{vr} = {x}");
        assert!(f.last_error().contains(why), "{why}: {}", f.last_error());
        assert!(f.last_error().starts_with("fmi2SetReal"));
        assert_eq!(f.get_r(k).1, 2.0, "value unchanged");
    }
    // The refusal names the variable, the value and the rule.
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    assert_eq!(f.set_r(k, 10.5), fmi2Error);
    let e = f.last_error();
    assert!(
        e.contains("`k`") && e.contains("10.5") && e.contains("outside [0, 10]"),
        "{e}"
    );
    // All-or-nothing: one bad value in a batch stores none of them.
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    let vrs = [PV::Gain.vr(), k];
    assert_eq!(
        unsafe { set_real::<P0>(f.c, vrs.as_ptr(), 2, [1.0, 99.0].as_ptr()) },
        fmi2Error
    );
    assert_eq!(f.get_r(PV::Gain.vr()).1, 3.0);
    // Enumerations are Integers and must be an item; Integers respect their limits.
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    assert_eq!(
        unsafe { set_integer::<P0>(f.c, &PV::Mode.vr(), 1, &2) },
        fmi2OK
    );
    assert_eq!(
        unsafe { set_integer::<P0>(f.c, &PV::Mode.vr(), 1, &3) },
        fmi2Error
    );
    assert!(
        f.last_error().contains("not an item of Mode"),
        "{}",
        f.last_error()
    );
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    assert_eq!(
        unsafe { set_integer::<P0>(f.c, &PV::Count.vr(), 1, &10) },
        fmi2Error
    );
    assert!(
        f.last_error().contains("outside [1, 9]"),
        "{}",
        f.last_error()
    );
    // Strings: set, read back (a % is just a character), NULL refused.
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    assert_eq!(
        unsafe { set_string::<P0>(f.c, &PV::Label.vr(), 1, &c"50% done".as_ptr()) },
        fmi2OK
    );
    let mut s = null();
    assert_eq!(
        unsafe { get_string::<P0>(f.c, &PV::Label.vr(), 1, &mut s) },
        fmi2OK
    );
    assert_eq!(unsafe { CStr::from_ptr(s) }, c"50% done");
    assert_eq!(
        unsafe { get_real::<P0>(f.c, null(), 0, null_mut()) },
        fmi2OK,
        "n = 0 needs no arrays"
    );
    assert_eq!(
        unsafe { set_string::<P0>(f.c, &PV::Label.vr(), 1, &null()) },
        fmi2Error
    );
    // NULL arrays with n > 0.
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    assert_eq!(unsafe { set_real::<P0>(f.c, null(), 1, &1.0) }, fmi2Error);
    let f = Fmu::<P0>::in_state(State::InitializationMode);
    assert_eq!(unsafe { get_real::<P0>(f.c, &k, 1, null_mut()) }, fmi2Error);
}

#[test]
fn what_may_be_set_depends_on_the_state() {
    let f = Fmu::<P0>::in_state(State::Instantiated);
    assert_eq!(
        f.set_r(PV::U.vr(), 0.5),
        fmi2OK,
        "inputs in Instantiated (cofmupy)"
    );
    assert_eq!(
        f.set_r(PV::K.vr(), 1.0),
        fmi2OK,
        "exact parameters in Instantiated"
    );
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.set_r(PV::Gain.vr(), -1.0), fmi2OK, "tunable parameter");
    assert_eq!(f.set_r(PV::U.vr(), 2.0), fmi2OK, "input");
    assert_eq!(f.get_r(PV::Y.vr()).1, -2.0);
    assert_eq!(
        f.set_r(PV::K.vr(), 3.0),
        fmi2Error,
        "fixed parameter after initialization"
    );
    assert!(f.last_error().contains("fixed"), "{}", f.last_error());
    assert_eq!(f.get_r(PV::K.vr()).1, 1.0);
}

#[test]
fn instantiate_refuses_what_it_must() {
    let g = guid::<P0>();
    let null_of = |name: &str, guid: &str, ty, res: Option<&str>| {
        let (c, log) = Fmu::<P0>::try_new(name, guid, ty, res);
        assert!(c.is_null(), "{name} {guid} {ty} {res:?}");
        let last = log
            .borrow()
            .last()
            .map(|(_, _, m)| m.clone())
            .unwrap_or_default();
        last
    };
    assert!(null_of(
        "a",
        "{00000000-0000-0000-0000-000000000000}",
        FMI2_CO_SIMULATION,
        None
    )
    .contains("does not match"));
    assert!(null_of("a", &g, FMI2_MODEL_EXCHANGE, None).contains("co-simulation FMU only"));
    assert!(null_of("a", &g, 7, None).contains("fmuType 7"));
    assert!(null_of("a", &g, FMI2_CO_SIMULATION, Some("http://x/r")).contains("not a file: URI"));
    assert!(null_of("refuse", &g, FMI2_CO_SIMULATION, None).contains("asked to refuse"));
    assert!(null_of("a", &guid::<Probe<1>>(), FMI2_CO_SIMULATION, None).contains("does not match"));
    // NULL instance name, NULL callbacks, NULL logger.
    let log = CapturingEnv::new();
    let f = callbacks(&log);
    let gc = cs(&g);
    let c = unsafe { instantiate::<P0>(null(), FMI2_CO_SIMULATION, gc.as_ptr(), null(), &f, 0, 0) };
    assert!(c.is_null());
    assert!(log.borrow()[0].2.contains("instanceName is NULL"));
    let n = cs("a");
    assert!(unsafe {
        instantiate::<P0>(
            n.as_ptr(),
            FMI2_CO_SIMULATION,
            gc.as_ptr(),
            null(),
            null(),
            0,
            0,
        )
    }
    .is_null());
    let nolog = fmi2CallbackFunctions { logger: None, ..f };
    assert!(unsafe {
        instantiate::<P0>(
            n.as_ptr(),
            FMI2_CO_SIMULATION,
            gc.as_ptr(),
            null(),
            &nolog,
            0,
            0,
        )
    }
    .is_null());
    // NULL fmuGUID.
    let c = unsafe { instantiate::<P0>(n.as_ptr(), FMI2_CO_SIMULATION, null(), null(), &f, 0, 0) };
    assert!(c.is_null());
    // The resource directory reaches the model, decoded.
    let ok = Fmu::<P0>::new();
    let _ = ok;
    let (c, log) = Fmu::<P0>::try_new("a", &g, FMI2_CO_SIMULATION, Some("file:/tmp/res%20x/"));
    assert!(!c.is_null());
    assert!(
        log.borrow()
            .iter()
            .any(|(_, _, m)| m == "resources at /tmp/res x"),
        "{:?}",
        log.borrow()
    );
    unsafe { free_instance::<P0>(c) };
}

/// Two instances of one model in one process do not share anything.
#[test]
fn instances_are_independent() {
    let (a, b) = (
        Fmu::<P0>::in_state(State::StepComplete),
        Fmu::<P0>::in_state(State::StepComplete),
    );
    assert_eq!(a.set_r(PV::U.vr(), 5.0), fmi2OK);
    assert_eq!(a.step(0.0, 0.1), fmi2OK);
    assert_eq!(b.step(0.0, 0.1), fmi2OK);
    assert!((a.get_r(PV::X.vr()).1 - 1.0).abs() < 1e-15);
    assert!((b.get_r(PV::X.vr()).1 - 0.2).abs() < 1e-15);
    // A component of another model is refused without a crash.
    let mut x = 0.0;
    assert_eq!(
        unsafe { get_real::<Probe<2>>(a.c, &0, 1, &mut x) },
        fmi2Error
    );
    assert_eq!(
        unsafe { get_real::<P0>(null_mut(), &0, 1, &mut x) },
        fmi2Error
    );
}

fn serialize_state<M: FmuModel>(f: &Fmu<M>, st: fmi2FMUstate) -> Vec<u8> {
    let mut size = 0;
    assert_eq!(
        unsafe { serialized_fmu_state_size::<M>(f.c, st, &mut size) },
        fmi2OK,
        "{}",
        f.messages()
    );
    let mut buf = vec![0u8; size];
    assert_eq!(
        unsafe { serialize_fmu_state::<M>(f.c, st, buf.as_mut_ptr() as *mut fmi2Byte, size) },
        fmi2OK
    );
    buf
}

fn deserialize_state<M: FmuModel>(f: &Fmu<M>, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut st = null_mut();
    let s = unsafe {
        de_serialize_fmu_state::<M>(f.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st)
    };
    (s, st)
}

/// Outputs of `n` steps from the current point with a varying input.
fn trajectory<M: FmuModel>(f: &Fmu<M>, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    for i in 0..n {
        let t = f.handle().core.time;
        assert_eq!(f.set_r(PV::U.vr(), (i as f64 * 0.7).sin()), fmi2OK);
        assert_eq!(f.step(t, 0.1), fmi2OK);
        out.push(f.get_r(PV::X.vr()).1.to_bits());
        out.push(f.get_r(PV::Y.vr()).1.to_bits());
    }
    out
}

#[test]
fn fmu_states_restore_bit_identically() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    trajectory(&f, 5);
    let mut st = null_mut();
    assert_eq!(unsafe { get_fmu_state::<P0>(f.c, &mut st) }, fmi2OK);
    let bytes = serialize_state(&f, st);
    let first = trajectory(&f, 20);
    // In-memory state.
    assert_eq!(unsafe { set_fmu_state::<P0>(f.c, st) }, fmi2OK);
    assert_eq!(trajectory(&f, 20), first);
    // Serialized state, restored into a second instance.
    let g = Fmu::<P0>::in_state(State::Instantiated);
    let (s, st2) = deserialize_state(&g, &bytes);
    assert_eq!(s, fmi2OK, "{}", g.messages());
    assert_eq!(unsafe { set_fmu_state::<P0>(g.c, st2) }, fmi2OK);
    assert_eq!(g.state(), State::StepComplete);
    assert_eq!(trajectory(&g, 20), first);
    // Overwriting an existing state in place.
    let mut again = st;
    assert_eq!(unsafe { get_fmu_state::<P0>(f.c, &mut again) }, fmi2OK);
    assert_eq!(again, st);
    let mut st2 = st2;
    assert_eq!(unsafe { free_fmu_state::<P0>(f.c, &mut st) }, fmi2OK);
    assert_eq!(unsafe { free_fmu_state::<P0>(g.c, &mut st2) }, fmi2OK);
    assert!(st.is_null() && st2.is_null());
}

#[test]
fn bad_serialized_states_are_refused() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    trajectory(&f, 3);
    let x = f.get_r(PV::X.vr()).1;
    let mut st = null_mut();
    assert_eq!(unsafe { get_fmu_state::<P0>(f.c, &mut st) }, fmi2OK);
    let good = serialize_state(&f, st);
    let refused = |bytes: &[u8], why: &str| {
        let (s, out) = deserialize_state(&f, bytes);
        assert_eq!(s, fmi2Error, "{why}");
        assert!(out.is_null());
        assert!(f.last_error().contains(why), "{why}: {}", f.last_error());
    };
    // Every truncation.
    for n in 0..good.len() {
        refused(&good[..n], "truncated");
    }
    // Every single-byte corruption (in the header it may be caught by a field check first).
    for i in 0..good.len() {
        let mut bad = good.clone();
        bad[i] ^= 0x5a;
        let (s, out) = deserialize_state(&f, &bad);
        assert_eq!(s, fmi2Error, "byte {i}");
        assert!(out.is_null());
    }
    let mut bad = good.clone();
    let mid = good.len() / 2;
    bad[mid] ^= 1;
    refused(&bad, "checksum");
    refused(&[good.clone(), vec![0]].concat(), "unexpected bytes");
    refused(b"PK\x03\x04 a zip file, not a state at all", "wrong magic");
    let mut other_version = good.clone();
    other_version[8] = (fmu_state::FORMAT_VERSION + 1) as u8;
    refused(
        &other_version,
        &format!("format version {}", fmu_state::FORMAT_VERSION + 1),
    );
    // A state of another interface (Probe<1> differs in one max) is refused by GUID.
    let other = Fmu::<Probe<1>>::in_state(State::StepComplete);
    let mut st1 = null_mut();
    assert_eq!(
        unsafe { get_fmu_state::<Probe<1>>(other.c, &mut st1) },
        fmi2OK
    );
    let foreign = serialize_state(&other, st1);
    refused(&foreign, "belongs to GUID");
    // NULL and foreign pointers.
    assert_eq!(unsafe { set_fmu_state::<P0>(f.c, null_mut()) }, fmi2Error);
    assert_eq!(
        unsafe { set_fmu_state::<P0>(f.c, st1) },
        fmi2Error,
        "a state of another model"
    );
    let mut size = 0;
    assert_eq!(
        unsafe { serialized_fmu_state_size::<P0>(f.c, null_mut(), &mut size) },
        fmi2Error
    );
    assert_eq!(
        unsafe { serialize_fmu_state::<P0>(f.c, st, [0 as fmi2Byte; 8].as_mut_ptr(), 8) },
        fmi2Error
    );
    assert!(f.last_error().contains("less than"));
    // Nothing of that touched the instance's values; it is in Error (every fmi2Error leads
    // there) and a good state brings it back.
    assert_eq!(f.state(), State::Error);
    assert_eq!(f.get_r(PV::X.vr()).1, x);
    assert_eq!(unsafe { set_fmu_state::<P0>(f.c, st) }, fmi2OK);
    assert_eq!(f.state(), State::StepComplete);
    unsafe {
        assert_eq!(free_fmu_state::<P0>(f.c, &mut st), fmi2OK);
        assert_eq!(free_fmu_state::<Probe<1>>(other.c, &mut st1), fmi2OK);
    }
}

#[test]
fn set_debug_logging_checks_categories() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    let calls = [c"logCalls".as_ptr()];
    assert_eq!(
        unsafe { set_debug_logging::<P0>(f.c, 1, 1, calls.as_ptr()) },
        fmi2OK
    );
    f.log.clear();
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert!(
        f.messages().contains("fmi2DoStep (state StepComplete"),
        "{}",
        f.messages()
    );
    let cats = [c"logEvents".as_ptr(), c"logBogus".as_ptr()];
    assert_eq!(
        unsafe { set_debug_logging::<P0>(f.c, 1, 1, cats.as_ptr()) },
        fmi2OK
    );
    assert_eq!(
        unsafe { set_debug_logging::<P0>(f.c, 1, 2, cats.as_ptr()) },
        fmi2Error
    );
    assert!(f.last_error().contains("logBogus"));
    let f = Fmu::<P0>::in_state(State::StepComplete);
    assert_eq!(
        unsafe { set_debug_logging::<P0>(f.c, 1, 1, null()) },
        fmi2Error
    );
}

/// Status kinds this FMU cannot give are fmi2Discard (FMI 2.0 §4.2.3), not an error.
#[test]
fn unavailable_status_kinds_are_discarded() {
    let f = Fmu::<P0>::in_state(State::StepComplete);
    let (mut st, mut i, mut s) = (fmi2OK, 0, null());
    assert_eq!(
        unsafe { get_status::<P0>(f.c, FMI2_DO_STEP_STATUS, &mut st) },
        fmi2Discard
    );
    assert_eq!(
        unsafe { get_integer_status::<P0>(f.c, FMI2_DO_STEP_STATUS, &mut i) },
        fmi2Discard
    );
    assert_eq!(
        unsafe { get_string_status::<P0>(f.c, FMI2_PENDING_STATUS, &mut s) },
        fmi2Discard
    );
    assert_eq!(f.state(), State::StepComplete);
    assert_eq!(unsafe { get_status::<P0>(f.c, 99, &mut st) }, fmi2Error);
}

/// The same interface always gives the same GUID; one changed attribute gives another.
#[test]
fn the_guid_follows_the_table() {
    assert_eq!(guid::<P0>(), guid::<P0>());
    assert_ne!(guid::<P0>(), guid::<Probe<1>>());
    assert!(model_description_xml::<P0>().contains(&format!("guid=\"{}\"", guid::<P0>())));
}

#[test]
fn the_probe_table_is_valid() {
    P0::variables().validate().unwrap();
    Probe::<1>::variables().validate().unwrap();
}

/// Needed by `Fmu::in_state` for the loggers to see a C string with `%` in the instance name.
#[test]
fn instance_names_with_percent() {
    let (c, log) = Fmu::<P0>::try_new("inst %s %n", &guid::<P0>(), FMI2_MODEL_EXCHANGE, None);
    assert!(c.is_null());
    assert!(log.borrow()[0].2.contains("co-simulation"));
}
