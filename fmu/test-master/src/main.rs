//! `fmu-test-master`: a co-simulation master over the FMUs' C ABI, FMI 2.0 through the `fmi` crate (as
//! the FMUs' Rust tests import them), FMI 3.0 through its own `fmi3*` calls ([`fmi3`]: the `fmi` crate's
//! FMI 3.0 importer refuses these descriptions). The same source is built for Linux and for Windows
//! (`x86_64-pc-windows-gnu`, run under Wine): run on each, it loads that platform's binaries of the same
//! `.fmu` files, and the two result files are compared (`tests/test_win64.py`).
//!
//! ```text
//! fmu-test-master --fmu-dir target/fmu --out results.csv [--fmi 2|3] [--trial-length 5] [--trials 2] [--cross-check DIR]
//! fmu-test-master --arm CONTROLLER.fmu PLANT.fmu --out results.csv [--fmi 2|3] [--trial-length 5] [--trials 2]
//! ```
//!
//! The first form: for each plant FMU (`fosmc_plant.fmu`, the Rust arm; `fosmc_mujoco.fmu`, MuJoCo) and
//! each of the six methods of `fosmc_controller.fmu` (FMI 3.0: the ones under `<fmu-dir>/fmi3/`). The
//! second: the arm controller FMU of an MJCF (`make controller-fmu`) with the MuJoCo plant FMU of the same
//! MJCF (`make mujoco-fmu`), its torques into the plant's `qfrc_<joint>`, the plant started on the
//! controller's sine reference. Each loop: instantiate both, initialize, run the Gauss–Seidel loop of the
//! SPEC (plant outputs → controller inputs, controller step, torques → plant inputs, plant step) for the
//! given trials; halfway through, save both FMU states and their serialised bytes; after the run, restore
//! the saved states and run the second half again, then deserialise the bytes into fresh instances and
//! run it once more. Both replays must give the first run's second half bit for bit (on one platform the
//! same binary runs the same operations), else the master fails. Every instance is terminated and freed.
//! The file written holds every step of the first run: `plant,method,step,trial,` then the plant's state
//! after the step and the torque held over it (`q1,q2,dq1,dq2,tau1,tau2`; the arm's `q_<j>…,dq_<j>…,tau_<j>…`
//! and its tracking errors `e_<j>…`),
//! values as Rust's shortest round-trip decimal. With `--cross-check DIR` it also writes this platform's
//! part of the FMI Cross-Check layout for that standard from the ismc loops' first trial
//! (`write_cross_check`).

mod fmi3;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};

use fmi3::Fmi3Import;

/// The controller's `method` values, 1 = ismc … 6 = rfismsc (its variable table).
const METHODS: [(i32, &str); 6] = [(1, "ismc"), (2, "rism"), (3, "fism"), (4, "rfism"), (5, "fismsc"), (6, "rfismsc")];

/// The plant FMUs the two-link controller drives, by file name.
const PLANTS: [&str; 2] = ["fosmc_plant", "fosmc_mujoco"];

/// The sample time the loop runs at: the controllers' `sample_time` and the plants' `step_size` default.
const DT: f64 = 1e-3;

