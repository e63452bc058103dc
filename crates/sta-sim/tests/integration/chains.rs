//! The simulator on N-link chains (`docs/theory.md` §7, (T7.1)–(T7.8)): against an independent
//! scipy computation kept in the repository (`tests/reference/chain_reference.py`, DOP853 at
//! rtol 1e-13 with a mass-matrix solve per evaluation, its output `chain_reference.json`), the
//! free chain's energy, the linear model at rest after every linear design, the scaling laws of
//! Θ, and the one-link chain against the single pendulum.

use proptest::prelude::*;
use serde_json::Value;
use sta_core::{
    bases::Polynomial, CartMotion, CartState, Chain, LinearDesign, Move, Orientation, Pendulum,
    Plant, Protocol,
};
use sta_sim::{Formulation, Method, SimSettings, Simulator};

fn chain(l: &[f64], m: &[f64], o: Orientation) -> Chain {
    Chain::new(l.to_vec(), m.to_vec())
        .unwrap()
        .with_orientation(o)
}

/// The unique linear design of an N-link chain, `poly:(4N+3)` (`docs/theory.md` (T7.9)).
fn unique_design(c: &Chain, d: f64, tf: f64) -> Protocol {
    let degree = 4 * c.links() + 3;
    LinearDesign::new(
        c.clone(),
        Move::new(d, tf).unwrap(),
        Polynomial::new(degree).unwrap(),
    )
    .solve()
    .unwrap()
}

fn tight() -> SimSettings {
    SimSettings::default().rtol(1e-12).atol(1e-14)
}

fn reference_cases() -> Vec<Value> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/chain_reference.json"
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn chains_agree_with_the_independent_computation() {
    let cases = reference_cases();
    assert!(cases.len() >= 8);
    let mut seen = [false; 4];
    for case in &cases {
        let name = case["name"].as_str().unwrap();
        let l = floats(&case["lengths"]);
        let m = floats(&case["masses"]);
        let o: Orientation = case["system"].as_str().unwrap().parse().unwrap();
        let (d, tf) = (case["d"].as_f64().unwrap(), case["tf"].as_f64().unwrap());
        let c = chain(&l, &m, o);
        let design = unique_design(&c, d, tf);
        let fell = case["fell"].as_bool().unwrap();
        let forms: &[Formulation] = if fell {
            &[Formulation::Direct]
        } else {
            &[Formulation::Direct, Formulation::Deviation]
        };
        for &formulation in forms {
            let sim = Simulator::new(tight().formulation(formulation)).unwrap();
            let out = sim
                .simulate(&design, &c)
                .unwrap_or_else(|e| panic!("{name} {formulation:?}: {e}"));
            if fell {
                assert!(out.fell(), "{name}: should fall");
                assert!(out.fictitious.is_none());
                assert!(out.max_abs_theta >= sta_sim::FALL_ANGLE);
                continue;
            }
            seen[(l.len() - 2) * 2 + usize::from(o == Orientation::Hanging)] = true;
            assert!(!out.fell(), "{name}");
            let want = case["fictitious_angle_deg"].as_f64().unwrap();
            let got = out.fictitious_angle_deg().unwrap();
            let rel = ((got - want) / want).abs();
            // both computations evaluate the cart's forcing without cancellation (the reference
            // at 40 digits), and agree to 1e-11–1e-12 on the hanging chains (1.5e-8 on a case
            // whose Θ is 0.001°: an absolute 1.6e-11°); on an inverted chain any difference grows
            // like e^{ω_N tf} (`docs/theory.md` §6), so the two computations' own rounding
            // (~1e-14 of a state) bounds the agreement from below (measured 1.7e-6 and 3.9e-5 on
            // the inverted triples, against bounds 1.7e-4 and 3.6e-2)
            let base: f64 = 1e-7;
            let fast = c.modes().last().map_or(0.0, |m| m.omega());
            let amplification = if o == Orientation::Inverted {
                (fast * tf).exp()
            } else {
                1.0
            };
            let tol = base.max(1e-14 * amplification);
            assert!(
                rel < tol,
                "{name} {formulation:?}: Θ {got} vs {want} ({rel:e})"
            );
            let e = case["excitation_energy_j_per_kg"].as_f64().unwrap();
            assert!(
                ((out.excitation_energy - e) / e).abs() < 2.0 * tol,
                "{name}: energy {} vs {e}",
                out.excitation_energy
            );
            let (th, om) = (
                floats(&case["theta_final_rad"]),
                floats(&case["theta_dot_final_rad_s"]),
            );
            let scale = th.iter().chain(&om).fold(0.0f64, |a, b| a.max(b.abs()));
            assert_eq!(out.links.len(), l.len());
            for (i, link) in out.links.iter().enumerate() {
                assert!(
                    (link.theta_final - th[i]).abs() < tol * scale,
                    "{name}: θ{} {} vs {}",
                    i + 1,
                    link.theta_final,
                    th[i]
                );
                assert!(
                    (link.theta_dot_final - om[i]).abs() < tol * scale,
                    "{name}: θ{}' {} vs {}",
                    i + 1,
                    link.theta_dot_final,
                    om[i]
                );
            }
            // the top-level figures are link 1's and the largest excursion
            assert_eq!(out.theta_final, out.links[0].theta_final);
            let mx = floats(&case["max_abs_theta_deg"]);
            let top = mx.iter().fold(0.0f64, |a, &b| a.max(b));
            assert!(
                (out.max_abs_theta.to_degrees() - top).abs() < 1e-4 * top,
                "{name}: max |θ| {} vs {top}",
                out.max_abs_theta.to_degrees()
            );
        }
    }
    assert!(seen.iter().all(|&s| s), "N = 2, 3 in both orientations");
}

