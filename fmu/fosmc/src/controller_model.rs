//! The controller FMU (`fosmc_controller`): [`fosmc::Controller`] behind the variable table of SPEC §5.
//!
//! One `fmi2DoStep(t, h)` is one [`fosmc::Controller::sample`] with the inputs held at `t`; its outputs
//! hold for `[t, t + h)`. `h` must equal `sample_time`. With `trial_length = T > 0`, trial k covers
//! `[(k-1)T, kT)`: the controller applies the learning update at each boundary by itself and evaluates
//! its reference in trial-local time. Before the first step the outputs hold their start values (0, and
//! `trial` = 1): nothing is computed until the first sample.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use fosmc::{ControlOutput, Controller, ControllerConfig, Measurement, Reference, ReferenceSample};

use fmu_glue::{Access, EnumType, Initial, Model, ModelError, ModelInfo, Variability, Variable};

use crate::rename_fields;
pub use fmu_vocabulary::{FRACTIONAL_METHOD, METHOD, STEP_SIZE_TOLERANCE};
use fmu_vocabulary::{controller_fmu_name as fmu_name, IntegerParameters};

/// The `reference` Enumeration.
pub static REFERENCE: EnumType = EnumType {
    name: "Reference",
    description: "Which reference the controller tracks",
    items: || {
        Reference::ALL
            .iter()
            .map(|r| {
                let d = match r {
                    Reference::Sine => "q1d = sin 3t, q2d = cos 3t (trial-local time)",
                    Reference::Step => "qd = [1, 1], zero rates",
                    Reference::External => "the inputs qd1 .. ddqd2",
                };
                (r.name(), d)
            })
            .collect()
    },
};

/// State of the controller FMU: parameters, inputs, the last outputs and the controller itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerModel {
    /// Real and Boolean parameters, in the library's own struct (defaults: SPEC).
    config: ControllerConfig,
    ints: IntegerParameters,
    measurement: Measurement,
    external: ReferenceSample,
    /// What the last `fmi2DoStep` computed (None before the first).
    output: Option<ControlOutput>,
    /// Built at `fmi2ExitInitializationMode`.
    controller: Option<Controller>,
    /// Samples taken since initialization.
    steps: u64,
}

