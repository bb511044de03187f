//! Tests of the table: its validation rule by rule, structured names, `initially_all_but`,
//! and enumerations by item name.

use super::*;

crate::fmi_variables! {
    enum T {
        P => Variable::real("a.p", "a parameter").parameter(1.0).unit("m").range(0.0, 2.0),
        I => Variable::real("u", "an input").input(0.5).angle(),
        O => Variable::real("y[1]", "an output").output(&[T::I]).unit("N"),
        E => Variable::enumeration::<Mode>("mode", "an enum").parameter(2),
        Bad => Variable::boolean("der(a.p)", "a flag").parameter(false),
    }
}

fn good(v: T) -> Variable {
    v.declare()
}

fn problems_with(f: impl Fn(T) -> Option<Variable>) -> Vec<String> {
    let table = VariableTable::with(|v| f(v).unwrap_or_else(|| good(v)));
    table.validate().err().unwrap_or_default()
}

#[test]
fn a_legal_table_validates() {
    assert_eq!(problems_with(|_| None), Vec::<String>::new());
}

/// `initially_all_but` becomes the list of every known (inputs and exact parameters) but
/// the named ones; naming an output there is refused.
#[test]
fn initially_all_but_lists_the_other_knowns() {
    let table = VariableTable::with(|v| match v {
        T::O => good(T::O).initially_all_but(&[T::E]),
        _ => good(v),
    });
    let o = table.get(T::O.vr()).unwrap();
    assert_eq!(
        o.initial_dependencies,
        Some(vec![T::P.vr(), T::I.vr(), T::Bad.vr()])
    );
    assert!(table.validate().is_ok());
    let problems = problems_with(|v| (v == T::O).then(|| good(T::O).initially_all_but(&[T::O])));
    assert!(
        problems.iter().any(|p| p.contains("initially_all_but")),
        "{problems:?}"
    );
}

/// Each rule of that table is enforced: break one at a time and the validator names it.
#[test]
fn illegal_tables_are_rejected() {
    type Alteration = Box<dyn Fn(T) -> Option<Variable>>;
    let cases: Vec<(&str, Alteration)> = vec![
        (
            "illegal combination",
            Box::new(|v| {
                (v == T::P).then(|| Variable {
                    variability: Variability::Continuous,
                    ..good(T::P)
                })
            }),
        ),
        (
            "illegal combination",
            Box::new(|v| {
                (v == T::I).then(|| Variable {
                    initial: Some(Initial::Exact),
                    ..good(T::I)
                })
            }),
        ),
        (
            "start value is forbidden",
            Box::new(|v| {
                (v == T::O).then(|| Variable {
                    start: Some(1.0.into()),
                    ..good(T::O)
                })
            }),
        ),
        (
            "start value is required",
            Box::new(|v| {
                (v == T::P).then(|| Variable {
                    start: None,
                    ..good(T::P)
                })
            }),
        ),
        (
            "duplicate name",
            Box::new(|v| {
                (v == T::O).then(|| Variable {
                    name: "u",
                    ..good(T::O)
                })
            }),
        ),
        (
            "structured name",
            Box::new(|v| {
                (v == T::O).then(|| Variable {
                    name: "1y",
                    ..good(T::O)
                })
            }),
        ),
        (
            "unit catalog",
            Box::new(|v| (v == T::O).then(|| good(T::O).unit("furlong"))),
        ),
        (
            "needs a unit",
            Box::new(|v| {
                (v == T::O).then(|| Variable {
                    unit: None,
                    ..good(T::O)
                })
            }),
        ),
        (
            "outside",
            Box::new(|v| (v == T::P).then(|| good(T::P).parameter(3.0))),
        ),
        (
            "not an item",
            Box::new(|v| (v == T::E).then(|| good(T::E).parameter(3))),
        ),
        (
            "not an input",
            Box::new(|v| (v == T::O).then(|| good(T::O).output(&[T::P]))),
        ),
        (
            "must declare its direct feedthrough",
            Box::new(|v| {
                (v == T::O).then(|| Variable {
                    feedthrough: None,
                    ..good(T::O)
                })
            }),
        ),
        (
            "only Reals can be continuous",
            Box::new(|v| {
                (v == T::Bad).then(|| Variable::boolean("b", "b").input(true).tunable_continuous())
            }),
        ),
        (
            "no description",
            Box::new(|v| {
                (v == T::P).then(|| Variable {
                    description: " ",
                    ..good(T::P)
                })
            }),
        ),
    ];
    for (expected, case) in cases {
        let problems = problems_with(case);
        assert!(
            problems.iter().any(|p| p.contains(expected)),
            "expected a problem containing {expected:?}, got {problems:?}"
        );
    }
}

impl Variable {
    fn tunable_continuous(self) -> Self {
        Variable {
            variability: Variability::Continuous,
            ..self
        }
    }
}

#[test]
fn structured_names() {
    for ok in [
        "a",
        "a.b",
        "a_1.b[2]",
        "x[1,2].y",
        "der(x)",
        "der(a.b,2)",
        "_x",
    ] {
        assert!(is_structured_name(ok), "{ok}");
    }
    for bad in [
        "", "1a", "a..b", "a.", "a[x]", "a[1", "a b", "der(1x)", "a-b",
    ] {
        assert!(!is_structured_name(bad), "{bad}");
    }
}

crate::fmi_enum! {
    enum Mode: "Mode", "modes" {
        One = ("one", "first"),
        Two = ("two", "second"),
    }
}

/// Items by name and by value agree both ways, and what is not an item is `None`.
#[test]
fn enumerations_by_item_name() {
    assert_eq!((Mode::One.as_fmi(), Mode::Two.as_fmi()), (1, 2));
    assert_eq!(Mode::from_name("two"), Some(Mode::Two));
    assert_eq!(Mode::Two.item_name(), "two");
    assert_eq!(Value::from(Mode::Two), Value::Integer(2));
    for bad in [0, 3, -1, i32::MIN] {
        assert_eq!(Mode::from_fmi(bad), None, "{bad}");
        assert_eq!(Mode::TYPE.item_name(bad), None, "{bad}");
    }
    assert_eq!(Mode::from_name("Two"), None);
    let t = VariableTable::new::<T>();
    assert_eq!(t.item_value("mode", "one"), Ok(1));
    let err = t.item_value("mode", "three").unwrap_err();
    assert!(err.contains("one, two"), "{err}");
    assert!(t.item_value("a.p", "one").is_err());
    assert!(t.item_value("nope", "one").is_err());
    let mut values = t.start_values();
    assert_eq!(values.item::<Mode>(T::E), Some(Mode::Two));
    values.set(T::E.vr(), Mode::One.into());
    assert_eq!(values.item::<Mode>(T::E), Some(Mode::One));
}
