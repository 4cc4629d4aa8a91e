//! `tables.md`: the paper's Tables 1–3 beside ours, chattering, convergence, and the verdicts.

use std::fmt::Write;

use super::paper::{self, ExtremaRow};
use super::verdict::Verdict;
use super::{Comparison, MethodResult};
use fosmc::metrics::TrialMetrics;

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |v| format!("{v:.3}"))
}

fn extrema_table(out: &mut String, cmp: &Comparison, table: &[ExtremaRow; 6], f: fn(&TrialMetrics) -> f64, unit: &str) {
    let _ = writeln!(out, "| method | joint | ours max ({unit}) | paper max | ours min ({unit}) | paper min |");
    let _ = writeln!(out, "|---|---|---:|---:|---:|---:|");
    for r in &cmp.results {
        let p = paper::extrema(table, r.method);
        for (j, (pmax, pmin)) in [p.joint1, p.joint2].into_iter().enumerate() {
            let _ = writeln!(
                out,
                "| {} | {} | {:.4} | {:.4} | {:.4} | {:.4} |",
                r.method.paper_name(),
                j + 1,
                r.max_over_trials(j, f),
                pmax,
                r.min_over_trials(j, f),
                pmin
            );
        }
    }
}

fn settings(out: &mut String, cmp: &Comparison) {
    let c = &cmp.config.controller;
    let _ = writeln!(
        out,
        "Settings: {} trials of {} s at dt = {} s; c = ({}, {}), λ = {}, k = {}, β = {}, γ = {}, Γ = {}, b = {}, \
         L = {} 1/s, ρ = {}, boundary layer φ = {}, fractional operators: {} (memory {} samples for short memory), \
         RBF weights {} across trials, disturbance {} (amplitude {} N·m at {} s), disturbance feed-forward {}.\n",
        cmp.config.trials,
        c.trial_length,
        c.sample_time,
        c.c[0],
        c.c[1],
        c.lambda,
        c.k,
        c.beta,
        c.gamma,
        c.adaptation_gain,
        c.rbf_width,
        c.learning_gain,
        c.model_scale,
        c.boundary_layer,
        c.fractional.method.name(),
        c.fractional.memory_length,
        if c.keep_weights { "kept" } else { "reset" },
        if cmp.config.plant.disturbance.enabled { "on" } else { "off" },
        cmp.config.plant.disturbance.amplitude,
        cmp.config.plant.disturbance.centre,
        if c.disturbance_feedforward { "on" } else { "off" },
    );
}

fn step_table(out: &mut String, cmp: &Comparison) {
    let _ = writeln!(
        out,
        "| method | joint | overshoot % (ours / paper) | rise time s (ours / paper) | settling time s (ours / paper) | RMSE rad (ours / paper) |"
    );
    let _ = writeln!(out, "|---|---|---:|---:|---:|---:|");
    for r in &cmp.results {
        for (j, m) in r.step_metrics.iter().enumerate() {
            let p = paper::step(r.method, j + 1);
            let _ = writeln!(
                out,
                "| {} | {} | {:.2} / {:.2} | {} / {} | {} / {} | {:.5} / {:.5} |",
                r.method.paper_name(),
                j + 1,
                m.overshoot_pct,
                p.overshoot_pct,
                opt(m.rise_time),
                p.rise_time,
                opt(m.settling_time),
                p.settling_time,
                m.rmse,
                p.rmse
            );
        }
    }
}

fn chattering_table(out: &mut String, cmp: &Comparison) {
    let _ = writeln!(out, "| method | joint | TV trial 1 (N·m/s) | TV last trial (N·m/s) | HF-RMS trial 1 (N·m) | HF-RMS last trial (N·m) |");
    let _ = writeln!(out, "|---|---|---:|---:|---:|---:|");
    for r in &cmp.results {
        for j in 0..2 {
            let (a, b) = (&r.metrics[0][j], &r.last()[j]);
            let _ = writeln!(
                out,
                "| {} | {} | {:.4e} | {:.4e} | {:.4e} | {:.4e} |",
                r.method.paper_name(),
                j + 1,
                a.tv_u,
                b.tv_u,
                a.hf_rms_u,
                b.hf_rms_u
            );
        }
    }
}

fn convergence_table(out: &mut String, cmp: &Comparison, f: fn(&TrialMetrics) -> f64) {
    let trials = cmp.config.trials;
    let _ = write!(out, "| method | joint |");
    for k in 1..=trials {
        let _ = write!(out, " {k} |");
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "|---|---|{}", "---:|".repeat(trials));
    for r in &cmp.results {
        for j in 0..2 {
            let _ = write!(out, "| {} | {} |", r.method.paper_name(), j + 1);
            for m in &r.metrics {
                let _ = write!(out, " {:.4} |", f(&m[j]));
            }
            let _ = writeln!(out);
        }
    }
}

