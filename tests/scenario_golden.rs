//! The first frames of a tiny scenario, simulated and drawn by `render`, against committed
//! goldens. Regenerate after an intended change with
//!
//! ```sh
//! UPDATE_GOLDENS=1 cargo test --test scenario_golden
//! ```
//!
//! and look at `tests/golden/tiny_wheel_*.png` before committing them.

mod common;

use common::golden::assert_matches_golden;
use common::tiny_options;
use mps_wheel::run::run;

/// Mean FLIP error accepted: the 0.01 of `render_golden.rs` (device rasterisation
/// differences), plus room for f32 rounding of the simulated positions on another device,
/// which moves particles by far less than a pixel over these frames.
const THRESHOLD: f32 = 0.015;

#[test]
fn tiny_wheel_frames_match_their_goldens() {
    let out = std::env::temp_dir().join(format!("mps-wheel-golden-{}", std::process::id()));
    run(&tiny_options(&out, 4)).unwrap_or_else(|e| panic!("{e:#}"));
    for frame in [0, 3] {
        let path = out.join(format!("frames/frame_{frame:05}.png"));
        let image = image::open(&path).unwrap().into_rgba8();
        assert_eq!(image.dimensions(), (320, 180));
        assert_matches_golden(&format!("tiny_wheel_{frame}"), &image, THRESHOLD);
    }
    std::fs::remove_dir_all(&out).ok();
}
