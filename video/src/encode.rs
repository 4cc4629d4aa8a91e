//! Encoding by Debian's `ffmpeg`: raw RGB frames on its standard input → H.264 (libx264, yuv420p, the
//! index up front with `+faststart`, so a browser plays the file while it loads), and the GIF preview
//! with a palette of its own, both fed the same frames.

use std::io::Write;
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};

/// Why ffmpeg could not encode a video.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EncodeError {
    #[error("ffmpeg was not found on PATH: install Debian's ffmpeg (`make video-deps`)")]
    Missing,
    #[error("cannot start ffmpeg: {0}")]
    Start(std::io::Error),
    #[error("a frame of {got} bytes, expected {expected}")]
    FrameSize { got: usize, expected: usize },
    #[error("the encoder is finished")]
    Finished,
    #[error("waiting for ffmpeg: {0}")]
    Wait(std::io::Error),
    /// ffmpeg stopped or exited with an error; its own message.
    #[error("ffmpeg failed encoding {what}: {message}")]
    Failed { what: &'static str, message: String },
}

/// An ffmpeg process encoding the frames written to it: an MP4, or a GIF preview.
pub struct Encoder {
    child: Child,
    stdin: Option<ChildStdin>,
    frame_bytes: usize,
    frames: usize,
    what: &'static str,
}

/// ffmpeg reading `width` × `height` RGB frames at `fps` from its standard input.
fn raw_input(width: u32, height: u32, fps: u32) -> Command {
    let mut c = Command::new("ffmpeg");
    c.args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"]).args([
        "-video_size",
        &format!("{width}x{height}"),
        "-framerate",
        &fps.to_string(),
        "-i",
        "pipe:0",
    ]);
    c
}

impl Encoder {
    /// Start ffmpeg writing the MP4 `path` (H.264) from `width` × `height` RGB frames at `fps`.
    pub fn mp4(path: &Path, width: u32, height: u32, fps: u32) -> Result<Encoder, EncodeError> {
        let mut c = raw_input(width, height, fps);
        c.args([
            "-c:v",
            "libx264",
            "-preset",
            "medium",
            "-crf",
            "23",
            "-pix_fmt",
            "yuv420p",
            "-movflags",
            "+faststart",
        ])
        .arg(path);
        Encoder::spawn(c, width, height, "H.264")
    }

    /// Start ffmpeg writing the GIF preview `path` from the same frames: `gif_fps` frames a second,
    /// `gif_width` pixels wide (height in proportion), one 64-colour palette for the whole clip. Fed the
    /// rendered frames rather than the MP4's decoded ones, whose static backdrop the encoding noise
    /// changes a little every frame (the GIF then stores every pixel of every frame again).
    pub fn gif(
        path: &Path,
        width: u32,
        height: u32,
        fps: u32,
        gif_width: u32,
        gif_fps: u32,
    ) -> Result<Encoder, EncodeError> {
        let filter = format!(
            "fps={gif_fps},scale={gif_width}:-2:flags=lanczos,split[a][b];[a]palettegen=max_colors=64:stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4:diff_mode=rectangle"
        );
        let mut c = raw_input(width, height, fps);
        c.args(["-vf", &filter, "-loop", "0"]).arg(path);
        Encoder::spawn(c, width, height, "the GIF")
    }

    fn spawn(mut c: Command, width: u32, height: u32, what: &'static str) -> Result<Encoder, EncodeError> {
        let mut child = c.stdin(Stdio::piped()).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                EncodeError::Missing
            } else {
                EncodeError::Start(e)
            }
        })?;
        let stdin = child.stdin.take();
        Ok(Encoder { child, stdin, frame_bytes: 3 * (width * height) as usize, frames: 0, what })
    }

    /// Hand ffmpeg one frame (RGB rows from the top).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), EncodeError> {
        if rgb.len() != self.frame_bytes {
            return Err(EncodeError::FrameSize { got: rgb.len(), expected: self.frame_bytes });
        }
        let stdin = self.stdin.as_mut().ok_or(EncodeError::Finished)?;
        if stdin.write_all(rgb).is_err() {
            // ffmpeg stopped reading: its own message says why.
            return Err(self.failure());
        }
        self.frames += 1;
        Ok(())
    }

    /// Close the input and wait for the file; the number of frames written.
    pub fn finish(mut self) -> Result<usize, EncodeError> {
        drop(self.stdin.take());
        let status = self.child.wait().map_err(EncodeError::Wait)?;
        if !status.success() {
            return Err(self.failure());
        }
        Ok(self.frames)
    }

    fn failure(&mut self) -> EncodeError {
        drop(self.stdin.take());
        let _ = self.child.wait();
        let mut text = String::new();
        if let Some(mut err) = self.child.stderr.take() {
            let _ = std::io::Read::read_to_string(&mut err, &mut text);
        }
        EncodeError::Failed { what: self.what, message: text.trim().to_owned() }
    }
}
