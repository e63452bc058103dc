//! A designed motion: `y`'s coefficients in an ansatz (α for the single pendulum, z for a
//! chain), and the cart trajectory and coordinates they define (`docs/theory.md` (T2.1)–(T2.3),
//! (T7.4)–(T7.5)).
//!
//! A [`Protocol`] is evaluable at any `t` (cart position, velocity, acceleration, jerk; y and
//! its derivatives; the designed coordinates), sampled on request, and serialisable. Every
//! quantity is evaluated without cancellation (the crate's `evaluation` module); the simulator's hot
//! paths (x0'' and the designed coordinates) are Chebyshev series through those values, formed
//! once, which keeps the right-hand side to a few dozen flops.

use std::sync::Arc;

use serde::{Serialize, Serializer};

use crate::ansatz::Ansatz;
use crate::chebyshev::Chebyshev;
use crate::condition::Weight;
use crate::evaluation;
use crate::kinematics::{CartQuantity, Kinematics};
use crate::motion::{CartMotion, CartState};
use crate::movement::Move;
use crate::plant::Plant;

mod parts;
mod report;

use parts::{derivative, Coordinate, Forcing, Parts};
pub use report::{ConditionResidual, SolveReport};

/// Polynomials in τ of `y` and x0 and their first three τ-derivatives, lowest power first, and
/// of the reference coordinates.
#[derive(Debug, Clone, PartialEq)]
struct Monomials {
    output: [Vec<f64>; 4],
    cart: [Vec<f64>; 4],
    /// x0'' in SI units: the simulator's hot path, in powers of t (not τ: no division) or as a
    /// series in τ ([`Forcing`]).
    accel: Forcing,
    /// `q_i^(order)(t)`, `order = 0..3`, per coordinate, in powers of τ or as series in τ.
    reference: Vec<[Coordinate; 3]>,
    /// The cart's parts for evaluation without cancellation ([`crate::evaluation`]).
    parts: Parts,
}

/// Cart position in powers of τ from `y`'s, for `x0'' = Σ_j a_j y^(j)` (T7.4) integrated twice
/// from rest, each term in its exact closed form: `a_0 tf² ∫∫ y`, `a_1 tf (∫ y − τ y(0))`, and
/// for `j ≥ 2`, `a_j tf^(2−j)` times `y^(j−2)` less its constant and linear terms. For the
/// single pendulum this is (T2.3) with `S = σω²tf²`.
pub fn cart_monomials(y: &[f64], accel: &[f64], tf: f64) -> Vec<f64> {
    let mut p = vec![0.0; y.len() + 2];
    for (k, &a) in y.iter().enumerate() {
        p[k + 2] += accel[0] * tf * tf * a / ((k + 1) as f64 * (k + 2) as f64);
    }
    if let Some(&a1) = accel.get(1).filter(|a| **a != 0.0) {
        for (k, &a) in y.iter().enumerate() {
            p[k + 1] += a1 * tf * a / (k + 1) as f64;
        }
        p[1] -= a1 * tf * y.first().copied().unwrap_or(0.0);
    }
    let mut dj = y.to_vec();
    for (j, &aj) in accel.iter().enumerate().skip(2) {
        if j > 2 {
            dj = derivative(&dj);
        }
        if aj == 0.0 {
            continue;
        }
        let f = aj * tf.powi(2 - j as i32);
        for (k, &c) in dj.iter().enumerate().skip(2) {
            p[k] += f * c;
        }
    }
    p
}

