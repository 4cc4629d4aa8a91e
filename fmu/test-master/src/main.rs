//! `fmu-test-master`: a co-simulation master over the FMUs' FMI 2.0 C ABI, through the `fmi` crate as the
//! FMUs' Rust tests import them. The same source is built for Linux and for Windows
//! (`x86_64-pc-windows-gnu`, run under Wine): run on each, it loads that platform's binaries of the same
//! `.fmu` files, and the two result files are compared (`tests/test_win64.py`).
//!
//! ```text
//! fmu-test-master --fmu-dir target/fmu --out results.csv [--trial-length 5] [--trials 2] [--cross-check target/cross-check]
//! ```
//!
//! For each plant FMU (`fosmc_plant.fmu`, the Rust arm; `fosmc_mujoco.fmu`, MuJoCo) and each of the six
//! methods of `fosmc_controller.fmu`: instantiate both, initialize, run the Gauss–Seidel loop of the
//! SPEC (plant outputs → controller inputs, controller step, torques → plant inputs, plant step) for the
//! given trials; halfway through, save both FMU states (`fmi2GetFMUstate`) and their serialised bytes;
//! after the run, restore the saved states and run the second half again, then deserialise the bytes into
//! fresh instances and run it once more. Both replays must give the first run's second half bit for bit
//! (on one platform the same binary runs the same operations), else the master fails. Every instance is
//! terminated and freed. The file written holds every step of the first run:
//! `plant,method,step,trial,q1,q2,dq1,dq2,tau1,tau2` (values as Rust's shortest round-trip decimal).
//! With `--cross-check DIR` it also writes this platform's part of the FMI Cross-Check layout from the
//! ismc loops' first trial (`write_cross_check`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};

/// The controller's `method` values, 1 = ismc … 6 = rfismsc (its variable table).
const METHODS: [(i32, &str); 6] = [(1, "ismc"), (2, "rism"), (3, "fism"), (4, "rfism"), (5, "fismsc"), (6, "rfismsc")];

/// The plant FMUs the controller drives, by file name.
const PLANTS: [&str; 2] = ["fosmc_plant", "fosmc_mujoco"];

/// The sample time the loop runs at: the controller's `sample_time` and the plant's `step_size` default.
const DT: f64 = 1e-3;

/// Print the FMUs' error and warning messages (the `fmi` crate forwards the FMU's logger to `log`).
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

/// The controller's Real outputs, in this order (its `trial`, an Integer, is read apart).
const CONTROLLER_OUTPUTS: [&str; 10] = ["tau1", "tau2", "e1", "e2", "de1", "de2", "s1", "s2", "f_hat1", "f_hat2"];

/// One step of the closed loop: the plant's state before it (the controller's inputs), the controller's
/// outputs ([`CONTROLLER_OUTPUTS`]: the torque held over the step first) and the plant's state after it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    trial: i32,
    x_before: [f64; 4],
    outputs: [f64; 10],
    x: [f64; 4],
}

impl Row {
    fn tau(&self) -> [f64; 2] {
        [self.outputs[0], self.outputs[1]]
    }
}

/// The two imported FMUs of one loop and the value references the master exchanges.
struct Pair<'a> {
    controller: &'a Fmi2Import,
    plant: &'a Fmi2Import,
    trial_length: f64,
    method: i32,
}

fn vr(import: &Fmi2Import, name: &str) -> Result<u32, String> {
    import
        .model_description()
        .model_variable_by_name(name)
        .map(|v| v.value_reference)
        .map_err(|_| format!("{}: no variable `{name}`", import.model_description().model_name))
}

fn vrs(import: &Fmi2Import, names: &[&str]) -> Result<Vec<u32>, String> {
    names.iter().map(|n| vr(import, n)).collect()
}

/// `what` failed with the FMI status `e`.
fn failed<E: std::fmt::Debug>(what: &str) -> impl Fn(E) -> String + '_ {
    move |e| format!("{what}: {e:?}")
}

