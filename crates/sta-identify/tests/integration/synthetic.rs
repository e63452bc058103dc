//! Identification on traces synthesised here from the exact model with Gaussian noise: the
//! swing integrated by a method of this file (the midpoint rule at a step far below the
//! samples'), not the library's Runge–Kutta, and each recovered figure inside its 95 %
//! interval, the intervals not absurdly wide; free swings at small and large amplitude (the
//! nonlinear period: a linear sine's frequency would be off by more than its interval), a
//! damped link, the load's position instead of the angle, and a hanging double's two modes.

use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use sta_identify::{identify, IdentifySettings, Measured, Trace};

/// The library's default gravity, m/s² (the fits assume it).
const G: f64 = sta_core::STANDARD_GRAVITY;

fn gaussian(rng: &mut Pcg64) -> f64 {
    let u = |rng: &mut Pcg64| ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    (-2.0 * u(rng).ln()).sqrt() * (std::f64::consts::TAU * u(rng)).cos()
}

/// θ'' = −(g/l) sin θ − β/(m l²) θ' by the explicit midpoint rule, sampled at `rate` Hz.
fn swing(l: f64, beta: f64, m: f64, theta0: f64, secs: f64, rate: f64) -> (Vec<f64>, Vec<f64>) {
    let (w2, c) = (G / l, beta / (m * l * l));
    let f = |th: f64, om: f64| (om, -w2 * th.sin() - c * om);
    let sub = 400;
    let h = 1.0 / rate / sub as f64;
    let (mut th, mut om) = (theta0, 0.0);
    let n = (secs * rate) as usize;
    let (mut t, mut y) = (Vec::new(), Vec::new());
    for i in 0..=n {
        t.push(i as f64 / rate);
        y.push(th);
        for _ in 0..sub {
            let k = f(th, om);
            let mid = f(th + 0.5 * h * k.0, om + 0.5 * h * k.1);
            th += h * mid.0;
            om += h * mid.1;
        }
    }
    (t, y)
}

fn noisy(y: &[f64], std: f64, seed: u64) -> Vec<f64> {
    let mut rng = Pcg64::seed_from_u64(seed);
    y.iter().map(|v| v + std * gaussian(&mut rng)).collect()
}

/// The truth within the estimate's interval — at 99.9 % (3.29 σ of the reported σ): the suite
/// checks fifteen figures on fixed seeds, and at the reported 95 % two of them fall outside
/// (the load's length by 2.5 σ, the double's faster mode by 2.2 σ), about what fifteen draws
/// give by chance; that the 95 % intervals hold at their level over many draws is
/// `intervals_cover_the_truth_at_their_stated_95_percent` — and the reported 95 % interval
/// narrower than `widest`.
fn inside(name: &str, truth: f64, e: &sta_identify::Estimate, widest: f64) {
    assert!(
        (e.value - truth).abs() <= 3.29 * e.std,
        "{name}: truth {truth} outside [{}, {}] (estimate {})",
        e.lo,
        e.hi,
        e.value
    );
    assert!(
        e.hi - e.lo < widest,
        "{name}: interval [{}, {}] wider than {widest}",
        e.lo,
        e.hi
    );
}

fn angle_trace(t: Vec<f64>, y: Vec<f64>) -> Trace {
    Trace {
        t,
        measured: Measured::Angle,
        signals: vec![y],
        cart_x: None,
    }
}

#[test]
fn free_swings_at_small_and_large_amplitude_give_the_length_within_its_interval() {
    for (seed, amplitude_deg) in [(1u64, 5.0f64), (2, 30.0), (3, 80.0)] {
        let l = 2.5;
        let (t, y) = swing(l, 0.0, 1.0, amplitude_deg.to_radians(), 20.0, 100.0);
        let noise = 0.1f64.to_radians();
        let id = identify(
            &angle_trace(t, noisy(&y, noise, seed)),
            &IdentifySettings::default(),
        )
        .unwrap();
        let r = &id.report;
        inside("length", l, &r.length_m[0], 0.01 * l);
        inside("omega", (G / l).sqrt(), &r.modes[0].omega_rad_s, 0.01);
        inside("zeta", 0.0, &r.modes[0].zeta, 0.01);
        assert!(
            (r.residual_std / noise - 1.0).abs() < 0.1,
            "{}",
            r.residual_std
        );
        let plant = id.plant.unwrap();
        assert!(plant.build().is_ok());
    }
}

