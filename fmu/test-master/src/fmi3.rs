//! An FMI 3.0 Co-Simulation importer of just what the master calls, over the C ABI through `libloading`.
//!
//! The `fmi` crate's FMI 3.0 importer (0.8.0) cannot load these FMUs: its model-description reader is
//! strict about attributes and its `Float64` variable has no `unit`, `quantity`, `displayUnit`,
//! `relativeQuantity`, `unbounded` or `nominal` (the standard's `fmi3Float64` has all of them, from
//! `fmi3RealBaseAttributes` and `fmi3Float64Attributes` in `fmi3AttributeGroups.xsd`), so it refuses every
//! description that gives a `Float64` a unit. Ours pass fmpy's check against the standard's schema
//! (`tests/test_fmi3.py`); the importer is what is wrong. This module unpacks the archive, reads the
//! names, value references, instantiation token and model identifier from `modelDescription.xml` and
//! calls the `fmi3*` functions of the platform's library directly.

use std::collections::HashMap;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};

use crate::{MasterError, Slave};

/// `fmi3Status` (a C enum: an `int`).
type Status = i32;
const FMI3_OK: Status = 0;
const STATUS_NAMES: [&str; 5] = ["fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal"];

type Instance = *mut c_void;
type FmuState = *mut c_void;
type LogMessage = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

