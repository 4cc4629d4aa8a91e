//! The plant FMU (`fosmc_plant`): the reference arm [`fosmc::TwoLinkArm`] behind a variable table.
//!
//! `fmi2DoStep(t, h)` integrates over `[t, t + h]` for any `h > 0` with the input torques held: RK4
//! steps of `step_size` on the plant's grid `k·step_size`, a step that starts or ends between grid points
//! shortened to fit (the glue cuts the step, [`fmu_glue::clock`]), so a master on the grid gets the
//! fixed-step numbers bit for bit. With `trial_length = T > 0` the arm restarts from its initial state at
//! every boundary k·T, at that grid point whatever the master's steps: after the step that reaches k·T
//! the outputs are the initial state again, and the disturbance is evaluated in trial-local time. So
//! controller FMU + plant FMU run the SPEC's trials with a plain master loop. Before the first step the
//! outputs are the initial state.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use fosmc::experiment::PlantConfig;
use fosmc::{TwoLinkArm, TwoLinkControllerConfig, TwoLinkState};

use crate::controller_model::fosmc_version;
use fmu_glue::{Access, Initial, Model, ModelError, ModelInfo, Tick, Timing, Variability, Variable, VrBlock};

use crate::{arm_parameters, rename_fields};

/// State of the plant FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantModel {
    /// Coefficients, disturbance and initial state (defaults: SPEC sections 1 and 2).
    config: PlantConfig,
    /// RK4 step \[s\].
    step_size: f64,
    /// T \[s\]; 0 = no restarts.
    trial_length: f64,
    /// Input torques, held over each step.
    tau: [f64; 2],
    /// Built at `fmi2ExitInitializationMode`.
    arm: Option<TwoLinkArm>,
    /// RK4 steps per trial (None: endless).
    steps_per_trial: Option<u64>,
    /// RK4 steps into the running trial.
    step_in_trial: u64,
    /// RK4 steps since initialization.
    steps: u64,
    /// Running trial (1-based).
    trial: u64,
}

impl PlantModel {
    /// The state the outputs show: the arm's, or the initial state before initialization.
    fn state(&self) -> TwoLinkState {
        self.arm.as_ref().map_or(self.config.initial_state, TwoLinkArm::state)
    }

    /// round(T / step_size), or 0 (endless, or not meaningful yet).
    fn steps_per_trial_value(&self) -> Option<u64> {
        let (t, dt) = (self.trial_length, self.step_size);
        (t > 0.0 && dt > 0.0 && t.is_finite() && dt.is_finite()).then(|| (t / dt).round() as u64)
    }
}

/// Library field name → FMU variable name, where they differ.
fn fmu_name(field: &str) -> Option<&'static str> {
    Some(match field {
        "disturbance.amplitude" => "disturbance_amplitude",
        "disturbance.centre" => "disturbance_centre",
        "disturbance.width" => "disturbance_width",
        "initial_state.q1" => "q1_0",
        "initial_state.q2" => "q2_0",
        "initial_state.dq1" => "dq1_0",
        "initial_state.dq2" => "dq2_0",
        "dt" => "step_size",
        _ => return None,
    })
}

macro_rules! real {
    ($unit:expr, |$m:ident| $place:expr) => {
        Access::real($unit, |$m: &PlantModel| $place, |$m: &mut PlantModel, v: f64| $place = v)
    };
}

macro_rules! real_out {
    ($unit:expr, |$m:ident| $value:expr) => {
        Access::real_out($unit, |$m: &PlantModel| $value)
    };
}

