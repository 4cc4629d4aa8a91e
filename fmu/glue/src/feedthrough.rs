//! Direct feedthrough of a sampled controller FMU, once for every controller FMU: the sample at a
//! communication point computed ahead of `fmi2DoStep` when an output is read after new inputs, and
//! committed by the step.
//!
//! A sampled controller's outputs at the communication point `t` are a function of its inputs at `t`. A
//! master that sets the inputs and reads the outputs before it steps (fmpy's container FMU, the
//! `sequential` schedule of fmu-manipulation-toolbox) must get the sample of those inputs, and the
//! following `fmi2DoStep(t, h)` must take that sample exactly once; a master that sets, steps, then reads
//! (Gauss–Seidel) must get the same numbers. [`Feedthrough`] keeps what that takes:
//!
//! - whether inputs were set since the last step ([`Feedthrough::inputs_set`]): until they are, the
//!   outputs keep the last sample's values;
//! - a [`Pending`] sample: the inputs it was computed from and its outputs, *peeked* — computed without
//!   changing the controller (as Reference-FMUs compute their values when they are dirty), so that
//!   inputs set again before the step peek again from the same state (setting the same bits again, or
//!   reading twice, changes nothing);
//! - at the step ([`Feedthrough::commit`]): the pending sample committed if the inputs are still its
//!   inputs (the controller takes it without computing its outputs again), else the sample taken in
//!   place on the running controller — the hot path of a Gauss–Seidel master.
//!
//! It knows nothing of the control law: the FMU's model drives its own controller through [`Sampler`].
//! It is serialisable, so a pending sample is part of the FMU state (inputs and outputs only: the
//! controller is the running one), and [`Feedthrough::check`] lets the model's state check validate
//! its counters.

use serde::{Deserialize, Serialize};

use crate::model::ModelError;

/// Inputs compared by their bits: equal bits give the equal sample, so it is not taken again; any other
/// difference (`-0.0` against `0.0` included) takes it again.
pub trait SameBits {
    fn same_bits(&self, other: &Self) -> bool;
}

impl SameBits for f64 {
    fn same_bits(&self, other: &Self) -> bool {
        self.to_bits() == other.to_bits()
    }
}

impl<T: SameBits> SameBits for [T] {
    fn same_bits(&self, other: &Self) -> bool {
        self.len() == other.len() && self.iter().zip(other).all(|(a, b)| a.same_bits(b))
    }
}

impl<T: SameBits, const N: usize> SameBits for [T; N] {
    fn same_bits(&self, other: &Self) -> bool {
        self[..].same_bits(&other[..])
    }
}

impl<T: SameBits> SameBits for Vec<T> {
    fn same_bits(&self, other: &Self) -> bool {
        self[..].same_bits(&other[..])
    }
}

/// The running controller of an FMU as the feedthrough machinery drives it: usually a view that borrows
/// the model's controller and the parameters it samples with (the model holds the [`Feedthrough`] beside
/// them). `I` are the inputs, `O` the outputs.
pub trait Sampler<I, O> {
    /// The outputs of the sample of `inputs` into `out`, without changing the running controller. In
    /// initialization mode, when there is no running controller yet, first the one the parameters give,
    /// installed as the running one; `Ok(false)` when the parameters do not give one (the outputs keep
    /// their values and `fmi2ExitInitializationMode` names the problem).
    fn peek(&mut self, inputs: &I, out: &mut O) -> Result<bool, ModelError>;

    /// Take the sample [`Sampler::peek`] computed from `inputs` at the running controller's current
    /// state, whose outputs are `out`: the controller advances as [`Sampler::sample`] would move it.
    fn commit(&mut self, inputs: &I, out: &O) -> Result<(), ModelError>;

    /// Take the sample of `inputs` on the running controller (which advances), writing every output into
    /// `out`.
    fn sample(&mut self, inputs: &I, out: &mut O) -> Result<(), ModelError>;
}

/// A sample computed ahead of `fmi2DoStep` because an output was read after new inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pending<I, O> {
    /// The inputs it was computed from.
    pub inputs: I,
    /// Its outputs.
    pub out: O,
}

/// The feedthrough state of a controller FMU (see the module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Feedthrough<I, O> {
    /// Inputs were set since the last `fmi2DoStep` (or since instantiation).
    fresh: bool,
    /// The sample at the current communication point, peeked ahead of `fmi2DoStep`. Boxed: a model
    /// without one stays small.
    pending: Option<Box<Pending<I, O>>>,
    /// Inputs whose sample could not be computed, and why: reading again with the same inputs reports
    /// the same error without computing the sample again (a failed peek changed nothing).
    failed: Option<Box<(I, String)>>,
}

impl<I, O> Default for Feedthrough<I, O> {
    fn default() -> Self {
        Feedthrough { fresh: false, pending: None, failed: None }
    }
}

