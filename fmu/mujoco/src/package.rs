//! Packaging an MJCF model into a MuJoCo FMU: check it against the rules, stage `resources/` (the MJCF as
//! `model.xml`, every file it names, the options), compile the staged copy with MuJoCo, and write the
//! archive with the model library, `libmujoco` beside it and MuJoCo's licence texts.

use std::path::{Path, PathBuf};

use fmu_glue::model::Model;
use fmu_glue::package::{build_fmu_for, ArchiveFile, Contents, Platform, Standard};

use crate::assets::{model_files, AssetsError};
use crate::controller_model::{ArmControllerModel, StartValues};
use crate::model::{archive_name, MujocoModel, Options, PlantStart, MODEL_FILE, OPTIONS_FILE};
use fosmc_mujoco::experiment::ArmExperimentConfig;

/// Why a FMU could not be packaged: what failed and the values involved (the messages the packager
/// prints).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PackageError {
    #[error("cannot create {}: {message}", path.display())]
    Create { path: PathBuf, message: String },
    #[error("cannot write {}: {message}", path.display())]
    Write { path: PathBuf, message: String },
    /// A file that cannot be read, with what to run to make it (`hint`, may be empty).
    #[error("cannot read {}{hint}: {message}", path.display())]
    Read { path: PathBuf, hint: &'static str, message: String },
    #[error(
        "{} names a file `{}` at the top of its folder: that name is taken inside the FMU (resources/{MODEL_FILE} is \
         the main MJCF, the others hold the options); rename it",
        mjcf.display(),
        file.display()
    )]
    ReservedName { mjcf: PathBuf, file: PathBuf },
    #[error("{} names the file {} (relative to its folder), which does not exist", mjcf.display(), file.display())]
    MissingFile { mjcf: PathBuf, file: PathBuf },
    #[error(transparent)]
    Assets(#[from] AssetsError),
    /// The model the FMU would be built from refuses the MJCF.
    #[error("{}: {error}", path.display())]
    Model { path: PathBuf, error: Box<crate::model::LoadError> },
    /// The staged copy does not instantiate as the FMU will.
    #[error("the staged copy of {}: {message}", path.display())]
    Staged { path: PathBuf, message: String },
    #[error("cannot create a staging folder: {0}")]
    Staging(String),
    #[error("invalid value for `{field}`: {value} (expected {expected})")]
    InvalidValue { field: String, value: String, expected: String },
    #[error(transparent)]
    Mujoco(#[from] fosmc_mujoco::MujocoError),
    /// The controller FMU's model refuses the arm or the start values.
    #[error(transparent)]
    Refused(Box<crate::model::LoadError>),
    /// The glue's packaging or documentation (its text).
    #[error("{0}")]
    Glue(String),
    /// The document whose generated section is updated.
    #[error("{}: {message}", path.display())]
    Readme { path: PathBuf, message: String },
}

impl From<PackageError> for String {
    fn from(e: PackageError) -> String {
        e.to_string()
    }
}

/// What the packager needs besides the MJCF.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// The FMU's model library (the cdylib of `cdylib/`, [`LIB_NAME`]).
    pub library: PathBuf,
    /// The folder with `libmujoco.so.<version>` and MuJoCo's `LICENSE`, `LICENSES_THIRD_PARTY.md`
    /// (`make mujoco-lib` fills `target/mujoco-lib`).
    pub mujoco_dir: PathBuf,
}

/// The Windows half of an archive that carries both platforms.
#[derive(Debug, Clone)]
pub struct Win64Inputs {
    /// The model library cross-compiled for Windows (`fosmc_mujoco_fmu_cdylib.dll`).
    pub library: PathBuf,
    /// The folder with the `mujoco.dll` it imports (from the pinned `win_amd64` wheel; the Makefile's
    /// `mujoco-win64` fills `target/mujoco-win64`).
    pub mujoco_dir: PathBuf,
}

/// The MuJoCo library of Windows, under the name the model library imports it by.
pub const MUJOCO_DLL: &str = "mujoco.dll";

