//! The observer of `docs/theory.md` §14.4 against a simulation of its own: the Kalman filter
//! fed by a separate RK4 of the linear pendulum (T1.2), the observed tracker beside the
//! full-state one on the exact plant, and the cost of noise over a seeded Monte Carlo.

use std::sync::Arc;

use sta_core::{bases, LinearDesign, Move, Pendulum, Protocol, STANDARD_GRAVITY};
use sta_track::{
    Controller, Measure, MonteCarlo, Observed, ObserverSettings, TrackOptions, Tracking, Trial,
    TvlqrSettings,
};

fn paper_design() -> Protocol {
    LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        bases::from_name("poly7").unwrap(),
    )
    .solve()
    .unwrap()
}

/// A standard normal deviate from a small xorshift stream (Box–Muller), not the crate's.
fn normal(state: &mut u64) -> f64 {
    let mut next = || {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        ((*state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let (a, b) = (next(), next());
    (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
}

/// The inverted pendulum's linear model (T1.2), `θ'' = (g/l) θ − u/l`, with the cart.
fn linear_rhs(l: f64, y: [f64; 4], u: f64) -> [f64; 4] {
    [y[1], u, y[3], STANDARD_GRAVITY / l * y[2] - u / l]
}

fn rk4(l: f64, y: [f64; 4], u: f64, h: f64) -> [f64; 4] {
    let add = |y: [f64; 4], k: [f64; 4], c: f64| std::array::from_fn(|i| y[i] + c * k[i]);
    let k1 = linear_rhs(l, y, u);
    let k2 = linear_rhs(l, add(y, k1, h / 2.0), u);
    let k3 = linear_rhs(l, add(y, k2, h / 2.0), u);
    let k4 = linear_rhs(l, add(y, k3, h), u);
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[test]
fn the_estimate_converges_on_the_linear_model() {
    let l = 10.0;
    let omega = (STANDARD_GRAVITY / l).sqrt();
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let (rate, noise) = (200.0, 0.05f64.to_radians());
    let trial = Trial::default().rate_hz(rate).noise_std(noise);
    let settings = ObserverSettings::default().initial_angle_std_deg(3.0);
    let observed = Observed::new(tracking.tracker(), &settings, &trial).unwrap();
    // the truth starts 3° off and at rest; the filter starts at the reference (rest, upright)
    let mut y = [0.0, 0.0, 3f64.to_radians(), 0.0];
    let error = |y: &[f64; 4], e: &[f64]| (y[2] - e[2]).abs() + (y[3] - e[3]).abs() / omega;
    let initial = error(&y, &[0.0; 4]);
    let (h, steps) = (1.0 / rate, (6.0 * rate) as usize);
    let mut stream = 7u64;
    let mut last = f64::NAN;
    for k in 0..=steps {
        let t = k as f64 * h;
        // the rates are not measured: NaN shows that the filter never reads them
        let z = [y[0], y[1], y[2] + noise * normal(&mut stream), f64::NAN];
        let u = observed.control(t, &z);
        assert!(u.is_finite(), "u = {u} at t = {t}");
        last = error(&y, &observed.estimate());

        for _ in 0..10 {
            y = rk4(l, y, u, h / 10.0);
        }
    }
    assert!(
        last < initial / 100.0,
        "error at tf {last} rad against {initial} at the start"
    );
    // the loop closed on the estimate brought the pole back towards upright
    assert!(y[2].abs() < 3f64.to_radians() / 5.0, "θ(tf) = {}", y[2]);
}

#[test]
fn observed_tracking_ends_near_the_full_state_one_at_small_noise() {
    let options = TrackOptions {
        measure: Measure::Angle,
        noise_deg: 0.001,
        rate: Some(500.0),
        settle: Some(4.0),
        ..TrackOptions::default()
    };
    let tracking = options.tracking(Arc::new(paper_design())).unwrap();
    let truth = Pendulum::new(10.5).unwrap();
    let trial = options.trial(&truth).theta0_deg(vec![1.0]);
    let c = tracking.compare(&truth, &trial).unwrap();
    let observed = c.observed.clone().expect("an observed run");
    let (full, seen) = (
        c.tracked.fictitious_angle_deg.unwrap(),
        observed.fictitious_angle_deg.unwrap(),
    );
    assert!(!observed.fell);
    assert!(
        (full - seen).abs() < 0.05 * full + 0.005,
        "Θ(tf) full state {full}°, observed {seen}°"
    );
    assert_eq!(c.reports().last().map(|r| r.0), Some("observed"));
}

#[test]
fn an_observer_needs_a_sampled_controller() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default())
        .unwrap()
        .with_observer(ObserverSettings::default());
    let e = tracking
        .compare(&Pendulum::new(10.0).unwrap(), &Trial::default())
        .unwrap_err();
    assert_eq!(e.verdict(), sta_core::Verdict::Input, "{e}");
    assert!(e.to_string().contains("rate"), "{e}");
}

#[test]
fn noise_makes_the_observed_tracker_worse_in_expectation() {
    let mean_settled = |noise_deg: f64| {
        let options = TrackOptions {
            measure: Measure::Angle,
            noise_deg,
            rate: Some(100.0),
            settle: Some(3.0),
            ..TrackOptions::default()
        };
        let tracking = options.tracking(Arc::new(paper_design())).unwrap();
        let plant = Pendulum::new(10.0).unwrap();
        let mc = MonteCarlo::default().runs(12).seed(3).theta0_std_deg(0.5);
        let runs = mc
            .comparisons(&tracking, &plant, &options.trial(&plant), &|_, _| {})
            .unwrap();
        let summary = mc.summarise(&runs);
        assert!(summary.success_rate.observed.is_some());
        runs.iter()
            .map(|c| c.observed.as_ref().unwrap().fictitious_angle_deg.unwrap())
            .sum::<f64>()
            / runs.len() as f64
    };
    let figures: Vec<f64> = [0.01, 0.1, 1.0].into_iter().map(mean_settled).collect();
    assert!(
        figures.windows(2).all(|w| w[0] < w[1]),
        "mean Θ(tf) at 0.01°, 0.1°, 1° of noise: {figures:?}"
    );
}
