//! The exact equations of motion (T10.2) of an N-link chain (`docs/theory.md` §7.1, §10.1–§10.2:
//! point masses or rigid links, joint damping) on fixed-size stack arrays: the chain's only statement of them, which its [`Plant`]
//! implementation and the simulator's dedicated kernel both call, and the small Cholesky
//! solves its Jacobian shares.

use super::Chain;
use crate::lanes::F64x2;
#[cfg(doc)]
use crate::plant::Plant;

/// The exact equations (T10.2) of a chain of exactly `N` links on stack arrays:
/// `M(θ) θ'' = G(θ) − B(θ) u − V(θ) θ'² − C θ'`, with the mass-matrix coefficients `a_ij`
/// (T10.1; `μ_ij l_i l_j` for point masses, μ_ij = Σ_{k ≥ max(i, j)} m_k) formed once and the
/// Cholesky solve unrolled by the compiler. The damping term is skipped for undamped chains.
/// The chain's [`Plant::acceleration`] is this, for its own `N`; a simulator holds one to skip
/// the dispatch on the number of links.
///
/// ```
/// use sta_core::{Chain, ChainDynamics, Plant};
/// let chain = Chain::new(vec![1.0, 0.8], vec![1.0, 1.0]).unwrap();
/// let dynamics = ChainDynamics::<2>::new(&chain).unwrap();
/// let qdd = dynamics.acceleration(&[0.1, -0.05], &[0.0, 0.2], 0.5);
/// let mut via_plant = [0.0; 2];
/// chain.acceleration(&[0.1, -0.05], &[0.0, 0.2], 0.5, &mut via_plant);
/// assert_eq!(qdd, via_plant);
/// assert!(ChainDynamics::<3>::new(&chain).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainDynamics<const N: usize> {
    /// a_ij (μ_ij l_i l_j for point masses), kg m².
    mll: [[f64; N]; N],
    /// σ g h_i (σ μ_ii g l_i for point masses), N m.
    gravity: [f64; N],
    /// h_i (μ_ii l_i for point masses), kg m.
    input: [f64; N],
    /// β_i of each joint, N m s/rad.
    damping: [f64; N],
    /// Whether any β_i > 0.
    damped: bool,
    /// The double pendulum's diagonal as Cramer's rule uses it (`N = 2` only).
    diagonal: Option<PairDiagonal>,
}

/// `a` as a pair when it has exactly two entries (`N = 2`, known at compile time).
#[inline(always)]
fn as_pair<const N: usize>(a: &[f64; N]) -> Option<&[f64; 2]> {
    if N == 2 {
        a[..].try_into().ok()
    } else {
        None
    }
}

/// The double pendulum's mass-matrix diagonal, its two products formed once for Cramer's rule.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairDiagonal {
    /// μ11 l1² μ22 l2², kg² m⁴.
    product: f64,
    /// [μ22 l2², μ11 l1²]: each row's own diagonal entry of M swapped into the other's lane.
    swapped: [f64; 2],
}

// index loops, as in the equations
#[allow(clippy::needless_range_loop)]
impl<const N: usize> ChainDynamics<N> {
    /// The dynamics of `chain`; `None` unless it has exactly `N` links.
    pub fn new(chain: &Chain) -> Option<Self> {
        if chain.links() != N {
            return None;
        }
        let d = &chain.derived;
        let mut k = Self {
            mll: [[0.0; N]; N],
            gravity: [0.0; N],
            input: [0.0; N],
            damping: [0.0; N],
            damped: d.damped,
            diagonal: None,
        };
        for i in 0..N {
            for j in 0..N {
                k.mll[i][j] = d.mass[i * N + j];
            }
            k.damping[i] = d.damping[i];
            k.gravity[i] = d.gravity[i];
            k.input[i] = d.input[i];
        }
        if N == 2 {
            let m = &d.mass;
            k.diagonal = Some(PairDiagonal {
                product: m[0] * m[3],
                swapped: [m[3], m[0]],
            });
        }
        Some(k)
    }

