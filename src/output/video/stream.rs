//! The video encoded while the frames are drawn: each frame's pixels are piped to ffmpeg as
//! they are read back, so the video is done with the last frame instead of being assembled
//! from the PNGs afterwards (29 s of the main job's 442 s, docs/PERFORMANCE.md). ffmpeg runs
//! at the lowest CPU priority, on what the steps leave idle.

use super::{command_line, encoding, temporary_path, Remedy, VideoError};
use image::RgbaImage;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;

/// Frames waiting for ffmpeg before `push` blocks (each 1280x720 frame is 3.7 MB).
const QUEUED_FRAMES: usize = 8;

pub struct VideoStream {
    frames: SyncSender<Arc<RgbaImage>>,
    /// Writes the queued frames to ffmpeg's input; its result says whether all went in.
    feeder: JoinHandle<io::Result<()>>,
    ffmpeg: Child,
    size: (u32, u32),
    temporary: PathBuf,
    output: PathBuf,
    /// The frames' folder and the command that makes the video from them, for the errors.
    frames_dir: PathBuf,
    command: String,
}

impl VideoStream {
    /// Starts ffmpeg encoding frames of `size` at `fps` with x264 quality `crf` into
    /// `output` (through a temporary file, so `output` is complete or absent); the frames
    /// are also written as PNGs into `frames_dir`, which the errors point to.
    pub fn start(
        frames_dir: &Path,
        size: (u32, u32),
        fps: u32,
        crf: u32,
        output: &Path,
    ) -> Result<VideoStream, VideoError> {
        VideoStream::start_with("ffmpeg", frames_dir, size, fps, crf, output)
    }

    /// [`VideoStream::start`] running `ffmpeg_program` (a name looked up on PATH, or a path).
    pub fn start_with(
        ffmpeg_program: &str,
        frames_dir: &Path,
        size: (u32, u32),
        fps: u32,
        crf: u32,
        output: &Path,
    ) -> Result<VideoStream, VideoError> {
        let temporary = temporary_path(output);
        let remedy = || Remedy {
            frames_dir,
            command: command_line(frames_dir, fps, crf, output),
        };
        let mut command = Command::new(ffmpeg_program);
        command
            .args(arguments(size, fps, crf, &temporary))
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        lowest_priority(&mut command);
        let mut ffmpeg = match command.spawn() {
            Ok(child) => child,
            Err(e) => return Err(remedy().unstarted(e)),
        };
        let input = ffmpeg.stdin.take().expect("ffmpeg's input is piped");
        let (frames, queue) = mpsc::sync_channel(QUEUED_FRAMES);
        let feeder = std::thread::Builder::new()
            .name("video-feeder".to_string())
            .spawn(move || feed(input, queue))
            .expect("could not start the video's feeder thread");
        Ok(VideoStream {
            frames,
            feeder,
            ffmpeg,
            size,
            temporary,
            output: output.to_path_buf(),
            frames_dir: frames_dir.to_path_buf(),
            command: remedy().command,
        })
    }

    /// Queues the next frame; blocks while [`QUEUED_FRAMES`] wait.
    pub fn push(&self, frame: Arc<RgbaImage>) {
        assert_eq!(frame.dimensions(), self.size, "a frame of another size");
        // The feeder drains the queue until it is closed, even after a failed write.
        self.frames
            .send(frame)
            .expect("the video's feeder outlives the stream");
    }

    /// Ends the input, waits for ffmpeg and moves the video to its name.
    pub fn finish(self) -> Result<(), VideoError> {
        drop(self.frames);
        let fed = self
            .feeder
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        let remedy = Remedy {
            frames_dir: &self.frames_dir,
            command: self.command,
        };
        remedy.judge(self.ffmpeg.wait_with_output(), fed, &self.temporary)?;
        super::finish(&self.temporary, &self.output)
    }

    /// Stops ffmpeg and removes the unfinished video (a run that failed or was stopped).
    pub fn abandon(mut self) {
        let _ = self.ffmpeg.kill();
        drop(self.frames);
        let _ = self.feeder.join();
        let _ = self.ffmpeg.wait();
        let _ = std::fs::remove_file(&self.temporary);
    }
}

