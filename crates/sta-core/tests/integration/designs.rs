//! Derived coefficients pinned by snapshots, and properties every linear design must have.

use nalgebra::DVector;
use proptest::prelude::*;
use sta_core::quadrature::GaussLegendre;
use sta_core::{bases, CartFigures, CartMotion, LinearDesign, Move, Orientation, Pendulum};

/// `d = 1`, `ω² tf² = 1`: the paper's normalisation of (T2.7).
fn normalised(name: &str, orientation: Orientation) -> sta_core::Protocol {
    let p = Pendulum::new(9.81).unwrap().with_orientation(orientation);
    LinearDesign::new(
        p,
        Move::new(1.0, 1.0).unwrap(),
        bases::from_name(name).unwrap(),
    )
    .solve()
    .unwrap()
}

/// Coefficients rounded to 10 significant digits, tiny ones (round-off of exact zeros) as 0.
fn pretty(c: &[f64]) -> Vec<String> {
    let m = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    c.iter()
        .map(|&v| {
            if v.abs() < 1e-12 * m {
                "0".to_string()
            } else {
                format!("{v:.9e}")
            }
        })
        .collect()
}

#[test]
fn poly7_is_the_papers_protocol_exactly() {
    let p = normalised("poly7", Orientation::Inverted);
    let a = p.output_monomials().unwrap();
    let exact = [0.0, 0.0, 0.0, 2520.0, -12600.0, 22680.0, -17640.0, 5040.0];
    for (k, (&got, &want)) in a.iter().zip(&exact).enumerate() {
        assert!(
            (got - want).abs() <= 1e-10 * 22680.0,
            "a_{k} = {got}, want {want}"
        );
    }
    // x0 = d [126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹] − α  (T2.8)
    let x0 = p.cart_monomials().unwrap();
    let bracket = [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0];
    for k in 0..10 {
        let want = bracket[k] - exact.get(k).copied().unwrap_or(0.0);
        assert!(
            (x0[k] - want).abs() <= 1e-10 * 22680.0,
            "x0_{k} = {}, want {want}",
            x0[k]
        );
    }
    insta::assert_yaml_snapshot!("poly7_alpha", pretty(a));
    insta::assert_yaml_snapshot!("poly7_cart", pretty(x0));
}

#[test]
fn hanging_alpha_is_the_negative() {
    let up = normalised("poly7", Orientation::Inverted);
    let down = normalised("poly7", Orientation::Hanging);
    for (a, b) in up
        .output_monomials()
        .unwrap()
        .iter()
        .zip(down.output_monomials().unwrap())
    {
        assert!((a + b).abs() < 1e-9 * 22680.0);
    }
    // the mass position x0 + α is the same bracket in both orientations
    for t in [0.1, 0.37, 0.5, 0.81] {
        let su = up.cart(t).position + up.output(t, 0);
        let sd = down.cart(t).position + down.output(t, 0);
        assert!((su - sd).abs() < 1e-9);
    }
}

#[test]
fn poly9_and_poly11_snapshots() {
    for name in ["poly:9", "poly:11"] {
        let p = normalised(name, Orientation::Inverted);
        let a = p.output_monomials().unwrap();
        // α = τ^m (1−τ)^m (a + bτ) with m = (N−1)/2: antisymmetric about τ = 1/2 like poly7
        for t in [0.1, 0.3, 0.45] {
            assert!(
                (p.output(t, 0) + p.output(1.0 - t, 0)).abs() < 1e-6 * p.output(0.25, 0).abs(),
                "{name}"
            );
        }
        insta::assert_yaml_snapshot!(format!("{}_alpha", name.replace(':', "")), pretty(a));
        insta::assert_yaml_snapshot!(
            format!("{}_cart", name.replace(':', "")),
            pretty(p.cart_monomials().unwrap())
        );
    }
}

#[test]
fn poly9_makes_the_jerk_vanish_at_the_ends() {
    let p = LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        bases::from_name("poly:9").unwrap(),
    )
    .solve()
    .unwrap();
    let peak = p.cart(3.0).jerk.abs().max(1.0);
    assert!(p.cart(1e-9).jerk.abs() < 1e-6 * peak);
    assert!(p.cart(6.0 - 1e-9).jerk.abs() < 1e-6 * peak);
    let p7 = LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        bases::from_name("poly7").unwrap(),
    )
    .solve()
    .unwrap();
    assert!(
        p7.cart(1e-9).jerk.abs() > 1e-3,
        "poly7 starts with a jerk step"
    );
}

#[test]
fn slow_limit_peak_speed() {
    // as ω tf → ∞ the α term vanishes and x0' → (315/128) d/tf at tf/2 (T2.9)
    let (d, tf) = (1.0, 2.0);
    let p = LinearDesign::new(
        Pendulum::new(1e-7).unwrap(),
        Move::new(d, tf).unwrap(),
        bases::Polynomial::paper(),
    )
    .solve()
    .unwrap();
    let v = p.cart(tf / 2.0).velocity;
    assert!((v - 315.0 / 128.0 * d / tf).abs() < 1e-5, "{v}");
}

