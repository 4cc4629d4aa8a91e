//! `package-fmus`: build `fosmc_controller.fmu` and `fosmc_plant.fmu` (default into `target/fmu/`), or
//! regenerate the README's FMU section.
//!
//! ```text
//! cargo run --release -p fosmc-fmu --bin package-fmus [-- --out DIR] [--lib PATH]
//! cargo run --release -p fosmc-fmu --bin package-fmus -- --update-readme [README.md]
//! ```
//!
//! Cargo builds the crate's cdylib together with this binary; it is found next to the executable
//! (`target/release/libfosmc_fmu.so`) unless `--lib` names it.

use std::path::PathBuf;
use std::process::ExitCode;

use fosmc_fmu::docs::update_readme;
use fosmc_fmu::package::{build_all, find_cdylib};

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let exe = std::env::current_exe().map_err(|e| format!("cannot locate this executable: {e}"))?;
    // target/<profile>/package-fmus → target/fmu
    let mut out = exe.parent().and_then(|p| p.parent()).map(|t| t.join("fmu")).unwrap_or_else(|| PathBuf::from("fmu"));
    let mut lib = None;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a directory")?),
            "--lib" => lib = Some(PathBuf::from(args.next().ok_or("--lib needs a path")?)),
            "--update-readme" => {
                let path = PathBuf::from(args.next().unwrap_or_else(|| "README.md".into()));
                let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                let updated = update_readme(&text).ok_or_else(|| format!("{}: no <!-- fmu:start --> / <!-- fmu:end --> markers", path.display()))?;
                std::fs::write(&path, updated).map_err(|e| format!("{}: {e}", path.display()))?;
                println!("updated the FMU section of {}", path.display());
                return Ok(());
            }
            "-h" | "--help" => {
                println!("usage: package-fmus [--out DIR] [--lib PATH] | --update-readme [README.md]");
                return Ok(());
            }
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    let lib = match lib {
        Some(l) => l,
        None => find_cdylib(&exe).ok_or_else(|| {
            format!("the FMU library is not next to {}: build it with `cargo build --release -p fosmc-fmu` or pass --lib", exe.display())
        })?,
    };
    for path in build_all(&lib, &out)? {
        println!("{}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-fmus: {e}");
            ExitCode::FAILURE
        }
    }
}
