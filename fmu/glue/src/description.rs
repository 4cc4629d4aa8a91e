//! `modelDescription.xml` (FMI 2.0 or 3.0, one writer with the standards' words as data) and the GUID,
//! generated from a model's variable table.
//!
//! The GUID is the SHA-256 of the table's canonical text ([`table_fingerprint`]: every attribute and
//! start value of every variable, the enumeration items and the model identifier), printed as a UUID.
//! Changing any variable, or a library default, changes the GUID, so an FMU never meets a stale
//! `modelDescription.xml`.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use sha2::{Digest, Sha256};

use crate::logging::LOG_CATEGORIES;
use crate::model::{Model, ModelInfo};
use crate::package::Standard;
use crate::variables::{format_real, Access, Causality, EnumType, Initial, Variable};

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

/// Whether `v` is an initial unknown (`ModelStructure`): an output or calculated parameter the FMU
/// computes at initialization.
fn is_initial_unknown<M>(v: &Variable<M>) -> bool {
    v.initial == Some(Initial::Calculated) && matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
}

/// Value reference of FMI 3.0's independent variable `time` (FMI 3.0 requires exactly one independent
/// variable; 0, which no table uses, and which fmpy's container also gives its time).
pub const INDEPENDENT_VR: u32 = 0;

/// Why a variable table has no FMI 3.0 `modelDescription.xml`, naming the model and the variable.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DescriptionError {
    /// An Enumeration variable (the FMI 3.0 FMU serves none: FMI 3.0 reads Enumerations as Int64, which
    /// the glue does not serve; the tables number items in Integers instead).
    #[error("{model}: `{variable}` is an Enumeration, which the FMI 3.0 FMU does not serve (use an Integer)")]
    Enumeration {
        /// The model's identifier.
        model: String,
        /// The variable.
        variable: String,
    },
    /// A variable with the independent variable's value reference.
    #[error("{model}: `{variable}` has value reference {INDEPENDENT_VR}, the FMI 3.0 independent variable `time`'s")]
    IndependentVr {
        /// The model's identifier.
        model: String,
        /// The variable.
        variable: String,
    },
}

/// The whole `modelDescription.xml` of `model` in `standard` (freshly instantiated: its values are the
/// start values), or why the table cannot be written in FMI 3.0.
pub fn model_description<M: Model>(model: &M, standard: Standard) -> Result<String, DescriptionError> {
    let enum_types = model.enum_types();
    write(standard, &model.info(), &model.variables(), &enum_types, &guid(model), |v| start_value(model, v))
}

