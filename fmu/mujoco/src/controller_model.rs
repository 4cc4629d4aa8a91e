//! The controller FMU of an MJCF arm (`fosmc_arm_controller`): the n-joint
//! [`fosmc::ArmController`] with MuJoCo's inverse dynamics of the arm as its nominal model
//! (`ρ · mj_inverse` of `resources/model.xml`, or of a separate nominal MJCF), behind a variable table
//! built from the MJCF's joints.
//!
//! **Variables.** The two-link controller FMU's scalar parameters with the same names (`method`,
//! `sample_time`, `lambda`, `k`, `beta`, `gamma`, `Gamma`, `rbf_width`, `learning_gain`, `trial_length`,
//! `model_scale`, `reference`, `fractional_method`, `memory_length`, `oustaloup_*`, `boundary_layer`,
//! `keep_weights`, `disturbance_feedforward`), value references 1–20; per joint `<j>` (MJCF joint name,
//! MuJoCo's order) the parameters `c_<j>`, `amplitude_<j>`, `omega_<j>`, `phase_<j>`, `offset_<j>`,
//! `step_<j>`, `tau_max_<j>` (100 + 10·i + 0…6; `tau_max_<j>` is the joint's torque limit, every method's
//! `tau_<j>` saturating at ±`tau_max_<j>`, its start the MJCF's limit — the tightest of the joint's motor
//! ctrlrange × gear, its actuator's forcerange × gear and its actuatorfrcrange — and **0 meaning no limit**,
//! the start of a joint the MJCF sets none for), the inputs `q_<j>`, `dq_<j>` and, for `reference = external`, `qd_<j>`,
//! `dqd_<j>`, `ddqd_<j>` (10000…), the outputs `tau_<j>`, `e_<j>`, `de_<j>`, `s_<j>`, `f_hat_<j>` and `trial`
//! (20000…). `tau_<j>` is the joint's generalised force: connect it to the MuJoCo plant FMU's
//! `qfrc_<j>`. A sampled, zero-order-hold element on the grid `k·sample_time`, as the two-link
//! controller FMU: a sample at the first communication point at or after each grid point, on the inputs
//! set there, its outputs held until the next (the glue's clock, [`fmu_glue::clock`]).
//!
//! **Direct feedthrough**, as in the two-link controller FMU and with the same machinery (the glue's
//! [`fmu_glue::Feedthrough`]): the torque of the sample at `t` is a function of the measurement at `t`,
//! so once inputs were set after a step (or in initialization mode), reading an output computes the
//! outputs of the sample at `t` without changing the controller ([`fosmc::ArmController::peek`]) — once:
//! reading again or setting the same values again changes nothing, setting other values computes them
//! again from the same state. `fmi2DoStep(t, h)` commits that sample ([`fosmc::ArmController::commit`],
//! without computing it again; taking it in place if nothing was read ahead); until inputs are set again the outputs keep its
//! values. So a master that sets the inputs, steps, then reads (Gauss–Seidel) and one that sets, reads,
//! then steps (fmpy's container FMU, a `sequential` schedule) run the same loop, bit for bit. The
//! modelDescription declares it: `tau_<j>` depends on every input (the nominal model couples the joints,
//! and the external reference of every joint enters it), `e_<j>` on `q_<j>`, `qd_<j>`, `de_<j>` on
//! `dq_<j>`, `dqd_<j>`, and `s_<j>`, `f_hat_<j>` on the four of joint `<j>`. A master that reads every
//! output before it sets any input still sees the torque one sample late: no FMU can avoid that.
//!
//! **Defaults for the arm**: `sample_time` is the MJCF's timestep (the MuJoCo plant FMU's step), and each
//! joint's sine reference is the arm's default (about its keyframe or fitted to its range,
//! [`fosmc_mujoco::layout::Layout::default_reference`]), where the plant FMU starts by default; the other
//! parameters are the library's — or, when the packager recorded start values ([`StartValues`] in
//! `resources/fosmc_arm_controller.json`: sized to the arm, or from an `arm-experiment` configuration),
//! those.
//!
//! **Refused** at packaging and at instantiation, naming the element: an arm the controller cannot drive
//! ([`fosmc_mujoco::arm::ControlledArm`]: no hinge or slide joint, a controlled joint whose actuator has
//! activation dynamics or pushes one way only; the controlled joints are the MJCF's actuated hinge and
//! slide joints, or all of them in a model without actuators on them, the rest being the scene), a nominal
//! MJCF whose joints are not the arm's, model files edited after packaging (their SHA-256 is in the GUID),
//! and at `fmi2ExitInitializationMode` a reference outside a joint's range.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use fmu_glue::clock::Timing;
use fmu_glue::feedthrough::{Feedthrough, SameBits, Sampler};
use fmu_glue::model::{Model, ModelError, ModelInfo, Tick};
use fmu_glue::variables::{Access, EnumType, Initial, Variability, Variable};
use fosmc::nominal::Scaled;
use fosmc::{ArmController, ArmControllerConfig, ArmControllerState, ArmOutput, JointSetpoint, Method, Reference};
use fosmc_fmu::controller_parameters::{
    controller_fmu_name, controller_parameters, reference_items, rename_fields, Descriptions, IntegerParameters, Places,
};

