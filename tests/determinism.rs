//! The same scenario on the same device gives bit-identical frames and logs every run: the
//! grid's counting sort is made stable, and every reduction sums in a fixed order.

mod common;

use common::tiny_options;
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

#[test]
fn two_runs_give_identical_frames_and_logs() {
    let base = std::env::temp_dir().join(format!("mps-wheel-determinism-{}", std::process::id()));
    let (first, second) = (base.join("a"), base.join("b"));
    render_tiny(&first);
    render_tiny(&second);
    let (a, b) = (files(&first), files(&second));
    assert_eq!(a.len(), 4 + 2);
    for (x, y) in a.iter().zip(&b) {
        let (bx, by) = (std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
        assert!(bx == by, "{} and {} differ", x.display(), y.display());
    }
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
    let (a, b) = (files(&waiting), files(&in_turn));
    assert_eq!(a.len(), 4 + 2);
    for (x, y) in a.iter().zip(&b) {
        let (bx, by) = (std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
        assert!(bx == by, "{} and {} differ", x.display(), y.display());
    }
    std::fs::remove_dir_all(&base).ok();
}
