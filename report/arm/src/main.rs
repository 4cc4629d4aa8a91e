//! `arm-experiment`: the six methods on an MJCF arm, natively (the n-joint controller with MuJoCo's
//! inverse dynamics as nominal model, against MuJoCo's `mj_step` of the arm), into `metrics.csv`,
//! `tables.md`, `figures/*.png` and `trajectories/<method>.csv`.
//!
//! ```text
//! arm-experiment [--config FILE.toml] [--mjcf ARM.xml] [--nominal NOMINAL.xml] [--method ismc,rism,...]
//!                [--trials N] [--model-scale RHO] [--disturbance-amplitude F] [--joints a,b,c] [--out DIR]
//!                [--print-max-e] [--no-figures] [--no-trajectories] [--video] [--camera NAME]
//! ```
//!
//! Flags override the file. **Exit status**: 0 when every method finished its trials, 2 when one or more
//! diverged (a non-finite torque or state, or a MuJoCo instability: the report is written all the same,
//! and names them with trial, time, joint and reason), 1 on an error (nothing run or written). `--print-max-e` prints, instead of writing files, the worst joint's max|e| of
//! every trial of the (first) method, one per line, in full precision (the FMU tests compare with it).
//!
//! `--video` renders each method's first and last trial from its trajectory file into
//! `videos/<method>.mp4` and `.gif` (see docs/video.md).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use fosmc_arm::flags::ArmFlags;
use fosmc_arm::{write_outputs, OutputOptions};
use fosmc_mujoco::experiment::{run, ArmExperimentConfig};

#[derive(Parser)]
#[command(
    name = "arm-experiment",
    version,
    about = "The six methods on an n-joint MJCF arm (MuJoCo): tables, metrics, figures, trajectories"
)]
struct Cli {
    #[command(flatten)]
    arm: ArmFlags,
    /// Trials per method.
    #[arg(long, value_name = "N")]
    trials: Option<usize>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "results/arm")]
    out: PathBuf,
    /// Print the worst joint's max|e| of every trial of the first method (full precision), write nothing.
    #[arg(long)]
    print_max_e: bool,
    /// Skip the PNG figures.
    #[arg(long)]
    no_figures: bool,
    /// Skip the per-sample trajectory CSV files.
    #[arg(long)]
    no_trajectories: bool,
    /// Render each method's first and last trial into videos/METHOD.mp4 and .gif (from the trajectory files).
    #[arg(long)]
    video: bool,
    /// The MJCF camera the videos are shot from (default: a free camera framing the arm's reach).
    #[arg(long, value_name = "NAME", requires = "video")]
    camera: Option<String>,
}

impl Cli {
    fn config(&self) -> Result<ArmExperimentConfig, String> {
        let mut config = self.arm.config()?;
        if let Some(t) = self.trials {
            config.trials = t;
        }
        Ok(config)
    }
}

/// Whether a method diverged (the exit status says so).
struct Diverged(bool);

