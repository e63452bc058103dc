//! Moves between two states through the command line (`docs/theory.md` (T12.8)–(T12.13)):
//! `--start-theta-deg`, `--start-omega-deg-s`, `--end-v` and the cart's start, on the linear,
//! optimised and shooting designs, checked against a classical Runge–Kutta of the linear and
//! the exact pendulum written here and driven by the trace's own cart acceleration.

use crate::common;

use common::{fails, json, ok, tmp};
use proptest::prelude::*;

const SWINGING: &[&str] = &[
    "--l",
    "5",
    "--d",
    "10",
    "--tf",
    "8",
    "--system",
    "hanging",
    "--start-theta-deg",
    "5",
    "--start-omega-deg-s",
    "-3",
];

fn args(head: &[&str], extra: &[&str]) -> Vec<&'static str> {
    head.iter()
        .chain(extra)
        .map(|s| &*Box::leak(s.to_string().into_boxed_str()))
        .collect()
}

fn simulate(extra: &[&str]) -> serde_json::Value {
    let mut a = vec!["simulate"];
    a.extend(args(SWINGING, extra));
    a.extend(["--rtol", "1e-12", "--atol", "1e-15", "--format", "json"]);
    json(&a)
}

fn max_link(e: &serde_json::Value) -> f64 {
    e["theta_rad"]
        .as_array()
        .unwrap()
        .iter()
        .chain(e["theta_dot_rad_s"].as_array().unwrap())
        .map(|v| v.as_f64().unwrap())
        .fold(0.0, f64::max)
}

/// The columns t, a, theta, theta_linear of `sta simulate … --trace -`.
fn trace(extra: &[&str], points: usize) -> Vec<[f64; 4]> {
    let mut a = vec!["simulate"];
    a.extend(args(SWINGING, extra));
    let n = points.to_string();
    a.extend(args(
        &[
            "--rtol",
            "1e-12",
            "--atol",
            "1e-15",
            "--trace",
            "-",
            "--trace-points",
            &n,
        ],
        &[],
    ));
    let text = String::from_utf8(ok(&a)).unwrap();
    text.lines()
        .skip(1)
        .map(|line| {
            let c: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
            [c[0], c[3], c[4], c[6]]
        })
        .collect()
}