/// The evaluation path of a protocol.
enum Form<'a> {
    Monomial(&'a Monomials),
    Series(&'a Series),
    Basis,
}

/// Chebyshev series of the motion, for bases without a faithful monomial form.
#[derive(Debug, Clone, PartialEq)]
struct Series {
    /// x0'' in SI units as a function of τ (the simulator's path).
    accel: Chebyshev,
    /// `b_j` of the flat operator in τ, [`Parts`].
    b: Vec<f64>,
    /// `[∫₀¹ y, ∫₀¹ (1 − τ) y]` from the basis's own integrals: the O(d) parts of position and
    /// velocity are anchored on them ([`evaluation::anchored_mass`]).
    ends: [f64; 2],
    /// `y^(k)`, `k = 0..=deg P + 1`, each fitted by itself.
    derivs: Vec<Chebyshev>,
    /// y, y_τ, y_ττ.
    output: [Chebyshev; 3],
    /// `q_i^(order)(t)`, order 0..3, per coordinate, as functions of τ.
    reference: Vec<[Chebyshev; 3]>,
}

impl Series {
    /// Fits x0''(τ), y and the reference coordinates; `None` when a series does not converge.
    fn fit(kin: &Kinematics, ansatz: &dyn Ansatz, c: &[f64]) -> Option<Self> {
        let tf = kin.tf;
        let acc = Chebyshev::fit(|t| kin.eval(ansatz, c, CartQuantity::Acceleration, t))?;
        // each function is fitted by itself: differentiating a series twice would cost up to
        // N⁴ ulps at high degree
        let y = Chebyshev::fit(|t| ansatz.eval(c, t, 0))?;
        let y1 = Chebyshev::fit(|t| ansatz.eval(c, t, 1))?;
        let y2 = Chebyshev::fit(|t| ansatz.eval(c, t, 2))?;
        let mut reference = Vec::with_capacity(kin.coordinates.len());
        for i in 0..kin.coordinates.len() {
            let f = |order| Chebyshev::fit(|t| kin.eval_coordinate(ansatz, c, i, order, t));
            reference.push([f(0)?, f(1)?, f(2)?]);
        }
        let b = kin.tau_operator();
        let mut derivs = vec![y.clone(), y1.clone(), y2.clone()];
        for k in 3..=b.len() {
            derivs.push(Chebyshev::fit(|t| ansatz.eval(c, t, k))?);
        }
        let _ = tf;
        let n = ansatz.len();
        let mut row = vec![0.0; n];
        let mut end = |w: Weight| {
            ansatz.integrals(&w, 0, &mut row);
            evaluation::dot_compensated(&row, c)
        };
        let ends = [end(Weight::One), end(Weight::OneMinusTau)];
        Some(Self {
            accel: acc,
            b,
            ends,
            derivs,
            output: [y, y1, y2],
            reference,
        })
    }

    /// `(x0, tf x0', tf² x0'', tf³ x0''')` at τ, in parts ([`Parts`]).
    fn cart_at(&self, tau: f64) -> [f64; 4] {
        let mut dy = [0.0; 32];
        for (o, s) in dy.iter_mut().zip(&self.derivs) {
            *o = s.eval(tau);
        }
        let b = [self.b[0], self.b.get(1).copied().unwrap_or(0.0)];
        let y = &self.derivs[0];
        let nodes = y.coefficients().len() / 2 + 2;
        let [m0, m1] = evaluation::anchored_mass(|s| y.eval(s), nodes, b, self.ends, tau);
        evaluation::cart_from_parts(&self.b, [m0, m1, 0.0, 0.0], &dy[..self.derivs.len()])
    }
}

/// A motion designed on the linear model: `y = Σ c_k φ_k` in some ansatz (α for the single
/// pendulum, z for a chain), on any [`Plant`].
#[derive(Clone)]
pub struct Protocol {
    plant: Arc<dyn Plant>,
    mv: Move,
    ansatz: Arc<dyn Ansatz>,
    coefficients: Vec<f64>,
    report: SolveReport,
    kin: Kinematics,
    fast: Option<Monomials>,
    /// Built on first evaluation, so that designing (in sweeps, in optimisers) does not pay
    /// for it; `None` inside when the series do not converge.
    series: std::sync::OnceLock<Option<Series>>,
    /// `[x, v]` (m, m/s) added to the cart as `x + v t`, its velocity after tf (m/s), its
    /// position at t = 0 (m), its acceleration before 0 and after tf (m/s²), and its velocity
    /// at t = 0 (m/s): zero for a move from rest ([`Protocol::between`]).
    start: [f64; 7],
}

impl std::fmt::Debug for Protocol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Protocol")
            .field("ansatz", &self.ansatz.name())
            .field("plant", &self.plant)
            .field("move", &self.mv)
            .field("coefficients", &self.coefficients)
            .finish()
    }
}

