//! End-to-end tests of `sta min-time` on chains: the least tf found meets the limits (checked
//! independently by `sta design` and `sta simulate`) and the duration `xtol` below it does not.

mod common;

use std::process::Output;

use common::{json, sta};
use serde_json::Value;

/// `args` with `--tf tf` and `--format json` appended.
fn at(args: &[&str], tf: f64) -> Vec<String> {
    let mut v: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    v.extend([
        "--tf".into(),
        format!("{tf}"),
        "--format".into(),
        "json".into(),
    ]);
    v
}

fn run(args: &[String]) -> Output {
    sta(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn min_time_of_an_inverted_double_pendulum_under_an_acceleration_limit() {
    let plant = ["--l", "1,0.8", "--m", "1,1", "--d", "0.5"];
    let choice = ["--a-max", "3", "--ansatz", "bernstein:16"];
    let mut args = vec!["min-time"];
    args.extend(plant);
    args.extend(choice);
    args.extend(["--format", "json"]);
    let v = json(&args);
    let (tf, below) = (
        v["tf_s"].as_f64().unwrap(),
        v["tf_below_s"].as_f64().unwrap(),
    );
    assert!((tf - below - 1e-4).abs() < 1e-12);
    // no move under |a| ≤ 3 m/s² covers 0.5 m faster than 2√(0.5/3) s
    assert!(tf > 2.0 * (0.5f64 / 3.0).sqrt());
    assert!(v["peak_acceleration_m_s2"].as_f64().unwrap() <= 3.0 * (1.0 + 1e-6));
    assert_eq!(v["params"]["l"], serde_json::json!([1.0, 0.8]));
    // independently: the design at tf meets the limit, and at tf − xtol none exists
    let mut design = vec!["design"];
    design.extend(plant);
    design.extend(choice);
    let out = run(&at(&design, tf));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(d["peak_acceleration_m_s2"].as_f64().unwrap() <= 3.0 * (1.0 + 1e-6));
    let out = run(&at(&design, below));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a_max"));
}

#[test]
fn min_time_of_a_hanging_double_pendulum_under_a_final_excitation_limit() {
    // Θ of the exact chain (its excitation energy, (T7.8)) at most 0.05° after the move
    let plant = ["--l", "1,0.8", "--system", "hanging", "--d", "1"];
    let mut args = vec!["min-time"];
    args.extend(plant);
    args.extend(["--theta-final-max", "0.05", "--format", "json"]);
    let v = json(&args);
    let (tf, below) = (
        v["tf_s"].as_f64().unwrap(),
        v["tf_below_s"].as_f64().unwrap(),
    );
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    assert!(theta <= 0.05, "{theta}");
    assert!(v["below_reason"]
        .as_str()
        .unwrap()
        .contains("final excitation"));
    // `sta simulate` agrees on both sides of the bracket
    let mut simulate = vec!["simulate"];
    simulate.extend(plant);
    let theta_at = |tf: f64| {
        let out = run(&at(&simulate, tf));
        assert!(out.status.success());
        let s: Value = serde_json::from_slice(&out.stdout).unwrap();
        s["fictitious_angle_deg"].as_f64().unwrap()
    };
    assert!((theta_at(tf) - theta).abs() < 1e-9);
    assert!(theta_at(below) > 0.05);
}

#[test]
fn min_time_theta_max_bounds_every_link_of_a_chain() {
    let plant = ["--l", "1,0.8", "--system", "hanging", "--d", "1"];
    let mut args = vec!["min-time"];
    args.extend(plant);
    args.extend(["--theta-max", "5", "--format", "json"]);
    let v = json(&args);
    let (tf, below) = (
        v["tf_s"].as_f64().unwrap(),
        v["tf_below_s"].as_f64().unwrap(),
    );
    let mut design = vec!["design"];
    design.extend(plant);
    design.extend(["--theta-max", "5"]);
    assert!(run(&at(&design, tf)).status.success());
    let out = run(&at(&design, below));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("theta_max"));
    // the outer link swings wider than the first: it is the one at the limit (the exact
    // model's angle is within a few percent of the designed linear one at 5°)
    let mut simulate = vec!["simulate"];
    simulate.extend(plant);
    let out = run(&at(&simulate, tf));
    let s: Value = serde_json::from_slice(&out.stdout).unwrap();
    let peak = |k: usize| s["links"][k]["max_abs_theta_deg"].as_f64().unwrap();
    assert!((peak(1) - 5.0).abs() < 0.25, "{}", peak(1));
    assert!(peak(0) < 4.0, "{}", peak(0));
}

#[test]
fn min_time_of_an_exact_chain_design_counts_a_failed_shooting_as_infeasible() {
    // too short a move has no exact design within --theta-max: that duration is infeasible,
    // and the search goes on (it used to end at the first failed design)
    let plant = ["--l", "1,0.8", "--d", "0.5", "--ansatz", "exact"];
    let mut args = vec!["min-time"];
    args.extend(plant);
    args.extend([
        "--theta-max",
        "15",
        "--xtol",
        "1e-2",
        "--growth",
        "1.5",
        "--format",
        "json",
    ]);
    let v = json(&args);
    let (tf, below) = (
        v["tf_s"].as_f64().unwrap(),
        v["tf_below_s"].as_f64().unwrap(),
    );
    assert!(v["below_reason"].as_str().unwrap().contains("theta_max"));
    let mut design = vec!["design"];
    design.extend(plant);
    design.extend(["--theta-max", "15"]);
    assert!(run(&at(&design, tf)).status.success());
    assert!(!run(&at(&design, below)).status.success());
    // on the exact model every link stays within the limit
    let mut simulate = vec!["simulate"];
    simulate.extend(plant);
    let out = run(&at(&simulate, tf));
    assert!(out.status.success());
    let s: Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in 0..2 {
        let peak = s["links"][k]["max_abs_theta_deg"].as_f64().unwrap();
        assert!(peak <= 15.0 + 1e-6, "link {}: {peak}", k + 1);
    }
}

#[test]
fn min_time_refuses_track_limits_an_inverted_chain_cannot_meet() {
    // an inverted chain's cart must back up first at every tf (every mode, as for one link)
    let out = sta(&[
        "min-time",
        "--l",
        "1,0.8",
        "--d",
        "1",
        "--x-min",
        "0",
        "--ansatz",
        "bernstein:16",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("any tf") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}
