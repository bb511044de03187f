//! `cargo run --release -p fmu-build [-- OPTIONS]`: builds the two FMUs of this workspace.
//!
//! 1. builds both cdylib crates in release (`$CARGO build --release -p animalopter-fmu -p nid-controller-fmu`);
//! 2. generates each `modelDescription.xml` from the model tables (`animalopter::fmi::model_description_xml`)
//!    and writes the committed copies (top-level `modelDescription.xml` = Animalopter,
//!    `fmus/nid-controller/modelDescription.xml` = NidController), or with `--check` only compares them;
//! 3. stages each FMU's tree in `OUT/<modelIdentifier>/` (tests dlopen the `.so` from there) and zips it
//!    reproducibly into `OUT/<modelIdentifier>.fmu` (see `archive`);
//! 4. prints every file it wrote with its size and SHA-256.
//!
//! OUT defaults to `<target dir>/fmu`.

mod archive;
mod sha256;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use animalopter::fmi::{documentation_html, model_description_xml};
use animalopter::models::{Controller, Plant};
use archive::Entry;

/// One FMU of the workspace: where its parts come from.
struct FmuSpec {
    /// The cdylib package that exports the FMI functions for this model.
    package: &'static str,
    /// The committed copy of the generated modelDescription.xml, relative to the workspace root.
    committed_xml: &'static str,
    /// Files shipped under `resources/`, relative to the workspace root (may not exist).
    resources: &'static str,
    model_description: fn() -> String,
    documentation: fn() -> String,
}

const FMUS: [FmuSpec; 2] = [
    FmuSpec {
        package: "animalopter-fmu",
        committed_xml: "modelDescription.xml",
        resources: "fmus/animalopter/resources",
        model_description: model_description_xml::<Plant>,
        documentation: documentation_html::<Plant>,
    },
    FmuSpec {
        package: "nid-controller-fmu",
        committed_xml: "fmus/nid-controller/modelDescription.xml",
        resources: "fmus/nid-controller/resources",
        model_description: model_description_xml::<Controller>,
        documentation: documentation_html::<Controller>,
    },
];

const USAGE: &str = "\
usage: cargo run --release -p fmu-build -- [--out DIR] [--check] [--skip-cargo]
  --out DIR     write the .fmu files and their staged trees to DIR (default: <target>/fmu)
  --check       do not rewrite the committed modelDescription.xml copies; fail if they are stale
  --skip-cargo  package the cdylibs already in <target>/release instead of building them
                (for the archive reproducibility test)";

struct Options {
    out: Option<PathBuf>,
    check: bool,
    skip_cargo: bool,
}

fn parse_args() -> Result<Options, String> {
    let mut options = Options {
        out: None,
        check: false,
        skip_cargo: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => {
                let dir = args.next().ok_or("--out needs a directory")?;
                options.out = Some(PathBuf::from(dir));
            }
            "--check" => options.check = true,
            "--skip-cargo" => options.skip_cargo = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    Ok(options)
}

fn main() -> ExitCode {
    match parse_args().and_then(|options| run(&options)) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(message) => {
            eprintln!("fmu-build: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root: fmu-build is a member, one level below it.
fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build lives inside the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir),
        None => root.join("target"),
    }
}

/// Builds and packages every FMU. Returns Ok(false) when `--check` found a stale committed file.
fn run(options: &Options) -> Result<bool, String> {
    let root = workspace_root();
    let target = target_dir(&root);
    let out = match &options.out {
        Some(dir) => std::env::current_dir()
            .map_err(|e| e.to_string())?
            .join(dir),
        None => target.join("fmu"),
    };
    if !options.skip_cargo {
        cargo_build_release(&root)?;
    }
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    let mut up_to_date = true;
    for spec in &FMUS {
        let xml = (spec.model_description)();
        let id = model_identifier(&xml)?;
        up_to_date &= sync_committed(&root.join(spec.committed_xml), &xml, options.check)?;

        let so_name = format!("lib{}.so", spec.package.replace('-', "_"));
        let so_path = target.join("release").join(&so_name);
        let so = fs::read(&so_path).map_err(|e| format!("{}: {e}", so_path.display()))?;

        let mut entries = vec![
            Entry {
                path: "modelDescription.xml".into(),
                data: xml.into_bytes(),
                executable: false,
            },
            Entry {
                path: format!("binaries/linux64/{id}.so"),
                data: so,
                executable: true,
            },
            Entry {
                path: "documentation/index.html".into(),
                data: (spec.documentation)().into_bytes(),
                executable: false,
            },
        ];
        entries.extend(resource_entries(&root.join(spec.resources))?);

        stage(&out.join(&id), &entries)?;
        let fmu_path = out.join(format!("{id}.fmu"));
        let bytes = archive::zip_bytes(&entries)?;
        fs::write(&fmu_path, &bytes).map_err(|e| format!("{}: {e}", fmu_path.display()))?;

        println!("{id}:");
        report(&fmu_path, &bytes);
        for entry in &entries {
            report(Path::new(&format!("  {}", entry.path)), &entry.data);
        }
    }
    Ok(up_to_date)
}

/// Runs cargo (the one that runs us, from `$CARGO`) to build both cdylibs in release.
fn cargo_build_release(root: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command.current_dir(root).args(["build", "--release"]);
    for spec in &FMUS {
        command.args(["-p", spec.package]);
    }
    let status = command
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build failed: {status}"))
    }
}

