//! Bad files through the C entry points: a missing or corrupt polar in resources/, a wrong
//! resource URI, a truncated or corrupted serialized FMU state. `fmi2Instantiate` returns NULL
//! or the call returns fmi2Error, and the logged message says what to fix.

use animalopter_test_kit::fmi_calls;

use animalopter::fmi::types::fmi2FMUstate;
use animalopter::fmi::types::fmi2Status::*;
use animalopter::models::{Controller, Plant};
use fmi_calls::{file_uri, Master};
use std::ffi::CString;
use std::path::PathBuf;
use std::ptr::null_mut;

fn resources() -> PathBuf {
    animalopter_test_kit::resources::dir::<Plant>()
}

/// A scratch resources/ directory holding `polar` as clarky_polar.csv (None: no polar).
fn scratch(name: &str, polar: Option<&str>) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("animalopter-bad-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("README.txt"), "scratch\n").unwrap();
    if let Some(text) = polar {
        std::fs::write(dir.join("clarky_polar.csv"), text).unwrap();
    }
    dir
}

/// Instantiation must fail; returns the message, which must contain every one of `says`.
fn refused(uri: &CString, says: &[&str]) -> String {
    let msg = match Master::<Plant>::new(Some(uri)) {
        Ok(_) => panic!("fmi2Instantiate accepted {uri:?}"),
        Err(msg) => msg,
    };
    for s in says {
        assert!(
            msg.contains(s),
            "message for {uri:?} does not say {s:?}: {msg}"
        );
    }
    println!("{uri:?}: {msg}");
    msg
}

