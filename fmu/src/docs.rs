//! Documentation generated from the variable tables: the README's FMU section (between the
//! `<!-- fmu:start -->` / `<!-- fmu:end -->` markers) and each archive's `documentation/` files.
//!
//! `cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme` rewrites the README section;
//! the test `fmu/tests/readme_sync.rs` fails when it is out of date.

use crate::controller_model::ControllerModel;
use crate::description::{guid, start_value, xml_escape};
use crate::model::Model;
use crate::plant_model::PlantModel;
use crate::variables::{Access, Variable};

/// Marker before the generated README section.
pub const README_START: &str = "<!-- fmu:start -->";
/// Marker after it.
pub const README_END: &str = "<!-- fmu:end -->";

/// Column titles of the variable tables.
const COLUMNS: [&str; 8] = ["vr", "name", "causality", "variability", "type", "unit", "start", "description"];

/// The cells of one table row.
fn row<M: Model>(v: &Variable<M>) -> [String; 8] {
    let ty = match &v.access {
        Access::Enumeration { ty, .. } => format!("Enumeration ({})", ty.name),
        other => other.type_name().to_string(),
    };
    let start = match (&v.access, start_value(v)) {
        (Access::Enumeration { ty, .. }, Some(s)) => {
            let name = s.parse().ok().and_then(|n| ty.item(n)).unwrap_or("?");
            format!("{s} ({name})")
        }
        (_, Some(s)) => s,
        (_, None) => "(calculated)".to_string(),
    };
    [
        v.vr.to_string(),
        v.name.to_string(),
        v.causality.name().to_string(),
        v.variability.name().to_string(),
        ty,
        v.unit().unwrap_or("").to_string(),
        start,
        v.description.to_string(),
    ]
}

/// The variable table of `M` as Markdown, followed by its enumerations.
pub fn markdown_table<M: Model>() -> String {
    let mut s = format!("| {} |\n|{}\n", COLUMNS.join(" | "), "---|".repeat(COLUMNS.len()));
    for v in M::variables() {
        let cells = row(v);
        // Values as code; the description (last column), "(calculated)" and empty cells as they are.
        let cells: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(i, c)| if i == 7 || c.is_empty() || c.starts_with('(') { c.clone() } else { format!("`{c}`") })
            .collect();
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    for ty in M::enum_types() {
        s.push_str(&format!("\nEnumeration `{}` ({}): {}.\n", ty.name, ty.description, ty.legend()));
    }
    s
}

/// The common text of the README section and the archives' documentation.
const OVERVIEW: &str = "\
`make fmus` (that is, `cargo run --release -p fosmc-fmu --bin package-fmus`) builds two FMI 2.0 Co-Simulation FMUs into \
`target/fmu/`: `fosmc_controller.fmu` (the six controllers of the library) and `fosmc_plant.fmu` (the reference arm). \
Each archive holds `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so` and `documentation/`. Both carry the \
same shared library, which picks the model by the GUID (a SHA-256 of the variable table) passed to `fmi2Instantiate`. \
Value references are fixed numbers: parameters from 1, inputs from 100, outputs from 200, calculated parameters 300, \
constants 400.

- **Controller**: one `fmi2DoStep(t, h)` is one controller sample: it reads the inputs held at `t` and sets the outputs \
for `[t, t+h)`. `h` must equal `sample_time` (relative tolerance 1e-6; `canHandleVariableCommunicationStepSize=\"false\"`). \
With `trial_length = T > 0`, trial k covers `[(k-1)T, kT)`: the controller applies the learning update at each boundary \
by itself and evaluates its reference in trial-local time. Before the first step the outputs hold their start values \
(0, and `trial` = 1): nothing is computed before the first sample.
- **Plant**: `fmi2DoStep(t, h)` integrates `h / step_size` RK4 steps (`h` a positive integer multiple of `step_size`) \
with `tau1`, `tau2` held. With `trial_length = T > 0` it restarts from the initial state at every boundary: after the \
step that reaches k·T the outputs are the initial state again. Before the first step the outputs are the initial state.
- **Master**: at t = n·dt, plant outputs → controller inputs, controller `fmi2DoStep(t, dt)`, `tau1`, `tau2` → plant \
inputs, plant `fmi2DoStep(t, dt)`; ten trials need no resets and give the native library's numbers exactly \
(`tests/test_fmu_cosim.py`).
- **Checks**: every call goes through one FMI 2.0 state machine (a call in the wrong state returns `fmi2Error` with a \
logged message and changes nothing); the GUID at `fmi2Instantiate`; `fmi2DoStep`'s communication point (it must be the \
FMU's own time) and step size; the parameters at `fmi2ExitInitializationMode` (the message names the variable, its value \
and what is allowed); non-finite values at `fmi2SetReal`. Any such error puts the instance into the error state, left by \
`fmi2Reset` or `fmi2SetFMUstate`; a panic is caught and returns `fmi2Fatal`. NULL pointers are reported, never \
dereferenced; a NULL logger and a NULL `fmuResourceLocation` are accepted. Instances are independent.
- **FMU state**: `fmi2GetFMUstate`/`fmi2SetFMUstate` and `fmi2SerializeFMUstate`/`fmi2DeSerializeFMUstate` (JSON) save \
and restore everything, the learned state included (RBF weights, fractional-operator histories, learned feed-forward). \
A serialised state that contradicts its own configuration (edited by hand) is refused by `fmi2DeSerializeFMUstate` \
with the reason logged.
- **Logging**: categories `logStatusError` and `logStatusWarning` (always sent), `logEvents` (trial boundaries, state \
save/restore) and `logCalls` (every call), the last two when debug logging is on.
- **Not provided** (`fmi2Error` with a logged reason): directional derivatives, input interpolation, output \
derivatives, `fmi2CancelStep`. `fmi2GetStatus`, `fmi2GetIntegerStatus` and `fmi2GetStringStatus` return `fmi2Discard` \
(no step is ever pending); `fmi2GetRealStatus(fmi2LastSuccessfulTime)` and `fmi2GetBooleanStatus(fmi2Terminated)` answer.