impl Pair<'_> {
    /// Both instances (named after `tag`), their parameters set, initialised at t = 0.
    fn start(&self, tag: &str) -> Result<(InstanceCS, InstanceCS), String> {
        let mut c = self
            .controller
            .instantiate_cs(&format!("controller-{tag}"), false, false)
            .map_err(failed("fmi2Instantiate controller"))?;
        c.set_integer(&[vr(self.controller, "method")?], &[self.method]).map_err(failed("controller method"))?;
        c.set_real(&[vr(self.controller, "trial_length")?], &[self.trial_length])
            .map_err(failed("controller trial_length"))?;
        FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None)
            .map_err(failed("controller setup + enter initialization"))?;
        FmiInstance::exit_initialization_mode(&mut c).map_err(failed("controller exit initialization"))?;
        let mut p = self
            .plant
            .instantiate_cs(&format!("plant-{tag}"), false, false)
            .map_err(failed("fmi2Instantiate plant"))?;
        p.set_real(&[vr(self.plant, "trial_length")?], &[self.trial_length]).map_err(failed("plant trial_length"))?;
        FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None)
            .map_err(failed("plant setup + enter initialization"))?;
        FmiInstance::exit_initialization_mode(&mut p).map_err(failed("plant exit initialization"))?;
        Ok((c, p))
    }

    /// Steps `from..to` of the loop (step n runs `[n·dt, (n+1)·dt)`).
    fn run(&self, c: &mut InstanceCS, p: &mut InstanceCS, from: usize, to: usize) -> Result<Vec<Row>, String> {
        let x_vr = vrs(self.plant, &["q1", "q2", "dq1", "dq2"])?;
        let m_vr = vrs(self.controller, &["q1", "q2", "dq1", "dq2"])?;
        let out_vr = vrs(self.controller, &CONTROLLER_OUTPUTS)?;
        let trial_vr = [vr(self.controller, "trial")?];
        let tau_in = vrs(self.plant, &["tau1", "tau2"])?;
        let (mut x_before, mut x, mut outputs, mut trial) = ([0.0; 4], [0.0; 4], [0.0; 10], [0]);
        let mut rows = Vec::with_capacity(to - from);
        for n in from..to {
            let t = n as f64 * DT;
            let at = |what: &str| format!("step {n}: {what}");
            p.get_real(&x_vr, &mut x_before).map_err(failed(&at("plant outputs")))?;
            c.set_real(&m_vr, &x_before).map_err(failed(&at("controller inputs")))?;
            c.do_step(t, DT, true).map_err(failed(&at("controller fmi2DoStep")))?;
            c.get_real(&out_vr, &mut outputs).map_err(failed(&at("controller outputs")))?;
            c.get_integer(&trial_vr, &mut trial).map_err(failed(&at("controller trial")))?;
            p.set_real(&tau_in, &outputs[..2]).map_err(failed(&at("plant inputs")))?;
            p.do_step(t, DT, true).map_err(failed(&at("plant fmi2DoStep")))?;
            p.get_real(&x_vr, &mut x).map_err(failed(&at("plant outputs after the step")))?;
            rows.push(Row { trial: trial[0], x_before, outputs, x });
        }
        Ok(rows)
    }
}

/// Terminate and free (drop) both instances.
fn finish(mut c: InstanceCS, mut p: InstanceCS) -> Result<(), String> {
    FmiInstance::terminate(&mut c).map_err(failed("controller fmi2Terminate"))?;
    FmiInstance::terminate(&mut p).map_err(failed("plant fmi2Terminate"))?;
    Ok(())
}

