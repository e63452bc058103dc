//! `sta design` and `sta simulate` of a 2-D move (`--d X,Y`, `docs/theory.md` §11.2): the
//! exact 2-D design ends at rest, y = 0 and a straight diagonal move give the planar command's
//! Θ (a separate simulator: the planar one), per-axis and magnitude limits are met or refused,
//! the trace carries both axes, the true plant (`--plant-*`) and the drive's grid
//! (`--sample-rate`) are honoured, what a 2-D move cannot honour is refused by name, and every
//! command that does not take a 2-D move refuses it in one line.

use crate::common::{self, fails, json, ok_text};

const HANGING: [&str; 4] = ["--l", "10", "--system", "hanging"];
const TIGHT: [&str; 4] = ["--rtol", "1e-12", "--atol", "1e-14"];

fn args<'a>(cmd: &'a str, d: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![cmd, "--d", d, "--tf", "20"];
    a.extend_from_slice(&HANGING);
    a.extend_from_slice(extra);
    a
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

#[test]
fn the_exact_2d_design_ends_at_rest_on_the_spherical_pendulum() {
    let r = json(&args(
        "simulate",
        "10,4",
        &[
            "--ansatz", "exact", "--a-max", "0.5,0.3", "--format", "json",
        ],
    ));
    assert_eq!(r["params"]["design"], "exact");
    let e = &r["exact"];
    let end = ["alpha_deg", "alpha_dot_deg_s", "beta_deg", "beta_dot_deg_s"]
        .map(|k| f(&e[k]).to_radians().abs());
    assert!(end.iter().all(|v| *v <= 1e-9), "{end:?}");
    assert!(f(&e["theta_final_deg"]) <= 1e-9_f64.to_degrees());
    // the linear design per axis leaves the coupling of (T11.32)–(T11.33) on the exact model
    let linear = json(&args("simulate", "10,4", &["--format", "json"]));
    let coupling = f(&linear["exact"]["theta_final_deg"]);
    assert!(coupling > 1e-5 && coupling < 1e-2, "{coupling}");
    assert!(f(&linear["linear"]["theta_final_deg"]) < 1e-9);
    // the trolley ends at d on both axes
    assert!((f(&r["cart_x"]["final_position"]) - 10.0).abs() < 1e-9);
    assert!((f(&r["cart_y"]["final_position"]) - 4.0).abs() < 1e-9);
    assert!(f(&r["shooting"]["residual"]) <= 1e-9);
}

#[test]
fn y_zero_and_a_straight_diagonal_give_the_planar_figures() {
    let planar = json(&args(
        "simulate",
        "10",
        &[&TIGHT[..], &["--format", "json"]].concat(),
    ));
    let theta = f(&planar["fictitious_angle_deg"]);
    let peak = f(&planar["peak_acceleration_m_s2"]);
    let along_x = json(&args(
        "simulate",
        "10,0",
        &[&TIGHT[..], &["--format", "json"]].concat(),
    ));
    assert!((f(&along_x["exact"]["theta_final_deg"]) - theta).abs() <= 1e-10);
    assert!((f(&along_x["cart_x"]["peak_acceleration"]) - peak).abs() <= 1e-12 * peak);
    assert!(f(&along_x["exact"]["beta_deg"]).abs() == 0.0);
    // (6, 8) has length 10: the same poly7 along the line (§11.2's symmetry)
    let diagonal = json(&args(
        "simulate",
        "6,8",
        &[&TIGHT[..], &["--format", "json"]].concat(),
    ));
    assert!((f(&diagonal["exact"]["theta_final_deg"]) - theta).abs() <= 1e-10);
    assert!((f(&diagonal["magnitude"]["acceleration_m_s2"]) - peak).abs() <= 1e-6 * peak);
}

