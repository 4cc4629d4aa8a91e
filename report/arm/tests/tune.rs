//! `tune` on the planar three-link gallery arm: the grid it searches, the winner it picks, and the file it
//! writes, which `arm-experiment` runs back to the very numbers the search measured.

use std::path::{Path, PathBuf};

use fosmc::controller::sizing::bandwidth_cap;
use fosmc::Method;
use fosmc_arm::tune::{best, candidates, scaled, search, to_toml, tuned_config, Candidate};
use fosmc_mujoco::experiment::{run, ArmExperimentConfig};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn three_link(methods: Vec<Method>, trials: usize) -> ArmExperimentConfig {
    let mut config = ArmExperimentConfig::from_toml_file(&repo().join("models/three_link_arm.toml")).unwrap();
    config.mjcf = repo().join(&config.mjcf);
    ArmExperimentConfig {
        methods,
        trials,
        controller: fosmc::ArmControllerConfig { trial_length: 1.0, ..config.controller.clone() },
        ..config
    }
}

#[test]
fn scales_the_gains_along_their_two_directions() {
    let base = fosmc::ArmControllerConfig::for_joints(Method::Rfismsc, 3);
    let s = scaled(&base, Candidate { bandwidth: 2.0, torque: 0.5 });
    assert_eq!(s.c, vec![80.0; 3]);
    assert_eq!((s.k, s.lambda), (2.0 * base.k, 2.0 * base.lambda));
    assert_eq!((s.gamma, s.adaptation_gain), (0.5 * base.gamma, 0.5 * base.adaptation_gain));
    assert_eq!((s.beta, s.learning_gain, s.rbf_width), (base.beta, base.learning_gain, base.rbf_width));
    // At 1 ms every scale keeps c and k below the cap (314 rad/s); at 10 ms (31.4 rad/s) only the
    // smaller ones do, and the configured gains (scale 1) are tried all the same.
    assert_eq!(candidates(&base).len(), 12);
    let slow = fosmc::ArmControllerConfig { sample_time: 0.01, ..base };
    let kept = candidates(&slow);
    let scales: Vec<f64> = kept.iter().filter(|c| c.torque == 1.0).map(|c| c.bandwidth).collect();
    assert_eq!(scales, [0.25, 0.5, 1.0], "{kept:?}");
    let cap = bandwidth_cap(slow.sample_time);
    assert!(kept.iter().all(|c| c.bandwidth == 1.0 || slow.k.max(slow.c[0]) * c.bandwidth <= cap), "{kept:?}");
    assert!(kept.iter().any(|c| c.bandwidth == 1.0));
}

/// The winner is the admissible candidate with the lowest last-trial error, and its file, run by
/// `arm-experiment`'s experiment, gives that error again to the bit (the same configuration, the same run).
#[test]
fn the_written_file_reproduces_the_winner() {
    let config = three_link(vec![Method::Ismc], 2);
    let outcomes = search(&config, 0, &|_, _, _| {}).unwrap();
    assert_eq!(outcomes.len(), 12);
    let winners = best(&outcomes);
    assert_eq!(winners.len(), 1);
    let w = winners[0];
    assert!(w.admissible());
    for o in outcomes.iter().filter(|o| o.admissible()) {
        assert!(w.last_max_abs_e <= o.last_max_abs_e);
    }
    let text = to_toml(&tuned_config(&config, w), w, config.trials).unwrap();
    assert!(text.contains(&format!("{} trials, the search's run to the bit", config.trials)), "{text}");
    // A file keeping the user's other number of trials says how to rerun the search's run.
    let ten = to_toml(&ArmExperimentConfig { trials: 10, ..tuned_config(&config, w) }, w, config.trials).unwrap();
    assert!(ten.contains(&format!("10 trials; add `--trials {}` for the search's run", config.trials)), "{ten}");
    let path = tempfile_path("ismc.toml");
    std::fs::write(&path, &text).unwrap();
    let back = ArmExperimentConfig::from_toml_file(&path).unwrap();
    let cmp = run(&back).unwrap();
    let worst = cmp.runs[0].worst(|m| m.max_abs_e);
    assert_eq!((worst[0], worst[1]), (w.first_max_abs_e, w.last_max_abs_e));
}

fn tempfile_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fosmc-tune-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}