impl<I: SameBits + Clone, O: Clone> Feedthrough<I, O> {
    /// An input was set (call it from the input setters: a parameter set is not a new measurement).
    pub fn inputs_set(&mut self) {
        self.fresh = true;
    }

    /// The end of an `fmi2DoStep` (whether or not it took a sample): inputs set before it belong to the
    /// communication point it left, so the outputs do not follow them at the next one. (A step between
    /// grid points takes no sample; without this the inputs set there would be read ahead at the next
    /// grid point, before the master set that point's own.)
    pub fn step_ended(&mut self) {
        self.fresh = false;
    }

    /// Whether inputs were set since the last step: until they are, [`Feedthrough::read_ahead`] has
    /// nothing to do and [`Feedthrough::shown`] is None (callers check this first, before they gather
    /// the inputs).
    #[inline]
    pub fn is_fresh(&self) -> bool {
        self.fresh
    }

    /// The pending sample, if one was read ahead.
    pub fn pending(&self) -> Option<&Pending<I, O>> {
        self.pending.as_deref()
    }

    /// What the outputs show for the current `inputs`: the pending sample's outputs if it was computed
    /// from exactly these inputs set since the last step; `None`: the last committed sample's.
    pub fn shown(&self, inputs: &I) -> Option<&O> {
        match &self.pending {
            Some(p) if self.fresh && p.inputs.same_bits(inputs) => Some(&p.out),
            _ => None,
        }
    }

    /// Forget a sample read ahead: before initialization a set may have been a parameter, so the state
    /// it was peeked at may no longer be the one the parameters give.
    pub fn discard(&mut self) {
        self.pending = None;
    }

    /// `fmi2ExitInitializationMode`: keep a sample read in initialization mode if `keep` (the running
    /// controller it was peeked at is the one the final parameters give), else forget it; returns
    /// whether one was kept.
    pub fn keep_at_initialization(&mut self, keep: bool) -> bool {
        if !keep {
            self.pending = None;
        }
        self.pending.is_some()
    }

    /// Before an output is read ([`crate::Model::update_outputs`]): if inputs were set since the last step
    /// and no sample was computed from exactly these, peek it now (the running controller does not
    /// change). `last` is what the outputs showed (the buffer the new sample is written into when there
    /// is no pending one).
    pub fn read_ahead(&mut self, inputs: &I, last: &O, sampler: &mut impl Sampler<I, O>) -> Result<(), ModelError> {
        if !self.fresh {
            return Ok(());
        }
        if let Some(failed) = &self.failed {
            if failed.0.same_bits(inputs) {
                return Err(ModelError::Failed(failed.1.clone()));
            }
        }
        let mut pending = match self.pending.take() {
            Some(p) if p.inputs.same_bits(inputs) => {
                self.pending = Some(p);
                return Ok(());
            }
            // The buffer of the outputs of other inputs is reused.
            Some(mut p) => {
                p.inputs.clone_from(inputs);
                p
            }
            None => Box::new(Pending { inputs: inputs.clone(), out: last.clone() }),
        };
        match sampler.peek(inputs, &mut pending.out) {
            Ok(true) => {
                self.failed = None;
                self.pending = Some(pending);
                Ok(())
            }
            Ok(false) => Ok(()),
            Err(e) => {
                self.failed = Some(Box::new((inputs.clone(), e.to_string())));
                Err(e)
            }
        }
    }

    /// `fmi2DoStep`: commit the sample of `inputs` into `last` (the outputs after the step): the pending
    /// one if it was computed from these inputs (not computed again), else the sample taken in place on
    /// the running controller. After it, and until inputs are set again, the outputs are `last`.
    pub fn commit(&mut self, inputs: &I, last: &mut O, sampler: &mut impl Sampler<I, O>) -> Result<(), ModelError> {
        match self.pending.take() {
            Some(p) if p.inputs.same_bits(inputs) => {
                sampler.commit(inputs, &p.out)?;
                *last = p.out;
            }
            _ => sampler.sample(inputs, last)?,
        }
        self.fresh = false;
        self.failed = None;
        Ok(())
    }

    /// Whether the counters fit (a state from outside, checked before it is restored): `steps` samples
    /// committed, `next_running` the index of the running controller's next sample — the same, since a
    /// pending sample was only peeked. A pending sample exists only after inputs were set. (That its
    /// outputs are those of its inputs at the running controller is the model's to check.)
    pub fn check(&self, steps: u64, next_running: u64) -> Result<(), FeedthroughError> {
        if next_running != steps {
            return Err(FeedthroughError::Samples { steps, next_running });
        }
        if self.pending.is_some() && !self.fresh {
            return Err(FeedthroughError::StalePending);
        }
        Ok(())
    }
}

