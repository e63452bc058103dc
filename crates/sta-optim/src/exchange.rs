//! Limits and peaks checked on the finished motion, and the exchange rounds that refine the
//! constraint grid (`docs/theory.md` (T4.5)–(T4.6)).
//!
//! After each solve the protocol is sampled on the check grid ([`Samples`]). Check-grid
//! local maxima that break a limit join the constraint grid (an exchange method); where that
//! does not cure a violation, the limit is imposed tightened by the overshoot measured on the
//! check grid (a margin). For least peak acceleration the local maxima of |x0''| above the
//! LP's value join the grid until the true peak is within
//! [`OptimSettings::peak_tolerance`] of the LP's value (T4.5): the grid LP is a relaxation, so
//! its value is a lower bound of the true optimum in the basis and the true peak an upper
//! bound.

use crate::limits::{LimitKind, Limits};
use crate::measure::Samples;
use crate::problem::{Problem, Quantity, Refinement};
use crate::settings::OptimSettings;

/// One bounded quantity on the check grid, every limit written as `value ≤ bound`.
pub(crate) struct Series {
    pub kind: LimitKind,
    pub quantity: Quantity,
    pub values: Vec<f64>,
    pub bound: f64,
    /// The scale excesses are measured against (the bound, or the track's scale).
    pub scale: f64,
}

/// The worst check-grid violation of a limit.
pub(crate) struct Violation {
    pub kind: LimitKind,
    pub value: f64,
    pub bound: f64,
    /// τ of the violation.
    pub tau: f64,
}

/// The limits of one design, checked against samples of its motion.
pub(crate) struct LimitCheck<'a> {
    pub limits: &'a Limits,
    pub settings: &'a OptimSettings,
    /// The move's distance, m (for the track's scale).
    pub d: f64,
}

impl LimitCheck<'_> {
    /// Every limit's quantities on the check grid (θ-max: one series per coordinate).
    pub(crate) fn series(&self, samples: &Samples) -> Vec<Series> {
        let mut out = Vec::new();
        let scale = self.limits.position_scale(self.d);
        let abs = |v: &[f64]| v.iter().map(|x| x.abs()).collect::<Vec<_>>();
        for kind in self.limits.kinds() {
            let b = self.limits.bound(kind);
            for quantity in Quantity::of(kind, samples.coordinates.len()) {
                let (values, bound, scale) = match (kind, quantity) {
                    (LimitKind::XMax, _) => (samples.cart[0].clone(), b, scale),
                    (LimitKind::XMin, _) => {
                        (samples.cart[0].iter().map(|v| -v).collect(), -b, scale)
                    }
                    (_, Quantity::Cart(k)) => (abs(&samples.cart[k as usize]), b, b),
                    (_, Quantity::Coordinate(i)) => (abs(&samples.coordinates[i]), b, b),
                    (_, Quantity::Force) => (abs(&samples.force), b, b),
                };
                out.push(Series {
                    kind,
                    quantity,
                    values,
                    bound,
                    scale,
                });
            }
        }
        out
    }

    /// Kinds whose check-grid peaks satisfy `hit(peak, bound, scale)`, each once.
    fn kinds_where(
        &self,
        samples: &Samples,
        hit: impl Fn(f64, f64, f64) -> bool,
    ) -> Vec<LimitKind> {
        let mut out: Vec<LimitKind> = Vec::new();
        for s in self.series(samples) {
            let any = local_peaks(&s.values, &samples.taus)
                .iter()
                .any(|&(_, x)| hit(x, s.bound, s.scale));
            if any && !out.contains(&s.kind) {
                out.push(s.kind);
            }
        }
        out
    }

    /// Kinds broken on the check grid (beyond rounding).
    pub(crate) fn broken(&self, samples: &Samples) -> Vec<LimitKind> {
        self.kinds_where(samples, |x, b, s| x > b + 1e-12 * s)
    }

    /// Kinds at their bound (within 0.1 %) on the check grid.
    pub(crate) fn active(&self, samples: &Samples) -> Vec<LimitKind> {
        self.kinds_where(samples, |x, b, s| x >= b - 1e-3 * s)
    }

    /// The worst violation on the check grid, relative to each limit's scale.
    pub(crate) fn worst_violation(&self, samples: &Samples) -> Option<Violation> {
        let mut worst: Option<(Violation, f64)> = None;
        for s in self.series(samples) {
            for (tau, x) in local_peaks(&s.values, &samples.taus) {
                let excess = (x - s.bound) / s.scale;
                if excess > 1e-12 && worst.as_ref().is_none_or(|w| excess > w.1) {
                    let flip = if s.kind == LimitKind::XMin { -1.0 } else { 1.0 };
                    let v = Violation {
                        kind: s.kind,
                        value: flip * x,
                        bound: flip * s.bound,
                        tau,
                    };
                    worst = Some((v, excess));
                }
            }
        }
        worst.map(|w| w.0)
    }

    /// The room a track row has at `tau` (its margin shrinks towards the fixed ends), or the
    /// scale for other limits.
    fn room(&self, problem: &Problem<'_>, s: &Series, tau: f64) -> f64 {
        if matches!(s.kind, LimitKind::XMin | LimitKind::XMax) {
            // (rounding is allowed for, as in the final check: the ends are fixed)
            problem.position_room(tau, s.scale).max(1e-9 * s.scale)
        } else {
            s.scale
        }
    }

    /// Adds the check-grid local maxima that break a limit (beyond half the margin) to the
    /// constraint grid; returns how many were added.
    ///
    /// The margin is the one the problem imposes at that point: a fraction of the bound, and
    /// for a track limit a fraction of the room the position row has there. Where a point
    /// added earlier (within half a check-grid step) did not cure the violation — a limit
    /// active over an interval, bulging between grid points — that limit's margin grows to
    /// 1.5 times the bulge.
    pub(crate) fn exchange(
        &self,
        problem: &Problem<'_>,
        samples: &Samples,
        extra: &mut Refinement,
    ) -> usize {
        let step = 1.0 / (self.settings.fine_points() - 1) as f64;
        let mut added = 0;
        for s in self.series(samples) {
            let m = extra.margin(s.kind, self.settings.limit_margin);
            let (b, scale) = (s.bound, s.scale);
            let mut bulge: f64 = 0.0;
            for (t, x) in local_peaks(&s.values, &samples.taus) {
                // anything but a peak close to the bound is cleared without a row evaluation
                if x <= b - 0.5 * m * scale {
                    continue;
                }
                let room = self.room(problem, &s, t);
                if x <= b - 0.5 * m * room + 1e-12 * scale {
                    continue;
                }
                let list = extra.points.entry(s.quantity).or_default();
                if list.iter().any(|&u| (u - t).abs() < 0.5 * step) {
                    bulge = bulge.max((x - (b - m * room)) / room);
                }
                added += add_point(list, t, step);
            }
            if bulge > 0.0 {
                extra.margins.insert(s.kind, m.max(1.5 * bulge));
                added += 1;
            }
        }
        added
    }

    /// When the exchange rounds are spent and a limit is still broken on the check grid,
    /// tightens its margin by the measured overshoot (twice it, relative to the room the
    /// quantity has there), so that the next solve lands inside; returns whether any margin
    /// changed.
    pub(crate) fn tighten(
        &self,
        problem: &Problem<'_>,
        samples: &Samples,
        extra: &mut Refinement,
    ) -> bool {
        let mut changed = false;
        for s in self.series(samples) {
            let m = extra.margin(s.kind, self.settings.limit_margin);
            let mut need: f64 = 0.0;
            for (t, x) in local_peaks(&s.values, &samples.taus) {
                if x > s.bound + 1e-12 * s.scale {
                    let room = self.room(problem, &s, t);
                    need = need.max(m + 2.0 * (x - s.bound) / room);
                }
            }
            if need > m && need < 0.1 {
                extra.margins.insert(s.kind, need);
                changed = true;
            }
        }
        changed
    }
}