/// What went wrong, with the call, value or file it concerns.
#[derive(Debug, thiserror::Error)]
pub enum MasterError {
    /// An FMI call returned something but OK.
    #[error("{what}: {status}")]
    Call { what: String, status: String },
    #[error("{model}: no variable `{name}`")]
    NoVariable { model: String, name: String },
    #[error("{model}: no variable named `tau_max_<joint>`, so no joints (expected the arm controller FMU of an MJCF)")]
    NoJoints { model: String },
    #[error("{}: {reason}", path.display())]
    Import { path: PathBuf, reason: String },
    #[error("{how} at step {step}, the loop ran otherwise than the first run")]
    Replay { how: String, step: usize },
    #[error("{plant}, {method}: {source}")]
    Loop { plant: String, method: &'static str, source: Box<MasterError> },
    #[error("cannot write {}: {source}", path.display())]
    Write { path: PathBuf, source: std::io::Error },
    #[error("cannot copy {} to {}: {source}", from.display(), to.display())]
    Copy { from: PathBuf, to: PathBuf, source: std::io::Error },
    #[error("the cross-check needs {needed} steps, the run has {has}")]
    ShortRun { needed: usize, has: usize },
    #[error("no ismc loop with {0}")]
    NoIsmcLoop(&'static str),
    #[error("PATH: {0}")]
    Path(#[from] std::env::JoinPathsError),
    #[error("the logger: {0}")]
    Logger(#[from] log::SetLoggerError),
    #[error(transparent)]
    Args(#[from] ArgsError),
}

/// A command line the master does not take.
#[derive(Debug, thiserror::Error)]
pub enum ArgsError {
    #[error("{flag} needs {what}\n{USAGE}")]
    MissingValue { flag: String, what: &'static str },
    #[error("{flag} `{value}`: expected {expected}")]
    BadValue { flag: &'static str, value: String, expected: String },
    #[error("unknown argument `{0}`\n{USAGE}")]
    Unknown(String),
    #[error("{0} is required\n{USAGE}")]
    Required(&'static str),
    #[error(
        "--cross-check needs the FMUs' default trial length, --trial-length {DEFAULT_TRIAL_LENGTH} (given {given})"
    )]
    CrossCheckTrialLength { given: f64 },
    #[error("--cross-check writes the two-link FMUs' layout: not with --arm")]
    CrossCheckWithArm,
    #[error("{USAGE}")]
    Help,
}

/// Print the FMUs' error and warning messages (the `fmi` crate forwards the FMI 2.0 FMU's logger to `log`).
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("{} [{}]: {}", record.level(), record.target(), record.args());
        }
    }
    fn flush(&self) {}
}

/// One instance of a Co-Simulation FMU, whichever standard: the calls the loop makes, in FMI 2.0's and
/// FMI 3.0's words alike (Real is Float64, Integer is Int32 in FMI 3.0).
pub trait Slave {
    /// A saved FMU state of this instance.
    type State;
    /// Enter and exit initialization mode, start time 0, no tolerance, no stop time.
    fn enter_and_exit_initialization(&mut self) -> Result<(), MasterError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError>;
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), MasterError>;
    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), MasterError>;
    /// The step `[t, t + dt)`; the master never goes back before `t` without a saved state.
    fn do_step(&mut self, t: f64, dt: f64) -> Result<(), MasterError>;
    fn get_state(&mut self) -> Result<Self::State, MasterError>;
    fn set_state(&mut self, state: &Self::State) -> Result<(), MasterError>;
    fn serialize_state(&mut self, state: &Self::State) -> Result<Vec<u8>, MasterError>;
    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<Self::State, MasterError>;
    fn terminate(&mut self) -> Result<(), MasterError>;
}

/// An imported FMU: its variables by name and its instances.
pub trait Model {
    type Instance<'a>: Slave
    where
        Self: 'a;
    fn model_name(&self) -> &str;
    fn value_reference(&self, name: &str) -> Option<u32>;
    /// Every variable's name, in the description's order.
    fn variable_names(&self) -> Vec<String>;
    fn instantiate(&self, name: &str) -> Result<Self::Instance<'_>, MasterError>;

    fn vr(&self, name: &str) -> Result<u32, MasterError> {
        self.value_reference(name)
            .ok_or_else(|| MasterError::NoVariable { model: self.model_name().to_owned(), name: name.to_owned() })
    }

    fn vrs<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<u32>, MasterError> {
        names.iter().map(|n| self.vr(n.as_ref())).collect()
    }
}

/// `what` (an FMI 2.0 call) failed with the `fmi` crate's error `e`.
fn failed<E: std::fmt::Debug>(what: &'static str) -> impl Fn(E) -> MasterError {
    move |e| MasterError::Call { what: what.to_owned(), status: format!("{e:?}") }
}

impl Model for Fmi2Import {
    type Instance<'a> = InstanceCS;

    fn model_name(&self) -> &str {
        &self.model_description().model_name
    }

    fn value_reference(&self, name: &str) -> Option<u32> {
        self.model_description().model_variable_by_name(name).ok().map(|v| v.value_reference)
    }

    fn variable_names(&self) -> Vec<String> {
        self.model_description().model_variables.variables.iter().map(|v| v.name.clone()).collect()
    }

    fn instantiate(&self, name: &str) -> Result<InstanceCS, MasterError> {
        self.instantiate_cs(name, false, false).map_err(|e| MasterError::Call {
            what: format!("fmi2Instantiate {}", self.model_name()),
            status: format!("{e:?}"),
        })
    }
}

impl Slave for InstanceCS {
    type State = FmuState;

    fn enter_and_exit_initialization(&mut self) -> Result<(), MasterError> {
        FmiInstance::enter_initialization_mode(self, None, 0.0, None)
            .map_err(failed("fmi2SetupExperiment + fmi2EnterInitializationMode"))?;
        FmiInstance::exit_initialization_mode(self).map_err(failed("fmi2ExitInitializationMode"))?;
        Ok(())
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        Common::set_real(self, vrs, values).map_err(failed("fmi2SetReal"))?;
        Ok(())
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        Common::get_real(self, vrs, values).map_err(failed("fmi2GetReal"))?;
        Ok(())
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), MasterError> {
        Common::set_integer(self, vrs, values).map_err(failed("fmi2SetInteger"))?;
        Ok(())
    }

    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), MasterError> {
        Common::get_integer(self, vrs, values).map_err(failed("fmi2GetInteger"))?;
        Ok(())
    }