/// `[θ, θ']` at the last sample of the hanging pendulum of length `l` driven by the sampled
/// acceleration, by RK4 over pairs of samples (the midpoint a sample), from `start`: the
/// exact equation `l θ'' = −g sin θ − a cos θ` or its linearisation.
fn rk4(rows: &[[f64; 4]], l: f64, start: [f64; 2], exact: bool) -> [f64; 2] {
    let g = 9.81;
    let f = |a: f64, s: [f64; 2]| {
        let dd = if exact {
            (-g * s[0].sin() - a * s[0].cos()) / l
        } else {
            (-g * s[0] - a) / l
        };
        [s[1], dd]
    };
    let mut s = start;
    for k in (0..rows.len() - 2).step_by(2) {
        let h = rows[k + 2][0] - rows[k][0];
        let (a0, a1, a2) = (rows[k][1], rows[k + 1][1], rows[k + 2][1]);
        let add = |s: [f64; 2], d: [f64; 2], c: f64| [s[0] + c * d[0], s[1] + c * d[1]];
        let k1 = f(a0, s);
        let k2 = f(a1, add(s, k1, h / 2.0));
        let k3 = f(a1, add(s, k2, h / 2.0));
        let k4 = f(a2, add(s, k3, h));
        s = [0, 1].map(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    s
}

#[test]
fn the_linear_design_from_a_swinging_start_ends_at_rest_on_the_linear_model() {
    let v = simulate(&[]);
    let e = &v["linear"]["end_state_error"];
    assert!(max_link(e) < 1e-12, "{e}");
    assert!(v["end_state_error"].is_object());
    assert!(
        v["params"]["boundary"]["start"]["theta"][0]
            .as_f64()
            .unwrap()
            > 0.08
    );
    // independently: an RK4 of the linear model under the trace's own acceleration
    let rows = trace(&[], 40_001);
    let start = [5f64.to_radians(), (-3f64).to_radians()];
    assert_eq!(rows[0][2], start[0]);
    let [th, om] = rk4(&rows, 5.0, start, false);
    assert!(th.abs() < 1e-11 && om.abs() < 1e-11, "{th} {om}");
    // the run from rest under the same design would not be at rest: the start is used
    let last = rows.last().unwrap();
    assert!((last[3] - th).abs() < 1e-11);
}

#[test]
fn the_shooting_design_from_a_swinging_start_ends_at_rest_on_the_exact_model() {
    let v = simulate(&["--ansatz", "exact-shooting"]);
    let e = &v["end_state_error"];
    assert!(max_link(e) < 1e-9, "{e}");
    assert!(e["cart_position_m"].as_f64().unwrap() < 1e-9, "{e}");
    assert!(e["cart_velocity_m_s"].as_f64().unwrap() < 1e-9, "{e}");
    // independently: an RK4 of the exact equation under the trace's acceleration
    let rows = trace(&["--ansatz", "exact-shooting"], 80_001);
    let start = [5f64.to_radians(), (-3f64).to_radians()];
    let [th, om] = rk4(&rows, 5.0, start, true);
    assert!(th.abs() < 1e-8 && om.abs() < 1e-8, "{th} {om}");
}

#[test]
fn an_arrival_at_cruising_speed_ends_with_no_swing() {
    for ansatz in ["poly7", "exact-shooting"] {
        let v = simulate(&["--end-v", "0.5", "--ansatz", ansatz]);
        let (e, tol) = if ansatz == "poly7" {
            (&v["linear"]["end_state_error"], 1e-12)
        } else {
            (&v["end_state_error"], 1e-9)
        };
        assert!(max_link(e) < tol, "{ansatz}: {e}");
        assert!(
            e["cart_velocity_m_s"].as_f64().unwrap() < 1e-9,
            "{ansatz}: {e}"
        );
        assert!((v["cart_final_velocity_m_s"].as_f64().unwrap() - 0.5).abs() < 1e-9);
    }
}

#[test]
fn a_double_pendulum_starts_swinging_and_ends_at_rest() {
    let head = [
        "simulate",
        "--l",
        "1,1",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "4",
        "--start-theta-deg",
        "2,-1",
        "--start-omega-deg-s",
        "0,3",
        "--rtol",
        "1e-12",
        "--atol",
        "1e-15",
        "--format",
        "json",
    ];
    let v = json(&head);
    assert!(max_link(&v["linear"]["end_state_error"]) < 1e-11, "{v}");
    let v = json(&args(&head, &["--ansatz", "exact"]));
    assert!(
        max_link(&v["end_state_error"]) < 1e-9,
        "{}",
        v["end_state_error"]
    );
}

#[test]
fn an_optimised_design_takes_the_boundary_as_its_rows() {
    let v = simulate(&[
        "--ansatz",
        "bernstein:14",
        "--objective",
        "peak-accel",
        "--a-max",
        "3",
    ]);
    assert!(max_link(&v["linear"]["end_state_error"]) < 1e-10, "{v}");
    assert!(v["peak_acceleration_m_s2"].as_f64().unwrap() <= 3.0 * (1.0 + 1e-9));
    let mut a = vec!["simulate"];
    a.extend(args(
        SWINGING,
        &["--ansatz", "bernstein:14", "--v-max", "3"],
    ));
    fails(&a, 2, "v_max");
}

#[test]
fn bad_start_states_are_one_line_with_exit_2() {
    let a = ["simulate", "--l", "5", "--d", "1", "--tf", "8"];
    fails(
        &args(&a, &["--start-theta-deg", "1,2"]),
        2,
        "one value per link",
    );
    fails(&args(&a, &["--start-v", "nan"]), 2, "start-v");
    fails(
        &args(&a, &["--start-theta-deg", "1", "--ansatz", "exact"]),
        2,
        "exact-shooting",
    );
    // map, sensitivity and animate take a start state, and check it the same way
    fails(
        &["map", "--l", "5", "--d", "1", "--start-theta-deg", "1,2"],
        2,
        "one value per link",
    );
}

#[test]
fn a_design_file_keeps_its_boundary() {
    let path = tmp("swinging.json");
    let p = path.to_str().unwrap();
    let mut a = vec!["design"];
    a.extend(args(SWINGING, &["--save", p]));
    ok(&a);
    let loaded = json(&[
        "simulate", "--load", p, "--rtol", "1e-12", "--atol", "1e-15", "--format", "json",
    ]);
    let direct = simulate(&[]);
    // the file's degrees → radians round trip may move the design by an ulp
    let (a, b) = (&loaded["end_state_error"], &direct["end_state_error"]);
    assert!(
        (max_link(a) - max_link(b)).abs() <= 1e-9 * max_link(b),
        "{a} {b}"
    );
    assert_eq!(loaded["params"]["boundary"], direct["params"]["boundary"]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    /// Any start state, either orientation: one answer or one error line, never a panic or
    /// a NaN in the output.
    #[test]
    fn random_start_states_never_panic_or_print_nan(
        theta in -200.0f64..200.0, omega in -100.0f64..100.0, v in -2.0f64..2.0,
        hanging in any::<bool>(),
    ) {
        let (t, w, sv) = (format!("{theta}"), format!("{omega}"), format!("{v}"));
        let system = if hanging { "hanging" } else { "inverted" };
        let a = [
            "simulate", "--l", "2", "--d", "1", "--tf", "3", "--system", system,
            "--start-theta-deg", &t, "--start-omega-deg-s", &w, "--start-v", &sv,
            "--format", "json",
        ];
        let (code, out, err) = common::run(&a);
        prop_assert!([0, 2, 3, 4].contains(&code), "{code}: {err}");
        prop_assert!(!out.contains("NaN") && !err.contains("panicked"));
        prop_assert!(err.lines().count() <= 1, "{err}");
    }
}

#[test]
fn an_export_starts_at_the_start_state() {
    let text = String::from_utf8(ok(&[
        "export",
        "--l",
        "5",
        "--system",
        "hanging",
        "--d",
        "10",
        "--tf",
        "8",
        "--start-v",
        "0.5",
        "--start-x",
        "-1",
        "--start-theta-deg",
        "5",
        "--rate",
        "100",
        "--out",
        "-",
    ]))
    .unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert_eq!(first[0], 0.0);
    assert!((first[1] + 1.0).abs() < 1e-12, "x(0) = {}", first[1]);
    assert!((first[2] - 0.5).abs() < 1e-12, "v(0) = {}", first[2]);
    assert!(
        (first[5] - 5f64.to_radians()).abs() < 1e-12,
        "theta(0) = {}",
        first[5]
    );
    assert!((last[1] - 10.0).abs() < 1e-9, "x(tf) = {}", last[1]);
    assert!(last[2].abs() < 1e-9, "v(tf) = {}", last[2]);
}

#[test]
fn the_simulate_csv_has_the_end_state_columns_of_the_table() {
    let mut a = vec!["simulate"];
    a.extend(args(SWINGING, &[]));
    a.extend(["--rtol", "1e-12", "--atol", "1e-15", "--format", "csv"]);
    let out = String::from_utf8(ok(&a)).unwrap();
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row = lines.next().unwrap();
    let cell = |name: &str| {
        let i = header.iter().position(|h| *h == name).expect(name);
        // the per-link lists are quoted JSON arrays
        let mut fields = csv_fields(row);
        fields.swap_remove(i)
    };
    let v = simulate(&[]);
    let linear: Vec<f64> =
        serde_json::from_str(&cell("linear_end_state_error_theta_dot_rad_s")).unwrap();
    let json_value = v["linear"]["end_state_error"]["theta_dot_rad_s"][0].as_f64();
    assert_eq!(Some(linear[0]), json_value);
    assert!(linear[0] < 1e-12);
    let x: f64 = cell("end_state_error_cart_position_m").parse().unwrap();
    assert!(x < 1e-9);
    // a move from rest to rest keeps its columns
    let rest = String::from_utf8(ok(&[
        "simulate", "--l", "10", "--d", "2", "--tf", "6", "--format", "csv",
    ]))
    .unwrap();
    assert!(!rest.contains("end_state_error"));
}

/// The fields of one CSV row, quotes removed.
fn csv_fields(row: &str) -> Vec<String> {
    let (mut out, mut field, mut quoted) = (Vec::new(), String::new(), false);
    for c in row.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut field)),
            c => field.push(c),
        }
    }
    out.push(field);
    out
}
