//! The repository explains itself: its documents, sources, tests and examples cite its own
//! `docs/theory.md` (by section or equation number), never a specification or a path outside
//! the checkout that a user who cloned it does not have.

use std::path::{Path, PathBuf};

/// Every text file under `dir` (recursively) with one of the extensions the project writes.
fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if path.is_dir() {
            // build output and virtual environments are not the project's text
            if !(name == "target" || name.starts_with('.') || name == "__pycache__") {
                text_files(&path, out);
            }
        } else if ["rs", "md", "py", "toml", "json", "txt"]
            .iter()
            .any(|ext| name.ends_with(&format!(".{ext}")))
        {
            out.push(path);
        }
    }
}

#[test]
fn the_project_cites_only_itself() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![
        root.join("README.md"),
        root.join("CHANGELOG.md"),
        root.join("Cargo.toml"),
    ];
    for dir in [
        "docs", "src", "crates", "tests", "examples", "benches", "python",
    ] {
        text_files(&root.join(dir), &mut files);
    }
    assert!(files.len() > 50, "found only {} files", files.len());
    // assembled from pieces so that this file does not match itself
    let outside = [
        ["SPEC", " §"].concat(),
        ["SPEC", "'s"].concat(),
        ["SPEC", ".md"].concat(),
        ["..", "/shared"].concat(),
    ];
    let mut found = Vec::new();
    for file in &files {
        let Ok(text) = std::fs::read_to_string(file) else {
            continue; // not UTF-8: a font or a binary fixture
        };
        for (n, line) in text.lines().enumerate() {
            if outside.iter().any(|o| line.contains(o.as_str())) {
                let rel = file.strip_prefix(root).unwrap_or(file);
                found.push(format!("{}:{}: {}", rel.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "references outside the repository:\n{}",
        found.join("\n")
    );
}
