//! The trolley's limits on a hoisting design (`docs/theory.md` §11.1): the load path `d·a1`
//! is unique, so `--v-max`, `--a-max`, `--j-max`, `--x-min` and `--x-max` are checked on it
//! and a broken one is refused in one line (exit 2), naming the design's figure (a basis
//! shapes the path under them: `cli_hoist_shaped`).

use crate::common::{fails, json};

fn design(extra: &[&str]) -> Vec<&'static str> {
    let mut a: Vec<&'static str> = vec![
        "design",
        "--l",
        "8",
        "--l-final",
        "3",
        "--d",
        "20",
        "--tf",
        "20",
        "--system",
        "hanging",
    ];
    for e in extra {
        a.push(Box::leak(e.to_string().into_boxed_str()));
    }
    a
}

#[test]
fn a_limit_the_unique_design_keeps_changes_nothing_and_one_it_breaks_is_refused() {
    let base = json(&design(&["--format", "json"]));
    let jerk = base["peak_jerk_m_s3"]
        .as_f64()
        .expect("the design reports its peak jerk");
    assert!(jerk > 0.0);
    let above = format!("{}", jerk * 1.01);
    let below = format!("{}", jerk * 0.99);
    // limits the design keeps change no figure (the report only echoes them)
    let kept = json(&design(&[
        "--j-max", &above, "--x-min", "0", "--x-max", "20", "--format", "json",
    ]));
    for key in [
        "peak_jerk_m_s3",
        "peak_velocity_m_s",
        "peak_acceleration_m_s2",
    ] {
        assert_eq!(kept[key], base[key], "{key}");
    }
    let line = fails(&design(&["--j-max", &below]), 2, "--j-max");
    assert!(line.contains(&format!("{jerk:.6}")), "{line}");
    fails(&design(&["--x-max", "19.5"]), 2, "--x-max");
    fails(&design(&["--x-min", "0.5"]), 2, "--x-min");
}
