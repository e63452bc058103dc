//! The simulators against closed forms, conservation laws and the upstream integrator bug.

use ode_solvers::{Dop853, System, Vector1, Vector2};
use proptest::prelude::*;
use sta_core::{bases, CartMotion, CartState, LinearDesign, Move, Orientation, Pendulum, Plant};
use sta_sim::{Formulation, SimSettings, Simulator};

/// A cart that never moves.
struct Still(f64, Pendulum);
impl Still {
    fn new(tf: f64) -> Self {
        Still(tf, Pendulum::new(1.0).unwrap())
    }
}
impl CartMotion for Still {
    fn duration(&self) -> f64 {
        self.0
    }
    fn cart(&self, _t: f64) -> CartState {
        CartState::default()
    }
    fn reference(&self, _t: f64, out: &mut [[f64; 3]]) {
        out.iter_mut().for_each(|o| *o = [0.0; 3]);
    }
    fn plant(&self) -> &dyn Plant {
        &self.1
    }
    fn label(&self) -> String {
        "still".into()
    }
}

/// The design's reference angle 1 at `t`.
fn reference_angle(m: &impl CartMotion, t: f64) -> f64 {
    let mut r = vec![[0.0; 3]; m.plant().coordinates()];
    m.reference(t, &mut r);
    r[0][0]
}

fn design(l: f64, d: f64, tf: f64, o: Orientation, ansatz: &str) -> (Pendulum, sta_core::Protocol) {
    let p = Pendulum::new(l).unwrap().with_orientation(o);
    (
        p,
        LinearDesign::new(
            p,
            Move::new(d, tf).unwrap(),
            bases::from_name(ansatz).unwrap(),
        )
        .solve()
        .unwrap(),
    )
}

#[test]
fn free_pendulum_conserves_energy() {
    // hanging, from 2 rad at rest: E = ½ l θ'² − g cos θ is constant; over 20 s ≈ 3 periods
    let p = Pendulum::new(1.5)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let (_, _, trace) = sim.trace(&Still::new(20.0), &p, 401).unwrap();
    let energy = |th: f64, w: f64| 0.5 * p.l() * w * w - p.g() * th.cos();
    assert!(
        trace.theta.iter().all(|t| t.abs() < 1e-14),
        "from rest it stays at rest"
    );
    let out = sim
        .simulate_from(&Still::new(20.0), &p, &[2.0], &[0.0])
        .unwrap();
    let e = energy(out.theta_final, out.theta_dot_final);
    let e_start = energy(2.0, 0.0);
    assert!(
        (e - e_start).abs() < 1e-9 * e_start.abs(),
        "{e} vs {e_start}"
    );
    assert!(
        (out.max_abs_theta - 2.0).abs() < 1e-9,
        "amplitude {}",
        out.max_abs_theta
    );
}

#[test]
fn inverted_free_pendulum_falls_at_the_closed_form_time() {
    // from θ0 at rest, the inverted pendulum reaches π/2 at
    // t = √(l/g) ∫_{θ0}^{π/2} dθ / √(2(cos θ0 − cos θ)), evaluated by a substitution that removes
    // the endpoint singularity (θ = θ0 + (π/2 − θ0) s², dθ = 2 (π/2 − θ0) s ds)
    let (l, th0) = (2.0, 0.3);
    let p = Pendulum::new(l).unwrap();
    let rule = sta_core::quadrature::GaussLegendre::new(200);
    let span = std::f64::consts::FRAC_PI_2 - th0;
    let integral = rule.integrate(|s| {
        let th = th0 + span * s * s;
        let ds = 2.0 * span * s;
        if s == 0.0 {
            0.0
        } else {
            ds / (2.0 * (th0.cos() - th.cos())).sqrt()
        }
    });
    let t_fall = (l / p.g()).sqrt() * integral;
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let out = sim
        .simulate_from(&Still::new(10.0), &p, &[th0], &[0.0])
        .unwrap();
    let got = out.fell_at.expect("falls");
    assert!((got - t_fall).abs() < 1e-8 * t_fall, "{got} vs {t_fall}");
    assert!(out.fictitious.is_none());
}

#[test]
fn trace_follows_the_linear_closed_form() {
    // on the linear model, q = α exactly when the pendulum starts at rest (T2.1)
    let (p, protocol) = design(10.0, 2.0, 6.0, Orientation::Inverted, "poly7");
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let (_, _, trace) = sim.trace(&protocol, &p, 121).unwrap();
    for (i, &t) in trace.t.iter().enumerate() {
        let want = reference_angle(&protocol, t);
        assert!(
            (trace.theta_linear[i] - want).abs() < 1e-9,
            "t = {t}: {} vs {want}",
            trace.theta_linear[i]
        );
    }
}

