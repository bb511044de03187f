//! C-ABI misuse suite: what a careless or hostile master can do to our FMUs through the plain C
//! interface, and what the FMI 2.0 standard says must happen (§4.2.4; docs/fmi-layer.md).
//!
//! The test loads each built `.so` with `dlopen`/`dlsym` and shares none of the crate's Rust types:
//! every signature below is written from the FMI 2.0 headers (fmi2Functions.h, fmi2FunctionTypes.h),
//! so a mismatch between our exports and the standard shows up here instead of being compiled away.
//!
//! For each of the 34 functions and each reachable state, the suite
//! - drives a fresh instance into the state (StartAndEnd = no instance: the component is NULL);
//! - calls the function with valid arguments, with NULL pointers, and with garbage (unknown value
//!   references, negative or NaN step sizes, unknown status kinds, corrupt serialized states), as far as
//!   the C API lets a master pass them without undefined behaviour on its own side;
//! - checks the returned status against the state table, that every fmi2Error on an instance was
//!   reported through the logger, and that the instance is still usable the way the standard promises
//!   after any outcome (fmi2Reset then a complete short run; an instance in the Error state may only
//!   be reset, freed, restored from an FMU state, or read for debugging).
//!
//! States: StepFailed is reached only if something makes DoStep return fmi2Discard (in this order: a
//! dive into the ground, `altitude0` = 0.02 m and `theta0` = -0.5 rad set in Instantiated, then
//! default steps until one is discarded; then each Real input at NaN and ±1e30 after a first
//! step, each Real parameter at NaN and ±1e30 set in Instantiated); otherwise it is skipped, and
//! said so (the controller cannot discard). StepInProgress and
//! StepCanceled need an asynchronous DoStep (canRunAsynchronuously="true", which neither FMU declares):
//! DoStep never returns fmi2Pending, so no master can reach them; the suite checks the flag is absent.
//!
//! The logger: fmi2CallbackLogger is a C variadic function, and stable Rust cannot define one
//! (`c_variadic` is unstable). Pretending a non-variadic Rust fn is variadic happens to work on
//! x86-64 but is undefined behaviour, so instead the test compiles the test masters' C logger
//! (`crates/test-kit/src/c_logger.c`) with the system C compiler (`cc`, which cargo's linker needs anyway)
//! into a tiny .so, dlopens it, and passes that function pointer to fmi2Instantiate. The C logger formats the message with vsnprintf and hands the
//! result to a plain (non-variadic) Rust `extern "C"` sink through the componentEnvironment pointer.

use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

use animalopter_test_kit::c_logger;
use animalopter_test_kit::fmu_so::{shared_library, staged, Description, Var, MODEL_IDENTIFIERS};

// ---------------------------------------------------------------------------------------------
// FMI 2.0 C types, from the standard's headers.

type Component = *mut c_void;
type FmuState = *mut c_void;
type Status = c_int;
type Vr = u32;

const OK: Status = 0;
const WARNING: Status = 1;
const DISCARD: Status = 2;
const ERROR: Status = 3;

const MODEL_EXCHANGE: c_int = 0;
const CO_SIMULATION: c_int = 1;

// fmi2StatusKind
const DO_STEP_STATUS: c_int = 0;
const PENDING_STATUS: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

#[repr(C)]
struct CallbackFunctions {
    logger: *const c_void,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: *const c_void,
    component_environment: *mut c_void,
}

/// Records a violation instead of panicking, so one run lists every deviation from the standard.
macro_rules! check {
    ($fmu:expr, $cond:expr, $($fmt:tt)+) => {
        if !$cond {
            $fmu.violations.borrow_mut().push(format!($($fmt)+));
        }
    };
}

macro_rules! api {
    ($($field:ident = $sym:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The 34 functions, resolved with dlsym from one shared library.
        struct Api { $($field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)* }
        impl Api {
            unsafe fn load(handle: *mut c_void) -> Api {
                Api { $($field: {
                    let name = CString::new($sym).unwrap();
                    let f = libc::dlsym(handle, name.as_ptr());
                    assert!(!f.is_null(), "{} is not exported", $sym);
                    std::mem::transmute::<*mut c_void, unsafe extern "C" fn($($arg),*) $(-> $ret)?>(f)
                },)* }
            }
        }
        /// The exported names, in the order of the standard's header.
        #[allow(dead_code)]
        const NAMES: &[&str] = &[$($sym),*];
    };
}

api! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, c_int, usize, *const *const c_char) -> Status;
    instantiate = "fmi2Instantiate": fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> Status;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> Status;
    terminate = "fmi2Terminate": fn(Component) -> Status;
    reset = "fmi2Reset": fn(Component) -> Status;
    get_real = "fmi2GetReal": fn(Component, *const Vr, usize, *mut f64) -> Status;
    get_integer = "fmi2GetInteger": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_boolean = "fmi2GetBoolean": fn(Component, *const Vr, usize, *mut c_int) -> Status;
    get_string = "fmi2GetString": fn(Component, *const Vr, usize, *mut *const c_char) -> Status;
    set_real = "fmi2SetReal": fn(Component, *const Vr, usize, *const f64) -> Status;
    set_integer = "fmi2SetInteger": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_boolean = "fmi2SetBoolean": fn(Component, *const Vr, usize, *const c_int) -> Status;
    set_string = "fmi2SetString": fn(Component, *const Vr, usize, *const *const c_char) -> Status;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut FmuState) -> Status;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, FmuState) -> Status;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut FmuState) -> Status;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, FmuState, *mut usize) -> Status;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, FmuState, *mut u8, usize) -> Status;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const u8, usize, *mut FmuState) -> Status;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status;
    do_step = "fmi2DoStep": fn(Component, f64, f64, c_int) -> Status;
    cancel_step = "fmi2CancelStep": fn(Component) -> Status;
    get_status = "fmi2GetStatus": fn(Component, c_int, *mut Status) -> Status;
    get_real_status = "fmi2GetRealStatus": fn(Component, c_int, *mut f64) -> Status;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, c_int, *mut c_int) -> Status;
    get_string_status = "fmi2GetStringStatus": fn(Component, c_int, *mut *const c_char) -> Status;
}

// ---------------------------------------------------------------------------------------------
// The logger: a C variadic function, `crates/test-kit/src/c_logger.c` (see the module docs).

/// The test kit's recorder keeps every message the FMU logs.
use animalopter_test_kit::c_logger::{Record as LogRecord, Recorder as LogEnv};

// ---------------------------------------------------------------------------------------------
// One FMU under test.

use animalopter_test_kit::states::State;
const STATES: [State; 7] = State::ALL;

