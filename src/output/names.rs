//! The names of the files and folders a run writes, which the output writers, the run and
//! the studies that read a run's output share. Imports nothing.

/// Sub-folder holding the rendered frames.
pub const FRAMES_DIR: &str = "frames";
/// The frames' names as an ffmpeg input pattern; matches [`frame_file`].
pub const FRAME_PATTERN: &str = "frame_%05d.png";
/// The assembled video.
pub const VIDEO_FILE: &str = "video.mp4";
/// The video while ffmpeg writes it (ffmpeg picks the container from the extension).
pub const VIDEO_TEMPORARY_FILE: &str = "video.tmp.mp4";
/// The copy of the scenario the run used, overrides applied.
pub const SCENARIO_FILE: &str = "scenario.toml";
/// The per-frame logs.
pub const WHEEL_LOG: &str = "wheel.csv";
pub const STATS_LOG: &str = "stats.csv";
/// The state to resume from (`render --resume`).
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";
/// The particle state at a numerical failure.
pub const FAILURE_FILE: &str = "failure.vtu";
/// Sub-folder holding the `.vtu` snapshots.
pub const PARTICLES_DIR: &str = "particles";
/// The time series of all snapshots, next to `particles/`.
pub const PVD_FILE: &str = "particles.pvd";

/// `frame_00042.png`; more digits past 99999.
pub fn frame_file(index: u32) -> String {
    format!("frame_{index:05}.png")
}

/// `particles/particles_00042.vtu`, relative to the output folder.
pub fn particles_file(frame: u32) -> String {
    format!("{PARTICLES_DIR}/particles_{frame:05}.vtu")
}

/// A sweep's run, inside the run's folder: what the run is (written before it starts) and
/// how it ended (written when it ends: its presence means the run is finished).
pub const SWEEP_RUN_FILE: &str = "run.toml";
pub const SWEEP_OUTCOME_FILE: &str = "outcome.toml";
/// A sweep's index of its runs, and its chart, in the sweep's folder.
pub const SWEEP_TABLE: &str = "sweep.csv";
pub const SWEEP_CHART: &str = "sweep.png";

/// `run_0007`: a sweep's run folder; more digits past 9999.
pub fn sweep_run_dir(index: u32) -> String {
    format!("run_{index:04}")
}
