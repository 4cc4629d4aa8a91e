//! The MuJoCo FMU loads its model from the folder `fmuResourceLocation` names; the glue decodes that
//! `file:` URI (FMI 2.0 §2.1.5: a URI per RFC 3986, percent-escaped). The forms hosts send, and the ones
//! refused with the URI named.

use std::path::PathBuf;

use fmu_glue::ffi::exports::resource_folder;

#[test]
fn file_uris_in_every_form_hosts_send() {
    let expect = PathBuf::from("/tmp/a folder/100% grün/resources");
    for uri in [
        "file:///tmp/a%20folder/100%25%20gr%C3%BCn/resources",
        "file:/tmp/a%20folder/100%25%20gr%C3%BCn/resources",
        "file://localhost/tmp/a%20folder/100%25%20gr%C3%BCn/resources",
        "file://LOCALHOST/tmp/a folder/100%25 grün/resources",
    ] {
        assert_eq!(resource_folder(uri).unwrap(), expect, "{uri}");
    }
}

#[test]
fn other_uris_are_refused_by_name() {
    for (uri, why) in [
        ("http://example.org/resources", "is not a file: URI"),
        ("file://server/share/resources", "names the host `server`"),
        ("file:relative/resources", "is not an absolute path"),
        ("file:///tmp/bad%zzescape", "bad percent-escape"),
        ("file:///tmp/truncated%2", "bad percent-escape"),
    ] {
        let err = resource_folder(uri).unwrap_err();
        assert!(err.contains(uri) && err.contains(why), "{uri}: {err}");
    }
}
