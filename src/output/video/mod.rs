//! The rendered frames as an H.264 MP4, made by ffmpeg: encoded while they are drawn
//! ([`VideoStream`]), or assembled from the PNGs afterwards ([`assemble`]).

mod stream;
pub use stream::VideoStream;

use super::names::FRAME_PATTERN;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Output, Stdio};

/// How much of ffmpeg's error output a [`VideoError::Failed`] keeps.
const STDERR_TAIL_LINES: usize = 20;

#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    #[error(
        "ffmpeg was not found, so no video was made; the frames are kept in {}; to make the \
         video later, install ffmpeg and run: {command}",
        .frames_dir.display()
    )]
    Missing {
        frames_dir: PathBuf,
        command: String,
    },
    #[error(
        "could not start ffmpeg: {error}; the frames are kept in {}; to make the video \
         yourself, run: {command}",
        .frames_dir.display()
    )]
    Start {
        frames_dir: PathBuf,
        command: String,
        error: io::Error,
    },
    #[error(
        "ffmpeg failed ({status}): {stderr_tail}; the frames are kept in {}; the command was: \
         {command}",
        .frames_dir.display()
    )]
    Failed {
        frames_dir: PathBuf,
        command: String,
        status: ExitStatus,
        /// The last lines ffmpeg wrote to stderr.
        stderr_tail: String,
    },
    #[error(
        "could not move the finished video {} to {}: {error}; the video is complete under the \
         first name",
        .from.display(),
        .to.display()
    )]
    Rename {
        from: PathBuf,
        to: PathBuf,
        error: io::Error,
    },
}

/// Encode `frames_dir/frame_%05d.png` at `fps` with x264 quality `crf` into `output`,
/// through a temporary file so `output` is complete or absent.
pub fn assemble(frames_dir: &Path, fps: u32, crf: u32, output: &Path) -> Result<(), VideoError> {
    assemble_with("ffmpeg", frames_dir, fps, crf, output)
}

/// [`assemble`] running `ffmpeg_program` (a name looked up on PATH, or a path).
pub fn assemble_with(
    ffmpeg_program: &str,
    frames_dir: &Path,
    fps: u32,
    crf: u32,
    output: &Path,
) -> Result<(), VideoError> {
    let temporary = temporary_path(output);
    let run = Command::new(ffmpeg_program)
        .args(arguments(frames_dir, fps, crf, &temporary))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output();
    let remedy = Remedy {
        frames_dir,
        command: command_line(frames_dir, fps, crf, output),
    };
    remedy.judge(run, Ok(()), &temporary)?;
    finish(&temporary, output)
}

/// What an error tells the user to do: where the frames are, and the command that makes
/// the video from them.
struct Remedy<'a> {
    frames_dir: &'a Path,
    command: String,
}

impl Remedy<'_> {
    /// ffmpeg's run (`fed`: whether its input was written whole) as a [`VideoError`],
    /// removing the `temporary` video of a failed run.
    fn judge(
        self,
        run: io::Result<Output>,
        fed: io::Result<()>,
        temporary: &Path,
    ) -> Result<(), VideoError> {
        let judged = self.verdict(run, fed);
        if judged.is_err() {
            let _ = fs::remove_file(temporary);
        }
        judged
    }

    /// ffmpeg that could not be started: missing, or refused.
    fn unstarted(self, error: io::Error) -> VideoError {
        let frames_dir = self.frames_dir.to_path_buf();
        let command = self.command;
        if error.kind() == io::ErrorKind::NotFound {
            VideoError::Missing {
                frames_dir,
                command,
            }
        } else {
            VideoError::Start {
                frames_dir,
                command,
                error,
            }
        }
    }

    fn verdict(self, run: io::Result<Output>, fed: io::Result<()>) -> Result<(), VideoError> {
        let done = match run {
            Err(error) => return Err(self.unstarted(error)),
            Ok(done) => done,
        };
        if done.status.success() && fed.is_ok() {
            return Ok(());
        }
        Err(VideoError::Failed {
            frames_dir: self.frames_dir.to_path_buf(),
            command: self.command,
            status: done.status,
            stderr_tail: match fed {
                Err(e) if done.status.success() => format!("its input broke off: {e}"),
                _ => tail(&String::from_utf8_lossy(&done.stderr)),
            },
        })
    }
}

/// The finished video moved from its temporary name to `output`.
fn finish(temporary: &Path, output: &Path) -> Result<(), VideoError> {
    fs::rename(temporary, output).map_err(|error| VideoError::Rename {
        from: temporary.to_path_buf(),
        to: output.to_path_buf(),
        error,
    })
}

