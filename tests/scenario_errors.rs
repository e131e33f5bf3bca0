//! Broken scenario files: each must give one clear error that names the file, the line (where
//! the fault has one) and a fix, never a panic. The binary-level checks (exit code, no
//! backtrace) are in `cli.rs`.

use mps_wheel::scenario::{load, GradientForm, Physics, ScenarioError, WallWeight};
use std::path::PathBuf;

const GOOD: &str = r#"
[particles]
spacing = 0.02

[tank]
size = [0.4, 0.3, 0.2]

[[water]]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.2, 0.2]

[wheel]
shape = "cross"
centre = [0.25, 0.15, 0.1]
radius = 0.08
blade_width = 8
"#;

fn write(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mps-wheel-scenarios-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn error_of(name: &str, text: &str) -> ScenarioError {
    let path = write(name, text);
    match load(path.to_str().unwrap(), &[]) {
        Ok(_) => panic!("{name}: a broken scenario was accepted"),
        Err(e) => e,
    }
}

/// (name, text, the line the error must name, a word the message must contain)
fn broken() -> Vec<(&'static str, String, Option<usize>, &'static str)> {
    let replace = |from: &str, to: &str| GOOD.replacen(from, to, 1);
    vec![
        (
            "syntax",
            replace("spacing = 0.02", "spacing = = 0.02"),
            Some(3),
            "TOML",
        ),
        // The parser reads on past an unclosed array and stops where a comma was due.
        (
            "unclosed-array",
            replace("size = [0.4, 0.3, 0.2]", "size = [0.4, 0.3"),
            Some(8),
            "TOML",
        ),
        (
            "unknown-key",
            replace("spacing = 0.02", "spacing = 0.02\nspaceing = 0.01"),
            Some(4),
            "unknown field",
        ),
        (
            "unknown-table",
            format!("{GOOD}\n[physiks]\nsound_speed = 12\n"),
            Some(18),
            "unknown field",
        ),
        (
            "wrong-type",
            replace("spacing = 0.02", "spacing = \"fine\""),
            Some(3),
            "invalid type",
        ),
        (
            "wrong-array-length",
            replace("size = [0.4, 0.3, 0.2]", "size = [0.4, 0.3]"),
            Some(6),
            "length",
        ),
        (
            "negative-spacing",
            replace("spacing = 0.02", "spacing = -0.02"),
            Some(3),
            "positive",
        ),
        (
            "zero-spacing",
            replace("spacing = 0.02", "spacing = 0.0"),
            Some(3),
            "positive",
        ),
        (
            "nan-spacing",
            replace("spacing = 0.02", "spacing = nan"),
            Some(3),
            "NaN",
        ),
        (
            "infinite-radius",
            replace("radius = 0.08", "radius = inf"),
            Some(15),
            "NaN or infinite",
        ),
        (
            "tiny-tank",
            replace("size = [0.4, 0.3, 0.2]", "size = [0.4, 0.01, 0.2]"),
            Some(6),
            "4 particle spacings",
        ),
        (
            "huge-tank",
            replace("size = [0.4, 0.3, 0.2]", "size = [400.0, 300.0, 200.0]"),
            Some(6),
            "more than any device",
        ),
        (
            "wheel-outside",
            replace("centre = [0.25, 0.15, 0.1]", "centre = [0.35, 0.15, 0.1]"),
            Some(14),
            "outside the tank",
        ),
        (
            "water-in-walls",
            replace("max = [0.1, 0.2, 0.2]", "max = [0.1, 0.2, 0.3]"),
            Some(10),
            "overlaps the walls",
        ),
        (
            "water-inverted",
            replace("max = [0.1, 0.2, 0.2]", "max = [-0.1, 0.2, 0.2]"),
            Some(10),
            "not below",
        ),
        (
            "unknown-shape",
            replace("shape = \"cross\"", "shape = \"star\""),
            Some(13),
            "unknown variant",
        ),
        (
            "negative-restitution",
            format!("{GOOD}\n[physics]\nrestitution = -0.5\n"),
            Some(19),
            "restitution",
        ),
        (
            "zero-frames",
            format!("{GOOD}\n[time]\nframes = 0\n"),
            Some(19),
            "at least 1",
        ),
        (
            "negative-frames",
            format!("{GOOD}\n[time]\nframes = -3\n"),
            Some(19),
            "invalid value",
        ),
        (
            "huge-courant",
            format!("{GOOD}\n[time]\ncourant_acoustic = 50.0\n"),
            Some(19),
            "courant_acoustic",
        ),
        (
            "missing-table",
            GOOD.replace("[particles]\nspacing = 0.02\n", ""),
            None,
            "missing field `particles`",
        ),
        (
            "huge-image",
            format!("{GOOD}\n[render]\nwidth = 100000\n"),
            Some(19),
            "8192",
        ),
        (
            "unknown-style",
            format!("{GOOD}\n[render]\nstyle = \"glass\"\n"),
            Some(19),
            "unknown variant",
        ),
        (
            "wide-smoothing",
            format!("{GOOD}\n[render.surface]\nsmoothing_radius = 50.0\n"),
            Some(19),
            "smoothing_radius",
        ),
        (
            "restless-shifting",
            format!("{GOOD}\n[physics]\nshifting = 0.5\n"),
            Some(19),
            "physics.shifting",
        ),
        (
            "syrupy-water",
            format!("{GOOD}\n[physics]\nartificial_viscosity = 2.0\n"),
            Some(19),
            "physics.artificial_viscosity",
        ),
        (
            "floor-weight-with-the-seeds-gradient",
            format!("{GOOD}\n[physics]\nwall_weight = \"floor\"\nmethod = \"seed\"\n"),
            Some(19),
            "gradient = \"symmetric\"",
        ),
        (
            "floor-weight-without-gravity",
            format!("{GOOD}\n[physics]\nwall_weight = \"floor\"\ngravity = [0.0, 0.0, 0.0]\n"),
            Some(19),
            "give physics.gravity",
        ),
        (
            "floor-weight-with-wall-particles",
            format!(
                "{}\n[physics]\nwall_weight = \"floor\"\nmethod = \"stabilized\"\n",
                GOOD.replace("[tank]\n", "[tank]\nboundary = \"particles\"\n")
            ),
            Some(20),
            "drop tank.boundary = \"particles\"",
        ),
        (
            "reconstruction-without-viscosity",
            format!("{GOOD}\n[physics]\nviscosity_reconstruction = true\nmethod = \"seed\"\n"),
            Some(19),
            "physics.artificial_viscosity",
        ),
        (
            "unknown-gradient",
            format!("{GOOD}\n[physics]\ngradient = \"central\"\n"),
            Some(19),
            "unknown variant",
        ),
        (
            "spinning-camera",
            format!("{GOOD}\n[render.camera]\norbit_deg_per_s = nan\n"),
            Some(19),
            "orbit_deg_per_s",
        ),
        ("empty", String::new(), None, "empty"),
        (
            "still-inflow",
            format!(
                "{GOOD}\n[inflow]\ncentre = [0.1, 0.1, 0.1]\nvelocity = [0.0, 0.0, 0.0]\n\
                 size = [0.05, 0.05]\n"
            ),
            Some(20),
            "inflow's speed",
        ),
        (
            "inverted-drain",
            format!("{GOOD}\n[drain]\nmin = [0.2, 0.0, 0.0]\nmax = [0.1, 0.1, 0.1]\n"),
            Some(20),
            "not below its max",
        ),
    ]
}

#[test]
fn every_broken_scenario_names_file_line_and_fix() {
    let table = broken();
    assert!(table.len() >= 20);
    for (name, text, line, word) in table {
        let e = error_of(name, &text);
        let message = e.to_string();
        assert!(
            message.contains(&format!("{name}.toml")),
            "{name}: no file in `{message}`"
        );
        assert_eq!(e.line, line, "{name}: wrong line in `{message}`");
        assert!(
            message.contains(word),
            "{name}: `{word}` missing from `{message}`"
        );
        assert!(message.contains("Fix:"), "{name}: no fix in `{message}`");
        assert!(
            !message.contains('\n'),
            "{name}: not one paragraph: `{message}`"
        );
    }
}

#[test]
fn a_missing_file_and_a_directory_are_named() {
    let e = load("/nonexistent/nowhere.toml", &[]).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/nowhere.toml"), "{e}");
    assert!(e.to_string().contains("cannot read"), "{e}");
    let dir = std::env::temp_dir().join(format!("mps-wheel-dir-{}.toml", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let e = load(dir.to_str().unwrap(), &[]).unwrap_err();
    assert!(e.to_string().contains("is a directory"), "{e}");
}

#[test]
fn overrides_apply_and_their_errors_name_the_override() {
    let path = write("overrides", GOOD);
    let set = |k: &str, v: &str| vec![(k.to_string(), v.to_string())];
    let (s, _) = load(path.to_str().unwrap(), &set("particles.spacing", "0.015")).unwrap();
    assert_eq!(s.particles.spacing, 0.015);
    let (s, _) = load(path.to_str().unwrap(), &set("physics.sound_speed", "20")).unwrap();
    assert_eq!(s.physics.sound_speed, 20.0);
    let e = load(path.to_str().unwrap(), &set("particles.spacing", "-1")).unwrap_err();
    assert!(
        e.to_string().starts_with("--set particles.spacing=-1"),
        "{e}"
    );
    let e = load(path.to_str().unwrap(), &set("particles.spaceing", "0.1")).unwrap_err();
    assert!(e.to_string().contains("unknown field"), "{e}");
}

#[test]
fn overrides_reach_an_entry_of_an_array_of_tables_by_index() {
    let path = write("array-overrides", GOOD);
    let set = |k: &str, v: &str| vec![(k.to_string(), v.to_string())];
    let (s, _) = load(
        path.to_str().unwrap(),
        &set("water.0.max", "[0.1, 0.1, 0.1]"),
    )
    .unwrap();
    assert_eq!(s.water[0].max, [0.1, 0.1, 0.1]);
    let e = load(
        path.to_str().unwrap(),
        &set("water.3.max", "[0.1, 0.1, 0.1]"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("`water` is a list"), "{e}");
    // An element of an array of values by its index.
    let (s, _) = load(path.to_str().unwrap(), &set("water.0.max.1", "0.05")).unwrap();
    assert_eq!(s.water[0].max[1], 0.05);
    let e = load(path.to_str().unwrap(), &set("water.0.max.3", "0.05")).unwrap_err();
    assert!(e.to_string().contains("`water.0.max` is a list"), "{e}");
    let e = load(path.to_str().unwrap(), &set("water.0", "1")).unwrap_err();
    assert!(e.to_string().contains("`water` is a list"), "{e}");
    let e = load(path.to_str().unwrap(), &set("particles.spacing.x", "0.1")).unwrap_err();
    assert!(
        e.to_string().contains("`particles.spacing` is a value"),
        "{e}"
    );
}

#[test]
fn the_seed_method_sets_its_options_and_the_scenarios_own_win() {
    let path = write("method", GOOD);
    let load_with = |sets: &[(&str, &str)]| {
        let sets: Vec<_> = sets
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        load(path.to_str().unwrap(), &sets).unwrap().0.physics
    };
    // Under the default method, where the walls are fields and the wheel feels the
    // pressure, the floor holds the weight; a wheel driven by impulses alone, or none,
    // leaves it shared.
    let stabilized = Physics {
        wall_weight: WallWeight::Floor,
        ..Physics::default()
    };
    assert_eq!(load_with(&[]), stabilized);
    assert_eq!(load_with(&[("physics.method", "stabilized")]), stabilized);
    assert_eq!(
        load_with(&[("wheel.coupling", "\"impulse\"")]),
        Physics::default()
    );
    let no_wheel = write("method-no-wheel", GOOD.split("[wheel]").next().unwrap());
    let (s, _) = load(no_wheel.to_str().unwrap(), &[]).unwrap();
    assert_eq!(s.physics, Physics::default());
    assert_eq!(
        load_with(&[("tank.boundary", "\"particles\"")]),
        Physics::default()
    );
    assert_eq!(
        load_with(&[("physics.gradient", "\"minimum\"")]).wall_weight,
        WallWeight::Shared
    );
    assert_eq!(
        load_with(&[("physics.gravity", "[0.0, 0.0, 0.0]")]).wall_weight,
        WallWeight::Shared
    );
    assert_eq!(
        load_with(&[("physics.wall_weight", "\"shared\"")]),
        Physics::default()
    );
    let seed = load_with(&[("physics.method", "seed")]);
    assert_eq!(seed, Physics::seed());
    assert_eq!(seed.gradient, GradientForm::Minimum);
    assert_eq!(seed.artificial_viscosity, 0.0);
    assert!(!seed.hydrostatic_start);
    let default = Physics::default();
    assert_eq!(default.gradient, GradientForm::Symmetric);
    assert_eq!(default.artificial_viscosity, 0.2);
    assert!(default.hydrostatic_start);
    let own = load_with(&[
        ("physics.method", "seed"),
        ("physics.artificial_viscosity", "0.05"),
    ]);
    assert_eq!(own.artificial_viscosity, 0.05);
    assert_eq!(own.gradient, GradientForm::Minimum);
    let e = load(
        path.to_str().unwrap(),
        &[("physics.method".to_string(), "best".to_string())],
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown variant"), "{e}");
}

#[test]
fn shipped_scenarios_load() {
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if let Err(e) = load(path.to_str().unwrap(), &[]) {
            panic!("{e}");
        }
    }
}