#[test]
fn the_named_double_pendulum_cases() {
    // the unique design (T7.9): hanging l = (1, 1), d = 2, tf = 3: Θ ≈ 0.27°; inverted
    // d = 0.05, tf = 2: Θ ≈ 3.8°
    let cases = reference_cases();
    let sim = Simulator::new(tight()).unwrap();
    for (name, o, d, tf, approx) in [
        (
            "double_hanging_l1_1_d2_tf3",
            Orientation::Hanging,
            2.0,
            3.0,
            0.27,
        ),
        (
            "double_inverted_l1_1_d0.05_tf2",
            Orientation::Inverted,
            0.05,
            2.0,
            3.8,
        ),
    ] {
        let want = cases.iter().find(|c| c["name"] == name).unwrap()["fictitious_angle_deg"]
            .as_f64()
            .unwrap();
        let c = chain(&[1.0, 1.0], &[1.0, 1.0], o);
        let out = sim.simulate(&unique_design(&c, d, tf), &c).unwrap();
        let got = out.fictitious_angle_deg().unwrap();
        println!("{name}: Θ = {got:.12}° (reference {want:.12}°)");
        assert!(((got - want) / want).abs() < 1e-6);
        assert!((got - approx).abs() < 0.02 * approx);
    }
}

/// A cart that never moves, for the free chain.
struct Still(f64, Chain);
impl CartMotion for Still {
    fn duration(&self) -> f64 {
        self.0
    }
    fn cart(&self, _t: f64) -> CartState {
        CartState::default()
    }
    fn reference(&self, _t: f64, out: &mut [[f64; 3]]) {
        out.iter_mut().for_each(|o| *o = [0.0; 3]);
    }
    fn plant(&self) -> &dyn Plant {
        &self.1
    }
    fn label(&self) -> String {
        "still".into()
    }
}