type InstantiateCoSimulation = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    Option<LogMessage>,
    *const c_void,
) -> Instance;
type FreeInstance = unsafe extern "C" fn(Instance);
type EnterInitializationMode = unsafe extern "C" fn(Instance, bool, f64, f64, bool, f64) -> Status;
type InstanceOnly = unsafe extern "C" fn(Instance) -> Status;
type SetFloat64 = unsafe extern "C" fn(Instance, *const u32, usize, *const f64, usize) -> Status;
type GetFloat64 = unsafe extern "C" fn(Instance, *const u32, usize, *mut f64, usize) -> Status;
type SetInt32 = unsafe extern "C" fn(Instance, *const u32, usize, *const i32, usize) -> Status;
type GetInt32 = unsafe extern "C" fn(Instance, *const u32, usize, *mut i32, usize) -> Status;
type DoStep = unsafe extern "C" fn(Instance, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
type GetFmuState = unsafe extern "C" fn(Instance, *mut FmuState) -> Status;
type SetFmuState = unsafe extern "C" fn(Instance, FmuState) -> Status;
type SerializedFmuStateSize = unsafe extern "C" fn(Instance, FmuState, *mut usize) -> Status;
type SerializeFmuState = unsafe extern "C" fn(Instance, FmuState, *mut u8, usize) -> Status;
type DeserializeFmuState = unsafe extern "C" fn(Instance, *const u8, usize, *mut FmuState) -> Status;

/// The functions the master calls, resolved once from the model library.
struct Functions {
    instantiate: InstantiateCoSimulation,
    free_instance: FreeInstance,
    enter_initialization_mode: EnterInitializationMode,
    exit_initialization_mode: InstanceOnly,
    terminate: InstanceOnly,
    set_float64: SetFloat64,
    get_float64: GetFloat64,
    set_int32: SetInt32,
    get_int32: GetInt32,
    do_step: DoStep,
    get_fmu_state: GetFmuState,
    set_fmu_state: SetFmuState,
    free_fmu_state: GetFmuState,
    serialized_fmu_state_size: SerializedFmuStateSize,
    serialize_fmu_state: SerializeFmuState,
    deserialize_fmu_state: DeserializeFmuState,
}

/// An unpacked FMI 3.0 FMU with its model library loaded.
pub struct Fmi3Import {
    model_name: String,
    token: CString,
    resource_path: CString,
    variables: Vec<(String, u32)>,
    by_name: HashMap<String, u32>,
    functions: Functions,
    // Declared after `functions`, whose pointers point into it, and before the folder it was loaded from.
    _library: libloading::Library,
    _unpacked: TempDir,
}

/// The folder an archive is unpacked into, removed with the import.
struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        // Best effort: a folder left in the system's temporary directory harms nothing.
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The platform folder of FMI 3.0's `binaries/` this build loads from.
const PLATFORM: &str = if cfg!(windows) { "x86_64-windows" } else { "x86_64-linux" };
const LIBRARY_SUFFIX: &str = if cfg!(windows) { "dll" } else { "so" };

fn import_error(path: &Path, reason: impl Into<String>) -> MasterError {
    MasterError::Import { path: path.to_path_buf(), reason: reason.into() }
}

/// The archive `path` unpacked into a fresh folder of the system's temporary directory.
fn unpack(path: &Path) -> Result<TempDir, MasterError> {
    let file = std::fs::File::open(path).map_err(|e| import_error(path, e.to_string()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| import_error(path, format!("not a zip archive: {e}")))?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
    let dir = std::env::temp_dir().join(format!("fmu-test-master-{}-{stem}-{}", std::process::id(), unique()));
    let unpacked = TempDir(dir);
    archive.extract(&unpacked.0).map_err(|e| import_error(path, format!("cannot unpack: {e}")))?;
    Ok(unpacked)
}

/// A number no other import of this process has (the folders of one process's imports differ).
fn unique() -> usize {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// What the master reads of `modelDescription.xml`: model name, instantiation token, the Co-Simulation
/// model identifier and every variable's name and value reference, in the description's order.
struct Description {
    model_name: String,
    token: String,
    model_identifier: String,
    variables: Vec<(String, u32)>,
}

fn read_description(path: &Path, xml: &str) -> Result<Description, MasterError> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| import_error(path, format!("modelDescription.xml: {e}")))?;
    let root = doc.root_element();
    let attr = |node: roxmltree::Node, name: &str| {
        node.attribute(name).map(str::to_owned).ok_or_else(|| {
            import_error(path, format!("modelDescription.xml: <{}> has no `{name}`", node.tag_name().name()))
        })
    };
    let version = attr(root, "fmiVersion")?;
    if !version.starts_with("3.") {
        return Err(import_error(path, format!("fmiVersion `{version}`: expected an FMI 3.0 FMU")));
    }
    let co_simulation = root.children().find(|n| n.has_tag_name("CoSimulation")).ok_or_else(|| {
        import_error(path, "modelDescription.xml: no <CoSimulation> (a Co-Simulation FMU is expected)")
    })?;
    let variables = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .ok_or_else(|| import_error(path, "modelDescription.xml: no <ModelVariables>"))?
        .children()
        .filter(roxmltree::Node::is_element)
        .map(|v| {
            let name = attr(v, "name")?;
            let vr = attr(v, "valueReference")?;
            let vr = vr.parse().map_err(|_| {
                import_error(path, format!("variable `{name}`: valueReference `{vr}` is not an unsigned integer"))
            })?;
            Ok((name, vr))
        })
        .collect::<Result<Vec<_>, MasterError>>()?;
    Ok(Description {
        model_name: attr(root, "modelName")?,
        token: attr(root, "instantiationToken")?,
        model_identifier: attr(co_simulation, "modelIdentifier")?,
        variables,
    })
}

/// Load the library at `path`. On Windows the folder of the library is searched for the DLLs it imports
/// (the MuJoCo FMUs' `mujoco.dll` lies beside the model DLL), as an importer loading an FMU should.
fn load_library(path: &Path) -> Result<libloading::Library, libloading::Error> {
    #[cfg(windows)]
    {
        // SAFETY: loading runs the DLL's initialisers; the FMU's model library is what the test loads.
        unsafe {
            libloading::os::windows::Library::load_with_flags(
                path,
                libloading::os::windows::LOAD_WITH_ALTERED_SEARCH_PATH,
            )
            .map(Into::into)
        }
    }
    #[cfg(not(windows))]
    {
        // SAFETY: loading runs the library's initialisers; the FMU's model library is what the test loads.
        unsafe { libloading::Library::new(path) }
    }
}

fn c_string(path: &Path, what: &str, s: &str) -> Result<CString, MasterError> {
    CString::new(s).map_err(|_| import_error(path, format!("{what} `{s}` holds a NUL byte")))
}

impl Fmi3Import {
    /// Unpack `path`, read its description and load this platform's model library.
    pub fn from_path(path: &Path) -> Result<Self, MasterError> {
        let unpacked = unpack(path)?;
        let xml_path = unpacked.0.join("modelDescription.xml");
        let xml =
            std::fs::read_to_string(&xml_path).map_err(|e| import_error(path, format!("modelDescription.xml: {e}")))?;
        let description = read_description(path, &xml)?;
        let library_path = unpacked
            .0
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{}.{LIBRARY_SUFFIX}", description.model_identifier));
        let library =
            load_library(&library_path).map_err(|e| import_error(path, format!("{}: {e}", library_path.display())))?;
        let functions =
            resolve(&library).map_err(|e| import_error(path, format!("{}: {e}", library_path.display())))?;
        // FMI 3.0's resourcePath: the native path of `resources/`, ending in the separator.
        let mut resources = unpacked.0.join("resources").into_os_string();
        resources.push(std::path::MAIN_SEPARATOR_STR);
        let resources = resources.into_string().map_err(|_| import_error(path, "the unpacked folder is not UTF-8"))?;
        Ok(Self {
            model_name: description.model_name,
            token: c_string(path, "instantiationToken", &description.token)?,
            resource_path: c_string(path, "the resource path", &resources)?,
            by_name: description.variables.iter().cloned().collect(),
            variables: description.variables,
            functions,
            _library: library,
            _unpacked: unpacked,
        })
    }

    pub fn model_name(&self) -> &str {
        &self.model_name
    }

    /// Every variable's name, in the description's order.
    pub fn variable_names(&self) -> impl Iterator<Item = &str> {
        self.variables.iter().map(|(name, _)| name.as_str())
    }

    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.by_name.get(name).copied()
    }

    /// `fmi3InstantiateCoSimulation` (no event mode, no early return, the FMU's messages on stderr).
    pub fn instantiate(&self, name: &str) -> Result<Fmi3Instance<'_>, MasterError> {
        let instance_name = CString::new(name).map_err(|_| MasterError::Call {
            what: format!("fmi3InstantiateCoSimulation {name:?}"),
            status: "the name holds a NUL byte".into(),
        })?;
        // SAFETY: the strings are NUL-terminated and outlive the call (the FMU copies what it keeps); no
        // required intermediate variables; the callback matches fmi3LogMessageCallback; no
        // intermediateUpdate (early return is off).
        let instance = unsafe {
            (self.functions.instantiate)(
                instance_name.as_ptr(),
                self.token.as_ptr(),
                self.resource_path.as_ptr(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(log_message),
                std::ptr::null(),
            )
        };
        if instance.is_null() {
            return Err(MasterError::Call {
                what: format!("fmi3InstantiateCoSimulation {}", self.model_name),
                status: "NULL".into(),
            });
        }
        Ok(Fmi3Instance { import: self, instance, states: Vec::new() })
    }
}

