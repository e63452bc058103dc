//! Runs from a start state and judged against an end state (`docs/theory.md` (T12.8)–(T12.10)):
//! the simulator's figures are checked against a classical Runge–Kutta of the exact and the
//! linear pendulum written here.

use proptest::prelude::*;
use sta_core::bases::Polynomial;
use sta_core::{Boundary, CartMotion, EndState, LinearDesign, Move, Orientation, Pendulum};
use sta_sim::{FallRule, SimSettings, Simulator};

/// `[θ, θ']` at tf of the pendulum driven by `motion` from `start`, by RK4 on `steps` steps:
/// the exact model `l θ'' = σ g sin θ − x0'' cos θ` or its linearisation.
fn rk4(
    p: &Pendulum,
    motion: &dyn CartMotion,
    start: [f64; 2],
    exact: bool,
    steps: usize,
) -> [f64; 2] {
    let tf = motion.duration();
    let h = tf / steps as f64;
    let (sg, l) = (p.sigma() * p.g(), p.l());
    let f = |t: f64, s: [f64; 2]| {
        let a = motion.acceleration(t);
        let dd = if exact {
            (sg * s[0].sin() - a * s[0].cos()) / l
        } else {
            (sg * s[0] - a) / l
        };
        [s[1], dd]
    };
    let mut s = start;
    for k in 0..steps {
        let t = k as f64 * h;
        let add = |s: [f64; 2], k: [f64; 2], c: f64| [s[0] + c * k[0], s[1] + c * k[1]];
        let k1 = f(t, s);
        let k2 = f(t + h / 2.0, add(s, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(s, k2, h / 2.0));
        let k4 = f(t + h, add(s, k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    s
}

fn swinging(theta_deg: f64, omega_deg_s: f64, d: f64, end_v: f64) -> Boundary {
    Boundary {
        start: EndState {
            theta: vec![theta_deg.to_radians()],
            omega: vec![omega_deg_s.to_radians()],
            ..EndState::default()
        },
        end: EndState {
            v: end_v,
            ..EndState::rest(d)
        },
    }
}

fn tight() -> Simulator {
    Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-15)).unwrap()
}

#[test]
fn a_swinging_start_is_simulated_from_its_state_and_judged_by_its_end() {
    let p = Pendulum::new(5.0)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let mv = Move::new(10.0, 8.0).unwrap();
    for end_v in [0.0, 0.5] {
        let b = swinging(5.0, -3.0, 10.0, end_v);
        let design = LinearDesign::new(p, mv, Polynomial::paper())
            .with_boundary(b.clone())
            .unwrap()
            .solve()
            .unwrap();
        let sim = tight().between(&b).unwrap();
        let lin = sim.simulate_linear(&design, &p).unwrap();
        let e = lin.end_state_error.clone().unwrap();
        assert!(e.max_link() < 1e-12, "{e:?}");
        assert!(
            e.cart_position_m < 1e-10 && e.cart_velocity_m_s < 1e-11,
            "{e:?}"
        );
        // the linear model's end agrees with an RK4 of it from the same start
        let start = [b.start.theta(0), b.start.omega(0)];
        let mine = rk4(&p, &design, start, false, 20_000);
        assert!((mine[0] - lin.theta_final).abs() < 1e-10);
        assert!((mine[1] - lin.theta_dot_final).abs() < 1e-10);
        // the exact model: the same end as the RK4 of the exact equation from the start
        let exact = sim.simulate(&design, &p).unwrap();
        let mine = rk4(&p, &design, start, true, 20_000);
        assert!(
            (mine[0] - exact.theta_final).abs() < 1e-9,
            "{mine:?} {exact:?}"
        );
        assert!((mine[1] - exact.theta_dot_final).abs() < 1e-9);
        let e = exact.end_state_error.clone().unwrap();
        assert_eq!(e.theta_rad, vec![exact.theta_final.abs()]);
        // a 5° start is not a rest start: the design with the start ignored is far off
        let from_rest = tight().simulate(&design, &p).unwrap();
        assert!((from_rest.theta_final - exact.theta_final).abs() > 1e-3);
        assert!(from_rest.end_state_error.is_none());
        // the trace starts at the start state
        let (_, _, trace) = sim.trace(&design, &p, 5).unwrap();
        assert_eq!(trace.theta[0], b.start.theta(0));
        assert_eq!(trace.theta_linear_dot[0], b.start.omega(0));
    }
}

#[test]
fn a_start_beyond_the_fall_angle_is_judged_by_its_end_state() {
    let p = Pendulum::new(1.0).unwrap();
    let mv = Move::new(0.1, 2.0).unwrap();
    let design = LinearDesign::new(p, mv, Polynomial::paper())
        .solve()
        .unwrap();
    let mut b = Boundary::rest_to_rest(&mv);
    b.start.theta = vec![std::f64::consts::PI];
    let sim = tight().between(&b).unwrap();
    let out = sim.simulate(&design, &p).unwrap();
    assert!(!out.fell(), "a swing-up start is not a fall at t = 0");
    let e = out.end_state_error.unwrap();
    // hanging down (π) under a small move it stays near π: far from the upright end state
    assert!(e.theta_rad[0] > 3.0, "{e:?}");
    // a start near upright falls under the rule and not with it off
    let mut near = Boundary::rest_to_rest(&mv);
    near.start.theta = vec![0.3];
    assert!(tight()
        .between(&near)
        .unwrap()
        .simulate(&design, &p)
        .unwrap()
        .fell());
    let off = Simulator::new(SimSettings::default().fall_rule(FallRule::Off))
        .unwrap()
        .between(&near)
        .unwrap();
    let out = off.simulate(&design, &p).unwrap();
    assert!(!out.fell());
    assert!(out.end_state_error.is_some());
}

#[test]
fn a_boundary_with_more_links_than_the_plant_is_refused() {
    let p = Pendulum::new(1.0).unwrap();
    let mv = Move::new(0.1, 2.0).unwrap();
    let design = LinearDesign::new(p, mv, Polynomial::paper())
        .solve()
        .unwrap();
    let mut b = Boundary::rest_to_rest(&mv);
    b.start.theta = vec![0.1, 0.2];
    let sim = tight().between(&b).unwrap();
    assert!(sim.simulate(&design, &p).is_err());
    b.start.theta = vec![f64::NAN];
    assert!(tight().between(&b).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Any start state: the run either ends with finite figures or is refused, never a NaN.
    #[test]
    fn random_start_states_give_finite_figures(
        theta in -3.5f64..3.5, omega in -3.0f64..3.0, hanging in any::<bool>(),
    ) {
        let o = if hanging { Orientation::Hanging } else { Orientation::Inverted };
        let p = Pendulum::new(2.0).unwrap().with_orientation(o);
        let mv = Move::new(1.0, 3.0).unwrap();
        let mut b = Boundary::rest_to_rest(&mv);
        b.start.theta = vec![theta];
        b.start.omega = vec![omega];
        let design = LinearDesign::new(p, mv, Polynomial::paper()).solve().unwrap();
        let sim = Simulator::new(SimSettings::default()).unwrap().between(&b).unwrap();
        if let Ok(out) = sim.simulate(&design, &p) {
            prop_assert!(out.theta_final.is_finite() && out.theta_dot_final.is_finite());
            prop_assert!(out.excitation_energy.is_finite());
            if let Some(e) = &out.end_state_error {
                prop_assert!(e.max_link().is_finite());
            }
        }
        let lin = sim.simulate_linear(&design, &p).unwrap();
        prop_assert!(lin.end_state_error.unwrap().max_link().is_finite());
    }
}