/// The library name of the MuJoCo FMUs' shared library (`libfosmc_mujoco_fmu_cdylib.so`, crate
/// fosmc-mujoco-fmu-cdylib in `cdylib/`).
pub const LIB_NAME: &str = "fosmc_mujoco_fmu_cdylib";

/// The semantics, for the FMU's `documentation/README.md` (and the repository README).
pub const OVERVIEW: &str = include_str!("overview.md");

/// The licence of the FMU's own code.
const LICENSE: &str = "fosmc MuJoCo FMU: MIT OR Apache-2.0 (the fosmc workspace licence).\n\
MuJoCo (binaries/<platform>/libmujoco.so.*, binaries/<platform>/mujoco.dll): Apache-2.0, Copyright DeepMind Technologies Limited; the licence text and \
the notices of the third-party code it contains are in licenses/ (taken from the mujoco wheel's dist-info).\n";

/// The `libmujoco` file the model library records as NEEDED (the SONAME of the wheel's library).
pub fn libmujoco_file_name() -> String {
    format!("libmujoco.so.{}", fosmc_mujoco::ffi::mujoco_version())
}

/// Stage `resources/` for `mjcf` into `dir`: the MJCF as `model.xml` and every file it names at its
/// relative path beside it, or, when it names files outside its folder, the layout of the folder that
/// holds them all under `model/` (the MJCF at its place there, [`crate::assets::ModelFiles`]); and the
/// options, which record where the MJCF is. Returns the archive entries.
pub fn stage_resources(mjcf: &Path, plant_compat: bool, dir: &Path) -> Result<Vec<ArchiveFile>, PackageError> {
    stage_resources_started(mjcf, plant_compat, None, dir)
}

/// [`stage_resources`] with the plant's start values `start` recorded in the options.
pub fn stage_resources_started(
    mjcf: &Path,
    plant_compat: bool,
    start: Option<&PlantStart>,
    dir: &Path,
) -> Result<Vec<ArchiveFile>, PackageError> {
    let source = mjcf.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut entries = Vec::new();
    let model = stage_mjcf(
        mjcf,
        dir,
        Path::new(MODEL_FILE),
        Path::new(MODEL_FOLDER),
        &[MODEL_FILE, OPTIONS_FILE],
        &mut entries,
    )?;
    let options = serde_json::to_vec_pretty(&Options {
        plant_compat,
        source,
        model: archive_name(&model),
        start: start.cloned(),
    })
    .map_err(|e| PackageError::Glue(e.to_string()))?;
    let mut first = Vec::new();
    stage_file(dir, Path::new(OPTIONS_FILE), options, &mut first)?;
    first.extend(entries);
    Ok(first)
}

/// The folder of `resources/` that holds the layout of a model whose files lie outside its own folder.
pub const MODEL_FOLDER: &str = "model";

/// Write `bytes` to `dir/rel` and add it to `entries` as `resources/<rel>`.
fn stage_file(dir: &Path, rel: &Path, bytes: Vec<u8>, entries: &mut Vec<ArchiveFile>) -> Result<(), PackageError> {
    let path = dir.join(rel);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| PackageError::Create { path: parent.to_path_buf(), message: e.to_string() })?;
    }
    std::fs::write(&path, &bytes).map_err(|e| PackageError::Write { path: path.clone(), message: e.to_string() })?;
    entries.push(ArchiveFile { path: format!("resources/{}", archive_name(rel)), bytes, mode: 0o644 });
    Ok(())
}

