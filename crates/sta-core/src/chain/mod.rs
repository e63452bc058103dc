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
mod tests;
