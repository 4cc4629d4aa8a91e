//! The paper's claims, judged from the measured numbers (SPEC §4): the three tracking claims for any arm
//! ([`Judged`]: the two-link comparison or an n-joint arm's runs), Table 3's for the two-link step test.

use super::Comparison;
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

/// One method's tracking trials as the claims read them: per trial, the metrics of every joint. The
/// two-link comparison and an n-joint arm's both give their runs in this form, so one set of claims
/// judges both.
#[derive(Debug, Clone)]
pub struct JudgedRun<'a> {
    /// The method.
    pub method: Method,
    /// `metrics[trial][joint]`, trial 1 first.
    pub metrics: Vec<&'a [TrialMetrics]>,
}

impl JudgedRun<'_> {
    fn max_over_trials(&self, joint: usize, f: impl Fn(&TrialMetrics) -> f64) -> f64 {
        self.metrics.iter().map(|m| f(&m[joint])).fold(f64::NEG_INFINITY, f64::max)
    }

    fn min_over_trials(&self, joint: usize, f: impl Fn(&TrialMetrics) -> f64) -> f64 {
        self.metrics.iter().map(|m| f(&m[joint])).fold(f64::INFINITY, f64::min)
    }

    fn last(&self) -> &[TrialMetrics] {
        self.metrics.last().expect("at least one trial")
    }
}

/// The runs the claims compare, and the labels of the joints in their evidence (`joint <label>`).
#[derive(Debug, Clone)]
pub struct Judged<'a> {
    /// Every method's run.
    pub runs: Vec<JudgedRun<'a>>,
    /// One label per joint.
    pub joints: Vec<String>,
}

impl<'a> Judged<'a> {
    /// The two-link comparison's runs, joints labelled 1 and 2.
    pub fn two_link(cmp: &'a Comparison) -> Self {
        let runs = cmp
            .results
            .iter()
            .map(|r| JudgedRun { method: r.method, metrics: r.metrics.iter().map(|m| &m[..]).collect() })
            .collect();
        Judged { runs, joints: vec!["1".into(), "2".into()] }
    }

    fn get(&self, m: Method) -> Option<&JudgedRun<'a>> {
        self.runs.iter().find(|r| r.method == m)
    }

    fn pairs(&self, list: &[(Method, Method)]) -> Vec<(&JudgedRun<'a>, &JudgedRun<'a>)> {
        list.iter().filter_map(|&(a, b)| Some((self.get(a)?, self.get(b)?))).collect()
    }
}

