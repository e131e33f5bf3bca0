//! The shape of `src/`: no import circle among its files, no product module importing a
//! study (`src/studies/`), no function longer than 80 lines. Read from the source text
//! (`use crate::...`, `crate::...` and `super::...` paths), as a reviewer would, so it
//! runs without compiling anything.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const LONGEST_FUNCTION: usize = 80;

/// Every `.rs` file under `src/`, by its path relative to `src/`, with its text.
fn sources() -> BTreeMap<String, String> {
    fn walk(dir: &Path, root: &Path, out: &mut BTreeMap<String, String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, root, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let name = path
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                out.insert(name, std::fs::read_to_string(&path).unwrap());
            }
        }
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = BTreeMap::new();
    walk(&root, &root, &mut out);
    out
}

/// The module path of a file: `sim/mod.rs` -> [sim], `sim/grid.rs` -> [sim, grid].
fn module_of(file: &str) -> Vec<String> {
    let mut parts: Vec<String> = file
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The file that defines the longest prefix of a module path.
fn file_of(files: &BTreeMap<String, String>, path: &[String]) -> Option<String> {
    (1..=path.len()).rev().find_map(|k| {
        let base = path[..k].join("/");
        [format!("{base}.rs"), format!("{base}/mod.rs")]
            .into_iter()
            .find(|f| files.contains_key(f))
    })
}

/// The text without `#[cfg(test)] mod ... { ... }` blocks and without comments.
fn product_text(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        let Some(open) = after.find('{') else {
            rest = "";
            break;
        };
        let mut depth = 0;
        let mut end = after.len();
        for (k, c) in after[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    out.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `a::b::{c, d::e}` after a `crate::` or `super::`, as module paths.
fn paths_after(text: &str, keyword: &str) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find(keyword) {
        let before = rest[..at].chars().last();
        rest = &rest[at + keyword.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let head: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        let prefix: Vec<String> = head
            .split("::")
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let tail = &rest[head.len()..];
        if tail.starts_with('{') && head.ends_with("::") {
            let group = &tail[1..tail.find('}').unwrap_or(tail.len() - 1)];
            for item in group.split(',') {
                let item = item
                    .split(" as ")
                    .next()
                    .unwrap()
                    .trim()
                    .trim_start_matches('{');
                if !item.is_empty() && item != "self" {
                    let mut path = prefix.clone();
                    path.extend(item.split("::").map(String::from));
                    found.push(path);
                }
            }
        }
        found.push(prefix);
    }
    found
}

/// Which files each file imports.
fn imports(files: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    files
        .iter()
        .map(|(file, text)| {
            let text = product_text(text);
            let me = module_of(file);
            let mut to = BTreeSet::new();
            for path in paths_after(&text, "crate::") {
                to.extend(file_of(files, &path));
            }
            let parent = &me[..me.len().saturating_sub(1)];
            for path in paths_after(&text, "super::") {
                let mut full = parent.to_vec();
                full.extend(path);
                to.extend(file_of(files, &full));
            }
            to.remove(file);
            (file.clone(), to)
        })
        .collect()
}

/// Files that reach themselves through imports, one group per circle.
fn circles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<BTreeSet<String>> {
    let reach = |from: &String| {
        let mut seen = BTreeSet::new();
        let mut todo: Vec<&String> = edges[from].iter().collect();
        while let Some(f) = todo.pop() {
            if seen.insert(f.clone()) {
                todo.extend(edges.get(f).into_iter().flatten());
            }
        }
        seen
    };
    let reached: BTreeMap<&String, BTreeSet<String>> =
        edges.keys().map(|f| (f, reach(f))).collect();
    let mut groups: Vec<BTreeSet<String>> = Vec::new();
    for (f, r) in &reached {
        if !r.contains(*f) {
            continue;
        }
        let group: BTreeSet<String> = r
            .iter()
            .filter(|g| reached[g].contains(*f))
            .cloned()
            .collect();
        if !groups.contains(&group) {
            groups.push(group);
        }
    }
    groups
}

fn is_study(file: &str) -> bool {
    file.starts_with("studies/")
}

#[test]
fn no_import_circle_among_the_source_files() {
    let files = sources();
    let found = circles(&imports(&files));
    assert!(found.is_empty(), "import circles: {found:?}");
}

#[test]
fn no_product_module_imports_a_study() {
    let files = sources();
    let bad: Vec<(String, String)> = imports(&files)
        .into_iter()
        .filter(|(f, _)| !is_study(f) && f != "main.rs" && f != "lib.rs")
        .flat_map(|(f, to)| {
            to.into_iter()
                .filter(|t| is_study(t))
                .map(move |t| (f.clone(), t))
        })
        .collect();
    assert!(bad.is_empty(), "product files importing studies: {bad:?}");
}

/// (file, function, lines) of every function over the limit.
fn long_functions(files: &BTreeMap<String, String>) -> Vec<(String, String, usize)> {
    let mut long = Vec::new();
    for (file, text) in files {
        let text = product_text(text);
        let lines: Vec<&str> = text.lines().collect();
        let mut i = 0;
        while i < lines.len() {
            let words: Vec<&str> = lines[i].split_whitespace().collect();
            let Some(k) = words.iter().position(|w| *w == "fn") else {
                i += 1;
                continue;
            };
            let name = words
                .get(k + 1)
                .map_or("", |w| w.split(['(', '<']).next().unwrap());
            let (mut depth, mut j, mut opened) = (0i64, i, false);
            while j < lines.len() {
                depth +=
                    lines[j].matches('{').count() as i64 - lines[j].matches('}').count() as i64;
                opened |= lines[j].contains('{');
                if (opened && depth <= 0) || (!opened && lines[j].trim_end().ends_with(';')) {
                    break;
                }
                j += 1;
            }
            if opened && j + 1 - i > LONGEST_FUNCTION {
                long.push((file.clone(), name.to_string(), j + 1 - i));
            }
            i = if opened { j + 1 } else { i + 1 };
        }
    }
    long
}

#[test]
fn no_function_is_longer_than_eighty_lines() {
    let long = long_functions(&sources());
    assert!(
        long.is_empty(),
        "functions over {LONGEST_FUNCTION} lines: {long:?}"
    );
}

#[test]
fn the_check_sees_a_circle_a_study_import_and_a_long_function() {
    let mut files = BTreeMap::new();
    files.insert("a.rs".to_string(), "use crate::b::Thing;\n".to_string());
    files.insert(
        "b.rs".to_string(),
        "use crate::studies::bench::{speed, grid::Point};\nfn f() { crate::a::g(); }\n".to_string(),
    );
    files.insert("studies/bench/mod.rs".to_string(), String::new());
    files.insert(
        "c/mod.rs".to_string(),
        "use super::a::x;\n#[cfg(test)]\nmod tests { use crate::b; }\n".to_string(),
    );
    let edges = imports(&files);
    assert_eq!(
        circles(&edges),
        [BTreeSet::from(["a.rs".into(), "b.rs".into()])]
    );
    assert!(edges["b.rs"].contains("studies/bench/mod.rs"));
    assert_eq!(edges["c/mod.rs"], BTreeSet::from(["a.rs".to_string()]));
    let body = format!(
        "fn long() {{\n{}}}\nfn short() {{\n}}\n",
        "    x;\n".repeat(80)
    );
    files.insert("d.rs".into(), body);
    assert_eq!(
        long_functions(&files),
        [("d.rs".to_string(), "long".to_string(), 82)]
    );
}