/// Why a restored read-ahead does not fit the samples it belongs to ([`Feedthrough::check`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum FeedthroughError {
    /// The count of committed samples is not where the controller is.
    #[error("{steps} samples committed, the controller is at sample {next_running}")]
    Samples {
        /// Samples committed.
        steps: u64,
        /// The controller's next sample.
        next_running: u64,
    },
    /// A sample read ahead without an input set since the last step.
    #[error("a sample is pending although no input was set since the last step")]
    StalePending,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A controller whose output is the sum of its inputs plus the number of samples it took: enough to
    /// see which state a sample started from and how often it was computed and taken.
    struct Counter<'a> {
        running: &'a mut Option<u64>,
        computed: &'a mut u32,
    }

    impl Sampler<[f64; 2], f64> for Counter<'_> {
        fn peek(&mut self, inputs: &[f64; 2], out: &mut f64) -> Result<bool, ModelError> {
            let n = *self.running.get_or_insert(0);
            *out = inputs[0] + inputs[1] + n as f64;
            *self.computed += 1;
            Ok(true)
        }
        fn commit(&mut self, inputs: &[f64; 2], out: &f64) -> Result<(), ModelError> {
            let n = self.running.as_mut().expect("a running controller");
            assert_eq!(*out, inputs[0] + inputs[1] + *n as f64, "committed the outputs of these inputs");
            *n += 1;
            Ok(())
        }
        fn sample(&mut self, inputs: &[f64; 2], out: &mut f64) -> Result<(), ModelError> {
            self.peek(inputs, out)?;
            self.commit(inputs, out)
        }
    }

    #[test]
    fn read_ahead_once_recompute_on_change_commit_once() {
        let (mut running, mut computed) = (None, 0);
        let mut f = Feedthrough::<[f64; 2], f64>::default();
        let mut last = 0.0;
        // No input set: nothing is read ahead.
        f.read_ahead(&[1.0, 2.0], &last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        assert_eq!((f.pending().is_none(), computed), (true, 0));
        f.inputs_set();
        for _ in 0..2 {
            f.read_ahead(&[1.0, 2.0], &last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        }
        assert_eq!(
            (f.shown(&[1.0, 2.0]), computed, running),
            (Some(&3.0), 1, Some(0)),
            "read twice: computed once, not taken"
        );
        // Other inputs (-0.0 is not 0.0): peeked again from the same state.
        f.read_ahead(&[1.0, -0.0], &last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        assert_eq!((f.shown(&[1.0, -0.0]), f.shown(&[1.0, 0.0]), computed, running), (Some(&1.0), None, 2, Some(0)));
        assert_eq!(f.check(0, 0), Ok(()));
        f.commit(&[1.0, -0.0], &mut last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        assert_eq!(
            (last, computed, running, f.pending().is_none()),
            (1.0, 2, Some(1), true),
            "committed, not computed again"
        );
        assert_eq!(f.check(1, 1), Ok(()));
        // Changed after the read, then stepped: the step takes the sample of the inputs it sees.
        f.inputs_set();
        f.read_ahead(&[5.0, 5.0], &last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        assert_eq!(f.check(1, 1), Ok(()));
        assert!(f.check(1, 2).unwrap_err().to_string().contains("1 samples committed"));
        f.commit(&[2.0, 2.0], &mut last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        assert_eq!((last, running), (5.0, Some(2)));
        // Nothing read ahead: sampled in place, and the outputs are the committed ones until inputs are set.
        f.commit(&[0.0, 0.0], &mut last, &mut Counter { running: &mut running, computed: &mut computed }).unwrap();
        assert_eq!((last, running, f.shown(&[0.0, 0.0])), (2.0, Some(3), None));
        assert!(f.check(2, 3).unwrap_err().to_string().contains("2 samples committed"));
    }

    /// A failed peek is remembered for its inputs (reported again without computing), changes nothing,
    /// and other inputs peek again.
    #[test]
    fn a_failed_read_ahead_is_cached_and_changes_nothing() {
        struct Failing(u32);
        impl Sampler<[f64; 2], f64> for Failing {
            fn peek(&mut self, inputs: &[f64; 2], out: &mut f64) -> Result<bool, ModelError> {
                self.0 += 1;
                if inputs[0].is_nan() {
                    return Err(ModelError::failed("not a number"));
                }
                *out = inputs[0];
                Ok(true)
            }
            fn commit(&mut self, _: &[f64; 2], _: &f64) -> Result<(), ModelError> {
                Ok(())
            }
            fn sample(&mut self, inputs: &[f64; 2], out: &mut f64) -> Result<(), ModelError> {
                self.peek(inputs, out).map(|_| ())
            }
        }
        let (mut f, mut s, last) = (Feedthrough::<[f64; 2], f64>::default(), Failing(0), 0.0);
        f.inputs_set();
        for _ in 0..2 {
            assert_eq!(f.read_ahead(&[f64::NAN, 0.0], &last, &mut s).unwrap_err().to_string(), "not a number");
        }
        assert_eq!((s.0, f.pending().is_none()), (1, true));
        f.read_ahead(&[4.0, 0.0], &last, &mut s).unwrap();
        assert_eq!((s.0, f.shown(&[4.0, 0.0])), (2, Some(&4.0)));
    }
}