struct Fmu {
    id: &'static str,
    api: Api,
    md: Description,
    guid: CString,
    resources: CString,
    log: Box<LogEnv>,
    callbacks: Box<CallbackFunctions>,
    step: f64,
    /// What makes DoStep return fmi2Discard, if anything does.
    discard_trigger: Option<Trigger>,
    calls: usize,
    /// Deviations from the standard found so far (see `check!`).
    violations: RefCell<Vec<String>>,
}

/// Real variables and values that make a DoStep return fmi2Discard.
#[derive(Debug, Clone)]
struct Trigger {
    name: String,
    vr: Vr,
    value: f64,
    /// More (name, vr, value) set together with the first (the dive sets two parameters).
    also: Vec<(String, Vr, f64)>,
    /// Set in Instantiated (a parameter), else after the first step (an input).
    before_init: bool,
    /// Default steps that succeed before the discard (for parameters set before init).
    steps_before: usize,
}

impl Trigger {
    fn settings(&self) -> Vec<(Vr, f64)> {
        std::iter::once((self.vr, self.value))
            .chain(self.also.iter().map(|(_, vr, v)| (*vr, *v)))
            .collect()
    }
}

/// The dive of the module docs: from 2 cm above the ground, nose 0.5 rad down.
const DIVE: [(&str, f64); 2] = [("altitude0", 0.02), ("theta0", -0.5)];

/// A live instance in a known state, with what a master would know about it.
struct Inst {
    c: Component,
    /// The current communication point.
    time: f64,
    /// An FMU state taken from this instance before it got into `state` (for the Error state: the
    /// recovery point the standard allows).
    saved: FmuState,
}

const BAD_VR: Vr = 0xFFFF_FFF0;

