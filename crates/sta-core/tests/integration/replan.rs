//! Re-planning (`docs/theory.md` §12.2): a re-plan from any state over the remaining time is
//! the design a fresh [`LinearDesign::with_boundary`] makes for that state and time, and a
//! re-plan from a design's own state is the rest of that design.

use std::sync::Arc;

use proptest::prelude::*;
use sta_core::bases::{self, Polynomial};
use sta_core::{
    Ansatz, Boundary, CartMotion, Chain, EndState, LinearDesign, Move, Orientation, Pendulum,
    Plant, Replanner,
};

fn orientation(inverted: bool) -> Orientation {
    if inverted {
        Orientation::Inverted
    } else {
        Orientation::Hanging
    }
}

/// Largest |a − b| over the larger of the two vectors' largest entries.
fn relative_gap(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale.max(f64::MIN_POSITIVE)
}

/// The largest gap between the re-plan's acceleration and that of a fresh design from
/// `state` at `t` to rest at `d` over `tf − t`, relative to the fresh design's peak, the
/// same for the coefficients, and the fresh design's condition number (its scaled system's).
fn against_fresh(
    plant: Arc<dyn Plant>,
    ansatz: Arc<dyn Ansatz>,
    mv: Move,
    t: f64,
    state: EndState,
) -> (f64, f64, f64) {
    let design = LinearDesign::shared(plant.clone(), mv, ansatz.clone());
    let replanner = Replanner::new(&design).unwrap();
    let mut plan = replanner.plan();
    replanner.replan(t, &state, &mut plan).unwrap();
    let boundary = Boundary {
        start: state.clone(),
        end: EndState::rest(mv.d()),
    };
    let remaining = Move::new(mv.d() - state.x, mv.tf() - t).unwrap();
    let fresh = LinearDesign::shared(plant, remaining, ansatz)
        .with_boundary(boundary)
        .unwrap()
        .solve()
        .unwrap();
    let times: Vec<f64> = (0..=100)
        .map(|k| remaining.tf() * k as f64 / 100.0)
        .collect();
    let ours: Vec<f64> = times
        .iter()
        .map(|&s| plan.acceleration(&replanner, t + s))
        .collect();
    let theirs: Vec<f64> = times.iter().map(|&s| fresh.acceleration(s)).collect();
    (
        relative_gap(&ours, &theirs),
        relative_gap(plan.coefficients(), fresh.coefficients()),
        fresh.report().condition_number,
    )
}

/// The design's own state at `t`: cart x, v, a and each link's designed angle and rate.
fn own_state(design: &dyn CartMotion, links: usize, t: f64) -> EndState {
    let cart = design.cart(t);
    let mut reference = vec![[0.0; 3]; links];
    design.reference(t, &mut reference);
    EndState {
        x: cart.position,
        v: cart.velocity,
        a: cart.acceleration,
        theta: reference.iter().map(|r| r[0]).collect(),
        omega: reference.iter().map(|r| r[1]).collect(),
    }
}

