//! The simulator on chains of rigid links with damped joints (`docs/theory.md` §10.1–§10.2)
//! against an independent computation kept in the repository
//! (`tests/reference/rod_chain_reference.py`: the equations derived from the Lagrangian and
//! Rayleigh function with sympy, the unique design rebuilt from its closed form, DOP853 at rtol
//! 1e-13; its output `rod_chain_reference.json`).

use serde_json::Value;
use sta_core::{bases::Polynomial, Chain, LinearDesign, Mode, Move, Orientation, Plant};
use sta_sim::{Formulation, SimSettings, Simulator};

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn cases() -> Vec<Value> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/rod_chain_reference.json"
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn plant(case: &Value) -> Chain {
    let o: Orientation = case["system"].as_str().unwrap().parse().unwrap();
    Chain::new(floats(&case["lengths"]), floats(&case["masses"]))
        .unwrap()
        .with_orientation(o)
        .with_bodies(floats(&case["com"]), floats(&case["inertia"]))
        .unwrap()
        .with_damping(floats(&case["damping"]))
        .unwrap()
}

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-300),
        "{what}: {a:e} vs {b:e}"
    );
}

/// The derived model: first moments (T10.1), `P`'s coefficients (T10.7) and the modes (T10.8)
/// against the symbolic derivation.
#[test]
fn the_derived_model_is_the_lagrangian_one() {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let c = plant(&case);
        for (a, b) in c.first_moments().iter().zip(floats(&case["first_moments"])) {
            close(*a, b, 1e-14, name);
        }
        let flat = c.flat();
        let want = floats(&case["p_coefficients"]);
        assert_eq!(flat.accel.len(), want.len(), "{name}");
        let top = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in flat.accel.iter().zip(&want) {
            assert!((a - b).abs() <= 1e-12 * top, "{name}: P {a:e} vs {b:e}");
        }
        let mut roots: Vec<(f64, f64)> = Vec::new();
        for m in &flat.modes {
            match *m {
                Mode::Real { roots: [a, b] } => roots.extend([(a, 0.0), (b, 0.0)]),
                Mode::Unstable { omega } => roots.extend([(omega, 0.0), (-omega, 0.0)]),
                other => {
                    let (re, im) = other.root();
                    roots.extend([(re, im), (re, -im)]);
                }
            }
        }
        let want: Vec<Vec<f64>> = case["roots"]
            .as_array()
            .unwrap()
            .iter()
            .map(floats)
            .collect();
        assert_eq!(roots.len(), want.len(), "{name}");
        for w in &want {
            let size = w[0].hypot(w[1]);
            let nearest = roots
                .iter()
                .map(|g| (g.0 - w[0]).hypot(g.1 - w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-9 * size,
                "{name}: root {w:?} ({nearest:e} off)"
            );
        }
    }
}

/// Θ after the unique design `poly:(4N+3)` (T7.9) agrees with the reference to 1e-8 relative
/// at rtol 1e-12, in both formulations of the simulator.
#[test]
fn rod_chains_agree_with_the_lagrangian_reference() {
    let cases = cases();
    assert!(cases.len() >= 8);
    let (mut damped, mut inverted, mut triple) = (0, 0, 0);
    for case in &cases {
        let name = case["name"].as_str().unwrap();
        let c = plant(case);
        damped += usize::from(c.damping().iter().any(|&b| b > 0.0));
        inverted += usize::from(c.sigma() > 0.0);
        triple += usize::from(c.links() == 3);
        let (d, tf) = (case["d"].as_f64().unwrap(), case["tf"].as_f64().unwrap());
        let design = LinearDesign::new(
            c.clone(),
            Move::new(d, tf).unwrap(),
            Polynomial::new(4 * c.links() + 3).unwrap(),
        )
        .solve()
        .unwrap();
        let want = case["fictitious_angle_deg"].as_f64().unwrap();
        for formulation in [Formulation::Direct, Formulation::Deviation] {
            let sim = Simulator::new(
                SimSettings::default()
                    .rtol(1e-12)
                    .atol(1e-14)
                    .formulation(formulation),
            )
            .unwrap();
            let out = sim.simulate(&design, &c).unwrap();
            assert!(!out.fell(), "{name}");
            let got = out.fictitious_angle_deg().unwrap();
            eprintln!(
                "{name} {formulation:?}: Θ {got:.15e}° vs {want:.15e}° ({:.1e})",
                ((got - want) / want).abs()
            );
            close(got, want, 1e-8, &format!("{name} {formulation:?} Θ"));
            let e = case["excitation_energy_j_per_kg"].as_f64().unwrap();
            close(out.excitation_energy, e, 2e-8, &format!("{name} energy"));
        }
    }
    assert!(damped >= 4 && inverted >= 3 && triple >= 3);
}
