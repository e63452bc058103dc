//! Tests of the chain: derived quantities, rigid links, damping, the flat forms and the
//! Jacobian against independent computations (`docs/theory.md` §7, §10).

use super::*;
use proptest::prelude::*;

fn chain(l: &[f64], m: &[f64], o: Orientation) -> Chain {
    Chain::new(l.to_vec(), m.to_vec())
        .unwrap()
        .with_orientation(o)
}

#[test]
fn the_closed_form_jacobian_matches_central_differences() {
    for (l, m, o) in [
        (vec![1.0, 0.7], vec![2.0, 1.0], Orientation::Inverted),
        (
            vec![0.5, 1.0, 0.8],
            vec![1.0, 3.0, 0.5],
            Orientation::Hanging,
        ),
        (vec![1.2], vec![1.0], Orientation::Inverted),
    ] {
        let plain = chain(&l, &m, o);
        let n = l.len();
        let rods = plain
            .clone()
            .with_bodies(
                l.iter().map(|x| 0.45 * x).collect(),
                l.iter().zip(&m).map(|(x, w)| w * x * x / 12.0).collect(),
            )
            .unwrap();
        let damped = rods
            .clone()
            .with_damping((0..n).map(|k| 0.3 + 0.2 * k as f64).collect())
            .unwrap();
        for c in [plain, rods, damped] {
            jacobian_matches_differences(&c);
        }
    }
}

fn jacobian_matches_differences(c: &Chain) {
    {
        let n = c.links();
        let q: Vec<f64> = (0..n).map(|i| 0.4 - 0.3 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| -0.8 + 0.9 * i as f64).collect();
        let u = 1.7;
        let (mut dq, mut dqd, mut du) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
        c.jacobian(&q, &qd, u, &mut dq, &mut dqd, &mut du);
        let h = 1e-6;
        let diff = |q: &[f64], qd: &[f64], u: f64| {
            let mut a = vec![0.0; n];
            c.acceleration(q, qd, u, &mut a);
            a
        };
        for j in 0..n {
            for (state, exact) in [(0, &dq), (1, &dqd)] {
                let (mut qp, mut qm, mut vp, mut vm) =
                    (q.clone(), q.clone(), qd.clone(), qd.clone());
                if state == 0 {
                    qp[j] += h;
                    qm[j] -= h;
                } else {
                    vp[j] += h;
                    vm[j] -= h;
                }
                let (p, mi) = (diff(&qp, &vp, u), diff(&qm, &vm, u));
                for i in 0..n {
                    let fd = (p[i] - mi[i]) / (2.0 * h);
                    let e = exact[i * n + j];
                    assert!((fd - e).abs() < 1e-7 * (1.0 + e.abs()), "{i} {j} {fd} {e}");
                }
            }
        }
        let (p, mi) = (diff(&q, &qd, u + h), diff(&q, &qd, u - h));
        for i in 0..n {
            let fd = (p[i] - mi[i]) / (2.0 * h);
            assert!((fd - du[i]).abs() < 1e-7 * (1.0 + du[i].abs()));
        }
    }
}

#[test]
fn one_link_is_the_single_pendulum() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let c = chain(&[2.5], &[3.0], o);
        let p = crate::pendulum::Pendulum::new(2.5)
            .unwrap()
            .with_orientation(o);
        let (q, qd, u) = ([0.3], [-0.7], 1.9);
        let (mut a, mut b) = ([0.0], [0.0]);
        c.acceleration(&q, &qd, u, &mut a);
        p.acceleration(&q, &qd, u, &mut b);
        assert!((a[0] - b[0]).abs() < 1e-14);
        c.linear_acceleration(&q, &qd, u, &mut a);
        p.linear_acceleration(&q, &qd, u, &mut b);
        assert!((a[0] - b[0]).abs() < 1e-14);
        let (ec, ep) = (c.excitation_energy(&q, &qd), p.excitation_energy(&q, &qd));
        assert!((ec - ep).abs() < 1e-14 * ep);
        assert!((c.excitation_range() - p.excitation_range()).abs() < 1e-14);
        // z = σω²α: the chain's maps are the pendulum's divided by σω²
        let (fc, fp) = (c.flat(), p.flat());
        let s = p.sigma() * p.omega2();
        assert!((fc.coordinates[0][0] * s - fp.coordinates[0][0]).abs() < 1e-15);
        assert!((fc.accel[2] * s - fp.accel[2]).abs() < 1e-15);
    }
}

