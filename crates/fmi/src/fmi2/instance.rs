//! One FMU instance: the co-simulation state machine around a model, the value store, and the
//! rules for get, set and step. Safe code; [`super::ffi`] turns C arguments into the slices
//! used here and checks the state mask before calling in.

use super::state_machine::State;
use super::types::fmi2Status::{self, *};
use crate::logger::{num, Category, Logger};
use crate::variables::{Causality, Value, Values, VarType, Variable};
use crate::{FmuModel, InstantiateContext, Phase, StepResult};
use serde::{Deserialize, Serialize};
use std::ffi::CString;

/// The part of an instance that is an FMU state: everything that determines what the next
/// call returns. Cloned by `fmi2GetFMUstate`, serialized by `fmi2SerializeFMUstate`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound(
    serialize = "M: Serialize",
    deserialize = "M: serde::de::DeserializeOwned"
))]
pub struct Core<M> {
    pub model: M,
    pub values: Values,
    pub state: State,
    /// Current communication point (s).
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    /// End of the last step that succeeded (`fmi2LastSuccessfulTime`).
    pub last_successful_time: f64,
    /// The last step ended the simulation ([`StepResult::Terminate`]):
    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub terminated: bool,
    /// Inputs, parameters or the state changed since outputs were last calculated.
    pub dirty: bool,
}

/// A live instance.
pub struct Instance<M: FmuModel> {
    pub logger: Logger,
    pub core: Core<M>,
    /// The state right after instantiation, restored by `fmi2Reset`.
    pristine: Core<M>,
    /// The GUID, computed once at instantiation (it is needed to serialize FMU states).
    pub guid: String,
    /// Keeps the strings returned by the last `fmi2GetString` alive, as FMI requires.
    string_buffer: Vec<CString>,
}

/// Relative tolerance on `currentCommunicationPoint` against the internal time: masters
/// accumulate `t += h` in floating point, so their time drifts by a few ulps per step.
const TIME_TOLERANCE: f64 = 1e-9;

impl<M: FmuModel> Instance<M> {
    /// `fmi2Instantiate` after the C arguments were checked.
    pub fn new(
        logger: Logger,
        guid: String,
        ctx_resources: Option<std::path::PathBuf>,
    ) -> Result<Self, (Logger, String)> {
        let instantiated = M::instantiate(&InstantiateContext {
            instance_name: logger.instance_name(),
            resources: ctx_resources,
            logger: &logger,
        });
        let model = match instantiated {
            Ok(m) => m,
            Err(e) => {
                return Err((
                    logger,
                    format!("{} cannot be instantiated: {e}", M::MODEL_IDENTIFIER),
                ))
            }
        };
        let start = M::default_experiment().start_time;
        let core = Core {
            model,
            values: M::variables().start_values(),
            state: State::Instantiated,
            time: start,
            start_time: start,
            stop_time: None,
            tolerance: None,
            last_successful_time: start,
            terminated: false,
            dirty: true,
        };
        Ok(Instance {
            logger,
            pristine: core.clone(),
            core,
            guid,
            string_buffer: Vec::new(),
        })
    }

