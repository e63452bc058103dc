//! The force on the cart (`docs/theory.md` §10.3, (T10.20)–(T10.23)): the inverse dynamics
//! against Newton written per body, the linear model's force figures against a quadrature of
//! the design's own linear-model angles, the trace's series, and the force-driven run (T10.22)
//! on hanging and inverted chains.

use proptest::prelude::*;
use sta_core::{
    bases::Polynomial, CartMotion, Chain, LinearDesign, Move, Orientation, Plant, Protocol,
};
use sta_sim::{SimError, SimSettings, Simulator};

fn simulator() -> Simulator {
    Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap()
}

fn on_cart(l: &[f64], m: &[f64], o: Orientation, mass: f64, friction: f64) -> Chain {
    Chain::new(l.to_vec(), m.to_vec())
        .unwrap()
        .with_orientation(o)
        .with_cart(mass, friction)
        .unwrap()
}

fn unique_design(c: &Chain, d: f64, tf: f64) -> Protocol {
    let degree = 4 * c.links() + 3;
    LinearDesign::new(
        c.clone(),
        Move::new(d, tf).unwrap(),
        Polynomial::new(degree).unwrap(),
    )
    .solve()
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// (T10.20) is Newton's second law for the horizontal motion of every body: the cart's
    /// `M_c u`, friction, and each point mass at `x0 + Σ_{j≤k} l_j sin θ_j`.
    #[test]
    fn the_inverse_dynamics_is_newton_per_body(
        n in 1usize..=3,
        l in prop::array::uniform3(0.2f64..3.0),
        m in prop::array::uniform3(0.1f64..5.0),
        q in prop::array::uniform3(-1.2f64..1.2),
        qd in prop::array::uniform3(-2.0f64..2.0),
        qdd in prop::array::uniform3(-5.0f64..5.0),
        (mass, friction, v, u) in (0.0f64..10.0, 0.0f64..2.0, -1.0f64..1.0, -3.0f64..3.0),
        hanging in any::<bool>(),
    ) {
        let o = if hanging { Orientation::Hanging } else { Orientation::Inverted };
        let c = on_cart(&l[..n], &m[..n], o, mass, friction);
        let f = c.cart_force(&q[..n], &qd[..n], &qdd[..n], v, u).unwrap();
        let mut newton = mass * u + friction * v;
        for (k, mk) in m.iter().enumerate().take(n) {
            let accel: f64 = (0..=k)
                .map(|j| l[j] * (qdd[j] * q[j].cos() - qd[j] * qd[j] * q[j].sin()))
                .sum();
            newton += mk * (u + accel);
        }
        prop_assert!((f - newton).abs() <= 1e-12 * newton.abs().max(1.0), "{f} vs {newton}");
        let model = c.cart_force_model().unwrap();
        prop_assert!((model.mass - mass - m[..n].iter().sum::<f64>()).abs() < 1e-12);
        prop_assert_eq!(model.friction, friction);
    }
}