#[test]
fn missing_polar_refuses_instantiation_and_names_the_file() {
    let dir = scratch("missing", None);
    refused(
        &file_uri(&dir),
        &["clarky_polar.csv", "cannot read", "ship the polar file"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn corrupt_polars_refuse_instantiation_with_the_line() {
    let good = std::fs::read_to_string(resources().join("clarky_polar.csv")).unwrap();
    let header_line = good.lines().position(|l| l.starts_with("Re,")).unwrap();
    // A number replaced by a word, the header misspelt, the file cut in the middle of a row,
    // an empty file, binary junk.
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let row = header_line + 3;
    lines[row] = lines[row].replacen(',', ",zero,", 1);
    let bad_number = lines.join("\n");
    let bad_header = good.replacen("Re,alpha_deg", "Re,alfa_deg", 1);
    let cut = &good[..good.len() / 2];
    let cut = &cut[..cut.rfind(',').unwrap()];
    for (name, text, says) in [
        (
            "number",
            bad_number.as_str(),
            vec!["clarky_polar.csv", &*format!("line {}", row + 1)],
        ),
        (
            "header",
            bad_header.as_str(),
            vec!["clarky_polar.csv", "header"],
        ),
        ("cut", cut, vec!["clarky_polar.csv", "line"]),
        ("empty", "", vec!["clarky_polar.csv"]),
        (
            "binary",
            "\u{1}\u{2}\u{3}PK\u{3}\u{4}",
            vec!["clarky_polar.csv"],
        ),
    ] {
        let dir = scratch(name, Some(text));
        refused(&file_uri(&dir), &says);
        std::fs::remove_dir_all(&dir).ok();
    }
}

#[test]
fn wrong_resource_uris_refuse_instantiation() {
    let dir = resources();
    let d = dir.display();
    for (uri, says) in [
        (format!("http://example.com{d}"), "not a file: URI"),
        (format!("file://example.com{d}"), "remote host"),
        (
            "file:relative/resources".to_string(),
            "not an absolute path",
        ),
        (format!("file://{d}/no-such-dir"), "cannot read"),
        (format!("file://{d}/clarky_polar.csv"), "cannot read"),
        ("file:///%zz".to_string(), "resource location"),
    ] {
        refused(&CString::new(uri).unwrap(), &[says]);
    }
    // No resource location at all: instantiation works (the flat plate needs no files) but
    // the Clark Y wing cannot initialize, and the error says how to fix it.
    let mut m = Master::<Plant>::new(None).unwrap();
    assert!(m
        .messages(fmi2Warning)
        .iter()
        .any(|w| w.contains("fmuResourceLocation")));
    assert_eq!(m.init(), fmi2Error);
    let e = m.messages(fmi2Error);
    assert!(
        e.iter()
            .any(|e| e.contains("fmuResourceLocation") && e.contains("flatPlate")),
        "{e:?}"
    );
}

#[test]
fn truncated_or_corrupt_serialized_states_are_refused() {
    let mut m = Master::<Plant>::new(Some(&file_uri(&resources()))).unwrap();
    assert_eq!(m.set_integer("strip.count", 2), fmi2OK);
    assert_eq!(m.set_real("integrator.maxStepFraction", 0.05), fmi2OK);
    assert_eq!(m.init(), fmi2OK);
    assert_eq!(m.step(1e-3), fmi2OK);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(m.get_state(&mut s), fmi2OK);
    let bytes = m.serialize(s);
    let mut d: fmi2FMUstate = null_mut();
    // Every truncation (each length from 0 to n-1, in steps that cover the header byte by byte).
    let lengths: Vec<usize> = (0..64)
        .chain((64..bytes.len()).step_by(97))
        .chain([bytes.len() - 1])
        .collect();
    for &n in &lengths {
        assert_eq!(
            m.deserialize(&bytes[..n], &mut d),
            fmi2Error,
            "{n} bytes accepted"
        );
        let e = m.messages(fmi2Error);
        let last = e.last().unwrap();
        assert!(
            last.contains("truncated")
                || last.contains("magic")
                || (n == 0 && last.contains("NULL")),
            "{n} of {} bytes: {last}",
            bytes.len()
        );
        assert!(d.is_null());
        assert_eq!(m.set_state(s), fmi2OK, "recover from the Error state");
    }
    // One flipped bit anywhere past the magic: refused (checksum, version, length or GUID).
    for at in (8..bytes.len()).step_by(13) {
        let mut bad = bytes.clone();
        bad[at] ^= 0x10;
        assert_eq!(
            m.deserialize(&bad, &mut d),
            fmi2Error,
            "flip at {at} accepted"
        );
        assert_eq!(m.set_state(s), fmi2OK);
    }
    // Trailing bytes.
    let mut long = bytes.clone();
    long.push(0);
    assert_eq!(m.deserialize(&long, &mut d), fmi2Error);
    assert!(m
        .messages(fmi2Error)
        .last()
        .unwrap()
        .contains("unexpected bytes"));
    assert_eq!(m.set_state(s), fmi2OK);
    // A controller's state given to the plant names both GUIDs.
    let c = Master::<Controller>::new(None).unwrap();
    let mut cs: fmi2FMUstate = null_mut();
    assert_eq!(c.get_state(&mut cs), fmi2OK);
    let foreign = c.serialize(cs);
    assert_eq!(c.free_state(&mut cs), fmi2OK);
    assert_eq!(m.deserialize(&foreign, &mut d), fmi2Error);
    assert!(m
        .messages(fmi2Error)
        .last()
        .unwrap()
        .contains("belongs to GUID"));
    // The intact bytes still work after all that.
    assert_eq!(m.set_state(s), fmi2OK);
    assert_eq!(m.deserialize(&bytes, &mut d), fmi2OK);
    assert_eq!(m.set_state(d), fmi2OK);
    assert_eq!(m.step(1e-3), fmi2OK);
    println!(
        "{} truncations, {} bit flips of a {}-byte state refused",
        lengths.len(),
        (8..bytes.len()).step_by(13).count(),
        bytes.len()
    );
    assert_eq!(m.free_state(&mut s), fmi2OK);
    assert_eq!(m.free_state(&mut d), fmi2OK);
}
