//! Whole files written atomically, and the errors of writing a run's output.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error(
        "{} already holds {count} frame(s) of an earlier run; pass --force to replace that run, \
         or choose another folder with --out",
        .frames_dir.display()
    )]
    FramesExist { frames_dir: PathBuf, count: usize },
    #[error("could not {action} {}: {error}; {}", .path.display(), advice(.error))]
    Io {
        /// What was being done to `path`: "create", "write", "remove", ...
        action: &'static str,
        path: PathBuf,
        error: io::Error,
    },
    #[error(
        "could not write the scenario to {}: {error}; this is a bug, please report it with \
         the scenario file",
        .path.display()
    )]
    Scenario {
        path: PathBuf,
        error: toml::ser::Error,
    },
    #[error("could not encode {} as PNG: {error}; this is a bug, please report it", .path.display())]
    Png {
        path: PathBuf,
        error: image::ImageError,
    },
}

/// What the user can do about an io error on an output file.
fn advice(error: &io::Error) -> &'static str {
    use io::ErrorKind::*;
    match error.kind() {
        PermissionDenied => "check the folder's permissions or choose another folder with --out",
        ReadOnlyFilesystem => "that file system is read-only; choose a writable folder with --out",
        StorageFull | QuotaExceeded => "free some disk space or choose another folder with --out",
        NotFound => "check that the folder exists or choose another folder with --out",
        NotADirectory => {
            "part of that path is a file, not a folder; choose another folder with --out"
        }
        _ => "check the path or choose another folder with --out",
    }
}

/// Turns an io error on `path` into an [`OutputError::Io`].
pub(crate) fn io_error(action: &'static str, path: &Path) -> impl FnOnce(io::Error) -> OutputError {
    let path = path.to_path_buf();
    move |error| OutputError::Io {
        action,
        path,
        error,
    }
}

/// Write `bytes` to `path` through `.NAME.tmp` in the same folder, synced, then renamed, so
/// the file is either complete or absent (an older version stays until the rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let temporary = temporary_path(path);
    let result = File::create(&temporary)
        .and_then(|mut file| {
            file.write_all(bytes)?;
            file.sync_all()
        })
        .and_then(|()| fs::rename(&temporary, path))
        .map_err(io_error("write", path));
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result
}

/// `dir/NAME` -> `dir/.NAME.tmp`.
fn temporary_path(path: &Path) -> PathBuf {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    path.with_file_name(format!(".{name}.tmp"))
}
