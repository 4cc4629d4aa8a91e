//! The FMU's own clock: every model lives on a grid `t_k = t_start + k·Δ` (Δ the controller's
//! `sample_time`, the plant's step, the MJCF timestep), counted by an integer and never by adding
//! floats, so that a master's arithmetic (a time accumulated by `t += h`, a last step of 1e-13 s to reach
//! the stop time, targets `(n+1)·h` that land a few ulps off the grid) never adds or drops a sample.
//!
//! `fmi2DoStep(t, H)` accepts any `H > 0` and advances to `T = t + H`. A grid point within the time
//! tolerance of `T` counts as reached, and the clock then stands exactly on it. How a model spends the
//! step depends on its [`Timing`]:
//!
//! - **Continuous** (plants): [`Clock::spans`] cuts `[now, T]` at the grid points into steps of at most
//!   Δ, each within one grid interval: a full interval is exactly Δ (so a master on the grid gets the
//!   numbers of a fixed-step run bit for bit), the first one may start off the grid and the last one is
//!   shortened to end at `T`.
//! - **Sampled** (controllers, zero-order hold): sample `j` fires at the first communication point at or
//!   after its grid point `t_j`, on the inputs set there, and every output holds its value until the
//!   next sample. When one step spans several grid points, all but the last are run within that step on
//!   the inputs held from its start (an undersampled loop); the last is due at `T`. [`Clock::samples`]
//!   says which samples a step runs.
//!
//! The clock is part of the FMU state (saved, serialised, checked on restore).

use serde::{Deserialize, Serialize};

/// Time tolerance of a communication point in units of the grid step, where a double resolves finer.
pub const TIME_TOLERANCE: f64 = 1e-6;

/// Time tolerance of a communication point in units of the double's resolution (ulp) at that time: two
/// roundings apart, as `t0 + n·h` computed by the master and by the FMU can be (each rounds once to the
/// nearest double, so they differ by at most one ulp; one more for a master whose `n·h` is rounded too).
pub const ULP_TOLERANCE: f64 = 2.0;

/// The coarsest double resolution a grid can live with, in grid steps: beyond it (Δ = 1 ms past about
/// 1.1·10¹² s = 2⁴⁰ s) two neighbouring grid points are fewer than 8 doubles apart and a tolerance of
/// [`ULP_TOLERANCE`] ulps would no longer tell a step from the next one.
pub const MAX_ULP: f64 = 0.125;

/// At most this many grid steps in one `fmi2DoStep`: a call asking for more (or a state with an absurd
/// step) is an `fmi2Error` instead of a call that does not return.
pub const MAX_GRID_STEPS: f64 = 1e6;

/// The spacing of doubles at `t` (its unit in the last place).
pub fn ulp(t: f64) -> f64 {
    let a = t.abs();
    a.next_up() - a
}

/// The tolerance within which two times around `t` are the same on a grid of step `dt`: 1e-6 of a step,
/// or two ulps of `t` where a double resolves more coarsely than that.
pub fn tolerance(t: f64, dt: f64) -> f64 {
    (TIME_TOLERANCE * dt).max(ULP_TOLERANCE * ulp(t))
}

/// Whether communication point `t` is the time `reference` on a grid of step `dt`.
pub fn same_time(t: f64, reference: f64, dt: f64) -> bool {
    // The usual case, a master that computes t as the FMU does: equal times are the same time whatever
    // the tolerance, without working it out.
    if t == reference && t.is_finite() && dt > 0.0 {
        return true;
    }
    t.is_finite() && (t - reference).abs() <= tolerance(t.abs().max(reference.abs()), dt)
}

/// How a model's time passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing {
    /// A sampled element: one sample per grid point of step `period` \[s\], outputs held in between.
    Sampled {
        /// Δ: the sample time.
        period: f64,
    },
    /// A continuous system integrated in steps of at most `step` \[s\], aligned to its grid.
    Continuous {
        /// Δ: the integration step.
        step: f64,
    },
}

impl Timing {
    /// Δ, the grid step.
    pub fn grid_step(&self) -> f64 {
        match *self {
            Timing::Sampled { period } => period,
            Timing::Continuous { step } => step,
        }
    }
}

