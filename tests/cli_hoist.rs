//! `sta simulate` of a hoisting move (`docs/theory.md` §11.1): the command, its exact
//! design, the refusals, and that a final length equal to the initial one is today's path.

mod common;

use common::{fails, json, ok};

const HOIST: &[&str] = &[
    "simulate",
    "--l",
    "8",
    "--l-final",
    "3",
    "--d",
    "20",
    "--tf",
    "20",
    "--system",
    "hanging",
    "--rtol",
    "1e-12",
    "--atol",
    "1e-15",
    "--format",
    "json",
];

fn with(extra: &[&str]) -> Vec<&'static str> {
    let mut a: Vec<&'static str> = HOIST.to_vec();
    for e in extra {
        a.push(Box::leak(e.to_string().into_boxed_str()));
    }
    a
}

#[test]
fn the_linear_hoisting_design_ends_at_rest_on_the_linear_model() {
    let v = json(HOIST);
    assert!(v["linear_theta_final_rad"].as_f64().unwrap().abs() < 1e-12);
    assert!(v["linear_theta_dot_final_rad_s"].as_f64().unwrap().abs() < 1e-12);
    assert_eq!(v["rope_length_final_m"].as_f64(), Some(3.0));
    // (T11.10): 5·35/16/20 m/s and 5·420/(25√5)/400 m/s²
    let hv = v["hoist_peak_velocity_m_s"].as_f64().unwrap();
    assert!((hv - 5.0 * 35.0 / 16.0 / 20.0).abs() < 1e-12);
    let ha = v["hoist_peak_acceleration_m_s2"].as_f64().unwrap();
    assert!((ha - 5.0 * 420.0 / (25.0 * 5f64.sqrt()) / 400.0).abs() < 1e-12);
    assert!((v["cart_final_m"].as_f64().unwrap() - 20.0).abs() < 1e-9);
    assert!(v["fictitious_angle_deg"].as_f64().unwrap() > 1e-6);
}

#[test]
fn the_exact_hoisting_design_ends_at_rest_on_the_exact_model() {
    let v = json(&with(&["--ansatz", "exact"]));
    assert_eq!(v["design"], "hoist exact");
    assert!(v["theta_final_rad"].as_f64().unwrap().abs() <= 1e-9);
    assert!(v["theta_dot_final_rad_s"].as_f64().unwrap().abs() <= 1e-9);
    assert!((v["cart_final_m"].as_f64().unwrap() - 20.0).abs() < 1e-9);
}

#[test]
fn a_final_length_equal_to_the_initial_one_is_the_single_input_path_to_the_bit() {
    let base = [
        "simulate", "--l", "8", "--d", "20", "--tf", "20", "--system", "hanging", "--format",
        "json",
    ];
    let mut same = base.to_vec();
    same.extend(["--l-final", "8"]);
    assert_eq!(ok(&base), ok(&same));
}

#[test]
fn bad_hoists_are_refused_in_one_line() {
    // 5 m in 1 s: l'' peaks at 37.6 m/s² > g
    fails(
        &[
            "simulate",
            "--l",
            "8",
            "--l-final",
            "3",
            "--d",
            "1",
            "--tf",
            "1",
            "--system",
            "hanging",
        ],
        2,
        "slack",
    );
    fails(&with(&["--hoist-v-max", "0.5"]), 2, "hoist-v-max");
    fails(&with(&["--hoist-a-max", "0.05"]), 2, "hoist-a-max");
    fails(&with(&["--hoist-end", "25"]), 2, "hoist-end");
    fails(&with(&["--robust"]), 2, "--robust");
    fails(&with(&["--ansatz", "fourier:8"]), 2, "fourier:8");
    fails(&with(&["--a-max", "0.1"]), 2, "a-max");
    fails(
        &[
            "simulate",
            "--l",
            "8",
            "--l-final",
            "3",
            "--d",
            "20",
            "--tf",
            "20",
        ],
        2,
        "hanging",
    );
    fails(
        &[
            "simulate",
            "--l",
            "8,3",
            "--l-final",
            "3",
            "--d",
            "20",
            "--tf",
            "20",
            "--system",
            "hanging",
        ],
        2,
        "single link",
    );
}

#[test]
fn the_trace_has_the_rope_columns() {
    let path = common::tmp("hoist_trace.csv");
    let p = path.to_str().unwrap();
    ok(&with(&["--trace", p, "--trace-points", "11"]));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,x0,v,a,theta,theta_dot,theta_linear,l_m,l_dot_m_s,l_ddot_m_s2"
    );
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[0], 20.0);
    assert_eq!(last[7], 3.0);
    assert_eq!(last[8], 0.0);
}