#[test]
fn per_axis_and_magnitude_limits_are_met_or_refused() {
    let r = json(&args(
        "design",
        "10,4",
        &[
            "--a-max",
            "0.5,0.1",
            "--a-max-norm",
            "0.3",
            "--format",
            "json",
        ],
    ));
    assert!(f(&r["cart_y"]["peak_acceleration"]) <= 0.1);
    assert!(f(&r["magnitude"]["acceleration_m_s2"]) <= 0.3);
    // the bridge slower than its trolley: poly7 breaks 0.05 m/s² along y
    fails(
        &args("design", "10,4", &["--a-max", "0.5,0.05"]),
        2,
        "a_max",
    );
    fails(
        &args("design", "10,4", &["--a-max-norm", "0.2"]),
        2,
        "a_max",
    );
}

#[test]
fn the_trace_has_both_axes() {
    let text = ok_text(&args(
        "simulate",
        "10,4",
        &["--trace", "-", "--trace-points", "11"],
    ));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "t,x0,vx,ax,y0,vy,ay,alpha,alpha_dot,beta,beta_dot,alpha_linear,beta_linear"
    );
    assert_eq!(lines.len(), 12);
    let last: Vec<f64> = lines[11].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[0] - 20.0).abs() < 1e-12);
    assert!((last[1] - 10.0).abs() < 1e-9 && (last[4] - 4.0).abs() < 1e-9);
}

#[test]
fn export_writes_both_axes_as_the_trace_does() {
    let text = ok_text(&args("export", "10,4", &["--rate", "1"]));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t_s,x_m,v_m_s,a_m_s2,y_m,v_y_m_s,a_y_m_s2");
    assert_eq!(lines.len(), 22);
    let trace = ok_text(&args(
        "simulate",
        "10,4",
        &["--trace", "-", "--trace-points", "21"],
    ));
    let row = |l: &str| -> Vec<f64> { l.split(',').map(|v| v.parse().unwrap()).collect() };
    for (e, t) in lines[1..].iter().zip(trace.lines().skip(1)) {
        let (e, t) = (row(e), row(t));
        // export's x, v, a, y, v_y, a_y against the trace's x0, vx, ax, y0, vy, ay
        for k in 0..7 {
            assert!(
                (e[k] - t[k]).abs() <= 1e-12 * (1.0 + t[k].abs()),
                "{e:?} {t:?}"
            );
        }
    }
    let last = row(lines[21]);
    assert!((last[1] - 10.0).abs() < 1e-9 && (last[4] - 4.0).abs() < 1e-9);
}

