//! Insensitivity over a parameter range: the residual the linear model leaves at sampled
//! values of a mismatched parameter, bounded by second-order cones (`docs/theory.md` §7.8,
//! (T7.10)–(T7.12)).
//!
//! A design made for one plant runs on another (a rope 10 % longer, a heavier payload). The
//! true plant's linear model `q'' = K q + b x0''` has, in the coordinates `η = Uᵀ Lᵀ q` that
//! diagonalise it (`M0 = L Lᵀ` its mass matrix, `Lᵀ K L⁻ᵀ = U Λ Uᵀ`), one equation per mode,
//! `η_k'' = λ_k η_k + β_k x0''`. From rest its final state is a pair of transforms of `x0''`
//! — `∫ sin(ω_k(tf − t)) x0'' dt` and `∫ cos(ω_k(tf − t)) x0'' dt` for a hanging mode
//! (`λ_k = −ω_k²`), `sinh` and `cosh` for an unstable one (`λ_k = ω_k²`) — each linear in the
//! design's coefficients (T7.10). The energy the linear model is left with is the sum over the
//! modes of `½ β_k²` times the squared norm of that pair (T7.11), and the fictitious angle of
//! that energy is at most `V` exactly when the stacked, weighted pairs have a Euclidean norm of
//! at most `√R sin(V/2)`, `R` the plant's excitation range (T7.12): one second-order cone per
//! sampled parameter value, whatever the number of links.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use sta_core::quadrature::GaussLegendre;
use sta_core::{Ansatz, CartQuantity, Kinematics, Plant};

use crate::error::OptimError;

/// Most sampled parameter values of one range (each is a cone of the problem and an exact
/// simulation of the check).
pub const MAX_SAMPLES: usize = 101;

/// One sampled value of the mismatched parameter: the true plant there.
#[derive(Debug, Clone)]
pub struct RangeSample {
    /// The parameter's true value over its design value (1 is the design plant).
    pub ratio: f64,
    /// The plant with the parameter at that value.
    pub plant: Arc<dyn Plant>,
}

/// A residual bound over a range of one parameter: every sampled true plant's linear model is
/// left with a fictitious angle of at most `residual_max_deg` (T7.12).
#[derive(Debug, Clone)]
pub struct Insensitivity {
    /// The parameter's name as the user gave it (`l`, `g`, `m2`, `l1`).
    pub parameter: String,
    /// The sampled true plants.
    pub samples: Vec<RangeSample>,
    /// The bound on the residual Θ of each sample's linear model, degrees in (0, 90).
    pub residual_max_deg: f64,
}

impl Insensitivity {
    /// A bound of `residual_max_deg` degrees at every sample; refuses an empty or oversized
    /// sample set and a bound outside (0°, 90°).
    pub fn new(
        parameter: impl Into<String>,
        samples: Vec<RangeSample>,
        residual_max_deg: f64,
    ) -> Result<Self, OptimError> {
        if !(residual_max_deg.is_finite() && residual_max_deg > 0.0 && residual_max_deg < 90.0) {
            return Err(OptimError::invalid(
                "residual_max",
                residual_max_deg,
                "must be an angle in degrees strictly between 0 and 90",
            ));
        }
        if samples.is_empty() || samples.len() > MAX_SAMPLES {
            return Err(OptimError::InvalidInput {
                name: "insensitive",
                value: format!("{} samples", samples.len()),
                reason: format!("need 1 to {MAX_SAMPLES} sampled parameter values"),
            });
        }
        Ok(Self {
            parameter: parameter.into(),
            samples,
            residual_max_deg,
        })
    }
}

/// The linear model of one true plant in modal form (T7.10): `η_k'' = λ_k η_k + β_k x0''`,
/// with the excitation energy `½ Σ_k (η_k'² + |λ_k| η_k²)` (T7.11).
#[derive(Debug, Clone)]
struct Modal {
    lambda: Vec<f64>,
    beta: Vec<f64>,
    /// The excitation range `R` of the plant: Θ = 2 arcsin √(ΔE/R).
    range: f64,
}

