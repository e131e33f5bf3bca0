//! `render sweep`: shards of a sweep write only their own runs, and together make the same
//! runs, bit for bit, as the sweep run serially; a merge indexes whatever is finished; a
//! failing run does not stop its shard; an interrupted sweep resumes its runs from their
//! checkpoints and skips the finished ones.

use mps_wheel::output::csv::CsvTable;
use mps_wheel::sweep::{merge, parse_vary, sweep, Done, Grid, Shard, SweepOptions};
use std::path::{Path, PathBuf};
use std::process::Command;

const FEED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/tiny-feed.toml"
);

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mps-wheel-sweep-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    dir
}

/// The tiny fed wheel over `varies`, `frames` frames a run, into `out`.
fn options(varies: &[&str], frames: u32, out: &Path) -> SweepOptions {
    SweepOptions {
        scenario: FEED.into(),
        sets: vec![("wheel.omega".into(), "-2".into())],
        grid: Grid::new(varies.iter().map(|v| parse_vary(v).unwrap()).collect()).unwrap(),
        frames,
        settle: frames / 2,
        out: out.to_path_buf(),
        shard: Shard::WHOLE,
        draw_frames: false,
        retry_failed: false,
        checkpoint_every: None,
        start_from: None,
        quiet: true,
    }
}

const GRID: [&str; 2] = ["wheel.load_torque=0,0.01", "inflow.velocity.1=-1,-0.8"];

