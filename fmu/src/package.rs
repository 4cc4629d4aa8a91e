//! The `.fmu` archives: `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so` (this crate's
//! cdylib, copied under the model's identifier) and `documentation/` (`_main.html`, `README.md`,
//! `LICENSE.txt`). Entries carry a fixed timestamp, so the same build gives the same archive.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::controller_model::ControllerModel;
use crate::description::model_description;
use crate::docs::{html_documentation, markdown_documentation, LICENSE};
use crate::model::Model;
use crate::plant_model::PlantModel;

/// File name of this crate's shared library as cargo writes it (`libfosmc_fmu.so` on Linux).
pub fn cdylib_file_name() -> String {
    format!("{}fosmc_fmu{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

/// The FMI 2.0 platform folder of this machine (`linux64`, ...).
pub fn platform_folder() -> Result<&'static str, String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") | ("linux", "aarch64") => Ok("linux64"),
        ("windows", "x86_64") => Ok("win64"),
        ("macos", _) => Ok("darwin64"),
        (os, arch) => Err(format!("no FMI 2.0 platform folder for {os}/{arch}")),
    }
}

/// Find the cdylib next to `exe` (a binary or test in `target/<profile>/` or `target/<profile>/deps/`).
pub fn find_cdylib(exe: &Path) -> Option<PathBuf> {
    let name = cdylib_file_name();
    exe.ancestors().skip(1).take(3).map(|d| d.join(&name)).find(|p| p.is_file())
}

/// Write the archive of model `M` into `out_dir` with the shared library `cdylib`; returns its path.
pub fn build_fmu<M: Model>(cdylib: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    let id = M::info().identifier;
    let binary = std::fs::read(cdylib).map_err(|e| format!("cannot read the FMU library {}: {e}", cdylib.display()))?;
    std::fs::create_dir_all(out_dir).map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{id}.fmu"));
    let file = File::create(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let entries: [(String, Vec<u8>, u32); 5] = [
        ("modelDescription.xml".into(), model_description::<M>().into_bytes(), 0o644),
        (format!("binaries/{}/{id}{}", platform_folder()?, std::env::consts::DLL_SUFFIX), binary, 0o755),
        ("documentation/_main.html".into(), html_documentation::<M>().into_bytes(), 0o644),
        ("documentation/README.md".into(), markdown_documentation::<M>().into_bytes(), 0o644),
        ("documentation/LICENSE.txt".into(), LICENSE.as_bytes().to_vec(), 0o644),
    ];
    for (name, bytes, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode)).map_err(|e| format!("{}: {name}: {e}", path.display()))?;
        zip.write_all(&bytes).map_err(|e| format!("{}: {name}: {e}", path.display()))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// Both archives into `out_dir`.
pub fn build_all(cdylib: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, String> {
    Ok(vec![build_fmu::<ControllerModel>(cdylib, out_dir)?, build_fmu::<PlantModel>(cdylib, out_dir)?])
}
