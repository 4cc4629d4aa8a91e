//! The paper's three claims, judged from the measured numbers (SPEC §4).

use super::{Comparison, MethodResult};
use crate::controller::Method;
use crate::metrics::TrialMetrics;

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

fn judge(
    claim: &'static str,
    comparisons: Vec<(String, f64, f64)>,
    unit: &str,
    what: &str,
) -> Verdict {
    let total = comparisons.len();
    let yes = comparisons.iter().filter(|(_, new, base)| new < base).count();
    let evidence = comparisons
        .iter()
        .map(|(label, new, base)| {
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
            ));
            c.push((
                format!("{} vs {} joint {}, min over trials of max|e|", rbf.method.paper_name(), base.method.paper_name(), j + 1),
                rbf.min_over_trials(j, f),
                base.min_over_trials(j, f),
            ));
        }
    }
    judge("(a) the RBF variants lower the tracking error", c, "rad", "the Table 1 extrema")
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
            ));
        }
    }
    judge("(b) the fractional variants lower chattering", c, "N·m/s", "torque total variation")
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
                ));
            }
        }
    }
    judge("(c) the errors shrink over the iterations", c, "rad", "last against first trial")
}

/// All three verdicts.
pub fn all(cmp: &Comparison) -> Vec<Verdict> {
    vec![rbf_lowers_error(cmp), fractional_lowers_chattering(cmp), errors_shrink(cmp)]
}
