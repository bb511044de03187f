//! The FMI 2.0 co-simulation state machine (FMI 2.0 §4.2.4; docs/fmi-layer.md): the states,
//! for every exported function the mask of states it may be called in, and for every variable
//! the states the master may set it in ([`Variable::settable_in`]).

use crate::variables::{Causality, Initial, Variability, Variable};
use serde::{Deserialize, Serialize};

/// States of a co-simulation slave. `StartAndEnd` is the state before `fmi2Instantiate` and
/// after `fmi2FreeInstance`; no live instance is ever in it, it exists for the masks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    StartAndEnd,
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    /// Every state, in declaration order.
    pub const ALL: [State; 10] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    const fn of(states: &[State]) -> Mask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        Mask(bits)
    }

    const fn all_but(states: &[State]) -> Mask {
        Mask(!Mask::of(states).0 & Mask::of(&State::ALL).0)
    }

    /// Whether `state` is in the set.
    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }
}

use State::*;

const ANY: Mask = Mask::of(&State::ALL);
const ALIVE: Mask = Mask::all_but(&[StartAndEnd]);
/// FreeInstance, Reset and the FMU-state functions.
const NOT_BUSY: Mask = Mask::all_but(&[StartAndEnd, StepInProgress, Fatal]);
const READABLE: Mask = Mask::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const WRITABLE: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete]);
const STATUS: Mask = Mask::of(&[StepComplete, StepInProgress, StepFailed, Terminated]);

/// The 34 exported functions (25 common + 9 co-simulation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Call {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    /// All of them, in the order of `fmi2Functions.h`.
    pub const ALL: [Call; 34] = [
        Call::GetTypesPlatform,
        Call::GetVersion,
        Call::SetDebugLogging,
        Call::Instantiate,
        Call::FreeInstance,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::GetReal,
        Call::GetInteger,
        Call::GetBoolean,
        Call::GetString,
        Call::SetReal,
        Call::SetInteger,
        Call::SetBoolean,
        Call::SetString,
        Call::GetFMUstate,
        Call::SetFMUstate,
        Call::FreeFMUstate,
        Call::SerializedFMUstateSize,
        Call::SerializeFMUstate,
        Call::DeSerializeFMUstate,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::GetRealStatus,
        Call::GetIntegerStatus,
        Call::GetBooleanStatus,
        Call::GetStringStatus,
    ];

    /// The C name, e.g. `fmi2DoStep`.
    pub fn name(self) -> &'static str {
        match self {
            Call::GetTypesPlatform => "fmi2GetTypesPlatform",
            Call::GetVersion => "fmi2GetVersion",
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::Instantiate => "fmi2Instantiate",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states this function may be called in (FMI 2.0 §4.2.4).
    pub fn allowed(self) -> Mask {
        match self {
            Call::GetTypesPlatform | Call::GetVersion => ANY,
            Call::SetDebugLogging => ALIVE,
            Call::Instantiate => Mask::of(&[StartAndEnd]),
            Call::SetupExperiment | Call::EnterInitializationMode => Mask::of(&[Instantiated]),
            Call::ExitInitializationMode => Mask::of(&[InitializationMode]),
            Call::DoStep => Mask::of(&[StepComplete]),
            Call::CancelStep => Mask::of(&[StepInProgress]),
            Call::Terminate => Mask::of(&[StepComplete, StepFailed]),
            Call::Reset
            | Call::FreeInstance
            | Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => NOT_BUSY,
            Call::GetReal
            | Call::GetInteger
            | Call::GetBoolean
            | Call::GetString
            | Call::GetDirectionalDerivative => READABLE,
            Call::SetReal
            | Call::SetInteger
            | Call::SetBoolean
            | Call::SetString
            | Call::SetRealInputDerivatives => WRITABLE,
            Call::GetRealOutputDerivatives => {
                Mask::of(&[StepComplete, StepFailed, StepCanceled, Terminated])
            }
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STATUS,
        }
    }
}

/// Which variables a master may set in which state (FMI 2.0 §4.2.4).
impl Variable {
    /// Whether the master may set this variable in `state` (FMI 2.0 §4.2.4); `Err` says why not.
    ///
    /// Outputs, calculated parameters, locals and the independent variable are never set by
    /// the master: the FMU calculates them.
    pub fn settable_in(&self, state: State) -> Result<(), &'static str> {
        match self.causality {
            Causality::Parameter | Causality::Input => {}
            _ => {
                return Err(
                    "only parameters and inputs can be set; this variable is calculated by the FMU",
                )
            }
        }
        if self.variability == Variability::Constant {
            return Err("a constant can never be set");
        }
        let input = self.causality == Causality::Input;
        match state {
            State::Instantiated if input || self.initial_is_given() => Ok(()),
            State::Instantiated => Err("in Instantiated only inputs and variables with initial exact/approx can be set"),
            State::InitializationMode if input || self.initial == Some(Initial::Exact) => Ok(()),
            State::InitializationMode => Err("in InitializationMode only inputs and variables with initial exact can be set"),
            State::StepComplete if input || self.variability == Variability::Tunable => Ok(()),
            State::StepComplete => Err("after initialization only inputs and tunable parameters can be set; this parameter is fixed"),
            _ => Err("no variable can be set in this state"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::VariableTable;

    crate::fmi_variables! {
        enum T {
            P => Variable::real("a.p", "a parameter").parameter(1.0).unit("m").range(0.0, 2.0),
            I => Variable::real("u", "an input").input(0.5).angle(),
            O => Variable::real("y[1]", "an output").output(&[T::I]).unit("N"),
        }
    }

    #[test]
    fn masks_follow_the_checklist() {
        // Spot checks of the rules that masters are known to exercise.
        assert!(!Call::GetReal.allowed().contains(Instantiated));
        assert!(Call::GetReal.allowed().contains(InitializationMode));
        assert!(Call::SetReal.allowed().contains(Instantiated));
        assert!(!Call::SetReal.allowed().contains(StepFailed));
        assert!(Call::Terminate.allowed().contains(StepFailed));
        assert!(!Call::Terminate.allowed().contains(Instantiated));
        assert!(!Call::Reset.allowed().contains(StepInProgress));
        assert!(!Call::FreeInstance.allowed().contains(Fatal));
        assert!(Call::GetRealStatus.allowed().contains(StepFailed));
        assert!(!Call::SetDebugLogging.allowed().contains(StartAndEnd));
        assert!(Call::SetDebugLogging.allowed().contains(Fatal));
        // Nothing but the constant queries is allowed after a Fatal.
        for call in Call::ALL {
            let expect = matches!(
                call,
                Call::GetTypesPlatform | Call::GetVersion | Call::SetDebugLogging
            );
            assert_eq!(call.allowed().contains(Fatal), expect, "{}", call.name());
        }
    }

    #[test]
    fn settability_follows_the_state() {
        let t = VariableTable::new::<T>();
        let (p, i, o) = (&t.variables[0], &t.variables[1], &t.variables[2]);
        assert!(p.settable_in(State::Instantiated).is_ok());
        assert!(p.settable_in(State::InitializationMode).is_ok());
        assert!(
            p.settable_in(State::StepComplete).is_err(),
            "fixed parameter"
        );
        assert!(Variable {
            variability: Variability::Tunable,
            ..p.clone()
        }
        .settable_in(State::StepComplete)
        .is_ok());
        for s in [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
        ] {
            assert!(i.settable_in(s).is_ok());
            assert!(o.settable_in(s).is_err());
        }
        assert!(i.settable_in(State::Terminated).is_err());
    }
}
