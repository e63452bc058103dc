//! `docs/architecture.md` draws the crates' dependencies as a list, one crate a line, each
//! naming the workspace crates it depends on. This test reads every crate's `Cargo.toml` and
//! holds the drawing to it, so the document cannot drift from the build: the workspace
//! crates a crate depends on are exactly those its line names (a line ending in "and the crates
//! below them" may depend on any crate listed below it too), and every dependency points down
//! the list.
//!
//! Reports are typed `Serialize` structs built in the library (`sta_design::report`,
//! `sta_sweep::report`, `sta_track::document`); a second test holds the front ends and the report code to it: no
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

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The places `text` reads field `field` of an expression named one of `owners` (`plant.l`,
/// `spec.m[0]`), a method call (`plant.l()`) not counting: `(line, the line)`.
fn field_reads(text: &str, owners: &[&str], field: &str) -> Vec<(usize, String)> {
    let mut hits = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("//") {
            continue;
        }
        for owner in owners {
            let needle = format!("{owner}.{field}");
            let mut from = 0;
            while let Some(at) = line[from..].find(&needle) {
                let start = from + at;
                let end = start + needle.len();
                let before = line[..start].chars().next_back();
                let after = line[end..].chars().next();
                // a name in a string or in backquotes (a design file's `plant.l`) is no read
                let word_start = !before
                    .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '"' || c == '`');
                let word_end = !after.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '(');
                if word_start && word_end {
                    hits.push((i + 1, line.trim().to_string()));
                }
                from = end;
            }
        }
    }
    hits
}

/// Above the core, a plant is its kind and its parameters (`sta_design::PlantKind`): no front
/// end reads a plant's lengths or masses as fields (`plant.l`), only the plant kinds in
/// `crates/sta-design/src/plants/` know what their parameters mean; and nothing downcasts a
/// plant (`as_any`): the simulator's fast kernel is offered by the plant (`Plant::kernel`).
#[test]
fn no_front_end_reads_a_plants_fields_and_nothing_downcasts_a_plant() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in [
        "crates/sta-cli/src",
        "crates/sta-design/src",
        "crates/sta-sweep/src",
        "crates/sta-track/src",
        "crates/sta-plot/src",
        "python/src",
        "examples",
    ] {
        rust_files(&root.join(dir), &mut files);
    }
    assert!(files.len() > 20, "the front ends' sources are found");
    let owners = [
        "plant",
        "spec",
        "plant_spec",
        "truth",
        "truth_spec",
        "design",
        "model",
        "base",
        "self.spec",
        "s",
        "p",
    ];
    let mut offences = Vec::new();
    for f in &files {
        let rel = f
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        if rel.starts_with("crates/sta-design/src/plants/") {
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap();
        for field in ["l", "m"] {
            for (line, code) in field_reads(&text, &owners, field) {
                offences.push(format!("{rel}:{line}: {code}"));
            }
        }
    }
    assert!(
        offences.is_empty(),
        "a plant's fields read above the core (ask its PlantKind):\n{}",
        offences.join("\n")
    );
    let mut casts = Vec::new();
    let mut all = Vec::new();
    rust_files(&root.join("crates"), &mut all);
    rust_files(&root.join("python/src"), &mut all);
    for f in &all {
        let text = std::fs::read_to_string(f).unwrap();
        if text.contains("as_any") {
            casts.push(f.strip_prefix(root).unwrap().display().to_string());
        }
    }
    assert!(casts.is_empty(), "as_any downcasts: {casts:?}");
}

#[test]
fn the_field_scan_sees_a_field_read_and_not_a_method_call() {
    let text = "let a = plant.l[0];\nlet b = truth.l();\nlet c = spec.m;\nlet d = myplant.l;";
    let hits = field_reads(text, &["plant", "truth", "spec"], "l");
    assert_eq!(hits.len(), 1);
    assert_eq!(hits[0].0, 1);
    assert_eq!(field_reads(text, &["spec"], "m").len(), 1);
}

