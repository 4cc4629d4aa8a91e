//! # fosmc-video — the arm moving, rendered from its recorded trajectory
//!
//! A trajectory CSV the project writes ([`trajectory`]) is replayed on its MJCF: each frame sets `qpos`
//! from the recorded q and runs `mj_forward` (no dynamics are stepped, so a video never changes a number),
//! draws the reference q_d as a translucent ghost arm, and captions method, trial, time and the worst
//! joint's |e| with MuJoCo's overlay font. MuJoCo's own renderer draws offscreen in a surfaceless EGL
//! context ([`ffi`], Mesa's software rasteriser where there is no GPU); ffmpeg encodes ([`encode`]).
//!
//! [`render_video`] writes `<name>.mp4` (H.264, real time at `fps`), `<name>.gif` (a small preview)
//! and `<name>.frames.csv` (per frame: the trial, the time, the CSV data row shown and the camera, so a
//! test or a user can project any point of the model onto the frame).

pub mod encode;
pub mod ffi;
pub mod render;
pub mod trajectory;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use encode::EncodeError;
pub use ffi::GlError;
pub use render::{FrameOptions, GlCamera, RenderError, Renderer};
pub use trajectory::{read_csv, Segment, Trajectory, TrajectoryError};

/// Why a video could not be made: the option, file or stage at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VideoError {
    #[error("--fps {fps}: expected a frame rate in 1..=240")]
    Fps { fps: u32 },
    #[error("GIF preview {width} px at {fps} fps: expected an even width of at least 16 px and a frame rate in 1..={video_fps} (the video's)")]
    Gif { width: u32, fps: u32, video_fps: u32 },
    #[error("cannot create {}: {source}", path.display())]
    Create { path: PathBuf, source: std::io::Error },
    #[error("writing {}: {source}", path.display())]
    Write { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    #[error(transparent)]
    Encode(#[from] EncodeError),
}

/// Which trials of a file go into its video.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trials {
    /// The first and the last (one, if the file has one): before and after the learning.
    FirstAndLast,
    /// Every trial, in file order.
    All,
}

/// Everything a video is made with.
#[derive(Debug, Clone)]
pub struct VideoOptions {
    pub frame: FrameOptions,
    /// Frames per second of video time; the video runs in real time (one second of video per simulated second).
    pub fps: u32,
    pub trials: Trials,
    /// The caption's method (e.g. `rfismsc`); the file name's stem by default.
    pub label: String,
    /// Write the GIF preview.
    pub gif: bool,
    /// The preview's width in pixels and frame rate.
    pub gif_width: u32,
    pub gif_fps: u32,
    /// Print progress on standard error.
    pub progress: bool,
}

impl Default for VideoOptions {
    fn default() -> Self {
        VideoOptions {
            frame: FrameOptions::default(),
            fps: 30,
            trials: Trials::FirstAndLast,
            label: String::new(),
            gif: true,
            gif_width: 320,
            gif_fps: 10,
            progress: true,
        }
    }
}

/// What [`render_video`] wrote.
#[derive(Debug, Clone)]
pub struct VideoReport {
    pub mp4: PathBuf,
    pub gif: Option<PathBuf>,
    pub frames_csv: PathBuf,
    pub frames: usize,
    /// Video length \[s\] (frames / fps).
    pub seconds: f64,
    /// Wall time: drawing and encoding the MP4 (the GIF's frames handed over meanwhile) \[s\].
    pub render_seconds: f64,
    /// Wall time the GIF took after the last frame (its palette, then the file) \[s\].
    pub gif_seconds: f64,
}

/// Columns of `<name>.frames.csv`: frame (0-based), the trial shown (empty without a `trial` column), its
/// time, the CSV data row (0-based, after the header) shown, and the frame's camera ([`GlCamera`]).
pub const FRAMES_HEADER: &str = "frame,trial,t,row,pos_x,pos_y,pos_z,forward_x,forward_y,forward_z,up_x,up_y,up_z,frustum_center,frustum_bottom,frustum_top,frustum_near,orthographic";

/// The number of frames of a segment: its duration at `fps`, rounded (a 5 s trial at 30 fps: 150), at least one.
pub fn frame_count(segment: &Segment, fps: u32) -> usize {
    ((segment.duration() * f64::from(fps)).round() as usize).max(1)
}

