//! `cargo run --release -p fmu-build [-- OPTIONS]`: builds the two FMUs of this workspace.
//!
//! 1. builds each FMU crate's shared library in release for the host or `--target` (`$CARGO rustc
//!    --release --target TRIPLE -p <crate> --lib --crate-type cdylib --features export`), with the
//!    build's folders remapped so that the binaries are the same in every clone (see
//!    `cargo_build_release`);
//! 2. generates each `modelDescription.xml` from the model's variable table
//!    (`animalopter_fmi::model_description_xml`) and writes the committed copy at the root of its
//!    FMU crate (`fmus/animalopter/modelDescription.xml`, which the top-level `modelDescription.xml`
//!    links to, and `fmus/nid-controller/modelDescription.xml`), or with `--check` only compares;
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

use animalopter_fmi::{documentation_html, model_description_xml, FmuModel, Resource};
use animalopter_fmu::Plant;
use archive::Entry;
use atmosphere_fmu::Atmosphere;
use nid_controller_fmu::Controller;

/// One FMU of the workspace: its crate, and what the model declares.
struct FmuSpec {
    /// The FMU's crate; its `export` feature defines the FMI functions for the model.
    package: &'static str,
    /// Its folder, relative to the workspace root: the committed `modelDescription.xml` is there.
    folder: &'static str,
    /// `CoSimulation@modelIdentifier`, which names the shared library inside the FMU.
    model_identifier: &'static str,
    /// The files of `resources/`.
    resources: &'static [Resource],
    model_description: fn() -> String,
    documentation: fn() -> String,
}

impl FmuSpec {
    const fn of<M: FmuModel>(package: &'static str, folder: &'static str) -> Self {
        FmuSpec {
            package,
            folder,
            model_identifier: M::MODEL_IDENTIFIER,
            resources: M::RESOURCES,
            model_description: model_description_xml::<M>,
            documentation: documentation_html::<M>,
        }
    }
}

const FMUS: [FmuSpec; 3] = [
    FmuSpec::of::<Plant>("animalopter-fmu", "fmus/animalopter"),
    FmuSpec::of::<Controller>("nid-controller-fmu", "fmus/nid-controller"),
    FmuSpec::of::<Atmosphere>("atmosphere-fmu", "fmus/atmosphere"),
];

const USAGE: &str = "\
usage: cargo run --release -p fmu-build -- [--out DIR] [--check] [--target TRIPLE] [--skip-cargo]
  --out DIR        write the .fmu files and their staged trees to DIR (default: <target>/fmu)
  --check          do not rewrite the committed modelDescription.xml files; fail if they are stale
  --target TRIPLE  build the binaries for this Rust target (default: the host, e.g.
                   x86_64-unknown-linux-gnu -> binaries/linux64); the target's standard library
                   (`rustup target add TRIPLE`) and a linker for it must be installed
  --workspace DIR  build and package the workspace in DIR (default: the one fmu-build was
                   built from; the reproducibility test builds a copy in another folder)
  --skip-cargo     package the cdylibs already in <target>/<TRIPLE>/release instead of building
                   them (for the archive reproducibility test)";

struct Options {
    out: Option<PathBuf>,
    check: bool,
    target: Option<String>,
    workspace: Option<PathBuf>,
    skip_cargo: bool,
}

