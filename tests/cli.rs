//! The `render` binary as a user meets it: help, bad input, a refused output folder, and a
//! short run's outputs. Every error is one message and a non-zero exit, never a panic.

mod common;

use common::TINY;
use std::path::Path;
use std::process::{Command, Output};

fn render(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_render"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the render binary runs")
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mps-wheel-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn assert_clean_failure(output: &Output, words: &[&str]) {
    let text = stderr(output);
    assert!(!output.status.success(), "succeeded: {text}");
    assert!(
        !text.contains("panicked") && !text.contains("RUST_BACKTRACE"),
        "panic: {text}"
    );
    for word in words {
        assert!(text.contains(word), "`{word}` missing from: {text}");
    }
}

#[test]
fn help_explains_every_option() {
    let output = render(&["--help"], &scratch("help"));
    let text = String::from_utf8_lossy(&output.stdout);
    for option in [
        "--scenario",
        "--frames",
        "--out",
        "--set",
        "--no-video",
        "--force",
        "--export-every",
    ] {
        assert!(text.contains(option), "{option} missing from --help");
    }
}

#[test]
fn bad_input_fails_with_a_located_message() {
    let dir = scratch("bad");
    std::fs::write(
        dir.join("broken.toml"),
        "[particles]\nspacing = -1\n[tank]\nsize = [1, 1, 1]\n",
    )
    .unwrap();
    assert_clean_failure(
        &render(&["--scenario", "broken.toml"], &dir),
        &["broken.toml", "line 2", "Fix:"],
    );
    assert_clean_failure(
        &render(&["--scenario", "nowhere"], &dir),
        &[
            "--scenario nowhere",
            "no such scenario",
            "cross-drop",
            "hydrostatic",
        ],
    );
    assert_clean_failure(
        &render(&["--scenario", TINY, "--frames", "0"], &dir),
        &["--frames"],
    );
    assert_clean_failure(
        &render(&["--scenario", TINY, "--set", "wheel.radius=5"], &dir),
        &["--set wheel.radius=5", "outside the tank"],
    );
    assert_clean_failure(
        &render(&["--scenario", TINY, "--set", "nokey"], &dir),
        &["KEY=VALUE"],
    );
}