impl Protocol {
    /// A protocol from coefficients found elsewhere (an optimiser, a file). `coefficients`
    /// must have `ansatz.len()` entries.
    pub fn from_coefficients(
        plant: Arc<dyn Plant>,
        mv: Move,
        ansatz: Arc<dyn Ansatz>,
        coefficients: Vec<f64>,
        report: SolveReport,
    ) -> Self {
        assert_eq!(
            coefficients.len(),
            ansatz.len(),
            "one coefficient per basis function"
        );
        let kin = Kinematics::new(&*plant, &mv);
        let targets = [0.0, mv.d() / kin.tau_operator()[0]];
        let fast = ansatz
            .monomial_coefficients(&coefficients)
            .map(|a| Monomials::new(a, &kin, targets));
        Self {
            plant,
            mv,
            ansatz,
            coefficients,
            report,
            kin,
            fast,
            series: std::sync::OnceLock::new(),
            start: [0.0; 7],
        }
    }

    /// The same coefficients as a motion from `boundary.start` to `boundary.end`
    /// (`docs/theory.md` §12.1), whose integral conditions are `[∫₀¹ y, ∫₀¹ (1 − τ) y] =
    /// targets` ([`Boundary::conditions`](crate::Boundary::conditions)): the cart starts at
    /// `start.x` with `start.v`, and the double integral of x0'' is taken from y's own start
    /// values rather than from rest.
    pub fn between(mut self, boundary: &crate::Boundary, targets: [f64; 2]) -> Self {
        self.fast = self
            .ansatz
            .monomial_coefficients(&self.coefficients)
            .map(|a| Monomials::new(a, &self.kin, targets));
        self.series = std::sync::OnceLock::new();
        // the parts' x0 is M + Σ_{j≥2} b_j y^(j−2), which is the double integral from rest
        // only when y starts at rest; (T12.6) removes y's start values
        let b = self.kin.tau_operator();
        let (mut c0, mut c1) = (0.0, 0.0);
        for (j, &bj) in b.iter().enumerate().skip(2) {
            c0 += bj * self.ansatz.eval(&self.coefficients, 0.0, j - 2);
            c1 += bj * self.ansatz.eval(&self.coefficients, 0.0, j - 1);
        }
        let tf = self.mv.tf();
        self.start = [
            boundary.start.x - c0,
            boundary.start.v - c1 / tf,
            boundary.end.v,
            boundary.start.x,
            boundary.start.a,
            boundary.end.a,
            boundary.start.v,
        ];
        self
    }

    /// The design model.
    pub fn design_plant(&self) -> &Arc<dyn Plant> {
        &self.plant
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The ansatz.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// `y`'s coefficients in the ansatz's basis (α's in m for the single pendulum, z's in
    /// m/s² for a chain).
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// What the coefficients are coefficients of (`alpha`, `z`).
    pub fn coefficients_of(&self) -> &'static str {
        self.plant.flat().output
    }

    /// How the coefficients were found.
    pub fn report(&self) -> &SolveReport {
        &self.report
    }

    /// `y` in powers of τ (when the ansatz is polynomial).
    pub fn output_monomials(&self) -> Option<&[f64]> {
        self.fast.as_ref().map(|m| m.output[0].as_slice())
    }

    /// x0 in powers of τ, m (when the ansatz is polynomial).
    pub fn cart_monomials(&self) -> Option<&[f64]> {
        self.fast.as_ref().map(|m| m.cart[0].as_slice())
    }

