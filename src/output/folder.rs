//! The output folder: preparing it for a run, frame names, and atomic file writes.

use super::file::{io_error, write_atomic, OutputError};
use super::names::{
    frame_file, FRAMES_DIR, PARTICLES_DIR, PVD_FILE, SCENARIO_FILE, STATS_LOG, VIDEO_FILE,
    VIDEO_TEMPORARY_FILE, WHEEL_LOG,
};
use crate::scenario::Scenario;
use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// A run's output folder, prepared by [`OutputFolder::prepare`].
#[derive(Debug, Clone)]
pub struct OutputFolder {
    root: PathBuf,
}

impl OutputFolder {
    /// Make `dir/frames/`. Frames of an earlier run there are an error unless `force`; the
    /// earlier run's files (frames, particles/, video, CSV logs) are then removed so the
    /// folder never mixes two runs. Other files are left alone.
    pub fn prepare(dir: &Path, force: bool) -> Result<OutputFolder, OutputError> {
        let frames_dir = dir.join(FRAMES_DIR);
        let earlier = earlier_frames(&frames_dir)?;
        let count = earlier.iter().filter(|f| !is_temporary(f)).count();
        if count > 0 && !force {
            return Err(OutputError::FramesExist { frames_dir, count });
        }
        for file in &earlier {
            remove_file_if_present(file)?;
        }
        let particles = dir.join(PARTICLES_DIR);
        match fs::remove_dir_all(&particles) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => {
                return Err(io_error("remove", &particles)(e))
            }
            _ => {}
        }
        for file in [
            VIDEO_TEMPORARY_FILE,
            VIDEO_FILE,
            PVD_FILE,
            WHEEL_LOG,
            STATS_LOG,
        ] {
            let file = dir.join(file);
            remove_file_if_present(&file)?;
        }
        fs::create_dir_all(&frames_dir).map_err(io_error("create", &frames_dir))?;
        Ok(OutputFolder {
            root: dir.to_path_buf(),
        })
    }

    /// The folder of an interrupted run, to continue it: nothing is removed.
    pub fn reopen(dir: &Path) -> Result<OutputFolder, OutputError> {
        let frames_dir = dir.join(FRAMES_DIR);
        fs::read_dir(&frames_dir).map_err(io_error("read", &frames_dir))?;
        Ok(OutputFolder {
            root: dir.to_path_buf(),
        })
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    pub fn frames_dir(&self) -> PathBuf {
        self.root.join(FRAMES_DIR)
    }

    /// `frames/frame_00042.png`; more digits past 99999.
    pub fn frame_path(&self, index: u32) -> PathBuf {
        self.frames_dir().join(frame_file(index))
    }

    pub fn video_path(&self) -> PathBuf {
        self.root.join(VIDEO_FILE)
    }

    /// Encode a tightly packed RGBA8 image as PNG and write it as frame `index`.
    /// Panics if `rgba` is not `width * height * 4` bytes.
    pub fn write_frame(
        &self,
        index: u32,
        width: u32,
        height: u32,
        rgba: &[u8],
    ) -> Result<PathBuf, OutputError> {
        let path = self.frame_path(index);
        let mut png = Vec::new();
        PngEncoder::new(&mut png)
            .write_image(rgba, width, height, ExtendedColorType::Rgba8)
            .map_err(|error| OutputError::Png {
                path: path.clone(),
                error,
            })?;
        write_atomic(&path, &png)?;
        Ok(path)
    }

    /// Write `scenario.toml`, the scenario exactly as run.
    pub fn write_scenario(&self, scenario: &Scenario) -> Result<PathBuf, OutputError> {
        let path = self.root.join(SCENARIO_FILE);
        let text = toml::to_string_pretty(scenario).map_err(|error| OutputError::Scenario {
            path: path.clone(),
            error,
        })?;
        write_atomic(&path, text.as_bytes())?;
        Ok(path)
    }
}

/// `frame_*.png` files in `frames_dir` and the temporary files of interrupted writes.
fn earlier_frames(frames_dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    let entries = match fs::read_dir(frames_dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_error("read", frames_dir)(e)),
    };
    let mut files = Vec::new();
    for entry in entries {
        let path = entry.map_err(io_error("read", frames_dir))?.path();
        if is_frame(&path) || is_temporary(&path) {
            files.push(path);
        }
    }
    Ok(files)
}

fn is_frame(path: &Path) -> bool {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    name.starts_with("frame_") && name.ends_with(".png")
}

fn is_temporary(path: &Path) -> bool {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    name.starts_with('.') && name.ends_with(".tmp")
}

