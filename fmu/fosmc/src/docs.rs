//! The documentation text of the controller and plant FMUs: the README's FMU section (between the
//! `<!-- fmu:start -->` / `<!-- fmu:end -->` markers), generated from the variable tables, and what goes
//! into each archive's `documentation/`.
//!
//! `cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme` rewrites the README section;
//! the test `fmu/fosmc/tests/readme_sync.rs` fails when it is out of date.

use fmu_glue::docs::{self, markdown_table};
use fmu_glue::Model;

use crate::controller_model::ControllerModel;
use crate::plant_model::PlantModel;

/// Marker before the generated README section.
pub const README_START: &str = "<!-- fmu:start -->";
/// Marker after it.
pub const README_END: &str = "<!-- fmu:end -->";

/// The common text of the README section and the archives' documentation.
pub const OVERVIEW: &str = "\
`make fmus` (that is, `cargo run --release -p fosmc-fmu --bin package-fmus`) builds two FMI 2.0 Co-Simulation FMUs into \
`target/fmu/`: `fosmc_controller.fmu` (the six controllers of the library) and `fosmc_plant.fmu` (the reference arm). \
Each archive holds `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so`, `binaries/win64/<modelIdentifier>.dll` \
(cross-compiled; not with `make fmus PLATFORMS=linux64`) and `documentation/`. Both carry the \
same shared library, which picks the model by the GUID (a SHA-256 of the variable table) passed to `fmi2Instantiate`. \
Value references are fixed numbers: parameters from 1, inputs from 100, outputs from 200, calculated parameters 300, \
constants 400.

- **Time**: every FMU lives on its own grid `t_k = t_start + k·Δ` (Δ = the controller's `sample_time`, the plant's \
`step_size`), counted by an integer, and `fmi2DoStep(t, h)` takes any `h > 0` \
(`canHandleVariableCommunicationStepSize=\"true\"`): it advances to `t + h`, and a grid point within the time \
tolerance of `t + h` counts as reached, so a remainder step of 1e-13 s or a master whose time drifts by a few ulps \
never adds or drops a sample.
- **Controller**: a sampled, zero-order-hold element. Sample k is taken at the first communication point at or after \
`t_k`, on the inputs set there; its outputs hold until the next sample. A master step on the grid (`h = sample_time`) \
takes one sample per `fmi2DoStep`; a finer one (0.5, 0.25, 0.1 ms) samples at the grid points it reaches and holds in \
between; one that is no divisor (0.3 ms) samples at the first communication point after each grid point (noted once \
under `logEvents`); a coarser one (2 ms) runs the samples its step spans on the inputs held from `t` (a \
`logStatusWarning` once: the loop is undersampled). With `trial_length = T > 0`, trial k covers `[(k-1)T, kT)`: the controller applies the learning update at each boundary \
by itself and evaluates its reference in trial-local time. Before the first sample the outputs hold their start values \
(0, and `trial` = 1).
- **Direct feedthrough** (`ModelStructure`: `tau*` depend on every input, `e*`, `de*`, `s*`, `f_hat*` on the inputs of \
their joint): at a communication point where a sample is due, once inputs are set (in initialization mode or after a \
step), reading an output computes that sample's outputs without changing the controller (`TwoLinkController::peek`: the same \
bits as the sample); reading again or setting the same values again changes nothing, setting other values computes them \
again from the same state. `fmi2DoStep(t, h)` commits that sample exactly once (`TwoLinkController::commit`, without \
computing it again; taking the sample if nothing was read). After the step, and until the next sample, the outputs keep that sample's values; between grid points setting \
inputs changes no output. A sample whose result is not finite (a finite but absurd input) is reported by the reads \
of the outputs (`fmi2Error`, naming the inputs, the largest first; the instance stays usable) and by the step on \
those inputs; reads of parameters and constants keep working.
- **Plant**: `fmi2DoStep(t, h)` integrates over `[t, t + h]` with `tau1`, `tau2` held, in RK4 steps of at most \
`step_size` aligned to its grid, a step that starts or ends between grid points shortened to fit: a master on the \
grid gets the fixed-step numbers bit for bit, one at `step_size / m` the numbers of `[plant] substeps = m`. With \
`trial_length = T > 0` it restarts from the initial state at every boundary, at the grid time k·T whatever the \
master's steps: after the step that reaches k·T the outputs are the initial state again. Before the first step the outputs are the initial state.
- **Masters**: any master that gives the controller q(t) before the plant reads the torque for `[t, t+dt)` runs the \
SPEC's loop, and ten trials need no resets. Gauss–Seidel (plant outputs → controller inputs, controller \
`fmi2DoStep(t, dt)`, `tau1`, `tau2` → plant inputs, plant `fmi2DoStep(t, dt)`) gives the native library's numbers \
exactly (`tests/test_fmu_cosim.py`); so do fmpy's container FMU with its default settings (it steps every component, \
then walks the connections in the order given: list plant → controller first, and the feedthrough hands the plant \
the torque of q(t)) and fmu-manipulation-toolbox's container in `sequential` mode with the controller embedded first \
(`tests/test_fmu_containers.py`: max |Δq| = 0 against `fosmc simulate` for all six methods, 10 trials; before the \
feedthrough fmpy's container was off by 7.5e-4 rad for ismc, 6.2e-2 rad for fism). A master that reads every output \
into a buffer before it sets any input (the toolbox's default schedule, mono- or multi-threaded, and Jacobi masters \
generally) hands the plant the torque read after the controller's previous step: a one-sample delay no FMU can \
avoid, 7.5e-4 rad for ismc over 10 trials (measured by the same test, which checks it is exactly that delay).
- **Checks**: every call goes through one FMI 2.0 state machine (a call in the wrong state returns `fmi2Error` with a \
logged message and changes nothing); the GUID at `fmi2Instantiate`; `fmi2DoStep`'s communication point (the FMU's own \
time within 1e-6 of a step or 1e-9 relative, never more than a tenth of a step, so a master that accumulates \
`t += dt` runs 10⁷ steps and more), its step size (finite, > 0, at most 10⁶ grid steps per call), and a defined `stopTime` \
(stepping past it is `fmi2Error`); the parameters at `fmi2ExitInitializationMode` (the message names the variable, its \
value and what is allowed; sizes are bounded, e.g. at most 10⁷ samples per trial, so no allocation can abort the host); \
non-finite values at `fmi2SetReal`. Such an error puts the instance into the error state, left by `fmi2Reset` or \
`fmi2SetFMUstate`; bad arguments (NULL pointers, a freed or foreign FMU state, a refused byte buffer) return \
`fmi2Error` and leave the instance as it was; a panic is caught and returns `fmi2Fatal`. Instance and FMU-state \
pointers are checked against a registry of live ones, never dereferenced to recognise them; messages reach the host's \
logger after the call, so a logger may call back into the FMU. A NULL logger is accepted, and any \
`fmuResourceLocation` (these FMUs read no resources: one that is no local `file:` URI is logged as a warning). \
Instances are independent. A seeded fuzzer drives both FMUs through the C ABI (`fmu/fosmc/tests/fuzz.rs`).
- **FMU state**: `fmi2GetFMUstate`/`fmi2SetFMUstate` and `fmi2SerializeFMUstate`/`fmi2DeSerializeFMUstate` (binary: \
the header `FMUSTATE`, a format version, the model's GUID, the body's length and a checksum, then the state as CBOR, \
every float bit for bit, NaN payloads included, so a state taken after an overflow restores too; bytes of another \
model, another format version, truncated or altered are refused naming what differs; `tests/state_bytes.py` and \
`fmu_glue::state::{decode, encode}` read and write them for tools and tests) save and restore everything, the learned state included (RBF weights, fractional-operator histories, learned feed-forward, \
a sample read ahead). A serialised state is checked against its own configuration before it is accepted (the \
parameters valid, the library objects inside built from them, the FMU's copy of the configuration equal to the \
controller's, the counters consistent); one edited by hand is refused with the reason logged.
- **Logging**: categories `logStatusError` and `logStatusWarning` (always sent), `logEvents` (trial boundaries, state \
save/restore) and `logCalls` (every call), the last two when debug logging is on.
- **Not provided** (`fmi2Error` with a logged reason): directional derivatives, input interpolation, output \
derivatives, `fmi2CancelStep`. `fmi2GetStatus`, `fmi2GetIntegerStatus` and `fmi2GetStringStatus` return `fmi2Discard` \
(no step is ever pending); `fmi2GetRealStatus(fmi2LastSuccessfulTime)` and `fmi2GetBooleanStatus(fmi2Terminated)` answer.

