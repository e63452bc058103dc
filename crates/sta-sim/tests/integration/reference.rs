//! The exact simulator against an independent high-accuracy computation: a Taylor-series
//! integrator in 40-digit arithmetic (mpmath), cross-checked with scipy's DOP853 at rtol 1e-13
//! and mpmath's odefun (`tests/reference/` at the workspace root; regenerate with
//! `python3 tests/reference/paper_protocol.py`).

use serde_json::Value;
use sta_core::{bases::Polynomial, LinearDesign, Move, Orientation, Pendulum};
use sta_sim::{Formulation, Method, SimSettings, Simulator};

fn cases() -> Vec<Value> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/paper_protocol.json"
    );
    let text = std::fs::read_to_string(path).expect("reference file");
    let v: Value = serde_json::from_str(&text).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn run(case: &Value, settings: SimSettings) -> (sta_sim::Outcome, sta_sim::LinearOutcome) {
    let f = |k: &str| case[k].as_f64().unwrap();
    let orientation: Orientation = case["system"].as_str().unwrap().parse().unwrap();
    let design = Pendulum::new(f("l"))
        .unwrap()
        .with_gravity(f("g"))
        .unwrap()
        .with_orientation(orientation);
    let plant = design
        .with_length(f("plant_l"))
        .unwrap()
        .with_gravity(f("plant_g"))
        .unwrap();
    let protocol = LinearDesign::new(
        design,
        Move::new(f("d"), f("tf")).unwrap(),
        Polynomial::paper(),
    )
    .solve()
    .unwrap();
    let sim = Simulator::new(settings).unwrap();
    (
        sim.simulate(&protocol, &plant).unwrap(),
        sim.simulate_linear(&protocol, &plant).unwrap(),
    )
}

fn check(settings: SimSettings, theta_tol: f64) {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let (out, lin) = run(&case, settings);
        if case["fell"].as_bool().unwrap() {
            let t = case["fell_at_s"].as_f64().unwrap();
            let got = out.fell_at.unwrap_or_else(|| panic!("{name}: should fall"));
            assert!((got - t).abs() < 1e-7 * t, "{name}: fell at {got} vs {t}");
            assert!(out.fictitious.is_none());
            continue;
        }
        assert!(!out.fell(), "{name}");
        let want = case["fictitious_angle_deg"].as_f64().unwrap();
        let got = out.fictitious_angle_deg().unwrap();
        let rel = ((got - want) / want).abs();
        assert!(rel < theta_tol, "{name}: Θ {got} vs {want} (rel {rel:e})");
        let tf = case["theta_final_rad"].as_f64().unwrap();
        assert!(
            (out.theta_final - tf).abs() < theta_tol * tf.abs().max(1e-3),
            "{name}: θ(tf)"
        );
        let mx = case["max_abs_theta_deg"].as_f64().unwrap();
        assert!(
            (out.max_abs_theta.to_degrees() - mx).abs() < 1e-7 * mx,
            "{name}: max |θ| {} vs {mx}",
            out.max_abs_theta.to_degrees()
        );
        let lt = case["linear"]["theta_final_rad"].as_f64().unwrap();
        let ld = case["linear"]["theta_dot_final_rad_s"].as_f64().unwrap();
        assert!(
            (lin.theta_final - lt).abs() < 1e-8,
            "{name}: linear θ {} vs {lt}",
            lin.theta_final
        );
        assert!(
            (lin.theta_dot_final - ld).abs() < 1e-8,
            "{name}: linear θ' {} vs {ld}",
            lin.theta_dot_final
        );
    }
}

#[test]
fn direct_dop853_at_rtol_1e12_agrees_to_1e6() {
    check(SimSettings::default().rtol(1e-12).atol(1e-14), 1e-6);
}

#[test]
fn deviation_formulation_agrees_to_1e9() {
    check(
        SimSettings::default()
            .rtol(1e-12)
            .atol(1e-14)
            .formulation(Formulation::Deviation),
        1e-9,
    );
}

#[test]
fn dopri5_agrees_to_1e5() {
    check(
        SimSettings::default()
            .method(Method::Dopri5)
            .rtol(1e-12)
            .atol(1e-14),
        1e-5,
    );
}

#[test]
fn fig3_case_figures() {
    let case = cases()
        .into_iter()
        .find(|c| c["name"] == "fig3_inverted_l10_d2_tf6")
        .unwrap();
    let (out, _) = run(
        &case,
        SimSettings::default()
            .rtol(1e-12)
            .atol(1e-14)
            .formulation(Formulation::Deviation),
    );
    let got = out.fictitious_angle_deg().unwrap();
    println!("Θ = {got:.15} deg, evaluations {}", out.stats.evaluations);
    assert!((got - 0.381_099_189_786_970_77).abs() < 1e-10);
}