fn run_cli(cli: &Cli) -> Result<Diverged, String> {
    let config = cli.config()?;
    if cli.video && cli.no_trajectories {
        return Err(
            "--video with --no-trajectories: the videos are rendered from the trajectory files; drop one of the two"
                .into(),
        );
    }
    let start = Instant::now();
    let cmp = run(&config)?;
    let diverged = Diverged(cmp.runs.iter().any(|r| r.diverged.is_some()));
    if cli.print_max_e {
        if let Some(r) = cmp.runs.first() {
            for v in r.worst(|m| m.max_abs_e) {
                println!("{v:?}");
            }
            if let Some(d) = &r.diverged {
                eprintln!("arm-experiment: {}: {}", r.method, fosmc_arm::tables::divergence_text(d));
            }
        }
        return Ok(diverged);
    }
    match &cmp.arm.rest_keyframe {
        Some(k) => println!("rest pose: the MJCF's keyframe `{k}` (the arm and its scene start there, the default reference swings about it)"),
        None => println!("rest pose: the MJCF's qpos0 (no keyframe applied)"),
    }
    if let Some(fit) = cmp.arm.reference_fit.describe() {
        println!("{fit}");
    }
    for driver in &cmp.arm.mocap_drivers {
        println!(
            "{driver} switched off for torque control: it would hold the arm at the mocap body, against the controller"
        );
    }
    // The values each method ran with (sized to the arm, unless `--no-sizing`), also in tables.md.
    for r in &cmp.runs {
        if let Some(sized) = &r.sized {
            println!("{}", sized.table(&cmp.arm.names()));
        }
    }
    let ran = start.elapsed().as_secs_f64();
    let options = OutputOptions { figures: !cli.no_figures, trajectories: !cli.no_trajectories };
    let written = write_outputs(&cmp, &cli.out, options)?;
    for path in &written {
        println!("wrote {}", path.display());
    }
    println!(
        "{} methods × {} trials on `{}` ({} joints: {}): {ran:.1} s, files {:.1} s",
        cmp.runs.len(),
        config.trials,
        cmp.arm.model_name,
        cmp.arm.dof(),
        cmp.arm.names().join(", "),
        start.elapsed().as_secs_f64() - ran
    );
    if cli.video {
        let options = fosmc_video::VideoOptions {
            frame: fosmc_video::FrameOptions { camera: cli.camera.clone(), ..Default::default() },
            ..Default::default()
        };
        for r in &cmp.runs {
            let name = r.method.to_string();
            let csv = cli.out.join("trajectories").join(format!("{name}.csv"));
            let v = fosmc_video::render_video(
                &config.mjcf,
                &csv,
                &cli.out.join("videos"),
                &name,
                &fosmc_video::VideoOptions { label: name.clone(), ..options.clone() },
            )
            .map_err(|e| e.to_string())?;
            println!(
                "wrote {} ({} frames, {:.1} s) and {}",
                v.mp4.display(),
                v.frames,
                v.render_seconds,
                v.gif.map(|g| g.display().to_string()).unwrap_or_default()
            );
        }
    }
    let limit = |j: usize| cmp.config.controller.torque_limit.get(j).copied().filter(|l| l.is_finite());
    let limits: Vec<String> = cmp
        .arm
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            format!(
                "{} {}",
                joint.name,
                limit(j).map_or("none".to_string(), |l| format!("±{}", fosmc_arm::tables::number(l)))
            )
        })
        .collect();
    println!("  torque limits: {}", limits.join(", "));
    for r in &cmp.runs {
        let last = r.worst(|m| m.max_abs_e).last().map_or("-".to_string(), |e| format!("{e:.3e} rad"));
        let contacts = r.contacts.iter().map(|c| c.steps).sum::<u64>();
        let status =
            r.diverged.as_ref().map_or(String::new(), |d| format!("; {}", fosmc_arm::tables::divergence_text(d)));
        println!("  {}: worst joint's max|e| in the last trial finished {last}; {contacts} mj_steps with a contact of the arm{status}", r.method);
        if contacts > 0 {
            println!("    contacts: {}", fosmc_arm::tables::contact_text(&r.contacts));
        }
    }
    if let Some(p) = &cmp.reference_point {
        let last = p.worst(|m| m.max_abs_e).last().map_or("-".to_string(), |e| format!("{e:.3e} rad"));
        let status =
            p.diverged.as_ref().map_or(String::new(), |d| format!("; {}", fosmc_arm::tables::divergence_text(d)));
        println!("  reference point (computed-torque PD, ω_n = {} rad/s): worst joint's max|e| in the last trial finished {last}{status}", p.natural_frequency);
    }
    Ok(diverged)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run_cli(&cli) {
        Ok(Diverged(false)) => ExitCode::SUCCESS,
        Ok(Diverged(true)) => {
            eprintln!("arm-experiment: one or more methods diverged (see above and tables.md)");
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("arm-experiment: {e}");
            ExitCode::FAILURE
        }
    }
}
