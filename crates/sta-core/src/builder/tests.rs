//! Tests of the boundary-condition builder: the condition number against the SVD, conditions met
//! identically or inconsistent, the conditions a conflict depends on, and spare freedom going to
//! the objective.

use super::*;
use crate::bases::Polynomial;
use crate::condition::Weight;
use crate::design::LinearDesign;
use crate::{Move, Pendulum};

/// sin(kπτ), k = 1..n: meets α = α'' = 0 at both ends by itself.
struct Sines(usize);
impl Ansatz for Sines {
    fn name(&self) -> String {
        "sines".into()
    }
    fn len(&self) -> usize {
        self.0
    }
    fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            let w = (k + 1) as f64 * std::f64::consts::PI;
            let phase = order as f64 * std::f64::consts::FRAC_PI_2;
            *o = w.powi(order as i32) * (w * tau + phase).sin();
        }
    }
}

#[test]
fn condition_number_of_a_unique_design_matches_the_svd() {
    for n in [7, 9, 11, 15] {
        let p = Pendulum::new(10.0).unwrap();
        let design =
            LinearDesign::new(p, Move::new(2.0, 6.0).unwrap(), Polynomial::new(n).unwrap());
        let sys = design.system();
        let red = sys.reduce().unwrap();
        let mut scaled = sys.matrix().clone();
        for i in 0..scaled.nrows() {
            let norm = scaled.row(i).norm();
            scaled.row_mut(i).scale_mut(1.0 / norm);
        }
        let sv = scaled.singular_values();
        let svd_kappa = sv.max() / sv.min();
        assert!(
            ((red.condition_number - svd_kappa) / svd_kappa).abs() < 1e-5,
            "poly:{n}: {} vs {svd_kappa}",
            red.condition_number
        );
    }
}

#[test]
fn detects_conditions_met_identically() {
    let conds = Condition::vanishing_at_ends(0..3);
    let sys = LinearSystem::assemble(&Sines(6), &conds);
    let red = sys.reduce().unwrap();
    let met: Vec<&str> = red
        .identically_met
        .iter()
        .map(|&i| sys.names()[i].as_str())
        .collect();
    assert_eq!(met, ["alpha(0)", "alpha''(0)", "alpha(1)", "alpha''(1)"]);
    assert_eq!(red.rank(), 2);
}

#[test]
fn a_vanishing_row_with_a_target_is_inconsistent() {
    let conds = vec![Condition::point("alpha(0)=1", 0.0, 0, 1.0)];
    let sys = LinearSystem::assemble(&Sines(3), &conds);
    let red = sys.reduce().unwrap();
    let err = red.check_dropped(&sys, &red.particular).unwrap_err();
    assert!(
        matches!(err, CoreError::InconsistentConditions { ref condition, .. } if condition == "alpha(0)=1")
    );
}

#[test]
fn names_the_conditions_a_conflicting_one_depends_on() {
    let mut conds = Condition::vanishing_at_ends(0..1);
    // α(0) = 0 twice, once with another target
    conds.push(Condition::point("alpha(0) again", 0.0, 0, 1.0));
    let sys = LinearSystem::assemble(&Polynomial::paper(), &conds);
    let red = sys.reduce().unwrap();
    assert_eq!(red.redundant, vec![2]);
    match red.check_dropped(&sys, &red.particular) {
        Err(CoreError::InconsistentConditions {
            condition,
            conflicts_with,
            ..
        }) => {
            assert_eq!(condition, "alpha(0) again");
            assert_eq!(conflicts_with, vec!["alpha(0)".to_string()]);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_unique_design_asked_for_more_names_a_roomy_basis() {
    let p = Pendulum::new(10.0).unwrap();
    let err = LinearDesign::new(p, Move::new(2.0, 6.0).unwrap(), Polynomial::paper())
        .with_condition(Condition::integral(
            "robust_sinh",
            Weight::Sinh(5.9),
            0,
            0.0,
        ))
        .solve()
        .unwrap_err();
    assert!(matches!(err, CoreError::NotEnoughFreedom { .. }), "{err}");
    assert!(err.to_string().contains("bernstein"), "{err}");
}

#[test]
fn spare_freedom_goes_to_the_objective() {
    // poly:9's basis without its extra conditions: 10 coefficients, 8 conditions
    struct Monomials9;
    impl Ansatz for Monomials9 {
        fn name(&self) -> String {
            "monomials9".into()
        }
        fn len(&self) -> usize {
            10
        }
        fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
            Polynomial::new(9).unwrap().basis(tau, order, out)
        }
    }
    let p = Pendulum::new(10.0).unwrap();
    let mv = Move::new(2.0, 6.0).unwrap();
    let free = LinearDesign::new(p, mv, Monomials9).solve().unwrap();
    assert_eq!(free.report().rank, 8);
    assert_eq!(free.report().objective.as_deref(), Some("accel-energy"));
    let paper = LinearDesign::new(p, mv, Polynomial::paper())
        .solve()
        .unwrap();
    // poly7 lies in the larger family, so the optimum is no worse
    let q = crate::objective::gram(
        paper.kinematics(),
        &Polynomial::paper(),
        crate::CartQuantity::Acceleration,
    );
    let c7 = nalgebra::DVector::from_column_slice(paper.coefficients());
    let e7 = c7.dot(&(&q * &c7));
    assert!(free.report().objective_value.unwrap() <= e7 * (1.0 + 1e-9));
}