#[test]
fn free_chain_conserves_energy() {
    // the conserved energy per kg: kinetic + potential, the potential with sign −σ (the
    // excitation measure counts it positively in both orientations)
    for (o, tf) in [(Orientation::Hanging, 10.0), (Orientation::Inverted, 0.3)] {
        for (l, m, q0) in [
            (vec![1.0, 0.7], vec![1.0, 2.0], vec![0.5, -0.3]),
            (
                vec![1.0, 0.7, 0.4],
                vec![1.0, 0.5, 2.0],
                vec![0.4, -0.3, 0.2],
            ),
        ] {
            let c = chain(&l, &m, o);
            let n = c.links();
            let qd0: Vec<f64> = (0..n).map(|i| 0.2 * (i as f64 - 1.0)).collect();
            let energy = |q: &[f64], qd: &[f64]| {
                let e = c.excitation_energy(q, qd);
                if o == Orientation::Inverted {
                    e - 2.0 * c.excitation_energy(q, &vec![0.0; n])
                } else {
                    e
                }
            };
            let sim = Simulator::new(tight()).unwrap();
            let out = sim
                .simulate_from(&Still(tf, c.clone()), &c, &q0, &qd0)
                .unwrap();
            assert!(!out.fell(), "{o} N={n}: fell at {:?}", out.fell_at);
            let q: Vec<f64> = out.links.iter().map(|l| l.theta_final).collect();
            let qd: Vec<f64> = out.links.iter().map(|l| l.theta_dot_final).collect();
            let (e0, e1) = (energy(&q0, &qd0), energy(&q, &qd));
            assert!(
                (e1 - e0).abs() < 1e-9 * e0.abs(),
                "{o} N={n}: {e1} vs {e0} after {tf} s"
            );
            // the same free motion through ode_solvers' DOP853
            let up = Simulator::new(tight().method(Method::Dop853OdeSolvers)).unwrap();
            let o2 = up
                .simulate_from(&Still(tf, c.clone()), &c, &q0, &qd0)
                .unwrap();
            for (a, b) in out.links.iter().zip(&o2.links) {
                assert!((a.theta_final - b.theta_final).abs() < 1e-8);
            }
        }
    }
    // an inverted chain left alone falls, and the fall is located on the interpolant
    let c = chain(&[1.0, 1.0], &[1.0, 1.0], Orientation::Inverted);
    let sim = Simulator::new(tight()).unwrap();
    let out = sim
        .simulate_from(&Still(10.0, c.clone()), &c, &[0.1, 0.1], &[0.0, 0.0])
        .unwrap();
    let t = out.fell_at.expect("falls");
    let worst = out
        .links
        .iter()
        .map(|l| l.theta_final.abs())
        .fold(0.0, f64::max);
    assert!(
        (worst - sta_sim::FALL_ANGLE).abs() < 1e-9,
        "|θ| at the fall {worst}"
    );
    assert!(t > 0.0 && t < 10.0 && out.fictitious.is_none());
}

#[test]
fn one_link_chain_is_the_pendulum() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let p = Pendulum::new(10.0).unwrap().with_orientation(o);
        let c = chain(&[10.0], &[3.0], o);
        let mv = Move::new(2.0, 6.0).unwrap();
        let dp = LinearDesign::new(p, mv, Polynomial::paper())
            .solve()
            .unwrap();
        let dc = LinearDesign::new(c.clone(), mv, Polynomial::paper())
            .solve()
            .unwrap();
        for f in [Formulation::Direct, Formulation::Deviation] {
            let sim = Simulator::new(tight().formulation(f)).unwrap();
            let (a, b) = (
                sim.simulate(&dp, &p).unwrap(),
                sim.simulate(&dc, &c).unwrap(),
            );
            let (ta, tb) = (
                a.fictitious_angle_deg().unwrap(),
                b.fictitious_angle_deg().unwrap(),
            );
            assert!(((ta - tb) / ta).abs() < 1e-9, "{o} {f:?}: {ta} vs {tb}");
            assert!((a.max_abs_theta - b.max_abs_theta).abs() < 1e-9 * a.max_abs_theta);
            assert!(
                ((a.excitation_energy - b.excitation_energy) / a.excitation_energy).abs() < 1e-8
            );
            // Θ from the energy is (T3.2) for N = 1
            let direct = sta_sim::FictitiousAngle::from_state(&p, a.theta_final, a.theta_dot_final);
            assert!((direct.degrees().unwrap() - ta).abs() < 1e-13 * ta.max(1.0));
        }
    }
}

