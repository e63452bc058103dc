//! A shaped load path under the trolley's limits and at least peak acceleration
//! (`docs/theory.md` §11.1, (T11.24)–(T11.26)), checked by computations of this test's own: the
//! trolley `x0 = x_L + l x_L''/(g − l'')` (T11.4) evaluated at 1 kHz from the load path written
//! out (`d·a1` plus the ansatz's part) and the rope written out (T11.8), its velocity and
//! acceleration by central differences; the rest conditions (T11.5) on the path; and a
//! classical RK4 of the linear model (T11.2).

use std::sync::Arc;

use sta_core::{HoistMove, HoistProfile, Move};
use sta_design::hoist::{design_hoist, shape_load_path, HoistDesigned, HoistPath};
use sta_optim::{LimitKind, Limits, Objective, OptimError, OptimReport};

use crate::hoist_path::ISSUE;
use crate::hoist_reference::{a1, rk4, rope, rope_acceleration, spec, G};

const BASIS: &str = "bernstein:16";

/// The design of the issue's move in `bernstein:16` at `objective` under `limits`.
fn shaped(limits: Limits, objective: Objective) -> Result<HoistDesigned, String> {
    let (l0, l1, d, tf) = ISSUE;
    design_hoist(
        Move::new(d, tf).unwrap(),
        &spec(l0, l1, tf),
        G,
        &HoistPath::from_name(Some(BASIS)).unwrap(),
        limits,
        objective,
    )
    .map_err(|e| {
        assert_eq!(e.exit_code(), 2, "{e}");
        e.to_string()
    })
}

/// The optimiser's own design and report, for the LP's bound.
fn shaped_with_report(limits: Limits, objective: Objective) -> (HoistMove, OptimReport) {
    let (l0, l1, d, tf) = ISSUE;
    let rope = HoistProfile::new(l0, l1, 0.0, tf).unwrap();
    let linear = HoistMove::new(Move::new(d, tf).unwrap(), rope, G).unwrap();
    let ansatz = Arc::from(sta_core::bases::from_name(BASIS).unwrap());
    shape_load_path(linear, ansatz, limits, objective).unwrap()
}

/// The path's coefficients in the basis.
fn coefficients(designed: &HoistDesigned) -> (Arc<dyn sta_core::Ansatz>, Vec<f64>) {
    let HoistDesigned::Linear(m) = designed else {
        panic!("a linear design")
    };
    let (a, c) = m.shape().expect("a shaped path");
    (a.clone(), c.to_vec())
}

/// The trolley and the angle at 1 kHz by this test's own evaluation of (T11.4) and (T11.3):
/// `(x0, θ)` at `t_i = i ms`.
fn trolley(designed: &HoistDesigned) -> (Vec<f64>, Vec<f64>) {
    let (l0, l1, d, tf) = ISSUE;
    let (ansatz, c) = coefficients(designed);
    let n = (tf * 1000.0).round() as usize;
    let (mut x0, mut theta) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
    for i in 0..=n {
        let t = tf * i as f64 / n as f64;
        let tau = t / tf;
        let base = a1(d, tau);
        let xl = base[0] + ansatz.eval(&c, tau, 0);
        let xl2 = (base[2] + ansatz.eval(&c, tau, 2)) / (tf * tf);
        let (l, _) = rope(l0, l1, tf, t);
        let w = G - rope_acceleration(l0, l1, tf, t);
        x0.push(xl + l * xl2 / w);
        theta.push(-xl2 / w);
    }
    (x0, theta)
}

