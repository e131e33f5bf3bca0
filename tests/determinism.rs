//! The same scenario on the same device gives bit-identical frames and logs every run: the
//! grid's counting sort is made stable, and every reduction sums in a fixed order.

mod common;

use common::{tiny_options, TINY};
use mps_wheel::gpu::SOFTWARE_THREADS_VARIABLE;
use mps_wheel::run::run;
use std::path::{Path, PathBuf};

fn render_tiny(out: &Path) {
    run(&tiny_options(out, 4)).unwrap_or_else(|e| panic!("{e:#}"));
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut frames: Vec<PathBuf> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    frames.sort();
    frames.push(dir.join("stats.csv"));
    frames.push(dir.join("wheel.csv"));
    frames
}

/// The two tiny runs' four frames and two logs are the same, byte for byte.
fn assert_same_files(first: &Path, second: &Path) {
    let (a, b) = (files(first), files(second));
    assert_eq!(a.len(), 4 + 2);
    for (x, y) in a.iter().zip(&b) {
        let (bx, by) = (std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
        assert!(bx == by, "{} and {} differ", x.display(), y.display());
    }
}

#[test]
fn two_runs_give_identical_frames_and_logs() {
    let base = std::env::temp_dir().join(format!("mps-wheel-determinism-{}", std::process::id()));
    let (first, second) = (base.join("a"), base.join("b"));
    render_tiny(&first);
    render_tiny(&second);
    assert_same_files(&first, &second);
    // The wheel turned, so the frames are not trivially equal stills.
    let wheel = std::fs::read_to_string(first.join("wheel.csv")).unwrap();
    let last: Vec<f64> = wheel
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(last[1].abs() > 1e-3, "the wheel did not turn: {wheel}");
    std::fs::remove_dir_all(&base).ok();
}

/// A frame that waits for the CPU while the device steps the next one (`FrameSink::can_wait`:
/// every frame of `render` that is not checkpointed) is the frame it would be without
/// waiting: a run checkpointed after every frame, so that no frame waits, gives the same
/// files.
#[test]
fn frames_drawn_while_the_next_one_steps_are_the_same() {
    let base = std::env::temp_dir().join(format!("mps-wheel-waiting-{}", std::process::id()));
    let (waiting, in_turn) = (base.join("waiting"), base.join("in-turn"));
    render_tiny(&waiting);
    let mut options = tiny_options(&in_turn, 4);
    options.checkpoint_every = Some(1);
    run(&options).unwrap_or_else(|e| panic!("{e:#}"));
    assert_same_files(&waiting, &in_turn);
    std::fs::remove_dir_all(&base).ok();
}

/// `render` as a user runs it, with the CPU driver on `threads` threads (a GPU's driver
/// ignores the count); what it prints.
fn render_tiny_on(out: &Path, threads: &str) -> String {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_render"))
        .args([
            "--scenario",
            TINY,
            "--frames",
            "4",
            "--no-video",
            "--force",
            "--out",
        ])
        .arg(out)
        .env(SOFTWARE_THREADS_VARIABLE, threads)
        .output()
        .unwrap();
    let printed = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{printed}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    printed
}

/// lavapipe runs `render` on two threads a core unless told otherwise
/// (`spread_software_threads`), which is only sound because the threads change no result:
/// one thread and four give the same frames and logs, and the run says which it used.
#[test]
fn the_cpu_driver_s_thread_count_changes_no_result() {
    let base = std::env::temp_dir().join(format!("mps-wheel-threads-{}", std::process::id()));
    let (one, four) = (base.join("one"), base.join("four"));
    let printed = [render_tiny_on(&one, "1"), render_tiny_on(&four, "4")];
    if printed[0].contains(" thread") {
        assert!(printed[0].contains(" on 1 thread\n"), "{}", printed[0]);
        assert!(printed[1].contains(" on 4 threads\n"), "{}", printed[1]);
    }
    assert_same_files(&one, &four);
    std::fs::remove_dir_all(&base).ok();
}