use crate::model::LoadError;
use fosmc_mujoco::arm::ControlledArm;
use fosmc_mujoco::layout::JointKind;
use fosmc_mujoco::nominal::MujocoNominal;
use fosmc_mujoco::plant::load_model;

/// `modelIdentifier`: the model library is `binaries/linux64/fosmc_arm_controller.so`.
pub const IDENTIFIER: &str = "fosmc_arm_controller";
/// The arm's MJCF inside the FMU, relative to `resources/`.
pub const MODEL_FILE: &str = "model.xml";
/// The packaging options inside the FMU, relative to `resources/`.
pub const OPTIONS_FILE: &str = "fosmc_arm_controller.json";
/// How the FMU was packaged (`resources/fosmc_arm_controller.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// File name of the arm's MJCF it was packaged from (information).
    pub source: String,
    /// The arm's MJCF inside `resources/` (`/`-separated): [`MODEL_FILE`], or, for an arm that names
    /// files outside its folder, its place in the layout staged under `model/`.
    #[serde(default = "crate::model::model_file", skip_serializing_if = "crate::model::is_model_file")]
    pub model: String,
    /// The separate nominal MJCF, relative to `resources/` (`None`: the arm's own MJCF).
    pub nominal: Option<String>,
    /// The controlled joints by MJCF name, as packaged (`--joints`); empty: the MJCF's actuated hinge and
    /// slide joints (or all of them in a model whose actuators drive none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joints: Vec<String>,
    /// The parameters' start values, as the packager computed them (sized to the arm as `arm-experiment`
    /// sizes them, or read from a `configs/<method>.toml`); `None`: the library's defaults for the arm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<StartValues>,
}

/// The controller FMU's start values: a whole controller configuration (its per-joint gains
/// `per_joint`, which have no variables, are kept from it: a scalar parameter sets the joints whose list
/// is empty) and the nominal model's scale ρ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartValues {
    /// Its joints without a torque limit (`inf`) written as 0 in the JSON, which has no infinity (a
    /// limit must be > 0, so 0 means nothing else; the FMU's `tau_max_<j>` says no limit the same way).
    #[serde(with = "unlimited_as_zero")]
    pub controller: ArmControllerConfig,
    pub model_scale: f64,
}

/// [`StartValues::controller`] through JSON: an infinite torque limit (a joint without one, beside
/// joints with one: a servo without forcerange) as 0 and back; JSON would write `inf` as `null` and
/// refuse to read it back.
mod unlimited_as_zero {
    use fosmc::ArmControllerConfig;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(config: &ArmControllerConfig, s: S) -> Result<S::Ok, S::Error> {
        let mut written = config.clone();
        written.torque_limit.iter_mut().filter(|l| l.is_infinite()).for_each(|l| *l = 0.0);
        written.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ArmControllerConfig, D::Error> {
        let mut config = ArmControllerConfig::deserialize(d)?;
        config.torque_limit.iter_mut().filter(|l| **l == 0.0).for_each(|l| *l = f64::INFINITY);
        Ok(config)
    }
}

impl Options {
    /// Read `resources/fosmc_arm_controller.json`.
    pub fn read(resources: &Path) -> Result<Options, LoadError> {
        crate::model::read_options(&resources.join(OPTIONS_FILE))
    }
}

/// The items of the `reference` Integer parameter.
pub static REFERENCE: EnumType = EnumType {
    name: "ArmReference",
    description: "Which reference the controller tracks",
    items: || {
        reference_items(|r| match r {
            Reference::Sine => "per joint: offset_j + amplitude_j sin(omega_j t + phase_j) (trial-local time)",
            Reference::Step => "per joint: qd = step_j, zero rates",
            Reference::External => "the inputs qd_j, dqd_j, ddqd_j",
        })
    },
};

/// A library error with the FMU's variable names.
fn fmu_error(err: fosmc::Error) -> ModelError {
    rename_fields(err, controller_fmu_name)
}

/// The outputs of one sample (zeros and trial 1 before the first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Outputs {
    tau: Vec<f64>,
    e: Vec<f64>,
    de: Vec<f64>,
    s: Vec<f64>,
    f_hat: Vec<f64>,
    trial: usize,
    /// Index of the sample within its trial (for the trial-boundary event).
    sample: usize,
}

impl SameBits for Outputs {
    fn same_bits(&self, other: &Self) -> bool {
        fn numbers(o: &Outputs) -> [&Vec<f64>; 5] {
            [&o.tau, &o.e, &o.de, &o.s, &o.f_hat]
        }
        numbers(self).iter().zip(numbers(other)).all(|(a, b)| a.same_bits(b))
            && (self.trial, self.sample) == (other.trial, other.sample)
    }
}