/// Each verdict: the claim and its outcome as a heading, the counts, one line per comparison (the
/// two-link report and an n-joint arm's both write them so).
pub fn verdicts(out: &mut String, verdicts: &[Verdict]) {
    for v in verdicts {
        let _ = writeln!(out, "### {} — **{}**\n\n{}\n", v.claim, v.outcome.word(), v.summary);
        for e in &v.evidence {
            let _ = writeln!(out, "- {e}");
        }
        let _ = writeln!(out);
    }
}

/// Expected amplification of a sign that flips every sample by the discrete D^(1-β): |Σ_j w_j (-1)^j|
/// dt^-(1-β) → 2^(1-β) dt^-(1-β).
fn switching_amplification(cmp: &Comparison) -> f64 {
    let c = &cmp.config.controller;
    let alpha = 1.0 - c.beta;
    2f64.powf(alpha) * c.sample_time.powf(-alpha)
}

/// The whole `tables.md`.
pub fn render(cmp: &Comparison, verdict_list: &[Verdict]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Reproduction of the paper's comparison\n");
    settings(&mut out, cmp);
    let _ = writeln!(out, "## Verdicts on the paper's claims\n");
    verdicts(&mut out, verdict_list);
    let _ = writeln!(
        out,
        "On (b): a discrete D^(1-β) applied to a sign that switches every sample amplifies it by about \
         2^(1-β) dt^-(1-β) = {:.2} here, so the fractional reaching law (FISM, RFISM) turns sliding-mode \
         switching into larger torque chattering rather than smaller. This is reported as measured; no \
         parameter was tuned to hide it (a boundary layer `boundary_layer = φ > 0` is the usual remedy).\n",
        switching_amplification(cmp)
    );
    let _ = writeln!(out, "## Table 1 analog: position error max_t |e|, max and min over the trials\n");
    extrema_table(&mut out, cmp, &paper::TABLE1_POSITION, |m| m.max_abs_e, "rad");
    let _ = writeln!(
        out,
        "\nPaper typo: RFISMSC joint 1 maximum is printed 0.1000, an outlier against its own trend (probably 0.0100).\n"
    );
    let _ = writeln!(out, "## Table 2 analog: velocity error max_t |ė|, max and min over the trials\n");
    extrema_table(&mut out, cmp, &paper::TABLE2_VELOCITY, |m| m.max_abs_de, "rad/s");
    let _ = writeln!(out, "\nPaper typo: Table 2 gives the unit as rad; a velocity error is in rad/s.\n");
    let _ = writeln!(out, "## Table 3 analog: unit-step response ({} s, one trial)\n", cmp.config.step.duration);
    step_table(&mut out, cmp);
    let _ = writeln!(
        out,
        "\nRise time: first y ≥ 0.9 minus first y ≥ 0.1; settling: the first sample after the last one with \
         |y - 1| > 2 % (— when still outside at the end); RMSE of 1 - y over the whole window, rise included (the \
         paper does not define its RMSE; its values are far below what a response with its own rise times can give \
         over [0, 2] s, so they are not comparable). Paper typo: Table 3 repeats its labels; they are read in order \
         as ISMC, RISM, FISM, RFISM, FISMSC, RFISMSC.\n"
    );
    let _ = writeln!(out, "## Chattering: torque total variation per second and high-frequency RMS\n");
    chattering_table(&mut out, cmp);
    let _ = writeln!(out, "\n## Convergence over the trials: max_t |e| (rad)\n");
    convergence_table(&mut out, cmp, |m| m.max_abs_e);
    let _ = writeln!(out, "\n## Convergence over the trials: max_t |ė| (rad/s)\n");
    convergence_table(&mut out, cmp, |m| m.max_abs_de);
    let _ = writeln!(out, "\n## Convergence over the trials: RMSE of e (rad)\n");
    convergence_table(&mut out, cmp, |m| m.rmse_e);
    out
}

/// Best and worst trial of a method, for a quick look in the terminal.
pub fn summary_line(r: &MethodResult) -> String {
    format!(
        "{:8} max|e| trial 1: {:.4} / {:.4} rad, trial {}: {:.4} / {:.4} rad",
        r.method.paper_name(),
        r.metrics[0][0].max_abs_e,
        r.metrics[0][1].max_abs_e,
        r.metrics.len(),
        r.last()[0].max_abs_e,
        r.last()[1].max_abs_e
    )
}
