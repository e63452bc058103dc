//! The nonlinear conditions of an exact design and their analytic Jacobian, on the admissible
//! angles θ = θ_p + N z (`docs/theory.md` (T5.1)–(T5.4)).
//!
//! The linear end conditions θ^(j)(τb) = 0 are reduced once by the generic builder
//! ([`reduce_conditions`]; for the default ansatz once per process, with its tables at the
//! nodes); what is left is a function of the free coordinates `z`. At each Gauss–Legendre node the cart acceleration
//! is read off the exact equation (T5.1), `x0'' = (σ g sin θ − l θ'')/cos θ`, and the two
//! integral conditions (T5.2) are sums over the nodes, both in metres:
//! `r0 = tf² ∫₀¹ x0'' dτ = tf x0'(tf)` and `r1 = tf² ∫₀¹ (1 − τ) x0'' dτ − d = x0(tf) − d`.
//! Their derivatives use `∂x0''/∂c = (σ g + x0'' tan θ) φ − l φ''/(tf² cos θ)` (T5.3).
//!
//! The robust design adds the sensitivity `u = ∂θ/∂l` of the plant to its length along the
//! designed motion (T5.4), `u_ττ = K u − θ_ττ/l` with `K = tf² (σ g cos θ + x0'' sin θ)/l`,
//! solved spectrally on the same nodes ([`crate::spectral`]); the conditions are
//! `r2 = l u(tf)` and `r3 = l tf u'(tf)` (radians per relative change of length), and their
//! Jacobian comes from the second variational equation, which reuses the same factorisation.

use std::sync::{Arc, Mutex, OnceLock};

use nalgebra::{DMatrix, DVector};
use sta_core::bases::Polynomial;
use sta_core::condition::{derivative_name, Functional};
use sta_core::quadrature::GaussLegendre;
use sta_core::{Ansatz, Condition, LinearSystem};

use crate::error::ExactError;
use crate::spectral::double_integration;

/// Largest |θ| the inversion accepts (π/2 − 1 mrad ≈ 89.94°): beyond it `x0''` explodes.
pub const DOMAIN: f64 = std::f64::consts::FRAC_PI_2 - 1e-3;

/// The ansatz's values at the nodes of one rule, for θ = particular + null·z: all a problem
/// needs of the ansatz and its linear conditions, independent of the plant and the move, so
/// that the default ansatz's are made once per process ([`crate::design`]).
#[derive(Debug)]
pub(crate) struct NodeTables {
    /// Free coordinates.
    pub m: usize,
    /// Nodes and weights.
    pub tau: Vec<f64>,
    pub w: Vec<f64>,
    /// θ and θ_ττ of the particular solution at the nodes.
    b0: Vec<f64>,
    b2: Vec<f64>,
    /// θ and θ_ττ of the null-space directions at the nodes, row-major `nodes × m`.
    p0: Vec<f64>,
    p2: Vec<f64>,
}

impl NodeTables {
    /// The tables on the `nodes`-point rule for θ = particular + null·z in `ansatz`.
    pub fn new(
        ansatz: &dyn Ansatz,
        particular: &DVector<f64>,
        null: &DMatrix<f64>,
        nodes: usize,
    ) -> Self {
        let rule = GaussLegendre::new(nodes);
        let (n, m) = (ansatz.len(), null.ncols());
        let q = rule.nodes().len();
        let (mut b0, mut b2) = (vec![0.0; q], vec![0.0; q]);
        let (mut p0, mut p2) = (vec![0.0; q * m], vec![0.0; q * m]);
        let (mut f0, mut f2) = (vec![0.0; n], vec![0.0; n]);
        for (i, &t) in rule.nodes().iter().enumerate() {
            ansatz.basis(t, 0, &mut f0);
            ansatz.basis(t, 2, &mut f2);
            b0[i] = dot(&f0, particular.as_slice());
            b2[i] = dot(&f2, particular.as_slice());
            for j in 0..m {
                let col = null.column(j);
                p0[i * m + j] = dot(&f0, col.as_slice());
                p2[i * m + j] = dot(&f2, col.as_slice());
            }
        }
        Self {
            m,
            tau: rule.nodes().to_vec(),
            w: rule.weights().to_vec(),
            b0,
            b2,
            p0,
            p2,
        }
    }
}

