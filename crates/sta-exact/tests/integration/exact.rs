//! The exact design validated by the exact simulator: the paper's ranges, the PyTrajectory
//! moves, the no-solution errors and the robust design (`docs/theory.md` §5).

use std::sync::Arc;

use sta_core::bases::Polynomial;
use sta_core::{Ansatz, CartMotion, LinearDesign, Move, Orientation, Pendulum};
use sta_exact::{ExactDesign, ExactError, ExactProtocol, Failure};
use sta_sim::{Formulation, Outcome, SimSettings, Simulator};

fn simulate(p: &dyn CartMotion, plant: &Pendulum, formulation: Formulation) -> Outcome {
    let sim = Simulator::new(
        SimSettings::default()
            .rtol(1e-12)
            .atol(1e-14)
            .formulation(formulation),
    )
    .unwrap();
    sim.simulate(p, plant).unwrap()
}

fn theta_deg(p: &dyn CartMotion, plant: &Pendulum, formulation: Formulation) -> f64 {
    simulate(p, plant, formulation)
        .fictitious_angle_deg()
        .unwrap_or(f64::INFINITY)
}

fn paper(pendulum: Pendulum, mv: Move) -> sta_core::Protocol {
    LinearDesign::new(pendulum, mv, Polynomial::paper())
        .solve()
        .unwrap()
}

fn check_rest_to_rest(p: &ExactProtocol, d: f64) {
    let tf = p.duration();
    let r = p.report();
    assert!((p.cart(tf).position - d).abs() < 1e-9 * d.abs().max(1.0));
    assert!(r.residual("cart_velocity(tf)").unwrap().abs() < 1e-10);
    assert!(r.residual("cart_position(tf)").unwrap().abs() < 1e-10);
    // the integrated velocity agrees with the condition
    let v_end = p.cart(tf * (1.0 - 1e-12)).velocity;
    assert!(v_end.abs() < 1e-9, "{v_end}");
}

/// The worked check of the theory: d = 10, l = 10, tf = 6.
#[test]
fn paper_case_goes_from_tens_of_degrees_to_nothing() {
    let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(10.0, 6.0).unwrap());
    let linear = theta_deg(&paper(pendulum, mv), &pendulum, Formulation::Direct);
    assert!((linear - 54.3).abs() < 0.1, "{linear}");
    let p = ExactDesign::new(pendulum, mv).solve().unwrap();
    check_rest_to_rest(&p, 10.0);
    let direct = theta_deg(&p, &pendulum, Formulation::Direct);
    let deviation = theta_deg(&p, &pendulum, Formulation::Deviation);
    assert!(direct < 1e-6, "{direct}");
    assert!(deviation < 1e-9, "{deviation}");
    assert!(p.report().newton_iterations <= 10);
    assert_eq!(p.report().continuation_steps, 1);
    // odd about the middle: θ = τ³(1−τ)³ (a + bτ) with a + bτ ∝ 1 − 2τ
    let th = |t: f64| p.theta(t, 0);
    assert!((th(0.3) + th(0.7)).abs() < 1e-12);
}

/// A grid over the paper's Fig. 4/5 ranges, both orientations: wherever a solution is found
/// it is rest-to-rest on the exact model to Θ < 1e-6°.
#[test]
fn grid_of_the_paper_ranges() {
    let mut found = 0;
    let mut total = 0;
    for hanging in [false, true] {
        for d in [2.0, 6.0, 12.0] {
            for l in [10.0, 16.0, 20.0] {
                for wt in [3.0, 7.0, 12.0] {
                    let mut pendulum = Pendulum::new(l).unwrap();
                    if hanging {
                        pendulum = pendulum.with_orientation(Orientation::Hanging);
                    }
                    let mv = Move::new(d, wt / pendulum.omega()).unwrap();
                    total += 1;
                    match ExactDesign::new(pendulum, mv).solve() {
                        Ok(p) => {
                            found += 1;
                            check_rest_to_rest(&p, d);
                            let t = theta_deg(&p, &pendulum, Formulation::Deviation);
                            assert!(t < 1e-6, "hanging={hanging} d={d} l={l} wt={wt}: {t}");
                        }
                        Err(ExactError::NoSolution { d_reached, .. }) => {
                            // only the short hanging moves fold back
                            assert!(hanging && wt == 3.0, "d={d} l={l} wt={wt}");
                            assert!(d_reached > 0.0 && d_reached < d);
                        }
                        Err(e) => panic!("{e}"),
                    }
                }
            }
        }
    }
    assert!(found >= total - 5, "{found}/{total}");
}