/// The recursion (T7.5) closes: `M0 q_{N−1} = −b0 p_N`, i.e. the linear model holds
/// identically for `θ = Q(D) z`, `x0'' = P(D) z`.
#[test]
fn angle_map_solves_the_linear_model() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        for (l, m) in [
            (vec![1.0, 0.8], vec![1.0, 2.0]),
            (vec![0.5, 1.0, 0.7], vec![2.0, 1.0, 0.5]),
        ] {
            let c = chain(&l, &m, o);
            let f = c.flat();
            let n = c.links();
            // apply the linear model to the polynomial identity in D: for every power
            // 2k of D, Σ_j M0 q_j [2j + 2 = 2k] − σ G0 q_k = −b0 p_k
            for k in 0..=n {
                for i in 0..n {
                    let mut lhs = 0.0;
                    if k >= 1 && 2 * (k - 1) < f.coordinates[0].len() {
                        for j in 0..n {
                            lhs += c.derived.mass[i * n + j] * f.coordinates[j][2 * (k - 1)];
                        }
                    }
                    if 2 * k < f.coordinates[0].len() {
                        lhs -= c.derived.gravity[i] * f.coordinates[i][2 * k];
                    }
                    let rhs = -c.derived.input[i] * f.accel[2 * k];
                    assert!(
                        (lhs - rhs).abs() < 1e-12 * (1.0 + rhs.abs()),
                        "{o} N={n} k={k} i={i}: {lhs} vs {rhs}"
                    );
                }
            }
        }
    }
}

/// Energy of the free chain, integrated by RK4 at step `h`: the drift must be the
/// integrator's (falling as h⁴), not the model's.
fn energy_drift(c: &Chain, h: f64, duration: f64) -> f64 {
    let f = |y: &[f64; 6]| {
        let mut a = [0.0; 3];
        c.acceleration(&y[..3], &y[3..], 0.0, &mut a);
        [y[3], y[4], y[5], a[0], a[1], a[2]]
    };
    let add = |y: &[f64; 6], k: &[f64; 6], s: f64| {
        let mut o = *y;
        for i in 0..6 {
            o[i] += s * k[i];
        }
        o
    };
    // the excitation measure counts the potential positively in both orientations; the
    // conserved energy of the inverted chain has it negative
    let energy = |y: &[f64; 6]| {
        let e = c.excitation_energy(&y[..3], &y[3..]);
        if c.sigma() > 0.0 {
            e - 2.0 * c.excitation_energy(&y[..3], &[0.0; 3])
        } else {
            e
        }
    };
    let mut y = [0.4, -0.3, 0.2, 0.0, 0.5, -0.2];
    let e0 = energy(&y);
    for _ in 0..(duration / h).round() as usize {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, h / 2.0));
        let k3 = f(&add(&y, &k2, h / 2.0));
        let k4 = f(&add(&y, &k3, h));
        for i in 0..6 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    (energy(&y) - e0).abs() / e0.abs()
}

#[test]
fn free_chain_conserves_energy() {
    // 5 s of swinging; the inverted chain only until it has fallen well past horizontal
    for (o, duration) in [(Orientation::Hanging, 5.0), (Orientation::Inverted, 0.8)] {
        let c = chain(&[1.0, 0.7, 0.4], &[1.0, 0.5, 2.0], o);
        let coarse = energy_drift(&c, 2e-3, duration);
        let fine = energy_drift(&c, 1e-3, duration);
        assert!(fine < 1e-7, "{o}: drift {fine}");
        let order = (coarse / fine).log2();
        assert!(order > 3.5, "{o}: drift falls as h^{order}");
    }
}

/// The default finite-difference Jacobian against the single pendulum's closed form:
/// ∂θ''/∂θ = (σ g cos θ + u sin θ)/l, ∂θ''/∂u = −cos θ/l.
#[test]
fn jacobian_matches_the_closed_form() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let c = chain(&[2.0], &[1.0], o);
        let (th, u) = (0.4, 1.3);
        let (mut dq, mut dqd, mut du) = ([0.0], [0.0], [0.0]);
        c.jacobian(&[th], &[0.2], u, &mut dq, &mut dqd, &mut du);
        let want = (c.sigma() * c.g() * th.cos() + u * th.sin()) / 2.0;
        assert!(
            (dq[0] - want).abs() < 1e-9 * want.abs(),
            "{} vs {want}",
            dq[0]
        );
        assert!(dqd[0].abs() < 1e-9);
        assert!((du[0] + th.cos() / 2.0).abs() < 1e-9);
    }
    // a triple chain: the Jacobian's rate columns vanish at rest, its angle columns are
    // the linear model's σ M0⁻¹ G0 at rest
    let c = chain(&[1.0, 0.7, 0.4], &[1.0, 0.5, 2.0], Orientation::Inverted);
    let (mut dq, mut dqd, mut du) = ([0.0; 9], [0.0; 9], [0.0; 3]);
    c.jacobian(&[0.0; 3], &[0.0; 3], 0.0, &mut dq, &mut dqd, &mut du);
    for k in 0..9 {
        assert!((dq[k] - c.derived.lin_q[k]).abs() < 1e-8 * (1.0 + dq[k].abs()));
        assert!(dqd[k].abs() < 1e-9);
    }
    for (d, l) in du.iter().zip(&c.derived.lin_u) {
        assert!((d + l).abs() < 1e-9);
    }
}

