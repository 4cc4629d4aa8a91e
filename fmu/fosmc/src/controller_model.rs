//! The controller FMU (`fosmc_controller`): [`fosmc::TwoLinkController`] behind the variable table of SPEC §5.
//!
//! A sampled, zero-order-hold element on the grid `t_k = t_start + k·sample_time`: sample k is one
//! [`fosmc::TwoLinkController::sample`] of the inputs at the first communication point at or after `t_k`, and
//! its outputs hold until the next sample. A master on the grid (`h = sample_time`) takes one sample per
//! `fmi2DoStep`; a finer one samples at the grid points it reaches and holds in between; a coarser one
//! runs the samples its step spans on the inputs held from its start (the glue's clock decides,
//! [`fmu_glue::clock`]). With `trial_length = T > 0`, trial k covers `[(k-1)T, kT)`: the controller
//! applies the learning update at each boundary by itself and evaluates its reference in trial-local
//! time. Before the first sample the outputs hold their start values (0, and `trial` = 1).
//!
//! **Direct feedthrough.** The torque of the sample at `t` is a function of the measurement at `t`, so
//! the outputs follow the inputs within a communication point: once inputs were set after a step (or in
//! initialization mode) at a communication point where a sample is due, reading an output computes that
//! sample's outputs without changing the controller ([`fosmc::TwoLinkController::peek`]; once: reading again,
//! or setting the same values again, changes nothing; setting other values computes them again from the
//! same state). `fmi2DoStep(t, h)` then commits that sample ([`fosmc::TwoLinkController::commit`], without
//! computing it again), or takes the sample if no output was read.
//! Until inputs are set again, the outputs keep the values of the last sample. A master that sets the
//! inputs, steps, then reads (Gauss–Seidel) and one that reads before it steps (fmpy's container) run
//! the same loop, bit for bit. The machinery is the glue's [`fmu_glue::Feedthrough`], shared with the
//! MJCF-arm controller FMU; this file gives it the controller (`Running`) and the inputs (`Inputs`).

use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use fosmc::{
    Reference, ReferenceSample, TwoLinkController, TwoLinkControllerConfig, TwoLinkMeasurement, TwoLinkOutput,
};

use fmu_glue::{
    Access, EnumType, Feedthrough, Initial, Model, ModelError, ModelInfo, SameBits, Sampler, Tick, Timing, Variability,
    Variable, VrBlock,
};

use crate::controller_parameters::{
    controller_fmu_name as fmu_name, controller_parameters, reference_items, Descriptions, IntegerParameters, Places,
};
pub use crate::controller_parameters::{FRACTIONAL_METHOD, METHOD};
use crate::{arm_parameters, rename_fields};

/// The items of the `reference` Integer parameter.
pub static REFERENCE: EnumType = EnumType {
    name: "Reference",
    description: "Which reference the controller tracks",
    items: || {
        reference_items(|r| match r {
            Reference::Sine => "q1d = sin 3t, q2d = cos 3t (trial-local time)",
            Reference::Step => "qd = [1, 1], zero rates",
            Reference::External => "the inputs qd1 .. ddqd2",
        })
    },
};

/// The inputs a sample is computed from (the ten of [`ALL_INPUTS`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Inputs {
    measurement: TwoLinkMeasurement,
    external: ReferenceSample,
}

impl Inputs {
    fn values(&self) -> [f64; 10] {
        let (m, r) = (&self.measurement, &self.external);
        [m.q[0], m.q[1], m.dq[0], m.dq[1], r.qd[0], r.qd[1], r.dqd[0], r.dqd[1], r.ddqd[0], r.ddqd[1]]
    }
}

impl SameBits for Inputs {
    fn same_bits(&self, other: &Self) -> bool {
        self.values().same_bits(&other.values())
    }
}

/// A sample's error with the inputs it was taken from, the largest first named: a finite but absurd
/// input (q2 = 1.8e308) gives a non-finite torque, and the message says where it came from.
#[cold]
fn with_inputs(e: ModelError, inputs: &Inputs) -> ModelError {
    let values = inputs.values();
    let (largest, value) =
        ALL_INPUTS.iter().zip(values).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).expect("ten inputs");
    // `{:?}`: the shortest digits that give the value back, in exponent form when that is shorter.
    let all: Vec<String> = ALL_INPUTS.iter().zip(values).map(|(n, v)| format!("{n} = {v:?}")).collect();
    ModelError::Failed(format!("{e} (from the inputs {}; the largest is {largest} = {value:?})", all.join(", ")))
}