The controller's nominal model is `model_scale` × the library's default arm; the RBF centres and the disturbance model \
used by `disturbance_feedforward` are the library's defaults (not FMU parameters). Start values are the library's \
defaults (SPEC).
";

/// The README section between the markers (without them), generated from both tables.
pub fn readme_section() -> String {
    format!(
        "\n<!-- Generated from the variable tables: `cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme`. \
         A test checks it is in sync. -->\n\n{OVERVIEW}\n### Controller FMU `{}`\n\n{}\n### Plant FMU `{}`\n\n{}\n",
        ControllerModel::info().identifier,
        markdown_table::<ControllerModel>(),
        PlantModel::info().identifier,
        markdown_table::<PlantModel>(),
    )
}

/// The generated section inside `readme` (between the markers), if both markers are there.
pub fn current_section(readme: &str) -> Option<&str> {
    let start = readme.find(README_START)? + README_START.len();
    let end = start + readme[start..].find(README_END)?;
    Some(&readme[start..end])
}

/// `readme` with its FMU section replaced by [`readme_section`]; None if the markers are missing.
pub fn update_readme(readme: &str) -> Option<String> {
    let start = readme.find(README_START)? + README_START.len();
    let end = start + readme[start..].find(README_END)?;
    Some(format!("{}{}{}", &readme[..start], readme_section(), &readme[end..]))
}

/// `documentation/_main.html` of model `M`: its description and variable table.
pub fn html_documentation<M: Model>() -> String {
    let info = M::info();
    let mut rows = String::new();
    for v in M::variables() {
        let cells: String = row(v).iter().map(|c| format!("<td>{}</td>", xml_escape(c))).collect();
        rows.push_str(&format!("<tr>{cells}</tr>\n"));
    }
    let header: String = COLUMNS.iter().map(|c| format!("<th>{c}</th>")).collect();
    let enums: String = M::enum_types()
        .iter()
        .map(|ty| format!("<p>Enumeration <code>{}</code>: {}.</p>\n", ty.name, xml_escape(&ty.legend())))
        .collect();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title></head><body>\n<h1>{id}</h1>\n<p>{desc}</p>\n\
         <p>GUID <code>{guid}</code>, fosmc {version}. See README.md beside this file for the semantics, LICENSE.txt for \
         the licence.</p>\n<table border=\"1\">\n<tr>{header}</tr>\n{rows}</table>\n{enums}</body></html>\n",
        id = info.identifier,
        desc = xml_escape(info.description),
        guid = guid::<M>(),
        version = env!("CARGO_PKG_VERSION"),
    )
}

/// `documentation/README.md` of model `M`.
pub fn markdown_documentation<M: Model>() -> String {
    format!("# {}\n\n{}\n\n{OVERVIEW}\n## Variables\n\n{}", M::info().identifier, M::info().description, markdown_table::<M>())
}

/// `documentation/LICENSE.txt`.
pub const LICENSE: &str = "\
fosmc and its FMUs are dual-licensed under the MIT license or the Apache License, Version 2.0, at your option
(SPDX-License-Identifier: MIT OR Apache-2.0). See https://opensource.org/licenses/MIT and
https://www.apache.org/licenses/LICENSE-2.0 for the texts.
";
