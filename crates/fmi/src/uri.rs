//! `fmuResourceLocation`: a `file:` URI of the unpacked `resources/` directory.
//!
//! Masters differ: fmpy sends `file:///dir/resources`, fmusim adds a trailing
//! slash, others send `file:/dir/resources` or `file://localhost/dir/...`. All are accepted and
//! percent-decoded.

use std::path::PathBuf;

/// The local path of a `file:` URI. Errors name what is wrong.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = match uri.get(..5) {
        Some(scheme) if scheme.eq_ignore_ascii_case("file:") => &uri[5..],
        _ => return Err(format!("resource location {uri:?} is not a file: URI")),
    };
    let path = if let Some(after) = rest.strip_prefix("//") {
        // file://authority/path: only an empty authority or localhost is local.
        let (authority, path) = after.split_at(after.find('/').unwrap_or(after.len()));
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location {uri:?} names a remote host {authority:?}"
            ));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location {uri:?} is not an absolute path"));
    }
    let mut bytes = percent_decode(path).map_err(|e| format!("resource location {uri:?}: {e}"))?;
    while bytes.len() > 1 && bytes.ends_with(b"/") {
        bytes.pop();
    }
    Ok(bytes_to_path(bytes))
}

fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok());
            let byte = hex
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape at byte {i}"))?;
            if byte == 0 {
                return Err("a percent-encoded NUL".into());
            }
            out.push(byte);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> PathBuf {
    use std::os::unix::ffi::OsStringExt;
    PathBuf::from(std::ffi::OsString::from_vec(bytes))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> PathBuf {
    PathBuf::from(String::from_utf8_lossy(&bytes).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_forms_masters_send() {
        let want = PathBuf::from("/tmp/fmu x/resources");
        for uri in [
            "file:///tmp/fmu%20x/resources",
            "file:///tmp/fmu%20x/resources/",
            "file:/tmp/fmu%20x/resources",
            "file:/tmp/fmu%20x/resources/",
            "file://localhost/tmp/fmu%20x/resources",
            "FILE:///tmp/fmu%20x/resources//",
            "file:///tmp/fmu x/resources",
        ] {
            assert_eq!(
                file_uri_to_path(uri).as_deref(),
                Ok(want.as_path()),
                "{uri}"
            );
        }
        assert_eq!(
            file_uri_to_path("file:///tmp/%C3%A9%25").unwrap(),
            PathBuf::from("/tmp/é%")
        );
        assert_eq!(file_uri_to_path("file:///").unwrap(), PathBuf::from("/"));
    }

    #[test]
    fn what_is_refused() {
        for uri in [
            "http://example.com/r",
            "/tmp/resources",
            "file://server/share/r",
            "file:relative/r",
            "file:///tmp/%zz",
            "file:///tmp/%4",
            "file:///tmp/%00x",
            "",
        ] {
            assert!(file_uri_to_path(uri).is_err(), "{uri}");
        }
    }
}
