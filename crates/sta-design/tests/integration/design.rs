//! The facade against the methods it routes to, called directly.

use std::sync::Arc;

use sta_core::{bases, CartMotion, LinearDesign, Move, Orientation};
use sta_design::{design, DesignChoice, DesignSpec, Designer, PlantSpec};
use sta_optim::{DesignRequest, Limits, Objective};

fn close(a: &dyn CartMotion, b: &dyn CartMotion, what: &str) {
    close_to(a, b, what, 1e-10)
}

fn close_to(a: &dyn CartMotion, b: &dyn CartMotion, what: &str, tol: f64) {
    let tf = a.duration();
    for i in 0..=40 {
        let t = tf * i as f64 / 40.0;
        let (x, y) = (a.cart(t), b.cart(t));
        let s = 1.0 + y.position.abs() + y.acceleration.abs() + y.velocity.abs();
        assert!(
            (x.position - y.position).abs() < tol * s,
            "{what}: x at {t}"
        );
        assert!(
            (x.velocity - y.velocity).abs() < tol * s,
            "{what}: v at {t}"
        );
        assert!(
            (x.acceleration - y.acceleration).abs() < tol * s,
            "{what}: a at {t}: {} vs {}",
            x.acceleration,
            y.acceleration
        );
    }
}

/// The scaled unit solution is the full solve  for pendulums and chains of both orientations
/// and every basis family, on many moves of one designer.
#[test]
fn cached_closed_form_matches_the_full_solve() {
    for name in [
        "poly7",
        "poly:9",
        "fourier:8",
        "poly:11",
        "bernstein:16",
        "poly:15",
    ] {
        let designer = Designer::new(DesignChoice::named(name)).unwrap();
        for plant in [
            PlantSpec::pendulum(10.0),
            PlantSpec::pendulum(2.5).hanging(),
            PlantSpec::chain(vec![1.0, 0.7], vec![1.0, 2.0]),
            PlantSpec::chain(vec![1.0, 0.7, 0.4], vec![]).hanging(),
        ] {
            for (d, tf) in [(2.0, 6.0), (-0.3, 2.5), (1.0, 9.0)] {
                let mv = Move::new(d, tf).unwrap();
                let model = plant.build().unwrap();
                let direct =
                    LinearDesign::shared(model, mv, bases::from_name(name).unwrap().into()).solve();
                let via = designer.design(&plant, mv);
                match (direct, via) {
                    // degree-15 monomials solve to about 1e-8 whatever the route
                    (Ok(a), Ok(b)) => close_to(
                        &a,
                        b.motion(),
                        &format!("{name} {plant:?} {d} {tf}"),
                        if name == "poly:15" { 1e-7 } else { 1e-10 },
                    ),
                    // too few coefficients for the chain: the same typed error both ways
                    (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                    (a, b) => panic!(
                        "{name} {plant:?}: {:?} vs {:?}",
                        a.err(),
                        b.err().map(|e| e.to_string())
                    ),
                }
            }
        }
    }
}

#[test]
fn optimised_route_is_the_optimisers_own_design() {
    let plant = PlantSpec::chain(vec![1.0, 1.0], vec![]).hanging();
    let choice = DesignChoice::named("bernstein:24")
        .objective(Objective::PeakAcceleration)
        .limits(Limits::none().with_theta_max_deg(15.0));
    let via = design(&DesignSpec::new(plant.clone(), 2.0, 3.0).with_choice(choice)).unwrap();
    let direct = DesignRequest::shared(
        plant.build().unwrap(),
        Move::new(2.0, 3.0).unwrap(),
        "bernstein:24",
    )
    .with_objective(Objective::PeakAcceleration)
    .with_limits(Limits::none().with_theta_max_deg(15.0))
    .solve()
    .unwrap();
    close(&direct.protocol, via.motion(), "optimised");
    assert_eq!(via.figures().coefficients_of, "z");
}

#[test]
fn exact_route_and_its_limits() {
    let d = design(
        &DesignSpec::new(PlantSpec::pendulum(10.0), 10.0, 6.0)
            .with_choice(DesignChoice::named("exact")),
    )
    .unwrap();
    assert!(d.is_exact());
    assert!((d.motion().cart(6.0).position - 10.0).abs() < 1e-9);
    // options the exact design does not take: input errors (exit 2)
    let e = Designer::new(DesignChoice::named("exact").objective(Objective::PeakAcceleration))
        .unwrap_err();
    assert_eq!(e.exit_code(), 2);
    // a chain's exact design is by shooting; the cart conditions hold by construction
    let chain = PlantSpec::chain(vec![1.0, 1.0], vec![]).hanging();
    let d =
        design(&DesignSpec::new(chain.clone(), 2.0, 3.0).with_choice(DesignChoice::named("exact")))
            .unwrap();
    assert!(d.is_exact());
    assert!((d.motion().cart(3.0).position - 2.0).abs() < 1e-9);
    assert!(matches!(
        d.figures().method,
        sta_design::report::MethodFigures::Shooting { shooting_segments, .. } if shooting_segments >= 1
    ));
    // robust shooting is designed (T8.7); a basis for shooting is refused (exit 2)
    let d = design(
        &DesignSpec::new(chain.clone(), 2.0, 3.0)
            .with_choice(DesignChoice::named("exact").robust()),
    )
    .unwrap();
    assert!(d.is_exact());
    assert!((d.motion().cart(3.0).position - 2.0).abs() < 1e-9);
    let e = design(
        &DesignSpec::new(chain.clone(), 2.0, 3.0).with_choice(DesignChoice::named("exact:poly:9")),
    )
    .unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
}

#[test]
fn bad_descriptions_are_input_errors() {
    for plant in [
        PlantSpec::chain(vec![], vec![]),
        PlantSpec::chain(vec![1.0, 2.0], vec![1.0]),
        PlantSpec::chain(vec![1.0, -2.0], vec![]),
        PlantSpec::chain(vec![1.0], vec![0.0]),
        PlantSpec::pendulum(f64::NAN),
    ] {
        let e = design(&DesignSpec::new(plant.clone(), 1.0, 2.0)).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{plant:?}: {e}");
    }
    assert_eq!(
        Designer::new(DesignChoice::named("poly:8"))
            .unwrap_err()
            .exit_code(),
        2
    );
    // too few coefficients for a double pendulum
    let e = design(
        &DesignSpec::new(PlantSpec::chain(vec![1.0, 1.0], vec![]), 1.0, 2.0)
            .with_choice(DesignChoice::named("poly7")),
    )
    .unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    // robust without room, caught once before a sweep
    let r = Designer::new(DesignChoice::named("poly:9").robust()).unwrap();
    assert!(r.check_structure(&PlantSpec::pendulum(10.0)).is_err());
    assert!(Designer::new(DesignChoice::named("bernstein:16").robust())
        .unwrap()
        .check_structure(&PlantSpec::pendulum(10.0))
        .is_ok());
}

#[test]
fn default_ansatz_is_the_unique_polynomial() {
    assert_eq!(PlantSpec::pendulum(1.0).default_ansatz(), "poly7");
    assert_eq!(
        PlantSpec::chain(vec![1.0; 2], vec![]).default_ansatz(),
        "poly:11"
    );
    assert_eq!(
        PlantSpec::chain(vec![1.0; 3], vec![]).default_ansatz(),
        "poly:15"
    );
    assert_eq!(
        PlantSpec::chain(vec![1.0; 4], vec![]).default_ansatz(),
        "bernstein:19"
    );
    let d = design(&DesignSpec::new(
        PlantSpec::chain(vec![1.0; 4], vec![]).with_system(Orientation::Hanging),
        1.0,
        4.0,
    ))
    .unwrap();
    let _ = Arc::new(d.motion().duration());
    assert!((d.motion().cart(4.0).position - 1.0).abs() < 1e-9);
}
