//! The cancellation-free parts of a polynomial design's cart motion (`docs/theory.md` (T2.3),
//! (T7.4), §7.3): `y` in factored form with the O(d) parts anchored at the nearer end, and
//! the representation of the simulator's hot-path polynomials (x0'' and the designed
//! coordinates) chosen by faithfulness to those values.

use crate::chebyshev::Chebyshev;
use crate::evaluation;
use crate::kinematics::Kinematics;
use crate::lanes::F64x2;

/// A polynomial on the simulator's hot path. Horner's rule on its monomials where they
/// evaluate to within 1e-12 of the cancellation-free values ([`Parts`]) at every Lobatto point
/// (a single pendulum's degree-7 design: the fewest flops and the shortest dependency chain);
/// else Horner's rule in `x = 2τ − 1` on the monomials of the Chebyshev series through those
/// values, where they meet the same test (a double pendulum's degree-11 design: a third of
/// Clenshaw's time); otherwise that Chebyshev series. A chain's cart polynomial of degree
/// 4N + 3 has large alternating coefficients that cancel as they are formed, and Horner's
/// rule on them is noisy (1e-7 relative near τ = 1 for a triple pendulum), which an
/// integrator at rtol 1e-12 answers by collapsing its step.
///
/// `SPLIT` is the evaluation scheme, fixed by the type: `false`, Horner's rule, the same
/// operations in the same order as [`evaluation::horner`] (so the same value to the bit), for
/// the designed coordinates ([`Coordinate`]), which the deviation form adds to its integrated
/// state (a single pendulum's figures there as they were); `true`, Horner's rule up to
/// [`HORNER_MAX`] coefficients (a single pendulum's `poly7` and `poly:9`, to the bit) and the
/// even/odd split of [`even_odd_fixed`] beyond (a chain's), for the cart's forcing x0''
/// ([`Forcing`]), evaluated first at every stage of the integrator, where a double pendulum's
/// eleven dependent multiply–adds were the longest path through its right-hand side.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Hot<const SPLIT: bool> {
    /// Coefficients in powers of the monomial variable (t or τ).
    Monomial(Vec<f64>),
    /// Coefficients in powers of `2τ − 1`.
    Centered(Vec<f64>),
    /// A series in τ.
    Series(Chebyshev),
}

/// The cart's forcing x0'' on the hot path (the even/odd split for long polynomials).
pub(super) type Forcing = Hot<true>;

/// A designed coordinate on the hot path (Horner's rule).
pub(super) type Coordinate = Hot<false>;

impl<const SPLIT: bool> Hot<SPLIT> {
    /// The monomials `coef` in the variable `x = scale · τ` if they reproduce `values` (taken
    /// at `points`, τ), else the series through the values.
    pub(super) fn choose(coef: Vec<f64>, scale: f64, points: &[f64], values: &[f64]) -> Self {
        let size = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let faithful = |p: &dyn Fn(f64) -> f64| {
            points
                .iter()
                .zip(values)
                .all(|(&tau, &v)| (p(tau) - v).abs() <= 1e-12 * size)
        };
        if faithful(&|tau| polynomial::<SPLIT>(&coef, scale * tau)) {
            return Self::Monomial(coef);
        }
        let series = Chebyshev::from_lobatto_values(values);
        let centered = series.centered_monomials();
        if faithful(&|tau| polynomial::<SPLIT>(&centered, 2.0 * tau - 1.0)) {
            Self::Centered(centered)
        } else {
            Self::Series(series)
        }
    }

    /// The value at `x` (the monomial variable) = `scale · tau`.
    #[inline(always)]
    pub(super) fn eval(&self, x: f64, tau: f64) -> f64 {
        match self {
            Self::Monomial(c) => polynomial::<SPLIT>(c, x),
            Self::Centered(c) => polynomial::<SPLIT>(c, 2.0 * tau - 1.0),
            Self::Series(s) => s.eval(tau),
        }
    }
}

/// A hot polynomial's value by the scheme `SPLIT` of [`Hot`], unrolled for the lengths the
/// designs of one to three links give (x0'' of degree 5 to 15, the coordinates of degree 7 to
/// 15): the generic loop spends three times the instructions of the arithmetic on its own
/// control, and x0'' is evaluated at every stage.
#[inline(always)]
fn polynomial<const SPLIT: bool>(c: &[f64], x: f64) -> f64 {
    macro_rules! by_length {
        ($($k:literal)*) => {
            match c.len() {
                $($k => {
                    let c: &[f64; $k] = c.try_into().expect("the length just matched");
                    if $k <= HORNER_MAX || !SPLIT {
                        horner_fixed(c, x)
                    } else {
                        even_odd_fixed(c, x)
                    }
                })*
                _ => evaluation::horner(c, x),
            }
        };
    }
    by_length!(4 5 6 7 8 9 10 11 12 13 14 15 16)
}

/// The most coefficients a [`Forcing`] evaluates by Horner's rule: a single pendulum's
/// designs up to `poly:9` (x0'' of degree 7 has eight).
const HORNER_MAX: usize = 8;

/// Horner's rule on exactly `K` coefficients, from an accumulator of zero like
/// [`evaluation::horner`]'s fold.
#[inline(always)]
fn horner_fixed<const K: usize>(c: &[f64; K], x: f64) -> f64 {
    let mut acc = 0.0;
    for &a in c.iter().rev() {
        acc = acc * x + a;
    }
    acc
}

