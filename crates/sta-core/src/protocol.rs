//! A designed motion: α's coefficients in an ansatz, and the cart trajectory they define
//! (`docs/theory.md` (T2.1)–(T2.3)).
//!
//! A [`Protocol`] is evaluable at any `t` (cart position, velocity, acceleration, jerk; α and
//! its derivatives), sampled on request, and serialisable. When the ansatz is a faithful
//! polynomial the cart polynomial is formed once and evaluated by Horner's rule, which keeps the
//! simulator's right-hand side to a few dozen flops.

use std::sync::Arc;

use serde::{Serialize, Serializer};

use crate::ansatz::Ansatz;
use crate::chebyshev::Chebyshev;
use crate::kinematics::{CartQuantity, Kinematics};
use crate::motion::{CartMotion, CartState};
use crate::movement::Move;
use crate::pendulum::Pendulum;

/// The residual of one condition at the solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionResidual {
    /// Condition name.
    pub name: String,
    /// Its target value.
    pub target: f64,
    /// `ℓ(α) − target`.
    pub residual: f64,
}

/// How the coefficients were found: residuals, rank, conditioning, objective.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct SolveReport {
    /// Every condition with its residual, in the order given.
    pub conditions: Vec<ConditionResidual>,
    /// `σ_max/σ_min` of the independent, row-scaled conditions.
    pub condition_number: f64,
    /// Number of independent conditions.
    pub rank: usize,
    /// Number of coefficients of the ansatz.
    pub coefficients: usize,
    /// Conditions the ansatz meets by itself (their rows vanish).
    pub identically_met: Vec<String>,
    /// Conditions implied by earlier ones.
    pub redundant: Vec<String>,
    /// Objective that fixed the spare freedom, if there was any.
    pub objective: Option<String>,
    /// Its value at the solution.
    pub objective_value: Option<f64>,
}

impl SolveReport {
    /// The report of coefficients `c` found for `system` (reduced as `reduction`), with the
    /// objective that fixed the spare freedom and its value, if any.
    pub fn new(
        system: &crate::builder::LinearSystem,
        reduction: &crate::builder::Reduction,
        c: &nalgebra::DVector<f64>,
        objective: Option<(String, f64)>,
    ) -> Self {
        let res = system.residuals(c);
        let names = system.names();
        let named = |rows: &[usize]| rows.iter().map(|&i| names[i].clone()).collect();
        Self {
            conditions: names
                .iter()
                .enumerate()
                .map(|(i, name)| ConditionResidual {
                    name: name.clone(),
                    target: system.rhs()[i],
                    residual: res[i],
                })
                .collect(),
            condition_number: reduction.condition_number,
            rank: reduction.rank(),
            coefficients: c.len(),
            identically_met: named(&reduction.identically_met),
            redundant: named(&reduction.redundant),
            objective: objective.as_ref().map(|o| o.0.clone()),
            objective_value: objective.map(|o| o.1),
        }
    }

    /// Largest |residual| relative to `max(|target|, scale)`.
    pub fn max_relative_residual(&self, scale: f64) -> f64 {
        self.conditions
            .iter()
            .map(|c| c.residual.abs() / c.target.abs().max(scale))
            .fold(0.0, f64::max)
    }
}

/// Polynomials in τ of α and x0 and their first three τ-derivatives, lowest power first.
#[derive(Debug, Clone, PartialEq)]
struct Monomials {
    alpha: [Vec<f64>; 4],
    cart: [Vec<f64>; 4],
    /// The mass position `x0 + α` (T2.3 without its `−α` term) and its τ-derivative. Its
    /// coefficients are O(d) whatever ω tf is; `x0 = mass − α` is evaluated as that difference,
    /// never from `cart[0]`, whose coefficients are α-sized when ω tf ≪ 1 (α ~ d/(ω tf)²) and
    /// would drown the O(d) part in their rounding.
    mass: [Vec<f64>; 2],
    /// `r` with `α = τ³(τ−1)³ r(τ)`: α with its six end conditions (T2.4) built in, when they
    /// hold to rounding. α, α', α'' then vanish exactly at the ends however large α is
    /// (α ~ d/(ω tf)² ≫ d when ω tf ≪ 1), where Horner on α's own coefficients leaves
    /// rounding of order ε·|α| — metres for a move of 2 m in a microsecond.
    factored: Option<Vec<f64>>,
    /// x0''(t) in powers of t (not τ), m/s^(k+2): the simulator's hot path without divisions.
    accel_in_t: Vec<f64>,
}

fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, a)| k as f64 * a)
        .collect()
}

#[inline]
fn horner(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

/// `a + b` as the rounded sum and its exact rounding error (Knuth's TwoSum).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Horner's rule with the rounding errors of every step carried along (Graillat, Langlois and
/// Louvet's compensated Horner): as accurate as Horner in twice the precision. Used for the
/// cart position and velocity, whose value at the ends is a sum of coefficients that must
/// cancel (α(1) = 0); not on the simulator's hot path.
fn horner_compensated(p: &[f64], x: f64) -> (f64, f64) {
    let Some((&last, rest)) = p.split_last() else {
        return (0.0, 0.0);
    };
    let (mut s, mut c) = (last, 0.0);
    for &a in rest.iter().rev() {
        let prod = s * x;
        let prod_err = s.mul_add(x, -prod);
        let (sum, sum_err) = two_sum(prod, a);
        s = sum;
        c = c * x + (prod_err + sum_err);
    }
    (s, c)
}

/// `p(x) − q(x)` with both polynomials evaluated by compensated Horner.
fn difference(p: &[f64], q: &[f64], x: f64) -> f64 {
    let (ps, pc) = horner_compensated(p, x);
    let (qs, qc) = horner_compensated(q, x);
    let (s, e) = two_sum(ps, -qs);
    s + (e + (pc - qc))
}

/// `r` with `a(τ) = τ³(τ−1)³ r(τ)`, when the remainders of that division (α, α', α'' at the
/// ends) are rounding: each below `1e-9` of the largest coefficient.
fn factor_ends(a: &[f64]) -> Option<Vec<f64>> {
    if a.len() < 7 {
        return None;
    }
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let small = |v: f64| v.abs() <= 1e-9 * scale;
    if !(scale > 0.0 && scale.is_finite() && a[..3].iter().all(|&v| small(v))) {
        return None;
    }
    // divide by τ³ (remainder a0 + a1 τ + a2 τ²), then three times by (τ − 1) by synthetic
    // division (each remainder is the value at τ = 1 of the quotient so far)
    let mut q = a[3..].to_vec();
    for _ in 0..3 {
        let n = q.len();
        let mut out = vec![0.0; n - 1];
        let mut acc = 0.0;
        for k in (1..n).rev() {
            acc += q[k];
            out[k - 1] = acc;
        }
        let remainder = acc + q[0];
        if !small(remainder) {
            return None;
        }
        q = out;
    }
    Some(q)
}

/// `[u, u', u'', u''']` of `u = τ³(τ−1)³ = p³`, `p = τ(τ−1)`, in factored form, so that they
/// vanish exactly at the ends (`τ − 1` is exact for τ ∈ [1/2, 2]).
#[inline]
fn end_weight(tau: f64) -> [f64; 4] {
    let p = tau * (tau - 1.0);
    let p1 = 2.0 * tau - 1.0;
    [
        p * p * p,
        3.0 * p * p * p1,
        6.0 * p * (p1 * p1 + p),
        6.0 * p1 * p1 * p1 + 36.0 * p * p1,
    ]
}

/// `[α, α', α'', α''']` of `α = u r` (Leibniz's rule).
fn factored_alpha(r: &[f64], tau: f64) -> [f64; 4] {
    let r0 = r.to_vec();
    let r1 = derivative(&r0);
    let r2 = derivative(&r1);
    let r3 = derivative(&r2);
    let v = [
        horner(&r0, tau),
        horner(&r1, tau),
        horner(&r2, tau),
        horner(&r3, tau),
    ];
    let u = end_weight(tau);
    [
        u[0] * v[0],
        u[1] * v[0] + u[0] * v[1],
        u[2] * v[0] + 2.0 * u[1] * v[1] + u[0] * v[2],
        u[3] * v[0] + 3.0 * u[2] * v[1] + 3.0 * u[1] * v[2] + u[0] * v[3],
    ]
}

/// `τ³(τ−1)³ r` in powers of τ.
fn expand_factored(r: &[f64]) -> Vec<f64> {
    let u = [0.0, 0.0, 0.0, -1.0, 3.0, -3.0, 1.0];
    let mut p = vec![0.0; r.len() + u.len() - 1];
    for (i, &ui) in u.iter().enumerate() {
        for (j, &rj) in r.iter().enumerate() {
            p[i + j] += ui * rj;
        }
    }
    p
}

/// The mass position `x0 + α` in powers of τ from α's: (T2.3) without its `−α` term,
/// `S ∫∫α + α(0) + α'(0) τ` with `S = σω²tf²`. Every coefficient is O(d).
fn mass_monomials(alpha: &[f64], stiffness: f64) -> Vec<f64> {
    let mut p = vec![0.0; alpha.len() + 2];
    for (k, &a) in alpha.iter().enumerate() {
        p[k + 2] = stiffness * a / ((k + 1) as f64 * (k + 2) as f64);
    }
    p[0] = alpha.first().copied().unwrap_or(0.0);
    if p.len() > 1 {
        p[1] = alpha.get(1).copied().unwrap_or(0.0);
    }
    p
}

/// Cart position in powers of τ from α's: (T2.3) with `S = σω²tf²`.
pub fn cart_monomials(alpha: &[f64], stiffness: f64) -> Vec<f64> {
    let mut p = vec![0.0; alpha.len() + 2];
    for (k, &a) in alpha.iter().enumerate() {
        p[k + 2] += stiffness * a / ((k + 1) as f64 * (k + 2) as f64);
        p[k] -= a;
    }
    p[0] += alpha.first().copied().unwrap_or(0.0);
    if p.len() > 1 {
        p[1] += alpha.get(1).copied().unwrap_or(0.0);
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
    /// x0'' and x0''' in SI units as functions of τ. Position and velocity are evaluated as
    /// mass − α ([`Series::position`]), not from a series of their own.
    cart: [Chebyshev; 2],
    /// α, α_τ, α_ττ in metres.
    alpha: [Chebyshev; 3],
    /// `S ∫₀^τ α` and `S ∫₀^τ∫ α` (m): the mass position's O(d) parts.
    mass: [Chebyshev; 2],
    /// α(0) and α_τ(0), m.
    start: [f64; 2],
    /// tf, s.
    tf: f64,
}

impl Series {
    /// Fits x0''(τ) and α(τ); `None` when either series does not converge.
    fn fit(kin: &Kinematics, ansatz: &dyn Ansatz, c: &[f64]) -> Option<Self> {
        let (tf, s) = (kin.tf, kin.sigma * kin.omega2);
        let acc = Chebyshev::fit(|t| s * ansatz.eval(c, t, 0) - ansatz.eval(c, t, 2) / (tf * tf))?;
        // α and its derivatives are fitted each by itself: differentiating a series twice
        // would cost up to N⁴ ulps at high degree
        let alpha = Chebyshev::fit(|t| ansatz.eval(c, t, 0))?;
        let a1 = Chebyshev::fit(|t| ansatz.eval(c, t, 1))?;
        let a2 = Chebyshev::fit(|t| ansatz.eval(c, t, 2))?;
        let jerk = acc.derivative().scaled(1.0 / tf);
        let stiffness = kin.stiffness();
        let first = alpha.integral();
        let second = first.integral().scaled(stiffness);
        let start = [alpha.eval(0.0), a1.eval(0.0)];
        Some(Self {
            cart: [acc, jerk],
            mass: [first.scaled(stiffness), second],
            alpha: [alpha, a1, a2],
            start,
            tf,
        })
    }

    /// x0(τ) = (S∫∫α + α(0) + α_τ(0) τ) − α(τ): the O(d) mass position minus α, so that the
    /// O(d) part is not lost in the rounding of an α-sized series when ω tf ≪ 1.
    fn position(&self, tau: f64) -> f64 {
        (self.mass[1].eval(tau) + self.start[0] + self.start[1] * tau) - self.alpha[0].eval(tau)
    }

    /// x0'(τ) = (S∫α + α_τ(0) − α_τ(τ))/tf.
    fn velocity(&self, tau: f64) -> f64 {
        ((self.mass[0].eval(tau) + self.start[1]) - self.alpha[1].eval(tau)) / self.tf
    }
}

/// A motion designed on the linear model: α = Σ c_k φ_k in some ansatz.
#[derive(Clone)]
pub struct Protocol {
    pendulum: Pendulum,
    mv: Move,
    ansatz: Arc<dyn Ansatz>,
    coefficients: Vec<f64>,
    report: SolveReport,
    fast: Option<Monomials>,
    /// Built on first evaluation, so that designing (in sweeps, in optimisers) does not pay
    /// for it; `None` inside when the series do not converge.
    series: std::sync::OnceLock<Option<Series>>,
}

impl std::fmt::Debug for Protocol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Protocol")
            .field("ansatz", &self.ansatz.name())
            .field("pendulum", &self.pendulum)
            .field("move", &self.mv)
            .field("coefficients", &self.coefficients)
            .finish()
    }
}

