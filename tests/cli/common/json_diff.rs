//! The difference between a command's JSON as a fixture holds it and as the command prints it
//! now: every key and value of the old output must be printed again (numbers by a rule the
//! test gives), and a key the output gains must be one the test names.

use serde_json::Value;

/// Differences between the `old` and the `new` output at `path`: a key or value of `old` that
/// `new` lacks or changes (numbers compared by `same(path, old, new)`), or a key of `new` that
/// is neither in `old` nor in `added` (paths with list indices left out, `linear.links`).
pub fn compare(
    old: &Value,
    new: &Value,
    path: &str,
    added: &[&str],
    same: &dyn Fn(&str, f64, f64) -> bool,
    found: &mut Vec<String>,
) {
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match (old, new) {
        (Value::Object(o), Value::Object(n)) => {
            for (k, v) in o {
                match n.get(k) {
                    Some(w) => compare(v, w, &join(k), added, same, found),
                    None => found.push(format!("{}: missing (was {v})", join(k))),
                }
            }
            for k in n.keys().filter(|k| !o.contains_key(*k)) {
                let p = join(k);
                let key = p.split('.').filter(|s| s.parse::<usize>().is_err());
                if !added.contains(&key.collect::<Vec<_>>().join(".").as_str()) {
                    found.push(format!("{p}: new key"));
                }
            }
        }
        (Value::Array(o), Value::Array(n)) if o.len() == n.len() => {
            for (i, (v, w)) in o.iter().zip(n).enumerate() {
                compare(v, w, &format!("{path}.{i}"), added, same, found);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if !same(path, a, b) {
                found.push(format!("{path}: {b} (was {a})"));
            }
        }
        _ if old == new => {}
        _ => found.push(format!("{path}: {new} (was {old})")),
    }
}

/// A fixture's cases: (name, arguments, exit code, output).
pub fn cases(path: &str) -> Vec<(String, Vec<String>, i32, Value)> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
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
