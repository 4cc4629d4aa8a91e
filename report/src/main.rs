//! `fosmc`: reproduce the paper's comparison, or simulate one method.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};
use fosmc::{Error, Experiment, FractionalMethod, Method, Result};
use fosmc_report::{self as report, OutputOptions, ReproduceConfig};
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Parser)]
#[command(
    name = "fosmc",
    version,
    about = "RBF-network fractional-order iterative sliding-mode control of a two-link arm"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's comparison (six methods × trials, plus the unit step) and write tables, CSV and figures.
    Reproduce {
        #[command(flatten)]
        settings: Settings,
        /// Output directory.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Skip the PNG figures.
        #[arg(long)]
        no_figures: bool,
        /// Skip the per-sample trajectory CSV files.
        #[arg(long)]
        no_trajectories: bool,
        /// Render each method's first and last trial on models/two_link_arm.xml into videos/METHOD.mp4
        /// and .gif (runs `render-trajectory`, crate fosmc-video; see docs/video.md).
        #[arg(long)]
        video: bool,
        /// The MJCF camera the videos are shot from (default: a free camera framing the arm's reach).
        #[arg(long, value_name = "NAME", requires = "video")]
        camera: Option<String>,
    },
    /// Run one method's tracking experiment (or its step test) and write its trajectory CSV.
    Simulate {
        #[command(flatten)]
        settings: Settings,
        /// Run the unit-step test instead of the tracking experiment.
        #[arg(long)]
        step: bool,
        /// Output CSV file (columns as in the README).
        #[arg(long, default_value = "results/simulate.csv")]
        out: PathBuf,
        /// Write every N-th sample of each trial (samples 0, N, 2N, ...); 1 = every sample.
        #[arg(long, default_value_t = 1)]
        decimate: usize,
    },
    /// Run a parameter sweep (methods × grid and/or random points) into DIR: runs.csv, summary.md, maps/.
    /// Rerunning the same command resumes an interrupted sweep.
    Sweep(SweepArgs),
}

/// Arguments of `fosmc sweep`.
#[derive(Args)]
struct SweepArgs {
    /// Sweep spec (TOML: methods, `[base]`, `[axes]`, `[random]`; see README).
    #[arg(long)]
    config: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "results/sweep")]
    out: PathBuf,
    /// Worker threads, each running whole runs sequentially (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Print run ID's complete configuration as a `reproduce` TOML file, and exit.
    #[arg(long, value_name = "ID")]
    show_run: Option<usize>,
    /// Print every run (id, method, axis values) as CSV, and exit.
    #[arg(long)]
    list: bool,
    /// Skip the PNG robustness maps.
    #[arg(long)]
    no_maps: bool,
}

/// Overrides of the SPEC defaults: a TOML file first, then these flags.
#[derive(Args)]
struct Settings {
    /// TOML file with any field of the configuration (see README).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Methods to run, comma-separated (ismc, rism, fism, rfism, fismsc, rfismsc); `simulate` takes one.
    #[arg(long, value_delimiter = ',')]
    method: Vec<String>,
    /// Number of tracking trials.
    #[arg(long)]
    trials: Option<usize>,
    /// Fractional order β, 0 < β < 1.
    #[arg(long)]
    beta: Option<f64>,
    /// Nominal model scale ρ (1 = exact model).
    #[arg(long)]
    model_scale: Option<f64>,
    /// Reaching-law gain k.
    #[arg(long)]
    k: Option<f64>,
    /// Reaching-law gain λ.
    #[arg(long)]
    lambda: Option<f64>,
    /// Learning gain L [1/s].
    #[arg(long)]
    learning_gain: Option<f64>,
    /// Boundary layer φ (0 = pure sign).
    #[arg(long)]
    boundary_layer: Option<f64>,
    /// Fractional operator: grunwald_letnikov, short_memory, caputo, oustaloup, fast_grunwald_letnikov.
    #[arg(long)]
    fractional_method: Option<String>,
    /// Trial length T \[s\].
    #[arg(long)]
    trial_length: Option<f64>,
}

impl Settings {
    fn resolve(&self) -> Result<ReproduceConfig> {
        let mut cfg = match &self.config {
            Some(path) => ReproduceConfig::from_toml_file(path)?,
            None => ReproduceConfig::default(),
        };
        if !self.method.is_empty() {
            cfg.methods = self.method.iter().map(|m| Method::from_name(m.trim())).collect::<Result<_>>()?;
        }
        fn apply<T: Copy>(field: &mut T, flag: Option<T>) {
            if let Some(v) = flag {
                *field = v;
            }
        }
        apply(&mut cfg.trials, self.trials);
        let c = &mut cfg.controller;
        apply(&mut c.beta, self.beta);
        apply(&mut c.model_scale, self.model_scale);
        apply(&mut c.k, self.k);
        apply(&mut c.lambda, self.lambda);
        apply(&mut c.learning_gain, self.learning_gain);
        apply(&mut c.boundary_layer, self.boundary_layer);
        apply(&mut c.trial_length, self.trial_length);
        if let Some(name) = &self.fractional_method {
            c.fractional.method = FractionalMethod::from_name("fractional_method", name)?;
        }
        cfg.validate()?;
        Ok(cfg)
    }
}

fn progress_bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar
}

