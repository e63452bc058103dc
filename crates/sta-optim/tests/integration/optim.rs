//! Optimised designs against independent computations: the LP beats every unique design in its
//! basis, limits hold on a fine grid measured through the protocol itself, robust designs are
//! insensitive to the length, infeasible limits are named.

use proptest::prelude::*;
use sta_core::{CartFigures, CoreError, Move, Orientation, Pendulum};
use sta_optim::{
    linear_final_state, DesignRequest, LimitKind, Limits, Objective, OptimError, OptimSettings,
};

fn fig3() -> (Pendulum, Move) {
    (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap())
}

/// Peaks measured on the protocol itself (not by the optimiser's own series): plain maxima
/// over 10⁴ interior midpoints and the one-sided limits at both ends (a jerk may step there).
fn measured(sol: &sta_optim::Solution) -> CartFigures {
    use sta_core::CartMotion;
    let p = &sol.protocol;
    let tf = p.duration();
    let n = 10_000;
    let mut times: Vec<f64> = (0..n).map(|i| tf * (i as f64 + 0.5) / n as f64).collect();
    times.push(tf * 1e-12);
    times.push(tf * (1.0 - 1e-12));
    let mut f = CartFigures {
        peak_velocity: 0.0,
        peak_acceleration: 0.0,
        peak_jerk: 0.0,
        min_position: 0.0,
        max_position: 0.0,
        final_position: p.cart(tf).position,
        final_velocity: p.cart(tf).velocity,
    };
    for t in times {
        let c = p.cart(t);
        f.peak_velocity = f.peak_velocity.max(c.velocity.abs());
        f.peak_acceleration = f.peak_acceleration.max(c.acceleration.abs());
        f.peak_jerk = f.peak_jerk.max(c.jerk.abs());
        f.min_position = f.min_position.min(c.position);
        f.max_position = f.max_position.max(c.position);
    }
    f
}

fn unique_peak(p: Pendulum, m: Move, name: &str) -> f64 {
    let sol = DesignRequest::new(p, m, name).solve().unwrap();
    assert!(sol.report.objective.is_none(), "{name} has no freedom");
    measured(&sol).peak_acceleration
}

#[test]
fn peak_lp_beats_every_unique_design_in_its_basis() {
    for orientation in [Orientation::Inverted, Orientation::Hanging] {
        let (p, m) = fig3();
        let p = p.with_orientation(orientation);
        let p7 = unique_peak(p, m, "poly7");
        let p9 = unique_peak(p, m, "poly:9");
        for n in [9, 12, 20] {
            let sol = DesignRequest::new(p, m, format!("bernstein:{n}"))
                .with_objective(Objective::PeakAcceleration)
                .solve()
                .unwrap();
            let lp = measured(&sol).peak_acceleration;
            assert!(
                lp <= p7 * (1.0 + 1e-6),
                "{orientation} N={n}: {lp} vs poly7 {p7}"
            );
            assert!(
                lp <= p9 * (1.0 + 1e-6),
                "{orientation} N={n}: {lp} vs poly:9 {p9}"
            );
            // the grid peak is below the true one, and close to it
            let grid = sol.report.grid_peak_acceleration.unwrap();
            let reported = sol.report.peaks.peak_acceleration;
            assert!(grid <= reported * (1.0 + 1e-7) && grid > reported * (1.0 - 1e-3));
            // and the optimiser's own measurement agrees with the direct one
            assert!((reported - lp).abs() < 1e-5 * lp, "{reported} vs {lp}");
        }
    }
}

#[test]
fn bernstein_7_reproduces_poly7() {
    let (p, m) = fig3();
    let b7 = DesignRequest::new(p, m, "bernstein:7").solve().unwrap();
    let p7 = DesignRequest::new(p, m, "poly7").solve().unwrap();
    use sta_core::CartMotion;
    for t in [0.5, 1.7, 3.0, 4.4, 5.9] {
        let (a, b) = (b7.protocol.cart(t), p7.protocol.cart(t));
        assert!((a.position - b.position).abs() < 1e-10);
        assert!((a.acceleration - b.acceleration).abs() < 1e-10);
    }
}

#[test]
fn accel_energy_with_an_inactive_limit_matches_the_closed_form() {
    let (p, m) = fig3();
    let free = DesignRequest::new(p, m, "bernstein:16").solve().unwrap();
    let limited = DesignRequest::new(p, m, "bernstein:16")
        .with_limits(Limits::none().with_v_max(100.0))
        .solve()
        .unwrap();
    assert!(free.report.solver.is_none() && limited.report.solver.is_some());
    let (e0, e1) = (
        free.report.objective_value.unwrap(),
        limited.report.objective_value.unwrap(),
    );
    assert!((e1 - e0).abs() < 1e-6 * e0, "{e0} vs {e1}");
}

