//! `sta track` of a hoisting move (`docs/theory.md` §11.1, §9): the trolley acts through the
//! TVLQR on the hoisting crane's time-varying linearisation, the rope follows its profile as
//! commanded. The open loop is checked against `sta simulate` (a separate integrator of the
//! same crane), the tracked run against the open loop, and what is not available with
//! hoisting is refused in one line.

use crate::common::{self, fails, json};

/// `sta CMD --l 8 --l-final 3 --d 20 --tf 20 --system hanging` plus `extra`.
fn hoisting(cmd: &'static str, extra: &[&str]) -> Vec<&'static str> {
    common::hoisting(cmd, &[&["--tf", "20"], extra].concat())
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

#[test]
fn the_open_loop_is_simulates_hoisting_crane_and_the_tracker_corrects_it() {
    // the load hung 0.5 m lower than designed (T11.17): Θ on the 3.5 m final pendulum
    let track = json(&hoisting(
        "track",
        &["--plant-l", "8.5", "--settle", "20", "--format", "json"],
    ));
    let sim = json(&hoisting(
        "simulate",
        &[
            "--plant-l",
            "8.5",
            "--rtol",
            "1e-12",
            "--atol",
            "1e-15",
            "--format",
            "json",
        ],
    ));
    let open = f(&track["open_loop"]["fictitious_angle_deg"]);
    let simulated = f(&sim["fictitious_angle_deg"]);
    assert!(
        (open - simulated).abs() <= 1e-5 * simulated,
        "open loop {open} against simulate {simulated}"
    );
    assert!(
        (f(&track["exact_model_theta_deg"]["true_plant_deg"]) - simulated).abs()
            <= 1e-6 * simulated
    );
    let tracked = f(&track["tracked"]["fictitious_angle_deg"]);
    // measured: 0.0189° against 0.0705° at tf, 1.3e-4° after settling
    assert!(tracked < 0.5 * open, "tracked {tracked}, open loop {open}");
    assert!(f(&track["tracked"]["fictitious_angle_settled_deg"]) < 0.01 * open);
    assert!(f(&track["tracked"]["cart_final_error_m"]) < 0.05);
    assert_eq!(track["open_loop"]["fell"], false);
}

#[test]
fn a_swinging_start_is_caught_by_the_tracker_on_the_changing_rope() {
    let v = json(&hoisting(
        "track",
        &["--theta0-deg", "3", "--format", "json"],
    ));
    let open = f(&v["open_loop"]["fictitious_angle_deg"]);
    let tracked = f(&v["tracked"]["fictitious_angle_deg"]);
    let lqr = f(&v["lqr_only"]["fictitious_angle_deg"]);
    // the swing of 3° on 8 m keeps its action: on 3 m it is larger than 3°
    assert!(open > 3.0, "{open}");
    assert!(tracked < 0.1 * open, "tracked {tracked}, open loop {open}");
    assert!(lqr.is_finite());
}

#[test]
fn a_monte_carlo_of_length_errors_tracks_the_hoisting_crane() {
    let v = json(&hoisting(
        "track",
        &[
            "--runs",
            "12",
            "--seed",
            "3",
            "--l-error-std",
            "0.05",
            "--theta0-std-deg",
            "0.5",
            "--rate",
            "50",
            "--format",
            "json",
        ],
    ));
    assert_eq!(v["runs"], 12);
    assert_eq!(f(&v["success_rate"]["tracked"]), 1.0);
}

#[test]
fn what_models_the_crane_at_a_constant_length_is_refused_in_one_line() {
    fails(
        &hoisting("track", &["--controller", "replan"]),
        2,
        "--l-final",
    );
    fails(
        &hoisting(
            "track",
            &["--measure", "angle", "--rate", "50", "--noise-deg", "0.01"],
        ),
        2,
        "--l-final",
    );
}

#[test]
fn a_final_length_equal_to_the_initial_one_is_todays_track_to_the_bit() {
    let base = [
        "track", "--l", "8", "--d", "20", "--tf", "20", "--system", "hanging", "--format", "json",
    ];
    let mut same = base.to_vec();
    same.extend(["--l-final", "8"]);
    assert_eq!(common::ok(&base), common::ok(&same));
}