/// One integration step of a continuous model within grid interval `[t_k, t_(k+1)]`: from `t_k + from`
/// over `h`. `completes` when it ends on `t_(k+1)` (then `from + h` is Δ up to rounding, and the model
/// counts the interval as done: trial boundaries, step counters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// The grid interval (its start's index).
    pub k: u64,
    /// Offset of the step's start past `t_k` \[s\]; 0 on the grid.
    pub from: f64,
    /// Length of the step \[s\]: exactly Δ for a whole interval.
    pub h: f64,
    /// The step ends on the grid point `t_(k+1)`.
    pub completes: bool,
}

/// What one `fmi2DoStep` of a sampled model runs: samples `first .. end`. The sample `first` is the one
/// due at the communication point, on the inputs set there, when `due`; the others run within the step
/// on the inputs held from its start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Samples {
    /// Index of the first sample run.
    pub first: u64,
    /// One past the last sample run.
    pub end: u64,
    /// Sample `first` is due at the communication point itself (its grid point lies at or before it).
    pub due: bool,
}

/// Where a step ends on the grid: `T = t_k + offset` with `0 <= offset < Δ` (0 when `T` is a grid point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Index of the last grid point at or before `T`.
    pub k: u64,
    /// `T - t_k` \[s\].
    pub offset: f64,
}

/// The FMU's time on its grid, and (sampled models) how many samples have run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clock {
    /// `t_start` \[s\] (`fmi2SetupExperiment`).
    pub start: f64,
    /// Index of the last grid point at or before the current time.
    pub k: u64,
    /// Current time past `t_k` \[s\], in `[0, Δ)`; 0 on the grid.
    pub offset: f64,
    /// Samples run so far (sampled models; continuous ones leave it at 0).
    pub samples: u64,
    /// Where the master said the last step ends, `t + h` as it computed it (the start time before the
    /// first step): a master that accumulates its time starts the next step there, however far its sum
    /// has drifted from the grid.
    pub master_end: f64,
}

impl Clock {
    /// At `start`, on the grid, nothing run.
    pub fn at(start: f64) -> Clock {
        Clock { start, k: 0, offset: 0.0, samples: 0, master_end: start }
    }

    /// The grid point `t_k`.
    pub fn grid_time(&self, k: u64, dt: f64) -> f64 {
        self.start + k as f64 * dt
    }

    /// The current time.
    pub fn now(&self, dt: f64) -> f64 {
        self.time_at(Target { k: self.k, offset: self.offset }, dt)
    }

    /// The time at grid position `to`.
    pub fn time_at(&self, to: Target, dt: f64) -> f64 {
        let t = self.grid_time(to.k, dt);
        if to.offset == 0.0 {
            t
        } else {
            t + to.offset
        }
    }

    /// Where a step `fmi2DoStep(t, h)` from the current time ends, or why it cannot be taken. The one
    /// time rule: the FMU's time is `start + k·Δ` (plus an offset within the interval) on its own grid,
    /// with `k` an integer; `t` is accepted when it is that time or the master's own end of the last step
    /// ([`Clock::master_end`]), each within [`tolerance`] (so both master conventions, `t0 + n·h` and an
    /// accumulated `t += h`, mixed or not, are accepted at any start time). The step advances the FMU's
    /// own time by `h`, worked out within the grid interval (never at the magnitude of `t`), and a grid
    /// point within the tolerance of its end counts as reached.
    pub fn plan(&self, t: f64, h: f64, dt: f64) -> Result<Target, ClockError> {
        let now = self.now(dt);
        if !(same_time(t, now, dt) || same_time(t, self.master_end, dt)) {
            return Err(ClockError::NotNow { t, now });
        }
        let resolution = ulp(now.abs().max(t.abs() + h));
        if resolution > MAX_ULP * dt {
            return Err(ClockError::TooCoarse { now, resolution, dt });
        }
        // A whole grid step from a grid point (a master on the grid) needs no search.
        if h == dt && self.offset == 0.0 {
            return Ok(Target { k: self.k + 1, offset: 0.0 });
        }
        let past = self.offset + h;
        let x = past / dt;
        if !x.is_finite() {
            return Err(ClockError::OutsideTimeLine { end: t + h });
        }
        let tol = tolerance(now.abs() + h, dt);
        let nearest = x.round();
        if (past - nearest * dt).abs() <= tol {
            return Ok(Target { k: self.k + nearest as u64, offset: 0.0 });
        }
        let whole = x.floor();
        let offset = past - whole * dt;
        // Rounding can put the floor a step off when the end lies just past a grid point.
        Ok(if offset >= dt {
            Target { k: self.k + whole as u64 + 1, offset: offset - dt }
        } else {
            Target { k: self.k + whole as u64, offset: offset.max(0.0) }
        })
    }