/// The XML of the table `vars` of a model described by `info` with the enumerations `enum_types`, in
/// `standard`, with the GUID (FMI 3.0: instantiation token) `token` and the start values `start` gives.
///
/// The two standards write the same variables (names, value references, units, start values,
/// descriptions, causality, variability, initial). FMI 3.0 differs in its words: the header and the
/// capability flags, typed elements (`Float64`/`Int32`/`Boolean`/`String`: FMI 2.0's Real, Integer,
/// Boolean and String, [`crate::variables::type_word`]) instead of a `ScalarVariable` around its type, a
/// String's start value as an element of its own, `ModelStructure` by value reference instead of by
/// 1-based index, and the independent variable `time` it requires. No table has structural parameters,
/// so FMI 3.0 has no Configuration Mode.
fn write<M>(
    standard: Standard,
    info: &ModelInfo,
    vars: &[Variable<M>],
    enum_types: &[&EnumType],
    token: &str,
    start: impl Fn(&Variable<M>) -> Option<String>,
) -> Result<String, DescriptionError> {
    let fmi3 = standard == Standard::Fmi3;
    let named = |v: &Variable<M>| (info.identifier.clone(), v.name.clone());
    if fmi3 {
        if let Some((model, variable)) = vars.iter().find(|v| matches!(v.access, Access::Enumeration { .. })).map(named)
        {
            return Err(DescriptionError::Enumeration { model, variable });
        }
        if let Some((model, variable)) = vars.iter().find(|v| v.vr == INDEPENDENT_VR).map(named) {
            return Err(DescriptionError::IndependentVr { model, variable });
        }
    }
    let (version, token_attribute, root_tail, capabilities) = if fmi3 {
        ("3.0", "instantiationToken", "", FMI3_CAPABILITIES)
    } else {
        ("2.0", "guid", r#" numberOfEventIndicators="0""#, FMI2_CAPABILITIES)
    };
    let mut x = String::new();
    let (id, desc, tool_version) = (&info.identifier, xml_escape(&info.description), env!("CARGO_PKG_VERSION"));
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="{version}" modelName="{id}" {token_attribute}="{token}" description="{desc}" version="{tool_version}" license="MIT OR Apache-2.0" generationTool="fosmc-fmu {tool_version}" variableNamingConvention="flat"{root_tail}>"#
    );
    let _ = writeln!(x, r#"  <CoSimulation modelIdentifier="{id}" {capabilities}/>"#);
    // FMI 3.0's `time` is in seconds: "s" is defined whether or not a variable of the table uses it.
    let used: BTreeSet<&str> = vars.iter().filter_map(|v| v.unit()).chain(fmi3.then_some("s")).collect();
    if !used.is_empty() {
        let _ = writeln!(x, "  <UnitDefinitions>");
        for (name, base) in UNITS.iter().filter(|(n, _)| used.contains(n)) {
            let exps: String = base.iter().map(|(b, e)| format!(" {b}=\"{e}\"")).collect();
            let _ = writeln!(x, "    <Unit name=\"{name}\">\n      <BaseUnit{exps}/>\n    </Unit>");
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }
    // FMI 3.0 has no Enumeration variables (refused above), so no types to define.
    if !fmi3 && !enum_types.is_empty() {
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
    let _ = writeln!(x, "  <LogCategories>");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(x, "    <Category name=\"{name}\" description=\"{}\"/>", xml_escape(desc));
    }
    let _ = writeln!(x, "  </LogCategories>");
    let [start_time, stop, step] = <[f64; 3]>::from(info.default_experiment).map(format_real);
    let _ = writeln!(x, "  <DefaultExperiment startTime=\"{start_time}\" stopTime=\"{stop}\" stepSize=\"{step}\"/>");

    let _ = writeln!(x, "  <ModelVariables>");
    if fmi3 {
        let _ = writeln!(
            x,
            "    <Float64 name=\"time\" valueReference=\"{INDEPENDENT_VR}\" description=\"Simulation time\" causality=\"independent\" variability=\"continuous\" unit=\"s\"/>"
        );
    }
    for (i, v) in vars.iter().enumerate() {
        let initial = v.initial.map(|i| format!(" initial=\"{}\"", i.name())).unwrap_or_default();
        let unit = v.unit().map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
        let start = start(v).map(|s| xml_escape(&s));
        let start_attribute = start.as_ref().map(|s| format!(" start=\"{s}\"")).unwrap_or_default();
        let attributes = format!(
            "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"{initial}",
            xml_escape(&v.name),
            v.vr,
            xml_escape(&v.description),
            v.causality.name(),
            v.variability.name()
        );
        let ty = v.access.type_name_in(fmi3);
        let element = match (fmi3, &v.access) {
            // A String's start value is an element of its own in FMI 3.0.
            (true, Access::String { .. }) if start.is_some() => {
                format!("<{ty} {attributes}>\n      <Start value=\"{}\"/>\n    </{ty}>", start.unwrap_or_default())
            }
            (true, _) => format!("<{ty} {attributes}{unit}{start_attribute}/>"),
            (false, access) => {
                let declared = match access {
                    Access::Enumeration { ty, .. } => format!(" declaredType=\"{}\"", ty.name),
                    _ => String::new(),
                };
                format!(
                    "<!-- {} -->\n    <ScalarVariable {attributes}>\n      <{ty}{declared}{unit}{start_attribute}/>\n    </ScalarVariable>",
                    i + 1
                )
            }
        };
        let _ = writeln!(x, "    {element}");
    }
    let _ = writeln!(x, "  </ModelVariables>");

    // An output depends on the inputs it follows directly (direct feedthrough; none listed: it depends on
    // no input at the communication point), an initial unknown on the parameters it is computed from.
    // FMI 2.0 names them by 1-based index in the table, grouped; FMI 3.0 by value reference.
    let number = |i: usize, v: &Variable<M>| if fmi3 { u64::from(v.vr) } else { i as u64 + 1 };
    let dependencies = |names: &[String]| {
        let mut found: Vec<u64> = names
            .iter()
            .filter_map(|n| vars.iter().enumerate().find(|(_, v)| v.name == *n))
            .map(|(i, v)| number(i, v))
            .collect();
        found.sort_unstable();
        found.iter().map(u64::to_string).collect::<Vec<_>>().join(" ")
    };
    // Each group's members: the names each depends on (None: not a member).
    type Members<M> = fn(&Variable<M>) -> Option<&[String]>;
    let groups: [(&str, Members<M>); 2] = [
        ("Output", |v| (v.causality == Causality::Output).then_some(&v.feedthrough[..])),
        ("InitialUnknown", |v| is_initial_unknown(v).then_some(&v.depends_on[..])),
    ];
    let (indent, key) = if fmi3 { ("    ", "valueReference") } else { ("      ", "index") };
    let _ = writeln!(x, "  <ModelStructure>");
    for (element, member) in groups {
        let members: Vec<_> = vars.iter().enumerate().filter_map(|(i, v)| Some((i, v, member(v)?))).collect();
        // FMI 2.0 groups them, and always lists the outputs, the initial unknowns when there are any.
        let grouped = !fmi3 && (!members.is_empty() || element == "Output");
        if grouped {
            let _ = writeln!(x, "    <{element}s>");
        }
        for (i, v, names) in members {
            let (tag, n, dependencies) = (if fmi3 { element } else { "Unknown" }, number(i, v), dependencies(names));
            let _ = writeln!(x, "{indent}<{tag} {key}=\"{n}\" dependencies=\"{dependencies}\"/>");
        }
        if grouped {
            let _ = writeln!(x, "    </{element}s>");
        }
    }
    let _ = writeln!(x, "  </ModelStructure>\n</fmiModelDescription>");
    Ok(x)
}

/// FMI 2.0's capability flags of the `CoSimulation` element.
const FMI2_CAPABILITIES: &str = r#"needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false""#;

/// FMI 3.0's capability flags of the `CoSimulation` element.
const FMI3_CAPABILITIES: &str = r#"needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false""#;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Counter;
    use crate::variables::{Initial, Variability};

    /// A table of every base type and causality the tables use, on a plain value (no model needed: the
    /// writer reads the table and the start values).
    fn table() -> Vec<Variable<f64>> {
        vec![
            Variable::parameter(1, "gain", "gain", Access::real(Some("N.m"), |m: &f64| *m, |m, v| *m = v)),
            Variable::parameter(2, "n", "count", Access::integer(|_: &f64| 3, |_, _| {})),
            Variable::parameter(3, "on", "switch", Access::boolean(|_: &f64| true, |_, _| {})),
            Variable::input(100, "u", "input", Access::real(Some("rad"), |_: &f64| 0.0, |_, _| {})),
            Variable::input(101, "w", "input 2", Access::real(None, |_: &f64| 0.0, |_, _| {})),
            Variable::output(
                200,
                "y",
                "sum",
                Variability::Discrete,
                Initial::Exact,
                Access::real_out(Some("rad"), |m: &f64| *m),
            )
            .with_feedthrough(&["w", "u"]),
            Variable::output(
                201,
                "z",
                "state",
                Variability::Continuous,
                Initial::Calculated,
                Access::real_out(None, |m: &f64| *m),
            )
            .depending_on(&["gain"]),
            Variable::calculated(300, "k", "derived", &["n", "gain"], Access::integer_out(|_: &f64| 6)),
            Variable::constant(400, "version", "\"quoted\"", Access::string(|_: &f64| "1.0 <x>".into())),
        ]
    }

    fn xml_of(vars: &[Variable<f64>]) -> Result<String, DescriptionError> {
        let info = ModelInfo {
            identifier: "every".into(),
            description: "a & b < c".into(),
            default_experiment: (0.0, 2.0, 0.5),
        };
        write(Standard::Fmi3, &info, vars, &[], "{token}", |v| v.has_start().then(|| v.access.format_value(&1.0)))
    }

    fn xml() -> String {
        xml_of(&table()).unwrap()
    }

    #[test]
    fn header_and_capabilities() {
        let x = xml();
        assert!(
            x.contains(
                r#"fmiVersion="3.0" modelName="every" instantiationToken="{token}" description="a &amp; b &lt; c""#
            ),
            "{x}"
        );
        assert!(!x.contains("guid="), "FMI 3.0 has no guid attribute");
        for flag in [
            r#"canGetAndSetFMUState="true""#,
            r#"canSerializeFMUState="true""#,
            r#"hasEventMode="false""#,
            r#"mightReturnEarlyFromDoStep="false""#,
        ] {
            assert!(x.contains(flag), "{flag}");
        }
        assert!(x.contains(r#"<DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="0.5"/>"#));
        assert!(x.contains(r#"<Category name="logCalls""#));
    }

    /// The same attributes as the FMI 2.0 XML, in FMI 3.0's typed elements; time first.
    #[test]
    fn variables_in_fmi3_form() {
        let x = xml();
        let lines: Vec<&str> = x.lines().map(str::trim).collect();
        let find = |prefix: &str| {
            *lines.iter().find(|l| l.starts_with(prefix)).unwrap_or_else(|| panic!("no {prefix} in\n{x}"))
        };
        assert_eq!(
            find(r#"<Float64 name="time""#),
            r#"<Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#
        );
        assert_eq!(
            find(r#"<Float64 name="gain""#),
            r#"<Float64 name="gain" valueReference="1" description="gain" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="1.0"/>"#
        );
        assert_eq!(
            find(r#"<Int32 name="n""#),
            r#"<Int32 name="n" valueReference="2" description="count" causality="parameter" variability="fixed" initial="exact" start="3"/>"#
        );
        assert_eq!(
            find(r#"<Boolean name="on""#),
            r#"<Boolean name="on" valueReference="3" description="switch" causality="parameter" variability="fixed" initial="exact" start="true"/>"#
        );
        assert_eq!(
            find(r#"<Float64 name="u""#),
            r#"<Float64 name="u" valueReference="100" description="input" causality="input" variability="continuous" unit="rad" start="0.0"/>"#
        );
        assert_eq!(
            find(r#"<Float64 name="z""#),
            r#"<Float64 name="z" valueReference="201" description="state" causality="output" variability="continuous" initial="calculated"/>"#,
            "calculated: no start value"
        );
        assert_eq!(
            find(r#"<String name="version""#),
            r#"<String name="version" valueReference="400" description="&quot;quoted&quot;" causality="local" variability="constant" initial="exact">"#
        );
        assert!(x.contains("<Start value=\"1.0 &lt;x&gt;\"/>\n    </String>"), "a String's start is an element");
        let time = lines.iter().position(|l| l.contains(r#"name="time""#)).unwrap();
        assert!(lines.iter().position(|l| l.contains(r#"name="gain""#)).unwrap() > time);
        // Units: the table's, and s for time.
        assert!(
            x.contains(r#"<Unit name="s">"#)
                && x.contains(r#"<Unit name="N.m">"#)
                && x.contains(r#"<Unit name="rad">"#)
        );
    }

    /// Outputs and initial unknowns by value reference: direct feedthrough and initial dependencies as in
    /// FMI 2.0 (which writes indices), sorted.
    #[test]
    fn model_structure_by_value_reference() {
        let x = xml();
        let structure = &x[x.find("<ModelStructure>").unwrap()..];
        assert_eq!(
            structure,
            "<ModelStructure>\n    <Output valueReference=\"200\" dependencies=\"100 101\"/>\n    <Output valueReference=\"201\" dependencies=\"\"/>\n    \
             <InitialUnknown valueReference=\"201\" dependencies=\"1\"/>\n    <InitialUnknown valueReference=\"300\" dependencies=\"1 2\"/>\n  \
             </ModelStructure>\n</fmiModelDescription>\n"
        );
    }

    /// What FMI 3.0 cannot take is refused with the variable named: an Enumeration (read as Int64 in FMI
    /// 3.0), and value reference 0 (time's).
    #[test]
    fn enumerations_and_value_reference_zero_are_refused() {
        static TY: crate::variables::EnumType =
            crate::variables::EnumType { name: "E", description: "e", items: || vec![("a", "A")] };
        let mut vars = table();
        vars.push(Variable::parameter(5, "choice", "", Access::enumeration(&TY, |_: &f64| 1, |_, _| {})));
        assert!(xml_of(&vars).unwrap_err().to_string().contains("`choice` is an Enumeration"));
        let mut vars = table();
        vars.push(Variable::parameter(0, "zero", "", Access::real(None, |_: &f64| 0.0, |_, _| {})));
        assert!(xml_of(&vars).unwrap_err().to_string().contains("`zero` has value reference 0"));
    }

    /// A model's FMI 3.0 XML carries its FMI 2.0 GUID as the token and agrees with the FMI 2.0 XML on the
    /// step-size capability (the step rules are the same).
    #[test]
    fn a_model_in_both_standards() {
        let model = Counter::instantiate(None).unwrap();
        let (two, three) =
            (model_description(&model, Standard::Fmi2).unwrap(), model_description(&model, Standard::Fmi3).unwrap());
        assert!(three.contains(&format!("instantiationToken=\"{}\"", guid(&model))));
        let flag = |x: &str| x.split("canHandleVariableCommunicationStepSize=\"").nth(1).map(|r| r[..4].to_string());
        assert_eq!(flag(&two), flag(&three));
        assert_eq!(three.matches("causality=\"independent\"").count(), 1);
    }
}
