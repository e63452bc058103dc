//! The hoisting crane's shaped load path under the trolley's limits and at least peak
//! acceleration on the command line (`docs/theory.md` §11.1, (T11.24)–(T11.26)): a limit the
//! least-energy design breaks is met (this test reads the exported trolley at 1 kHz), the
//! objective is reported, `min-time` shapes the path at every tf, limits no path in the basis
//! meets are infeasible and named (exit 2), and the unique path's refusal suggests a basis.

use crate::common::{fails, hoisting, json, ok};

const B16: [&str; 2] = ["--ansatz", "bernstein:16"];

/// `sta design` of the move (tf = 20 s) with `extra`, as JSON.
fn design(extra: &[&str]) -> serde_json::Value {
    let mut a = vec!["--tf", "20", "--format", "json"];
    a.extend_from_slice(extra);
    json(&hoisting("design", &a))
}

/// max |a_m_s2| and max |v_m_s| of `sta export --rate 1000` with `extra`.
fn exported_peaks(extra: &[&str]) -> (f64, f64) {
    let mut a = vec!["--tf", "20", "--rate", "1000"];
    a.extend_from_slice(extra);
    let text = String::from_utf8(ok(&hoisting("export", &a))).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ca, cv) = (col("a_m_s2"), col("v_m_s"));
    let (mut pa, mut pv) = (0.0f64, 0.0f64);
    for l in lines {
        let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
        pa = pa.max(f[ca].abs());
        pv = pv.max(f[cv].abs());
    }
    (pa, pv)
}

#[test]
fn a_limit_the_energy_design_breaks_shapes_the_path_and_is_met() {
    let free = design(&B16);
    let a_free = free["peak_acceleration_m_s2"].as_f64().unwrap();
    let a_max = format!("{}", 0.9 * a_free);
    let mut args = B16.to_vec();
    args.extend(["--a-max", &a_max]);
    let met = design(&args);
    assert_eq!(met["objective"], "accel-energy");
    let bound = 0.9 * a_free;
    assert!(
        met["peak_acceleration_m_s2"].as_f64().unwrap() <= bound,
        "{met}"
    );
    let (a, _) = exported_peaks(&args);
    assert!(a <= bound, "{a} > {bound}");
    // least energy under the limit costs energy
    assert!(
        met["objective_value"].as_f64().unwrap() > free["objective_value"].as_f64().unwrap(),
        "{met}"
    );
}

#[test]
fn least_peak_acceleration_is_reported_and_no_higher() {
    let free = design(&B16);
    let mut args = B16.to_vec();
    args.extend(["--objective", "peak-accel"]);
    let peak = design(&args);
    assert_eq!(peak["objective"], "peak-accel");
    let (p, p_free) = (
        peak["peak_acceleration_m_s2"].as_f64().unwrap(),
        free["peak_acceleration_m_s2"].as_f64().unwrap(),
    );
    assert!(p < 0.99 * p_free, "{p} vs {p_free}");
    let value = peak["objective_value"].as_f64().unwrap();
    assert!((value - p).abs() <= 1e-5 * p, "{value} vs {p}");
    let (a, _) = exported_peaks(&args);
    assert!(a <= p * (1.0 + 1e-6), "{a} vs {p}");
}

#[test]
fn min_time_shapes_the_path_at_every_tf() {
    let tf = |extra: &[&str]| {
        let mut a = vec!["--a-max", "0.3", "--format", "json"];
        a.extend_from_slice(extra);
        let v = json(&hoisting("min-time", &a));
        v["tf_s"].as_f64().unwrap()
    };
    let (unique, shaped) = (tf(&[]), tf(&B16));
    // the shaped path meets the limit sooner; the design at its tf meets it
    assert!(shaped < 0.8 * unique, "{shaped} vs {unique}");
    let t = format!("{shaped}");
    let mut args = B16.to_vec();
    args.extend(["--a-max", "0.3", "--tf", &t, "--format", "json"]);
    let d = json(&hoisting("design", &args));
    assert!(d["peak_acceleration_m_s2"].as_f64().unwrap() <= 0.3, "{d}");
}

#[test]
fn limits_no_path_meets_are_infeasible_and_the_unique_path_suggests_a_basis() {
    let mut args = vec!["--tf", "20"];
    args.extend(B16);
    args.extend(["--a-max", "0.1"]);
    let line = fails(&hoisting("design", &args), 2, "a_max");
    assert!(line.contains("infeasible"), "{line}");
    let line = fails(
        &hoisting("design", &["--tf", "20", "--a-max", "0.1"]),
        2,
        "--a-max",
    );
    assert!(line.contains("--ansatz bernstein:16"), "{line}");
    for (extra, name) in [
        (&["--objective", "peak-accel"][..], "peak-accel"),
        (&["--theta-max", "2"][..], "--theta-max"),
    ] {
        let mut a = vec!["--tf", "20"];
        a.extend_from_slice(extra);
        let line = fails(&hoisting("design", &a), 2, name);
        assert!(line.contains("bernstein:16"), "{line}");
    }
    let mut a = vec!["--tf", "20"];
    a.extend(B16);
    a.extend(["--objective", "force-energy"]);
    fails(&hoisting("design", &a), 2, "force-energy");
}
