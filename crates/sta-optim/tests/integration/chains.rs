//! Optimised designs of N-link chains against independent computations: the linear model
//! `M0 θ'' − σ G0 θ = −b0 x0''` (T7.3) is built here from the lengths and masses and integrated
//! by RK4, the angles are read from the z polynomial and the chain's flat model (T7.5), and
//! the cart is evaluated on the protocol itself.

use sta_core::objective::gram;
use sta_core::{
    bases::Bernstein, Ansatz, CartMotion, CartQuantity, Chain, Kinematics, LinearDesign, Move,
    Objective as _, Orientation, Plant, Protocol,
};
use sta_optim::{DesignRequest, LimitKind, Limits, Objective, OptimError, OptimisedDesign};

const G: f64 = sta_core::STANDARD_GRAVITY;

fn chain(l: &[f64], o: Orientation) -> Chain {
    Chain::new(l.to_vec(), vec![1.0; l.len()])
        .unwrap()
        .with_orientation(o)
}

/// `(M0, G0, b0)` of (T7.3) from the parameters, written out here.
fn linear_model(l: &[f64], m: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
    let n = l.len();
    let mu = |i: usize, j: usize| m[i.max(j)..].iter().sum::<f64>();
    let m0 = (0..n)
        .map(|i| (0..n).map(|j| mu(i, j) * l[i] * l[j]).collect())
        .collect();
    let g0 = (0..n).map(|i| mu(i, i) * G * l[i]).collect();
    let b0 = (0..n).map(|i| mu(i, i) * l[i]).collect();
    (m0, g0, b0)
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        let (top, rest) = a.split_at_mut(k + 1);
        let pivot = &top[k];
        for (i, row) in rest.iter_mut().enumerate() {
            let f = row[k] / pivot[k];
            for (x, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
            b[k + 1 + i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x
}

/// The final `(θ, θ')` of the linear model of the chain `l` (unit masses, orientation σ) under
/// the protocol's cart, from rest, by RK4 with `steps` steps.
fn linear_final(p: &Protocol, l: &[f64], sigma: f64, steps: usize) -> (Vec<f64>, Vec<f64>) {
    let n = l.len();
    let (m0, g0, b0) = linear_model(l, &vec![1.0; n]);
    let rhs = |t: f64, y: &[f64]| -> Vec<f64> {
        let u = p.acceleration(t);
        let f: Vec<f64> = (0..n).map(|i| sigma * g0[i] * y[i] - b0[i] * u).collect();
        let a = solve(m0.clone(), f);
        let mut d = y[n..].to_vec();
        d.extend(a);
        d
    };
    let tf = p.duration();
    let h = tf / steps as f64;
    let mut y = vec![0.0; 2 * n];
    let add = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = rhs(t, &y);
        let k2 = rhs(t + h / 2.0, &add(&y, &k1, h / 2.0));
        let k3 = rhs(t + h / 2.0, &add(&y, &k2, h / 2.0));
        let k4 = rhs(t + h, &add(&y, &k3, h));
        for j in 0..2 * n {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    (y[..n].to_vec(), y[n..].to_vec())
}

/// The linear model's excitation amplitude `√(½θ'ᵀM0θ' + ½θᵀG0θ)` (J/kg)^½ of a final state.
fn amplitude(l: &[f64], th: &[f64], thd: &[f64]) -> f64 {
    let n = l.len();
    let (m0, g0, _) = linear_model(l, &vec![1.0; n]);
    let mut e = 0.0;
    for i in 0..n {
        for j in 0..n {
            e += 0.5 * m0[i][j] * thd[i] * thd[j];
        }
        e += 0.5 * g0[i] * th[i] * th[i];
    }
    e.sqrt()
}

/// The angles of every link at τ from the z polynomial and the chain's flat model (T7.5):
/// `θ_i = Σ_j c_ij z^(j)`, `z^(j)` in time = `(d^j z/dτ^j) / tf^j`.
fn angles(p: &Protocol, c: &Chain, tau: f64) -> Vec<f64> {
    let tf = p.duration();
    c.flat()
        .coordinates
        .iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .filter(|(_, c)| **c != 0.0)
                .map(|(j, c)| c * p.output(tau, j) / tf.powi(j as i32))
                .sum()
        })
        .collect()
}

/// Every condition of a chain's rest-to-rest move (T7.6) on the finished motion, to 1e-9
/// relative: z^(j) vanishes at both ends for j = 0..2N (relative to max |z^(j)|), the cart
/// arrives at d at rest; and the linear model (integrated here) ends at rest on every link.
fn check_conditions(p: &Protocol, c: &Chain, l: &[f64], d: f64, label: &str) {
    let n = c.links();
    for j in 0..=2 * n {
        let scale = (0..=2000)
            .map(|i| p.output(i as f64 / 2000.0, j).abs())
            .fold(0.0, f64::max);
        for tau in [0.0, 1.0] {
            let v = p.output(tau, j);
            assert!(
                v.abs() <= 1e-9 * scale,
                "{label}: z^({j})({tau}) = {v} of {scale}"
            );
        }
    }
    let tf = p.duration();
    let end = p.cart(tf * (1.0 - 1e-13));
    let vmax = (1..1000)
        .map(|i| p.cart(tf * i as f64 / 1000.0).velocity.abs())
        .fold(0.0, f64::max);
    assert!(
        (end.position - d).abs() <= 1e-9 * d,
        "{label}: x0(tf) = {}",
        end.position
    );
    assert!(
        end.velocity.abs() <= 1e-9 * vmax,
        "{label}: x0'(tf) = {}",
        end.velocity
    );
    // the linear model ends at rest on every link, relative to the excursion of the angles
    let peak = (0..=2000)
        .flat_map(|i| angles(p, c, i as f64 / 2000.0))
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let (th, thd) = linear_final(p, l, c.sigma(), 20_000);
    let omega_max = c.modes().last().unwrap().omega();
    for i in 0..n {
        assert!(
            th[i].abs() <= 1e-7 * peak,
            "{label}: θ_{i}(tf) = {} of {peak}",
            th[i]
        );
        assert!(
            thd[i].abs() <= 1e-7 * peak * omega_max,
            "{label}: θ'_{i}(tf) = {}",
            thd[i]
        );
    }
}

/// Peaks on the protocol itself over 2·10⁴ interior midpoints and both ends.
fn cart_peaks(p: &Protocol) -> (f64, f64) {
    let tf = p.duration();
    let n = 20_000;
    (0..n)
        .map(|i| tf * (i as f64 + 0.5) / n as f64)
        .chain([tf * 1e-12, tf * (1.0 - 1e-12)])
        .map(|t| p.cart(t))
        .fold((0.0f64, 0.0f64), |(v, a), s| {
            (v.max(s.velocity.abs()), a.max(s.acceleration.abs()))
        })
}

/// The moves of the tests: (lengths, orientation, d, tf).
fn cases() -> Vec<(Vec<f64>, Orientation, f64, f64)> {
    vec![
        (vec![1.0, 1.0], Orientation::Hanging, 2.0, 3.0),
        (vec![5.0, 2.0], Orientation::Hanging, 8.0, 8.0),
        (vec![1.0, 1.0], Orientation::Inverted, 0.05, 2.0),
        (vec![1.0, 0.7, 0.4], Orientation::Hanging, 1.0, 4.0),
        // the linear model amplifies rounding by e^{ω_N tf}: a move with ω_N tf ≈ 12 keeps
        // the independent check of the final state meaningful
        {
            let l = vec![2.0, 1.5, 1.0];
            let w = chain(&l, Orientation::Inverted).modes()[2].omega();
            (l, Orientation::Inverted, 0.02, 12.0 / w)
        },
    ]
}

#[test]
fn chain_designs_meet_their_conditions_and_limits() {
    for (l, o, d, tf) in cases() {
        let c = chain(&l, o);
        let mv = Move::new(d, tf).unwrap();
        let basis = format!("bernstein:{}", 4 * l.len() + 12);
        let free = DesignRequest::new(c.clone(), mv, &basis).solve().unwrap();
        let (v0, a0) = cart_peaks(&free.protocol);
        for objective in [Objective::AccelerationEnergy, Objective::PeakAcceleration] {
            let label = format!("{o} N={} {objective}", l.len());
            let plain = DesignRequest::new(c.clone(), mv, &basis)
                .with_objective(objective)
                .solve()
                .unwrap_or_else(|e| panic!("{label}: {e}"));
            check_conditions(&plain.protocol, &c, &l, d, &label);
            if objective == Objective::PeakAcceleration {
                // the LP beats least energy on its own measure, and its value is the true peak
                let (_, a) = cart_peaks(&plain.protocol);
                assert!(a <= a0 * (1.0 + 1e-9), "{label}: {a} vs {a0}");
                let lp = plain.report.grid_peak_acceleration.unwrap();
                assert!(
                    a <= lp * (1.0 + 1e-5) && lp <= a * (1.0 + 1e-9),
                    "{label}: {a} vs LP {lp}"
                );
            }
            let limits = Limits::none().with_v_max(0.95 * v0).with_a_max(1.2 * a0);
            let sol = DesignRequest::new(c.clone(), mv, &basis)
                .with_objective(objective)
                .with_limits(limits)
                .solve()
                .unwrap_or_else(|e| panic!("{label} limited: {e}"));
            check_conditions(&sol.protocol, &c, &l, d, &label);
            let (v, a) = cart_peaks(&sol.protocol);
            assert!(
                v <= 0.95 * v0 * (1.0 + 1e-9),
                "{label}: v {v} of {}",
                0.95 * v0
            );
            assert!(
                a <= 1.2 * a0 * (1.0 + 1e-9),
                "{label}: a {a} of {}",
                1.2 * a0
            );
        }
    }
}

#[test]
fn theta_max_holds_on_every_link() {
    for (l, o, d, tf) in [
        (vec![5.0, 2.0], Orientation::Hanging, 8.0, 8.0),
        (vec![1.0, 0.7, 0.4], Orientation::Hanging, 1.0, 4.0),
        (vec![1.0, 1.0], Orientation::Inverted, 0.05, 2.0),
    ] {
        let c = chain(&l, o);
        let mv = Move::new(d, tf).unwrap();
        let basis = format!("bernstein:{}", 4 * l.len() + 12);
        let free = DesignRequest::new(c.clone(), mv, &basis).solve().unwrap();
        let n = 20_000;
        let peak_of = |p: &Protocol| {
            let mut peak = vec![0.0f64; l.len()];
            for k in 0..=n {
                for (m, v) in peak.iter_mut().zip(angles(p, &c, k as f64 / n as f64)) {
                    *m = m.max(v.abs());
                }
            }
            peak
        };
        let before = peak_of(&free.protocol);
        let top = before.iter().copied().fold(0.0, f64::max);
        // a bound below the free design's largest angle, in degrees of sin θ = 0.8 top
        let deg = (0.8 * top).asin().to_degrees();
        for objective in [Objective::AccelerationEnergy, Objective::PeakAcceleration] {
            let label = format!("{o} N={} {objective}", l.len());
            let sol = DesignRequest::new(c.clone(), mv, &basis)
                .with_objective(objective)
                .with_limits(Limits::none().with_theta_max_deg(deg))
                .solve()
                .unwrap_or_else(|e| panic!("{label}: {e}"));
            let bound = deg.to_radians().sin();
            let after = peak_of(&sol.protocol);
            for (i, a) in after.iter().enumerate() {
                assert!(
                    *a <= bound * (1.0 + 1e-9),
                    "{label} link {}: {a} > {bound}",
                    i + 1
                );
            }
            // the limit binds on some link (it was broken before), and the report says so
            assert!(
                after.iter().any(|a| *a > bound * (1.0 - 1e-3)),
                "{label}: {after:?}"
            );
            assert!(sol.report.active_limits.contains(&LimitKind::ThetaMax));
            let reported = sol.report.peaks.peak_theta_deg.unwrap();
            assert!(
                reported <= deg * (1.0 + 1e-9),
                "{label}: {reported} vs {deg}"
            );
            check_conditions(&sol.protocol, &c, &l, d, &label);
        }
    }
}

#[test]
fn robust_chain_designs_are_second_order_in_a_length_error() {
    for (l, o, d, tf) in [
        (vec![1.0, 1.0], Orientation::Hanging, 2.0, 3.0),
        (vec![1.0, 1.0], Orientation::Inverted, 0.05, 2.0),
        (vec![1.0, 0.7, 0.4], Orientation::Hanging, 1.0, 4.0),
    ] {
        let c = chain(&l, o);
        let mv = Move::new(d, tf).unwrap();
        let basis = format!("bernstein:{}", 4 * l.len() + 16);
        for objective in [Objective::AccelerationEnergy, Objective::PeakAcceleration] {
            let label = format!("{o} N={} {objective}", l.len());
            let design = |robust| {
                DesignRequest::new(c.clone(), mv, &basis)
                    .with_objective(objective)
                    .with_robust(robust)
                    .solve()
                    .unwrap_or_else(|e| panic!("{label}: {e}"))
            };
            let (plain, robust) = (design(false), design(true));
            assert_eq!(robust.report.rank, plain.report.rank + 2 * l.len());
            check_conditions(&robust.protocol, &c, &l, d, &label);
            // the true chain is 1 % (then 0.5 %) longer; the length factor scales every link
            let excitation = |p: &Protocol, e: f64| {
                let truth = c.with_length_factor(1.0 + e).unwrap();
                let lt: Vec<f64> = truth.lengths().to_vec();
                let (th, thd) = linear_final(p, &lt, c.sigma(), 20_000);
                amplitude(&lt, &th, &thd)
            };
            let (p1, p2) = (
                excitation(&plain.protocol, 0.01),
                excitation(&plain.protocol, 0.005),
            );
            let (r1, r2) = (
                excitation(&robust.protocol, 0.01),
                excitation(&robust.protocol, 0.005),
            );
            assert!(
                (1.75..2.25).contains(&(p1 / p2)),
                "{label}: plain {p1} / {p2}"
            );
            assert!(
                (3.5..4.5).contains(&(r1 / r2)),
                "{label}: robust {r1} / {r2}"
            );
            assert!(r1 < 0.2 * p1, "{label}: robust {r1} vs plain {p1}");
        }
    }
}

#[test]
fn a_track_from_zero_is_infeasible_for_inverted_chains() {
    for l in [vec![1.0, 1.0], vec![2.0, 1.5, 1.0]] {
        let c = chain(&l, Orientation::Inverted);
        let mv = Move::new(0.05, 3.0).unwrap();
        for (limits, kind) in [
            (Limits::none().with_x_min(0.0), LimitKind::XMin),
            (Limits::none().with_x_max(0.05), LimitKind::XMax),
        ] {
            let err = DesignRequest::new(c.clone(), mv, "bernstein:30")
                .with_limits(limits)
                .solve()
                .unwrap_err();
            match &err {
                OptimError::Infeasible { limits, alone, .. } => {
                    assert_eq!(limits, &vec![kind]);
                    assert!(*alone && err.is_input_error());
                }
                other => panic!("N={}: {other}", l.len()),
            }
        }
        // and the free design does back up and overshoot, as (T4.7) says it must
        let sol = DesignRequest::new(c.clone(), mv, "bernstein:30")
            .solve()
            .unwrap();
        let tf = mv.tf();
        let xs: Vec<f64> = (0..=4000)
            .map(|i| sol.protocol.cart(tf * i as f64 / 4000.0).position)
            .collect();
        assert!(xs.iter().any(|x| *x < 0.0) && xs.iter().any(|x| *x > 0.05));
    }
    // a hanging chain has no such obstruction
    let c = chain(&[5.0, 2.0], Orientation::Hanging);
    let mv = Move::new(8.0, 8.0).unwrap();
    let sol = DesignRequest::new(c, mv, "bernstein:24")
        .with_limits(Limits::none().with_track(0.0, 8.0))
        .solve()
        .unwrap();
    assert!(sol.report.peaks.min_position >= -1e-9 && sol.report.peaks.max_position <= 8.0 + 1e-9);
}

/// Least jerk energy, a quadratic objective the optimiser does not name.
struct JerkEnergy;

impl sta_core::Objective for JerkEnergy {
    fn name(&self) -> String {
        "jerk-energy".into()
    }
    fn hessian(&self, k: &Kinematics, a: &dyn Ansatz) -> nalgebra::DMatrix<f64> {
        gram(k, a, CartQuantity::Jerk)
    }
}

#[test]
fn an_objective_set_on_the_linear_design_is_honoured() {
    for plant in [
        std::sync::Arc::new(chain(&[1.0, 1.0], Orientation::Hanging)) as std::sync::Arc<dyn Plant>,
        std::sync::Arc::new(sta_core::Pendulum::new(10.0).unwrap()),
    ] {
        let mv = Move::new(2.0, 4.0).unwrap();
        let base = |with: bool| {
            let d = LinearDesign::shared(
                plant.clone(),
                mv,
                std::sync::Arc::new(Bernstein::new(24).unwrap()),
            );
            if with {
                d.with_objective(JerkEnergy)
            } else {
                d
            }
        };
        // the core's closed form with the objective, and the optimiser under a limit that does
        // not bind: the same design
        let closed = base(true).solve().unwrap();
        let sol = OptimisedDesign::new(base(true))
            .limits(Limits::none().with_v_max(100.0))
            .solve()
            .unwrap();
        assert_eq!(sol.report.objective.as_deref(), Some("jerk-energy"));
        let q = JerkEnergy.hessian(sol.protocol.kinematics(), &**sol.protocol.ansatz());
        let energy = |c: &[f64]| {
            let c = nalgebra::DVector::from_column_slice(c);
            c.dot(&(&q * &c))
        };
        let (e_closed, e_opt) = (
            energy(closed.coefficients()),
            energy(sol.protocol.coefficients()),
        );
        assert!(
            (e_opt - e_closed).abs() <= 1e-6 * e_closed,
            "{e_opt} vs {e_closed}"
        );
        let value = sol.report.objective_value.unwrap();
        assert!((value - e_opt).abs() <= 1e-9 * e_opt);
        // the default (least acceleration energy) is a different design with more jerk
        let default = OptimisedDesign::new(base(false))
            .limits(Limits::none().with_v_max(100.0))
            .solve()
            .unwrap();
        assert!(energy(default.protocol.coefficients()) > e_opt * (1.0 + 1e-3));
        // without limits too
        let unlimited = OptimisedDesign::new(base(true)).solve().unwrap();
        let e_free = energy(unlimited.protocol.coefficients());
        assert!((e_free - e_closed).abs() <= 1e-9 * e_closed);
        // two different objectives for one design are a typed error, not a silent choice
        let err = OptimisedDesign::new(base(true))
            .objective(Objective::PeakAcceleration)
            .solve()
            .unwrap_err();
        assert!(
            matches!(
                err,
                OptimError::InvalidInput {
                    name: "objective",
                    ..
                }
            ),
            "{err}"
        );
    }
}
