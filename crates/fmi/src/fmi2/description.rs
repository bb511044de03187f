//! `modelDescription.xml`, `documentation/index.html` and the GUID, generated from a model's
//! variable table (FMI 2.0 §2.2 and §4.3). The output is deterministic: no clock, no map ordering.

use crate::hash::guid_of;
use crate::logger::Category;
use crate::units;
use crate::variables::{format_real, Causality, VarType, Variable, VariableTable};
use crate::FmuModel;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;
use std::collections::BTreeSet;

/// The GUID: an FNV-1a 128 hash of the model description as generated without GUID and
/// generation tool, i.e. of a canonical serialization of everything the interface declares
/// (identifier, variables with every attribute, types, units, structure, experiment). Any
/// change to the table changes it; rebuilding with another crate version does not.
pub fn guid<M: FmuModel>() -> String {
    guid_of(render::<M>("", "").as_bytes())
}

/// The complete `modelDescription.xml` of `M`.
pub fn model_description_xml<M: FmuModel>() -> String {
    let tool = concat!("animalopter ", env!("CARGO_PKG_VERSION"));
    render::<M>(&guid::<M>(), tool)
}

/// The XML writer plus helpers; writes into memory, so I/O cannot fail.
struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn event(&mut self, e: Event) {
        self.0.write_event(e).expect("writing to a Vec cannot fail");
    }
    fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.event(Event::Start(element(name, attrs)));
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.event(Event::Empty(element(name, attrs)));
    }
    fn close(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name)));
    }
}

fn element<'a>(name: &'a str, attrs: &[(&str, String)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    e
}

fn a(key: &'static str, value: impl ToString) -> (&'static str, String) {
    (key, value.to_string())
}

/// Writes a limit of a variable as its type requires (Integer limits as integers).
fn limit(v: &Variable, x: f64) -> String {
    match v.ty {
        VarType::Real => format_real(x),
        _ => (x as i64).to_string(),
    }
}

fn indices(table: &VariableTable, vrs: &[u32]) -> String {
    let mut idx: Vec<usize> = vrs
        .iter()
        .map(|&vr| table.index_of(vr).expect("dependency in table"))
        .collect();
    idx.sort_unstable();
    idx.dedup();
    idx.iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(" ")
}