/// The direct formulation (θ itself) at rtol 1e-12 also sees Θ < 1e-6° on the paper's ranges.
#[test]
fn direct_simulation_agrees() {
    for (d, l, wt) in [(12.0, 10.0, 12.0), (6.0, 16.0, 3.0), (2.0, 20.0, 7.0)] {
        let pendulum = Pendulum::new(l).unwrap();
        let mv = Move::new(d, wt / pendulum.omega()).unwrap();
        let p = ExactDesign::new(pendulum, mv).solve().unwrap();
        let t = theta_deg(&p, &pendulum, Formulation::Direct);
        assert!(t < 1e-6, "d={d} l={l} wt={wt}: {t}");
    }
}

/// The rest-to-rest moves of the PyTrajectory cart-pole example (l = 0.5 m), where the
/// paper's protocol lets the pendulum fall.
#[test]
fn pytrajectory_moves() {
    let pendulum = Pendulum::new(0.5).unwrap();
    for (d, tf) in [(1.0, 2.0), (0.5, 1.0), (2.0, 2.0)] {
        let mv = Move::new(d, tf).unwrap();
        let linear = simulate(&paper(pendulum, mv), &pendulum, Formulation::Direct);
        assert!(linear.fell() || linear.fictitious_angle_deg().unwrap_or(180.0) > 10.0);
        let p = ExactDesign::new(pendulum, mv).solve().unwrap();
        check_rest_to_rest(&p, d);
        let out = simulate(&p, &pendulum, Formulation::Direct);
        let t = out.fictitious_angle_deg().unwrap();
        assert!(t < 1e-6, "d={d} tf={tf}: {t}");
        assert!(out.theta_final.abs() < 1e-7 && out.theta_dot_final.abs() < 1e-7);
    }
}

/// (d, l, tf) → (k d, k l, √k tf) leaves θ(τ) unchanged.
#[test]
fn scaling_law() {
    let (d, l, tf, k) = (3.0, 8.0, 5.0, 2.5f64);
    let a = ExactDesign::new(Pendulum::new(l).unwrap(), Move::new(d, tf).unwrap())
        .solve()
        .unwrap();
    let b = ExactDesign::new(
        Pendulum::new(k * l).unwrap(),
        Move::new(k * d, k.sqrt() * tf).unwrap(),
    )
    .solve()
    .unwrap();
    for i in 0..=10 {
        let t = i as f64 / 10.0;
        assert!((a.theta(t, 0) - b.theta(t, 0)).abs() < 1e-12);
    }
}

/// The solution has converged in the number of quadrature nodes.
#[test]
fn converged_in_quadrature_nodes() {
    let (pendulum, mv) = (Pendulum::new(0.5).unwrap(), Move::new(2.0, 2.0).unwrap());
    let sols: Vec<_> = [32, 64, 160]
        .iter()
        .map(|&n| {
            ExactDesign::new(pendulum, mv)
                .quadrature_nodes(n)
                .solve()
                .unwrap()
        })
        .collect();
    for s in &sols[1..] {
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            assert!((s.theta(t, 0) - sols[0].theta(t, 0)).abs() < 1e-10);
        }
    }
}

