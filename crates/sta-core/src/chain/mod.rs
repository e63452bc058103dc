//! N point masses on massless rods, a serial chain hinged on the cart (`docs/theory.md` §7,
//! (T7.1)–(T7.8)): the double and triple pendulums, inverted or hanging (a crane's hook and
//! load).
//!
//! Link 1 is hinged on the cart, link N is the free end; `θ_i` is link i's absolute angle from
//! the vertical. With `μ_ij = Σ_{k ≥ max(i,j)} m_k` the exact model is (T7.1)
//!
//! ```text
//! Σ_j μ_ij l_i l_j [cos(θ_i − θ_j) θ_j'' + sin(θ_i − θ_j) θ_j'²] − σ μ_ii g l_i sin θ_i = −μ_ii l_i cos θ_i x0''
//! ```
//!
//! and the linear model `M0 θ'' − σ G0 θ = −b0 x0''` (T7.3). Its flat form (T7.4)–(T7.5) has
//! `y = z`, `x0'' = P(D) z` with `P(s) = Π_k (1 − σ s²/λ_k)`, `λ_k = ω_k²` the eigenvalues of
//! `M0⁻¹G0`, and `θ = Q(D) z` with `Q` from the recursion (T7.5).

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::error::{positive, CoreError};
use crate::pendulum::{Orientation, STANDARD_GRAVITY};
use crate::plant::{one_minus_cos, FlatModel, Mode, Plant, MAX_COORDINATES};

mod cart;
mod dynamics;

pub use cart::Cart;
pub use dynamics::ChainDynamics;
use dynamics::{cholesky_factor, cholesky_substitute};

/// A chain of `N ≥ 1` point masses on massless rods, on a cart.
///
/// ```
/// use sta_core::{Chain, Orientation, Plant};
/// let crane = Chain::new(vec![5.0, 2.0], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging);
/// let modes = crane.modes();
/// assert_eq!(modes.len(), 2);
/// assert!(modes[0].omega() < modes[1].omega());
/// // one link is the single pendulum: ω² = g/l
/// let one = Chain::new(vec![10.0], vec![1.0])?;
/// assert!((one.modes()[0].omega().powi(2) - 0.981).abs() < 1e-12);
/// assert!(Chain::new(vec![1.0, -1.0], vec![1.0, 1.0]).is_err());
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chain {
    lengths: Vec<f64>,
    masses: Vec<f64>,
    g: f64,
    orientation: Orientation,
    /// The cart with its mass, when the force on it is modelled (`docs/theory.md` §10.3).
    #[serde(skip_serializing_if = "Option::is_none")]
    cart: Option<Cart>,
    #[serde(skip)]
    derived: Derived,
}

/// Quantities fixed by the parameters, computed once.
#[derive(Debug, Clone, PartialEq, Default)]
struct Derived {
    /// `μ_ij l_i l_j`, row-major N×N.
    mll: Vec<f64>,
    /// `σ μ_ii g l_i`.
    gravity: Vec<f64>,
    /// `μ_ii l_i`.
    input: Vec<f64>,
    /// `σ M0⁻¹ G0` and `M0⁻¹ b0` of the linear model (row-major).
    lin_q: Vec<f64>,
    lin_u: Vec<f64>,
    flat: Option<FlatModel>,
    total_mass: f64,
    /// `Σ_k m_k L_k`, `L_k = l_1 + … + l_k`.
    height_moment: f64,
}

impl Chain {
    /// A chain with `lengths[i]` (m) and `masses[i]` (kg), cart outward, inverted (upright),
    /// under standard gravity. Only mass ratios matter.
    pub fn new(lengths: Vec<f64>, masses: Vec<f64>) -> Result<Self, CoreError> {
        if lengths.is_empty() || lengths.len() > MAX_COORDINATES {
            return Err(CoreError::InvalidInput {
                name: "l",
                value: lengths.len() as f64,
                reason: "a chain has 1 to 8 links",
            });
        }
        if masses.len() != lengths.len() {
            return Err(CoreError::InvalidInput {
                name: "m",
                value: masses.len() as f64,
                reason: "needs one mass per link",
            });
        }
        for &l in &lengths {
            positive("l", l)?;
        }
        for &m in &masses {
            positive("m", m)?;
        }
        Self::build(lengths, masses, STANDARD_GRAVITY, Orientation::Inverted)
    }

