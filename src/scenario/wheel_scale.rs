//! The wheel's blade width, thickness and lip are counted in particles, so a run that
//! overrides `particles.spacing` gets another wheel unless it sets them too. `note` says so,
//! with the counts that keep the file's wheel.

use super::{parse, Scenario, Source};

/// For a scenario with a wheel whose `--set` overrides change the spacing but not all of
/// the wheel's particle counts: what the wheel becomes, and the overrides that keep the
/// scenario file's wheel (the nearest whole counts). `None` otherwise.
pub fn note(source: &Source, scenario: &Scenario) -> Option<String> {
    let wheel = scenario.wheel.as_ref()?;
    let own = parse(&Source {
        overrides: Vec::new(),
        ..source.clone()
    })
    .ok()?;
    let (file_spacing, spacing) = (own.particles.spacing, scenario.particles.spacing);
    if (file_spacing - spacing).abs() <= 1e-9 * file_spacing {
        return None;
    }
    let set = |key: &str| source.overrides.iter().any(|(k, _)| k == key);
    let counts = [
        ("blade_width", f64::from(wheel.blade_width)),
        ("blade_thickness", f64::from(wheel.blade_thickness)),
        ("lip", f64::from(wheel.lip)),
    ];
    let unset: Vec<_> = counts
        .iter()
        .filter(|(key, count)| *count != 0.0 && !set(&format!("wheel.{key}")))
        .collect();
    if unset.is_empty() {
        return None;
    }
    let scale = file_spacing / spacing;
    let lengths = unset
        .iter()
        .map(|(key, count)| {
            format!(
                "{key} {:.4} m instead of {:.4} m",
                count.abs() * spacing,
                count.abs() * file_spacing
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let keep = unset
        .iter()
        .map(|(key, count)| format!("--set wheel.{key}={}", scaled_count(*count, scale)))
        .collect::<Vec<_>>()
        .join(" ");
    Some(format!(
        "note: {}: particles.spacing is {spacing} m here and {file_spacing} m in the file, and \
         the wheel's sizes are counted in particles, so its {lengths}; to keep the file's \
         wheel, add {keep}",
        source.path.display()
    ))
}

/// A particle count scaled to another spacing: the nearest whole count, at least one, with
/// the count's sign (a negative lip stands on the blade's other face).
fn scaled_count(count: f64, scale: f64) -> f64 {
    (count.abs() * scale).round().max(1.0).copysign(count)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load;

    fn overrides(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn a_finer_spacing_names_the_counts_that_keep_the_wheel() {
        // `cross` at 12.5 mm: blades 12 wide, 1 thick, a lip of 2.
        let (scenario, source) =
            load("cross", &overrides(&[("particles.spacing", "0.00625")])).unwrap();
        let text = note(&source, &scenario).expect("a note");
        for expected in [
            "--set wheel.blade_width=24",
            "--set wheel.blade_thickness=2",
            "--set wheel.lip=4",
            "instead of 0.0125 m",
        ] {
            assert!(text.contains(expected), "{expected} not in: {text}");
        }
        // Only what is still unset is named.
        let (scenario, source) = load(
            "cross",
            &overrides(&[
                ("particles.spacing", "0.00625"),
                ("wheel.blade_width", "24"),
            ]),
        )
        .unwrap();
        let text = note(&source, &scenario).expect("a note");
        assert!(!text.contains("blade_width") && text.contains("blade_thickness=2"));
    }

    #[test]
    fn a_scaled_count_keeps_its_sign_and_at_least_one_particle() {
        assert_eq!(scaled_count(2.0, 2.0), 4.0);
        assert_eq!(scaled_count(-1.0, 2.0), -2.0);
        assert_eq!(scaled_count(1.0, 0.4), 1.0);
        assert_eq!(scaled_count(-1.0, 0.4), -1.0);
    }

    #[test]
    fn no_note_without_a_new_spacing_a_wheel_or_a_count_left_unset() {
        let none = |name: &str, pairs: &[(&str, &str)]| {
            let (scenario, source) = load(name, &overrides(pairs)).unwrap();
            note(&source, &scenario)
        };
        assert_eq!(none("cross", &[]), None);
        assert_eq!(none("cross", &[("particles.spacing", "0.0125")]), None);
        assert_eq!(none("dam-break", &[("particles.spacing", "0.005")]), None);
        let all = [
            ("particles.spacing", "0.00625"),
            ("wheel.blade_width", "24"),
            ("wheel.blade_thickness", "2"),
            ("wheel.lip", "4"),
        ];
        assert_eq!(none("cross", &all), None);
    }
}
