//! Exact designs of chains (by shooting) through the real binary.

use crate::common;

use common::json;

use serde_json::Value;

/// The hanging crane's move with an exact design, JSON output.
const CRANE: [&str; 12] = [
    "--l", "1,1", "--d", "2", "--tf", "3", "--system", "hanging", "--ansatz", "exact", "--format",
    "json",
];

/// The JSON of `sta COMMAND… CRANE`, which must succeed.
fn crane(command: &[&str]) -> Value {
    let args: Vec<&str> = command.iter().chain(CRANE.iter()).copied().collect();
    common::json(&args)
}

/// The largest `|θ_i(tf)|`, `|θ_i'(tf)|` over the links of a `simulate` report (rad, rad/s).
fn rest_residual(v: &Value) -> f64 {
    v["links"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|l| [&l["theta_final_rad"], &l["theta_dot_final_rad_s"]])
        .map(|x| x.as_f64().unwrap().abs())
        .fold(0.0, f64::max)
}

/// Asserts that a `simulate` report at the default tolerances (rtol 1e-10) ends at rest to
/// them: Θ < 1e-5° (1.7e-7 rad) and every |θ_i(tf)|, |θ_i'(tf)| below 1e-7 (large swings carry
/// the direct integration's error of about 1e-8 rad there: the robust crane's design, the same
/// to 1e-10 whichever way its linear start is rounded, reads 1.3e-7° or 1.6e-6°, each equal to
/// its own error estimate); and the cart at `d`.
fn assert_at_rest(v: &Value, d: f64) {
    assert!(v["fictitious_angle_deg"].as_f64().unwrap() < 1e-5, "{v}");
    assert!(rest_residual(v) < 1e-7, "{}", v["links"]);
    assert!((v["cart_final_m"].as_f64().unwrap() - d).abs() < 1e-9);
}

/// The same at rtol 1e-12, atol 1e-14: every |θ_i(tf)|, |θ_i'(tf)| ≤ 1e-9.
fn assert_at_rest_tight(v: &Value, d: f64) {
    assert_eq!(v["params"]["rtol"].as_f64(), Some(1e-12), "{}", v["params"]);
    assert!(v["fictitious_angle_deg"].as_f64().unwrap() < 1e-6, "{v}");
    assert!(rest_residual(v) <= 1e-9, "{}", v["links"]);
    assert!((v["cart_final_m"].as_f64().unwrap() - d).abs() < 1e-9);
}

const TIGHT: [&str; 4] = ["--rtol", "1e-12", "--atol", "1e-14"];

/// The hanging crane case: designed exactly, it ends at rest on the exact model when simulated
/// by the project's simulator at its defaults, and its design JSON carries the shooting figures.
#[test]
fn hanging_crane_exact_design_ends_at_rest() {
    let v = crane(&["design"]);
    assert!(v["shooting_segments"].as_u64().unwrap() >= 1);
    assert!(v["newton_iterations"].as_u64().is_some());
    assert_eq!(v["end_residuals"].as_array().unwrap().len(), 4);
    assert_at_rest(&crane(&["simulate"]), 2.0);
    assert_at_rest(&crane(&["simulate", "--method", "dopri5"]), 2.0);
    let mut tight = vec!["simulate"];
    tight.extend(TIGHT);
    let v = crane(&tight);
    assert_at_rest_tight(&v, 2.0);
    // a shooting design's angles are sampled: integrated directly, tolerances on the final state
    assert_eq!(v["integrator"]["formulation"], "direct");
    assert_eq!(v["integrator"]["error_control"], "final");
}

/// The inverted double pendulum where the linear design fails (l = (1, 1) m, d = 0.2 m,
/// tf = 2 s, Θ ≈ 97°): the exact design ends at rest at rtol 1e-12 (each link to 1e-9), and at the
/// default tolerances and with Dopri5 too.
#[test]
fn inverted_double_exact_design_ends_at_rest_where_the_linear_design_falls() {
    let inverted = ["--l", "1,1", "--d", "0.2", "--tf", "2", "--format", "json"];
    let run = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut args = vec!["simulate"];
        args.extend(inverted);
        args.extend(extra);
        args
    };
    // the unique linear design (poly:11) leaves Θ ≈ 97° (or falls) for 20 cm
    let linear = json(&run(&[]));
    assert!(
        linear["fictitious_angle_deg"].as_f64().unwrap() > 45.0,
        "{linear}"
    );
    let mut exact = vec!["--ansatz", "exact"];
    exact.extend(TIGHT);
    let v = json(&run(&exact));
    assert_at_rest_tight(&v, 0.2);
    assert_eq!(v["integrator"]["error_control"], "final");
    assert!(v["theta_error_estimate_deg"].as_f64().unwrap() < 1e-8);
    assert_at_rest(&json(&run(&["--ansatz", "exact"])), 0.2);
    assert_at_rest(
        &json(&run(&["--ansatz", "exact", "--method", "dopri5"])),
        0.2,
    );
}