    /// The integration steps of a continuous model from now to `to` (see [`Span`]), in order.
    pub fn spans(&self, to: Target, dt: f64) -> impl Iterator<Item = Span> {
        let (mut k, mut from) = (self.k, self.offset);
        std::iter::from_fn(move || {
            if (k, from) >= (to.k, to.offset) {
                return None;
            }
            let span = if k < to.k {
                // To the end of interval k: exactly Δ for a whole one.
                let h = if from == 0.0 { dt } else { dt - from };
                Span { k, from, h, completes: true }
            } else {
                Span { k, from, h: to.offset - from, completes: false }
            };
            (k, from) = if span.completes { (k + 1, 0.0) } else { (k, to.offset) };
            Some(span)
        })
    }

    /// The samples a step to `to` runs (see [`Samples`]).
    pub fn samples(&self, to: Target) -> Samples {
        // Sample `samples` is due now if its grid point is at or before the current time.
        let due = self.samples <= self.k;
        // Within the step: every sample whose grid point lies before `to`'s last grid point; that one is
        // due at `T` (or is the one just run, when the step stays within one interval).
        let end = to.k.max(self.samples + u64::from(due));
        Samples { first: self.samples, end, due }
    }

    /// Move to `to`, with `samples` run.
    pub fn advance(&mut self, to: Target, samples: u64) {
        self.k = to.k;
        self.offset = to.offset;
        self.samples = samples;
    }

    /// Whether the clock can be that of a model on a grid of step `dt` that has completed `intervals`
    /// grid intervals (continuous) or run `samples` samples (sampled): a state from outside is checked
    /// against its model before it is restored.
    pub fn check(&self, timing: Timing, completed: u64) -> Result<(), ClockError> {
        let dt = timing.grid_step();
        if !self.start.is_finite() {
            return Err(ClockError::Start { start: self.start });
        }
        if !self.master_end.is_finite() {
            return Err(ClockError::MasterEnd { end: self.master_end });
        }
        if !(self.offset.is_finite() && self.offset >= 0.0 && self.offset < dt) {
            return Err(ClockError::Offset { offset: self.offset, k: self.k, dt });
        }
        match timing {
            Timing::Continuous { .. } if self.k != completed => Err(ClockError::Grid { k: self.k, completed }),
            Timing::Sampled { .. } if self.samples != completed => {
                Err(ClockError::Samples { samples: self.samples, completed })
            }
            // After a step the next sample is the one due at the last grid point reached, or the one
            // after it when that one already ran.
            Timing::Sampled { .. } if !(self.samples == self.k || self.samples == self.k + 1) => {
                Err(ClockError::SampleGrid { samples: self.samples, k: self.k })
            }
            _ => Ok(()),
        }
    }
}