/// The configuration the parameters give (`config` with the Integer parameters decoded), or the first
/// invalid one named.
fn config_from(
    config: &TwoLinkControllerConfig,
    ints: &IntegerParameters,
) -> Result<TwoLinkControllerConfig, ModelError> {
    let mut config = config.clone();
    (config.method, config.reference) = ints.decode(&REFERENCE, &mut config.fractional)?;
    Ok(config)
}

/// The running controller as the feedthrough machinery drives it: the model's controller, and the
/// parameters that build one in initialization mode.
struct Running<'a> {
    controller: &'a mut Option<TwoLinkController>,
    config: &'a TwoLinkControllerConfig,
    ints: &'a IntegerParameters,
}

impl Running<'_> {
    /// The running controller (its own reference decides whether the external inputs are read: in
    /// initialization mode the parameters' may not be decoded yet).
    fn controller(&mut self) -> Result<&mut TwoLinkController, ModelError> {
        self.controller.as_mut().ok_or(ModelError::NotInitialized { model: "controller" })
    }
}

/// The external reference a controller samples with, if its reference is external.
fn external<'a>(controller: &TwoLinkController, inputs: &'a Inputs) -> Option<&'a ReferenceSample> {
    (controller.config().reference == Reference::External).then_some(&inputs.external)
}

/// A sample's outputs into the outputs buffer, copied once from where they lie (see [`copy_output`]).
#[inline]
fn write_output(result: fosmc::Result<TwoLinkOutput>, out: &mut Option<TwoLinkOutput>) -> Result<(), ModelError> {
    // Copied once, from the result where it lies into the output: moving it out of the result
    // (`*out = Some(..?)`) took three 160-byte memcpy calls, a fifth of the glue's time per step.
    let sample = match &result {
        Ok(sample) => sample,
        Err(e) => return Err(ModelError::failed(e)),
    };
    match out {
        Some(slot) => copy_output(slot, sample),
        None => *out = Some(*sample),
    }
    Ok(())
}

impl Sampler<Inputs, Option<TwoLinkOutput>> for Running<'_> {
    fn peek(&mut self, inputs: &Inputs, out: &mut Option<TwoLinkOutput>) -> Result<bool, ModelError> {
        if self.controller.is_none() {
            // Initialization mode: a controller from the parameters as they are now.
            match config_from(self.config, self.ints)
                .and_then(|c| TwoLinkController::new(c).map_err(|e| rename_fields(e, fmu_name)))
            {
                Ok(c) => *self.controller = Some(c),
                // Invalid parameters: the outputs keep their start values; fmi2ExitInitializationMode names the problem.
                Err(_) => return Ok(false),
            }
        }
        let controller = self.controller()?;
        write_output(controller.peek(&inputs.measurement, external(controller, inputs)), out)?;
        Ok(true)
    }

    fn commit(&mut self, _inputs: &Inputs, out: &Option<TwoLinkOutput>) -> Result<(), ModelError> {
        let out = out.as_ref().ok_or_else(|| ModelError::failed("internal error: a pending sample without outputs"))?;
        self.controller()?.commit(out).map_err(ModelError::failed)
    }

    /// In place: this is `fmi2DoStep`'s path when nothing was read ahead.
    fn sample(&mut self, inputs: &Inputs, out: &mut Option<TwoLinkOutput>) -> Result<(), ModelError> {
        let controller = self.controller()?;
        let external = external(controller, inputs);
        write_output(controller.sample(&inputs.measurement, external), out)
    }
}

/// Equal outputs, every number by its bits.
fn same_output_bits(a: &TwoLinkOutput, b: &TwoLinkOutput) -> bool {
    let numbers = |o: &TwoLinkOutput| {
        let r = &o.reference;
        [o.tau, o.tau_demanded, r.qd, r.dqd, r.ddqd, o.e, o.de, o.s, o.f_hat, o.a_ff]
    };
    numbers(a).iter().flatten().zip(numbers(b).iter().flatten()).all(|(x, y)| x.to_bits() == y.to_bits())
        && (a.trial, a.sample) == (b.trial, b.sample)
}

