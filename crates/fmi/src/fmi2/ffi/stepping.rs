//! `fmi2DoStep`, the status queries (FMI 2.0 §4.2.3), and the functions this FMU declares
//! unsupported.

use super::guard::with;
use crate::fmi2::instance::Instance;
use crate::fmi2::state_machine::Call;
use crate::fmi2::types::fmi2Status::{self, *};
use crate::fmi2::types::*;
use crate::FmuModel;

/// A function this FMU declares unsupported (`providesDirectionalDerivative="false"`, no
/// input/output derivatives, no asynchronous steps): `fmi2Error` with the reason.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn unsupported<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    reason: &'static str,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            inst.fail(call.name(), &format!("not supported: {reason}"))
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { with::<M>(c, Call::DoStep, |inst| inst.do_step(t, h)) }
}

/// The common body of the `fmi2Get*Status` functions; `answer` returns the value for the
/// kinds this FMU knows, `None` for the others. A defined kind this FMU cannot give returns
/// `fmi2Discard` (FMI 2.0 §4.2.3: "If a status is required which cannot be retrieved by the
/// slave it returns fmi2Discard"); a kind outside the enumeration is an `fmi2Error`.
///
/// # Safety
/// FMI 2.0 pointer contract.
unsafe fn get_status_of<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            if value.is_null() {
                return inst.fail(call.name(), "value is NULL");
            }
            if !(FMI2_DO_STEP_STATUS..=FMI2_TERMINATED).contains(&kind) {
                return inst.fail(call.name(), &format!("{kind} is not an fmi2StatusKind"));
            }
            match answer(inst, kind) {
                Some(v) => {
                    value.write(v);
                    fmi2OK
                }
                None => {
                    inst.logger.status(
                        fmi2Discard,
                        &format!(
                            "{}: status kind {kind} is not available from this FMU (it never runs a step asynchronously)",
                            call.name()
                        ),
                    );
                    fmi2Discard
                }
            }
        })
    }
}

/// `fmi2GetStatus`: no kind applies (only asynchronous steps have a do-step status).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { get_status_of::<M, _>(c, Call::GetStatus, kind, value, |_, _| None) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_status_of::<M, _>(c, Call::GetRealStatus, kind, value, |inst, k| {
            (k == FMI2_LAST_SUCCESSFUL_TIME).then_some(inst.core.last_successful_time)
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status kind exists in FMI 2.0.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { get_status_of::<M, _>(c, Call::GetIntegerStatus, kind, value, |_, _| None) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is true after a step the model ended the
/// simulation in ([`crate::StepResult::Terminate`]: a ground impact, a divergence), so the
/// master stops at `fmi2LastSuccessfulTime`; false otherwise (a plain discard can be retried
/// with a smaller step).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_status_of::<M, _>(c, Call::GetBooleanStatus, kind, value, |inst, k| {
            (k == FMI2_TERMINATED).then_some(if inst.core.terminated {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            })
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` only exists for asynchronous steps.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe { get_status_of::<M, _>(c, Call::GetStringStatus, kind, value, |_, _| None) }
}
