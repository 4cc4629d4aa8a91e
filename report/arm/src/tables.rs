//! The report of an MJCF-arm comparison besides its figures: `metrics.csv` and `tables.md` (Table 1/2
//! analogs per joint, convergence over the trials, and the paper's claims (a)–(c) judged per joint as for
//! the two-link arm).

use std::fmt::Write as _;

use fosmc::metrics::{SaturationMetrics, TrialMetrics};
use fosmc_mujoco::experiment::ArmComparison;
use fosmc_report::verdict::{self, Judged, JudgedRun};

/// `metrics.csv`: `method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u,peak_u_ratio,saturated_share`
/// (joint by MJCF name; `tv_u` of the applied torque; the last two — peak |u_demanded| / limit and the share
/// of samples past the limit — empty for a joint without a torque limit).
pub fn metrics_csv(cmp: &ArmComparison) -> String {
    let mut s =
        String::from("method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u,peak_u_ratio,saturated_share\n");
    for r in &cmp.runs {
        for (k, row) in r.metrics.iter().enumerate() {
            for (j, m) in row.iter().enumerate() {
                let saturation = r.trials.get(k).and_then(|t| t.saturation(j));
                let cell = |f: fn(&SaturationMetrics) -> f64| {
                    saturation.as_ref().map_or(String::new(), |m| format!("{:?}", f(m)))
                };
                let _ = writeln!(
                    s,
                    "{},{},{},{:?},{:?},{:?},{:?},{:?},{},{}",
                    r.method,
                    k + 1,
                    cmp.arm.joints[j].name,
                    m.max_abs_e,
                    m.max_abs_de,
                    m.rmse_e,
                    m.tv_u,
                    m.hf_rms_u,
                    cell(|m| m.peak_demand_ratio),
                    cell(|m| m.saturated_share)
                );
            }
        }
    }
    s
}

/// A header's unit `hinge` (a hinge joint's: rad, rad/s, N·m, N·m/s), with the slide joints' beside it
/// when the arm has any (m, m/s, N, N/s: a Panda's fingers, a gripper's slides).
fn units(cmp: &ArmComparison, hinge: &str) -> String {
    if !cmp.arm.joints.iter().any(|j| j.kind == fosmc_mujoco::layout::JointKind::Slide) {
        return hinge.to_string();
    }
    let slide = match hinge {
        "rad" => "m",
        "rad/s" => "m/s",
        "N·m" => "N",
        "N·m/s" => "N/s",
        other => other,
    };
    format!("{hinge}; {slide} for the slide joints")
}

/// The saturation table of `tables.md`: per method and joint, the last trial's peak |u_demanded| / limit
/// and share of saturated samples; nothing when no joint has a limit.
fn saturation_table(s: &mut String, cmp: &ArmComparison) {
    let Some(limits) =
        cmp.runs.iter().find_map(|r| r.trials.last()).map(|t| t.torque_limit.clone()).filter(|l| !l.is_empty())
    else {
        return;
    };
    let _ = writeln!(s, "## Saturation, last trial: peak |u_demanded| / limit, share of samples past the limit\n");
    let limits: Vec<String> = limits.iter().map(|l| format!("{l:.3e}")).collect();
    let _ = writeln!(s, "Torque limits [{}]: {}.\n", units(cmp, "N·m"), limits.join(", "));
    let _ = writeln!(s, "| method | {} |", cmp.arm.names().join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(cmp.arm.dof()));
    for r in &cmp.runs {
        let cells: Vec<String> = (0..cmp.arm.dof())
            .map(|j| {
                r.trials.last().and_then(|t| t.saturation(j)).map_or("–".into(), |m| {
                    format!("{:.3} / {:.1} %", m.peak_demand_ratio, 100.0 * m.saturated_share)
                })
            })
            .collect();
        let _ = writeln!(s, "| {} | {} |", r.method.paper_name(), cells.join(" | "));
    }
    s.push('\n');
}

