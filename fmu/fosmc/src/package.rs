//! The two archives, `fosmc_controller.fmu` and `fosmc_plant.fmu`, each with the FMUs' shared library
//! (the cdylib of `cdylib/`) under its model identifier (see [`fmu_glue::package`]), in FMI 2.0 and (in
//! `fmi3/` beside them) in FMI 3.0.

use std::path::{Path, PathBuf};

use fmu_glue::package::{
    build_fmu_for, cdylib_file_name, find_cdylib as find, Contents, PackageError, Platform, Standard,
};
use fmu_glue::Model;

use crate::docs::{LICENSE, OVERVIEW};
use crate::{ControllerModel, PlantModel};

/// The library name of the FMUs' shared library (`libfosmc_fmu_cdylib.so`, crate fosmc-fmu-cdylib in
/// `cdylib/`).
pub const LIB_NAME: &str = "fosmc_fmu_cdylib";

/// File name of the FMUs' shared library as cargo writes it.
pub fn cdylib_name() -> String {
    cdylib_file_name(LIB_NAME)
}

/// Find the FMUs' shared library next to `exe` (a binary or test in `target/<profile>/` or its `deps/`).
pub fn find_cdylib(exe: &Path) -> Option<PathBuf> {
    find(exe, LIB_NAME)
}

/// Write the archive of `model` following `standard` into `out_dir` as `<identifier>.fmu`, with the
/// Windows build of the library beside this machine's when `win64` names one.
fn archive<M: Model>(
    standard: Standard,
    model: &M,
    cdylib: &Path,
    win64: Option<&Path>,
    out_dir: &Path,
) -> Result<PathBuf, PackageError> {
    let identifier = model.info().identifier;
    let path = out_dir.join(format!("{identifier}.fmu"));
    let extra = match win64 {
        Some(dll) => vec![Platform::Win64.library_entry(standard, &identifier, dll)?],
        None => Vec::new(),
    };
    build_fmu_for(
        standard,
        model,
        Contents { library: cdylib, overview: OVERVIEW, license: LICENSE, extra: &extra },
        &path,
    )
}

/// Both FMI 2.0 archives into `out_dir`: the controller's, then the plant's.
pub fn build_all(cdylib: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, PackageError> {
    build_all_for(Standard::Fmi2, cdylib, out_dir)
}

/// Both archives following `standard` into `out_dir` (the same library serves both standards).
pub fn build_all_for(standard: Standard, cdylib: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, PackageError> {
    build_all_with(standard, cdylib, None, out_dir)
}

/// [`build_all_for`] with the library cross-compiled for Windows (`fosmc_fmu_cdylib.dll`) in
/// `binaries/win64/` (`binaries/x86_64-windows/` in FMI 3.0) beside this machine's, when `win64` names it.
pub fn build_all_with(
    standard: Standard,
    cdylib: &Path,
    win64: Option<&Path>,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PackageError> {
    Ok(vec![
        archive(standard, &ControllerModel::start(), cdylib, win64, out_dir)?,
        archive(standard, &PlantModel::start(), cdylib, win64, out_dir)?,
    ])
}

/// The folder of the FMI 3.0 archives beside the FMI 2.0 ones in `out_dir`, under the same file names.
pub fn fmi3_dir(out_dir: &Path) -> PathBuf {
    out_dir.join("fmi3")
}