impl Modal {
    /// The modal form of `plant`'s linear model, read off [`Plant::linear_acceleration`]
    /// (linear in its arguments, so unit vectors give its matrices exactly) and the kinetic
    /// part of [`Plant::excitation_energy`] at rest (`½ q'ᵀ M0 q'`, by polarisation).
    fn of(plant: &dyn Plant) -> Result<Self, OptimError> {
        let n = plant.coordinates();
        let refuse = |reason: &str| OptimError::InvalidInput {
            name: "insensitive",
            value: plant.describe(),
            reason: reason.into(),
        };
        let zero = vec![0.0; n];
        let mut out = vec![0.0; n];
        let mut k = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut e = zero.clone();
            e[j] = 1.0;
            plant.linear_acceleration(&e, &zero, 0.0, &mut out);
            k.set_column(j, &DVector::from_column_slice(&out));
            plant.linear_acceleration(&zero, &e, 0.0, &mut out);
            if out.iter().any(|v| *v != 0.0) {
                return Err(refuse(
                    "a residual bound over a range needs an undamped plant (its modes' final \
                     states are then pairs of transforms)",
                ));
            }
        }
        plant.linear_acceleration(&zero, &zero, 1.0, &mut out);
        let b = DVector::from_column_slice(&out);
        let kinetic = |v: &[f64]| plant.excitation_energy(&zero, v);
        let mut m0 = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let mut v = zero.clone();
                v[i] += 1.0;
                v[j] += 1.0;
                let mut ei = zero.clone();
                ei[i] = 1.0;
                let mut ej = zero.clone();
                ej[j] = 1.0;
                m0[(i, j)] = if i == j {
                    2.0 * kinetic(&ei)
                } else {
                    kinetic(&v) - kinetic(&ei) - kinetic(&ej)
                };
            }
        }
        let chol = m0
            .clone()
            .cholesky()
            .ok_or_else(|| refuse("its mass matrix at rest is not positive definite"))?;
        let l = chol.l();
        let l_inv = l
            .clone()
            .try_inverse()
            .ok_or_else(|| refuse("its mass matrix at rest is singular"))?;
        let s = l.transpose() * &k * l_inv.transpose();
        let s = (&s + s.transpose()) * 0.5;
        let eig = s.symmetric_eigen();
        let beta = eig.eigenvectors.transpose() * (l.transpose() * b);
        let range = plant.excitation_range();
        if !(range.is_finite() && range > 0.0)
            || eig
                .eigenvalues
                .iter()
                .chain(beta.iter())
                .any(|v| !v.is_finite())
        {
            return Err(refuse("its linear model has no finite excitation measure"));
        }
        Ok(Self {
            lambda: eig.eigenvalues.iter().copied().collect(),
            beta: beta.iter().copied().collect(),
            range,
        })
    }

    /// The largest |λ_k|^½ (rad/s).
    fn fastest(&self) -> f64 {
        self.lambda
            .iter()
            .fold(0.0f64, |m, l| m.max(l.abs().sqrt()))
    }
}

/// The second-order cone of one sample (T7.12): `‖W c‖ ≤ radius` for the coefficients `c`, with
/// `‖W c‖² = ΔE` the energy the sample's linear model is left with.
#[derive(Debug, Clone)]
pub(crate) struct ResidualCone {
    /// `2 × modes` rows, one column per coefficient.
    pub w: DMatrix<f64>,
    /// `√R sin(V/2)`, the norm at which Θ = V.
    pub radius: f64,
    /// `R`, the sample's excitation range.
    pub range: f64,
}

impl ResidualCone {
    /// The residual Θ (degrees) of the sample's linear model under coefficients `c`; `None`
    /// beyond the measure's range.
    pub fn residual_deg(&self, c: &DVector<f64>) -> Option<f64> {
        let e = (&self.w * c).norm_squared();
        let s = (e / self.range).sqrt();
        (s <= 1.0).then(|| (2.0 * s.asin()).to_degrees())
    }
}