/// `tables.md`: per joint, the max and min over the trials of max|e| and max|ė| (Table 1/2 analogs), the
/// chattering of the last trial, the saturation of the last trial (with torque limits), the worst joint's max|e| and RMSE per trial, and the claims.
pub fn tables_md(cmp: &ArmComparison) -> String {
    let c = &cmp.config;
    let mut s = format!(
        "# The six methods on the MJCF arm `{}` ({} joints)\n\n{} trials of {} s at dt = {} s; nominal model {} · mj_inverse of {}; \
         disturbance {} pulse at {} s (width {} s) on every controlled joint. Joints: {}.\n\n",
        cmp.arm.model_name,
        cmp.arm.dof(),
        c.trials,
        c.controller.trial_length,
        c.controller.sample_time,
        c.model_scale,
        c.nominal.as_ref().unwrap_or(&c.mjcf).display(),
        pulse_amplitude(c),
        c.disturbance.centre,
        c.disturbance.width,
        cmp.arm.names().join(", ")
    );
    arm_section(&mut s, cmp);
    for (title, f, unit) in [
        (
            "Table 1 analog: max_t |e| over the trials (max / min)",
            (|m: &TrialMetrics| m.max_abs_e) as fn(&TrialMetrics) -> f64,
            "rad",
        ),
        ("Table 2 analog: max_t |ė| over the trials (max / min)", |m: &TrialMetrics| m.max_abs_de, "rad/s"),
        ("Chattering: torque total variation per second, last trial", |m: &TrialMetrics| m.tv_u, "N·m/s"),
    ] {
        let _ = writeln!(s, "## {title} [{}]\n", units(cmp, unit));
        let _ = writeln!(s, "| method | {} |", cmp.arm.names().join(" | "));
        let _ = writeln!(s, "|---|{}", "---|".repeat(cmp.arm.dof()));
        for r in cmp.runs.iter().filter(|r| !r.metrics.is_empty()) {
            let cells: Vec<String> = (0..cmp.arm.dof())
                .map(|j| {
                    let v: Vec<f64> = r.metrics.iter().map(|row| f(&row[j])).collect();
                    if title.starts_with("Chattering") {
                        format!("{:.3e}", v[v.len() - 1])
                    } else {
                        format!(
                            "{:.3e} / {:.3e}",
                            v.iter().copied().fold(0.0, f64::max),
                            v.iter().copied().fold(f64::INFINITY, f64::min)
                        )
                    }
                })
                .collect();
            let _ = writeln!(s, "| {} | {} |", r.method.paper_name(), cells.join(" | "));
        }
        s.push('\n');
    }
    saturation_table(&mut s, cmp);
    let _ = writeln!(s, "## Convergence: the worst joint's max|e| and RMSE(e) per trial [{}]\n", units(cmp, "rad"));
    for r in &cmp.runs {
        let fmt = |v: Vec<f64>| v.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(" → ");
        let _ = writeln!(
            s,
            "- **{}** max|e|: {}\n  RMSE: {}",
            r.method.paper_name(),
            fmt(r.worst(|m| m.max_abs_e)),
            fmt(r.worst(|m| m.rmse_e))
        );
    }
    reference_point_section(&mut s, cmp);
    sizing_section(&mut s, cmp);
    contacts_section(&mut s, cmp);
    divergence_section(&mut s, cmp);
    // The paper's claims judged as for the two-link arm, per joint (by MJCF name), on the methods that
    // finished every trial.
    s.push_str("\n## The paper's claims on this arm\n\n");
    let judged = Judged {
        runs: cmp
            .runs
            .iter()
            .filter(|r| r.diverged.is_none())
            .map(|r| JudgedRun { method: r.method, metrics: r.metrics.iter().map(Vec::as_slice).collect() })
            .collect(),
        joints: cmp.arm.names().iter().map(|n| n.to_string()).collect(),
    };
    fosmc_report::tables::verdicts(&mut s, &verdict::tracking(&judged));
    s
}

/// The pulse's peak as the methods met it: sized per joint, given per joint, or one amplitude on every joint.
fn pulse_amplitude(c: &fosmc_mujoco::experiment::ArmExperimentConfig) -> String {
    if c.size_gains {
        format!("{} N·m × each joint's σ (see the sized gains)", c.disturbance.amplitude)
    } else if !c.disturbance_per_joint.is_empty() {
        format!("[{}] N·m per joint", c.disturbance_per_joint.iter().map(|a| number(*a)).collect::<Vec<_>>().join(", "))
    } else {
        format!("{} N·m", c.disturbance.amplitude)
    }
}

/// The computed-torque PD on the same arm, reference, limits and pulse: what the reference asks of the arm.
fn reference_point_section(s: &mut String, cmp: &ArmComparison) {
    let Some(p) = &cmp.reference_point else { return };
    let _ = writeln!(
        s,
        "\n## Reference point: a computed-torque PD (ω_n = {} rad/s, ζ = 1) on the same nominal model, reference, limits and pulse\n",
        p.natural_frequency
    );
    let fmt = |v: Vec<f64>| v.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(" → ");
    let _ = writeln!(s, "- max|e| of the worst joint per trial: {} rad", fmt(p.worst(|m| m.max_abs_e)));
    if let Some(last) = p.trials.last() {
        let shares: Vec<String> = (0..cmp.arm.dof())
            .filter_map(|j| last.saturation(j).map(|m| format!("{:.1} %", 100.0 * m.saturated_share)))
            .collect();
        if !shares.is_empty() {
            let _ = writeln!(
                s,
                "- share of the last trial's samples at the torque limit, per joint: {}",
                shares.join(", ")
            );
        }
    }
    if let Some(d) = &p.diverged {
        let _ = writeln!(s, "- {}", divergence_text(d));
    }
    let _ = writeln!(
        s,
        "\nWhere the methods miss and this PD misses too, the reference (a swing the limits cannot drive, a pose in contact with \
         the scene) is the problem rather than the methods."
    );
}

