//! Limits on the cart and on the plant's linear-model coordinates (`docs/theory.md` (T4.6),
//! with the coordinate maps (T7.5)).
//!
//! Each limit is a pair of linear inequalities on the coefficients at every point of a grid:
//! `|x0'| ≤ v_max`, `|x0''| ≤ a_max`, `|x0'''| ≤ j_max`, `x_min ≤ x0 ≤ x_max`, and for every
//! coordinate `i` of the plant `|q_i| ≤ sin θ_max`, `q_i = Σ_j c_ij y^(j)` (T7.5). For the
//! single pendulum `q = α/l = sin θ` (T1.3), so this is exactly `|α| ≤ l sin θ_max`; for a
//! chain `q_i` is link i's linear-model angle, and the bound `sin θ_max < θ_max` is slightly
//! conservative. For a plant with an unstable mode (an inverted pendulum or chain) the
//! identities (T4.7) make `x_min ≥ 0` and `x_max ≤ d` infeasible: the cart must back up first
//! and overshoot at the end.

use serde::{Deserialize, Serialize};

use crate::error::OptimError;
pub use crate::limit_kind::LimitKind;

/// Any combination of limits; `None` means unlimited. SI units, except `theta_max_deg`.
///
/// ```
/// use sta_optim::Limits;
/// let l = Limits::none().with_a_max(1.2).with_track(-0.2, 2.3);
/// assert!(l.validate().is_ok());
/// assert!(Limits::none().with_v_max(-1.0).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Limits {
    /// Peak speed, m/s.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub v_max: Option<f64>,
    /// Peak acceleration, m/s².
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub a_max: Option<f64>,
    /// Peak jerk, m/s³.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub j_max: Option<f64>,
    /// Lowest cart position, m.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub x_min: Option<f64>,
    /// Highest cart position, m.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub x_max: Option<f64>,
    /// Largest linear-model angle of every link, degrees in (0, 90).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub theta_max_deg: Option<f64>,
    /// Peak force on the cart on the linear force model (T10.24), N; needs a plant whose cart
    /// has a mass.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub f_max: Option<f64>,
}

impl Limits {
    /// No limits.
    pub fn none() -> Self {
        Self::default()
    }

    /// With `|x0'| ≤ v`.
    pub fn with_v_max(self, v: f64) -> Self {
        Self {
            v_max: Some(v),
            ..self
        }
    }

    /// With `|x0''| ≤ a`.
    pub fn with_a_max(self, a: f64) -> Self {
        Self {
            a_max: Some(a),
            ..self
        }
    }

    /// With `|x0'''| ≤ j`.
    pub fn with_j_max(self, j: f64) -> Self {
        Self {
            j_max: Some(j),
            ..self
        }
    }

    /// With `x0 ≥ x`.
    pub fn with_x_min(self, x: f64) -> Self {
        Self {
            x_min: Some(x),
            ..self
        }
    }

    /// With `x0 ≤ x`.
    pub fn with_x_max(self, x: f64) -> Self {
        Self {
            x_max: Some(x),
            ..self
        }
    }

    /// With `lo ≤ x0 ≤ hi`.
    pub fn with_track(self, lo: f64, hi: f64) -> Self {
        self.with_x_min(lo).with_x_max(hi)
    }

    /// With `|θ_i| ≤ deg` degrees on the linear model, every link.
    pub fn with_theta_max_deg(self, deg: f64) -> Self {
        Self {
            theta_max_deg: Some(deg),
            ..self
        }
    }

    /// With `|F| ≤ f` (N) on the linear force model (T10.24).
    pub fn with_f_max(self, f: f64) -> Self {
        Self {
            f_max: Some(f),
            ..self
        }
    }

    /// `true` when no limit is set.
    pub fn is_empty(&self) -> bool {
        self.kinds().is_empty()
    }

    /// The kinds that are set, in [`LimitKind::ALL`] order.
    pub fn kinds(&self) -> Vec<LimitKind> {
        LimitKind::ALL
            .into_iter()
            .filter(|k| self.get(*k).is_some())
            .collect()
    }

    /// The value of one limit.
    pub fn get(&self, kind: LimitKind) -> Option<f64> {
        match kind {
            LimitKind::VMax => self.v_max,
            LimitKind::AMax => self.a_max,
            LimitKind::JMax => self.j_max,
            LimitKind::XMin => self.x_min,
            LimitKind::XMax => self.x_max,
            LimitKind::ThetaMax => self.theta_max_deg,
            LimitKind::FMax => self.f_max,
        }
    }

    /// These limits with only the kinds for which `keep` is true.
    pub fn only(&self, keep: impl Fn(LimitKind) -> bool) -> Self {
        let pick = |k: LimitKind| if keep(k) { self.get(k) } else { None };
        Self {
            v_max: pick(LimitKind::VMax),
            a_max: pick(LimitKind::AMax),
            j_max: pick(LimitKind::JMax),
            x_min: pick(LimitKind::XMin),
            x_max: pick(LimitKind::XMax),
            theta_max_deg: pick(LimitKind::ThetaMax),
            f_max: pick(LimitKind::FMax),
        }
    }

    /// The bound a symmetric limit imposes on its quantity's magnitude, in the quantity's
    /// units: the value itself for `v_max`, `a_max`, `j_max`, `f_max`, `sin θ_max` for θ-max (on each
    /// coordinate `q_i`, (T7.5)); the value for a track limit.
    pub fn bound(&self, kind: LimitKind) -> f64 {
        let v = self.get(kind).unwrap_or(0.0);
        if kind == LimitKind::ThetaMax {
            v.to_radians().sin()
        } else {
            v
        }
    }

    /// A scale for track limits: the largest of |d|, |x_min|, |x_max| (1 m when all vanish).
    pub(crate) fn position_scale(&self, d: f64) -> f64 {
        let s = [Some(d), self.x_min, self.x_max]
            .into_iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if s > 0.0 {
            s
        } else {
            1.0
        }
    }

    /// Checks every limit is in its domain.
    pub fn validate(&self) -> Result<(), OptimError> {
        let bad = |name, value, reason: &str| Err(OptimError::invalid(name, value, reason));
        for (kind, v) in [
            (LimitKind::VMax, self.v_max),
            (LimitKind::AMax, self.a_max),
            (LimitKind::JMax, self.j_max),
            (LimitKind::FMax, self.f_max),
        ] {
            if let Some(v) = v {
                if !v.is_finite() || v <= 0.0 {
                    return bad(kind.as_str(), v, "must be a finite positive number");
                }
            }
        }
        for (kind, v) in [(LimitKind::XMin, self.x_min), (LimitKind::XMax, self.x_max)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return bad(kind.as_str(), v, "must be a finite number");
                }
            }
        }
        if let (Some(lo), Some(hi)) = (self.x_min, self.x_max) {
            if lo >= hi {
                return bad("x_min", lo, "must be below x_max");
            }
        }
        if let Some(t) = self.theta_max_deg {
            if !t.is_finite() || t <= 0.0 || t >= 90.0 {
                return bad(
                    "theta_max",
                    t,
                    "must be an angle in degrees strictly between 0 and 90",
                );
            }
        }
        Ok(())
    }
}
