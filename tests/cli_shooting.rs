//! Exact designs of chains (by shooting) through the real binary.

mod common;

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

/// Asserts that every link of a `simulate` report ends at rest (|θ_i|, |θ_i'| < 1e-9) and the
/// cart at d = 2 m.
fn assert_at_rest(v: &Value) {
    for link in v["links"].as_array().unwrap() {
        assert!(
            link["theta_final_rad"].as_f64().unwrap().abs() < 1e-9,
            "{link}"
        );
        assert!(
            link["theta_dot_final_rad_s"].as_f64().unwrap().abs() < 1e-9,
            "{link}"
        );
    }
    assert!((v["cart_final_m"].as_f64().unwrap() - 2.0).abs() < 1e-9);
}

/// The hanging crane case: designed exactly, it ends at rest on the exact model when simulated
/// by the project's simulator at its defaults, and its design JSON carries the shooting figures.
#[test]
fn hanging_crane_exact_design_ends_at_rest() {
    let v = crane(&["design"]);
    assert!(v["shooting_segments"].as_u64().unwrap() >= 1);
    assert!(v["newton_iterations"].as_u64().is_some());
    assert_eq!(v["end_residuals"].as_array().unwrap().len(), 4);
    assert_at_rest(&crane(&["simulate"]));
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
    assert_at_rest(&robust);
    for e in [-0.01, 0.01] {
        let (p, r) = (theta_at(&plain, e), theta_at(&robust, e));
        assert!(r < 0.05 * p, "Θ at {e}: robust {r}°, plain {p}°");
    }
}