/// Largest gap between the plan's acceleration and the design's over `[t, tf]`, relative to
/// the design's peak acceleration.
fn rest_of_design_gap(design: &LinearDesign, t: f64) -> f64 {
    let protocol = design.solve().unwrap();
    let replanner = Replanner::new(design).unwrap();
    let mut plan = replanner.plan();
    let links = design.plant().coordinates();
    replanner
        .replan(t, &own_state(&protocol, links, t), &mut plan)
        .unwrap();
    let tf = design.movement().tf();
    let samples: Vec<f64> = (0..=200).map(|k| t + (tf - t) * k as f64 / 200.0).collect();
    let peak = (0..=400)
        .map(|k| protocol.acceleration(tf * k as f64 / 400.0).abs())
        .fold(0.0, f64::max);
    samples
        .iter()
        .map(|&s| (plan.acceleration(&replanner, s) - protocol.acceleration(s)).abs())
        .fold(0.0, f64::max)
        / peak
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn a_single_pendulum_replan_is_the_fresh_design(
        t in 0.0f64..7.0,
        x in -2.0f64..12.0,
        v in -2.0f64..2.0,
        a in -1.0f64..1.0,
        theta_deg in -10.0f64..10.0,
        omega_deg_s in -10.0f64..10.0,
        l in 0.5f64..20.0,
        inverted in any::<bool>(),
    ) {
        let plant = Pendulum::new(l).unwrap().with_orientation(orientation(inverted));
        let state = EndState {
            x, v, a,
            theta: vec![theta_deg.to_radians()],
            omega: vec![omega_deg_s.to_radians()],
        };
        let (gap, coefficients, kappa) = against_fresh(
            Arc::new(plant),
            Arc::new(Polynomial::paper()),
            Move::new(10.0, 8.0).unwrap(),
            t,
            state,
        );
        // two solves of the same system agree to its rounding, which an inverted pole's
        // conditions amplify by about e^{ω(tf − t)} (`docs/theory.md` §12.2) and the
        // coefficients by the system's condition number (a hanging l = 10.6 m from t = 4.9 s:
        // κ 5.4e4, a gap of 1.02e-12); the motions are evaluated by different paths (the
        // protocol's monomials in t), hence 1e-11
        let omega = (9.80665 / l).sqrt();
        let growth = if inverted { (omega * (8.0 - t)).exp() } else { 1.0 };
        prop_assert!(
            coefficients < (1e-12 * growth).max(kappa * f64::EPSILON) && gap < 1e-11 * growth,
            "{coefficients:e}, {gap:e}, kappa {kappa:e}"
        );
    }

    #[test]
    fn a_double_pendulum_replan_is_the_fresh_design(
        t in 0.0f64..5.0,
        x in -1.0f64..3.0,
        v in -1.0f64..1.0,
        a in -0.5f64..0.5,
        theta in proptest::array::uniform2(-0.1f64..0.1),
        omega in proptest::array::uniform2(-0.1f64..0.1),
        inverted in any::<bool>(),
    ) {
        let plant = Chain::new(vec![1.0, 0.7], vec![1.0, 0.5])
            .unwrap()
            .with_orientation(orientation(inverted));
        let state = EndState { x, v, a, theta: theta.to_vec(), omega: omega.to_vec() };
        let (gap, coefficients, kappa) = against_fresh(
            Arc::new(plant),
            Arc::from(bases::from_name("bernstein:11").unwrap()),
            Move::new(2.0, 6.0).unwrap(),
            t,
            state,
        );
        prop_assert!(
            coefficients < 1e-12_f64.max(kappa * f64::EPSILON) && gap < 1e-11,
            "{coefficients:e}, {gap:e}, kappa {kappa:e}"
        );
    }

    #[test]
    fn a_replan_from_the_designs_own_state_is_the_rest_of_it(
        // a sixth of the move left at least: the plan's acceleration divides the state's
        // rounding by powers of the remaining time (T12.15)
        t in 0.0f64..5.0,
        inverted in any::<bool>(),
    ) {
        let plant = Pendulum::new(10.0).unwrap().with_orientation(orientation(inverted));
        let design = LinearDesign::new(plant, Move::new(2.0, 6.0).unwrap(), Polynomial::paper());
        let gap = rest_of_design_gap(&design, t);
        prop_assert!(gap < 1e-9, "{gap:e}");
        let chain = Chain::new(vec![1.0, 0.7], vec![1.0, 0.5]).unwrap()
            .with_orientation(orientation(inverted));
        let double = LinearDesign::new(chain, Move::new(2.0, 6.0).unwrap(), Polynomial::new(11).unwrap());
        let gap = rest_of_design_gap(&double, t);
        prop_assert!(gap < 1e-9, "double: {gap:e}");
    }
}