    /// θ'' (rad/s²) at the angles `q` (rad) and rates `qd` (rad/s) under the cart acceleration
    /// `u` (m/s²).
    #[inline(always)]
    pub fn acceleration(&self, q: &[f64; N], qd: &[f64; N], u: f64) -> [f64; N] {
        if let Some(x) = self.pair_acceleration(q, qd, u) {
            let mut out = [0.0; N];
            out[..2].copy_from_slice(&x);
            return out;
        }
        let (sin, cos) = crate::trig::sin_cos_array(q);
        let mut a = [[0.0; N]; N];
        let mut b = [0.0; N];
        let torque = self.damping_torques(qd);
        for i in 0..N {
            let mut rhs = self.gravity[i] * sin[i] - self.input[i] * cos[i] * u - torque[i];
            for j in 0..N {
                // cos(θi − θj) and sin(θi − θj) from the angles' own sines and cosines
                let c = cos[i] * cos[j] + sin[i] * sin[j];
                let s = sin[i] * cos[j] - cos[i] * sin[j];
                let k = self.mll[i][j];
                a[i][j] = k * c;
                rhs -= k * s * qd[j] * qd[j];
            }
            b[i] = rhs;
        }
        // Cholesky A = L Lᵀ (lower triangle of `a`; M(θ) is symmetric positive definite), then
        // L y = b, Lᵀ x = y
        for j in 0..N {
            let mut d = a[j][j];
            for k in 0..j {
                d -= a[j][k] * a[j][k];
            }
            let d = d.sqrt();
            a[j][j] = d;
            for i in j + 1..N {
                let mut s = a[i][j];
                for k in 0..j {
                    s -= a[i][k] * a[j][k];
                }
                a[i][j] = s / d;
            }
        }
        for i in 0..N {
            let mut s = b[i];
            for k in 0..i {
                s -= a[i][k] * b[k];
            }
            b[i] = s / a[i][i];
        }
        for i in (0..N).rev() {
            let mut s = b[i];
            for k in i + 1..N {
                s -= a[k][i] * b[k];
            }
            b[i] = s / a[i][i];
        }
        b
    }

    /// `(C θ')_i = β_i (θ_i' − θ_{i−1}') − β_{i+1} (θ_{i+1}' − θ_i')` (T10.5), zeros undamped.
    #[inline(always)]
    fn damping_torques(&self, qd: &[f64; N]) -> [f64; N] {
        let mut out = [0.0; N];
        if self.damped {
            let mut inner = [0.0; N];
            for i in 0..N {
                inner[i] = self.damping[i] * (qd[i] - if i > 0 { qd[i - 1] } else { 0.0 });
            }
            for i in 0..N {
                out[i] = inner[i] - if i + 1 < N { inner[i + 1] } else { 0.0 };
            }
        }
        out
    }