    /// The same chain under gravity `g` (m/s²).
    pub fn with_gravity(self, g: f64) -> Result<Self, CoreError> {
        let cart = self.cart;
        Self::build(
            self.lengths,
            self.masses,
            positive("g", g)?,
            self.orientation,
        )
        .map(|c| c.on_cart(cart))
    }

    /// The same chain about another equilibrium.
    pub fn with_orientation(self, orientation: Orientation) -> Self {
        let (l, m, g, cart) = (self.lengths, self.masses, self.g, self.cart);
        Self::build(l, m, g, orientation)
            .expect("parameters already checked")
            .on_cart(cart)
    }

    /// The same chain with rigid links (`docs/theory.md` §10): link k's centre of mass at
    /// `com[k]` (m) from the joint nearer the cart and its moment of inertia `inertia[k]`
    /// (kg m²) about that centre. Point masses are `com = lengths`, `inertia = 0`.
    pub fn with_bodies(self, com: Vec<f64>, inertia: Vec<f64>) -> Result<Self, CoreError> {
        let _ = (com, inertia);
        Err(CoreError::InvalidInput {
            name: "com",
            value: f64::NAN,
            reason: "rigid links are not built yet",
        })
    }

    /// The same chain with viscous joint damping `damping[k]` (N m s/rad) at joint k
    /// (`docs/theory.md` §10).
    pub fn with_damping(self, damping: Vec<f64>) -> Result<Self, CoreError> {
        let _ = damping;
        Err(CoreError::InvalidInput {
            name: "damping",
            value: f64::NAN,
            reason: "joint damping is not built yet",
        })
    }

    /// The same chain on a cart of mass `mass` (kg, ≥ 0) with viscous friction `friction`
    /// (N s/m, ≥ 0): the force that realises a move is then reported (`docs/theory.md` §10).
    pub fn with_cart(self, mass: f64, friction: f64) -> Result<Self, CoreError> {
        let cart = Some(Cart::new(mass, friction)?);
        Ok(Self { cart, ..self })
    }

    /// The cart, when it has a mass ([`with_cart`](Chain::with_cart)).
    pub fn cart(&self) -> Option<&Cart> {
        self.cart.as_ref()
    }

    /// `h_k` per link (kg m): the first moment about joint k of everything beyond it, the
    /// coupling of link k to the cart (`docs/theory.md` §10, (T10.20)).
    pub fn first_moments(&self) -> &[f64] {
        &self.derived.input
    }

    /// The chain's whole mass `Σ m_k`, kg.
    pub fn total_mass(&self) -> f64 {
        self.derived.total_mass
    }

    /// This chain rebuilt by `build`, on `cart` (the cart is not part of the link parameters).
    fn on_cart(self, cart: Option<Cart>) -> Self {
        Self { cart, ..self }
    }

    /// The same chain with every length multiplied by `factor > 0`.
    pub fn with_length_factor(&self, factor: f64) -> Result<Self, CoreError> {
        positive("length factor", factor)?;
        let l = self.lengths.iter().map(|l| l * factor).collect();
        Self::build(l, self.masses.clone(), self.g, self.orientation).map(|c| c.on_cart(self.cart))
    }

