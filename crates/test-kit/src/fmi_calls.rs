//! Random FMI call sequences through the generic layer's C entry points
//! (`animalopter_fmi::ffi::*::<M>`), with an independent shadow of the FMI 2.0 co-simulation
//! state machine as the oracle. Shared by the libFuzzer targets (`fuzz/fuzz_targets/*.rs`) and
//! by the stable-Rust smoke test `tests/fmi_fuzz_smoke.rs`
//! (committed seeds plus fixed-seed random sequences): one function, [`run`], turns any byte
//! string into a call sequence and panics on a finding.
//!
//! Why the `ffi` functions and not the `.so` through dlopen: they are exactly what the exported
//! `extern "C"` symbols forward to (one line each, `export_fmi2!`), and calling them in-process
//! lets the sanitizer instrument the whole layer and the models, and lets libFuzzer see the
//! comparisons inside. `tests/nm_exports.rs` and `tests/fmi_misuse.rs` cover the exported symbols.
//!
//! What the master side does is always defined behaviour in C: every pointer passed is NULL, or
//! points to live memory of the right size (random bytes for "garbage" components, states and
//! serialized states), a freed component or state is never passed again, and the logger is a real
//! variadic C function compiled at run time (`crates/test-kit/src/c_logger.c`, shared with
//! `tests/fmi_misuse.rs`).
//!
//! Findings (each a panic): a status outside fmi2OK..fmi2Error (a caught panic shows up as
//! fmi2Fatal), a call the state machine forbids that does not return fmi2Error, an fmi2Error on
//! an instance without an error message to the logger, a wrong state after a call, a non-finite
//! output after a successful step, `fmi2LastSuccessfulTime` not where the shadow says, a
//! serialize → deserialize → serialize round trip that changes bytes, garbage bytes that
//! deserialize, a NULL instance for valid arguments or a non-NULL one for invalid arguments.
//!
//! Cost bounds (so that one input runs in milliseconds): at most [`MAX_CALLS`] calls per input;
//! the parameters in [`Target::pins`] (the plant's strip count, internal step and panel lattice,
//! the controller's model resolution) are set to cheap values right after instantiation and
//! never changed by the fuzzer; a communication step longer than [`MAX_STEP`] is only sent
//! when the layer must refuse it (wrong state, wrong time, past the stop time), else it is
//! shortened to `MAX_STEP`.

use animalopter_fmi::ffi;
use animalopter_fmi::types::fmi2Status::{self, *};
use animalopter_fmi::types::*;
use animalopter_fmi::{Causality, FmuModel, Value, VarType};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

/// Calls per input at most.
pub const MAX_CALLS: usize = 64;
/// Longest communication step actually taken (s).
pub const MAX_STEP: f64 = 0.05;

// ---------------------------------------------------------------------------------------------
// The logger: variadic C (`crates/test-kit/src/c_logger.c`), compiled once per process.

use crate::c_logger;

/// What componentEnvironment points at: the test kit's message recorder.
pub use crate::c_logger::Recorder as LogEnv;

/// The C logger, compiled with `cc` into a shared library and loaded once.
pub fn c_logger() -> fmi2CallbackLogger {
    // SAFETY: the address of `animalopter_test_logger`, a C function with fmi2CallbackLogger's
    // signature.
    Some(unsafe {
        std::mem::transmute::<
            *const c_void,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(c_logger::address())
    })
}

// ---------------------------------------------------------------------------------------------
// What is fuzzed.

/// One FMU model and how to run it cheaply.
pub struct Target {
    /// `file://` URI of the model's resources directory.
    pub resources: CString,
    /// (variable name, value) set right after every successful instantiation and reset, and
    /// never touched by the fuzzer: keeps each input cheap.
    pub pins: Vec<(&'static str, Value)>,
}

/// The plant's resources in the source tree, and its cost pins: 1 strip per wing, 8 internal
/// steps per flapping cycle (the warm-up at initialization is then 160 cheap steps, not 4000).
/// 8, not 4: at 4 (25 ms at the default 10 Hz) RK4 is unstable on the aerodynamic lag states
/// near the default trim (limit ≈ 15 ms at 10 m/s) and the plant refuses every
/// initialization (`tests/fmi_divergence.rs`); 12.5 ms initializes up to V0 ≈ 12 m/s, and
/// faster starts are refused with fmi2Error, which the harness counts as refused calls.
/// The panel method (`aeroModel` = panel, which the fuzzer sets often) is pinned to a 1 × 2
/// lattice per wing, 8 steps per cycle and one cycle of free wake: its initialization grows
/// the wake over warm-up cycles, which at the default 4 × 12 lattice and 80 steps costs
/// seconds under AddressSanitizer and here a few ms.
pub fn plant_target() -> Target {
    Target {
        resources: CString::new(crate::resources::uri::<animalopter_fmu::Plant>()).unwrap(),
        pins: vec![
            ("strip.count", Value::Integer(1)),
            ("integrator.maxStepFraction", Value::Real(0.125)),
            ("panel.chordwise", Value::Integer(1)),
            ("panel.spanwise", Value::Integer(2)),
            ("panel.stepsPerCycle", Value::Integer(8)),
            ("panel.wakeCycles", Value::Integer(1)),
        ],
    }
}

/// The controller's resources and its cost pins: the internal model's cycle averages with 1
/// strip per wing and 10 steps per flapping cycle (initialization then builds the model in a
/// few ms instead of ~0.1 s at the default 20 strips and 100 steps; `docs/reliability.md`).
/// The model is coarser, the code paths are the same. 10, not the parameter's minimum 8: the
/// default vehicle's model is stable at 8 (RK4 on the lag states at 14 m/s, the grid's top),
/// and 10 leaves a margin for the vehicle parameters the fuzzer sets.
pub fn controller_target() -> Target {
    Target {
        resources: CString::new(crate::resources::uri::<nid_controller_fmu::Controller>()).unwrap(),
        pins: vec![
            ("model.stripCount", Value::Integer(1)),
            ("model.stepsPerCycle", Value::Integer(10)),
        ],
    }
}

/// The Atmosphere's target: no resources to read, nothing expensive to pin (a step is a few
/// exponentials and random draws), so every parameter is the fuzzer's.
pub fn atmosphere_target() -> Target {
    Target {
        resources: CString::new(crate::resources::uri::<atmosphere_fmu::Atmosphere>()).unwrap(),
        pins: vec![],
    }
}

// ---------------------------------------------------------------------------------------------
// The byte string as a source of choices.

pub struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, at: 0 }
    }
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn u64(&mut self) -> u64 {
        (self.u32() as u64) | ((self.u32() as u64) << 32)
    }
    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    fn below(&mut self, n: usize) -> usize {
        self.u8() as usize % n
    }
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.u8()).collect()
    }
    /// A real drawn to hit the edges: NaN, ±inf, 0, ±tiny, ±huge, random bits, or a uniform
    /// point of [lo, hi].
    fn real(&mut self, lo: f64, hi: f64) -> f64 {
        match self.below(10) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 0.0,
            4 => f64::from_bits(self.u64()),
            5 => [1e-300, -1e-300, 1e300, -1e300, f64::MIN_POSITIVE, f64::MAX][self.below(6)],
            6 => lo,
            7 => hi,
            _ => lo + (hi - lo) * (self.u32() as f64 / u32::MAX as f64),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The shadow of each instance, on the state table of [`crate::states`].

pub use crate::states::State as S;

/// What the master knows about an instance (or about a saved FMU state of it).
#[derive(Clone, Copy, Debug)]
struct Shadow {
    state: S,
    time: f64,
    last_ok: f64,
    stop: Option<f64>,
}

impl Shadow {
    fn fresh(start: f64) -> Shadow {
        Shadow {
            state: S::Instantiated,
            time: start,
            last_ok: start,
            stop: None,
        }
    }
}

use S::*;

// ---------------------------------------------------------------------------------------------
// The run.

struct Inst {
    c: fmi2Component,
    shadow: Shadow,
}

/// An FMU state the master holds, with the shadow of the instance it was taken from.
struct Saved {
    s: fmi2FMUstate,
    shadow: Shadow,
}

struct Run<'t, M: FmuModel> {
    target: &'t Target,
    log: Box<LogEnv>,
    functions: Box<fmi2CallbackFunctions>,
    guid: CString,
    start: f64,
    step: f64,
    insts: [Option<Inst>; 2],
    saved: [Option<Saved>; 3],
    /// The last serialized state and the shadow it restores.
    buffer: Option<(Vec<u8>, Shadow)>,
    /// Real outputs, for the finiteness check.
    outputs: Vec<u32>,
    pinned: Vec<u32>,
    calls: usize,
    _m: std::marker::PhantomData<M>,
}

