//! The FMU state, in one place: what `fmi2GetFMUstate` saves ([`Snapshot`]), what an `fmi2FMUstate`
//! points to ([`SavedState`]), saving, checking and restoring it, and its serialisation (JSON that keeps
//! non-finite floats, [`crate::nan_safe`]). The C ABI's `fmi2*FMUstate` functions ([`crate::ffi::exports`])
//! only convert pointers and call these.
//!
//! A state may come from outside (`fmi2DeSerializeFMUstate` of bytes edited by hand, truncated, of
//! another FMU): it is checked whole ([`Model::check_state`]) before anything changes, and a refused
//! state or buffer leaves the instance as it was.

use std::any::Any;

use serde::{Deserialize, Serialize};

use crate::clock::Clock;
use crate::instance::{CallResult, FmuError, Instance};
use crate::logging::Category;
use crate::ffi::types::Fmi2Status;
use crate::model::Model;
use crate::state_machine::Mode;
use crate::clock::Timing;

/// Everything `fmi2GetFMUstate` saves: the model's state (parameters, inputs, outputs, learned state)
/// and the instance's time and mode. It is also what `fmi2SerializeFMUstate` writes, as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot<S> {
    /// The GUID of the FMU it was taken from (checked on restore).
    pub guid: String,
    /// State-machine state at the time.
    pub mode: Mode,
    /// From `fmi2SetupExperiment`.
    pub start_time: f64,
    /// From `fmi2SetupExperiment`, when defined.
    #[serde(default)]
    pub stop_time: Option<f64>,
    /// The FMU's time on its model's grid.
    pub clock: Clock,
    /// The model's own state ([`Model::save`]).
    pub model: S,
}

/// A saved FMU state (`fmi2FMUstate`) of some model, behind `Any`, so that a state of one model given to
/// an instance of another is reported rather than misread. The C ABI hands it out through a registry of
/// live states ([`crate::ffi::guard::into_state`]).
#[repr(C)]
pub struct SavedState {
    /// Model identifier it belongs to.
    pub owner: String,
    snapshot: Box<dyn Any>,
    /// Serialised bytes, cached between `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub serialized: Option<Vec<u8>>,
}

impl SavedState {
    /// Wrap a snapshot of model `M`.
    pub fn new<M: Model>(owner: String, snapshot: Snapshot<M::State>) -> Self {
        SavedState { owner, snapshot: Box::new(snapshot), serialized: None }
    }

    /// The snapshot, if it is of model `M`.
    pub fn snapshot<M: Model>(&self, identifier: &str) -> Result<&Snapshot<M::State>, FmuError> {
        self.snapshot
            .downcast_ref::<Snapshot<M::State>>()
            .ok_or_else(|| FmuError::refused(format!("the FMU state belongs to {}, not to {identifier}", self.owner)))
    }

    /// Replace the snapshot (an `fmi2GetFMUstate` into an existing state).
    pub fn replace<M: Model>(&mut self, owner: String, snapshot: Snapshot<M::State>) {
        self.owner = owner;
        self.snapshot = Box::new(snapshot);
        self.serialized = None;
    }
}

impl<M: Model> Instance<M> {
    /// `fmi2GetFMUstate`: a copy of everything.
    pub fn snapshot(&self) -> Snapshot<M::State> {
        Snapshot { guid: self.guid.clone(), mode: self.mode, start_time: self.start_time, stop_time: self.stop_time, clock: self.clock, model: self.model.save() }
    }