/// The FMU's messages: warnings and errors on stderr, as the FMI 2.0 side prints them.
unsafe extern "C" fn log_message(_env: *mut c_void, status: Status, category: *const c_char, message: *const c_char) {
    if status == FMI3_OK {
        return;
    }
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings that live for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    eprintln!("{} [{}]: {}", status_name(status), text(category), text(message));
}

fn status_name(status: Status) -> String {
    usize::try_from(status)
        .ok()
        .and_then(|i| STATUS_NAMES.get(i))
        .map_or_else(|| format!("fmi3Status {status}"), |s| (*s).to_owned())
}

fn resolve(library: &libloading::Library) -> Result<Functions, libloading::Error> {
    /// One symbol of `library` as the function pointer type of the variable it initialises.
    macro_rules! symbol {
        ($name:literal) => {
            // SAFETY: the symbol is the FMI 3.0 function of that name, whose C signature the target
            // type spells (fmi3FunctionTypes.h); the pointer is used only while the library is loaded
            // (`Fmi3Import` drops the pointers before the library).
            unsafe { *library.get(concat!($name, "\0").as_bytes())? }
        };
    }
    Ok(Functions {
        instantiate: symbol!("fmi3InstantiateCoSimulation"),
        free_instance: symbol!("fmi3FreeInstance"),
        enter_initialization_mode: symbol!("fmi3EnterInitializationMode"),
        exit_initialization_mode: symbol!("fmi3ExitInitializationMode"),
        terminate: symbol!("fmi3Terminate"),
        set_float64: symbol!("fmi3SetFloat64"),
        get_float64: symbol!("fmi3GetFloat64"),
        set_int32: symbol!("fmi3SetInt32"),
        get_int32: symbol!("fmi3GetInt32"),
        do_step: symbol!("fmi3DoStep"),
        get_fmu_state: symbol!("fmi3GetFMUState"),
        set_fmu_state: symbol!("fmi3SetFMUState"),
        free_fmu_state: symbol!("fmi3FreeFMUState"),
        serialized_fmu_state_size: symbol!("fmi3SerializedFMUStateSize"),
        serialize_fmu_state: symbol!("fmi3SerializeFMUState"),
        deserialize_fmu_state: symbol!("fmi3DeserializeFMUState"),
    })
}