    fn build(
        lengths: Vec<f64>,
        masses: Vec<f64>,
        g: f64,
        orientation: Orientation,
    ) -> Result<Self, CoreError> {
        let n = lengths.len();
        let sigma = orientation.sigma();
        let mu = |i: usize, j: usize| masses[i.max(j)..].iter().sum::<f64>();
        let mut mll = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                mll[i * n + j] = mu(i, j) * lengths[i] * lengths[j];
            }
        }
        let gravity: Vec<f64> = (0..n).map(|i| sigma * mu(i, i) * g * lengths[i]).collect();
        let input: Vec<f64> = (0..n).map(|i| mu(i, i) * lengths[i]).collect();
        let m0 = DMatrix::from_row_slice(n, n, &mll);
        let chol = m0.clone().cholesky().ok_or_else(|| {
            CoreError::Numerical("the chain's mass matrix is not positive definite".into())
        })?;
        let g0 = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            (0..n).map(|i| mu(i, i) * g * lengths[i]),
        ));
        let b0 = DVector::from_column_slice(&input);
        let lin_q = chol.solve(&(&g0 * sigma));
        let lin_u = chol.solve(&b0);
        let mut height = 0.0;
        let mut height_moment = 0.0;
        for k in 0..n {
            height += lengths[k];
            height_moment += masses[k] * height;
        }
        let total_mass = masses.iter().sum();
        let mut chain = Self {
            lengths,
            masses,
            g,
            orientation,
            cart: None,
            derived: Derived {
                mll,
                gravity,
                input,
                lin_q: row_major(&lin_q),
                lin_u: lin_u.iter().copied().collect(),
                flat: None,
                total_mass,
                height_moment,
            },
        };
        chain.derived.flat = Some(flat_model(&m0, &g0, &b0, sigma)?);
        Ok(chain)
    }

    /// Link lengths, cart outward, m.
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Masses, cart outward, kg.
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// Gravity, m/s².
    pub fn g(&self) -> f64 {
        self.g
    }

    /// Orientation.
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// σ: +1 inverted, −1 hanging.
    pub fn sigma(&self) -> f64 {
        self.orientation.sigma()
    }

    /// Number of links N.
    pub fn links(&self) -> usize {
        self.lengths.len()
    }

    /// The modes of the linear model, slowest first.
    pub fn modes(&self) -> Vec<Mode> {
        self.flat_ref().modes.clone()
    }

    fn flat_ref(&self) -> &FlatModel {
        self.derived
            .flat
            .as_ref()
            .expect("built with its flat model")
    }
}

/// Row-major entries of a matrix.
fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(m.len());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v.push(m[(i, j)]);
        }
    }
    v
}

/// (T7.4)–(T7.5): the modes `λ_k` of `G0 v = λ M0 v` (symmetric-definite), `P(s) = Π_k (1 −
/// σ s²/λ_k)` in powers of `s`, and `Q(D)` with `(M0 D² − σ G0) Q = −b0 P`, by matching powers of
/// `D²`: `q_0 = σ G0⁻¹ b0 p_0`, `q_j = σ G0⁻¹ (M0 q_{j−1} + b0 p_j)`.
fn flat_model(
    m0: &DMatrix<f64>,
    g0: &DMatrix<f64>,
    b0: &DVector<f64>,
    sigma: f64,
) -> Result<FlatModel, CoreError> {
    let n = m0.nrows();
    let l = m0.clone().cholesky().expect("checked").l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| CoreError::Numerical("singular mass matrix".into()))?;
    let c = &linv * g0 * linv.transpose();
    let c = (&c + c.transpose()) * 0.5;
    let mut lambda: Vec<f64> = c.symmetric_eigenvalues().iter().copied().collect();
    lambda.sort_by(f64::total_cmp);
    if lambda.iter().any(|&x| !(x.is_finite() && x > 0.0)) {
        return Err(CoreError::Numerical(
            "the chain's modes are not all positive".into(),
        ));
    }
    // P in powers of s² (p2[j] multiplies s^(2j)), expanded factor by factor
    let mut p2 = vec![1.0];
    for &lam in &lambda {
        let mut next = vec![0.0; p2.len() + 1];
        for (j, &c) in p2.iter().enumerate() {
            next[j] += c;
            next[j + 1] -= sigma * c / lam;
        }
        p2 = next;
    }
    let ginv: Vec<f64> = (0..n).map(|i| 1.0 / g0[(i, i)]).collect();
    let mut q: Vec<DVector<f64>> = Vec::with_capacity(n);
    for j in 0..n {
        let mut v = b0 * p2[j];
        if j > 0 {
            v += m0 * &q[j - 1];
        }
        for i in 0..n {
            v[i] *= sigma * ginv[i];
        }
        q.push(v);
    }
    let mut accel = vec![0.0; 2 * n + 1];
    for (j, &c) in p2.iter().enumerate() {
        accel[2 * j] = c;
    }
    let coordinates = (0..n)
        .map(|i| {
            let mut row = vec![0.0; 2 * n - 1];
            for (j, qj) in q.iter().enumerate() {
                row[2 * j] = qj[i];
            }
            row
        })
        .collect();
    let modes = lambda
        .iter()
        .map(|&lam| {
            let omega = lam.sqrt();
            if sigma > 0.0 {
                Mode::Unstable { omega }
            } else {
                Mode::Oscillatory { omega, zeta: 0.0 }
            }
        })
        .collect();
    Ok(FlatModel {
        accel,
        coordinates,
        modes,
        output: "z",
    })
}

