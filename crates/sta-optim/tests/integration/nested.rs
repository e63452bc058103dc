//! Nested bases cannot disagree: `bernstein:N` contains `bernstein:M` for M ≤ N (degree
//! elevation), so wherever the smaller basis designs under limits, the larger one must not
//! return a certificate of infeasibility. Random limits and durations on the pendulum, and the
//! crane cases where a wrong certificate was once returned.

use proptest::prelude::*;
use sta_core::{Chain, Move, Orientation, Pendulum};
use sta_optim::{DesignRequest, Limits, OptimError};

/// The crane: hook 50 kg on 8 m, payload 2000 kg 3 m below.
fn crane() -> Chain {
    Chain::new(vec![8.0, 3.0], vec![50.0, 2000.0])
        .unwrap()
        .with_orientation(Orientation::Hanging)
}

#[test]
fn the_crane_is_not_certified_infeasible_where_a_smaller_basis_designs() {
    // bernstein:28 and :30 at 19.6 s, :32 at 20 s were once "provably infeasible" while :24
    // designed: the second mode's robustness integrals (ω tf ≈ 230) were wrong by 2e-2
    let limits = Limits::none().with_a_max(0.5).with_v_max(1.5);
    for tf in [19.0, 19.6, 20.0] {
        let mv = Move::new(20.0, tf).unwrap();
        let mut designed: Option<usize> = None;
        for n in [24usize, 26, 28, 30, 32] {
            let r = DesignRequest::new(crane(), mv, format!("bernstein:{n}"))
                .with_limits(limits)
                .with_robust(true)
                .solve();
            match &r {
                Ok(sol) => {
                    let p = &sol.report.peaks;
                    assert!(p.peak_acceleration <= 0.5 * (1.0 + 1e-6), "{n}: {p:?}");
                    assert!(p.peak_velocity <= 1.5 * (1.0 + 1e-6), "{n}: {p:?}");
                    designed.get_or_insert(n);
                }
                Err(e) => assert!(
                    designed.is_none() || !e.is_input_error(),
                    "bernstein:{n} at tf = {tf} certified infeasible where bernstein:{} \
                     designs: {e}",
                    designed.unwrap_or(0)
                ),
            }
        }
        // the shortest of these moves is reached by some size at 19.6 s and 20 s
        assert!(tf < 19.5 || designed.is_some(), "nothing designs at {tf}");
    }
}

#[test]
fn a_true_certificate_still_holds() {
    // no move of 2 m in 2 s has |x0''| ≤ 1 m/s² (the bang-bang bound is 2√2 s)
    for n in [16, 30] {
        let e = DesignRequest::new(
            Pendulum::new(10.0).unwrap(),
            Move::new(2.0, 2.0).unwrap(),
            format!("bernstein:{n}"),
        )
        .with_limits(Limits::none().with_a_max(1.0))
        .solve()
        .unwrap_err();
        assert!(
            matches!(e, OptimError::Infeasible { .. }),
            "bernstein:{n}: {e}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn feasibility_never_decreases_with_the_bernstein_size(
        l in 0.5f64..20.0,
        inverted: bool,
        d in 0.2f64..5.0,
        // tf around the bang-bang bound 2√(d/a), where the certificates are decided
        ratio in 1.0f64..2.5,
        a in 0.2f64..5.0,
        v in proptest::option::of(0.2f64..5.0),
        m in 8usize..16,
        extra in 1usize..12,
    ) {
        let mut p = Pendulum::new(l).unwrap();
        if !inverted {
            p = p.with_orientation(Orientation::Hanging);
        }
        let bound = 2.0 * (d / a).sqrt();
        let mv = Move::new(d, ratio * bound).unwrap();
        let mut limits = Limits::none().with_a_max(a);
        if let Some(v) = v {
            limits = limits.with_v_max(v);
        }
        let design = |n: usize| {
            DesignRequest::new(p, mv, format!("bernstein:{n}"))
                .with_limits(limits)
                .solve()
        };
        if design(m).is_ok() {
            if let Err(e) = design(m + extra) {
                prop_assert!(
                    !e.is_input_error(),
                    "bernstein:{} designs, bernstein:{} is certified infeasible: {}",
                    m, m + extra, e
                );
            }
        }
    }
}