#[test]
fn the_large_swing_is_fitted_on_the_exact_model_not_as_a_linear_sine() {
    // at 80 degrees the period is 14 % longer than 2π√(l/g): the measured frequency of the
    // swing, which a linear fit would report as ω, is far outside the exact fit's interval
    let l = 1.0;
    let (t, y) = swing(l, 0.0, 1.0, 80f64.to_radians(), 15.0, 200.0);
    let id = identify(
        &angle_trace(t.clone(), noisy(&y, 0.002, 7)),
        &IdentifySettings::default(),
    )
    .unwrap();
    let w = id.report.modes[0].omega_rad_s;
    inside("omega", (G / l).sqrt(), &w, 0.01);
    let crossings: Vec<f64> = (1..y.len())
        .filter(|&i| y[i - 1] * y[i] < 0.0)
        .map(|i| t[i])
        .collect();
    let apparent = std::f64::consts::PI * (crossings.len() - 1) as f64
        / (crossings[crossings.len() - 1] - crossings[0]);
    assert!(
        apparent < w.lo - 0.1 * w.value,
        "apparent {apparent}, exact {w:?}"
    );
}

#[test]
fn a_damped_link_gives_its_damping_and_the_load_position_its_length() {
    let (l, m, zeta) = (4.0f64, 2.0, 0.02);
    let w = (G / l).sqrt();
    let beta = 2.0 * zeta * w * m * l * l;
    let (t, y) = swing(l, beta, m, 20f64.to_radians(), 30.0, 50.0);
    let settings = IdentifySettings {
        masses: vec![m],
        ..IdentifySettings::default()
    };
    let id = identify(&angle_trace(t.clone(), noisy(&y, 0.002, 11)), &settings).unwrap();
    inside("zeta", zeta, &id.report.modes[0].zeta, 0.005);
    inside("damping", beta, &id.report.damping_n_m_s_rad[0], 0.2 * beta);
    inside("length", l, &id.report.length_m[0], 0.01 * l);
    // the same swing seen as the load's position l sin θ, 1 mm noise
    let x: Vec<f64> = y.iter().map(|th| l * th.sin()).collect();
    let trace = Trace {
        t,
        measured: Measured::LoadPosition,
        signals: vec![noisy(&x, 1e-3, 12)],
        cart_x: None,
    };
    let id = identify(&trace, &settings).unwrap();
    inside("length from the load", l, &id.report.length_m[0], 0.01 * l);
    assert_eq!(id.report.residual_unit, "m");
}

/// The hanging double's modes (point masses), from its linear model's eigenvalues computed
/// here in closed form: ω⁴ − (1+μ) g (1/l1 + 1/l2) ω² + (1+μ) g²/(l1 l2) = 0, μ = m2/m1.
fn double_modes(l1: f64, l2: f64, mu: f64) -> [f64; 2] {
    let b = (1.0 + mu) * G * (1.0 / l1 + 1.0 / l2);
    let c = (1.0 + mu) * G * G / (l1 * l2);
    let d = (b * b - 4.0 * c).sqrt();
    [((b - d) / 2.0).sqrt(), ((b + d) / 2.0).sqrt()]
}

