//! Parameter sweeps: expansion, ids and generators; rejection of bad specs with the library's messages;
//! a sweep point against `reproduce`; thread-count independence; divergence; kill-and-resume.
//! Runs are kept short (1–2 trials of 0.5–1 s) so the file takes a few seconds.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use fosmc::{Error, Method};
use fosmc_report::sweep::{run_sweep, SweepOptions, SweepSpec};
use fosmc_report::{self as report, ReproduceConfig};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fosmc-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const SMALL: &str = r#"
methods = ["ismc", "rfismsc"]
[base]
trials = 2
[base.controller]
trial_length = 0.5
[axes]
"controller.beta" = [0.6, 0.8]
"controller.model_scale" = { linspace = [0.8, 1.0, 3] }
"#;

fn sweep(spec: &SweepSpec, out: &Path, threads: usize) -> String {
    run_sweep(spec, out, SweepOptions { threads, maps: false }, &|_, _| {}).unwrap();
    std::fs::read_to_string(out.join("runs.csv")).unwrap()
}

#[test]
fn grid_expansion_counts_ids_columns_and_generators() {
    let spec = SweepSpec::from_toml_str(
        "methods = [\"fism\", \"ismc\"]\n[axes]\n\"controller.k\" = [10, 20]\n\"controller.model_scale\" = { linspace = [0.6, 1.0, 5] }\n\"plant.disturbance.amplitude\" = { logspace = [1, 3, 3] }\n\"trials\" = [1, 2.0]\n",
    )
    .unwrap();
    assert_eq!(spec.columns(), ["controller.k", "controller.model_scale", "plant.disturbance.amplitude", "trials"]);
    assert_eq!((spec.grid_points(), spec.points(), spec.run_count()), (2 * 5 * 3 * 2, 60, 120));
    // Integers for a float field become floats; an integral float for an integer field an integer.
    assert_eq!(spec.axes[0].values, [toml::Value::Float(10.0), toml::Value::Float(20.0)]);
    assert_eq!(spec.axes[3].values, [toml::Value::Integer(1), toml::Value::Integer(2)]);
    let lin: Vec<f64> = spec.axes[1].values.iter().map(|v| v.as_float().unwrap()).collect();
    // numpy's linspace: a + (b - a)·i/(n - 1), the last value exactly b.
    assert_eq!(lin, (0..5).map(|i| if i == 4 { 1.0 } else { 0.6 + 0.4 * i as f64 / 4.0 }).collect::<Vec<_>>());
    let log: Vec<f64> = spec.axes[2].values.iter().map(|v| v.as_float().unwrap()).collect();
    assert_eq!(log, [10.0, 100.0, 1000.0]);
    // id = method · points + point, last axis fastest.
    let run = spec.run(60 + 2 * 15 + 3 * 6 + 2 * 2 + 1).unwrap();
    assert_eq!(run.method, Method::Ismc);
    assert_eq!(run.config.methods, vec![Method::Ismc]);
    assert_eq!(run.config.controller.k, 20.0);
    assert_eq!(run.config.controller.model_scale, 0.6 + 0.4 * 3.0 / 4.0);
    assert_eq!(run.config.plant.disturbance.amplitude, 1000.0);
    assert_eq!(run.config.trials, 2);
    assert!(spec.run(120).is_none());
    // The canonical form parses back to the same spec.
    let again = SweepSpec::from_toml_str(&spec.canonical_toml()).unwrap();
    assert_eq!(again, spec);
    assert_eq!(again.canonical_toml(), spec.canonical_toml());
}

#[test]
fn methods_default_to_all_six_and_no_axes_is_one_point() {
    let spec = SweepSpec::from_toml_str("[base]\ntrials = 1\n").unwrap();
    assert_eq!(spec.methods, Method::ALL.to_vec());
    assert_eq!((spec.points(), spec.run_count()), (1, 6));
}

