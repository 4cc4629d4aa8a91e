//! The FMU state, in one place: what `fmi2GetFMUstate` saves ([`Snapshot`]), what an `fmi2FMUstate`
//! points to ([`SavedState`]), saving, checking and restoring it, and its serialisation ([`encode`],
//! [`open`]: a header naming the format, its version and the model's GUID, a checksum, then the snapshot
//! as CBOR). The C ABI's `fmi2*FMUstate` functions ([`crate::ffi::exports`]) only convert pointers and
//! call these.
//!
//! A state may come from outside (`fmi2DeSerializeFMUstate` of bytes edited by hand, truncated, of
//! another FMU): it is checked whole ([`Model::check_state`]) before anything changes, and a refused
//! state or buffer leaves the instance as it was.

use std::any::Any;

use serde::{Deserialize, Serialize};

use crate::clock::Clock;
use crate::clock::Timing;
use crate::ffi::types::Fmi2Status;
use crate::instance::{CallResult, FmuError, Instance};
use crate::logging::Category;
use crate::model::Model;
use crate::state_machine::Mode;

/// Everything `fmi2GetFMUstate` saves: the model's state (parameters, inputs, outputs, learned state)
/// and the instance's time and mode. It is also what `fmi2SerializeFMUstate` writes ([`encode`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot<S> {
    /// The GUID of the FMU it was taken from (checked on restore). Not in the body of the serialised bytes:
    /// their header carries it, once, and [`Instance::deserialize`] sets it from there.
    #[serde(skip)]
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
}

impl<M: Model> Instance<M> {
    /// `fmi2GetFMUstate`: a copy of everything.
    pub fn snapshot(&self) -> Snapshot<M::State> {
        Snapshot {
            guid: self.guid.clone(),
            mode: self.mode,
            start_time: self.start_time,
            stop_time: self.stop_time,
            clock: self.clock,
            model: self.model.save(),
        }
    }

    /// `fmi2SetFMUstate`: back to a snapshot of this FMU (the mode included). The model checks its part
    /// before anything changes; a refused state leaves the instance as it was (not in the error state).
    pub fn restore(&mut self, snapshot: &Snapshot<M::State>) -> CallResult {
        self.check_guid("the FMU state", &snapshot.guid)?;
        if snapshot.mode == Mode::Fatal {
            return Err(FmuError::refused("the FMU state was taken in the fatal state"));
        }
        if !snapshot.start_time.is_finite() {
            return Err(FmuError::refused(format!("the FMU state has start time {}", snapshot.start_time)));
        }
        if let Some(stop) = snapshot.stop_time {
            if !(stop.is_finite() && stop >= snapshot.start_time) {
                return Err(FmuError::refused(format!(
                    "the FMU state has stop time {stop} (start time {})",
                    snapshot.start_time
                )));
            }
        }
        let timing = self.check_contents("the FMU state", snapshot)?;
        let refuse = |e: crate::model::ModelError| FmuError::refused(format!("the FMU state is refused: {e}"));
        self.model.restore(&snapshot.model).map_err(refuse)?;
        self.mode = snapshot.mode;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.clock = snapshot.clock;
        self.timing = timing;
        let (t, state) = (self.time(), self.mode.name_in(self.logger.is_fmi3()));
        self.logger.log(Fmi2Status::Ok, Category::Events, &format!("FMU state restored: t = {t} s, state {state}"));
        Ok(())
    }

    /// `what` (a saved or a serialised state) is of this FMU's GUID, or refused naming both.
    fn check_guid(&self, what: &str, guid: &str) -> CallResult {
        if guid == self.guid {
            return Ok(());
        }
        Err(FmuError::refused(format!("{what} is of GUID {guid}, this FMU is {}", self.guid)))
    }

    /// The checks a restore and a deserialisation share, before anything changes: the model's of its
    /// part ([`Model::check_state`]), then the clock's against it; `what` is refused naming the first
    /// that fails. The model's timing, once the clock fits it.
    fn check_contents(&self, what: &str, snapshot: &Snapshot<M::State>) -> CallResult<Option<Timing>> {
        let refused = |e: &dyn std::fmt::Display| FmuError::refused(format!("{what} is refused: {e}"));
        self.model.check_state(&snapshot.model).map_err(|e| refused(&e))?;
        Self::check_clock(snapshot).map_err(|e| refused(&e))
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
        clock.check(timing, completed).map_err(|e| e.to_string())?;
        Ok(Some(timing))
    }

    /// `fmi2SerializeFMUstate`: the snapshot's bytes ([`encode`]).
    pub fn serialize(snapshot: &Snapshot<M::State>) -> CallResult<Vec<u8>> {
        encode(&snapshot.guid, snapshot).map_err(|e| FmuError::error(format!("cannot serialise the FMU state: {e}")))
    }

