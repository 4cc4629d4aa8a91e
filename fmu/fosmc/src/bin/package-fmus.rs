//! `package-fmus`: build `fosmc_controller.fmu` and `fosmc_plant.fmu` (default into `target/fmu/`, and
//! their FMI 3.0 versions into `target/fmu/fmi3/`), or regenerate the FMU section of docs/fmus.md.
//!
//! ```text
//! cargo run --release -p fosmc-fmu --bin package-fmus [-- --out DIR] [--lib PATH] [--win64-lib DLL]
//! cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme [docs/fmus.md]
//! ```
//!
//! The FMUs' shared library (`cargo build --release -p fosmc-fmu-cdylib`) is found next to the
//! executable (`target/release/libfosmc_fmu_cdylib.so`) unless `--lib` names it.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

use fmu_glue::package::Standard;
use fosmc_fmu::docs::update_readme;
use fosmc_fmu::package::{build_all_with, find_cdylib, fmi3_dir};

/// Build the controller and plant FMUs, or regenerate the FMU section of docs/fmus.md.
#[derive(Parser, Debug)]
#[command(name = "package-fmus", version)]
struct Args {
    /// Directory for the .fmu files, the FMI 3.0 ones in its fmi3/ [default: target/fmu next to this executable's profile directory].
    #[arg(long, value_name = "DIR", conflicts_with = "update_readme")]
    out: Option<PathBuf>,
    /// The FMU shared library to package [default: libfosmc_fmu_cdylib.so next to this executable].
    #[arg(long, value_name = "PATH", conflicts_with = "update_readme")]
    lib: Option<PathBuf>,
    /// The same library cross-compiled for Windows (`fosmc_fmu_cdylib.dll`), packaged into binaries/win64/
    /// (FMI 3.0: binaries/x86_64-windows/) beside this machine's [default: none, this machine's platform only].
    #[arg(long, value_name = "PATH", conflicts_with = "update_readme")]
    win64_lib: Option<PathBuf>,
    /// Rewrite the FMU section (between <!-- fmu:start --> and <!-- fmu:end -->) of this document instead.
    #[arg(long, value_name = "README", num_args = 0..=1, default_missing_value = "docs/fmus.md")]
    update_readme: Option<PathBuf>,
}

fn run(args: Args) -> Result<(), String> {
    if let Some(path) = args.update_readme {
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let updated = update_readme(&text)
            .ok_or_else(|| format!("{}: no <!-- fmu:start --> / <!-- fmu:end --> markers", path.display()))?;
        std::fs::write(&path, updated).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("updated the FMU section of {}", path.display());
        return Ok(());
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot locate this executable: {e}"))?;
    // target/<profile>/package-fmus → target/fmu
    let out = args.out.unwrap_or_else(|| {
        exe.parent().and_then(|p| p.parent()).map(|t| t.join("fmu")).unwrap_or_else(|| PathBuf::from("fmu"))
    });
    let lib = match args.lib {
        Some(l) => l,
        None => find_cdylib(&exe).ok_or_else(|| {
            format!("the FMU library is not next to {}: build it with `cargo build --release -p fosmc-fmu-cdylib` or pass --lib", exe.display())
        })?,
    };
    // FMI 2.0 into DIR, FMI 3.0 into DIR/fmi3 (the same file names; the same library serves both).
    let win64 = args.win64_lib.as_deref();
    let fmi2 = build_all_with(Standard::Fmi2, &lib, win64, &out)?;
    let fmi3 = build_all_with(Standard::Fmi3, &lib, win64, &fmi3_dir(&out))?;
    for path in fmi2.iter().chain(&fmi3) {
        println!("{}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-fmus: {e}");
            ExitCode::FAILURE
        }
    }
}
