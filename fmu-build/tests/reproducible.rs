//! The same sources give byte-identical `.fmu` files:
//! - packaging twice (`fmu-build --skip-cargo`, on the cdylibs that `cargo run --release -p
//!   fmu-build`, run first by `./run-tests`, built) gives the same archives, each holding exactly
//!   the staged tree the other tests load, in the layout FMI 2.0 prescribes;
//! - a copy of the sources in another folder, with a target folder of its own, built from cold,
//!   gives the same archives as this checkout's build: no path of the folder the sources are in
//!   reaches the binaries.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::{DateTime, ZipArchive};

const IDS: [&str; 3] = ["Animalopter", "NidController", "Atmosphere"];

fn package_into(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
    let status = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .args(["--skip-cargo", "--check", "--out"])
        .arg(dir)
        .status()
        .expect("running fmu-build");
    assert!(
        status.success(),
        "fmu-build --skip-cargo failed (are the release cdylibs built? run `cargo run --release -p fmu-build`)"
    );
}

/// Every file below `dir`, as (relative `/` path, bytes), sorted.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        for item in std::fs::read_dir(dir).unwrap() {
            let path = item.unwrap().path();
            if path.is_dir() {
                walk(base, &path, out);
            } else {
                let rel = path
                    .strip_prefix(base)
                    .unwrap()
                    .to_str()
                    .unwrap()
                    .to_owned();
                out.push((rel, std::fs::read(&path).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

#[test]
fn two_packagings_are_byte_identical_and_match_the_staged_tree() {
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu-reproducible");
    let (a, b) = (base.join("a"), base.join("b"));
    package_into(&a);
    package_into(&b);
    for id in IDS {
        let fmu_a = std::fs::read(a.join(format!("{id}.fmu"))).unwrap();
        let fmu_b = std::fs::read(b.join(format!("{id}.fmu"))).unwrap();
        assert!(fmu_a == fmu_b, "{id}.fmu differs between two packagings");

        let mut archive = ZipArchive::new(std::io::Cursor::new(fmu_a)).unwrap();
        let mut entries = Vec::new();
        for i in 0..archive.len() {
            let mut file = archive.by_index(i).unwrap();
            let name = file.name().unwrap().into_owned();
            assert_eq!(
                file.last_modified(),
                Some(DateTime::default()),
                "{id}: {name}"
            );
            let mode = file.unix_mode().unwrap() & 0o777;
            let executable = name.ends_with(".so");
            assert_eq!(mode, if executable { 0o755 } else { 0o644 }, "{id}: {name}");
            let mut data = Vec::new();
            file.read_to_end(&mut data).unwrap();
            entries.push((name, data));
        }
        let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        assert_eq!(names, sorted, "{id}: entries not in sorted order");
        for required in [
            "modelDescription.xml".to_owned(),
            format!("binaries/linux64/{id}.so"),
            "documentation/index.html".to_owned(),
        ] {
            assert!(names.contains(&required.as_str()), "{id}: no {required}");
        }
        assert!(
            names.iter().all(|n| !n.contains('\\')),
            "{id}: backslash in {names:?}"
        );
        assert_eq!(
            entries,
            tree(&a.join(id)),
            "{id}: archive and staged tree differ"
        );
        println!(
            "{id}.fmu: {} entries, identical twice: {names:?}",
            entries.len()
        );
    }
}

/// The files of this checkout that git knows (tracked, and untracked ones it does not ignore),
/// relative to the workspace root, as they are in the working tree.
fn source_files(root: &Path) -> Vec<PathBuf> {
    let out = Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(root)
        .output()
        .expect("running git ls-files");
    assert!(out.status.success(), "git ls-files failed");
    out.stdout
        .split(|b| *b == 0)
        .filter(|p| !p.is_empty())
        .map(|p| PathBuf::from(String::from_utf8(p.to_vec()).unwrap()))
        .filter(|p| root.join(p).is_file()) // deleted in the working tree
        .collect()
}

#[test]
fn a_build_in_another_folder_gives_the_same_fmus() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let here = root.join("target/fmu");
    // A folder whose path differs from this checkout's in name and length.
    let copy = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("another-folder/animalopter-copy");
    let _ = std::fs::remove_dir_all(&copy);
    for file in source_files(root) {
        let to = copy.join(&file);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(root.join(&file), &to).unwrap();
    }
    let out = copy.join("out-fmu");
    let status = Command::new(env!("CARGO"))
        .args([
            "run",
            "--offline",
            "--release",
            "-p",
            "fmu-build",
            "--",
            "--check",
            "--out",
        ])
        .arg(&out)
        .current_dir(&copy)
        .env("CARGO_TARGET_DIR", copy.join("target"))
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTFLAGS")
        .status()
        .expect("running cargo in the copy");
    assert!(
        status.success(),
        "building the FMUs in {} failed",
        copy.display()
    );
    for id in IDS {
        let name = format!("{id}.fmu");
        let a = std::fs::read(here.join(&name)).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run `cargo run --release -p fmu-build` first)",
                here.display()
            )
        });
        let b = std::fs::read(out.join(&name)).unwrap();
        if a != b {
            let differing: Vec<String> = tree(&here.join(id))
                .into_iter()
                .zip(tree(&out.join(id)))
                .filter(|(x, y)| x != y)
                .map(|(x, _)| x.0)
                .collect();
            panic!(
                "{name} differs between {} and {}: {differing:?}",
                here.display(),
                out.display()
            );
        }
        println!(
            "{name}: {} bytes, identical when built in {}",
            a.len(),
            copy.display()
        );
    }
    std::fs::remove_dir_all(&copy).unwrap();
}
