//! The classic cart-pole benchmark (cart 1 kg, pole 0.1 kg, a uniform rod of half-length 0.5 m,
//! force input) from the command line (`docs/theory.md` §10.3): the force `sta export` writes
//! for an exact design, integrated on the benchmark's published equations by an RK4 of the test's
//! own, ends with the pole upright at rest and the cart at 0.5 m; `sta simulate --input force`
//! says the same; a force limit binds on the linear force model.

use crate::common;
#[path = "common/florian.rs"]
mod florian;

use common::{ok_text, run};
use florian::CartPole;

const ROD: [&str; 11] = [
    "--ansatz",
    "exact",
    "--l",
    "1",
    "--rod",
    "--m",
    "0.1",
    "--cart-mass",
    "1",
    "--d",
    "0.5",
];

#[test]
fn the_exported_force_moves_the_benchmark_cart_pole_to_rest_on_its_published_equations() {
    let mut args = vec!["export"];
    args.extend(ROD);
    args.extend(["--tf", "2", "--rate", "1000", "--format", "csv"]);
    let csv = ok_text(&args);
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name} in {header:?}"))
    };
    let (t_col, f_col) = (col("t_s"), col("f_n"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect();
    assert_eq!(rows.len(), 2001, "1 kHz over 2 s, both ends");
    for (i, r) in rows.iter().enumerate() {
        assert!((r[t_col] - i as f64 / 1000.0).abs() < 1e-12);
    }
    let force: Vec<f64> = rows.iter().map(|r| r[f_col]).collect();
    assert!(force.iter().all(|f| f.is_finite()));
    // at rest at both ends the force is zero; in between it moves the whole 1.1 kg
    assert!(force[0].abs() < 1e-9 && force[2000].abs() < 1e-9);
    let peak = force.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    assert!(peak > 0.1 && peak < 10.0, "peak {peak} N");
    let pole = CartPole {
        cart: 1.0,
        pole: 0.1,
        c: 0.5,
        k: 4.0 / 3.0 * 0.5,
    };
    let [x, v, theta, omega] = pole.integrate(&force, 1000.0, 2.0, 20_000);
    assert!(theta.abs() < 1e-6, "θ(tf) = {theta:e} rad");
    assert!(omega.abs() < 1e-6, "θ'(tf) = {omega:e} rad/s");
    assert!((x - 0.5).abs() < 1e-6, "x(tf) = {x} m");
    assert!(v.abs() < 1e-6, "x'(tf) = {v:e} m/s");
}

#[test]
fn the_designed_force_on_a_free_cart_ends_at_rest() {
    let mut args = vec!["simulate"];
    args.extend(ROD);
    args.extend(["--tf", "2", "--input", "force", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&ok_text(&args)).unwrap();
    assert_eq!(v["input"], "force");
    let err = v["cart_position_error_m"].as_f64().unwrap();
    let vel = v["cart_velocity_final_m_s"].as_f64().unwrap();
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    assert!(err.abs() < 1e-7, "x(tf) - d = {err:e}");
    assert!(vel.abs() < 1e-7, "x'(tf) = {vel:e}");
    assert!(theta < 1e-5, "Θ = {theta:e} deg");
    // without a cart mass there is no force to drive it by: one line, exit 2
    let (code, _, err) = run(&[
        "simulate", "--l", "1", "--d", "0.5", "--tf", "2", "--input", "force",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn a_force_limit_binds_on_the_linear_model_and_is_checked_on_the_exact_one() {
    let base = [
        "design",
        "--l",
        "1",
        "--rod",
        "--m",
        "0.1",
        "--cart-mass",
        "1",
        "--d",
        "0.5",
        "--tf",
        "2",
        "--system",
        "hanging",
        "--ansatz",
        "bernstein:24",
        "--format",
        "json",
    ];
    let free: serde_json::Value = serde_json::from_str(&ok_text(&base)).unwrap();
    let free_peak = free["exact_check"]["peak_force_n"]
        .as_f64()
        .expect("a peak force");
    let limit = 0.8 * free_peak;
    let mut args = base.to_vec();
    let limit_text = limit.to_string();
    args.extend(["--f-max", &limit_text]);
    let bound: serde_json::Value = serde_json::from_str(&ok_text(&args)).unwrap();
    let check = &bound["exact_check"];
    let peak = check["peak_force_n"].as_f64().unwrap();
    assert_eq!(check["f_max_n"].as_f64(), Some(limit));
    // a hanging pendulum's exact force differs from the linear one by O(θ²): the limit holds
    // on the exact model to a fraction of a percent
    assert!(peak < limit * 1.01, "{peak} N against {limit} N");
    assert!(
        peak > limit * 0.95,
        "the limit binds: {peak} N against {limit} N"
    );
    // the least force energy needs a cart mass
    let (code, _, err) = run(&[
        "design",
        "--l",
        "1",
        "--d",
        "0.5",
        "--tf",
        "2",
        "--ansatz",
        "bernstein:24",
        "--objective",
        "force-energy",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}