#[test]
fn random_samples_are_seeded_in_range_and_latin_hypercube_stratified() {
    let text = "methods = [\"ismc\"]\n[axes]\n\"controller.beta\" = [0.5, 0.7]\n[random]\nn = 8\nseed = 3\nsampling = \"latin_hypercube\"\n[random.axes]\n\"controller.k\" = [10, 90]\n\"controller.adaptation_gain\" = { loguniform = [10, 1000] }\n";
    let spec = SweepSpec::from_toml_str(text).unwrap();
    assert_eq!(spec.columns(), ["controller.beta", "controller.k", "controller.adaptation_gain"]);
    assert_eq!((spec.points(), spec.run_count()), (16, 16));
    assert_eq!(spec, SweepSpec::from_toml_str(text).unwrap());
    // Random samples are innermost: points 0..8 are beta = 0.5, the same samples repeat for 0.7.
    let ks: Vec<f64> = (0..8).map(|p| spec.run(p).unwrap().config.controller.k).collect();
    let ks2: Vec<f64> = (8..16).map(|p| spec.run(p).unwrap().config.controller.k).collect();
    assert_eq!(ks, ks2);
    let mut strata: Vec<usize> = ks.iter().map(|k| ((k - 10.0) / 80.0 * 8.0).floor() as usize).collect();
    strata.sort_unstable();
    assert_eq!(strata, (0..8).collect::<Vec<_>>());
    let mut log_strata: Vec<usize> = (0..8)
        .map(|p| ((spec.run(p).unwrap().config.controller.adaptation_gain.log10() - 1.0) / 2.0 * 8.0).floor() as usize)
        .collect();
    log_strata.sort_unstable();
    assert_eq!(log_strata, (0..8).collect::<Vec<_>>());
    let other = SweepSpec::from_toml_str(&text.replace("seed = 3", "seed = 4")).unwrap();
    assert_ne!(other.run(0).unwrap().config.controller.k, ks[0]);
}

fn rejected(text: &str) -> String {
    SweepSpec::from_toml_str(text).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn bad_specs_are_rejected_naming_path_value_and_range() {
    // Out of range: the library's message, on the axis path.
    let lib = ReproduceConfig::from_toml_str("[controller]\nbeta = 1.5\n").unwrap_err();
    let Error::InvalidParameter { expected, .. } = &lib else { panic!("{lib:?}") };
    let m = rejected("[axes]\n\"controller.beta\" = [0.5, 1.5]\n");
    assert_eq!(m, format!("invalid value for `controller.beta`: 1.5 (expected {expected})"));
    // A generator reaching out of range.
    let m = rejected("[axes]\n\"controller.model_scale\" = { linspace = [0.0, 1.0, 3] }\n");
    assert!(m.contains("`controller.model_scale`: 0") && m.contains("> 0"), "{m}");
    // Unknown paths name the path and what exists there.
    let m = rejected("[axes]\n\"controller.betta\" = [0.5]\n");
    assert!(m.contains("controller.betta") && m.contains("beta") && m.contains("model_scale"), "{m}");
    let m = rejected("[axes]\n\"plantx.k\" = [0.5]\n");
    assert!(m.contains("plantx.k") && m.contains("controller"), "{m}");
    // Empty axes and malformed generators.
    let m = rejected("[axes]\n\"controller.k\" = []\n");
    assert!(m.contains("controller.k") && m.contains("at least one value"), "{m}");
    let m = rejected("[axes]\n\"controller.k\" = { linspace = [1, 2, 0] }\n");
    assert!(m.contains("linspace") && m.contains("integer >= 1"), "{m}");
    let m = rejected("[axes]\n\"controller.k\" = { range = [1, 2] }\n");
    assert!(m.contains("controller.k") && m.contains("linspace"), "{m}");
    // Type mismatches and reserved paths.
    let m = rejected("[axes]\n\"trials\" = [1.5]\n");
    assert!(m.contains("`trials`: 1.5") && m.contains("integer"), "{m}");
    let m = rejected("[axes]\n\"controller.k\" = [\"fast\"]\n");
    assert!(m.contains("controller.k") && m.contains("fast") && m.contains("float"), "{m}");
    let m = rejected("[axes]\n\"controller.method\" = [\"ismc\"]\n");
    assert!(m.contains("controller.method") && m.contains("methods"), "{m}");
    // Random ranges.
    let m = rejected("[random]\nn = 4\n[random.axes]\n\"controller.k\" = [5, 1]\n");
    assert!(m.contains("random.axes.\"controller.k\"") && m.contains("lo < hi"), "{m}");
    let m = rejected("[random]\nn = 4\n[random.axes]\n\"controller.beta\" = [0.5, 1.2]\n");
    assert!(m.contains("`controller.beta`: 1.2"), "{m}");
    let m = rejected("[random]\nn = 4\n[random.axes]\n\"trials\" = [1, 3]\n");
    assert!(m.contains("trials") && m.contains("float field"), "{m}");
    // Base and method names as reproduce reports them; unknown top-level keys.
    assert!(rejected("methods = [\"pid\"]\n").contains("pid"));
    assert!(rejected("[base.controller]\nbetta = 0.5\n").contains("betta"));
    assert!(rejected("[axis]\n").contains("axis"));
    // A combination that only fails together is reported with the whole point.
    let m = rejected("[axes]\n\"controller.sample_time\" = [0.001, 0.1]\n\"controller.trial_length\" = [0.05, 1.0]\n");
    assert!(
        m.contains("controller.sample_time = 0.1")
            && m.contains("controller.trial_length = 0.05")
            && m.contains("trial_length"),
        "{m}"
    );
}

#[test]
fn a_sweep_point_equals_reproduce_to_the_last_bit() {
    let spec = SweepSpec::from_toml_str(SMALL).unwrap();
    let out = scratch("point");
    let runs = sweep(&spec, &out, 0);
    for id in [4, 6 + 1] {
        let run = spec.run(id).unwrap();
        let cfg = ReproduceConfig::from_toml_str(&run.reproduce_toml(&spec.columns())).unwrap();
        let cmp = report::Comparison::run(&cfg, &|| {}).unwrap();
        let metrics = out.join(format!("metrics-{id}.csv"));
        report::csv::write_metrics(&metrics, &cmp).unwrap();
        // metrics.csv: method,trial,joint,<5 metrics>; runs.csv: run,method,<2 axes>,trial,joint,<5 metrics>,diverged_at.
        let expected: Vec<String> =
            std::fs::read_to_string(&metrics).unwrap().lines().skip(1).map(String::from).collect();
        let got: Vec<String> = runs
            .lines()
            .filter(|l| l.starts_with(&format!("{id},")))
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                assert_eq!(c[11], "", "no divergence");
                [&c[1..2], &c[4..11]].concat().join(",")
            })
            .collect();
        assert_eq!(got, expected, "run {id}");
        assert_eq!(got.len(), 4);
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let spec = SweepSpec::from_toml_str(SMALL).unwrap();
    let one = sweep(&spec, &scratch("t1"), 1);
    let two = sweep(&spec, &scratch("t2"), 2);
    assert_eq!(one, two);
    assert_eq!(one.lines().count(), 1 + 12 * 2 * 2);
    assert!(one.starts_with("run,method,controller.beta,controller.model_scale,trial,joint,max_abs_e,max_abs_de,rmse_e,tv_u,hf_rms_u,diverged_at\n"));
}

