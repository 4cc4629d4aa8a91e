//! The `.fmu` archives (FMI 2.0 or 3.0, [`Standard`]): `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.so` (an FMU
//! crate's cdylib, copied under the model's identifier), `documentation/` (`_main.html`, `README.md`,
//! `LICENSE.txt`) and whatever else an FMU needs (`resources/`, further libraries, `licenses/`; the library
//! cross-compiled for another [`Platform`], [`Platform::library_entry`]).
//! Entries carry a fixed timestamp and a fixed order, so the same inputs give the same archive.

use std::collections::HashSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::description::{model_description, DescriptionError};
use crate::docs::{html_documentation, markdown_documentation};
use crate::model::Model;

/// One more file of an archive.
#[derive(Debug, Clone, PartialEq)]
pub struct ArchiveFile {
    /// Path inside the archive (`/`-separated, e.g. `resources/model.xml`).
    pub path: String,
    /// Content.
    pub bytes: Vec<u8>,
    /// Unix permissions (0o644 for data, 0o755 for libraries).
    pub mode: u32,
}

impl ArchiveFile {
    /// A document or data file (`rw-r--r--`).
    pub fn document(path: impl Into<String>, bytes: impl Into<Vec<u8>>) -> Self {
        ArchiveFile { path: path.into(), bytes: bytes.into(), mode: 0o644 }
    }

    /// A shared library (`rwxr-xr-x`).
    pub fn library(path: impl Into<String>, bytes: Vec<u8>) -> Self {
        ArchiveFile { path: path.into(), bytes, mode: 0o755 }
    }
}

/// What goes into an archive besides the generated files.
#[derive(Debug, Clone, Copy)]
pub struct Contents<'a> {
    /// The model library (the FMU crate's cdylib), stored as `binaries/<platform>/<identifier>.so`.
    pub library: &'a Path,
    /// The semantics in Markdown, written into `documentation/README.md` before the variable table.
    pub overview: &'a str,
    /// `documentation/LICENSE.txt`.
    pub license: &'a str,
    /// Everything else.
    pub extra: &'a [ArchiveFile],
}

/// Why an archive could not be written, with the file, the entry or the value at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PackageError {
    /// A `--fmi` option of neither standard.
    #[error("FMI version `{0}`: 2 or 3")]
    Standard(String),
    /// A machine no platform folder of the standard names.
    #[error("no FMI {standard} platform {folder} for {os}/{arch}")]
    Platform {
        /// `2.0` or `3.0`.
        standard: &'static str,
        /// What the standard calls it (`folder`, `tuple`).
        folder: &'static str,
        /// The operating system.
        os: &'static str,
        /// The processor.
        arch: &'static str,
    },
    /// A file that could not be read or created (`what`: e.g. `read the FMU library`).
    #[error("cannot {what} {}: {source}", path.display())]
    File {
        /// What was done.
        what: String,
        /// The file.
        path: PathBuf,
        /// Why it failed.
        source: std::io::Error,
    },
    /// Two archive entries of one name.
    #[error("{}: two archive entries named {entry}", archive.display())]
    Duplicate {
        /// The archive.
        archive: PathBuf,
        /// The entry.
        entry: String,
    },
    /// The archive could not be written (`entry`: the entry being written, if any).
    #[error("{}: {}{message}", archive.display(), entry.as_ref().map(|e| format!("{e}: ")).unwrap_or_default())]
    Zip {
        /// The archive.
        archive: PathBuf,
        /// The entry.
        entry: Option<String>,
        /// The error of the writer.
        message: String,
    },
    /// The model's `modelDescription.xml` cannot be written for the standard.
    #[error(transparent)]
    Description(#[from] DescriptionError),
}

/// For the packagers' `Result<_, String>`: the message.
impl From<PackageError> for String {
    fn from(e: PackageError) -> String {
        e.to_string()
    }
}

/// File name of a cdylib called `lib_name` as cargo writes it (`lib<name>.so` on Linux).
pub fn cdylib_file_name(lib_name: &str) -> String {
    format!("{}{lib_name}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

/// Which standard an archive follows: its `modelDescription.xml` and its platform folder differ; the rest
/// of the archive is the same.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0 (`binaries/linux64/`).
    Fmi2,
    /// FMI 3.0 (`binaries/x86_64-linux/`).
    Fmi3,
}

impl Standard {
    /// From the `--fmi` option of the packagers: `2` or `3`.
    pub fn parse(version: &str) -> Result<Standard, PackageError> {
        match version {
            "2" | "2.0" => Ok(Standard::Fmi2),
            "3" | "3.0" => Ok(Standard::Fmi3),
            other => Err(PackageError::Standard(other.to_string())),
        }
    }

    /// The platform folder of this machine under `binaries/`: FMI 2.0's (`linux64`, ...) or FMI 3.0's
    /// platform tuple (`x86_64-linux`, ...).
    pub fn platform_folder(self) -> Result<&'static str, PackageError> {
        match (self, std::env::consts::OS, std::env::consts::ARCH) {
            (Standard::Fmi2, "linux", "x86_64" | "aarch64") => Ok("linux64"),
            (Standard::Fmi2, "windows", "x86_64") => Ok("win64"),
            (Standard::Fmi2, "macos", _) => Ok("darwin64"),
            (Standard::Fmi2, os, arch) => Err(PackageError::Platform { standard: "2.0", folder: "folder", os, arch }),
            (Standard::Fmi3, "linux", "x86_64") => Ok("x86_64-linux"),
            (Standard::Fmi3, "linux", "aarch64") => Ok("aarch64-linux"),
            (Standard::Fmi3, "windows", "x86_64") => Ok("x86_64-windows"),
            (Standard::Fmi3, "macos", "x86_64") => Ok("x86_64-darwin"),
            (Standard::Fmi3, "macos", "aarch64") => Ok("aarch64-darwin"),
            (Standard::Fmi3, os, arch) => Err(PackageError::Platform { standard: "3.0", folder: "tuple", os, arch }),
        }
    }
}