/// Statistics of one run (for the smoke test's report).
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    pub calls: usize,
    pub steps_ok: usize,
    pub discards: usize,
    pub errors: usize,
}

/// Interprets `data` as a sequence of FMI calls on model `M` and checks every answer; frees
/// everything at the end. Panics on a finding.
pub fn run<M: FmuModel>(target: &Target, data: &[u8]) -> Stats {
    let log = LogEnv::new(false);
    let functions = Box::new(fmi2CallbackFunctions {
        logger: c_logger(),
        allocateMemory: Some(libc::calloc),
        freeMemory: Some(libc::free),
        stepFinished: None,
        componentEnvironment: log.env(),
    });
    let table = M::variables();
    let mut run = Run::<M> {
        target,
        guid: cached_guid::<M>(),
        start: M::default_experiment().start_time,
        step: M::default_experiment().step_size,
        log,
        functions,
        insts: [None, None],
        saved: [None, None, None],
        buffer: None,
        outputs: table
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
            .map(|v| v.vr)
            .collect(),
        pinned: target
            .pins
            .iter()
            .map(|(n, _)| table.by_name(n).expect("pinned variable exists").vr)
            .collect(),
        calls: 0,
        _m: std::marker::PhantomData,
    };
    let mut stats = Stats::default();
    let mut b = Bytes::new(data);
    while !b.done() && run.calls < MAX_CALLS {
        run.op(&mut b, &mut stats);
    }
    run.cleanup();
    stats.calls = run.calls;
    stats
}

macro_rules! finding {
    ($($t:tt)*) => { panic!("FMI fuzz finding: {}", format!($($t)*)) };
}

