//! The layout of the integration tests: every package's `tests/` builds one test binary, a
//! directory with a `main.rs` that declares each file beside it as a module. One binary per
//! package is one link at the optimised test profile instead of one per file (the clean test
//! build's cost, `docs/benchmarks.md` "Build and test times"). A file added beside `main.rs`
//! without its `mod` line would never be compiled, so its tests would silently not run; a
//! file added directly under `tests/` would be a binary of its own again.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The `tests/` directories of the root package and of every crate.
fn test_dirs(root: &Path) -> Vec<PathBuf> {
    let mut dirs = vec![root.join("tests")];
    for entry in std::fs::read_dir(root.join("crates")).expect("crates/") {
        let tests = entry.expect("a directory entry").path().join("tests");
        if tests.is_dir() {
            dirs.push(tests);
        }
    }
    dirs
}

/// The `.rs` files directly in `dir`, by stem.
fn rust_files(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .expect("a readable directory")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "rs"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect()
}

/// The modules `main.rs` declares (`mod NAME;` at the start of a line).
fn declared(main: &Path) -> BTreeSet<String> {
    std::fs::read_to_string(main)
        .expect("a readable main.rs")
        .lines()
        .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';'))
        .map(str::to_string)
        .collect()
}

#[test]
fn each_package_has_one_test_binary_that_declares_all_its_files() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for tests in test_dirs(root) {
        let loose = rust_files(&tests);
        assert!(
            loose.is_empty(),
            "{}: {loose:?} would each be a test binary of their own; make them modules of the \
             package's one test binary (a directory with main.rs)",
            tests.display()
        );
        let binaries: Vec<PathBuf> = std::fs::read_dir(&tests)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join("main.rs").is_file())
            .collect();
        assert_eq!(binaries.len(), 1, "{}: {binaries:?}", tests.display());
        let dir = &binaries[0];
        let mut files = rust_files(dir);
        files.remove("main");
        let modules = declared(&dir.join("main.rs"));
        let missing: Vec<_> = files.difference(&modules).collect();
        assert!(
            missing.is_empty(),
            "{}/main.rs does not declare {missing:?}: their tests would never run",
            dir.display()
        );
    }
}
