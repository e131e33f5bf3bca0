//! The shipped scenarios, compiled into the binary so that `--scenario NAME` works from any
//! directory and after `cargo install`. The list is explicit; a test fails when it and the
//! files in `scenarios/` drift apart.

/// A shipped scenario: its name (the file's stem) and the text of `scenarios/NAME.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shipped {
    pub name: &'static str,
    pub text: &'static str,
}

macro_rules! shipped {
    ($($name:literal),* $(,)?) => {
        [$(Shipped {
            name: $name,
            text: include_str!(concat!("../../scenarios/", $name, ".toml")),
        }),*]
    };
}

/// Every file of `scenarios/`, by name, sorted.
pub const SHIPPED: [Shipped; 7] = shipped!(
    "cross",
    "cross-drop",
    "cross-stream",
    "dam-break",
    "hydrostatic",
    "x",
    "x-jet",
);

/// The shipped scenario called `name`.
pub fn shipped(name: &str) -> Option<&'static Shipped> {
    SHIPPED.iter().find(|s| s.name == name)
}

impl Shipped {
    /// The first sentence of the file's leading comment, on one line.
    pub fn summary(&self) -> String {
        let comment: Vec<&str> = self
            .text
            .lines()
            .map_while(|l| l.strip_prefix('#'))
            .map(str::trim)
            .collect();
        let text = comment.join(" ");
        match text.find(". ") {
            Some(end) => text[..=end].to_string(),
            None => text,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn the_embedded_scenarios_equal_the_files_in_scenarios() {
        let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
        let files: BTreeMap<String, String> = std::fs::read_dir(folder)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .map(|p| {
                let name = p.file_stem().unwrap().to_string_lossy().into_owned();
                (name, std::fs::read_to_string(&p).unwrap())
            })
            .collect();
        let embedded: BTreeMap<String, String> = SHIPPED
            .iter()
            .map(|s| (s.name.to_string(), s.text.to_string()))
            .collect();
        assert_eq!(
            files.keys().collect::<Vec<_>>(),
            embedded.keys().collect::<Vec<_>>(),
            "scenarios/ and scenario::SHIPPED list different scenarios: add the file to SHIPPED"
        );
        assert_eq!(
            files, embedded,
            "an embedded scenario differs from its file"
        );
        let names: Vec<&str> = SHIPPED.iter().map(|s| s.name).collect();
        assert!(names.is_sorted(), "SHIPPED is sorted by name");
    }

    #[test]
    fn each_shipped_scenario_parses_and_has_a_one_line_summary() {
        for s in &SHIPPED {
            let source = super::super::Source {
                path: format!("scenarios/{}.toml", s.name).into(),
                text: s.text.into(),
                overrides: Vec::new(),
            };
            super::super::parse(&source).unwrap_or_else(|e| panic!("{e}"));
            let summary = s.summary();
            assert!(summary.len() > 10 && !summary.contains('\n'), "{summary}");
        }
    }
}
