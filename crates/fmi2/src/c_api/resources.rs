//! fmuResourceLocation (FMI 2.0, 2.1.5): "an URI according to the IETF RFC3986 syntax to
//! indicate the location to the resources directory of the unzipped FMU". A model that ships
//! its definition in resources/ reads it from the local directory this turns the URI into.
//!
//! Masters write it in several forms: fmpy passes `pathlib.Path(dir, "resources").as_uri()`
//! (`file:///tmp/x/resources`, no trailing slash, spaces and non-ASCII bytes percent-encoded),
//! the Reference FMUs' importer `file:///.../resources/`, others `file:/...` (RFC 8089's short
//! form) or `file://localhost/...`. All of these name a local absolute directory. Anything
//! else (another scheme, another host, a relative path, a query or fragment, a malformed or
//! NUL escape, no location at all) is `None`: the model decides whether it needs one.

use std::path::PathBuf;

/// The local directory that the `file:` URI `uri` names, or `None` if it names none.
pub fn resource_directory(uri: &str) -> Option<PathBuf> {
    // The scheme is case-insensitive (RFC 3986, 3.1).
    let rest = uri
        .get(..5)
        .filter(|s| s.eq_ignore_ascii_case("file:"))
        .map(|_| &uri[5..])?;
    // file://host/path with an empty host or localhost (RFC 8089, 2), or file:/path.
    let path = match rest.strip_prefix("//") {
        Some(authority_and_path) => {
            let slash = authority_and_path.find('/')?;
            let host = &authority_and_path[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return None;
            }
            &authority_and_path[slash..]
        }
        None => rest,
    };
    if !path.starts_with('/') || path.contains(['?', '#']) {
        return None;
    }
    let bytes = percent_decode(path)?;
    if bytes.contains(&0) {
        return None;
    }
    path_of(bytes)
}

/// `text` with every `%XX` replaced by its byte; `None` for a `%` without two hex digits.
fn percent_decode(text: &str) -> Option<Vec<u8>> {
    let raw = text.as_bytes();
    let mut out = Vec::with_capacity(raw.len());
    let mut i = 0;
    while i < raw.len() {
        if raw[i] == b'%' {
            let hex = raw.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            // from_str_radix accepts a sign; an escape is two hex digits only.
            if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
                return None;
            }
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(raw[i]);
            i += 1;
        }
    }
    Some(out)
}

/// The path of the decoded bytes: any bytes on Unix (paths are bytes there), UTF-8 elsewhere.
fn path_of(bytes: Vec<u8>) -> Option<PathBuf> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
    }
    #[cfg(not(unix))]
    {
        String::from_utf8(bytes).ok().map(PathBuf::from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn dir(uri: &str) -> Option<PathBuf> {
        resource_directory(uri)
    }

    #[test]
    fn the_file_uri_forms_of_masters_name_the_directory() {
        let expected = Some(PathBuf::from("/tmp/fmu/resources"));
        // fmpy: pathlib.Path(...).as_uri(), no trailing slash.
        assert_eq!(dir("file:///tmp/fmu/resources"), expected);
        assert_eq!(dir("file:///tmp/fmu/resources/"), expected);
        assert_eq!(dir("file://localhost/tmp/fmu/resources"), expected);
        assert_eq!(dir("file://LocalHost/tmp/fmu/resources/"), expected);
        assert_eq!(dir("file:/tmp/fmu/resources"), expected);
        assert_eq!(dir("FILE:///tmp/fmu/resources"), expected);
        // A trailing slash does not change the directory.
        assert_eq!(
            dir("file:///tmp/fmu/resources/")
                .unwrap()
                .join("wagon.json"),
            Path::new("/tmp/fmu/resources/wagon.json")
        );
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(
            dir("file:///tmp/my%20fmu/resources"),
            Some(PathBuf::from("/tmp/my fmu/resources"))
        );
        // pathlib's as_uri of "/tmp/Zürich #1": UTF-8 bytes and '#' escaped.
        assert_eq!(
            dir("file:///tmp/Z%C3%BCrich%20%231"),
            Some(PathBuf::from("/tmp/Zürich #1"))
        );
        assert_eq!(dir("file:///a%2fb"), Some(PathBuf::from("/a/b")));
    }

    #[test]
    fn anything_but_a_local_absolute_file_uri_is_none() {
        for uri in [
            "",
            "/tmp/fmu/resources",
            "file:",
            "file://",
            "file://host/tmp/fmu",
            "file:relative/path",
            "file://localhost",
            "http://example.com/resources/",
            "https:///tmp/fmu",
            "fil:///tmp",
            "file:///tmp/fmu?x=1",
            "file:///tmp/fmu#top",
            "file:///tmp/%",
            "file:///tmp/%2",
            "file:///tmp/%zz",
            "file:///tmp/%+f",
            "file:///tmp/%00x",
        ] {
            assert_eq!(dir(uri), None, "{uri:?}");
        }
    }
}