/// The first run of one loop, after both replays from the saved states matched it.
fn closed_loop(pair: &Pair<'_>, steps: usize) -> Result<Vec<Row>, String> {
    let half = steps / 2;
    let (mut c, mut p) = pair.start("run")?;
    let mut rows = pair.run(&mut c, &mut p, 0, half)?;
    let (cs, ps) = (
        c.get_fmu_state().map_err(failed("controller fmi2GetFMUstate"))?,
        p.get_fmu_state().map_err(failed("plant fmi2GetFMUstate"))?,
    );
    let c_bytes = c.serialize_fmu_state(&cs).map_err(failed("controller fmi2SerializeFMUstate"))?;
    let p_bytes = p.serialize_fmu_state(&ps).map_err(failed("plant fmi2SerializeFMUstate"))?;
    let tail = pair.run(&mut c, &mut p, half, steps)?;

    c.set_fmu_state(&cs).ok().map_err(failed("controller fmi2SetFMUstate"))?;
    p.set_fmu_state(&ps).ok().map_err(failed("plant fmi2SetFMUstate"))?;
    if pair.run(&mut c, &mut p, half, steps)? != tail {
        return Err(format!(
            "restored with fmi2SetFMUstate at step {half}, the loop ran otherwise than the first time"
        ));
    }
    finish(c, p)?;

    let (mut c, mut p) = pair.start("deserialized")?;
    let cs = c.deserialize_fmu_state(&c_bytes).map_err(failed("controller fmi2DeSerializeFMUstate"))?;
    let ps = p.deserialize_fmu_state(&p_bytes).map_err(failed("plant fmi2DeSerializeFMUstate"))?;
    c.set_fmu_state(&cs).ok().map_err(failed("controller fmi2SetFMUstate (deserialised)"))?;
    p.set_fmu_state(&ps).ok().map_err(failed("plant fmi2SetFMUstate (deserialised)"))?;
    if pair.run(&mut c, &mut p, half, steps)? != tail {
        return Err(format!(
            "fresh instances given the serialised states of step {half} ran otherwise than the first run"
        ));
    }
    finish(c, p)?;
    rows.extend(tail);
    Ok(rows)
}