/// `*to = *from` without libc's memcpy: LLVM turns a copy of the whole 176-byte output (or of all its
/// fields in a row) into a memcpy call, here its AVX-512 variant, which with the stall of the reads of
/// the freshly stored output that follow cost about as much as the rest of `fmi2DoStep`'s glue. Copied
/// in two parts below the size LLVM copies inline, the first out of line so that the two are not
/// merged again. The patterns name every field, so a new one cannot be forgotten.
#[inline]
fn copy_output(to: &mut TwoLinkOutput, from: &TwoLinkOutput) {
    #[inline(never)]
    fn head(to: &mut TwoLinkOutput, from: &TwoLinkOutput) {
        (to.tau, to.reference, to.e, to.de) = (from.tau, from.reference, from.e, from.de);
    }
    head(to, from);
    // After the call: `from` was just stored by the controller, and read at once its fields did not come
    // from the store buffer (a 16-byte load of two 8-byte stores stalls until they land).
    let TwoLinkOutput { tau: _, tau_demanded, reference: _, e: _, de: _, s, f_hat, a_ff, trial, sample } = *from;
    (to.tau_demanded, to.s, to.f_hat, to.a_ff, to.trial, to.sample) = (tau_demanded, s, f_hat, a_ff, trial, sample);
}

/// State of the controller FMU: parameters, inputs, the last outputs and the controller itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerModel {
    /// Real and Boolean parameters, in the library's own struct (defaults: SPEC).
    config: TwoLinkControllerConfig,
    ints: IntegerParameters,
    measurement: TwoLinkMeasurement,
    external: ReferenceSample,
    /// What the last `fmi2DoStep` computed (None before the first).
    output: Option<TwoLinkOutput>,
    /// Built at `fmi2ExitInitializationMode` (or when an output is read in initialization mode). A
    /// pending sample was peeked at it: it has not taken that sample yet.
    controller: Option<TwoLinkController>,
    /// Samples committed since initialization.
    steps: u64,
    /// `fmi2ExitInitializationMode` succeeded.
    initialized: bool,
    /// Inputs set since the last step, and the sample at the current communication point computed
    /// ahead of `fmi2DoStep` (direct feedthrough).
    feedthrough: Feedthrough<Inputs, Option<TwoLinkOutput>>,
}

impl ControllerModel {
    /// The running controller, if initialized (for tests and tools).
    pub fn controller(&self) -> Option<&TwoLinkController> {
        self.controller.as_ref()
    }

    /// What the outputs show: the sample the current inputs give (if computed), else the last one.
    /// (A reference: each output variable reads one field, and copying the whole output for each cost
    /// more than the rest of an `fmi2GetReal`.)
    fn out(&self) -> &TwoLinkOutput {
        /// The outputs before the first sample: zeros, in trial 1.
        static BEFORE_THE_FIRST_SAMPLE: TwoLinkOutput = TwoLinkOutput {
            tau: [0.0; 2],
            tau_demanded: [0.0; 2],
            reference: ReferenceSample { qd: [0.0; 2], dqd: [0.0; 2], ddqd: [0.0; 2] },
            e: [0.0; 2],
            de: [0.0; 2],
            s: [0.0; 2],
            f_hat: [0.0; 2],
            a_ff: [0.0; 2],
            trial: 1,
            sample: 0,
        };
        // (Without a pending sample the inputs are not even gathered: every output read asks this.)
        let shown = if self.feedthrough.pending().is_some() { self.feedthrough.shown(&self.inputs()) } else { None };
        match shown {
            Some(Some(out)) => out,
            _ => self.output.as_ref().unwrap_or(&BEFORE_THE_FIRST_SAMPLE),
        }
    }

    /// The inputs as they are now.
    fn inputs(&self) -> Inputs {
        Inputs { measurement: self.measurement, external: self.external }
    }

    /// The library configuration the parameters give, or the first invalid one named.
    fn config_from_parameters(&self) -> Result<TwoLinkControllerConfig, ModelError> {
        config_from(&self.config, &self.ints)
    }

