//! Frames encoded as PNG on worker threads. Each is written under a temporary name in the
//! same folder and then renamed, so a frame on disk is complete or absent.

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ImageEncoder, RgbaImage};
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// Frames waiting per worker before `submit` blocks (each 1280x720 frame is 3.7 MB).
const QUEUED_PER_WORKER: usize = 2;

#[derive(Debug, thiserror::Error)]
#[error("could not write the frame {}: {source}", path.display())]
pub struct PngError {
    pub path: PathBuf,
    pub source: io::Error,
}

/// A frame to write, shared with the video it also goes into.
type Job = (PathBuf, Arc<RgbaImage>);

/// What one worker did: frames written, and its first failure.
type Outcome = (usize, Option<PngError>);

pub struct PngWriter {
    jobs: SyncSender<Job>,
    workers: Vec<JoinHandle<Outcome>>,
}

impl PngWriter {
    /// Encodes on `threads` threads (at least one).
    pub fn new(threads: usize) -> Self {
        let threads = threads.max(1);
        let (jobs, queue) = mpsc::sync_channel(threads * QUEUED_PER_WORKER);
        let queue = Arc::new(Mutex::new(queue));
        let workers = (0..threads)
            .map(|i| {
                let queue = Arc::clone(&queue);
                std::thread::Builder::new()
                    .name(format!("png-writer-{i}"))
                    .spawn(move || work(&queue))
                    .expect("could not start a PNG writer thread")
            })
            .collect();
        PngWriter { jobs, workers }
    }

    /// Queues `image` to be written to `path`; blocks while the queue is full.
    pub fn submit(&self, path: PathBuf, image: Arc<RgbaImage>) {
        self.jobs
            .send((path, image))
            .expect("the PNG writer threads outlive the writer");
    }

    /// Waits for every queued frame: the number written, or a failure if any frame failed.
    pub fn finish(self) -> Result<usize, PngError> {
        drop(self.jobs);
        let mut written = 0;
        let mut failure = None;
        for worker in self.workers {
            let (count, error) = worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            written += count;
            failure = failure.or(error);
        }
        failure.map_or(Ok(written), Err)
    }
}

/// Writes frames until the queue closes, trying each even after a failure.
fn work(queue: &Mutex<Receiver<Job>>) -> Outcome {
    let mut written = 0;
    let mut failure = None;
    loop {
        let job = queue.lock().expect("a PNG writer panicked").recv();
        let Ok((path, image)) = job else {
            return (written, failure);
        };
        match write_atomically(&path, &image) {
            Ok(()) => written += 1,
            Err(source) => failure = failure.or(Some(PngError { path, source })),
        }
    }
}

fn write_atomically(path: &Path, image: &RgbaImage) -> io::Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "no file name"))?;
    let mut temporary_name = std::ffi::OsString::from(".");
    temporary_name.push(name);
    temporary_name.push(".tmp");
    let temporary = path.with_file_name(temporary_name);
    let written = encode(&temporary, image).and_then(|()| fs::rename(&temporary, path));
    if written.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    written
}

fn encode(path: &Path, image: &RgbaImage) -> io::Result<()> {
    let mut file = BufWriter::new(File::create(path)?);
    PngEncoder::new_with_quality(&mut file, CompressionType::Fast, FilterType::Adaptive)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgba8,
        )
        .map_err(|e| match e {
            image::ImageError::IoError(e) => e,
            other => io::Error::other(other),
        })?;
    file.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("mps-wheel-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn frame(i: u32) -> RgbaImage {
        RgbaImage::from_fn(37, 21, |x, y| image::Rgba([x as u8, y as u8, i as u8, 255]))
    }

    #[test]
    fn every_frame_is_written_whole_and_no_temporary_file_is_left() {
        let dir = scratch("png-writer");
        let writer = PngWriter::new(3);
        for i in 0..20 {
            writer.submit(dir.join(format!("frame_{i:05}.png")), Arc::new(frame(i)));
        }
        assert_eq!(writer.finish().unwrap(), 20);
        let mut names: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        let expected: Vec<String> = (0..20).map(|i| format!("frame_{i:05}.png")).collect();
        assert_eq!(names, expected);
        for i in 0..20 {
            let path = dir.join(format!("frame_{i:05}.png"));
            assert_eq!(
                image::open(&path).unwrap().into_rgba8(),
                frame(i),
                "{path:?}"
            );
        }
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failure_names_the_frame_and_the_cause() {
        let dir = scratch("png-writer-failure");
        let missing = dir.join("no such folder").join("frame_00000.png");
        let writer = PngWriter::new(2);
        writer.submit(missing.clone(), Arc::new(frame(0)));
        writer.submit(dir.join("frame_00001.png"), Arc::new(frame(1)));
        let error = writer.finish().unwrap_err();
        assert_eq!(error.path, missing);
        assert_eq!(error.source.kind(), io::ErrorKind::NotFound);
        let message = error.to_string();
        assert!(message.contains("no such folder"), "{message}");
        fs::remove_dir_all(dir).unwrap();
    }
}
