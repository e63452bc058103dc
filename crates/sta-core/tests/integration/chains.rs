//! Designs for N-link chains (`docs/theory.md` §7): the plant-independent unique polynomial
//! (T7.9), snapshots of derived coefficients, and properties of every chain design.

use nalgebra::DVector;
use proptest::prelude::*;
use sta_core::quadrature::GaussLegendre;
use sta_core::{
    bases, robust::robustness_conditions, CartMotion, Chain, LinearDesign, Move, Orientation,
};

fn chain(l: &[f64], m: &[f64], o: Orientation) -> Chain {
    Chain::new(l.to_vec(), m.to_vec())
        .unwrap()
        .with_orientation(o)
}

fn design(plant: Chain, d: f64, tf: f64, ansatz: &str) -> sta_core::Protocol {
    LinearDesign::with_shared_ansatz(
        plant,
        Move::new(d, tf).unwrap(),
        bases::from_name(ansatz).unwrap().into(),
    )
    .solve()
    .unwrap()
}

/// `C_N τ^(2N+1) (1 − τ)^(2N+1) (1 − 2τ)` in powers of τ, from exact integer arithmetic.
fn unique_polynomial(n: usize, c: i128) -> Vec<i128> {
    let m = 2 * n + 1;
    let mut p = vec![0i128; 4 * n + 4];
    // (1 − τ)^m (1 − 2τ) times τ^m
    let binom = |n: usize, k: usize| -> i128 {
        (0..k).fold(1i128, |acc, i| acc * (n - i) as i128 / (i + 1) as i128)
    };
    for k in 0..=m {
        let b = binom(m, k) * if k % 2 == 1 { -1 } else { 1 };
        p[m + k] += c * b;
        p[m + k + 1] -= 2 * c * b;
    }
    p
}

#[test]
fn unique_design_does_not_depend_on_the_plant() {
    // d = tf = 1: z is the plant-independent polynomial of (T7.9)
    for (n, cn, ansatz) in [(2, 72072, "poly:11"), (3, 1750320, "poly:15")] {
        let want = unique_polynomial(n, cn);
        for o in [Orientation::Inverted, Orientation::Hanging] {
            for (l, m) in [
                (vec![1.0; n], vec![1.0; n]),
                (
                    (1..=n).map(|i| 0.3 * i as f64).collect(),
                    (1..=n).map(|i| 1.0 / i as f64).collect(),
                ),
            ] {
                let p = design(chain(&l, &m, o), 1.0, 1.0, ansatz);
                let z = p.output_monomials().unwrap();
                let top = want.iter().map(|w| w.abs()).max().unwrap() as f64;
                for (k, (&got, &w)) in z.iter().zip(&want).enumerate() {
                    assert!(
                        (got - w as f64).abs() < 1e-8 * top,
                        "N={n} {o} τ^{k}: {got} vs {w}"
                    );
                }
            }
        }
    }
}

#[test]
fn double_pendulum_snapshot() {
    let p = design(
        chain(&[1.0, 1.0], &[1.0, 1.0], Orientation::Inverted),
        1.0,
        1.0,
        "poly:11",
    );
    let z: Vec<String> = p
        .output_monomials()
        .unwrap()
        .iter()
        .map(|c| format!("{}", c.round()))
        .collect();
    insta::assert_yaml_snapshot!("double_z_normalised", z);
    assert_eq!(p.coefficients_of(), "z");
    let triple = design(
        chain(&[1.0; 3], &[1.0; 3], Orientation::Inverted),
        1.0,
        1.0,
        "poly:15",
    );
    assert_eq!(triple.output_monomials().unwrap()[7].round(), 1750320.0);
}

#[test]
fn hanging_crane_cart_snapshot() {
    // a crane's hook (5 m) and load (2 m), moved 8 m in 6 s
    let p = design(
        chain(&[5.0, 2.0], &[1.0, 1.0], Orientation::Hanging),
        8.0,
        6.0,
        "poly:11",
    );
    let x0: Vec<String> = p
        .cart_monomials()
        .unwrap()
        .iter()
        .map(|c| {
            if c.abs() < 1e-9 {
                "0".into()
            } else {
                format!("{c:.9e}")
            }
        })
        .collect();
    insta::assert_yaml_snapshot!("crane_cart", x0);
}

