//! `modelDescription.xml` and the GUID, generated from a model's variable table.
//!
//! The GUID is the SHA-256 of the table's canonical text ([`table_fingerprint`]: every attribute and
//! start value of every variable, the enumeration items and the model identifier), printed as a UUID.
//! Changing any variable, or a library default, changes the GUID, so an FMU never meets a stale
//! `modelDescription.xml`.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use sha2::{Digest, Sha256};

use crate::logging::LOG_CATEGORIES;
use crate::model::Model;
use crate::variables::{format_real, Access, Causality, Initial, Variable};

/// `(unit, [(base unit, exponent)])` of every unit a table may use.
const UNITS: &[(&str, &[(&str, i32)])] = &[
    ("s", &[("s", 1)]),
    ("1/s", &[("s", -1)]),
    ("rad", &[("rad", 1)]),
    ("rad/s", &[("rad", 1), ("s", -1)]),
    ("rad/s2", &[("rad", 1), ("s", -2)]),
    ("N.m", &[("kg", 1), ("m", 2), ("s", -2)]),
    ("kg.m2", &[("kg", 1), ("m", 2)]),
    ("kg.m", &[("kg", 1), ("m", 1)]),
    ("m/s2", &[("m", 1), ("s", -2)]),
    ("m", &[("m", 1)]),
    ("m/s", &[("m", 1), ("s", -1)]),
    ("N", &[("kg", 1), ("m", 1), ("s", -2)]),
];

/// Escape text for an XML attribute.
pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

/// The start value of `v` as written in the XML (read from `model`, freshly instantiated), if it has one.
pub fn start_value<M: Model>(model: &M, v: &Variable<M>) -> Option<String> {
    v.has_start().then(|| v.access.format_value(model))
}

/// The canonical text of the table: one line per variable with every attribute, then the enumerations.
/// `model` is freshly instantiated (its values are the start values).
pub fn table_fingerprint<M: Model>(model: &M) -> String {
    let mut text = format!("fmi2 cs {}\n", model.info().identifier);
    for v in model.variables().iter() {
        let _ = writeln!(
            text,
            "{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}",
            v.vr,
            v.name,
            v.access.type_name(),
            v.causality.name(),
            v.variability.name(),
            v.initial.map_or("", |i| i.name()),
            v.unit().unwrap_or(""),
            start_value(model, v).unwrap_or_default(),
            v.depends_on.join(","),
            v.feedthrough.join(","),
            v.description
        );
    }
    for ty in model.enum_types() {
        let items: Vec<String> = (ty.items)().iter().map(|(n, d)| format!("{n}:{d}")).collect();
        let _ = writeln!(text, "enum {}|{}", ty.name, items.join(","));
    }
    text
}

/// The GUID: SHA-256 of [`table_fingerprint`], first 128 bits as `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub fn guid<M: Model>(model: &M) -> String {
    let digest = Sha256::digest(table_fingerprint(model).as_bytes());
    let hex: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// The 1-based indices of the variables called `names` in `table`, ascending, as ModelStructure writes
/// them (`check_table` guarantees they exist).
fn indices<M>(table: &[Variable<M>], names: &[String]) -> String {
    let mut found: Vec<usize> =
        names.iter().filter_map(|n| table.iter().position(|v| v.name == *n)).map(|i| i + 1).collect();
    found.sort_unstable();
    found.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
}

/// The type element of a ScalarVariable (`<Real unit=".." start=".."/>` etc.).
fn type_element<M: Model>(model: &M, v: &Variable<M>) -> String {
    let start = start_value(model, v).map(|s| format!(" start=\"{}\"", xml_escape(&s))).unwrap_or_default();
    match &v.access {
        Access::Real { unit, .. } => {
            let unit = unit.map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
            format!("<Real{unit}{start}/>")
        }
        Access::Integer { .. } => format!("<Integer{start}/>"),
        Access::Enumeration { ty, .. } => format!("<Enumeration declaredType=\"{}\"{start}/>", ty.name),
        Access::Boolean { .. } => format!("<Boolean{start}/>"),
        Access::String { .. } => format!("<String{start}/>"),
    }
}

/// Whether `v` is an initial unknown (`ModelStructure`): an output or calculated parameter the FMU
/// computes at initialization.
pub(crate) fn is_initial_unknown<M>(v: &Variable<M>) -> bool {
    v.initial == Some(Initial::Calculated) && matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
}

