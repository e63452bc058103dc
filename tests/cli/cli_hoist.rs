//! `sta simulate` of a hoisting move (`docs/theory.md` §11.1): the command, its exact
//! design, the refusals, and that a final length equal to the initial one is today's path.

use crate::common::{self, hoisting};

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
    fails(&with(&["--ansatz", "shooting"]), 2, "shooting");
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

/// The trolley of (T11.4) written out again from the polynomials of (T11.6) and (T11.8):
/// `x0 = x_L + l x_L''/(g − l'')` with `x_L = 20 a1(t/20)` and `l = 8 − 5 s(t/20)`.
fn trolley_by_hand(t: f64) -> (f64, f64) {
    let (d, tf, g) = (20.0, 20.0, 9.81);
    let u: f64 = t / tf;
    let a1 = 126.0 * u.powi(5) - 420.0 * u.powi(6) + 540.0 * u.powi(7) - 315.0 * u.powi(8)
        + 70.0 * u.powi(9);
    let a1dd = 20.0 * 126.0 * u.powi(3) - 30.0 * 420.0 * u.powi(4) + 42.0 * 540.0 * u.powi(5)
        - 56.0 * 315.0 * u.powi(6)
        + 72.0 * 70.0 * u.powi(7);
    let s = 35.0 * u.powi(4) - 84.0 * u.powi(5) + 70.0 * u.powi(6) - 20.0 * u.powi(7);
    let sdd = 420.0 * u.powi(2) * (1.0 - u).powi(2) * (1.0 - 2.0 * u);
    let l = 8.0 - 5.0 * s;
    let ldd = -5.0 * sdd / (tf * tf);
    (d * a1 + l * d * a1dd / (tf * tf) / (g - ldd), l)
}

#[test]
fn export_has_the_rope_columns_and_the_trolley_of_the_load_path() {
    let text = String::from_utf8(ok(&hoisting("export", &["--tf", "20", "--rate", "2"]))).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(
        lines.next().unwrap(),
        "t_s,x_m,v_m_s,a_m_s2,j_m_s3,theta_rad,l_m,l_dot_m_s,l_ddot_m_s2"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 41);
    for r in &rows {
        let (x, l) = trolley_by_hand(r[0]);
        assert!(
            (r[1] - x).abs() < 1e-12 * 20.0,
            "x at t = {}: {} vs {x}",
            r[0],
            r[1]
        );
        assert!((r[6] - l).abs() < 1e-12 * 8.0, "l at t = {}", r[0]);
    }
    let last = rows.last().unwrap();
    assert_eq!((last[0], last[1], last[6], last[7]), (20.0, 20.0, 3.0, 0.0));
}

#[test]
fn code_export_of_a_hoisting_move_is_refused_in_one_line() {
    for format in ["c", "st"] {
        fails(
            &hoisting("export", &["--tf", "20", "--format", format]),
            2,
            "--format c and st",
        );
    }
}

#[test]
fn design_reports_the_rope_and_its_file_keeps_the_hoist() {
    let v = json(&hoisting("design", &["--tf", "20", "--format", "json"]));
    assert_eq!(v["label"], "hoist");
    assert_eq!(v["coefficients_of"], "x_L");
    assert_eq!(v["rope_length_final_m"].as_f64(), Some(3.0));
    assert!(v["exact_check"]["fictitious_angle_deg"].as_f64().unwrap() > 1e-6);
    // d·a1(τ) (T11.6)
    let c: Vec<f64> = v["coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(
        c,
        [0.0, 0.0, 0.0, 0.0, 0.0, 2520.0, -8400.0, 10800.0, -6300.0, 1400.0]
    );
    let file = common::tmp("hoist_design.json");
    let f = file.to_str().unwrap();
    ok(&hoisting(
        "design",
        &["--tf", "20", "--ansatz", "exact", "--save", f],
    ));
    let saved = std::fs::read_to_string(&file).unwrap();
    assert!(saved.contains("\"l_final\": 3.0"), "{saved}");
    let loaded = json(&["simulate", "--load", f, "--format", "json"]);
    let direct = json(&hoisting(
        "simulate",
        &["--tf", "20", "--ansatz", "exact", "--format", "json"],
    ));
    assert_eq!(loaded, direct);
    assert_eq!(loaded["design"], "hoist exact");
}

