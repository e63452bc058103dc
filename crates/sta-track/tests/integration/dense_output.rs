//! The closed-loop run's record and dense output against an independent classical RK4 of the
//! pendulum on the cart: a recorded run starts at the initial state and ends where the run ends,
//! max |θ| is read on the dense output between steps, and a fall is located between steps.

use std::sync::Arc;

use sta_core::{bases, Chain, LinearDesign, Move, Orientation, Pendulum, Plant, Protocol};
use sta_track::{simulate, OpenLoop, Tracking, Trial, TvlqrSettings};

use crate::track::{double_design, paper_design};

#[test]
fn a_recorded_run_starts_at_the_initial_state_and_ends_where_the_run_ends() {
    let (chain, design) = double_design();
    let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default()).unwrap();
    // continuous and sampled controllers record the same way
    for trial in [Trial::default(), Trial::default().rate_hz(200.0)] {
        let trial = trial.theta0_deg(vec![1.0, 0.0]).settle(1.0).record(true);
        let run = tracking.runs(&chain, &trial).unwrap().tracked;
        let (first, last) = (&run.samples[0], run.samples.last().unwrap());
        assert_eq!(first.t, 0.0);
        assert_eq!(first.x[..2], [0.0, 0.0]);
        assert!((first.x[2] - 1f64.to_radians()).abs() < 1e-15);
        assert_eq!(first.x[3..], [0.0, 0.0, 0.0]);
        assert!((last.t - run.t_end).abs() < 1e-9 && last.x == run.state_end);
        assert!(run.samples.windows(2).all(|w| w[0].t <= w[1].t));
        // at most (tf + settle)/400 apart
        let gap = run
            .samples
            .windows(2)
            .map(|w| w[1].t - w[0].t)
            .fold(0.0, f64::max);
        assert!(gap <= 3.0 / 400.0 * (1.0 + 1e-9), "{gap}");
    }
}

/// An independent integration of the open loop: classical RK4 with a fixed step `h` of the
/// cart plus `plant` under the design's x0''(t), calling `each(t, q)` at every step.
fn rk4_open_loop(
    plant: &dyn Plant,
    design: &Protocol,
    t_end: f64,
    h: f64,
    mut each: impl FnMut(f64, &[f64]) -> bool,
) {
    use sta_core::CartMotion;
    let n = plant.coordinates();
    let tf = design.duration();
    let u = |t: f64| {
        if t <= tf {
            design.acceleration(t)
        } else {
            0.0
        }
    };
    let f = |t: f64, y: &[f64]| -> Vec<f64> {
        let mut dy = vec![0.0; 2 * n];
        dy[..n].copy_from_slice(&y[n..]);
        let mut acc = vec![0.0; n];
        plant.acceleration(&y[..n], &y[n..], u(t), &mut acc);
        dy[n..].copy_from_slice(&acc);
        dy
    };
    let mut y = vec![0.0; 2 * n];
    let steps = (t_end / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        let axpy = |a: &[f64], s: f64, b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).map(|(x, d)| x + s * d).collect()
        };
        let k1 = f(t, &y);
        let k2 = f(t + h / 2.0, &axpy(&y, h / 2.0, &k1));
        let k3 = f(t + h / 2.0, &axpy(&y, h / 2.0, &k2));
        let k4 = f(t + h, &axpy(&y, h, &k3));
        for i in 0..2 * n {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if each(t + h, &y[..n]) {
            return;
        }
    }
}

/// max |θ| of the open loop is read between the integrator's steps: a hanging double
/// pendulum 4 % longer than designed for, against RK4 on a 0.1 ms grid.
#[test]
fn max_theta_is_read_on_the_dense_output() {
    let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let design = LinearDesign::new(
        chain.clone(),
        Move::new(1.0, 2.0).unwrap(),
        bases::from_name("poly:11").unwrap(),
    )
    .solve()
    .unwrap();
    let truth = chain.with_length_factor(1.04).unwrap();
    let run = simulate(
        &truth,
        &OpenLoop::new(Arc::new(design.clone())),
        2.0,
        1.0,
        &Trial::default().settle(1.0),
    )
    .unwrap();
    let mut max = 0.0f64;
    rk4_open_loop(&truth, &design, 3.0, 1e-4, |_, q| {
        max = q.iter().fold(max, |m, v| m.max(v.abs()));
        false
    });
    let reported = run.max_abs_theta;
    assert!(
        (reported - max).abs() < 1e-8 * max.max(1.0),
        "dense {reported} against RK4 {max}"
    );
    // the open loop's cart is the design's: at d to rounding
    assert!(
        (run.state_end[0] - 1.0).abs() < 1e-12,
        "{:?}",
        run.state_end
    );
    assert!(run.state_end[1].abs() < 1e-12);
}

/// The fall is located on the interpolated trajectory, not at the step past it; max |θ| stops
/// there (90°): an inverted double pendulum whose first link is 1 % longer than designed for.
#[test]
fn a_fall_is_located_between_steps() {
    let (_, design) = double_design();
    let truth = Chain::new(vec![1.01, 1.0], vec![1.0, 1.0]).unwrap();
    let run = simulate(
        &truth,
        &OpenLoop::new(Arc::new(design.clone())),
        2.0,
        0.05,
        &Trial::default().settle(4.0),
    )
    .unwrap();
    assert!(run.fell, "{run:?}");
    let mut fell = None;
    let mut prev = 0.0;
    let h = 4e-5;
    rk4_open_loop(&truth, &design, 6.0, h, |t, q| {
        let m = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if m >= std::f64::consts::FRAC_PI_2 {
            // linear between the two grid points around the crossing
            fell = Some(t - h * (m - std::f64::consts::FRAC_PI_2) / (m - prev));
            return true;
        }
        prev = m;
        false
    });
    let (reported, reference) = (run.fell_at.unwrap(), fell.unwrap());
    assert!(
        (reported - reference).abs() < 1e-6,
        "fell at {reported} s, RK4 {reference} s"
    );
    let max_deg = run.max_abs_theta.to_degrees();
    assert!((max_deg - 90.0).abs() < 1e-6, "{max_deg}");
    let q_end = run.state_end[2].abs().max(run.state_end[3].abs());
    assert!((q_end - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(12))]

    /// The drive clips: whatever the controller commands, continuous or sampled, the applied
    /// acceleration and the speed stay within the drive's limits, and a sampled command beyond
    /// them is reported as time in saturation.
    #[test]
    fn the_drive_applies_at_most_its_limits(
        a in 0.5f64..3.0,
        v in 0.3f64..2.0,
        rate in proptest::option::of(50.0f64..300.0),
        plant_l in 9.5f64..10.5,
    ) {
        let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
        let truth = Pendulum::new(plant_l).unwrap();
        let mut trial = Trial::default().a_max(a).v_max(v).settle(1.0);
        if let Some(hz) = rate {
            trial = trial.rate_hz(hz);
        }
        let runs = tracking.runs(&truth, &trial).unwrap();
        for run in [&runs.open_loop, &runs.tracked, &runs.lqr_only] {
            proptest::prop_assert!(run.peak_applied <= a * (1.0 + 1e-12), "{a}: {run:?}");
            proptest::prop_assert!(run.peak_speed <= v * (1.0 + 1e-6), "{v}: {}", run.peak_speed);
            // a sampled command is held as it was computed: beyond the limit, it is clipped
            if rate.is_some() && run.peak_command > a * (1.0 + 1e-9) {
                proptest::prop_assert!(run.saturated_time > 0.0, "{run:?}");
            }
        }
    }
}