#[test]
fn cutting_planes_reach_the_full_grid_optimum() {
    // the default solves from a coarse subset of the constraint grid and adds broken points;
    // its optimum must be the one of a single solve on the whole grid, to solver tolerance
    let (p, _) = fig3();
    let full = OptimSettings::builder()
        .coarse_start(false)
        .build()
        .unwrap();
    let cases = [
        (
            2.0,
            "bernstein:20",
            Some(Objective::PeakAcceleration),
            Limits::none(),
        ),
        (
            5.0,
            "bernstein:20",
            Some(Objective::PeakAcceleration),
            Limits::none(),
        ),
        (
            2.0,
            "bernstein:20",
            Some(Objective::PeakAcceleration),
            Limits::none().with_track(-0.26, 2.26),
        ),
        (
            5.0,
            "bernstein:16",
            Some(Objective::PeakAcceleration),
            Limits::none().with_v_max(3.2).with_j_max(60.0),
        ),
        (2.0, "bernstein:16", None, Limits::none().with_a_max(1.2)),
    ];
    for (d, basis, objective, limits) in cases {
        let m = Move::new(d, 6.0).unwrap();
        let mut req = DesignRequest::new(p, m, basis).with_limits(limits);
        if let Some(o) = objective {
            req = req.with_objective(o);
        }
        let coarse = req.solve().unwrap();
        let single = req.clone().with_settings(full).solve().unwrap();
        let (a, b) = (&coarse.report, &single.report);
        let (sa, sb) = (a.solver.as_ref().unwrap(), b.solver.as_ref().unwrap());
        assert!(
            sa.rows < sb.rows,
            "{basis} d = {d}: {} rows vs {}",
            sa.rows,
            sb.rows
        );
        let (va, vb) = (a.objective_value.unwrap(), b.objective_value.unwrap());
        assert!(
            (va - vb).abs() <= 1e-6 * vb,
            "{basis} d = {d} {limits:?}: {va} vs {vb}"
        );
        if let (Some(ga), Some(gb)) = (a.grid_peak_acceleration, b.grid_peak_acceleration) {
            assert!((ga - gb).abs() <= 1e-7 * gb, "grid peak {ga} vs {gb}");
        }
        check_limits(&coarse, &limits);
    }
}

fn check_limits(sol: &sta_optim::Solution, limits: &Limits) {
    let f = measured(sol);
    let tol = 1e-9;
    if let Some(v) = limits.v_max {
        assert!(
            f.peak_velocity <= v * (1.0 + tol),
            "v {} > {v}",
            f.peak_velocity
        );
    }
    if let Some(a) = limits.a_max {
        assert!(
            f.peak_acceleration <= a * (1.0 + tol),
            "a {} > {a}",
            f.peak_acceleration
        );
    }
    if let Some(j) = limits.j_max {
        assert!(f.peak_jerk <= j * (1.0 + tol), "j {} > {j}", f.peak_jerk);
    }
    if let Some(x) = limits.x_min {
        assert!(f.min_position >= x - tol, "x {} < {x}", f.min_position);
    }
    if let Some(x) = limits.x_max {
        assert!(f.max_position <= x + tol, "x {} > {x}", f.max_position);
    }
    if let Some(th) = limits.theta_max_deg {
        // the single pendulum's θ-max is |α| ≤ l sin θ_max (T4.6)
        let l = fig3().0.l();
        let amax = (0..=20_000)
            .map(|i| sol.protocol.output(i as f64 / 20_000.0, 0).abs())
            .fold(0.0, f64::max);
        assert!(amax <= l * th.to_radians().sin() * (1.0 + tol));
    }
    // the report lists as active only limits that are set
    for k in &sol.report.active_limits {
        assert!(limits.get(*k).is_some());
    }
}

#[test]
fn every_limit_holds_on_the_fine_grid() {
    let (p, m) = fig3();
    // the unconstrained least-energy design, for scales
    let base = measured(&DesignRequest::new(p, m, "bernstein:20").solve().unwrap());
    let cases = [
        Limits::none().with_v_max(0.9 * base.peak_velocity),
        Limits::none().with_a_max(0.8 * base.peak_acceleration),
        Limits::none().with_j_max(4.0),
        Limits::none().with_track(-0.26, 2.26),
        Limits::none().with_theta_max_deg(1.6),
        Limits::none()
            .with_v_max(1.3)
            .with_a_max(1.3)
            .with_j_max(12.0)
            .with_track(-0.32, 2.32)
            .with_theta_max_deg(2.5),
    ];
    for (i, limits) in cases.iter().enumerate() {
        for objective in [Objective::AccelerationEnergy, Objective::PeakAcceleration] {
            let sol = DesignRequest::new(p, m, "bernstein:20")
                .with_objective(objective)
                .with_limits(*limits)
                .solve()
                .unwrap_or_else(|e| panic!("case {i} {objective}: {e}"));
            check_limits(&sol, limits);
            if objective == Objective::AccelerationEnergy {
                // each case is tight for the least-energy design
                assert!(
                    !sol.report.active_limits.is_empty(),
                    "case {i}: a binding limit"
                );
            }
        }
    }
}