    /// The double pendulum's equations (T10.2) on two lanes (`None` unless `N = 2`), lane 0 the
    /// inner link and lane 1 the outer. With Δ = θ1 − θ2 and k = μ12 l1 l2 (= μ21 l2 l1):
    /// M = [[a11, k cos Δ], [k cos Δ, a22]] (μ11 l1², μ22 l2² for point masses) (its diagonal exact, cos 0 = 1, where the
    /// general loop forms c² + s², within an ulp of 1), the velocity terms ∓k sin Δ θj'²
    /// (sin(θi − θi) = 0 drops the others), the joint torques of a damped chain, solved by
    /// Cramer's rule (det M = a11 a22 − (k cos Δ)² > 0 as A = [[a11, k], [k, a22]] is positive
    /// definite): one division instead of two square roots and four
    /// divisions, and every product of the two rows formed side by side. The values match the
    /// general loop's to an ulp or two.
    #[inline(always)]
    fn pair_acceleration(&self, q: &[f64; N], qd: &[f64; N], u: f64) -> Option<[f64; 2]> {
        let torque = self.damping_torques(qd);
        let (q, qd) = (F64x2::load(as_pair(q)?), F64x2::load(as_pair(qd)?));
        let (gravity, input) = (as_pair(&self.gravity)?, as_pair(&self.input)?);
        let diagonal = self.diagonal.as_ref()?;
        let (s, c) = crate::trig::sin_cos_pair(q);
        let (sw, cw) = (s.swap(), c.swap());
        // N = 2 here
        let k = F64x2::splat(self.mll[0][1]);
        // [k cos Δ, k cos Δ] and [k sin Δ, −k sin Δ]: the same products in either lane
        let kc = k * (c * cw + s * sw);
        let ks = k * (s * cw - c * sw);
        let w = qd * qd;
        let mut b =
            (F64x2::load(gravity) * s - F64x2::load(input) * c * F64x2::splat(u)) - ks * w.swap();
        if self.damped {
            b = b - F64x2::load(as_pair(&torque)?);
        }
        let [kc0, _] = kc.to_array();
        let inv = 1.0 / (diagonal.product - kc0 * kc0);
        let x = (F64x2::load(&diagonal.swapped) * b - kc * b.swap()) * F64x2::splat(inv);
        Some(x.to_array())
    }

    /// [`acceleration`](Self::acceleration) on slices of at least `N` entries, into `qdd`.
    #[inline]
    pub(super) fn acceleration_into(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        let (mut a, mut b) = ([0.0; N], [0.0; N]);
        a.copy_from_slice(&q[..N]);
        b.copy_from_slice(&qd[..N]);
        qdd[..N].copy_from_slice(&self.acceleration(&a, &b, u));
    }
}

/// Overwrites the lower triangle of the SPD `a` (row-major `n×n`) with its Cholesky factor.
pub(super) fn cholesky_factor(a: &mut [f64], n: usize) {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
}

