//! What the README and `tables.md` claim about the default `reproduce`, checked against a fresh run: the
//! four verdicts and their counts, the numbers the README quotes for them, and the paper's published
//! numbers that `tables.md` sets beside ours. A change that moves a verdict, a quoted number or a
//! transcribed paper value fails here until the README (and this file's expectations) say so too.

use std::sync::OnceLock;

use fosmc::Method;
use fosmc_report::{self as report, Comparison, MethodResult, OutputOptions, ReproduceConfig};

/// The verdicts of the default run, as the README's "What the reproduction finds" states them: claim,
/// outcome, comparisons that go the claimed way, comparisons.
const VERDICTS: [(&str, &str, usize, usize); 4] = [
    ("(a)", "HOLDS PARTLY", 10, 12),
    ("(b)", "DOES NOT HOLD", 0, 8),
    ("(c)", "HOLDS", 12, 12),
    ("(d)", "HOLDS PARTLY", 5, 12),
];

fn readme() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    // The README wraps its lines anywhere; compare with runs of whitespace as one space.
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The default comparison and the `tables.md` it writes (no figures, no trajectories), run once for the
/// tests of this file.
fn default_run() -> &'static (Comparison, String) {
    static RUN: OnceLock<(Comparison, String)> = OnceLock::new();
    RUN.get_or_init(|| {
        let out = std::env::temp_dir().join(format!("fosmc-claims-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let cmp = report::reproduce(
            &ReproduceConfig::default(),
            &out,
            OutputOptions { figures: false, trajectories: false },
            &|| {},
        )
        .unwrap();
        let tables = std::fs::read_to_string(out.join("tables.md")).unwrap();
        let _ = std::fs::remove_dir_all(&out);
        (cmp, tables)
    })
}

/// The README's summary line of a claim: `- **(a) … — holds partly (10 of 12).**` → ("holds partly", 10, 12).
fn readme_verdict(readme: &str, claim: &str) -> (String, usize, usize) {
    let start = readme.find(&format!("- **{claim} ")).unwrap_or_else(|| panic!("the README states no verdict {claim}"));
    let line = &readme[start..start + readme[start..].find(".**").unwrap()];
    let (_, tail) = line.rsplit_once(" — ").unwrap_or_else(|| panic!("{line}"));
    let (word, counts) = tail.split_once(" (").unwrap_or_else(|| panic!("{line}"));
    let (yes, total) = counts.trim_end_matches(')').split_once(" of ").unwrap_or_else(|| panic!("{line}"));
    (word.to_string(), yes.parse().unwrap(), total.parse().unwrap())
}

/// The verdict of a claim in `tables.md`: `### (a) … — **HOLDS PARTLY**` and the next line's `10 of 12 …`.
fn tables_verdict(tables: &str, claim: &str) -> (String, usize, usize) {
    let start = tables.find(&format!("### {claim} ")).unwrap_or_else(|| panic!("tables.md has no verdict {claim}"));
    let mut lines = tables[start..].lines().filter(|l| !l.trim().is_empty());
    let heading = lines.next().unwrap();
    let word = heading
        .rsplit_once("**")
        .and_then(|(h, _)| h.rsplit_once("**"))
        .map(|(_, w)| w)
        .unwrap_or_else(|| panic!("{heading}"));
    let summary = lines.next().unwrap();
    let words: Vec<&str> = summary.split(' ').collect();
    assert_eq!(words[1], "of", "{summary}");
    (word.to_string(), words[0].parse().unwrap(), words[2].parse().unwrap())
}

#[test]
fn the_readme_and_tables_md_state_the_verdicts_the_default_run_gives() {
    let (_, tables) = default_run();
    let readme = readme();
    for (claim, outcome, yes, total) in VERDICTS {
        assert_eq!(tables_verdict(tables, claim), (outcome.to_string(), yes, total), "tables.md, {claim}");
        let (word, y, t) = readme_verdict(&readme, claim);
        assert_eq!((word.to_uppercase(), y, t), (outcome.to_string(), yes, total), "README, {claim}");
    }
}

fn r(cmp: &Comparison, m: Method) -> &MethodResult {
    cmp.get(m).unwrap()
}

fn max_e(m: &fosmc::metrics::TrialMetrics) -> f64 {
    m.max_abs_e
}

/// A float as the README prints it: four decimals (`0.0227`) …
fn f4(v: f64) -> String {
    format!("{v:.4}")
}

/// … or two significant digits in exponent form (`2.8e7`).
fn e1(v: f64) -> String {
    format!("{v:.1e}")
}