#[test]
fn a_replan_to_a_new_target_arrives_there_at_rest() {
    let design = LinearDesign::new(
        Pendulum::new(5.0).unwrap(),
        Move::new(10.0, 8.0).unwrap(),
        Polynomial::paper(),
    );
    let replanner = Replanner::new(&design).unwrap().with_target(7.0).unwrap();
    let mut plan = replanner.plan();
    let state = EndState {
        x: 3.0,
        v: 1.5,
        a: 0.2,
        theta: vec![0.02],
        omega: vec![-0.01],
    };
    replanner.replan(3.0, &state, &mut plan).unwrap();
    let protocol = plan.protocol(&replanner).unwrap();
    // the cart starts at the state's own velocity, not the parts' offset (T12.6)
    let start = protocol.cart(0.0);
    assert!(
        (start.position - 3.0).abs() < 1e-12 && (start.velocity - 1.5).abs() < 1e-12,
        "{start:?}"
    );
    assert!((protocol.acceleration(0.0) - 0.2).abs() < 1e-9);
    let end = protocol.cart(5.0);
    assert!((end.position - 7.0).abs() < 1e-9, "{}", end.position);
    assert!(end.velocity.abs() < 1e-9 && protocol.acceleration(5.0).abs() < 1e-9);
    assert!(protocol.report().max_relative_residual(1e-3) < 1e-9);
}

#[test]
fn no_time_left_robust_conditions_and_free_ansatze_are_refused() {
    let p = Pendulum::new(5.0).unwrap();
    let mv = Move::new(10.0, 8.0).unwrap();
    let design = LinearDesign::new(p, mv, Polynomial::paper());
    let replanner = Replanner::new(&design).unwrap();
    let mut plan = replanner.plan();
    assert!(replanner
        .replan(8.0, &EndState::rest(0.0), &mut plan)
        .is_err());
    assert!(replanner
        .replan(f64::NAN, &EndState::rest(0.0), &mut plan)
        .is_err());
    let nan = EndState {
        v: f64::NAN,
        ..EndState::rest(0.0)
    };
    assert!(replanner.replan(1.0, &nan, &mut plan).is_err());
    let robust = design
        .clone()
        .with_conditions(sta_core::robustness_conditions(&p, &mv));
    assert!(Replanner::new(&robust).is_err());
    let roomy = LinearDesign::new(p, mv, bases::from_name("bernstein:16").unwrap());
    let err = Replanner::new(&roomy).unwrap_err();
    assert!(err.to_string().contains("free"), "{err}");
}

#[test]
fn a_plans_state_is_its_protocols_and_replanning_from_it_changes_nothing() {
    let design = LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        Polynomial::paper(),
    );
    let replanner = Replanner::new(&design).unwrap();
    let mut plan = replanner.plan();
    let start = EndState {
        x: 0.1,
        v: -0.2,
        a: 0.05,
        theta: vec![2f64.to_radians()],
        omega: vec![0.01],
    };
    replanner.replan(0.5, &start, &mut plan).unwrap();
    let protocol = plan.protocol(&replanner).unwrap();
    let mut x = [0.0; 4];
    // (the protocol's reference is zero outside its open interval)
    for t in [0.6, 1.0, 2.5, 4.0, 5.5] {
        let a = plan.state(&replanner, t, &mut x);
        let cart = protocol.cart(t - 0.5);
        let mut reference = [[0.0; 3]];
        protocol.reference(t - 0.5, &mut reference);
        let want = [
            cart.position,
            cart.velocity,
            reference[0][0],
            reference[0][1],
        ];
        for i in 0..4 {
            assert!(
                (x[i] - want[i]).abs() < 1e-12,
                "t = {t}, {i}: {x:?} vs {want:?}"
            );
        }
        assert!((a - cart.acceleration).abs() < 1e-12);
        // the plan from its own state is the plan
        let mut again = replanner.plan();
        let state = EndState {
            x: x[0],
            v: x[1],
            a,
            theta: vec![x[2]],
            omega: vec![x[3]],
        };
        replanner.replan(t, &state, &mut again).unwrap();
        for s in [t, (t + 6.0) / 2.0, 5.9] {
            let (p, q) = (
                plan.acceleration(&replanner, s),
                again.acceleration(&replanner, s),
            );
            assert!((p - q).abs() < 1e-10, "t = {t}, s = {s}: {p} vs {q}");
        }
    }
}