    /// round(T / dt), or 0 for an endless trial or values that do not make sense (yet).
    fn samples_per_trial(&self) -> i32 {
        let (t, dt) = (self.config.trial_length, self.config.sample_time);
        if t > 0.0 && dt > 0.0 && t.is_finite() && dt.is_finite() {
            (t / dt).round().min(i32::MAX as f64) as i32
        } else {
            0
        }
    }
}

/// `Access::Real` of a place in the model's state, with a unit.
macro_rules! real {
    ($unit:expr, |$m:ident| $place:expr) => {
        Access::real($unit, |$m: &ControllerModel| $place, |$m: &mut ControllerModel, v: f64| $place = v)
    };
}

/// `Access::Real` of an input: setting it marks the inputs as new (the outputs follow them).
macro_rules! real_in {
    ($unit:expr, |$m:ident| $place:expr) => {
        Access::real(
            $unit,
            |$m: &ControllerModel| $place,
            |$m: &mut ControllerModel, v: f64| {
                $place = v;
                $m.feedthrough.inputs_set();
            },
        )
    };
}

/// A read-only Real output.
macro_rules! real_out {
    ($unit:expr, |$m:ident| $value:expr) => {
        Access::real_out($unit, |$m: &ControllerModel| $value)
    };
}

/// Every input: the torque depends on the whole measurement (the nominal model couples the joints) and on
/// the external reference when `reference = external`.
const ALL_INPUTS: [&str; 10] = ["q1", "q2", "dq1", "dq2", "qd1", "qd2", "dqd1", "dqd2", "ddqd1", "ddqd2"];
/// The inputs of one joint's surface (and of its network, which reads e, de and s).
const JOINT_INPUTS: [[&str; 4]; 2] = [["q1", "dq1", "qd1", "dqd1"], ["q2", "dq2", "qd2", "dqd2"]];

