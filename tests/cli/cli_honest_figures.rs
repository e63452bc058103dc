//! Regression tests of issue "every input answered honestly", the figures: commands that
//! printed a wrong number with exit 0 now print figures that agree with an independent
//! computation, or fail with exit 4 saying which condition their motion misses.

use crate::common;

use serde_json::Value;

use common::{fails, json, sta};

/// x0(τ) of the paper's protocol (T2.7), computed here independently: the mass position
/// d·s(τ) minus α, α = d/(ω² tf²)·2520 τ³(1−τ)³(1−2τ).
fn paper_cart(l: f64, d: f64, tf: f64, tau: f64) -> f64 {
    let w2 = 9.81 / l;
    let s = 126.0 * tau.powi(5) - 420.0 * tau.powi(6) + 540.0 * tau.powi(7) - 315.0 * tau.powi(8)
        + 70.0 * tau.powi(9);
    let alpha = d / (w2 * tf * tf) * 2520.0 * (tau * (1.0 - tau)).powi(3) * (1.0 - 2.0 * tau);
    d * s - alpha
}

#[test]
fn short_moves_end_at_d() {
    for (l, tf) in [
        ("10", "1e-6"),
        ("10", "1e-9"),
        ("10", "0.01"),
        ("1e15", "6"),
    ] {
        let v = json(&[
            "design", "--l", l, "--d", "2", "--tf", tf, "--format", "json",
        ]);
        let x = v["cart_final_m"].as_f64().unwrap();
        assert!((x - 2.0).abs() <= 2e-9, "l {l} tf {tf}: {x}");
        // the excursion, against the closed form on a fine grid
        let (l, tf): (f64, f64) = (l.parse().unwrap(), tf.parse().unwrap());
        let lo = (0..=20000)
            .map(|i| paper_cart(l, 2.0, tf, i as f64 / 20000.0))
            .fold(f64::INFINITY, f64::min);
        let got = v["cart_min_m"].as_f64().unwrap();
        assert!(
            (got - lo).abs() <= 1e-6 * lo.abs().max(1.0),
            "{got} vs {lo}"
        );
    }
    let v = json(&[
        "simulate", "--l", "1e15", "--d", "2", "--tf", "6", "--format", "json",
    ]);
    assert!((v["cart_final_m"].as_f64().unwrap() - 2.0).abs() <= 2e-9);
    // a Bernstein basis: the move ends at d, or (where its α ≫ d cannot be represented in
    // double precision) the design says so, exit 4 — never a wrong number
    for tf in ["1e-6", "1e-3", "0.1"] {
        let args = [
            "design",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            tf,
            "--ansatz",
            "bernstein:16",
            "--format",
            "json",
        ];
        let out = sta(&args);
        if out.status.code() == Some(4) {
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains("misses its end condition"), "{err}");
            assert_eq!(err.lines().count(), 1);
            continue;
        }
        let v = json(&args);
        let x = v["cart_final_m"].as_f64().unwrap();
        assert!((x - 2.0).abs() <= 2e-9, "bernstein:16 tf {tf}: {x}");
    }
}

#[test]
fn a_design_that_misses_its_end_says_so() {
    // bases without the factored form cannot hold x0(tf) = d when α ≫ d: exit 4, one line
    fails(
        &[
            "design",
            "--l",
            "157.8",
            "--d",
            "0.0195",
            "--tf",
            "0.07",
            "--ansatz",
            "bernstein:40",
            "--robust",
        ],
        4,
        "x0(tf) = d",
    );
    for args in [
        vec![
            "design",
            "--l",
            "0.709485049656",
            "--d",
            "88.960899",
            "--tf",
            "0.05",
            "--g",
            "14.327",
            "--system",
            "hanging",
            "--ansatz",
            "exact",
        ],
        vec![
            "design",
            "--l",
            "8.419530095803",
            "--d",
            "622.887569472979",
            "--tf",
            "0.362459437229",
            "--ansatz",
            "exact",
        ],
    ] {
        let out = sta(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        match out.status.code() {
            // either it meets its end to 1e-9 ...
            Some(0) => {
                let v = json(&[args.as_slice(), &["--format", "json"]].concat());
                let d: f64 = args[4].parse().unwrap();
                assert!((v["cart_final_m"].as_f64().unwrap() - d).abs() <= 1e-9 * d);
            }
            // ... or it says which condition it misses
            Some(4) => {
                assert_eq!(err.lines().count(), 1);
                assert!(err.contains("end condition"), "{err}");
            }
            other => panic!("{other:?}: {err}"),
        }
    }
}

/// θ(τ) of an exact design from its monomial coefficients (rad), evaluated here.
fn theta_poly(c: &[f64], tau: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * tau + a)
}