#[test]
fn no_adapter_says_which_driver_to_install() {
    let dir = scratch("no-adapter");
    let output = Command::new(env!("CARGO_BIN_EXE_render"))
        .args([
            "--scenario",
            TINY,
            "--frames",
            "1",
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_clean_failure(&output, &["no GPU adapter", "mesa-vulkan-drivers"]);
}

/// The video, encoded as the frames were drawn, decodes to what the same encoder makes of
/// the PNGs on disk (`assembled`): every frame, in order.
fn assert_the_video_holds_the_frames(run: &Path, assembled: &Path) {
    let resolved: toml::Table = std::fs::read_to_string(run.join("scenario.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let setting = |key: &str| resolved["video"][key].as_integer().unwrap() as u32;
    let frames = run.join("frames");
    mps_wheel::output::video::assemble(&frames, setting("fps"), setting("crf"), assembled).unwrap();
    let decoded = |video: &Path| {
        let md5 = Command::new("ffmpeg")
            .args(["-v", "error", "-i"])
            .arg(video)
            .args(["-f", "framemd5", "-"])
            .output()
            .unwrap();
        assert!(md5.status.success(), "{}", stderr(&md5));
        String::from_utf8(md5.stdout).unwrap()
    };
    let streamed = decoded(&run.join("video.mp4"));
    assert_eq!(streamed.lines().filter(|l| !l.starts_with('#')).count(), 3);
    assert_eq!(streamed, decoded(assembled));
}

#[test]
fn a_run_writes_every_output_and_refuses_to_overwrite() {
    let dir = scratch("run");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let first = render(
        &[
            "--scenario",
            TINY,
            "--frames",
            "3",
            "--out",
            out,
            "--export-every",
            "2",
        ],
        &dir,
    );
    assert!(first.status.success(), "{}", stderr(&first));
    let summary = String::from_utf8_lossy(&first.stdout);
    for word in ["fluid", "wheel", "steps", "particle-steps/s", out] {
        assert!(
            summary.contains(word),
            "`{word}` missing from the summary: {summary}"
        );
    }
    let root = Path::new(out);
    for file in [
        "frames/frame_00000.png",
        "frames/frame_00002.png",
        "wheel.csv",
        "stats.csv",
        "scenario.toml",
        "particles.pvd",
        "particles/particles_00002.vtu",
        "video.mp4",
    ] {
        assert!(root.join(file).is_file(), "{file} missing");
    }
    assert_eq!(
        std::fs::read_to_string(root.join("wheel.csv"))
            .unwrap()
            .lines()
            .count(),
        1 + 3
    );
    let stats = std::fs::read_to_string(root.join("stats.csv")).unwrap();
    assert!(stats
        .starts_with("frame,time_s,steps,dt_s,max_speed_m_s,fluid_particles,mean_density_ratio"));
    assert_the_video_holds_the_frames(root, &dir.join("assembled.mp4"));
    // The resolved scenario runs again as it is.
    let again = render(
        &[
            "--scenario",
            root.join("scenario.toml").to_str().unwrap(),
            "--frames",
            "1",
            "--out",
            dir.join("again").to_str().unwrap(),
            "--no-video",
        ],
        &dir,
    );
    assert!(again.status.success(), "{}", stderr(&again));
    // Without --force the folder with frames is refused, and its frames are kept.
    assert_clean_failure(
        &render(&["--scenario", TINY, "--frames", "1", "--out", out], &dir),
        &["--force"],
    );
    assert!(root.join("frames/frame_00002.png").is_file());
}

#[test]
fn the_shipped_scenarios_travel_with_the_binary_and_a_path_wins_over_a_name() {
    // Outside the repository: no scenarios/ folder to read.
    let dir = scratch("shipped");
    let listed = render(&["scenarios"], &dir);
    let text = String::from_utf8_lossy(&listed.stdout);
    let names: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(
        names,
        mps_wheel::scenario::shipped_names(),
        "one line per shipped scenario: {text}"
    );
    let out = dir.join("hydrostatic");
    let args = [
        "--scenario",
        "hydrostatic",
        "--frames",
        "1",
        "--no-frames",
        "--out",
    ];
    let run = render(&[&args[..], &[out.to_str().unwrap()]].concat(), &dir);
    assert!(run.status.success(), "{}", stderr(&run));
    let saved = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(saved.contains("spacing = 0.02"), "{saved}");
    assert_eq!(std::fs::read_dir(out.join("frames")).unwrap().count(), 0);
    // A file called `cross` here is read, not the shipped cross.
    std::fs::copy(TINY, dir.join("cross")).unwrap();
    let mine = dir.join("mine");
    let args = [
        "--scenario",
        "cross",
        "--frames",
        "1",
        "--no-frames",
        "--out",
    ];
    let run = render(&[&args[..], &[mine.to_str().unwrap()]].concat(), &dir);
    assert!(run.status.success(), "{}", stderr(&run));
    let saved = std::fs::read_to_string(mine.join("scenario.toml")).unwrap();
    assert!(
        saved.contains("omega = -3.0"),
        "not the tiny wheel: {saved}"
    );
}

/// `--still T` writes the one frame at simulated time T (the tiny scene's frames are
/// 0.03 s apart), larger where asked, and no video (here with the overlay and a moving
/// camera).
#[test]
fn a_still_is_the_one_frame_at_its_time() {
    let dir = scratch("still");
    let out = dir.join("out");
    let args = [
        "--scenario",
        TINY,
        "--still",
        "0.06",
        "--out",
        out.to_str().unwrap(),
    ];
    let sized = [
        "--set",
        "render.width=400",
        "--set",
        "render.style=\"surface\"",
        "--set",
        "render.overlay=true",
        "--set",
        "render.camera.orbit_deg_per_s=30",
    ];
    let run = render(&[&args[..], &sized[..]].concat(), &dir);
    assert!(run.status.success(), "{}", stderr(&run));
    let frames: Vec<_> = std::fs::read_dir(out.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(frames, ["frame_00002.png"]);
    let image = image::open(out.join("frames/frame_00002.png")).unwrap();
    assert_eq!((image.width(), image.height()), (400, 180));
    assert!(!out.join("video.mp4").exists());
    std::fs::remove_dir_all(&dir).ok();
}
