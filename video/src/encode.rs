//! Encoding by Debian's `ffmpeg`: raw RGB frames on its standard input → H.264 (libx264, yuv420p, the
//! index up front with `+faststart`, so a browser plays the file while it loads); the GIF preview from
//! the MP4 with a palette of its own.

use std::io::Write;
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};

const MISSING: &str = "ffmpeg was not found on PATH: install Debian's ffmpeg (`make video-deps`)";

/// An ffmpeg process encoding the frames written to it into an MP4.
pub struct Mp4Encoder {
    child: Child,
    stdin: Option<ChildStdin>,
    frame_bytes: usize,
    frames: usize,
}

impl Mp4Encoder {
    /// Start ffmpeg writing `path` from `width` × `height` RGB frames at `fps`.
    pub fn start(path: &Path, width: u32, height: u32, fps: u32) -> Result<Mp4Encoder, String> {
        let mut child = Command::new("ffmpeg")
            .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24"])
            .args(["-video_size", &format!("{width}x{height}"), "-framerate", &fps.to_string(), "-i", "pipe:0"])
            .args(["-c:v", "libx264", "-preset", "medium", "-crf", "23", "-pix_fmt", "yuv420p", "-movflags", "+faststart"])
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| if e.kind() == std::io::ErrorKind::NotFound { MISSING.to_string() } else { format!("cannot start ffmpeg: {e}") })?;
        let stdin = child.stdin.take();
        Ok(Mp4Encoder { child, stdin, frame_bytes: 3 * (width * height) as usize, frames: 0 })
    }

    /// Hand ffmpeg one frame (RGB rows from the top).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), String> {
        if rgb.len() != self.frame_bytes {
            return Err(format!("a frame of {} bytes, expected {}", rgb.len(), self.frame_bytes));
        }
        let stdin = self.stdin.as_mut().ok_or("the encoder is finished")?;
        if stdin.write_all(rgb).is_err() {
            // ffmpeg stopped reading: its own message says why.
            return Err(self.failure());
        }
        self.frames += 1;
        Ok(())
    }

    /// Close the input and wait for the file; the number of frames written.
    pub fn finish(mut self) -> Result<usize, String> {
        drop(self.stdin.take());
        let status = self.child.wait().map_err(|e| format!("waiting for ffmpeg: {e}"))?;
        if !status.success() {
            return Err(self.failure());
        }
        Ok(self.frames)
    }

    fn failure(&mut self) -> String {
        drop(self.stdin.take());
        let _ = self.child.wait();
        let mut text = String::new();
        if let Some(mut err) = self.child.stderr.take() {
            let _ = std::io::Read::read_to_string(&mut err, &mut text);
        }
        format!("ffmpeg failed encoding H.264: {}", text.trim())
    }
}

/// A GIF preview of `mp4`: `fps` frames a second, `width` pixels wide (height in proportion), 64 colours.
pub fn gif_preview(mp4: &Path, gif: &Path, width: u32, fps: u32) -> Result<(), String> {
    let filter = format!("fps={fps},scale={width}:-2:flags=lanczos,split[a][b];[a]palettegen=max_colors=64:stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4");
    let out = Command::new("ffmpeg")
        .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-i"])
        .arg(mp4)
        .args(["-vf", &filter, "-loop", "0"])
        .arg(gif)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| if e.kind() == std::io::ErrorKind::NotFound { MISSING.to_string() } else { format!("cannot start ffmpeg: {e}") })?;
    if !out.status.success() {
        return Err(format!("ffmpeg failed writing the GIF {}: {}", gif.display(), String::from_utf8_lossy(&out.stderr).trim()));
    }
    Ok(())
}