impl<M: FmuModel> Run<'_, M> {
    /// Checks a status: a defined value, no fmi2Fatal (a caught panic), and an fmi2Error
    /// on a live instance comes with an error message.
    fn status(&mut self, what: &str, st: fmi2Status, live: bool) -> fmi2Status {
        self.calls += 1;
        let raw = st as c_int;
        if !(0..=3).contains(&raw) {
            finding!(
                "{what} returned status {raw} (last error: {})",
                self.log.last_error.borrow()
            );
        }
        let errors = self.log.take_errors();
        if st == fmi2Error && live && errors == 0 {
            finding!("{what} returned fmi2Error without logging an error");
        }
        st
    }

    fn live(&self, slot: usize) -> Option<(fmi2Component, Shadow)> {
        self.insts[slot].as_ref().map(|i| (i.c, i.shadow))
    }

    fn set_shadow(&mut self, slot: usize, f: impl FnOnce(&mut Shadow)) {
        if let Some(i) = self.insts[slot].as_mut() {
            f(&mut i.shadow)
        }
    }

    /// The common rule: a call not allowed in `state` must be refused; any fmi2Error leads to
    /// the Error state.
    fn expect_allowed(&mut self, slot: usize, what: &str, allowed: bool, st: fmi2Status) {
        if !allowed && st != fmi2Error {
            let s = self.live(slot).map(|(_, s)| s.state);
            finding!("{what} in {s:?} returned {st:?}, must be fmi2Error");
        }
        if st == fmi2Error {
            self.set_shadow(slot, |s| s.state = Error);
        }
    }

    fn instantiate_valid(&mut self, slot: usize, logging_on: bool) {
        // SAFETY: valid arguments, all live for the call.
        let c = unsafe {
            ffi::instantiate::<M>(
                c"fuzz".as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                self.target.resources.as_ptr(),
                &*self.functions,
                FMI2_FALSE,
                logging_on as fmi2Boolean,
            )
        };
        self.calls += 1;
        if c.is_null() {
            finding!(
                "fmi2Instantiate with valid arguments returned NULL: {}",
                self.log.last_error.borrow()
            );
        }
        self.log.take_errors();
        self.insts[slot] = Some(Inst {
            c,
            shadow: Shadow::fresh(self.start),
        });
        self.pin(slot);
    }

    /// Sets the cost pins (in Instantiated).
    fn pin(&mut self, slot: usize) {
        let Some((c, _)) = self.live(slot) else {
            return;
        };
        for (name, value) in &self.target.pins {
            let vr = M::variables().by_name(name).unwrap().vr;
            // SAFETY: one vr and one value, live for the call.
            let st = unsafe {
                match value {
                    Value::Integer(x) => ffi::set_integer::<M>(c, &vr, 1, x),
                    Value::Real(x) => ffi::set_real::<M>(c, &vr, 1, x),
                    other => panic!("pin {other:?} not supported"),
                }
            };
            assert_eq!(st, fmi2OK, "pinning {name}");
        }
    }

    fn instantiate_invalid(&mut self, b: &mut Bytes) {
        let bad_guid = CString::new(format!("{{{:x}}}", b.u64())).unwrap();
        let bad_uri = CString::new(match b.below(4) {
            0 => "file://relative/path".to_string(),
            1 => "http://example.com/resources".to_string(),
            2 => "file:///nonexistent/animalopter-fuzz/resources".to_string(),
            _ => "file:///%zz%".to_string(),
        })
        .unwrap();
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            ..*self.functions
        };
        let (name, ty, guid, res, fns): (
            fmi2String,
            fmi2Type,
            fmi2String,
            fmi2String,
            *const fmi2CallbackFunctions,
        ) = match b.below(7) {
            0 => (
                null(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                self.target.resources.as_ptr(),
                &*self.functions,
            ),
            1 => (
                c"f".as_ptr(),
                FMI2_MODEL_EXCHANGE,
                self.guid.as_ptr(),
                self.target.resources.as_ptr(),
                &*self.functions,
            ),
            2 => (
                c"f".as_ptr(),
                b.u32() as c_int | 2,
                self.guid.as_ptr(),
                self.target.resources.as_ptr(),
                &*self.functions,
            ),
            3 => (
                c"f".as_ptr(),
                FMI2_CO_SIMULATION,
                bad_guid.as_ptr(),
                self.target.resources.as_ptr(),
                &*self.functions,
            ),
            4 => (
                c"f".as_ptr(),
                FMI2_CO_SIMULATION,
                null(),
                self.target.resources.as_ptr(),
                &*self.functions,
            ),
            5 => (
                c"f".as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                self.target.resources.as_ptr(),
                &no_logger,
            ),
            _ => (
                c"f".as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                bad_uri.as_ptr(),
                &*self.functions,
            ),
        };
        let is_bad_uri = res == bad_uri.as_ptr();
        // SAFETY: every pointer is NULL or live for the call.
        let c = unsafe { ffi::instantiate::<M>(name, ty, guid, res, fns, 0, b.bool() as c_int) };
        self.calls += 1;
        let errors = self.log.take_errors();
        if is_bad_uri {
            // A resource location that cannot be the resources folder: a model that needs its
            // resources must refuse; one that needs none may accept (then free it).
            if !c.is_null() {
                unsafe { ffi::free_instance::<M>(c) };
            } else if errors == 0 {
                finding!("fmi2Instantiate refused a bad resource URI without a message");
            }
            return;
        }
        if !c.is_null() {
            unsafe { ffi::free_instance::<M>(c) };
            finding!("fmi2Instantiate accepted invalid arguments");
        }
        if !std::ptr::eq(fns, &no_logger) && errors == 0 {
            finding!("fmi2Instantiate refused without logging why");
        }
    }

    /// A component pointer for a call: a live one, NULL, or a readable buffer of random bytes
    /// that is not one of ours (its first word is never the layer's magic: the master side
    /// must not fake a real handle, that would be UB on its own side).
    fn with_component<R>(
        &mut self,
        b: &mut Bytes,
        slot: usize,
        f: impl FnOnce(&mut Self, fmi2Component, bool) -> R,
    ) -> R {
        match b.below(16) {
            0 => f(self, null_mut(), false),
            1 => {
                let mut garbage = vec![0u64; 64];
                for w in garbage.iter_mut().take(8) {
                    *w = b.u64();
                }
                garbage[0] = 0xDEAD_BEEF_0000_0000 | (garbage[0] & 0xFFFF);
                f(self, garbage.as_mut_ptr() as fmi2Component, false)
            }
            _ => match self.live(slot) {
                Some((c, _)) => f(self, c, true),
                None => f(self, null_mut(), false),
            },
        }
    }

    /// Value references for a get or set: valid ones of the type, others, unknown ones.
    fn vrs(&self, b: &mut Bytes, ty: VarType, for_set: bool) -> Vec<u32> {
        let table = M::variables();
        let of_type: Vec<u32> = table
            .variables
            .iter()
            .filter(|v| {
                let t = if v.ty == VarType::Enumeration {
                    VarType::Integer
                } else {
                    v.ty
                };
                t == ty && !(for_set && self.pinned.contains(&v.vr))
            })
            .map(|v| v.vr)
            .collect();
        let n = b.below(9);
        (0..n)
            .map(|_| match b.below(8) {
                0 => b.u32(),
                1 => table.variables.len() as u32 + b.below(4) as u32,
                2 => b.below(table.variables.len()) as u32,
                _ if !of_type.is_empty() => of_type[b.below(of_type.len())],
                _ => b.u32(),
            })
            .filter(|vr| !(for_set && self.pinned.contains(vr)))
            .collect()
    }

    fn op(&mut self, b: &mut Bytes, stats: &mut Stats) {
        let slot = b.below(2);
        match b.below(56) {
            0 | 1 => {
                if self.insts[slot].is_some() {
                    self.free_instance(slot);
                }
                self.instantiate_valid(slot, b.bool());
            }
            2 => self.instantiate_invalid(b),
            3 => {
                if self.insts[slot].is_some() {
                    self.free_instance(slot);
                }
            }
            4 => self.setup_experiment(b, slot),
            5..=7 => self.mode_change(b, slot),
            8..=11 => self.get(b, slot),
            12..=14 => self.set(b, slot),
            15..=19 => self.do_step(b, slot, stats),
            20..=22 => self.fmu_state(b, slot),
            23 | 24 => self.serialization(b, slot),
            25 => self.status_query(b, slot),
            26 => self.debug_logging(b, slot),
            27 => self.unsupported(b, slot),
            _ => self.natural_next(b, slot, stats),
        }
        let _ = stats;
    }

    /// What a well-behaved master does next in the shadow's state (half of the ops, so
    /// that random sequences get past initialization): instantiate, enter and exit
    /// initialization, step (mostly), recover from StepFailed or Error by restoring a held state
    /// or resetting.
    fn natural_next(&mut self, b: &mut Bytes, slot: usize, stats: &mut Stats) {
        let Some((c, shadow)) = self.live(slot) else {
            return self.instantiate_valid(slot, b.bool());
        };
        // SAFETY: a live component.
        let (name, st) = unsafe {
            match shadow.state {
                Instantiated => (
                    "fmi2EnterInitializationMode",
                    ffi::enter_initialization_mode::<M>(c),
                ),
                InitializationMode => (
                    "fmi2ExitInitializationMode",
                    ffi::exit_initialization_mode::<M>(c),
                ),
                StepComplete if b.below(8) != 0 => {
                    let h = self.step * (1 + b.below(10)) as f64;
                    let h = if shadow.stop.is_some_and(|stop| shadow.time + h > stop) {
                        self.step
                    } else {
                        h
                    };
                    let st = ffi::do_step::<M>(c, shadow.time, h, FMI2_TRUE);
                    let st = self.status("fmi2DoStep", st, true);
                    let refused = shadow
                        .stop
                        .is_some_and(|stop| shadow.time + h > stop + 1e-9 * stop.abs().max(1.0));
                    match st {
                        fmi2OK | fmi2Warning => {
                            stats.steps_ok += 1;
                            self.set_shadow(slot, |s| {
                                s.time = shadow.time + h;
                                s.last_ok = s.time;
                            });
                            self.check_outputs_finite(slot);
                        }
                        fmi2Discard => {
                            stats.discards += 1;
                            self.set_shadow(slot, |s| s.state = StepFailed);
                            self.check_last_successful_time(slot);
                        }
                        _ if refused => {
                            stats.errors += 1;
                            self.set_shadow(slot, |s| s.state = Error);
                        }
                        _ => finding!(
                            "fmi2DoStep(t = {}, h = {h}) returned {st:?}: {}",
                            shadow.time,
                            self.log.last_error.borrow()
                        ),
                    }
                    return;
                }
                StepComplete => ("fmi2Terminate", ffi::terminate::<M>(c)),
                // A slot's shadow is never StartAndEnd: a freed instance leaves its slot.
                StepFailed | Error | Terminated | StartAndEnd => {
                    let k = b.below(3);
                    if let (Some(saved), true) = (&self.saved[k], b.bool()) {
                        let restored = saved.shadow;
                        let st = ffi::set_fmu_state::<M>(c, saved.s);
                        if self.status("fmi2SetFMUstate", st, true) != fmi2OK {
                            finding!("fmi2SetFMUstate of a held state returned {st:?}");
                        }
                        self.set_shadow(slot, |s| *s = restored);
                        return;
                    }
                    ("fmi2Reset", ffi::reset::<M>(c))
                }
            }
        };
        let st = self.status(name, st, true);
        match (name, st) {
            ("fmi2EnterInitializationMode" | "fmi2Terminate" | "fmi2Reset", fmi2OK) => {
                let start = self.start;
                self.set_shadow(slot, |s| match name {
                    "fmi2Reset" => *s = Shadow::fresh(start),
                    "fmi2Terminate" => s.state = Terminated,
                    _ => s.state = InitializationMode,
                });
                if name == "fmi2Reset" {
                    self.pin(slot);
                }
            }
            ("fmi2ExitInitializationMode", fmi2OK) => {
                self.set_shadow(slot, |s| s.state = StepComplete)
            }
            // Parameters the model refuses (e.g. the panel method, crossed limits).
            ("fmi2ExitInitializationMode", fmi2Error) => {
                stats.errors += 1;
                self.set_shadow(slot, |s| s.state = Error)
            }
            _ => finding!(
                "{name} in {:?} returned {st:?}: {}",
                shadow.state,
                self.log.last_error.borrow()
            ),
        }
    }

    fn free_instance(&mut self, slot: usize) {
        // The last instance frees the states first (fmi2FreeFMUstate needs an instance).
        if self.insts[1 - slot].is_none() {
            self.free_states(slot);
        }
        let inst = self.insts[slot].take().unwrap();
        // SAFETY: a live component, never used again.
        unsafe { ffi::free_instance::<M>(inst.c) };
        self.calls += 1;
        self.log.take_errors();
    }

    fn free_states(&mut self, slot: usize) {
        let Some((c, _)) = self.live(slot) else {
            return;
        };
        for k in 0..self.saved.len() {
            if let Some(mut saved) = self.saved[k].take() {
                // SAFETY: a live state and instance.
                let st = unsafe { ffi::free_fmu_state::<M>(c, &mut saved.s) };
                if st != fmi2OK || !saved.s.is_null() {
                    finding!("fmi2FreeFMUstate of a live state returned {st:?}");
                }
                self.calls += 1;
            }
        }
    }

    fn cleanup(&mut self) {
        for slot in 0..2 {
            if self.insts[slot].is_some() {
                self.free_instance(slot);
            }
        }
        assert!(self.saved.iter().all(Option::is_none));
    }

    fn setup_experiment(&mut self, b: &mut Bytes, slot: usize) {
        let (tol_def, tol) = (b.bool(), b.real(0.0, 1e-3));
        let start = if b.below(4) == 0 {
            b.real(-10.0, 10.0)
        } else {
            self.start
        };
        let (stop_def, stop) = (b.bool(), b.real(start, start + 1.0));
        self.with_component(b, slot, |run, c, live| {
            // SAFETY: plain values.
            let st = unsafe { ffi::setup_experiment::<M>(c, tol_def as c_int, tol, start, stop_def as c_int, stop) };
            let st = run.status("fmi2SetupExperiment", st, live);
            if !live {
                if st != fmi2Error { finding!("fmi2SetupExperiment on a foreign component returned {st:?}") }
                return;
            }
            let s = run.live(slot).unwrap().1;
            let valid = start.is_finite()
                && (!stop_def || (stop.is_finite() && stop >= start))
                && (!tol_def || (tol.is_finite() && tol > 0.0));
            run.expect_allowed(slot, "fmi2SetupExperiment", s.state == Instantiated, st);
            if st == fmi2OK {
                if !valid { finding!("fmi2SetupExperiment accepted start {start}, stop {stop_def}/{stop}, tol {tol_def}/{tol}") }
                run.set_shadow(slot, |s| {
                    (s.time, s.last_ok) = (start, start);
                    s.stop = stop_def.then_some(stop);
                });
            } else if valid && s.state == Instantiated {
                finding!("fmi2SetupExperiment refused valid arguments: {}", run.log.last_error.borrow());
            }
        })
    }

    fn mode_change(&mut self, b: &mut Bytes, slot: usize) {
        let which = b.below(4);
        self.with_component(b, slot, |run, c, live| {
            // SAFETY: a component as described in `with_component`.
            let (name, st) = unsafe {
                match which {
                    0 => (
                        "fmi2EnterInitializationMode",
                        ffi::enter_initialization_mode::<M>(c),
                    ),
                    1 => (
                        "fmi2ExitInitializationMode",
                        ffi::exit_initialization_mode::<M>(c),
                    ),
                    2 => ("fmi2Terminate", ffi::terminate::<M>(c)),
                    _ => ("fmi2Reset", ffi::reset::<M>(c)),
                }
            };
            let st = run.status(name, st, live);
            if !live {
                if st != fmi2Error {
                    finding!("{name} on a foreign component returned {st:?}")
                }
                return;
            }
            let s = run.live(slot).unwrap().1.state;
            let allowed = match which {
                0 => s == Instantiated,
                1 => s == InitializationMode,
                2 => matches!(s, StepComplete | StepFailed),
                _ => true,
            };
            run.expect_allowed(slot, name, allowed, st);
            if st == fmi2OK {
                let start = run.start;
                run.set_shadow(slot, |sh| match which {
                    0 => sh.state = InitializationMode,
                    1 => sh.state = StepComplete,
                    2 => sh.state = Terminated,
                    _ => *sh = Shadow::fresh(start),
                });
                if which == 3 {
                    run.pin(slot);
                }
            } else if which == 3 {
                finding!("fmi2Reset returned {st:?}");
            }
        })
    }

    fn get(&mut self, b: &mut Bytes, slot: usize) {
        let ty = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][b.below(4)];
        let all_outputs = ty == VarType::Real && b.below(3) == 0;
        let vrs = if all_outputs {
            self.outputs.clone()
        } else {
            self.vrs(b, ty, false)
        };
        let (null_vr, null_value) = (b.below(12) == 0, b.below(12) == 0);
        let n = vrs.len();
        let known = vrs.iter().all(|&vr| {
            M::variables().get(vr).is_some_and(|v| {
                let t = if v.ty == VarType::Enumeration {
                    VarType::Integer
                } else {
                    v.ty
                };
                t == ty
            })
        });
        self.with_component(b, slot, |run, c, live| {
            let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
            let mut reals = vec![f64::NAN; n];
            let mut ints = vec![-7 as c_int; n];
            let mut strs = vec![null::<c_char>(); n];
            let pick = |p: *mut c_void| if null_value { null_mut() } else { p };
            // SAFETY: arrays of n elements (or NULL).
            let st = unsafe {
                match ty {
                    VarType::Real => {
                        ffi::get_real::<M>(c, vr_ptr, n, pick(reals.as_mut_ptr() as _) as _)
                    }
                    VarType::Integer => {
                        ffi::get_integer::<M>(c, vr_ptr, n, pick(ints.as_mut_ptr() as _) as _)
                    }
                    VarType::Boolean => {
                        ffi::get_boolean::<M>(c, vr_ptr, n, pick(ints.as_mut_ptr() as _) as _)
                    }
                    _ => ffi::get_string::<M>(c, vr_ptr, n, pick(strs.as_mut_ptr() as _) as _),
                }
            };
            let st = run.status("fmi2Get*", st, live);
            if !live {
                if st != fmi2Error {
                    finding!("fmi2Get* on a foreign component returned {st:?}")
                }
                return;
            }
            let s = run.live(slot).unwrap().1.state;
            let args_ok = n == 0 || (known && !null_vr && !null_value);
            let allowed = s.readable() || (s == Error && st == fmi2OK);
            run.expect_allowed(slot, "fmi2Get*", allowed && args_ok, st);
            if st == fmi2OK && n > 0 {
                match ty {
                    VarType::Boolean if ints.iter().any(|&x| x != 0 && x != 1) => {
                        finding!("fmi2GetBoolean gave {ints:?}")
                    }
                    VarType::String => {
                        for p in &strs {
                            if p.is_null() {
                                finding!("fmi2GetString gave NULL")
                            }
                            // SAFETY: the FMU's string, valid until the next GetString.
                            if unsafe { CStr::from_ptr(*p) }.to_str().is_err() {
                                finding!("fmi2GetString: not UTF-8")
                            }
                        }
                    }
                    VarType::Real
                        if s == StepComplete || s == Terminated || s == InitializationMode =>
                    {
                        if let Some(i) = reals.iter().position(|x| !x.is_finite()) {
                            let name = &M::variables().get(vrs[i]).unwrap().name;
                            finding!("fmi2GetReal in {s:?}: {name} = {}", reals[i]);
                        }
                    }
                    _ => {}
                }
            } else if st != fmi2OK && s.readable() && args_ok {
                finding!(
                    "fmi2Get* with valid arguments in {s:?} returned {st:?}: {}",
                    run.log.last_error.borrow()
                );
            }
        })
    }

    fn set(&mut self, b: &mut Bytes, slot: usize) {
        let ty = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][b.below(4)];
        let vrs = self.vrs(b, ty, true);
        let n = vrs.len();
        let table = M::variables();
        let reals: Vec<f64> = vrs
            .iter()
            .map(|&vr| {
                let v = table.get(vr);
                b.real(
                    v.and_then(|v| v.min).unwrap_or(-1e3),
                    v.and_then(|v| v.max).unwrap_or(1e3),
                )
            })
            .collect();
        let ints: Vec<c_int> = vrs
            .iter()
            .map(|_| match b.below(4) {
                0 => b.u32() as c_int,
                1 => 0,
                _ => b.below(4) as c_int,
            })
            .collect();
        let strings: Vec<Option<CString>> = vrs
            .iter()
            .map(|_| {
                if b.below(8) == 0 {
                    None
                } else {
                    let len = b.below(12);
                    let raw: Vec<u8> = b.bytes(len).into_iter().map(|x| x.max(1)).collect();
                    Some(CString::new(raw).unwrap())
                }
            })
            .collect();
        let str_ptrs: Vec<*const c_char> = strings
            .iter()
            .map(|s| s.as_ref().map_or(null(), |s| s.as_ptr()))
            .collect();
        let (null_vr, null_value) = (b.below(12) == 0, b.below(12) == 0);
        self.with_component(b, slot, |run, c, live| {
            let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
            // SAFETY: arrays of n elements (or NULL).
            let st = unsafe {
                match ty {
                    VarType::Real => ffi::set_real::<M>(
                        c,
                        vr_ptr,
                        n,
                        if null_value { null() } else { reals.as_ptr() },
                    ),
                    VarType::Integer => ffi::set_integer::<M>(
                        c,
                        vr_ptr,
                        n,
                        if null_value { null() } else { ints.as_ptr() },
                    ),
                    VarType::Boolean => ffi::set_boolean::<M>(
                        c,
                        vr_ptr,
                        n,
                        if null_value { null() } else { ints.as_ptr() },
                    ),
                    _ => ffi::set_string::<M>(
                        c,
                        vr_ptr,
                        n,
                        if null_value {
                            null()
                        } else {
                            str_ptrs.as_ptr()
                        },
                    ),
                }
            };
            let st = run.status("fmi2Set*", st, live);
            if std::env::var_os("FMI_FUZZ_TRACE").is_some() {
                let names: Vec<_> = vrs
                    .iter()
                    .map(|&vr| M::variables().get(vr).map_or("?", |v| v.name))
                    .collect();
                eprintln!("set {ty:?} {names:?} = {reals:?} / {ints:?} -> {st:?} (live {live})");
            }
            if !live {
                if st != fmi2Error {
                    finding!("fmi2Set* on a foreign component returned {st:?}")
                }
                return;
            }
            let s = run.live(slot).unwrap().1.state;
            run.expect_allowed(
                slot,
                "fmi2Set*",
                s.writable() && (n == 0 || !(null_vr || null_value)),
                st,
            );
            if st == fmi2OK && ty == VarType::Real {
                if let Some(x) = reals.iter().find(|x| !x.is_finite()) {
                    finding!("fmi2SetReal accepted {x}");
                }
            }
        })
    }

    fn do_step(&mut self, b: &mut Bytes, slot: usize, stats: &mut Stats) {
        let shadow = self.live(slot).map(|(_, s)| s);
        let now = shadow.map_or(self.start, |s| s.time);
        let mut h = match b.below(8) {
            0..=2 => self.step,
            3 => self.step * (1 + b.below(20)) as f64,
            4 => b.real(0.0, MAX_STEP),
            5 => -self.step,
            _ => b.real(-1.0, 1e6),
        };
        let t = match b.below(8) {
            0 => b.real(now - 1.0, now + 1.0),
            1 => now + 1e-3,
            _ => now,
        };
        let refused = |h: f64| {
            let Some(s) = shadow else { return true };
            s.state != StepComplete
                || !(h.is_finite() && h > 0.0)
                || !t.is_finite()
                || (t - s.time).abs() > 1e-9 * s.time.abs().max(1.0)
                || s.stop
                    .is_some_and(|stop| t + h > stop + 1e-9 * stop.abs().max(1.0))
        };
        if h > MAX_STEP && !refused(h) {
            h = MAX_STEP;
        }
        let must_refuse = refused(h);
        self.with_component(b, slot, |run, c, live| {
            // SAFETY: plain values.
            let st = unsafe { ffi::do_step::<M>(c, t, h, FMI2_TRUE) };
            let st = run.status("fmi2DoStep", st, live);
            if !live {
                if st != fmi2Error { finding!("fmi2DoStep on a foreign component returned {st:?}") }
                return;
            }
            if must_refuse && st != fmi2Error {
                finding!("fmi2DoStep(t = {t}, h = {h}) in {shadow:?} returned {st:?}, must be fmi2Error");
            }
            match st {
                fmi2OK | fmi2Warning => {
                    stats.steps_ok += 1;
                    run.set_shadow(slot, |s| {
                        s.time = t + h;
                        s.last_ok = s.time;
                    });
                    run.check_outputs_finite(slot);
                }
                fmi2Discard => {
                    stats.discards += 1;
                    run.set_shadow(slot, |s| s.state = StepFailed);
                    run.check_last_successful_time(slot);
                }
                _ => {
                    stats.errors += 1;
                    if !must_refuse {
                        finding!("fmi2DoStep(t = {t}, h = {h}) returned fmi2Error instead of a discard: {}", run.log.last_error.borrow());
                    }
                    run.set_shadow(slot, |s| s.state = Error);
                }
            }
        })
    }

    fn check_outputs_finite(&mut self, slot: usize) {
        let (c, _) = self.live(slot).unwrap();
        let mut v = vec![f64::NAN; self.outputs.len()];
        // SAFETY: arrays of the same length.
        let st = unsafe { ffi::get_real::<M>(c, self.outputs.as_ptr(), v.len(), v.as_mut_ptr()) };
        self.status("fmi2GetReal after a step", st, true);
        if st != fmi2OK {
            finding!("fmi2GetReal of the outputs after a step returned {st:?}");
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            let name = M::variables().get(self.outputs[i]).unwrap().name;
            finding!("after a successful step, output {name} = {}", v[i]);
        }
    }

    fn check_last_successful_time(&mut self, slot: usize) {
        let (c, s) = self.live(slot).unwrap();
        let mut t = f64::NAN;
        // SAFETY: a live component and a live double.
        let st = unsafe { ffi::get_real_status::<M>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        self.status("fmi2GetRealStatus", st, true);
        if st != fmi2OK || t != s.last_ok {
            finding!(
                "after a discard, fmi2LastSuccessfulTime = {t} ({st:?}), expected {}",
                s.last_ok
            );
        }
    }

    fn fmu_state(&mut self, b: &mut Bytes, slot: usize) {
        let k = b.below(3);
        let which = b.below(4);
        let null_arg = b.below(10) == 0;
        let garbage_state = b.below(10) == 0;
        let mut garbage: Vec<u64> = (0..if garbage_state { 8 } else { 0 })
            .map(|_| b.u64())
            .collect();
        garbage.resize(64, 0);
        garbage[0] = 0xDEAD_BEEF_0000_0000 | (garbage[0] & 0xFFFF);
        self.with_component(b, slot, |run, c, live| {
            let shadow = run.live(slot).map(|(_, s)| s);
            let held = run.saved[k].as_ref().map_or(null_mut(), |s| s.s);
            match which {
                0 => {
                    // fmi2GetFMUstate into slot k (new, or overwriting in place).
                    let mut s = held;
                    let p: *mut fmi2FMUstate = if null_arg { null_mut() } else { &mut s };
                    // SAFETY: NULL or a live fmi2FMUstate holding NULL or one of ours.
                    let st = run.status("fmi2GetFMUstate", unsafe { ffi::get_fmu_state::<M>(c, p) }, live);
                    if !live || null_arg {
                        if st != fmi2Error { finding!("fmi2GetFMUstate(foreign or NULL) returned {st:?}") }
                        if live { run.set_shadow(slot, |s| s.state = Error) }
                        return;
                    }
                    if st != fmi2OK { finding!("fmi2GetFMUstate returned {st:?}: {}", run.log.last_error.borrow()) }
                    if !held.is_null() && s != held { finding!("fmi2GetFMUstate did not update in place") }
                    run.saved[k] = Some(Saved { s, shadow: shadow.unwrap() });
                }
                1 => {
                    let s = if garbage_state { garbage.as_mut_ptr() as fmi2FMUstate } else { held };
                    // SAFETY: NULL, a live state of ours, or readable garbage.
                    let st = run.status("fmi2SetFMUstate", unsafe { ffi::set_fmu_state::<M>(c, s) }, live);
                    if !live {
                        if st != fmi2Error { finding!("fmi2SetFMUstate on a foreign component returned {st:?}") }
                        return;
                    }
                    match (st, &run.saved[k]) {
                        (fmi2OK, Some(saved)) if !garbage_state => {
                            let restored = saved.shadow;
                            run.set_shadow(slot, |s| *s = restored);
                        }
                        (fmi2Error, _) if garbage_state || held.is_null() => run.set_shadow(slot, |s| s.state = Error),
                        _ => finding!("fmi2SetFMUstate (garbage {garbage_state}, held {}) returned {st:?}", !held.is_null()),
                    }
                }
                2 => {
                    let mut s = if garbage_state { garbage.as_mut_ptr() as fmi2FMUstate } else { held };
                    let p: *mut fmi2FMUstate = if null_arg { null_mut() } else { &mut s };
                    // SAFETY: as above.
                    let st = run.status("fmi2FreeFMUstate", unsafe { ffi::free_fmu_state::<M>(c, p) }, live);
                    if !live {
                        if st != fmi2Error { finding!("fmi2FreeFMUstate on a foreign component returned {st:?}") }
                        return;
                    }
                    if st == fmi2OK && !null_arg && !garbage_state {
                        if !s.is_null() { finding!("fmi2FreeFMUstate did not clear the pointer") }
                        run.saved[k] = None;
                    } else if st == fmi2OK && (null_arg || garbage_state) {
                        finding!("fmi2FreeFMUstate(NULL or garbage) returned fmi2OK");
                    } else if st != fmi2OK && !null_arg && !garbage_state {
                        finding!("fmi2FreeFMUstate of a held state returned {st:?}");
                    } else {
                        run.set_shadow(slot, |s| s.state = Error);
                    }
                }
                _ => {
                    // Size of a held, NULL or garbage state.
                    let s = if garbage_state { garbage.as_mut_ptr() as fmi2FMUstate } else { held };
                    let mut size = 0usize;
                    let p: *mut usize = if null_arg { null_mut() } else { &mut size };
                    // SAFETY: as above.
                    let st = run.status("fmi2SerializedFMUstateSize", unsafe { ffi::serialized_fmu_state_size::<M>(c, s, p) }, live);
                    if !live {
                        if st != fmi2Error { finding!("fmi2SerializedFMUstateSize on a foreign component returned {st:?}") }
                        return;
                    }
                    let valid = !null_arg && !garbage_state && !held.is_null();
                    if valid != (st == fmi2OK) || (st == fmi2OK && size == 0) {
                        finding!("fmi2SerializedFMUstateSize (valid {valid}) returned {st:?}, size {size}");
                    }
                    if st == fmi2Error { run.set_shadow(slot, |s| s.state = Error) }
                }
            }
        })
    }

    fn serialization(&mut self, b: &mut Bytes, slot: usize) {
        let k = b.below(3);
        let serialize = b.bool();
        let short = b.below(6) == 0;
        let mode = if serialize { 0 } else { b.below(6) };
        let junk = match mode {
            4 | 5 => {
                let n = b.below(256);
                b.bytes(n)
            }
            _ => Vec::new(),
        };
        let (cut, flip_at, flip) = match mode {
            2 => (b.u32() as usize, 0, 1),
            3 => (0, b.u32() as usize, b.u8().max(1)),
            _ => (0, 0, 1),
        };
        let null_arg = b.below(12) == 0;
        let Some((c, shadow)) = self.live(slot) else {
            return;
        };
        let held = self.saved[k].as_ref().map(|s| (s.s, s.shadow));
        if serialize {
            let Some((s, saved_shadow)) = held else {
                return;
            };
            let mut size = 0usize;
            // SAFETY: live instance and state, live size.
            let st = self.status(
                "fmi2SerializedFMUstateSize",
                unsafe { ffi::serialized_fmu_state_size::<M>(c, s, &mut size) },
                true,
            );
            if st != fmi2OK {
                finding!("fmi2SerializedFMUstateSize returned {st:?}")
            }
            let n = if short { size - 1 } else { size };
            let mut buf = vec![0u8; n];
            let p = if null_arg {
                null_mut()
            } else {
                buf.as_mut_ptr() as *mut fmi2Byte
            };
            // SAFETY: a buffer of n bytes (or NULL).
            let st = self.status(
                "fmi2SerializeFMUstate",
                unsafe { ffi::serialize_fmu_state::<M>(c, s, p, n) },
                true,
            );
            if (st == fmi2OK) == (short || null_arg) {
                finding!("fmi2SerializeFMUstate (short {short}, NULL {null_arg}) returned {st:?}");
            }
            if st != fmi2OK {
                self.set_shadow(slot, |s| s.state = Error);
                return;
            }
            // Round trip: deserialize, serialize again, compare.
            let mut back: fmi2FMUstate = null_mut();
            // SAFETY: the bytes just written.
            let st = self.status(
                "fmi2DeSerializeFMUstate",
                unsafe { ffi::de_serialize_fmu_state::<M>(c, buf.as_ptr() as _, n, &mut back) },
                true,
            );
            if st != fmi2OK {
                finding!(
                    "fmi2DeSerializeFMUstate of fresh bytes returned {st:?}: {}",
                    self.log.last_error.borrow()
                )
            }
            // The first decode may normalize what only construction needs (the plant stores
            // `warm_cycles = 0`: a restored state skips the warm-up), so the fixed point is
            // checked: bytes(decode(bytes(decode(buf)))) == bytes(decode(buf)).
            let mut once = Vec::new();
            for round in 0..2 {
                let mut size2 = 0usize;
                let st = self.status(
                    "fmi2SerializedFMUstateSize",
                    unsafe { ffi::serialized_fmu_state_size::<M>(c, back, &mut size2) },
                    true,
                );
                let mut again = vec![0u8; size2];
                let st2 = self.status(
                    "fmi2SerializeFMUstate",
                    unsafe {
                        ffi::serialize_fmu_state::<M>(c, back, again.as_mut_ptr() as _, size2)
                    },
                    true,
                );
                if st != fmi2OK || st2 != fmi2OK {
                    finding!("re-serializing a deserialized state returned {st:?}/{st2:?}");
                }
                if round == 0 {
                    let st = self.status(
                        "fmi2DeSerializeFMUstate",
                        unsafe {
                            ffi::de_serialize_fmu_state::<M>(
                                c,
                                again.as_ptr() as _,
                                size2,
                                &mut back,
                            )
                        },
                        true,
                    );
                    if st != fmi2OK {
                        finding!("deserializing re-serialized bytes returned {st:?}")
                    }
                    once = again;
                } else if again != once {
                    finding!("serialize → deserialize is not a fixed point after one round");
                }
            }
            unsafe { ffi::free_fmu_state::<M>(c, &mut back) };
            self.buffer = Some((buf, saved_shadow));
            let _ = shadow;
        } else {
            // Deserialize: the last buffer (intact, truncated, with a flipped byte) or junk.
            let (bytes, intact) = match (&self.buffer, mode) {
                (Some((buf, _)), 0 | 1) => (buf.clone(), true),
                (Some((buf, _)), 2) => (buf[..cut % buf.len()].to_vec(), false),
                (Some((buf, _)), 3) => {
                    let mut v = buf.clone();
                    v[flip_at % buf.len()] ^= flip;
                    (v, false)
                }
                _ => (junk, false),
            };
            let mut s = held.map_or(null_mut(), |h| h.0);
            let p: *mut fmi2FMUstate = if null_arg { null_mut() } else { &mut s };
            let bp = if bytes.is_empty() && b.bool() {
                null()
            } else {
                bytes.as_ptr()
            };
            // SAFETY: bytes.len() readable bytes (or NULL with 0), a live pointer (or NULL).
            let st = self.status(
                "fmi2DeSerializeFMUstate",
                unsafe { ffi::de_serialize_fmu_state::<M>(c, bp as _, bytes.len(), p) },
                true,
            );
            if (st == fmi2OK) != (intact && !null_arg) {
                finding!("fmi2DeSerializeFMUstate (intact {intact}, NULL {null_arg}, {} bytes) returned {st:?}: {}", bytes.len(), self.log.last_error.borrow());
            }
            if st == fmi2OK {
                let restored = self.buffer.as_ref().unwrap().1;
                self.saved[k] = Some(Saved {
                    s,
                    shadow: restored,
                });
            } else {
                self.set_shadow(slot, |s| s.state = Error);
            }
        }
    }

    fn status_query(&mut self, b: &mut Bytes, slot: usize) {
        let kind = match b.below(6) {
            0 => b.u32() as c_int,
            k => (k as c_int - 1).min(3),
        };
        let which = b.below(5);
        let null_value = b.below(10) == 0;
        self.with_component(b, slot, |run, c, live| {
            let mut st_v = fmi2OK;
            let mut real = f64::NAN;
            let mut int: c_int = -7;
            let mut text: fmi2String = null();
            // SAFETY: live out-parameters (or NULL).
            let st = unsafe {
                match which {
                    0 => ffi::get_status::<M>(
                        c,
                        kind,
                        if null_value { null_mut() } else { &mut st_v },
                    ),
                    1 => ffi::get_real_status::<M>(
                        c,
                        kind,
                        if null_value { null_mut() } else { &mut real },
                    ),
                    2 => ffi::get_integer_status::<M>(
                        c,
                        kind,
                        if null_value { null_mut() } else { &mut int },
                    ),
                    3 => ffi::get_boolean_status::<M>(
                        c,
                        kind,
                        if null_value { null_mut() } else { &mut int },
                    ),
                    _ => ffi::get_string_status::<M>(
                        c,
                        kind,
                        if null_value { null_mut() } else { &mut text },
                    ),
                }
            };
            let st = run.status("fmi2Get*Status", st, live);
            if !live {
                if st != fmi2Error {
                    finding!("fmi2Get*Status on a foreign component returned {st:?}")
                }
                return;
            }
            let s = run.live(slot).unwrap().1;
            run.expect_allowed(
                slot,
                "fmi2Get*Status",
                s.state.status_queries() && !null_value && (0..=3).contains(&kind),
                st,
            );
            if st == fmi2OK {
                match which {
                    1 if kind == FMI2_LAST_SUCCESSFUL_TIME && real != s.last_ok => {
                        finding!("fmi2LastSuccessfulTime {real}, expected {}", s.last_ok)
                    }
                    3 if int != 0 && int != 1 => finding!("fmi2GetBooleanStatus gave {int}"),
                    1 | 3 => {}
                    _ => finding!("a status the FMU cannot give returned fmi2OK"),
                }
            }
        })
    }

    fn debug_logging(&mut self, b: &mut Bytes, slot: usize) {
        let names = [
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logCalls",
            "logAll",
        ];
        let n = b.below(5);
        let mut bad = false;
        let strings: Vec<Option<CString>> = (0..n)
            .map(|_| match b.below(8) {
                0 => {
                    bad = true;
                    None
                }
                1 => {
                    bad = true;
                    Some(CString::new(format!("logNope{}", b.u8())).unwrap())
                }
                _ => Some(CString::new(names[b.below(names.len())]).unwrap()),
            })
            .collect();
        let ptrs: Vec<*const c_char> = strings
            .iter()
            .map(|s| s.as_ref().map_or(null(), |s| s.as_ptr()))
            .collect();
        let null_list = n > 0 && b.below(8) == 0;
        let on = b.bool();
        self.with_component(b, slot, |run, c, live| {
            let p = if null_list { null() } else { ptrs.as_ptr() };
            // SAFETY: n pointers (or NULL).
            let st = run.status(
                "fmi2SetDebugLogging",
                unsafe { ffi::set_debug_logging::<M>(c, on as c_int, n, p) },
                live,
            );
            if !live {
                if st != fmi2Error {
                    finding!("fmi2SetDebugLogging on a foreign component returned {st:?}")
                }
                return;
            }
            if (st == fmi2OK) == (bad || null_list) {
                finding!(
                    "fmi2SetDebugLogging (bad names {bad}, NULL list {null_list}) returned {st:?}"
                );
            }
            if st == fmi2Error {
                run.set_shadow(slot, |s| s.state = Error)
            }
        })
    }

    fn unsupported(&mut self, b: &mut Bytes, slot: usize) {
        let which = b.below(5);
        self.with_component(b, slot, |run, c, live| {
            use animalopter_fmi::state_machine::Call;
            // SAFETY: the unsupported functions read no argument but the component.
            let st = unsafe {
                match which {
                    0 => ffi::unsupported::<M>(c, Call::GetDirectionalDerivative, "x"),
                    1 => ffi::unsupported::<M>(c, Call::SetRealInputDerivatives, "x"),
                    2 => ffi::unsupported::<M>(c, Call::GetRealOutputDerivatives, "x"),
                    3 => ffi::unsupported::<M>(c, Call::CancelStep, "x"),
                    _ => {
                        let (p, v) = (ffi::get_types_platform(), ffi::get_version());
                        assert_eq!(CStr::from_ptr(p).to_str(), Ok("default"));
                        assert_eq!(CStr::from_ptr(v).to_str(), Ok("2.0"));
                        fmi2Error
                    }
                }
            };
            let st = run.status("unsupported", st, live && which < 4);
            if st != fmi2Error {
                finding!("an unsupported function returned {st:?}")
            }
            if live && which < 4 {
                run.set_shadow(slot, |s| s.state = Error)
            }
        })
    }
}

