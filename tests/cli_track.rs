//! `sta track` end to end: the trials through the real binary.

mod common;

use serde_json::Value;

use common::run as sta;

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// The paper's move with the pole 5 % longer than designed for: the open loop leaves 9.4° at
/// tf; tracking leaves at least 20× less, below 0.1° after the 2 s settle, the cart within 0.1 m.
#[test]
fn papers_move_with_a_long_pole() {
    let v = json(&[
        "track",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--plant-l",
        "10.5",
    ]);
    let open = f(&v["open_loop"]["fictitious_angle_deg"]);
    let tracked = f(&v["tracked"]["fictitious_angle_deg"]);
    assert!((open - 9.4).abs() < 0.1, "open loop {open}");
    assert!(tracked * 20.0 < open, "tracked {tracked}");
    assert!(f(&v["tracked"]["fictitious_angle_settled_deg"]) < 0.1);
    assert!(f(&v["tracked"]["cart_final_error_m"]).abs() < 0.1);
    for k in ["open_loop", "tracked", "lqr_only"] {
        for key in [
            "fictitious_angle_deg",
            "fictitious_angle_settled_deg",
            "fell",
            "fell_at_s",
            "cart_final_error_m",
            "peak_acceleration_m_s2",
            "cart_min_m",
            "cart_max_m",
            "max_abs_theta_deg",
            "saturated_fraction",
        ] {
            assert!(v[k].get(key).is_some(), "{k}.{key}");
        }
    }
}

/// The inverted double pendulum with 1° on link 1 at the start: open loop falls, tracked ends
/// at rest.
#[test]
fn double_pendulum_initial_error_is_recovered() {
    let v = json(&[
        "track",
        "--l",
        "1,1",
        "--d",
        "0.05",
        "--tf",
        "2",
        "--theta0-deg",
        "1,0",
    ]);
    assert_eq!(v["open_loop"]["fell"], true);
    assert_eq!(v["tracked"]["fell"], false);
    assert!(f(&v["tracked"]["fictitious_angle_settled_deg"]) < 0.1);
}

/// Noise with a seed: the same output bit for bit; a Monte Carlo reports its success rates.
#[test]
fn seeded_noise_and_monte_carlo_are_reproducible() {
    let args = [
        "track",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--runs",
        "40",
        "--seed",
        "7",
        "--l-error-std",
        "0.05",
        "--noise-deg",
        "0.05",
        "--rate",
        "100",
        "--format",
        "json",
    ];
    let (a, b) = (sta(&args), sta(&args));
    assert_eq!(a.0, 0, "{}", a.2);
    assert_eq!(a.1, b.1);
    let v: Value = serde_json::from_str(&a.1).unwrap();
    assert_eq!(v["runs"], 40);
    assert_eq!(f(&v["success_rate"]["tracked"]), 1.0);
    assert!(v["quantiles"]["tracked"]["fictitious_angle_settled_deg"]["p95"].is_number());
}

/// Saturation below the design's own peak is reported, never a panic; bad settings are one
/// line and exit 2.
#[test]
fn saturation_and_bad_settings() {
    let v = json(&[
        "track", "--l", "10", "--d", "2", "--tf", "6", "--a-max", "1", "--rate", "100",
    ]);
    assert!(f(&v["tracked"]["saturated_fraction"]) > 0.0);
    for bad in [
        vec!["--runs", "0"],
        vec!["--rate", "-5"],
        vec!["--theta0-deg", "1,2,3"],
        vec!["--plant-l", "1,-1"],
    ] {
        let mut a = vec!["track", "--l", "10", "--d", "2", "--tf", "6"];
        a.extend(bad.iter());
        let (code, _, err) = sta(&a);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{bad:?}: {err}");
    }
}