#[test]
fn bad_parameters_are_rejected() {
    assert!(Chain::new(vec![], vec![]).is_err());
    assert!(Chain::new(vec![1.0], vec![1.0, 1.0]).is_err());
    assert!(Chain::new(vec![1.0, f64::NAN], vec![1.0, 1.0]).is_err());
    assert!(Chain::new(vec![1.0, 1.0], vec![1.0, 0.0]).is_err());
    assert!(Chain::new(vec![1.0; 9], vec![1.0; 9]).is_err());
}

fn rod_chain(l: &[f64], m: &[f64], o: Orientation, beta: Option<Vec<f64>>) -> Chain {
    let c = chain(l, m, o)
        .with_bodies(
            l.iter().map(|x| 0.5 * x).collect(),
            l.iter().zip(m).map(|(x, w)| w * x * x / 12.0).collect(),
        )
        .unwrap();
    match beta {
        Some(b) => c.with_damping(b).unwrap(),
        None => c,
    }
}

/// A single rigid link is the point pendulum of length `(J + m c²)/(m c)` (T10.9) in every
/// figure: its exact and linear models, its excitation measure and its mode.
#[test]
fn one_rod_is_its_point_pendulum() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let (l, m, c, j) = (1.0, 3.0, 0.5, 0.25);
        let rod = chain(&[l], &[m], o)
            .with_bodies(vec![c], vec![j])
            .unwrap()
            .with_gravity(9.7)
            .unwrap();
        let length = (j + m * c * c) / (m * c);
        let p = rod.point_pendulum().unwrap();
        assert!((p.l() - length).abs() < 1e-15);
        assert_eq!((p.g(), p.orientation()), (9.7, o));
        let (q, qd, u) = ([0.3], [-0.7], 1.9);
        let (mut a, mut b) = ([0.0], [0.0]);
        rod.acceleration(&q, &qd, u, &mut a);
        p.acceleration(&q, &qd, u, &mut b);
        assert!((a[0] - b[0]).abs() < 1e-14);
        rod.linear_acceleration(&q, &qd, u, &mut a);
        p.linear_acceleration(&q, &qd, u, &mut b);
        assert!((a[0] - b[0]).abs() < 1e-14);
        // Θ is ΔE/range: the same ratio for both
        let ratio = |x: &dyn Plant| x.excitation_energy(&q, &qd) / x.excitation_range();
        assert!((ratio(&rod) - ratio(&p)).abs() < 1e-15);
        assert!((rod.modes()[0].omega() - p.omega()).abs() < 1e-14);
        // a point mass given as a body is the point chain, bit for bit
        let point = chain(&[l], &[m], o);
        let same = point.clone().with_bodies(vec![l], vec![0.0]).unwrap();
        assert_eq!(same.derived, point.derived);
        assert_eq!(point.point_pendulum().unwrap().l(), l);
        // a damped link is no point pendulum
        assert!(rod
            .with_damping(vec![0.1])
            .unwrap()
            .point_pendulum()
            .is_none());
    }
}

/// The scaled chain has lengths and centres times the factor, inertias times its square.
#[test]
fn the_length_factor_scales_the_bodies() {
    let rod = rod_chain(&[1.0, 0.6], &[2.0, 1.0], Orientation::Inverted, None);
    let s = rod.with_length_factor(2.0).unwrap();
    let want = rod_chain(&[2.0, 1.2], &[2.0, 1.0], Orientation::Inverted, None);
    for (a, b) in s.derived.mass.iter().zip(&want.derived.mass) {
        assert!((a - b).abs() < 1e-14 * b.abs());
    }
    assert!(
        s.describe()
            .contains("c = (1, 0.6) m, J = (0.6666666666666666, 0.12) kg m²"),
        "{}",
        s.describe()
    );
}