impl Fmu {
    fn load(id: &'static str, logger: *const c_void) -> Fmu {
        let path = CString::new(shared_library(id).to_str().unwrap()).unwrap();
        let handle = unsafe { libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        assert!(!handle.is_null(), "dlopen {id}: {:?}", unsafe {
            CStr::from_ptr(libc::dlerror())
        });
        let api = unsafe { Api::load(handle) };
        let md = Description::read(id);
        let log = LogEnv::new(true);
        let callbacks = Box::new(CallbackFunctions {
            logger,
            allocate_memory: Some(libc::calloc),
            free_memory: Some(libc::free),
            step_finished: null(),
            component_environment: log.env(),
        });
        let resources = format!("file://{}/resources", staged(id).display());
        let step = md.step_size.unwrap_or(1e-3);
        let mut fmu = Fmu {
            id,
            api,
            guid: CString::new(md.guid.clone()).unwrap(),
            md,
            resources: CString::new(resources).unwrap(),
            log,
            callbacks,
            step,
            discard_trigger: None,
            calls: 0,
            violations: RefCell::new(Vec::new()),
        };
        fmu.discard_trigger = fmu.find_discard_trigger();
        fmu
    }

    fn take_log(&self) -> Vec<LogRecord> {
        self.log.take_records()
    }

    fn vars(&self, kind: &str) -> Vec<&Var> {
        let kinds: &[&str] = if kind == "Integer" {
            &["Integer", "Enumeration"]
        } else {
            std::slice::from_ref(&kind)
        };
        self.md
            .vars
            .iter()
            .filter(|v| kinds.contains(&v.kind.as_str()))
            .collect()
    }

    fn real_outputs(&self) -> Vec<Vr> {
        self.md
            .vars
            .iter()
            .filter(|v| v.kind == "Real" && v.causality == "output")
            .map(|v| v.vr)
            .collect()
    }

    fn instantiate_with(&self, guid: *const c_char, kind: c_int) -> Component {
        unsafe {
            (self.api.instantiate)(
                c"misuse".as_ptr(),
                kind,
                guid,
                self.resources.as_ptr(),
                &*self.callbacks,
                0,
                1,
            )
        }
    }

    /// A fresh instance in `state`, or None for StartAndEnd (no instance) and unreachable states.
    fn enter(&self, state: State) -> Option<Inst> {
        if state == State::StartAndEnd {
            return None;
        }
        if state == State::StepFailed && self.discard_trigger.is_none() {
            return None;
        }
        let c = self.instantiate_with(self.guid.as_ptr(), CO_SIMULATION);
        assert!(!c.is_null(), "{}: fmi2Instantiate failed", self.id);
        let early = match &self.discard_trigger {
            Some(t) if state == State::StepFailed && t.before_init => Some(t),
            _ => None,
        };
        if let Some(t) = early {
            for (vr, value) in t.settings() {
                assert_eq!(unsafe { (self.api.set_real)(c, &vr, 1, &value) }, OK);
            }
        }
        let mut inst = Inst {
            c,
            time: self.md.start_time,
            saved: null_mut(),
        };
        let api = &self.api;
        unsafe {
            if state == State::Instantiated {
                assert_eq!((api.get_fmu_state)(c, &mut inst.saved), OK);
                self.take_log();
                return Some(inst);
            }
            assert_eq!((api.setup_experiment)(c, 0, 0.0, inst.time, 0, 0.0), OK);
            assert_eq!((api.enter_initialization_mode)(c), OK);
            if state == State::InitializationMode {
                assert_eq!((api.get_fmu_state)(c, &mut inst.saved), OK);
                self.take_log();
                return Some(inst);
            }
            assert_eq!((api.exit_initialization_mode)(c), OK);
            if let Some(t) = early {
                for _ in 0..t.steps_before {
                    assert_eq!((api.do_step)(c, inst.time, self.step, 1), OK);
                    inst.time += self.step;
                }
                assert_eq!((api.get_fmu_state)(c, &mut inst.saved), OK);
                assert_eq!((api.do_step)(c, inst.time, self.step, 1), DISCARD);
                self.take_log();
                return Some(inst);
            }
            let status = (api.do_step)(c, inst.time, self.step, 1);
            assert!(
                status == OK || status == WARNING,
                "{}: first DoStep {status}",
                self.id
            );
            inst.time += self.step;
            assert_eq!((api.get_fmu_state)(c, &mut inst.saved), OK);
            match state {
                State::StepComplete => {}
                State::StepFailed => {
                    let t = self.discard_trigger.as_ref().unwrap();
                    assert_eq!((api.set_real)(c, &t.vr, 1, &t.value), OK);
                    assert_eq!((api.do_step)(c, inst.time, self.step, 1), DISCARD);
                }
                State::Terminated => assert_eq!((api.terminate)(c), OK),
                State::Error => {
                    // An illegal call (ExitInitializationMode in StepComplete) must give fmi2Error.
                    assert_eq!((api.exit_initialization_mode)(c), ERROR);
                }
                _ => unreachable!(),
            }
        }
        self.take_log();
        Some(inst)
    }

    /// Looks for a way into StepFailed: each Real input at NaN and ±1e30 after a first step, then
    /// each Real parameter at NaN and ±1e30, set in Instantiated. Returns the first that makes DoStep discard.
    fn find_discard_trigger(&self) -> Option<Trigger> {
        if let Some(t) = self.find_dive_trigger() {
            return Some(t);
        }
        let reals = |causality: &str| -> Vec<(String, Vr)> {
            self.md
                .vars
                .iter()
                .filter(|v| v.kind == "Real" && v.causality == causality)
                .map(|v| (v.name.clone(), v.vr))
                .collect()
        };
        for (name, vr) in reals("input") {
            for value in [f64::NAN, 1e30, -1e30] {
                let inst = self.enter(State::StepComplete).unwrap();
                let status = unsafe {
                    let set = (self.api.set_real)(inst.c, &vr, 1, &value);
                    if set == OK {
                        (self.api.do_step)(inst.c, inst.time, self.step, 1)
                    } else {
                        set
                    }
                };
                self.free(inst);
                self.take_log();
                if status == DISCARD {
                    let before_init = false;
                    return Some(Trigger {
                        name,
                        vr,
                        value,
                        also: vec![],
                        before_init,
                        steps_before: 0,
                    });
                }
            }
        }
        let parameters = reals("parameter");
        for ((name, vr), value) in parameters
            .iter()
            .flat_map(|p| [f64::NAN, 1e30, -1e30].map(|x| (p.clone(), x)))
        {
            let c = self.instantiate_with(self.guid.as_ptr(), CO_SIMULATION);
            let t0 = self.md.start_time;
            let discarded = unsafe {
                (self.api.set_real)(c, &vr, 1, &value) == OK
                    && (self.api.setup_experiment)(c, 0, 0.0, t0, 0, 0.0) == OK
                    && (self.api.enter_initialization_mode)(c) == OK
                    && (self.api.exit_initialization_mode)(c) == OK
                    && (self.api.do_step)(c, t0, self.step, 1) == DISCARD
            };
            unsafe { (self.api.free_instance)(c) };
            self.take_log();
            if discarded {
                let before_init = true;
                return Some(Trigger {
                    name,
                    vr,
                    value,
                    also: vec![],
                    before_init,
                    steps_before: 0,
                });
            }
        }
        None
    }

    /// The dive ([`DIVE`]), if the FMU has those parameters: counts the default steps that
    /// succeed before the first discard (at most 2 s of flight). Debug logging is off: the
    /// discard's reason reaches the logger anyway, and the ground ends the simulation
    /// (fmi2Terminated true).
    fn find_dive_trigger(&self) -> Option<Trigger> {
        let vars: Vec<(String, Vr, f64)> = DIVE
            .iter()
            .map(|(name, value)| {
                let v = self
                    .md
                    .vars
                    .iter()
                    .find(|v| v.name == *name && v.kind == "Real")?;
                Some((v.name.clone(), v.vr, *value))
            })
            .collect::<Option<_>>()?;
        let c = self.instantiate_with(self.guid.as_ptr(), CO_SIMULATION);
        let t0 = self.md.start_time;
        let mut steps = 0;
        let mut terminated: c_int = -1;
        let discarded = unsafe {
            let ready = (self.api.set_debug_logging)(c, 0, 0, null()) == OK
                && vars
                    .iter()
                    .all(|(_, vr, value)| (self.api.set_real)(c, vr, 1, value) == OK)
                && (self.api.setup_experiment)(c, 0, 0.0, t0, 0, 0.0) == OK
                && (self.api.enter_initialization_mode)(c) == OK
                && (self.api.exit_initialization_mode)(c) == OK;
            let mut last = if ready { OK } else { ERROR };
            while last == OK && (steps as f64) * self.step < 2.0 {
                last = (self.api.do_step)(c, t0 + steps as f64 * self.step, self.step, 1);
                if last == OK {
                    steps += 1;
                }
            }
            if last == DISCARD {
                assert_eq!(
                    (self.api.get_boolean_status)(c, TERMINATED, &mut terminated),
                    OK
                );
            }
            (self.api.free_instance)(c);
            last == DISCARD
        };
        let log = self.take_log();
        if discarded {
            assert!(
                log.iter()
                    .any(|r| r.status == DISCARD && r.message.contains("ground")),
                "{}: the dive's discard must say why, with debug logging off (log: {log:?})",
                self.id
            );
            assert_eq!(
                terminated, 1,
                "{}: the ground ends the simulation: fmi2Terminated",
                self.id
            );
        }
        let mut vars = vars.into_iter();
        let (name, vr, value) = vars.next()?;
        discarded.then(|| Trigger {
            name,
            vr,
            value,
            also: vars.collect(),
            before_init: true,
            steps_before: steps,
        })
    }

    fn free(&self, inst: Inst) {
        unsafe {
            if !inst.saved.is_null() {
                let mut saved = inst.saved;
                (self.api.free_fmu_state)(inst.c, &mut saved);
            }
            (self.api.free_instance)(inst.c);
        }
    }

    /// After any call: the standard promises fmi2Reset works (except on a freed instance) and leads to
    /// Instantiated, from where a complete short run must succeed with finite outputs.
    fn check_usable(&mut self, inst: &Inst, what: &str) {
        let api = &self.api;
        let outputs = self.real_outputs();
        let mut values = vec![f64::NAN; outputs.len()];
        unsafe {
            let c = inst.c;
            let t0 = self.md.start_time;
            let steps = [
                ("Reset", (api.reset)(c)),
                (
                    "SetupExperiment",
                    (api.setup_experiment)(c, 0, 0.0, t0, 0, 0.0),
                ),
                (
                    "EnterInitializationMode",
                    (api.enter_initialization_mode)(c),
                ),
                ("ExitInitializationMode", (api.exit_initialization_mode)(c)),
                ("DoStep", (api.do_step)(c, t0, self.step, 1)),
                (
                    "GetReal",
                    (api.get_real)(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()),
                ),
            ];
            for (name, status) in steps {
                check!(
                    self,
                    status == OK || status == WARNING,
                    "{}: after {what}, {name} returned {status}: the instance is no longer usable",
                    self.id
                );
            }
        }
        check!(
            self,
            values.iter().all(|v| v.is_finite()),
            "{}: after {what}, outputs are not finite: {values:?}",
            self.id
        );
        self.calls += 6;
        self.take_log();
    }
}

// ---------------------------------------------------------------------------------------------
// The state table (FMI 2.0 §4.2.4), for the states this suite reaches.

use State::*;

/// What a call may return. `Lenient` marks the Error state's "for debugging only" reads, which the
/// standard allows but does not require to succeed.
#[derive(Debug, Clone, Copy)]
enum Expect {
    Is(&'static [Status]),
    Lenient,
    /// A void function, or one whose result the standard leaves open: only "no crash".
    NoCrash,
}

const E_OK: Expect = Expect::Is(&[OK]);
const E_ERR: Expect = Expect::Is(&[ERROR]);

fn ok_if(allowed: bool) -> Expect {
    if allowed {
        E_OK
    } else {
        E_ERR
    }
}

/// Valid-argument reads: OK where readable, allowed-but-not-required in Error, Error elsewhere.
fn read_expect(s: State) -> Expect {
    if s.readable() {
        E_OK
    } else if s == Error {
        Expect::Lenient
    } else {
        E_ERR
    }
}

/// Settability of a variable in a state (FMI 2.0 §4.2.4): inputs and tunable
/// parameters in Instantiated, InitializationMode and StepComplete; fixed parameters (initial exact)
/// only before initialization ends; outputs, calculated parameters and the independent variable never.
fn settable(var: &Var, s: State) -> bool {
    match (var.causality.as_str(), var.variability.as_str()) {
        ("input", _) | ("parameter", "tunable") => s.writable(),
        ("parameter", _) => matches!(s, Instantiated | InitializationMode),
        _ => false,
    }
}

// ---------------------------------------------------------------------------------------------
// The calls.

/// A predicate picking one class of variables.
type VarClass = fn(&Var) -> bool;

/// One probe: a description, the call (given the instance or None for a NULL component), and what
/// it may return. Probes that free or replace the instance say so.
struct Outcome {
    status: Option<Status>,
    freed: bool,
}

fn status(s: Status) -> Outcome {
    Outcome {
        status: Some(s),
        freed: false,
    }
}

impl Fmu {
    /// Runs every probe of `function` in `state`; returns the number of probes.
    fn probe(&mut self, function: &str, state: State) -> usize {
        let variants = self.variants(function, state);
        let n = variants.len();
        for (label, expect) in variants {
            let inst = self.enter(state);
            let c = inst.as_ref().map_or(null_mut(), |i| i.c);
            let what = format!("{function}({label}) in {state:?}");
            let outcome = self.call(function, label, state, inst.as_ref());
            self.calls += 1;
            let log = self.take_log();
            if let Some(got) = outcome.status {
                let fine = match expect {
                    Expect::Is(allowed) => allowed.contains(&got),
                    Expect::Lenient => [OK, WARNING, ERROR].contains(&got),
                    Expect::NoCrash => true,
                };
                check!(
                    self,
                    fine,
                    "{}: {what} returned {got}, expected {expect:?}",
                    self.id
                );
                if got == ERROR && !c.is_null() {
                    check!(
                        self,
                        log.iter().any(|r| r.status >= ERROR),
                        "{}: {what} returned fmi2Error but logged no error (log: {log:?})",
                        self.id
                    );
                }
            }
            if let Some(inst) = inst {
                if !outcome.freed {
                    self.check_usable(&inst, &what);
                    self.free(inst);
                }
            }
            self.take_log();
        }
        n
    }