fn render<M: FmuModel>(guid: &str, tool: &str) -> String {
    let table = M::variables();
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let mut root = vec![
        a("fmiVersion", "2.0"),
        a("modelName", M::MODEL_NAME),
        a("guid", guid),
        a("description", M::DESCRIPTION),
    ];
    if !tool.is_empty() {
        root.push(a("generationTool", tool));
    }
    root.extend([
        a("variableNamingConvention", "structured"),
        a("numberOfEventIndicators", 0),
    ]);
    x.open("fmiModelDescription", &root);

    x.empty(
        "CoSimulation",
        &[
            a("modelIdentifier", M::MODEL_IDENTIFIER),
            a("needsExecutionTool", false),
            a("canHandleVariableCommunicationStepSize", true),
            a("canInterpolateInputs", false),
            a("maxOutputDerivativeOrder", 0),
            a("canRunAsynchronuously", false),
            a("canBeInstantiatedOnlyOncePerProcess", false),
            a("canNotUseMemoryManagementFunctions", true),
            a("canGetAndSetFMUstate", true),
            a("canSerializeFMUstate", true),
            a("providesDirectionalDerivative", false),
        ],
    );

    // Only the units the table uses, in catalog order.
    let used: BTreeSet<&str> = table.variables.iter().filter_map(|v| v.unit).collect();
    x.open("UnitDefinitions", &[]);
    for u in units::CATALOG.iter().filter(|u| used.contains(u.name)) {
        x.open("Unit", &[a("name", u.name)]);
        let b = u.base;
        let exps: Vec<_> = [("kg", b.kg), ("m", b.m), ("s", b.s), ("rad", b.rad)]
            .into_iter()
            .filter(|(_, e)| *e != 0)
            .map(|(k, e)| a(k, e))
            .collect();
        x.empty("BaseUnit", &exps);
        for d in u.display {
            let mut attrs = vec![a("name", d.name), a("factor", format_real(d.factor))];
            if d.offset != 0.0 {
                attrs.push(a("offset", format_real(d.offset)));
            }
            x.empty("DisplayUnit", &attrs);
        }
        x.close("Unit");
    }
    x.close("UnitDefinitions");

    if !table.enumerations.is_empty() {
        x.open("TypeDefinitions", &[]);
        for e in &table.enumerations {
            x.open(
                "SimpleType",
                &[a("name", e.name), a("description", e.description)],
            );
            x.open("Enumeration", &[]);
            for (i, (name, desc)) in e.items.iter().enumerate() {
                x.empty(
                    "Item",
                    &[a("name", name), a("value", i + 1), a("description", desc)],
                );
            }
            x.close("Enumeration");
            x.close("SimpleType");
        }
        x.close("TypeDefinitions");
    }

    x.open("LogCategories", &[]);
    for c in Category::ALL {
        x.empty(
            "Category",
            &[a("name", c.name()), a("description", c.description())],
        );
    }
    x.close("LogCategories");

    let de = M::default_experiment();
    let mut exp = vec![
        a("startTime", format_real(de.start_time)),
        a("stopTime", format_real(de.stop_time)),
    ];
    if let Some(tol) = de.tolerance {
        exp.push(a("tolerance", format_real(tol)));
    }
    exp.push(a("stepSize", format_real(de.step_size)));
    x.empty("DefaultExperiment", &exp);

    x.open("ModelVariables", &[]);
    for (i, v) in table.variables.iter().enumerate() {
        x.event(Event::Comment(BytesText::new(&format!(
            " index {} ",
            i + 1
        ))));
        let mut sv = vec![
            a("name", v.name),
            a("valueReference", v.vr),
            a("description", v.description),
        ];
        sv.push(a("causality", v.causality.as_str()));
        sv.push(a("variability", v.variability.as_str()));
        if let Some(init) = v.initial {
            sv.push(a("initial", init.as_str()));
        }
        x.open("ScalarVariable", &sv);
        let (tag, mut attrs) = match v.ty {
            VarType::Real => ("Real", vec![]),
            VarType::Integer => ("Integer", vec![]),
            VarType::Boolean => ("Boolean", vec![]),
            VarType::String => ("String", vec![]),
            VarType::Enumeration => (
                "Enumeration",
                vec![a(
                    "declaredType",
                    v.declared_type.as_ref().expect("validated").name,
                )],
            ),
        };
        if let Some(u) = v.unit {
            attrs.push(a("unit", u));
        }
        if let Some(d) = v.display_unit {
            attrs.push(a("displayUnit", d));
        }
        if let Some(m) = v.min {
            attrs.push(a("min", limit(v, m)));
        }
        if let Some(m) = v.max {
            attrs.push(a("max", limit(v, m)));
        }
        if let Some(s) = &v.start {
            attrs.push(a("start", s.to_xml()));
        }
        x.empty(tag, &attrs);
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");

    x.open("ModelStructure", &[]);
    let outputs: Vec<_> = table
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        x.open("Outputs", &[]);
        for v in &outputs {
            let deps = v
                .feedthrough
                .as_deref()
                .expect("validated: outputs declare feedthrough");
            x.empty(
                "Unknown",
                &[
                    a("index", table.index_of(v.vr).expect("in table")),
                    a("dependencies", indices(table, deps)),
                ],
            );
        }
        x.close("Outputs");
    }
    let initial: Vec<_> = table
        .variables
        .iter()
        .filter(|v| v.is_initial_unknown())
        .collect();
    if !initial.is_empty() {
        x.open("InitialUnknowns", &[]);
        for v in &initial {
            let mut attrs = vec![a("index", table.index_of(v.vr).expect("in table"))];
            if let Some(deps) = &v.initial_dependencies {
                attrs.push(a("dependencies", indices(table, deps)));
            }
            x.empty("Unknown", &attrs);
        }
        x.close("InitialUnknowns");
    }
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    let mut s = String::from_utf8(x.0.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

/// Escapes text for HTML.
fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: the model's own description (`M::DOCUMENTATION`) and a table of
/// every variable with causality, unit, start and limits.
pub fn documentation_html<M: FmuModel>() -> String {
    let table = M::variables();
    let de = M::default_experiment();
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    s.push_str(&format!(
        "<title>{} ({})</title>\n",
        html(M::MODEL_NAME),
        html(M::MODEL_IDENTIFIER)
    ));
    s.push_str("<style>body{font-family:sans-serif;max-width:70em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}</style>\n");
    s.push_str("</head>\n<body>\n");
    s.push_str(&format!(
        "<h1>{}</h1>\n<p>{}</p>\n",
        html(M::MODEL_NAME),
        html(M::DESCRIPTION)
    ));
    s.push_str(M::DOCUMENTATION);
    s.push_str(&format!(
        "\n<h2>Interface</h2>\n<p>FMI 2.0 co-simulation, model identifier <code>{}</code>, GUID <code>{}</code>. \
         Default experiment: {} s to {} s, communication step {} s.</p>\n",
        html(M::MODEL_IDENTIFIER),
        guid::<M>(),
        de.start_time,
        de.stop_time,
        de.step_size
    ));
    for (title, pick) in [
        (
            "Inputs",
            &(|v: &Variable| v.causality == Causality::Input) as &dyn Fn(&Variable) -> bool,
        ),
        ("Outputs", &|v: &Variable| v.causality == Causality::Output),
        ("Parameters", &|v: &Variable| {
            !matches!(v.causality, Causality::Input | Causality::Output)
        }),
    ] {
        s.push_str(&format!(
            "<h3>{title}</h3>\n<table>\n<tr><th>name</th><th>type</th><th>causality / variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n"
        ));
        for v in table.variables.iter().filter(|v| pick(v)) {
            let ty = match &v.declared_type {
                Some(e) => {
                    let t = e.name;
                    let items = e
                        .items
                        .iter()
                        .enumerate()
                        .map(|(i, (n, _))| format!("{}={n}", i + 1))
                        .collect::<Vec<_>>()
                        .join(", ");
                    format!("{t} ({items})")
                }
                None => format!("{:?}", v.ty),
            };
            let unit = match (v.unit, v.display_unit) {
                (Some(u), Some(d)) => format!("{u} (shown in {d})"),
                (Some(u), None) => u.to_string(),
                _ => String::new(),
            };
            let opt = |x: Option<f64>| x.map_or(String::new(), |x| limit(v, x));
            s.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{}</td><td>{} / {}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                html(v.name),
                html(&ty),
                v.causality.as_str(),
                v.variability.as_str(),
                html(&unit),
                v.start.as_ref().map_or(String::new(), |x| html(&x.to_xml())),
                opt(v.min),
                opt(v.max),
                html(v.description)
            ));
        }
        s.push_str("</table>\n");
    }
    s.push_str("</body>\n</html>\n");
    s
}