    /// `fmi2DeSerializeFMUstate`: read bytes written by [`Instance::serialize`] for this FMU: the header
    /// first, so that bytes of another FMU, another format version, truncated or altered are named as such.
    pub fn deserialize(&self, bytes: &[u8]) -> CallResult<Snapshot<M::State>> {
        let id = self.model.info().identifier;
        let not_ours = |e: StateBytesError| {
            FmuError::refused(format!("the {} bytes are not a serialised state of {id}: {e}", bytes.len()))
        };
        let (guid, body) = open(bytes).map_err(not_ours)?;
        self.check_guid("the serialised state", guid)?;
        let mut snapshot: Snapshot<M::State> = decode_body(body).map_err(not_ours)?;
        snapshot.guid = guid.to_string();
        self.check_contents("the serialised state", &snapshot)?;
        Ok(snapshot)
    }
}

/// The first bytes of every serialised FMU state.
pub const MAGIC: [u8; 8] = *b"FMUSTATE";

/// The version of the layout below and of the snapshot's encoding; bytes of another version are refused.
/// Version 2: the GUID only in the header (version 1 had it in the body too).
pub const FORMAT_VERSION: u16 = 2;

/// Bytes of the checksum: the first of the SHA-256 of the GUID and the body (an accidental or careless
/// edit is caught; this is no protection against a deliberate one, which the model's checks are for).
const CHECKSUM_LEN: usize = 8;

/// Why bytes are not a serialised FMU state (before its contents are checked against the model).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StateBytesError {
    /// Too short for the header, or another format altogether.
    #[error("they do not begin with the FMU state header `FMUSTATE`")]
    NotAState,
    /// A state of the JSON format written before the header and its versions.
    #[error("they are an FMU state of the earlier JSON format (this FMU reads format version {FORMAT_VERSION})")]
    Json,
    /// Written by another version of the format.
    #[error("they are of format version {found}, this FMU reads version {FORMAT_VERSION}")]
    Version {
        /// The version the bytes say.
        found: u16,
    },
    /// Fewer bytes than the header announces.
    #[error("they are truncated: {len} bytes of {needed}")]
    Truncated {
        /// How many there are.
        len: usize,
        /// How many the header announces.
        needed: usize,
    },
    /// More bytes than the header announces.
    #[error("they go on {extra} bytes past the end the header announces")]
    Trailing {
        /// How many are left over.
        extra: usize,
    },
    /// The checksum does not match the GUID and body.
    #[error("they were altered: the checksum does not match the contents")]
    Altered,
    /// The GUID is not UTF-8.
    #[error("their GUID is not UTF-8")]
    Guid,
    /// The body is not CBOR of the expected shape.
    #[error("their contents cannot be read: {0}")]
    Body(String),
}

fn checksum(guid: &[u8], body: &[u8]) -> [u8; CHECKSUM_LEN] {
    use sha2::{Digest, Sha256};
    let digest = Sha256::new().chain_update(guid).chain_update(body).finalize();
    let mut sum = [0; CHECKSUM_LEN];
    sum.copy_from_slice(&digest[..CHECKSUM_LEN]);
    sum
}

/// The serialised state of `value` for the model of `guid`: `FMUSTATE`, the format version (u16), the
/// GUID's length (u16) and bytes, the body's length (u64), the checksum, the body (CBOR of `value`).
/// Integers are little-endian. Also for tools and tests that edit a state ([`decode`]).
pub fn encode<T: Serialize>(guid: &str, value: &T) -> Result<Vec<u8>, StateBytesError> {
    let mut body = Vec::new();
    ciborium::into_writer(value, &mut body).map_err(|e| StateBytesError::Body(e.to_string()))?;
    let guid_len = u16::try_from(guid.len()).map_err(|_| StateBytesError::Guid)?.to_le_bytes();
    let (version, body_len) = (FORMAT_VERSION.to_le_bytes(), (body.len() as u64).to_le_bytes());
    let sum = checksum(guid.as_bytes(), &body);
    Ok([&MAGIC[..], &version, &guid_len, guid.as_bytes(), &body_len, &sum, &body].concat())
}