impl Protocol {
    /// A protocol from coefficients found elsewhere (an optimiser, a file). `coefficients`
    /// must have `ansatz.len()` entries.
    pub fn from_coefficients(
        pendulum: Pendulum,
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
        let kin = Kinematics::new(&pendulum, &mv);
        let fast = ansatz.monomial_coefficients(&coefficients).map(|a| {
            let c0 = cart_monomials(&a, kin.stiffness());
            let (a1, c1) = (derivative(&a), derivative(&c0));
            let (a2, c2) = (derivative(&a1), derivative(&c1));
            let (a3, c3) = (derivative(&a2), derivative(&c2));
            let tf = mv.tf();
            let accel_in_t = c2
                .iter()
                .enumerate()
                .map(|(k, c)| c / tf.powi(k as i32 + 2))
                .collect();
            let factored = factor_ends(&a);
            // the mass position of the α that is evaluated (the factored one when there is
            // one), so that both parts of x0 = mass − α describe the same α
            let m0 = match &factored {
                Some(r) => mass_monomials(&expand_factored(r), kin.stiffness()),
                None => mass_monomials(&a, kin.stiffness()),
            };
            let m1 = derivative(&m0);
            Monomials {
                alpha: [a, a1, a2, a3],
                cart: [c0, c1, c2, c3],
                mass: [m0, m1],
                factored,
                accel_in_t,
            }
        });
        let series = std::sync::OnceLock::new();
        Self {
            pendulum,
            mv,
            ansatz,
            coefficients,
            report,
            fast,
            series,
        }
    }