/// `(max |x0'|, max |x0''|)` of samples 1 ms apart, by central differences over `k` and `2k`
/// samples combined by Richardson's rule (fourth order): the samples carry rounding of about
/// 1e-13 m, which one-sample second differences would amplify to 1e-6 m/s².
fn peaks(x0: &[f64]) -> (f64, f64) {
    let h = 1e-3;
    let first = |i: usize, k: usize| (x0[i + k] - x0[i - k]) / (2.0 * k as f64 * h);
    let second = |i: usize, k: usize| {
        (x0[i + k] - 2.0 * x0[i] + x0[i - k]) / ((k as f64 * h) * (k as f64 * h))
    };
    let (mut v, mut a) = (0.0f64, 0.0f64);
    let k = 5;
    for i in 2 * k..x0.len() - 2 * k {
        v = v.max(((4.0 * first(i, 1) - first(i, 2)) / 3.0).abs());
        a = a.max(((4.0 * second(i, k) - second(i, 2 * k)) / 3.0).abs());
    }
    (v, a)
}

/// The ten rest conditions (T11.5) on the path as this test writes it, and the linear model at
/// rest at tf by this test's RK4.
fn assert_rest(designed: &HoistDesigned, what: &str) {
    let (l0, l1, d, _) = ISSUE;
    let (ansatz, c) = coefficients(designed);
    for (tau, target) in [(0.0, 0.0), (1.0, d)] {
        let base = a1(d, tau);
        for (k, b) in base.iter().enumerate() {
            let x = b + ansatz.eval(&c, tau, k);
            let want = if k == 0 { target } else { 0.0 };
            assert!(
                (x - want).abs() < 1e-11 * d,
                "{what}: x_L^({k})({tau}) = {x}"
            );
        }
    }
    let y = rk4(designed.motion(), l0, l1, false, 40_000);
    assert!(y[2].abs() < 1e-11 && y[3].abs() < 1e-11, "{what}: {y:?}");
    assert!(
        (y[0] - d).abs() < 1e-9 && y[1].abs() < 1e-10,
        "{what}: {y:?}"
    );
}

/// The differences of [`peaks`] are good to this (m/s, m/s²) on these smooth moves.
const FD: f64 = 1e-7;

#[test]
fn limits_the_energy_design_breaks_are_met_by_the_constrained_design() {
    let free = shaped(Limits::none(), Objective::AccelerationEnergy).unwrap();
    let (x0, theta) = trolley(&free);
    let (v_free, a_free) = peaks(&x0);
    let th_free = theta.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let (_, _, d, _) = ISSUE;
    let cases = [
        ("a_max", Limits::none().with_a_max(0.9 * a_free)),
        ("v_max", Limits::none().with_v_max(0.99 * v_free)),
        (
            "theta_max",
            Limits::none().with_theta_max_deg(0.9 * th_free.to_degrees()),
        ),
        (
            "a_max and v_max",
            Limits::none()
                .with_a_max(0.95 * a_free)
                .with_v_max(0.995 * v_free)
                .with_x_min(0.0)
                .with_x_max(d),
        ),
    ];
    for (what, limits) in cases {
        let met = shaped(limits, Objective::AccelerationEnergy).unwrap();
        let (x0, theta) = trolley(&met);
        let (v, a) = peaks(&x0);
        if let Some(a_max) = limits.a_max {
            assert!(a <= a_max + FD, "{what}: peak |x0''| {a} > {a_max}");
        }
        if let Some(v_max) = limits.v_max {
            assert!(v <= v_max + FD, "{what}: peak |x0'| {v} > {v_max}");
        }
        if let Some(deg) = limits.theta_max_deg {
            let th = theta.iter().fold(0.0f64, |m, t| m.max(t.abs()));
            assert!(th <= deg.to_radians().sin() + 1e-12, "{what}: {th}");
        }
        let lo = x0.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = x0.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if limits.x_min.is_some() {
            assert!(lo >= -1e-9 && hi <= d + 1e-9, "{what}: [{lo}, {hi}]");
        }
        assert_rest(&met, what);
    }
}