fn table() -> Vec<Variable<PlantModel>> {
    use Variable as V;
    // The value references by block, each numbered on in the table's order: parameters (1..), inputs
    // (100..), outputs (200..), calculated parameters (300..), constants (400..).
    let (mut params, mut inputs, mut outputs) = (VrBlock::from(1), VrBlock::from(100), VrBlock::from(200));
    let (mut calculated, mut constants) = (VrBlock::from(300), VrBlock::from(400));
    let s = Some("s");
    let rad = Some("rad");
    let rad_s = Some("rad/s");
    let nm = Some("N.m");
    let (cont, calc) = (Variability::Continuous, Initial::Calculated);
    // Parameters 1..: SPEC sections 1 and 2 (1-6: the arm).
    let mut table =
        arm_parameters(&mut params, "", |m: &PlantModel| m.config.arm, |m: &mut PlantModel| &mut m.config.arm);
    table.extend(crate::disturbance_parameters(
        &mut params,
        "",
        |m: &PlantModel| m.config.disturbance,
        |m: &mut PlantModel| &mut m.config.disturbance,
    ));
    table.extend([
        V::parameter(
            params.next_vr(),
            "q1_0",
            "Initial angle of joint 1 (every trial)",
            real!(rad, |m| m.config.initial_state.q[0]),
        ),
        V::parameter(params.next_vr(), "q2_0", "Initial angle of joint 2", real!(rad, |m| m.config.initial_state.q[1])),
        V::parameter(
            params.next_vr(),
            "dq1_0",
            "Initial rate of joint 1",
            real!(rad_s, |m| m.config.initial_state.dq[0]),
        ),
        V::parameter(
            params.next_vr(),
            "dq2_0",
            "Initial rate of joint 2",
            real!(rad_s, |m| m.config.initial_state.dq[1]),
        ),
        V::parameter(
            params.next_vr(),
            "step_size",
            "RK4 step: the plant's grid (fmi2DoStep takes any h, cut at the grid points)",
            real!(s, |m| m.step_size),
        ),
        V::parameter(
            params.next_vr(),
            "trial_length",
            "Restart from the initial state every trial_length; 0 = never",
            real!(s, |m| m.trial_length),
        ),
        // Inputs 100..
        V::input(inputs.next_vr(), "tau1", "Torque of joint 1, held over the step", real!(nm, |m| m.tau[0])),
        V::input(inputs.next_vr(), "tau2", "Torque of joint 2, held over the step", real!(nm, |m| m.tau[1])),
        // Outputs 200..: the state at the communication point.
        V::output(outputs.next_vr(), "q1", "Angle of joint 1", cont, calc, real_out!(rad, |m| m.state().q[0]))
            .depending_on(&["q1_0"]),
        V::output(
            outputs.next_vr(),
            "q2",
            "Angle of joint 2 (relative to link 1)",
            cont,
            calc,
            real_out!(rad, |m| m.state().q[1]),
        )
        .depending_on(&["q2_0"]),
        V::output(outputs.next_vr(), "dq1", "Rate of joint 1", cont, calc, real_out!(rad_s, |m| m.state().dq[0]))
            .depending_on(&["dq1_0"]),
        V::output(outputs.next_vr(), "dq2", "Rate of joint 2", cont, calc, real_out!(rad_s, |m| m.state().dq[1]))
            .depending_on(&["dq2_0"]),
        // Calculated parameters 300..
        V::calculated(
            calculated.next_vr(),
            "steps_per_trial",
            "round(trial_length / step_size); 0 = endless",
            &["trial_length", "step_size"],
            Access::integer_out(|m: &PlantModel| m.steps_per_trial_value().unwrap_or(0).min(i32::MAX as u64) as i32),
        ),
        // Constants 400..
        V::constant(
            constants.next_vr(),
            "library_version",
            "Version of the fosmc library inside",
            Access::string(|_: &PlantModel| fosmc_version().to_string()),
        ),
    ]);
    table
}

impl Model for PlantModel {
    fmu_glue::state_is_the_model!();

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Self::start())
    }

    const NEEDS_RESOURCES: bool = false;

    fn info(&self) -> ModelInfo {
        let d = TwoLinkControllerConfig::default();
        ModelInfo {
            identifier: "fosmc_plant".into(),
            description: "Two-link arm of the paper's eqs. (1) and (35) with the Gaussian disturbance pulse, \
                          RK4 with zero-order-hold torques, restarting at every trial (fosmc)."
                .into(),
            default_experiment: (0.0, 10.0 * d.trial_length, d.sample_time),
        }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        static TABLE: OnceLock<Arc<[Variable<PlantModel>]>> = OnceLock::new();
        TABLE.get_or_init(|| Arc::from(table())).clone()
    }

    fn check_state(&self, state: &Self::State) -> Result<(), ModelError> {
        state.check_consistency()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let arm = self.validated_arm()?;
        self.arm = Some(arm);
        self.steps_per_trial = self.steps_per_trial_value();
        self.step_in_trial = 0;
        self.steps = 0;
        self.trial = 1;
        Ok(())
    }

    fn timing(&self) -> Timing {
        Timing::Continuous { step: self.step_size }
    }

    fn progress(state: &Self::State) -> (Timing, u64) {
        (state.timing(), state.steps)
    }

    fn step(&mut self, tick: Tick, events: &mut Vec<String>) -> Result<(), ModelError> {
        let Tick::Span(span) = tick else { return Err(ModelError::WrongTick { model: "plant", tick: "sampled" }) };
        let arm = self.arm.as_mut().ok_or(ModelError::NotInitialized { model: "plant" })?;
        arm.step_part(self.tau, span.from, span.h, span.completes).map_err(ModelError::failed)?;
        if span.completes {
            self.steps += 1;
            self.step_in_trial += 1;
            if Some(self.step_in_trial) == self.steps_per_trial {
                arm.reset();
                self.step_in_trial = 0;
                self.trial += 1;
                events.push(format!("trial {} complete: restarted from the initial state", self.trial - 1));
            }
        }
        Ok(())
    }
}