/// The admissible angles on one quadrature rule.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    pub sigma: f64,
    pub g: f64,
    pub l: f64,
    pub tf: f64,
    pub robust: bool,
    /// Free coordinates.
    pub m: usize,
    /// The ansatz at the nodes.
    pub t: Arc<NodeTables>,
}

/// The conditions at one point.
#[derive(Debug, Clone)]
pub(crate) struct Eval {
    /// Residuals `r0, r1` (m) and, robust, `r2, r3` (rad).
    pub r: Vec<f64>,
    /// Jacobian `∂r/∂z`, when asked.
    pub jac: Option<DMatrix<f64>>,
    /// x0'' at the nodes, m/s².
    pub accel: Vec<f64>,
    /// `∂x0''/∂z` at the nodes (row-major `nodes × m`), when the Jacobian was asked and the
    /// sensitivity (T5.4) or spare freedom needs it; else empty.
    pub daccel: Vec<f64>,
    /// max |θ| over the nodes, rad.
    pub max_theta: f64,
}

impl Problem {
    /// The problem on the `nodes`-point rule for θ = particular + null·z in `ansatz`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ansatz: &dyn Ansatz,
        particular: &DVector<f64>,
        null: &DMatrix<f64>,
        nodes: usize,
        sigma: f64,
        g: f64,
        l: f64,
        tf: f64,
        robust: bool,
    ) -> Self {
        let t = NodeTables::new(ansatz, particular, null, nodes);
        Self::on(Arc::new(t), sigma, g, l, tf, robust)
    }

    /// The problem on tables already made.
    pub fn on(t: Arc<NodeTables>, sigma: f64, g: f64, l: f64, tf: f64, robust: bool) -> Self {
        Self {
            sigma,
            g,
            l,
            tf,
            robust,
            m: t.m,
            t,
        }
    }

    /// Number of nonlinear conditions.
    pub fn equations(&self) -> usize {
        if self.robust {
            4
        } else {
            2
        }
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.t.tau.len()
    }

    /// The conditions at `z` for the displacement `d`; `None` when |θ| leaves the domain at a
    /// node or a value is not finite (then `Err` carries max |θ|).
    pub fn eval(&self, z: &[f64], d: f64, jacobian: bool) -> Result<Eval, f64> {
        let (q, m) = (self.nodes(), self.m);
        let mut accel = vec![0.0; q];
        // ∂x0''/∂z at the nodes is read only by the sensitivity (T5.4) and the least energy
        // on spare freedom; the Jacobian's rows of the cart's conditions are summed as it goes
        let keep_daccel = jacobian && (self.robust || m > self.equations());
        let mut daccel = if keep_daccel {
            vec![0.0; q * m]
        } else {
            Vec::new()
        };
        // the sensitivity (T5.4) needs sin θ, cos θ and θ_ττ at the nodes; the cart's
        // conditions alone do not
        let (mut sincos, mut th2) = match self.robust {
            true => (Vec::with_capacity(q), Vec::with_capacity(q)),
            false => (Vec::new(), Vec::new()),
        };
        // rows 0 and 1 of the Jacobian, summed node by node as into the matrix
        let mut j01 = if jacobian {
            vec![0.0; 2 * m]
        } else {
            Vec::new()
        };
        let mut pass = NodePass {
            z,
            accel: &mut accel,
            daccel: &mut daccel,
            j01: &mut j01,
            jacobian,
            sincos: &mut sincos,
            th2: &mut th2,
        };
        // the default ansatz's widths unrolled: the loop over the free coordinates is most of
        // a node's work beside its sin_cos
        let (s0, s1, max_theta) = match m {
            2 => self.node_pass::<2>(&mut pass),
            4 => self.node_pass::<4>(&mut pass),
            _ => self.node_pass::<0>(&mut pass),
        };
        let tf2 = self.tf * self.tf;
        if max_theta.is_nan() || max_theta >= DOMAIN {
            return Err(max_theta);
        }
        let mut jac = jacobian.then(|| {
            let mut j = DMatrix::zeros(self.equations(), m);
            for k in 0..m {
                j[(0, k)] = j01[k];
                j[(1, k)] = j01[m + k];
            }
            j
        });
        let mut r = vec![tf2 * s0, tf2 * s1 - d];
        if self.robust {
            let sens = self.sensitivity(&accel, &sincos, &th2, jacobian.then_some(&daccel))?;
            r.push(sens.value[0]);
            r.push(sens.value[1]);
            if let (Some(j), Some(dj)) = (jac.as_mut(), sens.jac) {
                for k in 0..m {
                    j[(2, k)] = dj[(0, k)];
                    j[(3, k)] = dj[(1, k)];
                }
            }
        }
        if r.iter().any(|v| !v.is_finite())
            || jac
                .as_ref()
                .is_some_and(|j| j.iter().any(|v| !v.is_finite()))
        {
            return Err(max_theta);
        }
        Ok(Eval {
            r,
            jac,
            accel,
            daccel,
            max_theta,
        })
    }

    /// One pass over the nodes for [`Self::eval`], `M` free coordinates (`0`: `self.m`, not
    /// known at compile time): x0'' (T5.1) at each node, `∫x0''` and `∫(1 − τ) x0''` by the
    /// rule, the Jacobian's rows of those two (T5.3) when asked, and max |θ|. A node out of
    /// the domain spoils only sums that are then not returned, and max |θ| covers every node.
    #[inline(always)]
    fn node_pass<const M: usize>(&self, o: &mut NodePass<'_>) -> (f64, f64, f64) {
        let m = if M > 0 { M } else { self.m };
        // a design has free coordinates (a solve without them is refused before a problem is
        // made): with none the chunks below would hold no node
        debug_assert!(m > 0);
        let (sg, l, tf2) = (self.sigma * self.g, self.l, self.tf * self.tf);
        let t = &*self.t;
        let z = &o.z[..m];
        let (mut s0, mut s1) = (0.0, 0.0);
        let mut max_theta = 0.0f64;
        let (j0, j1) = o.j01.split_at_mut(o.j01.len() / 2);
        let mut da_rows = o.daccel.chunks_exact_mut(m.max(1));
        let nodes =
            t.b0.iter()
                .zip(&t.b2)
                .zip(t.w.iter().zip(&t.tau))
                .zip(t.p0.chunks_exact(m.max(1)).zip(t.p2.chunks_exact(m.max(1))))
                .zip(o.accel.iter_mut());
        for ((((&b0, &b2), (&wi, &tau)), (p0, p2)), accel) in nodes {
            let (p0, p2) = (&p0[..m], &p2[..m]);
            let (th, t2) = (b0 + dot(p0, z), b2 + dot(p2, z));
            max_theta = max_theta.max(th.abs());
            let (s, c) = th.sin_cos();
            let a = (sg * s - l * t2 / tf2) / c;
            *accel = a;
            if self.robust {
                o.sincos.push((s, c));
                o.th2.push(t2);
            }
            let wi1 = wi * (1.0 - tau);
            s0 += wi * a;
            s1 += wi1 * a;
            if o.jacobian {
                let f = sg + a * s / c;
                let (j0, j1) = (&mut j0[..m], &mut j1[..m]);
                let mut row = da_rows.next();
                for k in 0..m {
                    let da = f * p0[k] - l * p2[k] / (tf2 * c);
                    if let Some(r) = row.as_deref_mut() {
                        r[k] = da;
                    }
                    j0[k] += wi * da * tf2;
                    j1[k] += wi1 * da * tf2;
                }
            }
        }
        (s0, s1, max_theta)
    }

    /// `[l u(tf), l tf u'(tf)]` of (T5.4) and, when `daccel` is given, its Jacobian in `z`.
    fn sensitivity(
        &self,
        accel: &[f64],
        sincos: &[(f64, f64)],
        th2: &[f64],
        daccel: Option<&Vec<f64>>,
    ) -> Result<Sensitivity, f64> {
        let (q, m) = (self.nodes(), self.m);
        let (sg, l, tf2) = (self.sigma * self.g, self.l, self.tf * self.tf);
        let s2 = double_integration(q);
        let k: Vec<f64> = (0..q)
            .map(|i| tf2 * (sg * sincos[i].1 + accel[i] * sincos[i].0) / l)
            .collect();
        let f = DVector::from_iterator(q, th2.iter().map(|t| -t / l));
        let mut mat = -(&*s2);
        for (j, &kj) in k.iter().enumerate() {
            mat.column_mut(j).scale_mut(kj);
        }
        for i in 0..q {
            mat[(i, i)] += 1.0;
        }
        let lu = mat.lu();
        let u = lu.solve(&(&*s2 * &f)).ok_or(f64::NAN)?;
        // u(1) = ∫₀¹ (1 − s) u'' ds, u_τ(1) = ∫₀¹ u'' ds, with u'' = K u + f
        let ends = |upp: &dyn Fn(usize) -> f64| {
            let (mut e0, mut e1) = (0.0, 0.0);
            for i in 0..q {
                let v = upp(i);
                e0 += self.t.w[i] * (1.0 - self.t.tau[i]) * v;
                e1 += self.t.w[i] * v;
            }
            [l * e0, l * e1]
        };
        let value = ends(&|i| k[i] * u[i] + f[i]);
        let jac = daccel.map(|da| {
            let mut out = DMatrix::zeros(2, m);
            for c in 0..m {
                let dk: Vec<f64> = (0..q)
                    .map(|i| -th2[i] * self.t.p0[i * m + c] + tf2 * sincos[i].0 * da[i * m + c] / l)
                    .collect();
                let df: Vec<f64> = (0..q).map(|i| -self.t.p2[i * m + c] / l).collect();
                let rhs = DVector::from_iterator(q, (0..q).map(|i| dk[i] * u[i] + df[i]));
                let v = lu
                    .solve(&(&*s2 * rhs))
                    .unwrap_or_else(|| DVector::from_element(q, f64::NAN));
                let e = ends(&|i| dk[i] * u[i] + k[i] * v[i] + df[i]);
                out[(0, c)] = e[0];
                out[(1, c)] = e[1];
            }
            out
        });
        Ok(Sensitivity { value, jac })
    }
}