/// Render the trajectory `csv` of the arm `mjcf` into `out_dir/<name>.mp4` (and `.gif`, `.frames.csv`).
pub fn render_video(
    mjcf: &Path,
    csv: &Path,
    out_dir: &Path,
    name: &str,
    options: &VideoOptions,
) -> Result<VideoReport, VideoError> {
    if options.fps == 0 || options.fps > 240 {
        return Err(VideoError::Fps { fps: options.fps });
    }
    if options.gif
        && (options.gif_fps == 0
            || options.gif_fps > options.fps
            || options.gif_width < 16
            || !options.gif_width.is_multiple_of(2))
    {
        return Err(VideoError::Gif { width: options.gif_width, fps: options.gif_fps, video_fps: options.fps });
    }
    let start = Instant::now();
    let mut renderer = Renderer::new(mjcf, &options.frame)?;
    let joints: Vec<String> = renderer.arm().joints.iter().map(|j| j.name.clone()).collect();
    let units: Vec<&str> = renderer.arm().joints.iter().map(|j| j.kind.units().0).collect();
    let trajectory = read_csv(csv, &joints)?;
    let last_trial = trajectory.segments.iter().filter_map(|s| s.trial).max();
    let segments: Vec<&Segment> = match options.trials {
        Trials::All => trajectory.segments.iter().collect(),
        Trials::FirstAndLast => {
            let s = &trajectory.segments;
            if s.len() > 1 {
                vec![&s[0], &s[s.len() - 1]]
            } else {
                vec![&s[0]]
            }
        }
    };
    let total: usize = segments.iter().map(|s| frame_count(s, options.fps)).sum();
    let create = |path: &Path| {
        let path = path.to_path_buf();
        move |source| VideoError::Create { path, source }
    };
    std::fs::create_dir_all(out_dir).map_err(create(out_dir))?;
    let mp4 = out_dir.join(format!("{name}.mp4"));
    let frames_csv = out_dir.join(format!("{name}.frames.csv"));
    let mut frames_file = std::io::BufWriter::new(std::fs::File::create(&frames_csv).map_err(create(&frames_csv))?);
    let io = |source: std::io::Error| VideoError::Write { path: frames_csv.clone(), source };
    writeln!(frames_file, "{FRAMES_HEADER}").map_err(io)?;
    let (w, h) = (options.frame.width, options.frame.height);
    let mut encoder = encode::Encoder::mp4(&mp4, w, h, options.fps)?;
    let gif = options.gif.then(|| out_dir.join(format!("{name}.gif")));
    let mut gif_encoder = gif
        .as_ref()
        .map(|g| encode::Encoder::gif(g, w, h, options.fps, options.gif_width, options.gif_fps))
        .transpose()?;
    let label = if options.label.is_empty() { name } else { &options.label };
    if options.progress {
        eprintln!(
            "{label}: {total} frames of {w}x{h} at {} fps from {} ({})",
            options.fps,
            csv.display(),
            renderer.gl_vendor()
        );
    }
    let mut frame = 0usize;
    for segment in &segments {
        let trial_text = match (segment.trial, last_trial) {
            (Some(k), Some(n)) => format!("{k} of {n}"),
            _ => "whole run".to_string(),
        };
        for k in 0..frame_count(segment, options.fps) {
            let tau = k as f64 / f64::from(options.fps);
            let i = segment.sample_at(tau);
            let q = &segment.q[i];
            let qd = segment.qd.as_ref().map(|v| v[i].as_slice());
            let mut names = String::from("method\ntrial\ntime");
            let mut values = format!("{}\n{trial_text}\n{:.3} s", label.to_uppercase(), segment.t[i]);
            if let Some(e) = segment.e.as_ref().map(|v| &v[i]) {
                // The worst joint at this instant: the largest |e_j|, named.
                let (j, v) = e
                    .iter()
                    .enumerate()
                    .fold((0, 0.0f64), |best, (j, v)| if v.abs() > best.1 { (j, v.abs()) } else { best });
                names.push_str("\nworst |e|");
                values.push_str(&format!("\n{v:.2e} {} ({})", units[j], joints[j]));
            }
            if qd.is_some() && options.frame.ghost {
                names.push_str("\nghost");
                values.push_str("\nreference q_d");
            }
            let rgb = renderer.draw(q, qd, Some((&names, &values)))?;
            encoder.push(rgb)?;
            if let Some(g) = gif_encoder.as_mut() {
                g.push(rgb)?;
            }
            let c = renderer.gl_camera();
            writeln!(
                frames_file,
                "{frame},{},{:?},{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
                segment.trial.map(|t| t.to_string()).unwrap_or_default(),
                segment.t[i],
                segment.rows[i],
                c.pos[0],
                c.pos[1],
                c.pos[2],
                c.forward[0],
                c.forward[1],
                c.forward[2],
                c.up[0],
                c.up[1],
                c.up[2],
                c.frustum_center,
                c.frustum_bottom,
                c.frustum_top,
                c.frustum_near,
                u8::from(c.orthographic)
            )
            .map_err(io)?;
            frame += 1;
            if options.progress && (frame.is_multiple_of(15) || frame == total) {
                eprint!("\r{label}: frame {frame}/{total} ({:.1} s)", start.elapsed().as_secs_f64());
            }
        }
    }
    frames_file.flush().map_err(io)?;
    let frames = encoder.finish()?;
    let render_seconds = start.elapsed().as_secs_f64();
    if options.progress {
        eprintln!();
    }
    // The GIF's palette is made from the whole clip, so its ffmpeg writes only once all frames are in.
    let gif_start = Instant::now();
    if let Some(g) = gif_encoder {
        g.finish()?;
    }
    Ok(VideoReport {
        mp4,
        gif,
        frames_csv,
        frames,
        seconds: frames as f64 / f64::from(options.fps),
        render_seconds,
        gif_seconds: gif_start.elapsed().as_secs_f64(),
    })
}