fn parse_args() -> Result<Options, String> {
    let mut options = Options {
        out: None,
        check: false,
        target: None,
        workspace: None,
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
            "--workspace" => {
                let dir = args.next().ok_or("--workspace needs a directory")?;
                options.workspace = Some(PathBuf::from(dir));
            }
            "--target" => options.target = Some(args.next().ok_or("--target needs a triple")?),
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
    let root = match &options.workspace {
        Some(dir) => std::env::current_dir()
            .map_err(|e| e.to_string())?
            .join(dir),
        None => workspace_root(),
    };
    let target = target_dir(&root);
    let out = match &options.out {
        Some(dir) => std::env::current_dir()
            .map_err(|e| e.to_string())?
            .join(dir),
        None => target.join("fmu"),
    };
    let platform = match &options.target {
        Some(triple) => Platform::of(triple)?,
        None => Platform::host()?,
    };
    if !options.skip_cargo {
        cargo_build_release(&root, &target, &platform)?;
    }
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    let mut up_to_date = true;
    for spec in &FMUS {
        let xml = (spec.model_description)();
        let id = spec.model_identifier;
        let committed = root.join(spec.folder).join("modelDescription.xml");
        up_to_date &= sync_committed(&committed, &xml, options.check)?;

        let library = (platform.library)(&spec.package.replace('-', "_"));
        let library_path = target.join(&platform.triple).join("release").join(&library);
        let binary =
            fs::read(&library_path).map_err(|e| format!("{}: {e}", library_path.display()))?;

        let mut entries = vec![
            Entry {
                path: "modelDescription.xml".into(),
                data: xml.into_bytes(),
                executable: false,
            },
            Entry {
                path: format!("binaries/{}/{id}.{}", platform.fmi_dir, platform.extension),
                data: binary,
                executable: true,
            },
            Entry {
                path: "documentation/index.html".into(),
                data: (spec.documentation)().into_bytes(),
                executable: false,
            },
        ];
        entries.extend(spec.resources.iter().map(|r| Entry {
            path: format!("resources/{}", r.path),
            data: r.bytes.to_vec(),
            executable: false,
        }));

        stage(&out.join(id), &entries)?;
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

/// The platform the FMUs are built for: a Rust target triple and where FMI 2.0 (§2.3) puts its
/// binaries inside the archive.
struct Platform {
    triple: String,
    /// `binaries/<fmi_dir>/`: `linux64`, `win64`, `darwin64`, ...
    fmi_dir: &'static str,
    /// The cdylib's file name for a package name with `-` → `_`: `lib{}.so`, `{}.dll`, `lib{}.dylib`.
    library: fn(&str) -> String,
    /// The file name FMI 2.0 gives the library: `<modelIdentifier>` plus this extension.
    extension: &'static str,
}

impl Platform {
    /// The platform of a target triple, if FMI 2.0 names one for it.
    fn of(triple: &str) -> Result<Self, String> {
        let arch64 = triple.starts_with("x86_64-") || triple.starts_with("aarch64-");
        let arch32 = triple.starts_with("i686-") || triple.starts_with("i586-");
        let (fmi_dir, library, extension): (_, fn(&str) -> String, _) = match (
            triple.contains("-linux-"),
            triple.contains("-windows-"),
            triple.contains("-apple-darwin"),
        ) {
            (true, _, _) if triple.starts_with("x86_64-") => {
                ("linux64", |p| format!("lib{p}.so"), "so")
            }
            (true, _, _) if arch32 => ("linux32", |p| format!("lib{p}.so"), "so"),
            (_, true, _) if triple.starts_with("x86_64-") => {
                ("win64", |p| format!("{p}.dll"), "dll")
            }
            (_, true, _) if arch32 => ("win32", |p| format!("{p}.dll"), "dll"),
            (_, _, true) if arch64 => ("darwin64", |p| format!("lib{p}.dylib"), "dylib"),
            _ => {
                return Err(format!(
                    "FMI 2.0 names no platform for target {triple} (it has win32, win64, linux32, \
                         linux64, darwin32, darwin64)"
                ))
            }
        };
        Ok(Self {
            triple: triple.to_owned(),
            fmi_dir,
            library,
            extension,
        })
    }

    /// The platform of the Rust compiler's host (`rustc -vV`).
    fn host() -> Result<Self, String> {
        let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
        let output = Command::new(rustc)
            .arg("-vV")
            .output()
            .map_err(|e| format!("cannot run rustc -vV: {e}"))?;
        let text = String::from_utf8_lossy(&output.stdout);
        let triple = text
            .lines()
            .find_map(|l| l.strip_prefix("host: "))
            .ok_or("rustc -vV names no host")?;
        Self::of(triple.trim())
    }
}

/// Runs cargo (the one that runs us, from `$CARGO`) to build both cdylibs in release with fat
/// LTO for `platform`, into `<target>/<triple>/release/`.
///
/// The build is the same wherever the sources and the target folder are: rustc remaps the
/// workspace root, the target folder and cargo's home (registry sources) to fixed names, so no
/// absolute path of this machine reaches the libraries, and the symbol hashes that depend on the
/// code's text (ThinLTO's `.llvm.<hash>` suffixes) are the same in every clone. The remapping
/// is passed in `CARGO_ENCODED_RUSTFLAGS` after the user's own flags. An explicit `--target`
/// keeps these flags off the host artifacts (build scripts, proc macros, and everything that
/// `cargo build`/`cargo test` build in `<target>/release`), so the two builds do not invalidate
/// each other.
fn cargo_build_release(root: &Path, target: &Path, platform: &Platform) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut flags: Vec<String> = match std::env::var("CARGO_ENCODED_RUSTFLAGS") {
        Ok(encoded) if !encoded.is_empty() => encoded.split('\x1f').map(str::to_owned).collect(),
        _ => std::env::var("RUSTFLAGS")
            .map(|f| f.split_whitespace().map(str::to_owned).collect())
            .unwrap_or_default(),
    };
    // rustc uses the last matching remapping, so the more specific folders come last.
    let mut remaps = Vec::new();
    if let Some(home) = cargo_home() {
        remaps.push((home, "/cargo"));
    }
    remaps.push((root.to_path_buf(), "/animalopter"));
    remaps.push((target.to_path_buf(), "/animalopter/target"));
    for (from, to) in remaps {
        flags.push(format!("--remap-path-prefix={}={to}", from.display()));
    }
    for spec in &FMUS {
        let status = Command::new(&cargo)
            .current_dir(root)
            .args(["rustc", "--release", "--target", &platform.triple])
            .args(["-p", spec.package, "--lib", "--crate-type", "cdylib"])
            .args(["--features", "export"])
            // One shared library from the physics, the FMI layer and the model crates:
            // optimized as one program, so the crate boundaries cost nothing at run time
            // (fat LTO inlines across them; without it the plant FMU steps 5 % slower,
            // `cargo run --release --example bench_closed_loop`).
            .env("CARGO_PROFILE_RELEASE_LTO", "fat")
            .env("CARGO_ENCODED_RUSTFLAGS", flags.join("\x1f"))
            .env_remove("RUSTFLAGS")
            .status()
            .map_err(|e| format!("cannot run cargo: {e}"))?;
        if !status.success() {
            return Err(format!("building {} failed: {status}", spec.package));
        }
    }
    Ok(())
}

/// Cargo's home folder (`$CARGO_HOME`, else `~/.cargo`), where the registry's sources are.
fn cargo_home() -> Option<PathBuf> {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cargo")))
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
