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
//! - a [`Pending`] sample: the inputs it was computed from, its outputs, and the controller *before* it,
//!   so that inputs set again before the step take the sample again from the same state (setting the
//!   same bits again, or reading twice, changes nothing);
//! - at the step ([`Feedthrough::commit`]): the pending sample if the inputs are still its inputs, else
//!   the sample taken again from the state before it, else (nothing read ahead) the sample taken in place
//!   on the running controller — no copy of it, which is the hot path of a Gauss–Seidel master.
//!
//! It knows nothing of the control law: the FMU's model drives its own controller through [`Sampler`].
//! It is serialisable, so a pending sample is part of the FMU state, and [`Feedthrough::check`] lets the
//! model's state check validate it (counters of the controller before and after it).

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
/// them). `C` is what is kept of the controller before a pending sample, `I` the inputs, `O` the outputs.
pub trait Sampler<C, I, O> {
    /// A copy of the running controller's state before its next sample. In initialization mode, when
    /// there is no running controller yet, the one the parameters give, installed as the running one;
    /// `Ok(None)` when the parameters do not give one (the outputs keep their values and
    /// `fmi2ExitInitializationMode` names the problem).
    fn before(&mut self) -> Result<Option<C>, ModelError>;

    /// Bring the running controller back to `before` (taken by [`Sampler::before`]).
    fn rewind(&mut self, before: C) -> Result<(), ModelError>;

    /// Take the sample of `inputs` on the running controller (which advances), writing every output into
    /// `out`.
    fn sample(&mut self, inputs: &I, out: &mut O) -> Result<(), ModelError>;
}

/// A sample computed ahead of `fmi2DoStep` because an output was read after new inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pending<C, I, O> {
    /// The inputs it was computed from.
    pub inputs: I,
    /// Its outputs.
    pub out: O,
    /// The controller before the sample (to take it again if the inputs change before the step).
    pub before: C,
}

/// The feedthrough state of a controller FMU (see the module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Feedthrough<C, I, O> {
    /// Inputs were set since the last `fmi2DoStep` (or since instantiation).
    fresh: bool,
    /// The sample at the current communication point, computed ahead of `fmi2DoStep`. Boxed: it holds a
    /// whole controller, and a model without one stays small.
    pending: Option<Box<Pending<C, I, O>>>,
    /// Inputs whose sample could not be computed, and why: reading again with the same inputs reports
    /// the same error without taking the sample again (the controller stays as it was before it).
    #[serde(default = "none")]
    failed: Option<Box<(I, String)>>,
}

fn none<T>() -> Option<T> {
    None
}

impl<C, I, O> Default for Feedthrough<C, I, O> {
    fn default() -> Self {
        Feedthrough { fresh: false, pending: None, failed: None }
    }
}

