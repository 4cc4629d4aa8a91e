use serde::{Deserialize, Serialize};

use super::{rk4_step, ContinuousSystem, Disturbance, TwoLinkParameters};
use crate::error::{check, ensure_finite, Result};
use crate::linalg::Vec2;

/// State of the arm: joint angles \[rad\] and joint rates [rad/s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoLinkState {
    /// Joint angles q = [q1, q2] (q2 relative to link 1).
    pub q: Vec2,
    /// Joint rates q̇.
    pub dq: Vec2,
}

impl TwoLinkState {
    /// The initial state of every tracking trial (SPEC §2): q = [0, 1], q̇ = [3, 0], equal to the sine
    /// reference at t = 0.
    pub fn tracking_start() -> Self {
        TwoLinkState { q: [0.0, 1.0], dq: [3.0, 0.0] }
    }

    /// At rest at q = [0, 0] (the unit-step test).
    pub fn rest() -> Self {
        TwoLinkState { q: [0.0, 0.0], dq: [0.0, 0.0] }
    }

    /// As `[q1, q2, q̇1, q̇2]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.q[0], self.q[1], self.dq[0], self.dq[1]]
    }

    /// From `[q1, q2, q̇1, q̇2]`.
    pub fn from_array(x: [f64; 4]) -> Self {
        TwoLinkState { q: [x[0], x[1]], dq: [x[2], x[3]] }
    }

    /// Every entry must be finite; the error names the field.
    pub fn validate(&self, field: &str) -> Result<()> {
        for (name, v) in [("q1", self.q[0]), ("q2", self.q[1]), ("dq1", self.dq[0]), ("dq2", self.dq[1])] {
            check::finite(&format!("{field}.{name}"), v)?;
        }
        Ok(())
    }
}

/// The rigid two-link arm `M(q) q̈ + C(q, q̇) q̇ + G(q) + F(t)·[1, 1]ᵀ = u` (eq. 1 with eq. 35),
/// integrated by RK4 at a fixed step with `u` and `F` held over the step (SPEC §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TwoLinkArm {
    params: TwoLinkParameters,
    disturbance: Disturbance,
    dt: f64,
    initial: TwoLinkState,
    state: TwoLinkState,
    /// Time since the last reset \[s\], kept as a sample count so it does not drift.
    samples: u64,
}

/// The ODE in the form every system of the crate shares: the input is the net generalised force
/// `u - F·[1, 1]` already held for the step.
impl ContinuousSystem<4, 2> for TwoLinkParameters {
    fn derivative(&self, _t: f64, x: &[f64; 4], tau: &[f64; 2]) -> [f64; 4] {
        let q = [x[0], x[1]];
        let dq = [x[2], x[3]];
        let (m, bias) = self.mass_and_bias(q, dq);
        let rhs = [tau[0] - bias[0], tau[1] - bias[1]];
        // M is positive definite for validated parameters; NaN propagates and is caught by `step`.
        let ddq = m.solve_spd(rhs).unwrap_or([f64::NAN; 2]);
        [dq[0], dq[1], ddq[0], ddq[1]]
    }
}

impl TwoLinkArm {
    /// A validated arm starting (and restarting) from `initial`, stepped at `dt`.
    pub fn new(params: TwoLinkParameters, disturbance: Disturbance, initial: TwoLinkState, dt: f64) -> Result<Self> {
        params.validate()?;
        disturbance.validate()?;
        initial.validate("initial_state")?;
        check::positive("dt", dt)?;
        Ok(TwoLinkArm { params, disturbance, dt, initial, state: initial, samples: 0 })
    }

    /// The paper's plant with the SPEC defaults: 1 ms step, the disturbance on, the tracking start state.
    pub fn paper_default() -> Self {
        Self::new(TwoLinkParameters::default(), Disturbance::default(), TwoLinkState::tracking_start(), 1e-3)
            .expect("defaults are valid")
    }

    /// Coefficients.
    pub fn parameters(&self) -> &TwoLinkParameters {
        &self.params
    }

    /// Disturbance model.
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }

    /// Current state.
    pub fn state(&self) -> TwoLinkState {
        self.state
    }

    /// Current state, borrowed.
    pub fn state_ref(&self) -> &TwoLinkState {
        &self.state
    }

    /// Time since the last reset \[s\].
    pub fn time(&self) -> f64 {
        self.samples as f64 * self.dt
    }

    /// Integration step \[s\].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Back to the initial state at t = 0 (the start of a trial).
    pub fn reset(&mut self) {
        self.state = self.initial;
        self.samples = 0;
    }

    /// Overwrite the state (e.g. from a master algorithm); it must be finite.
    pub fn set_state(&mut self, state: TwoLinkState) -> Result<()> {
        state.validate("state")?;
        self.state = state;
        Ok(())
    }

    /// Advance one step `dt` with the torque `u` held over it. `F(t_n)` is evaluated at the step's start
    /// and held too. A non-finite torque or resulting state is an error naming the quantity and time.
    pub fn step(&mut self, u: [f64; 2]) -> Result<TwoLinkState> {
        self.step_part(u, 0.0, self.dt, true)
    }

    /// Advance by `h` from `from` past the current sample time `t_n` (a step of a master that does not
    /// step at `dt`: `0 <= from`, `from + h <= dt`), the torque and `F(t_n + from)` held over it. When
    /// the step `completes` the sample interval, the time moves on to `t_(n+1)`; otherwise it stays at
    /// `t_n` and the next part continues from `from + h`. A whole step (`from = 0`, `h = dt`) is
    /// [`TwoLinkArm::step`] bit for bit.
    pub fn step_part(&mut self, u: [f64; 2], from: f64, h: f64, completes: bool) -> Result<TwoLinkState> {
        let t = self.time() + from;
        ensure_finite("tau1", t, u[0])?;
        ensure_finite("tau2", t, u[1])?;
        let f = self.disturbance.at(t);
        let x = rk4_step(&self.params, t, &self.state.to_array(), &[u[0] - f, u[1] - f], h);
        for (name, v) in ["q1", "q2", "dq1", "dq2"].iter().zip(x) {
            ensure_finite(name, t + h, v)?;
        }
        self.state = TwoLinkState::from_array(x);
        if completes {
            self.samples += 1;
        }
        Ok(self.state)
    }
}