fn orientation() -> impl Strategy<Value = Orientation> {
    prop_oneof![Just(Orientation::Inverted), Just(Orientation::Hanging)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every condition holds to 1e-9 relative; the cart ends at d, at rest, when its
    /// acceleration is integrated numerically (an independent check of (T2.2)–(T2.3)).
    #[test]
    fn every_design_meets_its_conditions(
        d in -20.0f64..20.0,
        l in 0.2f64..30.0,
        tf in 0.5f64..15.0,
        o in orientation(),
        n in prop_oneof![Just("poly7"), Just("poly:9"), Just("poly:11")],
    ) {
        let pendulum = Pendulum::new(l).unwrap().with_orientation(o);
        let design = LinearDesign::new(pendulum, Move::new(d, tf).unwrap(), bases::from_name(n).unwrap());
        let protocol = design.solve().unwrap();
        let system = design.system();
        let c = DVector::from_column_slice(protocol.coefficients());
        let res = system.residuals(&c);
        for i in 0..res.len() {
            let scale = system.rhs()[i].abs() + system.matrix().row(i).transpose().abs().dot(&c.abs());
            prop_assert!(res[i].abs() <= 1e-9 * scale.max(1e-300), "{}: {}", system.names()[i], res[i]);
        }
        // x0'(tf) = ∫ x0'' dt, x0(tf) = ∫ (tf − t) x0'' dt, by 40-node Gauss–Legendre
        let rule = GaussLegendre::new(40);
        let v = tf * rule.integrate(|u| protocol.acceleration(u * tf));
        let x = tf * tf * rule.integrate(|u| (1.0 - u) * protocol.acceleration(u * tf));
        let amax = (0..200).map(|i| protocol.acceleration(tf * i as f64 / 200.0).abs()).fold(0.0, f64::max);
        prop_assert!(v.abs() <= 1e-9 * (amax * tf + d.abs()), "v(tf) = {v}");
        prop_assert!((x - d).abs() <= 1e-9 * (amax * tf * tf + d.abs()), "x(tf) = {x} vs {d}");
        let end = protocol.cart(tf);
        prop_assert!((end.position - d).abs() <= 1e-9 * (d.abs() + amax * tf * tf));
        prop_assert!(end.velocity == 0.0);
    }
}

#[test]
fn cart_figures_report_the_one_sided_peaks_at_the_ends() {
    // poly7's jerk steps from 0 to x0'''(0+) at the start: the peak must count that value,
    // and the refinement must not overshoot the true maximum
    let p = LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        bases::Polynomial::paper(),
    )
    .solve()
    .unwrap();
    let f = CartFigures::measure(&p, CartFigures::DEFAULT_POINTS);
    let start = p.cart(1e-12).jerk.abs();
    let dense = (1..200_000)
        .map(|i| p.cart(6.0 * i as f64 / 200_000.0).jerk.abs())
        .fold(start, f64::max);
    assert!(
        f.peak_jerk >= dense * (1.0 - 1e-9),
        "{} vs {dense}",
        f.peak_jerk
    );
    assert!(
        f.peak_jerk <= dense * (1.0 + 1e-6),
        "{} vs {dense}",
        f.peak_jerk
    );
    let dense_a = (1..200_000)
        .map(|i| p.cart(6.0 * i as f64 / 200_000.0).acceleration.abs())
        .fold(0.0, f64::max);
    assert!((f.peak_acceleration - dense_a).abs() <= 1e-6 * dense_a);
    assert!((f.final_position - 2.0).abs() < 1e-12 && f.final_velocity == 0.0);
}

#[test]
fn series_evaluation_matches_the_basis() {
    // bases without a monomial form are evaluated through Chebyshev series of x0'' and α
    let p = Pendulum::new(10.0).unwrap();
    let mv = Move::new(2.0, 6.0).unwrap();
    for name in ["bernstein:20", "bernstein:40", "fourier:8", "fourier:30"] {
        let protocol = LinearDesign::new(p, mv, bases::from_name(name).unwrap())
            .solve()
            .unwrap();
        assert!(protocol.output_monomials().is_none());
        let kin = protocol.kinematics();
        let (a, c) = (protocol.ansatz(), protocol.coefficients());
        let scale = |q| {
            (0..=100)
                .map(|i| kin.eval(&**a, c, q, i as f64 / 100.0).abs())
                .fold(1e-12, f64::max)
        };
        for q in [
            sta_core::CartQuantity::Position,
            sta_core::CartQuantity::Velocity,
            sta_core::CartQuantity::Acceleration,
            sta_core::CartQuantity::Jerk,
        ] {
            let s = scale(q);
            for i in 1..40 {
                let tau = i as f64 / 40.0 + 0.0031;
                let st = protocol.cart(tau * 6.0);
                let got = match q {
                    sta_core::CartQuantity::Position => st.position,
                    sta_core::CartQuantity::Velocity => st.velocity,
                    sta_core::CartQuantity::Acceleration => st.acceleration,
                    sta_core::CartQuantity::Jerk => st.jerk,
                };
                let want = kin.eval(&**a, c, q, tau);
                assert!(
                    (got - want).abs() < 1e-10 * s,
                    "{name} {q:?} τ = {tau}: {got} vs {want}"
                );
            }
        }
        for i in 1..20 {
            let tau = i as f64 / 20.0;
            for order in 0..3 {
                let want = a.eval(c, tau, order);
                assert!(
                    (protocol.output(tau, order) - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "{name} α^({order})"
                );
            }
        }
        assert!((protocol.cart(6.0).position - 2.0).abs() < 1e-10, "{name}");
    }
}
