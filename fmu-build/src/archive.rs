//! Reproducible zip archives: the same entries always give the same bytes.
//!
//! What would otherwise vary between two builds of the same files, and how it is pinned:
//! - entry order: entries are sorted by path (byte order);
//! - timestamps: every entry is dated 1980-01-01 00:00:00, the earliest DOS date (zip's `DateTime::default()`);
//! - permissions and host system: Unix, 0o755 for shared libraries and 0o644 for everything else;
//! - compression: deflate at a fixed level, no extra fields, no archive comment.

use std::io::{Cursor, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, System, ZipWriter};

/// One file inside the archive.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// Path inside the archive, `/`-separated, relative (no leading `/`, no `..`).
    pub path: String,
    pub data: Vec<u8>,
    /// Marks the entry executable (0o755); shared libraries are shipped that way.
    pub executable: bool,
}

/// Deflate level: the deflate backend's default (6), fixed here so an upstream default change
/// cannot silently change the archive.
const DEFLATE_LEVEL: i64 = 6;

/// Writes `entries` (in sorted path order) into a zip archive and returns its bytes.
pub fn zip_bytes(entries: &[Entry]) -> Result<Vec<u8>, String> {
    let mut sorted: Vec<&Entry> = entries.iter().collect();
    sorted.sort_by(|a, b| a.path.as_bytes().cmp(b.path.as_bytes()));
    for pair in sorted.windows(2) {
        if pair[0].path == pair[1].path {
            return Err(format!("duplicate archive entry {}", pair[0].path));
        }
    }
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for entry in sorted {
        check_path(&entry.path)?;
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .compression_level(Some(DEFLATE_LEVEL))
            .last_modified_time(DateTime::default())
            .system(System::Unix)
            .unix_permissions(if entry.executable { 0o755 } else { 0o644 });
        zip.start_file(entry.path.as_str(), options)
            .map_err(|e| format!("{}: {e}", entry.path))?;
        zip.write_all(&entry.data)
            .map_err(|e| format!("{}: {e}", entry.path))?;
    }
    let cursor = zip.finish().map_err(|e| e.to_string())?;
    Ok(cursor.into_inner())
}

/// FMI tools expect portable, relative, forward-slash paths (fmpy's validator flags backslashes).
fn check_path(path: &str) -> Result<(), String> {
    let bad = path.is_empty()
        || path.starts_with('/')
        || path.contains('\\')
        || path
            .split('/')
            .any(|part| part.is_empty() || part == "." || part == "..");
    if bad {
        Err(format!("not a portable archive path: {path:?}"))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;
    use zip::ZipArchive;

    fn entries() -> Vec<Entry> {
        vec![
            Entry {
                path: "modelDescription.xml".into(),
                data: b"<fmiModelDescription/>".repeat(50),
                executable: false,
            },
            Entry {
                path: "binaries/linux64/X.so".into(),
                data: (0..5000u32).map(|i| (i * 7 % 251) as u8).collect(),
                executable: true,
            },
            Entry {
                path: "documentation/index.html".into(),
                data: b"<html></html>".to_vec(),
                executable: false,
            },
        ]
    }

    /// Same entries in a different order give the same bytes; reading the archive back with the zip
    /// reader gives the entries sorted, with the pinned date and modes, and the original contents.
    #[test]
    fn order_independent_and_round_trips() {
        let a = zip_bytes(&entries()).unwrap();
        let mut reversed = entries();
        reversed.reverse();
        assert_eq!(a, zip_bytes(&reversed).unwrap());

        let mut archive = ZipArchive::new(Cursor::new(a)).unwrap();
        let mut expected: Vec<String> = entries().into_iter().map(|e| e.path).collect();
        expected.sort();
        assert_eq!(archive.len(), expected.len());
        for (i, name) in expected.iter().enumerate() {
            let mut file = archive.by_index(i).unwrap();
            assert_eq!(
                file.name().unwrap(),
                name.as_str(),
                "entry {i} out of order"
            );
            assert_eq!(file.compression(), CompressionMethod::Deflated);
            assert_eq!(file.last_modified(), Some(DateTime::default()));
            let original = entries().into_iter().find(|e| &e.path == name).unwrap();
            let mode = file.unix_mode().unwrap() & 0o777;
            assert_eq!(mode, if original.executable { 0o755 } else { 0o644 });
            let mut data = Vec::new();
            file.read_to_end(&mut data).unwrap();
            assert_eq!(data, original.data);
        }
    }

    #[test]
    fn rejects_unportable_paths_and_duplicates() {
        for path in ["", "/abs", "a\\b", "a//b", "../x", "a/./b"] {
            let e = Entry {
                path: path.into(),
                data: vec![],
                executable: false,
            };
            assert!(zip_bytes(&[e]).is_err(), "{path:?} accepted");
        }
        let mut twice = entries();
        twice.push(twice[0].clone());
        assert!(zip_bytes(&twice).is_err());
    }
}