/// Every number the README quotes from the default run, computed here from the run and formatted at the
/// README's decimals, must appear in the README's text as quoted.
#[test]
fn the_numbers_the_readme_quotes_are_the_default_runs() {
    let (cmp, _) = default_run();
    let readme = readme();
    let (ismc, rism, fism, rfism, fismsc) = (
        r(cmp, Method::Ismc),
        r(cmp, Method::Rism),
        r(cmp, Method::Fism),
        r(cmp, Method::Rfism),
        r(cmp, Method::Fismsc),
    );
    let quotes = [
        // (a): the worst trial, and the two comparisons of the best trial that go the other way.
        format!("(RISM joint 2: {} vs {} rad)", f4(rism.max_over_trials(1, max_e)), f4(ismc.max_over_trials(1, max_e))),
        format!("RISM joint 1 ({} vs {} rad)", f4(rism.min_over_trials(0, max_e)), f4(ismc.min_over_trials(0, max_e))),
        format!(
            "RFISM joint 2 ({} vs {} rad) end worse",
            f4(rfism.min_over_trials(1, max_e)),
            f4(fism.min_over_trials(1, max_e))
        ),
        // (b): last-trial torque total variation of joint 1.
        format!(
            "FISM {} vs ISMC {} N·m/s, FISMSC {}",
            e1(fism.last()[0].tv_u),
            e1(ismc.last()[0].tv_u),
            e1(fismsc.last()[0].tv_u)
        ),
        // (c): ISMC joint 2 over the trials.
        format!("(ISMC joint 2: {} → {} rad)", f4(ismc.metrics[0][1].max_abs_e), f4(ismc.last()[1].max_abs_e)),
        // Against the paper: ISMC joint 1's range over the trials, and the paper's Table 1.
        format!(
            "ISMC's max|e| range is {}–{} rad for joint 1 against the paper's {}–{}",
            f4(ismc.min_over_trials(0, max_e)),
            f4(ismc.max_over_trials(0, max_e)),
            f4(fosmc_report::paper::TABLE1_POSITION[0].joint1.1),
            f4(fosmc_report::paper::TABLE1_POSITION[0].joint1.0)
        ),
    ];
    for q in &quotes {
        assert!(readme.contains(q.as_str()), "the README does not quote the default run's numbers as {q:?}");
    }
    // (c)'s wording: ISMC, RISM, FISMSC and RFISMSC decrease at every trial; FISM and RFISM end lower than
    // they start but not monotonically (on at least one joint).
    assert!(readme.contains("ISMC, RISM, FISMSC and RFISMSC decrease at every trial"));
    assert!(readme.contains("FISM and RFISM end lower than they start but not monotonically"));
    let monotone = |r: &MethodResult, j: usize| r.metrics.windows(2).all(|w| w[1][j].max_abs_e < w[0][j].max_abs_e);
    for m in [Method::Ismc, Method::Rism, Method::Fismsc, Method::Rfismsc] {
        assert!(monotone(r(cmp, m), 0) && monotone(r(cmp, m), 1), "{m} does not decrease at every trial");
    }
    for m in [Method::Fism, Method::Rfism] {
        let res = r(cmp, m);
        assert!(!(monotone(res, 0) && monotone(res, 1)), "{m} now decreases at every trial");
        assert!((0..2).all(|j| res.last()[j].max_abs_e < res.metrics[0][j].max_abs_e), "{m} does not end lower");
    }
}

/// Tables 1–3 of the paper as printed (copied from the paper's text: strategy, joint, then the columns;
/// Table 3's labels are repeated as printed, read in order as ISMC, RISM, FISM, RFISM, FISMSC, RFISMSC).
const PAPER_TABLE1: &str = "\
ISMC	Joint 1	0.0248	0.0150
	Joint 2	0.0629	0.0171
RISM	Joint 1	0.0219	0.0076
	Joint 2	0.0703	0.0157
FISM	Joint 1	0.0164	0.0106
	Joint 2	0.0421	0.0119
RFISM	Joint 1	0.0071	0.0067
	Joint 2	0.0181	0.0111
FISMSC	Joint 1	0.0175	0.0104
	Joint 2	0.0444	0.0119
RFISMSC	Joint 1	0.1000	0.0082
	Joint 2	0.0163	0.0114";

const PAPER_TABLE2: &str = "\
ISMC	Joint 1	0.3452	0.1761
	Joint 2	0.1070	0.0939