fn table() -> Vec<Variable<ControllerModel>> {
    use Variable as V;
    // The value references by block, each numbered on in the table's order: the parameters of this FMU's
    // own after `method` and `sample_time` (3..), inputs (100..), the external reference (110..), outputs
    // (200..), calculated parameters (300..), constants (400..), and the nominal arm appended later (23..).
    let (mut own, mut inputs, mut reference, mut outputs) =
        (VrBlock::from(3), VrBlock::from(100), VrBlock::from(110), VrBlock::from(200));
    let (mut calculated, mut constants, mut nominal_arm) = (VrBlock::from(300), VrBlock::from(400), VrBlock::from(23));
    let per_s = Some("1/s");
    let rad = Some("rad");
    let rad_s = Some("rad/s");
    let rad_s2 = Some("rad/s2");
    let nm = Some("N.m");
    let (disc, exact) = (Variability::Discrete, Initial::Exact);
    // Parameters 1..: SPEC section 3, the rows both controller FMUs share around the two gains of this arm.
    let c = vec![
        V::parameter(own.next_vr(), "c1", "Surface gain c of joint 1", real!(per_s, |m| m.config.c[0])),
        V::parameter(own.next_vr(), "c2", "Surface gain c of joint 2", real!(per_s, |m| m.config.c[1])),
    ];
    let places = Places {
        config: |m: &ControllerModel| &m.config,
        config_mut: |m: &mut ControllerModel| &mut m.config,
        ints: |m: &ControllerModel| &m.ints,
        ints_mut: |m: &mut ControllerModel| &mut m.ints,
        model_scale: |m: &ControllerModel| m.config.model_scale,
        set_model_scale: |m: &mut ControllerModel, v| m.config.model_scale = v,
    };
    let descriptions = Descriptions {
        sample_time: "Sample time dt: one sample at every grid point k·dt, outputs held in between (any master step)",
        model_scale: "rho: the nominal model is rho (M, C, G); 1 = exact model",
        reference: format!("Reference (external: the inputs qd*): {}", REFERENCE.legend()),
        disturbance_feedforward: "Add the known disturbance F(t) to u (the paper's eq. 13)",
    };
    let mut table = controller_parameters(places, descriptions, c);
    table.extend(vec![
        // Inputs 100..: the measurement and the external reference.
        V::input(inputs.next_vr(), "q1", "Measured angle of joint 1", real_in!(rad, |m| m.measurement.q[0])),
        V::input(
            inputs.next_vr(),
            "q2",
            "Measured angle of joint 2 (relative to link 1)",
            real_in!(rad, |m| m.measurement.q[1]),
        ),
        V::input(inputs.next_vr(), "dq1", "Measured rate of joint 1", real_in!(rad_s, |m| m.measurement.dq[0])),
        V::input(inputs.next_vr(), "dq2", "Measured rate of joint 2", real_in!(rad_s, |m| m.measurement.dq[1])),
        V::input(
            reference.next_vr(),
            "qd1",
            "External reference angle, joint 1 (reference = external)",
            real_in!(rad, |m| m.external.qd[0]),
        ),
        V::input(reference.next_vr(), "qd2", "External reference angle, joint 2", real_in!(rad, |m| m.external.qd[1])),
        V::input(
            reference.next_vr(),
            "dqd1",
            "External reference rate, joint 1",
            real_in!(rad_s, |m| m.external.dqd[0]),
        ),
        V::input(
            reference.next_vr(),
            "dqd2",
            "External reference rate, joint 2",
            real_in!(rad_s, |m| m.external.dqd[1]),
        ),
        V::input(
            reference.next_vr(),
            "ddqd1",
            "External reference acceleration, joint 1",
            real_in!(rad_s2, |m| m.external.ddqd[0]),
        ),
        V::input(
            reference.next_vr(),
            "ddqd2",
            "External reference acceleration, joint 2",
            real_in!(rad_s2, |m| m.external.ddqd[1]),
        ),
        // Outputs 200..: the sample at the communication point (direct feedthrough from the inputs it
        // uses), held over [t, t+h) and until inputs are set again.
        V::output(
            outputs.next_vr(),
            "tau1",
            "Torque of joint 1 of the sample at t, held over [t, t+h)",
            disc,
            exact,
            real_out!(nm, |m| m.out().tau[0]),
        )
        .with_feedthrough(&ALL_INPUTS),
        V::output(outputs.next_vr(), "tau2", "Torque of joint 2", disc, exact, real_out!(nm, |m| m.out().tau[1]))
            .with_feedthrough(&ALL_INPUTS),
        V::output(
            outputs.next_vr(),
            "e1",
            "Tracking error qd1 - q1 of the sample",
            disc,
            exact,
            real_out!(rad, |m| m.out().e[0]),
        )
        .with_feedthrough(&["q1", "qd1"]),
        V::output(outputs.next_vr(), "e2", "Tracking error qd2 - q2", disc, exact, real_out!(rad, |m| m.out().e[1]))
            .with_feedthrough(&["q2", "qd2"]),
        V::output(outputs.next_vr(), "de1", "Rate error dqd1 - dq1", disc, exact, real_out!(rad_s, |m| m.out().de[0]))
            .with_feedthrough(&["dq1", "dqd1"]),
        V::output(outputs.next_vr(), "de2", "Rate error dqd2 - dq2", disc, exact, real_out!(rad_s, |m| m.out().de[1]))
            .with_feedthrough(&["dq2", "dqd2"]),
        V::output(
            outputs.next_vr(),
            "s1",
            "Sliding surface of joint 1 (the method's own)",
            disc,
            exact,
            real_out!(None, |m| m.out().s[0]),
        )
        .with_feedthrough(&JOINT_INPUTS[0]),
        V::output(
            outputs.next_vr(),
            "s2",
            "Sliding surface of joint 2",
            disc,
            exact,
            real_out!(None, |m| m.out().s[1]),
        )
        .with_feedthrough(&JOINT_INPUTS[1]),
        V::output(
            outputs.next_vr(),
            "f_hat1",
            "RBF estimate of joint 1 (0 without the network)",
            disc,
            exact,
            real_out!(nm, |m| m.out().f_hat[0]),
        )
        .with_feedthrough(&JOINT_INPUTS[0]),
        V::output(
            outputs.next_vr(),
            "f_hat2",
            "RBF estimate of joint 2",
            disc,
            exact,
            real_out!(nm, |m| m.out().f_hat[1]),
        )
        .with_feedthrough(&JOINT_INPUTS[1]),
        V::output(
            outputs.next_vr(),
            "trial",
            "Trial of the sample (1-based)",
            disc,
            exact,
            Access::integer_out(|m: &ControllerModel| m.out().trial.min(i32::MAX as usize) as i32),
        ),
        // Calculated parameters 300..
        V::calculated(
            calculated.next_vr(),
            "samples_per_trial",
            "round(trial_length / sample_time); 0 = endless",
            &["trial_length", "sample_time"],
            Access::integer_out(|m: &ControllerModel| m.samples_per_trial()),
        ),
        // Constants 400..
        V::constant(
            constants.next_vr(),
            "library_version",
            "Version of the fosmc library inside",
            Access::string(|_: &ControllerModel| fosmc_version().to_string()),
        ),
    ]);
    // The nominal arm, appended to the parameters' block (value references 23..28): the controller's
    // model is model_scale × these (defaults: the paper's arm, the plant FMU's defaults).
    table.extend(arm_parameters(
        &mut nominal_arm,
        "Nominal arm (the model is model_scale × nu, a, b, g1, g2): ",
        |m: &ControllerModel| m.config.arm,
        |m: &mut ControllerModel| &mut m.config.arm,
    ));
    table
}