impl ControllerModel {
    /// The running controller, if initialized (for tests and tools).
    pub fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }

    fn out(&self) -> ControlOutput {
        self.output.unwrap_or(ControlOutput { trial: 1, ..ControlOutput::default() })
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

/// `Access::Real` with a unit.
macro_rules! real {
    ($unit:expr, |$m:ident| $place:expr) => {
        Access::real($unit, |$m: &ControllerModel| $place, |$m: &mut ControllerModel, v: f64| $place = v)
    };
}

/// A read-only Real output.
macro_rules! real_out {
    ($unit:expr, |$m:ident| $value:expr) => {
        Access::real_out($unit, |$m: &ControllerModel| $value)
    };
}

fn table() -> Vec<Variable<ControllerModel>> {
    use Variable as V;
    let s = Some("s");
    let per_s = Some("1/s");
    let rad = Some("rad");
    let rad_s = Some("rad/s");
    let rad_s2 = Some("rad/s2");
    let nm = Some("N.m");
    let (disc, exact) = (Variability::Discrete, Initial::Exact);
    vec![
        // Parameters 1..: SPEC section 3.
        V::parameter(1, "method", "Controller: ismc, rism, fism, rfism, fismsc, rfismsc", Access::enumeration(&METHOD, |m: &ControllerModel| m.ints.method, |m: &mut ControllerModel, v| m.ints.method = v)),
        V::parameter(2, "sample_time", "Sample time dt; every fmi2DoStep must have h = sample_time", real!(s, |m| m.config.sample_time)),
        V::parameter(3, "c1", "Surface gain c of joint 1", real!(per_s, |m| m.config.c[0])),
        V::parameter(4, "c2", "Surface gain c of joint 2", real!(per_s, |m| m.config.c[1])),
        V::parameter(5, "lambda", "lambda of the exponential reaching law", real!(rad_s2, |m| m.config.lambda)),
        V::parameter(6, "k", "k of the reaching laws", real!(per_s, |m| m.config.k)),
        V::parameter(7, "beta", "Fractional order beta, 0 < beta < 1", real!(None, |m| m.config.beta)),
        V::parameter(8, "gamma", "gamma of the robust term gamma sign(s) (RBF variants)", real!(nm, |m| m.config.gamma)),
        V::parameter(9, "Gamma", "Adaptation gain of the RBF weights (eq. 14)", real!(None, |m| m.config.adaptation_gain)),
        V::parameter(10, "rbf_width", "Width b of the Gaussians", real!(None, |m| m.config.rbf_width)),
        V::parameter(11, "learning_gain", "Iterative learning gain L", real!(per_s, |m| m.config.learning_gain)),
        V::parameter(12, "trial_length", "Trial length T; 0 = one endless trial, no learning", real!(s, |m| m.config.trial_length)),
        V::parameter(13, "model_scale", "rho: the nominal model is rho (M, C, G); 1 = exact model", real!(None, |m| m.config.model_scale)),
        V::parameter(14, "reference", "Reference: sine, step or external (inputs qd*)", Access::enumeration(&REFERENCE, |m: &ControllerModel| m.ints.reference, |m: &mut ControllerModel, v| m.ints.reference = v)),
        V::parameter(15, "fractional_method", "Fractional operator discretisation", Access::enumeration(&FRACTIONAL_METHOD, |m: &ControllerModel| m.ints.fractional_method, |m: &mut ControllerModel, v| m.ints.fractional_method = v)),
        V::parameter(16, "memory_length", "Window in samples for short_memory", Access::integer(|m: &ControllerModel| m.ints.memory_length, |m: &mut ControllerModel, v| m.ints.memory_length = v)),
        V::parameter(17, "oustaloup_low", "Lower band edge of the Oustaloup filter", real!(rad_s, |m| m.config.fractional.oustaloup_low)),
        V::parameter(18, "oustaloup_high", "Upper band edge of the Oustaloup filter", real!(rad_s, |m| m.config.fractional.oustaloup_high)),
        V::parameter(19, "oustaloup_order", "Oustaloup order N (2N+1 sections)", Access::integer(|m: &ControllerModel| m.ints.oustaloup_order, |m: &mut ControllerModel, v| m.ints.oustaloup_order = v)),
        V::parameter(20, "boundary_layer", "phi > 0 replaces sign(s) by sat(s/phi); 0 = pure sign", real!(None, |m| m.config.boundary_layer)),
        V::parameter(21, "keep_weights", "Keep the RBF weights from one trial to the next", Access::boolean(|m: &ControllerModel| m.config.keep_weights, |m: &mut ControllerModel, v| m.config.keep_weights = v)),
        V::parameter(22, "disturbance_feedforward", "Add the known disturbance F(t) to u (the paper's eq. 13)", Access::boolean(|m: &ControllerModel| m.config.disturbance_feedforward, |m: &mut ControllerModel, v| m.config.disturbance_feedforward = v)),
        // Inputs 100..: the measurement and the external reference.
        V::input(100, "q1", "Measured angle of joint 1", real!(rad, |m| m.measurement.q[0])),
        V::input(101, "q2", "Measured angle of joint 2 (relative to link 1)", real!(rad, |m| m.measurement.q[1])),
        V::input(102, "dq1", "Measured rate of joint 1", real!(rad_s, |m| m.measurement.dq[0])),
        V::input(103, "dq2", "Measured rate of joint 2", real!(rad_s, |m| m.measurement.dq[1])),
        V::input(110, "qd1", "External reference angle, joint 1 (reference = external)", real!(rad, |m| m.external.qd[0])),
        V::input(111, "qd2", "External reference angle, joint 2", real!(rad, |m| m.external.qd[1])),
        V::input(112, "dqd1", "External reference rate, joint 1", real!(rad_s, |m| m.external.dqd[0])),
        V::input(113, "dqd2", "External reference rate, joint 2", real!(rad_s, |m| m.external.dqd[1])),
        V::input(114, "ddqd1", "External reference acceleration, joint 1", real!(rad_s2, |m| m.external.ddqd[0])),
        V::input(115, "ddqd2", "External reference acceleration, joint 2", real!(rad_s2, |m| m.external.ddqd[1])),
        // Outputs 200..: what the last sample computed, held until the next.
        V::output(200, "tau1", "Torque of joint 1, held over [t, t+h)", disc, exact, real_out!(nm, |m| m.out().tau[0])),
        V::output(201, "tau2", "Torque of joint 2", disc, exact, real_out!(nm, |m| m.out().tau[1])),
        V::output(202, "e1", "Tracking error qd1 - q1 at the last sample", disc, exact, real_out!(rad, |m| m.out().e[0])),
        V::output(203, "e2", "Tracking error qd2 - q2", disc, exact, real_out!(rad, |m| m.out().e[1])),
        V::output(204, "de1", "Rate error dqd1 - dq1", disc, exact, real_out!(rad_s, |m| m.out().de[0])),
        V::output(205, "de2", "Rate error dqd2 - dq2", disc, exact, real_out!(rad_s, |m| m.out().de[1])),
        V::output(206, "s1", "Sliding surface of joint 1 (the method's own)", disc, exact, real_out!(None, |m| m.out().s[0])),
        V::output(207, "s2", "Sliding surface of joint 2", disc, exact, real_out!(None, |m| m.out().s[1])),
        V::output(208, "f_hat1", "RBF estimate of joint 1 (0 without the network)", disc, exact, real_out!(nm, |m| m.out().f_hat[0])),
        V::output(209, "f_hat2", "RBF estimate of joint 2", disc, exact, real_out!(nm, |m| m.out().f_hat[1])),
        V::output(210, "trial", "Trial of the last sample (1-based)", disc, exact, Access::integer_out(|m: &ControllerModel| m.out().trial.min(i32::MAX as usize) as i32)),
        // Calculated parameters 300..
        V::calculated(300, "samples_per_trial", "round(trial_length / sample_time); 0 = endless", &["trial_length", "sample_time"], Access::integer_out(|m: &ControllerModel| m.samples_per_trial())),
        // Constants 400..
        V::constant(400, "library_version", "Version of the fosmc library inside", Access::string(|_: &ControllerModel| fosmc_version().to_string())),
    ]
}

/// Version of the `fosmc` crate this FMU was built from (the workspace shares one version).
pub fn fosmc_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

impl Model for ControllerModel {
    type State = ControllerModel;

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Self::start())
    }

    fn info(&self) -> ModelInfo {
        let d = ControllerConfig::default();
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
        vec![&METHOD, &REFERENCE, &FRACTIONAL_METHOD]
    }

    fn save(&self) -> Self::State {
        self.clone()
    }

    fn restore(&mut self, state: &Self::State) -> Result<(), ModelError> {
        // A state from outside was already checked by its deserialisation (the library's checked
        // `Deserialize`); one from fmi2GetFMUstate is a copy of this model.
        *self = state.clone();
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let mut config = self.config.clone();
        (config.method, config.reference) = self.ints.decode(&REFERENCE, &mut config.fractional)?;
        // Controller::new validates the whole configuration; rename_fields gives its errors the FMU's names.
        self.controller = Some(Controller::new(config.clone()).map_err(|e| rename_fields(e, fmu_name))?);
        self.config = config;
        self.output = None;
        self.steps = 0;
        Ok(())
    }

    fn time_quantum(&self) -> f64 {
        self.config.sample_time
    }

    fn elapsed(&self) -> f64 {
        self.steps as f64 * self.config.sample_time
    }

    fn do_step(&mut self, h: f64, events: &mut Vec<String>) -> Result<(), ModelError> {
        let dt = self.config.sample_time;
        if (h - dt).abs() > STEP_SIZE_TOLERANCE * dt {
            return Err(ModelError(format!(
                "communicationStepSize h = {h} s must equal the parameter sample_time = {dt} s \
                 (one fmi2DoStep is one controller sample; canHandleVariableCommunicationStepSize = false)"
            )));
        }
        let controller = self.controller.as_mut().ok_or_else(|| ModelError("the controller was not initialized".into()))?;
        let external = (self.config.reference == Reference::External).then_some(&self.external);
        let out = controller.sample(&self.measurement, external)?;
        if controller.trial() != out.trial {
            events.push(format!(
                "trial {} complete after {} samples: learning update applied, trial {} starts",
                out.trial,
                out.sample + 1,
                controller.trial()
            ));
        }
        self.output = Some(out);
        self.steps += 1;
        Ok(())
    }
}

impl ControllerModel {
    /// Every parameter at the library's default (SPEC), nothing computed yet.
    pub fn start() -> Self {
        let config = ControllerConfig::default();
        let ints = IntegerParameters::of(config.method, config.reference, &config.fractional);
        ControllerModel {
            config,
            ints,
            measurement: Measurement::default(),
            external: ReferenceSample::default(),
            output: None,
            controller: None,
            steps: 0,
        }
    }
}
