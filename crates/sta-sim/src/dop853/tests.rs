//! The stepper against closed forms, Hairer's reference behaviour and the upstream crate.

use super::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn rows_of_a_sum_to_c_and_c12_is_one() {
    for (i, row) in A.iter().enumerate() {
        let s: f64 = row.iter().sum();
        assert!(close(s, C[i], 1e-14), "row {}: {s} vs c = {}", i + 1, C[i]);
    }
    assert_eq!(C[11], 1.0);
}

#[test]
fn weights_satisfy_the_order_conditions() {
    let sum = |w: &[f64; 12], g: &dyn Fn(usize) -> f64| (0..12).map(|i| w[i] * g(i)).sum();
    // quadrature conditions up to order 8: Σ b c^(q−1) = 1/q
    for q in 1..=8 {
        let s: f64 = sum(&B, &|i| C[i].powi(q - 1));
        assert!(close(s, 1.0 / q as f64, 1e-13), "order {q}: {s}");
    }
    // some tree conditions: Σ b_i a_ij c_j^m and Σ b_i c_i a_ij c_j
    let ac = |m: i32| -> [f64; 12] {
        let mut v = [0.0; 12];
        for (i, row) in A.iter().enumerate() {
            v[i] = (0..12).map(|j| row[j] * C[j].powi(m)).sum();
        }
        v
    };
    for m in 1..=6 {
        let v = ac(m);
        let s: f64 = sum(&B, &|i| v[i]);
        let want = 1.0 / ((m + 1) * (m + 2)) as f64;
        assert!(close(s, want, 1e-13), "Σ b a c^{m}: {s} vs {want}");
    }
    let v = ac(1);
    let s: f64 = sum(&B, &|i| C[i] * v[i]);
    assert!(close(s, 1.0 / 8.0, 1e-13));
    // Σ b_i a_ij a_jk c_k = 1/24
    let mut aac = [0.0; 12];
    for (i, row) in A.iter().enumerate() {
        aac[i] = (0..12).map(|j| row[j] * v[j]).sum();
    }
    let s: f64 = sum(&B, &|i| aac[i]);
    assert!(close(s, 1.0 / 24.0, 1e-13));
    // the 5th-order solution b − e satisfies the quadrature conditions to order 5
    for q in 1..=5 {
        let s: f64 = sum(&E5, &|i| C[i].powi(q - 1));
        assert!(s.abs() < 1e-13, "embedded order {q}: {s}");
    }
    // the 3rd-order weights sit on c = 0, c₉, 1
    let c3 = [C[0], C[8], C[11]];
    for q in 1..=3 {
        let s: f64 = (0..3).map(|i| BHH[i] * c3[i].powi(q - 1)).sum();
        assert!(close(s, 1.0 / q as f64, 1e-14), "3rd order {q}: {s}");
    }
}

#[test]
fn harmonic_oscillator_over_ten_periods() {
    let tf = 20.0 * std::f64::consts::PI;
    for (rtol, atol) in [(1e-6, 1e-8), (1e-9, 1e-11), (1e-12, 1e-14)] {
        let s = Settings {
            rtol,
            atol,
            h_max: tf,
            max_steps: 100_000,
            growth: 0.0,
        };
        let (mut end, mut t_end, mut max_err) = ([0.0; 2], 0.0, 0.0f64);
        let counts = integrate(
            |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
            0.0,
            tf,
            [1.0, 0.0],
            &s,
            |t, y, dy| {
                max_err = max_err.max((y[0] - t.cos()).abs());
                assert_eq!(dy[1], -y[0]);
                (end, t_end) = (*y, t);
                false
            },
        )
        .unwrap();
        assert!((t_end - tf).abs() < 1e-12);
        // global error: a modest multiple of the tolerance after 10 periods
        assert!(max_err < 100.0 * rtol, "rtol {rtol}: {max_err}");
        assert!((end[0] - 1.0).abs() < 100.0 * rtol && end[1].abs() < 100.0 * rtol);
        // rejections before the first accepted step are evaluated but not counted
        let counted = 2 + 12 * counts.accepted + 11 * counts.rejected;
        assert!(counts.evaluations >= counted && (counts.evaluations - counted) % 11 == 0);
    }
}

#[test]
fn time_dependent_right_hand_side() {
    // the case the ode_solvers tableau gets wrong: y' = 3 cos 3t, y(5) = sin 15
    let s = Settings {
        rtol: 1e-12,
        atol: 1e-14,
        h_max: 5.0,
        max_steps: 100_000,
        growth: 0.0,
    };
    let mut end = 0.0;
    integrate(
        |t, _y: &[f64; 2], dy: &mut [f64; 2]| *dy = [3.0 * (3.0 * t).cos(), 0.0],
        0.0,
        5.0,
        [0.0, 0.0],
        &s,
        |_t, y, _dy| {
            end = y[0];
            false
        },
    )
    .unwrap();
    assert!((end - 15.0f64.sin()).abs() < 1e-10, "{end}");
}

#[test]
fn budget_and_stop() {
    let s = Settings {
        rtol: 1e-12,
        atol: 1e-14,
        h_max: 100.0,
        max_steps: 5,
        growth: 0.0,
    };
    let r = integrate(
        |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
        0.0,
        100.0,
        [1.0, 0.0],
        &s,
        |_, _, _| false,
    );
    assert!(
        matches!(r, Err(Failure::TooManySteps { steps: 5, .. })),
        "{r:?}"
    );
    let s = Settings {
        max_steps: 1000,
        growth: 0.0,
        ..s
    };
    let mut calls = 0;
    let c = integrate(
        |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
        0.0,
        100.0,
        [1.0, 0.0],
        &s,
        |_, _, _| {
            calls += 1;
            calls == 3
        },
    )
    .unwrap();
    assert_eq!((calls, c.accepted), (3, 3));
}

