//! The FMU model (`fosmc_mujoco`): the [`Plant`] of `resources/model.xml` behind a variable table built
//! from the model by the rules of [`fosmc_mujoco::layout`].
//!
//! **Value references.** With `--plant-compat` (the project's arm) they are the plant FMU's
//! (`fosmc_plant.fmu`): parameters `disturbance_*` 7–10, `q1_0` … `dq2_0` 11–14, `step_size` 15,
//! `trial_length` 16; inputs `tau1`, `tau2` 100, 101 (then `qfrc_*`); outputs `q1` … `dq2` 200–203 (then
//! sensors); `steps_per_trial` 300; constants 400… Otherwise: parameters from 1 (`step_size`,
//! `trial_length`, then per joint `q_<j>_0`, `dq_<j>_0`), inputs from 10000 (actuators, then joints),
//! outputs from 20000 (per joint `q_<j>`, `dq_<j>`, then sensors), calculated 30000, constants 40000.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use fmu_glue::clock::Timing;
use fmu_glue::model::{Model, ModelError, ModelInfo, Tick};
use fmu_glue::variables::{Access, EnumType, Initial, Variability, Variable};

use fosmc_mujoco::layout::Layout;
use fosmc_mujoco::plant::{load_model, Plant, PlantState};
use fosmc_mujoco::MujocoError;

/// `modelIdentifier`: the model library is `binaries/linux64/fosmc_mujoco.so`.
pub const IDENTIFIER: &str = "fosmc_mujoco";
/// The MJCF inside the FMU, relative to `resources/`.
pub const MODEL_FILE: &str = "model.xml";
/// The packaging options inside the FMU, relative to `resources/`.
pub const OPTIONS_FILE: &str = "fosmc_mujoco.json";

/// How the FMU was packaged (`resources/fosmc_mujoco.json`): everything besides the MJCF that the
/// variable table depends on, so `fmi2Instantiate` builds the table (and GUID) the packager built.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// The project's arm with the plant FMU's names (`--plant-compat`).
    pub plant_compat: bool,
    /// File name of the MJCF it was packaged from (information).
    pub source: String,
    /// The MJCF inside `resources/` (`/`-separated): [`MODEL_FILE`], or, for a model that names files
    /// outside its folder, its place in the layout staged under `model/`.
    #[serde(default = "model_file", skip_serializing_if = "is_model_file")]
    pub model: String,
    /// Where the plant starts every trial by default, as the packager computed it (`arm-experiment`'s
    /// start on the same defaults or configuration); `None`: the start of [`Plant::new`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<PlantStart>,
}

/// The plant's start values recorded at packaging: per hinge and slide joint of the model (MuJoCo's
/// order, the plant's `q_<j>_0`, `dq_<j>_0`) and the trial length it restarts after.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantStart {
    pub q0: Vec<f64>,
    pub dq0: Vec<f64>,
    pub trial_length: f64,
}

impl Options {
    /// Read `resources/fosmc_mujoco.json`.
    pub fn read(resources: &Path) -> Result<Options, LoadError> {
        read_options(&resources.join(OPTIONS_FILE))
    }
}

/// The default of the options' `model`: the MJCF at the top of `resources/`.
pub(crate) fn model_file() -> String {
    MODEL_FILE.to_string()
}

pub(crate) fn is_model_file(model: &str) -> bool {
    model == MODEL_FILE
}

/// `rel` with `/` between its parts: the archive's, the options' and the GUID's separator on every platform.
pub(crate) fn archive_name(rel: &Path) -> String {
    rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect::<Vec<_>>().join("/")
}

/// `resources/<rel>` for a path the options (`options`, the file) record: refused unless it is relative
/// and stays inside `resources/`.
pub(crate) fn in_resources(resources: &Path, rel: &str, field: &str, options: &Path) -> Result<PathBuf, LoadError> {
    use std::path::Component;
    let path = Path::new(rel);
    if rel.is_empty() || !path.components().all(|c| matches!(c, Component::Normal(_))) {
        return Err(LoadError::InvalidOptions {
            path: options.to_path_buf(),
            message: format!(
                "invalid value for `{field}`: \"{rel}\" (expected a path relative to resources/ without `.` or `..`)"
            ),
        });
    }
    Ok(resources.join(path))
}

