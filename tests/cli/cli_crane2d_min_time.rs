//! `sta min-time` of a 2-D move (`--d X,Y`, `docs/theory.md` §11.2): the least tf meets the
//! limits per axis and on the magnitude (checked on the design's own samples, exported at
//! 1 kHz), a tf 1e-3 s shorter breaks one, the lower bound is the larger of the per-axis
//! bang-bang bounds (computed here), and a diagonal move with proportional limits gives the
//! planar answer along the line.

use crate::common::{json, ok_text};

const HANGING: [&str; 4] = ["--l", "10", "--system", "hanging"];

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn min_time(d: &str, extra: &[&str]) -> serde_json::Value {
    let mut a = vec!["min-time", "--d", d];
    a.extend_from_slice(&HANGING);
    a.extend_from_slice(extra);
    a.extend_from_slice(&["--format", "json"]);
    json(&a)
}

/// The peaks of |x0''|, |y0''| and of the acceleration's magnitude of the move `d` in `tf` s
/// (no limit given: the design is the same where it meets them), from `sta export` at 1 kHz.
fn peaks(d: &str, tf: f64, extra: &[&str]) -> [f64; 3] {
    let tf = tf.to_string();
    let mut a = vec!["export", "--d", d, "--tf", &tf, "--rate", "1000"];
    a.extend_from_slice(&HANGING);
    a.extend_from_slice(extra);
    let text = ok_text(&a);
    let mut peak = [0.0f64; 3];
    for line in text.lines().skip(1) {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let (ax, ay) = (row[3], row[6]);
        peak[0] = peak[0].max(ax.abs());
        peak[1] = peak[1].max(ay.abs());
        peak[2] = peak[2].max(ax.hypot(ay));
    }
    peak
}

#[test]
fn the_least_tf_meets_the_limits_per_axis_and_a_shorter_one_breaks_one() {
    let r = min_time("10,4", &["--a-max", "0.5,0.1"]);
    let tf = f(&r["tf_s"]);
    let within = |v: f64, limit: f64| v <= limit * (1.0 + 1e-6);
    let [ax, ay, _] = peaks("10,4", tf, &[]);
    assert!(within(ax, 0.5) && within(ay, 0.1), "{ax} {ay} at {tf}");
    let [ax, ay, _] = peaks("10,4", tf - 1e-3, &[]);
    assert!(!within(ax, 0.5) || !within(ay, 0.1), "{ax} {ay}");
    // accelerate half way, brake half way: 2 √(d/a) per axis, the larger y's
    let bound = 2.0 * (4.0f64 / 0.1).sqrt();
    assert!((f(&r["lower_bound_s"]) - bound).abs() <= 1e-9 * bound);
    assert!((f(&r["lower_bound_axes_s"][0]) - 2.0 * 20f64.sqrt()).abs() <= 1e-9);
    assert!((f(&r["gap_to_lower_bound"]) - (tf / bound - 1.0)).abs() <= 1e-12);
    assert!(tf > bound);
    // the exact design meets them too, and ends at rest on the spherical pendulum
    let e = min_time("10,4", &["--a-max", "0.5,0.1", "--ansatz", "exact"]);
    let tf = f(&e["tf_s"]);
    let [ax, ay, _] = peaks("10,4", tf, &["--ansatz", "exact"]);
    assert!(within(ax, 0.5) && within(ay, 0.1), "{ax} {ay} at {tf}");
    assert!(f(&e["fictitious_angle_deg"]) <= 1e-6, "{e}");
}

#[test]
fn a_diagonal_move_with_proportional_limits_is_the_planar_one_along_the_line() {
    let planar = json(&[
        "min-time",
        "--d",
        "10",
        "--l",
        "10",
        "--system",
        "hanging",
        "--a-max",
        "0.5",
        "--fixed-basis",
        "--free-jerk",
        "--format",
        "json",
    ]);
    let tf = f(&planar["tf_s"]);
    let xtol = 1e-4;
    // (6, 8) has length 10: limits 0.5 × (0.6, 0.8) per axis, or 0.5 on the magnitude
    for extra in [&["--a-max", "0.3,0.4"][..], &["--a-max-norm", "0.5"]] {
        let r = min_time("6,8", extra);
        let got = f(&r["tf_s"]);
        assert!((got - tf).abs() <= 2.0 * xtol, "{extra:?}: {got} vs {tf}");
        let [_, _, norm] = peaks("6,8", got, &[]);
        assert!(norm <= 0.5 * (1.0 + 1e-6), "{norm}");
    }
}