/// The shell command (quoted, copy-pasteable) that makes `output` from the frames.
pub fn command_line(frames_dir: &Path, fps: u32, crf: u32, output: &Path) -> String {
    std::iter::once("ffmpeg".to_string())
        .chain(arguments(frames_dir, fps, crf, output))
        .map(|word| shell_quote(&word))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `video.mp4` -> `video.tmp.mp4`: ffmpeg picks the container from the extension.
pub fn temporary_path(output: &Path) -> PathBuf {
    output.with_extension("tmp.mp4")
}

fn arguments(frames_dir: &Path, fps: u32, crf: u32, output: &Path) -> Vec<String> {
    let pattern = absolute(&frames_dir.join(FRAME_PATTERN));
    let input = [
        "-y",
        "-loglevel",
        "error",
        "-framerate",
        &fps.to_string(),
        "-i",
        &pattern,
    ];
    input
        .map(str::to_owned)
        .into_iter()
        .chain(encoding(crf, output))
        .collect()
}

/// How every video is encoded: x264 at quality `crf`, into `output`.
fn encoding(crf: u32, output: &Path) -> impl Iterator<Item = String> {
    [
        "-c:v",
        "libx264",
        // A third faster than x264's default "medium" at the same quality (crf), for a
        // larger file.
        "-preset",
        "veryfast",
        "-pix_fmt",
        "yuv420p",
        "-crf",
        &crf.to_string(),
        // x264's yuv420p needs even sizes.
        "-vf",
        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
        &absolute(output),
    ]
    .map(str::to_owned)
    .into_iter()
}

/// `path` made absolute, for ffmpeg (which may run elsewhere) and for the messages.
fn absolute(path: &Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

/// Quote `word` for a POSIX shell unless it is plainly safe.
fn shell_quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./:=%,+@".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// The last lines of ffmpeg's stderr, joined with " / " to keep the message on one line.
fn tail(stderr: &str) -> String {
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    if lines.is_empty() {
        return "no error output".to_string();
    }
    lines[lines.len().saturating_sub(STDERR_TAIL_LINES)..].join(" / ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::scratch::Scratch;
    use crate::output::OutputFolder;

    #[test]
    fn command_line_is_quoted_for_the_shell() {
        let line = command_line(Path::new("/tmp/my run/frames"), 30, 20, Path::new("/v.mp4"));
        assert_eq!(
            line,
            "ffmpeg -y -loglevel error -framerate 30 -i '/tmp/my run/frames/frame_%05d.png' \
             -c:v libx264 -preset veryfast -pix_fmt yuv420p -crf 20 -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' /v.mp4"
        );
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
        let relative = command_line(Path::new("out/frames"), 24, 18, Path::new("out/video.mp4"));
        let cwd = std::env::current_dir().unwrap();
        assert!(relative.contains(&cwd.join("out/video.mp4").display().to_string()));
    }

    #[test]
    fn frames_become_an_mp4() {
        let scratch = Scratch::new("video");
        let out = OutputFolder::prepare(scratch.path(), false).unwrap();
        // An odd size, so the pad filter matters.
        let (width, height) = (63, 35);
        for index in 0..3 {
            let rgba: Vec<u8> = (0..width * height)
                .flat_map(|p| [(p % 256) as u8, (index * 80) as u8, 128, 255])
                .collect();
            out.write_frame(index, width, height, &rgba).unwrap();
        }
        let video = out.video_path();
        assemble(&out.frames_dir(), 30, 28, &video).unwrap();
        let bytes = fs::read(&video).unwrap();
        assert!(bytes.len() > 100);
        assert_eq!(&bytes[4..8], b"ftyp", "an MP4 container");
        assert!(!temporary_path(&video).exists());
        assert_eq!(
            fs::read_dir(out.frames_dir()).unwrap().count(),
            3,
            "frames kept"
        );
    }

    #[test]
    fn missing_ffmpeg_gives_the_command_to_run_later() {
        let scratch = Scratch::new("video-missing");
        let video = scratch.path().join("video.mp4");
        let error =
            assemble_with("mps-wheel-no-such-ffmpeg", scratch.path(), 30, 20, &video).unwrap_err();
        let expected = command_line(scratch.path(), 30, 20, &video);
        match &error {
            VideoError::Missing { command, .. } => assert_eq!(command, &expected),
            other => panic!("{other}"),
        }
        let message = error.to_string();
        assert!(message.contains("ffmpeg was not found"), "{message}");
        assert!(message.contains("frames are kept"), "{message}");
        assert!(message.ends_with(&expected), "{message}");
        assert!(!video.exists());
    }

    #[test]
    fn ffmpeg_failure_reports_its_stderr_and_the_command() {
        let scratch = Scratch::new("video-fail");
        let video = scratch.path().join("video.mp4");
        let error = assemble(scratch.path(), 30, 20, &video).unwrap_err();
        match &error {
            VideoError::Failed {
                command,
                stderr_tail,
                ..
            } => {
                assert_eq!(command, &command_line(scratch.path(), 30, 20, &video));
                assert!(stderr_tail.contains("frame_%05d.png"), "{stderr_tail}");
            }
            other => panic!("{other}"),
        }
        assert!(!video.exists());
        assert!(!temporary_path(&video).exists());
    }

    #[test]
    fn tail_keeps_the_last_lines() {
        let long: String = (0..30).map(|i| format!("line {i}\n")).collect();
        let kept = tail(&long);
        assert!(kept.starts_with("line 10 / "));
        assert!(kept.ends_with("line 29"));
        assert_eq!(tail("\n \n"), "no error output");
    }
}