/// Stage `mjcf` and every file it names into `dir`, returning the MJCF's path there. When every file lies
/// in the MJCF's folder: the MJCF as `inside`, the files at their relative paths beside it (a file at the
/// top must not take one of the `reserved` names). Otherwise: the layout of the nearest folder above that
/// holds them all under `outside`, the MJCF at its own place in it, so that MuJoCo finds each file along
/// the same relative path as it does in the original tree.
fn stage_mjcf(
    mjcf: &Path,
    dir: &Path,
    inside: &Path,
    outside: &Path,
    reserved: &[&str],
    entries: &mut Vec<ArchiveFile>,
) -> Result<PathBuf, PackageError> {
    let files = model_files(mjcf)?;
    let read = |p: &Path| {
        std::fs::read(p).map_err(|e| PackageError::Read { path: p.to_path_buf(), hint: "", message: e.to_string() })
    };
    let (main, under) = if files.up == 0 {
        (inside.to_path_buf(), inside.parent().unwrap_or(Path::new("")).to_path_buf())
    } else {
        (outside.join(&files.main), outside.to_path_buf())
    };
    stage_file(dir, &main, read(mjcf)?, entries)?;
    for (rel, from) in &files.files {
        if files.up == 0 && reserved.iter().any(|r| rel == Path::new(r)) {
            return Err(PackageError::ReservedName { mjcf: mjcf.to_path_buf(), file: rel.clone() });
        }
        if !from.is_file() {
            return Err(PackageError::MissingFile { mjcf: mjcf.to_path_buf(), file: rel.clone() });
        }
        stage_file(dir, &under.join(rel), read(from)?, entries)?;
    }
    Ok(main)
}

/// libmujoco (beside the model library) and MuJoCo's licence texts, for an archive; with `win64`, the
/// Windows model library and `mujoco.dll` beside it too.
fn mujoco_files(
    standard: Standard,
    inputs: &Inputs,
    win64: Option<&Win64Inputs>,
    identifier: &str,
) -> Result<Vec<ArchiveFile>, PackageError> {
    let libmujoco = libmujoco_file_name();
    let read = |name: &str| {
        let p = inputs.mujoco_dir.join(name);
        std::fs::read(&p).map_err(|e| PackageError::Read {
            path: p.clone(),
            hint: " (run `make mujoco-lib`)",
            message: e.to_string(),
        })
    };
    let mut files = vec![ArchiveFile {
        path: format!(
            "binaries/{}/{libmujoco}",
            standard.platform_folder().map_err(|e| PackageError::Glue(e.to_string()))?
        ),
        bytes: read(&libmujoco)?,
        mode: 0o755,
    }];
    if let Some(win64) = win64 {
        files.push(
            Platform::Win64
                .library_entry(standard, identifier, &win64.library)
                .map_err(|e| PackageError::Glue(e.to_string()))?,
        );
        // Beside the model library, where an importer that loads it with its own folder on the DLL search
        // path (as the standard asks) finds the DLL it imports.
        let dll = win64.mujoco_dir.join(MUJOCO_DLL);
        let bytes = std::fs::read(&dll).map_err(|e| PackageError::Read {
            path: dll.clone(),
            hint: " (run `make mujoco-win64`)",
            message: e.to_string(),
        })?;
        files.push(ArchiveFile {
            path: format!("binaries/{}/{MUJOCO_DLL}", Platform::Win64.folder(standard)),
            bytes,
            mode: 0o755,
        });
    }
    for (name, target) in [
        ("LICENSE", "licenses/MuJoCo-LICENSE.txt"),
        ("LICENSES_THIRD_PARTY.md", "licenses/MuJoCo-LICENSES_THIRD_PARTY.md"),
    ] {
        files.push(ArchiveFile { path: target.into(), bytes: read(name)?, mode: 0o644 });
    }
    Ok(files)
}

/// Package `mjcf` into `out`. The model is checked against the FMU's rules first, then its staged copy
/// is compiled by MuJoCo as `fmi2Instantiate` will (so a file the MJCF needs but the staging missed is
/// an error here, not on the user's machine).
pub fn package(mjcf: &Path, plant_compat: bool, inputs: &Inputs, out: &Path) -> Result<PathBuf, PackageError> {
    package_for(Standard::Fmi2, mjcf, plant_compat, inputs, out)
}

