//! # fosmc-ssp — the closed loop as one SSP 1.0 archive (`fosmc_loop.ssp`)
//!
//! The controller FMU and a plant FMU (the MuJoCo plant of `models/two_link_arm.xml` by default, or any
//! drop-in with the plant FMU's names) wired into one System Structure and Parameterization (SSP 1.0)
//! package, so that an SSP tool runs the paper's closed loop from one file:
//!
//! | entry | content |
//! |---|---|
//! | `SystemStructure.ssd` | the system `fosmc_loop`: components `controller` and `plant` with their connectors, the six connections (plant `q1, q2, dq1, dq2` → controller, controller `tau1, tau2` → plant), the default experiment (0 to trials × trial_length = 50 s, with the OSP annotation of a fixed-step algorithm at the sample time, 1 ms), and the controller bound to the default method's parameter set |
//! | `<method>.ssd` | the same system with that method's parameter set bound: one variant per method (SSP's variants are further `.ssd` files in the archive's root) |
//! | `resources/<method>.ssv` | the parameter set `<method>`: the controller's `method` Integer, numbered as the controller FMU numbers it |
//! | `resources/fosmc_controller.fmu`, `resources/<plant>.fmu` | the two FMUs, stored as they are |
//!
//! Each SSD binds exactly one parameter set. SSP applies every `ParameterBinding` of a component in order,
//! the later ones taking priority, so six bindings on one component would mean "the last one" to a tool that
//! follows the standard and "the first one" to libcosim (which takes the first binding of each component as
//! its default set): one binding per SSD means the same to every tool. A variant is chosen by its file.
//!
//! The FMUs' `modelDescription.xml` are checked before anything is written: every connector must be a
//! variable of its FMU with the connector's causality and type `Real`, and the controller must have the
//! Integer parameter `method`.

use std::io::{Cursor, Read, Write};
use std::path::{Path, PathBuf};

use fosmc::{ExperimentConfig, Method};
use fosmc_fmu::controller_parameters::enum_value;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

/// The SSP 1.0 namespaces (SSD, common types, parameter values) and the Open Simulation Platform's
/// annotation namespace (libcosim reads its fixed-step algorithm from there).
pub const SSD_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
pub const OSP_NS: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// The system's name and the components' names in it.
pub const SYSTEM: &str = "fosmc_loop";
pub const CONTROLLER: &str = "controller";
pub const PLANT: &str = "plant";

/// What the plant measures and the controller reads (plant outputs → controller inputs).
pub const MEASURED: [&str; 4] = ["q1", "q2", "dq1", "dq2"];
/// What the controller commands and the plant applies (controller outputs → plant inputs).
pub const TORQUE: [&str; 2] = ["tau1", "tau2"];

/// The archive path of method `m`'s parameter set.
pub fn parameter_set_path(m: Method) -> String {
    format!("resources/{}.ssv", m.name())
}

/// The parameter set of method `m` (an `.ssv` file): the controller's `method` with the number the FMU
/// gives that item.
pub fn parameter_set(m: Method) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="{SSV_NS}" version="1.0" name="{name}" description="The controller {paper} (SPEC method {name})">
  <ssv:Parameters>
    <ssv:Parameter name="method">
      <ssv:Integer value="{value}"/>
    </ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#,
        name = m.name(),
        paper = m.paper_name(),
        value = enum_value(&Method::ALL, &m),
    )
}

fn connectors(inputs: &[&str], outputs: &[&str]) -> String {
    let one = |name: &str, kind: &str| {
        format!("          <ssd:Connector name=\"{name}\" kind=\"{kind}\">\n            <ssc:Real/>\n          </ssd:Connector>\n")
    };
    let mut s = String::from("        <ssd:Connectors>\n");
    inputs.iter().for_each(|n| s += &one(n, "input"));
    outputs.iter().for_each(|n| s += &one(n, "output"));
    s + "        </ssd:Connectors>\n"
}