impl<C: Clone, I: SameBits + Clone, O: Clone> Feedthrough<C, I, O> {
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
    pub fn pending(&self) -> Option<&Pending<C, I, O>> {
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
    /// it started from may no longer be the one the parameters give.
    pub fn discard(&mut self) {
        self.pending = None;
    }

    /// `fmi2ExitInitializationMode`: keep a sample read in initialization mode if `keep` accepts the
    /// state it started from (the controller the final parameters give); returns whether it was kept.
    pub fn keep_at_initialization(&mut self, keep: impl FnOnce(&C) -> bool) -> bool {
        match self.pending.take() {
            Some(p) if keep(&p.before) => {
                self.pending = Some(p);
                true
            }
            _ => false,
        }
    }

    /// Before an output is read ([`crate::Model::update_outputs`]): if inputs were set since the last step
    /// and no sample was computed from exactly these, take it now from the state before the sample (that
    /// of a pending sample of other inputs, else the running controller's). `last` is what the outputs
    /// showed (the buffer the new sample is written into when there is no pending one).
    pub fn read_ahead(&mut self, inputs: &I, last: &O, sampler: &mut impl Sampler<C, I, O>) -> Result<(), ModelError> {
        if !self.fresh {
            return Ok(());
        }
        if let Some(failed) = &self.failed {
            if failed.0.same_bits(inputs) {
                return Err(ModelError(failed.1.clone()));
            }
        }
        let (before, mut out) = match self.pending.take() {
            Some(p) if p.inputs.same_bits(inputs) => {
                self.pending = Some(p);
                return Ok(());
            }
            Some(p) => {
                let Pending { out, before, .. } = *p;
                sampler.rewind(before.clone())?;
                (before, out)
            }
            None => match sampler.before()? {
                Some(before) => (before, last.clone()),
                None => return Ok(()),
            },
        };
        if let Err(e) = sampler.sample(inputs, &mut out) {
            // A sample that failed half-way may have moved the controller: back to the state before it,
            // so that the step (or other inputs) starts from there.
            sampler.rewind(before)?;
            self.failed = Some(Box::new((inputs.clone(), e.0.clone())));
            return Err(e);
        }
        self.failed = None;
        self.pending = Some(Box::new(Pending { inputs: inputs.clone(), out, before }));
        Ok(())
    }

    /// `fmi2DoStep`: commit the sample of `inputs` into `last` (the outputs after the step): the pending
    /// one if it was computed from these inputs, else the sample taken again from the state before it,
    /// else the sample taken in place on the running controller. After it, and until inputs are set
    /// again, the outputs are `last`.
    pub fn commit(&mut self, inputs: &I, last: &mut O, sampler: &mut impl Sampler<C, I, O>) -> Result<(), ModelError> {
        match self.pending.take() {
            Some(p) if p.inputs.same_bits(inputs) => *last = p.out,
            Some(p) => {
                sampler.rewind(p.before)?;
                sampler.sample(inputs, last)?;
            }
            None => sampler.sample(inputs, last)?,
        }
        self.fresh = false;
        self.failed = None;
        Ok(())
    }

    /// Whether the counters fit the pending sample (a state from outside, checked before it is restored):
    /// `steps` samples committed, `next_running` the index of the running controller's next sample, and
    /// `next(before)` that of the controller before the pending sample. Without a pending sample the
    /// running controller is at sample `steps`; with one, the controller before it is, and the running
    /// one has taken it. A pending sample exists only after inputs were set.
    pub fn check(&self, steps: u64, next_running: u64, next: impl Fn(&C) -> u64) -> Result<(), String> {
        match &self.pending {
            None if next_running != steps => Err(format!("{steps} samples committed, the controller is at sample {next_running}")),
            None => Ok(()),
            Some(_) if !self.fresh => Err("a sample is pending although no input was set since the last step".into()),
            Some(p) if next(&p.before) != steps || next_running != steps + 1 => {
                Err(format!("the pending sample is not sample {steps} of the controller"))
            }
            Some(_) => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A controller whose output is the sum of its inputs plus the number of samples it took: enough to
    /// see which state a sample started from and how often it was taken.
    struct Counter<'a> {
        running: &'a mut Option<u64>,
        taken: &'a mut u32,
    }

    impl Sampler<u64, [f64; 2], f64> for Counter<'_> {
        fn before(&mut self) -> Result<Option<u64>, ModelError> {
            Ok(Some(*self.running.get_or_insert(0)))
        }
        fn rewind(&mut self, before: u64) -> Result<(), ModelError> {
            *self.running = Some(before);
            Ok(())
        }
        fn sample(&mut self, inputs: &[f64; 2], out: &mut f64) -> Result<(), ModelError> {
            let n = self.running.as_mut().expect("a running controller");
            *out = inputs[0] + inputs[1] + *n as f64;
            *n += 1;
            *self.taken += 1;
            Ok(())
        }
    }

    #[test]
    fn read_ahead_once_recompute_on_change_commit_once() {
        let (mut running, mut taken) = (None, 0);
        let mut f = Feedthrough::<u64, [f64; 2], f64>::default();
        let mut last = 0.0;
        // No input set: nothing is read ahead.
        f.read_ahead(&[1.0, 2.0], &last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        assert_eq!((f.pending().is_none(), taken), (true, 0));
        f.inputs_set();
        for _ in 0..2 {
            f.read_ahead(&[1.0, 2.0], &last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        }
        assert_eq!((f.shown(&[1.0, 2.0]), taken, running), (Some(&3.0), 1, Some(1)), "read twice: taken once");
        // Other inputs (-0.0 is not 0.0): taken again from the state before the sample.
        f.read_ahead(&[1.0, -0.0], &last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        assert_eq!((f.shown(&[1.0, -0.0]), f.shown(&[1.0, 0.0]), taken, running), (Some(&1.0), None, 2, Some(1)));
        f.commit(&[1.0, -0.0], &mut last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        assert_eq!((last, taken, running, f.pending().is_none()), (1.0, 2, Some(1), true), "committed, not taken again");
        assert_eq!(f.check(1, 1, |b| *b), Ok(()));
        // Changed after the read, then stepped: the step takes it again from the state before it.
        f.inputs_set();
        f.read_ahead(&[5.0, 5.0], &last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        assert_eq!(f.check(1, 2, |b| *b), Ok(()));
        assert!(f.check(1, 1, |b| *b).unwrap_err().contains("not sample 1"));
        f.commit(&[2.0, 2.0], &mut last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        assert_eq!((last, running), (5.0, Some(2)));
        // Nothing read ahead: sampled in place, and the outputs are the committed ones until inputs are set.
        f.commit(&[0.0, 0.0], &mut last, &mut Counter { running: &mut running, taken: &mut taken }).unwrap();
        assert_eq!((last, running, f.shown(&[0.0, 0.0])), (2.0, Some(3), None));
        assert!(f.check(2, 3, |b| *b).unwrap_err().contains("2 samples committed"));
    }
}
