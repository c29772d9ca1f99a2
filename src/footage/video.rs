//! Writing rendered frames: one PNG, numbered PNG frames, or a WebM (VP9) or MP4 (H.264)
//! video encoded by Debian's `ffmpeg`, which reads raw RGB frames on a pipe. The format
//! follows the output's file extension. Every output is written under a temporary name and
//! renamed when complete, so a failed or interrupted render leaves no half-written file.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use gaitmap_mujoco::offscreen::Frame;

#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    #[error(
        "cannot tell the format of {}: use .png (a picture, or frames with a %04d pattern), .webm or .mp4",
        .0.display()
    )]
    UnknownFormat(PathBuf),
    #[error("{} holds one picture, but this is a video of many frames: use .webm, .mp4 or a numbered pattern such as frames/%04d.png", .0.display())]
    NotAVideo(PathBuf),
    #[error("{} is a video format, but a still is one picture: use .png", .0.display())]
    NotAPicture(PathBuf),
    #[error("ffmpeg is needed to write {}: install the Debian package ffmpeg (bash scripts/setup.sh does)", .0.display())]
    NoFfmpeg(PathBuf),
    #[error("ffmpeg failed writing {}: {message}", path.display())]
    Ffmpeg { path: PathBuf, message: String },
    #[error("cannot write {}: {message}", path.display())]
    Setting { path: PathBuf, message: String },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot encode {} as PNG: {message}", path.display())]
    Png { path: PathBuf, message: String },
}

/// What an output path asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum OutputFormat {
    /// One picture.
    Png,
    /// Numbered pictures: the path with a printf-style `%d`/`%0Nd` for the frame number.
    PngFrames,
    WebM,
    Mp4,
}

impl OutputFormat {
    pub fn of(path: &Path) -> Result<OutputFormat, VideoError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("png") if frame_pattern(path).is_some() => Ok(OutputFormat::PngFrames),
            Some("png") => Ok(OutputFormat::Png),
            Some("webm") => Ok(OutputFormat::WebM),
            Some("mp4") => Ok(OutputFormat::Mp4),
            _ => Err(VideoError::UnknownFormat(path.to_path_buf())),
        }
    }

    pub(crate) fn is_video(&self) -> bool {
        matches!(self, OutputFormat::WebM | OutputFormat::Mp4)
    }
}

/// The `%d` / `%0Nd` in a file name: (prefix, digits, suffix).
fn frame_pattern(path: &Path) -> Option<(String, usize, String)> {
    let s = path.to_str()?;
    let start = s.rfind('%')?;
    let rest = &s[start + 1..];
    let end = rest.find('d')?;
    let width = &rest[..end];
    let digits = if width.is_empty() {
        0
    } else if width.starts_with('0') && width.bytes().all(|b| b.is_ascii_digit()) {
        width.parse().ok()?
    } else {
        return None;
    };
    Some((s[..start].to_string(), digits, rest[end + 1..].to_string()))
}

/// A temporary name beside `path` (host and pid in it, as in [`crate::fsutil`]).
fn temporary(path: &Path, suffix: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(
        ".{name}.tmp-{}-{}{suffix}",
        crate::provenance::host_name(),
        std::process::id()
    ))
}

/// Encodes RGB pixels as a PNG file's bytes.
pub(crate) fn png_bytes(frame: &Frame) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, frame.width, frame.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&frame.rgb)?;
    }
    Ok(out)
}