#[test]
fn vec_state_takes_the_same_steps_as_the_array() {
    // a pendulum-like system with time dependence, as [f64; 4] and as Vec<f64>
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = -9.81 * y[0].sin() + (2.0 * t).cos();
        dy[3] = -4.0 * y[1] + 0.1 * y[0];
    };
    let s = Settings {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: 5.0,
        max_steps: 100_000,
        growth: 0.0,
    };
    let y0 = [0.3, -0.2, 0.0, 1.0];
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let ca = integrate(
        |t, y: &[f64; 4], dy: &mut [f64; 4]| rhs(t, y, dy),
        0.0,
        5.0,
        y0,
        &s,
        |t, y, _| {
            a.push((t, *y));
            false
        },
    )
    .unwrap();
    let cb = integrate(
        |t, y: &Vec<f64>, dy: &mut Vec<f64>| rhs(t, y, dy),
        0.0,
        5.0,
        y0.to_vec(),
        &s,
        |t, y, _| {
            b.push((t, y.clone()));
            false
        },
    )
    .unwrap();
    assert_eq!(ca, cb);
    assert_eq!(a.len(), b.len());
    for ((ta, ya), (tb, yb)) in a.iter().zip(&b) {
        assert_eq!(ta, tb);
        assert_eq!(&ya[..], &yb[..]);
    }
}

#[test]
fn dense_output_between_steps() {
    // y'' = −y from (0, 1): the quintic and the cubic interpolants of each step against
    // sin and cos at the step's midpoint
    let s = Settings {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: 10.0,
        max_steps: 10_000,
        growth: 0.0,
    };
    let (mut worst5, mut worst3, mut hmax) = (0.0f64, 0.0f64, 0.0f64);
    integrate_steps(
        |_t, y: &Vec<f64>, dy: &mut Vec<f64>| {
            dy[0] = y[1];
            dy[1] = -y[0];
        },
        0.0,
        10.0,
        vec![0.0, 1.0],
        &s,
        |step| {
            let m = 0.5 * (step.t0 + step.t);
            let q = step.second_order(0);
            worst5 = worst5.max((q.value(m) - m.sin()).abs());
            worst5 = worst5.max((q.rate(m) - m.cos()).abs());
            worst3 = worst3.max((step.cubic(0, m) - m.sin()).abs());
            let mut out = [0.0; 2];
            step.cubic_into(m, &mut out);
            assert_eq!(out[0], step.cubic(0, m));
            assert!((step.cubic(1, step.t) - step.y[1]).abs() < 1e-15);
            hmax = hmax.max(step.h());
            false
        },
    )
    .unwrap();
    // interpolation errors of order h⁶/2⁶/720 and h⁴/384 on steps of about one radian
    assert!(worst5 < 2e-3 * hmax.powi(6), "{worst5} at h = {hmax}");
    assert!(worst3 < 5e-3 * hmax.powi(4), "{worst3} at h = {hmax}");
}

/// `y'' = ω² y − (1 + ω²) sin t` from `(0, 1)`: the solution is `sin t`, and every error the
/// stepper makes grows as `e^{ω(tf − t)}` by the end (an inverted pendulum's mode).
fn unstable_final_error(growth: f64) -> (f64, Counts) {
    let w = 6.0;
    let tf = 2.0;
    let s = Settings {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: tf,
        max_steps: 100_000,
        growth,
    };
    let mut end = [0.0; 2];
    let counts = integrate(
        |t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], w * w * y[0] - (1.0 + w * w) * t.sin()],
        0.0,
        tf,
        [0.0, 1.0],
        &s,
        |_t, y, _dy| {
            end = *y;
            false
        },
    )
    .unwrap();
    let err = (end[0] - tf.sin()).abs().max((end[1] - tf.cos()).abs());
    (err, counts)
}

#[test]
fn growth_weighting_bounds_the_final_error_of_an_unstable_system() {
    let (step, per_step) = unstable_final_error(0.0);
    let (last, weighted) = unstable_final_error(6.0);
    // e^{ω tf} ≈ 1.6e5 amplifies per-step control's local errors far past the tolerance;
    // weighted by the growth still to come, the final error is near the tolerance itself
    assert!(last < 1e-9, "final-state control: {last:e}");
    assert!(
        step > 20.0 * last,
        "per-step {step:e}, final-state {last:e}"
    );
    // at the cost of a few more steps, not of orders of magnitude
    assert!(
        weighted.evaluations < 3 * per_step.evaluations,
        "{weighted:?} {per_step:?}"
    );
}

#[test]
fn tolerance_weight_is_one_without_growth_and_floored() {
    assert_eq!(tolerance_weight(0.0, 5.0, 1e-10), 1.0);
    assert_eq!(tolerance_weight(3.0, 0.0, 1e-10), 1.0);
    assert!((tolerance_weight(3.0, 1.0, 1e-10) - (-3.0f64).exp()).abs() < 1e-16);
    assert_eq!(tolerance_weight(100.0, 1.0, 1e-10), 1e-5);
    // a tolerance already at the floor is never tightened
    assert_eq!(tolerance_weight(100.0, 1.0, 1e-15), 1.0);
}