/// Horner's rule in y = x² on the even and the odd coefficients side by side (two lanes:
/// `p(x) = P₀(x²) + x P₁(x²)`), for exactly `K` coefficients: ⌈K/2⌉ − 1 packed multiply–adds
/// and one more, where Horner's rule takes K − 1 in a row.
#[inline(always)]
fn even_odd_fixed<const K: usize>(c: &[f64; K], x: f64) -> f64 {
    let y = F64x2::splat(x * x);
    let pairs = K.div_ceil(2);
    let pair = |j: usize| match c.get(2 * j..2 * j + 2) {
        Some(p) => F64x2::load(p.try_into().expect("two coefficients")),
        None => F64x2::new(c[2 * j], 0.0),
    };
    let mut acc = pair(pairs - 1);
    for j in (0..pairs - 1).rev() {
        acc = acc * y + pair(j);
    }
    let [even, odd] = acc.to_array();
    even + x * odd
}

/// `b_j = a_j tf^(2−j)`, the O(d) parts `M = b_0∫∫y + b_1∫y` and `b_0∫y` of position and
/// velocity (powers of τ), and `y`'s derivatives up to `deg P + 1`: factored when `y` meets its
/// end conditions to rounding (so that they vanish exactly there), plain polynomials otherwise.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Parts {
    pub(super) b: Vec<f64>,
    mass: [Vec<f64>; 2],
    /// `[∫₀¹ y, ∫₀¹ (1 − τ) y]` of the factored form.
    at_end: Option<[f64; 2]>,
    /// `(m, r^(i))` with `y = τ^m (τ − 1)^m r`.
    factored: Option<(usize, Vec<Vec<f64>>)>,
    /// `y^(k)` in powers of τ, used when `factored` is `None`.
    derivs: Vec<Vec<f64>>,
    /// How many of y's derivatives (orders `0..orders`) [`Parts::y_derivatives`] gives.
    pub(super) orders: usize,
}

impl Parts {
    /// The parts of the design `y` (powers of τ) whose integral conditions are
    /// `[∫₀¹ y, ∫₀¹ (1 − τ) y] = targets` (`[0, d/b_0]` for a rest-to-rest move by `d`).
    ///
    /// When `y` factors as `τ^m (τ − 1)^m r` to rounding, `r` is polished by a correction
    /// `δ_0 + δ_1 τ` that makes the two integral conditions (T7.6) hold to rounding again:
    /// dropping the division's remainders moves them by as much as the solve's own error in
    /// the coefficients, which for high-degree monomials (poly:15) is 1e-8 of `d`.
    ///
    /// `orders` is how many of y's derivatives the caller needs (at least `deg P + 2`, which
    /// the cart takes).
    pub(super) fn new(y: &[f64], kin: &Kinematics, targets: [f64; 2], orders: usize) -> Self {
        let b = kin.tau_operator();
        let m = b.len();
        let top = orders.max(b.len() + 1);
        let factored = evaluation::factor_ends(y, m).map(|mut r| {
            evaluation::polish_integrals(&mut r, m, targets);
            let mut dr = vec![r];
            for i in 1..top {
                let next = derivative(&dr[i - 1]);
                dr.push(next);
            }
            (m, dr)
        });
        // the O(d) parts of the y that is evaluated, so that both parts describe the same y
        let y_eval = match &factored {
            Some((m, dr)) => evaluation::expand_factored(&dr[0], *m),
            None => y.to_vec(),
        };
        let mass0 = evaluation::mass_monomials(&y_eval, &b);
        let mass1 = evaluation::mass_monomials(&y_eval, &[0.0, b[0]]);
        // the whole integrals `∫ y`, `∫ (1 − τ) y` of the factored form, from which the O(d)
        // parts near τ = 1 are evaluated without cancellation
        let at_end = factored
            .as_ref()
            .map(|(m, dr)| evaluation::factored_integrals(&dr[0], *m));
        let mut derivs = vec![y_eval];
        if factored.is_none() {
            for i in 1..top {
                let next = derivative(&derivs[i - 1]);
                derivs.push(next);
            }
        }
        Self {
            b,
            mass: [mass0, mass1],
            at_end,
            factored,
            derivs,
            orders: top,
        }
    }

    /// `y^(k)(τ)` for `k = 0..out.len()` (at most [`orders`](Parts::orders)): from the
    /// factored form when there is one, so that no derivative below `m` is rounding at the
    /// ends.
    pub(super) fn y_derivatives(&self, tau: f64, out: &mut [f64]) {
        let n = self.orders.min(out.len());
        let out = &mut out[..n];
        match &self.factored {
            Some((m, r)) => evaluation::factored_derivatives(r, *m, tau, out),
            None => {
                for (o, p) in out.iter_mut().zip(&self.derivs) {
                    *o = evaluation::horner(p, tau);
                }
            }
        }
    }

    /// `(x0, tf x0', tf² x0'', tf³ x0''')` at τ.
    pub(super) fn cart_at(&self, tau: f64) -> [f64; 4] {
        let top = self.b.len() + 1;
        let mut dy = [0.0; 32];
        self.y_derivatives(tau, &mut dy[..top]);
        let mass = match (&self.factored, self.at_end) {
            (Some((m, dr)), Some(ends)) => {
                let b = [self.b[0], self.b.get(1).copied().unwrap_or(0.0)];
                let [m0, m1] = evaluation::factored_mass(&dr[0], *m, b, ends, tau);
                [m0, m1, 0.0, 0.0]
            }
            _ => {
                let (m0, c0) = evaluation::horner_compensated(&self.mass[0], tau);
                let (m1, c1) = evaluation::horner_compensated(&self.mass[1], tau);
                [m0, m1, c0, c1]
            }
        };
        evaluation::cart_from_parts(&self.b, mass, &dy[..top])
    }
}

pub(super) fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, a)| k as f64 * a)
        .collect()
}