    /// How to evaluate: monomials (Horner), else Chebyshev series (fitted on first use), else
    /// the basis itself.
    #[inline]
    fn form(&self) -> Form<'_> {
        if let Some(m) = &self.fast {
            return Form::Monomial(m);
        }
        let series = self
            .series
            .get_or_init(|| Series::fit(&self.kin, &*self.ansatz, &self.coefficients));
        match series {
            Some(s) => Form::Series(s),
            None => Form::Basis,
        }
    }

    /// The linear kinematics of this design.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kin
    }

    /// `(x0, tf x0', tf² x0'', tf³ x0''')` at τ from the basis itself, in parts ([`Parts`]).
    fn basis_cart_at(&self, tau: f64) -> [f64; 4] {
        let n = self.ansatz.len();
        let (mut first, mut second) = (vec![0.0; n], vec![0.0; n]);
        self.ansatz.antiderivatives(tau, &mut first, &mut second);
        let dot = |r: &[f64]| -> f64 { r.iter().zip(&self.coefficients).map(|(a, b)| a * b).sum() };
        let (first, second) = (dot(&first), dot(&second));
        let b = self.kin.tau_operator();
        let mut dy = [0.0; 32];
        for (k, o) in dy.iter_mut().enumerate().take(b.len() + 1) {
            *o = self.ansatz.eval(&self.coefficients, tau, k);
        }
        let b1 = b.get(1).copied().unwrap_or(0.0);
        let mass = [b[0] * second + b1 * first, b[0] * first, 0.0, 0.0];
        evaluation::cart_from_parts(&b, mass, &dy[..b.len() + 1])
    }

    /// `d^order y/dτ^order` at τ ∈ [0, 1] (α in m for the single pendulum).
    pub fn output(&self, tau: f64, order: usize) -> f64 {
        match self.form() {
            Form::Monomial(m) if order < m.parts.orders => {
                let mut dy = [0.0; 32];
                m.parts.y_derivatives(tau, &mut dy[..=order]);
                dy[order]
            }
            Form::Series(s) if order < 3 => s.output[order].eval(tau),
            _ => self.ansatz.eval(&self.coefficients, tau, order),
        }
    }

    /// `n ≥ 2` evenly spaced samples of the motion over `[0, tf]`.
    pub fn sample(&self, n: usize) -> Vec<Sample> {
        let n = n.max(2);
        let tf = self.mv.tf();
        let mut r = vec![[0.0; 3]; self.plant.coordinates()];
        (0..n)
            .map(|i| {
                let t = tf * i as f64 / (n - 1) as f64;
                self.reference(t, &mut r);
                Sample {
                    t,
                    cart: self.cart(t),
                    output: self.output(t / tf, 0),
                    angles: r.iter().map(|q| q[0]).collect(),
                }
            })
            .collect()
    }
}

impl Monomials {
    /// The polynomial forms of a design whose `y` is the polynomial `a` in τ.
    fn new(a: Vec<f64>, kin: &Kinematics, targets: [f64; 2]) -> Self {
        let tf = kin.tf;
        let c0 = cart_monomials(&a, &kin.accel, tf);
        let (a1, c1) = (derivative(&a), derivative(&c0));
        let (a2, c2) = (derivative(&a1), derivative(&c1));
        let (a3, c3) = (derivative(&a2), derivative(&c2));
        // y^(j) in τ for every j a reference coordinate needs
        let top = kin.coordinates.iter().map(Vec::len).max().unwrap_or(0) + 2;
        let parts = Parts::new(&a, kin, targets, top);
        // every series is a polynomial of degree ≤ deg y + 2 (the cart's acceleration has
        // the degree of y when a_0 ≠ 0), interpolated exactly at that many Lobatto points
        let points = Chebyshev::lobatto_points((a.len() + 1).max(2));
        let mut values = vec![vec![0.0; points.len()]; 1 + 3 * kin.coordinates.len()];
        let mut dy = vec![0.0; top.max(parts.b.len() + 1)];
        for (p, &tau) in points.iter().enumerate() {
            values[0][p] = parts.cart_at(tau)[2] / (tf * tf);
            parts.y_derivatives(tau, &mut dy);
            for (i, row) in kin.coordinates.iter().enumerate() {
                for order in 0..3 {
                    let terms: Vec<f64> = row
                        .iter()
                        .enumerate()
                        .map(|(j, &cj)| cj * dy[j + order] / tf.powi((j + order) as i32))
                        .collect();
                    values[1 + 3 * i + order][p] = evaluation::sum_compensated(&terms);
                }
            }
        }
        let accel_in_t: Vec<f64> = c2
            .iter()
            .enumerate()
            .map(|(k, c)| c / tf.powi(k as i32 + 2))
            .collect();
        let accel = Forcing::choose(accel_in_t, tf, &points, &values[0]);
        // q_i^(order) = Σ_j c_ij y^(j+order) / tf^(j+order) in powers of τ
        let mut y_derivs = vec![a.clone()];
        while y_derivs.len() < top {
            let next = derivative(y_derivs.last().expect("y itself"));
            y_derivs.push(next);
        }
        let reference = kin
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let q = |order: usize| {
                    let mut acc = vec![0.0; a.len()];
                    for (j, &cj) in row.iter().enumerate() {
                        let f = cj / tf.powi((j + order) as i32);
                        for (x, &c) in acc.iter_mut().zip(&y_derivs[j + order]) {
                            *x += f * c;
                        }
                    }
                    Coordinate::choose(acc, 1.0, &points, &values[1 + 3 * i + order])
                };
                [q(0), q(1), q(2)]
            })
            .collect();
        Self {
            output: [a, a1, a2, a3],
            cart: [c0, c1, c2, c3],
            accel,
            reference,
            parts,
        }
    }
}