/// The hanging move that folds back from the linear start: a typed error saying how far the
/// continuation got.
#[test]
fn stalled_continuation_is_an_error() {
    let pendulum = Pendulum::new(10.0)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let e = ExactDesign::new(pendulum, Move::new(5.0, 3.0).unwrap())
        .solve()
        .unwrap_err();
    match &e {
        ExactError::NoSolution {
            d_target,
            d_reached,
            continuation_steps,
            ..
        } => {
            assert_eq!(*d_target, 5.0);
            assert!(*d_reached > 1.0 && *d_reached < 5.0, "{d_reached}");
            assert!(*continuation_steps > 0);
        }
        e => panic!("{e}"),
    }
    assert!(e.to_string().contains("continuation reached d ="), "{e}");
}

/// An unmeetable `theta_max` is an error, with the largest d reached within it.
#[test]
fn unmeetable_theta_max_is_an_error() {
    let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(10.0, 6.0).unwrap());
    let e = ExactDesign::new(pendulum, mv)
        .theta_max_deg(5.0)
        .solve()
        .unwrap_err();
    match e {
        ExactError::NoSolution {
            d_reached,
            cause:
                Failure::ThetaMax {
                    limit_deg,
                    needed_deg,
                },
            ..
        } => {
            assert!(d_reached > 1.0 && d_reached < 10.0);
            assert!((limit_deg - 5.0).abs() < 1e-12 && needed_deg > 5.0);
            // that d is indeed solvable within the limit
            let p = ExactDesign::new(pendulum, Move::new(d_reached, 6.0).unwrap())
                .theta_max_deg(5.0)
                .solve()
                .unwrap();
            assert!(p.report().max_theta_deg <= 5.0);
        }
        e => panic!("{e}"),
    }
    // a limit that is met changes nothing
    let p = ExactDesign::new(pendulum, mv)
        .theta_max_deg(20.0)
        .solve()
        .unwrap();
    assert!(p.report().max_theta_deg < 20.0);
}

#[test]
fn cart_limits_are_checked() {
    let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
    let e = ExactDesign::new(pendulum, mv)
        .a_max(0.01)
        .solve()
        .unwrap_err();
    assert!(
        matches!(e, ExactError::LimitNotMet { name: "a_max", .. }),
        "{e}"
    );
    // the inverted pendulum must back up first (theory §4.7)
    let e = ExactDesign::new(pendulum, mv)
        .x_min(0.0)
        .solve()
        .unwrap_err();
    assert!(
        matches!(e, ExactError::LimitNotMet { name: "x_min", .. }),
        "{e}"
    );
    assert!(ExactDesign::new(pendulum, mv)
        .a_max(10.0)
        .x_min(-5.0)
        .x_max(7.0)
        .solve()
        .is_ok());
}

/// θ = Σ c_k τ^(k+3) (1 − τ)³: spare freedom, spent on the least acceleration energy.
struct Bump(usize);

impl Ansatz for Bump {
    fn name(&self) -> String {
        format!("bump:{}", self.0)
    }
    fn len(&self) -> usize {
        self.0
    }
    fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate().take(self.0) {
            *o = sta_core::bases::product_derivative(
                |j| sta_core::bases::monomial_derivative(k + 3, j, tau),
                |j| {
                    sta_core::bases::monomial_derivative(3, j, 1.0 - tau)
                        * if j % 2 == 1 { -1.0 } else { 1.0 }
                },
                order,
            );
        }
    }
}