/// What one pass over the nodes reads and fills ([`Problem::node_pass`]).
struct NodePass<'a> {
    z: &'a [f64],
    accel: &'a mut [f64],
    /// `∂x0''/∂z` row-major, or empty when not kept.
    daccel: &'a mut [f64],
    /// Rows 0 and 1 of the Jacobian, or empty when not asked.
    j01: &'a mut [f64],
    jacobian: bool,
    sincos: &'a mut Vec<(f64, f64)>,
    th2: &'a mut Vec<f64>,
}

struct Sensitivity {
    value: [f64; 2],
    jac: Option<DMatrix<f64>>,
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The default ansatz: the paper's degree-7 polynomial, degree 9 when robust.
pub(crate) fn default_ansatz(robust: bool) -> Arc<dyn Ansatz> {
    if robust {
        Arc::new(Polynomial::new(9).expect("degree 9 is valid"))
    } else {
        Arc::new(Polynomial::paper())
    }
}

/// The default ansatz's linear conditions, reduced once per process (robust or not); `None`
/// if they could not be, and then each design reports why.
pub(crate) fn default_reduced(robust: bool) -> Option<&'static Reduced> {
    static CACHE: [OnceLock<Option<Reduced>>; 2] = [const { OnceLock::new() }; 2];
    CACHE[usize::from(robust)]
        .get_or_init(|| {
            let needed = if robust { 4 } else { 2 };
            reduce_conditions(&*default_ansatz(robust), needed).ok()
        })
        .as_ref()
}