/// The system structure (an `.ssd` file) named `name`: the controller from `resources/<controller_fmu>`
/// bound to method `m`'s parameter set, the plant from `resources/<plant_fmu>`, their connections, and the
/// default experiment of `experiment` (0 to trials × trial length, fixed step = the sample time).
pub fn system_structure(
    name: &str,
    m: Method,
    controller_fmu: &str,
    plant_fmu: &str,
    experiment: &ExperimentConfig,
) -> String {
    let c = &experiment.controller;
    let stop = experiment.trials as f64 * c.trial_length;
    let mut connections = String::new();
    for n in MEASURED {
        connections += &format!(
            "      <ssd:Connection startElement=\"{PLANT}\" startConnector=\"{n}\" endElement=\"{CONTROLLER}\" endConnector=\"{n}\"/>\n"
        );
    }
    for n in TORQUE {
        connections += &format!(
            "      <ssd:Connection startElement=\"{CONTROLLER}\" startConnector=\"{n}\" endElement=\"{PLANT}\" endConnector=\"{n}\"/>\n"
        );
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="{SSD_NS}" xmlns:ssc="{SSC_NS}" xmlns:ssv="{SSV_NS}" xmlns:osp="{OSP_NS}" version="1.0" name="{name}" generationTool="fosmc package-ssp">
  <ssd:System name="{SYSTEM}" description="The paper's closed loop: controller {paper} ({method}) and the arm, {trials} trials of {trial} s">
    <ssd:Elements>
      <ssd:Component name="{CONTROLLER}" type="application/x-fmu-sharedlibrary" source="resources/{controller_fmu}">
{controller_connectors}        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="{binding}"/>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="{PLANT}" type="application/x-fmu-sharedlibrary" source="resources/{plant_fmu}">
{plant_connectors}      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{stop}">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm>
          <osp:FixedStepAlgorithm baseStepSize="{step}"/>
        </osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#,
        paper = m.paper_name(),
        method = m.name(),
        trials = experiment.trials,
        trial = c.trial_length,
        controller_connectors = connectors(&MEASURED, &TORQUE),
        plant_connectors = connectors(&TORQUE, &MEASURED),
        binding = parameter_set_path(m),
        step = c.sample_time,
    )
}

/// Why an FMU cannot go into the SSP: what its archive or `modelDescription.xml` lacks, with what was expected.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum FmuCheckError {
    #[error("not a zip archive: {reason}")]
    NotZip { reason: String },
    #[error("no modelDescription.xml: {reason}")]
    NoModelDescription { reason: String },
    /// modelDescription.xml is unreadable or not XML.
    #[error("modelDescription.xml: {reason}")]
    ModelDescription { reason: String },
    #[error("fmiVersion {found:?}, expected 2.0")]
    FmiVersion { found: String },
    #[error("no CoSimulation interface")]
    NoCoSimulation,
    #[error("no variable `{name}`")]
    NoVariable { name: String },
    #[error("`{name}` has causality {found}, expected {expected}")]
    Causality { name: String, found: String, expected: String },
    #[error("`{name}` is of type {found}, expected {expected}")]
    Type { name: String, found: String, expected: String },
}

/// Why the SSP was not written: the file at fault and what went wrong with it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SspError {
    #[error("cannot read {}: {source}", path.display())]
    Read { path: PathBuf, source: std::io::Error },
    /// An FMU that does not have the connectors the loop needs.
    #[error("{}: {source}", path.display())]
    Fmu { path: PathBuf, source: FmuCheckError },
    #[error("{}: no file name", path.display())]
    NoFileName { path: PathBuf },
    #[error("the controller and the plant FMU are both called {name}")]
    SameName { name: String },
    #[error("cannot create {}: {source}", path.display())]
    Create { path: PathBuf, source: std::io::Error },
    /// Writing the entry `entry` (or, with none, finishing the archive) failed.
    #[error("{}: {}{reason}", path.display(), entry.as_ref().map(|e| format!("{e}: ")).unwrap_or_default())]
    Write { path: PathBuf, entry: Option<String>, reason: String },
    #[error("cannot rename {} to {}: {source}", from.display(), to.display())]
    Rename { from: PathBuf, to: PathBuf, source: std::io::Error },
}

/// The `modelDescription.xml` of the FMU archive `bytes`.
fn model_description(bytes: &[u8]) -> Result<String, FmuCheckError> {
    let mut zip = ZipArchive::new(Cursor::new(bytes)).map_err(|e| FmuCheckError::NotZip { reason: e.to_string() })?;
    let mut file =
        zip.by_name("modelDescription.xml").map_err(|e| FmuCheckError::NoModelDescription { reason: e.to_string() })?;
    let mut xml = String::new();
    file.read_to_string(&mut xml).map_err(|e| FmuCheckError::ModelDescription { reason: e.to_string() })?;
    Ok(xml)
}

