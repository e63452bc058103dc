//! `sta track --controller replan` end to end: the re-planner beside the open loop, the TVLQR
//! and the LQR in one run's table and JSON and in a Monte Carlo; designs it cannot re-plan are
//! refused in one line.

use crate::common;

use serde_json::Value;

use common::run as sta;

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

const PAPER: [&str; 7] = ["track", "--l", "10", "--d", "2", "--tf", "6"];

/// From 1° off, the inverted pole falls in open loop; the re-planner brings it to the target.
#[test]
fn replan_keeps_an_inverted_pole_up_from_an_angle_error() {
    let mut args = PAPER.to_vec();
    args.extend(["--theta0-deg", "1", "--controller", "replan"]);
    let v = json(&args);
    assert_eq!(v["open_loop"]["fell"], Value::Bool(true));
    let r = &v["replan"];
    assert_eq!(r["fell"], Value::Bool(false), "{r}");
    assert!(f(&r["cart_final_error_m"]) < 0.01, "{r}");
    assert!(f(&r["fictitious_angle_settled_deg"]) < 0.1, "{r}");
    // the other three keep their keys
    for k in ["open_loop", "tracked", "lqr_only"] {
        assert!(v[k].is_object(), "{k}");
    }
}

#[test]
fn without_the_flag_the_json_has_no_replan() {
    let v = json(&PAPER);
    assert!(v.get("replan").is_none());
}

#[test]
fn replan_is_in_the_table_and_the_monte_carlo() {
    let mut args = PAPER.to_vec();
    args.extend(["--controller", "replan", "--theta0-deg", "0.5"]);
    let (code, out, err) = sta(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("replan"), "{out}");
    let mut mc = PAPER.to_vec();
    mc.extend([
        "--controller",
        "replan",
        "--runs",
        "4",
        "--theta0-std-deg",
        "0.5",
        "--rate",
        "200",
    ]);
    let v = json(&mc);
    // from angles of 0.5° on an inverted pole the open loop falls; the re-planner does not
    assert_eq!(f(&v["fell_rate"]["open_loop"]), 1.0, "{v}");
    assert_eq!(f(&v["fell_rate"]["replan"]), 0.0, "{v}");
    assert!(v["quantiles"]["replan"].is_object());
    let (code, out, err) = sta(&[mc.as_slice(), &["--format", "csv"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines().next().unwrap().contains("replan.success"),
        "{out}"
    );
}

#[test]
fn a_design_it_cannot_replan_is_refused_in_one_line() {
    for extra in [
        vec!["--ansatz", "bernstein:16"],
        vec!["--robust", "--ansatz", "bernstein:16"],
        vec!["--ansatz", "exact"],
    ] {
        let mut args = PAPER.to_vec();
        args.extend(["--controller", "replan"]);
        args.extend(extra.iter().copied());
        let (code, _, err) = sta(&args);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("replan") || err.contains("re-plan"), "{err}");
    }
}
