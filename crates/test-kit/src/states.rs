//! The FMI 2.0 co-simulation state machine as a master sees it (FMI 2.0 §4.2.4, Fig. 7), for the
//! test masters' oracles: the misuse suite over the built `.so` files and the call-sequence
//! harness [`crate::fmi_calls`]. Written from the standard, independently of the layer's own
//! `animalopter_fmi::state_machine`, so that a mistake there is not copied here.

/// An instance's state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// Before `fmi2Instantiate` and after `fmi2FreeInstance`.
    StartAndEnd,
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl State {
    /// Every state.
    pub const ALL: [State; 7] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
    ];

    /// An instance exists.
    pub fn alive(self) -> bool {
        self != State::StartAndEnd
    }

    /// `fmi2Get*` of variables is allowed.
    pub fn readable(self) -> bool {
        use State::*;
        matches!(
            self,
            InitializationMode | StepComplete | StepFailed | Terminated
        )
    }

    /// `fmi2Set*` of variables is allowed (for the variables whose causality allows it there).
    pub fn writable(self) -> bool {
        use State::*;
        matches!(self, Instantiated | InitializationMode | StepComplete)
    }

    /// `fmi2Get*Status` is allowed.
    pub fn status_queries(self) -> bool {
        use State::*;
        matches!(self, StepComplete | StepFailed | Terminated)
    }
}
