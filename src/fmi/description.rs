//! `modelDescription.xml`, `documentation/index.html` and the GUID, generated from a model's
//! variable table (FMI 2.0 §2.2 and §4.3). The output is deterministic: no clock, no map ordering.

use super::hash::guid_of;
use super::logger::Category;
use super::units;
use super::variables::{format_real, Causality, VarType, Variable, VariableTable};
use super::FmuModel;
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
                vec![a("declaredType", v.declared_type.expect("validated"))],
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
            let ty = match v.declared_type {
                Some(t) => {
                    let items = table.enumeration(t).map_or(String::new(), |e| {
                        e.items
                            .iter()
                            .enumerate()
                            .map(|(i, (n, _))| format!("{}={n}", i + 1))
                            .collect::<Vec<_>>()
                            .join(", ")
                    });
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::{Controller, Plant};
    use quick_xml::events::attributes::Attributes;
    use quick_xml::Reader;
    use std::collections::{BTreeMap, HashMap};

    type Attrs = HashMap<String, String>;

    /// What the checks need from a model description, read back from the XML text.
    #[derive(Default, Debug)]
    struct Parsed {
        root: HashMap<String, String>,
        cosim: HashMap<String, String>,
        /// (ScalarVariable attributes, type element name, type element attributes)
        vars: Vec<(Attrs, String, Attrs)>,
        /// unit name -> display unit names
        units: BTreeMap<String, Vec<String>>,
        types: Vec<String>,
        categories: Vec<String>,
        experiment: HashMap<String, String>,
        outputs: Vec<HashMap<String, String>>,
        initial_unknowns: Vec<HashMap<String, String>>,
        section_order: Vec<String>,
    }

    fn attrs(a: Attributes) -> HashMap<String, String> {
        a.map(|a| {
            let a = a.expect("well-formed attribute");
            (
                a.key.as_ref().to_string(),
                a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                    .expect("well-formed value")
                    .into_owned(),
            )
        })
        .collect()
    }

    /// Parses with quick-xml's reader; any malformation (unbalanced tags, bad escapes) panics.
    fn parse(xml: &str) -> Parsed {
        let mut reader = Reader::from_str(xml);
        reader.config_mut().check_end_names = true;
        let mut p = Parsed::default();
        let mut stack: Vec<String> = Vec::new();
        let mut unit = String::new();
        loop {
            let ev = reader.read_event().expect("well-formed XML");
            let (e, empty) = match &ev {
                Event::Start(e) => (e.clone(), false),
                Event::Empty(e) => (e.clone(), true),
                Event::End(_) => {
                    stack.pop();
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = e.name().as_ref().to_string();
            let at = attrs(e.attributes());
            let parent = stack.last().cloned().unwrap_or_default();
            match (parent.as_str(), name.as_str()) {
                ("", "fmiModelDescription") => p.root = at,
                ("fmiModelDescription", sec) => {
                    p.section_order.push(sec.to_string());
                    match sec {
                        "CoSimulation" => p.cosim = at,
                        "DefaultExperiment" => p.experiment = at,
                        _ => {}
                    }
                }
                ("UnitDefinitions", "Unit") => {
                    unit = at["name"].clone();
                    p.units.insert(unit.clone(), vec![]);
                }
                ("Unit", "DisplayUnit") => p.units.get_mut(&unit).unwrap().push(at["name"].clone()),
                ("TypeDefinitions", "SimpleType") => p.types.push(at["name"].clone()),
                ("LogCategories", "Category") => p.categories.push(at["name"].clone()),
                ("ModelVariables", "ScalarVariable") => {
                    p.vars.push((at, String::new(), HashMap::new()))
                }
                ("ScalarVariable", ty) => {
                    let last = p.vars.last_mut().unwrap();
                    (last.1, last.2) = (ty.to_string(), at);
                }
                ("Outputs", "Unknown") => p.outputs.push(at),
                ("InitialUnknowns", "Unknown") => p.initial_unknowns.push(at),
                _ => {}
            }
            if !empty {
                stack.push(name);
            }
        }
        assert!(stack.is_empty(), "unclosed {stack:?}");
        p
    }

    fn index_list(s: &str) -> Vec<usize> {
        s.split_whitespace().map(|i| i.parse().unwrap()).collect()
    }

    /// The standard's rules for the variables, ModelStructure and the CoSimulation element,
    /// checked on the XML text.
    fn check<M: FmuModel>() {
        let xml = model_description_xml::<M>();
        assert_eq!(xml, model_description_xml::<M>(), "deterministic");
        let p = parse(&xml);
        assert_eq!(p.root["fmiVersion"], "2.0");
        assert_eq!(p.root["guid"], guid::<M>());
        // The cached GUID fmi2Instantiate checks is the description's, also on a second call.
        assert_eq!(M::guid(), guid::<M>());
        assert_eq!(M::guid(), guid::<M>());
        assert_eq!(p.root["variableNamingConvention"], "structured");
        assert_eq!(p.root["numberOfEventIndicators"], "0");
        assert!(!p.root.contains_key("generationDateAndTime"));
        assert_eq!(p.cosim["modelIdentifier"], M::MODEL_IDENTIFIER);
        for (k, v) in [
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("providesDirectionalDerivative", "false"),
        ] {
            assert_eq!(p.cosim[k], v, "{k}");
        }
        // Element order of the XSD.
        let order = [
            "CoSimulation",
            "UnitDefinitions",
            "TypeDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure",
        ];
        let pos: Vec<usize> = p
            .section_order
            .iter()
            .map(|s| order.iter().position(|o| o == s).unwrap())
            .collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]), "{:?}", p.section_order);
        for k in ["startTime", "stopTime", "stepSize"] {
            assert!(p.experiment[k].parse::<f64>().is_ok(), "{k}");
        }
        assert!(p.categories.contains(&"logStatusError".to_string()));

        let mut outputs = vec![];
        let mut initial = vec![];
        for (i, (sv, ty, te)) in p.vars.iter().enumerate() {
            let name = &sv["name"];
            let index = i + 1;
            assert!(!sv["description"].is_empty(), "{name}: description");
            let causality = sv.get("causality").map_or("local", String::as_str);
            let init = sv.get("initial").map(String::as_str);
            assert!(
                sv.contains_key("variability"),
                "{name}: explicit variability"
            );
            if causality == "input" {
                assert!(init.is_none(), "{name}: no initial on inputs");
                assert!(te.contains_key("start"), "{name}: inputs need a start");
            }
            if init == Some("calculated") || (init.is_none() && causality == "output") {
                assert!(!te.contains_key("start"), "{name}: no start on calculated");
            }
            if causality == "parameter" {
                assert!(te.contains_key("start"), "{name}: parameters need a start");
                assert!(
                    matches!(sv["variability"].as_str(), "fixed" | "tunable"),
                    "{name}"
                );
            }
            if ty != "Real" {
                assert_ne!(sv["variability"], "continuous", "{name}");
            }
            if let Some(u) = te.get("unit") {
                let displays = p
                    .units
                    .get(u)
                    .unwrap_or_else(|| panic!("{name}: unit {u} not declared"));
                if let Some(d) = te.get("displayUnit") {
                    assert!(
                        displays.contains(d),
                        "{name}: display unit {d} not declared under {u}"
                    );
                }
            } else {
                assert_ne!(ty, "Real", "{name}: Reals carry units");
            }
            if ty == "Enumeration" {
                assert!(p.types.contains(&te["declaredType"]), "{name}");
            }
            if let (Some(lo), Some(hi)) = (te.get("min"), te.get("max")) {
                assert!(
                    lo.parse::<f64>().unwrap() <= hi.parse::<f64>().unwrap(),
                    "{name}"
                );
            }
            if causality == "output" {
                outputs.push(index);
            }
            if (causality == "output" && init != Some("exact"))
                || causality == "calculatedParameter"
            {
                initial.push(index);
            }
            assert_eq!(
                sv["valueReference"].parse::<usize>().unwrap(),
                i,
                "value references are dense"
            );
        }
        let names: BTreeSet<_> = p.vars.iter().map(|v| &v.0["name"]).collect();
        assert_eq!(names.len(), p.vars.len(), "unique names");

        // ModelStructure: Outputs are exactly the outputs, in order, each with dependencies
        // on inputs only.
        let listed: Vec<usize> = p
            .outputs
            .iter()
            .map(|u| u["index"].parse().unwrap())
            .collect();
        assert_eq!(listed, outputs);
        for u in &p.outputs {
            let deps = u.get("dependencies").expect("outputs declare dependencies");
            for d in index_list(deps) {
                assert_eq!(
                    p.vars[d - 1].0["causality"],
                    "input",
                    "output {} depends on a non-input",
                    u["index"]
                );
            }
        }
        // InitialUnknowns: exactly outputs with initial approx/calculated and calculated
        // parameters, ascending, no duplicates; dependencies on inputs or exact variables.
        let listed: Vec<usize> = p
            .initial_unknowns
            .iter()
            .map(|u| u["index"].parse().unwrap())
            .collect();
        assert_eq!(listed, initial);
        assert!(listed.windows(2).all(|w| w[0] < w[1]));
        for u in &p.initial_unknowns {
            if let Some(deps) = u.get("dependencies") {
                for d in index_list(deps) {
                    let sv = &p.vars[d - 1].0;
                    let ok = sv["causality"] == "input"
                        || sv.get("initial").map(String::as_str) == Some("exact");
                    assert!(
                        ok,
                        "initial unknown {} depends on {}",
                        u["index"], sv["name"]
                    );
                }
            }
        }
    }

    #[test]
    fn plant_description_follows_the_rules() {
        check::<Plant>();
        // The display unit deg is declared with factor 180/π.
        let xml = model_description_xml::<Plant>();
        let deg = format!(
            "<DisplayUnit name=\"deg\" factor=\"{}\"/>",
            180.0 / std::f64::consts::PI
        );
        assert!(xml.contains(&deg), "{deg}");
    }

    #[test]
    fn controller_description_follows_the_rules() {
        check::<Controller>();
    }

    /// Honest dependencies: the plant's state outputs and lateral loads have none, the
    /// feathering angle depends on the feathering amplitude only, the longitudinal loads on
    /// both controls (`tests/fmi_initialization.rs` checks every one against the models).
    #[test]
    fn plant_dependencies_are_honest() {
        let p = parse(&model_description_xml::<Plant>());
        let index_of = |n: &str| p.vars.iter().position(|v| v.0["name"] == n).unwrap() + 1;
        let deps_of = |n: &str| {
            let i = index_of(n).to_string();
            index_list(&p.outputs.iter().find(|u| u["index"] == i).unwrap()["dependencies"])
        };
        for state in ["V", "alpha", "theta", "q", "altitude", "Fy"] {
            assert!(deps_of(state).is_empty(), "{state}");
        }
        assert_eq!(deps_of("featherAngle"), [index_of("featherAmplitude")]);
        assert_eq!(
            deps_of("My"),
            [index_of("featherAmplitude"), index_of("tailDeflection")]
        );
    }

    #[test]
    fn documentation_lists_every_variable() {
        let html_text = documentation_html::<Plant>();
        for v in &Plant::variables().variables {
            assert!(
                html_text.contains(&format!("<code>{}</code>", v.name)),
                "{}",
                v.name
            );
        }
        assert!(html_text.contains("Lasek"));
        assert!(html_text.contains(&guid::<Plant>()));
    }
}
