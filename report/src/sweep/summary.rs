//! `summary.md`: per method the best and the worst point of the sweep and where it diverges.

use super::path::cell;
use super::rows::RunOutcome;
use super::spec::SweepSpec;

/// How many diverged points are listed per method.
const LISTED: usize = 10;

fn point_text(spec: &SweepSpec, point: usize) -> String {
    let columns = spec.columns();
    if columns.is_empty() {
        return "the base configuration".into();
    }
    columns
        .iter()
        .zip(spec.point_values(point))
        .map(|(c, v)| format!("{c} = {}", cell(&v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The Markdown summary of a finished sweep (`outcomes` in run order, one per run).
pub fn render(spec: &SweepSpec, outcomes: &[RunOutcome]) -> String {
    let points = spec.points();
    let mut md = String::from("# Sweep summary\n\n");
    md.push_str(&format!(
        "{} runs: {} method(s) × {} point(s) ({} grid point(s) × {} random sample(s)), {} trial(s) each.\n\
         Score: max|e| of the last trial, the larger of the two joints [rad]; lower is better. \
         A run diverges when its state or torque becomes non-finite.\n\n",
        spec.run_count(),
        spec.methods.len(),
        points,
        spec.grid_points(),
        spec.random.as_ref().map_or(1, |r| r.n),
        spec.base.trials,
    ));
    md.push_str("| method | runs | diverged | best score | best point | worst score | worst point |\n|---|---|---|---|---|---|---|\n");
    let mut divergence = String::new();
    for (m, method) in spec.methods.iter().enumerate() {
        let runs = &outcomes[m * points..(m + 1) * points];
        let scored: Vec<(usize, f64)> =
            runs.iter().filter_map(|o| o.last_max_abs_e().map(|s| (o.run % points, s))).collect();
        let best = scored.iter().min_by(|a, b| a.1.total_cmp(&b.1));
        let worst = scored.iter().max_by(|a, b| a.1.total_cmp(&b.1));
        let show = |p: Option<&(usize, f64)>| {
            p.map_or(("–".to_string(), "–".to_string()), |(p, s)| (format!("{s:.4e}"), point_text(spec, *p)))
        };
        let ((bs, bp), (ws, wp)) = (show(best), show(worst));
        let diverged: Vec<&RunOutcome> = runs.iter().filter(|o| o.diverged.is_some()).collect();
        md.push_str(&format!("| {method} | {} | {} | {bs} | {bp} | {ws} | {wp} |\n", runs.len(), diverged.len()));
        if !diverged.is_empty() {
            divergence.push_str(&format!(
                "\n**{method}** diverges at {} of {} points:\n\n",
                diverged.len(),
                runs.len()
            ));
            for o in diverged.iter().take(LISTED) {
                let d = o.diverged.expect("filtered");
                divergence.push_str(&format!(
                    "- run {}: {} (trial {}, t = {} s)\n",
                    o.run,
                    point_text(spec, o.run % points),
                    d.trial,
                    d.time
                ));
            }
            if diverged.len() > LISTED {
                divergence.push_str(&format!(
                    "- … and {} more (see runs.csv, column diverged_at)\n",
                    diverged.len() - LISTED
                ));
            }
        }
    }
    md.push_str("\n## Where the methods diverge\n");
    if divergence.is_empty() {
        md.push_str("\nNo run diverged.\n");
    } else {
        md.push_str(&divergence);
    }
    md
}