/// [`package`] following `standard` (the same library serves FMI 2.0 and 3.0; only the XML and the
/// platform folder differ).
pub fn package_for(
    standard: Standard,
    mjcf: &Path,
    plant_compat: bool,
    inputs: &Inputs,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    package_with(standard, mjcf, plant_compat, inputs, None, out)
}

/// [`package_for`], with the Windows build beside this machine's when `win64` is given.
pub fn package_with(
    standard: Standard,
    mjcf: &Path,
    plant_compat: bool,
    inputs: &Inputs,
    win64: Option<&Win64Inputs>,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    package_started(standard, mjcf, plant_compat, None, inputs, win64, out)
}

/// [`package_with`] starting every trial at `start` (recorded in `resources/fosmc_mujoco.json`;
/// [`plant_start`] computes `arm-experiment`'s; `None`: the start of [`fosmc_mujoco::plant::Plant::new`]).
pub fn package_started(
    standard: Standard,
    mjcf: &Path,
    plant_compat: bool,
    start: Option<&PlantStart>,
    inputs: &Inputs,
    win64: Option<&Win64Inputs>,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    MujocoModel::from_mjcf_started(mjcf, plant_compat, start)
        .map_err(|error| PackageError::Model { path: mjcf.to_path_buf(), error: Box::new(error) })?;
    let staging = tempfile::tempdir().map_err(|e| PackageError::Staging(e.to_string()))?;
    let resources = staging.path().join("resources");
    let mut extra = stage_resources_started(mjcf, plant_compat, start, &resources)?;
    let model = MujocoModel::instantiate(Some(&resources))
        .map_err(|e| PackageError::Staged { path: mjcf.to_path_buf(), message: e.to_string() })?;
    extra.extend(mujoco_files(standard, inputs, win64, &model.info().identifier)?);
    let contents = Contents { library: &inputs.library, overview: OVERVIEW, license: LICENSE, extra: &extra };
    build_fmu_for(standard, &model, contents, out).map_err(|e| PackageError::Glue(e.to_string()))
}

/// The semantics of the arm controller FMU, for its `documentation/README.md`.
pub const CONTROLLER_OVERVIEW: &str = include_str!("controller_overview.md");

/// Package the controller FMU of the MJCF arm `mjcf` into `out`, with the arm itself as the nominal model
/// or, with `nominal`, that MJCF (staged under `resources/nominal/`). Both are checked first (an arm the
/// controller cannot drive, or a nominal model of other joints, is refused), then the staged copy is
/// instantiated as `fmi2Instantiate` will.
pub fn package_controller(
    mjcf: &Path,
    nominal: Option<&Path>,
    inputs: &Inputs,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    package_controller_for(Standard::Fmi2, mjcf, nominal, inputs, out)
}

/// [`package_controller`] following `standard`.
pub fn package_controller_for(
    standard: Standard,
    mjcf: &Path,
    nominal: Option<&Path>,
    inputs: &Inputs,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    package_controller_with(standard, mjcf, nominal, &[], inputs, None, out)
}

/// [`package_controller_for`] controlling the joints `joints` (MJCF names; empty: the MJCF's actuated
/// hinge and slide joints).
pub fn package_controller_joints_for(
    standard: Standard,
    mjcf: &Path,
    nominal: Option<&Path>,
    joints: &[String],
    inputs: &Inputs,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    package_controller_with(standard, mjcf, nominal, joints, inputs, None, out)
}

/// [`package_controller_joints_for`], with the Windows build beside this machine's when `win64` is given.
pub fn package_controller_with(
    standard: Standard,
    mjcf: &Path,
    nominal: Option<&Path>,
    joints: &[String],
    inputs: &Inputs,
    win64: Option<&Win64Inputs>,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    package_controller_started(standard, mjcf, nominal, joints, None, inputs, win64, out)
}

/// How the arm controller FMU's parameters get their start values.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerStart {
    /// The library's defaults for the arm (the configured gains, `arm-experiment --no-sizing`).
    Configured,
    /// Sized to the arm for this method, as `arm-experiment` sizes them (its default).
    Sized(fosmc::Method),
    /// A configuration file of `arm-experiment` (e.g. the `configs/<method>.toml` it writes): the method
    /// it names, as `arm-experiment --config` runs it (sized if the file says `size_gains = true`).
    File(Box<ArmExperimentConfig>),
}