#[test]
fn least_peak_acceleration_is_no_higher_than_least_energy_and_meets_the_lp_bound() {
    let free = shaped(Limits::none(), Objective::AccelerationEnergy).unwrap();
    let (_, a_free) = peaks(&trolley(&free).0);
    let peak = shaped(Limits::none(), Objective::PeakAcceleration).unwrap();
    let (_, a_peak) = peaks(&trolley(&peak).0);
    assert!(a_peak <= a_free + FD, "{a_peak} > {a_free}");
    assert!(
        a_peak < 0.99 * a_free,
        "room to lower it: {a_peak} vs {a_free}"
    );
    assert_rest(&peak, "peak-accel");
    // the grid LP is a relaxation: its bound is below the true peak, which the exchange
    // brings within the peak tolerance (1e-5) of it
    let (_, report) = shaped_with_report(Limits::none(), Objective::PeakAcceleration);
    let lp = report.grid_peak_acceleration.expect("the LP's bound");
    assert!(lp <= a_peak + FD, "{lp} > {a_peak}");
    assert!(
        a_peak <= lp * (1.0 + 1e-5) + FD,
        "{a_peak} vs the LP's {lp}"
    );
    assert_eq!(report.objective.as_deref(), Some("peak-accel"));
    // and under a limit on the velocity too
    let v_max = 0.99 * peaks(&trolley(&peak).0).0;
    let both = shaped(
        Limits::none().with_v_max(v_max),
        Objective::PeakAcceleration,
    )
    .unwrap();
    let (v, a) = peaks(&trolley(&both).0);
    assert!(v <= v_max + FD && a >= a_peak - FD, "{v} {a}");
}

#[test]
fn limits_no_path_meets_are_infeasible_and_named() {
    let (_, report) = shaped_with_report(Limits::none(), Objective::PeakAcceleration);
    let lp = report.grid_peak_acceleration.unwrap();
    // below the least peak the basis allows: no path meets it
    let e = shaped(
        Limits::none().with_a_max(0.9 * lp),
        Objective::AccelerationEnergy,
    )
    .unwrap_err();
    assert!(e.contains("infeasible") && e.contains("a_max"), "{e}");
    let (l0, l1, d, tf) = ISSUE;
    let rope = HoistProfile::new(l0, l1, 0.0, tf).unwrap();
    let linear = HoistMove::new(Move::new(d, tf).unwrap(), rope, G).unwrap();
    let ansatz = Arc::from(sta_core::bases::from_name(BASIS).unwrap());
    let err = shape_load_path(
        linear,
        ansatz,
        Limits::none().with_a_max(0.9 * lp),
        Objective::PeakAcceleration,
    )
    .unwrap_err();
    let sta_design::hoist::HoistDesignError::Optim(OptimError::Infeasible { limits, .. }) = &err
    else {
        panic!("{err}")
    };
    assert_eq!(limits, &vec![LimitKind::AMax]);
}

#[test]
fn the_unique_path_checks_and_suggests_a_basis() {
    let (l0, l1, d, tf) = ISSUE;
    let unique = |limits: Limits, objective: Objective| {
        design_hoist(
            Move::new(d, tf).unwrap(),
            &spec(l0, l1, tf),
            G,
            &HoistPath::Unique,
            limits,
            objective,
        )
    };
    let e = unique(
        Limits::none().with_a_max(0.01),
        Objective::AccelerationEnergy,
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("--a-max") && text.contains("--ansatz bernstein:16"),
        "{text}"
    );
    assert_eq!(e.exit_code(), 2);
    for (limits, objective, name) in [
        (Limits::none(), Objective::PeakAcceleration, "peak-accel"),
        (
            Limits::none().with_theta_max_deg(5.0),
            Objective::AccelerationEnergy,
            "--theta-max",
        ),
    ] {
        let e = unique(limits, objective).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
    // no cart mass: force-energy has no meaning for the shaped path either
    let e = shaped(Limits::none(), Objective::ForceEnergy).unwrap_err();
    assert!(e.contains("force-energy"), "{e}");
}
