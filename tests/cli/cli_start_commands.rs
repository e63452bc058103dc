//! `sta map`, `sta sensitivity` and `sta animate` of a move from a swinging start
//! (`docs/theory.md` §12.1, (T12.8)–(T12.9)): each runs the exact model from the start state
//! and measures Θ against the end state, as `sta simulate` does (itself checked against an
//! RK4 written in `cli_boundary`). A run from rest would leave Θ near the start's own swing.

use crate::common;

use common::{json, ok, tmp};

const PLANT: &[&str] = &["--l", "5", "--system", "hanging"];
const START: &[&str] = &["--start-theta-deg", "5", "--start-omega-deg-s", "-3"];

fn with(parts: &[&[&str]]) -> Vec<&'static str> {
    parts
        .iter()
        .flat_map(|p| p.iter())
        .map(|s| &*Box::leak(s.to_string().into_boxed_str()))
        .collect()
}

/// Θ, deg, of `sta simulate` of the move by 10 m in `tf` s from the swinging start.
fn simulated_theta(tf: &str) -> f64 {
    let v = json(&with(&[
        &["simulate", "--d", "10", "--tf", tf],
        PLANT,
        START,
        &["--format", "json"],
    ]));
    v["fictitious_angle_deg"].as_f64().unwrap()
}

#[test]
fn sensitivity_at_the_design_plant_is_the_simulated_residual() {
    let v = json(&with(&[
        &["sensitivity", "--d", "10", "--tf", "8"],
        PLANT,
        START,
        &[
            "--param", "l", "--ratio", "0.9:1.1", "--points", "3", "--format", "json",
        ],
    ]));
    let at_one = v["designs"][0]["theta_deg"][1].as_f64().unwrap();
    let simulated = simulated_theta("8");
    assert!(
        (at_one - simulated).abs() < 1e-9 * simulated.max(1e-6),
        "{at_one} against {simulated}"
    );
    // a run from rest under the design that cancels the start's swing would keep ~5°
    assert!(at_one < 0.5, "{at_one}");
}

#[test]
fn a_map_cell_from_a_swinging_start_is_the_simulated_residual() {
    let v = json(&with(&[
        &[
            "map",
            "--d",
            "10",
            "--omega-tf-min",
            "5",
            "--omega-tf-max",
            "8",
        ],
        PLANT,
        START,
        &["--format", "json"],
    ]));
    let cell = &v["cells"][0];
    let tf = cell["tf_opt_s"].as_f64().unwrap();
    let theta = cell["fictitious_angle_deg"].as_f64().unwrap();
    let simulated = simulated_theta(&format!("{tf}"));
    assert!(
        (theta - simulated).abs() < 1e-6 * simulated.max(1e-3),
        "{theta} against {simulated}"
    );
}

#[test]
fn animate_draws_the_swinging_start_open_and_closed_loop() {
    for extra in [&[][..], &["--track", "tracked"][..]] {
        let out = tmp("start_animate.svg");
        let path = out.to_str().unwrap().to_string();
        ok(&with(&[
            &[
                "animate", "--d", "10", "--tf", "8", "--frames", "4", "--out", &path,
            ],
            PLANT,
            START,
            extra,
        ]));
        let svg = std::fs::read_to_string(&out).unwrap();
        // the first frame's label: the start angle, not rest
        assert!(
            svg.contains("θ = 5.0"),
            "{extra:?}: no start angle in the frames"
        );
    }
}
