//! The recording engine's output: where frames go (MP4, GIF or MOV through ffmpeg, or PNG files,
//! never a truncated file under the final name) and progress on stderr. What each frame shows
//! comes from `play`, as in the window. No command line here: `molfocus record`
//! (`crate::cli::record`) drives it.

use crate::pixels::matte::over_srgb8;
use crate::render::capture::save_png;
use image::RgbaImage;
use std::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::time::{Duration, Instant};

/// Where frames go.
pub enum Sink {
    /// Numbered PNG files.
    Png {
        /// The file name with its frame-number pattern (`frames/%05d.png`).
        pattern: String,
    },
    /// MP4, GIF or QuickTime (ProRes 4444), encoded by an ffmpeg process fed raw frames over a
    /// pipe.
    Ffmpeg {
        /// Whether the format holds alpha (ProRes 4444); MP4 and GIF frames with any are
        /// composited over black first.
        alpha: bool,
        /// The ffmpeg process.
        child: Child,
        /// Its input (closed to end the movie).
        stdin: Option<ChildStdin>,
        /// Where ffmpeg writes until the movie is complete.
        partial: PathBuf,
        /// The final name.
        output: PathBuf,
    },
}

fn png_name(pattern: &str, frame: usize) -> Result<String, String> {
    let start = pattern.find('%').ok_or("a PNG output needs a frame-number pattern such as frames/%05d.png")?;
    let rest = &pattern[start + 1..];
    let end = rest.find('d').ok_or("the frame-number pattern must be %d or %0Nd (e.g. %05d)")?;
    let spec = &rest[..end];
    let width: usize = if spec.is_empty() { 0 } else { spec.trim_start_matches('0').parse().unwrap_or(0) };
    if !spec.chars().all(|c| c.is_ascii_digit()) || rest[end + 1..].contains('%') {
        return Err("the frame-number pattern must be %d or %0Nd (e.g. %05d), once".into());
    }
    Ok(format!("{}{frame:0width$}{}", &pattern[..start], &rest[end + 1..]))
}

impl Sink {
    /// Opens the output for frames of this size: PNG files, or ffmpeg for MP4, GIF and MOV
    /// (ProRes 4444 with alpha, the format video editors take; checked before anything is
    /// rendered).
    pub fn open(output: &str, width: u32, height: u32, fps: f32) -> Result<Sink, Box<dyn Error>> {
        let lower = output.to_ascii_lowercase();
        let format = if lower.ends_with(".mp4") {
            "mp4"
        } else if lower.ends_with(".mov") {
            "mov"
        } else if lower.ends_with(".gif") {
            "gif"
        } else if lower.ends_with(".png") {
            let first = png_name(output, 0)?;
            let dir = Path::new(&first).parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            if !dir.is_dir() {
                return Err(format!("{output}: the folder {} does not exist", dir.display()).into());
            }
            return Ok(Sink::Png { pattern: output.to_string() });
        } else {
            return Err(format!("{output}: write .mp4, .mov, .gif or a PNG pattern such as frames/%05d.png").into());
        };
        if format == "mp4" && (width % 2 == 1 || height % 2 == 1) {
            return Err(
                format!("{output}: H.264 (yuv420p) needs an even width and height, not {width}x{height}").into()
            );
        }
        let found = Command::new("ffmpeg").arg("-version").stdout(Stdio::null()).stderr(Stdio::null()).status();
        if !found.is_ok_and(|s| s.success()) {
            return Err(format!(
                "{output}: {} output needs the ffmpeg program, which is not on PATH (Debian: apt-get install ffmpeg); \
                 or write PNG frames with -o frames/%05d.png",
                format.to_uppercase()
            )
            .into());
        }
        let output_path = PathBuf::from(output);
        let partial = PathBuf::from(format!("{output}.partial"));
        // Fail now, not after rendering, if the place cannot be written.
        std::fs::File::create(&partial).map_err(|e| format!("{output}: cannot write here: {e}"))?;
        let mut command = Command::new("ffmpeg");
        command.args(["-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba"]);
        command.args(["-s", &format!("{width}x{height}"), "-r", &fps.to_string(), "-i", "-"]);
        match format {
            "mp4" => command.args(["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18", "-movflags", "+faststart"]),
            "mov" => command.args(["-c:v", "prores_ks", "-profile:v", "4444", "-pix_fmt", "yuva444p10le"]),
            _ => command.args(["-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse"]),
        };
        command.args(["-f", format]).arg(&partial).stdin(Stdio::piped()).stdout(Stdio::null());
        let mut child = command.spawn().map_err(|e| format!("cannot start ffmpeg: {e}"))?;
        let stdin = child.stdin.take();
        Ok(Sink::Ffmpeg { alpha: format == "mov", child, stdin, partial, output: output_path })
    }