#[test]
fn trace_agrees_with_the_final_figures() {
    let (p, protocol) = design(10.0, 5.0, 6.0, Orientation::Inverted, "poly7");
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let (traced, _, trace) = sim.trace(&protocol, &p, 301).unwrap();
    let out = sim.simulate(&protocol, &p).unwrap();
    assert_eq!(traced.theta_final, out.theta_final);
    let last = *trace.theta.last().unwrap();
    assert!((last - out.theta_final).abs() < 1e-12);
    let sampled_max = trace.theta.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    assert!(out.max_abs_theta >= sampled_max && out.max_abs_theta - sampled_max < 1e-4);
}

struct TimeDependent;
impl System<f64, Vector1<f64>> for TimeDependent {
    fn system(&self, t: f64, _y: &Vector1<f64>, dy: &mut Vector1<f64>) {
        dy[0] = (3.0 * t).cos() * 3.0;
    }
}
struct TimeInState;
impl System<f64, Vector2<f64>> for TimeInState {
    fn system(&self, _t: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
        dy[0] = (3.0 * y[1]).cos() * 3.0;
        dy[1] = 1.0;
    }
}

/// ode_solvers 0.6.2's DOP853 evaluates stage 12 at the wrong time for a right-hand side that
/// depends on t. The simulator therefore carries t in the state. When this test fails upstream
/// has been fixed, and the workaround in `simulator.rs` can go.
#[test]
fn dop853_time_dependence_upstream() {
    let (rtol, atol) = (1e-12, 1e-14);
    let exact = (3.0f64 * 5.0).sin();
    let mut direct = Dop853::new(TimeDependent, 0.0, 5.0, 5.0, Vector1::new(0.0), rtol, atol);
    let direct_err = match direct.integrate() {
        Ok(_) => (direct.y_out().last().unwrap()[0] - exact).abs(),
        Err(_) => f64::INFINITY,
    };
    let mut carried = Dop853::new(
        TimeInState,
        0.0,
        5.0,
        5.0,
        Vector2::new(0.0, 0.0),
        rtol,
        atol,
    );
    carried.set_output(ode_solvers::dop_shared::OutputType::Sparse);
    carried.integrate().unwrap();
    let carried_err = (carried.y_out().last().unwrap()[0] - exact).abs();
    assert!(carried_err < 1e-10, "workaround accurate: {carried_err}");
    assert!(
        direct_err > 1e3 * carried_err.max(1e-13),
        "upstream still wrong: {direct_err} vs {carried_err}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The linear model ends at rest for every linear design (T2.1), up to the integrator's
    /// tolerance amplified by e^{ω tf}.
    #[test]
    fn linear_model_ends_at_rest(
        d in -10.0f64..10.0,
        l in 0.5f64..20.0,
        u in 2.0f64..12.0,
        o in prop_oneof![Just(Orientation::Inverted), Just(Orientation::Hanging)],
        a in prop_oneof![Just("poly7"), Just("poly:9"), Just("poly:11")],
    ) {
        let tf = u * (l / 9.81f64).sqrt();
        let (p, protocol) = design(l, d, tf, o, a);
        let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
        let lin = sim.simulate_linear(&protocol, &p).unwrap();
        let scale = (0..100).map(|i| reference_angle(&protocol, tf * i as f64 / 100.0).abs()).fold(1e-3, f64::max);
        let amp = if o == Orientation::Inverted { u.exp() } else { 1.0 };
        prop_assert!(lin.theta_final.abs() < 1e-9 * scale * amp, "θ = {}", lin.theta_final);
        prop_assert!(lin.theta_dot_final.abs() * tf < 1e-9 * scale * amp, "θ' = {}", lin.theta_dot_final);
    }

    /// Θ depends on d/l and ω tf only (T3.3): (d, l, tf) → (k d, k l, √k tf) leaves it unchanged.
    #[test]
    fn scaling_law(d in 0.5f64..8.0, l in 2.0f64..20.0, u in 3.0f64..11.0, k in 0.25f64..4.0) {
        let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14).formulation(Formulation::Deviation)).unwrap();
        let tf = u * (l / 9.81f64).sqrt();
        let (p1, a) = design(l, d, tf, Orientation::Inverted, "poly7");
        let (p2, b) = design(k * l, k * d, k.sqrt() * tf, Orientation::Inverted, "poly7");
        let (o1, o2) = (sim.simulate(&a, &p1).unwrap(), sim.simulate(&b, &p2).unwrap());
        prop_assert_eq!(o1.fell(), o2.fell());
        if let (Some(t1), Some(t2)) = (o1.fictitious_angle_deg(), o2.fictitious_angle_deg()) {
            // integration error grows like e^{ω tf} (T6.2): allow rtol · e^{u} of the swing on top
            // of 1e-7 relative
            let swing = o1.max_abs_theta.to_degrees();
            let tol = 1e-7 * t1 + 1e-12 * u.exp() * swing;
            prop_assert!((t1 - t2).abs() <= tol, "{} vs {} (tolerance {:e})", t1, t2, tol);
        }
    }
}