/// Θ at a length error `e` in `sta simulate --sensitivity` JSON.
fn theta_at(v: &Value, e: f64) -> f64 {
    v["length_sensitivity"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| (s["length_error"].as_f64().unwrap() - e).abs() < 1e-12)
        .and_then(|s| s["fictitious_angle_deg"].as_f64())
        .unwrap()
}

/// The robust exact design of the hanging crane (`--ansatz exact --robust`): it ends at rest,
/// and with every length 1 % off it leaves far less than the plain exact design.
#[test]
fn robust_exact_chain_is_insensitive_to_the_lengths() {
    let v = crane(&["design", "--robust"]);
    assert!(v["shooting_segments"].as_u64().unwrap() >= 1);
    // least-norm Newton steps only: no least-energy optimality figure, and no null for it
    let report = &v["shooting"]["report"];
    assert!(report.get("optimality").is_none(), "{report}");
    assert!(!report.to_string().contains("null"), "{report}");
    // the 2N rest conditions and the 2N sensitivity conditions, all met
    let conditions = v["conditions"].as_array().unwrap();
    assert_eq!(conditions.len(), 8);
    assert!(conditions[4]["name"]
        .as_str()
        .unwrap()
        .starts_with("dtheta_1/deps"));
    for c in conditions {
        assert!(c["residual"].as_f64().unwrap().abs() < 1e-9, "{c}");
    }

    let plain = crane(&["simulate", "--sensitivity"]);
    let robust = crane(&["simulate", "--sensitivity", "--robust"]);
    assert_at_rest(&robust, 2.0);
    let mut tight = vec!["simulate", "--robust"];
    tight.extend(TIGHT);
    assert_at_rest_tight(&crane(&tight), 2.0);
    for e in [-0.01, 0.01] {
        let (p, r) = (theta_at(&plain, e), theta_at(&robust, e));
        assert!(r < 0.05 * p, "Θ at {e}: robust {r}°, plain {p}°");
    }
}

/// A move of zero length, designed robustly by shooting: at rest from the start, it takes no
/// step, and its report says so without a null (JSON has no infinity) where the optimality of
/// a least-energy step would be.
#[test]
fn robust_shooting_of_no_move_reports_no_null() {
    let v = json(&[
        "design", "--l", "0.2,0.2", "--d", "0", "--tf", "0.2", "--ansatz", "exact", "--robust",
        "--format", "json",
    ]);
    let report = &v["shooting"]["report"];
    assert!(!report.to_string().contains("null"), "{report}");
    assert_eq!(report["status"], "feasible");
    assert!(report.get("optimality").is_none());
}

/// The shooting grid has a documented bound: a link of 1 nm (a fast mode of 1.4e5 rad/s, which
/// asked for 70,036 segments and aborted allocating 157 GB) and of 1 µm (3.9 GB) are refused
/// before any allocation, with one line and exit 2 that names the segments and the bound.
#[test]
fn a_shooting_grid_beyond_its_bound_is_refused() {
    for l in ["1,1e-9", "1,1e-6"] {
        let line = common::fails(
            &[
                "design", "--l", l, "--d", "0.02", "--tf", "1", "--ansatz", "exact",
            ],
            2,
            "segments",
        );
        assert!(line.contains("above the bound of 299"), "{line}");
    }
}

/// `--max-seconds` bounds every command that designs: a spent budget is one line and exit 4
/// (for a single design and for a map of exact designs, which ran for hours), and a budget out
/// of its domain is an input error.
#[test]
fn the_time_budget_ends_designs_sweeps_and_maps() {
    common::fails(
        &[
            "design",
            "--l",
            "1,1",
            "--d",
            "0.2",
            "--tf",
            "2",
            "--ansatz",
            "exact",
            "--max-seconds",
            "1e-9",
        ],
        4,
        "time budget of 1e-9 s",
    );
    common::fails(
        &[
            "map",
            "--l",
            "1,1,1",
            "--l-scale",
            "0.5:2:2",
            "--d",
            "1:4:2",
            "--ansatz",
            "exact",
            "--max-seconds",
            "1e-9",
        ],
        4,
        "time budget",
    );
    for bad in ["0", "-1", "1e6", "nan"] {
        common::fails(
            &[
                "design",
                "--l",
                "1",
                "--d",
                "1",
                "--tf",
                "2",
                "--max-seconds",
                bad,
            ],
            2,
            "max_seconds",
        );
    }
}

/// Exact designs of four links: the linear start is the unique polynomial in the Bernstein
/// basis (`bernstein:19`; `poly:19` was refused as ill-conditioned, a name the user never
/// gave), and the design ends at rest on the exact model. The default ansatz of four links is
/// the same polynomial.
#[test]
fn a_four_link_exact_design_ends_at_rest() {
    let v = json(&[
        "simulate", "--ansatz", "exact", "--l", "1,1,1,1", "--d", "1", "--tf", "3", "--system",
        "hanging", "--format", "json",
    ]);
    assert_at_rest(&v, 1.0);
    let d = json(&[
        "design", "--l", "1,1,1,1", "--d", "1", "--tf", "3", "--format", "json",
    ]);
    assert_eq!(d["params"]["ansatz"], "bernstein:19", "{}", d["params"]);
}
