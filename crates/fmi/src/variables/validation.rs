//! The checks: of a value a master sets (type, finiteness, limits, enumeration items) and of
//! a whole table against the rules of the standard (legal attribute combinations, start
//! values, structured names, units, dependencies).

use super::declaration::{Causality, Initial, VarType, Variability, Variable};
use super::table::VariableTable;
use super::values::{format_real, Value};
use crate::units;
use std::collections::HashSet;

impl VariableTable {
    /// Checks a value the master wants to store against the variable's type, limits and
    /// items. `Err` is the rule it breaks.
    pub fn check_value(&self, var: &Variable, value: &Value) -> Result<(), String> {
        if !value.fits(var.ty) {
            return Err(format!("the variable is of type {:?}", var.ty));
        }
        let x = match value {
            Value::Real(x) if !x.is_finite() => return Err("the value is not finite".into()),
            Value::Real(x) => *x,
            Value::Integer(i) => *i as f64,
            _ => return Ok(()),
        };
        if let Some(et) = &var.declared_type {
            if !et.contains(x as i32) {
                let items: Vec<String> = et
                    .items
                    .iter()
                    .enumerate()
                    .map(|(i, (n, _))| format!("{}={n}", i + 1))
                    .collect();
                return Err(format!("not an item of {} ({})", et.name, items.join(", ")));
            }
        }
        if var.min.is_some_and(|m| x < m) || var.max.is_some_and(|m| x > m) {
            return Err(format!(
                "outside [{}, {}]",
                var.min.map_or("-inf".into(), format_real),
                var.max.map_or("inf".into(), format_real)
            ));
        }
        Ok(())
    }

