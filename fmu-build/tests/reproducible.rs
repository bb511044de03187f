//! Packaging twice gives byte-identical .fmu files, and each archive holds exactly the staged tree
//! the other tests load, with the layout FMI 2.0 prescribes.
//!
//! Runs the `fmu-build` binary with `--skip-cargo`: it packages the release cdylibs already built in
//! `<target>/release` (by `cargo run --release -p fmu-build`, which `./run-tests` runs first), so the
//! test checks the archive's determinism without paying for two release builds. Whether the `.so`
//! itself is reproducible across rebuilds was checked by hand (see the fmu-pack report).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::{DateTime, ZipArchive};

const IDS: [&str; 2] = ["Animalopter", "NidController"];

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