impl Outputs {
    fn zeros(n: usize) -> Self {
        Outputs {
            tau: vec![0.0; n],
            e: vec![0.0; n],
            de: vec![0.0; n],
            s: vec![0.0; n],
            f_hat: vec![0.0; n],
            trial: 1,
            sample: 0,
        }
    }

    fn sizes(&self) -> [usize; 5] {
        [self.tau.len(), self.e.len(), self.de.len(), self.s.len(), self.f_hat.len()]
    }
}

/// The inputs a sample is computed from, per joint: the measurement and the external reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmInputs {
    q: Vec<f64>,
    dq: Vec<f64>,
    external: Vec<JointSetpoint>,
}

impl ArmInputs {
    fn zeros(n: usize) -> Self {
        ArmInputs { q: vec![0.0; n], dq: vec![0.0; n], external: vec![JointSetpoint::default(); n] }
    }

    fn sizes(&self) -> [usize; 3] {
        [self.q.len(), self.dq.len(), self.external.len()]
    }
}

impl SameBits for ArmInputs {
    fn same_bits(&self, other: &Self) -> bool {
        let setpoint = |p: &JointSetpoint| [p.qd, p.dqd, p.ddqd];
        self.q.same_bits(&other.q)
            && self.dq.same_bits(&other.dq)
            && self.external.len() == other.external.len()
            && self.external.iter().zip(&other.external).all(|(a, b)| setpoint(a).same_bits(&setpoint(b)))
    }
}

/// The running controller of the FMU.
type TwoLinkController = ArmController<Scaled<MujocoNominal>>;

/// What `fmi2GetFMUstate` saves: parameters, inputs, outputs and the controller's learned state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFmuState {
    config: ArmControllerConfig,
    model_scale: f64,
    ints: IntegerParameters,
    inputs: ArmInputs,
    /// The last committed sample's outputs.
    outputs: Outputs,
    /// The running controller's state (None before initialization, unless an output was read in
    /// initialization mode).
    controller: Option<ArmControllerState>,
    /// Samples committed since initialization.
    steps: u64,
    /// `fmi2ExitInitializationMode` succeeded.
    initialized: bool,
    /// Inputs set since the last step, and the sample at the current communication point computed ahead
    /// of `fmi2DoStep` (direct feedthrough), peeked at the running controller.
    feedthrough: Feedthrough<ArmInputs, Outputs>,
}

/// The controller of one FMU instance.
pub struct ArmControllerModel {
    arm: Arc<ControlledArm>,
    /// The nominal MJCF (the arm's `model.xml` or the separate one), loaded at initialization.
    nominal_file: PathBuf,
    options: Options,
    state: ControllerFmuState,
    controller: Option<TwoLinkController>,
    sha256: Arc<str>,
    table: Arc<[Variable<ArmControllerModel>]>,
}

impl std::fmt::Debug for ArmControllerModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArmControllerModel")
            .field("arm", &self.arm)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

impl ArmControllerModel {
    /// Load `resources/model.xml` (and the nominal MJCF the options name) and check them.
    pub fn from_resources(resources: &Path) -> Result<ArmControllerModel, LoadError> {
        let options = Options::read(resources)?;
        let file = resources.join(OPTIONS_FILE);
        let arm = crate::model::in_resources(resources, &options.model, "model", &file)?;
        let nominal =
            options.nominal.as_ref().map(|n| crate::model::in_resources(resources, n, "nominal", &file)).transpose()?;
        Self::from_files(&arm, nominal.as_deref(), options)
    }

    /// The model of an arm MJCF (and a separate nominal MJCF) outside an FMU: the packager checks them
    /// with it before staging.
    pub fn from_mjcf(arm: &Path, nominal: Option<&Path>) -> Result<ArmControllerModel, LoadError> {
        Self::from_mjcf_joints(arm, nominal, &[])
    }

    /// [`ArmControllerModel::from_mjcf`] controlling the joints `joints` (MJCF names; empty: the default ones).
    pub fn from_mjcf_joints(
        arm: &Path,
        nominal: Option<&Path>,
        joints: &[String],
    ) -> Result<ArmControllerModel, LoadError> {
        Self::from_mjcf_started(arm, nominal, joints, None)
    }

    /// [`ArmControllerModel::from_mjcf_joints`] with the parameters' start values `start` (`None`: the
    /// library's defaults for the arm).
    pub fn from_mjcf_started(
        arm: &Path,
        nominal: Option<&Path>,
        joints: &[String],
        start: Option<&StartValues>,
    ) -> Result<ArmControllerModel, LoadError> {
        let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let options = Options {
            source: name(arm),
            model: crate::model::model_file(),
            nominal: nominal.map(name),
            joints: joints.to_vec(),
            start: start.cloned(),
        };
        Self::from_files(arm, nominal, options)
    }