    fn do_step(&mut self, t: f64, dt: f64) -> Result<(), MasterError> {
        CoSimulation::do_step(self, t, dt, true).map_err(failed("fmi2DoStep"))?;
        Ok(())
    }

    fn get_state(&mut self) -> Result<FmuState, MasterError> {
        self.get_fmu_state().map_err(failed("fmi2GetFMUstate"))
    }

    fn set_state(&mut self, state: &FmuState) -> Result<(), MasterError> {
        self.set_fmu_state(state).ok().map_err(failed("fmi2SetFMUstate"))?;
        Ok(())
    }

    fn serialize_state(&mut self, state: &FmuState) -> Result<Vec<u8>, MasterError> {
        self.serialize_fmu_state(state).map_err(failed("fmi2SerializeFMUstate"))
    }

    fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState, MasterError> {
        self.deserialize_fmu_state(bytes).map_err(failed("fmi2DeSerializeFMUstate"))
    }

    fn terminate(&mut self) -> Result<(), MasterError> {
        FmiInstance::terminate(self).map_err(failed("fmi2Terminate"))?;
        Ok(())
    }
}

impl Model for Fmi3Import {
    type Instance<'a> = fmi3::Fmi3Instance<'a>;

    fn model_name(&self) -> &str {
        Fmi3Import::model_name(self)
    }

    fn value_reference(&self, name: &str) -> Option<u32> {
        Fmi3Import::value_reference(self, name)
    }

    fn variable_names(&self) -> Vec<String> {
        Fmi3Import::variable_names(self).map(str::to_owned).collect()
    }

    fn instantiate(&self, name: &str) -> Result<fmi3::Fmi3Instance<'_>, MasterError> {
        Fmi3Import::instantiate(self, name)
    }
}

/// Which variables one loop connects: the plant's state (read after each plant step, in the order the
/// controller takes it), the controller's inputs it goes to, the controller's outputs read (the `torques`
/// torques first, held over the step) and the plant's inputs they go to.
struct LoopSpec {
    plant_state: Vec<String>,
    controller_inputs: Vec<String>,
    controller_outputs: Vec<String>,
    torques: usize,
    /// How many of the controller's outputs (from the first) the result file records.
    recorded: usize,
    plant_inputs: Vec<String>,
    /// Set on the plant before its initialization, beside `trial_length`.
    plant_parameters: Vec<(String, f64)>,
}

/// The two-link controller's Real outputs, in this order (its `trial`, an Integer, is read apart).
const CONTROLLER_OUTPUTS: [&str; 10] = ["tau1", "tau2", "e1", "e2", "de1", "de2", "s1", "s2", "f_hat1", "f_hat2"];

/// The two-link loop: either plant's `q1, q2, dq1, dq2` into the controller's, its `tau1, tau2` back.
fn two_link_spec() -> LoopSpec {
    let owned = |names: &[&str]| names.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    LoopSpec {
        plant_state: owned(&["q1", "q2", "dq1", "dq2"]),
        controller_inputs: owned(&["q1", "q2", "dq1", "dq2"]),
        controller_outputs: owned(&CONTROLLER_OUTPUTS),
        torques: 2,
        recorded: 2,
        plant_inputs: owned(&["tau1", "tau2"]),
        plant_parameters: Vec::new(),
    }
}