    /// The design model.
    pub fn pendulum(&self) -> &Pendulum {
        &self.pendulum
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The ansatz.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// α's coefficients in the ansatz's basis, m.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// How the coefficients were found.
    pub fn report(&self) -> &SolveReport {
        &self.report
    }

    /// α in powers of τ, m (when the ansatz is polynomial).
    pub fn alpha_monomials(&self) -> Option<&[f64]> {
        self.fast.as_ref().map(|m| m.alpha[0].as_slice())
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
            .get_or_init(|| Series::fit(&self.kinematics(), &*self.ansatz, &self.coefficients));
        match series {
            Some(s) => Form::Series(s),
            None => Form::Basis,
        }
    }

    /// The linear kinematics of this design.
    pub fn kinematics(&self) -> Kinematics {
        Kinematics::new(&self.pendulum, &self.mv)
    }

    /// Cart position and velocity from the basis itself, as the O(d) mass position minus α
    /// (see [`Monomials::mass`] for why not as one sum).
    fn mass_minus_alpha(&self, tau: f64) -> (f64, f64) {
        let n = self.ansatz.len();
        let (mut first, mut second) = (vec![0.0; n], vec![0.0; n]);
        self.ansatz.antiderivatives(tau, &mut first, &mut second);
        let dot = |r: &[f64]| -> f64 { r.iter().zip(&self.coefficients).map(|(a, b)| a * b).sum() };
        let (s, tf) = (self.kinematics().stiffness(), self.mv.tf());
        let e = |t, j| self.ansatz.eval(&self.coefficients, t, j);
        let position = (s * dot(&second) + e(0.0, 0) + e(0.0, 1) * tau) - e(tau, 0);
        let velocity = ((s * dot(&first) + e(0.0, 1)) - e(tau, 1)) / tf;
        (position, velocity)
    }

    /// `d^order α/dτ^order` at τ ∈ [0, 1], m.
    pub fn alpha(&self, tau: f64, order: usize) -> f64 {
        match self.form() {
            Form::Monomial(m) if order < 4 => horner(&m.alpha[order], tau),
            Form::Series(s) if order < 3 => s.alpha[order].eval(tau),
            _ => self.ansatz.eval(&self.coefficients, tau, order),
        }
    }

    /// `n ≥ 2` evenly spaced samples of the motion over `[0, tf]`.
    pub fn sample(&self, n: usize) -> Vec<Sample> {
        let n = n.max(2);
        let tf = self.mv.tf();
        (0..n)
            .map(|i| {
                let t = tf * i as f64 / (n - 1) as f64;
                Sample {
                    t,
                    cart: self.cart(t),
                    alpha: self.alpha(t / tf, 0),
                }
            })
            .collect()
    }
}

/// One sample of a protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Cart state.
    #[serde(flatten)]
    pub cart: CartState,
    /// α(t), m.
    pub alpha: f64,
}

