//! An interrupted run continues from its last checkpoint with `--resume`, and the resumed
//! frames and logs are bit-identical to those of an uninterrupted run on the same device.

mod common;

use common::{tiny_options, TINY};
use mps_wheel::run::{run, RunOptions};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mps-wheel-resume-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    dir
}

/// The tiny run's options without --force: a resume must not need it.
fn options(out: &Path, frames: u32) -> RunOptions {
    RunOptions {
        force: false,
        ..tiny_options(out, frames)
    }
}

fn assert_same_outputs(a: &Path, b: &Path, frames: u32) {
    let mut files: Vec<String> = (0..frames)
        .map(|f| format!("frames/frame_{f:05}.png"))
        .collect();
    files.extend(["stats.csv".into(), "wheel.csv".into()]);
    for file in files {
        let (x, y) = (std::fs::read(a.join(&file)), std::fs::read(b.join(&file)));
        assert!(
            x.is_ok() && x.ok() == y.ok(),
            "{file} differs or is missing"
        );
    }
}

#[test]
fn a_resumed_run_matches_an_uninterrupted_one() {
    let (whole, broken) = (scratch("whole"), scratch("broken"));
    run(&options(&whole, 8)).unwrap_or_else(|e| panic!("{e:#}"));
    // A run that stopped after frame 4 with its last checkpoint after frame 2, and lost
    // frame 4 (power cut while it was being written).
    let mut first = options(&broken, 5);
    first.checkpoint_every = Some(3);
    run(&first).unwrap_or_else(|e| panic!("{e:#}"));
    std::fs::remove_file(broken.join("frames/frame_00004.png")).unwrap();
    let mut resumed = options(&broken, 8);
    resumed.resume = true;
    run(&resumed).unwrap_or_else(|e| panic!("{e:#}"));
    assert_same_outputs(&whole, &broken, 8);
}

#[test]
fn ctrl_c_stops_cleanly_and_the_run_resumes() {
    let (whole, stopped) = (scratch("whole-ctrl-c"), scratch("ctrl-c"));
    let frames = 40;
    run(&options(&whole, frames)).unwrap_or_else(|e| panic!("{e:#}"));
    let render = env!("CARGO_BIN_EXE_render");
    let out = stopped.to_str().unwrap();
    let args = [
        "--scenario",
        TINY,
        "--frames",
        "40",
        "--out",
        out,
        "--no-video",
    ];
    let child = Command::new(render)
        .args(args)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let third = stopped.join("frames/frame_00003.png");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !third.exists() && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    let output = child.wait_with_output().unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success(),
        "the interrupted run exited 0: {message}"
    );
    assert!(message.contains("--resume"), "no resume hint: {message}");
    assert!(stopped.join("checkpoint.bin").is_file());
    let written = std::fs::read_dir(stopped.join("frames")).unwrap().count() as u32;
    assert!(
        written < frames,
        "Ctrl-C came too late to test anything ({written} frames)"
    );
    let resumed = Command::new(render)
        .args(args)
        .arg("--resume")
        .output()
        .unwrap();
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_same_outputs(&whole, &stopped, frames);
}

#[test]
fn a_full_disk_stops_the_run_with_the_frames_written_so_far_intact() {
    let out = scratch("full-disk");
    let mut first = options(&out, 5);
    first.checkpoint_every = Some(2);
    run(&first).unwrap_or_else(|e| panic!("{e:#}"));
    let frame = |f: u32| out.join(format!("frames/frame_{f:05}.png"));
    let before: Vec<Vec<u8>> = (0..5).map(|f| std::fs::read(frame(f)).unwrap()).collect();
    // The next frame's temporary file lands on a device that is always full.
    std::os::unix::fs::symlink("/dev/full", out.join("frames/.frame_00005.png.tmp")).unwrap();
    let mut resumed = options(&out, 8);
    resumed.resume = true;
    let error = format!(
        "{:#}",
        run(&resumed).expect_err("a full disk went unnoticed")
    );
    assert!(error.contains("No space left on device"), "{error}");
    assert!(
        error.contains("frame_00005.png"),
        "the message names the frame: {error}"
    );
    for (f, bytes) in before.iter().enumerate() {
        assert_eq!(
            &std::fs::read(frame(f as u32)).unwrap(),
            bytes,
            "frame {f} changed"
        );
    }
    assert!(
        !frame(5).exists(),
        "a frame that could not be written is absent, not partial"
    );
}
