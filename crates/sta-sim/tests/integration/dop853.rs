//! The crate's own DOP853 (`sta_sim::dop853`, the default method) against `ode_solvers`' DOP853
//! with time carried in the state, on the paper's Fig. 3 case (`docs/theory.md` §3, §6), and
//! the errors it reports.

use sta_core::{bases::Polynomial, LinearDesign, Move, Orientation, Pendulum};
use sta_sim::{Formulation, Method, SimError, SimSettings, Simulator};

fn fig3() -> (Pendulum, sta_core::Protocol) {
    let p = Pendulum::new(10.0).unwrap();
    let protocol = LinearDesign::new(p, Move::new(2.0, 6.0).unwrap(), Polynomial::paper())
        .solve()
        .unwrap();
    (p, protocol)
}

fn settings(method: Method) -> SimSettings {
    SimSettings::default()
        .method(method)
        .rtol(1e-10)
        .atol(1e-12)
}

#[test]
fn agrees_with_ode_solvers_on_fig3() {
    let (p, protocol) = fig3();
    for formulation in [Formulation::Direct, Formulation::Deviation] {
        let run = |m| {
            Simulator::new(settings(m).formulation(formulation))
                .unwrap()
                .simulate(&protocol, &p)
                .unwrap()
        };
        let (ours, theirs) = (run(Method::Dop853), run(Method::Dop853OdeSolvers));
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(
            rel(ours.theta_final, theirs.theta_final) < 1e-9,
            "{formulation:?}: θ(tf) {} vs {}",
            ours.theta_final,
            theirs.theta_final
        );
        assert!(rel(ours.theta_dot_final, theirs.theta_dot_final) < 1e-9);
        // the maximum lies between steps, where the quintic Hermite interpolant of each
        // solver's own steps (error O(h⁶)), not the integration, sets the agreement
        assert!(
            rel(ours.max_abs_theta, theirs.max_abs_theta) < 1e-7,
            "{formulation:?}: max {} vs {}",
            ours.max_abs_theta,
            theirs.max_abs_theta
        );
        let (a, b) = (ours.stats.accepted_steps, theirs.stats.accepted_steps);
        assert!(
            (a as f64 - b as f64).abs() <= 0.1 * b as f64,
            "{formulation:?}: {a} vs {b} steps"
        );
        let (a, b) = (ours.stats.evaluations, theirs.stats.evaluations);
        assert!((a as f64 - b as f64).abs() <= 0.1 * b as f64, "{a} vs {b}");
    }
}

#[test]
fn agrees_with_ode_solvers_on_a_fall() {
    // too fast a move for a short inverted pendulum: it falls; the fall instant agrees
    let p = Pendulum::new(1.0)
        .unwrap()
        .with_orientation(Orientation::Inverted);
    let protocol = LinearDesign::new(p, Move::new(5.0, 2.0).unwrap(), Polynomial::paper())
        .solve()
        .unwrap();
    let run = |m| {
        Simulator::new(settings(m))
            .unwrap()
            .simulate(&protocol, &p)
            .unwrap()
    };
    let (ours, theirs) = (run(Method::Dop853), run(Method::Dop853OdeSolvers));
    assert!(ours.fell() && theirs.fell());
    if let (Some(a), Some(b)) = (ours.fell_at, theirs.fell_at) {
        assert!((a - b).abs() < 1e-8 * b, "{a} vs {b}");
    }
}

#[test]
fn step_budget_is_an_integration_error() {
    let (p, protocol) = fig3();
    for m in [Method::Dop853, Method::Dop853OdeSolvers] {
        let sim = Simulator::new(settings(m).max_steps(5)).unwrap();
        match sim.simulate(&protocol, &p) {
            Err(SimError::Integration { t, reason }) => {
                assert!(
                    t > 0.0 && t < 6.0 && reason.contains("steps"),
                    "{m:?}: {reason}"
                );
            }
            other => panic!("{m:?}: {other:?}"),
        }
    }
}

#[test]
fn method_names_round_trip() {
    for m in [Method::Dop853, Method::Dopri5, Method::Dop853OdeSolvers] {
        assert_eq!(m.as_str().parse::<Method>().unwrap(), m);
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(json, format!("\"{}\"", m.as_str()));
    }
}
