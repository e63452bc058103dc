//! The JSON of every report command keeps its keys and values: `tests/fixtures/commands_json.json`
//! holds the output of `design` (a linear, an exact, an optimised, a shooting and a robust
//! crane design), `sweep` (a pendulum and a chain), `optimal-tf`, `map`, `min-time` and `track`
//! as the commands printed them before their reports were typed structs of the library. Every
//! key there must be printed again with the same value (numbers to 1e-9 relative or 1e-12
//! absolute; wall times — the map's, the optimiser's — as keys only); a key the output gains must be one of
//! [`ADDED`]. The design's keys are also those of Python's `Protocol.report`
//! (`python/tests/test_sta.py` reads this fixture and [`DESIGN_ADDED`]'s keys).

use crate::common;

use serde_json::Value;

/// Keys a design's JSON gained from the shared report (Python's report had them).
const DESIGN_ADDED: &[&str] = &["label", "links"];

/// Keys (paths) the commands gained: the design's label and link count, and a chain's masses
/// in the sweeps' `params` (from the plant's own report entries).
const ADDED: &[&str] = &[
    "label",
    "links",
    "params.m",
    "params.plant_m",
    "params.drive_f_max_n",
];

fn fixture() -> Vec<(String, Vec<String>, i32, Value)> {
    common::json_diff::cases(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/commands_json.json"
    ))
}

fn same_number(path: &str, a: f64, b: f64) -> bool {
    // wall times are keys only
    path == "seconds"
        || path.ends_with("time_s")
        || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-12
}

#[test]
fn every_command_json_keeps_every_key_and_value() {
    let mut found = Vec::new();
    for (name, args, code, old) in fixture() {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (got, out, err) = common::run(&args);
        assert_eq!(got, code, "{name}: sta {}: {err}", args.join(" "));
        let new: Value = serde_json::from_str(&out).expect("JSON");
        let mut diff = Vec::new();
        common::json_diff::compare(&old, &new, "", ADDED, &same_number, &mut diff);
        found.extend(diff.into_iter().map(|d| format!("{name}: {d}")));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn a_design_json_has_exactly_the_report_keys() {
    for (name, args, _, old) in fixture().into_iter().filter(|c| c.1[0] == "design") {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let new: Value = serde_json::from_slice(&common::ok(&args)).expect("JSON");
        let keys = |v: &Value| {
            let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
            k.sort();
            k
        };
        let mut want = keys(&old);
        want.extend(DESIGN_ADDED.iter().map(|s| s.to_string()));
        want.sort();
        assert_eq!(keys(&new), want, "{name}");
        assert_eq!(
            new["links"],
            Value::from(if name.contains("chain") || name.contains("crane") {
                2
            } else {
                1
            }),
            "{name}"
        );
        assert_eq!(keys(&new["params"]), keys(&old["params"]), "{name}");
    }
}
