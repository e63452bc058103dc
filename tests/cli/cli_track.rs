//! `sta track` end to end: the trials through the real binary.

use crate::common;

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
            "peak_applied_acceleration_m_s2",
            "peak_speed_m_s",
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

/// A drive below the design's own peak saturates, never a panic; bad settings are one line
/// and exit 2.
#[test]
fn saturation_and_bad_settings() {
    let v = json(&[
        "track",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--drive-a-max",
        "1",
        "--rate",
        "100",
    ]);
    assert!(f(&v["tracked"]["saturated_fraction"]) > 0.0);
    assert!(f(&v["tracked"]["peak_applied_acceleration_m_s2"]) <= 1.0);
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

/// The arguments of `sta track` that `params` describes: every entry under its option's name
/// (`limits` spelled out, `robust` a flag, lists comma-separated, nulls left out).
fn args_from_params(params: &Value) -> Vec<String> {
    let text = |v: &Value| match v {
        Value::String(s) => s.clone(),
        Value::Array(a) => a
            .iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(","),
        other => other.to_string(),
    };
    let mut out = vec!["track".to_string()];
    for (k, v) in params.as_object().expect("params is an object") {
        match (k.as_str(), v) {
            (_, Value::Null) | ("robust", Value::Bool(false)) => {}
            ("robust", Value::Bool(true)) => out.push("--robust".into()),
            ("limits", Value::Object(limits)) => {
                for (name, value) in limits.iter().filter(|(_, v)| !v.is_null()) {
                    let flag = match name.as_str() {
                        "theta_max_deg" => "theta-max".to_string(),
                        other => other.replace('_', "-"),
                    };
                    out.extend([format!("--{flag}"), text(value)]);
                }
            }
            (name, value) => out.extend([format!("--{}", name.replace('_', "-")), text(value)]),
        }
    }
    out
}

/// The lab cart-pole of the tutorial (inverted, l = 0.3 m, d = 0.2 m, a ≤ 5 m/s² for the
/// design and the drive, track ±0.4 m), 20 % length errors.
const LAB: [&str; 22] = [
    "track",
    "--l",
    "0.3",
    "--d",
    "0.2",
    "--tf",
    "1.1",
    "--a-max",
    "5",
    "--x-min",
    "-0.4",
    "--x-max",
    "0.4",
    "--drive-a-max",
    "5",
    "--runs",
    "40",
    "--seed",
    "1",
    "--l-error-std",
    "0.2",
    "--rate=200",
];

/// A Monte Carlo with a saturating drive and the ±0.4 m track: the off-track runs are
/// failures, the worst excursions are the extremes of the per-run rows, and the report's
/// `params` rerun it to the same numbers.
#[test]
fn lab_monte_carlo_counts_the_track_and_reruns_from_its_params() {
    let v = json(&LAB);
    let csv_path = common::tmp("lab_runs.csv");
    let mut with_rows = LAB.to_vec();
    let path = csv_path.to_str().unwrap();
    with_rows.extend(["--per-run", path, "--format", "json"]);
    let (code, out, err) = sta(&with_rows);
    assert_eq!(code, 0, "{err}");
    assert_eq!(serde_json::from_str::<Value>(&out).unwrap(), v);
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 40);
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for c in ["open_loop", "tracked", "lqr_only"] {
        let (lo, hi, ok) = (
            col(&format!("{c}.cart_min_m")),
            col(&format!("{c}.cart_max_m")),
            col(&format!("{c}.success")),
        );
        let num = |r: &Vec<&str>, i: usize| r[i].parse::<f64>().unwrap();
        let off = rows
            .iter()
            .filter(|r| num(r, lo) < -0.4 || num(r, hi) > 0.4)
            .count();
        for r in &rows {
            if num(r, lo) < -0.4 || num(r, hi) > 0.4 {
                assert_eq!(r[ok], "false", "{c}: {r:?}");
            }
            assert!(num(r, col(&format!("{c}.peak_applied_acceleration_m_s2"))) <= 5.0);
        }
        assert_eq!(f(&v["off_track_rate"][c]), off as f64 / 40.0, "{c}");
        let successes = rows.iter().filter(|r| r[ok] == "true").count();
        assert_eq!(f(&v["success_rate"][c]), successes as f64 / 40.0, "{c}");
        let least = rows
            .iter()
            .map(|r| num(r, lo))
            .fold(f64::INFINITY, f64::min);
        let most = rows
            .iter()
            .map(|r| num(r, hi))
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(f(&v["quantiles"][c]["cart_min_m"]["max"]), least, "{c}");
        assert_eq!(f(&v["quantiles"][c]["cart_max_m"]["max"]), most, "{c}");
    }
    // this case does put runs off the track
    assert!(
        f(&v["off_track_rate"]["tracked"]) > 0.0,
        "{}",
        v["off_track_rate"]
    );
    // everything needed to rerun it is in params, under the options' names
    let again = args_from_params(&v["params"]);
    let again: Vec<&str> = again.iter().map(|s| s.as_str()).collect();
    assert_eq!(json(&again), v, "{again:?}");
}