RISM	Joint 1	0.2342	0.0494
	Joint 2	0.6482	0.0718
FISM	Joint 1	0.2645	0.0757
	Joint 2	0.0667	0.0407
RFISM	Joint 1	0.0303	0.0218
	Joint 2	0.0584	0.0398
FISMSC	Joint 1	0.3451	0.1104
	Joint 2	0.0847	0.0501
RFISMSC	Joint 1	0.0812	0.0492
	Joint 2	0.1418	0.0309";

const PAPER_TABLE3: &str = "\
ISMC	Joint 1	0.54	0.27	0.27	0.01671
	Joint 2	5.61	0.048	0.03	0.02395
RISMIC	Joint 1	0	0.2	0.24	0.01593
	Joint 2	8.23	0.03	0.03	0.02026
FISMASC	Joint 1	0	0.5	0.5	0.00206
	Joint 2	0	0.25	0.25	0.00416
RFISMASC	Joint 1	0	0.3	0.28	0.00189
	Joint 2	0	0.16	0.17	0.00391
FISMASC	Joint 1	5.33	0.165	0.5	0.00371
	Joint 2	14.6	0.06	0.4	0.00557
RFISMASC	Joint 1	8.22	0.1	0.36	0.00300
	Joint 2	19.1	0.05	0.31	0.00433";

const ORDER: [&str; 6] = ["ISMC", "RISM", "FISM", "RFISM", "FISMSC", "RFISMSC"];

/// The printed rows of a paper table: (method in the order above, joint, the printed value strings).
fn paper_rows(table: &str) -> Vec<(&'static str, usize, Vec<&str>)> {
    table
        .lines()
        .enumerate()
        .map(|(k, line)| {
            let cells: Vec<&str> = line.split('\t').collect();
            assert_eq!(cells[1], format!("Joint {}", k % 2 + 1), "{line}");
            (ORDER[k / 2], k % 2 + 1, cells[2..].to_vec())
        })
        .collect()
}

/// The rows of the markdown table under `heading` in `tables.md`, split into cells.
fn md_rows<'a>(tables: &'a str, heading: &str) -> Vec<Vec<&'a str>> {
    let start = tables.find(heading).unwrap_or_else(|| panic!("tables.md has no {heading:?}"));
    tables[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect())
        .collect()
}

/// `tables.md` sets the paper's own numbers beside ours. Tables 1 and 2 print the paper's four decimals
/// and must equal the printed strings exactly; Table 3 prints the paper's rise and settling times as they
/// are (shortest form) and its RMSE with the paper's five decimals — equal strings too — and overshoot
/// with two decimals where the paper prints 0, one or two (`0` → `0.00`, `14.6` → `14.60`): equal as
/// numbers. A mistyped transcription in `report/src/paper.rs` fails here.
#[test]
fn the_papers_numbers_in_tables_md_are_the_papers() {
    let (_, tables) = default_run();
    for (heading, paper) in [("## Table 1 analog", PAPER_TABLE1), ("## Table 2 analog", PAPER_TABLE2)] {
        let rows = md_rows(tables, heading);
        let printed = paper_rows(paper);
        assert_eq!(rows.len(), 12, "{heading}");
        for (row, (method, joint, values)) in rows.iter().zip(&printed) {
            // | method | joint | ours max | paper max | ours min | paper min |
            assert_eq!((row[0], row[1]), (*method, joint.to_string().as_str()), "{heading}");
            assert_eq!((row[3], row[5]), (values[0], values[1]), "{heading}: {method} joint {joint}");
        }
    }
    let rows = md_rows(tables, "## Table 3 analog");
    let printed = paper_rows(PAPER_TABLE3);
    assert_eq!(rows.len(), 12);
    for (row, (method, joint, values)) in rows.iter().zip(&printed) {
        assert_eq!((row[0], row[1]), (*method, joint.to_string().as_str()));
        // Each cell is "ours / paper".
        let paper: Vec<&str> = row[2..6].iter().map(|c| c.rsplit_once(" / ").unwrap().1).collect();
        let what = format!("Table 3, {method} joint {joint}");
        assert_eq!(paper[0].parse::<f64>().unwrap(), values[0].parse::<f64>().unwrap(), "{what}: overshoot");
        assert_eq!(format!("{:.2}", values[0].parse::<f64>().unwrap()), paper[0], "{what}: overshoot at 2 decimals");
        assert_eq!(&paper[1..], &values[1..], "{what}: rise time, settling time, RMSE");
    }
}
