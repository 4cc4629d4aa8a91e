//! `fmu-test-master`: a co-simulation master over the FMUs' FMI 2.0 C ABI, through the `fmi` crate as the
//! FMUs' Rust tests import them. The same source is built for Linux and for Windows
//! (`x86_64-pc-windows-gnu`, run under Wine): run on each, it loads that platform's binaries of the same
//! `.fmu` files, and the two result files are compared (`tests/test_win64.py`).
//!
//! ```text
//! fmu-test-master --fmu-dir target/fmu --out results.csv [--trial-length 5] [--trials 2]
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

/// One step of the closed loop: the plant's state after it and the torque held over it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    trial: i32,
    x: [f64; 4],
    tau: [f64; 2],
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
        let mut c = self.controller.instantiate_cs(&format!("controller-{tag}"), false, false).map_err(failed("fmi2Instantiate controller"))?;
        c.set_integer(&[vr(self.controller, "method")?], &[self.method]).map_err(failed("controller method"))?;
        c.set_real(&[vr(self.controller, "trial_length")?], &[self.trial_length]).map_err(failed("controller trial_length"))?;
        FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).map_err(failed("controller setup + enter initialization"))?;
        FmiInstance::exit_initialization_mode(&mut c).map_err(failed("controller exit initialization"))?;
        let mut p = self.plant.instantiate_cs(&format!("plant-{tag}"), false, false).map_err(failed("fmi2Instantiate plant"))?;
        p.set_real(&[vr(self.plant, "trial_length")?], &[self.trial_length]).map_err(failed("plant trial_length"))?;
        FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).map_err(failed("plant setup + enter initialization"))?;
        FmiInstance::exit_initialization_mode(&mut p).map_err(failed("plant exit initialization"))?;
        Ok((c, p))
    }

    /// Steps `from..to` of the loop (step n runs `[n·dt, (n+1)·dt)`).
    fn run(&self, c: &mut InstanceCS, p: &mut InstanceCS, from: usize, to: usize) -> Result<Vec<Row>, String> {
        let x_vr = vrs(self.plant, &["q1", "q2", "dq1", "dq2"])?;
        let m_vr = vrs(self.controller, &["q1", "q2", "dq1", "dq2"])?;
        let tau_out = vrs(self.controller, &["tau1", "tau2"])?;
        let trial_vr = [vr(self.controller, "trial")?];
        let tau_in = vrs(self.plant, &["tau1", "tau2"])?;
        let (mut x, mut tau, mut trial) = ([0.0; 4], [0.0; 2], [0]);
        let mut rows = Vec::with_capacity(to - from);
        for n in from..to {
            let t = n as f64 * DT;
            let at = |what: &str| format!("step {n}: {what}");
            p.get_real(&x_vr, &mut x).map_err(failed(&at("plant outputs")))?;
            c.set_real(&m_vr, &x).map_err(failed(&at("controller inputs")))?;
            c.do_step(t, DT, true).map_err(failed(&at("controller fmi2DoStep")))?;
            c.get_real(&tau_out, &mut tau).map_err(failed(&at("controller torques")))?;
            c.get_integer(&trial_vr, &mut trial).map_err(failed(&at("controller trial")))?;
            p.set_real(&tau_in, &tau).map_err(failed(&at("plant inputs")))?;
            p.do_step(t, DT, true).map_err(failed(&at("plant fmi2DoStep")))?;
            p.get_real(&x_vr, &mut x).map_err(failed(&at("plant outputs after the step")))?;
            rows.push(Row { trial: trial[0], x, tau });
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
    let (cs, ps) = (c.get_fmu_state().map_err(failed("controller fmi2GetFMUstate"))?, p.get_fmu_state().map_err(failed("plant fmi2GetFMUstate"))?);
    let c_bytes = c.serialize_fmu_state(&cs).map_err(failed("controller fmi2SerializeFMUstate"))?;
    let p_bytes = p.serialize_fmu_state(&ps).map_err(failed("plant fmi2SerializeFMUstate"))?;
    let tail = pair.run(&mut c, &mut p, half, steps)?;

    c.set_fmu_state(&cs).ok().map_err(failed("controller fmi2SetFMUstate"))?;
    p.set_fmu_state(&ps).ok().map_err(failed("plant fmi2SetFMUstate"))?;
    if pair.run(&mut c, &mut p, half, steps)? != tail {
        return Err(format!("restored with fmi2SetFMUstate at step {half}, the loop ran otherwise than the first time"));
    }
    finish(c, p)?;

    let (mut c, mut p) = pair.start("deserialized")?;
    let cs = c.deserialize_fmu_state(&c_bytes).map_err(failed("controller fmi2DeSerializeFMUstate"))?;
    let ps = p.deserialize_fmu_state(&p_bytes).map_err(failed("plant fmi2DeSerializeFMUstate"))?;
    c.set_fmu_state(&cs).ok().map_err(failed("controller fmi2SetFMUstate (deserialised)"))?;
    p.set_fmu_state(&ps).ok().map_err(failed("plant fmi2SetFMUstate (deserialised)"))?;
    if pair.run(&mut c, &mut p, half, steps)? != tail {
        return Err(format!("fresh instances given the serialised states of step {half} ran otherwise than the first run"));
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
        // looks for it on the DLL search path, which PATH ends: an importer puts the binaries folder there
        // (as fmpy does) before loading the model library. The `fmi` crate loads it at instantiation.
        let binaries = import.archive_path().join("binaries").join("win64");
        let path = std::env::var_os("PATH").unwrap_or_default();
        let joined = std::env::join_paths(std::iter::once(binaries).chain(std::env::split_paths(&path))).map_err(|e| format!("PATH: {e}"))?;
        std::env::set_var("PATH", joined);
    }
    Ok(import)
}

struct Args {
    fmu_dir: PathBuf,
    out: PathBuf,
    trial_length: f64,
    trials: usize,
}

const USAGE: &str = "usage: fmu-test-master --fmu-dir DIR --out FILE [--trial-length SECONDS] [--trials N]";

fn parse_args() -> Result<Args, String> {
    let (mut fmu_dir, mut out, mut trial_length, mut trials) = (None, None, 5.0, 2);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |what: &str| args.next().ok_or_else(|| format!("{arg} needs {what}\n{USAGE}"));
        match arg.as_str() {
            "--fmu-dir" => fmu_dir = Some(PathBuf::from(value("a folder")?)),
            "--out" => out = Some(PathBuf::from(value("a file")?)),
            "--trial-length" => {
                let v = value("a number of seconds")?;
                trial_length = v.parse().ok().filter(|t: &f64| t.is_finite() && *t >= 10.0 * DT).ok_or_else(|| {
                    format!("--trial-length `{v}`: expected a number of seconds, at least ten samples ({})", 10.0 * DT)
                })?;
            }
            "--trials" => {
                let v = value("a count")?;
                trials = v.parse().ok().filter(|n| (1..=100).contains(n)).ok_or_else(|| format!("--trials `{v}`: expected a whole number from 1 to 100"))?;
            }
            "-h" | "--help" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        }
    }
    Ok(Args { fmu_dir: fmu_dir.ok_or(format!("--fmu-dir is required\n{USAGE}"))?, out: out.ok_or(format!("--out is required\n{USAGE}"))?, trial_length, trials })
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    log::set_logger(&StderrLog).map_err(|e| e.to_string())?;
    log::set_max_level(log::LevelFilter::Warn);
    let steps = (args.trial_length / DT).round() as usize * args.trials;
    let controller = import(&args.fmu_dir, "fosmc_controller")?;
    let mut csv = String::from("plant,method,step,trial,q1,q2,dq1,dq2,tau1,tau2\n");
    for plant_name in PLANTS {
        let plant = import(&args.fmu_dir, plant_name)?;
        for (method, method_name) in METHODS {
            let pair = Pair { controller: &controller, plant: &plant, trial_length: args.trial_length, method };
            let rows = closed_loop(&pair, steps).map_err(|e| format!("{plant_name}, {method_name}: {e}"))?;
            for (n, r) in rows.iter().enumerate() {
                let [q1, q2, dq1, dq2] = r.x;
                let [tau1, tau2] = r.tau;
                writeln!(csv, "{plant_name},{method_name},{n},{},{q1:e},{q2:e},{dq1:e},{dq2:e},{tau1:e},{tau2:e}", r.trial).expect("writing to a String");
            }
            eprintln!("{plant_name} {method_name}: {steps} steps, FMU states restored and deserialised at step {}", steps / 2);
        }
    }
    std::fs::write(&args.out, csv).map_err(|e| format!("cannot write {}: {e}", args.out.display()))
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