#[test]
fn a_diverged_run_is_a_row_with_empty_metrics_and_its_time() {
    let spec = SweepSpec::from_toml_str(
        "methods = [\"ismc\"]\n[base]\ntrials = 2\n[base.controller]\ntrial_length = 1.0\n[axes]\n\"controller.sample_time\" = [0.001, 0.05]\n",
    )
    .unwrap();
    let out = scratch("diverge");
    let runs = sweep(&spec, &out, 0);
    let lines: Vec<&str> = runs.lines().collect();
    assert_eq!(lines.len(), 1 + 4 + 1, "{runs}");
    let last: Vec<&str> = lines[5].split(',').collect();
    assert_eq!(&last[..5], ["1", "ismc", "0.05", "1", ""]);
    assert_eq!(last.len(), 11, "{}", lines[5]);
    assert!(last[5..10].iter().all(|c| c.is_empty()), "{}", lines[5]);
    let t: f64 = last[10].parse().unwrap();
    assert!(t > 0.0 && t < 1.0, "diverged at {t}");
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("**ismc** diverges at 1 of 2 points") && summary.contains("controller.sample_time = 0.05"),
        "{summary}"
    );
    // Rerunning a finished sweep computes nothing and leaves the file as it was.
    let again = run_sweep(&spec, &out, SweepOptions { threads: 0, maps: false }, &|_, _| {}).unwrap();
    assert_eq!(again.computed, 0);
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap(), runs);
}

#[test]
fn a_torn_last_block_is_dropped_and_rerun() {
    let spec = SweepSpec::from_toml_str(SMALL).unwrap();
    let out = scratch("torn");
    let full = sweep(&spec, &out, 0);
    // Cut the file inside the second-to-last line: the last run's block is torn, its first line kept.
    let cut = full.trim_end().rfind('\n').unwrap() - 7;
    std::fs::write(out.join("runs.csv"), &full[..cut]).unwrap();
    let again = run_sweep(&spec, &out, SweepOptions { threads: 2, maps: false }, &|_, _| {}).unwrap();
    assert_eq!(again.computed, 1);
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap(), full);
    // A torn header too.
    std::fs::write(out.join("runs.csv"), &full[..20]).unwrap();
    let again = run_sweep(&spec, &out, SweepOptions { threads: 2, maps: false }, &|_, _| {}).unwrap();
    assert_eq!(again.computed, 12);
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap(), full);
}