/// The GUID of `M` (computing it renders the whole model description: done once per model).
pub fn cached_guid<M: FmuModel>() -> CString {
    // The models compute their GUID once (`FmuModel::guid`, `cached_guid!`).
    CString::new(M::guid()).unwrap()
}

// ---------------------------------------------------------------------------------------------
// A minimal well-behaved master for the reliability tests (tests/fmi_*.rs): one instance of
// model `M` through the same `ffi` entry points, its logger keeping every message.

pub struct Master<M: FmuModel> {
    pub c: fmi2Component,
    pub log: Box<LogEnv>,
    _functions: Box<fmi2CallbackFunctions>,
    /// The current communication point (s).
    pub t: f64,
    _m: std::marker::PhantomData<M>,
}

/// A `file://` URI of a directory.
pub fn file_uri(dir: &std::path::Path) -> CString {
    CString::new(crate::resources::file_uri(dir)).unwrap()
}

// The master hands the FMU its own saved states back, as a C master does: the pointers these
// methods take are the ones `get_state`/`deserialize` returned, never arbitrary ones.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl<M: FmuModel> Master<M> {
    /// `fmi2Instantiate` with debug logging on and every category enabled; `Err` carries what
    /// the FMU logged when it returned NULL.
    pub fn new(resources: Option<&CStr>) -> Result<Self, String> {
        let log = LogEnv::new(true);
        let functions = Box::new(fmi2CallbackFunctions {
            logger: c_logger(),
            allocateMemory: Some(libc::calloc),
            freeMemory: Some(libc::free),
            stepFinished: None,
            componentEnvironment: log.env(),
        });
        let guid = cached_guid::<M>();
        // SAFETY: valid arguments, live for the call.
        let c = unsafe {
            ffi::instantiate::<M>(
                c"master".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                resources.map_or(null(), |r| r.as_ptr()),
                &*functions,
                FMI2_FALSE,
                FMI2_TRUE,
            )
        };
        if c.is_null() {
            return Err(log
                .records
                .borrow()
                .iter()
                .map(|r| r.message.clone())
                .collect::<Vec<_>>()
                .join("\n"));
        }
        // SAFETY: a live component, no categories.
        assert_eq!(
            unsafe { ffi::set_debug_logging::<M>(c, FMI2_TRUE, 0, null()) },
            fmi2OK
        );
        Ok(Master {
            c,
            log,
            _functions: functions,
            t: M::default_experiment().start_time,
            _m: std::marker::PhantomData,
        })
    }

    fn vr(name: &str) -> u32 {
        M::variables()
            .by_name(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .vr
    }

    pub fn set_real(&self, name: &str, x: f64) -> fmi2Status {
        let vr = Self::vr(name);
        // SAFETY: one vr, one value.
        unsafe { ffi::set_real::<M>(self.c, &vr, 1, &x) }
    }

    pub fn set_integer(&self, name: &str, x: i32) -> fmi2Status {
        let vr = Self::vr(name);
        // SAFETY: one vr, one value.
        unsafe { ffi::set_integer::<M>(self.c, &vr, 1, &x) }
    }

    pub fn set_boolean(&self, name: &str, x: bool) -> fmi2Status {
        let (vr, x) = (Self::vr(name), x as fmi2Boolean);
        // SAFETY: one vr, one value.
        unsafe { ffi::set_boolean::<M>(self.c, &vr, 1, &x) }
    }

    /// SetupExperiment (no stop time), Enter and Exit initialization; the first status that is
    /// not fmi2OK, or fmi2OK.
    pub fn init(&mut self) -> fmi2Status {
        // SAFETY: a live component.
        unsafe {
            for st in [
                ffi::setup_experiment::<M>(self.c, FMI2_FALSE, 0.0, self.t, FMI2_FALSE, 0.0),
                ffi::enter_initialization_mode::<M>(self.c),
                ffi::exit_initialization_mode::<M>(self.c),
            ] {
                if st != fmi2OK {
                    return st;
                }
            }
        }
        fmi2OK
    }

    /// SetupExperiment (no stop time) and EnterInitializationMode, for a master that sets or
    /// reads values in initialization mode before [`Master::exit_initialization`].
    pub fn enter_initialization(&mut self) -> fmi2Status {
        // SAFETY: a live component.
        unsafe {
            match ffi::setup_experiment::<M>(self.c, FMI2_FALSE, 0.0, self.t, FMI2_FALSE, 0.0) {
                fmi2OK => ffi::enter_initialization_mode::<M>(self.c),
                st => st,
            }
        }
    }

    /// ExitInitializationMode.
    pub fn exit_initialization(&mut self) -> fmi2Status {
        // SAFETY: a live component.
        unsafe { ffi::exit_initialization_mode::<M>(self.c) }
    }

    /// Sets one variable by value reference, whatever its type (enumerations as Integers).
    pub fn set_value(&self, vr: u32, x: &Value) -> fmi2Status {
        // SAFETY: one vr, one value of the function's type.
        unsafe {
            match *x {
                Value::Real(x) => ffi::set_real::<M>(self.c, &vr, 1, &x),
                Value::Integer(i) => ffi::set_integer::<M>(self.c, &vr, 1, &i),
                Value::Boolean(b) => {
                    let b = b as fmi2Boolean;
                    ffi::set_boolean::<M>(self.c, &vr, 1, &b)
                }
                Value::String(_) => panic!("no String variables are perturbed"),
            }
        }
    }

    pub fn boolean(&self, name: &str) -> bool {
        let (vr, mut x) = (Self::vr(name), FMI2_FALSE);
        // SAFETY: one vr, one value.
        assert_eq!(
            unsafe { ffi::get_boolean::<M>(self.c, &vr, 1, &mut x) },
            fmi2OK,
            "get {name}"
        );
        x != FMI2_FALSE
    }

    /// One `fmi2DoStep` from the current time; the time advances if it succeeded.
    pub fn step(&mut self, h: f64) -> fmi2Status {
        // SAFETY: a live component.
        let st = unsafe { ffi::do_step::<M>(self.c, self.t, h, FMI2_TRUE) };
        if matches!(st, fmi2OK | fmi2Warning) {
            self.t += h;
        }
        st
    }

    pub fn real(&self, name: &str) -> f64 {
        let (vr, mut x) = (Self::vr(name), f64::NAN);
        // SAFETY: one vr, one value.
        assert_eq!(
            unsafe { ffi::get_real::<M>(self.c, &vr, 1, &mut x) },
            fmi2OK,
            "get {name}"
        );
        x
    }

    /// Every Real output, by name.
    pub fn outputs(&self) -> Vec<(&'static str, f64)> {
        let vars: Vec<_> = M::variables()
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
            .collect();
        let vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
        let mut x = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of the same length.
        let st = unsafe { ffi::get_real::<M>(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
        assert_eq!(st, fmi2OK, "get outputs: {}", self.log.last_error.borrow());
        vars.iter().map(|v| v.name).zip(x).collect()
    }

    pub fn get_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a live pointer holding NULL or one of our states.
        unsafe { ffi::get_fmu_state::<M>(self.c, s) }
    }

    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: one of our states.
        unsafe { ffi::set_fmu_state::<M>(self.c, s) }
    }

    pub fn free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: as above.
        unsafe { ffi::free_fmu_state::<M>(self.c, s) }
    }

    /// The serialized bytes of a state.
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: a live state and buffers of the size asked.
        unsafe {
            assert_eq!(
                ffi::serialized_fmu_state_size::<M>(self.c, s, &mut n),
                fmi2OK
            );
            let mut buf = vec![0u8; n];
            assert_eq!(
                ffi::serialize_fmu_state::<M>(self.c, s, buf.as_mut_ptr() as _, n),
                fmi2OK
            );
            buf
        }
    }

    pub fn deserialize(&self, bytes: &[u8], s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: bytes.len() readable bytes, a live pointer.
        unsafe { ffi::de_serialize_fmu_state::<M>(self.c, bytes.as_ptr() as _, bytes.len(), s) }
    }

    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: a live double.
        let st = unsafe { ffi::get_real_status::<M>(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        assert_eq!(st, fmi2OK);
        t
    }

    /// Messages with this status so far.
    pub fn messages(&self, status: fmi2Status) -> Vec<String> {
        self.log
            .records
            .borrow()
            .iter()
            .filter(|r| r.status == status as c_int)
            .map(|r| r.message.clone())
            .collect()
    }
}

impl<M: FmuModel> Drop for Master<M> {
    fn drop(&mut self) {
        // SAFETY: a live component, never used again.
        unsafe { ffi::free_instance::<M>(self.c) }
    }
}