    fn from_files(arm_file: &Path, nominal: Option<&Path>, options: Options) -> Result<ArmControllerModel, LoadError> {
        let arm_model = load_model(arm_file)?;
        let arm = Arc::new(
            ControlledArm::of_joints(&arm_model, Some(&options.joints))
                .map_err(|error| LoadError::Arm { path: arm_file.to_path_buf(), error: Box::new(error) })?,
        );
        let nominal_file = nominal.unwrap_or(arm_file).to_path_buf();
        // Check the nominal model now, so that a mismatch is refused at packaging and instantiation.
        MujocoNominal::new(if nominal.is_some() { load_model(&nominal_file)? } else { arm_model }, &arm)?;
        let mut sha = crate::model::files_sha256(arm_file)?;
        if let Some(n) = nominal {
            sha.push_str(&crate::model::files_sha256(n)?);
        }
        let n = arm.dof();
        // The library's defaults, but sampled at the MJCF's timestep (the plant FMU's step, so the pair runs
        // together as packaged) and each joint's reference fitted to its range.
        let mut config = match &options.start {
            Some(start) => arm.defaults(start.controller.clone()),
            None => arm.defaults(ArmControllerConfig {
                method: Method::Ismc,
                sample_time: arm.timestep,
                ..ArmControllerConfig::default()
            }),
        };
        // One limit per joint behind the `tau_max_<j>` parameters; `inf` (the parameter's 0) where the
        // MJCF sets none: saturating at ±inf changes no torque.
        if config.torque_limit.is_empty() {
            config.torque_limit = vec![f64::INFINITY; n];
        }
        let d = fosmc::TwoLinkControllerConfig::default();
        let ints = IntegerParameters::of(config.method, config.reference.kind, &config.fractional);
        let model_scale = options.start.as_ref().map_or(d.model_scale, |s| s.model_scale);
        if let Some(start) = &options.start {
            // Checked now, so that packaging refuses start values the FMU would refuse at initialization.
            let names = arm.names();
            config
                .validate_named(n, &|i, field| format!("{field}_{}", names[i]))
                .map_err(|e| LoadError::StartValues(Box::new(e)))?;
            arm.check_reference(&config.reference)?;
            if !(start.model_scale > 0.0 && start.model_scale.is_finite()) {
                return Err(LoadError::ModelScale(start.model_scale));
            }
        }
        let state = ControllerFmuState {
            config,
            model_scale,
            ints,
            inputs: ArmInputs::zeros(n),
            outputs: Outputs::zeros(n),
            controller: None,
            steps: 0,
            initialized: false,
            feedthrough: Feedthrough::default(),
        };
        let table = table(&arm).into();
        Ok(ArmControllerModel { arm, nominal_file, options, state, controller: None, sha256: sha.into(), table })
    }

    /// The arm it controls.
    pub fn arm(&self) -> &ControlledArm {
        &self.arm
    }

    pub fn options(&self) -> &Options {
        &self.options
    }

    /// round(T / dt), or 0 for an endless trial or values that do not make sense (yet).
    fn samples_per_trial(&self) -> i32 {
        let (t, dt) = (self.state.config.trial_length, self.state.config.sample_time);
        if t > 0.0 && dt > 0.0 && t.is_finite() && dt.is_finite() {
            (t / dt).round().min(i32::MAX as f64) as i32
        } else {
            0
        }
    }

    /// The configuration the parameters describe, checked, and the controller built from it.
    fn build(&self) -> Result<(ArmControllerConfig, TwoLinkController), ModelError> {
        self.parameters().build()
    }

    fn parameters(&self) -> Parameters<'_> {
        Parameters {
            arm: &self.arm,
            nominal_file: &self.nominal_file,
            config: &self.state.config,
            ints: &self.state.ints,
            model_scale: self.state.model_scale,
        }
    }

    /// What the outputs show: the sample the current inputs give (if read ahead), else the last one.
    fn shown(&self) -> &Outputs {
        self.state.feedthrough.shown(&self.state.inputs).unwrap_or(&self.state.outputs)
    }
}

/// What builds a controller: the arm, its nominal MJCF and the parameters (borrowed apart from the
/// feedthrough state, which drives the controller while they build it).
struct Parameters<'a> {
    arm: &'a ControlledArm,
    nominal_file: &'a Path,
    config: &'a ArmControllerConfig,
    ints: &'a IntegerParameters,
    model_scale: f64,
}

impl Parameters<'_> {
    fn build(&self) -> Result<(ArmControllerConfig, TwoLinkController), ModelError> {
        let mut config = self.config.clone();
        (config.method, config.reference.kind) = self.ints.decode(&REFERENCE, &mut config.fractional)?;
        let names = self.arm.names();
        // tau_max_<j> = 0 means "no limit" (stored as inf); anything else must be a limit > 0.
        for (i, &l) in config.torque_limit.iter().enumerate() {
            if l.is_nan() || l < 0.0 {
                return Err(ModelError::Failed(format!(
                    "invalid value for `tau_max_{}`: {l} (expected 0 for no limit, or the joint's torque limit > 0)",
                    names[i]
                )));
            }
        }
        config
            .validate_named(names.len(), &|i, field| {
                if field == "torque_limit" {
                    format!("tau_max_{}", names[i])
                } else {
                    format!("{field}_{}", names[i])
                }
            })
            .map_err(fmu_error)?;
        self.arm.check_reference(&config.reference).map_err(|e| ModelError::Failed(e.to_string()))?;
        let model = load_model(self.nominal_file).map_err(|e| ModelError::Failed(e.to_string()))?;
        let nominal = Scaled::new(
            MujocoNominal::new(model, self.arm).map_err(|e| ModelError::Failed(e.to_string()))?,
            self.model_scale,
        )
        .map_err(fmu_error)?;
        let controller = ArmController::new_validated(config.clone(), nominal)
            .map_err(fmu_error)?
            .with_joint_names(&names)
            .map_err(fmu_error)?;
        Ok((config, controller))
    }
}

