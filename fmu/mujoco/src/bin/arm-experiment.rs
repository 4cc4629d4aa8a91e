//! `arm-experiment`: the six methods on an MJCF arm, natively (the n-joint controller with MuJoCo's
//! inverse dynamics as nominal model, against MuJoCo's `mj_step` of the arm), into `metrics.csv` and
//! `tables.md`.
//!
//! ```text
//! arm-experiment [--config FILE.toml] [--mjcf ARM.xml] [--nominal NOMINAL.xml] [--method ismc,rism,...]
//!                [--trials N] [--model-scale RHO] [--disturbance-amplitude F] [--out DIR] [--print-max-e]
//! ```
//!
//! Flags override the file. `--print-max-e` prints, instead of writing files, the worst joint's max|e| of
//! every trial of the (first) method, one per line, in full precision (the FMU tests compare with it).

use std::path::PathBuf;
use std::process::ExitCode;

use fosmc::Method;
use fosmc_mujoco_fmu::experiment::{run, write_outputs, ArmExperimentConfig};

const USAGE: &str = "usage: arm-experiment [--config FILE] [--mjcf FILE] [--nominal FILE] [--method LIST] [--trials N] \
                     [--model-scale RHO] [--disturbance-amplitude F] [--out DIR] [--print-max-e]";

fn run_cli() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut config = ArmExperimentConfig::default();
    if let Some(i) = args.iter().position(|a| a == "--config") {
        let path = args.get(i + 1).ok_or("--config needs a file")?;
        config = ArmExperimentConfig::from_toml_file(&PathBuf::from(path))?;
    }
    let mut out = PathBuf::from("results/arm");
    let mut print_max_e = false;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = |what: &str| it.next().cloned().ok_or_else(|| format!("{arg} needs {what}"));
        let number = |v: String, name: &str| v.parse::<f64>().map_err(|_| format!("invalid value for `{name}`: {v} (expected a number)"));
        match arg.as_str() {
            "--config" => {
                value("a file")?;
            }
            "--mjcf" => config.mjcf = value("an MJCF file")?.into(),
            "--nominal" => config.nominal = Some(value("an MJCF file")?.into()),
            "--method" => config.methods = value("a list")?.split(',').map(|m| m.parse::<Method>().map_err(|e| e.to_string())).collect::<Result<_, _>>()?,
            "--trials" => {
                let v = value("a number")?;
                config.trials = v.parse().map_err(|_| format!("invalid value for `trials`: {v} (expected an integer >= 1)"))?;
            }
            "--model-scale" => config.model_scale = number(value("a number")?, "model_scale")?,
            "--disturbance-amplitude" => config.disturbance.amplitude = number(value("a number")?, "disturbance.amplitude")?,
            "--out" => out = value("a folder")?.into(),
            "--print-max-e" => print_max_e = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        }
    }
    let cmp = run(&config)?;
    if print_max_e {
        if let Some(r) = cmp.runs.first() {
            for v in r.worst(|m| m.max_abs_e) {
                println!("{v:?}");
            }
        }
        return Ok(());
    }
    for path in write_outputs(&cmp, &out)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run_cli() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("arm-experiment: {e}");
            ExitCode::FAILURE
        }
    }
}
