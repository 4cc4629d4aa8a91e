//! The `reproduce` pipeline: configuration, outputs, determinism, and the CLI's error messages.

use std::path::PathBuf;
use std::process::Command;

use fosmc::{Error, Method};
use fosmc_report::{self as report, OutputOptions, ReproduceConfig};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fosmc-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn small_config() -> ReproduceConfig {
    ReproduceConfig { trials: 2, methods: vec![Method::Ismc, Method::Rfismsc], ..ReproduceConfig::default() }
}

#[test]
fn toml_overrides_defaults_and_nested_sections() {
    let cfg = ReproduceConfig::from_toml_str(
        "trials = 3\nmethods = [\"fism\"]\n[controller]\nbeta = 0.6\n[controller.fractional]\nmethod = \"short_memory\"\nmemory_length = 200\n[plant.disturbance]\nenabled = false\n",
    )
    .unwrap();
    assert_eq!(cfg.trials, 3);
    assert_eq!(cfg.methods, vec![Method::Fism]);
    assert_eq!(cfg.controller.beta, 0.6);
    assert_eq!(cfg.controller.fractional.memory_length, 200);
    assert!(!cfg.plant.disturbance.enabled);
    // Untouched fields keep the SPEC defaults.
    assert_eq!(cfg.controller.k, 50.0);
    assert_eq!(cfg.controller.model_scale, 0.8);
}