/// The loop of an arm controller FMU with the MuJoCo plant FMU of the same MJCF: the joints are the
/// controller's (its `tau_max_<joint>` parameters, in MuJoCo's order); `q_<j>…, dq_<j>…` of the plant into
/// the controller's, its `tau_<j>` into the plant's applied joint forces `qfrc_<j>` (the joint torque
/// itself, whatever actuator the MJCF gives the joint), `e_<j>` read and recorded beside. The plant starts on the
/// controller's default sine reference (`q_<j>_0`, `dq_<j>_0` from its `offset`, `amplitude`, `omega` and
/// `phase` at t = 0), so that the loop tracks from its first sample.
fn arm_spec<C: Model>(controller: &C) -> Result<LoopSpec, MasterError> {
    let joints: Vec<String> = controller
        .variable_names()
        .into_iter()
        .filter_map(|name| name.strip_prefix("tau_max_").map(str::to_owned))
        .collect();
    if joints.is_empty() {
        return Err(MasterError::NoJoints { model: controller.model_name().to_owned() });
    }
    let per_joint = |prefix: &str| joints.iter().map(|j| format!("{prefix}_{j}")).collect::<Vec<_>>();
    let state = [per_joint("q"), per_joint("dq")].concat();
    let mut c = controller.instantiate("controller-reference")?;
    c.enter_and_exit_initialization()?;
    let mut plant_parameters = Vec::with_capacity(2 * joints.len());
    let mut sine = [0.0; 4];
    let mut start_velocities = Vec::with_capacity(joints.len());
    for j in &joints {
        let names = [format!("offset_{j}"), format!("amplitude_{j}"), format!("omega_{j}"), format!("phase_{j}")];
        c.get_real(&controller.vrs(&names)?, &mut sine)?;
        let [offset, amplitude, omega, phase] = sine;
        plant_parameters.push((format!("q_{j}_0"), offset + amplitude * phase.sin()));
        start_velocities.push((format!("dq_{j}_0"), amplitude * omega * phase.cos()));
    }
    plant_parameters.extend(start_velocities);
    c.terminate()?;
    Ok(LoopSpec {
        plant_state: state.clone(),
        controller_inputs: state,
        controller_outputs: [per_joint("tau"), per_joint("e")].concat(),
        torques: joints.len(),
        recorded: 2 * joints.len(),
        plant_inputs: per_joint("qfrc"),
        plant_parameters,
    })
}

/// One step of the closed loop: the plant's state before it (the controller's inputs), the controller's
/// outputs (the torque held over the step first) and the plant's state after it.
#[derive(Debug, Clone, PartialEq)]
struct Row {
    trial: i32,
    x_before: Vec<f64>,
    outputs: Vec<f64>,
    x: Vec<f64>,
}

/// The two imported FMUs of one loop, its variables and the controller's method.
struct Pair<'a, M: Model> {
    controller: &'a M,
    plant: &'a M,
    spec: &'a LoopSpec,
    trial_length: f64,
    method: i32,
}

impl<M: Model> Pair<'_, M> {
    /// Both instances (named after `tag`), their parameters set, initialised at t = 0.
    fn start(&self, tag: &str) -> Result<(M::Instance<'_>, M::Instance<'_>), MasterError> {
        let mut c = self.controller.instantiate(&format!("controller-{tag}"))?;
        c.set_integer(&[self.controller.vr("method")?], &[self.method])?;
        c.set_real(&[self.controller.vr("trial_length")?], &[self.trial_length])?;
        c.enter_and_exit_initialization()?;
        let mut p = self.plant.instantiate(&format!("plant-{tag}"))?;
        p.set_real(&[self.plant.vr("trial_length")?], &[self.trial_length])?;
        for (name, value) in &self.spec.plant_parameters {
            p.set_real(&[self.plant.vr(name)?], &[*value])?;
        }
        p.enter_and_exit_initialization()?;
        Ok((c, p))
    }

    /// Steps `from..to` of the loop (step n runs `[n·dt, (n+1)·dt)`).
    fn run(
        &self,
        c: &mut M::Instance<'_>,
        p: &mut M::Instance<'_>,
        from: usize,
        to: usize,
    ) -> Result<Vec<Row>, MasterError> {
        let spec = self.spec;
        let x_vr = self.plant.vrs(&spec.plant_state)?;
        let m_vr = self.controller.vrs(&spec.controller_inputs)?;
        let out_vr = self.controller.vrs(&spec.controller_outputs)?;
        let trial_vr = [self.controller.vr("trial")?];
        let tau_in = self.plant.vrs(&spec.plant_inputs)?;
        let (mut x_before, mut x) = (vec![0.0; x_vr.len()], vec![0.0; x_vr.len()]);
        let (mut outputs, mut trial) = (vec![0.0; out_vr.len()], [0]);
        let mut rows = Vec::with_capacity(to - from);
        for n in from..to {
            let t = n as f64 * DT;
            let at = |e: MasterError| match e {
                MasterError::Call { what, status } => MasterError::Call { what: format!("step {n}: {what}"), status },
                other => other,
            };
            p.get_real(&x_vr, &mut x_before).map_err(at)?;
            c.set_real(&m_vr, &x_before).map_err(at)?;
            c.do_step(t, DT).map_err(at)?;
            c.get_real(&out_vr, &mut outputs).map_err(at)?;
            c.get_integer(&trial_vr, &mut trial).map_err(at)?;
            p.set_real(&tau_in, &outputs[..spec.torques]).map_err(at)?;
            p.do_step(t, DT).map_err(at)?;
            p.get_real(&x_vr, &mut x).map_err(at)?;
            rows.push(Row { trial: trial[0], x_before: x_before.clone(), outputs: outputs.clone(), x: x.clone() });
        }
        Ok(rows)
    }

    /// The first run of the loop, after both replays from the saved states matched it.
    fn closed_loop(&self, steps: usize) -> Result<Vec<Row>, MasterError> {
        let half = steps / 2;
        let (mut c, mut p) = self.start("run")?;
        let mut rows = self.run(&mut c, &mut p, 0, half)?;
        let (cs, ps) = (c.get_state()?, p.get_state()?);
        let (c_bytes, p_bytes) = (c.serialize_state(&cs)?, p.serialize_state(&ps)?);
        let tail = self.run(&mut c, &mut p, half, steps)?;

        c.set_state(&cs)?;
        p.set_state(&ps)?;
        if self.run(&mut c, &mut p, half, steps)? != tail {
            return Err(MasterError::Replay { how: "restored with the saved FMU states".into(), step: half });
        }
        c.terminate()?;
        p.terminate()?;
        // The states go before their instances (an FMU state belongs to the instance that made it).
        drop((cs, ps));
        drop((c, p));

        let (mut c, mut p) = self.start("deserialized")?;
        let (cs, ps) = (c.deserialize_state(&c_bytes)?, p.deserialize_state(&p_bytes)?);
        c.set_state(&cs)?;
        p.set_state(&ps)?;
        if self.run(&mut c, &mut p, half, steps)? != tail {
            return Err(MasterError::Replay {
                how: "fresh instances given the serialised FMU states".into(),
                step: half,
            });
        }
        c.terminate()?;
        p.terminate()?;
        rows.extend(tail);
        Ok(rows)
    }
}