/// Version of the `fosmc` crate this FMU was built from (the workspace shares one version).
pub fn fosmc_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

impl Model for ControllerModel {
    fmu_glue::state_is_the_model!();

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Self::start())
    }

    const NEEDS_RESOURCES: bool = false;

    fn info(&self) -> ModelInfo {
        let d = TwoLinkControllerConfig::default();
        ModelInfo {
            identifier: "fosmc_controller".into(),
            description: "Fractional-order iterative sliding-mode controller with an RBF network for a two-link arm \
                          (fosmc). One fmi2DoStep is one controller sample."
                .into(),
            default_experiment: (0.0, 10.0 * d.trial_length, d.sample_time),
        }
    }

    fn variables(&self) -> Arc<[Variable<Self>]> {
        static TABLE: OnceLock<Arc<[Variable<ControllerModel>]>> = OnceLock::new();
        TABLE.get_or_init(|| Arc::from(table())).clone()
    }

    fn enum_types(&self) -> Vec<&'static EnumType> {
        // `method`, `reference` and `fractional_method` are Integers numbering these items: libcosim/OSP ignores Enumeration variables and fmpy's container FMU cannot map them,
        // while every master sets an Integer. The items are listed in the variables' descriptions.
        Vec::new()
    }

    fn check_state(&self, state: &Self::State) -> Result<(), ModelError> {
        // The library's checked `Deserialize` already refused a controller that contradicts its own
        // configuration; what is checked here is the FMU's part around it.
        state.check_consistency()
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let config = self.config_from_parameters()?;
        // TwoLinkController::new validates the whole configuration; rename_fields gives its errors the FMU's names.
        let fresh = TwoLinkController::new(config.clone()).map_err(|e| rename_fields(e, fmu_name))?;
        // A sample read in initialization mode from these very parameters stays pending (the first
        // fmi2DoStep commits it; `controller` is the state it was peeked at); anything else starts from
        // the fresh one.
        let same = self.controller.as_ref() == Some(&fresh);
        if !self.feedthrough.keep_at_initialization(same) {
            self.controller = Some(fresh);
        }
        self.initialized = true;
        self.config = config;
        self.output = None;
        self.steps = 0;
        Ok(())
    }

    fn inputs_changed(&mut self) {
        // (The input setters mark the inputs as new themselves: a parameter set is not a new measurement.)
        if !self.initialized {
            // Before initialization a set may have been a parameter: a sample read ahead is stale.
            self.feedthrough.discard();
            self.controller = None;
        }
    }

    fn update_outputs(&mut self) -> Result<(), ModelError> {
        // No input set since the step: nothing to read ahead (the usual get after fmi2DoStep).
        if !self.feedthrough.is_fresh() {
            return Ok(());
        }
        let inputs = self.inputs();
        let mut running = Running { controller: &mut self.controller, config: &self.config, ints: &self.ints };
        self.feedthrough.read_ahead(&inputs, &self.output, &mut running).map_err(|e| with_inputs(e, &inputs))
    }

    fn timing(&self) -> Timing {
        Timing::Sampled { period: self.config.sample_time }
    }

    fn end_step(&mut self) -> Result<(), ModelError> {
        self.feedthrough.step_ended();
        Ok(())
    }

    fn progress(state: &Self::State) -> (Timing, u64) {
        (state.timing(), state.steps)
    }

    fn step(&mut self, tick: Tick, events: &mut Vec<String>) -> Result<(), ModelError> {
        let Tick::Sample { .. } = tick else {
            return Err(ModelError::WrongTick { model: "controller", tick: "integrated" });
        };
        // The pending sample if it was read from these inputs, else the sample taken (again) — in place
        // when nothing was read ahead (see `Running::sample`).
        let inputs = self.inputs();
        let mut running = Running { controller: &mut self.controller, config: &self.config, ints: &self.ints };
        self.feedthrough.commit(&inputs, &mut self.output, &mut running).map_err(|e| with_inputs(e, &inputs))?;
        // By reference: the output is 160 bytes, and copying it was a memcpy call on every step.
        let (Some(out), Some(controller)) = (&self.output, &self.controller) else {
            return Err(ModelError::NotInitialized { model: "controller" });
        };
        if controller.trial() != out.trial {
            events.push(format!(
                "trial {} complete after {} samples: learning update applied, trial {} starts",
                out.trial,
                out.sample + 1,
                controller.trial()
            ));
        }
        self.steps += 1;
        Ok(())
    }
}

