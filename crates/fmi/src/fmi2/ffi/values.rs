//! `fmi2Get{Real,Integer,Boolean,String}` and `fmi2Set{Real,Integer,Boolean,String}`: the C
//! arrays become slices, and each value is converted between its C type and a [`Value`].

use super::guard::{c_str, slice, with};
use crate::fmi2::state_machine::Call;
use crate::fmi2::types::fmi2Status::{self, *};
use crate::fmi2::types::*;
use crate::variables::{Value, VarType};
use crate::FmuModel;
use libc::size_t;

/// The common body of the `fmi2Get*` functions: reads `n` values of base type `ty` and writes
/// them with `write` into the master's array.
///
/// # Safety
/// FMI 2.0 pointer contract: `vr` and `out` point to `n` elements.
unsafe fn get_values<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    n: size_t,
    out: *mut T,
    ty: VarType,
    convert: impl Fn(&Value) -> T,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            if n == 0 {
                return fmi2OK;
            }
            let (Ok(vrs), false) = (slice(vr, n), out.is_null()) else {
                return inst.fail(call.name(), "vr or value is NULL");
            };
            // `out` holds n values by contract, and i < n.
            inst.get_each(call.name(), vrs, ty, |i, v| out.add(i).write(convert(v)))
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_values::<M, _>(c, Call::GetReal, vr, n, value, VarType::Real, |v| match v {
            Value::Real(x) => *x,
            _ => unreachable!("resolved as Real"),
        })
    }
}

/// `fmi2GetInteger` (also Enumerations).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_values::<M, _>(
            c,
            Call::GetInteger,
            vr,
            n,
            value,
            VarType::Integer,
            |v| match v {
                Value::Integer(x) => *x,
                _ => unreachable!("resolved as Integer"),
            },
        )
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        get_values::<M, _>(
            c,
            Call::GetBoolean,
            vr,
            n,
            value,
            VarType::Boolean,
            |v| match v {
                Value::Boolean(b) => *b as fmi2Boolean,
                _ => unreachable!("resolved as Boolean"),
            },
        )
    }
}

/// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on this instance.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, Call::GetString, |inst| {
            if n == 0 {
                return fmi2OK;
            }
            let (Ok(vrs), false) = (slice(vr, n), value.is_null()) else {
                return inst.fail("fmi2GetString", "vr or value is NULL");
            };
            match inst.get_strings(vrs) {
                Ok(ptrs) => {
                    for (i, p) in ptrs.into_iter().enumerate() {
                        value.add(i).write(p);
                    }
                    fmi2OK
                }
                Err(s) => s,
            }
        })
    }
}

/// The common body of the `fmi2Set*` functions.
///
/// # Safety
/// FMI 2.0 pointer contract: `vr` and `input` point to `n` elements.
unsafe fn set_values<M: FmuModel, T: Copy>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    n: size_t,
    input: *const T,
    ty: VarType,
    convert: impl Fn(T) -> Result<Value, &'static str>,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        with::<M>(c, call, |inst| {
            if n == 0 {
                return fmi2OK;
            }
            let (Ok(vrs), Ok(raw)) = (slice(vr, n), slice(input, n)) else {
                return inst.fail(call.name(), "vr or value is NULL");
            };
            inst.set_each(call.name(), vrs, ty, |i| convert(raw[i]))
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        set_values::<M, _>(c, Call::SetReal, vr, n, value, VarType::Real, |x| {
            Ok(Value::Real(x))
        })
    }
}

/// `fmi2SetInteger` (also Enumerations).
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        set_values::<M, _>(c, Call::SetInteger, vr, n, value, VarType::Integer, |x| {
            Ok(Value::Integer(x))
        })
    }
}

/// `fmi2SetBoolean`: any non-zero `int` is true, as in C.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by contract.
    unsafe {
        set_values::<M, _>(c, Call::SetBoolean, vr, n, value, VarType::Boolean, |x| {
            Ok(Value::Boolean(x != FMI2_FALSE))
        })
    }
}

/// `fmi2SetString`.
///
/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: by contract; each string is checked for NULL before it is read.
    unsafe {
        set_values::<M, _>(
            c,
            Call::SetString,
            vr,
            n,
            value,
            VarType::String,
            |p| match c_str(p) {
                Some(Ok(s)) => Ok(Value::String(s.to_owned())),
                Some(Err(_)) => Err("a string is not UTF-8"),
                None => Err("a string is NULL"),
            },
        )
    }
}
