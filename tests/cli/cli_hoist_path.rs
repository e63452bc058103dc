//! The hoisting crane's load path in another ansatz on the command line (`docs/theory.md`
//! §11.1, (T11.21)–(T11.23)): `--ansatz bernstein:16` ends at rest on the linear model, spends
//! less acceleration energy than `d·a1` (this test integrates the exported trolley itself),
//! every command takes it, and what is not built is refused in one line.

use crate::common::{fails, hoisting, json, ok};

/// `∫ x0''² dt` by the trapezoidal rule on an export's `a_m_s2` column at `rate` Hz.
fn exported_energy(extra: &[&str], rate: f64) -> f64 {
    let mut args = vec!["--tf", "20", "--rate"];
    let rate_text = format!("{rate}");
    args.push(&rate_text);
    args.extend_from_slice(extra);
    let text = String::from_utf8(ok(&hoisting("export", &args))).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "a_m_s2").unwrap();
    let a: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let h = 1.0 / rate;
    let inner: f64 = a[1..a.len() - 1].iter().map(|v| v * v).sum();
    h * (inner + 0.5 * (a[0] * a[0] + a[a.len() - 1] * a[a.len() - 1]))
}

#[test]
fn a_shaped_load_path_ends_at_rest_with_less_acceleration_energy() {
    let v = json(&hoisting(
        "simulate",
        &[
            "--tf",
            "20",
            "--ansatz",
            "bernstein:16",
            "--rtol",
            "1e-12",
            "--atol",
            "1e-15",
            "--format",
            "json",
        ],
    ));
    assert_eq!(v["design"], "hoist bernstein:16");
    assert!(
        v["linear_theta_final_rad"].as_f64().unwrap().abs() < 1e-11,
        "{v}"
    );
    assert!(
        v["linear_theta_dot_final_rad_s"].as_f64().unwrap().abs() < 1e-11,
        "{v}"
    );
    assert!(
        (v["cart_final_m"].as_f64().unwrap() - 20.0).abs() < 1e-9,
        "{v}"
    );
    let shaped = exported_energy(&["--ansatz", "bernstein:16"], 100.0);
    let unique = exported_energy(&[], 100.0);
    assert!(shaped < 0.99 * unique, "{shaped} vs {unique}");
    // the design's own figure is the integral this test takes
    let d = json(&hoisting(
        "design",
        &["--tf", "20", "--ansatz", "bernstein:16", "--format", "json"],
    ));
    assert_eq!(d["objective"], "accel-energy");
    let reported = d["objective_value"].as_f64().unwrap();
    assert!(
        (reported - shaped).abs() < 1e-4 * shaped,
        "{reported} vs {shaped}"
    );
}

#[test]
fn every_command_takes_the_shaped_path() {
    let b16 = ["--ansatz", "bernstein:16"];
    let with = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
        a.extend(b16.iter().map(|s| s.to_string()));
        a
    };
    let run = |cmd: &'static str, extra: &[&str]| {
        let a = with(extra);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        ok(&hoisting(cmd, &a))
    };
    let sweep = String::from_utf8(run(
        "sweep",
        &[
            "--tf-min", "10", "--tf-max", "20", "--points", "3", "--format", "json",
        ],
    ))
    .unwrap();
    assert!(sweep.contains("tf_s"), "{sweep}");
    run(
        "optimal-tf",
        &["--tf-min", "8", "--tf-max", "14", "--format", "json"],
    );
    run("min-time", &["--hoist-a-max", "0.2", "--format", "json"]);
    run("track", &["--tf", "20", "--format", "json"]);
    let svg = crate::common::tmp("hoist_b16.svg");
    run(
        "animate",
        &[
            "--tf",
            "20",
            "--frames",
            "3",
            "--out",
            svg.to_str().unwrap(),
        ],
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn what_is_not_built_for_a_hoisting_path_is_refused_by_name() {
    let sim = |extra: &[&str]| {
        let mut a = vec!["--tf", "20"];
        a.extend_from_slice(extra);
        hoisting("simulate", &a)
    };
    fails(
        &sim(&["--ansatz", "bernstein:16", "--robust"]),
        2,
        "--robust",
    );
    // d·a1 is unique: an objective has nothing to choose
    fails(&sim(&["--objective", "accel-energy"]), 2, "accel-energy");
    fails(
        &sim(&["--ansatz", "exact:bernstein:16"]),
        2,
        "exact:bernstein:16",
    );
}
