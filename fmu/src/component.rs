//! The models this one shared library serves, and the instance handle given to the host.
//!
//! Both archives carry the same binary (copied under each model identifier); `fmi2Instantiate` picks the
//! model by the GUID the host passes, so a `modelDescription.xml` of one FMU can never drive the other.

use std::any::Any;

use crate::controller_model::ControllerModel;
use crate::description::guid;
use crate::instance::{FmuError, Instance, Snapshot};
use crate::logging::Logger;
use crate::model::Model;
use crate::plant_model::PlantModel;

/// An instance of either model. It lives in a heap-allocated handle, so the size difference of the
/// variants costs nothing.
#[allow(clippy::large_enum_variant)]
pub enum AnyInstance {
    /// `fosmc_controller`.
    Controller(Instance<ControllerModel>),
    /// `fosmc_plant`.
    Plant(Instance<PlantModel>),
}

/// Run `$body` with `$i` bound to the typed instance inside an [`AnyInstance`] (the two arms have the
/// same code, monomorphised per model).
#[macro_export]
#[doc(hidden)]
macro_rules! dispatch {
    ($any:expr, $i:ident => $body:expr) => {
        match $any {
            $crate::component::AnyInstance::Controller($i) => $body,
            $crate::component::AnyInstance::Plant($i) => $body,
        }
    };
}

/// `(model identifier, GUID)` of every model served.
pub fn served_models() -> [(&'static str, String); 2] {
    [(ControllerModel::info().identifier, guid::<ControllerModel>()), (PlantModel::info().identifier, guid::<PlantModel>())]
}

impl AnyInstance {
    /// The instance of the model with `guid`, or an error listing the GUIDs this binary serves.
    pub fn new(guid_given: &str, logger: Logger) -> Result<AnyInstance, (String, Logger)> {
        if guid_given == guid::<ControllerModel>() {
            Ok(AnyInstance::Controller(Instance::new(guid_given, logger)))
        } else if guid_given == guid::<PlantModel>() {
            Ok(AnyInstance::Plant(Instance::new(guid_given, logger)))
        } else {
            let known: Vec<String> = served_models().iter().map(|(id, g)| format!("{g} ({id})")).collect();
            Err((
                format!(
                    "fmi2Instantiate: GUID {guid_given} is not one of this binary's: {} (modelDescription.xml and binary do not match)",
                    known.join(", ")
                ),
                logger,
            ))
        }
    }

    /// The model identifier.
    pub fn identifier(&self) -> &'static str {
        match self {
            AnyInstance::Controller(_) => ControllerModel::info().identifier,
            AnyInstance::Plant(_) => PlantModel::info().identifier,
        }
    }
}

/// A saved FMU state (`fmi2FMUstate`): the typed snapshot behind `Any`, so that a state of one model given
/// to an instance of the other is reported rather than misread.
pub struct SavedState {
    /// Tag to recognise our own pointers.
    magic: u64,
    /// Model identifier it belongs to.
    pub owner: &'static str,
    snapshot: Box<dyn Any>,
    /// Serialised bytes, cached between `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub serialized: Option<Vec<u8>>,
}

/// Tag of [`SavedState`].
pub const SAVED_STATE_MAGIC: u64 = 0x666f_736d_6353_5441; // "fosmcSTA"

impl SavedState {
    /// Wrap a snapshot of model `M`.
    pub fn new<M: Model>(snapshot: Snapshot<M>) -> Self {
        SavedState { magic: SAVED_STATE_MAGIC, owner: M::info().identifier, snapshot: Box::new(snapshot), serialized: None }
    }

    /// Whether the tag is intact (the pointer is one of ours and not freed).
    pub fn is_valid(&self) -> bool {
        self.magic == SAVED_STATE_MAGIC
    }

    /// Clear the tag before the memory is released.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// The snapshot, if it is of model `M`.
    pub fn snapshot<M: Model>(&self) -> Result<&Snapshot<M>, FmuError> {
        self.snapshot.downcast_ref::<Snapshot<M>>().ok_or_else(|| {
            FmuError::error(format!("the FMU state belongs to {}, not to {}", self.owner, M::info().identifier))
        })
    }

    /// Replace the snapshot (an `fmi2GetFMUstate` into an existing state).
    pub fn replace<M: Model>(&mut self, snapshot: Snapshot<M>) {
        self.owner = M::info().identifier;
        self.snapshot = Box::new(snapshot);
        self.serialized = None;
    }
}
