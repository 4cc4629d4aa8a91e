//! `tune`: each method's sized gains searched on an MJCF arm for the smallest last-trial error within its
//! torque limits (the rules: `fosmc_arm::tune`); one `arm-experiment` configuration per method written.
//!
//! ```text
//! tune [--config FILE.toml] [--mjcf ARM.xml] [--method ismc,...] [--joints a,b] [--keyframe K] [--model-scale RHO]
//!      [--trials N] [--threads N] [--out DIR]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use fosmc_arm::flags::ArmFlags;
use fosmc_arm::tune::{best, search, to_toml, tuned_config, BANDWIDTH_SCALES, TORQUE_SCALES};
use fosmc_mujoco::experiment::ArmExperimentConfig;

#[derive(Parser)]
#[command(
    name = "tune",
    version,
    about = "Search each method's gains on an MJCF arm; write one arm-experiment TOML per method"
)]
struct Cli {
    /// The arm and the configuration the search starts from (`--no-sizing`: from the configured gains).
    #[command(flatten)]
    arm: ArmFlags,
    /// Trials per candidate (3: enough for the learning to show).
    #[arg(long, value_name = "N", default_value_t = 3)]
    trials: usize,
    /// Worker threads (0: all cores).
    #[arg(long, value_name = "N", default_value_t = 0)]
    threads: usize,
    /// Output directory: `<method>.toml` per method and `tune.md`.
    #[arg(long, value_name = "DIR", default_value = "results/tune")]
    out: PathBuf,
}

fn run_cli(cli: &Cli) -> Result<(), String> {
    let mut config = cli.arm.config()?;
    if cli.trials == 0 {
        return Err("invalid value for `--trials`: 0 (expected at least 1)".into());
    }
    // The tuned files keep the user's number of trials; the search runs its own.
    let user_trials = config.trials;
    config.trials = cli.trials;
    eprintln!(
        "tune: {} methods × up to {} candidates (bandwidth × {BANDWIDTH_SCALES:?}, torque × {TORQUE_SCALES:?}), {} trials each, on `{}`",
        config.methods.len(),
        BANDWIDTH_SCALES.len() * TORQUE_SCALES.len(),
        config.trials,
        config.mjcf.display()
    );
    let start = Instant::now();
    let outcomes = search(&config, cli.threads, &|done, total, o| {
        let result = match &o.diverged {
            Some(why) => format!("diverged: {}", why.lines().next().unwrap_or("")),
            None => format!("last max|e| {:.3e} rad, {:.1} % saturated", o.last_max_abs_e, 100.0 * o.saturated_share),
        };
        eprintln!(
            "[{done:>3}/{total}] {:8} κω = {:<4} κτ = {:<4} {result} ({:.0} s)",
            o.method.name(),
            o.candidate.bandwidth,
            o.candidate.torque,
            start.elapsed().as_secs_f64()
        );
    })?;
    std::fs::create_dir_all(&cli.out).map_err(|e| format!("cannot create {}: {e}", cli.out.display()))?;
    let mut table = String::from(
        "# Tuned gains\n\n| method | κω (c, k, λ) | κτ (γ, Γ) | first trial max\\|e\\| [rad] | last trial max\\|e\\| [rad] | saturated | admissible | file |\n|---|---|---|---|---|---|---|---|\n",
    );
    for w in best(&outcomes) {
        let path = cli.out.join(format!("{}.toml", w.method.name()));
        let text = to_toml(&ArmExperimentConfig { trials: user_trials, ..tuned_config(&config, w) }, w, config.trials)
            .map_err(|e| format!("cannot write the configuration as TOML: {e}"))?;
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        table.push_str(&format!(
            "| {} | {} | {} | {:.3e} | {:.3e} | {:.1} % | {} | `{}` |\n",
            w.method.name(),
            w.candidate.bandwidth,
            w.candidate.torque,
            w.first_max_abs_e,
            w.last_max_abs_e,
            100.0 * w.saturated_share,
            if w.admissible() { "yes" } else { "no" },
            path.display()
        ));
        println!("wrote {}", path.display());
    }
    let missing: Vec<&str> = config
        .methods
        .iter()
        .filter(|m| !outcomes.iter().any(|o| o.method == **m && o.diverged.is_none()))
        .map(|m| m.name())
        .collect();
    if !missing.is_empty() {
        table.push_str(&format!("\nEvery candidate diverged for: {}.\n", missing.join(", ")));
    }
    let md = cli.out.join("tune.md");
    std::fs::write(&md, &table).map_err(|e| format!("cannot write {}: {e}", md.display()))?;
    println!("{table}");
    println!("wrote {} in {:.1} s", md.display(), start.elapsed().as_secs_f64());
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!("every candidate diverged for {}", missing.join(", ")))
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run_cli(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tune: {e}");
            ExitCode::FAILURE
        }
    }
}