/// The start values `start` gives the controller FMU of the arm `mjcf` (with the nominal MJCF
/// `nominal` and the controlled joints `joints`, as packaged), with the pulse per joint the sizing
/// chose (which the FMU does not apply: the master does); `None` for the library's defaults.
pub fn controller_start(
    mjcf: &Path,
    nominal: Option<&Path>,
    joints: &[String],
    start: &ControllerStart,
) -> Result<Option<(StartValues, Option<fosmc::JointDisturbance>)>, PackageError> {
    let config = match start {
        ControllerStart::Configured => return Ok(None),
        ControllerStart::Sized(method) => ArmExperimentConfig {
            mjcf: mjcf.to_path_buf(),
            nominal: nominal.map(Path::to_path_buf),
            joints: joints.to_vec(),
            methods: vec![*method],
            ..ArmExperimentConfig::default()
        },
        ControllerStart::File(file) => {
            check_first_keyframe(file)?;
            if file.methods.len() != 1 {
                return Err(PackageError::InvalidValue {
                    field: "methods".into(),
                    value: format!("{} methods", file.methods.len()),
                    expected: "one: the method whose values the FMU starts from, as in the configs/<method>.toml \
                               arm-experiment writes"
                        .into(),
                });
            }
            ArmExperimentConfig {
                mjcf: mjcf.to_path_buf(),
                nominal: nominal.map(Path::to_path_buf),
                joints: joints.to_vec(),
                ..(**file).clone()
            }
        }
    };
    let (prepared, arm) = fosmc_mujoco::experiment::prepare(&config)?;
    let (controller, sized) = fosmc_mujoco::experiment::method_config(&prepared, &arm, config.methods[0])?;
    Ok(Some((StartValues { controller, model_scale: config.model_scale }, sized.map(|s| s.disturbance))))
}

/// Where `arm-experiment` starts each trial of the arm `mjcf` on the configuration `start` names (the
/// same choices as the controller FMU's): the controlled joints on the reference at t = 0 (for
/// [`ControllerStart::Sized`] the default reference sized to the arm, which no method's sizing changes;
/// for [`ControllerStart::Configured`] the unsized default reference, as `arm-experiment --no-sizing`;
/// for a file, its reference), every other hinge and slide joint at the model's rest pose (its first
/// keyframe) at rest, and the reference's trial length; per joint of the plant FMU's layout.
pub fn plant_start(mjcf: &Path, start: &ControllerStart) -> Result<PlantStart, PackageError> {
    let config = match start {
        ControllerStart::Configured => {
            ArmExperimentConfig { mjcf: mjcf.to_path_buf(), size_gains: false, ..ArmExperimentConfig::default() }
        }
        ControllerStart::Sized(_) => ArmExperimentConfig { mjcf: mjcf.to_path_buf(), ..ArmExperimentConfig::default() },
        ControllerStart::File(file) => {
            check_first_keyframe(file)?;
            ArmExperimentConfig { mjcf: mjcf.to_path_buf(), ..(**file).clone() }
        }
    };
    let (prepared, arm) = fosmc_mujoco::experiment::prepare(&config)?;
    let reference = &prepared.controller.reference;
    let (q, dq) = reference.initial_state().ok_or_else(|| PackageError::InvalidValue {
        field: "controller.reference".into(),
        value: "external".into(),
        expected: "a sine or step reference: an external one has no start the plant could take".into(),
    })?;
    let layout = fosmc_mujoco::layout::Layout::of(&prepared.load_arm()?, false)?;
    let mut q0: Vec<f64> = layout.joints.iter().map(|j| j.qpos0).collect();
    let mut dq0 = vec![0.0; q0.len()];
    for (i, joint) in arm.joints.iter().enumerate() {
        (q0[joint.index], dq0[joint.index]) = (q[i], dq[i]);
    }
    Ok(PlantStart { q0, dq0, trial_length: prepared.controller.trial_length })
}

