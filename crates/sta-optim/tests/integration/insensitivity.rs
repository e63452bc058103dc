//! The residual bound over a parameter range (`docs/theory.md` §7.8, (T7.10)–(T7.12)) on the
//! linear model: at every sample the bound holds by an independent integration of the true
//! plant's linear model, the bound binds (the same design without it breaks it), and it costs
//! objective, never gains it.

use std::sync::Arc;

use proptest::prelude::*;
use sta_core::robust::linear_final_state;
use sta_core::{Chain, Move, Orientation, Pendulum, Plant};
use sta_optim::{
    linear_excitation_energy, DesignRequest, Insensitivity, Limits, OptimError, RangeSample,
};

/// Θ (degrees) of the linear model of `truth` under `motion`, from its own energy and range,
/// integrated by RK4 on the plant's linear equations.
fn linear_theta(motion: &sta_core::Protocol, truth: &dyn Plant) -> f64 {
    let e = linear_excitation_energy(motion, truth, 3000);
    (2.0 * (e / truth.excitation_range()).sqrt().min(1.0).asin()).to_degrees()
}

/// `n` samples of a common length factor over `[lo, hi]`.
fn length_samples(plant: &Arc<dyn Plant>, lo: f64, hi: f64, n: usize) -> Vec<RangeSample> {
    (0..n)
        .map(|i| {
            let ratio = lo + (hi - lo) * i as f64 / (n - 1) as f64;
            RangeSample {
                ratio,
                plant: plant.with_length_factor(ratio).unwrap(),
            }
        })
        .collect()
}

/// The largest residual over `[lo, hi]` at `n` evenly spaced factors.
fn worst(p: &sta_core::Protocol, plant: &Arc<dyn Plant>, lo: f64, hi: f64, n: usize) -> f64 {
    (0..n)
        .map(|i| {
            let r = lo + (hi - lo) * i as f64 / (n - 1) as f64;
            linear_theta(p, &*plant.with_length_factor(r).unwrap())
        })
        .fold(0.0, f64::max)
}

/// A hanging crane: without the bound its least-energy design leaves several times the bound
/// at ±10 % rope; with it, every sample meets the bound on an independent integration, and the
/// single pendulum's residual agrees with the closed form Θ ≈ √(θ² + θ'²/ω²) of (T7.11).
#[test]
fn a_crane_meets_the_bound_that_its_plain_design_breaks() {
    let plant: Arc<dyn Plant> = Arc::new(
        Pendulum::new(8.0)
            .unwrap()
            .with_orientation(Orientation::Hanging),
    );
    let mv = Move::new(4.0, 10.0).unwrap();
    let req = DesignRequest::shared(plant.clone(), mv, "bernstein:20")
        .with_limits(Limits::none().with_a_max(0.6));
    let plain = req.solve().unwrap();
    let plain_worst = worst(&plain.protocol, &plant, 0.9, 1.1, 21);
    let bound = 0.25 * plain_worst;
    let spec = Insensitivity::new("l", length_samples(&plant, 0.9, 1.1, 11), bound).unwrap();
    let sol = req.with_insensitivity(Some(spec)).solve().unwrap();
    let range = sol.report.range.as_ref().unwrap();
    assert!(range.linear_max_deg <= bound * (1.0 + 1e-3), "{range:?}");
    for s in &range.samples {
        let truth = plant.with_length_factor(s.ratio).unwrap();
        let rk4 = linear_theta(&sol.protocol, &*truth);
        assert!(
            rk4 <= bound * (1.0 + 1e-3),
            "ratio {}: {rk4} > {bound}",
            s.ratio
        );
        // the closed form of the single pendulum, from Duhamel's integral of its own
        let p = Pendulum::new(8.0 * s.ratio)
            .unwrap()
            .with_orientation(Orientation::Hanging);
        let (q, v) = linear_final_state(&sol.protocol, &p);
        let (th, thd) = (q / p.l(), v / p.l());
        let small = (th * th + thd * thd / p.omega2()).sqrt().to_degrees();
        assert!(
            (small - s.linear_deg.unwrap()).abs() <= 1e-3 * small.max(1e-9),
            "{small} vs {:?}",
            s.linear_deg
        );
    }
    // the a_max limit still holds, and the bound cost energy
    assert!(sol.report.peaks.peak_acceleration <= 0.6 * (1.0 + 1e-9));
    assert!(sol.report.objective_value.unwrap() >= plain.report.objective_value.unwrap());
}

/// A bound no design in the basis can meet is refused: never a design. Clarabel's
/// infeasibility certificate is checked before it is believed, and the check covers the
/// inequality rows only, so a certificate that rests on the residual's cones is "no solution
/// found" (exit 4, which proves nothing) rather than the certified input error (exit 2) it
/// would be on the rows alone.
#[test]
fn an_unreachable_bound_is_refused() {
    let plant: Arc<dyn Plant> = Arc::new(
        Pendulum::new(8.0)
            .unwrap()
            .with_orientation(Orientation::Hanging),
    );
    // a fast move: no basis of this size holds 1e-6° over ±40 %
    let mv = Move::new(4.0, 4.0).unwrap();
    let spec = Insensitivity::new("l", length_samples(&plant, 0.6, 1.4, 15), 1e-6).unwrap();
    let err = DesignRequest::shared(plant, mv, "bernstein:12")
        .with_insensitivity(Some(spec))
        .solve()
        .unwrap_err();
    let certified = matches!(err, OptimError::ResidualInfeasible { .. }) && err.is_input_error();
    let unverified = matches!(
        err,
        OptimError::NoSolution {
            failure: sta_optim::SolverFailure::UnverifiedCertificate,
            ..
        }
    ) && !err.is_input_error();
    assert!(certified || unverified, "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    /// Hanging pendulums (least energy or least peak) and double pendulums (least energy): the
    /// bound holds at every sample on the independent RK4, whatever fraction of the plain
    /// design's residual is asked.
    #[test]
    fn the_bound_holds_at_every_sample(
        l in 1.0f64..10.0,
        dl in 0.3f64..1.0,
        omega_tf in 12.0f64..24.0,
        fraction in 0.2f64..0.8,
        chain in any::<bool>(),
        peak in any::<bool>(),
    ) {
        let plant: Arc<dyn Plant> = if chain {
            Arc::new(Chain::new(vec![l, 0.5 * l], vec![1.0, 2.0]).unwrap()
                .with_orientation(Orientation::Hanging))
        } else {
            Arc::new(Pendulum::new(l).unwrap().with_orientation(Orientation::Hanging))
        };
        let omega = plant.flat().modes[0].omega();
        let mv = Move::new(dl * l, omega_tf / omega).unwrap();
        let mut req = DesignRequest::shared(plant.clone(), mv, "bernstein:28");
        if peak && !chain {
            req = req.with_objective(sta_optim::Objective::PeakAcceleration);
        }
        let plain = req.solve().unwrap();
        let bound = fraction * worst(&plain.protocol, &plant, 0.9, 1.1, 11);
        prop_assume!(bound > 1e-6);
        let spec = Insensitivity::new("l", length_samples(&plant, 0.9, 1.1, 11), bound).unwrap();
        let sol = req.with_insensitivity(Some(spec)).solve().unwrap();
        for s in &sol.report.range.as_ref().unwrap().samples {
            let rk4 = linear_theta(&sol.protocol, &*plant.with_length_factor(s.ratio).unwrap());
            prop_assert!(rk4 <= bound * (1.0 + 1e-3), "ratio {}: {} > {}", s.ratio, rk4, bound);
        }
    }
}
