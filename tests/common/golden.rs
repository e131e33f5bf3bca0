//! Comparing rendered images with the committed goldens in `tests/golden/`.
//!
//! With `UPDATE_GOLDENS=1` in the environment, the images are written as the new goldens
//! instead of being compared.

use image::RgbaImage;
use std::path::{Path, PathBuf};

fn golden_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"))
}

/// `target/golden-failures/`, where a failed comparison leaves its images.
fn failure_dir() -> PathBuf {
    let target_tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    target_tmp
        .parent()
        .unwrap_or(target_tmp)
        .join("golden-failures")
}

/// The golden `name`, as committed.
pub fn read(name: &str) -> RgbaImage {
    image::open(golden_path(name))
        .unwrap_or_else(|e| panic!("golden {name}: {e}"))
        .into_rgba8()
}

fn flip_image(image: &RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb = image::DynamicImage::ImageRgba8(image.clone()).into_rgb8();
    nv_flip::FlipImageRgb8::with_data(rgb.width(), rgb.height(), &rgb)
}

/// Panics unless the mean FLIP error of `image` against the golden `name` is at most
/// `threshold`; then `<name>.actual.png` and `<name>.diff.png` (the FLIP heat map) are left
/// in `target/golden-failures/` and the message names them.
pub fn assert_matches_golden(name: &str, image: &RgbaImage, threshold: f32) {
    let golden = golden_path(name);
    if std::env::var_os("UPDATE_GOLDENS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        image.save(&golden).unwrap();
        return;
    }
    let failures = failure_dir();
    std::fs::create_dir_all(&failures).unwrap();
    let actual = failures.join(format!("{name}.actual.png"));
    let expected = match image::open(&golden) {
        Ok(expected) => expected.into_rgba8(),
        Err(e) => {
            image.save(&actual).unwrap();
            panic!(
                "no golden {} ({e}); the image is in {}. Write goldens by \
                 running the test with UPDATE_GOLDENS=1",
                golden.display(),
                actual.display()
            );
        }
    };
    if expected.dimensions() != image.dimensions() {
        image.save(&actual).unwrap();
        panic!(
            "{name}: the image is {:?} but the golden {} is {:?}; the image is in {}",
            image.dimensions(),
            golden.display(),
            expected.dimensions(),
            actual.display()
        );
    }
    let error_map = nv_flip::flip(
        flip_image(&expected),
        flip_image(image),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mean = nv_flip::FlipPool::from_image(&error_map).mean();
    println!("{name}: mean FLIP error {mean:.5} (threshold {threshold})");
    let diff = failures.join(format!("{name}.diff.png"));
    if mean <= threshold {
        // Images of an earlier failure would mislead.
        let _ = std::fs::remove_file(&actual);
        let _ = std::fs::remove_file(&diff);
        return;
    }
    let heat = error_map.apply_color_lut(&nv_flip::magma_lut());
    image.save(&actual).unwrap();
    image::RgbImage::from_raw(heat.width(), heat.height(), heat.to_vec())
        .unwrap()
        .save(&diff)
        .unwrap();
    panic!(
        "{name}: mean FLIP error {mean:.5} against {} is over {threshold}; see {} and {}",
        golden.display(),
        actual.display(),
        diff.display()
    );
}