/// Why a MuJoCo FMU's model (the plant's or the arm controller's) could not be built from its files, at
/// packaging or at instantiation, with the file and the cause.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The packaging options in `resources/` could not be read.
    #[error("cannot read the FMU's {}: {message}", path.display())]
    ReadOptions { path: PathBuf, message: String },
    /// The packaging options are not what this FMU writes.
    #[error("{} is invalid: {message}", path.display())]
    InvalidOptions { path: PathBuf, message: String },
    /// A model file (the MJCF or a file it names) could not be read for its hash.
    #[error("cannot read {}: {message}", path.display())]
    Read { path: PathBuf, message: String },
    /// The files the MJCF names could not be listed.
    #[error(transparent)]
    Assets(Box<crate::assets::AssetsError>),
    /// MuJoCo, the arm's layout or the nominal model refused the model. (MuJoCo's errors are boxed here:
    /// they are large, and every constructor's `Result` carries them.)
    #[error(transparent)]
    Mujoco(Box<MujocoError>),
    /// The controlled joints of the arm `path` could not be laid out.
    #[error("{}: {error}", path.display())]
    Arm { path: PathBuf, error: Box<MujocoError> },
    /// The start values given at packaging are refused (the library's text).
    #[error("the start values: {0}")]
    StartValues(Box<fosmc::Error>),
    /// The plant's start values recorded at packaging do not fit the model.
    #[error("invalid value for the plant's start value `{field}`: {value} (expected {expected})")]
    PlantStart { field: String, value: String, expected: String },
    /// The nominal model's scale given at packaging.
    #[error("invalid value for `model_scale`: {0} (expected a finite number > 0)")]
    ModelScale(f64),
}

impl From<crate::assets::AssetsError> for LoadError {
    fn from(e: crate::assets::AssetsError) -> Self {
        LoadError::Assets(Box::new(e))
    }
}

impl From<MujocoError> for LoadError {
    fn from(e: MujocoError) -> Self {
        LoadError::Mujoco(Box::new(e))
    }
}

/// The packaging options of either MuJoCo FMU, read from `path` (JSON).
pub(crate) fn read_options<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, LoadError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| LoadError::ReadOptions { path: path.to_path_buf(), message: e.to_string() })?;
    serde_json::from_str(&text)
        .map_err(|e| LoadError::InvalidOptions { path: path.to_path_buf(), message: e.to_string() })
}

/// The model of one FMU instance.
pub struct MujocoModel {
    pub plant: Plant,
    options: Options,
    /// SHA-256 (hex) of the MJCF and every file it names: a constant of the table, so the GUID changes
    /// with the model's files and an FMU whose files were edited after packaging refuses to instantiate.
    mjcf_sha256: Arc<str>,
    table: Arc<[Variable<MujocoModel>]>,
}

impl std::fmt::Debug for MujocoModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MujocoModel")
            .field("plant", &self.plant)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

impl MujocoModel {
    /// Load `resources/model.xml` with the options of `resources/fosmc_mujoco.json`.
    pub fn from_resources(resources: &Path) -> Result<MujocoModel, LoadError> {
        let options = Options::read(resources)?;
        let mjcf = in_resources(resources, &options.model, "model", &resources.join(OPTIONS_FILE))?;
        Self::from_mjcf_with(&mjcf, options)
    }

    /// The model of an MJCF file outside an FMU (the packager checks a model with it before staging).
    pub fn from_mjcf(path: &Path, plant_compat: bool) -> Result<MujocoModel, LoadError> {
        Self::from_mjcf_started(path, plant_compat, None)
    }

    /// [`MujocoModel::from_mjcf`] starting every trial at `start` (`None`: the start of [`Plant::new`]).
    pub fn from_mjcf_started(
        path: &Path,
        plant_compat: bool,
        start: Option<&PlantStart>,
    ) -> Result<MujocoModel, LoadError> {
        let source = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        Self::from_mjcf_with(path, Options { plant_compat, source, model: model_file(), start: start.cloned() })
    }

    fn from_mjcf_with(path: &Path, options: Options) -> Result<MujocoModel, LoadError> {
        let mut plant = Plant::new(load_model(path)?, options.plant_compat)?;
        if let Some(start) = &options.start {
            apply_start(&mut plant, start)?;
        }
        let mjcf_sha256 = files_sha256(path)?.into();
        let table = table(plant.layout()).into();
        Ok(MujocoModel { plant, options, mjcf_sha256, table })
    }

