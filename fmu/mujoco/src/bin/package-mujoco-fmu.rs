//! `package-mujoco-fmu`: package an MJCF model into a MuJoCo FMU, or regenerate the MuJoCo FMU section of docs/mujoco.md.
//!
//! ```text
//! package-mujoco-fmu [--mjcf models/two_link_arm.xml] [--out target/fmu/fosmc_mujoco.fmu] [--plant-compat | --config configs/M.toml | --no-sizing]
//!                    [--fmi 2|3] [--lib PATH] [--mujoco-dir DIR] [--win64-lib DLL --win64-mujoco-dir DIR]
//! package-mujoco-fmu --controller --mjcf ARM.xml [--nominal NOMINAL.xml] [--joints a,b,c] [--out target/fmu/fosmc_arm_controller.fmu] [--fmi 2|3]
//!                    [--method M | --config configs/M.toml | --no-sizing]
//! package-mujoco-fmu --update-readme [docs/mujoco.md]
//! ```
//!
//! The model library (the cdylib of `fmu/mujoco/cdylib`) is found next to the executable unless `--lib` names it;
//! libmujoco and its licence texts in `--mujoco-dir` (default `MUJOCO_DYNAMIC_LINK_DIR`, which
//! `.cargo/config.toml` sets to `target/mujoco-lib`). With `--win64-lib` (the model library cross-compiled for
//! Windows) and `--win64-mujoco-dir` (the folder with `mujoco.dll`) the archive carries win64 beside linux64.
//!
//! The controller FMU's parameters start **sized to the arm** as `arm-experiment` sizes them, for the
//! method `--method` (default ismc; the sized pulse per joint, which the master applies, is printed);
//! `--config FILE` starts them from an `arm-experiment` configuration instead (the `configs/<method>.toml`
//! it writes: the FMU then reruns what it ran; the file's `mjcf`, `nominal` and `joints` unless the flags
//! give them); `--no-sizing` from the library's defaults (what `arm-experiment --no-sizing` runs).
//!
//! The plant FMU of an arm starts every trial where `arm-experiment` starts it (the controlled joints on the
//! reference at t = 0, the scene at its rest pose, at rest; `trial_length` the reference's): on the
//! defaults the reference sized to the arm (the same for every method), with `--no-sizing` the unsized one,
//! with `--config FILE` that file's. Packaged with the same choice, the controller and plant FMUs start
//! together. A model the arm controller cannot drive keeps the plant's own start (a note says why).

use std::path::PathBuf;
use std::process::ExitCode;

use fmu_glue::package::{find_cdylib, Standard};
use fosmc_mujoco::experiment::ArmExperimentConfig;
use fosmc_mujoco_fmu::package::{
    controller_start, package_controller_started, package_started, plant_start, update_readme_file, ControllerStart,
    Inputs, Win64Inputs, ARM_MJCF, LIB_NAME,
};

const USAGE: &str = "usage: package-mujoco-fmu [--mjcf FILE] [--out FILE] [--plant-compat | --config FILE.toml | --no-sizing] [--fmi 2|3] [--lib PATH] [--mujoco-dir DIR] [--win64-lib DLL --win64-mujoco-dir DIR]\n       \
                     package-mujoco-fmu --controller --mjcf ARM [--nominal NOMINAL] [--joints a,b,c] [--method M | --config FILE.toml | --no-sizing] [--out FILE] [--fmi 2|3] [--lib PATH] [--mujoco-dir DIR] [--win64-lib DLL --win64-mujoco-dir DIR]\n       \
                     package-mujoco-fmu --update-readme [docs/mujoco.md]";