impl CartMotion for Protocol {
    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn cart(&self, t: f64) -> CartState {
        let tf = self.mv.tf();
        let at_rest = |position| CartState {
            position,
            ..Default::default()
        };
        if t <= 0.0 {
            return at_rest(0.0);
        }
        let tau = (t / tf).min(1.0);
        let state = match self.form() {
            Form::Monomial(Monomials {
                mass,
                factored: Some(r),
                ..
            }) => {
                let al = factored_alpha(r, tau);
                let s = self.kinematics().stiffness();
                let minus = |p: &[f64], a: f64| {
                    let (ps, pc) = horner_compensated(p, tau);
                    let (v, e) = two_sum(ps, -a);
                    v + (e + pc)
                };
                CartState {
                    position: minus(&mass[0], al[0]),
                    velocity: minus(&mass[1], al[1]) / tf,
                    acceleration: (s * al[0] - al[2]) / (tf * tf),
                    jerk: (s * al[1] - al[3]) / (tf * tf * tf),
                }
            }
            Form::Monomial(m) => CartState {
                position: difference(&m.mass[0], &m.alpha[0], tau),
                velocity: difference(&m.mass[1], &m.alpha[1], tau) / tf,
                acceleration: horner(&m.cart[2], tau) / (tf * tf),
                jerk: horner(&m.cart[3], tau) / (tf * tf * tf),
            },
            Form::Series(s) => CartState {
                position: s.position(tau),
                velocity: s.velocity(tau),
                acceleration: s.cart[0].eval(tau),
                jerk: s.cart[1].eval(tau),
            },
            Form::Basis => {
                let kin = self.kinematics();
                let e = |q| kin.eval(&*self.ansatz, &self.coefficients, q, tau);
                let (position, velocity) = self.mass_minus_alpha(tau);
                CartState {
                    position,
                    velocity,
                    acceleration: e(CartQuantity::Acceleration),
                    jerk: e(CartQuantity::Jerk),
                }
            }
        };
        if t >= tf {
            // a series fitted to α carries rounding of α's size even where α vanishes: the
            // final position of a non-monomial design comes from the basis itself, whose end
            // values are exact (a Bernstein basis is 0 or 1 at τ = 1)
            match self.form() {
                Form::Monomial(_) => at_rest(state.position),
                _ => at_rest(self.mass_minus_alpha(1.0).0),
            }
        } else {
            state
        }
    }

    #[inline]
    fn acceleration(&self, t: f64) -> f64 {
        let tf = self.mv.tf();
        if t <= 0.0 || t >= tf {
            return 0.0;
        }
        match self.form() {
            Form::Monomial(m) => horner(&m.accel_in_t, t),
            Form::Series(s) => s.cart[0].eval(t / tf),
            Form::Basis => {
                let tau = t / tf;
                let s = self.pendulum.sigma() * self.pendulum.omega2();
                s * self.ansatz.eval(&self.coefficients, tau, 0)
                    - self.ansatz.eval(&self.coefficients, tau, 2) / (tf * tf)
            }
        }
    }

    fn reference_angle(&self, t: f64) -> [f64; 3] {
        let tf = self.mv.tf();
        if t <= 0.0 || t >= tf {
            return [0.0; 3];
        }
        let (tau, l) = (t / tf, self.pendulum.l());
        [
            self.alpha(tau, 0) / l,
            self.alpha(tau, 1) / (l * tf),
            self.alpha(tau, 2) / (l * tf * tf),
        ]
    }