#[test]
fn toml_out_of_range_value_names_field_value_and_range() {
    let err = ReproduceConfig::from_toml_str("[controller]\nbeta = 1.5\n").unwrap_err();
    match &err {
        Error::InvalidParameter { field, value, expected } => {
            assert_eq!(field, "beta");
            assert_eq!(value, "1.5");
            assert!(expected.contains("(0, 1)"), "{expected}");
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn toml_unknown_key_is_rejected_by_name() {
    let err = ReproduceConfig::from_toml_str("[controller]\nbetta = 0.5\n").unwrap_err();
    assert!(matches!(&err, Error::Config(m) if m.contains("betta")), "{err}");
}

#[test]
fn outputs_have_the_documented_schema_and_are_byte_identical_across_runs() {
    let cfg = small_config();
    let (a, b) = (scratch("a"), scratch("b"));
    let options = OutputOptions { figures: true, trajectories: true };
    report::reproduce(&cfg, &a, options, &|| {}).unwrap();
    report::reproduce(&cfg, &b, options, &|| {}).unwrap();
    let metrics = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
    let mut lines = metrics.lines();
    assert_eq!(lines.next(), Some("method,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u"));
    // 2 methods × 2 trials × 2 joints.
    assert_eq!(lines.count(), 8);
    let step = std::fs::read_to_string(a.join("step_metrics.csv")).unwrap();
    assert!(step.starts_with("method,joint,overshoot_pct,rise_time_s,settling_time_s,rmse\n"));
    assert_eq!(step.lines().count(), 1 + 4);
    for f in ["metrics.csv", "step_metrics.csv", "tables.md", "trajectories/ismc.csv", "trajectories/step_rfismsc.csv"]
    {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} differs between runs");
    }
    let traj = std::fs::read_to_string(a.join("trajectories/rfismsc.csv")).unwrap();
    assert_eq!(traj.lines().next(), Some(report::csv::TRAJECTORY_HEADER));
    assert_eq!(traj.lines().count(), 1 + 2 * 5000);
    for fig in ["fig02_joint1_tracking.png", "fig07_joint1_max_abs_e.png", "fig12_step_joint2.png"] {
        let bytes = std::fs::read(a.join("figures").join(fig)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{fig} is not a PNG");
    }
    let tables = std::fs::read_to_string(a.join("tables.md")).unwrap();
    for heading in
        ["Table 1 analog", "Table 2 analog", "Table 3 analog", "Chattering", "Convergence", "(a)", "(b)", "(c)"]
    {
        assert!(tables.contains(heading), "tables.md lacks {heading}");
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// `reproduce` writes exactly the files `write_outputs` lists, and a second comparison of the same
/// configuration written by `write_outputs` gives the same files, byte for byte (the pools' scheduling
/// changes no output).
#[test]
fn reproduce_writes_the_listed_files_and_the_same_bytes_again() {
    let cfg = small_config();
    let (a, b) = (scratch("reproduced"), scratch("written"));
    let options = OutputOptions { figures: true, trajectories: true };
    let cmp = report::reproduce(&cfg, &a, options, &|| {}).unwrap();
    let written = report::write_outputs(&b, &report::Comparison::run(&cfg, &|| {}).unwrap(), options).unwrap();
    let mut names: Vec<PathBuf> = written.iter().map(|p| p.strip_prefix(&b).unwrap().to_path_buf()).collect();
    names.sort();
    let mut found: Vec<PathBuf> = Vec::new();
    for dir in ["", "trajectories", "figures"] {
        for entry in std::fs::read_dir(a.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.is_file() {
                found.push(path.strip_prefix(&a).unwrap().to_path_buf());
            }
        }
    }
    found.sort();
    assert_eq!(found, names, "reproduce wrote other files than write_outputs lists");
    for m in &cfg.methods {
        for f in [format!("trajectories/{m}.csv"), format!("trajectories/step_{m}.csv")] {
            assert!(names.contains(&PathBuf::from(&f)), "{f} missing");
        }
    }
    assert!(names.iter().filter(|n| n.starts_with("figures")).count() >= 8, "{names:?}");
    for name in &names {
        assert_eq!(
            std::fs::read(a.join(name)).unwrap(),
            std::fs::read(b.join(name)).unwrap(),
            "{} differs",
            name.display()
        );
    }
    assert_eq!(cmp.results.len(), cfg.methods.len());
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn metrics_csv_matches_the_in_memory_numbers_exactly() {
    // Shortest round-trip formatting: parsing the CSV gives back the very f64 values.
    let cfg = small_config();
    let dir = scratch("exact");
    let cmp = report::reproduce(&cfg, &dir, OutputOptions { figures: false, trajectories: false }, &|| {}).unwrap();
    let text = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    for line in text.lines().skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        let r = cmp.get(Method::from_name(cols[0]).unwrap()).unwrap();
        let (k, j): (usize, usize) = (cols[1].parse().unwrap(), cols[2].parse().unwrap());
        let m = &r.metrics[k - 1][j - 1];
        assert_eq!(cols[3].parse::<f64>().unwrap(), m.max_abs_e);
        assert_eq!(cols[7].parse::<f64>().unwrap(), m.hf_rms_u);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_rejects_bad_flags_with_field_value_and_range() {
    let out = Command::new(env!("CARGO_BIN_EXE_fosmc"))
        .args(["reproduce", "--beta", "1.5", "--out"])
        .arg(scratch("cli"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`beta`") && err.contains("1.5") && err.contains("(0, 1)"), "{err}");

    let out = Command::new(env!("CARGO_BIN_EXE_fosmc")).args(["simulate", "--method", "pid"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`method`") && err.contains("pid") && err.contains("rfismsc"), "{err}");
}

#[test]
fn cli_simulate_writes_one_methods_trajectories() {
    let dir = scratch("sim");
    let file = dir.join("ismc.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_fosmc"))
        .args(["simulate", "--method", "ismc", "--trials", "1", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&file).unwrap();
    assert_eq!(text.lines().count(), 1 + 5000);
    // First row: the hand-checked first torque u(0) ≈ [55.9697, 25.4214] N·m (4 decimals).
    let first: Vec<f64> = text.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!((first[14] - 55.9697).abs() < 5e-5 && (first[15] - 25.4214).abs() < 5e-5, "{first:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 10, item 9: the controller's nominal arm is a TOML table of its own (defaults: the paper's arm),
/// validated like the rest.
#[test]
fn toml_sets_the_controllers_nominal_arm() {
    let cfg = ReproduceConfig::from_toml_str("[controller.arm]\nnu = 6.0\na = 4.5\nb = 3.0\n").unwrap();
    assert_eq!((cfg.controller.arm.nu, cfg.controller.arm.a, cfg.controller.arm.b), (6.0, 4.5, 3.0));
    assert_eq!(cfg.controller.arm.g1, 15.0, "unset fields keep the paper's values");
    assert_eq!(cfg.plant.arm, fosmc::TwoLinkParameters::default(), "the plant's arm is its own table");
    match ReproduceConfig::from_toml_str("[controller.arm]\nb = 20.0\n").unwrap_err() {
        Error::InvalidParameter { field, .. } => assert_eq!(field, "b"),
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}
