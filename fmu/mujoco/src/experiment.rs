//! The paper's comparison for an MJCF arm (issue 9): the six methods, trials of the n-joint controller
//! (nominal model `ρ · mj_inverse` of the MJCF, or of a separate nominal MJCF) against MuJoCo's `mj_step`
//! of the MJCF (the true model) with the disturbance pulse on every joint, natively in one process. The
//! same per-trial, per-joint metrics as the paper's arm (SPEC §4), rendered as `metrics.csv` and
//! `tables.md` (Table 1/2 analogs per joint, convergence over the trials, and the paper's claims
//! (a)–(c) stated from the numbers). The files, figures included, are written by the `arm-experiment`
//! command of `arm/` (crate fosmc-arm), so that this crate, whose library is packaged into FMUs, links
//! no plotting. The controller FMU + MuJoCo plant FMU loop gives the same numbers
//! (tests/test_arm_controller_fmu.py).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use fosmc::experiment::{run_trials, Trial};
use fosmc::metrics::TrialMetrics;
use fosmc::nominal::Scaled;
use fosmc::{ArmController, ArmControllerConfig, Disturbance, Method};

use crate::arm::{ControlledArm, MujocoArmPlant};
use crate::nominal::MujocoNominal;
use crate::plant::load_model;

/// Everything an MJCF-arm experiment needs; each field is a TOML key (`arm-experiment --config`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmExperimentConfig {
    /// The arm's MJCF (the true model the plant simulates).
    pub mjcf: PathBuf,
    /// A separate nominal MJCF for the controller (default: the arm's own).
    pub nominal: Option<PathBuf>,
    /// ρ: the nominal model is ρ · mj_inverse (0.8).
    pub model_scale: f64,
    /// Trials per method (10).
    pub trials: usize,
    /// Which methods (all six).
    pub methods: Vec<Method>,
    /// The controller. Left out, the per-joint lists take the defaults for the arm (the reference each
    /// joint's sine fitted to its range, [`ControlledArm::default_reference`]) and `sample_time` the MJCF's
    /// timestep (so does `sample_time = 0`); a sample time given must be an integer multiple of it.
    pub controller: ArmControllerConfig,
    /// The pulse on every joint's applied force, trial-local time (the paper's shape at 5 N·m).
    pub disturbance: Disturbance,
}

impl Default for ArmExperimentConfig {
    fn default() -> Self {
        ArmExperimentConfig {
            mjcf: PathBuf::from("models/six_joint_arm.xml"),
            nominal: None,
            model_scale: fosmc::ControllerConfig::default().model_scale,
            trials: 10,
            methods: Method::ALL.to_vec(),
            controller: ArmControllerConfig { sample_time: SAMPLE_TIME_OF_THE_MJCF, ..ArmControllerConfig::default() },
            disturbance: Disturbance { amplitude: 5.0, ..Disturbance::default() },
        }
    }
}

/// One method's trials and metrics (`metrics[trial][joint]`).
#[derive(Debug, Clone)]
pub struct MethodRun {
    pub method: Method,
    pub trials: Vec<Trial>,
    pub metrics: Vec<Vec<TrialMetrics>>,
}

/// The whole comparison.
#[derive(Debug, Clone)]
pub struct ArmComparison {
    /// The configuration that ran: the arm's defaults filled in ([`ControlledArm::defaults`]).
    pub config: ArmExperimentConfig,
    pub arm: ControlledArm,
    pub runs: Vec<MethodRun>,
}

/// `controller.sample_time` of an [`ArmExperimentConfig`] that means "the MJCF's timestep" (the default).
pub const SAMPLE_TIME_OF_THE_MJCF: f64 = 0.0;

impl ArmExperimentConfig {
    /// Read a TOML file; relative MJCF paths are taken relative to the working directory. A file that
    /// leaves out `controller.sample_time` gets the MJCF's timestep (not the library's 1 ms), as the
    /// default configuration does.
    pub fn from_toml_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut config: Self = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        // Parsed again as a table only to see whether the key is there: the struct's own default for a
        // missing key is the library's 1 ms, which would run the controller off the plant's step.
        let table: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let given = table.get("controller").and_then(|c| c.as_table()).is_some_and(|c| c.contains_key("sample_time"));
        if !given {
            config.controller.sample_time = SAMPLE_TIME_OF_THE_MJCF;
        }
        Ok(config)
    }
}