    fn design_pendulum(&self) -> Pendulum {
        self.pendulum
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
            system: &'static str,
            l: f64,
            g: f64,
            d: f64,
            tf: f64,
            basis_coefficients: &'a [f64],
            alpha_monomials: Option<&'a [f64]>,
            cart_monomials: Option<&'a [f64]>,
            report: &'a SolveReport,
        }
        Record {
            ansatz: self.ansatz.name(),
            system: self.pendulum.orientation().as_str(),
            l: self.pendulum.l(),
            g: self.pendulum.g(),
            d: self.mv.d(),
            tf: self.mv.tf(),
            basis_coefficients: &self.coefficients,
            alpha_monomials: self.alpha_monomials(),
            cart_monomials: self.cart_monomials(),
            report: &self.report,
        }
        .serialize(serializer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bases::Polynomial;
    use crate::design::LinearDesign;

    /// x0(τ) of (T2.7), written out independently: d·s(τ) − α, α = d/(ω²tf²)·2520 τ³(1−τ)³(1−2τ).
    fn closed_form(l: f64, d: f64, tf: f64, tau: f64) -> f64 {
        let s = 126.0 * tau.powi(5) - 420.0 * tau.powi(6) + 540.0 * tau.powi(7)
            - 315.0 * tau.powi(8)
            + 70.0 * tau.powi(9);
        let w2 = crate::STANDARD_GRAVITY / l;
        d * s - d / (w2 * tf * tf) * 2520.0 * (tau * (1.0 - tau)).powi(3) * (1.0 - 2.0 * tau)
    }

    #[test]
    fn short_moves_end_at_d_and_follow_the_closed_form() {
        for tf in [1e-9, 1e-6, 1e-3, 0.1, 6.0, 60.0] {
            let p = LinearDesign::new(
                Pendulum::new(10.0).unwrap(),
                Move::new(2.0, tf).unwrap(),
                Polynomial::paper(),
            )
            .solve()
            .unwrap();
            let end = p.cart(tf);
            assert!(
                (end.position - 2.0).abs() <= 2e-9,
                "tf {tf}: {}",
                end.position
            );
            // mid-move x0 is α-sized: agreement relative to α's scale (and to d)
            let alpha_scale = 2.0 / (crate::STANDARD_GRAVITY / 10.0 * tf * tf) * 2520.0 / 64.0;
            for i in 1..10 {
                let tau = i as f64 / 10.0;
                let (got, want) = (p.cart(tau * tf).position, closed_form(10.0, 2.0, tf, tau));
                assert!(
                    (got - want).abs() <= 1e-12 * alpha_scale.max(2.0),
                    "tf {tf} τ {tau}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn the_end_factor_is_exact_and_refuses_what_does_not_vanish() {
        // α = τ³(τ−1)³(2 − τ): the division recovers 2 − τ
        let r = [2.0, -1.0];
        let a = expand_factored(&r);
        assert_eq!(factor_ends(&a), Some(r.to_vec()));
        // a polynomial that does not vanish at τ = 1 has no such factor
        let mut b = a.clone();
        b[0] += 0.0;
        b[7] += 1e-3;
        assert_eq!(factor_ends(&b), None);
        // the factored derivatives vanish exactly at both ends
        for tau in [0.0, 1.0] {
            let v = factored_alpha(&r, tau);
            assert_eq!(&v[..3], &[0.0, 0.0, 0.0]);
        }
    }

    #[test]
    fn compensated_horner_recovers_a_cancelling_sum() {
        // (τ − 1)^7 expanded: at τ = 1 plain sums leave rounding of the binomials' size
        let p: Vec<f64> = (0..=7)
            .map(|k| {
                let binom = (1..=k).fold(1.0, |c, j| c * (7 - j + 1) as f64 / j as f64);
                binom * if (7 - k) % 2 == 0 { 1.0 } else { -1.0 } * 1e12
            })
            .collect();
        let (s, c) = horner_compensated(&p, 1.0 + 1e-3);
        let want = 1e12 * 1e-21;
        assert!(((s + c) - want).abs() <= 1e-6 * want, "{} vs {want}", s + c);
    }
}