#[test]
fn track_from_zero_is_infeasible_inverted_and_feasible_hanging() {
    let (p, m) = fig3();
    for objective in [Objective::AccelerationEnergy, Objective::PeakAcceleration] {
        let err = DesignRequest::new(p, m, "bernstein:20")
            .with_objective(objective)
            .with_limits(Limits::none().with_x_min(0.0))
            .solve()
            .unwrap_err();
        match err {
            OptimError::Infeasible { limits, .. } => assert_eq!(limits, vec![LimitKind::XMin]),
            other => panic!("{other}"),
        }
        // and overshoot cannot be forbidden either
        let err = DesignRequest::new(p, m, "bernstein:20")
            .with_limits(Limits::none().with_x_max(2.0))
            .solve()
            .unwrap_err();
        assert!(
            matches!(err, OptimError::Infeasible { ref limits, .. } if limits == &[LimitKind::XMax])
        );
    }
    let hanging = p.with_orientation(Orientation::Hanging);
    let limits = Limits::none().with_track(0.0, 2.0);
    let sol = DesignRequest::new(hanging, m, "bernstein:20")
        .with_limits(limits)
        .solve()
        .unwrap();
    check_limits(&sol, &limits);
}

#[test]
fn conflicting_limits_are_named() {
    let (p, m) = fig3();
    // too slow for the time available: v_max alone
    let err = DesignRequest::new(p, m, "bernstein:20")
        .with_limits(Limits::none().with_v_max(0.3).with_j_max(100.0))
        .solve()
        .unwrap_err();
    match err {
        OptimError::Infeasible { limits, alone, .. } => {
            assert_eq!(limits, vec![LimitKind::VMax]);
            assert!(alone);
        }
        other => panic!("{other}"),
    }
    // a pair each feasible alone: a tight acceleration bound and a tight track
    let a = Limits::none().with_a_max(0.95);
    let x = Limits::none().with_track(-0.27, 2.27);
    for l in [a, x] {
        DesignRequest::new(p, m, "bernstein:20")
            .with_limits(l)
            .solve()
            .unwrap();
    }
    let both = Limits {
        x_min: x.x_min,
        x_max: x.x_max,
        ..a
    };
    match DesignRequest::new(p, m, "bernstein:20")
        .with_limits(both)
        .solve()
    {
        Err(OptimError::Infeasible {
            limits,
            alone,
            detail,
        }) => {
            assert!(!alone, "{detail}");
            assert!(limits.contains(&LimitKind::AMax), "{detail}");
        }
        Ok(sol) => check_limits(&sol, &both),
        Err(other) => panic!("{other}"),
    }
}