fn coefficients(v: &Value) -> Vec<f64> {
    v["coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn high_accuracy_figures_follow_the_designed_angle() {
    // the exact design ends at rest along its designed θ: the simulated max |θ| is that of
    // the designed polynomial, evaluated independently on a fine grid
    let base = ["--l", "0.5", "--d", "1", "--tf", "2", "--ansatz", "exact"];
    let design = json(&[&["design"], &base[..], &["--format", "json"]].concat());
    let c = coefficients(&design);
    let truth = (0..=200_000)
        .map(|i| theta_poly(&c, i as f64 / 200_000.0).abs())
        .fold(0.0, f64::max)
        .to_degrees();
    assert!((truth - 13.3771).abs() < 1e-3, "{truth}");
    for extra in [&["--high-accuracy"][..], &[][..]] {
        let v = json(&[&["simulate"], &base[..], extra, &["--format", "json"]].concat());
        let got = v["max_abs_theta_deg"].as_f64().unwrap();
        assert!(
            (got - truth).abs() <= 1e-6 * truth,
            "{extra:?}: {got} vs {truth}"
        );
    }
    // the trace's θ at every sample, at a loose tolerance, against the designed θ
    let path = std::env::temp_dir().join(format!("sta-trace-{}.csv", std::process::id()));
    let args = [
        "simulate",
        "--l",
        "19.511",
        "--d",
        "10.266",
        "--tf",
        "5.472",
        "--system",
        "hanging",
        "--ansatz",
        "exact",
        "--high-accuracy",
        "--rtol",
        "1e-8",
        "--trace",
        path.to_str().unwrap(),
        "--format",
        "json",
    ];
    json(&args);
    let design = json(&[
        "design", "--l", "19.511", "--d", "10.266", "--tf", "5.472", "--system", "hanging",
        "--ansatz", "exact", "--format", "json",
    ]);
    let c = coefficients(&design);
    let text = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    let mut worst: f64 = 0.0;
    for line in text.lines().skip(1) {
        let cols: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        worst = worst.max((cols[4] - theta_poly(&c, cols[0] / 5.472)).abs());
    }
    assert!(worst < 1e-6, "trace θ off by {worst} rad");
}

#[test]
fn the_default_run_of_an_exact_design_reports_its_accuracy() {
    let base = [
        "simulate",
        "--l",
        "6.376609653900366",
        "--d",
        "18.27343395044772",
        "--tf",
        "19.69549409926031",
        "--ansatz",
        "exact",
    ];
    let v = json(&[&base[..], &["--format", "json"]].concat());
    assert_eq!(v["params"]["deviation_formulation"], Value::Bool(true));
    let (theta, est) = (
        v["fictitious_angle_deg"].as_f64().unwrap(),
        v["theta_error_estimate_deg"].as_f64().unwrap(),
    );
    let t = json(
        &[
            &base[..],
            &["--rtol", "1e-13", "--atol", "1e-15", "--format", "json"],
        ]
        .concat(),
    );
    let (truth, est_t) = (
        t["fictitious_angle_deg"].as_f64().unwrap(),
        t["theta_error_estimate_deg"].as_f64().unwrap(),
    );
    // before: 0.0325° against a truth of about 3e-6°; now the two runs agree within their
    // estimates, and the figure is flagged when it is below its own accuracy
    assert!(theta < 1e-4 && truth < 1e-4, "{theta} {truth}");
    assert!(
        (theta - truth).abs() <= 2.0 * (est + est_t),
        "{theta} {truth} {est} {est_t}"
    );
    let table = String::from_utf8_lossy(&sta(&base).stdout).to_string();
    assert!(table.contains("Θ error estimate"), "{table}");
    if theta < est {
        assert!(table.contains("below its accuracy floor"), "{table}");
    }
}

#[test]
fn least_peak_acceleration_reaches_the_optimum() {
    let v = json(&[
        "design",
        "--l",
        "5.212",
        "--d",
        "6.009",
        "--tf",
        "9.08",
        "--ansatz",
        "bernstein:20",
        "--objective",
        "peak-accel",
        "--format",
        "json",
    ]);
    // the true peak (measured on 4001 points by the cart figures) is within 1e-5 of the LP's
    // value, and not above the optimum 0.5490394 m/s² of an independent minimax solve
    let peak = v["peak_acceleration_m_s2"].as_f64().unwrap();
    let lp = v["optimiser"]["grid_peak_acceleration"].as_f64().unwrap();
    assert!(peak <= lp * (1.0 + 1e-5), "{peak} vs LP {lp}");
    assert!(peak <= 0.549_039_4 * (1.0 + 1e-6), "{peak}");
    assert!(peak >= lp, "{peak} vs LP {lp}");
}

#[test]
fn a_limit_missed_by_a_hair_is_tightened_not_given_up() {
    for n in ["20", "24", "30", "40", "50"] {
        let v = json(&[
            "design",
            "--ansatz",
            &format!("bernstein:{n}"),
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--a-max",
            "1",
            "--format",
            "json",
        ]);
        let peak = v["peak_acceleration_m_s2"].as_f64().unwrap();
        assert!(peak <= 1.0, "bernstein:{n}: {peak}");
        assert!(peak > 0.99, "bernstein:{n}: {peak}");
    }
}

#[test]
fn optimal_tf_ties_go_to_the_shortest_and_range_ends_are_no_minima() {
    // Θ falls all the way to 3 s: that end is the least Θ on the range but not a minimum,
    // and it is said so
    let v = json(&[
        "optimal-tf",
        "--l",
        "10",
        "--d",
        "2",
        "--tf-min",
        "1",
        "--tf-max",
        "3",
        "--scan-points",
        "10",
        "--format",
        "json",
    ]);
    assert_eq!(v["tf_opt_at_range_end"], Value::Bool(true));
    assert_eq!(v["local_minima"].as_array().unwrap().len(), 0);
    assert_eq!(v["tf_opt_s"].as_f64(), Some(3.0));
    // an exact design ends at rest by construction: every minimum is at the integrator's
    // floor, a tie, and the shortest tf is the answer
    let v = json(&[
        "optimal-tf",
        "--l",
        "10",
        "--d",
        "2",
        "--ansatz",
        "exact",
        "--scan-points",
        "30",
        "--format",
        "json",
    ]);
    let minima = v["local_minima"].as_array().unwrap();
    assert!(minima.len() > 1, "{v}");
    let shortest = minima
        .iter()
        .filter(|m| m["fictitious_angle_deg"].as_f64().unwrap() < 1e-8)
        .map(|m| m["tf_s"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(v["tf_opt_s"].as_f64(), Some(shortest), "{v}");
    assert_eq!(v["tf_opt_at_range_end"], Value::Bool(false));
}