impl Insensitivity {
    /// The cone of every sample for `ansatz` under the design's kinematics (T7.10)–(T7.12).
    pub(crate) fn cones(
        &self,
        kin: &Kinematics,
        ansatz: &dyn Ansatz,
    ) -> Result<Vec<ResidualCone>, OptimError> {
        let modal: Vec<Modal> = self
            .samples
            .iter()
            .map(|s| Modal::of(&*s.plant))
            .collect::<Result<_, _>>()?;
        let fastest = modal.iter().map(Modal::fastest).fold(0.0, f64::max);
        let (nodes, weights) = panel_rule(ansatz.len(), fastest * kin.tf);
        // the acceleration rows at the nodes, shared by every sample and mode
        let n = ansatz.len();
        let mut rows = DMatrix::zeros(nodes.len(), n);
        let mut row = vec![0.0; n];
        for (i, &t) in nodes.iter().enumerate() {
            kin.row(ansatz, CartQuantity::Acceleration, t, &mut row);
            rows.row_mut(i).copy_from_slice(&row);
        }
        let half_v = 0.5 * self.residual_max_deg.to_radians();
        let tf = kin.tf;
        Ok(modal
            .iter()
            .map(|m| {
                let modes = m.lambda.len();
                let mut w = DMatrix::zeros(2 * modes, n);
                for (k, (&lam, &beta)) in m.lambda.iter().zip(&m.beta).enumerate() {
                    let omega = lam.abs().sqrt();
                    let scale = beta * std::f64::consts::FRAC_1_SQRT_2 * tf;
                    // the kernels of (T7.10) at tf − t = tf (1 − τ)
                    let mut ka = DVector::zeros(nodes.len());
                    let mut kb = DVector::zeros(nodes.len());
                    for (i, (&t, &wt)) in nodes.iter().zip(&weights).enumerate() {
                        let r = omega * tf * (1.0 - t);
                        let (a, b) = if lam > 0.0 {
                            (r.sinh(), r.cosh())
                        } else {
                            (r.sin(), r.cos())
                        };
                        ka[i] = scale * wt * a;
                        kb[i] = scale * wt * b;
                    }
                    w.row_mut(2 * k).copy_from(&(ka.transpose() * &rows));
                    w.row_mut(2 * k + 1).copy_from(&(kb.transpose() * &rows));
                }
                ResidualCone {
                    w,
                    radius: m.range.sqrt() * half_v.sin(),
                    range: m.range,
                }
            })
            .collect())
    }
}

/// Gauss–Legendre nodes of 64 per panel on `[0, 1]`, panels enough for `len` basis functions
/// (at most about `π len` radians of oscillation, a sine series') against kernels of `phase`
/// radians: each panel then carries at most about 60 radians, which 64 nodes integrate to
/// rounding.
fn panel_rule(len: usize, phase: f64) -> (Vec<f64>, Vec<f64>) {
    let span = std::f64::consts::PI * len as f64 + phase;
    let panels = (1.0 + span / 60.0).ceil().clamp(1.0, 64.0) as usize;
    let rule = GaussLegendre::new(64);
    let h = 1.0 / panels as f64;
    let mut nodes = Vec::with_capacity(64 * panels);
    let mut weights = Vec::with_capacity(64 * panels);
    for p in 0..panels {
        for (&t, &w) in rule.nodes().iter().zip(rule.weights()) {
            nodes.push((p as f64 + t) * h);
            weights.push(w * h);
        }
    }
    (nodes, weights)
}

/// The linear model's residual at one sample, as measured on a finished design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleResidual {
    /// The parameter's true value over its design value.
    pub ratio: f64,
    /// Θ of the sample's linear model, degrees (`None`: beyond the measure's range).
    pub linear_deg: Option<f64>,
}

/// The exact model's residual at one ratio of the check (the samples and the midpoints between
/// them).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactResidual {
    /// The parameter's true value over its design value.
    pub ratio: f64,
    /// Θ of the exact model, degrees (`None`: it fell, or the excitation is beyond the
    /// measure's range).
    pub exact_deg: Option<f64>,
    /// Whether the exact model fell.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub fell: bool,
}

/// What a residual bound over a range gave: the linear model's residual at every sample (met
/// by construction), and the exact model's at the samples and between them once checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeReport {
    /// The parameter.
    pub parameter: String,
    /// The bound asked for, degrees.
    pub residual_max_deg: f64,
    /// The bound imposed on the linear model, degrees: the asked one, or one tightened so that
    /// the exact model meets the asked one (T7.13).
    pub linear_bound_deg: f64,
    /// Every sample, in the order given.
    pub samples: Vec<SampleResidual>,
    /// The largest linear-model residual over the samples, degrees.
    pub linear_max_deg: f64,
    /// The exact model at the samples and the midpoints between them, by ratio, once checked.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub exact: Vec<ExactResidual>,
    /// The largest exact-model residual of the check, degrees (infinite when a ratio fell or
    /// left the measure's range).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_max_deg: Option<f64>,
    /// The ratio of the largest exact-model residual.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_worst_ratio: Option<f64>,
}

impl RangeReport {
    /// The ratios of the exact check: every sample and the midpoint between neighbours.
    pub fn check_ratios(&self) -> Vec<f64> {
        let r: Vec<f64> = self.samples.iter().map(|s| s.ratio).collect();
        let mut out = Vec::with_capacity(2 * r.len());
        for (i, &x) in r.iter().enumerate() {
            if i > 0 {
                out.push(0.5 * (r[i - 1] + x));
            }
            out.push(x);
        }
        out
    }

