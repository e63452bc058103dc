//! The 2-D crane's designs (`docs/theory.md` §11.2): y at rest is the planar design, per-axis
//! limits leave a coupling error on the exact model, and the exact design by shooting with both
//! inputs ends at rest — checked by the test's own integration of the load in Cartesian
//! coordinates (a constrained point, not the Cardan angles of the simulator).

use sta_core::{CartMotion, Move};
use sta_design::crane2d::{design_exact, design_linear, Crane2dSpec, MagnitudeLimits};
use sta_design::{DesignChoice, Designer, PlantSpec};
use sta_optim::Limits;
use sta_sim::{SimSettings, Simulator, SwingState};

const G: f64 = 9.81;

fn tight() -> SimSettings {
    SimSettings::default().rtol(1e-12).atol(1e-15)
}

fn plant(l: f64) -> PlantSpec {
    PlantSpec::pendulum(l).hanging()
}

/// The load as a point on a sphere of radius `l` about the trolley, `r'' = −g ẑ − a + λ r`
/// with λ from `|r|² = l²` (`r·r'' + |r'|² = 0`), by RK4 on `steps` steps; returns at tf the
/// load's offset from below the trolley (m) and its speed relative to it (m/s), from rest.
fn cartesian_rest_error(x: &dyn CartMotion, y: &dyn CartMotion, l: f64, steps: usize) -> [f64; 2] {
    let tf = x.duration();
    let f = |t: f64, s: [f64; 6]| {
        let acc = [x.acceleration(t), y.acceleration(t), 0.0];
        let (r, v) = ([s[0], s[1], s[2]], [s[3], s[4], s[5]]);
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let push = [acc[0], acc[1], G];
        let lambda = (dot(r, push) - dot(v, v)) / dot(r, r);
        [
            v[0],
            v[1],
            v[2],
            -acc[0] + lambda * r[0],
            -acc[1] + lambda * r[1],
            -G + lambda * r[2],
        ]
    };
    let h = tf / steps as f64;
    let mut s = [0.0, 0.0, -l, 0.0, 0.0, 0.0];
    for k in 0..steps {
        let t = k as f64 * h;
        let add = |s: [f64; 6], k: [f64; 6], c: f64| std::array::from_fn(|i| s[i] + c * k[i]);
        let k1 = f(t, s);
        let k2 = f(t + h / 2.0, add(s, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(s, k2, h / 2.0));
        let k4 = f(t + h, add(s, k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    [
        s[0].hypot(s[1]),
        (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]).sqrt(),
    ]
}

/// The diagonal move of the issue: 10 m by 4 m with a bridge slower than its trolley.
fn per_axis_spec() -> Crane2dSpec {
    let mut spec = Crane2dSpec::new(
        plant(8.0),
        [10.0, 4.0],
        12.0,
        DesignChoice::named("bernstein:16"),
    );
    spec.choice[0].limits = Limits::none().with_a_max(0.5);
    spec.choice[1].limits = Limits::none().with_a_max(0.15);
    spec
}

#[test]
fn with_y_at_rest_the_2d_design_is_the_planar_one() {
    let spec = Crane2dSpec::new(plant(5.0), [10.0, 0.0], 8.0, DesignChoice::default());
    let trolley = design_linear(&spec).unwrap();
    let planar = Designer::default_design()
        .design(&plant(5.0), Move::new(10.0, 8.0).unwrap())
        .unwrap();
    for t in [0.0, 1.7, 4.0, 8.0] {
        assert_eq!(trolley.x.cart(t), planar.motion().cart(t));
        assert_eq!(trolley.y.cart(t).position, 0.0);
    }
    let p = spec.pendulum().unwrap();
    let (o, _) = trolley
        .simulate(&p, SwingState::default(), &tight(), &[])
        .unwrap();
    let sim = Simulator::new(tight()).unwrap();
    let out = sim.simulate(planar.motion(), &p).unwrap();
    let (a, b) = (
        o.fictitious_angle_deg().unwrap(),
        out.fictitious.unwrap().degrees().unwrap(),
    );
    assert!((a - b).abs() < 1e-10, "{a} against {b}");
}

#[test]
fn per_axis_limits_couple_the_axes_and_the_exact_design_removes_it() {
    let spec = per_axis_spec();
    let p = spec.pendulum().unwrap();
    let linear = design_linear(&spec).unwrap();
    let peaks = [&linear.x, &linear.y].map(|m| sta_core::CartFigures::measure(m.as_ref(), 2001));
    assert!(peaks[0].peak_acceleration <= 0.5 + 1e-9);
    assert!(peaks[1].peak_acceleration <= 0.15 + 1e-9);
    // the profiles are not proportional: the y axis's limit binds
    let ratio = |t: f64| linear.y.cart(t).position / linear.x.cart(t).position;
    assert!((ratio(3.0) - ratio(9.0)).abs() > 1e-3);
    let (o, _) = linear
        .simulate(&p, SwingState::default(), &tight(), &[])
        .unwrap();
    // on the linear model each axis ends at rest; the exact model shows the coupling
    let lin = o.linear_end;
    assert!([lin.alpha, lin.beta, lin.alpha_dot, lin.beta_dot]
        .iter()
        .all(|v| v.abs() < 1e-10));
    let coupling = cartesian_rest_error(linear.x.as_ref(), linear.y.as_ref(), 8.0, 4000);
    assert!(coupling[0] > 1e-6, "{coupling:?}");
    let exact = design_exact(&spec, &tight()).unwrap();
    assert!(exact.residual <= 1e-9);
    let (e, _) = exact
        .trolley
        .simulate(&p, SwingState::default(), &tight(), &[])
        .unwrap();
    let end = e.end;
    assert!([end.alpha, end.beta, end.alpha_dot, end.beta_dot]
        .iter()
        .all(|v| v.abs() <= 1e-9));
    // the trolley still ends at rest at (10, 4)
    for (m, d) in [(&exact.trolley.x, 10.0), (&exact.trolley.y, 4.0)] {
        let c = m.cart(12.0);
        assert!((c.position - d).abs() < 1e-9 && c.velocity.abs() < 1e-10);
    }
    // the test's own model agrees: the load ends below the trolley, at rest
    let check = cartesian_rest_error(
        exact.trolley.x.as_ref(),
        exact.trolley.y.as_ref(),
        8.0,
        4000,
    );
    assert!(
        check[0] < 1e-3 * coupling[0] && check[1] < 1e-8,
        "{check:?} against {coupling:?}"
    );
}

#[test]
fn a_start_swinging_out_of_the_plane_ends_at_rest_with_the_exact_design() {
    let mut spec = Crane2dSpec::new(plant(5.0), [10.0, 4.0], 10.0, DesignChoice::default());
    spec.start = SwingState {
        beta: 3f64.to_radians(),
        ..SwingState::default()
    };
    let p = spec.pendulum().unwrap();
    let exact = design_exact(&spec, &tight()).unwrap();
    let (e, _) = exact
        .trolley
        .simulate(&p, spec.start, &tight(), &[])
        .unwrap();
    assert!(e.fictitious_angle_deg().unwrap() < 1e-6);
    let (l, _) = design_linear(&spec)
        .unwrap()
        .simulate(&p, spec.start, &tight(), &[])
        .unwrap();
    assert!(l.fictitious_angle_deg().unwrap() > 1e-4);
}

#[test]
fn magnitude_limits_split_along_the_line_and_refuse_a_swinging_start() {
    let mut spec = Crane2dSpec::new(
        plant(8.0),
        [10.0, 4.0],
        12.0,
        DesignChoice::named("bernstein:16"),
    );
    spec.magnitude = MagnitudeLimits {
        a_max: Some(0.45),
        ..MagnitudeLimits::default()
    };
    let trolley = design_linear(&spec).unwrap();
    let [_, a, _] = trolley.peak_magnitudes(4001);
    assert!(a <= 0.45 + 1e-9 && a > 0.44, "{a}");
    spec.start.alpha = 0.01;
    let e = design_linear(&spec).err().unwrap();
    assert!(e.to_string().contains("--a-max-norm"));
    let inverted = Crane2dSpec::new(
        PlantSpec::pendulum(8.0),
        [1.0, 1.0],
        5.0,
        DesignChoice::default(),
    );
    assert!(design_linear(&inverted).is_err());
    let planar_exact = Crane2dSpec::new(plant(8.0), [1.0, 1.0], 5.0, DesignChoice::named("exact"));
    let e = design_linear(&planar_exact).err().unwrap();
    assert!(e.to_string().contains("2-D exact design"), "{e}");
}