/// A platform an archive can carry the model library for besides this machine's: the one cross-compiled
/// platform the packagers know (`x86_64-pc-windows-gnu`, built on Linux with MinGW-w64).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    /// 64-bit Linux (`binaries/linux64/`, `binaries/x86_64-linux/`; `.so`).
    Linux64,
    /// 64-bit Windows (`binaries/win64/`, `binaries/x86_64-windows/`; `.dll`).
    Win64,
}

impl Platform {
    /// Its folder under `binaries/` in an archive following `standard`.
    pub fn folder(self, standard: Standard) -> &'static str {
        match (self, standard) {
            (Platform::Linux64, Standard::Fmi2) => "linux64",
            (Platform::Linux64, Standard::Fmi3) => "x86_64-linux",
            (Platform::Win64, Standard::Fmi2) => "win64",
            (Platform::Win64, Standard::Fmi3) => "x86_64-windows",
        }
    }

    /// The file name ending of its shared libraries.
    pub fn library_suffix(self) -> &'static str {
        match self {
            Platform::Linux64 => ".so",
            Platform::Win64 => ".dll",
        }
    }

    /// The archive entry of the model library `identifier` for this platform, read from `library`:
    /// `binaries/<folder>/<identifier><suffix>`.
    pub fn library_entry(
        self,
        standard: Standard,
        identifier: &str,
        library: &Path,
    ) -> Result<ArchiveFile, PackageError> {
        let bytes = std::fs::read(library).map_err(file_error(&format!("read the {self:?} FMU library"), library))?;
        let path = format!("binaries/{}/{identifier}{}", self.folder(standard), self.library_suffix());
        Ok(ArchiveFile::library(path, bytes))
    }
}

/// The error of a file operation `what` on `path` (for `map_err`).
fn file_error(what: &str, path: &Path) -> impl FnOnce(std::io::Error) -> PackageError {
    let (what, path) = (what.to_string(), path.to_path_buf());
    move |source| PackageError::File { what, path, source }
}

/// Find the cdylib `lib_name` next to `exe` (a binary or test in `target/<profile>/` or
/// `target/<profile>/deps/`).
pub fn find_cdylib(exe: &Path, lib_name: &str) -> Option<PathBuf> {
    let name = cdylib_file_name(lib_name);
    exe.ancestors().skip(1).take(3).map(|d| d.join(&name)).find(|p| p.is_file())
}

/// Write the archive of `model` (freshly instantiated: its values are the start values) following
/// `standard` to `path` (FMI 3.0: the same archive but for `modelDescription.xml` and the platform folder).
pub fn build_fmu_for<M: Model>(
    standard: Standard,
    model: &M,
    contents: Contents<'_>,
    path: &Path,
) -> Result<PathBuf, PackageError> {
    let id = model.info().identifier;
    let description = model_description(model, standard)?;
    let binary = std::fs::read(contents.library).map_err(file_error("read the FMU library", contents.library))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(file_error("create", dir))?;
    }
    let file = File::create(path).map_err(file_error("create", path))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let library_path = format!("binaries/{}/{id}{}", standard.platform_folder()?, std::env::consts::DLL_SUFFIX);
    let generated = [
        ArchiveFile::document("modelDescription.xml", description),
        ArchiveFile::library(library_path, binary),
        ArchiveFile::document("documentation/_main.html", html_documentation(model)),
        ArchiveFile::document("documentation/README.md", markdown_documentation(model, contents.overview)),
        ArchiveFile::document("documentation/LICENSE.txt", contents.license),
    ];
    let mut names = HashSet::new();
    for entry in generated.iter().chain(contents.extra) {
        if !names.insert(entry.path.as_str()) {
            return Err(PackageError::Duplicate { archive: path.to_path_buf(), entry: entry.path.clone() });
        }
        let zip_error = |e: &dyn std::fmt::Display| PackageError::Zip {
            archive: path.to_path_buf(),
            entry: Some(entry.path.clone()),
            message: e.to_string(),
        };
        zip.start_file(entry.path.as_str(), options.unix_permissions(entry.mode)).map_err(|e| zip_error(&e))?;
        zip.write_all(&entry.bytes).map_err(|e| zip_error(&e))?;
    }
    zip.finish().map_err(|e| PackageError::Zip { archive: path.to_path_buf(), entry: None, message: e.to_string() })?;
    Ok(path.to_path_buf())
}
