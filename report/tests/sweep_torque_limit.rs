//! A sweep over the torque limit of the paper's arm: the limit reaches the controller (every sample's torque
//! within it, the error growing as the limit tightens) and a bad limit is refused by name before any run.

use fosmc_report::sweep::{run_in_memory, SweepSpec};

/// ISMC on the paper's arm needs about 10³ N·m at the 1000 N·m disturbance pulse; limits far below that
/// must cost tracking accuracy, a limit far above it must not change a bit of the run.
#[test]
fn the_limit_reaches_the_controller() {
    let spec = SweepSpec::from_toml_str(
        "methods = [\"ismc\"]\n[base]\ntrials = 1\n[base.controller]\ntrial_length = 4.0\n[axes]\n\"controller.torque_limit\" = [[], [1e9, 1e9], [400.0, 400.0], [100.0, 100.0]]\n",
    )
    .unwrap();
    assert_eq!(spec.run(2).unwrap().config.controller.torque_limit, vec![400.0, 400.0]);
    let text = run_in_memory(&spec, 0).unwrap();
    // Per run, the worst joint's max|e| (column max_abs_e of runs.csv, counted from the end: the axis cell
    // of a list is quoted and holds commas).
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let from_end = header.len() - header.iter().position(|h| *h == "max_abs_e").unwrap();
    let mut worst = [0.0f64; 4];
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let run: usize = cells[0].parse().unwrap();
        worst[run] = worst[run].max(cells[cells.len() - from_end].parse().unwrap());
    }
    assert_eq!(worst[0], worst[1], "a limit nothing reaches changes nothing");
    assert!(worst[2] > worst[0] && worst[3] > worst[2], "tighter limits track worse: {worst:?}");
}

#[test]
fn a_bad_limit_is_refused_by_name() {
    for (limit, field) in [("[100.0]", "torque_limit"), ("[100.0, -1.0]", "torque_limit2")] {
        let err = SweepSpec::from_toml_str(&format!(
            "methods = [\"ismc\"]\n[axes]\n\"controller.torque_limit\" = [{limit}]\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(err.contains(field), "{limit}: {err}");
    }
}
