//! End-to-end tests of the residual bound over a range (`--insensitive`, `--residual-max`) and
//! of `sta sensitivity` / `sta plot --sensitivity`: the bound asked in one command is met on the
//! exact model at the samples — checked here against `sta simulate --plant-l` at those lengths
//! and between them — where the same design without it breaks it; bad specifications are one
//! line and exit 2.

use crate::common;

use common::{fails, json, ok, ok_text, tmp};

const CRANE: [&str; 10] = [
    "--l", "8", "--system", "hanging", "--d", "4", "--tf", "10", "--a-max", "0.6",
];

/// Θ of `sta simulate` for the crane's design (`extra` options) on a rope of `l` metres.
fn simulated_theta(extra: &[&str], l: f64) -> f64 {
    let l = l.to_string();
    let mut args = vec!["simulate", "--format", "json", "--plant-l", &l];
    args.extend(CRANE);
    args.extend(extra);
    json(&args)["fictitious_angle_deg"]
        .as_f64()
        .expect("a finite Θ")
}

#[test]
fn a_crane_bound_over_the_rope_is_met_on_the_exact_model() {
    let held = [
        "--ansatz",
        "bernstein:24",
        "--insensitive",
        "l=-10%:+10%",
        "--residual-max",
        "0.1",
    ];
    let mut args = vec!["design", "--format", "json"];
    args.extend(CRANE);
    args.extend(held);
    let v = json(&args);
    let range = &v["optimiser"]["range"];
    assert_eq!(range["parameter"], "l");
    assert_eq!(range["residual_max_deg"], 0.1);
    assert!(range["exact_max_deg"].as_f64().unwrap() <= 0.1);
    let samples = range["samples"].as_array().unwrap();
    assert!(samples.len() >= 11);
    // `simulate` at the samples and a quarter of the way between them: the bound holds (2 %
    // of slack off the design's own check points), and the plain design breaks it
    let ratios: Vec<f64> = samples
        .iter()
        .map(|s| s["ratio"].as_f64().unwrap())
        .collect();
    let mut plain_worst: f64 = 0.0;
    for w in ratios.windows(2).step_by(4) {
        for (r, slack) in [(w[0], 1.0 + 1e-6), (0.75 * w[0] + 0.25 * w[1], 1.02)] {
            let theta = simulated_theta(&held, 8.0 * r);
            assert!(theta <= 0.1 * slack, "l = {}: Θ = {theta}", 8.0 * r);
            plain_worst = plain_worst.max(simulated_theta(&["--ansatz", "bernstein:24"], 8.0 * r));
        }
    }
    assert!(plain_worst > 0.2, "the plain design leaves {plain_worst}°");
}

#[test]
fn sensitivity_compares_designs_side_by_side() {
    let mut args = vec![
        "sensitivity",
        "--format",
        "csv",
        "--ratio",
        "0.8:1.2",
        "--points",
        "9",
        "--ansatz",
        "bernstein:24",
        "--insensitive",
        "l=-10%:+10%",
        "--residual-max",
        "0.1",
        "--also-plain",
    ];
    args.extend(CRANE);
    let csv = ok_text(&args);
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 10, "{csv}");
    assert_eq!(rows[0].len(), 3, "ratio and two designs: {csv}");
    // at ratio 1.1 (0.8 + 0.05 k, k = 6): the held design is within its bound, the plain one
    // not, and the figure is `simulate`'s
    let row = &rows[1 + 6];
    assert!((row[0].parse::<f64>().unwrap() - 1.1).abs() < 1e-12);
    let held: f64 = row[1].parse().unwrap();
    let plain: f64 = row[2].parse().unwrap();
    assert!(held <= 0.1 && plain > 0.1, "{row:?}");
    let direct = simulated_theta(
        &[
            "--ansatz",
            "bernstein:24",
            "--insensitive",
            "l=-10%:+10%",
            "--residual-max",
            "0.1",
        ],
        8.8,
    );
    assert!((held - direct).abs() <= 1e-6 * direct, "{held} vs {direct}");
}

#[test]
fn plot_draws_the_sensitivity_curve() {
    let out = tmp("sensitivity.svg");
    let mut args = vec![
        "plot",
        "--sensitivity",
        "l",
        "--ratio",
        "0.9:1.1",
        "--points",
        "5",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(CRANE);
    ok(&args);
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"), "an SVG");
}

#[test]
fn bad_ranges_are_one_line_and_exit_2() {
    let base = |extra: &[&'static str]| {
        let mut a: Vec<&str> = vec!["design"];
        a.extend(CRANE);
        a.extend(extra);
        a
    };
    fails(
        &base(&["--insensitive", "x=-1%:1%", "--residual-max", "0.5"]),
        2,
        "invalid parameter",
    );
    fails(
        &base(&["--insensitive", "l=5%:-5%", "--residual-max", "0.5"]),
        2,
        "LO must not exceed HI",
    );
    fails(
        &base(&["--insensitive", "l=-5%:5%", "--residual-max", "95"]),
        2,
        "residual-max",
    );
    fails(
        &base(&["--insensitive", "m1=-5%:5%", "--residual-max", "0.5"]),
        2,
        "mass",
    );
    fails(&base(&["--insensitive", "l=-5%:5%"]), 2, "residual-max");
    fails(
        &base(&[
            "--ansatz",
            "exact",
            "--insensitive",
            "l=-5%:5%",
            "--residual-max",
            "0.5",
        ]),
        2,
        "--insensitive",
    );
    // a basis without freedom names one with room
    fails(
        &base(&[
            "--ansatz",
            "poly7",
            "--insensitive",
            "l=-10%:10%",
            "--residual-max",
            "0.01",
        ]),
        2,
        "bernstein",
    );
    let mut s = vec!["sensitivity", "--ratio", "1.5:0.5"];
    s.extend(CRANE);
    fails(&s, 2, "ratio");
}
