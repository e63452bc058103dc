//! `sta track` and `sta min-time` from a full start state (`docs/theory.md` §12.1): the
//! reference is designed from the state and the closed loop starts there. Checked by the
//! cart's kinematics alone: the open loop replays the reference's acceleration, so its cart
//! ends at x0 + v0·tf + ∬a = d only if the run started at x0 moving at v0.

use crate::common;

use common::{fails, json};

const START: &[&str] = &[
    "--l",
    "2",
    "--d",
    "1",
    "--tf",
    "4",
    "--system",
    "hanging",
    "--start-x",
    "-0.5",
    "--start-v",
    "0.3",
    "--start-theta-deg",
    "2",
    "--start-omega-deg-s",
    "-4",
];

#[test]
fn tracked_run_starts_at_the_given_state() {
    let mut a = vec!["track"];
    a.extend(START);
    a.extend(["--format", "json"]);
    let r = json(&a);
    let open = &r["open_loop"];
    // a run started at rest at 0 would miss d by x0 + v0·tf = 0.7 m
    let miss = open["cart_final_error_m"].as_f64().unwrap();
    assert!(miss.abs() < 1e-6, "open loop misses d by {miss} m");
    for run in ["open_loop", "tracked"] {
        let lo = r[run]["cart_min_m"].as_f64().unwrap();
        assert!(lo <= -0.5 && lo > -0.6, "{run}: cart_min {lo} m");
        let peak = r[run]["max_abs_theta_deg"].as_f64().unwrap();
        assert!(
            peak >= 2.0,
            "{run}: peak angle {peak} deg below the start's 2"
        );
    }
    let tracked = r["tracked"]["cart_final_error_m"].as_f64().unwrap();
    assert!(tracked.abs() < 1e-3, "tracked misses d by {tracked} m");
}

#[test]
fn track_refuses_an_end_velocity_in_one_line() {
    let mut a = vec!["track"];
    a.extend(START);
    a.extend(["--end-v", "0.2"]);
    fails(&a, 2, "--end-v");
}

#[test]
fn min_time_from_a_moving_cart_is_the_shortest_under_its_limit() {
    let mut a = vec!["min-time"];
    // the move without its duration: min-time finds it
    a.extend(START[..4].iter().chain(&START[6..]));
    a.extend(["--a-max", "1.5", "--fixed-basis", "--format", "json"]);
    let r = json(&a);
    // no rest-to-rest bang-bang bound is claimed for a cart that starts moving
    assert!(r["lower_bound_s"].is_null());
    let tf = r["tf_s"].as_f64().unwrap();
    let peak = |r: &serde_json::Value| r["peak_acceleration_m_s2"].as_f64().unwrap();
    assert!(peak(&r) <= 1.5 * (1.0 + 1e-9), "{}", peak(&r));
    assert!((r["cart_min_m"].as_f64().unwrap() + 0.5).abs() < 1e-9);
    assert!((r["cart_final_m"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    // the same design 2 % faster breaks the limit: tf is the shortest
    let faster = format!("{}", tf * 0.98);
    let mut d = vec!["design"];
    d.extend(
        START
            .iter()
            .map(|s| if *s == "4" { faster.as_str() } else { *s }),
    );
    d.extend(["--format", "json"]);
    let shorter = json(&d);
    assert!(peak(&shorter) > 1.5, "{}", peak(&shorter));
}