    /// Writes frame `frame` (global movie frame number).
    pub fn write(&mut self, frame: usize, image: &RgbaImage) -> Result<(), Box<dyn Error>> {
        match self {
            Sink::Png { pattern } => save_png(image, Path::new(&png_name(pattern, frame)?)),
            Sink::Ffmpeg { stdin, alpha, .. } => {
                let pipe = stdin.as_mut().ok_or("ffmpeg's input is closed")?;
                let flat;
                let bytes = match *alpha || image.pixels().all(|p| p[3] == 255) {
                    true => image.as_raw(),
                    false => {
                        flat = over_srgb8(image.as_raw(), [0; 3]);
                        &flat
                    }
                };
                pipe.write_all(bytes).map_err(|e| format!("ffmpeg stopped taking frames: {e}").into())
            }
        }
    }

    /// Whether the frames keep their alpha (PNG frames, ProRes 4444); MP4 and GIF are opaque.
    pub fn keeps_alpha(&self) -> bool {
        match self {
            Sink::Png { .. } => true,
            Sink::Ffmpeg { alpha, .. } => *alpha,
        }
    }

    /// Completes the file under its final name.
    pub fn finish(mut self) -> Result<(), Box<dyn Error>> {
        if let Sink::Ffmpeg { child, stdin, partial, output, .. } = &mut self {
            drop(stdin.take());
            let status = child.wait()?;
            if !status.success() {
                return Err(format!("ffmpeg failed ({status}) writing {}", output.display()).into());
            }
            std::fs::rename(&*partial, &*output).map_err(|e| format!("{}: {e}", output.display()))?;
        }
        Ok(())
    }

    /// Gives up: nothing stays under the final name.
    pub fn abandon(self) {
        if let Sink::Ffmpeg { mut child, stdin, partial, .. } = self {
            drop(stdin);
            let _ = child.kill();
            let _ = child.wait();
            let _ = std::fs::remove_file(partial);
        }
    }
}

/// Progress of a recording on stderr: a bar on a terminal, a line every few seconds in a log.
pub struct Progress {
    /// Frames to record.
    pub total: usize,
    /// Frames recorded.
    pub done: usize,
    /// When recording started.
    pub start: Instant,
    /// Whether stderr is a terminal.
    pub terminal: bool,
    /// When the last log line was written.
    pub last_line: Instant,
}

impl Progress {
    /// Counts one recorded frame and reports.
    pub fn tick(&mut self) {
        self.done += 1;
        let elapsed = self.start.elapsed().as_secs_f64();
        let rate = self.done as f64 / elapsed.max(1e-6);
        let eta = (self.total - self.done) as f64 / rate.max(1e-6);
        let filled = 30 * self.done / self.total.max(1);
        let line = format!(
            "[{}{}] {}/{} frames  {rate:.2} frames/s  ETA {eta:.0} s",
            "=".repeat(filled),
            " ".repeat(30 - filled),
            self.done,
            self.total
        );
        if self.terminal {
            eprint!("\r{line}");
            if self.done == self.total {
                eprintln!();
            }
        } else if self.done == self.total || self.last_line.elapsed() > Duration::from_secs(5) {
            eprintln!("{line}");
            self.last_line = Instant::now();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_patterns() {
        assert_eq!(png_name("out/%05d.png", 42).unwrap(), "out/00042.png");
        assert_eq!(png_name("f%d.png", 7).unwrap(), "f7.png");
        assert!(png_name("frame.png", 1).is_err());
        assert!(png_name("f%x.png", 1).is_err());
    }
}
