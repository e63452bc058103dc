//! End-to-end tests of `sta min-time` on chains: the least tf found meets the limits (checked
//! independently by `sta design` and `sta simulate`) and the duration `xtol` below it does not.

use crate::common;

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
    // this basis alone and no default jerk limit, as the design below is checked so
    args.extend(["--fixed-basis", "--free-jerk", "--format", "json"]);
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
    args.extend([
        "--theta-final-max",
        "0.05",
        "--fixed-basis",
        "--format",
        "json",
    ]);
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
    args.extend(["--theta-max", "5", "--fixed-basis", "--format", "json"]);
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

/// Runs `sta args`: (exit code, stdout, stderr).
fn outcome(args: &[&str]) -> (Option<i32>, String, String) {
    let out = sta(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn min_time_never_answers_below_its_tf_min() {
    // a design is feasible from 6.79 s: asked to start at 20 s, that is an error, not 6.79 s
    let (code, _, err) = outcome(&[
        "min-time", "--l", "10", "--d", "2", "--a-max", "1", "--tf-min", "20",
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--tf-min") && err.contains("20") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}

#[test]
fn min_time_without_a_proven_bound_reports_none() {
    // only a track limit: the search starts at a guess (a tenth of the period) and may step
    // down; it reports no lower bound, only where it started
    let v = json(&[
        "min-time",
        "--l",
        "10",
        "--d",
        "0.01",
        "--x-max",
        "2",
        "--fixed-basis",
        "--format",
        "json",
    ]);
    assert!(v["lower_bound_s"].is_null(), "{v}");
    let tf = v["tf_s"].as_f64().unwrap();
    assert!(tf > 0.0 && tf < v["search_from_s"].as_f64().unwrap());
}

#[test]
fn a_bound_beyond_tf_max_is_named() {
    let (code, _, err) = outcome(&["min-time", "--l", "10", "--d", "2", "--a-max", "1e-6"]);
    assert_eq!(code, Some(2));
    // 2√(d/a) = 2828.4 s, the bang-bang bound, is the cause; --tf-max = 1000 s is only why it
    // is out of reach
    assert!(
        err.contains("2828.4") && err.contains("bang-bang") && err.contains("--tf-max = 1000"),
        "{err}"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(6))]
    #[test]
    fn min_time_is_never_below_its_floor(
        d in 0.5f64..5.0, a in 0.3f64..3.0, ratio in 0.6f64..1.6,
    ) {
        // --tf-min around the least tf: the answer is above it, or the floor itself is
        // feasible and the run says so (exit 2)
        let bound = 2.0 * (d / a).sqrt();
        let tf_min = format!("{}", ratio * 2.0 * bound);
        let (d, a) = (format!("{d}"), format!("{a}"));
        let args = [
            "min-time", "--l", "10", "--d", &d, "--a-max", &a, "--ansatz", "bernstein:16",
            "--fixed-basis", "--tf-min", &tf_min, "--xtol", "1e-2", "--growth", "1.3", "--format",
            "json",
        ];
        let (code, out, err) = outcome(&args);
        match code {
            Some(0) => {
                let v: Value = serde_json::from_str(&out).unwrap();
                let tf = v["tf_s"].as_f64().unwrap();
                proptest::prop_assert!(tf >= ratio * 2.0 * bound, "{tf} below {tf_min}");
                proptest::prop_assert!(tf >= v["lower_bound_s"].as_f64().unwrap());
                proptest::prop_assert!(v["tf_below_s"].as_f64().unwrap() >= ratio * 2.0 * bound);
            }
            Some(2) => proptest::prop_assert!(err.contains("--tf-min"), "{}", err),
            other => proptest::prop_assert!(false, "{:?}: {}", other, err),
        }
    }
}

/// The lab cart-pole: inverted, l = 0.3 m, d = 0.2 m, |a| ≤ 5 m/s², track ±0.4 m.
const LAB: [&str; 10] = [
    "--l", "0.3", "--d", "0.2", "--a-max", "5", "--x-min", "-0.4", "--x-max", "0.4",
];

#[test]
fn a_linear_answer_that_fails_on_the_exact_model_says_so_and_names_the_exact_design() {
    let mut args = vec!["min-time"];
    args.extend(LAB);
    args.extend(["--fixed-basis", "--format", "json"]);
    let (code, out, err) = outcome(&args);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let theta = v["exact_check"]["fictitious_angle_deg"].as_f64().unwrap();
    assert!(theta > 1.0 && v["exact_check"]["within"] == false, "{v}");
    assert!(
        err.trim_end().lines().count() == 1 && err.contains("--ansatz exact"),
        "{err}"
    );
    // `sta simulate` of the same design agrees on Θ
    let tf = format!("{}", v["tf_s"].as_f64().unwrap());
    let mut sim = vec!["simulate", "--tf", &tf, "--format", "json"];
    sim.extend(&LAB[..4]);
    let s = json(&sim);
    assert!((s["fictitious_angle_deg"].as_f64().unwrap() - theta).abs() < 1e-9 * theta);
    // with the tolerance as a constraint, the failure names the closest Θ and the exact design
    let mut args = vec!["min-time"];
    args.extend(LAB);
    args.extend(["--fixed-basis", "--theta-final-max", "1", "--tf-max", "3"]);
    let (code, _, err) = outcome(&args);
    assert_eq!(code, Some(4), "{err}");
    assert!(
        err.contains("least Θ reached") && err.contains("--ansatz exact"),
        "{err}"
    );
}

#[test]
fn a_design_reports_its_theta_on_the_exact_model() {
    let mut args = vec!["design", "--tf", "1.04", "--format", "json"];
    args.extend(&LAB[..4]);
    let (code, out, err) = outcome(&args);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let theta = v["exact_check"]["fictitious_angle_deg"].as_f64().unwrap();
    assert!(theta > 1.0, "{theta}");
    assert!(
        err.contains("warning") && err.contains("--ansatz exact"),
        "{err}"
    );
    // the exact design ends at rest on the exact model: no warning
    args.extend(["--ansatz", "exact"]);
    let (code, out, err) = outcome(&args);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["exact_check"]["fictitious_angle_deg"].as_f64().unwrap() < 1e-6);
    assert!(err.is_empty(), "{err}");
}