    /// Logs an error for `func` and returns `fmi2Error`.
    pub fn fail(&self, func: &str, msg: &str) -> fmi2Status {
        self.logger.error(&format!("{func}: {msg}"));
        fmi2Error
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> fmi2Status {
        let f = "fmi2SetupExperiment";
        if !start.is_finite() {
            return self.fail(f, &format!("startTime {start} is not finite"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.fail(
                    f,
                    &format!("stopTime {stop} is not a finite time >= startTime {start}"),
                );
            }
        }
        if tolerance.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
            return self.fail(
                f,
                &format!("tolerance {tolerance:?} is not a positive number"),
            );
        }
        let c = &mut self.core;
        (c.tolerance, c.start_time, c.stop_time) = (tolerance, start, stop);
        (c.time, c.last_successful_time) = (start, start);
        fmi2OK
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> fmi2Status {
        let c = &mut self.core;
        match c
            .model
            .enter_initialization(c.time, &c.values, &self.logger)
        {
            Ok(()) => {
                c.state = State::InitializationMode;
                c.dirty = true;
                fmi2OK
            }
            Err(e) => self.fail("fmi2EnterInitializationMode", &e),
        }
    }

    /// `fmi2ExitInitializationMode`. A model that refuses its parameters puts the instance in
    /// the Error state (only Reset or FreeInstance can follow).
    pub fn exit_initialization(&mut self) -> fmi2Status {
        let c = &mut self.core;
        match c.model.exit_initialization(c.time, &c.values, &self.logger) {
            Ok(()) => {
                c.state = State::StepComplete;
                c.dirty = true;
                self.logger
                    .event(&format!("initialized at t = {} s", num(c.time)));
                fmi2OK
            }
            Err(e) => {
                c.state = State::Error;
                self.fail("fmi2ExitInitializationMode", &e)
            }
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> fmi2Status {
        self.core.state = State::Terminated;
        fmi2OK
    }

    /// `fmi2Reset`: back to Instantiated with the start values and the model as instantiated.
    pub fn reset(&mut self) -> fmi2Status {
        self.core = self.pristine.clone();
        fmi2OK
    }

    /// Brings the calculated variables up to date before a get of `vrs`: those alone where
    /// the model can ([`FmuModel::calculate_only`]), else all.
    fn refresh(&mut self, vrs: &[u32]) {
        let c = &mut self.core;
        if c.dirty {
            let phase = if c.state == State::InitializationMode {
                Phase::Initialization
            } else {
                Phase::Simulation
            };
            if !c.model.calculate_only(phase, c.time, &mut c.values, vrs) {
                c.model.calculate_outputs(phase, c.time, &mut c.values);
                c.dirty = false;
            }
        }
    }

    /// Looks up the variable of value reference `vr` in a get or set and checks it has the
    /// base type `want` (Enumerations are read and written as Integers).
    fn resolve(&self, func: &str, vr: u32, want: VarType) -> Result<&'static Variable, fmi2Status> {
        let var = M::variables()
            .get(vr)
            .ok_or_else(|| self.fail(func, &format!("unknown value reference {vr}")))?;
        let ty = if var.ty == VarType::Enumeration {
            VarType::Integer
        } else {
            var.ty
        };
        if ty != want {
            return Err(self.fail(
                func,
                &format!(
                    "`{}` (value reference {vr}) is a {:?}, not a {want:?}",
                    var.name, var.ty
                ),
            ));
        }
        Ok(var)
    }

    /// `fmi2Get*`: checks every value reference first (known, of type `want`), brings the
    /// calculated variables up to date, then hands `write` each value with its position in
    /// `vrs`. No allocation: a master reads outputs at every communication point.
    pub fn get_each(
        &mut self,
        func: &str,
        vrs: &[u32],
        want: VarType,
        mut write: impl FnMut(usize, &Value),
    ) -> fmi2Status {
        for &vr in vrs {
            if let Err(s) = self.resolve(func, vr, want) {
                return s;
            }
        }
        self.refresh(vrs);
        for (i, &vr) in vrs.iter().enumerate() {
            write(i, self.core.values.get(vr).expect("table and store agree"));
        }
        fmi2OK
    }

    /// [`Self::get_each`] collected.
    pub fn get(
        &mut self,
        func: &str,
        vrs: &[u32],
        want: VarType,
    ) -> Result<Vec<Value>, fmi2Status> {
        let mut values = Vec::with_capacity(vrs.len());
        match self.get_each(func, vrs, want, |_, v| values.push(v.clone())) {
            fmi2OK => Ok(values),
            s => Err(s),
        }
    }

    /// `fmi2GetString`: C strings that stay valid until the next `fmi2GetString`.
    pub fn get_strings(&mut self, vrs: &[u32]) -> Result<Vec<*const libc::c_char>, fmi2Status> {
        let values = self.get("fmi2GetString", vrs, VarType::String)?;
        self.string_buffer = values
            .iter()
            .map(|v| match v {
                Value::String(s) => crate::logger::c_string(s),
                _ => unreachable!("resolved as String"),
            })
            .collect();
        Ok(self.string_buffer.iter().map(|s| s.as_ptr()).collect())
    }

    /// `fmi2Set*`: checks every value first (known variable, right type, settable in this
    /// state, finite, inside [min, max], an item of its enumeration) and only then stores them
    /// all, so a refused call changes nothing. `value_at(i)` converts the i-th value from the
    /// C type (it may be called twice per value: once to check, once to store; no allocation
    /// for numbers). Values equal to the stored ones, bit for bit, leave the calculated
    /// variables valid: a master that sets an unchanged input costs no new evaluation.
    pub fn set_each(
        &mut self,
        func: &str,
        vrs: &[u32],
        want: VarType,
        value_at: impl Fn(usize) -> Result<Value, &'static str>,
    ) -> fmi2Status {
        let table = M::variables();
        for (i, &vr) in vrs.iter().enumerate() {
            let var = match self.resolve(func, vr, want) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let value = match value_at(i) {
                Ok(v) => v,
                Err(e) => return self.fail(func, e),
            };
            let rule = var
                .settable_in(self.core.state)
                .map_err(|e| format!("{e} (state {:?})", self.core.state))
                .and_then(|()| table.check_value(var, &value));
            if let Err(rule) = rule {
                let kind = if var.causality == Causality::Input {
                    "input"
                } else {
                    var.causality.as_str()
                };
                return self.fail(
                    func,
                    &format!(
                        "refused `{}` = {} ({kind}): {rule}; value unchanged",
                        var.name,
                        value.describe()
                    ),
                );
            }
        }
        for (i, &vr) in vrs.iter().enumerate() {
            let value = value_at(i).expect("converted above");
            let var = table.get(vr).expect("resolved above");
            if self
                .core
                .values
                .get(vr)
                .is_some_and(|old| old.same_bits(&value))
            {
                continue;
            }
            if var.causality == Causality::Parameter && self.core.state == State::StepComplete {
                self.logger.event(&format!(
                    "tunable parameter `{}` set to {}",
                    var.name,
                    value.describe()
                ));
            }
            self.core.values.set(vr, value);
            self.core.dirty = true;
        }
        fmi2OK
    }

    /// `fmi2DoStep`. Bad arguments (a non-positive or non-finite step, a communication point
    /// that is not the current time, a step past the stop time) are refused with `fmi2Error`
    /// and leave everything as it was. A `Discard` from the model restores the model to the
    /// start of the step (its [`FmuModel::checkpoint`]) and leads to StepFailed; a `Terminate`
    /// does the same and makes `fmi2Terminated` true; an `Error` leads to the Error state.
    /// Discard messages are always logged (with the reason and the time the state stays at).
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        let f = "fmi2DoStep";
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                f,
                &format!("communicationStepSize {h} is not a finite positive number"),
            );
        }
        let now = self.core.time;
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return self.fail(
                f,
                &format!("currentCommunicationPoint {t} is not the current time {now}"),
            );
        }
        if let Some(stop) = self.core.stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return self.fail(
                    f,
                    &format!("the step to {} goes past stopTime {stop}", t + h),
                );
            }
        }
        let c = &mut self.core;
        let before = c.model.checkpoint();
        // The model sees the instance's own clock (equal to `t` within the tolerance above):
        // the outputs calculated since the last step were calculated at that time, so a model
        // can tell, bit for bit, that its step starts where they were.
        let result = c.model.do_step(now, h, &c.values, &self.logger);
        // Messages only: `num` formats, which the successful step does not need.
        let from = || num(now);
        match result {
            StepResult::Ok => {
                c.time = t + h;
                c.last_successful_time = c.time;
                c.dirty = true;
                fmi2OK
            }
            StepResult::Warning(w) => {
                c.time = t + h;
                c.last_successful_time = c.time;
                c.dirty = true;
                self.logger
                    .warning(&format!("{f} at t = {} s: {w}", from()));
                fmi2Warning
            }
            StepResult::Discard(ref msg) | StepResult::Terminate(ref msg) => {
                let ended = matches!(result, StepResult::Terminate(_));
                c.model.restore(before);
                c.state = State::StepFailed;
                c.terminated = ended;
                let (from, by) = (from(), num(h));
                let (what, flag) = if ended {
                    (
                        " discarded, the simulation has ended:",
                        ", fmi2Terminated is true",
                    )
                } else {
                    (" discarded:", "")
                };
                self.logger.status(
                    fmi2Discard,
                    &format!(
                        "{f} from t = {from} s with h = {by} s{what} {msg}; the state stays at \
                         t = {from} s (fmi2LastSuccessfulTime){flag}"
                    ),
                );
                fmi2Discard
            }
            StepResult::Error(msg) => {
                c.state = State::Error;
                self.fail(f, &format!("at t = {} s: {msg}", from()))
            }
        }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> fmi2Status {
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => fmi2OK,
            Err(e) => self.fail("fmi2SetDebugLogging", &e),
        }
    }

    /// Logs an FMI call when `logCalls` is on.
    pub fn trace(&self, func: &str) {
        if self.logger.enabled(fmi2OK, Category::Calls) {
            self.logger.log(
                fmi2OK,
                Category::Calls,
                &format!(
                    "{func} (state {:?}, t = {} s)",
                    self.core.state,
                    num(self.core.time)
                ),
            );
        }
    }
}