/// One instance; its FMU states freed (`fmi3FreeFMUState`) and itself (`fmi3FreeInstance`) when dropped.
pub struct Fmi3Instance<'a> {
    import: &'a Fmi3Import,
    instance: Instance,
    states: Vec<FmuState>,
}

/// An FMU state of one instance (the instance frees it, with its other states, when it is freed).
pub struct Fmi3State {
    owner: Instance,
    state: FmuState,
}

impl Drop for Fmi3Instance<'_> {
    fn drop(&mut self) {
        for mut state in self.states.drain(..) {
            // SAFETY: each state was made by this instance, which is still live, and is freed once.
            let status = unsafe { (self.import.functions.free_fmu_state)(self.instance, &mut state) };
            if status != FMI3_OK {
                eprintln!("fmi3FreeFMUState {}: {}", self.import.model_name, status_name(status));
            }
        }
        // SAFETY: the instance came from this library's fmi3InstantiateCoSimulation and is freed once.
        unsafe { (self.import.functions.free_instance)(self.instance) }
    }
}

impl Fmi3Instance<'_> {
    /// A state is only ever given back to the instance that made it (whose drop frees it).
    fn own(&self, state: &Fmi3State, what: &str) -> Result<(), MasterError> {
        if state.owner == self.instance {
            Ok(())
        } else {
            Err(MasterError::Call {
                what: format!("{what} {}", self.import.model_name),
                status: "an FMU state of another instance (expected one this instance made)".into(),
            })
        }
    }

    fn check(&self, what: &str, status: Status) -> Result<(), MasterError> {
        if status == FMI3_OK {
            Ok(())
        } else {
            Err(MasterError::Call { what: format!("{what} {}", self.import.model_name), status: status_name(status) })
        }
    }
}