/// The FMI standard a run loads, with the folder and platform names it goes by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    /// The version as the cross-check layout names it.
    fn version(self) -> &'static str {
        match self {
            Standard::Fmi2 => "2.0",
            Standard::Fmi3 => "3.0",
        }
    }

    /// Where `make fmus` puts this standard's two-link FMUs under `--fmu-dir`.
    fn folder(self, fmu_dir: &Path) -> PathBuf {
        match self {
            Standard::Fmi2 => fmu_dir.to_path_buf(),
            Standard::Fmi3 => fmu_dir.join("fmi3"),
        }
    }
}

/// Import `path` (FMI 2.0) after putting its platform's binaries folder on the DLL search path.
fn import_fmi2(path: &Path) -> Result<Fmi2Import, MasterError> {
    let import: Fmi2Import = fmi::import::from_path(path)
        .map_err(|e| MasterError::Import { path: path.to_path_buf(), reason: e.to_string() })?;
    if cfg!(windows) {
        // A library an FMU's model library imports (the MuJoCo FMUs' mujoco.dll) lies beside it; Windows
        // looks for it on the DLL search path, which PATH ends: an importer has that folder searched (fmpy
        // loads the model library from inside it, with ctypes searching the library's folder; the FMI 3.0
        // importer here loads it with LOAD_WITH_ALTERED_SEARCH_PATH); the `fmi` crate does neither, so
        // this puts it on PATH before the crate loads the model library (at instantiation).
        let binaries = import.archive_path().join("binaries").join("win64");
        let path = std::env::var_os("PATH").unwrap_or_default();
        let joined = std::env::join_paths(std::iter::once(binaries).chain(std::env::split_paths(&path)))?;
        std::env::set_var("PATH", joined);
    }
    Ok(import)
}