fn run_names(out: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every run's logs in `a` and `b` are the same bytes.
fn assert_same_runs(a: &Path, b: &Path, runs: u32) {
    for run in 0..runs {
        for log in ["wheel.csv", "stats.csv"] {
            let file = format!("run_{run:04}/{log}");
            let (x, y) = (std::fs::read(a.join(&file)), std::fs::read(b.join(&file)));
            assert!(
                x.is_ok() && x.ok() == y.ok(),
                "{file} differs or is missing"
            );
        }
    }
}

/// `sweep.csv` without its wall times.
fn table_without_wall_times(out: &Path) -> Vec<Vec<String>> {
    let table = CsvTable::read(&out.join("sweep.csv")).unwrap();
    let wall = table.column("wall_s").unwrap();
    let mut rows = table.rows;
    for row in &mut rows {
        row.remove(wall);
    }
    rows
}

#[test]
fn shards_make_the_serial_sweeps_runs_and_a_merge_indexes_what_is_finished() {
    let (serial, sharded) = (scratch("serial"), scratch("sharded"));
    let whole = sweep(&options(&GRID, 8, &serial)).unwrap_or_else(|e| panic!("{e:#}"));
    let merged = whole.merged.unwrap();
    assert_eq!((merged.rows.len(), merged.runs), (4, 4));
    assert!(merged.rows.iter().all(|r| r.outcome.failure.is_none()));
    assert!(serial.join("sweep.png").is_file());
    let mut first = options(&GRID, 8, &sharded);
    first.shard = Shard { index: 0, count: 2 };
    sweep(&first).unwrap_or_else(|e| panic!("{e:#}"));
    // A shard writes its own run folders, nothing else.
    assert_eq!(run_names(&sharded), ["run_0000", "run_0002"]);
    let partial = merge(&sharded, None).unwrap();
    let indices: Vec<u32> = partial.rows.iter().map(|r| r.spec.index).collect();
    assert_eq!((indices, partial.unfinished), (vec![0, 2], vec![1, 3]));
    assert_eq!(table_without_wall_times(&sharded).len(), 2);
    let second = SweepOptions {
        shard: Shard { index: 1, count: 2 },
        ..first
    };
    sweep(&second).unwrap_or_else(|e| panic!("{e:#}"));
    let all = merge(&sharded, None).unwrap();
    assert!(all.unfinished.is_empty());
    assert_same_runs(&serial, &sharded, 4);
    assert_eq!(
        table_without_wall_times(&sharded),
        table_without_wall_times(&serial)
    );
    let table = CsvTable::read(&serial.join("sweep.csv")).unwrap();
    assert_eq!(
        table.header[..3],
        ["run", "wheel.load_torque", "inflow.velocity.1"]
    );
    // The loaded wheel delivers power, never more than the water brings.
    let (shaft, inflow) = (
        table.numbers("shaft_power_w").unwrap(),
        table.numbers("inflow_power_w").unwrap(),
    );
    assert_eq!(shaft[0], 0.0);
    assert!(
        shaft[2] > 0.0 && shaft[2] < inflow[2],
        "{shaft:?} {inflow:?}"
    );
    for dir in [serial, sharded] {
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
fn a_failing_run_is_recorded_and_its_shard_goes_on() {
    let out = scratch("failing");
    let mut failing = options(&["wheel.radius=5,0.08"], 4, &out);
    let swept = sweep(&failing).unwrap_or_else(|e| panic!("{e:#}"));
    let merged = swept.merged.unwrap();
    let why = merged.rows[0].outcome.failure.clone().unwrap_or_default();
    assert!(why.contains("outside the tank"), "{why}");
    assert!(merged.rows[1].outcome.failure.is_none());
    let table = CsvTable::read(&out.join("sweep.csv")).unwrap();
    let (health, failure) = (
        table.column("health").unwrap(),
        table.column("failure").unwrap(),
    );
    assert_eq!(table.rows[0][health], "failed");
    assert!(table.rows[0][failure].contains("outside the tank"));
    // Run again: both are finished; asked to, the failed one is run again.
    let again = sweep(&failing).unwrap();
    assert!(again
        .runs
        .iter()
        .all(|(_, d)| matches!(d, Done::Skipped(_))));
    failing.retry_failed = true;
    let retried = sweep(&failing).unwrap();
    assert!(matches!(retried.runs[0].1, Done::Ran(_)));
    assert!(matches!(retried.runs[1].1, Done::Skipped(_)));
    // Another grid in the same folder is refused, naming the folder.
    let other = options(&["wheel.radius=0.07,0.08"], 4, &out);
    let error = format!("{:#}", sweep(&other).unwrap_err());
    assert!(
        error.contains("run_0000") && error.contains("another sweep"),
        "{error}"
    );
    std::fs::remove_dir_all(&out).unwrap();
    let empty = scratch("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let error = format!("{:#}", merge(&empty, None).unwrap_err());
    assert!(error.contains("no run of a sweep"), "{error}");
}

#[test]
fn an_interrupted_sweep_resumes_its_runs_and_skips_the_finished_ones() {
    let (whole, killed) = (scratch("whole"), scratch("killed"));
    let varies = ["wheel.load_torque=0,0.01,0.02"];
    let frames = 24;
    sweep(&options(&varies, frames, &whole)).unwrap_or_else(|e| panic!("{e:#}"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_render"))
        .args(["sweep", "--scenario", FEED, "--set", "wheel.omega=-2"])
        .args(["--vary", varies[0], "--frames", "24", "--settle", "12"])
        .args(["--checkpoint-every", "2", "--out", killed.to_str().unwrap()])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Killed (as by power loss) once the second run has a checkpoint.
    let checkpoint = killed.join("run_0001/checkpoint.bin");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !checkpoint.exists() && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !killed.join("run_0001/outcome.toml").exists(),
        "the second run finished before the kill: nothing to resume"
    );
    let resumed = sweep(&options(&varies, frames, &killed)).unwrap_or_else(|e| panic!("{e:#}"));
    assert!(matches!(resumed.runs[0].1, Done::Skipped(_)), "{resumed:?}");
    assert!(matches!(resumed.runs[1].1, Done::Resumed(_)), "{resumed:?}");
    assert!(matches!(resumed.runs[2].1, Done::Ran(_)), "{resumed:?}");
    assert_same_runs(&whole, &killed, 3);
    assert_eq!(
        table_without_wall_times(&killed),
        table_without_wall_times(&whole)
    );
    for dir in [whole, killed] {
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
fn bad_sweep_input_fails_before_any_run_with_the_fix() {
    let out = scratch("bad-input");
    let render = |args: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_render"))
            .arg("sweep")
            .args(args)
            .args(["--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(!output.status.success(), "accepted: {text}");
        assert!(!text.contains("panicked"), "{text}");
        text
    };
    let text = render(&[
        "--scenario",
        FEED,
        "--vary",
        "wheel.radus=1,2",
        "--frames",
        "4",
    ]);
    assert!(
        text.contains("wheel.radus") && text.contains("Fix:"),
        "{text}"
    );
    assert!(!out.exists(), "a run started: {text}");
    let text = render(&["--scenario", "nowhere", "--vary", "wheel.radius=1"]);
    assert!(text.contains("cross-drop"), "{text}");
    let text = render(&["--scenario", FEED, "--shard", "4/4"]);
    assert!(text.contains("K/N"), "{text}");
    let text = render(&["--scenario", FEED, "--frames", "4", "--settle", "4"]);
    assert!(text.contains("--settle 4"), "{text}");
}

/// Copy the files of a run folder (not its frames) into `to`.
fn copy_run(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.join("frames")).unwrap();
    for file in ["scenario.toml", "wheel.csv", "stats.csv", "checkpoint.bin"] {
        std::fs::copy(from.join(file), to.join(file)).unwrap();
    }
}

#[test]
fn a_sweep_can_start_its_runs_from_a_running_wheels_checkpoint() {
    use mps_wheel::run::{run, RunOptions};
    let (base, swept, by_hand) = (scratch("base"), scratch("from"), scratch("by-hand"));
    let quiet = |out: &Path, frames: u32| RunOptions {
        scenario: FEED.into(),
        frames: Some(frames),
        out: Some(out.to_path_buf()),
        overrides: vec![("wheel.omega".into(), "-2".into())],
        no_frames: true,
        checkpoint_every: Some(5),
        quiet: true,
        ..Default::default()
    };
    run(&quiet(&base, 10)).unwrap_or_else(|e| panic!("{e:#}"));
    let mut from = options(&["wheel.load_torque=0,0.02"], 6, &swept);
    from.settle = 2;
    from.start_from = Some(base.clone());
    let merged = sweep(&from)
        .unwrap_or_else(|e| panic!("{e:#}"))
        .merged
        .unwrap();
    assert!(merged.rows.iter().all(|r| r.outcome.failure.is_none()));
    assert!(merged.rows.iter().all(|r| r.summary.frames == 16));
    // The same as continuing the run by hand under the other load.
    copy_run(&base, &by_hand);
    let mut resumed = quiet(&by_hand, 16);
    resumed.resume = true;
    resumed.overrides = vec![("wheel.load_torque".into(), "0.02".into())];
    run(&resumed).unwrap_or_else(|e| panic!("{e:#}"));
    for log in ["wheel.csv", "stats.csv"] {
        let (a, b) = (
            std::fs::read(swept.join("run_0001").join(log)).unwrap(),
            std::fs::read(by_hand.join(log)).unwrap(),
        );
        assert!(
            a == b,
            "run_0001/{log} differs from the run continued by hand"
        );
    }
    let first_rows = |path: PathBuf| -> Vec<String> {
        let text = std::fs::read_to_string(path).unwrap();
        text.lines().take(11).map(str::to_string).collect()
    };
    assert_eq!(
        first_rows(swept.join("run_0000/wheel.csv")),
        first_rows(base.join("wheel.csv")),
        "the run starts where the base run was"
    );
    let saved = std::fs::read_to_string(swept.join("run_0001/scenario.toml")).unwrap();
    assert!(saved.contains("load_torque = 0.02"), "{saved}");
    // Run again: both finished.
    let again = sweep(&from).unwrap();
    assert!(again
        .runs
        .iter()
        .all(|(_, d)| matches!(d, Done::Skipped(_))));
    for dir in [base, swept, by_hand] {
        std::fs::remove_dir_all(dir).unwrap();
    }
}