fn sweep(args: SweepArgs) -> Result<()> {
    use report::sweep::{self, SweepOptions, SweepSpec};
    let spec = SweepSpec::from_toml_file(&args.config)?;
    let columns = spec.columns();
    if let Some(id) = args.show_run {
        let run = spec
            .run(id)
            .ok_or_else(|| Error::invalid("show-run", id, format!("a run id in 0..{}", spec.run_count())))?;
        print!("{}", run.reproduce_toml(&columns));
        return Ok(());
    }
    if args.list {
        let head: Vec<String> = columns.iter().map(|c| sweep::cell(&toml::Value::String(c.clone()))).collect();
        println!("run,method{}", head.iter().map(|c| format!(",{c}")).collect::<String>());
        for p in 0..spec.run_count() {
            let (method, point) = spec.method_and_point(p).expect("in range");
            let values: String = spec.point_values(point).iter().map(|v| format!(",{}", sweep::cell(v))).collect();
            println!("{p},{method}{values}");
        }
        return Ok(());
    }
    let start = Instant::now();
    let bar = ProgressBar::new(spec.run_count() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs  {per_sec}  ETA {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let first = std::sync::Once::new();
    let progress = |done: usize, _total: usize| {
        bar.set_position(done as u64);
        first.call_once(|| bar.reset_eta());
    };
    let options = SweepOptions { threads: args.threads.unwrap_or(0), maps: !args.no_maps };
    let result = sweep::run_sweep(&spec, &args.out, options, &progress)?;
    bar.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let rate = if secs > 0.0 { result.computed as f64 / secs } else { 0.0 };
    eprintln!(
        "{} runs ({} computed, {} already done) in {secs:.3} s ({rate:.2} runs/s on {} threads); wrote {} files into {}",
        result.outcomes.len(),
        result.computed,
        result.outcomes.len() - result.computed,
        sweep::thread_count(options.threads),
        result.written.len(),
        args.out.display()
    );
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Sweep(args) => sweep(args),
        Command::Reproduce { settings, out, no_figures, no_trajectories, video, camera } => {
            let cfg = settings.resolve()?;
            if video && no_trajectories {
                return Err(Error::invalid(
                    "--video",
                    "with --no-trajectories",
                    "the trajectory files: the videos are rendered from them",
                ));
            }
            let start = Instant::now();
            let bar = progress_bar(2 * cfg.methods.len() as u64);
            bar.set_message("experiments");
            let tick = || bar.inc(1);
            let options = OutputOptions { figures: !no_figures, trajectories: !no_trajectories };
            // The experiments (the bar counts them), then every file in one pool.
            let cmp = report::reproduce(&cfg, &out, options, &tick)?;
            bar.finish_and_clear();
            for r in &cmp.results {
                eprintln!("{}", report::tables::summary_line(r));
            }
            for v in report::verdict::all(&cmp) {
                eprintln!("{}: {} — {}", v.claim, v.outcome.word(), v.summary);
            }
            eprintln!("wrote {} in {:.3} s", out.join("tables.md").display(), start.elapsed().as_secs_f64());
            if video {
                let csvs: Vec<PathBuf> =
                    cfg.methods.iter().map(|m| out.join("trajectories").join(format!("{m}.csv"))).collect();
                render_videos(&csvs, &out.join("videos"), camera.as_deref())?;
            }
            // The process ends here: its ~50 MB of trajectories go back to the system with it, rather than
            // being freed piece by piece first (3–8 ms measured, after the work is done).
            std::mem::forget(cmp);
            Ok(())
        }
        Command::Simulate { settings, step, out, decimate } => {
            if decimate == 0 {
                return Err(Error::invalid(
                    "--decimate",
                    decimate,
                    "an integer >= 1 (write every N-th sample; 1 = all)",
                ));
            }
            let cfg = settings.resolve()?;
            let method = match cfg.methods.as_slice() {
                [m] => *m,
                _ if settings.method.is_empty() => Method::Rfismsc,
                _ => {
                    return Err(Error::invalid("method", settings.method.join(","), "exactly one method for simulate"))
                }
            };
            let experiment = if step { cfg.step_test(method) } else { cfg.tracking(method) };
            let result = Experiment::run(&experiment)?;
            if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)?;
            }
            report::csv::write_trajectories_every(&out, &result.trials, decimate)?;
            eprintln!("wrote {} ({} trials of {})", out.display(), result.trials.len(), method);
            Ok(())
        }
    }
}

/// The videos of `fosmc reproduce --video`: `render-trajectory` (beside this executable, else on PATH)
/// on the paper's arm, `models/two_link_arm.xml`. A separate process, so that this command links no
/// MuJoCo and no GL, and a run without `--video` costs what it did.
fn render_videos(csvs: &[PathBuf], out: &std::path::Path, camera: Option<&str>) -> Result<()> {
    let beside = std::env::current_exe().ok().map(|e| e.with_file_name("render-trajectory")).filter(|p| p.is_file());
    let program = beside.unwrap_or_else(|| PathBuf::from("render-trajectory"));
    let in_tree = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/two_link_arm.xml"));
    let mjcf =
        [PathBuf::from("models/two_link_arm.xml"), in_tree].into_iter().find(|p| p.is_file()).ok_or_else(|| {
            Error::invalid(
                "--video",
                "models/two_link_arm.xml",
                "the paper's arm's MJCF in the working directory or the source tree",
            )
        })?;
    let mut command = std::process::Command::new(&program);
    command.arg("--mjcf").arg(&mjcf).arg("--out").arg(out);
    for csv in csvs {
        command.arg("--csv").arg(csv);
    }
    if let Some(c) = camera {
        command.args(["--camera", c]);
    }
    let status = command.status().map_err(|e| {
        Error::Io(format!(
            "--video runs {} ({e}): build it with `cargo build --release -p fosmc-video` (`make video-deps` installs Mesa's EGL and ffmpeg)",
            program.display()
        ))
    })?;
    if !status.success() {
        return Err(Error::Io(format!("{} failed ({status}); its message is above", program.display())));
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