/// `CoSimulation@modelIdentifier`, which names the shared library inside the FMU.
fn model_identifier(xml: &str) -> Result<String, String> {
    let key = "modelIdentifier=\"";
    let start = xml
        .find(key)
        .ok_or("generated modelDescription.xml has no modelIdentifier")?
        + key.len();
    let len = xml[start..]
        .find('"')
        .ok_or("unterminated modelIdentifier")?;
    Ok(xml[start..start + len].to_owned())
}

/// Writes the committed copy of a generated file, or with `check` only reports whether it is current.
fn sync_committed(path: &Path, generated: &str, check: bool) -> Result<bool, String> {
    let current = fs::read_to_string(path).ok();
    if current.as_deref() == Some(generated) {
        return Ok(true);
    }
    if check {
        eprintln!(
            "fmu-build: {} is stale; run `cargo run --release -p fmu-build` and commit it",
            path.display()
        );
        return Ok(false);
    }
    fs::write(path, generated).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("updated {}", path.display());
    Ok(true)
}

/// Every regular file below `dir`, as `resources/<relative path>`. A missing dir means no resources.
fn resource_entries(dir: &Path) -> Result<Vec<Entry>, String> {
    let mut entries = Vec::new();
    if dir.is_dir() {
        collect_files(dir, dir, &mut entries)?;
    }
    Ok(entries)
}

fn collect_files(base: &Path, dir: &Path, entries: &mut Vec<Entry>) -> Result<(), String> {
    let listing = fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for item in listing {
        let path = item.map_err(|e| e.to_string())?.path();
        if path.is_dir() {
            collect_files(base, &path, entries)?;
        } else {
            let relative = path.strip_prefix(base).expect("below base");
            let parts: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            entries.push(Entry {
                path: format!("resources/{}", parts.join("/")),
                data: fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?,
                executable: false,
            });
        }
    }
    Ok(())
}

/// Replaces `dir` with exactly the archive's tree, so what tests load is what the .fmu holds.
fn stage(dir: &Path, entries: &[Entry]) -> Result<(), String> {
    if dir.exists() {
        fs::remove_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    for entry in entries {
        let path = dir.join(&entry.path);
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
        }
        fs::write(&path, &entry.data).map_err(|e| format!("{}: {e}", path.display()))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = if entry.executable { 0o755 } else { 0o644 };
            fs::set_permissions(&path, fs::Permissions::from_mode(mode))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(())
}

fn report(path: &Path, data: &[u8]) {
    println!(
        "  {:>10} B  sha256 {}  {}",
        data.len(),
        sha256::hex_digest(data),
        path.display()
    );
}

#[cfg(test)]
mod tests {
    use super::model_identifier;

    #[test]
    fn reads_model_identifier_attribute() {
        let xml = r#"<fmiModelDescription><CoSimulation modelIdentifier="Animalopter" canHandleVariableCommunicationStepSize="true"/></fmiModelDescription>"#;
        assert_eq!(model_identifier(xml).unwrap(), "Animalopter");
        assert!(model_identifier("<fmiModelDescription/>").is_err());
    }
}