#[test]
fn the_linear_force_figures_match_a_quadrature_of_the_designs_angles() {
    let (mass, friction) = (4.0, 0.7);
    let c = on_cart(
        &[2.0, 1.0],
        &[1.0, 0.5],
        Orientation::Hanging,
        mass,
        friction,
    );
    let design = unique_design(&c, 1.5, 4.0);
    let sim = simulator();
    let (exact, linear, trace) = sim.trace(&design, &c, 401).unwrap();
    let figures = linear.force.expect("a cart with a mass");
    let h = c.first_moments().to_vec();
    let total = mass + 1.5;
    let force = |t: f64| {
        let cart = design.cart(t);
        let mut r = [[0.0; 3]; 2];
        design.reference(t, &mut r);
        total * cart.acceleration + friction * cart.velocity + h[0] * r[0][2] + h[1] * r[1][2]
    };
    // Simpson's rule on 40001 points
    let (n, tf) = (40_000, 4.0);
    let dt = tf / n as f64;
    let (mut energy, mut work, mut peak) = (0.0, 0.0, 0.0_f64);
    for i in 0..=n {
        let t = i as f64 * dt;
        let f = force(t);
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        energy += w * f * f * dt / 3.0;
        work += w * (f * design.cart(t).velocity).max(0.0) * dt / 3.0;
        peak = peak.max(f.abs());
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(figures.force_energy_n2_s, energy) < 1e-9,
        "{figures:?} {energy}"
    );
    assert!(
        rel(figures.positive_work_j, work) < 1e-7,
        "{figures:?} {work}"
    );
    assert!(rel(figures.peak_force_n, peak) < 1e-7, "{figures:?} {peak}");
    // the trace's linear series is the same force at its instants
    for (j, &t) in trace.t.iter().enumerate() {
        assert!((trace.force_linear_n[j] - force(t)).abs() < 1e-7 * peak);
    }
    // the hanging chain stays near rest: the exact force is close to the linear one
    let e = exact.force.unwrap();
    assert!(
        rel(e.peak_force_n, figures.peak_force_n) < 0.05,
        "{e:?} {figures:?}"
    );
    assert_eq!(trace.force_n.len(), trace.t.len());
}

#[test]
fn a_designed_force_drives_the_free_cart_to_d_at_rest() {
    let sim = simulator();
    for (l, m, o, d, tf) in [
        (
            vec![1.0, 1.0],
            vec![1.0, 1.0],
            Orientation::Hanging,
            2.0,
            3.0,
        ),
        (
            vec![5.0, 2.0, 1.0],
            vec![2.0, 1.0, 0.5],
            Orientation::Hanging,
            4.0,
            8.0,
        ),
    ] {
        let c = on_cart(&l, &m, o, 3.0, 0.4);
        let design = unique_design(&c, d, tf);
        let reference = sim.simulate(&design, &c).unwrap();
        let force = sim.designed_force(&design, &c).unwrap();
        let run = sim.simulate_force_driven(&c, &force, tf).unwrap();
        assert!((run.cart_position_final_m - d).abs() < 1e-7, "{run:?}");
        assert!(run.cart_velocity_final_m_s.abs() < 1e-7, "{run:?}");
        // the chain ends as it does under the prescribed motion
        for (a, b) in run.links.iter().zip(&reference.links) {
            assert!((a.theta_final - b.theta_final).abs() < 1e-7, "{a:?} {b:?}");
            assert!((a.theta_dot_final - b.theta_dot_final).abs() < 1e-7);
        }
    }
    // without a cart mass there is no force to drive by
    let bare = Chain::new(vec![1.0], vec![1.0]).unwrap();
    let design = unique_design(&bare, 1.0, 3.0);
    assert_eq!(
        sim.designed_force(&design, &bare).err(),
        Some(SimError::NoCartMass)
    );
    let zero = |_t: f64| 0.0;
    assert_eq!(
        sim.simulate_force_driven(&bare, &zero, 1.0).err(),
        Some(SimError::NoCartMass)
    );
}

#[test]
fn a_cart_needs_a_finite_non_negative_mass_and_friction_and_survives_rebuilding() {
    let c = Chain::new(vec![1.0], vec![1.0]).unwrap();
    for (mass, friction) in [
        (-1.0, 0.0),
        (f64::NAN, 0.0),
        (1.0, -0.1),
        (1.0, f64::INFINITY),
    ] {
        assert!(c.clone().with_cart(mass, friction).is_err());
    }
    let cart = c.with_cart(2.0, 0.5).unwrap();
    let rebuilt = cart
        .clone()
        .with_gravity(3.7)
        .unwrap()
        .with_orientation(Orientation::Hanging)
        .with_length_factor(1.1)
        .unwrap();
    assert_eq!(rebuilt.cart(), cart.cart());
    assert!(rebuilt.cart_force_model().is_some());
}
