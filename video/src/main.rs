//! `render-trajectory`: a video of an MJCF arm replaying a trajectory CSV the project writes
//! (`fosmc reproduce`'s or `arm-experiment`'s `trajectories/<method>.csv`, fmpy's result of the FMU pair).
//!
//! ```text
//! render-trajectory --mjcf ARM.xml --csv TRAJ.csv [--csv ...] [--out DIR] [--name NAME] [--label TEXT]
//!                   [--fps 30] [--width 640] [--height 480] [--camera NAME] [--all-trials]
//!                   [--no-reference] [--no-gif]
//! ```
//!
//! Writes `DIR/<name>.mp4`, `DIR/<name>.gif` and `DIR/<name>.frames.csv` per CSV (`<name>`: the CSV's
//! stem unless `--name`), and prints one line per video: frames, length, render time, sizes.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use fosmc_video::{render_video, FrameOptions, Trials, VideoOptions};

#[derive(Parser)]
#[command(
    name = "render-trajectory",
    version,
    about = "Render an arm's trajectory CSV on its MJCF into an MP4 (H.264) and a GIF preview, offscreen"
)]
struct Cli {
    /// The arm's MJCF (the model the trajectory was simulated on).
    #[arg(long, value_name = "FILE")]
    mjcf: PathBuf,
    /// Trajectory CSV file(s): one video each.
    #[arg(long, value_name = "FILE", required = true)]
    csv: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "results/videos")]
    out: PathBuf,
    /// The files' name (one CSV only; default: the CSV's stem).
    #[arg(long)]
    name: Option<String>,
    /// The caption's method (default: the files' name).
    #[arg(long)]
    label: Option<String>,
    /// Frames per second (the video runs in real time).
    #[arg(long, default_value_t = 30)]
    fps: u32,
    #[arg(long, default_value_t = 640)]
    width: u32,
    #[arg(long, default_value_t = 480)]
    height: u32,
    /// One of the MJCF's cameras by name (default: a free camera framing the arm's reach).
    #[arg(long)]
    camera: Option<String>,
    /// Every trial of the file, not only the first and the last.
    #[arg(long)]
    all_trials: bool,
    /// Leave the reference (the ghost arm at q_d) out.
    #[arg(long)]
    no_reference: bool,
    /// Skip the GIF preview.
    #[arg(long)]
    no_gif: bool,
}

fn size(path: &std::path::Path) -> String {
    std::fs::metadata(path).map(|m| format!("{:.0} kB", m.len() as f64 / 1e3)).unwrap_or_else(|_| "?".into())
}

/// A command line `render-trajectory` cannot follow, or the video it could not make.
#[derive(Debug, thiserror::Error)]
enum CliError {
    #[error("--name with {files} CSV files: expected one file (each video is named after its CSV otherwise)")]
    NameWithManyFiles { files: usize },
    #[error("--csv {}: not a file name", path.display())]
    NotAFileName { path: std::path::PathBuf },
    #[error(transparent)]
    Video(#[from] fosmc_video::VideoError),
}

fn run(cli: &Cli) -> Result<(), CliError> {
    if cli.name.is_some() && cli.csv.len() > 1 {
        return Err(CliError::NameWithManyFiles { files: cli.csv.len() });
    }
    for csv in &cli.csv {
        let name = match &cli.name {
            Some(n) => n.clone(),
            None => csv
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .ok_or_else(|| CliError::NotAFileName { path: csv.clone() })?,
        };
        let options = VideoOptions {
            frame: FrameOptions {
                width: cli.width,
                height: cli.height,
                camera: cli.camera.clone(),
                ghost: !cli.no_reference,
            },
            fps: cli.fps,
            trials: if cli.all_trials { Trials::All } else { Trials::FirstAndLast },
            label: cli.label.clone().unwrap_or_else(|| name.clone()),
            gif: !cli.no_gif,
            ..VideoOptions::default()
        };
        let r = render_video(&cli.mjcf, csv, &cli.out, &name, &options)?;
        println!(
            "wrote {} ({} frames, {:.2} s of video, rendered and encoded in {:.2} s, {}){}",
            r.mp4.display(),
            r.frames,
            r.seconds,
            r.render_seconds,
            size(&r.mp4),
            r.gif
                .as_ref()
                .map(|g| format!(" and {} ({:.2} s, {})", g.display(), r.gif_seconds, size(g)))
                .unwrap_or_default()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("render-trajectory: {e}");
            ExitCode::FAILURE
        }
    }
}
