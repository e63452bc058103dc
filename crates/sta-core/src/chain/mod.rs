//! A serial chain of N rigid links hinged on the cart (`docs/theory.md` §7, (T7.1)–(T7.8), and
//! §10, (T10.1)–(T10.8)): the double and triple pendulums, inverted or hanging (a crane's hook
//! and load), with point masses on massless rods (§7) or rigid bodies and viscous joint damping
//! (§10).
//!
//! Link 1 is hinged on the cart, link N is the free end; `θ_k` is link k's absolute angle from
//! the vertical. Link k has length `L_k`, mass `m_k`, its centre of mass at `c_k` from the joint
//! nearer the cart and moment of inertia `J_k` about it (a point mass: `c_k = L_k`, `J_k = 0`).
//! With `h_k = m_k c_k + L_k Σ_{j>k} m_j`, `a_kk = J_k + m_k c_k² + L_k² Σ_{j>k} m_j` and
//! `a_kj = a_jk = L_k h_j` (k < j) (T10.1) the exact model is (T10.2)
//!
//! ```text
//! Σ_j a_kj [cos(θ_k − θ_j) θ_j'' + sin(θ_k − θ_j) θ_j'²] + (C θ')_k − σ g h_k sin θ_k = −h_k cos θ_k x0''
//! ```
//!
//! with `C` the tridiagonal matrix of the joint torques `−β_k (θ_k' − θ_{k−1}')` (T10.5), and
//! the linear model `A θ'' + C θ' − σ G0 θ = −h x0''`, `G0 = g diag(h)` (T10.3), (T10.6): for
//! point masses `h_k = μ_kk l_k`, `a_kj = μ_kj l_k l_j` (T7.1), (T7.3). Its flat form, undamped
//! (T7.4)–(T7.5) or damped (T10.7), is built in `chain/flat.rs`.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::error::{non_negative, positive, CoreError};
use crate::pendulum::{Orientation, Pendulum, STANDARD_GRAVITY};
use crate::plant::{one_minus_cos, FlatModel, Mode, Plant, MAX_COORDINATES};

mod cart;
mod dynamics;
mod flat;

pub use cart::Cart;
pub use dynamics::ChainDynamics;
use dynamics::{cholesky_factor, cholesky_substitute};

/// A chain of `N ≥ 1` links on a cart: point masses on massless rods by default, rigid bodies
/// with [`with_bodies`](Chain::with_bodies), damped joints with
/// [`with_damping`](Chain::with_damping).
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
/// // a uniform rod of length 1 m: the point pendulum of length 2/3 m
/// let rod = Chain::new(vec![1.0], vec![3.0])?.with_bodies(vec![0.5], vec![0.25])?;
/// assert!((rod.point_pendulum().unwrap().l() - 2.0 / 3.0).abs() < 1e-15);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chain {
    lengths: Vec<f64>,
    masses: Vec<f64>,
    g: f64,
    orientation: Orientation,
    /// Rigid links (T10.1); `None` for point masses on massless rods.
    #[serde(skip_serializing_if = "Option::is_none")]
    bodies: Option<Bodies>,
    /// Viscous joint damping β_k, N m s/rad (T10.5); `None` for frictionless joints.
    #[serde(skip_serializing_if = "Option::is_none")]
    damping: Option<Vec<f64>>,
    /// The cart with its mass, when the force on it is modelled (`docs/theory.md` §10.3).
    #[serde(skip_serializing_if = "Option::is_none")]
    cart: Option<Cart>,
    #[serde(skip)]
    derived: Derived,
}

/// The rigid bodies of the links (T10.1).
#[derive(Debug, Clone, PartialEq, Serialize)]
struct Bodies {
    /// Centre of mass of each link from the joint nearer the cart, m.
    com: Vec<f64>,
    /// Moment of inertia of each link about its centre of mass, kg m².
    inertia: Vec<f64>,
}

