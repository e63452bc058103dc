//! Exact designs of chains (by shooting) through the real binary.

mod common;

use serde_json::Value;

use common::run as sta;

/// The hanging crane case: designed exactly, it ends at rest on the exact model when simulated
/// by the project's simulator at its defaults, and its design JSON carries the shooting figures.
#[test]
fn hanging_crane_exact_design_ends_at_rest() {
    let base = [
        "--l", "1,1", "--d", "2", "--tf", "3", "--system", "hanging", "--ansatz", "exact",
        "--format", "json",
    ];
    let mut a = vec!["design"];
    a.extend(base);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["shooting_segments"].as_u64().unwrap() >= 1);
    assert!(v["newton_iterations"].as_u64().is_some());
    assert_eq!(v["end_residuals"].as_array().unwrap().len(), 4);
    let mut a = vec!["simulate"];
    a.extend(base);
    let (code, out, err) = sta(&a);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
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

/// Options the shooting design does not take are one line and exit 2.
#[test]
fn robust_exact_chain_is_refused() {
    let (code, _, err) = sta(&[
        "design", "--l", "1,1", "--d", "2", "--tf", "3", "--ansatz", "exact", "--robust",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1);
}