impl ControllerModel {
    /// A state (e.g. deserialised, possibly edited by hand) agrees with itself: the FMU's copy of the
    /// configuration is the one its parameters give and the one of the library controller inside, the
    /// sample counters fit together, the inputs are finite.
    fn check_consistency(&self) -> Result<(), ModelError> {
        let bad = |what: String| Err(ModelError::InconsistentState { model: "controller", what });
        let m = &self.measurement;
        let r = &self.external;
        let inputs = [m.q[0], m.q[1], m.dq[0], m.dq[1], r.qd[0], r.qd[1], r.dqd[0], r.dqd[1], r.ddqd[0], r.ddqd[1]];
        if !inputs.iter().all(|v| v.is_finite()) {
            return bad(format!("inputs {inputs:?} are not all finite"));
        }
        let same_config = |c: &TwoLinkController, what: &str| -> Result<(), ModelError> {
            if c.config() != &self.config {
                return bad(format!("the {what} runs another configuration than the FMU's parameters"));
            }
            Ok(())
        };
        // The sample index (global, counted from the start) a controller will take next.
        let next = |c: &TwoLinkController| -> u64 {
            (c.samples_per_trial().unwrap_or(0) * (c.trial() - 1) + c.sample_index()) as u64
        };
        if !self.initialized {
            if self.steps != 0 || self.output.is_some() {
                return bad("samples counted before initialization".into());
            }
            return Ok(());
        }
        let config = self.config_from_parameters()?;
        if config != self.config {
            return bad("its configuration is not the one its parameters give".into());
        }
        self.config.validate().map_err(|e| rename_fields(e, fmu_name))?;
        let Some(controller) = &self.controller else { return bad("initialized without a controller".into()) };
        same_config(controller, "controller")?;
        self.feedthrough.check(self.steps, next(controller)).map_err(|e| e.to_string()).or_else(bad)?;
        if let Some(p) = self.feedthrough.pending() {
            // Its outputs must be those its inputs give at the running controller: the step commits
            // them without computing them again. (A peek writes the controller's output buffer, so the
            // check, which runs once per restored state, peeks a copy.)
            let peeked = controller.clone().peek(&p.inputs.measurement, external(controller, &p.inputs));
            match (&p.out, peeked) {
                (Some(out), Ok(peeked)) if same_output_bits(out, &peeked) => {}
                _ => return bad("the pending sample's outputs are not those of its inputs".into()),
            }
        }
        Ok(())
    }

    /// Every parameter at the library's default (SPEC), nothing computed yet.
    pub fn start() -> Self {
        let config = TwoLinkControllerConfig::default();
        let ints = IntegerParameters::of(config.method, config.reference, &config.fractional);
        ControllerModel {
            config,
            ints,
            measurement: TwoLinkMeasurement::default(),
            external: ReferenceSample::default(),
            output: None,
            controller: None,
            steps: 0,
            initialized: false,
            feedthrough: Feedthrough::default(),
        }
    }
}