The controller's nominal model is `model_scale` × its arm parameters `nu`, `a`, `b`, `g1`, `g2` (and `g`), whose \
defaults are the paper's arm (the plant FMU's defaults): point them at another two-link arm to control it. The RBF \
centres and the disturbance model used by `disturbance_feedforward` are the library's defaults (not FMU parameters). \
Start values are the library's defaults (SPEC).
";

/// The README section between the markers (without them), generated from both tables.
pub fn readme_section() -> String {
    let (controller, plant) = (ControllerModel::start(), PlantModel::start());
    format!(
        "\n<!-- Generated from the variable tables: `cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme`. \
         A test checks it is in sync. -->\n\n{OVERVIEW}\n### Controller FMU `{}`\n\n{}\n### Plant FMU `{}`\n\n{}\n",
        controller.info().identifier,
        markdown_table(&controller),
        plant.info().identifier,
        markdown_table(&plant),
    )
}

/// The generated section inside `readme` (between the markers), if both markers are there.
pub fn current_section(readme: &str) -> Option<&str> {
    docs::current_section(readme, README_START, README_END)
}

/// `readme` with its FMU section replaced by [`readme_section`]; None if the markers are missing.
pub fn update_readme(readme: &str) -> Option<String> {
    docs::replace_section(readme, README_START, README_END, &readme_section())
}

/// `documentation/LICENSE.txt`.
pub const LICENSE: &str = "\
fosmc and its FMUs are dual-licensed under the MIT license or the Apache License, Version 2.0, at your option
(SPDX-License-Identifier: MIT OR Apache-2.0). See https://opensource.org/licenses/MIT and
https://www.apache.org/licenses/LICENSE-2.0 for the texts.
";