/// The closed loops of every method of `controller` with each of `plants`, each row into `csv`; returns
/// the ismc loops (for the cross-check).
fn run_loops<'a, M: Model>(
    args: &Args,
    controller: &M,
    plants: &[(&'a str, M)],
    spec: &LoopSpec,
    csv: &mut String,
) -> Result<Vec<(&'a str, Vec<Row>)>, MasterError> {
    let steps = (args.trial_length / DT).round() as usize * args.trials;
    let mut ismc_loops = Vec::new();
    for (plant_name, plant) in plants {
        for (method, method_name) in METHODS {
            let pair = Pair { controller, plant, spec, trial_length: args.trial_length, method };
            let rows = pair.closed_loop(steps).map_err(|e| MasterError::Loop {
                plant: (*plant_name).to_owned(),
                method: method_name,
                source: Box::new(e),
            })?;
            for (n, r) in rows.iter().enumerate() {
                write!(csv, "{plant_name},{method_name},{n},{}", r.trial).expect("writing to a String");
                for v in r.x.iter().chain(&r.outputs[..spec.recorded]) {
                    write!(csv, ",{v:e}").expect("writing to a String");
                }
                csv.push('\n');
            }
            eprintln!(
                "{} {plant_name} {method_name}: {steps} steps, FMU states restored and deserialised at step {}",
                args.standard.version(),
                steps / 2
            );
            if method == 1 {
                ismc_loops.push((*plant_name, rows));
            }
        }
    }
    Ok(ismc_loops)
}

/// The result file's header: the plant's state columns, then the recorded outputs (the torques first).
fn csv_header(spec: &LoopSpec) -> String {
    let columns = spec.plant_state.iter().chain(&spec.controller_outputs[..spec.recorded]);
    let mut header = String::from("plant,method,step,trial");
    for c in columns {
        header.push(',');
        header.push_str(c);
    }
    header.push('\n');
    header
}

/// One standard's run: the two-link loops of `--fmu-dir` or the arm's of `--arm`.
fn run_standard<M: Model>(args: &Args, import: impl Fn(&Path) -> Result<M, MasterError>) -> Result<(), MasterError> {
    let mut csv;
    if let Some((controller_path, plant_path)) = &args.arm {
        let controller = import(controller_path)?;
        let plant_name = plant_path.file_stem().and_then(|s| s.to_str()).unwrap_or("plant").to_owned();
        let plants = [(plant_name.as_str(), import(plant_path)?)];
        let spec = arm_spec(&controller)?;
        csv = csv_header(&spec);
        run_loops(args, &controller, &plants, &spec, &mut csv)?;
    } else {
        let folder = args.standard.folder(&args.fmu_dir);
        let fmu = |name: &str| folder.join(format!("{name}.fmu"));
        let controller = import(&fmu("fosmc_controller"))?;
        let plants = PLANTS.map(|name| import(&fmu(name)).map(|plant| (name, plant)));
        let plants = plants.into_iter().collect::<Result<Vec<_>, _>>()?;
        let spec = two_link_spec();
        csv = csv_header(&spec);
        let ismc_loops = run_loops(args, &controller, &plants, &spec, &mut csv)?;
        if let Some(dir) = &args.cross_check {
            write_cross_check(dir, &folder, args.standard, &ismc_loops)?;
        }
    }
    std::fs::write(&args.out, csv).map_err(|source| MasterError::Write { path: args.out.clone(), source })
}

/// The FMI Cross-Check's experiment: the FMUs' defaults (the controller's method 1 = ismc, trial length
/// 5 s), the first second of the first trial at the sample time. fmpy runs a Co-Simulation FMU with the
/// default experiment's step doubled until the run has at most 1000 steps: 1 s keeps it at the sample
/// time (1 ms), so its run samples the controller as the loop did; 1000 input rows are also the most the
/// cross-check takes without a warning.
const CROSS_CHECK_STOP: f64 = 1.0;
/// The FMUs' default trial length (s), which the cross-check's loop must run with.
const DEFAULT_TRIAL_LENGTH: f64 = 5.0;
/// Every second sample into `_ref.csv` (2 ms: about 500 rows); `_in.csv` has every sample, so that an
/// importer replays the loop's inputs exactly.
const CROSS_CHECK_OUTPUT_EVERY: usize = 2;

/// Write one model's folder of the cross-check layout: the `.fmu`, `_in.csv`, `_ref.csv`, `_ref.opt`,
/// `ReadMe.txt`.
fn cross_check_model(
    folder: &Path,
    fmu: &Path,
    model: &str,
    inputs: &str,
    reference: &str,
    readme: &str,
) -> Result<(), MasterError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| MasterError::Write { path, source }
    };
    std::fs::create_dir_all(folder).map_err(io(folder))?;
    let copy = folder.join(format!("{model}.fmu"));
    std::fs::copy(fmu, &copy).map_err(|source| MasterError::Copy {
        from: fmu.to_path_buf(),
        to: copy.clone(),
        source,
    })?;
    let opt = format!("StartTime, 0.0\nStopTime, {CROSS_CHECK_STOP:?}\nStepSize, {DT:?}\nRelTol, 1e-6\n");
    for (suffix, text) in [("_in.csv", inputs), ("_ref.csv", reference), ("_ref.opt", opt.as_str())] {
        let path = folder.join(format!("{model}{suffix}"));
        std::fs::write(&path, text).map_err(io(&path))?;
    }
    let path = folder.join("ReadMe.txt");
    std::fs::write(&path, readme).map_err(io(&path))
}