fn run() -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot locate this executable: {e}"))?;
    let target = exe.parent().and_then(|p| p.parent()).map(PathBuf::from).unwrap_or_else(|| PathBuf::from("target"));
    let mut mjcf = None;
    let mut method = None;
    let mut config_file = None;
    let mut no_sizing = false;
    let mut out = None;
    let mut plant_compat = false;
    let mut controller = false;
    let mut nominal = None;
    let mut joints: Vec<String> = Vec::new();
    let mut lib = None;
    let mut mujoco_dir = std::env::var_os("MUJOCO_DYNAMIC_LINK_DIR").map(PathBuf::from);
    let mut standard = Standard::Fmi2;
    let mut win64_lib = None;
    let mut win64_mujoco_dir = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |what: &str| args.next().map(PathBuf::from).ok_or_else(|| format!("{arg} needs {what}"));
        match arg.as_str() {
            "--mjcf" => mjcf = Some(value("an MJCF file")?),
            "--method" => {
                let m = value("a method (ismc, rism, fism, rfism, fismsc, rfismsc)")?;
                method = Some(m.to_string_lossy().parse::<fosmc::Method>().map_err(|e| format!("--method: {e}"))?)
            }
            "--config" => config_file = Some(value("an arm-experiment configuration (.toml)")?),
            "--no-sizing" => no_sizing = true,
            "--out" => out = Some(value("an .fmu path")?),
            "--controller" => controller = true,
            "--nominal" => nominal = Some(value("a nominal MJCF file")?),
            "--joints" => {
                joints =
                    value("comma-separated joint names")?.to_string_lossy().split(',').map(str::to_string).collect()
            }
            "--lib" => lib = Some(value("a path")?),
            "--mujoco-dir" => mujoco_dir = Some(value("a folder")?),
            "--win64-lib" => win64_lib = Some(value("the Windows model library (.dll)")?),
            "--win64-mujoco-dir" => win64_mujoco_dir = Some(value("the folder with mujoco.dll")?),
            "--plant-compat" => plant_compat = true,
            "--fmi" => standard = Standard::parse(&value("2 or 3")?.to_string_lossy())?,
            "--update-readme" => {
                let path = args.next().map(PathBuf::from).unwrap_or_else(|| PathBuf::from("docs/mujoco.md"));
                update_readme_file(&path)?;
                println!("updated the MuJoCo FMU section of {}", path.display());
                return Ok(());
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        }
    }
    let library = lib.or_else(|| find_cdylib(&exe, LIB_NAME)).ok_or_else(|| {
        format!(
            "the FMU library is not next to {}: `cargo build --release -p fosmc-mujoco-fmu-cdylib`, or pass --lib",
            exe.display()
        )
    })?;
    let mujoco_dir =
        mujoco_dir.ok_or("no --mujoco-dir and no MUJOCO_DYNAMIC_LINK_DIR (run through cargo, or `make mujoco-lib`)")?;
    let inputs = Inputs { library, mujoco_dir };
    let win64 = match (win64_lib, win64_mujoco_dir) {
        (Some(library), Some(mujoco_dir)) => Some(Win64Inputs { library, mujoco_dir }),
        (None, None) => None,
        (Some(_), None) => return Err("--win64-lib needs --win64-mujoco-dir (the folder with mujoco.dll)".into()),
        (None, Some(_)) => return Err("--win64-mujoco-dir needs --win64-lib (the Windows model library)".into()),
    };
    // FMI 3.0 archives default to target/fmu/fmi3/, under the FMI 2.0 ones' names.
    let fmu_dir = match standard {
        Standard::Fmi2 => target.join("fmu"),
        Standard::Fmi3 => target.join("fmu").join("fmi3"),
    };
    let path = if controller {
        if plant_compat {
            return Err("--plant-compat is for the plant FMU, not --controller".into());
        }
        let choices = [method.is_some(), config_file.is_some(), no_sizing].iter().filter(|&&c| c).count();
        if choices > 1 {
            return Err("--method, --config and --no-sizing choose the start values: give one of them".into());
        }
        let start = match (&config_file, no_sizing) {
            (Some(file), _) => {
                let file = ArmExperimentConfig::from_toml_file(file)?;
                // The file's arm, nominal model and joints unless the flags name others.
                mjcf.get_or_insert_with(|| file.mjcf.clone());
                if nominal.is_none() {
                    nominal.clone_from(&file.nominal);
                }
                if joints.is_empty() {
                    joints.clone_from(&file.joints);
                }
                ControllerStart::File(Box::new(file))
            }
            (None, true) => ControllerStart::Configured,
            (None, false) => ControllerStart::Sized(method.unwrap_or(fosmc::Method::Ismc)),
        };
        let mjcf = mjcf.unwrap_or_else(|| PathBuf::from(ARM_MJCF));
        let values = controller_start(&mjcf, nominal.as_deref(), &joints, &start)?;
        if let Some((values, Some(pulse))) = &values {
            let amplitudes: Vec<String> = pulse.amplitude.iter().map(|a| format!("{a}")).collect();
            println!(
                "start values sized to the arm for {}; the master's disturbance pulse sized to it, per joint [N·m]: {}",
                values.controller.method,
                amplitudes.join(", ")
            );
        }
        let out = out.unwrap_or_else(|| fmu_dir.join("fosmc_arm_controller.fmu"));
        let values = values.map(|(v, _)| v);
        package_controller_started(
            standard,
            &mjcf,
            nominal.as_deref(),
            &joints,
            values.as_ref(),
            &inputs,
            win64.as_ref(),
            &out,
        )?
    } else {
        if nominal.is_some() || !joints.is_empty() {
            return Err("--nominal and --joints need --controller".into());
        }
        if method.is_some() {
            return Err("--method needs --controller: the plant starts on the same reference for every method".into());
        }
        if config_file.is_some() && no_sizing {
            return Err("--config and --no-sizing choose the plant's start: give one of them".into());
        }
        if plant_compat && (config_file.is_some() || no_sizing) {
            return Err("--config and --no-sizing are for an arm: --plant-compat starts the plant FMU's own way".into());
        }
        // Where arm-experiment starts each trial: on its defaults (sized), `--no-sizing`, or a file it wrote.
        let start = match (&config_file, no_sizing) {
            (Some(file), _) => {
                let file = ArmExperimentConfig::from_toml_file(file)?;
                mjcf.get_or_insert_with(|| file.mjcf.clone());
                Some(ControllerStart::File(Box::new(file)))
            }
            (None, true) => Some(ControllerStart::Configured),
            (None, false) => (!plant_compat).then_some(ControllerStart::Sized(fosmc::Method::Ismc)),
        };
        let mjcf = mjcf.unwrap_or_else(|| PathBuf::from(ARM_MJCF));
        // A model the arm controller cannot drive is still a plant: on the defaults it keeps the plant's own
        // start, and the packager says why once the plant is packaged.
        let (start, no_start) = match &start {
            None => (None, None),
            Some(s @ ControllerStart::Sized(_)) => match plant_start(&mjcf, s) {
                Ok(start) => (Some(start), None),
                Err(e) => (None, Some(e)),
            },
            Some(s) => (Some(plant_start(&mjcf, s)?), None),
        };
        let path = package_started(
            standard,
            &mjcf,
            plant_compat,
            start.as_ref(),
            &inputs,
            win64.as_ref(),
            &out.unwrap_or_else(|| fmu_dir.join("fosmc_mujoco.fmu")),
        )?;
        if let Some(e) = no_start {
            eprintln!(
                "package-mujoco-fmu: note: the plant FMU starts on the unsized default reference with trial_length 0, \
                 not where arm-experiment would start it: {e}"
            );
        }
        path
    };
    println!("{}", path.display());
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-mujoco-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
