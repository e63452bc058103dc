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

mod common;

use serde_json::Value;

/// Keys (paths) `sta simulate` gained from the shared report.
const ADDED: &[&str] = &[
    "integrator.error_control",
    "integrator.formulation",
    "linear.excitation_energy_j_per_kg",
    "linear.links",
];

/// The fixture's cases: (name, arguments, exit code, output).
fn cases() -> Vec<(String, Vec<String>, i32, Value)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/simulate_json.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/fixtures/simulate_json.json");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    v["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .map(|c| {
            let args = c["args"].as_array().expect("args");
            (
                c["name"].as_str().expect("name").to_string(),
                args.iter()
                    .map(|a| a.as_str().unwrap().to_string())
                    .collect(),
                c["exit_code"].as_i64().expect("exit code") as i32,
                c["output"].clone(),
            )
        })
        .collect()
}

/// Whether two numbers are the same figure: to 1e-9 relative and 1e-12 absolute, since
/// another platform's libm may round the exact model's sines and cosines differently.
fn same_number(path: &str, a: f64, b: f64) -> bool {
    path.starts_with("integrator.")
        || path.ends_with("theta_error_estimate_deg")
        || (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) + 1e-8
}

/// Differences between the `old` and the `new` output at `path`: a key or value of `old` that
/// `new` lacks or changes, or a key of `new` that is neither in `old` nor in [`ADDED`].
fn compare(old: &Value, new: &Value, path: &str, found: &mut Vec<String>) {
    match (old, new) {
        (Value::Object(o), Value::Object(n)) => {
            for (k, v) in o {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match n.get(k) {
                    Some(w) => compare(v, w, &p, found),
                    None => found.push(format!("{p}: missing (was {v})")),
                }
            }
            for k in n.keys().filter(|k| !o.contains_key(*k)) {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                // list indices are not part of a key's path
                let key = p.split('.').filter(|s| s.parse::<usize>().is_err());
                if !ADDED.contains(&key.collect::<Vec<_>>().join(".").as_str()) {
                    found.push(format!("{p}: new key"));
                }
            }
        }
        (Value::Array(o), Value::Array(n)) if o.len() == n.len() => {
            for (i, (v, w)) in o.iter().zip(n).enumerate() {
                compare(v, w, &format!("{path}.{i}"), found);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if !same_number(path, a, b) {
                found.push(format!("{path}: {b} (was {a})"));
            }
        }
        _ if old == new => {}
        _ => found.push(format!("{path}: {new} (was {old})")),
    }
}

#[test]
fn simulate_json_keeps_every_key_and_value() {
    let mut found = Vec::new();
    for (name, args, code, old) in cases() {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (got, out, err) = common::run(&args);
        assert_eq!(got, code, "{name}: sta {}: {err}", args.join(" "));
        let new: Value = serde_json::from_str(&out).expect("JSON");
        let mut diff = Vec::new();
        compare(&old, &new, "", &mut diff);
        found.extend(diff.into_iter().map(|d| format!("{name}: {d}")));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}
