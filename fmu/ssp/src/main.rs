//! `package-ssp`: the closed loop as one SSP 1.0 archive (default `target/fmu/fosmc_loop.ssp` from
//! `target/fmu/fosmc_controller.fmu` and `target/fmu/fosmc_mujoco.fmu`; `make ssp` builds both first).
//!
//! ```text
//! cargo run --release -p fosmc-ssp --bin package-ssp [-- --controller C.fmu --plant P.fmu --out LOOP.ssp --method rfismsc]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use fosmc::Method;

/// Package the controller FMU and a plant FMU into one SSP 1.0 archive.
#[derive(Parser, Debug)]
#[command(name = "package-ssp", version)]
struct Args {
    /// The controller FMU [default: target/fmu/fosmc_controller.fmu].
    #[arg(long, value_name = "FMU")]
    controller: Option<PathBuf>,
    /// The plant FMU (the plant FMU's variable names) [default: target/fmu/fosmc_mujoco.fmu].
    #[arg(long, value_name = "FMU")]
    plant: Option<PathBuf>,
    /// The archive to write [default: target/fmu/fosmc_loop.ssp].
    #[arg(long, value_name = "SSP")]
    out: Option<PathBuf>,
    /// The method SystemStructure.ssd binds (every method has its own variant `<method>.ssd` besides).
    #[arg(long, default_value = "ismc", value_parser = |s: &str| Method::from_name(s).map_err(|e| e.to_string()))]
    method: Method,
}

/// Why `package-ssp` wrote nothing.
#[derive(Debug, thiserror::Error)]
enum CliError {
    #[error("cannot locate this executable: {0}")]
    CurrentExe(std::io::Error),
    #[error(transparent)]
    Ssp(#[from] fosmc_ssp::SspError),
}

fn run(args: Args) -> Result<PathBuf, CliError> {
    let exe = std::env::current_exe().map_err(CliError::CurrentExe)?;
    // target/<profile>/package-ssp → target/fmu
    let fmu_dir = exe.parent().and_then(|p| p.parent()).map(|t| t.join("fmu")).unwrap_or_else(|| PathBuf::from("fmu"));
    let controller = args.controller.unwrap_or_else(|| fmu_dir.join("fosmc_controller.fmu"));
    let plant = args.plant.unwrap_or_else(|| fmu_dir.join("fosmc_mujoco.fmu"));
    let out = args.out.unwrap_or_else(|| fmu_dir.join("fosmc_loop.ssp"));
    fosmc_ssp::build_ssp(&controller, &plant, &out, args.method)?;
    Ok(out)
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(out) => {
            println!("{}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("package-ssp: {e}");
            ExitCode::FAILURE
        }
    }
}