/// Writes each queued frame to ffmpeg's `input` until the queue closes; after a failed
/// write it only drains the queue, so that `push` never waits on a dead ffmpeg.
fn feed(mut input: ChildStdin, queue: Receiver<Arc<RgbaImage>>) -> io::Result<()> {
    let mut fed = Ok(());
    for frame in queue {
        if fed.is_ok() {
            fed = input.write_all(frame.as_raw());
        }
    }
    fed
}

fn arguments(size: (u32, u32), fps: u32, crf: u32, output: &Path) -> Vec<String> {
    let (width, height) = size;
    let input = [
        "-y",
        "-loglevel",
        "error",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgba",
        "-video_size",
        &format!("{width}x{height}"),
        "-framerate",
        &fps.to_string(),
        "-i",
        "-",
    ];
    input
        .map(str::to_owned)
        .into_iter()
        .chain(encoding(crf, output))
        .collect()
}

/// ffmpeg at the lowest CPU priority (nice 19): it takes what the steps leave idle.
#[cfg(unix)]
fn lowest_priority(command: &mut Command) {
    use std::os::unix::process::CommandExt;
    // SAFETY: between fork and exec the child only calls nice(2), a system call that
    // allocates nothing and takes no lock. Its result is ignored: the priority is a wish.
    unsafe {
        command.pre_exec(|| {
            libc::nice(19);
            Ok(())
        });
    }
}

#[cfg(not(unix))]
fn lowest_priority(_: &mut Command) {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::scratch::Scratch;

    fn frame(index: u32, (width, height): (u32, u32)) -> Arc<RgbaImage> {
        Arc::new(RgbaImage::from_fn(width, height, |x, y| {
            image::Rgba([(x * 4) as u8, (y * 7) as u8, (index * 80) as u8, 255])
        }))
    }

    /// A scratch folder and the video's path in it.
    fn scratch_video(name: &str) -> (Scratch, PathBuf) {
        let scratch = Scratch::new(name);
        let video = scratch.path().join("video.mp4");
        (scratch, video)
    }

    /// The frames ffmpeg finds in `video`, counted by decoding it.
    fn frames_in(video: &Path) -> usize {
        let decoded = Command::new("ffmpeg")
            .args(["-v", "error", "-i"])
            .arg(video)
            .args(["-f", "rawvideo", "-pix_fmt", "gray", "-"])
            .output()
            .unwrap();
        assert!(decoded.status.success());
        decoded.stdout.len()
    }

    #[test]
    fn streamed_frames_become_an_mp4_of_as_many_frames() {
        let (scratch, video) = scratch_video("video-stream");
        // An odd size, so the pad filter matters.
        let size = (63, 35);
        let stream = VideoStream::start(scratch.path(), size, 30, 28, &video).unwrap();
        for index in 0..5 {
            stream.push(frame(index, size));
        }
        assert!(!video.exists(), "the video appears only when finished");
        stream.finish().unwrap();
        assert!(!temporary_path(&video).exists());
        assert_eq!(frames_in(&video), 5 * 64 * 36, "five padded grey frames");
    }

    #[test]
    fn an_abandoned_stream_leaves_no_video() {
        let (scratch, video) = scratch_video("video-stream-abandoned");
        let size = (32, 18);
        let stream = VideoStream::start(scratch.path(), size, 30, 28, &video).unwrap();
        stream.push(frame(0, size));
        stream.abandon();
        assert!(!video.exists());
        assert!(!temporary_path(&video).exists());
    }

    #[test]
    fn a_failing_encoder_is_reported_with_the_command_to_make_the_video() {
        let (scratch, video) = scratch_video("video-stream-failing");
        let size = (32, 18);
        // `false` exits at once with status 1: the writes break off and the run failed.
        let stream =
            VideoStream::start_with("false", scratch.path(), size, 30, 28, &video).unwrap();
        for index in 0..QUEUED_FRAMES as u32 * 2 {
            stream.push(frame(index, size));
        }
        match stream.finish().unwrap_err() {
            VideoError::Failed { command, .. } => {
                assert_eq!(command, command_line(scratch.path(), 30, 28, &video))
            }
            other => panic!("{other}"),
        }
        assert!(!video.exists());
    }

    #[test]
    fn a_missing_encoder_is_said_at_the_start() {
        let (scratch, video) = scratch_video("video-stream-missing");
        let missing = VideoStream::start_with(
            "mps-wheel-no-such-ffmpeg",
            scratch.path(),
            (32, 18),
            30,
            28,
            &video,
        );
        assert!(matches!(missing, Err(VideoError::Missing { .. })));
    }
}