#[test]
fn a_design_for_another_number_of_links_is_simulated_directly_only() {
    // a double pendulum's design on a single pendulum and on a triple: the direct form
    // integrates any plant under the designed cart motion; the deviation form follows the
    // design's reference link by link, so it refuses a plant of another number of links
    let design = unique_design(
        &chain(&[1.0, 1.0], &[1.0, 1.0], Orientation::Hanging),
        2.0,
        3.0,
    );
    let single = Pendulum::new(1.0)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let triple = chain(&[1.0, 1.0, 1.0], &[1.0, 1.0, 1.0], Orientation::Hanging);
    let direct = Simulator::new(tight().formulation(Formulation::Direct)).unwrap();
    let deviation = Simulator::new(tight().formulation(Formulation::Deviation)).unwrap();
    let plants: [(&dyn Plant, usize); 2] = [(&single, 1), (&triple, 3)];
    for (plant, n) in plants {
        let out = direct.simulate(&design, plant).unwrap();
        assert_eq!(out.links.len(), n);
        let err = deviation.simulate(&design, plant).unwrap_err();
        assert_eq!(
            err,
            sta_sim::SimError::ReferenceMismatch {
                reference: 2,
                plant: n
            }
        );
        assert!(err.is_input_error());
        let text = err.to_string();
        assert!(
            !text.contains('\n') && text.contains("2 coordinates"),
            "{text}"
        );
    }
}

#[test]
fn traces_have_every_link_and_agree_with_the_outcome() {
    let c = chain(&[1.0, 1.0], &[1.0, 1.0], Orientation::Hanging);
    let design = unique_design(&c, 2.0, 3.0);
    for f in [Formulation::Direct, Formulation::Deviation] {
        let sim = Simulator::new(tight().formulation(f)).unwrap();
        let (out, lin, trace) = sim.trace(&design, &c, 301).unwrap();
        assert_eq!(trace.links.len(), 2);
        assert_eq!(trace.t.len(), 301);
        assert_eq!(trace.theta, trace.links[0].theta);
        for (i, link) in trace.links.iter().enumerate() {
            assert_eq!(link.theta.len(), 301);
            assert_eq!(link.theta_linear.len(), 301);
            assert!((link.theta.last().unwrap() - out.links[i].theta_final).abs() < 1e-12);
            let sampled = link.theta.iter().fold(0.0f64, |m, t| m.max(t.abs()));
            let max = out.links[i].max_abs_theta;
            assert!(max >= sampled && max - sampled < 1e-4, "{f:?} link {i}");
            // the linear model follows the design's own angles (T7.5)
            for (k, &t) in trace.t.iter().enumerate() {
                let mut r = [[0.0; 3]; 2];
                design.reference(t, &mut r);
                assert!((link.theta_linear[k] - r[i][0]).abs() < 1e-9, "t = {t}");
            }
        }
        assert!(lin.links.iter().all(|l| l.theta_final.abs() < 1e-9));
    }
}