    /// The argument variants of `function` and their expected results in `state`.
    fn variants(&self, function: &str, s: State) -> Vec<(&'static str, Expect)> {
        let null_c = s == StartAndEnd;
        // With a NULL component every function taking one must fail cleanly.
        let reject_null = |list: Vec<(&'static str, Expect)>| -> Vec<(&'static str, Expect)> {
            if null_c {
                list.into_iter().map(|(l, _)| (l, E_ERR)).collect()
            } else {
                list
            }
        };
        let state_fns = if s == Error {
            Expect::Lenient
        } else {
            ok_if(s.alive())
        };
        match function {
            "fmi2GetTypesPlatform" | "fmi2GetVersion" => vec![("", Expect::NoCrash)],
            "fmi2SetDebugLogging" => reject_null(vec![
                ("on, all categories", ok_if(s.alive())),
                ("off", ok_if(s.alive())),
                ("each declared category", ok_if(s.alive())),
                ("n=1, categories=NULL", E_ERR),
            ]),
            "fmi2Instantiate" => vec![
                ("valid, beside the instance", Expect::NoCrash),
                ("wrong GUID", Expect::NoCrash),
                ("fmuType=ModelExchange", Expect::NoCrash),
                ("fmuType=7", Expect::NoCrash),
                ("functions=NULL", Expect::NoCrash),
                ("logger=NULL", Expect::NoCrash),
                ("GUID=NULL", Expect::NoCrash),
                ("instanceName=NULL", Expect::NoCrash),
                ("resourceLocation variants", Expect::NoCrash),
            ],
            "fmi2FreeInstance" => vec![("", Expect::NoCrash)],
            "fmi2SetupExperiment" => reject_null(vec![
                ("no tolerance, no stop", ok_if(s == Instantiated)),
                ("tolerance and stop time", ok_if(s == Instantiated)),
            ]),
            "fmi2EnterInitializationMode" => reject_null(vec![("", ok_if(s == Instantiated))]),
            "fmi2ExitInitializationMode" => reject_null(vec![("", ok_if(s == InitializationMode))]),
            "fmi2Terminate" => {
                reject_null(vec![("", ok_if(matches!(s, StepComplete | StepFailed)))])
            }
            "fmi2Reset" => reject_null(vec![("", ok_if(s.alive()))]),
            "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => {
                reject_null(vec![
                    ("all variables of the type", read_expect(s)),
                    ("nvr=0, NULL arrays", read_expect(s)),
                    ("unknown vr", E_ERR),
                    ("vr=NULL, nvr=1", E_ERR),
                    ("value=NULL, nvr=1", E_ERR),
                ])
            }
            "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => {
                let kind = function.trim_start_matches("fmi2Set");
                let mut list = vec![
                    ("nvr=0, NULL arrays", ok_if(s.writable())),
                    ("unknown vr", E_ERR),
                    ("vr=NULL, nvr=1", E_ERR),
                    ("value=NULL, nvr=1", E_ERR),
                ];
                for (label, var) in self.set_candidates(kind) {
                    list.push((label, ok_if(settable(var, s))));
                }
                reject_null(list)
            }
            "fmi2GetFMUstate" => reject_null(vec![("valid", state_fns), ("FMUstate*=NULL", E_ERR)]),
            "fmi2SetFMUstate" => reject_null(vec![
                // The recovery path after an fmi2Error: restoring an earlier state must work.
                ("a state saved earlier", ok_if(s.alive())),
                ("NULL", E_ERR),
            ]),
            "fmi2FreeFMUstate" => reject_null(vec![
                ("valid", state_fns),
                ("*FMUstate == NULL (ignored)", state_fns),
                ("FMUstate*=NULL", Expect::Is(&[OK, ERROR])),
            ]),
            "fmi2SerializedFMUstateSize" => reject_null(vec![
                ("valid", state_fns),
                ("state=NULL", E_ERR),
                ("size=NULL", E_ERR),
            ]),
            "fmi2SerializeFMUstate" => reject_null(vec![
                ("valid", state_fns),
                ("buffer one byte short", E_ERR),
                ("buffer=NULL", E_ERR),
                ("state=NULL", E_ERR),
            ]),
            "fmi2DeSerializeFMUstate" => reject_null(vec![
                ("valid bytes, then SetFMUstate", state_fns),
                ("garbage bytes", E_ERR),
                ("truncated bytes", E_ERR),
                ("empty", E_ERR),
                ("bytes=NULL, size=16", E_ERR),
                ("FMUstate*=NULL", E_ERR),
            ]),
            "fmi2GetDirectionalDerivative" => {
                let provided = self.md.capability("providesDirectionalDerivative");
                let e = if provided { read_expect(s) } else { E_ERR };
                reject_null(vec![("one output wrt one input", e)])
            }
            "fmi2SetRealInputDerivatives" => {
                let provided = self.md.capability("canInterpolateInputs");
                reject_null(vec![(
                    "first derivative of one input",
                    ok_if(provided && s.writable()),
                )])
            }
            "fmi2GetRealOutputDerivatives" => {
                let provided = self.md.max_output_derivative_order() > 0;
                let allowed = matches!(s, StepComplete | StepFailed | Terminated);
                reject_null(vec![(
                    "first derivative of one output",
                    ok_if(provided && allowed),
                )])
            }
            "fmi2DoStep" => {
                let e = if s == StepComplete {
                    Expect::Is(&[OK, WARNING])
                } else {
                    E_ERR
                };
                reject_null(vec![
                    ("one default step", e),
                    ("step size 0", E_ERR),
                    ("step size -h", E_ERR),
                    ("step size NaN", E_ERR),
                    ("communication point not the current time", E_ERR),
                ])
            }
            // Legal only in StepInProgress, which these FMUs cannot reach.
            "fmi2CancelStep" => reject_null(vec![("", E_ERR)]),
            "fmi2GetStatus"
            | "fmi2GetRealStatus"
            | "fmi2GetIntegerStatus"
            | "fmi2GetBooleanStatus"
            | "fmi2GetStringStatus" => {
                let q = s.status_queries();
                // FMI 2.0 §4.2.3: a status the slave cannot give yields fmi2Discard.
                let available = match function {
                    "fmi2GetRealStatus" | "fmi2GetBooleanStatus" => ok_if(q),
                    _ if q => Expect::Is(&[OK, DISCARD]),
                    _ => E_ERR,
                };
                let unknown_kind = if q {
                    Expect::Is(&[DISCARD, ERROR])
                } else {
                    E_ERR
                };
                reject_null(vec![
                    ("the kind of this type", available),
                    ("status kind 99", unknown_kind),
                    ("value=NULL", E_ERR),
                ])
            }
            other => panic!("no probes for {other}"),
        }
    }