/// Least peak acceleration: adds to the grid the check-grid local maxima of |x0''| that lie
/// above `lp` (the LP's grid peak, m/s²) by more than `tolerance` relative, while the true
/// peak does; returns how many points were added (0: the true peak is within `tolerance` of
/// the LP's value).
pub(crate) fn peak_exchange(
    samples: &Samples,
    lp: f64,
    tolerance: f64,
    extra: &mut Refinement,
) -> usize {
    let abs: Vec<f64> = samples.cart[2].iter().map(|v| v.abs()).collect();
    let peaks = local_peaks(&abs, &samples.taus);
    let top = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
    if top <= lp * (1.0 + tolerance) {
        return 0;
    }
    let step = 1.0 / (samples.taus.len() - 1) as f64;
    let list = extra.points.entry(Quantity::Cart(2)).or_default();
    let mut added = 0;
    for (t, x) in peaks {
        if x > lp * (1.0 + 0.5 * tolerance) {
            added += add_point(list, t, step);
        }
    }
    added
}

/// Adds `t` and a half check-grid step either side (to pin a sharp peak at once) to `list`,
/// skipping points already there; returns how many were added.
fn add_point(list: &mut Vec<f64>, t: f64, step: f64) -> usize {
    let mut added = 0;
    for u in [t, t - 0.5 * step, t + 0.5 * step] {
        let u = u.clamp(0.0, 1.0);
        if !list.iter().any(|&w| (w - u).abs() < 1e-12) {
            list.push(u);
            added += 1;
        }
    }
    added
}

/// The local maxima of samples `v` at even `taus`, each refined by the parabola through it
/// and its neighbours: `(τ*, v*)` with `v*` never below the sample.
pub(crate) fn local_peaks(v: &[f64], taus: &[f64]) -> Vec<(f64, f64)> {
    let n = v.len();
    let mut out = Vec::new();
    for i in 0..n {
        let left = i == 0 || v[i] >= v[i - 1];
        let right = i + 1 == n || v[i] >= v[i + 1];
        if !(left && right) {
            continue;
        }
        if i == 0 || i + 1 == n {
            out.push((taus[i], v[i]));
            continue;
        }
        let (a, b, c) = (v[i - 1], v[i], v[i + 1]);
        let denom = a - 2.0 * b + c;
        if denom < 0.0 {
            let shift = 0.5 * (a - c) / denom; // in grid steps, within [−½, ½]
            let h = taus[i + 1] - taus[i];
            let peak = b - (a - c) * (a - c) / (8.0 * denom);
            out.push(((taus[i] + shift * h).clamp(0.0, 1.0), peak.max(b)));
        } else {
            out.push((taus[i], b));
        }
    }
    out
}