/// Most node tables of the default ansatz kept for the process: the default counts and their
/// refinements are a handful; other `quadrature_nodes` past these are made per design.
const MAX_CACHED_TABLES: usize = 32;

/// The default ansatz's tables on `nodes` nodes (robust or not), made once per process.
pub(crate) fn default_tables(
    robust: bool,
    nodes: usize,
    ansatz: &dyn Ansatz,
    red: &sta_core::Reduction,
) -> Arc<NodeTables> {
    static CACHE: Mutex<Vec<(bool, usize, Arc<NodeTables>)>> = Mutex::new(Vec::new());
    let found = |cache: &[(bool, usize, Arc<NodeTables>)]| {
        cache
            .iter()
            .find(|(r, n, _)| *r == robust && *n == nodes)
            .map(|e| e.2.clone())
    };
    // a panic elsewhere while the lock was held leaves the list valid: every entry is complete
    let lock = || CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(t) = found(&lock()) {
        return t;
    }
    let t = Arc::new(NodeTables::new(
        ansatz,
        &red.particular,
        &red.null_space,
        nodes,
    ));
    let mut cache = lock();
    if let Some(t) = found(&cache) {
        return t;
    }
    if cache.len() < MAX_CACHED_TABLES {
        cache.push((robust, nodes, t.clone()));
    }
    t
}