#[test]
fn a_different_spec_is_refused_in_the_same_directory() {
    let out = scratch("other");
    sweep(&SweepSpec::from_toml_str(SMALL).unwrap(), &out, 0);
    let other = SweepSpec::from_toml_str(&SMALL.replace("trials = 2", "trials = 1")).unwrap();
    let err = run_sweep(&other, &out, SweepOptions::default(), &|_, _| {}).unwrap_err().to_string();
    assert!(err.contains("different sweep") && err.contains("sweep.toml"), "{err}");
}

fn fosmc() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fosmc"))
}

#[test]
fn kill_9_mid_sweep_then_rerun_gives_the_uninterrupted_file() {
    let dir = scratch("kill");
    std::fs::create_dir_all(&dir).unwrap();
    let spec_path = dir.join("sweep.toml");
    // 80 runs of 3 × 1 s (~0.5 s in all): long enough to be killed part-way.
    let text = SMALL
        .replace("[0.6, 0.8]", "{ linspace = [0.3, 0.9, 8] }")
        .replace("0.8, 1.0, 3", "0.6, 1.0, 5")
        .replace("trials = 2", "trials = 3")
        .replace("0.5\n", "1.0\n");
    std::fs::write(&spec_path, text).unwrap();
    let reference = dir.join("reference");
    let status =
        fosmc().args(["sweep", "--no-maps", "--config"]).arg(&spec_path).arg("--out").arg(&reference).status().unwrap();
    assert!(status.success());
    let expected = std::fs::read_to_string(reference.join("runs.csv")).unwrap();
    let killed = dir.join("killed");
    let mut child = fosmc()
        .args(["sweep", "--no-maps", "--threads", "2", "--config"])
        .arg(&spec_path)
        .arg("--out")
        .arg(&killed)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let runs = killed.join("runs.csv");
    let start = Instant::now();
    while std::fs::read_to_string(&runs).map_or(0, |t| t.lines().count()) < 1 + 2 * 6 {
        assert!(start.elapsed() < Duration::from_secs(60), "the sweep never wrote two runs");
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let partial = std::fs::read_to_string(&runs).unwrap();
    assert!(partial.len() < expected.len(), "killed before the end");
    // And a torn write on top, as if the kill had landed inside a block.
    let last = expected.lines().last().unwrap();
    std::fs::write(&runs, format!("{partial}{}", &last[..last.len() / 2])).unwrap();
    let out =
        fosmc().args(["sweep", "--no-maps", "--config"]).arg(&spec_path).arg("--out").arg(&killed).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&runs).unwrap(), expected);
}

#[test]
fn cli_writes_maps_and_shows_a_run_as_a_reproduce_config() {
    let dir = scratch("cli");
    std::fs::create_dir_all(&dir).unwrap();
    let spec_path = dir.join("s.toml");
    std::fs::write(&spec_path, SMALL.replace("trials = 2", "trials = 1")).unwrap();
    let out = fosmc().args(["sweep", "--config"]).arg(&spec_path).arg("--out").arg(dir.join("o")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut maps: Vec<String> =
        std::fs::read_dir(dir.join("o/maps")).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    maps.sort();
    assert_eq!(
        maps,
        [
            "heatmap_ismc_controller.beta_vs_controller.model_scale.png",
            "heatmap_rfismsc_controller.beta_vs_controller.model_scale.png",
            "line_controller.beta.png",
            "line_controller.model_scale.png"
        ]
    );
    for m in &maps {
        assert!(std::fs::read(dir.join("o/maps").join(m)).unwrap().starts_with(b"\x89PNG"), "{m}");
    }
    let show = fosmc().args(["sweep", "--show-run", "7", "--config"]).arg(&spec_path).output().unwrap();
    let text = String::from_utf8(show.stdout).unwrap();
    let cfg = ReproduceConfig::from_toml_str(&text).unwrap();
    assert_eq!(
        (cfg.methods.clone(), cfg.controller.beta, cfg.controller.model_scale),
        (vec![Method::Rfismsc], 0.6, 0.9)
    );
    let bad = fosmc().args(["sweep", "--show-run", "12", "--config"]).arg(&spec_path).output().unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("0..12"));
    std::fs::write(&spec_path, "[axes]\n\"controller.beta\" = [1.5]\n").unwrap();
    let bad = fosmc().args(["sweep", "--config"]).arg(&spec_path).arg("--out").arg(dir.join("bad")).output().unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && err.contains("controller.beta") && err.contains("1.5") && err.contains("(0, 1)"),
        "{err}"
    );
    assert!(!dir.join("bad").exists(), "nothing is written for a rejected spec");
}
