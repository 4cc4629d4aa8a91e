//! The paper's three claims, judged from the measured numbers (SPEC §4).

use super::{Comparison, MethodResult};
use fosmc::controller::Method;
use fosmc::metrics::TrialMetrics;

/// How far a claim holds under the run's settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Every comparison the claim makes goes its way.
    Holds,
    /// Some do, some do not.
    Partly,
    /// None does.
    Fails,
    /// The run lacks the methods the claim compares.
    NotTested,
}

impl Outcome {
    fn from_counts(yes: usize, total: usize) -> Self {
        match (yes, total) {
            (_, 0) => Outcome::NotTested,
            (y, t) if y == t => Outcome::Holds,
            (0, _) => Outcome::Fails,
            _ => Outcome::Partly,
        }
    }

    /// Plain word for the report.
    pub fn word(self) -> &'static str {
        match self {
            Outcome::Holds => "HOLDS",
            Outcome::Partly => "HOLDS PARTLY",
            Outcome::Fails => "DOES NOT HOLD",
            Outcome::NotTested => "NOT TESTED",
        }
    }
}

/// One judged claim: the outcome, and the comparisons behind it as report lines.
#[derive(Debug, Clone)]
pub struct Verdict {
    /// Short label, e.g. "(a) the RBF variants lower the error".
    pub claim: &'static str,
    /// How far it holds.
    pub outcome: Outcome,
    /// One sentence with the counts.
    pub summary: String,
    /// One line per comparison, with the numbers.
    pub evidence: Vec<String>,
}

fn pairs<'a>(cmp: &'a Comparison, list: &[(Method, Method)]) -> Vec<(&'a MethodResult, &'a MethodResult)> {
    list.iter().filter_map(|&(a, b)| Some((cmp.get(a)?, cmp.get(b)?))).collect()
}