/// Why a step cannot be taken ([`Clock::plan`]) or a clock from outside does not fit its model
/// ([`Clock::check`]); each names the offending values.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ClockError {
    /// The communication point is neither the FMU's time nor the master's end of the last step.
    #[error(
        "currentCommunicationPoint t = {t} s does not match this FMU's time {now} s: steps must follow each other \
         without gaps or repeats (restore a saved FMU state to go back)"
    )]
    NotNow {
        /// The communication point \[s\].
        t: f64,
        /// The FMU's time \[s\].
        now: f64,
    },
    /// A double is too coarse there to keep the grid.
    #[error(
        "at t = {now} s a double resolves only {resolution:e} s, more than {MAX_ULP} of the grid step {dt} s: \
         the grid cannot be kept there (start the run at a smaller time)"
    )]
    TooCoarse {
        /// The FMU's time \[s\].
        now: f64,
        /// The spacing of doubles there \[s\].
        resolution: f64,
        /// The grid step \[s\].
        dt: f64,
    },
    /// The step's end is no finite number of grid steps away.
    #[error("the step to t = {end} s lies outside this FMU's time line")]
    OutsideTimeLine {
        /// Where the master says the step ends \[s\].
        end: f64,
    },
    /// The clock starts at no finite time.
    #[error("the clock starts at {start}")]
    Start {
        /// Its start \[s\].
        start: f64,
    },
    /// The master's last end is no finite time.
    #[error("the master's last step ends at {end} s")]
    MasterEnd {
        /// That end \[s\].
        end: f64,
    },
    /// The offset within the grid interval is outside `[0, Δ)`.
    #[error("the clock stands {offset} s past grid point {k} (expected 0 <= offset < {dt} s)")]
    Offset {
        /// The offset \[s\].
        offset: f64,
        /// The grid point.
        k: u64,
        /// Δ \[s\].
        dt: f64,
    },
    /// The grid point does not fit the steps the model has completed.
    #[error("the clock is at grid point {k}, the model has completed {completed} steps")]
    Grid {
        /// The clock's grid point.
        k: u64,
        /// The grid intervals the model has completed.
        completed: u64,
    },
    /// The samples run do not fit the samples the model has taken.
    #[error("the clock has run {samples} samples, the model {completed}")]
    Samples {
        /// The clock's samples run.
        samples: u64,
        /// The samples the model has taken.
        completed: u64,
    },
    /// The samples run do not fit the grid point: the next sample is due at it or just after.
    #[error("the clock has run {samples} samples at grid point {k}: expected {k} or {}", k + 1)]
    SampleGrid {
        /// The clock's samples run.
        samples: u64,
        /// The clock's grid point.
        k: u64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_continuous(clock: &mut Clock, dt: f64, t: f64, h: f64) -> Vec<Span> {
        let to = clock.plan(t, h, dt).unwrap();
        let spans: Vec<Span> = clock.spans(to, dt).collect();
        clock.advance(to, 0);
        clock.master_end = t + h;
        spans
    }

    #[test]
    fn a_grid_step_is_one_whole_span() {
        let mut c = Clock::at(0.0);
        for n in 0..5u64 {
            let spans = run_continuous(&mut c, 1e-3, n as f64 * 1e-3, 1e-3);
            assert_eq!(spans, vec![Span { k: n, from: 0.0, h: 1e-3, completes: true }]);
        }
        assert_eq!((c.k, c.offset), (5, 0.0));
    }

    #[test]
    fn a_remainder_step_of_1e_13_adds_nothing() {
        // OMSimulator's last step: its time summed to 9.999999999999897 after 10⁴ steps of 1 ms.
        let dt = 1e-3;
        let mut c = Clock::at(0.0);
        let mut t = 0.0_f64;
        let mut spans = 0;
        for _ in 0..10_000 {
            spans += run_continuous(&mut c, dt, t, dt).len();
            t += dt;
        }
        assert_eq!((spans, c.k, c.offset), (10_000, 10_000, 0.0));
        assert!(same_time(t, c.now(dt), dt), "{t} vs {}", c.now(dt));
        let rest = 10.0 - t;
        assert!(rest > 0.0 && rest < 1e-12, "{rest}");
        assert!(run_continuous(&mut c, dt, t, rest).is_empty());
        assert_eq!(c.now(dt), 10.0);
        // A sampled model takes the sample due at the communication point (10 s, on the inputs set there),
        // and no other: the step adds no grid point.
        let s = Clock { samples: 10_000, ..c };
        assert_eq!(s.samples(s.plan(t, rest, dt).unwrap()), Samples { first: 10_000, end: 10_001, due: true });
    }

    #[test]
    fn finer_steps_split_each_interval_and_end_on_it() {
        let dt = 1e-3;
        let mut c = Clock::at(0.0);
        let mut all = Vec::new();
        let mut t = 0.0;
        for _ in 0..4 {
            all.extend(run_continuous(&mut c, dt, t, 0.5e-3));
            t += 0.5e-3;
        }
        assert_eq!(all.len(), 4);
        assert_eq!(all[0], Span { k: 0, from: 0.0, h: 0.5e-3, completes: false });
        assert_eq!((all[1].k, all[1].from, all[1].completes), (0, 0.5e-3, true));
        assert!((all[1].h - 0.5e-3).abs() < 1e-18);
        assert_eq!((c.k, c.offset), (2, 0.0));
    }

    #[test]
    fn a_step_that_is_no_divisor_cuts_at_the_grid_points() {
        let dt = 1e-3;
        let mut c = Clock::at(0.0);
        let mut t = 0.0;
        let mut spans = Vec::new();
        for _ in 0..10 {
            spans.extend(run_continuous(&mut c, dt, t, 0.3e-3));
            t += 0.3e-3;
        }
        let total: f64 = spans.iter().map(|s| s.h).sum();
        assert!((total - 3e-3).abs() < 1e-15, "{total}");
        assert!(spans.iter().all(|s| s.h <= dt && s.from + s.h <= dt * (1.0 + 1e-12)));
        assert_eq!(spans.iter().filter(|s| s.completes).count(), 3);
        assert_eq!((c.k, c.offset), (3, 0.0), "3 ms is reached within the tolerance");
    }

    #[test]
    fn coarser_steps_take_whole_intervals() {
        let dt = 1e-3;
        let mut c = Clock::at(0.0);
        let spans = run_continuous(&mut c, dt, 0.0, 2.5e-3);
        assert_eq!(spans.len(), 3);
        assert!(spans[..2].iter().all(|s| s.h == dt && s.completes));
        assert_eq!((spans[2].k, spans[2].from, spans[2].completes), (2, 0.0, false));
    }

    /// The samples of each step for master steps of `h`, as (first, end, due) per step.
    fn sample_plan(h: f64, steps: usize) -> Vec<(u64, u64, bool)> {
        let dt = 1e-3;
        let mut c = Clock::at(0.0);
        let mut t = 0.0;
        (0..steps)
            .map(|_| {
                let to = c.plan(t, h, dt).unwrap();
                let s = c.samples(to);
                c.advance(to, s.end);
                c.master_end = t + h;
                t += h;
                (s.first, s.end, s.due)
            })
            .collect()
    }

    #[test]
    fn sampling_follows_the_grid_whatever_the_master_step() {
        // On the grid: one due sample per step.
        assert_eq!(sample_plan(1e-3, 3), vec![(0, 1, true), (1, 2, true), (2, 3, true)]);
        // Finer: a sample at every grid point, held in between.
        assert_eq!(sample_plan(0.5e-3, 4), vec![(0, 1, true), (1, 1, false), (1, 2, true), (2, 2, false)]);
        // No divisor: sample 1 (grid point 1 ms) at the first communication point after it, 1.2 ms.
        assert_eq!(
            sample_plan(0.3e-3, 5),
            vec![(0, 1, true), (1, 1, false), (1, 1, false), (1, 1, false), (1, 2, true)]
        );
        // Coarser: sample 1 runs within the step on the held inputs, sample 2 is due at 2 ms.
        assert_eq!(sample_plan(2e-3, 2), vec![(0, 2, true), (2, 4, true)]);
        assert_eq!(sample_plan(2.5e-3, 2), vec![(0, 2, true), (2, 5, true)]);
    }

    #[test]
    fn same_time_bounds() {
        assert!(same_time(1.0, 1.0 + 1e-10, 1e-3));
        assert!(!same_time(1.0, 1.001, 1e-3));
        // Two ulps where a double is coarser than 1e-6 of a step: at 1e9 s (ulp 1.2e-7 s) a whole step is
        // not "the same time", two ulps are.
        assert!(!same_time(1e9, 1e9 + 1e-3, 1e-3));
        assert!(same_time(1e9, 1e9 + 2.0 * ulp(1e9), 1e-3));
        assert!(!same_time(1e9, 1e9 + 3.0 * ulp(1e9), 1e-3));
        assert!(!same_time(f64::NAN, 0.0, 1e-3));
    }

    #[test]
    fn a_clock_from_outside_is_checked() {
        let dt = Timing::Sampled { period: 1e-3 };
        assert!(Clock { k: 3, samples: 3, ..Clock::at(0.0) }.check(dt, 3).is_ok());
        assert!(Clock { k: 3, samples: 4, ..Clock::at(0.0) }.check(dt, 4).is_ok());
        assert!(Clock { k: 3, samples: 5, ..Clock::at(0.0) }.check(dt, 5).is_err());
        assert!(Clock { k: 3, samples: 3, ..Clock::at(0.0) }.check(dt, 2).is_err());
        assert!(Clock { offset: 2e-3, ..Clock::at(0.0) }.check(dt, 0).is_err());
        assert!(Clock { offset: f64::NAN, ..Clock::at(0.0) }.check(dt, 0).is_err());
        let cont = Timing::Continuous { step: 1e-3 };
        assert!(Clock { k: 7, ..Clock::at(0.0) }.check(cont, 7).is_ok());
        assert!(Clock { k: 7, ..Clock::at(0.0) }.check(cont, 6).is_err());
    }

    /// How a master computes its communication points.
    #[derive(Clone, Copy, Debug)]
    enum Convention {
        /// `t += h`, the sum rounded at every step.
        Accumulate,
        /// `t = t0 + n·h`, rounded once.
        Targets,
        /// Either, switching every few steps (by a fixed pattern).
        Mixed,
    }

    /// `steps` steps of `h = Δ` from `start` by a master of `convention`, through the clock's rule alone
    /// ([`Clock::plan`] and [`Clock::advance`], as `fmi2DoStep` uses them): every point must be accepted
    /// and the FMU must end exactly on grid point `steps` (its own time `start + steps·Δ`, bit for bit).
    fn run_master(start: f64, convention: Convention, steps: u64) {
        let dt = 1e-3;
        let mut c = Clock::at(start);
        let mut t = start;
        for n in 0..steps {
            let accumulate = match convention {
                Convention::Accumulate => true,
                Convention::Targets => false,
                // A pattern of runs of 1 to 7 steps of each convention.
                Convention::Mixed => (n / (1 + n % 7)) % 2 == 0,
            };
            // A master of targets steps to the next one, `h = t0 + (n+1)·h - t`, a few ulps off Δ far
            // from 0; an accumulating one passes Δ itself.
            let h = if accumulate {
                dt
            } else {
                t = start + n as f64 * dt;
                (start + (n + 1) as f64 * dt) - t
            };
            let to = c.plan(t, h, dt).unwrap_or_else(|e| panic!("start {start} s, {convention:?}, step {n}: {e}"));
            assert_eq!((to.k, to.offset), (n + 1, 0.0), "start {start} s, {convention:?}, step {n}");
            c.advance(to, to.k);
            c.master_end = t + h;
            t += h;
        }
        assert_eq!(c.now(dt).to_bits(), (start + steps as f64 * dt).to_bits(), "start {start} s, {convention:?}");
    }

    /// The one time rule at the start times of a run from 0, of a tiny offset, of a Unix time (where an
    /// accumulating master drifts 145 µs from the grid within 2,000 steps of 1 ms) and of 10¹² s (where a
    /// double resolves 0.12 ms, an eighth of the step), both master conventions and their mix, 10⁷ steps.
    #[test]
    fn one_time_rule_at_any_start_time_for_either_master_convention() {
        for start in [0.0, 1e-9, 1.7e9, 1e12] {
            for convention in [Convention::Accumulate, Convention::Targets, Convention::Mixed] {
                run_master(start, convention, 10_000_000);
            }
        }
    }

    /// The drift that the rule absorbs is real: an accumulating master at 1.7e9 s is more than a tenth of a
    /// step off the grid after 2,000 steps (the old relative tolerance's cap), and the FMU still accepts
    /// both its point and the exact grid point.
    #[test]
    fn a_drifting_master_and_the_exact_grid_point_are_both_accepted() {
        let (start, dt) = (1.7e9, 1e-3);
        let mut c = Clock::at(start);
        let mut t = start;
        for _ in 0..2_000 {
            let to = c.plan(t, dt, dt).unwrap();
            c.advance(to, to.k);
            c.master_end = t + dt;
            t += dt;
        }
        let exact = start + 2_000.0 * dt;
        assert!((t - exact).abs() > 1e-4, "drift {} s", t - exact);
        assert_eq!(c.now(dt), exact);
        assert_eq!(c.plan(t, dt, dt).unwrap().k, 2_001);
        assert_eq!(c.plan(exact, dt, dt).unwrap().k, 2_001);
        // A repeated or skipped step is neither.
        assert!(c
            .plan(exact - dt, dt, dt)
            .unwrap_err()
            .to_string()
            .contains("does not match this FMU's time 1700000002 s"));
        assert!(c.plan(exact + dt, dt, dt).is_err());
    }

    /// Where a double cannot hold the grid (Δ = 1 ms at 10¹⁴ s, ulp 0.016 s) a step is refused with the
    /// reason, not taken on a grid it cannot see.
    #[test]
    fn a_time_too_coarse_for_the_grid_is_refused() {
        let c = Clock::at(1e14);
        let e = c.plan(1e14, 1e-3, 1e-3).unwrap_err().to_string();
        assert!(e.contains("a double resolves only") && e.contains("grid step 0.001 s"), "{e}");
    }
}