/// The running controller as the feedthrough machinery drives it.
struct Running<'a> {
    controller: &'a mut Option<TwoLinkController>,
    parameters: Parameters<'a>,
}

/// A [`Running`] of the model `$m`, borrowing its fields apart from `$m.state.feedthrough`,
/// `$m.state.inputs` and `$m.state.outputs`.
macro_rules! running {
    ($m:expr) => {
        Running {
            controller: &mut $m.controller,
            parameters: Parameters {
                arm: &$m.arm,
                nominal_file: &$m.nominal_file,
                config: &$m.state.config,
                ints: &$m.state.ints,
                model_scale: $m.state.model_scale,
            },
        }
    };
}

/// The external setpoints a controller samples with, if its reference is external (the controller's own
/// reference decides: in initialization mode the parameters' may not be decoded yet).
fn external<'a>(controller: &TwoLinkController, inputs: &'a ArmInputs) -> Option<&'a [JointSetpoint]> {
    (controller.config().reference.kind == Reference::External).then_some(&inputs.external[..])
}

/// A sample's outputs into the outputs' own buffers (no allocation).
fn write_outputs(out: &ArmOutput, o: &mut Outputs) {
    for (i, j) in out.joints.iter().enumerate() {
        (o.tau[i], o.e[i], o.de[i], o.s[i], o.f_hat[i]) = (out.tau[i], j.e, j.de, j.s, j.f_hat);
    }
    (o.trial, o.sample) = (out.trial, out.sample);
}

impl Running<'_> {
    fn controller(&mut self) -> Result<&mut TwoLinkController, ModelError> {
        self.controller.as_mut().ok_or(ModelError::NotInitialized { model: "controller" })
    }
}

impl Sampler<ArmInputs, Outputs> for Running<'_> {
    /// Into the controller's output buffer, its state unchanged (`ArmController::peek`).
    fn peek(&mut self, inputs: &ArmInputs, o: &mut Outputs) -> Result<bool, ModelError> {
        if self.controller.is_none() {
            // Initialization mode: a controller from the parameters as they are now.
            match self.parameters.build() {
                Ok((_, c)) => *self.controller = Some(c),
                // Invalid parameters: the outputs keep their start values; fmi2ExitInitializationMode names the problem.
                Err(_) => return Ok(false),
            }
        }
        let controller = self.controller()?;
        let external = external(controller, inputs);
        write_outputs(controller.peek(&inputs.q, &inputs.dq, external).map_err(fmu_error)?, o);
        Ok(true)
    }

    /// The controller's last peek is the pending sample's (every read ahead peeks; a restored state
    /// with a pending sample peeks it again).
    fn commit(&mut self, _inputs: &ArmInputs, _out: &Outputs) -> Result<(), ModelError> {
        self.controller()?.commit().map(|_| ()).map_err(fmu_error)
    }

    /// In place on the running controller, into the outputs' own buffers (no allocation): this is
    /// `fmi2DoStep`'s path when nothing was read ahead.
    fn sample(&mut self, inputs: &ArmInputs, o: &mut Outputs) -> Result<(), ModelError> {
        let controller = self.controller()?;
        let external = external(controller, inputs);
        write_outputs(controller.sample(&inputs.q, &inputs.dq, external).map_err(fmu_error)?, o);
        Ok(())
    }
}

type M = ArmControllerModel;

/// `Access::Real` of a place in the model's state.
macro_rules! real {
    ($unit:expr, |$m:ident| $place:expr) => {
        Access::real($unit, move |$m: &M| $place, move |$m: &mut M, v: f64| $place = v)
    };
}

/// `Access::Real` of an input: setting it marks the inputs as new (the outputs follow them).
macro_rules! real_in {
    ($unit:expr, |$m:ident| $place:expr) => {
        Access::real(
            $unit,
            move |$m: &M| $place,
            move |$m: &mut M, v: f64| {
                $place = v;
                $m.state.feedthrough.inputs_set();
            },
        )
    };
}