/// Run every method of `config`.
pub fn run(config: &ArmExperimentConfig) -> Result<ArmComparison, String> {
    if config.trials == 0 {
        return Err("invalid value for `trials`: 0 (expected at least 1)".into());
    }
    let arm_model = load_model(&config.mjcf)?;
    let arm = ControlledArm::of(&arm_model).map_err(|e| format!("{}: {e}", config.mjcf.display()))?;
    let n = arm.dof();
    config.disturbance.validate().map_err(|e| e.to_string())?;
    let names = arm.names();
    // The arm's defaults filled in once, so that the comparison records what ran (sample time, reference).
    let config = ArmExperimentConfig { controller: arm.defaults(config.controller.clone()), ..config.clone() };
    let mut runs = Vec::new();
    for &method in &config.methods {
        let cfg = ArmControllerConfig { method, ..config.controller.clone() };
        cfg.validate_named(n, &|i, field| format!("controller.{field}[{}] (joint `{}`)", i, names[i])).map_err(|e| e.to_string())?;
        arm.check_reference(&cfg.reference)?;
        let nominal_model = load_model(config.nominal.as_deref().unwrap_or(&config.mjcf))?;
        let nominal = Scaled::new(MujocoNominal::new(nominal_model, &arm)?, config.model_scale).map_err(|e| e.to_string())?;
        let mut controller = ArmController::new_validated(cfg, nominal).map_err(|e| e.to_string())?.with_joint_names(&names).map_err(|e| e.to_string())?;
        let mut plant = MujocoArmPlant::new(load_model(&config.mjcf)?, config.disturbance)?
            .with_sample_time(controller.config().sample_time)
            .map_err(|e| e.replace("`sample_time`", "`controller.sample_time`"))?;
        let (q0, dq0) = controller.config().reference.initial_state().unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
        let trials = run_trials(&mut controller, &mut plant, config.trials, &q0, &dq0).map_err(|e| format!("{method}: {e}"))?;
        let duration = controller.config().trial_length;
        let metrics = trials.iter().map(|t| (0..n).map(|j| t.metrics(j, duration)).collect()).collect();
        runs.push(MethodRun { method, trials, metrics });
    }
    Ok(ArmComparison { config, arm, runs })
}

impl MethodRun {
    /// Per trial: the worst joint's `f`.
    pub fn worst(&self, f: impl Fn(&TrialMetrics) -> f64) -> Vec<f64> {
        self.metrics.iter().map(|row| row.iter().map(&f).fold(0.0, f64::max)).collect()
    }
}

/// `metrics.csv`: `method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u` (joint by MJCF name).
pub fn metrics_csv(cmp: &ArmComparison) -> String {
    let mut s = String::from("method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u\n");
    for r in &cmp.runs {
        for (k, row) in r.metrics.iter().enumerate() {
            for (j, m) in row.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{},{},{},{:?},{:?},{:?},{:?},{:?}",
                    r.method, k + 1, cmp.arm.joints[j].name, m.max_abs_e, m.max_abs_de, m.rmse_e, m.tv_u, m.hf_rms_u
                );
            }
        }
    }
    s
}

fn decreasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] < w[0])
}