/// Quantities fixed by the parameters, computed once.
#[derive(Debug, Clone, PartialEq, Default)]
struct Derived {
    /// `a_kj` (T10.1) (`μ_kj l_k l_j` for point masses), row-major N×N, kg m².
    mass: Vec<f64>,
    /// `σ g h_k`, N m.
    gravity: Vec<f64>,
    /// `h_k` (`μ_kk l_k` for point masses), kg m.
    input: Vec<f64>,
    /// β_k per joint, N m s/rad (zeros when undamped).
    damping: Vec<f64>,
    /// Whether any β_k > 0.
    damped: bool,
    /// `σ A⁻¹ G0`, `A⁻¹ h` and `A⁻¹ C` of the linear model (row-major).
    lin_q: Vec<f64>,
    lin_u: Vec<f64>,
    lin_c: Vec<f64>,
    flat: Option<FlatModel>,
    total_mass: f64,
    /// `Σ_k h_k` (`Σ_k m_k L_k`, `L_k = l_1 + … + l_k`, for point masses), kg m.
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
        Self {
            lengths,
            masses,
            g: STANDARD_GRAVITY,
            orientation: Orientation::Inverted,
            bodies: None,
            damping: None,
            cart: None,
            derived: Derived::default(),
        }
        .build()
    }

    /// The same chain under gravity `g` (m/s²).
    pub fn with_gravity(mut self, g: f64) -> Result<Self, CoreError> {
        self.g = positive("g", g)?;
        self.build()
    }

    /// The same chain about another equilibrium.
    pub fn with_orientation(mut self, orientation: Orientation) -> Self {
        self.orientation = orientation;
        self.build().expect("parameters already checked")
    }

    /// The same chain with rigid links (`docs/theory.md` §10.1, (T10.1)): link k's centre of mass
    /// at `com[k]` (m, > 0) from the joint nearer the cart and its moment of inertia
    /// `inertia[k]` (kg m², ≥ 0) about that centre. Point masses are `com = lengths`,
    /// `inertia = 0`; a uniform rod is `com = L/2`, `inertia = m L²/12`.
    pub fn with_bodies(mut self, com: Vec<f64>, inertia: Vec<f64>) -> Result<Self, CoreError> {
        let n = self.links();
        if com.len() != n {
            return Err(CoreError::InvalidInput {
                name: "com",
                value: com.len() as f64,
                reason: "needs one centre of mass per link",
            });
        }
        if inertia.len() != n {
            return Err(CoreError::InvalidInput {
                name: "inertia",
                value: inertia.len() as f64,
                reason: "needs one moment of inertia per link",
            });
        }
        for &c in &com {
            positive("com", c)?;
        }
        for &j in &inertia {
            non_negative("inertia", j)?;
        }
        self.bodies = Some(Bodies { com, inertia });
        self.build()
    }

    /// The same chain with viscous joint damping `damping[k]` (N m s/rad, ≥ 0) at joint k, the
    /// joint between link k and the one nearer the cart (link 1's is on the cart): the torque
    /// `−β_k (θ_k' − θ_{k−1}')` (`docs/theory.md` §10.2, (T10.5)).
    pub fn with_damping(mut self, damping: Vec<f64>) -> Result<Self, CoreError> {
        if damping.len() != self.links() {
            return Err(CoreError::InvalidInput {
                name: "damping",
                value: damping.len() as f64,
                reason: "needs one damping coefficient per joint",
            });
        }
        for &b in &damping {
            non_negative("damping", b)?;
        }
        self.damping = Some(damping);
        self.build()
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

    /// The chain's whole mass `Σ m_k`, kg.
    pub fn total_mass(&self) -> f64 {
        self.derived.total_mass
    }

    /// The same chain with every length multiplied by `factor > 0`: the link lengths and
    /// centres of mass by `factor`, the moments of inertia by `factor²`.
    pub fn with_length_factor(&self, factor: f64) -> Result<Self, CoreError> {
        positive("length factor", factor)?;
        let mut c = self.clone();
        c.lengths.iter_mut().for_each(|l| *l *= factor);
        if let Some(b) = c.bodies.as_mut() {
            b.com.iter_mut().for_each(|x| *x *= factor);
            b.inertia.iter_mut().for_each(|j| *j *= factor * factor);
        }
        c.build()
    }

    /// Link k's centre of mass and moment of inertia when it is not a point mass at its end.
    fn body(&self, k: usize) -> Option<(f64, f64)> {
        let b = self.bodies.as_ref()?;
        let (c, j) = (b.com[k], b.inertia[k]);
        (c != self.lengths[k] || j != 0.0).then_some((c, j))
    }

    /// Computes the derived quantities (T10.1), (T10.3), (T10.6); a point-mass link keeps the
    /// products of (T7.1) in their order, so point-mass chains are reproduced bit for bit.
    fn build(mut self) -> Result<Self, CoreError> {
        let n = self.lengths.len();
        let sigma = self.orientation.sigma();
        let (lengths, masses, g) = (&self.lengths, &self.masses, self.g);
        let mu = |i: usize, j: usize| masses[i.max(j)..].iter().sum::<f64>();
        let beyond = |k: usize| masses[k + 1..].iter().sum::<f64>();
        let body: Vec<Option<(f64, f64)>> = (0..n).map(|k| self.body(k)).collect();
        let h: Vec<f64> = (0..n)
            .map(|k| match body[k] {
                None => mu(k, k) * lengths[k],
                Some((c, _)) => masses[k] * c + lengths[k] * beyond(k),
            })
            .collect();
        let mut mass = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let outer = i.max(j);
                mass[i * n + j] = match (body[outer], i == j) {
                    (None, _) => mu(i, j) * lengths[i] * lengths[j],
                    (Some((c, inertia)), true) => {
                        inertia + masses[i] * c * c + lengths[i] * lengths[i] * beyond(i)
                    }
                    (Some(_), false) => lengths[i.min(j)] * h[outer],
                };
            }
        }
        let gravity: Vec<f64> = (0..n)
            .map(|i| match body[i] {
                None => sigma * mu(i, i) * g * lengths[i],
                Some(_) => sigma * g * h[i],
            })
            .collect();
        let g0_diag: Vec<f64> = (0..n)
            .map(|i| match body[i] {
                None => mu(i, i) * g * lengths[i],
                Some(_) => g * h[i],
            })
            .collect();
        let beta = self.damping.clone().unwrap_or_else(|| vec![0.0; n]);
        let damped = beta.iter().any(|&b| b > 0.0);
        let m0 = DMatrix::from_row_slice(n, n, &mass);
        let chol = m0.clone().cholesky().ok_or_else(|| {
            CoreError::Numerical("the chain's mass matrix is not positive definite".into())
        })?;
        let g0 = DMatrix::from_diagonal(&DVector::from_column_slice(&g0_diag));
        let b0 = DVector::from_column_slice(&h);
        let c0 = damping_matrix(&beta);
        let lin_q = chol.solve(&(&g0 * sigma));
        let lin_u = chol.solve(&b0);
        let lin_c = chol.solve(&c0);
        let height_moment = if body.iter().all(Option::is_none) {
            let mut height = 0.0;
            let mut moment = 0.0;
            for k in 0..n {
                height += lengths[k];
                moment += masses[k] * height;
            }
            moment
        } else {
            h.iter().sum()
        };
        let total_mass = masses.iter().sum();
        let flat = if damped {
            flat::damped_flat_model(&m0, &c0, &g0, &b0, sigma)?
        } else {
            flat::flat_model(&m0, &g0, &b0, sigma)?
        };
        self.derived = Derived {
            mass,
            gravity,
            input: h,
            damping: beta,
            damped,
            lin_q: row_major(&lin_q),
            lin_u: lin_u.iter().copied().collect(),
            lin_c: row_major(&lin_c),
            flat: Some(flat),
            total_mass,
            height_moment,
        };
        Ok(self)
    }

    /// Link lengths, cart outward, m.
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Masses, cart outward, kg.
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// Centres of mass from the joint nearer the cart, cart outward, m (the lengths for point
    /// masses).
    pub fn com(&self) -> &[f64] {
        self.bodies.as_ref().map_or(&self.lengths, |b| &b.com)
    }

    /// Moments of inertia about the centres of mass, cart outward, kg m² (zeros for point
    /// masses).
    pub fn inertia(&self) -> Vec<f64> {
        self.bodies
            .as_ref()
            .map_or_else(|| vec![0.0; self.links()], |b| b.inertia.clone())
    }

    /// Viscous joint damping β_k, cart outward, N m s/rad (zeros when undamped).
    pub fn damping(&self) -> &[f64] {
        &self.derived.damping
    }

    /// Whether any link is a rigid body rather than a point mass at its end.
    pub fn has_bodies(&self) -> bool {
        (0..self.links()).any(|k| self.body(k).is_some())
    }

    /// `h_k = m_k c_k + L_k Σ_{j>k} m_j` (T10.1): the first moment about joint k of link k and
    /// everything beyond it, kg m.
    pub fn first_moments(&self) -> &[f64] {
        &self.derived.input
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

    /// `(C θ')_k` of the joint torques (T10.5): `β_k (θ_k' − θ_{k−1}') − β_{k+1} (θ_{k+1}' −
    /// θ_k')`.
    fn damping_torques(&self, qd: &[f64], out: &mut [f64]) {
        let (n, beta) = (self.links(), &self.derived.damping);
        for k in 0..n {
            let inner = beta[k] * (qd[k] - if k > 0 { qd[k - 1] } else { 0.0 });
            let outer = if k + 1 < n {
                beta[k + 1] * (qd[k + 1] - qd[k])
            } else {
                0.0
            };
            out[k] = inner - outer;
        }
    }
}