    pub fn options(&self) -> &Options {
        &self.options
    }

    pub fn layout(&self) -> &Arc<Layout> {
        self.plant.layout()
    }
}

/// Start `plant` at `start`: one value per joint of its layout, finite, and a trial length >= 0.
fn apply_start(plant: &mut Plant, start: &PlantStart) -> Result<(), LoadError> {
    let n = plant.layout().joints.len();
    let refuse = |field: &str, value: String, expected: String| LoadError::PlantStart {
        field: field.to_string(),
        value,
        expected,
    };
    for (field, values) in [("q0", &start.q0), ("dq0", &start.dq0)] {
        if values.len() != n {
            return Err(refuse(
                field,
                format!("{} values", values.len()),
                format!("one per hinge and slide joint: {n}"),
            ));
        }
        if let Some((j, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let joint = &plant.layout().joints[j].element;
            return Err(refuse(&format!("{field}[{j}]"), v.to_string(), format!("a finite number (joint `{joint}`)")));
        }
    }
    if !(start.trial_length.is_finite() && start.trial_length >= 0.0) {
        return Err(refuse("trial_length", start.trial_length.to_string(), "a finite number >= 0 s".into()));
    }
    plant.settings.q0.clone_from(&start.q0);
    plant.settings.dq0.clone_from(&start.dq0);
    plant.settings.trial_length = start.trial_length;
    Ok(())
}

/// SHA-256 of `mjcf` and every file it names (relative path and content of each, in order), in hex.
pub(crate) fn files_sha256(mjcf: &Path) -> Result<String, LoadError> {
    use sha2::{Digest, Sha256};
    let root = mjcf.parent().unwrap_or(Path::new("."));
    let mut hash = Sha256::new();
    let read =
        |p: &Path| std::fs::read(p).map_err(|e| LoadError::Read { path: p.to_path_buf(), message: e.to_string() });
    hash.update(read(mjcf)?);
    for rel in crate::assets::referenced_files(mjcf)? {
        // `/` between the parts on every platform: the GUID of one archive must not depend on the host's separator.
        hash.update(archive_name(&rel).as_bytes());
        hash.update([0]);
        hash.update(read(&root.join(&rel))?);
    }
    Ok(hash.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Value-reference bands: (parameters, inputs, outputs, calculated, constants).
fn bands(compat: bool) -> [u32; 5] {
    if compat {
        [11, 100, 200, 300, 400]
    } else {
        [1, 10_000, 20_000, 30_000, 40_000]
    }
}

type M = MujocoModel;

fn table(layout: &Layout) -> Vec<Variable<M>> {
    use Variable as V;
    let compat = layout.plant_compat;
    let [mut par, mut inp, mut out, calc, mut cons] = bands(compat);
    let next = |counter: &mut u32| {
        *counter += 1;
        *counter - 1
    };
    let mut t = Vec::new();
    let s = Some("s");
    if compat {
        // The plant FMU's disturbance parameters, same names, value references (7–10) and meaning.
        t.extend(fosmc_fmu::disturbance_parameters(
            &mut fmu_glue::variables::VrBlock::from(7),
            " (qfrc_applied -= F(t_n), held over the step)",
            |m: &M| m.plant.settings.disturbance,
            |m: &mut M| &mut m.plant.settings.disturbance,
        ));
    }
    // All initial positions, then all initial velocities (the plant FMU's order).
    let mut initial = Vec::new();
    for (j, joint) in layout.joints.iter().enumerate() {
        let pos = joint.kind.units().0;
        initial.push(V::parameter(
            0,
            joint.q0.clone(),
            format!("Initial position of {} joint `{}` (every trial)", joint.kind.name(), joint.element),
            Access::real(
                Some(pos),
                move |m: &M| m.plant.settings.q0[j],
                move |m: &mut M, v| m.plant.settings.q0[j] = v,
            ),
        ));
    }
    for (j, joint) in layout.joints.iter().enumerate() {
        let vel = joint.kind.units().1;
        initial.push(V::parameter(
            0,
            joint.dq0.clone(),
            format!("Initial velocity of joint `{}`", joint.element),
            Access::real(
                Some(vel),
                move |m: &M| m.plant.settings.dq0[j],
                move |m: &mut M, v| m.plant.settings.dq0[j] = v,
            ),
        ));
    }
    let step = V::parameter(
        0,
        "step_size",
        "The MJCF's timestep (checked: it must keep this value): the plant's grid (fmi2DoStep takes any h, cut at the grid points)",
        Access::real(s, |m: &M| m.plant.settings.step_size, |m: &mut M, v| m.plant.settings.step_size = v),
    );
    let trial = V::parameter(
        0,
        "trial_length",
        "Restart from the initial state every trial_length; 0 = never",
        Access::real(s, |m: &M| m.plant.settings.trial_length, |m: &mut M, v| m.plant.settings.trial_length = v),
    );
    // The plant FMU's order (initial state, step_size, trial_length) with --plant-compat, else the FMU's
    // own parameters first.
    let params: Vec<_> = if compat {
        initial.into_iter().chain([step, trial]).collect()
    } else {
        [step, trial].into_iter().chain(initial).collect()
    };
    for mut p in params {
        p.vr = next(&mut par);
        t.push(p);
    }
    for (i, a) in layout.actuators.iter().enumerate() {
        let what = match a.unit {
            Some(_) => {
                format!("Generalised force of actuator `{}` ({}: a direct motor), held over the step", a.name, a.target)
            }
            None => format!("ctrl of actuator `{}` ({}), held over the step", a.name, a.target),
        };
        t.push(V::input(
            next(&mut inp),
            a.name.clone(),
            what,
            Access::real(a.unit, move |m: &M| m.plant.ctrl[i], move |m: &mut M, v| m.plant.ctrl[i] = v),
        ));
    }
    for (j, joint) in layout.joints.iter().enumerate() {
        let (_, _, force) = joint.kind.units();
        t.push(V::input(
            next(&mut inp),
            joint.qfrc.clone(),
            match &joint.drive {
                Some(d) => format!(
                    "Generalised force on joint `{}` through actuator `{}` (ctrl += qfrc / {}: clamped at its ranges), held over the step",
                    joint.element, d.name, d.torque_per_ctrl
                ),
                None => format!("Applied generalised force on joint `{}` (qfrc_applied), held over the step", joint.element),
            },
            Access::real(Some(force), move |m: &M| m.plant.qfrc[j], move |m: &mut M, v| m.plant.qfrc[j] = v),
        ));
    }
    let (cont, calculated) = (Variability::Continuous, Initial::Calculated);
    for (j, joint) in layout.joints.iter().enumerate() {
        let pos = joint.kind.units().0;
        let what = format!("Position of joint `{}` (qpos)", joint.element);
        t.push(
            V::output(
                next(&mut out),
                joint.q.clone(),
                what,
                cont,
                calculated,
                Access::real_out(Some(pos), move |m: &M| m.plant.q(j)),
            )
            .depending_on(&[joint.q0.as_str()]),
        );
    }
    for (j, joint) in layout.joints.iter().enumerate() {
        let vel = joint.kind.units().1;
        let what = format!("Velocity of joint `{}` (qvel)", joint.element);
        t.push(
            V::output(
                next(&mut out),
                joint.dq.clone(),
                what,
                cont,
                calculated,
                Access::real_out(Some(vel), move |m: &M| m.plant.dq(j)),
            )
            .depending_on(&[joint.dq0.as_str()]),
        );
    }
    // Free and ball joints of the scene: every qpos (position, quaternion) and qvel component.
    for joint in &layout.multi_joints {
        for (k, name) in joint.q.iter().enumerate() {
            let adr = joint.qpos + k;
            let what = format!("qpos component {} of {} joint `{}`", k + 1, joint.kind, joint.element);
            t.push(V::output(
                next(&mut out),
                name.clone(),
                what,
                cont,
                calculated,
                Access::real_out(None, move |m: &M| m.plant.qpos_at(adr)),
            ));
        }
        for (k, name) in joint.dq.iter().enumerate() {
            let adr = joint.dof + k;
            let what = format!("qvel component {} of {} joint `{}`", k + 1, joint.kind, joint.element);
            t.push(V::output(
                next(&mut out),
                name.clone(),
                what,
                cont,
                calculated,
                Access::real_out(None, move |m: &M| m.plant.qvel_at(adr)),
            ));
        }
    }
    let state_parameters: Vec<&str> = layout.joints.iter().flat_map(|j| [j.q0.as_str(), j.dq0.as_str()]).collect();
    for sensor in &layout.sensors {
        for (k, name) in sensor.names.iter().enumerate() {
            let adr = sensor.adr + k;
            let what = if sensor.names.len() == 1 {
                format!("Sensor `{}` at the communication point", sensor.element)
            } else {
                format!("Value {} of sensor `{}` at the communication point", k + 1, sensor.element)
            };
            t.push(
                V::output(
                    next(&mut out),
                    name.clone(),
                    what,
                    cont,
                    calculated,
                    Access::real_out(None, move |m: &M| m.plant.sensor(adr)),
                )
                .depending_on(&state_parameters),
            );
        }
    }
    t.push(V::calculated(
        calc,
        "steps_per_trial",
        "round(trial_length / step_size); 0 = endless",
        &["trial_length", "step_size"],
        Access::integer_out(|m: &M| m.plant.steps_per_trial().min(i32::MAX as u64) as i32),
    ));
    t.push(V::constant(
        next(&mut cons),
        "library_version",
        "Version of the fosmc MuJoCo FMU",
        Access::string(|_: &M| env!("CARGO_PKG_VERSION").to_string()),
    ));
    t.push(V::constant(
        next(&mut cons),
        "mjcf_sha256",
        "SHA-256 of resources/model.xml and the files it names (in the GUID: edited model files are refused)",
        Access::string(|m: &M| m.mjcf_sha256.to_string()),
    ));
    t.push(V::constant(
        next(&mut cons),
        "mujoco_version",
        "Version of the MuJoCo library inside (binaries/linux64/libmujoco.so.*)",
        Access::string(|_: &M| fosmc_mujoco::ffi::mujoco_version()),
    ));
    t
}

impl Model for MujocoModel {
    type State = PlantState;

    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError> {
        let dir: PathBuf = resources
            .ok_or_else(|| ModelError::NoResources {
                loads: format!("the MuJoCo FMU loads its model from resources/{MODEL_FILE} of the FMU"),
            })?
            .to_path_buf();
        MujocoModel::from_resources(&dir).map_err(ModelError::failed)
    }

    fn info(&self) -> ModelInfo {
        let l = self.layout();
        let arm = if l.plant_compat { " (the project's two-link arm, a drop-in for fosmc_plant.fmu)" } else { "" };
        ModelInfo {
            identifier: IDENTIFIER.to_string(),
            description: format!(
                "MuJoCo {} mj_step on the MJCF model `{}`{arm}: {} actuators, {} joints, {} sensors; inputs held over \
                 each step, restart every trial_length (fosmc).",
                fosmc_mujoco::ffi::mujoco_version(),
                l.model_name,
                l.actuators.len(),
                l.joints.len(),
                l.sensors.len()
            ),
            default_experiment: (
                0.0,
                if l.plant_compat { 10.0 * self.plant.settings.trial_length } else { 1.0 },
                l.timestep,
            ),
        }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        Arc::clone(&self.table)
    }

    fn enum_types(&self) -> Vec<&'static EnumType> {
        Vec::new()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.plant.initialize().map_err(ModelError::failed)
    }

    fn timing(&self) -> Timing {
        Timing::Continuous { step: self.layout().timestep }
    }

    fn progress(state: &PlantState) -> (Timing, u64) {
        (Timing::Continuous { step: state.settings.step_size }, state.counters.steps)
    }

    fn step(&mut self, tick: Tick, events: &mut Vec<String>) -> Result<(), ModelError> {
        let Tick::Span(span) = tick else {
            return Err(ModelError::WrongTick { model: "MuJoCo plant", tick: "sampled" });
        };
        self.plant.advance(span.from, span.h, span.completes, events).map_err(ModelError::failed)
    }

    fn end_step(&mut self) -> Result<(), ModelError> {
        self.plant.end_step().map_err(ModelError::failed)
    }

    fn take_warnings(&mut self) -> Vec<String> {
        self.plant.take_warnings()
    }

    fn save(&self) -> PlantState {
        self.plant.save()
    }

    fn restore(&mut self, state: &PlantState) -> Result<(), ModelError> {
        self.plant.restore(state).map_err(ModelError::failed)
    }
}