/// The gains each method ran with, sized to the arm (with `size_gains`), and what they came from.
fn sizing_section(s: &mut String, cmp: &ArmComparison) {
    let sized: Vec<_> = cmp.runs.iter().filter_map(|r| r.sized.as_ref().map(|g| (r.method, g))).collect();
    if sized.is_empty() {
        let _ = writeln!(
            s,
            "\n## Gains\n\nAs configured (`size_gains = false`); each method's file is `configs/<method>.toml`."
        );
        return;
    }
    let _ = writeln!(s, "\n## Gains sized to the arm\n\nEach method's whole configuration, to edit and pass back: `configs/<method>.toml`.\n");
    for (method, g) in sized {
        let _ = writeln!(s, "### {}\n\n{}", method.paper_name(), g.table(&cmp.arm.names()));
    }
}

/// The controlled joints: kind, how the torque reaches them, their torque limit; and the scene's joints.
fn arm_section(s: &mut String, cmp: &ArmComparison) {
    let _ =
        writeln!(s, "## The controlled joints\n\n| joint | kind | torque through | torque limit |\n|---|---|---|---|");
    for j in &cmp.arm.joints {
        let through = match &j.actuator {
            Some((name, None)) => format!("actuator `{name}` (ctrl = τ / (gear × gain))"),
            Some((name, Some(servo))) => {
                format!("actuator `{name}`, a {servo} servo switched off for torque control (a motor on its gear)")
            }
            None => "qfrc_applied".to_string(),
        };
        let limit = j.torque_limit.map_or("none".to_string(), |l| format!("{} {}", number(l), j.kind.units().2));
        let _ = writeln!(s, "| {} | {} | {through} | {limit} |", j.name, j.kind.name());
    }
    s.push('\n');
    for driver in &cmp.arm.mocap_drivers {
        let _ = writeln!(
            s,
            "Switched off for torque control: {driver}, which would hold the arm at the mocap body, against the \
             controller.\n"
        );
    }
}

/// Per method and trial, the mj_steps with a contact of the arm's bodies, and the first.
fn contacts_section(s: &mut String, cmp: &ArmComparison) {
    let _ = writeln!(s, "\n## Contacts of the arm with itself or its scene\n");
    match &cmp.arm.rest_keyframe {
        Some(k) => {
            let _ = writeln!(s, "Rest pose: the MJCF's keyframe `{k}` (the arm and its scene start there).\n");
        }
        None => {
            let _ = writeln!(s, "Rest pose: the MJCF's qpos0 (no keyframe applied).\n");
        }
    }
    if let Some(fit) = cmp.arm.reference_fit.describe() {
        let _ = writeln!(s, "Before the run: {fit}.\n");
    }
    let point = cmp.reference_point.as_ref().map(|p| p.contacts.as_slice()).unwrap_or_default();
    if cmp.runs.iter().all(|r| r.contacts.iter().all(|c| c.steps == 0)) && point.iter().all(|c| c.steps == 0) {
        let _ = writeln!(s, "None in any trial.");
        return;
    }
    for r in &cmp.runs {
        let _ = writeln!(s, "- **{}**: {}", r.method.paper_name(), contact_text(&r.contacts));
    }
    if cmp.reference_point.is_some() {
        let _ = writeln!(s, "- **reference point** (computed-torque PD): {}", contact_text(point));
    }
}

/// "trial 1: 12 steps (first at 0.25 s: `a` – `b`); trial 2: none".
pub fn contact_text(contacts: &[fosmc_mujoco::plant::ContactCount]) -> String {
    contacts
        .iter()
        .enumerate()
        .map(|(k, c)| match &c.first {
            Some(f) if c.steps > 0 => format!(
                "trial {}: {} mj_steps in contact (first at t = {} s: `{}` – `{}`)",
                k + 1,
                c.steps,
                f.time,
                f.bodies.0,
                f.bodies.1
            ),
            _ => format!("trial {}: none", k + 1),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The methods that diverged: trial, time, joint, reason.
fn divergence_section(s: &mut String, cmp: &ArmComparison) {
    let _ = writeln!(s, "\n## Divergence\n");
    let diverged: Vec<_> = cmp.runs.iter().filter_map(|r| r.diverged.as_ref().map(|d| (r.method, d))).collect();
    if diverged.is_empty() {
        let _ = writeln!(s, "No method diverged.");
        return;
    }
    for (m, d) in diverged {
        let _ = writeln!(s, "- **{}**: {}", m.paper_name(), divergence_text(d));
    }
}

/// "diverged in trial 2 at t = 1.234 s (joint `j`): reason".
pub fn divergence_text(d: &fosmc_mujoco::experiment::Divergence) -> String {
    let joint = d.joint.as_ref().map_or(String::new(), |j| format!(" (joint `{j}`)"));
    if d.before_first_step {
        return format!("failed before its first step (setting up trial {}){joint}: {}", d.trial, d.reason);
    }
    format!("diverged in trial {} at t = {} s{joint}: {}", d.trial, d.time, d.reason)
}

/// A limit as written: plainly, or in exponent form when it is large (a limit of 1e300 set to mean none).
pub fn number(x: f64) -> String {
    if x.abs() >= 1e6 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
