use proptest::prelude::*;

use super::*;
use crate::{bases, LinearDesign};

fn hoist(d: f64, tf: f64, l0: f64, l1: f64) -> HoistMove {
    let rope = HoistProfile::new(l0, l1, 0.0, tf).unwrap();
    HoistMove::new(Move::new(d, tf).unwrap(), rope, 9.81).unwrap()
}

#[test]
fn at_constant_length_the_load_path_is_the_hanging_degree_7_design() {
    let m = hoist(20.0, 20.0, 8.0, 8.0);
    let p = LinearDesign::new(
        Pendulum::new(8.0)
            .unwrap()
            .with_orientation(Orientation::Hanging),
        Move::new(20.0, 20.0).unwrap(),
        bases::Polynomial::paper(),
    )
    .solve()
    .unwrap();
    for i in 0..=200 {
        let t = 20.0 * i as f64 / 200.0;
        let (a, b) = (m.cart(t), p.cart(t));
        assert!((a.position - b.position).abs() < 1e-12 * 20.0, "{t}");
        assert!((a.velocity - b.velocity).abs() < 1e-12, "{t}");
        assert!((a.acceleration - b.acceleration).abs() < 1e-12, "{t}");
        assert!((a.jerk - b.jerk).abs() < 1e-11, "{t}");
    }
}

#[test]
fn the_step_peaks_are_the_closed_forms() {
    let r = HoistProfile::new(8.0, 3.0, 2.0, 12.0).unwrap();
    let (mut v, mut a) = (0.0f64, 0.0f64);
    for i in 0..=100_000 {
        let s = r.state(2.0 + 10.0 * i as f64 / 100_000.0);
        v = v.max(s.velocity.abs());
        a = a.max(s.acceleration.abs());
    }
    let p = r.peaks();
    assert!((p.velocity - v).abs() < 1e-9 * v, "{} {v}", p.velocity);
    assert!(
        (p.acceleration - a).abs() < 1e-8 * a,
        "{} {a}",
        p.acceleration
    );
    // at rest before and after, with the end lengths
    assert_eq!(r.state(1.0).position, 8.0);
    assert_eq!(r.state(13.0).position, 3.0);
    assert_eq!(r.state(13.0).velocity, 0.0);
}

#[test]
fn a_slack_rope_and_broken_limits_are_refused() {
    // 5 m in 1 s: peak l'' = 5·7.51 m/s² > g
    let r = HoistProfile::new(8.0, 3.0, 0.0, 1.0).unwrap();
    let mv = Move::new(1.0, 1.0).unwrap();
    assert!(matches!(
        HoistMove::new(mv, r, 9.81),
        Err(HoistError::Slack { .. })
    ));
    let r = HoistProfile::new(8.0, 3.0, 0.0, 20.0).unwrap();
    // peak l' = 5·35/16/20 = 0.547 m/s
    assert!(matches!(
        r.check(9.81, Some(0.5), None),
        Err(HoistError::Limit { limit: "v-max", .. })
    ));
    assert!(r.check(9.81, Some(0.6), Some(0.1)).is_ok());
    assert!(matches!(
        r.check(9.81, None, Some(0.05)),
        Err(HoistError::Limit { limit: "a-max", .. })
    ));
    assert!(HoistProfile::new(8.0, -3.0, 0.0, 20.0).is_err());
    assert!(HoistProfile::new(8.0, 3.0, 5.0, 5.0).is_err());
    let late = HoistProfile::new(8.0, 3.0, 0.0, 21.0).unwrap();
    assert!(HoistMove::new(Move::new(20.0, 20.0).unwrap(), late, 9.81).is_err());
}

proptest! {
    /// The designed angle solves the linear model (T11.2) with the trolley of (T11.4) at every
    /// instant: `l θ'' + 2 l' θ' + g θ + x0'' = 0`.
    #[test]
    fn the_designed_angle_solves_the_linear_model(
        d in -30.0f64..30.0, tf in 8.0f64..40.0, l0 in 1.0f64..12.0, l1 in 1.0f64..12.0,
        a in 0.0f64..0.5, b in 0.5f64..1.0, s in 0.001f64..0.999,
    ) {
        let rope = HoistProfile::new(l0, l1, a * tf, b * tf).unwrap();
        prop_assume!(rope.peaks().acceleration < 5.0);
        let m = HoistMove::new(Move::new(d, tf).unwrap(), rope, 9.81).unwrap();
        let t = s * tf;
        let th = m.designed_angle(t);
        let mut l = [0.0; 3];
        rope.derivatives(t, &mut l);
        let c = m.cart(t);
        let residual = l[0] * th[2] + 2.0 * l[1] * th[1] + 9.81 * th[0] + c.acceleration;
        let scale = d.abs() / (tf * tf) * 100.0 + 1e-300;
        prop_assert!(residual.abs() <= 1e-12 * scale, "residual {residual:e}");
    }

    /// Velocity, acceleration and jerk are the derivatives of the position (central
    /// differences), and the move ends at rest at d.
    #[test]
    fn the_trolley_channel_is_consistent(
        d in -30.0f64..30.0, tf in 8.0f64..40.0, l0 in 1.0f64..12.0, l1 in 1.0f64..12.0,
        s in 0.01f64..0.99,
    ) {
        let m = hoist(d, tf, l0, l1);
        let t = s * tf;
        let h = 1e-4 * tf;
        // fourth-order central differences (error h⁴ x0^(k+5))
        let c = m.cart(t);
        let at = |k: f64| m.cart(t + k * h);
        let diff = |f: &dyn Fn(CartState) -> f64| {
            (-f(at(2.0)) + 8.0 * f(at(1.0)) - 8.0 * f(at(-1.0)) + f(at(-2.0))) / (12.0 * h)
        };
        // the trolley's derivatives grow with ε = l/(g tf²) times a1's higher derivatives
        let scale = d.abs() / tf * (1.0 + 1e4 * l0.max(l1) / (9.81 * tf * tf));
        prop_assert!((diff(&|x| x.position) - c.velocity).abs() <= 1e-7 * scale);
        prop_assert!((diff(&|x| x.velocity) - c.acceleration).abs() <= 1e-7 * scale / tf);
        prop_assert!((diff(&|x| x.acceleration) - c.jerk).abs() <= 1e-7 * scale / (tf * tf));
        prop_assert!(crate::verify_end_conditions(&m, d).is_ok());
        prop_assert_eq!(m.channel(Channel::RopeLength, tf).unwrap().position, l1);
    }
}