/// The tridiagonal damping matrix of (T10.5): `C_kk = β_k + β_{k+1}`, `C_{k,k+1} = C_{k+1,k} =
/// −β_{k+1}` (β_{N+1} = 0).
fn damping_matrix(beta: &[f64]) -> DMatrix<f64> {
    let n = beta.len();
    DMatrix::from_fn(n, n, |i, j| damping_entry(beta, i, j))
}

/// `C_ij` of [`damping_matrix`] from the joints' β.
fn damping_entry(beta: &[f64], i: usize, j: usize) -> f64 {
    if i == j {
        beta[i] + beta.get(i + 1).copied().unwrap_or(0.0)
    } else if j == i + 1 {
        -beta[j]
    } else if i == j + 1 {
        -beta[i]
    } else {
        0.0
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

    /// (T10.2): a mass-matrix solve per evaluation ([`ChainDynamics`] for this chain's N).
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

    /// The Jacobian of (T10.2) in closed form: with `M(θ) θ'' = r(θ, θ', u)`,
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
        let mut torque = [0.0; N];
        if d.damped {
            self.damping_torques(qd, &mut torque);
        }
        for i in 0..n {
            let mut rhs = d.gravity[i] * sc[i].0 - d.input[i] * sc[i].1 * u - torque[i];
            for j in 0..n {
                let cij = sc[i].1 * sc[j].1 + sc[i].0 * sc[j].0;
                let sij = sc[i].0 * sc[j].1 - sc[i].1 * sc[j].0;
                c[i * n + j] = cij;
                s[i * n + j] = sij;
                let k = d.mass[i * n + j];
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
                            let k = d.mass[i * n + j];
                            v -= k * c[i * n + j] * qd[j] * qd[j];
                            // −(∂M_lj/∂θ_l) θ''_j = k_lj s_lj θ''_j
                            v += k * s[i * n + j] * acc[j];
                        }
                    }
                } else {
                    let k = d.mass[i * n + l];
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
            // ∂/∂θ'_l: ∂r_i/∂θ'_l = −2 k_il s_il θ'_l − C_il
            for i in 0..n {
                col[i] = -2.0 * d.mass[i * n + l] * s[i * n + l] * qd[l];
            }
            if d.damped {
                for (i, c) in col.iter_mut().enumerate().take(n) {
                    *c -= damping_entry(&d.damping, i, l);
                }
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

    /// (T10.3), (T10.6): `θ'' = σ A⁻¹ G0 θ − A⁻¹ C θ' − A⁻¹ h u`.
    fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        let n = self.links();
        let d = &self.derived;
        for (i, out) in qdd.iter_mut().enumerate().take(n) {
            let row = &d.lin_q[i * n..(i + 1) * n];
            *out = row
                .iter()
                .zip(q)
                .fold(-d.lin_u[i] * u, |s, (a, x)| s + a * x);
            if d.damped {
                let row = &d.lin_c[i * n..(i + 1) * n];
                *out -= row.iter().zip(qd).map(|(c, v)| c * v).sum::<f64>();
            }
        }
    }

    fn fallen(&self, q: &[f64]) -> bool {
        q.iter().any(|t| t.abs() >= std::f64::consts::FRAC_PI_2)
    }

    /// (T10.4): `½ θ'ᵀ M(θ) θ' + g Σ_k h_k (1 − cos θ_k)` (T7.8 for point masses), divided by the
    /// total mass.
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let n = self.links();
        let d = &self.derived;
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                e += 0.5 * d.mass[i * n + j] * (q[i] - q[j]).cos() * qd[i] * qd[j];
            }
            e += (d.gravity[i] * self.sigma()) * one_minus_cos(q[i]);
        }
        e / d.total_mass
    }

    /// `2 g Σ_k h_k / Σ_k m_k` (T10.4; `Σ_k h_k = Σ_k m_k L_k` for point masses, T7.8).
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
        let mut text = format!(
            "l = ({}) m, m = ({}) kg",
            list(&self.lengths),
            list(&self.masses)
        );
        if self.has_bodies() {
            text += &format!(
                ", c = ({}) m, J = ({}) kg m²",
                list(self.com()),
                list(&self.inertia())
            );
        }
        if self.derived.damped {
            text += &format!(", β = ({}) N m s/rad", list(self.damping()));
        }
        format!(
            "{text}, g = {} m/s², {}",
            crate::number_text(self.g),
            self.orientation
        )
    }

    /// A single undamped link (any body) is the point pendulum of length `a_11/h_1 =
    /// (J + m c²)/(m c)` (T10.9).
    fn point_pendulum(&self) -> Option<Pendulum> {
        if self.links() != 1 || self.derived.damped {
            return None;
        }
        let length = match self.body(0) {
            None => self.lengths[0],
            Some(_) => self.derived.mass[0] / self.derived.input[0],
        };
        Pendulum::new(length)
            .and_then(|p| p.with_gravity(self.g))
            .map(|p| p.with_orientation(self.orientation))
            .ok()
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
}