#[test]
fn too_few_coefficients_is_not_enough_freedom() {
    let e = LinearDesign::new(
        chain(&[1.0, 1.0], &[1.0, 1.0], Orientation::Inverted),
        Move::new(1.0, 2.0).unwrap(),
        bases::Polynomial::paper(),
    )
    .solve()
    .unwrap_err();
    match e {
        sta_core::CoreError::NotEnoughFreedom {
            coefficients,
            conditions,
            ref extra,
            ..
        } => {
            assert_eq!((coefficients, conditions), (8, 12), "{e}");
            assert_eq!(
                extra,
                "z'''(1), z^(4)(1), cart_velocity(tf), cart_position(tf)"
            );
        }
        other => panic!("{other}"),
    }
}

/// Every basis too small for a design's conditions, of every chain, plain or robust, is told
/// so with a basis that has room, and that basis solves the design.
#[test]
fn too_little_room_names_a_basis_that_has_it() {
    for n in 1..=3 {
        let l: Vec<f64> = (0..n).map(|i| 1.0 - 0.2 * i as f64).collect();
        for o in [Orientation::Hanging, Orientation::Inverted] {
            let c = chain(&l, &vec![1.0; n], o);
            let mv = Move::new(0.5, 3.0).unwrap();
            let robust = robustness_conditions(&c, &mv);
            // (ansatz, extra conditions, independent conditions: 4N + 4 of the move, 2N robust;
            // poly:(4N+3)'s own conditions repeat the move's)
            let unique = format!("poly:{}", 4 * n + 3);
            for (ansatz, extra, count) in [
                ("bernstein:7", vec![], 4 * n + 4),
                ("poly7", robust.clone(), 6 * n + 4),
                (unique.as_str(), robust.clone(), 6 * n + 4),
            ] {
                if n == 1 && extra.is_empty() {
                    continue; // bernstein:7 is a single pendulum's unique design
                }
                let e = LinearDesign::new(c.clone(), mv, bases::from_name(ansatz).unwrap())
                    .with_conditions(extra.clone())
                    .solve()
                    .unwrap_err();
                let sta_core::CoreError::NotEnoughFreedom {
                    suggestion,
                    conditions,
                    ..
                } = e
                else {
                    panic!("{n} links {o} {ansatz}: {e}");
                };
                assert_eq!(conditions, count, "{n} links {o} {ansatz}");
                let roomy = bases::from_name(&suggestion).unwrap();
                LinearDesign::new(c.clone(), mv, roomy)
                    .with_conditions(extra)
                    .solve()
                    .unwrap_or_else(|e| panic!("{n} links {o} {suggestion}: {e}"));
            }
        }
    }
}

/// A robust design whose kernels nearly repeat the move's own conditions is refused with a
/// typed error naming the end condition it misses, never returned wrong.
#[test]
fn ill_conditioned_robust_design_is_refused_not_wrong() {
    let plant = chain(
        &[1.926809787570384, 2.4548598101955306],
        &[4.410335041269069, 0.2],
        Orientation::Hanging,
    );
    let mv = Move::new(0.3648112971870436, 0.5).unwrap();
    let r = LinearDesign::with_shared_ansatz(
        plant.clone(),
        mv,
        bases::from_name("bernstein:30").unwrap().into(),
    )
    .with_conditions(robustness_conditions(&plant, &mv))
    .solve();
    match r {
        Ok(p) => {
            let end = p.cart(0.5).position;
            assert!(
                (end - 0.3648112971870436).abs() <= 1e-9 * 0.3648112971870436,
                "{end}"
            );
        }
        Err(e) => assert!(matches!(e, sta_core::CoreError::EndCondition { .. }), "{e}"),
    }
}