/// Solves `L Lᵀ x = b` in place with the factor of [`cholesky_factor`].
pub(super) fn cholesky_substitute(a: &[f64], b: &mut [f64], n: usize) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pendulum::Orientation;
    use crate::plant::{Plant, MAX_COORDINATES};

    fn chain(l: &[f64], m: &[f64], o: Orientation) -> Chain {
        Chain::new(l.to_vec(), m.to_vec())
            .unwrap()
            .with_orientation(o)
    }

    /// (T7.1) written out from the Lagrangian's terms and solved by a general LU, for every
    /// size: `Σ_j μ_ij l_i l_j [cos(θi − θj) θj'' + sin(θi − θj) θj'²] = σ μ_ii g l_i sin θi −
    /// μ_ii l_i cos θi u`.
    #[test]
    fn fixed_size_dynamics_solve_the_equations_of_motion() {
        for n in 1..=MAX_COORDINATES {
            let l: Vec<f64> = (0..n).map(|i| 0.5 + 0.3 * i as f64).collect();
            let m: Vec<f64> = (0..n).map(|i| 2.0 - 0.2 * i as f64).collect();
            for o in [Orientation::Inverted, Orientation::Hanging] {
                let c = chain(&l, &m, o);
                let q: Vec<f64> = (0..n).map(|i| 0.2 * (i as f64 - 1.3)).collect();
                let qd: Vec<f64> = (0..n).map(|i| 0.7 - 0.4 * i as f64).collect();
                let u = -1.7;
                let mut qdd = vec![0.0; n];
                c.acceleration(&q, &qd, u, &mut qdd);
                let mu = |i: usize, j: usize| m[i.max(j)..].iter().sum::<f64>();
                let sigma = c.sigma();
                let mass = nalgebra::DMatrix::from_fn(n, n, |i, j| {
                    mu(i, j) * l[i] * l[j] * (q[i] - q[j]).cos()
                });
                let rhs = nalgebra::DVector::from_fn(n, |i, _| {
                    sigma * mu(i, i) * c.g() * l[i] * q[i].sin()
                        - mu(i, i) * l[i] * q[i].cos() * u
                        - (0..n)
                            .map(|j| mu(i, j) * l[i] * l[j] * (q[i] - q[j]).sin() * qd[j] * qd[j])
                            .sum::<f64>()
                });
                let want = mass.lu().solve(&rhs).unwrap();
                for i in 0..n {
                    assert!(
                        (qdd[i] - want[i]).abs() <= 1e-11 * (1.0 + want[i].abs()),
                        "n = {n} {o}: {qdd:?} vs {want}"
                    );
                }
            }
        }
    }

    /// (T10.2) for rigid links with damped joints, from the definitions (T10.1), (T10.5): the
    /// centre of mass of link k at `c_k`, its inertia `J_k`, and the joint torques, on the
    /// dedicated kernels of 2 and 3 links and the general size.
    #[test]
    fn rigid_damped_links_solve_their_equations_of_motion() {
        for n in 1..=4 {
            let l: Vec<f64> = (0..n).map(|i| 0.6 + 0.3 * i as f64).collect();
            let m: Vec<f64> = (0..n).map(|i| 1.5 - 0.3 * i as f64).collect();
            let c: Vec<f64> = (0..n).map(|i| (0.4 + 0.1 * i as f64) * l[i]).collect();
            let j: Vec<f64> = (0..n).map(|i| 0.05 * (i + 1) as f64).collect();
            let beta: Vec<f64> = (0..n).map(|i| 0.2 + 0.1 * i as f64).collect();
            for o in [Orientation::Inverted, Orientation::Hanging] {
                let chain = chain(&l, &m, o)
                    .with_bodies(c.clone(), j.clone())
                    .unwrap()
                    .with_damping(beta.clone())
                    .unwrap();
                let q: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 - 0.8)).collect();
                let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.6 * i as f64).collect();
                let u = 1.3;
                let mut qdd = vec![0.0; n];
                chain.acceleration(&q, &qd, u, &mut qdd);
                let beyond = |k: usize| m[k + 1..].iter().sum::<f64>();
                let h: Vec<f64> = (0..n).map(|k| m[k] * c[k] + l[k] * beyond(k)).collect();
                let a = |i: usize, k: usize| match i.cmp(&k) {
                    std::cmp::Ordering::Equal => {
                        j[i] + m[i] * c[i] * c[i] + l[i] * l[i] * beyond(i)
                    }
                    std::cmp::Ordering::Less => l[i] * h[k],
                    std::cmp::Ordering::Greater => l[k] * h[i],
                };
                let rate = |k: usize| qd[k] - if k > 0 { qd[k - 1] } else { 0.0 };
                let torque = |k: usize| {
                    beta[k] * rate(k)
                        - if k + 1 < n {
                            beta[k + 1] * rate(k + 1)
                        } else {
                            0.0
                        }
                };
                let sigma = chain.sigma();
                let mass = nalgebra::DMatrix::from_fn(n, n, |i, k| a(i, k) * (q[i] - q[k]).cos());
                let rhs = nalgebra::DVector::from_fn(n, |i, _| {
                    sigma * chain.g() * h[i] * q[i].sin()
                        - h[i] * q[i].cos() * u
                        - torque(i)
                        - (0..n)
                            .map(|k| a(i, k) * (q[i] - q[k]).sin() * qd[k] * qd[k])
                            .sum::<f64>()
                });
                let want = mass.lu().solve(&rhs).unwrap();
                for i in 0..n {
                    assert!(
                        (qdd[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()),
                        "n = {n} {o}: {qdd:?} vs {want}"
                    );
                }
                if n == 2 {
                    let k = ChainDynamics::<2>::new(&chain).unwrap();
                    let x = k.acceleration(&[q[0], q[1]], &[qd[0], qd[1]], u);
                    for i in 0..2 {
                        assert!((x[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()));
                    }
                }
            }
        }
    }
}
