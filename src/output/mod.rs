//! Every file a run writes: the output folder, frames (PNG), CSV logs, VTK particle
//! snapshots, the scenario copy and the video.
//!
//! Every whole file is written through [`write_atomic`], so a file on disk is complete or
//! absent; the CSV logs grow by one complete row per frame.

pub mod chart;
pub mod csv;
mod file;
pub mod folder;
pub mod names;
pub mod png;
pub mod video;
pub mod vtk;

pub use file::{write_atomic, OutputError};
pub use folder::OutputFolder;
pub use png::{PngError, PngWriter};

/// A scratch folder for tests, removed when dropped.
#[cfg(test)]
pub(crate) mod scratch {
    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicU32, Ordering};

    pub struct Scratch(PathBuf);

    impl Scratch {
        pub fn new(name: &str) -> Scratch {
            static COUNTER: AtomicU32 = AtomicU32::new(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir =
                std::env::temp_dir().join(format!("mps-wheel-{name}-{}-{n}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            Scratch(dir)
        }

        pub fn path(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