/// Writes one picture as PNG, atomically.
pub(crate) fn write_png(path: &Path, frame: &Frame) -> Result<(), VideoError> {
    match OutputFormat::of(path)? {
        OutputFormat::Png | OutputFormat::PngFrames => {}
        _ => return Err(VideoError::NotAPicture(path.to_path_buf())),
    }
    let bytes = png_bytes(frame).map_err(|e| VideoError::Png {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    crate::fsutil::write_atomically(path, &bytes).map_err(|source| VideoError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Encoder settings for a video.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VideoSettings {
    pub frames_per_s: u32,
    /// Constant-quality level for the encoder (VP9: 0–63, H.264: 0–51; lower is better).
    pub quality: Option<u32>,
}

impl VideoSettings {
    /// The encoder's limits, checked before ffmpeg starts so that a setting it would refuse
    /// gets a one-line error of ours instead of a closed pipe: VP9's quality is 0–63,
    /// H.264's 0–51, and H.264 in 4:2:0 needs an even width and height.
    fn check(&self, format: &OutputFormat, (width, height): (u32, u32)) -> Result<(), String> {
        let (codec, max_quality) = match format {
            OutputFormat::WebM => ("VP9 (.webm)", 63),
            _ => ("H.264 (.mp4)", 51),
        };
        if let Some(q) = self.quality.filter(|&q| q > max_quality) {
            return Err(format!(
                "quality {q} is outside {codec}'s 0-{max_quality} (lower is better)"
            ));
        }
        if *format == OutputFormat::Mp4 && (width % 2 == 1 || height % 2 == 1) {
            return Err(format!(
                "{codec} needs an even width and height, not {width} × {height} (or use .webm)"
            ));
        }
        if self.frames_per_s == 0 {
            return Err("0 frames per second".into());
        }
        Ok(())
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Written {
    pub path: PathBuf,
    pub frames: u64,
    pub bytes: u64,
}

enum Sink {
    Frames {
        pattern: (String, usize, String),
        written: Vec<PathBuf>,
    },
    Ffmpeg {
        child: Child,
        stdin: Option<ChildStdin>,
        stderr_file: PathBuf,
        temporary: PathBuf,
        /// The encoder's pid for the interruption's undo (0 once it is waited for, when the
        /// pid may belong to another process).
        encoder: std::sync::Arc<std::sync::atomic::AtomicI32>,
        /// Removes the temporary video and ffmpeg's log if the process is interrupted.
        _interrupt: crate::interrupt::Registered,
    },
}

/// A video being written, frame by frame. Dropped before [`VideoWriter::finish`], it
/// stops the encoder and removes what it wrote.
pub(crate) struct VideoWriter {
    path: PathBuf,
    sink: Sink,
    size: Option<(u32, u32)>,
    frames: u64,
    finished: bool,
}

impl VideoWriter {
    /// Starts writing a video (WebM, MP4 or numbered PNG frames) of `width` × `height`.
    pub fn create(
        path: &Path,
        width: u32,
        height: u32,
        settings: VideoSettings,
    ) -> Result<VideoWriter, VideoError> {
        let format = OutputFormat::of(path)?;
        let sink = match format {
            OutputFormat::Png => return Err(VideoError::NotAVideo(path.to_path_buf())),
            OutputFormat::PngFrames => {
                // Numbered frames fill a folder of their own (`frames/%04d.png`): make it.
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(|source| VideoError::Write {
                        path: dir.to_path_buf(),
                        source,
                    })?;
                }
                Sink::Frames {
                    pattern: frame_pattern(path).expect("checked by OutputFormat::of"),
                    written: Vec::new(),
                }
            }
            OutputFormat::WebM | OutputFormat::Mp4 => {
                settings
                    .check(&format, (width, height))
                    .map_err(|message| VideoError::Setting {
                        path: path.to_path_buf(),
                        message,
                    })?;
                crate::fsutil::check_replaceable(path).map_err(|source| VideoError::Write {
                    path: path.to_path_buf(),
                    source,
                })?;
                spawn_ffmpeg(path, &format, width, height, settings)?
            }
        };
        Ok(VideoWriter {
            path: path.to_path_buf(),
            sink,
            size: Some((width, height)),
            frames: 0,
            finished: false,
        })
    }

    pub fn push(&mut self, frame: &Frame) -> Result<(), VideoError> {
        if self.size != Some((frame.width, frame.height)) {
            return Err(VideoError::Ffmpeg {
                path: self.path.clone(),
                message: format!(
                    "frame {} is {} × {}, not the video's size",
                    self.frames, frame.width, frame.height
                ),
            });
        }
        match &mut self.sink {
            Sink::Frames { pattern, written } => {
                let (prefix, digits, suffix) = pattern;
                let path = PathBuf::from(format!(
                    "{prefix}{:0width$}{suffix}",
                    self.frames,
                    width = *digits
                ));
                write_png(&path, frame)?;
                written.push(path);
            }
            Sink::Ffmpeg { stdin, .. } => {
                let pipe = stdin.as_mut().expect("open until finish");
                // An encoder that has stopped closes the pipe: the write fails with EPIPE
                // instead of ending gaitmap with SIGPIPE (main restores its default).
                let written = {
                    let _quiet = PipeSignalBlocked::new();
                    pipe.write_all(&frame.rgb)
                };
                if let Err(e) = written {
                    return Err(self.ffmpeg_failed(Some(e)));
                }
            }
        }
        self.frames += 1;
        Ok(())
    }

    fn ffmpeg_failed(&mut self, cause: Option<std::io::Error>) -> VideoError {
        let message = match &mut self.sink {
            Sink::Ffmpeg {
                child,
                stdin,
                stderr_file,
                encoder,
                ..
            } => {
                drop(stdin.take());
                waited_for(encoder);
                let _ = child.wait();
                let log = std::fs::read_to_string(&*stderr_file).unwrap_or_default();
                let last = log.lines().rev().find(|l| !l.trim().is_empty());
                match (last, cause) {
                    (Some(l), _) => l.trim().to_string(),
                    (None, Some(e)) => e.to_string(),
                    (None, None) => "exited with an error".into(),
                }
            }
            Sink::Frames { .. } => "no encoder".into(),
        };
        VideoError::Ffmpeg {
            path: self.path.clone(),
            message,
        }
    }

    /// Finishes the video and moves it to its name.
    pub fn finish(mut self) -> Result<Written, VideoError> {
        let path = self.path.clone();
        let frames = self.frames;
        let bytes = match &mut self.sink {
            Sink::Frames { written, .. } => {
                let bytes = written
                    .iter()
                    .map(|p| std::fs::metadata(p).map(|m| m.len()).unwrap_or(0))
                    .sum();
                self.finished = true;
                bytes
            }
            Sink::Ffmpeg {
                child,
                stdin,
                temporary,
                encoder,
                ..
            } => {
                drop(stdin.take());
                waited_for(encoder);
                let status = child.wait().map_err(|source| VideoError::Write {
                    path: path.clone(),
                    source,
                })?;
                if !status.success() {
                    return Err(self.ffmpeg_failed(None));
                }
                std::fs::rename(&*temporary, &path).map_err(|source| VideoError::Write {
                    path: path.clone(),
                    source,
                })?;
                self.finished = true;
                std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0)
            }
        };
        Ok(Written {
            path,
            frames,
            bytes,
        })
    }
}

impl Drop for VideoWriter {
    fn drop(&mut self) {
        match &mut self.sink {
            Sink::Ffmpeg {
                child,
                stdin,
                stderr_file,
                temporary,
                encoder,
                ..
            } => {
                if !self.finished {
                    drop(stdin.take());
                    let _ = child.kill();
                    waited_for(encoder);
                    let _ = child.wait();
                    let _ = std::fs::remove_file(&*temporary);
                }
                let _ = std::fs::remove_file(&*stderr_file);
            }
            Sink::Frames { written, .. } => {
                if !self.finished {
                    for p in written.iter() {
                        let _ = std::fs::remove_file(p);
                    }
                }
            }
        }
    }
}

/// Before the encoder is waited for: its pid may then be reused, so an interruption must
/// no longer kill it.
fn waited_for(encoder: &std::sync::atomic::AtomicI32) {
    crate::interrupt::unseen(|| encoder.store(0, std::sync::atomic::Ordering::SeqCst));
}

/// Starts ffmpeg reading raw frames on stdin into a temporary file beside `path`.
fn spawn_ffmpeg(
    path: &Path,
    format: &OutputFormat,
    width: u32,
    height: u32,
    settings: VideoSettings,
) -> Result<Sink, VideoError> {
    let temporary = temporary(path, "");
    let stderr_file = self::temporary(path, ".log");
    let args = ffmpeg_args(format, (width, height), settings, &temporary);
    // On an interruption: stop the encoder first, so that it cannot create the video
    // after it was removed, then remove what it wrote.
    let (video, log) = (temporary.clone(), stderr_file.clone());
    let encoder = std::sync::Arc::new(std::sync::atomic::AtomicI32::new(0));
    let pid = std::sync::Arc::clone(&encoder);
    let (stderr, interrupt) = crate::interrupt::guard(
        || std::fs::File::create(&stderr_file),
        move || {
            let pid = pid.load(std::sync::atomic::Ordering::SeqCst);
            if pid > 0 {
                // SAFETY: kill(2) on our own child's pid, which it keeps until we wait.
                unsafe {
                    libc::kill(pid, libc::SIGKILL);
                }
            }
            let _ = std::fs::remove_file(video);
            let _ = std::fs::remove_file(log);
        },
    )
    .map_err(|source| VideoError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    let mut child = match Command::new("ffmpeg")
        .args(&args)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
    {
        Ok(c) => c,
        Err(e) => {
            let _ = std::fs::remove_file(&stderr_file);
            return Err(if e.kind() == std::io::ErrorKind::NotFound {
                VideoError::NoFfmpeg(path.to_path_buf())
            } else {
                VideoError::Write {
                    path: path.to_path_buf(),
                    source: e,
                }
            });
        }
    };
    encoder.store(
        i32::try_from(child.id()).unwrap_or(0),
        std::sync::atomic::Ordering::SeqCst,
    );
    let stdin = child.stdin.take();
    Ok(Sink::Ffmpeg {
        child,
        stdin,
        stderr_file,
        temporary,
        encoder,
        _interrupt: interrupt,
    })
}

/// SIGPIPE blocked on this thread while it lives. A write to a closed pipe then fails with
/// EPIPE; the SIGPIPE it leaves pending on the thread is taken before the mask is restored,
/// so it is never delivered.
struct PipeSignalBlocked {
    old: libc::sigset_t,
}

/// The signal set holding SIGPIPE alone.
fn sigpipe_set() -> libc::sigset_t {
    // SAFETY: sigemptyset and sigaddset fill a set owned here.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&raw mut set);
        libc::sigaddset(&raw mut set, libc::SIGPIPE);
        set
    }
}

impl PipeSignalBlocked {
    fn new() -> PipeSignalBlocked {
        let pipe = sigpipe_set();
        // SAFETY: pthread_sigmask changes only this thread's mask, from sets owned here.
        unsafe {
            let mut old: libc::sigset_t = std::mem::zeroed();
            libc::pthread_sigmask(libc::SIG_BLOCK, &raw const pipe, &raw mut old);
            PipeSignalBlocked { old }
        }
    }
}

impl Drop for PipeSignalBlocked {
    fn drop(&mut self) {
        let pipe = sigpipe_set();
        let zero = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: as in `new`; sigtimedwait with a zero timeout only takes a pending SIGPIPE.
        unsafe {
            while libc::sigtimedwait(&raw const pipe, std::ptr::null_mut(), &raw const zero)
                == libc::SIGPIPE
            {}
            libc::pthread_sigmask(libc::SIG_SETMASK, &raw const self.old, std::ptr::null_mut());
        }
    }
}

/// ffmpeg's command line: raw RGB frames on stdin, encoded as `format` into `output`.
fn ffmpeg_args(
    format: &OutputFormat,
    (width, height): (u32, u32),
    settings: VideoSettings,
    output: &Path,
) -> Vec<String> {
    let size = format!("{width}x{height}");
    let rate = settings.frames_per_s.to_string();
    let mut args: Vec<String> = [
        "-hide_banner",
        "-nostdin",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgb24",
        "-s",
        &size,
        "-r",
        &rate,
        "-i",
        "pipe:0",
        "-an",
        "-pix_fmt",
        "yuv420p",
    ]
    .iter()
    .map(std::string::ToString::to_string)
    .collect();
    args.extend(
        codec_args(format)
            .iter()
            .map(std::string::ToString::to_string),
    );
    let quality = settings.quality.unwrap_or(match format {
        OutputFormat::WebM => 36,
        _ => 23,
    });
    args.extend(["-crf".to_string(), quality.to_string()]);
    args.push(output.to_string_lossy().into_owned());
    args
}

/// The encoder and container options of a video format.
fn codec_args(format: &OutputFormat) -> &'static [&'static str] {
    match format {
        // Realtime VP9: fast on two cores, and small for a floor, a grid and a robot.
        OutputFormat::WebM => &[
            "-c:v",
            "libvpx-vp9",
            "-deadline",
            "realtime",
            "-cpu-used",
            "8",
            "-row-mt",
            "1",
            "-b:v",
            "0",
            "-f",
            "webm",
        ],
        OutputFormat::Mp4 => &[
            "-c:v",
            "libx264",
            "-preset",
            "veryfast",
            "-movflags",
            "+faststart",
            "-f",
            "mp4",
        ],
        _ => unreachable!("only videos go through ffmpeg"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_follows_the_extension() {
        let of = |s: &str| OutputFormat::of(Path::new(s));
        assert_eq!(of("a/robot.png").unwrap(), OutputFormat::Png);
        assert_eq!(of("frames/%04d.png").unwrap(), OutputFormat::PngFrames);
        assert_eq!(of("f-%d.PNG").unwrap(), OutputFormat::PngFrames);
        assert_eq!(of("gait.webm").unwrap(), OutputFormat::WebM);
        assert_eq!(of("gait.mp4").unwrap(), OutputFormat::Mp4);
        assert!(matches!(of("gait.gif"), Err(VideoError::UnknownFormat(_))));
        assert!(matches!(of("gait"), Err(VideoError::UnknownFormat(_))));
        assert_eq!(
            frame_pattern(Path::new("out/g-%05d.png")),
            Some(("out/g-".into(), 5, ".png".into()))
        );
        assert_eq!(frame_pattern(Path::new("100%.png")), None);
    }
}
