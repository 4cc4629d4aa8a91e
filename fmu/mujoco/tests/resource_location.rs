//! The MuJoCo FMU loads its model from the folder `fmuResourceLocation` names; the glue decodes that
//! `file:` URI (FMI 2.0 §2.1.5: a URI per RFC 3986, percent-escaped). The forms hosts send, and the ones
//! refused with the URI named; the MuJoCo FMU refuses to instantiate from a location it cannot read.

mod common;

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
        let err = resource_folder(uri).unwrap_err().to_string();
        assert!(err.contains(uri) && err.contains(why), "{uri}: {err}");
    }
}

/// The MuJoCo FMU loads its model from its resources: `fmi2Instantiate` with a location that is no local
/// `file:` URI (another scheme, empty, garbage) returns NULL and logs the location and why (raw C calls:
/// the `fmi` crate always passes the folder it unpacked to).
#[test]
fn the_mujoco_fmu_refuses_a_location_it_cannot_read_naming_it() {
    use std::ffi::CString;

    use fmi::fmi2::binding;
    use fmi::fmi2::CallbackFunctions;
    use fmi::traits::FmiImport;

    let import = common::mujoco_import();
    common::install_log_capture();
    let lib = unsafe {
        binding::Fmi2Binding::new(import.archive_path().join("binaries/linux64/fosmc_mujoco.so")).expect("dlopen")
    };
    let callbacks = Box::<CallbackFunctions>::default();
    let cbp = &*callbacks as *const CallbackFunctions as *const binding::fmi2CallbackFunctions;
    let guid = CString::new(import.model_description().guid.clone()).unwrap();
    for (k, (location, why)) in [
        ("http://example.org/fmus/mujoco/resources", "is not a file: URI"),
        ("", "is not a file: URI"),
        ("not a URI at all \u{7f}", "is not a file: URI"),
    ]
    .into_iter()
    .enumerate()
    {
        let name = format!("raw-mujoco-location-{k}");
        let (cname, clocation) = (CString::new(name.as_str()).unwrap(), CString::new(location).unwrap());
        let c = unsafe { lib.fmi2Instantiate(cname.as_ptr(), 1, guid.as_ptr(), clocation.as_ptr(), cbp, 0, 0) };
        assert!(c.is_null(), "{location:?}: instantiated");
        let message = common::last_error(&name).unwrap_or_else(|| panic!("{location:?}: no error logged"));
        assert!(message.contains(&format!("fmuResourceLocation `{location}` {why}")), "{location:?}: {message}");
    }
    // The right location instantiates (the same call, the folder the import unpacked).
    let folder = CString::new(format!("file://{}", import.archive_path().join("resources").display())).unwrap();
    let name = CString::new("raw-mujoco-location-good").unwrap();
    let c = unsafe { lib.fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), folder.as_ptr(), cbp, 0, 0) };
    assert!(!c.is_null(), "{:?}", common::last_error("raw-mujoco-location-good"));
    unsafe { lib.fmi2FreeInstance(c) };
}