/// Import `<dir>/<name>.fmu` after putting its platform's binaries folder on the DLL search path.
fn import(dir: &Path, name: &str) -> Result<Fmi2Import, String> {
    let path = dir.join(format!("{name}.fmu"));
    let import: Fmi2Import = fmi::import::from_path(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    if cfg!(windows) {
        // A library an FMU's model library imports (the MuJoCo FMUs' mujoco.dll) lies beside it; Windows
        // looks for it on the DLL search path, which PATH ends: an importer has that folder searched (fmpy
        // loads the model library from inside it, with ctypes searching the library's folder); this one
        // puts it on PATH before the `fmi` crate loads the model library (at instantiation).
        let binaries = import.archive_path().join("binaries").join("win64");
        let path = std::env::var_os("PATH").unwrap_or_default();
        let joined = std::env::join_paths(std::iter::once(binaries).chain(std::env::split_paths(&path)))
            .map_err(|e| format!("PATH: {e}"))?;
        std::env::set_var("PATH", joined);
    }
    Ok(import)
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
) -> Result<(), String> {
    let io = |p: &Path, e: std::io::Error| format!("cannot write {}: {e}", p.display());
    std::fs::create_dir_all(folder).map_err(|e| io(folder, e))?;
    let copy = folder.join(format!("{model}.fmu"));
    std::fs::copy(fmu, &copy).map_err(|e| format!("cannot copy {} to {}: {e}", fmu.display(), copy.display()))?;
    let opt = format!("StartTime, 0.0\nStopTime, {CROSS_CHECK_STOP:?}\nStepSize, {DT:?}\nRelTol, 1e-6\n");
    for (suffix, text) in [("_in.csv", inputs), ("_ref.csv", reference), ("_ref.opt", opt.as_str())] {
        let path = folder.join(format!("{model}{suffix}"));
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
    }
    let path = folder.join("ReadMe.txt");
    std::fs::write(&path, readme).map_err(|e| io(&path, e))
}

/// The FMI Cross-Check layout of this platform under `dir` (`fmus/<2.0|3.0>/cs/<platform>/fosmc/<version>/
/// <model>/`), from the ismc loops' first trial: the controller with the inputs of its loop with the Rust
/// plant, each plant with the torques of its loop.
fn write_cross_check(dir: &Path, fmu_dir: &Path, loops: &[(&str, Vec<Row>)]) -> Result<(), String> {
    let platform = if cfg!(windows) { "win64" } else { "linux64" };
    let steps = (CROSS_CHECK_STOP / DT).round() as usize;
    let time = |n: usize| n as f64 * DT;
    let first_trial = |plant: &str| -> Result<&[Row], String> {
        let rows = &loops.iter().find(|(p, _)| *p == plant).ok_or_else(|| format!("no ismc loop with {plant}"))?.1;
        rows.get(..steps).ok_or_else(|| format!("the cross-check needs {steps} steps, the run has {}", rows.len()))
    };
    let version = env!("CARGO_PKG_VERSION");
    let mut models = Vec::new();
    // _in.csv: one row per communication point t_0 … t_{n-1}; the last holds over the last step (an importer
    // holds an input after its last row).

    let rows = first_trial("fosmc_plant")?;
    // The external reference inputs (qd1 … ddqd2) stay at their start values, 0: the default reference
    // (the sine) ignores them. The validator asks for every input in _in.csv, every output in _ref.csv.
    let mut inputs = String::from("time,q1,q2,dq1,dq2,qd1,qd2,dqd1,dqd2,ddqd1,ddqd2\n");
    let external_zero = ",0,0,0,0,0,0";
    for (n, r) in rows.iter().enumerate() {
        let [q1, q2, dq1, dq2] = r.x_before;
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
            let [tau1, tau2] = r.tau();
            writeln!(inputs, "{:?},{tau1:e},{tau2:e}{external_zero}", time(n)).expect("writing to a String");
        }
        let mut reference = String::from("time,q1,q2,dq1,dq2\n");
        for (n, r) in rows.iter().enumerate().step_by(CROSS_CHECK_OUTPUT_EVERY) {
            let [q1, q2, dq1, dq2] = r.x_before;
            writeln!(reference, "{:?},{q1:e},{q2:e},{dq1:e},{dq2:e}", time(n)).expect("writing to a String");
        }
        let [q1, q2, dq1, dq2] = rows[steps - 1].x;
        writeln!(reference, "{:?},{q1:e},{q2:e},{dq1:e},{dq2:e}", time(steps)).expect("writing to a String");
        models.push((plant, inputs, reference, "the plant driven by the controller (ismc) in closed loop: _in.csv holds the torque of every sample (held over it), _ref.csv the joint angles and rates"));
    }

    for (model, inputs, reference, what) in &models {
        let readme = format!(
            "{model} {version} (fosmc), FMI Co-Simulation, {platform}.\n\n\
             Experiment: the FMU's default parameters, 0 to {CROSS_CHECK_STOP} s (the first second of the first trial) with a \
             communication step of {DT} s (fmpy's default for a run of at most 1000 steps). This is {what}. _in.csv has every communication point; _ref.csv one row every {} s. Written by \
             fmu-test-master (fosmc's fmu/test-master) from its Gauss-Seidel run of the closed loop with this platform's \
             binaries of the FMUs, through the FMI 2.0 C ABI. The FMI 3.0 archive carries the same library; the reference \
             beside it is that of the FMI 2.0 run.\n",
            CROSS_CHECK_OUTPUT_EVERY as f64 * DT
        );
        for (fmi, source) in
            [("2.0", fmu_dir.join(format!("{model}.fmu"))), ("3.0", fmu_dir.join("fmi3").join(format!("{model}.fmu")))]
        {
            let folder = dir.join("fmus").join(fmi).join("cs").join(platform).join("fosmc").join(version).join(model);
            cross_check_model(&folder, &source, model, inputs, reference, &readme)?;
        }
    }
    Ok(())
}