/// Check that the FMI 2.0 Co-Simulation FMU `bytes` has each `(name, causality, type)` of `wanted`.
pub fn check_fmu(bytes: &[u8], wanted: &[(&str, &str, &str)]) -> Result<(), FmuCheckError> {
    let xml = model_description(bytes)?;
    let doc =
        roxmltree::Document::parse(&xml).map_err(|e| FmuCheckError::ModelDescription { reason: e.to_string() })?;
    let root = doc.root_element();
    if root.attribute("fmiVersion") != Some("2.0") {
        return Err(FmuCheckError::FmiVersion { found: root.attribute("fmiVersion").unwrap_or("").to_owned() });
    }
    if !root.children().any(|n| n.has_tag_name("CoSimulation")) {
        return Err(FmuCheckError::NoCoSimulation);
    }
    for &(name, causality, ty) in wanted {
        let v = root
            .descendants()
            .find(|n| n.has_tag_name("ScalarVariable") && n.attribute("name") == Some(name))
            .ok_or_else(|| FmuCheckError::NoVariable { name: name.to_owned() })?;
        // FMI 2.0's default causality is `local`.
        let has = v.attribute("causality").unwrap_or("local");
        if has != causality {
            return Err(FmuCheckError::Causality {
                name: name.to_owned(),
                found: has.to_owned(),
                expected: causality.to_owned(),
            });
        }
        let has = v.children().find(|n| n.is_element()).map(|n| n.tag_name().name()).unwrap_or("");
        if has != ty {
            return Err(FmuCheckError::Type { name: name.to_owned(), found: has.to_owned(), expected: ty.to_owned() });
        }
    }
    Ok(())
}

/// What the controller FMU must have.
pub fn controller_variables() -> Vec<(&'static str, &'static str, &'static str)> {
    let mut v: Vec<_> = MEASURED.iter().map(|&n| (n, "input", "Real")).collect();
    v.extend(TORQUE.iter().map(|&n| (n, "output", "Real")));
    v.push(("method", "parameter", "Integer"));
    v
}

/// What the plant FMU must have.
pub fn plant_variables() -> Vec<(&'static str, &'static str, &'static str)> {
    let mut v: Vec<_> = TORQUE.iter().map(|&n| (n, "input", "Real")).collect();
    v.extend(MEASURED.iter().map(|&n| (n, "output", "Real")));
    v
}

/// One entry of the archive.
struct Entry {
    path: String,
    bytes: Vec<u8>,
    /// FMUs are zip archives already: stored, not deflated again.
    stored: bool,
}