    /// Variables to try fmi2Set<kind> on: one of each causality/variability class present.
    fn set_candidates(&self, kind: &str) -> Vec<(&'static str, &Var)> {
        let vars = self.vars(kind);
        let mut out = Vec::new();
        let classes: [(&str, VarClass); 5] = [
            ("an input at its start", |v| v.causality == "input"),
            ("a fixed parameter at its start", |v| {
                v.causality == "parameter" && v.variability != "tunable"
            }),
            ("a tunable parameter at its start", |v| {
                v.causality == "parameter" && v.variability == "tunable"
            }),
            ("an output", |v| v.causality == "output"),
            ("a calculated parameter", |v| {
                v.causality == "calculatedParameter"
            }),
        ];
        for (label, class) in classes {
            if let Some(var) = vars.iter().find(|v| class(v)) {
                out.push((label, *var));
            }
        }
        out
    }

    /// A value to set `var` to: its start, else a harmless default of its type.
    fn value_of(var: &Var) -> String {
        var.start
            .clone()
            .unwrap_or_else(|| match var.kind.as_str() {
                "Boolean" => "false".into(),
                "String" => String::new(),
                "Enumeration" | "Integer" => "1".into(),
                _ => "0".into(),
            })
    }

    /// Performs one probe.
    fn call(&self, function: &str, label: &str, s: State, inst: Option<&Inst>) -> Outcome {
        let c = inst.map_or(null_mut(), |i| i.c);
        let time = inst.map_or(self.md.start_time, |i| i.time);
        let step = self.step;
        let api = &self.api;
        unsafe {
            match function {
                "fmi2GetTypesPlatform" => {
                    let p = (api.get_types_platform)();
                    assert_eq!(CStr::from_ptr(p).to_str().unwrap(), "default");
                    status(OK)
                }
                "fmi2GetVersion" => {
                    let p = (api.get_version)();
                    assert_eq!(CStr::from_ptr(p).to_str().unwrap(), "2.0");
                    status(OK)
                }
                "fmi2SetDebugLogging" => {
                    let names: Vec<CString> = self
                        .md
                        .log_categories
                        .iter()
                        .map(|n| CString::new(n.as_str()).unwrap())
                        .collect();
                    let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                    match label {
                        "on, all categories" => status((api.set_debug_logging)(c, 1, 0, null())),
                        "off" => status((api.set_debug_logging)(c, 0, 0, null())),
                        "each declared category" => {
                            status((api.set_debug_logging)(c, 1, ptrs.len(), ptrs.as_ptr()))
                        }
                        _ => status((api.set_debug_logging)(c, 1, 1, null())),
                    }
                }
                "fmi2Instantiate" => {
                    self.probe_instantiate(label);
                    status(OK)
                }
                "fmi2FreeInstance" => {
                    // The saved FMU state needs its instance to be freed, so it goes first.
                    if let Some(inst) = inst.filter(|i| !i.saved.is_null()) {
                        let mut saved = inst.saved;
                        (api.free_fmu_state)(c, &mut saved);
                    }
                    (api.free_instance)(c);
                    Outcome {
                        status: None,
                        freed: true,
                    }
                }
                "fmi2SetupExperiment" => status(match label {
                    "no tolerance, no stop" => (api.setup_experiment)(c, 0, 0.0, time, 0, 0.0),
                    _ => (api.setup_experiment)(c, 1, 1e-6, time, 1, time + 1.0),
                }),
                "fmi2EnterInitializationMode" => status((api.enter_initialization_mode)(c)),
                "fmi2ExitInitializationMode" => status((api.exit_initialization_mode)(c)),
                "fmi2Terminate" => status((api.terminate)(c)),
                "fmi2Reset" => status((api.reset)(c)),
                "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => {
                    status(self.probe_get(function, label, c, s))
                }
                "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => {
                    status(self.probe_set(function, label, c))
                }
                "fmi2GetFMUstate" => {
                    if label == "valid" {
                        let mut state: FmuState = null_mut();
                        let st = (api.get_fmu_state)(c, &mut state);
                        if st == OK {
                            assert!(!state.is_null(), "{}: GetFMUstate OK but NULL", self.id);
                            assert_eq!((api.free_fmu_state)(c, &mut state), OK);
                            assert!(state.is_null(), "FreeFMUstate must set the pointer to NULL");
                        }
                        status(st)
                    } else {
                        status((api.get_fmu_state)(c, null_mut()))
                    }
                }
                "fmi2SetFMUstate" => {
                    let saved = if label == "NULL" {
                        null_mut()
                    } else {
                        inst.map_or(null_mut(), |i| i.saved)
                    };
                    status((api.set_fmu_state)(c, saved))
                }
                "fmi2FreeFMUstate" => match label {
                    "valid" => {
                        let mut state: FmuState = null_mut();
                        if !c.is_null() {
                            let got = (api.get_fmu_state)(c, &mut state);
                            if got != OK {
                                // Only allowed in the Error state (Lenient); nothing to free then.
                                return status(got);
                            }
                        }
                        status((api.free_fmu_state)(c, &mut state))
                    }
                    "*FMUstate == NULL (ignored)" => {
                        let mut state: FmuState = null_mut();
                        status((api.free_fmu_state)(c, &mut state))
                    }
                    _ => status((api.free_fmu_state)(c, null_mut())),
                },
                "fmi2SerializedFMUstateSize" => {
                    let saved = inst.map_or(null_mut(), |i| i.saved);
                    let mut size = 0usize;
                    status(match label {
                        "valid" => {
                            let st = (api.serialized_fmu_state_size)(c, saved, &mut size);
                            assert!(st != OK || size > 0, "{}: serialized size 0", self.id);
                            st
                        }
                        "state=NULL" => (api.serialized_fmu_state_size)(c, null_mut(), &mut size),
                        _ => (api.serialized_fmu_state_size)(c, saved, null_mut()),
                    })
                }
                "fmi2SerializeFMUstate" => {
                    let saved = inst.map_or(null_mut(), |i| i.saved);
                    let bytes = self.serialized(c, saved);
                    let n = bytes.as_ref().map_or(64, Vec::len);
                    let mut buf = vec![0u8; n];
                    status(match label {
                        "valid" => (api.serialize_fmu_state)(c, saved, buf.as_mut_ptr(), n),
                        "buffer one byte short" => {
                            (api.serialize_fmu_state)(c, saved, buf.as_mut_ptr(), n - 1)
                        }
                        "buffer=NULL" => (api.serialize_fmu_state)(c, saved, null_mut(), n),
                        _ => (api.serialize_fmu_state)(c, null_mut(), buf.as_mut_ptr(), n),
                    })
                }
                "fmi2DeSerializeFMUstate" => {
                    let saved = inst.map_or(null_mut(), |i| i.saved);
                    let bytes = self.serialized(c, saved).unwrap_or_else(|| vec![0xA5; 64]);
                    let mut state: FmuState = null_mut();
                    let st = match label {
                        "valid bytes, then SetFMUstate" => {
                            let st = (api.deserialize_fmu_state)(
                                c,
                                bytes.as_ptr(),
                                bytes.len(),
                                &mut state,
                            );
                            if st == OK {
                                assert_eq!((api.set_fmu_state)(c, state), OK);
                            }
                            st
                        }
                        "garbage bytes" => {
                            let garbage: Vec<u8> =
                                (0..bytes.len()).map(|i| (i * 37 + 11) as u8).collect();
                            (api.deserialize_fmu_state)(
                                c,
                                garbage.as_ptr(),
                                garbage.len(),
                                &mut state,
                            )
                        }
                        "truncated bytes" => (api.deserialize_fmu_state)(
                            c,
                            bytes.as_ptr(),
                            bytes.len() / 2,
                            &mut state,
                        ),
                        "empty" => (api.deserialize_fmu_state)(c, bytes.as_ptr(), 0, &mut state),
                        "bytes=NULL, size=16" => {
                            (api.deserialize_fmu_state)(c, null(), 16, &mut state)
                        }
                        _ => {
                            (api.deserialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), null_mut())
                        }
                    };
                    if !state.is_null() {
                        (api.free_fmu_state)(c, &mut state);
                    }
                    status(st)
                }
                "fmi2GetDirectionalDerivative" => {
                    let out = self.first_vr("Real", "output");
                    let input = self.first_vr("Real", "input");
                    let dv_known = [1.0];
                    let mut dv_unknown = [0.0];
                    status((api.get_directional_derivative)(
                        c,
                        &out,
                        1,
                        &input,
                        1,
                        dv_known.as_ptr(),
                        dv_unknown.as_mut_ptr(),
                    ))
                }
                "fmi2SetRealInputDerivatives" => {
                    let input = self.first_vr("Real", "input");
                    status((api.set_real_input_derivatives)(c, &input, 1, &1, &0.0))
                }
                "fmi2GetRealOutputDerivatives" => {
                    let out = self.first_vr("Real", "output");
                    let mut value = 0.0;
                    status((api.get_real_output_derivatives)(
                        c, &out, 1, &1, &mut value,
                    ))
                }
                "fmi2DoStep" => status(match label {
                    "one default step" => (api.do_step)(c, time, step, 1),
                    "step size 0" => (api.do_step)(c, time, 0.0, 1),
                    "step size -h" => (api.do_step)(c, time, -step, 1),
                    "step size NaN" => (api.do_step)(c, time, f64::NAN, 1),
                    _ => (api.do_step)(c, time + 10.0 * step, step, 1),
                }),
                "fmi2CancelStep" => status((api.cancel_step)(c)),
                "fmi2GetStatus"
                | "fmi2GetRealStatus"
                | "fmi2GetIntegerStatus"
                | "fmi2GetBooleanStatus"
                | "fmi2GetStringStatus" => status(self.probe_status(function, label, c, s, time)),
                other => panic!("no call for {other}"),
            }
        }
    }

    fn first_vr(&self, kind: &str, causality: &str) -> Vr {
        self.md
            .vars
            .iter()
            .find(|v| v.kind == kind && v.causality == causality)
            .map_or(BAD_VR, |v| v.vr)
    }

    /// Serializes `saved` (None if the FMU refuses, e.g. in the Error state or with no instance).
    fn serialized(&self, c: Component, saved: FmuState) -> Option<Vec<u8>> {
        if c.is_null() || saved.is_null() {
            return None;
        }
        unsafe {
            let mut size = 0;
            if (self.api.serialized_fmu_state_size)(c, saved, &mut size) != OK {
                return None;
            }
            let mut buf = vec![0u8; size];
            if (self.api.serialize_fmu_state)(c, saved, buf.as_mut_ptr(), size) != OK {
                return None;
            }
            Some(buf)
        }
    }

    unsafe fn probe_instantiate(&self, label: &str) {
        let api = &self.api;
        let resources = self.resources.as_ptr();
        let instantiate = |name: *const c_char,
                           kind: c_int,
                           guid: *const c_char,
                           res: *const c_char,
                           functions: *const CallbackFunctions| {
            (api.instantiate)(name, kind, guid, res, functions, 0, 1)
        };
        let name = c"second".as_ptr();
        let guid = self.guid.as_ptr();
        let functions: *const CallbackFunctions = &*self.callbacks;
        let no_logger = CallbackFunctions {
            logger: null(),
            allocate_memory: Some(libc::calloc),
            free_memory: Some(libc::free),
            step_finished: null(),
            component_environment: null_mut(),
        };
        let must_fail = |c: Component, why: &str| {
            assert!(
                c.is_null(),
                "{}: fmi2Instantiate with {why} must return NULL",
                self.id
            );
        };
        match label {
            "valid, beside the instance" => {
                let c = instantiate(name, CO_SIMULATION, guid, resources, functions);
                assert!(
                    !c.is_null(),
                    "{}: a second instance must be possible",
                    self.id
                );
                (api.free_instance)(c);
            }
            "wrong GUID" => {
                let c = instantiate(
                    name,
                    CO_SIMULATION,
                    c"{not-our-guid}".as_ptr(),
                    resources,
                    functions,
                );
                must_fail(c, "a wrong GUID");
                let log = self.take_log();
                assert!(
                    log.iter().any(|r| r.status >= ERROR),
                    "{}: a wrong GUID must be logged as an error (log: {log:?})",
                    self.id
                );
            }
            "fmuType=ModelExchange" => {
                must_fail(
                    instantiate(name, MODEL_EXCHANGE, guid, resources, functions),
                    "fmuType=ModelExchange",
                );
                let log = self.take_log();
                assert!(
                    log.iter().any(|r| r.status >= ERROR),
                    "{}: ME request not logged",
                    self.id
                );
            }
            "fmuType=7" => must_fail(
                instantiate(name, 7, guid, resources, functions),
                "fmuType=7",
            ),
            "functions=NULL" => must_fail(
                instantiate(name, CO_SIMULATION, guid, resources, null()),
                "functions=NULL",
            ),
            "logger=NULL" => must_fail(
                instantiate(name, CO_SIMULATION, guid, resources, &no_logger),
                "logger=NULL",
            ),
            "GUID=NULL" => must_fail(
                instantiate(name, CO_SIMULATION, null(), resources, functions),
                "GUID=NULL",
            ),
            "instanceName=NULL" => must_fail(
                instantiate(null(), CO_SIMULATION, guid, resources, functions),
                "instanceName=NULL",
            ),
            _ => {
                // Resource locations masters really send, plus NULL and a non-URI:
                // the first must all work; NULL and garbage may be refused but must not crash.
                let dir = staged(self.id).join("resources");
                let dir = dir.to_str().unwrap();
                for uri in [
                    format!("file://{dir}"),
                    format!("file://{dir}/"),
                    format!("file:{dir}"),
                    format!("file:///{}", dir.trim_start_matches('/')),
                ] {
                    let uri = CString::new(uri).unwrap();
                    let c = instantiate(name, CO_SIMULATION, guid, uri.as_ptr(), functions);
                    assert!(
                        !c.is_null(),
                        "{}: resource location {uri:?} refused",
                        self.id
                    );
                    (api.free_instance)(c);
                }
                for res in [null(), c"\x01garbage: not a URI %s%n".as_ptr()] {
                    let c = instantiate(name, CO_SIMULATION, guid, res, functions);
                    if !c.is_null() {
                        (api.free_instance)(c);
                    }
                }
            }
        }
        // The instance already open must be untouched by what happened to the other one:
        // check_usable, run after every probe, verifies it.
    }

    unsafe fn probe_get(&self, function: &str, label: &str, c: Component, s: State) -> Status {
        let kind = function.trim_start_matches("fmi2Get");
        let vrs: Vec<Vr> = self.vars(kind).iter().map(|v| v.vr).collect();
        let n = vrs.len();
        let one = vrs.first().copied().unwrap_or(BAD_VR);
        let api = &self.api;
        // Output buffers of the right C type; `n.max(1)` so a pointer to one element always exists.
        let mut reals = vec![f64::NAN; n.max(1)];
        let mut ints = vec![0 as c_int; n.max(1)];
        let mut strs = vec![null::<c_char>(); n.max(1)];
        let (rp, ip, sp) = (reals.as_mut_ptr(), ints.as_mut_ptr(), strs.as_mut_ptr());
        let get = |vr: *const Vr, nvr: usize, null_values: bool| match kind {
            "Real" => (api.get_real)(c, vr, nvr, if null_values { null_mut() } else { rp }),
            "Integer" => (api.get_integer)(c, vr, nvr, if null_values { null_mut() } else { ip }),
            "Boolean" => (api.get_boolean)(c, vr, nvr, if null_values { null_mut() } else { ip }),
            _ => (api.get_string)(c, vr, nvr, if null_values { null_mut() } else { sp }),
        };
        let st = match label {
            "all variables of the type" => get(vrs.as_ptr(), n, false),
            "nvr=0, NULL arrays" => match kind {
                "Real" => (api.get_real)(c, null(), 0, null_mut()),
                "Integer" => (api.get_integer)(c, null(), 0, null_mut()),
                "Boolean" => (api.get_boolean)(c, null(), 0, null_mut()),
                _ => (api.get_string)(c, null(), 0, null_mut()),
            },
            "unknown vr" => get(&BAD_VR, 1, false),
            "vr=NULL, nvr=1" => get(null(), 1, false),
            _ => get(&one, 1, true),
        };
        // Values must be finite, except in Error and StepFailed, where the state may be the one
        // that could not be stepped (e.g. a NaN parameter).
        if st == OK && label == "all variables of the type" && !matches!(s, Error | StepFailed) {
            match kind {
                "Real" => check!(
                    self,
                    reals[..n].iter().all(|v| v.is_finite()),
                    "{}: GetReal in {s:?} gave non-finite values: {reals:?}",
                    self.id
                ),
                "Boolean" => check!(
                    self,
                    ints[..n].iter().all(|&b| b == 0 || b == 1),
                    "{}: GetBoolean gave {ints:?}",
                    self.id
                ),
                "String" => check!(
                    self,
                    strs[..n].iter().all(|p| !p.is_null()),
                    "{}: GetString gave NULL",
                    self.id
                ),
                _ => {}
            }
        }
        st
    }

    unsafe fn probe_set(&self, function: &str, label: &str, c: Component) -> Status {
        let kind = function.trim_start_matches("fmi2Set");
        let api = &self.api;
        let candidate = self
            .set_candidates(kind)
            .into_iter()
            .find(|(l, _)| *l == label)
            .map(|(_, v)| v.clone());
        let (vr, text) = match &candidate {
            Some(var) => (var.vr, Self::value_of(var)),
            None => (
                self.vars(kind).first().map_or(BAD_VR, |v| v.vr),
                String::from("0"),
            ),
        };
        let vr = if label == "unknown vr" { BAD_VR } else { vr };
        let vr_ptr: *const Vr = if label == "vr=NULL, nvr=1" {
            null()
        } else {
            &vr
        };
        let null_values = label == "value=NULL, nvr=1";
        let nvr = if label == "nvr=0, NULL arrays" { 0 } else { 1 };
        let vr_ptr = if nvr == 0 { null() } else { vr_ptr };
        let cstr = CString::new(text.clone()).unwrap();
        match kind {
            "Real" => {
                let v: f64 = text.parse().unwrap_or(0.0);
                (api.set_real)(
                    c,
                    vr_ptr,
                    nvr,
                    if null_values || nvr == 0 { null() } else { &v },
                )
            }
            "Integer" => {
                let v: c_int = text.parse().unwrap_or(1);
                (api.set_integer)(
                    c,
                    vr_ptr,
                    nvr,
                    if null_values || nvr == 0 { null() } else { &v },
                )
            }
            "Boolean" => {
                let v: c_int = (text == "true" || text == "1") as c_int;
                (api.set_boolean)(
                    c,
                    vr_ptr,
                    nvr,
                    if null_values || nvr == 0 { null() } else { &v },
                )
            }
            _ => {
                let p = cstr.as_ptr();
                (api.set_string)(
                    c,
                    vr_ptr,
                    nvr,
                    if null_values || nvr == 0 { null() } else { &p },
                )
            }
        }
    }

    unsafe fn probe_status(
        &self,
        function: &str,
        label: &str,
        c: Component,
        s: State,
        time: f64,
    ) -> Status {
        let api = &self.api;
        let (kind, null_value) = match label {
            "the kind of this type" => (
                match function {
                    "fmi2GetRealStatus" => LAST_SUCCESSFUL_TIME,
                    "fmi2GetBooleanStatus" => TERMINATED,
                    "fmi2GetStringStatus" => PENDING_STATUS,
                    _ => DO_STEP_STATUS,
                },
                false,
            ),
            "status kind 99" => (99, false),
            _ => (DO_STEP_STATUS, true),
        };
        let mut st_value: Status = -1;
        let mut real = f64::NAN;
        let mut int: c_int = -1;
        let mut text: *const c_char = null();
        let st = match function {
            "fmi2GetStatus" => (api.get_status)(
                c,
                kind,
                if null_value {
                    null_mut()
                } else {
                    &mut st_value
                },
            ),
            "fmi2GetRealStatus" => (api.get_real_status)(
                c,
                if null_value {
                    LAST_SUCCESSFUL_TIME
                } else {
                    kind
                },
                if null_value { null_mut() } else { &mut real },
            ),
            "fmi2GetIntegerStatus" => {
                (api.get_integer_status)(c, kind, if null_value { null_mut() } else { &mut int })
            }
            "fmi2GetBooleanStatus" => (api.get_boolean_status)(
                c,
                if null_value { TERMINATED } else { kind },
                if null_value { null_mut() } else { &mut int },
            ),
            _ => (api.get_string_status)(c, kind, if null_value { null_mut() } else { &mut text }),
        };
        if st == OK && label == "the kind of this type" {
            match function {
                // The last successful time is the current communication point; after a discarded
                // step the slave may report how far it got, so in StepFailed it may lie inside it.
                "fmi2GetRealStatus" => {
                    let tol = 1e-12 * time.abs().max(1.0);
                    let upper = if s == StepFailed {
                        time + self.step
                    } else {
                        time
                    };
                    check!(
                        self,
                        real >= time - tol && real <= upper + tol,
                        "{}: fmi2LastSuccessfulTime {real} in {s:?}, expected {time}..{upper}",
                        self.id
                    );
                }
                "fmi2GetBooleanStatus" => check!(
                    self,
                    int == 0 || int == 1,
                    "{}: fmi2Terminated status {int}",
                    self.id
                ),
                _ => {}
            }
        }
        st
    }
}