#[test]
fn unique_designs_are_checked_not_optimised() {
    let (p, m) = fig3();
    let ok = DesignRequest::new(p, m, "poly7")
        .with_limits(Limits::none().with_a_max(2.0))
        .solve()
        .unwrap();
    assert!(ok.report.objective.is_none() && ok.report.free == 0);
    let err = DesignRequest::new(p, m, "poly7")
        .with_limits(Limits::none().with_a_max(1.0))
        .solve()
        .unwrap_err();
    match err {
        OptimError::Infeasible { limits, detail, .. } => {
            assert_eq!(limits, vec![LimitKind::AMax]);
            assert!(detail.contains("bernstein:16"));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn robust_needs_room_and_names_a_basis_that_has_it() {
    let (p, m) = fig3();
    for name in ["poly7", "poly:9", "poly:11", "fourier:4", "fourier:5"] {
        let err = DesignRequest::new(p, m, name)
            .with_robust(true)
            .solve()
            .unwrap_err();
        match err {
            OptimError::Core(CoreError::NotEnoughFreedom { suggestion, .. }) => {
                let sol = DesignRequest::new(p, m, suggestion)
                    .with_robust(true)
                    .solve()
                    .unwrap();
                assert!(sol.report.robust);
            }
            other => panic!("{name}: {other}"),
        }
    }
}

/// |d q(tf)/dl| and |d q'(tf)/dl| of the linear model by central differences.
fn length_sensitivity(sol: &sta_optim::Solution, p: Pendulum) -> (f64, f64) {
    let h = 1e-4 * p.l();
    let plus = linear_final_state(&sol.protocol, &p.with_length(p.l() + h).unwrap());
    let minus = linear_final_state(&sol.protocol, &p.with_length(p.l() - h).unwrap());
    (
        ((plus.0 - minus.0) / (2.0 * h)).abs(),
        ((plus.1 - minus.1) / (2.0 * h)).abs(),
    )
}

#[test]
fn robust_designs_are_insensitive_to_the_length() {
    for orientation in [Orientation::Inverted, Orientation::Hanging] {
        let (p, m) = fig3();
        let p = p.with_orientation(orientation);
        for (name, objective) in [
            ("bernstein:16", Objective::AccelerationEnergy),
            ("bernstein:20", Objective::PeakAcceleration),
            ("fourier:12", Objective::AccelerationEnergy),
        ] {
            let plain = DesignRequest::new(p, m, name)
                .with_objective(objective)
                .solve()
                .unwrap();
            let robust = DesignRequest::new(p, m, name)
                .with_objective(objective)
                .with_robust(true)
                .solve()
                .unwrap();
            let (dq0, dv0) = length_sensitivity(&plain, p);
            let (dq, dv) = length_sensitivity(&robust, p);
            assert!(
                dq < 1e-5 * dq0 && dv < 1e-5 * dv0,
                "{orientation} {name}: {dq} {dv} vs {dq0} {dv0}"
            );
            // nominal: at rest at the end
            let (q, v) = linear_final_state(&robust.protocol, &p);
            assert!(q.abs() < 1e-9 && v.abs() < 1e-9, "{q} {v}");
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let (p, m) = fig3();
    let req = |l: Limits| {
        DesignRequest::new(p, m, "bernstein:12")
            .with_limits(l)
            .solve()
    };
    for l in [
        Limits::none().with_v_max(0.0),
        Limits::none().with_a_max(f64::NAN),
        Limits::none().with_track(1.0, -1.0),
        Limits::none().with_theta_max_deg(90.0),
    ] {
        match req(l) {
            Err(OptimError::InvalidInput { name, .. }) => {
                assert!(
                    ["v_max", "a_max", "x_min", "theta_max"].contains(&name),
                    "{name}"
                )
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        DesignRequest::new(p, m, "bernstein:3").solve(),
        Err(OptimError::Core(CoreError::InvalidAnsatz { .. }))
    ));
    assert!(OptimSettings::builder().fine_factor(5).build().is_err());
    assert!("energy".parse::<Objective>().is_err());
}

#[test]
fn snapshot_peak_accelerations() {
    // least peak |x0''| (m/s²) by basis size, Fig. 3 case; 6 significant digits
    let (p, m) = fig3();
    let mut lines = Vec::new();
    for n in [9, 12, 16, 20] {
        let sol = DesignRequest::new(p, m, format!("bernstein:{n}"))
            .with_objective(Objective::PeakAcceleration)
            .solve()
            .unwrap();
        lines.push(format!(
            "bernstein:{n} {:.5e}",
            sol.report.peaks.peak_acceleration
        ));
    }
    insta::assert_snapshot!(lines.join("\n"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn lp_peak_below_poly7_for_any_move(d in 0.5f64..8.0, l in 2.0f64..20.0, tf in 2.0f64..10.0, hanging in any::<bool>()) {
        let p = Pendulum::new(l).unwrap().with_orientation(if hanging { Orientation::Hanging } else { Orientation::Inverted });
        let m = Move::new(d, tf).unwrap();
        let p7 = unique_peak(p, m, "poly7");
        let sol = DesignRequest::new(p, m, "bernstein:12")
            .with_objective(Objective::PeakAcceleration)
            .solve()
            .unwrap();
        let lp = measured(&sol).peak_acceleration;
        prop_assert!(lp <= p7 * (1.0 + 1e-6), "{} vs {}", lp, p7);
        // conditions hold: at rest at d
        use sta_core::CartMotion;
        let end = sol.protocol.cart(tf * (1.0 - 1e-12));
        prop_assert!((end.position - d).abs() < 1e-8 * d.max(1.0));
    }

    #[test]
    fn velocity_limit_holds(frac in 0.75f64..1.0, d in 1.0f64..5.0) {
        let (p, _) = fig3();
        let m = Move::new(d, 6.0).unwrap();
        let base = measured(&DesignRequest::new(p, m, "bernstein:16").solve().unwrap());
        let limits = Limits::none().with_v_max(frac * base.peak_velocity);
        let sol = DesignRequest::new(p, m, "bernstein:16").with_limits(limits).solve().unwrap();
        check_limits(&sol, &limits);
    }
}