/// The FMI Cross-Check layout of this platform and `standard` under `dir` (`fmus/<2.0|3.0>/cs/<platform>/
/// fosmc/<version>/<model>/`), from the ismc loops' first trial: the controller with the inputs of its loop
/// with the Rust plant, each plant with the torques of its loop.
fn write_cross_check(
    dir: &Path,
    fmu_dir: &Path,
    standard: Standard,
    loops: &[(&str, Vec<Row>)],
) -> Result<(), MasterError> {
    let platform = if cfg!(windows) { "win64" } else { "linux64" };
    let steps = (CROSS_CHECK_STOP / DT).round() as usize;
    let time = |n: usize| n as f64 * DT;
    let first_trial = |plant: &'static str| -> Result<&[Row], MasterError> {
        let rows = &loops.iter().find(|(p, _)| *p == plant).ok_or(MasterError::NoIsmcLoop(plant))?.1;
        rows.get(..steps).ok_or(MasterError::ShortRun { needed: steps, has: rows.len() })
    };
    let version = env!("CARGO_PKG_VERSION");
    let fmi = standard.version();
    let mut models = Vec::new();
    // _in.csv: one row per communication point t_0 … t_{n-1}; the last holds over the last step (an importer
    // holds an input after its last row).

    let rows = first_trial("fosmc_plant")?;
    // The external reference inputs (qd1 … ddqd2) stay at their start values, 0: the default reference
    // (the sine) ignores them. The validator asks for every input in _in.csv, every output in _ref.csv.
    let mut inputs = String::from("time,q1,q2,dq1,dq2,qd1,qd2,dqd1,dqd2,ddqd1,ddqd2\n");
    let external_zero = ",0,0,0,0,0,0";
    for (n, r) in rows.iter().enumerate() {
        let [q1, q2, dq1, dq2] = r.x_before[..] else { unreachable!("the two-link state has four values") };
        writeln!(inputs, "{:?},{q1:e},{q2:e},{dq1:e},{dq2:e}{external_zero}", time(n)).expect("writing to a String");
    }
    let mut reference = format!("time,{},trial\n", CONTROLLER_OUTPUTS.join(","));
    for (n, r) in rows.iter().enumerate().step_by(CROSS_CHECK_OUTPUT_EVERY) {
        let values: Vec<String> = r.outputs.iter().map(|v| format!("{v:e}")).collect();
        writeln!(reference, "{:?},{},{}", time(n), values.join(","), r.trial).expect("writing to a String");
    }
    models.push(("fosmc_controller", inputs, reference, "the controller (method 1 = ismc, its default) of the loop with fosmc_plant: _in.csv holds the plant's state at every sample, _ref.csv all its outputs (torques, errors, surfaces, RBF estimates, trial)"));

    for plant in PLANTS {
        let rows = first_trial(plant)?;
        // The MuJoCo plant's external joint forces stay at their start values, 0.
        let (header, external_zero) = if plant == "fosmc_mujoco" {
            ("time,tau1,tau2,qfrc_shoulder,qfrc_elbow\n", ",0,0")
        } else {
            ("time,tau1,tau2\n", "")
        };
        let mut inputs = String::from(header);
        for (n, r) in rows.iter().enumerate() {
            let (tau1, tau2) = (r.outputs[0], r.outputs[1]);
            writeln!(inputs, "{:?},{tau1:e},{tau2:e}{external_zero}", time(n)).expect("writing to a String");
        }
        let mut reference = String::from("time,q1,q2,dq1,dq2\n");
        for (n, r) in rows.iter().enumerate().step_by(CROSS_CHECK_OUTPUT_EVERY) {
            let [q1, q2, dq1, dq2] = r.x_before[..] else { unreachable!("the two-link state has four values") };
            writeln!(reference, "{:?},{q1:e},{q2:e},{dq1:e},{dq2:e}", time(n)).expect("writing to a String");
        }
        let [q1, q2, dq1, dq2] = rows[steps - 1].x[..] else { unreachable!("the two-link state has four values") };
        writeln!(reference, "{:?},{q1:e},{q2:e},{dq1:e},{dq2:e}", time(steps)).expect("writing to a String");
        models.push((plant, inputs, reference, "the plant driven by the controller (ismc) in closed loop: _in.csv holds the torque of every sample (held over it), _ref.csv the joint angles and rates"));
    }

    for (model, inputs, reference, what) in &models {
        let readme = format!(
            "{model} {version} (fosmc), FMI {fmi} Co-Simulation, {platform}.\n\n\
             Experiment: the FMU's default parameters, 0 to {CROSS_CHECK_STOP} s (the first second of the first trial) with a \
             communication step of {DT} s (fmpy's default for a run of at most 1000 steps). This is {what}. _in.csv has every communication point; _ref.csv one row every {} s. Written by \
             fmu-test-master (fosmc's fmu/test-master) from its Gauss-Seidel run of the closed loop with this platform's \
             binaries of these FMI {fmi} FMUs, through the FMI {fmi} C ABI.\n",
            CROSS_CHECK_OUTPUT_EVERY as f64 * DT
        );
        let folder = dir.join("fmus").join(fmi).join("cs").join(platform).join("fosmc").join(version).join(model);
        cross_check_model(&folder, &fmu_dir.join(format!("{model}.fmu")), model, inputs, reference, &readme)?;
    }
    Ok(())
}

