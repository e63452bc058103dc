//! `docs/architecture.md` draws the crates' dependencies as a list, one crate a line, each
//! naming the workspace crates it depends on. This test reads every crate's `Cargo.toml` and
//! holds the drawing to it, so the document cannot drift from the build: the workspace
//! crates a crate depends on are exactly those its line names (a line ending in "and the crates
//! below them" may depend on any crate listed below it too), and every dependency points down
//! the list.
//!
//! Reports are typed `Serialize` structs built in the library (`sta_design::report`,
//! `sta_sweep::report`); a second test holds the front ends and the report code to it: no
//! JSON built by hand with `serde_json::json!` there.

use std::collections::BTreeSet;
use std::path::Path;

/// The `sta-*` names of the `[dependencies]` table of a crate's `Cargo.toml`.
fn workspace_dependencies(manifest: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(manifest).expect("a readable Cargo.toml");
    let mut in_deps = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
            continue;
        }
        if in_deps && line.starts_with("sta-") {
            let name: String = line
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                .collect();
            out.insert(name);
        }
    }
    out
}

/// The drawing: `(crate, named dependencies, may use everything below)` in its order.
fn drawing() -> Vec<(String, BTreeSet<String>, bool)> {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md"))
            .expect("docs/architecture.md");
    let start = doc.find("```text").expect("the dependency drawing");
    let end = start + 7 + doc[start + 7..].find("```").expect("its end");
    doc[start + 7..end]
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            let name = words.next()?.to_string();
            if !name.starts_with("sta-") {
                return None;
            }
            let rest = line.split_once("──>").map_or("", |(_, r)| r);
            let named = rest
                .split([',', ' ', '('])
                .filter(|w| w.starts_with("sta-"))
                .map(str::to_string)
                .collect();
            Some((name, named, rest.contains("the crates below them")))
        })
        .collect()
}

#[test]
fn the_architecture_drawing_is_the_build() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let drawn = drawing();
    let on_disk: BTreeSet<String> = std::fs::read_dir(root.join("crates"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("Cargo.toml").exists())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    let listed: BTreeSet<String> = drawn.iter().map(|(n, _, _)| n.clone()).collect();
    assert_eq!(listed, on_disk, "every crate is drawn, once");
    for (i, (name, named, below)) in drawn.iter().enumerate() {
        let deps = workspace_dependencies(&root.join("crates").join(name).join("Cargo.toml"));
        let lower: BTreeSet<String> = drawn[i + 1..].iter().map(|(n, _, _)| n.clone()).collect();
        for d in &deps {
            assert!(
                lower.contains(d),
                "{name} depends on {d}, which is not drawn below it"
            );
        }
        if *below {
            assert!(
                named.is_subset(&deps),
                "{name}: drawn {named:?}, Cargo.toml {deps:?}"
            );
        } else {
            assert_eq!(named, &deps, "{name}: the drawing against Cargo.toml");
        }
    }
}

/// The Rust files under `dir` (recursively).
fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn reports_are_typed_not_built_by_hand() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["crates/sta-cli/src", "crates/sta-design/src/report"] {
        rust_files(&root.join(dir), &mut files);
    }
    for file in [
        "crates/sta-design/src/designed.rs",
        "crates/sta-sweep/src/report.rs",
        "python/src/protocol.rs",
        "python/src/simulate.rs",
        "python/src/sweep.rs",
    ] {
        files.push(root.join(file));
    }
    assert!(files.len() > 20, "{} files", files.len());
    let macro_name = concat!("json", "!");
    let found: Vec<String> = files
        .iter()
        .filter(|f| {
            std::fs::read_to_string(f)
                .unwrap_or_else(|e| panic!("{}: {e}", f.display()))
                .contains(macro_name)
        })
        .map(|f| f.display().to_string())
        .collect();
    assert!(
        found.is_empty(),
        "reports built with {macro_name}: {found:?}"
    );
}