/// A short hanging triple of equal links (found by the property below): the linear model's
/// forcing was once evaluated from the degree-15 cart monomials, whose rounding near τ = 1
/// (1e-7 relative) made the integrator at rtol 1e-12 exhaust its step budget.
#[test]
fn short_hanging_triple_is_integrated_in_a_few_hundred_steps() {
    let c = chain(&[0.5; 3], &[0.5; 3], Orientation::Hanging);
    let tf = 7.611622971443253 / c.modes()[0].omega();
    let design = unique_design(&c, 2.3696296046567014, tf);
    for f in [Formulation::Direct, Formulation::Deviation] {
        let sim = Simulator::new(tight().formulation(f)).unwrap();
        let lin = sim.simulate_linear(&design, &c).unwrap();
        let scale = lin
            .links
            .iter()
            .map(|k| k.max_abs_theta)
            .fold(0.0, f64::max);
        for k in &lin.links {
            assert!(
                k.theta_final.abs() < 1e-11 * scale,
                "{f:?}: {}",
                k.theta_final
            );
        }
        let out = sim.simulate(&design, &c).unwrap();
        assert!(out.stats.accepted_steps < 1000, "{f:?}: {:?}", out.stats);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// A plant reached through `Arc<dyn Plant>` (as the CLI, the sweeps and the Python package
    /// hold it) or a `Box` is simulated exactly as the concrete plant: the same outcome to the
    /// bit, in both formulations, for the pendulum and for chains of one to three links.
    #[test]
    fn a_plant_behind_a_pointer_is_simulated_as_itself(
        n in 0usize..=3,
        l in proptest::collection::vec(0.5f64..2.0, 3),
        m in proptest::collection::vec(0.5f64..2.0, 3),
        d in -2.0f64..2.0,
        u in 3.0f64..8.0,
        hanging in any::<bool>(),
        deviation in any::<bool>(),
    ) {
        let o = if hanging { Orientation::Hanging } else { Orientation::Inverted };
        let d = if hanging { d } else { 0.01 * d };
        let settings = SimSettings::default().formulation(if deviation {
            Formulation::Deviation
        } else {
            Formulation::Direct
        });
        let sim = Simulator::new(settings).unwrap();
        // n = 0 stands for the single pendulum (the Pendulum type, not a one-link chain)
        let (plant, design): (std::sync::Arc<dyn Plant>, Protocol) = if n == 0 {
            let p = Pendulum::new(l[0]).unwrap().with_orientation(o);
            let tf = u / p.omega();
            let mv = Move::new(d, tf).unwrap();
            (std::sync::Arc::new(p), LinearDesign::new(p, mv, Polynomial::paper()).solve().unwrap())
        } else {
            let c = chain(&l[..n], &m[..n], o);
            let tf = u / c.modes()[0].omega();
            let design = unique_design(&c, d, tf);
            (std::sync::Arc::new(c), design)
        };
        let concrete = if n == 0 {
            sim.simulate(&design, &Pendulum::new(l[0]).unwrap().with_orientation(o))
        } else {
            sim.simulate(&design, &chain(&l[..n], &m[..n], o))
        }
        .unwrap();
        let boxed: Box<dyn Plant> = Box::new(plant.clone());
        prop_assert_eq!(&sim.simulate(&design, &*plant).unwrap(), &concrete);
        prop_assert_eq!(&sim.simulate(&design, &plant).unwrap(), &concrete);
        prop_assert_eq!(&sim.simulate(&design, &*boxed).unwrap(), &concrete);
    }

    /// The linear model ends at rest on every link for every chain under its unique design
    /// (T7.6), up to the tolerance amplified by e^{ω_N tf} when inverted.
    #[test]
    fn linear_model_ends_at_rest_on_every_link(
        n in 1usize..=3,
        l in proptest::collection::vec(0.5f64..2.0, 3),
        m in proptest::collection::vec(0.5f64..2.0, 3),
        d in -3.0f64..3.0,
        u in 3.0f64..8.0,
        hanging in any::<bool>(),
    ) {
        let o = if hanging { Orientation::Hanging } else { Orientation::Inverted };
        let c = chain(&l[..n], &m[..n], o);
        let w = c.modes().last().unwrap().omega();
        let w1 = c.modes()[0].omega();
        let tf = u / w1;
        // beyond e^30 the inverted chain's linear model amplifies rounding past any tolerance
        prop_assume!(hanging || w * tf < 30.0);
        let design = unique_design(&c, d, tf);
        let sim = Simulator::new(tight()).unwrap();
        let lin = sim.simulate_linear(&design, &c).unwrap();
        let scale = lin.links.iter().map(|k| k.max_abs_theta).fold(1e-6, f64::max);
        let amp = if hanging { 1.0 } else { (w * tf).exp() };
        // the design's own rounding sets the floor (its forcing is evaluated without
        // cancellation, so that floor is the coefficients', not Horner's on the cart monomials)
        for k in &lin.links {
            prop_assert!(k.theta_final.abs() < 1e-9 * scale * amp, "θ = {}", k.theta_final);
            prop_assert!(k.theta_dot_final.abs() / w < 1e-9 * scale * amp, "θ' = {}", k.theta_dot_final);
        }
    }

    /// Θ is unchanged by (d, l_i, tf) → (k d, k l_i, √k tf) and by scaling every mass (T7.8).
    #[test]
    fn scaling_laws(
        n in 2usize..=3,
        l in proptest::collection::vec(0.5f64..2.0, 3),
        m in proptest::collection::vec(0.5f64..2.0, 3),
        k in 0.25f64..4.0,
        s in 0.1f64..10.0,
        u in 4.0f64..9.0,
        hanging in any::<bool>(),
    ) {
        let o = if hanging { Orientation::Hanging } else { Orientation::Inverted };
        let c1 = chain(&l[..n], &m[..n], o);
        let tf = u / c1.modes()[0].omega();
        // a move the inverted chain survives: small against its lengths
        let d = if hanging { 0.5 * l[0] } else { 2e-3 * l[0] };
        let lk: Vec<f64> = l[..n].iter().map(|x| k * x).collect();
        let ms: Vec<f64> = m[..n].iter().map(|x| s * x).collect();
        let c2 = chain(&lk, &m[..n], o);
        let c3 = chain(&l[..n], &ms, o);
        let sim = Simulator::new(tight()).unwrap();
        let o1 = sim.simulate(&unique_design(&c1, d, tf), &c1).unwrap();
        let o2 = sim.simulate(&unique_design(&c2, k * d, k.sqrt() * tf), &c2).unwrap();
        let o3 = sim.simulate(&unique_design(&c3, d, tf), &c3).unwrap();
        prop_assert_eq!(o1.fell(), o2.fell());
        prop_assert_eq!(o1.fell(), o3.fell());
        if let (Some(t1), Some(t2), Some(t3)) =
            (o1.fictitious_angle_deg(), o2.fictitious_angle_deg(), o3.fictitious_angle_deg())
        {
            let w = c1.modes().last().unwrap().omega();
            let tol = 1e-7 * t1 + 1e-12 * (w * tf).exp() * o1.max_abs_theta.to_degrees();
            prop_assert!((t1 - t2).abs() <= tol, "length scaling: {} vs {} ({:e})", t1, t2, tol);
            prop_assert!((t1 - t3).abs() <= tol, "mass scaling: {} vs {} ({:e})", t1, t3, tol);
        }
    }
}

/// Θ of the inverted double chain l = (10, 10) m, d = 0.2 m, tf = 6 s under poly:11, degrees,
/// at 40 digits (`tests/reference/chain_inverted_gbs.py`: 0.27579082399777786943…), to double.
const INVERTED_10_10_THETA_DEG: f64 = 0.275_790_823_997_777_9;

/// The error estimate on an inverted chain is a lower bound of the true error: it sees the
/// tolerances only, and the rounding of the design's own evaluation (a degree-11 polynomial),
/// amplified by e^{ω_N tf} ≈ 6e4, is a floor no tolerance moves. Measured against the 40-digit
/// reference: at rtol 1e-10 the error is 5.5e-10° (estimate 9.7e-10°), at rtol 1e-12 it is
/// still 4.1e-10° where the estimate is 5.6e-11°. The simulator stays within 1e-9° of the
/// reference at every tolerance; the estimate is what its documentation says, the change
/// under 100× tighter tolerances.
#[test]
fn the_error_estimate_of_an_inverted_chain_is_the_tolerances_share() {
    let c = chain(&[10.0, 10.0], &[1.0, 1.0], Orientation::Inverted);
    let p = unique_design(&c, 0.2, 6.0);
    for rtol in [1e-10, 1e-12] {
        let settings = SimSettings::default()
            .rtol(rtol)
            .atol(rtol * 1e-2)
            .error_estimate(true);
        let out = Simulator::new(settings).unwrap().simulate(&p, &c).unwrap();
        let theta = out.fictitious_angle_deg().unwrap();
        let error = (theta - INVERTED_10_10_THETA_DEG).abs();
        assert!(
            error < 1e-9,
            "rtol {rtol}: {theta} vs the reference, {error:e}"
        );
        let fine = Simulator::new(
            settings
                .rtol(rtol / 100.0)
                .atol(settings.atol / 100.0)
                .error_estimate(false),
        )
        .unwrap()
        .simulate(&p, &c)
        .unwrap()
        .fictitious_angle_deg()
        .unwrap();
        let estimate = out.theta_error_estimate_deg.unwrap();
        assert_eq!(estimate, (theta - fine).abs());
        assert!(estimate < 1e-9, "{estimate:e}");
    }
}
