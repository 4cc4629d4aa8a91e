//! `arm-experiment`'s report on the planar three-link gallery arm (2 trials of every method): the tables and
//! metrics as before, and the figures as valid PNGs of the grid's size that show the methods' series, the
//! trajectory files with one column per joint and quantity; the command's flags, and its refusals.

use std::path::{Path, PathBuf};
use std::process::Command;

use fosmc::Method;
use fosmc_arm::tables::tables_md;
use fosmc_arm::{write_outputs, OutputOptions};
use fosmc_mujoco::experiment::{run, ArmComparison, ArmExperimentConfig};
use fosmc_report::arm::trajectory_header;
use fosmc_report::arm_figures::{size, FIRST_TRIAL_COLOR};
use fosmc_report::figures::method_color;

const TRIALS: usize = 2;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn three_link() -> ArmComparison {
    let mut config = ArmExperimentConfig::from_toml_file(&repo().join("models/three_link_arm.toml")).unwrap();
    config.mjcf = repo().join(&config.mjcf);
    config.trials = TRIALS;
    run(&config).unwrap()
}

/// Width, height and RGB pixels of a PNG (8-bit RGB, as plotters writes).
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap_or_else(|e| panic!("{}: not a PNG: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Rgb, png::BitDepth::Eight), "{}", path.display());
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn the_report_writes_tables_metrics_figures_and_trajectories() {
    let cmp = three_link();
    let out = tempfile::tempdir().unwrap();
    let written = write_outputs(&cmp, out.path(), OutputOptions::default()).unwrap();
    let joints = cmp.arm.names();
    assert_eq!(joints, ["shoulder", "elbow", "wrist"]);

    let metrics = std::fs::read_to_string(out.path().join("metrics.csv")).unwrap();
    assert_eq!(metrics.lines().count(), 1 + 6 * TRIALS * 3);
    assert!(metrics.lines().nth(1).unwrap().starts_with("ismc,1,shoulder,"), "{metrics}");
    let tables = std::fs::read_to_string(out.path().join("tables.md")).unwrap();
    assert!(
        tables.contains("## Table 1 analog") && tables.contains("| method | shoulder | elbow | wrist |"),
        "{tables}"
    );
    // Hinges only: the units of a hinge.
    assert!(tables.contains("(max / min) [rad]\n") && !tables.contains("slide joints"), "{tables}");

    let mut figures = vec!["position.png".to_string(), "error.png".into()];
    figures.extend(Method::ALL.iter().map(|m| format!("error_{m}.png")));
    figures.extend(
        [
            "torque_ismc_rism.png",
            "torque_fism_rfism.png",
            "torque_fismsc_rfismsc.png",
            "max_abs_e.png",
            "max_abs_de.png",
        ]
        .map(String::from),
    );
    for name in &figures {
        let path = out.path().join("figures").join(name);
        assert!(written.contains(&path), "{name} not among the files written");
        let (w, h, rgb) = decode(&path);
        assert_eq!((w, h), size(3), "{name}");
        let pixels: Vec<&[u8]> = rgb.chunks_exact(3).collect();
        let white = pixels.iter().filter(|p| p == &&[255, 255, 255]).count();
        assert!(white < pixels.len() * 97 / 100, "{name}: {white} of {} pixels white", pixels.len());
        let colors: Vec<[u8; 3]> =
            Method::ALL.iter().map(|m| method_color(*m)).chain([FIRST_TRIAL_COLOR]).map(|c| [c.0, c.1, c.2]).collect();
        let series = pixels.iter().filter(|p| colors.iter().any(|c| p == &c)).count();
        assert!(series > 3 * 500, "{name}: only {series} pixels of the series colours");
    }

    let header = trajectory_header(&joints);
    assert_eq!(header.len(), 2 + 9 * 3);
    assert_eq!(header[2..5], ["q_shoulder", "q_elbow", "q_wrist"]);
    for m in Method::ALL {
        let path = out.path().join("trajectories").join(format!("{m}.csv"));
        assert!(written.contains(&path));
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), header.join(","));
        let rows: Vec<&str> = lines.collect();
        let samples = cmp.runs[0].trials[0].t.len();
        assert_eq!(rows.len(), TRIALS * samples, "{m}");
        // The last row: trial 2's last sample, the wrist's torque as in the run.
        let last: Vec<&str> = rows[rows.len() - 1].split(',').collect();
        assert_eq!(last.len(), header.len());
        let run = cmp.runs.iter().find(|r| r.method == m).unwrap();
        let u_wrist: f64 = last[header.iter().position(|h| h == "u_wrist").unwrap()].parse().unwrap();
        assert_eq!(u_wrist, run.trials[1].u[2][samples - 1], "{m}");
        assert_eq!(last[0], "2");
    }
    // tables.md, metrics.csv, the figures, a trajectory file and a configuration file per method.
    assert_eq!(written.len(), 2 + figures.len() + 6 + 6);
}