    /// Checks the table against FMI 2.0 (§2.2.7 and §2.2.8): legal causality / variability /
    /// initial combinations, start values present exactly where required, unique structured
    /// names, declared units and types, limits that contain the start values, and dependency
    /// lists that reference legal variables. Returns every problem found.
    pub fn validate(&self) -> Result<(), Vec<String>> {
        let mut problems = Vec::new();
        let mut names = HashSet::new();
        let mut independents = 0;
        for (i, v) in self.variables.iter().enumerate() {
            let mut bad = |msg: String| problems.push(format!("`{}`: {msg}", v.name));
            if v.vr as usize != i {
                bad(format!("value reference {} at position {i}", v.vr));
            }
            if !names.insert(v.name) {
                bad("duplicate name".into());
            }
            if !is_structured_name(v.name) {
                bad("not a legal structured name".into());
            }
            if v.description.trim().is_empty() {
                bad("no description".into());
            }
            if let Err(e) = legal_combination(v) {
                bad(e);
            }
            if v.causality == Causality::Independent {
                independents += 1;
            }
            if v.ty != VarType::Real && v.variability == Variability::Continuous {
                bad("only Reals can be continuous".into());
            }
            let start_required = v.initial_is_given() || v.causality == Causality::Input;
            match (&v.start, start_required) {
                (None, true) => bad("a start value is required".into()),
                (Some(_), false) => bad("a start value is forbidden here".into()),
                (Some(s), true) => {
                    if let Err(e) = self.check_value(v, s) {
                        bad(format!("start {}: {e}", s.describe()));
                    }
                }
                (None, false) => {}
            }
            if let (Some(lo), Some(hi)) = (v.min, v.max) {
                if lo.is_nan() || hi.is_nan() || lo > hi {
                    bad(format!("min {lo} > max {hi}"));
                }
            }
            match (v.ty, v.unit) {
                (VarType::Real, None) => bad("a Real needs a unit (\"1\" if dimensionless)".into()),
                (VarType::Real, Some(u)) => match units::lookup(u) {
                    None => bad(format!("unit `{u}` is not in the unit catalog")),
                    Some(def) => {
                        if let Some(d) = v.display_unit {
                            if !def.display.iter().any(|du| du.name == d) {
                                bad(format!("`{d}` is not a display unit of `{u}`"));
                            }
                        }
                    }
                },
                (_, Some(_)) => bad("only Reals have units".into()),
                _ => {}
            }
            match (v.ty, &v.declared_type) {
                (VarType::Enumeration, None) => bad("an Enumeration needs a declaredType".into()),
                (VarType::Enumeration, Some(_)) | (_, None) => {}
                (_, Some(_)) => bad("declaredType is only supported on Enumerations".into()),
            }
            match (v.causality, &v.feedthrough) {
                (Causality::Output, None) => {
                    bad("an output must declare its direct feedthrough".into())
                }
                (Causality::Output, Some(deps)) => {
                    for &d in deps {
                        if self.get(d).map(|x| x.causality) != Some(Causality::Input) {
                            bad(format!(
                                "feedthrough on value reference {d}, which is not an input"
                            ));
                        }
                    }
                }
                (_, Some(_)) => bad("only outputs have a feedthrough list".into()),
                (_, None) => {}
            }
            if let Some(but) = &v.initial_independent_of {
                for &d in but {
                    let known = self.get(d).is_some_and(|x| {
                        x.causality == Causality::Input || x.initial == Some(Initial::Exact)
                    });
                    if !known {
                        bad(format!("initially_all_but names value reference {d}, which is neither an input nor exact"));
                    }
                }
            }
            if let Some(deps) = &v.initial_dependencies {
                if !v.is_initial_unknown() {
                    bad("initial dependencies on a variable that is not an initial unknown".into());
                }
                for &d in deps {
                    let ok = self.get(d).is_some_and(|x| {
                        x.causality == Causality::Input || x.initial == Some(Initial::Exact)
                    });
                    if !ok {
                        bad(format!("initial dependency on value reference {d}, which is neither an input nor exact"));
                    }
                }
            }
        }
        if independents > 1 {
            problems.push("more than one independent variable".into());
        }
        let mut enum_names = HashSet::new();
        for e in &self.enumerations {
            if !enum_names.insert(e.name) || e.items.is_empty() {
                problems.push(format!(
                    "enumeration type `{}` is duplicated or empty",
                    e.name
                ));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }
}

/// FMI 2.0's table of legal causality / variability / initial combinations (§2.2.7).
fn legal_combination(v: &Variable) -> Result<(), String> {
    use Causality as C;
    use Initial as I;
    use Variability as Va;
    let ok = match (v.causality, v.variability, v.initial) {
        (C::Parameter, Va::Fixed | Va::Tunable, Some(I::Exact)) => true,
        (C::CalculatedParameter, Va::Fixed | Va::Tunable, Some(I::Calculated | I::Approx)) => true,
        (C::Input, Va::Discrete | Va::Continuous, None) => true,
        (C::Output, Va::Constant, Some(I::Exact)) => true,
        (C::Output, Va::Discrete | Va::Continuous, Some(_)) => true,
        (C::Local, Va::Constant, Some(I::Exact)) => true,
        (C::Local, Va::Fixed | Va::Tunable, Some(I::Calculated | I::Approx)) => true,
        (C::Local, Va::Discrete | Va::Continuous, Some(_)) => true,
        (C::Independent, Va::Continuous, None) => v.ty == VarType::Real,
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "illegal combination causality={} variability={} initial={}",
            v.causality.as_str(),
            v.variability.as_str(),
            v.initial.map_or("(none)", Initial::as_str)
        ))
    }
}

/// The FMI 2.0 structured naming grammar (§2.2.9), restricted to B-names (no quoted names):
/// `name = identifier | "der(" identifier ["," n] ")"`,
/// `identifier = bname ["[" n {"," n} "]"] {"." bname ["[" ... "]"]}`.
pub fn is_structured_name(name: &str) -> bool {
    if let Some(inner) = name.strip_prefix("der(").and_then(|s| s.strip_suffix(')')) {
        let (id, order) = match inner.split_once(',') {
            Some((id, n)) => (id, Some(n)),
            None => (inner, None),
        };
        return is_identifier(id) && order.is_none_or(is_unsigned);
    }
    is_identifier(name)
}

fn is_identifier(s: &str) -> bool {
    !s.is_empty()
        && s.split('.').all(|part| {
            let (bname, index) = match part.split_once('[') {
                Some((b, rest)) => match rest.strip_suffix(']') {
                    Some(idx) => (b, Some(idx)),
                    None => return false,
                },
                None => (part, None),
            };
            let mut chars = bname.chars();
            let first_ok = chars
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
            first_ok
                && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
                && index.is_none_or(|idx| idx.split(',').all(is_unsigned))
        })
}

fn is_unsigned(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_digit())
}
