//! The committed model descriptions are what the code generates: each FMU crate's
//! `modelDescription.xml` (`fmus/animalopter/`, `fmus/nid-controller/`, `fmus/atmosphere/`), and
//! the plant's again
//! at the repository root, a link to its crate's.
//! After an intended interface change, regenerate them with
//! `ANIMALOPTER_BLESS=1 cargo test --test model_description` and commit the result.

use animalopter::fmi::{guid, model_description_xml};
use animalopter::models::{Atmosphere, Controller, Plant};
use std::path::Path;

fn compare(relative: &str, generated: String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    if std::env::var_os("ANIMALOPTER_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &generated)
            .unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (generate it with ANIMALOPTER_BLESS=1)",
            path.display()
        )
    });
    assert!(
        committed == generated,
        "{} differs from the generated description; if the interface change is intended, run \
         ANIMALOPTER_BLESS=1 cargo test --test model_description",
        path.display()
    );
}

#[test]
fn plant_description_is_committed() {
    compare(
        "fmus/animalopter/modelDescription.xml",
        model_description_xml::<Plant>(),
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    let link = std::fs::read_link(&root).expect("the top-level modelDescription.xml is a link");
    assert_eq!(link, Path::new("fmus/animalopter/modelDescription.xml"));
}

#[test]
fn controller_description_is_committed() {
    compare(
        "fmus/nid-controller/modelDescription.xml",
        model_description_xml::<Controller>(),
    );
}

#[test]
fn atmosphere_description_is_committed() {
    compare(
        "fmus/atmosphere/modelDescription.xml",
        model_description_xml::<Atmosphere>(),
    );
}

#[test]
fn the_fmus_have_different_guids() {
    let guids = [guid::<Plant>(), guid::<Controller>(), guid::<Atmosphere>()];
    assert!(guids[0] != guids[1] && guids[1] != guids[2] && guids[0] != guids[2]);
}

/// The generated descriptions follow the FMI 2.0 rules (read back from the XML text).
mod rules {
    use animalopter::fmi::*;
    use animalopter::models::{Atmosphere, Controller, Plant};
    use quick_xml::events::attributes::Attributes;
    use quick_xml::events::Event;
    use quick_xml::Reader;
    use std::collections::{BTreeMap, BTreeSet, HashMap};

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

    #[test]
    fn atmosphere_description_follows_the_rules() {
        check::<Atmosphere>();
    }

    /// Honest dependencies: the plant's attitude, rates and position have none, the air data
    /// depend on the wind only, the feathering angle on the feathering amplitude and
    /// differential only, the loads on the four controls and the wind (`tests/fmi_initialization.rs` checks every one
    /// against the models).
    #[test]
    fn plant_dependencies_are_honest() {
        let p = parse(&model_description_xml::<Plant>());
        let index_of = |n: &str| p.vars.iter().position(|v| v.0["name"] == n).unwrap() + 1;
        let deps_of = |n: &str| {
            let i = index_of(n).to_string();
            index_list(&p.outputs.iter().find(|u| u["index"] == i).unwrap()["dependencies"])
        };
        let wind = ["wind.north", "wind.east", "wind.down"].map(index_of);
        for state in ["theta", "q", "altitude", "x", "psi"] {
            assert!(deps_of(state).is_empty(), "{state}");
        }
        for air in ["V", "alpha", "beta"] {
            assert_eq!(deps_of(air), wind, "{air}");
        }
        assert_eq!(
            deps_of("featherAngle"),
            [
                index_of("featherAmplitude"),
                index_of("featherDifferential")
            ]
        );
        let controls = [
            "featherAmplitude",
            "tailDeflection",
            "rudderDeflection",
            "featherDifferential",
        ]
        .map(index_of);
        for load in ["My", "Fy", "accel.z"] {
            assert_eq!(deps_of(load), [&controls[..], &wind[..]].concat(), "{load}");
        }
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