fn table(arm: &ControlledArm) -> Vec<Variable<M>> {
    use Variable as V;
    let per_s = Some("1/s");
    let rad_s = Some("rad/s");
    let rad_s2 = Some("rad/s2");
    let places = Places {
        config: |m: &M| &m.state.config,
        config_mut: |m: &mut M| &mut m.state.config,
        ints: |m: &M| &m.state.ints,
        ints_mut: |m: &mut M| &mut m.state.ints,
        model_scale: |m: &M| m.state.model_scale,
        set_model_scale: |m: &mut M, v| m.state.model_scale = v,
    };
    let descriptions = Descriptions {
        sample_time: "Sample time dt (default: the MJCF's timestep): one sample at every grid point k·dt, outputs held in between (any master step)",
        model_scale: "rho: the nominal model is rho mj_inverse of the nominal MJCF; 1 = that model exactly",
        reference: format!("Reference (sine and step: the parameters per joint; external: the inputs qd_*): {}", REFERENCE.legend()),
        disturbance_feedforward: "Add the known disturbance F(t) to every joint's torque",
    };
    let mut t = controller_parameters(places, descriptions, Vec::new());
    // tau of every joint depends on every input: the nominal model couples the joints, and the external
    // reference of every joint enters it.
    let all_inputs: Vec<String> = ["q", "dq", "qd", "dqd", "ddqd"]
        .iter()
        .flat_map(|k| arm.joints.iter().map(move |joint| format!("{k}_{}", joint.name)))
        .collect();
    for (i, joint) in arm.joints.iter().enumerate() {
        let (pos, vel, force) = joint.kind.units();
        let acc = match joint.kind {
            JointKind::Hinge => rad_s2,
            JointKind::Slide => Some("m/s2"),
        };
        let j = &joint.name;
        let vr = 100 + 10 * i as u32;
        t.push(V::parameter(
            vr,
            format!("c_{j}"),
            format!("Surface gain c of joint `{j}`"),
            real!(per_s, |m| m.state.config.c[i]),
        ));
        t.push(V::parameter(
            vr + 1,
            format!("amplitude_{j}"),
            format!("Sine reference amplitude of joint `{j}`"),
            real!(Some(pos), |m| m.state.config.reference.joints[i].amplitude),
        ));
        t.push(V::parameter(
            vr + 2,
            format!("omega_{j}"),
            format!("Sine reference angular frequency of joint `{j}`"),
            real!(rad_s, |m| m.state.config.reference.joints[i].omega),
        ));
        t.push(V::parameter(
            vr + 3,
            format!("phase_{j}"),
            format!("Sine reference phase of joint `{j}`"),
            real!(Some("rad"), |m| m.state.config.reference.joints[i].phase),
        ));
        t.push(V::parameter(
            vr + 4,
            format!("offset_{j}"),
            format!("Sine reference centre of joint `{j}`"),
            real!(Some(pos), |m| m.state.config.reference.joints[i].offset),
        ));
        t.push(V::parameter(
            vr + 5,
            format!("step_{j}"),
            format!("Step reference target of joint `{j}`"),
            real!(Some(pos), |m| m.state.config.reference.joints[i].step),
        ));
        // 0 = no limit: FMI 2.0 has no portable infinity for a start value.
        let limit_from = match (&joint.torque_limit, &joint.actuator) {
            (Some(_), Some((a, _))) => format!("start: the MJCF's limit for it, through actuator `{a}`"),
            (Some(_), None) => "start: the joint's actuatorfrcrange in the MJCF".to_string(),
            (None, _) => "start: 0, the MJCF sets no limit".to_string(),
        };
        t.push(V::parameter(
            vr + 6,
            format!("tau_max_{j}"),
            format!("Torque limit of joint `{j}`: every method's tau_{j} saturates at +-tau_max_{j}; 0 = no limit ({limit_from})"),
            Access::real(
                Some(force),
                move |m: &M| { let l = m.state.config.torque_limit[i]; if l.is_finite() { l } else { 0.0 } },
                move |m: &mut M, v: f64| m.state.config.torque_limit[i] = if v == 0.0 { f64::INFINITY } else { v },
            ),
        ));
        let vr = 10_000 + 10 * i as u32;
        t.push(V::input(
            vr,
            format!("q_{j}"),
            format!("Measured position of joint `{j}`"),
            real_in!(Some(pos), |m| m.state.inputs.q[i]),
        ));
        t.push(V::input(
            vr + 1,
            format!("dq_{j}"),
            format!("Measured velocity of joint `{j}`"),
            real_in!(Some(vel), |m| m.state.inputs.dq[i]),
        ));
        t.push(V::input(
            vr + 2,
            format!("qd_{j}"),
            format!("External reference position of joint `{j}` (reference = external)"),
            real_in!(Some(pos), |m| m.state.inputs.external[i].qd),
        ));
        t.push(V::input(
            vr + 3,
            format!("dqd_{j}"),
            format!("External reference velocity of joint `{j}`"),
            real_in!(Some(vel), |m| m.state.inputs.external[i].dqd),
        ));
        t.push(V::input(
            vr + 4,
            format!("ddqd_{j}"),
            format!("External reference acceleration of joint `{j}`"),
            real_in!(acc, |m| m.state.inputs.external[i].ddqd),
        ));
        // Outputs 20000…: the sample at the communication point (direct feedthrough from the inputs it
        // uses, see the module documentation), held over [t, t+h) and until inputs are set again.
        let vr = 20_000 + 10 * i as u32;
        let (disc, exact) = (Variability::Discrete, Initial::Exact);
        let out = |vr: u32, name: String, what: String, unit: Option<&'static str>, get: fn(&Outputs) -> &Vec<f64>| {
            V::output(vr, name, what, disc, exact, Access::real_out(unit, move |m: &M| get(m.shown())[i]))
        };
        let own = |kinds: &[&str]| kinds.iter().map(|k| format!("{k}_{j}")).collect::<Vec<_>>();
        t.push(out(vr, format!("tau_{j}"), format!("Generalised force on joint `{j}` of the sample at t, held over [t, t+h): connect to the plant's qfrc_{j}"), Some(force), |o| &o.tau).with_feedthrough(&all_inputs));
        t.push(
            out(vr + 1, format!("e_{j}"), format!("Tracking error of joint `{j}` of the sample"), Some(pos), |o| &o.e)
                .with_feedthrough(&own(&["q", "qd"])),
        );
        t.push(
            out(vr + 2, format!("de_{j}"), format!("Velocity error of joint `{j}`"), Some(vel), |o| &o.de)
                .with_feedthrough(&own(&["dq", "dqd"])),
        );
        t.push(
            out(vr + 3, format!("s_{j}"), format!("Sliding surface of joint `{j}` (the method's own)"), None, |o| &o.s)
                .with_feedthrough(&own(&["q", "dq", "qd", "dqd"])),
        );
        t.push(
            out(
                vr + 4,
                format!("f_hat_{j}"),
                format!("RBF estimate of joint `{j}` (0 without the network)"),
                Some(force),
                |o| &o.f_hat,
            )
            .with_feedthrough(&own(&["q", "dq", "qd", "dqd"])),
        );
    }
    t.push(V::output(
        29_999,
        "trial",
        "Trial of the sample (1-based)",
        Variability::Discrete,
        Initial::Exact,
        Access::integer_out(|m: &M| m.shown().trial.min(i32::MAX as usize) as i32),
    ));
    t.push(V::calculated(
        30_000,
        "samples_per_trial",
        "round(trial_length / sample_time); 0 = endless",
        &["trial_length", "sample_time"],
        Access::integer_out(|m: &M| m.samples_per_trial()),
    ));
    t.push(V::constant(
        40_000,
        "library_version",
        "Version of the fosmc library inside",
        Access::string(|_: &M| env!("CARGO_PKG_VERSION").to_string()),
    ));
    t.push(V::constant(
        40_001,
        "model_sha256",
        "SHA-256 of the arm's (and the nominal) MJCF and the files they name (in the GUID)",
        Access::string(|m: &M| m.sha256.to_string()),
    ));
    t.push(V::constant(
        40_002,
        "mujoco_version",
        "Version of the MuJoCo library inside (binaries/linux64/libmujoco.so.*)",
        Access::string(|_: &M| fosmc_mujoco::ffi::mujoco_version()),
    ));
    t.push(V::constant(
        40_003,
        "joints",
        "Number of joints n of the arm",
        Access::integer_out(|m: &M| m.arm.dof().min(i32::MAX as usize) as i32),
    ));
    t
}

