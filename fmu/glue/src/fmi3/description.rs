//! The FMI 3.0 `modelDescription.xml` of a variable table: the same variables as FMI 2.0's (names, value
//! references, units, start values, descriptions, causality, variability, initial), written in FMI 3.0's
//! form (`instantiationToken`, typed elements `Float64`/`Int32`/`Boolean`/`String`, `ModelStructure` by
//! value reference), plus the independent variable `time` that FMI 3.0 requires.
//!
//! Base types: FMI 2.0's Real is Float64, Integer is Int32 (the same 32-bit values through
//! `fmi3GetInt32`/`fmi3SetInt32`), Boolean and String are themselves. An Enumeration variable is refused:
//! FMI 3.0 reads Enumerations as Int64, which the glue does not serve (the tables number items in Integers
//! instead). No table has structural parameters, so there is no Configuration Mode.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::description::{
    guid, is_initial_unknown, log_categories_and_experiment, start_value, unit_definitions, xml_escape,
};
use crate::model::{Model, ModelInfo};
use crate::variables::{Access, Causality, Variable};

/// Value reference of the independent variable `time` (FMI 3.0 requires exactly one independent variable;
/// 0, which no table uses, and which fmpy's container also gives its time).
pub const INDEPENDENT_VR: u32 = 0;

/// Why a variable table has no FMI 3.0 `modelDescription.xml`, naming the model and the variable.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DescriptionError {
    /// An Enumeration variable (the FMI 3.0 FMU serves none).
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

/// The value references of the variables called `names` in `table`, ascending.
fn value_references<M>(table: &[Variable<M>], names: &[String]) -> String {
    let mut found: Vec<u32> = names.iter().filter_map(|n| table.iter().find(|v| v.name == *n)).map(|v| v.vr).collect();
    found.sort_unstable();
    found.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
}

/// One variable's element; `start` is its start value as the XML writes it (None: no start value).
fn variable_element<M>(v: &Variable<M>, start: Option<String>) -> String {
    let ty = v.access.type_name_in(true);
    let initial = v.initial.map(|i| format!(" initial=\"{}\"", i.name())).unwrap_or_default();
    let unit = v.unit().map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
    let attributes = format!(
        "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"{initial}{unit}",
        xml_escape(&v.name),
        v.vr,
        xml_escape(&v.description),
        v.causality.name(),
        v.variability.name()
    );
    match (start, &v.access) {
        // A String's start value is an element of its own in FMI 3.0.
        (Some(start), Access::String { .. }) => {
            format!("    <{ty} {attributes}>\n      <Start value=\"{}\"/>\n    </{ty}>", xml_escape(&start))
        }
        (Some(start), _) => format!("    <{ty} {attributes} start=\"{}\"/>", xml_escape(&start)),
        (None, _) => format!("    <{ty} {attributes}/>"),
    }
}

/// The whole FMI 3.0 `modelDescription.xml` of `model` (freshly instantiated: its values are the start
/// values), or why the table cannot be written in FMI 3.0.
pub fn model_description<M: Model>(model: &M) -> Result<String, DescriptionError> {
    write(&model.info(), &model.variables(), &guid(model), |v| start_value(model, v))
}

/// The XML of the table `vars` of a model described by `info`, with instantiation token `token` and the
/// start values `start` gives.
fn write<M>(
    info: &ModelInfo,
    vars: &[Variable<M>],
    token: &str,
    start: impl Fn(&Variable<M>) -> Option<String>,
) -> Result<String, DescriptionError> {
    let named = |v: &Variable<M>| (info.identifier.clone(), v.name.clone());
    if let Some((model, variable)) = vars.iter().find(|v| matches!(v.access, Access::Enumeration { .. })).map(named) {
        return Err(DescriptionError::Enumeration { model, variable });
    }
    if let Some((model, variable)) = vars.iter().find(|v| v.vr == INDEPENDENT_VR).map(named) {
        return Err(DescriptionError::IndependentVr { model, variable });
    }
    let mut x = String::new();
    let (id, desc, version) = (&info.identifier, xml_escape(&info.description), env!("CARGO_PKG_VERSION"));
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{token}" description="{desc}" version="{version}" license="MIT OR Apache-2.0" generationTool="fosmc-fmu {version}" variableNamingConvention="flat">"#
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
    );
    // `time` is in seconds: "s" is defined whether or not a variable of the table uses it.
    let used: BTreeSet<&str> = vars.iter().filter_map(|v| v.unit()).chain(["s"]).collect();
    x.push_str(&unit_definitions(used));
    x.push_str(&log_categories_and_experiment(info));

    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{INDEPENDENT_VR}\" description=\"Simulation time\" causality=\"independent\" variability=\"continuous\" unit=\"s\"/>"
    );
    for v in vars {
        let _ = writeln!(x, "{}", variable_element(v, start(v)));
    }
    let _ = writeln!(x, "  </ModelVariables>");

    // As in FMI 2.0: an output depends on the inputs it follows directly (direct feedthrough; none listed:
    // it depends on no input at the communication point), an initial unknown on the parameters it is
    // computed from; FMI 3.0 names them by value reference.
    let _ = writeln!(x, "  <ModelStructure>");
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        let (vr, dependencies) = (v.vr, value_references(vars, &v.feedthrough));
        let _ = writeln!(x, "    <Output valueReference=\"{vr}\" dependencies=\"{dependencies}\"/>");
    }
    for v in vars.iter().filter(|v| is_initial_unknown(v)) {
        let (vr, dependencies) = (v.vr, value_references(vars, &v.depends_on));
        let _ = writeln!(x, "    <InitialUnknown valueReference=\"{vr}\" dependencies=\"{dependencies}\"/>");
    }
    let _ = writeln!(x, "  </ModelStructure>\n</fmiModelDescription>");
    Ok(x)
}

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
        write(&info, vars, "{token}", |v| v.has_start().then(|| v.access.format_value(&1.0)))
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
        let (two, three) = (crate::description::model_description(&model), model_description(&model).unwrap());
        assert!(three.contains(&format!("instantiationToken=\"{}\"", guid(&model))));
        let flag = |x: &str| x.split("canHandleVariableCommunicationStepSize=\"").nth(1).map(|r| r[..4].to_string());
        assert_eq!(flag(&two), flag(&three));
        assert_eq!(three.matches("causality=\"independent\"").count(), 1);
    }
}