fn remove_file_if_present(path: &Path) -> Result<(), OutputError> {
    match fs::remove_file(path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(io_error("remove", path)(e)),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::names::FRAME_PATTERN;
    use crate::output::scratch::Scratch;
    use crate::scenario::{BladeTip, Particles, Tank, WaterBlock, WheelShape, WheelSpec};

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn prepare_makes_the_frames_folder_and_names_frames() {
        let scratch = Scratch::new("prepare");
        let out = OutputFolder::prepare(&scratch.path().join("run"), false).unwrap();
        assert!(out.frames_dir().is_dir());
        assert_eq!(
            out.frame_path(0),
            scratch.path().join("run/frames/frame_00000.png")
        );
        assert!(out.frame_path(99_999).ends_with("frame_99999.png"));
        assert!(out.frame_path(123_456).ends_with("frame_123456.png"));
        assert_eq!(FRAME_PATTERN.replace("%05d", "00042"), "frame_00042.png");
    }

    #[test]
    fn earlier_frames_need_force() {
        let scratch = Scratch::new("earlier");
        let out = OutputFolder::prepare(scratch.path(), false).unwrap();
        for i in 0..3 {
            fs::write(out.frame_path(i), b"png").unwrap();
        }
        let error = OutputFolder::prepare(scratch.path(), false).unwrap_err();
        assert!(matches!(error, OutputError::FramesExist { count: 3, .. }));
        let message = error.to_string();
        assert!(message.contains(&out.frames_dir().display().to_string()));
        assert!(message.contains("3 frame(s)"), "{message}");
        assert!(message.contains("--force") && message.contains("--out"));
        assert_eq!(names(&out.frames_dir()).len(), 3, "nothing removed");
    }

    #[test]
    fn force_removes_the_earlier_run_only() {
        let scratch = Scratch::new("force");
        let root = scratch.path();
        let out = OutputFolder::prepare(root, false).unwrap();
        fs::write(out.frame_path(0), b"png").unwrap();
        fs::write(out.frames_dir().join(".frame_00001.png.tmp"), b"half").unwrap();
        fs::write(out.frames_dir().join("notes.txt"), b"mine").unwrap();
        fs::create_dir_all(root.join("particles")).unwrap();
        fs::write(root.join("particles/particles_00000.vtu"), b"vtu").unwrap();
        for file in [
            "video.mp4",
            "video.tmp.mp4",
            "particles.pvd",
            "wheel.csv",
            "stats.csv",
            "keep.txt",
        ] {
            fs::write(root.join(file), b"x").unwrap();
        }
        OutputFolder::prepare(root, true).unwrap();
        assert_eq!(names(&out.frames_dir()), ["notes.txt"]);
        assert_eq!(names(root), ["frames", "keep.txt"]);
    }

    #[test]
    fn write_atomic_replaces_whole_files_and_leaves_no_temporary() {
        let scratch = Scratch::new("atomic");
        let path = scratch.path().join("a.txt");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert_eq!(names(scratch.path()), ["a.txt"]);
    }

    #[test]
    fn errors_name_the_path_the_cause_and_the_fix() {
        let scratch = Scratch::new("errors");
        let missing = scratch.path().join("no/such/folder/a.txt");
        let message = write_atomic(&missing, b"x").unwrap_err().to_string();
        assert!(message.starts_with(&format!("could not write {}: ", missing.display())));
        assert!(message.contains("No such file"), "{message}");
        assert!(
            message.ends_with("choose another folder with --out"),
            "{message}"
        );
        assert_eq!(names(scratch.path()), Vec::<String>::new());

        let file = scratch.path().join("file");
        fs::write(&file, b"x").unwrap();
        let message = OutputFolder::prepare(&file.join("run"), false)
            .unwrap_err()
            .to_string();
        assert!(message.contains(&file.join("run").display().to_string()));
        assert!(message.contains("not a folder"), "{message}");
    }

    #[test]
    fn advice_fits_the_cause() {
        let message = |kind: io::ErrorKind| {
            let error = io_error("write", Path::new("out/stats.csv"))(kind.into());
            error.to_string()
        };
        assert!(message(io::ErrorKind::PermissionDenied).contains("permissions"));
        assert!(message(io::ErrorKind::ReadOnlyFilesystem).contains("read-only"));
        let full = message(io::ErrorKind::StorageFull);
        assert!(
            full.starts_with("could not write out/stats.csv: "),
            "{full}"
        );
        assert!(full.contains("disk space"), "{full}");
    }

    fn scenario() -> Scenario {
        Scenario {
            particles: Particles { spacing: 0.01 },
            tank: Tank {
                size: [0.5, 0.3, 0.2],
                wall_layers: 3,
                headroom: Some(0.1),
                boundary: Default::default(),
            },
            water: vec![WaterBlock {
                min: [0.0, 0.0, 0.0],
                max: [0.1, 0.2, 0.2],
                velocity: [0.5, 0.0, 0.0],
            }],
            wheel: Some(WheelSpec {
                shape: WheelShape::Cross,
                axis: None,
                centre: [0.3, 0.1, 0.1],
                radius: 0.08,
                tip: BladeTip::Site,
                blades: 4,
                blade_width: 10,
                blade_thickness: 1,
                lip: 0,
                density: 500.0,
                omega: 0.0,
                fixed: false,
                coupling: crate::scenario::Coupling::Impulse,
                friction_torque: 0.0,
                load_torque: 0.0,
                load_coefficient: 0.0,
            }),
            inflow: None,
            drain: None,
            physics: Default::default(),
            time: Default::default(),
            render: Default::default(),
            video: Default::default(),
        }
    }

    #[test]
    fn scenario_copy_reads_back_equal() {
        let scratch = Scratch::new("scenario");
        let out = OutputFolder::prepare(scratch.path(), false).unwrap();
        let original = scenario();
        let path = out.write_scenario(&original).unwrap();
        assert_eq!(path, scratch.path().join("scenario.toml"));
        let text = fs::read_to_string(path).unwrap();
        assert_eq!(toml::from_str::<Scenario>(&text).unwrap(), original);
    }

    #[test]
    fn frames_are_png_of_the_given_size() {
        let scratch = Scratch::new("frame");
        let out = OutputFolder::prepare(scratch.path(), false).unwrap();
        let rgba: Vec<u8> = (0..5 * 3 * 4).map(|i| i as u8).collect();
        let path = out.write_frame(7, 5, 3, &rgba).unwrap();
        assert_eq!(path, out.frame_path(7));
        let image = image::open(&path).unwrap().into_rgba8();
        assert_eq!(image.dimensions(), (5, 3));
        assert_eq!(image.into_raw(), rgba);

        let error = out.write_frame(8, 0, 0, &[]).unwrap_err();
        assert!(matches!(error, OutputError::Png { .. }), "{error}");
        assert_eq!(names(&out.frames_dir()), ["frame_00007.png"]);
    }
}