fn arm_experiment(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_arm-experiment")).current_dir(repo()).args(args).output().unwrap()
}

#[test]
fn the_command_writes_what_its_flags_ask_and_names_bad_values() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_str().unwrap();
    let o = arm_experiment(&[
        "--config",
        "models/three_link_arm.toml",
        "--method",
        "ismc,rfismsc",
        "--trials",
        "1",
        "--out",
        dir,
        "--no-figures",
        "--no-trajectories",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files: Vec<String> =
        std::fs::read_dir(out.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    files.sort();
    assert_eq!(files, ["configs", "metrics.csv", "tables.md"]);
    assert_eq!(std::fs::read_to_string(out.path().join("metrics.csv")).unwrap().lines().count(), 1 + 2 * 3);

    // --print-max-e: one worst-joint max|e| per trial, nothing written.
    let o = arm_experiment(&[
        "--config",
        "models/three_link_arm.toml",
        "--method",
        "ismc",
        "--trials",
        "2",
        "--print-max-e",
        "--out",
        &format!("{dir}/none"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let values: Vec<f64> =
        String::from_utf8(o.stdout).unwrap().split_whitespace().map(|v| v.parse().unwrap()).collect();
    assert!(values.len() == 2 && values.iter().all(|v| v.is_finite() && *v > 0.0), "{values:?}");
    assert!(!out.path().join("none").exists());

    for (args, expected) in [
        (&["--trials", "abc"][..], &["--trials", "abc"][..]),
        (&["--method", "ismc,pid"], &["pid"]),
        (&["--model-scale", "-1", "--trials", "1"], &["model_scale", "-1"]),
        (&["--trials", "0"], &["trials", "0"]),
        (&["--mjcf", "models/missing.xml"], &["models/missing.xml"]),
        (&["--bogus"], &["--bogus"]),
    ] {
        let o = arm_experiment(&[args, &["--out", dir]].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} accepted");
        for part in expected {
            assert!(err.contains(part), "{args:?}: `{part}` not in {err}");
        }
    }
}

/// The gallery's TOML experiments (models/*.toml) load, fit their arms (references inside the joint
/// ranges) and run: one trial of ismc each, tracking to within 0.2 rad, and their tables name every joint.
#[test]
fn gallery_experiments_run() {
    for name in ["three_link_arm.toml", "six_joint_arm.toml"] {
        let mut config = ArmExperimentConfig::from_toml_file(&repo().join("models").join(name)).unwrap();
        config.mjcf = repo().join(&config.mjcf);
        config.trials = 1;
        config.methods = vec![Method::Ismc];
        let cmp = run(&config).unwrap();
        let worst = cmp.runs[0].worst(|m| m.max_abs_e)[0];
        assert!(worst < 0.2, "{name}: max|e| {worst}");
        let tables = tables_md(&cmp);
        for joint in cmp.arm.names() {
            assert!(tables.contains(joint), "{name}: {joint} in the tables");
        }
    }
}

/// A divergence is a result: a pulse of 1e12 N·m makes MuJoCo's controls (and accelerations) blow past
/// its bound of 1e10, so every method stops in its first trial, near the pulse's centre (3 s) — and each
/// is recorded on its own (the run goes on to the next), the report is written with the trial, time,
/// joint and MuJoCo's text, and the exit status is 2.
#[test]
fn a_diverged_method_is_a_result() {
    let out = tempfile::tempdir().unwrap();
    let mjcf = repo().join("models/three_link_arm.xml");
    let o = arm_experiment(&[
        "--mjcf",
        mjcf.to_str().unwrap(),
        "--trials",
        "2",
        "--disturbance-amplitude",
        "1e12",
        "--no-figures",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stdout}\n{stderr}");
    assert!(stderr.contains("one or more methods diverged"), "{stderr}");
    let tables = std::fs::read_to_string(out.path().join("tables.md")).unwrap();
    let section = tables.split("## Divergence").nth(1).unwrap().split("\n## ").next().unwrap();
    for m in Method::ALL {
        let line = section
            .lines()
            .find(|l| l.starts_with(&format!("- **{}**", m.paper_name())))
            .unwrap_or_else(|| panic!("{m}: {section}"));
        assert!(line.contains("diverged in trial 1 at t = ") && line.contains("MuJoCo warning"), "{line}");
        // The pulse's rising flank: the velocity it builds passes MuJoCo's bound of 1e10 at 2.46 s (measured),
        // long after the loop ran fine and before the centre.
        let t: f64 = line.split("at t = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        assert!((2.0..=3.0).contains(&t), "{line}");
        assert!(line.contains("(joint `"), "the joint of MuJoCo's DOF is named: {line}");
        assert!(stdout.contains(&format!("  {m}: ")), "{stdout}");
    }
    // The claims are judged on the methods that finished: none here.
    assert!(out.path().join("metrics.csv").exists());
}

/// A light arm (two links of 50 g) on the library's default gains unsized (`--no-sizing`: the paper's
/// values as they are, sized for the paper's arm; sized to this arm none diverges): at the time
/// of writing rism, rfism and rfismsc diverge on it (their robust terms, in N·m, are violent for 1e-3 kg·m²)
/// while ismc, fism and fismsc finish. Whichever diverge, the others run to their last trial, each diverged
/// one is named in tables.md with its trial, time, joint and MuJoCo's text, the claims are judged on the
/// methods that finished, and the exit status is 2.
#[test]
fn one_method_diverging_leaves_the_others_running() {
    let out = tempfile::tempdir().unwrap();
    let mjcf = out.path().join("light.xml");
    std::fs::write(
        &mjcf,
        r#"<mujoco model="light"><option timestep="0.002"/><worldbody>
        <body name="l1"><joint name="j1" axis="0 1 0" damping="0.01"/><inertial pos="0.1 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
        <body name="l2" pos="0.2 0 0"><joint name="j2" axis="0 1 0" damping="0.01"/><inertial pos="0.1 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
        </body></body></worldbody></mujoco>"#,
    )
    .unwrap();
    let dir = out.path().join("report");
    let o = arm_experiment(&[
        "--mjcf",
        mjcf.to_str().unwrap(),
        "--no-sizing",
        "--trials",
        "3",
        "--disturbance-amplitude",
        "0",
        "--no-figures",
        "--no-trajectories",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let tables = std::fs::read_to_string(dir.join("tables.md")).unwrap();
    let section = tables.split("## Divergence").nth(1).unwrap().split("\n## ").next().unwrap();
    let diverged: Vec<Method> = Method::ALL
        .into_iter()
        .filter(|m| section.contains(&format!("- **{}**: diverged in trial", m.paper_name())))
        .collect();
    println!("diverged: {diverged:?}");
    assert!(!diverged.is_empty() && diverged.len() < Method::ALL.len(), "{section}");
    assert_eq!(o.status.code(), Some(2), "{stdout}");
    let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    for m in Method::ALL {
        let rows = metrics.lines().filter(|l| l.starts_with(&format!("{m},"))).count();
        if diverged.contains(&m) {
            assert!(rows < 3 * 2, "{m}: {rows} rows");
            let line = section.lines().find(|l| l.starts_with(&format!("- **{}**", m.paper_name()))).unwrap();
            assert!(line.contains("(joint `j1`)") || line.contains("(joint `j2`)"), "{line}");
        } else {
            assert_eq!(rows, 3 * 2, "{m} finished its 3 trials of 2 joints");
            assert!(!section.contains(&format!("**{}**", m.paper_name())), "{section}");
        }
    }
}

/// Each method's `configs/<method>.toml` (the gains sized to the arm, the reference fitted to the limits,
/// the pulse per joint, `size_gains = false`) runs the method again to the bit: the file is the run.
#[test]
fn the_written_configuration_reruns_the_method() {
    let mut config = ArmExperimentConfig::from_toml_file(&repo().join("models/three_link_arm.toml")).unwrap();
    config.mjcf = repo().join(&config.mjcf);
    config.trials = TRIALS;
    config.methods = vec![Method::Rfismsc, Method::Fism];
    config.controller.reference.joints.clear();
    let cmp = run(&config).unwrap();
    assert!(cmp.runs.iter().all(|r| r.sized.is_some()));
    let out = tempfile::tempdir().unwrap();
    write_outputs(&cmp, out.path(), OutputOptions { figures: false, trajectories: false }).unwrap();
    let tables = std::fs::read_to_string(out.path().join("tables.md")).unwrap();
    assert!(tables.contains("## Gains sized to the arm") && tables.contains("## Reference point"), "{tables}");
    for r in &cmp.runs {
        let again =
            run(&ArmExperimentConfig::from_toml_file(&out.path().join("configs").join(format!("{}.toml", r.method)))
                .unwrap())
            .unwrap();
        assert!(!again.config.size_gains);
        let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        assert_eq!(bits(again.runs[0].worst(|m| m.max_abs_e)), bits(r.worst(|m| m.max_abs_e)), "{}", r.method);
    }
}

/// At a slow sample rate (20 ms) the reference point's bandwidth comes down to 0.25 / dt = 12.5 rad/s
/// instead of the PD refusing 50 rad/s, and the run goes on.
#[test]
fn the_reference_point_fits_a_slow_sample_rate() {
    let out = tempfile::tempdir().unwrap();
    let mjcf = out.path().join("slow.xml");
    std::fs::write(
        &mjcf,
        r#"<mujoco model="slow"><option timestep="0.02"/><worldbody>
        <body name="l1"><joint name="j1" axis="0 1 0" damping="0.01"/><inertial pos="0.1 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
        </body></worldbody></mujoco>"#,
    )
    .unwrap();
    let config = ArmExperimentConfig { mjcf, trials: 1, methods: vec![Method::Ismc], ..ArmExperimentConfig::default() };
    let cmp = run(&config).unwrap();
    let point = cmp.reference_point.expect("a sine reference has a reference point");
    assert_eq!(point.natural_frequency, 12.5);
    assert_eq!(point.trials.len(), 1);
}

/// A pulse per joint of the wrong length, or not a finite amplitude, is refused by its key.
#[test]
fn a_bad_pulse_per_joint_is_refused_by_name() {
    let mut config = ArmExperimentConfig::from_toml_file(&repo().join("models/three_link_arm.toml")).unwrap();
    config.mjcf = repo().join(&config.mjcf);
    for (amplitudes, expected) in [
        (vec![1.0, 2.0], "`disturbance_per_joint`: 2 entries"),
        (vec![1.0, f64::NAN, 1.0], "`disturbance_per_joint[1]`: NaN"),
    ] {
        let e = run(&ArmExperimentConfig { disturbance_per_joint: amplitudes, ..config.clone() }).unwrap_err();
        let typed = matches!(&e, fosmc_mujoco::MujocoError::InvalidValue { field, .. } if field.starts_with("disturbance_per_joint"));
        assert!(typed, "{e:?}");
        assert!(e.to_string().contains(expected), "{e}");
    }
}

#[test]
fn an_arm_with_a_slide_gives_the_slides_units_too() {
    // A hinge and a slide (a gripper's finger): every header with a hinge's unit gives the slide's too.
    let dir = tempfile::tempdir().unwrap();
    let mjcf = dir.path().join("hinge_and_slide.xml");
    std::fs::write(
        &mjcf,
        r#"<mujoco model="hinge_and_slide"><option gravity="0 0 0"/><worldbody>
             <body><joint name="turn" axis="0 0 1"/><geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/>
               <body pos="0.3 0 0"><joint name="finger" type="slide" axis="1 0 0" range="-0.05 0.05"/>
                 <geom type="box" size="0.02 0.02 0.02" mass="0.1"/></body></body></worldbody>
           <actuator><motor joint="turn" ctrlrange="-5 5"/><motor joint="finger" ctrlrange="-2 2"/></actuator></mujoco>"#,
    )
    .unwrap();
    let config = ArmExperimentConfig { mjcf, trials: 1, methods: vec![Method::Ismc], ..Default::default() };
    let tables = tables_md(&run(&config).unwrap());
    for header in [
        "(max / min) [rad; m for the slide joints]",
        "(max / min) [rad/s; m/s for the slide joints]",
        "last trial [N·m/s; N/s for the slide joints]",
        "RMSE(e) per trial [rad; m for the slide joints]",
        "Torque limits [N·m; N for the slide joints]",
    ] {
        assert!(tables.contains(header), "{header} missing from\n{tables}");
    }
}