/// One comparison: label, the claimed-better value, the baseline, the unit.
type Entry = (String, f64, f64, &'static str);

fn judge(claim: &'static str, comparisons: Vec<Entry>, what: &str) -> Verdict {
    let total = comparisons.len();
    let yes = comparisons.iter().filter(|(_, new, base, _)| new < base).count();
    let evidence = comparisons
        .iter()
        .map(|(label, new, base, unit)| {
            let mark = if new < base { "lower" } else { "NOT lower" };
            format!("{label}: {new:.4e} vs {base:.4e} {unit} (ratio {:.3}) — {mark}", new / base)
        })
        .collect();
    Verdict {
        claim,
        outcome: Outcome::from_counts(yes, total),
        summary: format!("{yes} of {total} comparisons of {what} go the claimed way."),
        evidence,
    }
}

/// (a) The RBF variants lower the error: each RBF method against the same method without the network,
/// on both columns of Table 1 (max and min over the trials of max_t |e|), per joint.
pub fn rbf_lowers_error(cmp: &Comparison) -> Verdict {
    let mut c = Vec::new();
    for (rbf, base) in pairs(cmp, &[(Method::Rism, Method::Ismc), (Method::Rfism, Method::Fism), (Method::Rfismsc, Method::Fismsc)]) {
        for j in 0..2 {
            let f = |m: &TrialMetrics| m.max_abs_e;
            c.push((
                format!("{} vs {} joint {}, max over trials of max|e|", rbf.method.paper_name(), base.method.paper_name(), j + 1),
                rbf.max_over_trials(j, f),
                base.max_over_trials(j, f),
                "rad",
            ));
            c.push((
                format!("{} vs {} joint {}, min over trials of max|e|", rbf.method.paper_name(), base.method.paper_name(), j + 1),
                rbf.min_over_trials(j, f),
                base.min_over_trials(j, f),
                "rad",
            ));
        }
    }
    judge("(a) the RBF variants lower the tracking error", c, "the Table 1 extrema")
}

/// (b) The fractional variants lower chattering: FISM and FISMSC against ISMC, RFISM and RFISMSC against
/// RISM, on the torque's total variation per second in the last trial, per joint.
pub fn fractional_lowers_chattering(cmp: &Comparison) -> Verdict {
    let mut c = Vec::new();
    let list = [
        (Method::Fism, Method::Ismc),
        (Method::Fismsc, Method::Ismc),
        (Method::Rfism, Method::Rism),
        (Method::Rfismsc, Method::Rism),
    ];
    for (frac, base) in pairs(cmp, &list) {
        for j in 0..2 {
            c.push((
                format!("{} vs {} joint {}, torque total variation (last trial)", frac.method.paper_name(), base.method.paper_name(), j + 1),
                frac.last()[j].tv_u,
                base.last()[j].tv_u,
                "N·m/s",
            ));
        }
    }
    judge("(b) the fractional variants lower chattering", c, "torque total variation")
}

/// (c) Errors shrink over the iterations: for every method and joint, max|e| of the last trial against
/// the first.
pub fn errors_shrink(cmp: &Comparison) -> Verdict {
    let mut c = Vec::new();
    if cmp.config.trials >= 2 {
        for r in &cmp.results {
            for j in 0..2 {
                let first = r.metrics[0][j].max_abs_e;
                let last = r.last()[j].max_abs_e;
                let monotone = r.metrics.windows(2).filter(|w| w[1][j].max_abs_e < w[0][j].max_abs_e).count();
                c.push((
                    format!(
                        "{} joint {}, max|e| trial {} vs trial 1 ({} of {} trial-to-trial steps decrease)",
                        r.method.paper_name(),
                        j + 1,
                        r.metrics.len(),
                        monotone,
                        r.metrics.len() - 1
                    ),
                    last,
                    first,
                    "rad",
                ));
            }
        }
    }
    judge("(c) the errors shrink over the iterations", c, "last against first trial")
}

/// (d) Table 3's claim: the RBF variants shorten the step response's settling time and lower its RMSE,
/// each RBF method against the same method without the network, per joint. A settling time that never
/// comes counts as infinitely long.
pub fn rbf_improves_step(cmp: &Comparison) -> Verdict {
    let mut c = Vec::new();
    for (rbf, base) in pairs(cmp, &[(Method::Rism, Method::Ismc), (Method::Rfism, Method::Fism), (Method::Rfismsc, Method::Fismsc)]) {
        for j in 0..2 {
            let (a, b) = (&rbf.step_metrics[j], &base.step_metrics[j]);
            let names = format!("{} vs {} joint {}", rbf.method.paper_name(), base.method.paper_name(), j + 1);
            c.push((
                format!("{names}, 2 % settling time"),
                a.settling_time.unwrap_or(f64::INFINITY),
                b.settling_time.unwrap_or(f64::INFINITY),
                "s",
            ));
            c.push((format!("{names}, step RMSE"), a.rmse, b.rmse, "rad"));
        }
    }
    judge("(d) Table 3: the RBF variants settle faster with a lower step RMSE", c, "settling time and RMSE")
}

/// The verdicts: the three claims of SPEC §4, then Table 3's.
pub fn all(cmp: &Comparison) -> Vec<Verdict> {
    vec![rbf_lowers_error(cmp), fractional_lowers_chattering(cmp), errors_shrink(cmp), rbf_improves_step(cmp)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcome_counts_every_comparison() {
        assert_eq!(Outcome::from_counts(3, 3), Outcome::Holds);
        assert_eq!(Outcome::from_counts(1, 3), Outcome::Partly);
        assert_eq!(Outcome::from_counts(0, 3), Outcome::Fails);
        assert_eq!(Outcome::from_counts(0, 0), Outcome::NotTested);
    }

    #[test]
    fn judge_counts_strictly_lower_values_and_prints_each_comparison() {
        let v = judge(
            "claim",
            vec![("x".into(), 1.0, 2.0, "rad"), ("y".into(), 2.0, 2.0, "rad"), ("z".into(), 3.0, 1.0, "s")],
            "things",
        );
        assert_eq!(v.outcome, Outcome::Partly);
        assert_eq!(v.summary, "1 of 3 comparisons of things go the claimed way.");
        assert!(v.evidence[0].ends_with("rad (ratio 0.500) — lower"), "{}", v.evidence[0]);
        assert!(v.evidence[1].ends_with("— NOT lower"), "{}", v.evidence[1]);
        assert!(v.evidence[2].contains("3.0000e0 vs 1.0000e0 s"), "{}", v.evidence[2]);
    }
}