// ---------------------------------------------------------------------------------------------

fn run_suite(id: &'static str, logger: *const c_void) -> Vec<String> {
    let mut fmu = Fmu::load(id, logger);
    assert!(
        !fmu.md.capability("canRunAsynchronuously"),
        "{id} declares canRunAsynchronuously: StepInProgress/StepCanceled would be reachable and need probes"
    );
    match &fmu.discard_trigger {
        Some(t) => println!(
            "{id}: StepFailed reached by setting {} = {}{} {} and stepping {} times",
            t.name,
            t.value,
            t.also
                .iter()
                .map(|(n, _, v)| format!(", {n} = {v}"))
                .collect::<String>(),
            if t.before_init {
                "in Instantiated"
            } else {
                "after a first step"
            },
            t.steps_before + 1
        ),
        None => println!(
            "{id}: StepFailed skipped: no dive, Real input (NaN, ±1e30) or Real parameter (NaN, ±1e30) makes \
             DoStep return fmi2Discard"
        ),
    }
    println!("{id}: StepInProgress and StepCanceled are unreachable (no asynchronous DoStep)");
    let mut per_state = Vec::new();
    for state in STATES {
        if state == StepFailed && fmu.discard_trigger.is_none() {
            continue;
        }
        let mut probes = 0;
        for function in NAMES {
            probes += fmu.probe(function, state);
        }
        per_state.push((state, probes));
    }
    println!(
        "{id}: probes per state {per_state:?}; {} FMI calls in all",
        fmu.calls
    );
    let total: usize = per_state.iter().map(|(_, n)| n).sum();
    assert!(total >= 34 * 6, "{id}: only {total} probes");
    fmu.violations.into_inner()
}

/// Both FMUs in one test: they share the compiled C logger, and running them one after the other
/// keeps the output readable.
#[test]
fn c_abi_misuse() {
    assert_eq!(NAMES.len(), 34);
    let logger = c_logger::address();
    let mut violations = Vec::new();
    for id in MODEL_IDENTIFIERS {
        violations.extend(run_suite(id, logger));
    }
    assert!(
        violations.is_empty(),
        "{} deviations from the FMI 2.0 state table:\n{}",
        violations.len(),
        violations.join("\n")
    );
}