/// A configuration file the FMUs can start from: on the MJCF's first keyframe, as both FMUs load it.
fn check_first_keyframe(file: &ArmExperimentConfig) -> Result<(), PackageError> {
    if file.keyframe != fosmc_mujoco::keyframe::FIRST_KEYFRAME {
        return Err(PackageError::InvalidValue {
            field: "keyframe".into(),
            value: format!("`{}`", file.keyframe),
            expected: "`first`: the FMUs start from the MJCF's first keyframe".into(),
        });
    }
    Ok(())
}

/// [`package_controller_with`] with the parameters' start values `start` (`None`: the library's
/// defaults for the arm), recorded in `resources/fosmc_arm_controller.json`.
#[allow(clippy::too_many_arguments)]
pub fn package_controller_started(
    standard: Standard,
    mjcf: &Path,
    nominal: Option<&Path>,
    joints: &[String],
    start: Option<&StartValues>,
    inputs: &Inputs,
    win64: Option<&Win64Inputs>,
    out: &Path,
) -> Result<PathBuf, PackageError> {
    ArmControllerModel::from_mjcf_started(mjcf, nominal, joints, start)
        .map_err(|e| PackageError::Refused(Box::new(e)))?;
    let staging = tempfile::tempdir().map_err(|e| PackageError::Staging(e.to_string()))?;
    let resources = staging.path().join("resources");
    let mut extra = stage_controller_resources_started(mjcf, nominal, joints, start, &resources)?;
    let model = ArmControllerModel::instantiate(Some(&resources))
        .map_err(|e| PackageError::Staged { path: mjcf.to_path_buf(), message: e.to_string() })?;
    extra.extend(mujoco_files(standard, inputs, win64, &model.info().identifier)?);
    let contents =
        Contents { library: &inputs.library, overview: CONTROLLER_OVERVIEW, license: LICENSE, extra: &extra };
    build_fmu_for(standard, &model, contents, out).map_err(|e| PackageError::Glue(e.to_string()))
}

/// Stage the arm controller FMU's `resources/` for the arm `mjcf` (and the separate `nominal` MJCF, under
/// `nominal/`) into `dir`: the arm as `model.xml`, every file they name, and the options. Returns the
/// archive entries.
pub fn stage_controller_resources(
    mjcf: &Path,
    nominal: Option<&Path>,
    dir: &Path,
) -> Result<Vec<ArchiveFile>, PackageError> {
    stage_controller_resources_joints(mjcf, nominal, &[], dir)
}

/// [`stage_controller_resources`] with the controlled joints `joints` recorded in the options.
pub fn stage_controller_resources_joints(
    mjcf: &Path,
    nominal: Option<&Path>,
    joints: &[String],
    dir: &Path,
) -> Result<Vec<ArchiveFile>, PackageError> {
    stage_controller_resources_started(mjcf, nominal, joints, None, dir)
}

/// [`stage_controller_resources_joints`] with the parameters' start values `start` recorded too.
pub fn stage_controller_resources_started(
    mjcf: &Path,
    nominal: Option<&Path>,
    joints: &[String],
    start: Option<&StartValues>,
    dir: &Path,
) -> Result<Vec<ArchiveFile>, PackageError> {
    use crate::controller_model::{
        Options as ControllerOptions, MODEL_FILE as ARM_FILE, OPTIONS_FILE as CONTROLLER_OPTIONS,
    };
    let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut extra = Vec::new();
    let model = stage_mjcf(
        mjcf,
        dir,
        Path::new(ARM_FILE),
        Path::new(MODEL_FOLDER),
        &[ARM_FILE, CONTROLLER_OPTIONS, NOMINAL_FOLDER],
        &mut extra,
    )?;
    let nominal_rel = match nominal {
        Some(n) => {
            let folder = Path::new(NOMINAL_FOLDER);
            Some(archive_name(&stage_mjcf(n, dir, &folder.join(name(n)), folder, &[], &mut extra)?))
        }
        None => None,
    };
    let options = ControllerOptions {
        source: name(mjcf),
        model: archive_name(&model),
        nominal: nominal_rel,
        joints: joints.to_vec(),
        start: start.cloned(),
    };
    let mut first = Vec::new();
    stage_file(
        dir,
        Path::new(CONTROLLER_OPTIONS),
        serde_json::to_vec_pretty(&options).map_err(|e| PackageError::Glue(e.to_string()))?,
        &mut first,
    )?;
    first.extend(extra);
    Ok(first)
}

