//! End-to-end tests of `sta sweep`, `sta optimal-tf`, `sta map` and `sta figures`: the stable
//! CSV columns and JSON keys, empty fields for cells without a valid tf, no NaN anywhere, and
//! one clear line with exit code 2 for bad ranges.

use crate::common;

use serde_json::Value;

use common::{ok_text, sta};

/// Stdout of a command that must succeed, with no NaN anywhere.
fn stdout_ok(args: &[&str]) -> String {
    let s = ok_text(args);
    assert!(!s.contains("NaN") && !s.contains("nan"), "{s}");
    s
}

#[test]
fn sweep_csv_has_the_stable_columns_and_marks_falls() {
    let s = stdout_ok(&[
        "sweep", "--l", "10", "--d", "2", "--tf-min", "0.5", "--tf-max", "6", "--points", "3",
        "--format", "csv",
    ]);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(
        lines[0],
        "tf_s,fictitious_angle_deg,theta_final_rad,theta_dot_final_rad_s,fell"
    );
    assert_eq!(lines.len(), 4);
    let first: Vec<&str> = lines[1].split(',').collect();
    assert_eq!((first[1], first[4]), ("", "true"), "{}", lines[1]);
    let last: Vec<&str> = lines[3].split(',').collect();
    assert_eq!(last[0], "6");
    let theta: f64 = last[1].parse().unwrap();
    assert!((theta - 0.381099).abs() < 1e-4, "{theta}");
    assert_eq!(last[4], "false");
    // the JSON and the table work too
    let v: Value = serde_json::from_str(&stdout_ok(&[
        "sweep", "--l", "10", "--d", "2", "--tf-min", "5", "--tf-max", "6", "--points", "2",
        "--format", "json",
    ]))
    .unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
    assert!(stdout_ok(&[
        "sweep", "--l", "10", "--d", "2", "--tf-min", "5", "--tf-max", "6", "--points", "2"
    ])
    .contains("Θ (deg)"));
}

#[test]
fn optimal_tf_json_keys() {
    let v: Value = serde_json::from_str(&stdout_ok(&[
        "optimal-tf",
        "--l",
        "16",
        "--d",
        "4",
        "--format",
        "json",
    ]))
    .unwrap();
    let tf = v["tf_opt_s"].as_f64().unwrap();
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    // ω tf_opt ≈ 8.27 for the paper's protocol (ω = 0.783 1/s at l = 16 m)
    assert!((tf * (9.81f64 / 16.0).sqrt() - 8.27).abs() < 0.05, "{tf}");
    assert!((theta - 0.5301).abs() < 1e-3, "{theta}");
    let minima = v["local_minima"].as_array().unwrap();
    assert!(!minima.is_empty());
    assert!(minima[0]["tf_s"].as_f64().is_some());
    assert!(minima[0]["fictitious_angle_deg"].as_f64().is_some());
    assert_eq!(minima[0]["tf_s"].as_f64().unwrap(), tf);
}

#[test]
fn map_csv_keeps_cells_without_a_valid_tf_with_empty_fields() {
    // d = 3 m on l = 1 m falls at every duration; d = 1 m on l = 4 m is fine
    let s = stdout_ok(&["map", "--d", "1:3:2", "--l", "1:4:2", "--format", "csv"]);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], "d,l,tf_opt_s,fictitious_angle_deg");
    assert_eq!(lines.len(), 5);
    assert!(lines.contains(&"3,1,,"), "{s}");
    let ok = lines.iter().find(|l| l.starts_with("1,4,")).unwrap();
    let f: Vec<&str> = ok.split(',').collect();
    assert!(f[2].parse::<f64>().unwrap() > 0.0 && f[3].parse::<f64>().unwrap() > 0.0);
    // no progress bar on a pipe
    let out = sta(&["map", "--d", "1", "--l", "4", "--format", "json"]);
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["cells"][0]["tf_opt_s"].as_f64().is_some());
}

#[test]
fn bad_ranges_get_one_clear_line_and_exit_2() {
    for (args, needle) in [
        (vec!["map", "--d", "5:1:3", "--l", "2:4:2"], "A <= B"),
        (vec!["map", "--d", "1:5:0", "--l", "2:4:2"], "at least 1"),
        (vec!["map", "--d", "1:nan:3", "--l", "2:4:2"], "finite"),
        (vec!["map", "--d", "1:2:2", "--l", "-1:4:2"], "invalid l"),
        (vec!["map", "--d", "1:2", "--l", "2:4:2"], "A:B:N"),
        (
            vec![
                "sweep", "--l", "10", "--d", "2", "--tf-min", "6", "--tf-max", "1", "--points", "3",
            ],
            "A <= B",
        ),
        (
            vec![
                "sweep", "--l", "10", "--d", "2", "--tf-min", "1", "--tf-max", "6", "--points", "0",
            ],
            "at least 1",
        ),
        (
            vec![
                "sweep", "--l", "10", "--d", "2", "--tf-min", "1", "--tf-max", "inf", "--points",
                "3",
            ],
            "finite",
        ),
        (
            vec![
                "optimal-tf",
                "--l",
                "10",
                "--d",
                "2",
                "--tf-min",
                "5",
                "--tf-max",
                "2",
            ],
            "A <= B",
        ),
        (vec!["optimal-tf", "--l", "10", "--d", "nan"], "finite"),
        (
            vec!["optimal-tf", "--l", "10", "--d", "2", "--xtol", "0"],
            "xtol",
        ),
        (
            vec![
                "sweep", "--l", "10", "--d", "2", "--tf-min", "1", "--tf-max", "6", "--ansatz",
                "poly:8",
            ],
            "poly:8",
        ),
    ] {
        let out = sta(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("error: ") && err.contains(needle),
            "{args:?}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}

#[test]
fn figures_writes_the_four_paper_figures() {
    let dir = std::env::temp_dir().join(format!("sta-figs-{}", std::process::id()));
    let s = stdout_ok(&[
        "figures",
        "--out",
        dir.to_str().unwrap(),
        "--designs",
        "",
        "--fig4-points",
        "8",
    ]);
    for stem in [
        "fig2_cart",
        "fig3_theta",
        "fig4_theta_vs_tf",
        "fig5_min_theta",
    ] {
        for ext in ["svg", "png"] {
            let f = dir.join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&f)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{f:?}"
            );
        }
    }
    assert!(s.contains("Fig. 4 minima"), "{s}");
    std::fs::remove_dir_all(&dir).ok();
}