impl Plant for Chain {
    fn name(&self) -> String {
        format!("chain:{}", self.links())
    }

    fn coordinates(&self) -> usize {
        self.links()
    }

    fn flat(&self) -> FlatModel {
        self.flat_ref().clone()
    }

    /// (T7.1): a mass-matrix solve per evaluation ([`ChainDynamics`] for this chain's N).
    fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        macro_rules! links {
            ($($n:literal)*) => {
                match self.links() {
                    $($n => {
                        if let Some(d) = ChainDynamics::<$n>::new(self) {
                            d.acceleration_into(q, qd, u, qdd);
                        }
                    })*
                    n => unreachable!("a chain has 1 to {MAX_COORDINATES} links, not {n}"),
                }
            };
        }
        links!(1 2 3 4 5 6 7 8);
    }

    /// The Jacobian of (T7.1) in closed form: with `M(θ) θ'' = r(θ, θ', u)`,
    /// `∂θ''/∂z = M⁻¹ (∂r/∂z − (∂M/∂z) θ'')` for `z` each angle, rate and `u`, one Cholesky
    /// factor shared by the `2N + 1` solves (the default's central differences cost `4N + 2`
    /// evaluations and are good to about 1e-10 only).
    fn jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        u: f64,
        dq: &mut [f64],
        dqd: &mut [f64],
        du: &mut [f64],
    ) {
        let n = self.links();
        let d = &self.derived;
        const N: usize = MAX_COORDINATES;
        let mut sc = [(0.0, 0.0); N];
        for i in 0..n {
            sc[i] = q[i].sin_cos();
        }
        // c_ij = cos(θi − θj), s_ij = sin(θi − θj), M_ij = k_ij c_ij
        let (mut c, mut s) = ([0.0; N * N], [0.0; N * N]);
        let mut m = [0.0; N * N];
        let mut acc = [0.0; N];
        for i in 0..n {
            let mut rhs = d.gravity[i] * sc[i].0 - d.input[i] * sc[i].1 * u;
            for j in 0..n {
                let cij = sc[i].1 * sc[j].1 + sc[i].0 * sc[j].0;
                let sij = sc[i].0 * sc[j].1 - sc[i].1 * sc[j].0;
                c[i * n + j] = cij;
                s[i * n + j] = sij;
                let k = d.mll[i * n + j];
                m[i * n + j] = k * cij;
                rhs -= k * sij * qd[j] * qd[j];
            }
            acc[i] = rhs;
        }
        cholesky_factor(&mut m[..n * n], n);
        cholesky_substitute(&m[..n * n], &mut acc[..n], n);
        let mut col = [0.0; N];
        for l in 0..n {
            // ∂/∂θ_l: r_i gains δ_il (g_i cos θ_i + in_i sin θ_i u) − k_il c_il qd_l² (i ≠ l),
            // and for i = l, −Σ_{j≠l} k_lj c_lj qd_j²; (∂M/∂θ_l)_ij = −k_ij s_ij (δ_il − δ_jl)
            for i in 0..n {
                let mut v = 0.0;
                if i == l {
                    v += d.gravity[i] * sc[i].1 + d.input[i] * sc[i].0 * u;
                    for j in 0..n {
                        if j != l {
                            let k = d.mll[i * n + j];
                            v -= k * c[i * n + j] * qd[j] * qd[j];
                            // −(∂M_lj/∂θ_l) θ''_j = k_lj s_lj θ''_j
                            v += k * s[i * n + j] * acc[j];
                        }
                    }
                } else {
                    let k = d.mll[i * n + l];
                    v += k * c[i * n + l] * qd[l] * qd[l];
                    // −(∂M_il/∂θ_l) θ''_l = −k_il s_il θ''_l
                    v -= k * s[i * n + l] * acc[l];
                }
                col[i] = v;
            }
            cholesky_substitute(&m[..n * n], &mut col[..n], n);
            for i in 0..n {
                dq[i * n + l] = col[i];
            }
            // ∂/∂θ'_l: ∂r_i/∂θ'_l = −2 k_il s_il θ'_l
            for i in 0..n {
                col[i] = -2.0 * d.mll[i * n + l] * s[i * n + l] * qd[l];
            }
            cholesky_substitute(&m[..n * n], &mut col[..n], n);
            for i in 0..n {
                dqd[i * n + l] = col[i];
            }
        }
        for i in 0..n {
            col[i] = -d.input[i] * sc[i].1;
        }
        cholesky_substitute(&m[..n * n], &mut col[..n], n);
        du[..n].copy_from_slice(&col[..n]);
    }

    fn linear_acceleration(&self, q: &[f64], _qd: &[f64], u: f64, qdd: &mut [f64]) {
        let n = self.links();
        let d = &self.derived;
        for (i, out) in qdd.iter_mut().enumerate().take(n) {
            let row = &d.lin_q[i * n..(i + 1) * n];
            *out = row
                .iter()
                .zip(q)
                .fold(-d.lin_u[i] * u, |s, (a, x)| s + a * x);
        }
    }

    fn fallen(&self, q: &[f64]) -> bool {
        q.iter().any(|t| t.abs() >= std::f64::consts::FRAC_PI_2)
    }

    /// (T7.8): `½ θ'ᵀ M(θ) θ' + g Σ_i μ_ii l_i (1 − cos θ_i)`, divided by the total mass.
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let n = self.links();
        let d = &self.derived;
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                e += 0.5 * d.mll[i * n + j] * (q[i] - q[j]).cos() * qd[i] * qd[j];
            }
            e += (d.gravity[i] * self.sigma()) * one_minus_cos(q[i]);
        }
        e / d.total_mass
    }

    /// `2 g Σ_k m_k L_k / Σ_k m_k` (T7.8).
    fn excitation_range(&self) -> f64 {
        2.0 * self.g * self.derived.height_moment / self.derived.total_mass
    }

    fn with_length_factor(&self, factor: f64) -> Option<Arc<dyn Plant>> {
        Chain::with_length_factor(self, factor)
            .ok()
            .map(|c| Arc::new(c) as Arc<dyn Plant>)
    }

    fn describe(&self) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|&x| crate::number_text(x))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "l = ({}) m, m = ({}) kg, g = {} m/s², {}",
            list(&self.lengths),
            list(&self.masses),
            crate::number_text(self.g),
            self.orientation
        )
    }

    fn kernel(&self) -> Option<crate::Kernel> {
        match self.lengths.len() {
            2 => ChainDynamics::<2>::new(self).map(crate::Kernel::Chain2),
            3 => ChainDynamics::<3>::new(self).map(crate::Kernel::Chain3),
            _ => None,
        }
    }

    /// (T10.21) with the chain's first moments.
    fn cart_force_model(&self) -> Option<crate::CartForceModel> {
        let cart = self.cart?;
        Some(cart.force_model(self.total_mass(), self.first_moments()))
    }

    /// (T10.20) with the chain's first moments.
    fn cart_force(&self, q: &[f64], qd: &[f64], qdd: &[f64], v: f64, u: f64) -> Option<f64> {
        let cart = self.cart?;
        let (m, h) = (self.total_mass(), self.first_moments());
        Some(cart.force(m, h, q, qd, qdd, v, u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pendulum::Pendulum;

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
            let c = chain(&l, &m, o);
            let n = l.len();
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
            let p = Pendulum::new(2.5).unwrap().with_orientation(o);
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
                                lhs += c.derived.mll[i * n + j] * f.coordinates[j][2 * (k - 1)];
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
}