struct Args {
    fmu_dir: PathBuf,
    arm: Option<(PathBuf, PathBuf)>,
    out: PathBuf,
    standard: Standard,
    trial_length: f64,
    trials: usize,
    cross_check: Option<PathBuf>,
}

const USAGE: &str = "usage: fmu-test-master (--fmu-dir DIR | --arm CONTROLLER.fmu PLANT.fmu) --out FILE [--fmi 2|3] \
                     [--trial-length SECONDS] [--trials N] [--cross-check DIR]";

fn parse_args() -> Result<Args, ArgsError> {
    let (mut fmu_dir, mut arm, mut out, mut cross_check) = (None, None, None, None);
    let (mut standard, mut trial_length, mut trials) = (Standard::Fmi2, 5.0, 2);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value =
            |what: &'static str| args.next().ok_or_else(|| ArgsError::MissingValue { flag: arg.clone(), what });
        match arg.as_str() {
            "--fmu-dir" => fmu_dir = Some(PathBuf::from(value("a folder")?)),
            "--arm" => {
                let controller = PathBuf::from(value("the controller FMU and the plant FMU")?);
                arm = Some((controller, PathBuf::from(value("the controller FMU and the plant FMU")?)));
            }
            "--out" => out = Some(PathBuf::from(value("a file")?)),
            "--cross-check" => cross_check = Some(PathBuf::from(value("a folder")?)),
            "--fmi" => {
                let v = value("a version")?;
                standard = match v.as_str() {
                    "2" => Standard::Fmi2,
                    "3" => Standard::Fmi3,
                    _ => return Err(ArgsError::BadValue { flag: "--fmi", value: v, expected: "2 or 3".into() }),
                };
            }
            "--trial-length" => {
                let v = value("a number of seconds")?;
                trial_length = v.parse().ok().filter(|t: &f64| t.is_finite() && *t >= 10.0 * DT).ok_or_else(|| {
                    ArgsError::BadValue {
                        flag: "--trial-length",
                        value: v.clone(),
                        expected: format!("a number of seconds, at least ten samples ({})", 10.0 * DT),
                    }
                })?;
            }
            "--trials" => {
                let v = value("a count")?;
                trials = v.parse().ok().filter(|n| (1..=100).contains(n)).ok_or_else(|| ArgsError::BadValue {
                    flag: "--trials",
                    value: v.clone(),
                    expected: "a whole number from 1 to 100".into(),
                })?;
            }
            "-h" | "--help" => return Err(ArgsError::Help),
            other => return Err(ArgsError::Unknown(other.to_owned())),
        }
    }
    if cross_check.is_some() {
        if arm.is_some() {
            return Err(ArgsError::CrossCheckWithArm);
        }
        // The cross-check's FMUs run with their defaults: the loop must be the defaults' (a 5 s trial).
        if trial_length != DEFAULT_TRIAL_LENGTH {
            return Err(ArgsError::CrossCheckTrialLength { given: trial_length });
        }
    }
    let fmu_dir = match (fmu_dir, &arm) {
        (Some(dir), _) => dir,
        // With --arm the FMUs are named; no folder is read.
        (None, Some(_)) => PathBuf::new(),
        (None, None) => return Err(ArgsError::Required("--fmu-dir (or --arm)")),
    };
    Ok(Args {
        fmu_dir,
        arm,
        out: out.ok_or(ArgsError::Required("--out"))?,
        standard,
        trial_length,
        trials,
        cross_check,
    })
}

fn run() -> Result<(), MasterError> {
    let args = parse_args()?;
    log::set_logger(&StderrLog)?;
    log::set_max_level(log::LevelFilter::Warn);
    match args.standard {
        Standard::Fmi2 => run_standard(&args, import_fmi2),
        Standard::Fmi3 => run_standard(&args, Fmi3Import::from_path),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-test-master: {e}");
            ExitCode::FAILURE
        }
    }
}