impl Model for ArmControllerModel {
    type State = ControllerFmuState;

    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError> {
        let dir = resources.ok_or_else(|| ModelError::NoResources {
            loads: format!("the arm controller FMU loads its arm from resources/{MODEL_FILE} of the FMU"),
        })?;
        ArmControllerModel::from_resources(dir).map_err(ModelError::failed)
    }

    fn info(&self) -> ModelInfo {
        let d = fosmc::TwoLinkControllerConfig::default();
        let nominal = match &self.options.nominal {
            Some(n) => format!("the separate nominal MJCF `{n}`"),
            None => "the arm's own MJCF".to_string(),
        };
        ModelInfo {
            identifier: IDENTIFIER.to_string(),
            description: format!(
                "Fractional-order iterative sliding-mode controllers with an RBF network (fosmc) for the {}-joint MJCF arm \
                 `{}`; nominal model rho * MuJoCo {} mj_inverse of {nominal}. One fmi2DoStep is one controller sample.",
                self.arm.dof(),
                self.arm.model_name,
                fosmc_mujoco::ffi::mujoco_version()
            ),
            default_experiment: (0.0, 10.0 * d.trial_length, self.arm.timestep),
        }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        Arc::clone(&self.table)
    }

    fn enum_types(&self) -> Vec<&'static EnumType> {
        // `method`, `reference` and `fractional_method` are Integers numbering these items, as in the
        // two-link controller FMU (libcosim/OSP ignores Enumeration variables); the items are listed in
        // the variables' descriptions.
        Vec::new()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let (config, fresh) = self.build()?;
        // A sample read in initialization mode from these very parameters stays pending (the first
        // fmi2DoStep commits it; the running controller is the state it was peeked at); anything else
        // starts from the fresh controller.
        let same = self.controller.as_ref().is_some_and(|c| {
            c.config() == fresh.config() && c.nominal().scale() == fresh.nominal().scale() && c.state() == fresh.state()
        });
        if !self.state.feedthrough.keep_at_initialization(same) {
            self.controller = Some(fresh);
        }
        self.state.config = config;
        self.state.outputs = Outputs::zeros(self.arm.dof());
        self.state.steps = 0;
        self.state.initialized = true;
        Ok(())
    }

    fn inputs_changed(&mut self) {
        // (The input setters mark the inputs as new themselves: a parameter set is not a new measurement.)
        if !self.state.initialized {
            // Before initialization a set may have been a parameter: a sample read ahead is stale.
            self.state.feedthrough.discard();
            self.controller = None;
        }
    }

    fn update_outputs(&mut self) -> Result<(), ModelError> {
        let mut running = running!(self);
        self.state.feedthrough.read_ahead(&self.state.inputs, &self.state.outputs, &mut running)
    }

    fn timing(&self) -> Timing {
        Timing::Sampled { period: self.state.config.sample_time }
    }

    fn end_step(&mut self) -> Result<(), ModelError> {
        self.state.feedthrough.step_ended();
        Ok(())
    }

    fn progress(state: &ControllerFmuState) -> (Timing, u64) {
        (Timing::Sampled { period: state.config.sample_time }, state.steps)
    }

    fn step(&mut self, tick: Tick, events: &mut Vec<String>) -> Result<(), ModelError> {
        let Tick::Sample { .. } = tick else {
            return Err(ModelError::WrongTick { model: "controller", tick: "integrated" });
        };
        // The pending sample if it was read from these inputs, else the sample taken (again) — in place
        // when nothing was read ahead (see `Running::sample`).
        let mut running = running!(self);
        self.state.feedthrough.commit(&self.state.inputs, &mut self.state.outputs, &mut running)?;
        let controller = self.controller.as_ref().ok_or(ModelError::NotInitialized { model: "controller" })?;
        let (trial, sample) = (self.state.outputs.trial, self.state.outputs.sample);
        if controller.trial() != trial {
            events.push(format!(
                "trial {trial} complete after {} samples: learning update applied, trial {} starts",
                sample + 1,
                controller.trial()
            ));
        }
        self.state.steps += 1;
        Ok(())
    }

    fn save(&self) -> ControllerFmuState {
        ControllerFmuState { controller: self.controller.as_ref().map(|c| c.state().clone()), ..self.state.clone() }
    }

    /// Check the state against this FMU's arm (sizes) and its own configuration before using it.
    fn restore(&mut self, state: &ControllerFmuState) -> Result<(), ModelError> {
        let n = self.arm.dof();
        let mut sizes = vec![state.config.c.len(), state.config.reference.len(), state.config.torque_limit.len()];
        sizes.extend(state.inputs.sizes().into_iter().chain(state.outputs.sizes()));
        if let Some(p) = state.feedthrough.pending() {
            sizes.extend(p.inputs.sizes().into_iter().chain(p.out.sizes()));
        }
        if sizes.iter().any(|&k| k != n) {
            return Err(ModelError::Failed(format!(
                "the saved state is of another arm (per-joint sizes {sizes:?}, this arm has {n} joints)"
            )));
        }
        let inconsistent = |what: String| Err(ModelError::InconsistentState { model: "arm controller", what });
        match (&state.controller, state.initialized) {
            (None, true) => return inconsistent("initialized without a controller".into()),
            (None, false) if state.feedthrough.pending().is_some() => {
                return inconsistent("a pending sample without a controller".into())
            }
            (None, false) if state.steps != 0 => {
                return inconsistent(format!("{} samples counted before initialization", state.steps))
            }
            _ => {}
        }
        let previous = std::mem::replace(&mut self.state, state.clone());
        let result = match &state.controller {
            None => Ok(None),
            Some(saved) => self.build().and_then(|(_, mut c)| {
                c.restore(saved.clone()).map_err(fmu_error)?;
                if state.initialized {
                    let spt = c.samples_per_trial().unwrap_or(0) as u64;
                    let next = spt * (saved.trial() as u64 - 1) + saved.sample() as u64;
                    state
                        .feedthrough
                        .check(state.steps, next)
                        .map_err(|e| ModelError::InconsistentState { model: "arm controller", what: e.to_string() })?;
                }
                // A pending sample's outputs must be those its inputs give at this controller (the step
                // commits them without computing them again); peeking them again leaves the controller
                // ready to commit it.
                if let Some(p) = state.feedthrough.pending() {
                    let mut peeked = p.out.clone();
                    let external = external(&c, &p.inputs);
                    write_outputs(c.peek(&p.inputs.q, &p.inputs.dq, external).map_err(fmu_error)?, &mut peeked);
                    if !peeked.same_bits(&p.out) {
                        return Err(ModelError::InconsistentState {
                            model: "arm controller",
                            what: "the pending sample's outputs are not those of its inputs".into(),
                        });
                    }
                }
                Ok(Some(c))
            }),
        };
        match result {
            Ok(controller) => {
                self.controller = controller;
                self.state.controller = None;
                Ok(())
            }
            Err(e) => {
                self.state = previous;
                Err(e)
            }
        }
    }
}