/// Write the SSP of `controller` and `plant` (paths of `.fmu` files) to `out`, with the experiment
/// defaults of the library (SPEC: 10 trials of 5 s at 1 ms) and `default` as the method of
/// `SystemStructure.ssd`. Entries are written in a fixed order with zip's fixed default timestamp, so the
/// same FMUs give the same archive.
pub fn build_ssp(controller: &Path, plant: &Path, out: &Path, default: Method) -> Result<(), SspError> {
    let read = |p: &Path| std::fs::read(p).map_err(|source| SspError::Read { path: p.to_path_buf(), source });
    let (c, p) = (read(controller)?, read(plant)?);
    let in_fmu = |path: &Path| {
        let path = path.to_path_buf();
        move |source| SspError::Fmu { path, source }
    };
    check_fmu(&c, &controller_variables()).map_err(in_fmu(controller))?;
    check_fmu(&p, &plant_variables()).map_err(in_fmu(plant))?;
    let file_name = |path: &Path| {
        path.file_name()
            .and_then(|n| n.to_str())
            .map(str::to_owned)
            .ok_or_else(|| SspError::NoFileName { path: path.to_path_buf() })
    };
    let (c_name, p_name) = (file_name(controller)?, file_name(plant)?);
    if c_name == p_name {
        return Err(SspError::SameName { name: c_name });
    }
    let experiment = ExperimentConfig::default();
    let mut entries = vec![Entry {
        path: "SystemStructure.ssd".into(),
        bytes: system_structure(SYSTEM, default, &c_name, &p_name, &experiment).into_bytes(),
        stored: false,
    }];
    for m in Method::ALL {
        let name = format!("{SYSTEM}_{}", m.name());
        let ssd = system_structure(&name, m, &c_name, &p_name, &experiment);
        entries.push(Entry { path: format!("{}.ssd", m.name()), bytes: ssd.into_bytes(), stored: false });
    }
    for m in Method::ALL {
        entries.push(Entry { path: parameter_set_path(m), bytes: parameter_set(m).into_bytes(), stored: false });
    }
    entries.push(Entry { path: format!("resources/{c_name}"), bytes: c, stored: true });
    entries.push(Entry { path: format!("resources/{p_name}"), bytes: p, stored: true });

    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| SspError::Create { path: dir.to_path_buf(), source })?;
    }
    // Written beside the target and renamed over it, so a reader never meets a half-written archive.
    let partial = out.with_extension("ssp.partial");
    let file = std::fs::File::create(&partial).map_err(|source| SspError::Create { path: partial.clone(), source })?;
    let mut zip = ZipWriter::new(file);
    let write = |entry: Option<&str>, reason: &dyn std::fmt::Display| SspError::Write {
        path: out.to_path_buf(),
        entry: entry.map(str::to_owned),
        reason: reason.to_string(),
    };
    for e in &entries {
        let method = if e.stored { CompressionMethod::Stored } else { CompressionMethod::Deflated };
        let options = SimpleFileOptions::default().compression_method(method).unix_permissions(0o644);
        zip.start_file(e.path.as_str(), options).map_err(|err| write(Some(&e.path), &err))?;
        zip.write_all(&e.bytes).map_err(|err| write(Some(&e.path), &err))?;
    }
    zip.finish().map_err(|err| write(None, &err))?;
    std::fs::rename(&partial, out).map_err(|source| SspError::Rename {
        from: partial.clone(),
        to: out.to_path_buf(),
        source,
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmu_with(variables: &str) -> Vec<u8> {
        let xml = format!(
            r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><CoSimulation modelIdentifier="m"/><ModelVariables>{variables}</ModelVariables></fmiModelDescription>"#
        );
        let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
        zip.start_file("modelDescription.xml", SimpleFileOptions::default()).unwrap();
        zip.write_all(xml.as_bytes()).unwrap();
        zip.finish().unwrap().into_inner()
    }

    fn variable(name: &str, causality: &str, ty: &str) -> String {
        format!(r#"<ScalarVariable name="{name}" valueReference="1" causality="{causality}"><{ty}/></ScalarVariable>"#)
    }

    #[test]
    fn parameter_sets_number_the_methods_as_the_controller_fmu_does() {
        // The FMU's items are 1 = ismc ... 6 = rfismsc (its `method` description says so).
        assert!(parameter_set(Method::Ismc).contains(r#"<ssv:Integer value="1"/>"#));
        assert!(parameter_set(Method::Rfismsc).contains(r#"<ssv:Integer value="6"/>"#));
        assert!(parameter_set(Method::Rfismsc).contains(r#"name="rfismsc""#));
    }

    #[test]
    fn the_system_structure_is_well_formed_and_binds_one_set() {
        let ssd = system_structure(SYSTEM, Method::Fism, "c.fmu", "p.fmu", &ExperimentConfig::default());
        let doc = roxmltree::Document::parse(&ssd).unwrap();
        let bindings: Vec<_> = doc.descendants().filter(|n| n.has_tag_name((SSD_NS, "ParameterBinding"))).collect();
        assert_eq!(bindings.len(), 1);
        assert_eq!(bindings[0].attribute("source"), Some("resources/fism.ssv"));
        assert_eq!(doc.descendants().filter(|n| n.has_tag_name((SSD_NS, "Connection"))).count(), 6);
        let experiment = doc.descendants().find(|n| n.has_tag_name((SSD_NS, "DefaultExperiment"))).unwrap();
        assert_eq!(experiment.attribute("stopTime"), Some("50"));
        let algorithm = doc.descendants().find(|n| n.has_tag_name((OSP_NS, "FixedStepAlgorithm"))).unwrap();
        assert_eq!(algorithm.attribute("baseStepSize"), Some("0.001"));
    }

    #[test]
    fn fmus_without_a_connector_or_with_the_wrong_one_are_refused() {
        let all: String = plant_variables().iter().map(|(n, c, t)| variable(n, c, t)).collect();
        assert_eq!(check_fmu(&fmu_with(&all), &plant_variables()), Ok(()));
        let missing: String = plant_variables().iter().skip(1).map(|(n, c, t)| variable(n, c, t)).collect();
        let refused = check_fmu(&fmu_with(&missing), &plant_variables());
        assert_eq!(refused, Err(FmuCheckError::NoVariable { name: "tau1".into() }));
        assert_eq!(refused.unwrap_err().to_string(), "no variable `tau1`");
        let wrong = all.replace(
            r#"name="q1" valueReference="1" causality="output""#,
            r#"name="q1" valueReference="1" causality="input""#,
        );
        let refused = check_fmu(&fmu_with(&wrong), &plant_variables()).unwrap_err();
        assert_eq!(refused.to_string(), "`q1` has causality input, expected output");
        let integer = all.replace(r#"causality="input"><Real/>"#, r#"causality="input"><Integer/>"#);
        let refused = check_fmu(&fmu_with(&integer), &plant_variables()).unwrap_err();
        assert_eq!(refused.to_string(), "`tau1` is of type Integer, expected Real");
        let refused = check_fmu(b"not a zip", &plant_variables()).unwrap_err();
        assert!(matches!(refused, FmuCheckError::NotZip { .. }), "{refused:?}");
        assert!(refused.to_string().starts_with("not a zip archive"), "{refused}");
    }
}