    /// Records the exact check and its maximum.
    pub fn set_exact(&mut self, exact: Vec<ExactResidual>) {
        let value = |e: &ExactResidual| {
            if e.fell {
                f64::INFINITY
            } else {
                e.exact_deg.unwrap_or(f64::INFINITY)
            }
        };
        let worst = exact.iter().fold(None::<&ExactResidual>, |w, e| match w {
            Some(w) if value(w) >= value(e) => Some(w),
            _ => Some(e),
        });
        self.exact_max_deg = worst.map(value);
        self.exact_worst_ratio = worst.map(|w| w.ratio);
        self.exact = exact;
    }

    /// Whether the exact model met the bound at every ratio of the check (`None` before it).
    pub fn exact_met(&self) -> Option<bool> {
        self.exact_max_deg.map(|m| m <= self.residual_max_deg)
    }
}

/// The linear-model residuals of coefficients `c` at every sample, against the bound.
pub(crate) fn range_report(
    spec: &Insensitivity,
    cones: &[ResidualCone],
    c: &DVector<f64>,
) -> RangeReport {
    let samples: Vec<SampleResidual> = spec
        .samples
        .iter()
        .zip(cones)
        .map(|(s, k)| SampleResidual {
            ratio: s.ratio,
            linear_deg: k.residual_deg(c),
        })
        .collect();
    let linear_max_deg = samples
        .iter()
        .map(|s| s.linear_deg.unwrap_or(f64::INFINITY))
        .fold(0.0, f64::max);
    RangeReport {
        parameter: spec.parameter.clone(),
        residual_max_deg: spec.residual_max_deg,
        linear_bound_deg: spec.residual_max_deg,
        samples,
        linear_max_deg,
        exact: Vec::new(),
        exact_max_deg: None,
        exact_worst_ratio: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensitivity::linear_excitation_energy;
    use sta_core::{bases::Bernstein, Chain, LinearDesign, Move, Orientation, Pendulum};

    /// The cone's energy is the linear model's, integrated independently (RK4 on the plant's
    /// own linear equations), for pendulums and chains of both orientations. The moves are
    /// small, so that the plant's excitation energy (1 − cos θ) is its quadratic form to 1e-8.
    #[test]
    fn cone_energy_is_the_linear_models() {
        let chain = Chain::new(vec![1.0, 0.6], vec![1.0, 3.0]).unwrap();
        let cases: Vec<(Arc<dyn Plant>, Move)> = vec![
            (
                Arc::new(Pendulum::new(2.0).unwrap()),
                Move::new(1e-4, 3.0).unwrap(),
            ),
            (
                Arc::new(
                    Pendulum::new(2.0)
                        .unwrap()
                        .with_orientation(Orientation::Hanging),
                ),
                Move::new(1e-3, 3.0).unwrap(),
            ),
            (Arc::new(chain.clone()), Move::new(1e-9, 2.0).unwrap()),
            (
                Arc::new(chain.with_orientation(Orientation::Hanging)),
                Move::new(1e-3, 3.0).unwrap(),
            ),
        ];
        for (plant, mv) in cases {
            let p = LinearDesign::shared(plant.clone(), mv, Arc::new(Bernstein::new(24).unwrap()))
                .solve()
                .unwrap();
            let truth = plant.with_length_factor(1.07).unwrap();
            let spec = Insensitivity::new(
                "l",
                vec![RangeSample {
                    ratio: 1.07,
                    plant: truth.clone(),
                }],
                1.0,
            )
            .unwrap();
            let kin = Kinematics::new(&*plant, &mv);
            let cones = spec.cones(&kin, &**p.ansatz()).unwrap();
            let c = DVector::from_column_slice(p.coefficients());
            let cone = (&cones[0].w * &c).norm_squared();
            let rk4 = linear_excitation_energy(&p, &*truth, 20_000);
            assert!(
                (cone - rk4).abs() <= 1e-7 * rk4,
                "{}: cone {cone:e}, RK4 {rk4:e}",
                plant.describe()
            );
        }
    }

    #[test]
    fn bounds_out_of_range_are_refused() {
        let s = || {
            vec![RangeSample {
                ratio: 1.0,
                plant: Arc::new(Pendulum::new(1.0).unwrap()),
            }]
        };
        for v in [0.0, -1.0, 90.0, f64::NAN] {
            assert!(Insensitivity::new("l", s(), v).is_err());
        }
        assert!(Insensitivity::new("l", Vec::new(), 0.5).is_err());
    }
}