/// `tables.md`: per joint, the max and min over the trials of max|e| and max|ė| (Table 1/2 analogs), the
/// chattering of the last trial, the worst joint's max|e| and RMSE per trial, and the claims.
pub fn tables_md(cmp: &ArmComparison) -> String {
    let c = &cmp.config;
    let mut s = format!(
        "# The six methods on the MJCF arm `{}` ({} joints)\n\n{} trials of {} s at dt = {} s; nominal model {} · mj_inverse of {}; \
         disturbance {} N·m pulse at {} s (width {} s) on every joint. Joints: {}.\n\n",
        cmp.arm.model_name,
        cmp.arm.dof(),
        c.trials,
        c.controller.trial_length,
        c.controller.sample_time,
        c.model_scale,
        c.nominal.as_ref().unwrap_or(&c.mjcf).display(),
        c.disturbance.amplitude,
        c.disturbance.centre,
        c.disturbance.width,
        cmp.arm.names().join(", ")
    );
    for (title, f, unit) in [
        ("Table 1 analog: max_t |e| over the trials (max / min)", (|m: &TrialMetrics| m.max_abs_e) as fn(&TrialMetrics) -> f64, "rad"),
        ("Table 2 analog: max_t |ė| over the trials (max / min)", |m: &TrialMetrics| m.max_abs_de, "rad/s"),
        ("Chattering: torque total variation per second, last trial", |m: &TrialMetrics| m.tv_u, "N·m/s"),
    ] {
        let _ = writeln!(s, "## {title} [{unit}]\n");
        let _ = writeln!(s, "| method | {} |", cmp.arm.names().join(" | "));
        let _ = writeln!(s, "|---|{}", "---|".repeat(cmp.arm.dof()));
        for r in &cmp.runs {
            let cells: Vec<String> = (0..cmp.arm.dof())
                .map(|j| {
                    let v: Vec<f64> = r.metrics.iter().map(|row| f(&row[j])).collect();
                    if title.starts_with("Chattering") {
                        format!("{:.3e}", v[v.len() - 1])
                    } else {
                        format!("{:.3e} / {:.3e}", v.iter().copied().fold(0.0, f64::max), v.iter().copied().fold(f64::INFINITY, f64::min))
                    }
                })
                .collect();
            let _ = writeln!(s, "| {} | {} |", r.method.paper_name(), cells.join(" | "));
        }
        s.push('\n');
    }
    let _ = writeln!(s, "## Convergence: the worst joint's max|e| and RMSE(e) per trial [rad]\n");
    for r in &cmp.runs {
        let fmt = |v: Vec<f64>| v.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(" → ");
        let _ = writeln!(s, "- **{}** max|e|: {}\n  RMSE: {}", r.method.paper_name(), fmt(r.worst(|m| m.max_abs_e)), fmt(r.worst(|m| m.rmse_e)));
    }
    s.push_str("\n## The paper's claims on this arm\n\n");
    let get = |m: Method| cmp.runs.iter().find(|r| r.method == m);
    let last_worst = |r: &MethodRun, f: fn(&TrialMetrics) -> f64| *r.worst(f).last().unwrap_or(&f64::NAN);
    let mut a = Vec::new();
    let mut b = Vec::new();
    for m in [Method::Rism, Method::Rfism, Method::Rfismsc] {
        if let (Some(with), Some(without)) = (get(m), get(m.without_rbf())) {
            let (x, y) = (last_worst(with, |t| t.max_abs_e), last_worst(without, |t| t.max_abs_e));
            a.push(format!("{} {x:.3e} vs {} {y:.3e} rad ({})", m.paper_name(), m.without_rbf().paper_name(), if x < y { "lower" } else { "not lower" }));
        }
    }
    for (frac, classic) in [(Method::Fism, Method::Ismc), (Method::Fismsc, Method::Ismc), (Method::Rfism, Method::Rism), (Method::Rfismsc, Method::Rism)] {
        if let (Some(f), Some(c)) = (get(frac), get(classic)) {
            let (x, y) = (last_worst(f, |t| t.tv_u), last_worst(c, |t| t.tv_u));
            b.push(format!("{} {x:.3e} vs {} {y:.3e} N·m/s ({})", frac.paper_name(), classic.paper_name(), if x < y { "lower" } else { "not lower" }));
        }
    }
    let shrink: Vec<String> = cmp
        .runs
        .iter()
        .map(|r| {
            let rm = r.worst(|m| m.rmse_e);
            let word = if decreasing(&rm) { "falls at every trial" } else if rm.last() < rm.first() { "ends lower" } else { "does not fall" };
            format!("{}: RMSE {word}", r.method.paper_name())
        })
        .collect();
    let _ = writeln!(s, "- (a) the RBF variants lower the error (worst joint, last trial): {}.", a.join("; "));
    let _ = writeln!(s, "- (b) the fractional variants lower chattering (worst joint, last trial): {}.", b.join("; "));
    let _ = writeln!(s, "- (c) errors shrink over the iterations: {}.", shrink.join("; "));
    s
}
