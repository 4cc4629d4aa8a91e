//! The crate's errors, typed: what went wrong and the values involved, each with the message the
//! command-line tools print (quoted by tests and docs: unchanged from the text they replaced). A caller
//! that only reports them converts them to `String` (`?` does it in a function returning
//! `Result<_, String>`).

use std::path::PathBuf;

use fosmc::Method;

use crate::keyframe::KeyframeError;

/// What loading an MJCF, reading its layout, describing its arm or running its experiment refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MujocoError {
    /// The MJCF file is not there.
    #[error("the MJCF model {} does not exist", path.display())]
    NoSuchModel { path: PathBuf },
    /// MuJoCo's compiler refused the MJCF (its text).
    #[error("MuJoCo could not load {}: {message}", path.display())]
    Load { path: PathBuf, message: String },
    /// The keyframe asked for is not in the MJCF.
    #[error("{}: {error}", path.display())]
    Keyframe { path: PathBuf, error: KeyframeError },
    /// The fatal-error guard of `src/guard.c` does not match the MuJoCo library loaded.
    #[error(transparent)]
    Guard(#[from] crate::ffi::GuardLayoutError),
    /// MuJoCo could not allocate an `mjData` (its text).
    #[error("MuJoCo could not allocate mjData: {0}")]
    Allocation(String),
    /// A fatal MuJoCo error (an arena too small, …).
    #[error(transparent)]
    Fatal(#[from] crate::ffi::FatalError),
    /// `--plant-compat` on a model with a free or ball joint.
    #[error("--plant-compat: joint `{element}` (id {id}) is a free or ball joint")]
    CompatMultiJoint { element: String, id: usize },
    /// `--plant-compat` on a model that is not the project's arm.
    #[error("--plant-compat: {why} (the project's arm, models/two_link_arm.xml, has them)")]
    NotTheProjectsArm { why: String },
    /// Neither an actuator nor a hinge or slide joint: the FMU would have no input.
    #[error(
        "the model has no actuator and no hinge or slide joint: the FMU's inputs are the actuators' ctrl and the joints' \
         applied forces qfrc_<joint>, so it would have none"
    )]
    NoInput,
    /// Two variables of the FMU would have the same name.
    #[error("variable name `{name}` is used twice: by {first} and by {second}; rename one of them in the MJCF")]
    DuplicateName { name: String, first: String, second: String },
    /// No hinge or slide joint for the controller to drive.
    #[error("the model has no hinge or slide joint: there is nothing for the controller to drive")]
    NoJoint,
    /// A joint named for control that is not a hinge or slide joint of the model.
    #[error("invalid value for `joints`: `{name}` is {what} (its hinge and slide joints: {candidates})")]
    UnknownJoint { name: String, what: String, candidates: String },
    /// A joint named twice for control.
    #[error("invalid value for `joints`: `{name}` is named twice")]
    JointNamedTwice { name: String },
    /// A joint whose actuator cannot pass a torque sample by sample.
    #[error("joint `{joint}` cannot be torque-controlled: {why}")]
    NotTorqueControllable { joint: String, why: String },
    /// A joint whose limits let it push one way only.
    #[error(
        "joint `{joint}`: {by} can only push one way (its ctrlrange, forcerange or actuatorfrcrange does not contain both \
         signs): the controller needs a torque of either sign; widen the range in the MJCF"
    )]
    OneWay { joint: String, by: String },
    /// A nominal MJCF that describes other joints than the arm's.
    #[error(
        "the nominal model `{nominal}` has {nominal_count} joints [{nominal_joints}], the arm `{arm}` has {arm_count} \
         joints [{arm_joints}]: a nominal model must describe the same joints in the same order"
    )]
    OtherJoints {
        nominal: String,
        nominal_count: usize,
        nominal_joints: String,
        arm: String,
        arm_count: usize,
        arm_joints: String,
    },
    /// A reference that leaves a joint's range.
    #[error(
        "the reference of joint `{joint}` spans [{min}, {max}], outside its range [{lo}, {hi}]: change its offset, \
         amplitude or step"
    )]
    ReferenceOutOfRange { joint: String, min: f64, max: f64, lo: f64, hi: f64 },
    /// The plant's model lacks a joint of the arm.
    #[error("the plant's model has no joint `{joint}`")]
    PlantLacksJoint { joint: String },
    /// A value outside what is accepted (its field as the user spells it, the value, what is expected).
    #[error("invalid value for `{field}`: {value} (expected {expected})")]
    InvalidValue { field: String, value: String, expected: String },
    /// The library refused a value or a run.
    #[error(transparent)]
    Library(#[from] fosmc::Error),
    /// The plant refused a setting (its text).
    #[error("{0}")]
    Plant(String),
    /// A file that cannot be read.
    #[error("cannot read {}: {message}", path.display())]
    ReadFile { path: PathBuf, message: String },
    /// A configuration file that cannot be parsed.
    #[error("{}: {message}", path.display())]
    ConfigFile { path: PathBuf, message: String },
    /// An error about one MJCF, prefixed with its path.
    #[error("{}: {error}", path.display())]
    InModel { path: PathBuf, error: Box<MujocoError> },
    /// An error of one method's setup.
    #[error("{method}: {error}")]
    Method { method: Method, error: Box<MujocoError> },
    /// Sizing a method's gains to the arm failed.
    #[error("{method}: sizing the gains to the arm: {error}")]
    Sizing { method: Method, error: fosmc::Error },
    /// Fitting the default reference to the torque limits failed.
    #[error("fitting the default reference to the torque limits: {0}")]
    FitReference(fosmc::Error),
    /// The reference point (the computed-torque PD) refused its configuration.
    #[error("the reference point: {0}")]
    ReferencePoint(fosmc::Error),
}

impl From<MujocoError> for String {
    fn from(e: MujocoError) -> String {
        e.to_string()
    }
}

impl MujocoError {
    /// The same error with a field renamed (`sample_time` → `controller.sample_time`, as a file spells it).
    pub fn renamed(self, from: &str, to: &str) -> MujocoError {
        match self {
            MujocoError::InvalidValue { field, value, expected } if field == from => {
                MujocoError::InvalidValue { field: to.to_string(), value, expected }
            }
            e => e,
        }
    }

    /// The same error prefixed with the MJCF's path.
    pub fn in_model(self, path: impl Into<PathBuf>) -> MujocoError {
        MujocoError::InModel { path: path.into(), error: Box::new(self) }
    }
}
