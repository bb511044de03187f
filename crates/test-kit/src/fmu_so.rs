//! Finding the built FMUs and reading the few facts the C-level tests need from their
//! modelDescription.xml. Shared by `fmi_misuse.rs` and `nm_exports.rs`; it knows nothing of the
//! crate's Rust types on purpose: these tests see the FMUs only as a master does.

use std::path::PathBuf;

/// The two FMUs the workspace ships, by modelIdentifier.
pub const MODEL_IDENTIFIERS: [&str; 3] = [
    <animalopter_fmu::Plant as animalopter_fmi::FmuModel>::MODEL_IDENTIFIER,
    <nid_controller_fmu::Controller as animalopter_fmi::FmuModel>::MODEL_IDENTIFIER,
    <atmosphere_fmu::Atmosphere as animalopter_fmi::FmuModel>::MODEL_IDENTIFIER,
];

/// Where `fmu-build` put the FMUs: `$ANIMALOPTER_FMU_DIR`, else `<workspace>/target/fmu`.
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("ANIMALOPTER_FMU_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => crate::target_dir().join("fmu"),
    }
}

/// The unpacked tree `fmu-build` staged for `id` (exactly the archive's contents).
pub fn staged(id: &str) -> PathBuf {
    let dir = fmu_dir().join(id);
    assert!(
        dir.join("modelDescription.xml").is_file(),
        "{} not found: build the FMUs first with `cargo run --release -p fmu-build` \
         (or set ANIMALOPTER_FMU_DIR)",
        dir.display()
    );
    dir
}

pub fn shared_library(id: &str) -> PathBuf {
    staged(id).join(format!("binaries/linux64/{id}.so"))
}

/// One `<ScalarVariable>` as far as these tests care.
#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    /// Real, Integer, Boolean, String or Enumeration.
    pub kind: String,
    pub causality: String,
    pub variability: String,
    pub start: Option<String>,
}

/// The parts of a modelDescription.xml the C-level tests use.
#[derive(Debug)]
pub struct Description {
    pub guid: String,
    pub vars: Vec<Var>,
    pub log_categories: Vec<String>,
    pub start_time: f64,
    pub step_size: Option<f64>,
    /// Raw `<CoSimulation .../>` start tag, for capability flags.
    pub co_simulation: String,
}

impl Description {
    pub fn read(id: &str) -> Description {
        let path = staged(id).join("modelDescription.xml");
        let xml = std::fs::read_to_string(&path).unwrap();
        let root_tag = start_tag(&xml, "fmiModelDescription").expect("root element");
        let guid = attr(root_tag, "guid").expect("guid attribute");
        let mut vars = Vec::new();
        for chunk in xml.split("<ScalarVariable").skip(1) {
            let end = chunk.find("</ScalarVariable>").unwrap_or(chunk.len());
            let body = &chunk[..end];
            let head = &body[..body.find('>').unwrap()];
            let kind = ["Real", "Integer", "Boolean", "String", "Enumeration"]
                .into_iter()
                .find(|k| start_tag(body, k).is_some())
                .unwrap_or_else(|| panic!("no type element in {body}"))
                .to_owned();
            let type_tag = start_tag(body, &kind).unwrap();
            vars.push(Var {
                name: attr(head, "name").unwrap(),
                vr: attr(head, "valueReference").unwrap().parse().unwrap(),
                kind,
                causality: attr(head, "causality").unwrap_or_else(|| "local".into()),
                variability: attr(head, "variability").unwrap_or_else(|| "continuous".into()),
                start: attr(type_tag, "start"),
            });
        }
        let log_categories = xml
            .split("<Category")
            .skip(1)
            .filter_map(|c| attr(&c[..c.find('>').unwrap_or(c.len())], "name"))
            .collect();
        let experiment = start_tag(&xml, "DefaultExperiment").unwrap_or("");
        Description {
            guid,
            vars,
            log_categories,
            start_time: attr(experiment, "startTime").map_or(0.0, |s| s.parse().unwrap()),
            step_size: attr(experiment, "stepSize").map(|s| s.parse().unwrap()),
            co_simulation: start_tag(&xml, "CoSimulation")
                .expect("a CoSimulation element")
                .to_owned(),
        }
    }

    /// A CoSimulation capability flag (absent = false, the schema default).
    pub fn capability(&self, flag: &str) -> bool {
        attr(&self.co_simulation, flag).as_deref() == Some("true")
    }

    pub fn max_output_derivative_order(&self) -> u32 {
        attr(&self.co_simulation, "maxOutputDerivativeOrder").map_or(0, |s| s.parse().unwrap())
    }
}

/// The text of the first start tag `<name ...>` (without `<name` and `>`), if any.
fn start_tag<'a>(xml: &'a str, name: &str) -> Option<&'a str> {
    let open = format!("<{name}");
    let mut from = 0;
    while let Some(i) = xml[from..].find(&open) {
        let rest = &xml[from + i + open.len()..];
        // `<Real` must not match `<RealVariable`: the name ends at whitespace, `/` or `>`.
        if rest.starts_with(|c: char| c.is_whitespace() || c == '/' || c == '>') {
            return Some(&rest[..rest.find('>').unwrap_or(rest.len())]);
        }
        from += i + open.len();
    }
    None
}

/// The value of attribute `name` inside a start tag, with the five XML entities decoded.
fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!("{name}=\"");
    let mut from = 0;
    while let Some(i) = tag[from..].find(&key) {
        let at = from + i;
        let preceded_by_space = at == 0 || tag.as_bytes()[at - 1].is_ascii_whitespace();
        let start = at + key.len();
        if preceded_by_space {
            let len = tag[start..].find('"')?;
            let raw = &tag[start..start + len];
            return Some(
                raw.replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&quot;", "\"")
                    .replace("&apos;", "'")
                    .replace("&amp;", "&"),
            );
        }
        from = start;
    }
    None
}