    /// `fmi2SetFMUstate`: back to a snapshot of this FMU (the mode included). The model checks its part
    /// before anything changes; a refused state leaves the instance as it was (not in the error state).
    pub fn restore(&mut self, snapshot: &Snapshot<M::State>) -> CallResult {
        if snapshot.guid != self.guid {
            return Err(FmuError::refused(format!("the FMU state is of GUID {}, this FMU is {}", snapshot.guid, self.guid)));
        }
        if snapshot.mode == Mode::Fatal {
            return Err(FmuError::refused("the FMU state was taken in the fatal state"));
        }
        if !snapshot.start_time.is_finite() {
            return Err(FmuError::refused(format!("the FMU state has start time {}", snapshot.start_time)));
        }
        if let Some(stop) = snapshot.stop_time {
            if !(stop.is_finite() && stop >= snapshot.start_time) {
                return Err(FmuError::refused(format!("the FMU state has stop time {stop} (start time {})", snapshot.start_time)));
            }
        }
        let refuse = |e: crate::model::ModelError| FmuError::refused(format!("the FMU state is refused: {}", e.0));
        self.model.check_state(&snapshot.model).map_err(refuse)?;
        let timing = Self::check_clock(snapshot).map_err(|e| FmuError::refused(format!("the FMU state is refused: {e}")))?;
        self.model.restore(&snapshot.model).map_err(refuse)?;
        self.mode = snapshot.mode;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.clock = snapshot.clock;
        self.timing = timing;
        self.log(Fmi2Status::Ok, Category::Events, &format!("FMU state restored: t = {} s, state {}", self.time(), self.mode.name()));
        Ok(())
    }

    /// The timing of a snapshot's model, once its clock is found to fit it: at the start time before
    /// initialization, on the model's grid and at its progress after.
    fn check_clock(snapshot: &Snapshot<M::State>) -> Result<Option<Timing>, String> {
        let clock = &snapshot.clock;
        if clock.start.to_bits() != snapshot.start_time.to_bits() {
            return Err(format!("its clock starts at {} s, its start time is {} s", clock.start, snapshot.start_time));
        }
        if matches!(snapshot.mode, Mode::Instantiated | Mode::InitializationMode) {
            return if *clock == Clock::at(snapshot.start_time) {
                Ok(None)
            } else {
                Err(format!("its clock ran ({clock:?}) before initialization ended"))
            };
        }
        let (timing, completed) = M::progress(&snapshot.model);
        let dt = timing.grid_step();
        if !(dt.is_finite() && dt > 0.0) {
            // An error state before anything ran (e.g. invalid parameters at initialization) has no
            // timing, and needs none: only a reset or a restore leave it.
            if snapshot.mode == Mode::Error && *clock == Clock::at(snapshot.start_time) {
                return Ok(None);
            }
            return Err(format!("its model's grid step is {dt} s"));
        }
        clock.check(timing, completed)?;
        Ok(Some(timing))
    }

    /// `fmi2SerializeFMUstate`: the snapshot as JSON (exact: floats round-trip; non-finite ones are the
    /// strings "NaN", "Infinity", "-Infinity", see [`crate::nan_safe`]).
    pub fn serialize(snapshot: &Snapshot<M::State>) -> CallResult<Vec<u8>> {
        crate::nan_safe::to_vec(snapshot).map_err(|e| FmuError::error(format!("cannot serialise the FMU state: {e}")))
    }

    /// `fmi2DeSerializeFMUstate`: parse bytes written by [`Instance::serialize`] for this FMU.
    pub fn deserialize(&self, bytes: &[u8]) -> CallResult<Snapshot<M::State>> {
        let id = self.model.info().identifier;
        let not_ours =
            |e: serde_json::Error| FmuError::refused(format!("the {} bytes are not a serialised state of {id}: {e}", bytes.len()));
        // The GUID first, so that a state of another FMU is named as such.
        #[derive(Deserialize)]
        struct Header {
            guid: String,
        }
        let header: Header = serde_json::from_slice(bytes).map_err(not_ours)?;
        if header.guid != self.guid {
            return Err(FmuError::refused(format!("the serialised state is of GUID {}, this FMU is {}", header.guid, self.guid)));
        }
        let snapshot: Snapshot<M::State> = crate::nan_safe::from_slice(bytes).map_err(not_ours)?;
        self.model.check_state(&snapshot.model).map_err(|e| FmuError::refused(format!("the serialised state is refused: {}", e.0)))?;
        Self::check_clock(&snapshot).map_err(|e| FmuError::refused(format!("the serialised state is refused: {e}")))?;
        Ok(snapshot)
    }
}