/// The folder of the controller FMU's `resources/` that holds a separate nominal MJCF and its files.
pub const NOMINAL_FOLDER: &str = "nominal";

/// Marker before the generated README section.
pub const README_START: &str = "<!-- mujoco-fmu:start -->";
/// Marker after it.
pub const README_END: &str = "<!-- mujoco-fmu:end -->";

/// The project's arm, relative to the workspace root.
pub const ARM_MJCF: &str = "models/two_link_arm.xml";

/// How to build one, for the README.
const BUILDING: &str = "\
```sh
make mujoco-fmu                                              # models/two_link_arm.xml → target/fmu/fosmc_mujoco.fmu (--plant-compat)
make mujoco-fmu MJCF=path/to/arm.xml OUT=target/fmu/arm.fmu  # any MJCF arm, the generic rules
cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- --mjcf arm.xml --out arm.fmu [--plant-compat]
```

`make fmus` builds it too. The MJCF and every file it names (meshes, textures, height fields, skins, `<include>`d \
MJCF; files in sibling folders too, with the layout of the folder that holds them all, under `resources/model/`) go \
into `resources/`, the packaging options into `resources/fosmc_mujoco.json`; the packager compiles the staged copy with MuJoCo before writing the archive. MuJoCo comes from the pinned wheel \
(`mujoco==3.17.0` in `tests/requirements.txt`): `make mujoco-lib` copies its `libmujoco.so.3.17.0` and licence texts \
into `target/mujoco-lib/`, where `.cargo/config.toml` points mujoco-rs (`MUJOCO_DYNAMIC_LINK_DIR`); nothing is \
downloaded.
";

/// The README section between the markers (without them): the semantics, the commands and the table of the
/// project's arm (`workspace`: the workspace root).
pub fn readme_section(workspace: &Path) -> Result<String, PackageError> {
    let path = workspace.join(ARM_MJCF);
    let model =
        MujocoModel::from_mjcf(&path, true).map_err(|error| PackageError::Model { path, error: Box::new(error) })?;
    Ok(format!(
        "\n<!-- Generated: `cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- --update-readme`. A test \
         checks it is in sync. -->\n\n{BUILDING}\n{OVERVIEW}\n### MuJoCo FMU of `{ARM_MJCF}` (`--plant-compat`)\n\n{}",
        fmu_glue::docs::markdown_table(&model)
    ))
}

/// Regenerate the MuJoCo FMU section of the document at `path` (`docs/mujoco.md`; the workspace root is
/// the nearest folder above it that holds `models/`).
pub fn update_readme_file(path: &Path) -> Result<(), PackageError> {
    let context = |message: String| PackageError::Readme { path: path.to_path_buf(), message };
    let readme = std::fs::read_to_string(path).map_err(|e| context(e.to_string()))?;
    let absolute = std::path::absolute(path).map_err(|e| context(e.to_string()))?;
    let workspace = absolute
        .ancestors()
        .skip(1)
        .find(|d| d.join("models").is_dir())
        .ok_or_else(|| context("no folder above it holds models/".into()))?;
    let updated = fmu_glue::docs::replace_section(&readme, README_START, README_END, &readme_section(workspace)?)
        .ok_or_else(|| context(format!("no {README_START} / {README_END} markers")))?;
    std::fs::write(path, updated).map_err(|e| context(e.to_string()))
}
