//! End-to-end tests of `sta design` and `sta simulate`: the stable JSON keys, the reference
//! figures, and one clear line with exit code 2 for every bad input.

use crate::common;

use serde_json::Value;

use common::{json, sta};

/// The independent 40-digit reference for the paper's Fig. 3 case (`tests/reference/`).
const FIG3_THETA_DEG: f64 = 0.381_099_189_786_970_77;

#[test]
fn simulate_fig3_matches_the_reference() {
    let v = json(&[
        "simulate", "--l", "10", "--d", "2", "--tf", "6", "--rtol", "1e-12", "--atol", "1e-14",
        "--format", "json",
    ]);
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    assert!(
        ((theta - FIG3_THETA_DEG) / FIG3_THETA_DEG).abs() < 1e-6,
        "{theta}"
    );
    for key in [
        "theta_final_rad",
        "theta_dot_final_rad_s",
        "max_abs_theta_deg",
        "cart_final_m",
        "cart_final_velocity_m_s",
        "peak_velocity_m_s",
        "peak_acceleration_m_s2",
        "peak_jerk_m_s3",
        "cart_min_m",
        "cart_max_m",
    ] {
        assert!(v[key].is_number(), "{key}");
    }
    assert_eq!(v["fell"], Value::Bool(false));
    assert!(v["fell_at_s"].is_null());
    assert_eq!(v["excitation_out_of_range"], Value::Bool(false));
    assert!((v["cart_final_m"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!(v["linear"]["theta_final_rad"].as_f64().unwrap().abs() < 1e-9);
    assert!(v["linear"]["fictitious_angle_deg"].is_number());
    for key in [
        "l", "d", "tf", "g", "plant_l", "plant_g", "system", "ansatz", "method", "rtol", "atol",
    ] {
        assert!(!v["params"][key].is_null(), "params.{key}");
    }
    assert!(
        v["cart_min_m"].as_f64().unwrap() < 0.0,
        "the inverted cart backs up first"
    );
    let hi = json(&[
        "simulate",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--rtol",
        "1e-12",
        "--high-accuracy",
        "--format",
        "json",
    ]);
    let t = hi["fictitious_angle_deg"].as_f64().unwrap();
    assert!(((t - FIG3_THETA_DEG) / FIG3_THETA_DEG).abs() < 1e-9, "{t}");
}

#[test]
fn simulate_reports_plant_mismatch_and_falls() {
    // the reference's mismatch case: design l = 10, plant l = 10.5
    let v = json(&[
        "simulate",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--plant-l",
        "10.5",
        "--rtol",
        "1e-12",
        "--format",
        "json",
    ]);
    let t = v["fictitious_angle_deg"].as_f64().unwrap();
    assert!(
        ((t - 9.427006243493388) / 9.427006243493388).abs() < 1e-6,
        "{t}"
    );
    assert_eq!(v["params"]["plant_l"].as_f64(), Some(10.5));
    // l = 0.5, d = 1, tf = 2 falls at 1.825944 s: figures printed, one message, exit 3
    let out = sta(&[
        "simulate", "--l", "0.5", "--d", "1", "--tf", "2", "--format", "json",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["fell"], Value::Bool(true));
    assert!((v["fell_at_s"].as_f64().unwrap() - 1.825_944).abs() < 1e-5);
    assert!(v["fictitious_angle_deg"].is_null());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("fell"));
}

#[test]
fn design_json_has_the_stable_keys() {
    let v = json(&[
        "design", "--l", "9.81", "--d", "1", "--tf", "1", "--format", "json",
    ]);
    let c: Vec<f64> = v["coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let want = [0.0, 0.0, 0.0, 2520.0, -12600.0, 22680.0, -17640.0, 5040.0];
    for (a, b) in c.iter().zip(want) {
        assert!((a - b).abs() < 1e-8 * 22680.0, "{a} vs {b}");
    }
    let x0 = v["cart_coefficients"].as_array().unwrap();
    assert_eq!(x0.len(), 10);
    assert!((x0[9].as_f64().unwrap() - 70.0).abs() < 1e-8);
    let conds = v["conditions"].as_array().unwrap();
    assert_eq!(conds.len(), 8);
    assert!(conds
        .iter()
        .all(|c| c["name"].is_string() && c["residual"].is_number()));
    assert!(v["condition_number"].as_f64().unwrap() > 1.0);
    assert_eq!(v["params"]["ansatz"], "poly7");
    for name in ["poly:9", "poly:11"] {
        let v = json(&[
            "design", "--l", "10", "--d", "2", "--tf", "6", "--ansatz", name, "--format", "json",
        ]);
        assert_eq!(
            v["conditions"].as_array().unwrap().len(),
            if name == "poly:9" { 10 } else { 12 }
        );
    }
    let hanging = json(&[
        "design", "--l", "9.81", "--d", "1", "--tf", "1", "--system", "hanging", "--format", "json",
    ]);
    assert!((hanging["coefficients"][3].as_f64().unwrap() + 2520.0).abs() < 1e-8 * 2520.0);
}

#[test]
fn table_and_csv_outputs() {
    let out = sta(&["simulate", "--l", "10", "--d", "2", "--tf", "6"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("fictitious angle") && text.contains("deg") && text.contains("m/s^2"),
        "{text}"
    );
    let out = sta(&[
        "simulate", "--l", "10", "--d", "2", "--tf", "6", "--format", "csv",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("fictitious_angle_deg,"));
    assert!(lines.next().unwrap().starts_with("0.381"));
    let out = sta(&[
        "design", "--l", "10", "--d", "2", "--tf", "6", "--format", "csv",
    ]);
    assert!(String::from_utf8_lossy(&out.stdout)
        .starts_with("k,basis_coefficient,alpha_coefficient_m,cart_coefficient_m"));
}

#[test]
fn trace_file_has_the_documented_columns() {
    let dir = std::env::temp_dir().join(format!("sta-trace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("trace.csv");
    let out = sta(&[
        "simulate",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--trace",
        path.to_str().unwrap(),
        "--trace-points",
        "61",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,x0,v,a,theta,theta_dot,theta_linear"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 61);
    let last = rows.last().unwrap();
    assert!((last[0] - 6.0).abs() < 1e-12 && (last[1] - 2.0).abs() < 1e-9);
    assert!(
        (last[4] - 0.004_715_121_638_785_597).abs() < 1e-6,
        "θ(tf) = {}",
        last[4]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_gets_one_line_and_exit_2() {
    let base = ["--l", "10", "--d", "2", "--tf", "6"];
    let cases: &[(&[&str], &str)] = &[
        (&["--l", "-1", "--d", "2", "--tf", "6"], "invalid l"),
        (&["--l", "0", "--d", "2", "--tf", "6"], "invalid l"),
        (&["--l", "10", "--d", "2", "--tf", "0"], "invalid tf"),
        (&["--l", "10", "--d", "2", "--tf", "-3"], "invalid tf"),
        (
            &["--l", "10", "--d", "2", "--tf", "6", "--g", "0"],
            "invalid g",
        ),
        (&["--l", "NaN", "--d", "2", "--tf", "6"], "invalid l"),
        (&["--l", "10", "--d", "inf", "--tf", "6"], "invalid d"),
        (&["--l", "10", "--d", "2", "--tf", "NaN"], "invalid tf"),
        (
            &["--l", "10", "--d", "2", "--tf", "6", "--ansatz", "poly:8"],
            "odd",
        ),
        (
            &["--l", "10", "--d", "2", "--tf", "6", "--ansatz", "poly:5"],
            "at least 7",
        ),
        (
            &["--l", "10", "--d", "2", "--tf", "6", "--ansatz", "nonsense"],
            "unknown",
        ),
        (
            &["--l", "10", "--d", "2", "--tf", "6", "--ansatz", "poly:x"],
            "integer",
        ),
    ];
    for cmd in ["design", "simulate"] {
        for (args, needle) in cases {
            let mut all = vec![cmd];
            all.extend_from_slice(args);
            let out = sta(&all);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
            assert_eq!(err.trim_end().lines().count(), 1, "{all:?}: {err}");
            assert!(err.contains(needle), "{all:?}: {err}");
            assert!(out.stdout.is_empty(), "{all:?}");
        }
    }
    for extra in [
        ["--rtol", "0"],
        ["--rtol=-1e-9", "--atol=1e-12"],
        ["--atol", "NaN"],
        ["--plant-l", "-2"],
    ] {
        let mut all = vec!["simulate"];
        all.extend_from_slice(&base);
        all.extend_from_slice(&extra);
        let out = sta(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{all:?}: {err}");
    }
    // a missing argument is clap's usage error, also exit 2
    let out = sta(&["simulate", "--l", "10"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn exact_design_ends_at_rest_where_the_paper_gives_tens_of_degrees() {
    let paper = json(&[
        "simulate", "--l", "10", "--d", "10", "--tf", "6", "--rtol", "1e-12", "--format", "json",
    ]);
    assert!(paper["fictitious_angle_deg"].as_f64().unwrap() > 50.0);
    let v = json(&[
        "simulate", "--ansatz", "exact", "--l", "10", "--d", "10", "--tf", "6", "--rtol", "1e-12",
        "--atol", "1e-14", "--format", "json",
    ]);
    assert!(
        v["fictitious_angle_deg"].as_f64().unwrap() < 1e-6,
        "{}",
        v["fictitious_angle_deg"]
    );
    assert!((v["cart_final_m"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert!(
        v["newton_iterations"].as_u64().unwrap() > 0 && v["continuation_steps"].as_u64().is_some()
    );
    assert!(v["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["residual"].as_f64().unwrap().abs() < 1e-9));
    let d = json(&[
        "design", "--ansatz", "exact", "--l", "10", "--d", "10", "--tf", "6", "--format", "json",
    ]);
    assert!(d["newton_iterations"].as_u64().unwrap() > 0);
    assert!(d["continuation_steps"].as_u64().unwrap() >= 1);
    assert!(d["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["name"] == "cart_position(tf)"));
    // the hanging move whose branch folds back: a clear error, not a wrong design
    let out = sta(&[
        "simulate", "--ansatz", "exact", "--system", "hanging", "--l", "10", "--d", "5", "--tf",
        "3",
    ]);
    assert_ne!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("no exact solution") && err.contains("reached"),
        "{err}"
    );
}

#[test]
fn optimised_designs_and_their_errors() {
    let v = json(&[
        "simulate",
        "--ansatz",
        "bernstein:20",
        "--objective",
        "peak-accel",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--format",
        "json",
    ]);
    assert_eq!(v["params"]["objective"], "peak-accel");
    assert_eq!(v["params"]["robust"], Value::Bool(false));
    assert!(v["params"]["limits"].is_object());
    let paper = json(&[
        "simulate", "--l", "10", "--d", "2", "--tf", "6", "--format", "json",
    ]);
    let (lp, p7) = (
        v["peak_acceleration_m_s2"].as_f64().unwrap(),
        paper["peak_acceleration_m_s2"].as_f64().unwrap(),
    );
    assert!(lp <= p7 * (1.0 + 1e-6), "LP {lp} vs poly7 {p7}");
    // a track limit that holds
    let t = json(&[
        "design",
        "--ansatz",
        "bernstein:20",
        "--objective",
        "peak-accel",
        "--x-min",
        "-0.3",
        "--x-max",
        "2.3",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--format",
        "json",
    ]);
    assert!(
        t["cart_min_m"].as_f64().unwrap() >= -0.3 - 1e-9
            && t["cart_max_m"].as_f64().unwrap() <= 2.3 + 1e-9
    );
    // the inverted cart must back up: --x-min 0 is infeasible, one line, exit 2
    let out = sta(&[
        "design",
        "--ansatz",
        "bernstein:16",
        "--x-min",
        "0",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("infeasible") && err.contains("x_min"), "{err}");
    // no room for the robustness conditions in poly7
    let out = sta(&["design", "--robust", "--l", "10", "--d", "2", "--tf", "6"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("bernstein"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the Fourier series meets α = α'' = 0 at the ends by itself
    let f = json(&[
        "design",
        "--ansatz",
        "fourier:8",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--format",
        "json",
    ]);
    assert_eq!(
        f["identically_met"].as_array().unwrap().len(),
        4,
        "{}",
        f["identically_met"]
    );
}

#[test]
fn sweeps_honour_the_whole_design_choice() {
    // the objective reaches the sweep: peak-accel differs from the default accel-energy
    let run = |extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "--l",
            "10",
            "--d",
            "2",
            "--tf-min",
            "6",
            "--tf-max",
            "6",
            "--points",
            "1",
            "--ansatz",
            "bernstein:16",
            "--format",
            "json",
        ];
        a.extend_from_slice(extra);
        json(&a)["points"][0]["fictitious_angle_deg"]
            .as_f64()
            .unwrap()
    };
    let (energy, peak) = (run(&[]), run(&["--objective", "peak-accel"]));
    assert!((energy - peak).abs() > 1e-6 * energy, "{energy} vs {peak}");
    // a choice no point can satisfy is rejected up front
    let out = sta(&[
        "sweep", "--l", "10", "--d", "2", "--tf-min", "4", "--tf-max", "8", "--robust",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bernstein"));
}

#[test]
fn robust_designs_report_their_sensitivity_to_the_length() {
    let theta_at = |v: &Value, e: f64| {
        v["length_sensitivity"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| (x["length_error"].as_f64().unwrap() - e).abs() < 1e-12)
            .unwrap()["fictitious_angle_deg"]
            .as_f64()
            .unwrap()
    };
    let robust = json(&[
        "simulate", "--ansatz", "exact", "--robust", "--l", "10", "--d", "2", "--tf", "6",
        "--format", "json",
    ]);
    assert_eq!(robust["length_sensitivity"].as_array().unwrap().len(), 4);
    let plain = json(&[
        "simulate",
        "--ansatz",
        "exact",
        "--sensitivity",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--format",
        "json",
    ]);
    for e in [-0.01, 0.01] {
        let (r, p) = (theta_at(&robust, e), theta_at(&plain, e));
        assert!(
            r < 0.1 && p > 1.0 && r < p / 20.0,
            "at {e}: robust {r} vs plain {p}"
        );
    }
    // without the flag and not robust: no sensitivity block
    let none = json(&[
        "simulate", "--l", "10", "--d", "2", "--tf", "6", "--format", "json",
    ]);
    assert!(none.get("length_sensitivity").is_none());
}