/// Damping in the power-matching form with `β = 0` is the undamped flat form.
#[test]
fn the_damped_flat_form_without_damping_is_the_undamped_one() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let c = rod_chain(&[1.0, 0.8, 0.5], &[1.0, 2.0, 0.7], o, None);
        let n = 3;
        let m0 = DMatrix::from_row_slice(n, n, &c.derived.mass);
        let g0 = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            c.derived.gravity.iter().map(|x| x * c.sigma()),
        ));
        let b0 = DVector::from_column_slice(&c.derived.input);
        let zero = DMatrix::zeros(n, n);
        let damped = flat::damped_flat_model(&m0, &zero, &g0, &b0, c.sigma()).unwrap();
        let plain = c.flat();
        for (a, b) in damped.accel.iter().zip(&plain.accel) {
            assert!((a - b).abs() < 1e-10 * (1e-6 + b.abs()), "{a} vs {b}");
        }
        for (ra, rb) in damped.coordinates.iter().zip(&plain.coordinates) {
            for (a, b) in ra.iter().zip(rb) {
                assert!((a - b).abs() < 1e-10 * (1e-6 + b.abs()), "{a} vs {b}");
            }
        }
        for (a, b) in damped.modes.iter().zip(&plain.modes) {
            assert!((a.omega() - b.omega()).abs() < 1e-9 * b.omega());
        }
    }
}

/// The damped recursion closes (T10.7): `K(D) Q(D) = −h P(D)` power by power, with
/// `P(0) = 1` and every mode a root of `P`.
fn assert_damped_flat_form_closes(c: &Chain) {
    let f = c.flat();
    let n = c.links();
    let mut cm = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            cm[i * n + j] = damping_entry(c.damping(), i, j);
        }
    }
    let q = |j: usize, k: isize| -> f64 {
        if k < 0 {
            0.0
        } else {
            f.coordinates[j].get(k as usize).copied().unwrap_or(0.0)
        }
    };
    assert_eq!(f.accel[0], 1.0);
    assert_eq!(f.accel.len(), 2 * n + 1);
    let scale = f.accel.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..=2 * n as isize {
        for i in 0..n {
            let mut lhs = -c.derived.gravity[i] * q(i, k);
            for j in 0..n {
                lhs += c.derived.mass[i * n + j] * q(j, k - 2) + cm[i * n + j] * q(j, k - 1);
            }
            let rhs = -c.derived.input[i] * f.accel[k as usize];
            assert!(
                (lhs - rhs).abs() < 1e-11 * c.derived.input[i] * scale,
                "k={k} i={i}: {lhs} vs {rhs}"
            );
        }
    }
    let p = |s: (f64, f64)| {
        let (mut re, mut im) = (0.0, 0.0);
        for &a in f.accel.iter().rev() {
            (re, im) = (re * s.0 - im * s.1 + a, re * s.1 + im * s.0);
        }
        (re * re + im * im).sqrt()
    };
    for m in &f.modes {
        let roots: Vec<(f64, f64)> = match *m {
            Mode::Real { roots: [a, b] } => vec![(a, 0.0), (b, 0.0)],
            other => vec![other.root()],
        };
        for r in roots {
            let size = (r.0 * r.0 + r.1 * r.1).sqrt();
            let bound: f64 = f
                .accel
                .iter()
                .enumerate()
                .map(|(j, a)| (a * size.powi(j as i32)).abs())
                .sum();
            assert!(p(r) < 1e-10 * bound, "{m:?}: |P| = {}", p(r));
        }
    }
}