/// Design limits go to the design, the drive's to the drive, with `--load` too; the drive
/// never applies more than its limit; Θ of the design alone on the exact model is reported.
#[test]
fn drive_limits_with_a_loaded_design() {
    let file = common::tmp("lab_design.json");
    let path = file.to_str().unwrap();
    let (code, _, err) = sta(&[
        "design", "--l", "0.3", "--d", "0.2", "--tf", "1.1", "--a-max", "5", "--x-min", "-0.4",
        "--x-max", "0.4", "--save", path,
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&[
        "track",
        "--load",
        path,
        "--plant-l",
        "0.31",
        "--drive-a-max",
        "5",
        "--drive-v-max",
        "0.6",
        "--rate",
        "200",
    ]);
    for c in ["open_loop", "tracked", "lqr_only"] {
        assert!(f(&v[c]["peak_applied_acceleration_m_s2"]) <= 5.0, "{c}");
        assert!(f(&v[c]["peak_speed_m_s"]) <= 0.6 * (1.0 + 1e-6), "{c}");
    }
    assert!(f(&v["tracked"]["peak_acceleration_m_s2"]) > 5.0);
    assert_eq!(v["params"]["limits"]["a_max"], 5.0);
    assert_eq!(v["params"]["drive_a_max"], 5.0);
    // the design alone on the exact model of its own plant and of the true plant
    let exact = &v["exact_model_theta_deg"];
    assert!(exact["design_plant_deg"].is_number() && exact["true_plant_deg"].is_number());
    assert_eq!(
        f(&exact["true_plant_deg"]),
        f(&json(&["simulate", "--load", path, "--plant-l", "0.31"])["fictitious_angle_deg"])
    );
    // the open loop's cart is the design's where the drive does not clip it: it ends at d
    let free = json(&["track", "--load", path, "--plant-l", "0.31"]);
    assert!(f(&free["open_loop"]["cart_final_error_m"]) < 1e-12);
}

/// Bounded work, implausible spreads and formats: one line, exit 2; CSV is CSV.
#[test]
fn bounds_spreads_and_formats() {
    let base = ["track", "--l", "10", "--d", "2", "--tf", "6"];
    for (extra, needle) in [
        (vec!["--rate", "1e9"], "rate"),
        (vec!["--settle", "1e6"], "settle"),
        (vec!["--runs", "2", "--l-error-std", "5"], "l_error_std"),
        (vec!["--runs", "2", "--l-error-std", "0.5"], "l_error_std"),
        (vec!["--runs", "100000", "--rate", "1000"], "runs"),
        (vec!["--drive-a-max", "0"], "drive_a_max"),
        (vec!["--runs", "2", "--per-run", "-"], "--per-run"),
    ] {
        let mut a = base.to_vec();
        a.extend(extra.iter());
        common::fails(&a, 2, needle);
    }
    let mut a = base.to_vec();
    a.extend(["--format", "csv"]);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "{out}");
    assert!(lines[0].starts_with("controller,fictitious_angle_deg,"));
    assert!(lines[2].starts_with("tracked,"));
    a.extend(["--runs", "3"]);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 4, "{out}");
    assert!(out.starts_with("run,seed,length_factor,theta0_deg_1,open_loop.success,"));
}

/// A 5 m crane: the default settle is two periods of its swing (8.97 s), long enough to read
/// what the tracker leaves.
#[test]
fn the_default_settle_is_two_periods_of_the_slowest_mode() {
    let v = json(&[
        "track",
        "--l",
        "5",
        "--d",
        "2",
        "--tf",
        "4",
        "--system",
        "hanging",
        "--plant-l",
        "5.5",
    ]);
    let settle = f(&v["params"]["settle"]);
    assert!((settle - 8.97).abs() < 0.01, "{settle}");
}

/// `--input force`: on a 1.5 kg cart the inverted link 5 % longer than designed for is caught
/// by the force-driven tracker; without errors it reproduces the acceleration-driven run; a
/// force limit holds; a cart without mass is one line and exit 2.
#[test]
fn tracking_by_a_force_on_a_cart_with_a_mass() {
    let base = [
        "track",
        "--l",
        "1",
        "--m",
        "0.5",
        "--cart-mass",
        "1.5",
        "--d",
        "0.5",
        "--tf",
        "3",
    ];
    let with = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend(extra);
        json(&a)
    };
    let by_accel = with(&[]);
    let by_force = with(&["--input", "force"]);
    assert!(by_accel.get("input").is_none());
    assert_eq!(by_force["input"], "force");
    assert!(by_accel["tracked"].get("peak_force_n").is_none());
    assert!(f(&by_force["tracked"]["peak_force_n"]) > 0.0);
    for key in ["cart_final_error_m", "fictitious_angle_settled_deg"] {
        let (a, b) = (f(&by_accel["tracked"][key]), f(&by_force["tracked"][key]));
        assert!((a - b).abs() < 1e-8, "{key}: {a} vs {b}");
    }
    let perturbed = with(&["--input", "force", "--plant-l", "1.05"]);
    assert_eq!(perturbed["open_loop"]["fell"], true);
    assert_eq!(perturbed["tracked"]["fell"], false);
    assert!(f(&perturbed["tracked"]["fictitious_angle_settled_deg"]) < 0.01);
    assert!(f(&perturbed["tracked"]["cart_final_error_m"]) < 1e-3);
    let limited = with(&["--input", "force", "--drive-f-max", "1.5"]);
    assert!(f(&limited["tracked"]["peak_force_n"]) <= 1.5);
    assert!(f(&limited["tracked"]["saturated_fraction"]) > 0.0);
    for bad in [
        vec![
            "track", "--l", "1", "--d", "0.5", "--tf", "3", "--input", "force",
        ],
        [base.as_slice(), &["--drive-f-max", "2"]].concat(),
        [
            base.as_slice(),
            &["--input", "force", "--drive-f-max", "-1"],
        ]
        .concat(),
    ] {
        let (code, _, err) = sta(&bad);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{bad:?}: {err}");
    }
}