#[test]
fn sweep_and_optimal_tf_simulate_the_hoisting_crane() {
    let v = json(&hoisting(
        "sweep",
        &[
            "--tf-min", "10", "--tf-max", "20", "--points", "3", "--format", "json", "--rtol",
            "1e-12", "--atol", "1e-15",
        ],
    ));
    let pts = v["points"].as_array().unwrap();
    let at20 = pts.last().unwrap();
    assert_eq!(at20["tf_s"].as_f64(), Some(20.0));
    // the same Θ as simulate's hoisting report (T11.11)
    let s = json(HOIST);
    let (a, b) = (
        at20["fictitious_angle_deg"].as_f64().unwrap(),
        s["fictitious_angle_deg"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    let o = json(&hoisting(
        "optimal-tf",
        &["--tf-min", "8", "--tf-max", "14", "--format", "json"],
    ));
    // the interior minimum near 11.6 s: its Θ is simulate's at that tf
    let tf = o["tf_opt_s"].as_f64().unwrap();
    assert!(tf > 8.5 && tf < 13.5, "{o}");
    let tf_text = format!("{tf}");
    let s = json(&hoisting(
        "simulate",
        &["--tf", &tf_text, "--format", "json"],
    ));
    let (a, b) = (
        o["fictitious_angle_deg"].as_f64().unwrap(),
        s["fictitious_angle_deg"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-6 * b, "{a} vs {b}");
}

#[test]
fn min_time_takes_the_hoists_limit() {
    // only the hoist's limit: tf* = sqrt(420 Δ/(25√5 a)) by (T11.10), Δ = 5 m, a = 0.2 m/s²
    let v = json(&hoisting(
        "min-time",
        &["--hoist-a-max", "0.2", "--xtol", "1e-6", "--format", "json"],
    ));
    let tf = v["tf_s"].as_f64().or(v["tf"].as_f64()).unwrap();
    let closed = (420.0 * 5.0 / (25.0 * 5f64.sqrt() * 0.2)).sqrt();
    assert!((tf - closed).abs() < 1e-5, "{tf} vs {closed}");
    // both channels' limits: the trolley's a-max raises it
    let both = json(&hoisting(
        "min-time",
        &[
            "--hoist-a-max",
            "0.2",
            "--a-max",
            "0.3",
            "--xtol",
            "1e-6",
            "--format",
            "json",
        ],
    ));
    let tf2 = both["tf_s"].as_f64().or(both["tf"].as_f64()).unwrap();
    assert!(tf2 > closed + 1e-3, "{tf2}");
}

#[test]
fn animate_draws_the_rope() {
    let out = common::tmp("hoist_strip.svg");
    let o = out.to_str().unwrap();
    ok(&hoisting(
        "animate",
        &["--tf", "20", "--out", o, "--frames", "4"],
    ));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        svg.contains("l = 8.00 m") && svg.contains("l = 3.00 m"),
        "the captions name the rope"
    );
}

#[test]
fn a_final_length_equal_to_the_initial_one_is_every_commands_own_path() {
    let runs: [(&'static str, &[&str]); 4] = [
        ("design", &["--tf", "20", "--format", "json"]),
        ("export", &["--tf", "20", "--rate", "5"]),
        (
            "sweep",
            &[
                "--tf-min", "10", "--tf-max", "20", "--points", "3", "--format", "json",
            ],
        ),
        (
            "min-time",
            &["--a-max", "0.5", "--fixed-basis", "--format", "json"],
        ),
    ];
    for (cmd, extra) in runs {
        let mut base: Vec<&'static str> = vec![cmd, "--l", "8", "--d", "20", "--system", "hanging"];
        base.extend_from_slice(extra);
        let mut same = base.clone();
        same.extend(["--l-final", "8"]);
        assert_eq!(ok(&base), ok(&same), "{cmd}");
    }
}

#[test]
fn a_longer_plant_is_the_load_hung_lower_below_the_hook() {
    // --plant-l 8.5: the rope l(t) + 0.5 m throughout, Θ for 3.5 m at tf
    let v = json(&with(&["--plant-l", "8.5"]));
    assert_eq!(v["rope_length_final_m"].as_f64(), Some(3.5));
    assert!(v["linear_theta_final_rad"].as_f64().unwrap().abs() > 1e-6);
}
