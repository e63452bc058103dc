//! End-to-end tests of the commands for a drive: `sta export` (rows, units, last row at tf,
//! x = d), `sta design --save` with `simulate --load` and `export --load` (the same protocol,
//! corrupt and edited files refused with exit 2), and `sta min-time` (a feasible design at the
//! returned tf and none just below, checked here with `sta design`).

use crate::common;

use serde_json::Value;

use common::{fails_with, ok_text as ok, sta, tmp};

/// The rows of an exported CSV: after its comment line and its header.
fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .filter(|l| !l.starts_with('#'))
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
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("# one-sided: j_m_s3"));
    assert_eq!(
        lines.next().unwrap(),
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
    assert_eq!(saved["version"], 4);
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

/// 64-bit FNV-1a of `text` in hex, written here from its definition to forge a digest.
fn fnv1a(text: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

/// Saves the design of `design` (options of `sta design`) and returns the file and its JSON.
fn saved(name: &str, design: &[&str]) -> (std::path::PathBuf, Value) {
    let file = tmp(name);
    let mut args = vec!["design"];
    args.extend(design);
    args.extend(["--save", file.to_str().unwrap()]);
    ok(&args);
    let v = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    (file, v)
}

#[test]
fn an_edited_chain_design_file_is_refused_naming_what_differs() {
    let chain = [
        "--l", "1,1", "--d", "0.5", "--tf", "3", "--system", "hanging",
    ];
    let (file, v) = saved("chain.json", &chain);
    let f = file.to_str().unwrap();
    // unedited, it loads to the same trajectory as the options
    let mut direct = vec!["export", "--rate", "20"];
    direct.extend(chain);
    assert!(ok(&direct) == ok(&["export", "--rate", "20", "--load", f]));
    let edited = tmp("chain-edited.json");
    let e = edited.to_str().unwrap();
    let refused = |doc: &Value, needle: &str| {
        std::fs::write(&edited, doc.to_string()).unwrap();
        for cmd in ["simulate", "export", "plot", "track", "animate"] {
            let mut args = vec![cmd, "--load", e];
            let out_file = tmp(&format!(
                "chain-edited.{}",
                if cmd == "plot" { "svg" } else { "gif" }
            ));
            if cmd == "plot" || cmd == "animate" {
                args.extend(["--out", out_file.to_str().unwrap()]);
            }
            let err = fails_with(&args, 2);
            assert!(err.contains(needle), "{cmd}, {needle}: {err}");
        }
    };
    let mut doc = v.clone();
    doc["description"]["plant"]["l"] = serde_json::json!([1.01, 1.01]);
    refused(&doc, "its plant.l is not the one");
    let mut doc = v.clone();
    doc["description"]["plant"]["system"] = Value::from("inverted");
    refused(&doc, "its plant.system is not the one");
    let mut doc = v.clone();
    doc["description"]["plant"]["m"] = serde_json::json!([1.0, 2.0]);
    refused(&doc, "its plant.m is not the one");
    let mut doc = v.clone();
    doc["description"]["choice"]["limits"]["a_maxx"] = Value::from(1.0);
    refused(&doc, "unknown key 'description.choice.limits.a_maxx'");
    let mut doc = v.clone();
    doc["description"]["choice"]["limits"]["a_max"] = Value::from(100.0);
    refused(&doc, "its limits is not the one");
    let mut doc = v.clone();
    doc["label"] = Value::from("poly7");
    refused(&doc, "its label is not the one");
    let mut doc = v.clone();
    doc["description"]["choice"]["ansatz"] = Value::from("bernstein:20");
    refused(&doc, "its ansatz is not the one");
    // an edit that also rewrites the digest is still seen: the cart's motion differs (the
    // coefficients, those of the flat output, are the same for every plant)
    let mut doc = v.clone();
    doc["description"]["plant"]["l"] = serde_json::json!([1.01, 1.01]);
    doc["check"]["digests"]["plant.l"] = Value::from(fnv1a("[1.01,1.01]"));
    refused(&doc, "does not reproduce its design: x0 at t");
    // a version 3 file (a chain's digests without the kind's) is read and verified as before
    let mut doc = v.clone();
    doc["version"] = Value::from(3);
    doc["check"]["digests"]
        .as_object_mut()
        .unwrap()
        .remove("plant.kind");
    std::fs::write(&edited, doc.to_string()).unwrap();
    assert!(ok(&direct) == ok(&["export", "--rate", "20", "--load", e]));
    doc["description"]["plant"]["m"] = serde_json::json!([1.0, 2.0]);
    refused(&doc, "its plant.m is not the one");
    // version 4 needs its check; version 2 (no check) is read; version 1 is refused, named
    let mut doc = v.clone();
    doc.as_object_mut().unwrap().remove("check");
    refused(&doc, "a version 4 file has a check");
    doc["version"] = Value::from(2);
    std::fs::write(&edited, doc.to_string()).unwrap();
    assert!(ok(&direct) == ok(&["export", "--rate", "20", "--load", e]));
    doc["version"] = Value::from(1);
    refused(&doc, "format version 1 is a single pendulum's file");
}

#[test]
fn save_to_stdout_is_one_document_and_load_reads_stdin() {
    let design = [
        "--l", "1,0.8", "--d", "0.3", "--tf", "3", "--system", "hanging",
    ];
    let mut args = vec!["design", "--save", "-"];
    args.extend(design);
    let file = ok(&args);
    // stdout is the design file alone: exactly one JSON document
    let doc: Value = serde_json::from_str(&file).expect("one JSON document");
    assert_eq!(doc["format"], "sta-design");
    let piped = |cmd: &[&str], input: &[u8]| {
        use std::io::Write;
        let mut child = common::command()
            .args(cmd)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(input).unwrap();
        child.wait_with_output().unwrap()
    };
    let out = piped(&["export", "--load", "-", "--rate", "10"], file.as_bytes());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut direct = vec!["export", "--rate", "10"];
    direct.extend(design);
    assert!(out.stdout == ok(&direct).into_bytes());
    // not a design file on stdin: one line, exit 2
    let out = piped(&["simulate", "--load", "-"], b"");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.lines().count() == 1 && err.contains("standard input"),
        "{err}"
    );
    // min-time's report is on stdout: --save - would make two documents
    let err = fails_with(
        &[
            "min-time", "--l", "10", "--d", "2", "--a-max", "1", "--save", "-",
        ],
        2,
    );
    assert!(err.contains("invalid save = -"), "{err}");
}

#[test]
fn a_failing_export_prints_its_error_and_no_note() {
    // tf is not a multiple of the step: a note, but only when the export succeeds
    let ok_run = sta(&["export", "--l", "10", "--d", "2", "--tf", "6.0005"]);
    assert!(ok_run.status.success());
    let note = String::from_utf8_lossy(&ok_run.stderr);
    assert!(
        note.lines().count() == 1 && note.starts_with("note: "),
        "{note}"
    );
    let err = fails_with(
        &[
            "export",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6.0005",
            "--out",
            "/nonexistent/x.csv",
        ],
        4,
    );
    assert!(err.contains("/nonexistent/x.csv"), "{err}");
}

#[test]
fn the_jerk_of_the_end_rows_is_one_sided() {
    // poly7's jerk steps at both ends; the one-sided jerk is checked against a second-order
    // one-sided difference of the exported acceleration (which is continuous there)
    let csv = ok(&[
        "export", "--l", "10", "--d", "2", "--tf", "6", "--rate", "10000", "--ansatz", "poly7",
    ]);
    let r = rows(&csv);
    let dt = 1e-4;
    let n = r.len() - 1;
    let start = (-3.0 * r[0][3] + 4.0 * r[1][3] - r[2][3]) / (2.0 * dt);
    let end = (3.0 * r[n][3] - 4.0 * r[n - 1][3] + r[n - 2][3]) / (2.0 * dt);
    for (row, fd) in [(&r[0], start), (&r[n], end)] {
        assert!(fd.abs() > 1.0, "poly7 steps in jerk: {fd}");
        assert!((row[4] - fd).abs() <= 1e-6 * fd.abs(), "{} vs {fd}", row[4]);
    }
    // the JSON says it, and gives the same values
    let v: Value = serde_json::from_str(&ok(&[
        "export", "--l", "10", "--d", "2", "--tf", "6", "--rate", "10", "--ansatz", "poly7",
        "--format", "json",
    ]))
    .unwrap();
    assert!(v["jerk_ends"]["kind"]
        .as_str()
        .unwrap()
        .starts_with("one-sided"));
    let j = v["data"]["j_m_s3"].as_array().unwrap();
    assert_eq!(j[0], v["jerk_ends"]["start_m_s3"]);
    assert_eq!(j[j.len() - 1], v["jerk_ends"]["end_m_s3"]);
    assert!((j[0].as_f64().unwrap() - r[0][4]).abs() <= 1e-12 * r[0][4].abs());
}

#[test]
fn a_sample_rate_rounds_tf_up_to_a_whole_number_of_samples() {
    let v: Value = serde_json::from_str(&ok(&[
        "design",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "5.9951",
        "--sample-rate",
        "100",
        "--format",
        "json",
    ]))
    .unwrap();
    assert_eq!(v["params"]["tf"], 6.0);
    let out = sta(&[
        "export",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "5.9951",
        "--sample-rate",
        "100",
    ]);
    assert!(out.status.success());
    let r = rows(&String::from_utf8(out.stdout).unwrap());
    // 100 Hz by default, the last row at the rounded tf, every interval 10 ms
    assert_eq!(r.len(), 601);
    assert_eq!(r[600][0], 6.0);
    assert!((r[600][1] - 2.0).abs() < 1e-12);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tf rounded up from 5.9951 s to 6 s") && !err.contains("not a multiple"),
        "{err}"
    );
    // the least tf of one basis (no climb, no default jerk limit) on a 100 Hz grid: a whole
    // number of samples, feasible, one sample less not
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
        "--sample-rate",
        "100",
        "--format",
        "json",
    ]))
    .unwrap();
    let tf = v["tf_s"].as_f64().unwrap();
    assert!(((tf * 100.0) - (tf * 100.0).round()).abs() < 1e-9, "{tf}");
    let at = |tf: f64| {
        sta(&[
            "design",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            &format!("{tf}"),
            "--a-max",
            "1",
            "--ansatz",
            "bernstein:20",
        ])
        .status
        .code()
    };
    assert_eq!(at(tf), Some(0));
    assert_eq!(at(((tf * 100.0).round() - 1.0) / 100.0), Some(2));
    fails_with(
        &["export", "--load", "/tmp/x.json", "--sample-rate", "100"],
        2,
    );
    fails_with(
        &[
            "design",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--sample-rate",
            "0",
        ],
        2,
    );
}