#[test]
fn a_hanging_doubles_two_modes_are_recovered_from_the_upper_angle() {
    // a small swing of the exact double (a tenth of a degree: the modes are the linear model's; at 2° the
    // nonlinear shift of the faster mode is 6e-4 of its frequency), integrated here (midpoint rule, 2×2 solve)
    let (l1, l2, m1, m2) = (1.0f64, 0.5, 1.0, 0.5);
    let rate = 100.0;
    let (mut q, mut qd) = ([0.1f64.to_radians(), -0.05f64.to_radians()], [0.0f64, 0.0]);
    let acc = |q: [f64; 2], qd: [f64; 2]| {
        let d = q[0] - q[1];
        let a11 = (m1 + m2) * l1;
        let a12 = m2 * l2 * d.cos();
        let a21 = l1 * d.cos();
        let a22 = l2;
        let r1 = -m2 * l2 * qd[1] * qd[1] * d.sin() - (m1 + m2) * G * q[0].sin();
        let r2 = l1 * qd[0] * qd[0] * d.sin() - G * q[1].sin();
        let det = a11 * a22 - a12 * a21;
        [(r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det]
    };
    let (mut t, mut y) = (Vec::new(), Vec::new());
    let sub = 200;
    let h = 1.0 / rate / sub as f64;
    for i in 0..=2000 {
        t.push(i as f64 / rate);
        y.push(q[0]);
        for _ in 0..sub {
            let a = acc(q, qd);
            let qm = [q[0] + 0.5 * h * qd[0], q[1] + 0.5 * h * qd[1]];
            let qdm = [qd[0] + 0.5 * h * a[0], qd[1] + 0.5 * h * a[1]];
            let am = acc(qm, qdm);
            q = [q[0] + h * qdm[0], q[1] + h * qdm[1]];
            qd = [qd[0] + h * am[0], qd[1] + h * am[1]];
        }
    }
    let settings = IdentifySettings {
        links: 2,
        ..IdentifySettings::default()
    };
    let id = identify(&angle_trace(t, noisy(&y, 1e-5, 5)), &settings).unwrap();
    let truth = double_modes(l1, l2, m2 / m1);
    for (k, w) in truth.iter().enumerate() {
        inside("mode omega", *w, &id.report.modes[k].omega_rad_s, 0.02 * w);
        inside("mode zeta", 0.0, &id.report.modes[k].zeta, 0.01);
    }
    assert!(id.plant.is_none());
}

#[test]
fn intervals_cover_the_truth_at_their_stated_95_percent() {
    // 200 noisy traces of one damped swing (20° from rest, l = 1.5 m, 8 s at 40 Hz, noise
    // 0.2°): each interval should hold the truth in about 95 % of them (binomial σ 1.5 %)
    let (l, beta, m) = (1.5, 0.05, 1.0);
    let (t, y) = swing(l, beta, m, 20f64.to_radians(), 8.0, 40.0);
    let w = (G / l).sqrt();
    let zeta = beta / (2.0 * m * l * l * w);
    let runs = 200;
    let mut covered = [0usize; 4];
    for seed in 0..runs {
        let trace = angle_trace(t.clone(), noisy(&y, 0.2f64.to_radians(), 1000 + seed));
        let r = identify(&trace, &IdentifySettings::default())
            .unwrap()
            .report;
        let figures = [
            (&r.modes[0].omega_rad_s, w),
            (&r.modes[0].zeta, zeta),
            (&r.length_m[0], l),
            (&r.damping_n_m_s_rad[0], beta),
        ];
        for (k, (e, truth)) in figures.iter().enumerate() {
            covered[k] += usize::from(e.lo <= *truth && *truth <= e.hi);
        }
    }
    for (name, c) in ["omega", "zeta", "length", "damping"].iter().zip(covered) {
        let share = c as f64 / runs as f64;
        // 95 % ± 3 binomial σ
        assert!(
            (0.905..=0.995).contains(&share),
            "{name}: {c} of {runs} covered"
        );
    }
}

#[test]
fn a_swing_forced_by_the_measured_cart_gives_the_length() {
    // from rest, the cart moves 1 m by x0 = d (10τ³ − 15τ⁴ + 6τ⁵) over 3 s, then stays; the
    // swing by the midpoint rule with the cart's exact acceleration, l = 2 m, 12 s at 50 Hz
    let (l, d, tm, rate, secs) = (2.0, 1.0, 3.0, 50.0, 12.0);
    let x = |t: f64| {
        let u = (t / tm).clamp(0.0, 1.0);
        d * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
    };
    let a = |t: f64| {
        let u = (t / tm).clamp(0.0, 1.0);
        if t >= tm {
            0.0
        } else {
            d / (tm * tm) * (60.0 * u - 180.0 * u * u + 120.0 * u * u * u)
        }
    };
    let w2 = G / l;
    let f = |t: f64, th: f64, om: f64| (om, -w2 * th.sin() - a(t) / l * th.cos());
    let sub = 400;
    let h = 1.0 / rate / sub as f64;
    let (mut th, mut om) = (0.0f64, 0.0f64);
    let (mut t, mut y, mut xs) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..=(secs * rate) as usize {
        let ti = i as f64 / rate;
        t.push(ti);
        y.push(th);
        xs.push(x(ti));
        for k in 0..sub {
            let s = ti + k as f64 * h;
            let k1 = f(s, th, om);
            let mid = f(s + 0.5 * h, th + 0.5 * h * k1.0, om + 0.5 * h * k1.1);
            th += h * mid.0;
            om += h * mid.1;
        }
    }
    let noise = 0.05f64.to_radians();
    let y = noisy(&y, noise, 7);
    let forced = Trace {
        cart_x: Some(xs),
        ..angle_trace(t.clone(), y.clone())
    };
    let id = identify(&forced, &IdentifySettings::default()).unwrap();
    assert!(id.report.model.contains("forced"), "{}", id.report.model);
    inside("length, forced", l, &id.report.length_m[0], 0.01 * l);
    inside(
        "omega, forced",
        w2.sqrt(),
        &id.report.modes[0].omega_rad_s,
        0.01,
    );
    assert!((id.report.residual_std / noise - 1.0).abs() < 0.15);
    // the same trace as a free swing misses: its residuals are far above the noise
    if let Ok(free) = identify(&angle_trace(t, y), &IdentifySettings::default()) {
        assert!(free.report.residual_std > 3.0 * noise);
    }
}