#[test]
fn reports_are_typed_not_built_by_hand() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in [
        "crates/sta-cli/src",
        "crates/sta-design/src/report",
        "crates/sta-track/src",
    ] {
        rust_files(&root.join(dir), &mut files);
    }
    for file in [
        "crates/sta-design/src/designed.rs",
        "crates/sta-sweep/src/report.rs",
        "python/src/protocol.rs",
        "python/src/simulate.rs",
        "python/src/sweep.rs",
        "python/src/track.rs",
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

/// The error types of the library crates, each owned by one crate (`sta-design` owns
/// `DesignError`).
const LIBRARY_ERRORS: &[&str] = &[
    "CoreError",
    "OptimError",
    "SolverFailure",
    "ExactError",
    "ShootingError",
    "ShootingFailure",
    "sta_exact::Failure",
    "SimError",
    "SweepError",
    "MinTimeError",
    "PlotError",
    "TrackError",
    "DesignError",
];

/// The places `text` names a variant of one of `types` (`SimError::InvalidInput`, or any
/// path through an alias `use …::OptimError as O`), comments aside: `(line, the line)`.
fn variant_names(text: &str, types: &[&str]) -> Vec<(usize, String)> {
    let code: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with("//"))
        .collect();
    let mut names: Vec<String> = types.iter().map(|t| t.to_string()).collect();
    for (_, line) in &code {
        for t in types {
            if let Some(at) = line.find(&format!("{t} as ")) {
                let alias: String = line[at + t.len() + 4..]
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                names.push(alias);
            }
        }
    }
    let mut hits = Vec::new();
    for (i, line) in &code {
        let named = names.iter().any(|n| {
            let needle = format!("{n}::");
            line.match_indices(&needle).any(|(at, _)| {
                let before = line[..at].chars().next_back();
                let after = line[at + needle.len()..].chars().next();
                !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                    && after.is_some_and(|c| c.is_ascii_uppercase())
            })
        });
        if named {
            hits.push((i + 1, line.trim().to_string()));
        }
    }
    hits
}

/// Each crate's error classifies itself (`verdict()`, `sta_core::Verdict`): the design facade,
/// the command line and the Python package choose exit codes, exceptions and statuses from the
/// verdict, and never name another crate's error variants (which would have to follow every
/// change of them).
#[test]
fn front_ends_never_name_another_crates_error_variants() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut offences = Vec::new();
    let mut scanned = 0;
    for dir in ["crates/sta-design/src", "crates/sta-cli/src", "python/src"] {
        let own: &[&str] = if dir == "crates/sta-design/src" {
            &["DesignError"]
        } else {
            &[]
        };
        let foreign: Vec<&str> = LIBRARY_ERRORS
            .iter()
            .copied()
            .filter(|t| !own.contains(t))
            .collect();
        let mut files = Vec::new();
        rust_files(&root.join(dir), &mut files);
        for f in &files {
            scanned += 1;
            let text = std::fs::read_to_string(f).unwrap();
            for (line, code) in variant_names(&text, &foreign) {
                let rel = f.strip_prefix(root).unwrap().display().to_string();
                offences.push(format!("{rel}:{line}: {code}"));
            }
        }
    }
    assert!(
        scanned > 30,
        "the front ends' sources are found ({scanned})"
    );
    assert!(
        offences.is_empty(),
        "another crate's error variants named (ask its verdict()):\n{}",
        offences.join("\n")
    );
}

#[test]
fn the_variant_scan_sees_a_variant_and_an_alias_and_not_a_type() {
    let text = "\
use sta_optim::OptimError as O;
match e { O::Infeasible { .. } => 2, _ => 4 }
// SimError::NonFinite in a comment
let e: SimError = make();
matches!(e, SimError::NonFinite { .. })
let v = e.verdict();
let w = MySimError::Other;";
    let hits = variant_names(text, &["OptimError", "SimError"]);
    let lines: Vec<usize> = hits.iter().map(|h| h.0).collect();
    assert_eq!(lines, [2, 5], "{hits:?}");
}