impl PlantModel {
    /// A fresh arm from the parameters, every one checked (as at `fmi2ExitInitializationMode`).
    fn validated_arm(&self) -> Result<TwoLinkArm, ModelError> {
        let c = &self.config;
        let arm = TwoLinkArm::new(c.arm, c.disturbance, c.initial_state, self.step_size)
            .map_err(|e| rename_fields(e, fmu_name))?;
        fosmc::error::check::non_negative("trial_length", self.trial_length).map_err(|e| rename_fields(e, fmu_name))?;
        if self.trial_length > 0.0 && self.trial_length < self.step_size {
            return Err(ModelError::InvalidParameter {
                name: "trial_length".to_string(),
                value: self.trial_length.to_string(),
                expected: format!("0 (no restarts) or at least step_size = {}", self.step_size),
            });
        }
        Ok(arm)
    }

    /// A state (e.g. deserialised, possibly edited by hand) agrees with itself: valid parameters, the arm
    /// inside built from them, counters that fit together, finite inputs.
    fn check_consistency(&self) -> Result<(), ModelError> {
        let bad = |what: String| Err(ModelError::InconsistentState { model: "plant", what });
        if !self.tau.iter().all(|t| t.is_finite()) {
            return bad(format!("input torques {:?} are not finite", self.tau));
        }
        let Some(arm) = &self.arm else {
            return if self.steps == 0 && self.step_in_trial == 0 {
                Ok(())
            } else {
                bad("steps counted before initialization".into())
            };
        };
        let fresh = self.validated_arm()?;
        if arm.parameters() != fresh.parameters()
            || arm.disturbance() != fresh.disturbance()
            || arm.dt().to_bits() != self.step_size.to_bits()
        {
            return bad(format!(
                "its arm (step {} s) contradicts its parameters (step_size = {} s)",
                arm.dt(),
                self.step_size
            ));
        }
        let mut restarted = arm.clone();
        restarted.reset();
        if restarted.state() != self.config.initial_state {
            return bad("its arm restarts from another initial state than q1_0 .. dq2_0".into());
        }
        if self.steps_per_trial != self.steps_per_trial_value() {
            return bad(format!(
                "steps per trial {:?}, but trial_length / step_size gives {:?}",
                self.steps_per_trial,
                self.steps_per_trial_value()
            ));
        }
        let (trial, in_trial) = match self.steps_per_trial {
            Some(n) if n > 0 => (self.steps / n + 1, self.steps % n),
            _ => (1, self.steps),
        };
        if (self.trial, self.step_in_trial) != (trial, in_trial)
            || arm.time().to_bits() != (in_trial as f64 * self.step_size).to_bits()
        {
            return bad(format!(
                "{} steps give trial {trial} step {in_trial}, the state says trial {} step {} (arm at {} s)",
                self.steps,
                self.trial,
                self.step_in_trial,
                arm.time()
            ));
        }
        Ok(())
    }

    /// Every parameter at the library's default (SPEC), nothing computed yet.
    pub fn start() -> Self {
        // The SPEC's trial: T and dt as the controller's defaults (5 s, 1 ms).
        let d = TwoLinkControllerConfig::default();
        PlantModel {
            config: PlantConfig::default(),
            step_size: d.sample_time,
            trial_length: d.trial_length,
            tau: [0.0; 2],
            arm: None,
            steps_per_trial: None,
            step_in_trial: 0,
            steps: 0,
            trial: 1,
        }
    }
}