#[test]
fn commands_without_a_2d_move_refuse_it_in_one_line() {
    let png = common::tmp("crane2d_refused.png");
    let png = png.to_str().unwrap_or("");
    let cases: Vec<Vec<&str>> = vec![
        args("export", "10,4", &["--format", "json"]),
        args("track", "10,4", &[]),
        args("plot", "10,4", &["--out", png]),
        args("sensitivity", "10,4", &[]),
        vec![
            "sweep", "--l", "10", "--d", "10,4", "--tf-min", "5", "--tf-max", "20",
        ],
        vec![
            "optimal-tf",
            "--l",
            "10",
            "--d",
            "10,4",
            "--tf-min",
            "5",
            "--tf-max",
            "20",
        ],
        args("design", "10", &["--a-max", "0.5,0.3"]),
        args("simulate", "10", &["--v-max", "1,1"]),
        args("design", "10", &["--a-max-norm", "0.3"]),
        args("design", "10", &["--start-theta-y-deg", "2"]),
    ];
    for a in cases {
        let (code, out, err) = common::run(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(out.is_empty(), "{a:?}: {out}");
        assert_eq!(err.lines().count(), 1, "{a:?}: {err}");
        assert!(err.contains("2-D move"), "{a:?}: {err}");
    }
}

#[test]
fn the_true_plant_is_the_planar_one_along_the_line() {
    // (6, 8) on a rope 5 % longer than designed: the planar move of 10 m on it (T11.37), by
    // the planar simulator
    let on_plant = [&TIGHT[..], &["--plant-l", "10.5", "--format", "json"]].concat();
    let planar = json(&args("simulate", "10", &on_plant));
    let theta = f(&planar["fictitious_angle_deg"]);
    let diagonal = json(&args("simulate", "6,8", &on_plant));
    assert_eq!(f(&diagonal["params"]["plant"]["rope_length_m"]), 10.5);
    assert_eq!(f(&diagonal["params"]["rope_length_m"]), 10.0);
    let got = f(&diagonal["exact"]["theta_final_deg"]);
    assert!(
        (got - theta).abs() <= 1e-8 * theta.max(1.0),
        "{got} {theta}"
    );
    // the mismatch leaves a swing the design's own plant does not
    let own = json(&args(
        "simulate",
        "6,8",
        &[&TIGHT[..], &["--format", "json"]].concat(),
    ));
    let own_theta = f(&own["exact"]["theta_final_deg"]);
    assert!(theta > 20.0 * own_theta, "{theta} {own_theta}");
    assert!(own["params"].get("plant").is_none());
}

#[test]
fn the_drive_grid_rounds_tf_up_for_a_2d_move() {
    let out = common::sta(&[
        "design",
        "--d",
        "10,4",
        "--tf",
        "19.95",
        "--sample-rate",
        "10",
        "--l",
        "10",
        "--system",
        "hanging",
        "--format",
        "json",
    ]);
    assert!(out.status.success());
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(f(&r["params"]["tf"]), 20.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("tf rounded up from 19.95 s to 20 s"), "{err}");
    let at_20 = json(&args("design", "10,4", &["--format", "json"]));
    assert_eq!(r["cart_y"], at_20["cart_y"]);
}

#[test]
fn the_track_ends_are_the_x_axis_and_theta_final_max_warns() {
    // x ends at 4 m, y at 10 m: --x-max 5 bounds x alone
    json(&args(
        "design",
        "4,10",
        &["--x-max", "5", "--format", "json"],
    ));
    fails(&args("design", "4,10", &["--x-max", "3"]), 2, "x_max");
    // the linear design's coupling (about 1e-3 deg) is beyond a tolerance of 1e-6 deg
    let (code, _, err) = common::run(&args("design", "10,4", &["--theta-final-max", "1e-6"]));
    assert_eq!(code, 0, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("warning: ") && err.contains("--theta-final-max"),
        "{err}"
    );
    let (code, _, err) = common::run(&args("design", "10,4", &[]));
    assert!(code == 0 && err.is_empty(), "{err}");
}

#[test]
fn what_a_2d_move_cannot_honour_is_refused_by_name() {
    let saved = common::tmp("crane2d_refused.json");
    let gif = common::tmp("crane2d_track.gif");
    let (saved, gif) = (saved.to_str().unwrap_or(""), gif.to_str().unwrap_or(""));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (args("design", "10,4", &["--save", saved]), "--save"),
        (args("design", "10,4", &["--theta-max", "5"]), "--theta-max"),
        (
            args("design", "10,4", &["--max-seconds", "5"]),
            "--max-seconds",
        ),
        (
            args("design", "10,4", &["--end-accel", "free"]),
            "--end-accel",
        ),
        (
            args("simulate", "10,4", &["--high-accuracy"]),
            "--high-accuracy",
        ),
        (
            args("simulate", "10,4", &["--method", "dopri5"]),
            "--method",
        ),
        (
            args("simulate", "10,4", &["--plant-damping", "0.1"]),
            "--plant-",
        ),
        (
            args("simulate", "10,4", &["--sensitivity"]),
            "--sensitivity",
        ),
        (
            args("animate", "10,4", &["--track", "tracked", "--out", gif]),
            "--track",
        ),
        (
            args("animate", "10,4", &["--high-accuracy", "--out", gif]),
            "--high-accuracy",
        ),
        (args("export", "10,4", &["--format", "json"]), "CSV"),
    ];
    for (a, needle) in cases {
        fails(&a, 2, needle);
    }
}