/// The method pairs of claim (a) and (d): each RBF method and the same method without the network.
const RBF_PAIRS: [(Method, Method); 3] =
    [(Method::Rism, Method::Ismc), (Method::Rfism, Method::Fism), (Method::Rfismsc, Method::Fismsc)];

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
pub fn rbf_lowers_error(runs: &Judged) -> Verdict {
    let mut c = Vec::new();
    for (rbf, base) in runs.pairs(&RBF_PAIRS) {
        for (j, joint) in runs.joints.iter().enumerate() {
            let f = |m: &TrialMetrics| m.max_abs_e;
            c.push((
                format!(
                    "{} vs {} joint {joint}, max over trials of max|e|",
                    rbf.method.paper_name(),
                    base.method.paper_name()
                ),
                rbf.max_over_trials(j, f),
                base.max_over_trials(j, f),
                "rad",
            ));
            c.push((
                format!(
                    "{} vs {} joint {joint}, min over trials of max|e|",
                    rbf.method.paper_name(),
                    base.method.paper_name()
                ),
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
pub fn fractional_lowers_chattering(runs: &Judged) -> Verdict {
    let mut c = Vec::new();
    let list = [
        (Method::Fism, Method::Ismc),
        (Method::Fismsc, Method::Ismc),
        (Method::Rfism, Method::Rism),
        (Method::Rfismsc, Method::Rism),
    ];
    for (frac, base) in runs.pairs(&list) {
        for (j, joint) in runs.joints.iter().enumerate() {
            c.push((
                format!(
                    "{} vs {} joint {joint}, torque total variation (last trial)",
                    frac.method.paper_name(),
                    base.method.paper_name()
                ),
                frac.last()[j].tv_u,
                base.last()[j].tv_u,
                "N·m/s",
            ));
        }
    }
    judge("(b) the fractional variants lower chattering", c, "torque total variation")
}

/// (c) Errors shrink over the iterations: for every method and joint, max|e| of the last trial against
/// the first (not tested with one trial).
pub fn errors_shrink(runs: &Judged) -> Verdict {
    let mut c = Vec::new();
    for r in runs.runs.iter().filter(|r| r.metrics.len() >= 2) {
        for (j, joint) in runs.joints.iter().enumerate() {
            let first = r.metrics[0][j].max_abs_e;
            let last = r.last()[j].max_abs_e;
            let monotone = r.metrics.windows(2).filter(|w| w[1][j].max_abs_e < w[0][j].max_abs_e).count();
            c.push((
                format!(
                    "{} joint {joint}, max|e| trial {} vs trial 1 ({} of {} trial-to-trial steps decrease)",
                    r.method.paper_name(),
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
    judge("(c) the errors shrink over the iterations", c, "last against first trial")
}

/// The three tracking claims of SPEC §4, for any arm.
pub fn tracking(runs: &Judged) -> Vec<Verdict> {
    vec![rbf_lowers_error(runs), fractional_lowers_chattering(runs), errors_shrink(runs)]
}

/// (d) Table 3's claim: the RBF variants shorten the step response's settling time and lower its RMSE,
/// each RBF method against the same method without the network, per joint. A settling time that never
/// comes counts as infinitely long.
pub fn rbf_improves_step(cmp: &Comparison) -> Verdict {
    let mut c = Vec::new();
    let pairs = RBF_PAIRS.iter().filter_map(|&(a, b)| Some((cmp.get(a)?, cmp.get(b)?)));
    for (rbf, base) in pairs {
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

/// The verdicts of the two-link comparison: the three claims of SPEC §4, then Table 3's.
pub fn all(cmp: &Comparison) -> Vec<Verdict> {
    let mut v = tracking(&Judged::two_link(cmp));
    v.push(rbf_improves_step(cmp));
    v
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

    /// The tracking claims judge any number of joints, each comparison labelled with its joint: three
    /// joints give three comparisons per method pair and metric, and a method with one trial is not
    /// judged on (c).
    #[test]
    fn tracking_claims_count_every_joint() {
        let m = |e: f64, tv: f64| TrialMetrics { max_abs_e: e, tv_u: tv, ..TrialMetrics::default() };
        let (t1, t2) = ([m(3.0, 10.0), m(2.0, 10.0), m(1.0, 10.0)], [m(1.0, 5.0), m(2.5, 20.0), m(0.5, 1.0)]);
        let rism = [m(0.5, 30.0), m(0.5, 30.0), m(2.0, 30.0)];
        let runs = Judged {
            runs: vec![
                JudgedRun { method: Method::Ismc, metrics: vec![&t1[..], &t2[..]] },
                JudgedRun { method: Method::Rism, metrics: vec![&rism[..]] },
            ],
            joints: vec!["shoulder".into(), "elbow".into(), "wrist".into()],
        };
        let [a, b, c] = <[Verdict; 3]>::try_from(tracking(&runs)).unwrap();
        // RISM against ISMC: max over trials 0.5 / 0.5 / 2.0 against 3.0 / 2.5 / 1.0, min against 1.0 / 2.0 / 0.5.
        assert_eq!(
            (a.evidence.len(), a.summary.as_str()),
            (6, "4 of 6 comparisons of the Table 1 extrema go the claimed way.")
        );
        assert!(a.evidence[4].starts_with("RISM vs ISMC joint wrist, max over trials"), "{}", a.evidence[4]);
        assert_eq!(b.outcome, Outcome::NotTested, "no fractional method was run");
        // (c): ISMC only (RISM ran one trial): 1.0 < 3.0, 2.5 > 2.0, 0.5 < 1.0.
        assert_eq!((c.outcome, c.evidence.len()), (Outcome::Partly, 3));
        assert!(c.evidence[1].starts_with("ISMC joint elbow, max|e| trial 2 vs trial 1 (0 of 1"), "{}", c.evidence[1]);
    }
}
