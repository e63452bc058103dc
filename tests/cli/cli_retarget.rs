//! `sta track --retarget-at S --retarget-d D` end to end: every controller heads for the new
//! target in the table, the CSV, the JSON and the Monte Carlo, and a time outside the move is
//! one line, exit 2.

use serde_json::Value;

use crate::common::run as sta;

const MOVE: [&str; 13] = [
    "track",
    "--l",
    "5",
    "--system",
    "hanging",
    "--d",
    "10",
    "--tf",
    "8",
    "--plant-l",
    "5.25",
    "--rate",
    "200",
];

const CHANGE: [&str; 4] = ["--retarget-at", "3", "--retarget-d", "6"];

fn run(extra: &[&str]) -> (i32, String, String) {
    let mut a = MOVE.to_vec();
    a.extend(extra);
    sta(&a)
}

fn json(extra: &[&str]) -> Value {
    let mut a = extra.to_vec();
    a.extend(["--format", "json"]);
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

#[test]
fn every_controller_ends_at_the_new_target() {
    let mut a = CHANGE.to_vec();
    a.extend(["--controller", "replan"]);
    let v = json(&a);
    assert_eq!(v["params"]["retarget_at"], 3.0);
    assert_eq!(v["params"]["retarget_d"], 6.0);
    assert_eq!(v["params"]["d"], 10.0);
    // the open loop's cart is the re-designed reference: at 6 m to rounding
    let open = &v["open_loop"];
    assert!(
        open["cart_final_error_m"].as_f64().unwrap() < 1e-9,
        "{open}"
    );
    for key in ["open_loop", "tracked", "lqr_only", "replan"] {
        let r = &v[key];
        assert_eq!(r["fell"], false, "{key}");
        // against 6 m, not the design's 10 m
        assert!(
            r["cart_final_error_m"].as_f64().unwrap() < 0.05,
            "{key}: {r}"
        );
    }
    for key in ["open_loop", "tracked", "replan"] {
        // decelerated after the change: never on towards 10 m
        assert!(v[key]["cart_max_m"].as_f64().unwrap() < 7.0, "{key}");
    }
    let plain = json(&[]);
    assert!(plain["params"].get("retarget_at").is_none());
    assert!(plain["tracked"]["cart_max_m"].as_f64().unwrap() > 9.9);
}

#[test]
fn the_csv_the_table_and_the_study_measure_against_the_new_target() {
    let mut a = CHANGE.to_vec();
    a.extend(["--format", "csv"]);
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let header: Vec<&str> = out.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "cart_final_error_m")
        .unwrap();
    for row in out.lines().skip(1) {
        let e: f64 = row.split(',').nth(col).unwrap().parse().unwrap();
        assert!(e < 0.05, "{row}");
    }
    let (code, out, err) = run(&CHANGE);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("target changed at") && out.contains("new target"),
        "{out}"
    );
    let mut a = CHANGE.to_vec();
    a.extend(["--runs", "4", "--l-error-std", "0.02", "--seed", "3"]);
    let v = json(&a);
    assert_eq!(v["params"]["retarget_d"], 6.0);
    let hi = &v["quantiles"]["tracked"]["cart_max_m"]["max"];
    assert!(hi.as_f64().unwrap() < 7.0, "{}", v["quantiles"]["tracked"]);
    assert_eq!(v["success_rate"]["tracked"], 1.0, "{v}");
}

#[test]
fn a_change_outside_the_move_or_unavailable_is_one_line_exit_2() {
    for at in ["0", "8", "-1", "9.5", "nan"] {
        let (code, out, err) = run(&["--retarget-at", at, "--retarget-d", "6"]);
        assert_eq!(code, 2, "{at}: {err}");
        assert!(out.is_empty());
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("(0, 8)"), "{err}");
    }
    for extra in [
        &["--retarget-at", "3"][..],
        &["--retarget-d", "6"][..],
        &[
            "--retarget-at",
            "3",
            "--retarget-d",
            "6",
            "--measure",
            "angle",
        ][..],
        &[
            "--retarget-at",
            "3",
            "--retarget-d",
            "6",
            "--export-gains",
            "gains.csv",
        ][..],
    ] {
        let (code, _, err) = run(extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}