#[test]
fn damped_single_links_have_the_closed_form_modes() {
    // a² ... : a θ'' + β θ' − σ g h θ = −h u, P(s) = 1 + β s/(−σ g h) + a s²/(−σ g h)
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let c = rod_chain(&[1.0], &[3.0], o, Some(vec![0.4]));
        let (a, h, g, sigma) = (0.25 + 0.75, 1.5, c.g(), c.sigma());
        let f = c.flat();
        assert!((f.accel[1] - 0.4 / (-sigma * g * h)).abs() < 1e-15);
        assert!((f.accel[2] - a / (-sigma * g * h)).abs() < 1e-15);
        let disc = 0.16 + 4.0 * a * sigma * g * h;
        match (o, f.modes[0]) {
            (Orientation::Inverted, Mode::Real { roots: [s1, s2] }) => {
                assert!((s1 - (-0.4 + disc.sqrt()) / (2.0 * a)).abs() < 1e-12);
                assert!((s2 - (-0.4 - disc.sqrt()) / (2.0 * a)).abs() < 1e-12);
            }
            (Orientation::Hanging, Mode::Oscillatory { omega, zeta }) => {
                assert!((omega - (g * h / a).sqrt()).abs() < 1e-12);
                assert!((zeta - 0.4 / (2.0 * (a * g * h).sqrt())).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert_damped_flat_form_closes(&c);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Any damped chain of rigid links, 1 to 3 links, either orientation: its flat form
    /// closes and its modes are the roots of `P`.
    #[test]
    fn damped_flat_forms_close(
        n in 1usize..=3,
        l in prop::collection::vec(0.3f64..2.0, 3),
        m in prop::collection::vec(0.2f64..3.0, 3),
        com in prop::collection::vec(0.2f64..1.0, 3),
        j in prop::collection::vec(0.0f64..0.3, 3),
        beta in prop::collection::vec(0.0f64..2.0, 3),
        inverted in any::<bool>(),
    ) {
        let o = if inverted { Orientation::Inverted } else { Orientation::Hanging };
        let c = chain(&l[..n], &m[..n], o)
            .with_bodies(
                (0..n).map(|k| com[k] * l[k]).collect(),
                (0..n).map(|k| j[k] * m[k] * l[k] * l[k]).collect(),
            )
            .unwrap()
            .with_damping(beta[..n].to_vec())
            .unwrap();
        assert_damped_flat_form_closes(&c);
        prop_assert_eq!(c.flat().modes.len(), n);
    }
}

#[test]
fn bad_bodies_and_damping_are_rejected() {
    let c = chain(&[1.0, 1.0], &[1.0, 1.0], Orientation::Inverted);
    assert!(c.clone().with_bodies(vec![0.5], vec![0.0, 0.0]).is_err());
    assert!(c.clone().with_bodies(vec![0.5, 0.5], vec![0.0]).is_err());
    assert!(c
        .clone()
        .with_bodies(vec![0.5, 0.0], vec![0.0, 0.0])
        .is_err());
    assert!(c
        .clone()
        .with_bodies(vec![0.5, f64::NAN], vec![0.0, 0.0])
        .is_err());
    assert!(c
        .clone()
        .with_bodies(vec![0.5, 0.5], vec![-0.1, 0.0])
        .is_err());
    assert!(c
        .clone()
        .with_bodies(vec![0.5, 0.5], vec![f64::INFINITY, 0.0])
        .is_err());
    assert!(c.clone().with_damping(vec![0.1]).is_err());
    assert!(c.clone().with_damping(vec![0.1, -0.1]).is_err());
    assert!(c.clone().with_damping(vec![0.1, f64::NAN]).is_err());
    assert!(c.with_damping(vec![0.0, 0.0]).unwrap().flat().accel.len() == 5);
}

/// A free damped chain loses energy at the rate `θ'ᵀ C θ'` (Rayleigh), integrated by RK4.
#[test]
fn a_free_damped_chain_dissipates_at_the_rayleigh_rate() {
    let c = rod_chain(
        &[1.0, 0.7, 0.4],
        &[1.0, 0.5, 2.0],
        Orientation::Hanging,
        Some(vec![0.3, 0.2, 0.1]),
    );
    let f = |y: &[f64; 6]| {
        let mut a = [0.0; 3];
        c.acceleration(&y[..3], &y[3..], 0.0, &mut a);
        [y[3], y[4], y[5], a[0], a[1], a[2]]
    };
    let power = |y: &[f64; 6]| {
        let mut t = [0.0; 3];
        c.damping_torques(&y[3..], &mut t);
        (0..3).map(|k| t[k] * y[3 + k]).sum::<f64>() / c.derived.total_mass
    };
    let mut y = [0.4, -0.3, 0.2, 0.0, 0.5, -0.2];
    let e0 = c.excitation_energy(&y[..3], &y[3..]);
    let h = 1e-3;
    let mut lost = 0.0;
    for _ in 0..2000 {
        let add = |y: &[f64; 6], k: &[f64; 6], s: f64| {
            let mut o = *y;
            for i in 0..6 {
                o[i] += s * k[i];
            }
            o
        };
        let k1 = f(&y);
        let y2 = add(&y, &k1, h / 2.0);
        let k2 = f(&y2);
        let y3 = add(&y, &k2, h / 2.0);
        let k3 = f(&y3);
        let y4 = add(&y, &k3, h);
        let k4 = f(&y4);
        lost += h / 6.0 * (power(&y) + 2.0 * power(&y2) + 2.0 * power(&y3) + power(&y4));
        for i in 0..6 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    let e1 = c.excitation_energy(&y[..3], &y[3..]);
    assert!(lost > 0.1 * e0, "{lost} of {e0}");
    assert!((e0 - e1 - lost).abs() < 1e-6 * e0, "{e0} − {e1} vs {lost}");
}