impl Slave for Fmi3Instance<'_> {
    type State = Fmi3State;

    fn enter_and_exit_initialization(&mut self) -> Result<(), MasterError> {
        // SAFETY: a live instance; no tolerance, start time 0, no stop time.
        let status =
            unsafe { (self.import.functions.enter_initialization_mode)(self.instance, false, 0.0, 0.0, false, 0.0) };
        self.check("fmi3EnterInitializationMode", status)?;
        // SAFETY: as above.
        let status = unsafe { (self.import.functions.exit_initialization_mode)(self.instance) };
        self.check("fmi3ExitInitializationMode", status)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: both arrays hold `len` elements (scalar variables: nValues = nvr).
        let status = unsafe {
            (self.import.functions.set_float64)(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
        };
        self.check("fmi3SetFloat64", status)
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: as in set_real; the FMU writes `len` values.
        let status = unsafe {
            (self.import.functions.get_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetFloat64", status)
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), MasterError> {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: as in set_real.
        let status = unsafe {
            (self.import.functions.set_int32)(self.instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
        };
        self.check("fmi3SetInt32", status)
    }

    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), MasterError> {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        // SAFETY: as in get_real.
        let status = unsafe {
            (self.import.functions.get_int32)(self.instance, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len())
        };
        self.check("fmi3GetInt32", status)
    }

    fn do_step(&mut self, t: f64, dt: f64) -> Result<(), MasterError> {
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last = 0.0;
        // SAFETY: a live instance; the four out-pointers point at locals.
        let status = unsafe {
            (self.import.functions.do_step)(
                self.instance,
                t,
                dt,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        self.check("fmi3DoStep", status)?;
        if terminate || early {
            return Err(MasterError::Call {
                what: format!("fmi3DoStep {} at t = {t}", self.import.model_name),
                status: format!("terminateSimulation = {terminate}, earlyReturn = {early} (expected both false)"),
            });
        }
        Ok(())
    }

    fn get_state(&mut self) -> Result<Self::State, MasterError> {
        let mut state = std::ptr::null_mut();
        // SAFETY: a live instance; a NULL state asks the FMU for a new one.
        let status = unsafe { (self.import.functions.get_fmu_state)(self.instance, &mut state) };
        self.check("fmi3GetFMUState", status)?;
        self.states.push(state);
        Ok(Fmi3State { owner: self.instance, state })
    }

    fn set_state(&mut self, state: &Self::State) -> Result<(), MasterError> {
        self.own(state, "fmi3SetFMUState")?;
        // SAFETY: a live state of this instance (`own`).
        let status = unsafe { (self.import.functions.set_fmu_state)(self.instance, state.state) };
        self.check("fmi3SetFMUState", status)
    }

    fn serialize_state(&mut self, state: &Self::State) -> Result<Vec<u8>, MasterError> {
        self.own(state, "fmi3SerializedFMUStateSize")?;
        let mut size = 0;
        // SAFETY: a live state of this instance (`own`).
        let status =
            unsafe { (self.import.functions.serialized_fmu_state_size)(self.instance, state.state, &mut size) };
        self.check("fmi3SerializedFMUStateSize", status)?;
        let mut bytes = vec![0; size];
        // SAFETY: `bytes` holds the `size` bytes the FMU asked for.
        let status = unsafe {
            (self.import.functions.serialize_fmu_state)(self.instance, state.state, bytes.as_mut_ptr(), size)
        };
        self.check("fmi3SerializeFMUState", status)?;
        Ok(bytes)
    }

    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<Self::State, MasterError> {
        let mut state = std::ptr::null_mut();
        // SAFETY: `bytes` holds `len` bytes; a NULL state asks the FMU for a new one.
        let status = unsafe {
            (self.import.functions.deserialize_fmu_state)(self.instance, bytes.as_ptr(), bytes.len(), &mut state)
        };
        self.check("fmi3DeserializeFMUState", status)?;
        self.states.push(state);
        Ok(Fmi3State { owner: self.instance, state })
    }

    fn terminate(&mut self) -> Result<(), MasterError> {
        // SAFETY: a live instance.
        let status = unsafe { (self.import.functions.terminate)(self.instance) };
        self.check("fmi3Terminate", status)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A description as the glue writes one (cut down): a `Float64` with a `unit`, which the standard's
    /// `fmi3Float64` allows (`fmi3RealBaseAttributes`).
    const DESCRIPTION: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{t}">
  <CoSimulation modelIdentifier="m_id"/>
  <UnitDefinitions><Unit name="s"><BaseUnit s="1"/></Unit></UnitDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Int32 name="method" valueReference="1" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="tau1" valueReference="200" causality="output" nominal="10"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="200"/></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn the_description_gives_names_value_references_token_and_identifier() {
        let d = read_description(Path::new("m.fmu"), DESCRIPTION).unwrap();
        assert_eq!((d.model_name.as_str(), d.token.as_str(), d.model_identifier.as_str()), ("m", "{t}", "m_id"));
        let expected = [("time", 0), ("method", 1), ("tau1", 200)].map(|(n, vr)| (n.to_owned(), vr));
        assert_eq!(d.variables, expected);
    }

    #[test]
    fn the_fmi_crates_fmi3_reader_refuses_a_float64_with_a_unit() {
        // Why this module exists; if a later fmi-schema reads it, the `fmi` crate's FMI 3.0 importer may
        // replace it.
        use fmi_schema::traits::FmiModelDescription;
        let read = |xml: &str| fmi_schema::fmi3::Fmi3ModelDescription::deserialize(xml).is_ok();
        assert!(!read(DESCRIPTION));
        // Each of the two attributes alone is refused.
        assert!(!read(&DESCRIPTION.replace(r#" nominal="10""#, "")));
        assert!(!read(&DESCRIPTION.replace(r#" unit="s""#, "")));
        let without_units = DESCRIPTION.replace(r#" unit="s""#, "").replace(r#" nominal="10""#, "");
        fmi_schema::fmi3::Fmi3ModelDescription::deserialize(&without_units).unwrap();
    }

    #[test]
    fn an_fmi2_or_broken_description_is_refused_naming_what_is_wrong() {
        let fmi2 = DESCRIPTION.replace(r#"fmiVersion="3.0""#, r#"fmiVersion="2.0""#);
        let e = read_description(Path::new("m.fmu"), &fmi2).err().unwrap().to_string();
        assert!(e.contains("fmiVersion `2.0`: expected an FMI 3.0 FMU"), "{e}");
        let bad_vr = DESCRIPTION.replace(r#"valueReference="200" causality"#, r#"valueReference="x" causality"#);
        let e = read_description(Path::new("m.fmu"), &bad_vr).err().unwrap().to_string();
        assert!(e.contains("variable `tau1`: valueReference `x` is not an unsigned integer"), "{e}");
        let no_cs = DESCRIPTION.replace(r#"<CoSimulation modelIdentifier="m_id"/>"#, "");
        let e = read_description(Path::new("m.fmu"), &no_cs).err().unwrap().to_string();
        assert!(e.contains("no <CoSimulation>"), "{e}");
    }
}