struct Args {
    fmu_dir: PathBuf,
    out: PathBuf,
    trial_length: f64,
    trials: usize,
    cross_check: Option<PathBuf>,
}

const USAGE: &str =
    "usage: fmu-test-master --fmu-dir DIR --out FILE [--trial-length SECONDS] [--trials N] [--cross-check DIR]";

fn parse_args() -> Result<Args, String> {
    let (mut fmu_dir, mut out, mut trial_length, mut trials, mut cross_check) = (None, None, 5.0, 2, None);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |what: &str| args.next().ok_or_else(|| format!("{arg} needs {what}\n{USAGE}"));
        match arg.as_str() {
            "--fmu-dir" => fmu_dir = Some(PathBuf::from(value("a folder")?)),
            "--out" => out = Some(PathBuf::from(value("a file")?)),
            "--cross-check" => cross_check = Some(PathBuf::from(value("a folder")?)),
            "--trial-length" => {
                let v = value("a number of seconds")?;
                trial_length = v.parse().ok().filter(|t: &f64| t.is_finite() && *t >= 10.0 * DT).ok_or_else(|| {
                    format!("--trial-length `{v}`: expected a number of seconds, at least ten samples ({})", 10.0 * DT)
                })?;
            }
            "--trials" => {
                let v = value("a count")?;
                trials = v
                    .parse()
                    .ok()
                    .filter(|n| (1..=100).contains(n))
                    .ok_or_else(|| format!("--trials `{v}`: expected a whole number from 1 to 100"))?;
            }
            "-h" | "--help" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        }
    }
    // The cross-check's FMUs run with their defaults: the loop must be the defaults' (a 5 s trial).
    if cross_check.is_some() && trial_length != DEFAULT_TRIAL_LENGTH {
        return Err(format!("--cross-check needs the FMUs' default trial length, --trial-length {DEFAULT_TRIAL_LENGTH} (given {trial_length})"));
    }
    Ok(Args {
        fmu_dir: fmu_dir.ok_or(format!("--fmu-dir is required\n{USAGE}"))?,
        out: out.ok_or(format!("--out is required\n{USAGE}"))?,
        trial_length,
        trials,
        cross_check,
    })
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    log::set_logger(&StderrLog).map_err(|e| e.to_string())?;
    log::set_max_level(log::LevelFilter::Warn);
    let steps = (args.trial_length / DT).round() as usize * args.trials;
    let controller = import(&args.fmu_dir, "fosmc_controller")?;
    let mut csv = String::from("plant,method,step,trial,q1,q2,dq1,dq2,tau1,tau2\n");
    let mut ismc_loops = Vec::new();
    for plant_name in PLANTS {
        let plant = import(&args.fmu_dir, plant_name)?;
        for (method, method_name) in METHODS {
            let pair = Pair { controller: &controller, plant: &plant, trial_length: args.trial_length, method };
            let rows = closed_loop(&pair, steps).map_err(|e| format!("{plant_name}, {method_name}: {e}"))?;
            for (n, r) in rows.iter().enumerate() {
                let [q1, q2, dq1, dq2] = r.x;
                let [tau1, tau2] = r.tau();
                writeln!(
                    csv,
                    "{plant_name},{method_name},{n},{},{q1:e},{q2:e},{dq1:e},{dq2:e},{tau1:e},{tau2:e}",
                    r.trial
                )
                .expect("writing to a String");
            }
            eprintln!(
                "{plant_name} {method_name}: {steps} steps, FMU states restored and deserialised at step {}",
                steps / 2
            );
            if method == 1 {
                ismc_loops.push((plant_name, rows));
            }
        }
    }
    std::fs::write(&args.out, csv).map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    if let Some(dir) = &args.cross_check {
        write_cross_check(dir, &args.fmu_dir, &ismc_loops)?;
    }
    Ok(())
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