/// Every condition of `design` met by its solution `p` to `tol` of the sizes of the terms its
/// residual sums, with a floor at rounding of the largest coefficient (rows met identically, or
/// by a coefficient that is itself rounding noise).
fn meets_its_conditions(
    design: &LinearDesign,
    p: &sta_core::Protocol,
    tol: f64,
) -> Result<(), TestCaseError> {
    let system = design.system();
    let c = DVector::from_column_slice(p.coefficients());
    let res = system.residuals(&c);
    for i in 0..res.len() {
        let row = system.matrix().row(i).transpose();
        let scale = system.rhs()[i].abs() + row.abs().dot(&c.abs()) + row.amax() * c.amax() * 1e-6;
        prop_assert!(
            res[i].abs() <= tol * scale,
            "{}: {} of {scale:e}",
            system.names()[i],
            res[i]
        );
    }
    Ok(())
}

fn arb_chain() -> impl Strategy<Value = Chain> {
    (1usize..=3, any::<bool>())
        .prop_flat_map(|(n, inverted)| {
            (
                proptest::collection::vec(0.2f64..3.0, n),
                proptest::collection::vec(0.2f64..5.0, n),
                Just(inverted),
            )
        })
        .prop_map(|(l, m, inverted)| {
            chain(
                &l,
                &m,
                if inverted {
                    Orientation::Inverted
                } else {
                    Orientation::Hanging
                },
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Every condition met to 1e-9 relative on the finished motion; the cart arrives at d at
    /// rest; the designed angles start and end at rest.
    #[test]
    fn every_chain_design_meets_its_conditions(
        plant in arb_chain(),
        d in -3.0f64..3.0,
        tf in 0.5f64..6.0,
        which in 0usize..3,
        robust in any::<bool>(),
    ) {
        let n = plant.links();
        let ansatz = match which {
            0 => format!("poly:{}", 4 * n + 3),
            1 if n < 3 => format!("poly:{}", 4 * n + 5),
            1 => format!("bernstein:{}", 4 * n + 5),
            _ => "bernstein:30".to_string(),
        };
        let mv = Move::new(d, tf).unwrap();
        let mut design = LinearDesign::with_shared_ansatz(plant.clone(), mv, bases::from_name(&ansatz).unwrap().into());
        // the robustness kernels of a mode with ω tf ≪ 1 are nearly a combination of the move's
        // own integral conditions (sin k(1−τ) ≈ k(1−τ)): an ill-conditioned design, which the
        // end-condition check refuses (tested below), not a property of every move
        // a triple chain's six kernels leave a robust design at the edge of double precision
        // (its end condition can miss by a few 1e-9, refused as such, tested above)
        let slowest = plant.modes()[0].omega() * tf;
        let robust = robust && which == 2 && slowest > 3.0 && plant.links() < 3;
        if robust {
            design = design.with_conditions(robustness_conditions(&plant, &mv));
        }
        let p = design.solve().unwrap();
        meets_its_conditions(&design, &p, 1e-9)?;
        // x0(tf) = ∫ (tf − t) x0'' dt by quadrature: independent of the cart polynomial
        let rule = GaussLegendre::new(60);
        let x = tf * tf * rule.integrate(|u| (1.0 - u) * p.acceleration(u * tf));
        let amax = (0..200).map(|i| p.acceleration(tf * i as f64 / 200.0).abs()).fold(0.0, f64::max);
        prop_assert!((x - d).abs() <= 1e-9 * (amax * tf * tf + d.abs()), "x(tf) = {x} vs {d}");
        let end = p.cart(tf);
        prop_assert!((end.position - d).abs() <= 1e-9 * (amax * tf * tf + d.abs()));
        let inside = p.cart(tf * (1.0 - 1e-9));
        let scale = (0..50).map(|i| p.cart(tf * i as f64 / 49.0).velocity.abs()).fold(1e-12, f64::max);
        prop_assert!(inside.velocity.abs() < 1e-6 * scale);
        let mut r = vec![[0.0; 3]; n];
        let mut big = 1e-300f64;
        for i in 1..40 {
            p.reference(tf * i as f64 / 40.0, &mut r);
            big = r.iter().fold(big, |m, q| m.max(q[0].abs()));
        }
        p.reference(tf * 1e-7, &mut r);
        for q in &r {
            prop_assert!(q[0].abs() < 1e-6 * big && q[1].abs() < 1e-4 * big / tf);
        }
    }

    /// A robust design on a basis from too small to roomy (Bernstein of degree 4N + 3 to
    /// 6N + 6: the move's 4N + 4 conditions and the 2N kernels need 6N + 4 coefficients) is
    /// refused with a typed error or meets every condition to 1e-8 of the terms it sums: never
    /// returned with a kernel missed. (Too small a basis is mostly refused as having no room;
    /// where kernels are nearly dependent on the move's conditions, by the finished motion's
    /// end-condition check instead.)
    #[test]
    fn a_robust_design_is_refused_or_meets_every_condition(
        plant in arb_chain(),
        d in 0.1f64..3.0,
        tf in 0.5f64..6.0,
        size in 0usize..100,
    ) {
        // an unstable mode's sinh and cosh kernels differ by e^{−ω tf (1 − τ)}, which beyond
        // ω tf ≈ 12 is below double precision of either (the pair is then one condition, for a
        // move e^{ω tf} times too unstable to matter): inverted moves are kept below 10
        let fastest = plant.modes().last().map_or(0.0, |m| m.omega());
        let tf = if plant.orientation() == Orientation::Inverted {
            tf.min(10.0 / fastest)
        } else {
            tf
        };
        let n = plant.links();
        // Bernstein bases (nonnegative, well scaled) and monomials (large alternating
        // coefficients, whose rows' norms overstate the sums they form)
        let ansatz = if size % 2 == 0 {
            format!("bernstein:{}", 4 * n + 3 + (size / 2) % (2 * n + 4))
        } else {
            // up to poly:15, the largest monomial basis
            format!("poly:{}", (4 * n + 3 + 2 * ((size / 2) % 4)).min(15))
        };
        let mv = Move::new(d, tf).unwrap();
        let design = LinearDesign::new(plant.clone(), mv, bases::from_name(&ansatz).unwrap())
            .with_conditions(robustness_conditions(&plant, &mv));
        match design.solve() {
            // the builder's tolerance for a condition it finds dependent on the others (on a
            // basis just short of room, one kernel can be, to 1e-11); those it keeps hold to
            // rounding
            Ok(p) => meets_its_conditions(&design, &p, 1e-8)
                .map_err(|e| TestCaseError::fail(format!("{ansatz}, {n} links: {e}")))?,
            Err(e) => {
                let typed = matches!(
                    e,
                    sta_core::CoreError::NotEnoughFreedom { .. }
                        | sta_core::CoreError::InconsistentConditions { .. }
                        | sta_core::CoreError::EndCondition { .. }
                        | sta_core::CoreError::Numerical(_)
                );
                prop_assert!(typed, "{e}");
            }
        }
    }
}

/// `∫₀^tf x0''² dt` of a motion by composite Gauss–Legendre (40 panels of 24 nodes: the
/// acceleration of `fourier:200` oscillates 100 times over the move), independent of the
/// objective's own quadrature and of the coefficients.
fn acceleration_energy(p: &sta_core::Protocol) -> f64 {
    let tf = p.movement().tf();
    let rule = GaussLegendre::new(24);
    let panels = 40;
    let h = tf / panels as f64;
    (0..panels)
        .map(|j| {
            h * rule.integrate(|u| {
                let a = p.acceleration((j as f64 + u) * h);
                a * a
            })
        })
        .sum()
}

/// A basis and a larger one that contains it: `fourier:M ⊂ fourier:N` (sin kπτ, k ≤ M) and
/// `bernstein:M ⊂ bernstein:N` (degree elevation), each with room beyond an n-link move's
/// conditions (up to 100 terms, to keep the debug build's SVDs quick; `fourier:200` is the
/// regression test below).
fn arb_nested(n: usize) -> impl Strategy<Value = (String, String)> {
    // a sine series meets 2n + 2 of the move's 4n + 4 conditions by itself
    let fourier = (2 * n + 3..=100usize)
        .prop_flat_map(|m| (Just(m), m..=100usize))
        .prop_map(|(m, k)| (format!("fourier:{m}"), format!("fourier:{k}")));
    let bernstein = (4 * n + 4..=100usize)
        .prop_flat_map(|m| (Just(m), m..=100usize))
        .prop_map(|(m, k)| (format!("bernstein:{m}"), format!("bernstein:{k}")));
    prop_oneof![fourier, bernstein]
}

/// The largest sine basis on chains: `fourier:200` on the hanging triple pendulum of
/// `l = (1, 1, 1)` m, `d = 2` m in 4 s gave 1043 m²/s³ where `fourier:50` gives 1.01 (peak
/// 96.7 m/s², Θ 6.85°); on four links it reached 11,496 m/s².
#[test]
fn the_largest_sine_basis_is_no_worse_than_a_smaller_one_on_chains() {
    for (l, tf) in [(vec![1.0; 3], 4.0), (vec![1.0, 0.8, 0.6, 0.5], 5.0)] {
        let plant = chain(&l, &vec![1.0; l.len()], Orientation::Hanging);
        let small = design(plant.clone(), 2.0, tf, "fourier:50");
        let large = design(plant, 2.0, tf, "fourier:200");
        let (es, el) = (acceleration_energy(&small), acceleration_energy(&large));
        assert!(
            el <= es * (1.0 + 1e-6),
            "{} links: {el:e} vs {es:e}",
            l.len()
        );
        assert!(es < 2.0 && el > 0.5 * es, "{es:e}, {el:e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Nested bases cannot disagree: the least acceleration energy over a larger basis that
    /// contains a smaller one is never larger (to 1e-6 relative), measured on the motions
    /// themselves. (`fourier:200` on a hanging triple pendulum gave 1043 where `fourier:50`
    /// gives 1.01: the minimiser truncated the low terms that carry the move.)
    #[test]
    fn a_larger_nested_basis_never_has_a_larger_objective(
        (plant, (small, large)) in (1usize..=4, any::<bool>()).prop_flat_map(|(n, inverted)| (
            (proptest::collection::vec(0.3f64..3.0, n), Just(inverted)).prop_map(move |(l, inv)| {
                let o = if inv { Orientation::Inverted } else { Orientation::Hanging };
                chain(&l, &vec![1.0; l.len()], o)
            }),
            arb_nested(n),
        )),
        d in 0.1f64..3.0,
        tf_periods in 0.5f64..3.0,
    ) {
        // the move spans a fraction to a few periods of the slowest mode (beyond, an inverted
        // chain's designs are e^{ω tf} ill-conditioned, refused as such)
        let tf = tf_periods * std::f64::consts::TAU / plant.modes()[0].omega();
        let mv = Move::new(d, tf).unwrap();
        let solve = |name: &str| {
            LinearDesign::with_shared_ansatz(plant.clone(), mv, bases::from_name(name).unwrap().into())
                .solve()
        };
        let (Ok(a), Ok(b)) = (solve(&small), solve(&large)) else {
            // a design refused with a typed error is no answer to compare
            return Ok(());
        };
        let (ea, eb) = (acceleration_energy(&a), acceleration_energy(&b));
        prop_assert!(
            eb <= ea * (1.0 + 1e-6) + 1e-12,
            "{small}: {ea:e}, {large}: {eb:e} ({} links, tf = {tf})",
            plant.links()
        );
        // the reported objective is the energy of the motion
        let reported = b.report().objective_value.unwrap();
        prop_assert!((reported - eb).abs() <= 1e-6 * eb, "{large}: {reported:e} vs {eb:e}");
    }
}