#[test]
fn spare_freedom_lowers_the_acceleration_energy() {
    let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(6.0, 5.0).unwrap());
    let energy = |p: &ExactProtocol| {
        let rule = sta_core::quadrature::GaussLegendre::new(200);
        mv.tf() * rule.integrate(|t| p.acceleration(t * mv.tf()).powi(2))
    };
    let square = ExactDesign::new(pendulum, mv).solve().unwrap();
    let roomy = ExactDesign::new(pendulum, mv)
        .with_ansatz(Bump(5))
        .solve()
        .unwrap();
    assert_eq!(roomy.report().free_coefficients, 5);
    assert_eq!(roomy.report().objective.as_deref(), Some("accel-energy"));
    assert_eq!(roomy.report().identically_met.len(), 6);
    check_rest_to_rest(&roomy, 6.0);
    let (e0, e1) = (energy(&square), energy(&roomy));
    assert!(e1 < e0, "{e1} vs {e0}");
    assert!((roomy.report().objective_value.unwrap() - e1).abs() < 1e-8 * e1);
    assert!(theta_deg(&roomy, &pendulum, Formulation::Deviation) < 1e-6);
}

#[test]
fn names_and_json() {
    let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
    let p = ExactDesign::from_name("exact:poly:9", pendulum, mv)
        .unwrap()
        .solve()
        .unwrap();
    assert_eq!(p.label(), "exact:poly:9");
    assert_eq!(p.report().free_coefficients, 2);
    assert!(theta_deg(&p, &pendulum, Formulation::Deviation) < 1e-6);
    let json: serde_json::Value = serde_json::to_value(&p).unwrap();
    assert_eq!(json["design"], "exact");
    assert!(json["newton_iterations"].as_u64().unwrap() > 0);
    assert_eq!(json["continuation_steps"], 1);
    let names: Vec<&str> = json["report"]["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"theta'''(1)") && names.contains(&"cart_position(tf)"));
    assert!(ExactDesign::from_name("exact:nope", pendulum, mv).is_err());
    assert!(ExactDesign::from_name("exactly", pendulum, mv).is_err());
    assert!(ExactDesign::from_name("exact:", pendulum, mv).is_err());
    let shared: Arc<dyn Ansatz> = Arc::new(Polynomial::paper());
    let q = ExactDesign::new(pendulum, mv)
        .with_shared_ansatz(shared)
        .solve()
        .unwrap();
    assert_eq!(q.label(), "exact:poly7");
}

/// The cart trajectory is consistent: velocity is the derivative of position, acceleration of
/// velocity; at rest outside [0, tf].
#[test]
fn cart_trajectory_is_consistent() {
    let (pendulum, mv) = (Pendulum::new(0.5).unwrap(), Move::new(1.0, 2.0).unwrap());
    let p = ExactDesign::new(pendulum, mv).solve().unwrap();
    let h = 1e-5;
    for t in [0.3, 0.9, 1.4] {
        let (a, b, c) = (p.cart(t - h), p.cart(t), p.cart(t + h));
        assert!(((c.position - a.position) / (2.0 * h) - b.velocity).abs() < 1e-6);
        assert!(((c.velocity - a.velocity) / (2.0 * h) - b.acceleration).abs() < 1e-6);
        assert!(((c.acceleration - a.acceleration) / (2.0 * h) - b.jerk).abs() < 1e-4);
        assert_eq!(p.acceleration(t), b.acceleration);
    }
    assert_eq!(p.cart(-1.0), sta_core::CartState::default());
    assert!((p.cart(5.0).position - 1.0).abs() < 1e-12 && p.cart(5.0).velocity == 0.0);
    let s = p.sample(11);
    assert_eq!(s.len(), 11);
    assert!(s
        .iter()
        .all(|x| x.theta.is_finite() && x.cart.position.is_finite()));
}

/// The robust exact design against the exact design and the paper's protocol at a wrong
/// length: Θ at l(1 ± 1 %) drops by more than an order of magnitude.
#[test]
fn robust_exact_design() {
    for (l, d, tf) in [(10.0, 2.0, 6.0), (10.0, 10.0, 6.0)] {
        let (pendulum, mv) = (Pendulum::new(l).unwrap(), Move::new(d, tf).unwrap());
        let robust = ExactDesign::new(pendulum, mv).robust(true).solve().unwrap();
        let exact = ExactDesign::new(pendulum, mv).solve().unwrap();
        check_rest_to_rest(&robust, d);
        assert_eq!(robust.label(), "exact:poly:9 (robust)");
        assert_eq!(robust.report().free_coefficients, 4);
        assert!(theta_deg(&robust, &pendulum, Formulation::Deviation) < 1e-6);
        let s = robust.length_sensitivity();
        assert!(s[0].abs() < 1e-9 && s[1].abs() < 1e-9, "{s:?}");
        let s0 = exact.length_sensitivity();
        assert!(s0[0].abs() > 1e-3);
        for f in [0.99, 1.01] {
            let plant = pendulum.with_length(l * f).unwrap();
            let r = theta_deg(&robust, &plant, Formulation::Direct);
            let e = theta_deg(&exact, &plant, Formulation::Direct);
            let p = theta_deg(&paper(pendulum, mv), &plant, Formulation::Direct);
            assert!(
                r < e / 15.0 && r < p / 15.0,
                "l×{f}: robust {r} exact {e} paper {p}"
            );
        }
    }
}

/// The robust design's sensitivity (T5.4) agrees with a finite difference of simulations.
#[test]
fn sensitivity_matches_simulation() {
    let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(6.0, 5.0).unwrap());
    let p = ExactDesign::new(pendulum, mv).solve().unwrap();
    let s = p.length_sensitivity();
    let h = 1e-4;
    let plus = simulate(
        &p,
        &pendulum.with_length(10.0 + h).unwrap(),
        Formulation::Deviation,
    );
    let minus = simulate(
        &p,
        &pendulum.with_length(10.0 - h).unwrap(),
        Formulation::Deviation,
    );
    let fd = [
        (plus.theta_final - minus.theta_final) / (2.0 * h),
        (plus.theta_dot_final - minus.theta_dot_final) / (2.0 * h),
    ];
    for i in 0..2 {
        assert!((fd[i] - s[i]).abs() < 1e-5 * s[i].abs(), "{fd:?} vs {s:?}");
    }
}

/// The robust exact design of a short, fast hanging move (l = 0.0196 m, d = 0.01 m in 37 ms,
/// θ up to 42°, `exact:fourier:8`) met its length sensitivities only to 27 times their
/// tolerance on the finer quadrature rule (dθ'(tf)/dl = −3.8e-6 1/(m s)) and was returned as
/// robust: it now meets them to tolerance on the refined rule, or fails as numerical.
#[test]
fn a_robust_exact_design_meets_its_sensitivity_conditions_or_fails() {
    let (l, tf) = (0.019551400890923096, 0.037);
    let pendulum = Pendulum::new(l)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let d = ExactDesign::from_name("exact:fourier:8", pendulum, Move::new(0.01, tf).unwrap())
        .unwrap()
        .robust(true);
    match d.solve() {
        Ok(p) => {
            let residual = |name: &str| {
                p.report()
                    .conditions
                    .iter()
                    .find(|c| c.name == name)
                    .unwrap()
                    .residual
            };
            // the tolerances 1e-10 are on l·∂θ(tf)/∂l and l·tf·∂θ'(tf)/∂l (rad)
            assert!((l * residual("dtheta(tf)/dl")).abs() <= 1e-10);
            assert!((l * tf * residual("dtheta'(tf)/dl")).abs() <= 1e-10);
        }
        Err(e) => assert!(matches!(e, ExactError::Numerical(_)), "{e}"),
    }
}

/// A spent time budget stops the inversion's Newton iteration with what it reached.
#[test]
fn a_spent_time_budget_stops_the_exact_design() {
    let budget = sta_core::Deadline::after(1e-9).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1));
    let err = ExactDesign::new(Pendulum::new(10.0).unwrap(), Move::new(10.0, 6.0).unwrap())
        .deadline(budget)
        .solve()
        .unwrap_err();
    assert!(
        matches!(
            err,
            ExactError::NoSolution {
                cause: Failure::TimeBudget { .. },
                ..
            }
        ),
        "{err}"
    );
}