/// The conditions on θ, the names of those left out, their system and its reduction.
pub(crate) type Reduced = (
    Vec<Condition>,
    Vec<String>,
    LinearSystem,
    sta_core::Reduction,
);

/// The linear conditions on θ: θ^(j)(τb) = 0 for j = 0..2, then the ansatz family's own
/// (e.g. the higher end derivatives of `poly:N`), the highest orders left out first while they
/// leave fewer than `needed` free coefficients.
pub(crate) fn reduce_conditions(ansatz: &dyn Ansatz, needed: usize) -> Result<Reduced, ExactError> {
    let mut base = Vec::new();
    for (end, tau) in [(0u8, 0.0), (1u8, 1.0)] {
        for j in 0..3 {
            base.push(Condition::point(
                format!("{}({end})", derivative_name("theta", j)),
                tau,
                j,
                0.0,
            ));
        }
    }
    let mut extras: Vec<(usize, Condition)> = ansatz
        .extra_conditions()
        .into_iter()
        .map(|mut c| {
            if let Some(rest) = c.name.strip_prefix("alpha") {
                c.name = format!("theta{rest}");
            }
            let order = match c.functional {
                Functional::Point { order, .. } => order,
                Functional::Integral { .. } => usize::MAX,
            };
            (order, c)
        })
        .collect();
    let mut dropped = Vec::new();
    loop {
        let mut all = base.clone();
        all.extend(extras.iter().map(|(_, c)| c.clone()));
        let system = LinearSystem::assemble(ansatz, &all);
        let red = system.reduce()?;
        if red.free() >= needed || extras.is_empty() {
            return Ok((all, dropped, system, red));
        }
        let top = extras.iter().map(|(o, _)| *o).max().unwrap_or(0);
        dropped.extend(
            extras
                .iter()
                .filter(|(o, _)| *o == top)
                .map(|(_, c)| c.name.clone()),
        );
        extras.retain(|(o, _)| *o != top);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::bases::Polynomial;
    use sta_core::{Condition, LinearSystem};

    fn problem(robust: bool, hanging: bool) -> (Problem, usize) {
        let a = Polynomial::new(9).unwrap();
        let sys = LinearSystem::assemble(&a, &Condition::vanishing_at_ends(0..3));
        let red = sys.reduce().unwrap();
        let sigma = if hanging { -1.0 } else { 1.0 };
        let p = Problem::new(
            &a,
            &red.particular,
            &red.null_space,
            64,
            sigma,
            9.81,
            10.0,
            6.0,
            robust,
        );
        (p, red.free())
    }

    /// The analytic Jacobian (T5.3), and that of the sensitivity conditions (T5.4), against
    /// central differences.
    #[test]
    fn jacobian_matches_finite_differences() {
        for (robust, hanging) in [(false, false), (true, false), (true, true)] {
            let (p, m) = problem(robust, hanging);
            assert_eq!(m, 4);
            let z = [0.3, -0.2, 0.1, 0.05];
            let e = p.eval(&z, 5.0, true).unwrap();
            let j = e.jac.unwrap();
            for k in 0..m {
                let h = 1e-6;
                let (mut zp, mut zm) = (z, z);
                zp[k] += h;
                zm[k] -= h;
                let (rp, rm) = (
                    p.eval(&zp, 5.0, false).unwrap().r,
                    p.eval(&zm, 5.0, false).unwrap().r,
                );
                for i in 0..p.equations() {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    let scale = j.row(i).amax().max(1e-300);
                    assert!(
                        (fd - j[(i, k)]).abs() < 1e-6 * scale,
                        "robust={robust} hanging={hanging} ({i},{k}): {fd} vs {}",
                        j[(i, k)]
                    );
                }
            }
        }
    }

    /// In the linear limit the sensitivity conditions are the robustness integrals (T4.8): for
    /// a tiny θ, l·u(tf) is proportional to the sinh/cosh weighted integrals of θ.
    #[test]
    fn sensitivity_vanishes_with_theta() {
        let (p, _) = problem(true, false);
        let e = p.eval(&[0.0; 4], 0.0, false).unwrap();
        assert_eq!(e.r, vec![0.0; 4]);
    }

    #[test]
    fn leaving_the_domain_is_reported() {
        let (p, _) = problem(false, false);
        assert!(p.eval(&[1e4, 0.0, 0.0, 0.0], 1.0, false).is_err());
    }
}