/// `UnitDefinitions` of the `used` units (nothing if none), the same in FMI 2.0 and 3.0.
pub(crate) fn unit_definitions(used: BTreeSet<&str>) -> String {
    let mut x = String::new();
    if !used.is_empty() {
        let _ = writeln!(x, "  <UnitDefinitions>");
        for (name, base) in UNITS.iter().filter(|(n, _)| used.contains(n)) {
            let exps: String = base.iter().map(|(b, e)| format!(" {b}=\"{e}\"")).collect();
            let _ = writeln!(x, "    <Unit name=\"{name}\">\n      <BaseUnit{exps}/>\n    </Unit>");
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }
    x
}

/// `LogCategories` and `DefaultExperiment`, the same in FMI 2.0 and 3.0.
pub(crate) fn log_categories_and_experiment(info: &crate::model::ModelInfo) -> String {
    let mut x = String::new();
    let _ = writeln!(x, "  <LogCategories>");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(x, "    <Category name=\"{name}\" description=\"{}\"/>", xml_escape(desc));
    }
    let _ = writeln!(x, "  </LogCategories>");
    let [start, stop, step] = <[f64; 3]>::from(info.default_experiment).map(format_real);
    let _ = writeln!(x, "  <DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\" stepSize=\"{step}\"/>");
    x
}

/// The whole `modelDescription.xml` of `model` (freshly instantiated: its values are the start values).
pub fn model_description<M: Model>(model: &M) -> String {
    let info = model.info();
    let vars = model.variables();
    let mut x = String::new();
    let (id, fmu_guid, desc, version) =
        (&info.identifier, guid(model), xml_escape(&info.description), env!("CARGO_PKG_VERSION"));
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{fmu_guid}" description="{desc}" version="{version}" license="MIT OR Apache-2.0" generationTool="fosmc-fmu {version}" variableNamingConvention="flat" numberOfEventIndicators="0">"#
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );

    x.push_str(&unit_definitions(vars.iter().filter_map(|v| v.unit()).collect()));

    let enum_types = model.enum_types();
    if !enum_types.is_empty() {
        let _ = writeln!(x, "  <TypeDefinitions>");
        for ty in enum_types {
            let (name, desc) = (ty.name, xml_escape(ty.description));
            let _ = writeln!(x, "    <SimpleType name=\"{name}\" description=\"{desc}\">\n      <Enumeration>");
            for (i, (name, desc)) in (ty.items)().iter().enumerate() {
                let (value, desc) = (i + 1, xml_escape(desc));
                let _ = writeln!(x, "        <Item name=\"{name}\" value=\"{value}\" description=\"{desc}\"/>");
            }
            let _ = writeln!(x, "      </Enumeration>\n    </SimpleType>");
        }
        let _ = writeln!(x, "  </TypeDefinitions>");
    }

    x.push_str(&log_categories_and_experiment(&info));

    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let initial = v.initial.map(|i| format!(" initial=\"{}\"", i.name())).unwrap_or_default();
        let (index, name, vr, desc) = (i + 1, &v.name, v.vr, xml_escape(&v.description));
        let (causality, variability, ty) = (v.causality.name(), v.variability.name(), type_element(model, v));
        let _ = writeln!(
            x,
            "    <!-- {index} -->\n    <ScalarVariable name=\"{name}\" valueReference=\"{vr}\" description=\"{desc}\" causality=\"{causality}\" variability=\"{variability}\"{initial}>\n      {ty}\n    </ScalarVariable>"
        );
    }
    let _ = writeln!(x, "  </ModelVariables>");

    // An output's dependencies are the inputs it follows directly (direct feedthrough); none listed means
    // it depends on no input within the communication point.
    let _ = writeln!(x, "  <ModelStructure>\n    <Outputs>");
    for (i, v) in vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
        let _ = writeln!(x, "      <Unknown index=\"{}\" dependencies=\"{}\"/>", i + 1, indices(&vars, &v.feedthrough));
    }
    let _ = writeln!(x, "    </Outputs>");
    let initial_unknowns: Vec<(usize, &Variable<M>)> =
        vars.iter().enumerate().filter(|(_, v)| is_initial_unknown(v)).map(|(i, v)| (i + 1, v)).collect();
    if !initial_unknowns.is_empty() {
        let _ = writeln!(x, "    <InitialUnknowns>");
        for (index, v) in initial_unknowns {
            let _ =
                writeln!(x, "      <Unknown index=\"{index}\" dependencies=\"{}\"/>", indices(&vars, &v.depends_on));
        }
        let _ = writeln!(x, "    </InitialUnknowns>");
    }
    let _ = writeln!(x, "  </ModelStructure>\n</fmiModelDescription>");
    x
}
