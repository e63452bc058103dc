//! `sta track --measure angle` end to end: the observed tracker's run beside the full-state
//! one in the JSON, the CSV and the Monte Carlo, and nothing new without the flag.

use crate::common;

use serde_json::Value;

use common::run as sta;

const MOVE: [&str; 10] = [
    "track",
    "--l",
    "10",
    "--d",
    "2",
    "--tf",
    "6",
    "--plant-l",
    "10.5",
    "--settle",
];

fn json(extra: &[&str]) -> Value {
    let mut a = MOVE.to_vec();
    a.push("3");
    a.extend(extra);
    a.extend(["--format", "json"]);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

#[test]
fn the_observed_run_is_a_row_beside_the_full_state_one() {
    let v = json(&["--measure", "angle", "--noise-deg", "0.02", "--rate", "200"]);
    assert_eq!(v["params"]["measure"], "angle");
    let full = v["tracked"]["fictitious_angle_deg"].as_f64().unwrap();
    let seen = v["observed"]["fictitious_angle_deg"].as_f64().unwrap();
    let open = v["open_loop"]["fictitious_angle_deg"].as_f64().unwrap();
    assert_eq!(v["observed"]["fell"], false);
    // the rates estimated cost something, far less than no feedback at all
    assert!(
        seen < open / 10.0 && seen < 3.0 * full + 0.05,
        "{seen} {full} {open}"
    );
    let plain = json(&[]);
    assert!(plain.get("observed").is_none());
    assert!(plain["params"].get("measure").is_none());
}

#[test]
fn the_csv_and_the_study_have_the_observed_row() {
    let mut a = MOVE.to_vec();
    a.extend([
        "3",
        "--measure",
        "angle",
        "--rate",
        "100",
        "--format",
        "csv",
    ]);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 5, "{out}");
    assert!(rows[4].starts_with("observed,"), "{out}");
    let v = json(&[
        "--measure",
        "angle",
        "--rate",
        "100",
        "--runs",
        "4",
        "--seed",
        "2",
    ]);
    assert!(v["success_rate"]["observed"].as_f64().is_some(), "{v}");
    assert!(v["quantiles"]["observed"]["fictitious_angle_settled_deg"]["p50"].is_number());
    let (code, _, err) = sta(&[
        "track",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--measure",
        "rates",
    ]);
    assert_eq!(code, 2);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}