/// The GUID and the body of a serialised state, its header and checksum checked.
pub fn open(bytes: &[u8]) -> Result<(&str, &[u8]), StateBytesError> {
    if bytes.starts_with(b"{\"guid\"") {
        return Err(StateBytesError::Json);
    }
    let (magic, rest) = bytes.split_at_checked(MAGIC.len()).ok_or(StateBytesError::NotAState)?;
    if magic != MAGIC {
        return Err(StateBytesError::NotAState);
    }
    let truncated = |needed: usize| StateBytesError::Truncated { len: bytes.len(), needed };
    let (version, rest) = rest.split_first_chunk::<2>().ok_or(truncated(MAGIC.len() + 2))?;
    let found = u16::from_le_bytes(*version);
    if found != FORMAT_VERSION {
        return Err(StateBytesError::Version { found });
    }
    let (guid_len, rest) = rest.split_first_chunk::<2>().ok_or(truncated(MAGIC.len() + 4))?;
    let guid_len = usize::from(u16::from_le_bytes(*guid_len));
    let head = MAGIC.len() + 4 + guid_len + 8 + CHECKSUM_LEN;
    let (guid, rest) = rest.split_at_checked(guid_len).ok_or(truncated(head))?;
    let (body_len, rest) = rest.split_first_chunk::<8>().ok_or(truncated(head))?;
    let (sum, body) = rest.split_first_chunk::<CHECKSUM_LEN>().ok_or(truncated(head))?;
    let body_len = usize::try_from(u64::from_le_bytes(*body_len)).unwrap_or(usize::MAX);
    if body.len() < body_len {
        return Err(truncated(head.saturating_add(body_len)));
    }
    if body.len() > body_len {
        return Err(StateBytesError::Trailing { extra: body.len() - body_len });
    }
    if *sum != checksum(guid, body) {
        return Err(StateBytesError::Altered);
    }
    Ok((std::str::from_utf8(guid).map_err(|_| StateBytesError::Guid)?, body))
}

fn decode_body<T: serde::de::DeserializeOwned>(body: &[u8]) -> Result<T, StateBytesError> {
    ciborium::from_reader(body).map_err(|e| StateBytesError::Body(e.to_string()))
}

/// The GUID and the body of serialised state bytes, read as `T` (the model's [`Snapshot`], or any
/// self-describing value, e.g. `serde_json::Value` for a tool or a test that edits the state and writes it
/// back with [`encode`]).
pub fn decode<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<(String, T), StateBytesError> {
    let (guid, body) = open(bytes)?;
    Ok((guid.to_string(), decode_body(body)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bytes() -> Vec<u8> {
        let floats = vec![
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_dead_beef_0001),
            -0.0,
            1e-310,
            0.1,
            f64::INFINITY,
        ];
        encode("{guid}", &floats).unwrap()
    }

    /// Every f64 comes back bit for bit: NaNs of either sign, quiet or signalling, with their payloads,
    /// negative zero, subnormals (compared by their bits: no tolerance).
    #[test]
    fn every_float_round_trips_bit_for_bit() {
        let (guid, back): (String, Vec<f64>) = decode(&bytes()).unwrap();
        let want = [0x7ff8_0000_0000_0000, 0xfff8_0000_0000_0000, 0x7ff0_0000_0000_0001, 0xfff8_dead_beef_0001];
        assert_eq!(guid, "{guid}");
        assert_eq!(back[..4].iter().map(|x| x.to_bits()).collect::<Vec<_>>(), want);
        assert_eq!(back[4].to_bits(), (-0.0f64).to_bits());
        assert_eq!((back[5], back[6], back[7]), (1e-310, 0.1, f64::INFINITY));
    }

    /// Bytes of another format, another version, truncated, too long or altered are refused, each with
    /// what differs.
    #[test]
    fn what_differs_is_named() {
        let good = bytes();
        assert_eq!(open(b"{\"guid\":\"{x}\",\"mode\":\"Instantiated\"}").unwrap_err(), StateBytesError::Json);
        assert_eq!(open(b"[1, 2]").unwrap_err(), StateBytesError::NotAState);
        assert_eq!(open(&good[..5]).unwrap_err(), StateBytesError::NotAState);
        let mut version = good.clone();
        version[8] = 3;
        assert_eq!(open(&version).unwrap_err().to_string(), "they are of format version 3, this FMU reads version 2");
        // Version 1 (the GUID in the header and again in the body) is refused by its number.
        version[8] = 1;
        assert_eq!(open(&version).unwrap_err().to_string(), "they are of format version 1, this FMU reads version 2");
        let short = &good[..good.len() - 3];
        assert_eq!(open(short).unwrap_err(), StateBytesError::Truncated { len: good.len() - 3, needed: good.len() });
        assert!(matches!(open(&good[..12]).unwrap_err(), StateBytesError::Truncated { len: 12, .. }));
        let mut long = good.clone();
        long.push(0);
        assert_eq!(open(&long).unwrap_err(), StateBytesError::Trailing { extra: 1 });
        let mut altered = good.clone();
        *altered.last_mut().unwrap() ^= 1;
        assert_eq!(open(&altered).unwrap_err(), StateBytesError::Altered);
        assert!(open(&good).is_ok());
    }
}
