//! Regression cases of the optimiser: each reproduces a reported failure and checks it against
//! a computation that does not go through the optimiser's own measurement.

use sta_core::{CartMotion, Move, Pendulum};
use sta_optim::{DesignRequest, Limits, Objective};

/// max |x0''| over 2·10⁵ interior midpoints and both ends, on the protocol itself.
fn peak_accel(p: &sta_core::Protocol) -> f64 {
    let tf = p.duration();
    let n = 200_000;
    (0..n)
        .map(|i| tf * (i as f64 + 0.5) / n as f64)
        .chain([tf * 1e-12, tf * (1.0 - 1e-12)])
        .map(|t| p.cart(t).acceleration.abs())
        .fold(0.0, f64::max)
}

#[test]
fn least_peak_acceleration_is_the_optimum_not_the_grid_optimum() {
    // the 500-point LP alone gave 0.5496847 m/s²; the optimum in the basis is 0.5490394
    let (p, m) = (
        Pendulum::new(5.212).unwrap(),
        Move::new(6.009, 9.08).unwrap(),
    );
    let sol = DesignRequest::new(p, m, "bernstein:20")
        .with_objective(Objective::PeakAcceleration)
        .solve()
        .unwrap();
    let truth = peak_accel(&sol.protocol);
    let lp = sol.report.grid_peak_acceleration.unwrap();
    // the LP on its grid is a relaxation: its value bounds the optimum in the basis from
    // below, the true peak from above; they must agree to 1e-5
    assert!(
        lp <= truth && truth <= lp * (1.0 + 1e-5),
        "{truth} vs LP {lp}"
    );
    assert!((truth - 0.5490394).abs() < 1e-5 * 0.5490394, "{truth}");
    // the optimiser reports the true peak as its objective
    let reported = sol.report.objective_value.unwrap();
    assert!(
        (reported - truth).abs() < 1e-8 * truth,
        "{reported} vs {truth}"
    );
}

#[test]
fn a_limit_missed_by_a_hair_is_tightened_not_given_up() {
    let (p, m) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
    for n in [20, 24, 30, 50] {
        let sol = DesignRequest::new(p, m, format!("bernstein:{n}"))
            .with_limits(Limits::none().with_a_max(1.0))
            .solve()
            .unwrap_or_else(|e| panic!("bernstein:{n}: {e}"));
        let a = peak_accel(&sol.protocol);
        assert!(a <= 1.0 + 1e-9, "bernstein:{n}: {a}");
    }
}

#[test]
fn solver_failures_are_sentences_and_infeasibility_is_told_apart() {
    use sta_optim::OptimError;
    let p = Pendulum::new(10.0).unwrap();
    let words = [
        "NumericalError",
        "InsufficientProgress",
        "MaxIterations",
        "AlmostSolved",
        "PrimalInfeasible",
        "DualInfeasible",
    ];
    for (d, tf, limits) in [
        (2.0, 6.0, Limits::none().with_a_max(1.0).with_j_max(3.0)),
        (2.0, 3.0, Limits::none().with_track(-0.3, 2.3)),
        (2.0, 3.0, Limits::none().with_v_max(0.8)),
        (5.0, 6.0, Limits::none().with_a_max(1.0)),
    ] {
        let m = Move::new(d, tf).unwrap();
        match DesignRequest::new(p, m, "bernstein:40")
            .with_limits(limits)
            .solve()
        {
            Ok(sol) => {
                if let Some(a) = limits.a_max {
                    assert!(peak_accel(&sol.protocol) <= a * (1.0 + 1e-9));
                }
            }
            Err(e) => {
                let s = e.to_string();
                assert!(!words.iter().any(|w| s.contains(w)), "{s}");
                assert!(!s.contains('\n'), "{s}");
                match e {
                    OptimError::Infeasible { .. } => assert!(e.is_input_error()),
                    OptimError::NoSolution { .. } => {
                        assert!(!e.is_input_error() && s.contains("proves nothing"), "{s}")
                    }
                    OptimError::LimitNotMet { .. } => assert!(!e.is_input_error()),
                    other => panic!("{other}"),
                }
            }
        }
    }
    // the optimisation loses accuracy on this nearly infeasible problem; the certificate of
    // its feasibility problem is believed only where it holds on the rows (bernstein:20), and
    // where it does not (bernstein:40, badly scaled) the answer is "no solution found"
    let err = DesignRequest::new(p, Move::new(5.0, 6.0).unwrap(), "bernstein:20")
        .with_limits(Limits::none().with_a_max(1.0))
        .solve()
        .unwrap_err();
    assert!(matches!(err, OptimError::Infeasible { .. }), "{err}");
    let err = DesignRequest::new(p, Move::new(5.0, 6.0).unwrap(), "bernstein:40")
        .with_limits(Limits::none().with_a_max(1.0))
        .solve()
        .unwrap_err();
    assert!(
        matches!(
            err,
            OptimError::Infeasible { .. } | OptimError::NoSolution { .. }
        ),
        "{err}"
    );
    // 0.8 m/s cannot carry 2 m in 3 s: a proof, not a failure
    let err = DesignRequest::new(p, Move::new(2.0, 3.0).unwrap(), "bernstein:20")
        .with_limits(Limits::none().with_v_max(0.8))
        .solve()
        .unwrap_err();
    assert!(matches!(err, OptimError::Infeasible { .. }) && err.is_input_error());
    assert!(err.to_string().contains("v_max = 0.8 m/s"), "{err}");
}
