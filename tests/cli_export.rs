//! End-to-end tests of the commands for a drive: `sta export` (rows, units, last row at tf,
//! x = d), `sta design --save` with `simulate --load` and `export --load` (the same protocol,
//! corrupt and edited files refused with exit 2), and `sta min-time` (a feasible design at the
//! returned tf and none just below, checked here with `sta design`).

mod common;

use serde_json::Value;

use common::{fails_with, ok_text as ok, sta, tmp};

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

#[test]
fn export_at_1_khz_has_6001_rows_with_units_ending_at_tf_and_d() {
    let csv = ok(&[
        "export", "--l", "10", "--d", "2", "--tf", "6", "--rate", "1000",
    ]);
    assert_eq!(
        csv.lines().next().unwrap(),
        "t_s,x_m,v_m_s,a_m_s2,j_m_s3,theta_rad"
    );
    let r = rows(&csv);
    assert_eq!(r.len(), 6001);
    let last = r.last().unwrap();
    assert_eq!(last[0], 6.0);
    assert!((last[1] - 2.0).abs() < 1e-12, "{}", last[1]);
    assert!(last[2].abs() < 1e-12);
    assert_eq!(r[0][..3], [0.0, 0.0, 0.0]);
    assert_eq!(r[1000][0], 1.0);
    assert!(r.iter().flatten().all(|v| v.is_finite()));
    // the same through --dt and --out
    let path = tmp("dt.csv");
    ok(&[
        "export",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--dt",
        "0.001",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        std::fs::read_to_string(&path).unwrap() == csv,
        "--dt 0.001 differs from --rate 1000"
    );
}

#[test]
fn export_json_and_every_design_option() {
    let v: Value = serde_json::from_str(&ok(&[
        "export",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--rate",
        "50",
        "--format",
        "json",
        "--ansatz",
        "bernstein:20",
        "--objective",
        "peak-accel",
        "--v-max",
        "1.6",
    ]))
    .unwrap();
    assert_eq!(v["format"], "sta-trajectory");
    assert_eq!(v["samples"], 301);
    assert_eq!(v["columns"][4], "j_m_s3");
    let x = v["data"]["x_m"].as_array().unwrap();
    assert_eq!(x.len(), 301);
    assert!((x[300].as_f64().unwrap() - 2.0).abs() < 1e-9);
    let vmax = v["data"]["v_m_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(vmax <= 1.6 * (1.0 + 1e-6), "{vmax}");
    assert_eq!(v["description"]["choice"]["limits"]["v_max"], 1.6);
    // an exact design, a robust one, a step that does not divide tf
    let csv = ok(&[
        "export", "--ansatz", "exact", "--l", "10", "--d", "10", "--tf", "6", "--rate", "10",
    ]);
    assert_eq!(rows(&csv).len(), 61);
    let csv = ok(&[
        "export",
        "--ansatz",
        "bernstein:20",
        "--robust",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--rate",
        "10",
    ]);
    assert!((rows(&csv).last().unwrap()[1] - 2.0).abs() < 1e-9);
    let out = sta(&[
        "export", "--l", "10", "--d", "2", "--tf", "1.05", "--dt", "0.1",
    ]);
    assert!(out.status.success());
    let r = rows(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(r.len(), 12);
    assert_eq!(r.last().unwrap()[0], 1.05);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a multiple"));
}

#[test]
fn export_bad_input_is_exit_2() {
    fails_with(
        &[
            "export", "--l", "10", "--d", "2", "--tf", "6", "--rate", "0",
        ],
        2,
    );
    fails_with(
        &["export", "--l", "10", "--d", "2", "--tf", "6", "--dt", "-1"],
        2,
    );
    fails_with(
        &[
            "export", "--l", "10", "--d", "2", "--tf", "6", "--rate", "1e9",
        ],
        2,
    );
    fails_with(
        &[
            "export", "--l", "10", "--d", "2", "--tf", "6", "--ansatz", "nope",
        ],
        2,
    );
    fails_with(
        &[
            "export",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--out",
            "/nonexistent/dir/x.csv",
        ],
        4,
    );
}

#[test]
fn a_saved_design_loads_to_the_same_protocol() {
    let file = tmp("design.json");
    let f = file.to_str().unwrap();
    let design = [
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--ansatz",
        "bernstein:20",
        "--a-max",
        "1.2",
    ];
    let mut args = vec!["design"];
    args.extend(design);
    args.extend(["--save", f]);
    ok(&args);
    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(saved["format"], "sta-design");
    assert_eq!(saved["version"], 2);
    assert_eq!(saved["description"]["choice"]["ansatz"], "bernstein:20");
    assert_eq!(saved["description"]["plant"]["l"][0], 10.0);
    // simulate --load gives the figures of the same design from the options
    let mut direct = vec!["simulate", "--format", "json"];
    direct.extend(design);
    let a: Value = serde_json::from_str(&ok(&direct)).unwrap();
    let b: Value =
        serde_json::from_str(&ok(&["simulate", "--load", f, "--format", "json"])).unwrap();
    assert_eq!(a["fictitious_angle_deg"], b["fictitious_angle_deg"]);
    assert_eq!(a["peak_acceleration_m_s2"], b["peak_acceleration_m_s2"]);
    let mut exp = vec!["export", "--rate", "100"];
    exp.extend(design);
    assert!(
        ok(&exp) == ok(&["export", "--load", f, "--rate", "100"]),
        "export --load differs"
    );
    // --save - prints the file
    let mut args = vec!["design", "--save", "-"];
    args.extend(design);
    let printed: Value = serde_json::from_str(&ok(&args)).unwrap();
    assert_eq!(printed["basis_coefficients"], saved["basis_coefficients"]);

    // an edited coefficient, a corrupt file, a wrong version, options with --load: exit 2
    let mut edited = saved.clone();
    edited["basis_coefficients"][5] = Value::from(123.0);
    let e = tmp("edited.json");
    std::fs::write(&e, edited.to_string()).unwrap();
    let err = fails_with(&["simulate", "--load", e.to_str().unwrap()], 2);
    assert!(err.contains("does not reproduce"), "{err}");
    let mut newer = saved.clone();
    newer["version"] = Value::from(99);
    std::fs::write(&e, newer.to_string()).unwrap();
    fails_with(&["export", "--load", e.to_str().unwrap()], 2);
    std::fs::write(&e, "{ not json").unwrap();
    fails_with(&["simulate", "--load", e.to_str().unwrap()], 2);
    fails_with(&["simulate", "--load", "/nonexistent.json"], 2);
    let out = sta(&["simulate", "--load", f, "--l", "5"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn min_time_under_an_acceleration_limit_is_feasible_at_tf_and_not_just_below() {
    let v: Value = serde_json::from_str(&ok(&[
        "min-time",
        "--l",
        "10",
        "--d",
        "2",
        "--a-max",
        "1",
        "--ansatz",
        "bernstein:20",
        "--fixed-basis",
        "--free-jerk",
        "--format",
        "json",
    ]))
    .unwrap();
    let tf = v["tf_s"].as_f64().unwrap();
    let below = v["tf_below_s"].as_f64().unwrap();
    assert!((tf - below - 1e-4).abs() < 1e-12);
    // no move under |a| ≤ 1 m/s² covers 2 m faster than 2√2 s
    assert!(tf > 2.0 * 2f64.sqrt());
    assert!(v["peak_acceleration_m_s2"].as_f64().unwrap() <= 1.0 + 1e-6);
    // independently: the design at tf meets the limit, and at tf − xtol none exists
    let tf_s = format!("{tf}");
    let d: Value = serde_json::from_str(&ok(&[
        "design",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        &tf_s,
        "--a-max",
        "1",
        "--ansatz",
        "bernstein:20",
        "--format",
        "json",
    ]))
    .unwrap();
    assert!(d["peak_acceleration_m_s2"].as_f64().unwrap() <= 1.0 + 1e-6);
    let below_s = format!("{below}");
    let err = fails_with(
        &[
            "design",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            &below_s,
            "--a-max",
            "1",
            "--ansatz",
            "bernstein:20",
        ],
        2,
    );
    assert!(err.contains("a_max"), "{err}");
}

#[test]
fn min_time_errors() {
    // provably infeasible track: exit 2
    let err = fails_with(
        &[
            "min-time",
            "--l",
            "10",
            "--d",
            "2",
            "--x-min",
            "0",
            "--ansatz",
            "bernstein:16",
        ],
        2,
    );
    assert!(err.contains("any tf"), "{err}");
    // nothing up to --tf-max: exit 4
    let err = fails_with(
        &[
            "min-time", "--l", "10", "--d", "2", "--a-max", "1", "--tf-max", "3",
        ],
        4,
    );
    assert!(err.contains("no solution found up to tf = 3"), "{err}");
    // no limit at all, bad settings: exit 2
    fails_with(&["min-time", "--l", "10", "--d", "2"], 2);
    fails_with(
        &[
            "min-time", "--l", "10", "--d", "2", "--a-max", "1", "--xtol", "0",
        ],
        2,
    );
    fails_with(
        &[
            "min-time",
            "--l",
            "10",
            "--d",
            "2",
            "--a-max",
            "-1",
            "--ansatz",
            "bernstein:20",
        ],
        2,
    );
}

#[test]
fn min_time_with_a_final_excitation_limit_on_the_exact_model() {
    let v: Value = serde_json::from_str(&ok(&[
        "min-time",
        "--l",
        "10",
        "--d",
        "2",
        "--theta-final-max",
        "0.3",
        "--fixed-basis",
        "--format",
        "json",
    ]))
    .unwrap();
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    assert!(theta <= 0.3, "{theta}");
    let below = format!("{}", v["tf_below_s"].as_f64().unwrap());
    let s: Value = serde_json::from_str(&ok(&[
        "simulate", "--l", "10", "--d", "2", "--tf", &below, "--format", "json",
    ]))
    .unwrap();
    assert!(s["fictitious_angle_deg"].as_f64().unwrap() > 0.3);
}