/// One sample of a protocol.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Cart state.
    #[serde(flatten)]
    pub cart: CartState,
    /// `y(t)` (α in m for the single pendulum).
    pub output: f64,
    /// The designed coordinates `q_i(t)` (rad for angles).
    pub angles: Vec<f64>,
}

impl CartMotion for Protocol {
    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn cart(&self, t: f64) -> CartState {
        let tf = self.mv.tf();
        let [x_start, v_start, v_end, x_at_start, a_start, a_end, v_at_start] = self.start;
        if t <= 0.0 {
            return CartState {
                position: x_at_start,
                velocity: v_at_start,
                acceleration: a_start,
                jerk: 0.0,
            };
        }
        let tau = (t / tf).clamp(0.0, 1.0);
        let [x, v, acc, jerk] = match self.form() {
            Form::Monomial(m) => m.parts.cart_at(tau),
            Form::Series(s) => s.cart_at(tau),
            Form::Basis => self.basis_cart_at(tau),
        };
        let state = CartState {
            position: x_start + v_start * t.min(tf) + x,
            velocity: v_start + v / tf,
            acceleration: acc / (tf * tf),
            jerk: jerk / (tf * tf * tf),
        };
        if t >= tf {
            CartState {
                position: state.position,
                velocity: v_end,
                acceleration: a_end,
                jerk: 0.0,
            }
        } else {
            state
        }
    }

    #[inline]
    fn acceleration(&self, t: f64) -> f64 {
        let tf = self.mv.tf();
        if t <= 0.0 {
            return self.start[4];
        }
        if t >= tf {
            return self.start[5];
        }
        match self.form() {
            Form::Monomial(m) => m.accel.eval(t, t / tf),
            Form::Series(s) => s.accel.eval(t / tf),
            Form::Basis => self.kin.eval(
                &*self.ansatz,
                &self.coefficients,
                CartQuantity::Acceleration,
                t / tf,
            ),
        }
    }

    #[inline]
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        let tf = self.mv.tf();
        if (t <= 0.0 || t >= tf) && self.start == [0.0; 7] {
            out.iter_mut().for_each(|o| *o = [0.0; 3]);
            return;
        }
        // between two states the coordinates at the ends are the boundary's (T12.2)
        let tau = (t / tf).clamp(0.0, 1.0);
        match self.form() {
            Form::Monomial(m) => {
                for (o, r) in out.iter_mut().zip(&m.reference) {
                    *o = [
                        r[0].eval(tau, tau),
                        r[1].eval(tau, tau),
                        r[2].eval(tau, tau),
                    ];
                }
            }
            Form::Series(s) => {
                for (o, r) in out.iter_mut().zip(&s.reference) {
                    *o = [r[0].eval(tau), r[1].eval(tau), r[2].eval(tau)];
                }
            }
            Form::Basis => {
                for (i, o) in out.iter_mut().enumerate() {
                    let q = |order| {
                        self.kin
                            .eval_coordinate(&*self.ansatz, &self.coefficients, i, order, tau)
                    };
                    *o = [q(0), q(1), q(2)];
                }
            }
        }
    }

    fn plant(&self) -> &dyn Plant {
        &*self.plant
    }

    fn label(&self) -> String {
        self.ansatz.name()
    }
}

impl Serialize for Protocol {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Record<'a> {
            ansatz: String,
            plant: String,
            plant_parameters: String,
            d: f64,
            tf: f64,
            coefficients_of: &'static str,
            basis_coefficients: &'a [f64],
            output_monomials: Option<&'a [f64]>,
            cart_monomials: Option<&'a [f64]>,
            report: &'a SolveReport,
        }
        Record {
            ansatz: self.ansatz.name(),
            plant: self.plant.name(),
            plant_parameters: self.plant.describe(),
            d: self.mv.d(),
            tf: self.mv.tf(),
            coefficients_of: self.coefficients_of(),
            basis_coefficients: &self.coefficients,
            output_monomials: self.output_monomials(),
            cart_monomials: self.cart_monomials(),
            report: &self.report,
        }
        .serialize(serializer)
    }
}
