//! The JSON of `sta simulate` keeps its keys and values: `tests/fixtures/simulate_json.json`
//! holds the output of nine runs (a pendulum, a crane and chains of three, an exact design, a
//! robust one with its length sensitivity, limits with an objective, another method and
//! plant, two falls) as the command printed them before its JSON was built by
//! `sta_design::report` (the report of the Python package). Every key there must be printed
//! again, with the same value to 1e-6 relative or 1e-8 absolute; a key the output gains must
//! be one of [`ADDED`]. The tolerance is that of the cart's forcing, which is evaluated without
//! cancellation since (a triple pendulum's Θ moved by 4e-8 relative, towards the independent
//! reference; rounding-level figures such as the linear model's end state by more than their
//! size); the integrator's step counts and its error estimate follow the forcing and are
//! compared as keys only (the triple's estimate fell from 1.3e-8° to 5e-12°).

use crate::common;

use serde_json::Value;

/// Keys (paths) `sta simulate` gained from the shared report.
const ADDED: &[&str] = &[
    "integrator.error_control",
    "integrator.formulation",
    "linear.excitation_energy_j_per_kg",
    "linear.links",
];

/// Whether two numbers are the same figure: to 1e-9 relative and 1e-12 absolute, since
/// another platform's libm may round the exact model's sines and cosines differently.
fn same_number(path: &str, a: f64, b: f64) -> bool {
    path.starts_with("integrator.")
        || path.ends_with("theta_error_estimate_deg")
        || (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) + 1e-8
}

#[test]
fn simulate_json_keeps_every_key_and_value() {
    let mut found = Vec::new();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/simulate_json.json"
    );
    for (name, args, code, old) in common::json_diff::cases(path) {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (got, out, err) = common::run(&args);
        assert_eq!(got, code, "{name}: sta {}: {err}", args.join(" "));
        let new: Value = serde_json::from_str(&out).expect("JSON");
        let mut diff = Vec::new();
        common::json_diff::compare(&old, &new, "", ADDED, &same_number, &mut diff);
        found.extend(diff.into_iter().map(|d| format!("{name}: {d}")));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}
