//! Tests of the cart's stored integrals and panels (T12.7): against a quadrature from 0, against
//! panels fitted whole, and the paper's moves' panel counts.
use super::*;
use crate::ExactDesign;
use proptest::prelude::*;
use sta_core::quadrature::GaussLegendre;

/// `[x0'(τ), x0(τ)]` by composite Gauss–Legendre on `[0, τ]` from scratch: the evaluation
/// the stored panels replace, kept here as the reference they must reproduce.
fn by_quadrature(p: &ExactProtocol, tau: f64) -> [f64; 2] {
    let tf = p.movement().tf();
    let rule = GaussLegendre::new(64);
    let panels = 64;
    let h = tau / panels as f64;
    let (mut v, mut x) = (0.0, 0.0);
    for k in 0..panels {
        let s0 = h * k as f64;
        for (&u, &w) in rule.nodes().iter().zip(rule.weights()) {
            let s = s0 + h * u;
            let a = p.accel_tau(s);
            v += w * h * a;
            x += w * h * (tau - s) * a;
        }
    }
    [tf * v, tf * tf * x]
}

fn longest_series(panels: &[CartPanel]) -> usize {
    panels.iter().map(|p| p.series.len()).max().unwrap_or(0)
}

fn design(l: f64, d: f64, tf: f64) -> Result<ExactProtocol, crate::ExactError> {
    ExactDesign::new(Pendulum::new(l).unwrap(), Move::new(d, tf).unwrap()).solve()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn stored_integrals_match_a_quadrature_from_zero(
        l in 0.5f64..20.0,
        d in 0.5f64..10.0,
        tf in 3.0f64..10.0,
    ) {
        let p = design(l, d, tf);
        prop_assume!(p.is_ok());
        let p = p.unwrap();
        let speed = (0..=64)
            .map(|i| by_quadrature(&p, i as f64 / 64.0)[0].abs())
            .fold(d / tf, f64::max);
        for i in 0..=200 {
            let tau = i as f64 / 200.0 + if i < 200 { 1.3e-3 } else { 0.0 };
            let tau = tau.min(1.0);
            let [v, x] = p.integrals(tau);
            let [v_ref, x_ref] = by_quadrature(&p, tau);
            prop_assert!((v - v_ref).abs() <= 1e-13 * speed, "v at {tau}: {v} vs {v_ref}");
            prop_assert!((x - x_ref).abs() <= 1e-13 * d, "x at {tau}: {x} vs {x_ref}");
        }
        prop_assert!((p.cart(tf).position - d).abs() <= 1e-9 * d);
    }
}

/// The exact design of a move of the property tests: `d` (m) in `tf` (s) with a pole of `l` (m),
/// inverted or hanging.
pub(crate) fn random_move(
    l: f64,
    d: f64,
    tf: f64,
    hanging: bool,
) -> Result<ExactProtocol, crate::ExactError> {
    let pendulum = Pendulum::new(l).unwrap();
    let pendulum = if hanging {
        pendulum.with_orientation(sta_core::Orientation::Hanging)
    } else {
        pendulum
    };
    ExactDesign::new(pendulum, Move::new(d, tf).unwrap()).solve()
}

/// The panels as they were built before the one short size: `Chebyshev::fit` (16 to 512
/// intervals) on each panel, the count doubled until the longest position series is short.
fn fitted_panels(p: &ExactProtocol) -> Vec<CartPanel> {
    let mut count = 1;
    let mut found = None;
    while count <= MAX_PANELS {
        if let Some(panels) = p.cart_panels(count) {
            let short = longest_series(&panels) <= SHORT_SERIES;
            found = Some(panels);
            if short {
                break;
            }
        }
        count *= 2;
    }
    found.unwrap_or_else(|| p.cart_panels_unchecked(MAX_PANELS))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn short_panels_match_the_fitted_ones(
        l in 0.3f64..20.0,
        d in 0.2f64..10.0,
        tf in 1.5f64..10.0,
        hanging in any::<bool>(),
    ) {
        let p = random_move(l, d, tf, hanging);
        prop_assume!(p.is_ok());
        let p = p.unwrap();
        let mut fitted = p.clone();
        fitted.panels = fitted_panels(&p);
        let speed = (0..=64)
            .map(|i| fitted.integrals(i as f64 / 64.0)[0].abs())
            .fold(d / tf, f64::max);
        // a velocity sums x0'' over the move, a position the velocities: their rounding
        // scales with the acceleration's size times tf (and tf²), which on a long hanging
        // move is several times the net speed (and distance)
        let swing = (0..=64)
            .map(|i| fitted.acceleration(i as f64 / 64.0 * tf).abs() * tf)
            .fold(speed, f64::max);
        for i in 0..=400 {
            let tau = (i as f64 / 400.0 + 7.1e-4).min(1.0);
            let ([v, x], [v_ref, x_ref]) = (p.integrals(tau), fitted.integrals(tau));
            prop_assert!((v - v_ref).abs() <= 1e-13 * swing, "v at {tau}: {v} vs {v_ref}");
            prop_assert!((x - x_ref).abs() <= 1e-13 * (swing * tf).max(d), "x at {tau}: {x} vs {x_ref}");
        }
    }
}

/// The paper's moves converge to their rounding on a few panels, not the most.
#[test]
fn the_paper_moves_need_few_panels() {
    for (l, d, tf) in [(10.0, 10.0, 6.0), (10.0, 2.0, 6.0), (0.5, 1.0, 2.0)] {
        let p = design(l, d, tf).unwrap();
        assert!(
            p.panels.len() <= 8,
            "{l} {d} {tf}: {} panels",
            p.panels.len()
        );
    }
}

#[test]
fn the_paper_moves_series_are_short() {
    for (l, d, tf) in [(10.0, 10.0, 6.0), (10.0, 2.0, 6.0), (0.5, 1.0, 2.0)] {
        let p = design(l, d, tf).unwrap();
        assert!(longest_series(&p.panels) <= SHORT_SERIES || p.panels.len() == MAX_PANELS);
    }
}

#[test]
fn the_paper_move_ends_at_d() {
    let p = design(10.0, 10.0, 6.0).unwrap();
    let end = p.cart(f64::from_bits(6.0f64.to_bits() - 1));
    assert!((end.position - 10.0).abs() <= 1e-9 * 10.0);
    assert!(end.velocity.abs() <= 1e-9);
    let [_, x_ref] = by_quadrature(&p, 1.0);
    assert!((p.final_position - x_ref).abs() <= 1e-13 * 10.0);
}
