//! An exact-model design's motion: the designed angle θ(τ) and the cart trajectory read off
//! the exact equation (`docs/theory.md` (T5.1)), behind [`CartMotion`].
//!
//! `x0'' = (σ g sin θ − l θ'')/cos θ` is evaluated from θ and θ'' at each call — the simulator's
//! hot path: Horner's rule on θ's monomials when the ansatz has a faithful monomial form,
//! otherwise the ansatz itself (on a stack buffer), no allocation either way. The velocity and
//! position are the first and second integrals of `x0''` from 0, computed once, when the
//! protocol is built: x0'' is interpolated by a Chebyshev series on each of a few equal panels
//! of τ (as many as it takes for every panel's series to converge to round-off at one short
//! size, so that a sample costs a short sum and the build one small transform per panel), and the
//! series' exact integrals, with the velocity and position carried from panel to panel, give
//! x0'(τ) and x0(τ) by one Clenshaw sum each (`docs/theory.md` (T12.7)), so
//! that a sample costs the same at any t instead of a quadrature from 0. [`CartMotion::reference`] returns the designed θ, θ', θ'', so that the
//! deviation integrator (T6.1) integrates only the (zero, for a matching plant) departure
//! from it.

use std::sync::{Arc, OnceLock};

use nalgebra::{DMatrix, DVector};
use serde::{Serialize, Serializer};
use sta_core::chebyshev::{Chebyshev, LobattoRule, SeriesPair};
use sta_core::quadrature::MAX_NODES;
use sta_core::{Ansatz, CartMotion, CartState, ConditionResidual, Move, Pendulum, Plant};

use crate::conditions::Problem;

/// How an exact design was found.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct ExactReport {
    /// Newton iterations, summed over every continuation step and the optimisation.
    pub newton_iterations: usize,
    /// Successful continuation steps in `d` (1 when Newton converged at once).
    pub continuation_steps: usize,
    /// Continuation steps that failed and were retried with a smaller increment.
    pub failed_continuation_steps: usize,
    /// Every condition with its residual: the linear end conditions on θ (rad), then
    /// `cart_velocity(tf)` (m/s), `cart_position(tf)` (m) and, robust, `dtheta(tf)/dl` (rad/m)
    /// and `dtheta'(tf)/dl` (rad/(m s)).
    pub conditions: Vec<ConditionResidual>,
    /// Linear conditions the ansatz meets by itself.
    pub identically_met: Vec<String>,
    /// Conditions of the ansatz's own family left out to make room for the nonlinear ones.
    pub dropped_conditions: Vec<String>,
    /// Free coefficients after the linear conditions.
    pub free_coefficients: usize,
    /// Gauss–Legendre nodes of the rule the report's residuals come from: a plain design's
    /// solve (its check is the cart's panels, whose residuals the report shows), a robust
    /// design's check, twice the solve's nodes.
    pub quadrature_nodes: usize,
    /// max |θ| over a fine grid, degrees.
    pub max_theta_deg: f64,
    /// Objective that fixed the spare freedom, if there was any.
    pub objective: Option<String>,
    /// Its value (m²/s³ for the acceleration energy).
    pub objective_value: Option<f64>,
}

impl ExactReport {
    /// The residual of the condition called `name`, if there is one.
    pub fn residual(&self, name: &str) -> Option<f64> {
        self.conditions
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.residual)
    }
}

/// Fewest nodes of a plain design's [`ExactProtocol::length_sensitivity`]: its own rule is
/// sized for the cart's conditions, and the sensitivity's solve (T5.4) on the nodes needs more
/// to resolve e^{ω tf τ} for the larger ω tf (a robust design's check rule already does).
const SENSITIVITY_NODES: usize = 192;

/// Most panels [`ExactProtocol`]'s cart integrals may use.
const MAX_PANELS: usize = 64;

/// Coefficients of a panel's position series short enough that more panels would not pay.
const SHORT_SERIES: usize = 24;

/// Lobatto intervals of a panel's interpolation of x0'': a series converged at this size has
/// at most `SHORT_SERIES − 2` coefficients, so its position series is short.
const PANEL_DEGREE: usize = SHORT_SERIES - 3;

/// A tail of a panel's series (its last four coefficients) at most this fraction of the
/// largest coefficient seen so far counts as converged; so does one within the rounding of
/// x0'' itself on the panel ([`ExactProtocol::accel_rounding`]).
const CONVERGED: f64 = 1e-14;

/// The one interpolation rule of every panel, its points' cosines and transform made once.
fn panel_rule() -> &'static LobattoRule {
    static RULE: OnceLock<LobattoRule> = OnceLock::new();
    RULE.get_or_init(|| LobattoRule::new(PANEL_DEGREE))
}

/// One panel `[s0, s0 + h]` of τ of the cart's integrals: x0'(τ) and x0(τ) for
/// `τ = s0 + h u`, `u ∈ [0, 1]`, as `v0 + vel(u)` (m/s) and `x0 + v0 tf h u + pos(u)` (m).
#[derive(Debug, Clone)]
struct CartPanel {
    /// x0' at the panel's start, m/s.
    v0: f64,
    /// x0 at the panel's start, m.
    x0: f64,
    /// `vel(u) = tf h ∫₀^u x0''` (m/s) and `pos(u) = tf h ∫₀^u vel` (m), evaluated together.
    series: SeriesPair,
}

/// A cart motion designed on the exact model: θ = Σ c_k φ_k(τ) in radians.
#[derive(Clone)]
pub struct ExactProtocol {
    pendulum: Pendulum,
    mv: Move,
    ansatz: Arc<dyn Ansatz>,
    coefficients: Vec<f64>,
    /// θ, θ_τ, θ_ττ, θ_τττ in powers of τ, when available.
    monomials: Option<[Vec<f64>; 4]>,
    /// The same four, interleaved and padded with zeros at the top to θ's length: a cart
    /// sample needs all four, and one Horner pass over the four lanes gives each bit for bit
    /// (the padding's leading zeros leave every accumulator at +0 until its own coefficients).
    lanes: Vec<[f64; 4]>,
    robust: bool,
    report: ExactReport,
    final_position: f64,
    /// The cart's integrals on equal panels of τ: as many as it takes for the Chebyshev
    /// series of x0'' on every panel to converge (a steep θ near the fall limit needs more
    /// than one series can resolve, and a design that misses d by an integration error would
    /// report a position its own conditions do not see).
    panels: Vec<CartPanel>,
    /// max |x0''| over the points the panels were interpolated at, m/s², when they were made
    /// at the short size: the end conditions' acceleration scale, free from the build.
    accel_peak: Option<f64>,
}

impl std::fmt::Debug for ExactProtocol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactProtocol")
            .field("ansatz", &self.ansatz.name())
            .field("robust", &self.robust)
            .field("pendulum", &self.pendulum)
            .field("move", &self.mv)
            .field("coefficients", &self.coefficients)
            .finish()
    }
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

impl ExactProtocol {
    pub(crate) fn new(
        pendulum: Pendulum,
        mv: Move,
        ansatz: Arc<dyn Ansatz>,
        coefficients: Vec<f64>,
        robust: bool,
        report: ExactReport,
    ) -> Self {
        let monomials = ansatz.monomial_coefficients(&coefficients).map(|p0| {
            let p1 = derivative(&p0);
            let p2 = derivative(&p1);
            let p3 = derivative(&p2);
            [p0, p1, p2, p3]
        });
        let lanes = monomials.as_ref().map_or_else(Vec::new, |m| {
            (0..m[0].len())
                .map(|k| std::array::from_fn(|j| m[j].get(k).copied().unwrap_or(0.0)))
                .collect()
        });
        let mut p = Self {
            pendulum,
            mv,
            ansatz,
            coefficients,
            monomials,
            lanes,
            robust,
            report,
            final_position: 0.0,
            panels: Vec::new(),
            accel_peak: None,
        };
        // panels are doubled until every panel's series converges at the one short size: a
        // sample's cost is its series' length (the report's 4001 samples and the simulator's
        // steps), and building a count costs one interpolation per panel, cut short at the
        // first panel that does not converge
        let mut count = 1;
        p.panels = loop {
            if let Some((panels, peak)) = p.short_panels(count) {
                p.accel_peak = Some(peak);
                break panels;
            }
            if count >= MAX_PANELS {
                // a θ so steep that the most panels do not resolve it at the short size:
                // longer series on them, the largest interpolation where even those do not
                // converge, and verify_end_conditions judges the result
                break p
                    .cart_panels(MAX_PANELS)
                    .unwrap_or_else(|| p.cart_panels_unchecked(MAX_PANELS));
            }
            count *= 2;
        };
        p.final_position = p.integrals(1.0)[1];
        p
    }

    /// The cart's integrals on `count` equal panels, each x0'' interpolated at the short size
    /// of [`panel_rule`], and max |x0''| over the points; `None` at the first panel whose
    /// series does not converge there.
    fn short_panels(&self, count: usize) -> Option<(Vec<CartPanel>, f64)> {
        let rule = panel_rule();
        let h = 1.0 / count as f64;
        let n = rule.points().len();
        let (mut vals, mut parts) = (vec![0.0; n], vec![(0.0, 0.0, 0.0); n]);
        // the tail is judged against the largest coefficient so far, not the panel's own:
        // near τ = 1 θ's monomials cancel, and x0'' there carries rounding of the move's own
        // scale, which no series of a small panel resolves and no integral would notice
        let mut scale = 0.0f64;
        let mut peak = 0.0f64;
        let mut series = Vec::with_capacity(count);
        for k in 0..count {
            let s0 = h * k as f64;
            for ((v, part), &u) in vals.iter_mut().zip(parts.iter_mut()).zip(rule.points()) {
                *part = self.accel_parts(s0 + h * u);
                *v = part.0;
                peak = peak.max(v.abs());
            }
            let accel = rule.series(&vals);
            let c = accel.coefficients();
            if c.iter().any(|v| !v.is_finite()) {
                return None;
            }
            scale = c.iter().fold(scale, |m, v| m.max(v.abs()));
            let tail = c[c.len() - 4..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // a tail at the values' own rounding is converged: past the middle of a steep
            // move the monomials' rounding alone stays above CONVERGED on every panel count,
            // and more panels only cost samples and builds (the bound is only worked out for
            // a tail that needs it)
            if tail > CONVERGED * scale {
                let rounding = rule
                    .points()
                    .iter()
                    .zip(&parts)
                    .map(|(&u, &part)| self.accel_rounding(s0 + h * u, part))
                    .fold(0.0f64, f64::max);
                if tail > rounding {
                    return None;
                }
            }
            series.push(accel.chopped(0.1 * CONVERGED * scale));
        }
        Some((self.integrate_panels(series), peak))
    }

    /// The cart's integrals on `count` equal panels, `None` when a panel's series of x0''
    /// does not converge.
    fn cart_panels(&self, count: usize) -> Option<Vec<CartPanel>> {
        self.build_panels(count, |f| Chebyshev::fit(f))
    }

    /// As [`Self::cart_panels`], taking the largest interpolation where a series does not
    /// converge.
    fn cart_panels_unchecked(&self, count: usize) -> Vec<CartPanel> {
        self.build_panels(count, |f| {
            Some(Chebyshev::fit(f).unwrap_or_else(|| Chebyshev::interpolate(f, 512)))
        })
        .unwrap_or_default()
    }

    fn build_panels(
        &self,
        count: usize,
        fit: impl Fn(&dyn Fn(f64) -> f64) -> Option<Chebyshev>,
    ) -> Option<Vec<CartPanel>> {
        let h = 1.0 / count as f64;
        let series = (0..count)
            .map(|k| {
                let s0 = h * k as f64;
                fit(&|u: f64| self.accel_tau(s0 + h * u))
            })
            .collect::<Option<Vec<_>>>()?;
        Some(self.integrate_panels(series))
    }

    /// The panels of the series of x0'' on equal panels of τ (in order): their exact
    /// integrals, with the velocity and position carried from panel to panel (T12.7).
    fn integrate_panels(&self, series: Vec<Chebyshev>) -> Vec<CartPanel> {
        let tf = self.mv.tf();
        let h = 1.0 / series.len().max(1) as f64;
        let (mut v0, mut x0) = (0.0, 0.0);
        let mut panels = Vec::with_capacity(series.len());
        for accel in series {
            let vel = accel.integral().scaled(tf * h);
            let pos = vel.integral().scaled(tf * h);
            let series = SeriesPair::new(&vel, &pos);
            let [dv, dx] = series.eval(1.0);
            panels.push(CartPanel { v0, x0, series });
            x0 += v0 * tf * h + dx;
            v0 += dv;
        }
        panels
    }

    /// The design model.
    pub fn pendulum(&self) -> &Pendulum {
        &self.pendulum
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The ansatz of θ.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// θ's coefficients in the ansatz's basis, rad.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// θ in powers of τ, rad (when the ansatz is polynomial).
    pub fn theta_monomials(&self) -> Option<&[f64]> {
        self.monomials.as_ref().map(|m| m[0].as_slice())
    }

    /// Whether the design is the robust one (T5.4).
    pub fn is_robust(&self) -> bool {
        self.robust
    }

    /// How the design was found.
    pub fn report(&self) -> &ExactReport {
        &self.report
    }

    /// `d^order θ/dτ^order` at τ ∈ [0, 1], rad.
    #[inline]
    pub fn theta(&self, tau: f64, order: usize) -> f64 {
        match &self.monomials {
            Some(m) if order < 4 => horner(&m[order], tau),
            _ => self.ansatz.eval(&self.coefficients, tau, order),
        }
    }

    /// `[θ, θ_τ, θ_ττ, θ_τττ]` at τ ∈ [0, 1], rad: one Horner pass over the interleaved
    /// monomials, each value bit for bit [`Self::theta`]'s.
    #[inline]
    fn theta_all(&self, tau: f64) -> [f64; 4] {
        if self.lanes.is_empty() {
            return std::array::from_fn(|order| self.theta(tau, order));
        }
        self.lanes.iter().rev().fold([0.0; 4], |acc, a| {
            [
                acc[0] * tau + a[0],
                acc[1] * tau + a[1],
                acc[2] * tau + a[2],
                acc[3] * tau + a[3],
            ]
        })
    }

    /// The residuals of the cart's end conditions (T5.2) on the stored panels, in the
    /// conditions' units: `[tf x0'(tf), x0(tf) − d]`, m. A plain design's quadrature check.
    pub(crate) fn end_residuals(&self) -> Vec<f64> {
        let [v, x] = self.integrals(1.0);
        vec![self.mv.tf() * v, x - self.mv.d()]
    }

    /// The end conditions' scales of [`sta_core::verify_end_conditions_at_scales`]: max |x0''|
    /// over the panels' points (else over 65 instants) and max |x0'| over 65 instants, each
    /// at least `|d|/tf²` and `|d|/tf` (m/s², m/s); the velocity from the panels alone, the
    /// cart's full state not needed.
    pub(crate) fn end_scales(&self) -> (f64, f64) {
        let (d, tf) = (self.mv.d().abs(), self.mv.tf());
        let accel = self.accel_peak.unwrap_or_else(|| {
            (1..64)
                .map(|i| self.accel_tau(i as f64 / 64.0).abs())
                .fold(0.0, f64::max)
        });
        let speed = (1..64)
            .map(|i| self.integrals(i as f64 / 64.0)[0].abs())
            .fold(d / tf, f64::max);
        (accel.max(d / (tf * tf)), speed)
    }

    /// Replaces the report (a design fills it in once its check has passed on these panels).
    pub(crate) fn set_report(&mut self, report: ExactReport) {
        self.report = report;
    }

    /// x0'' at τ ∈ [0, 1] from (T5.1), m/s².
    #[inline]
    fn accel_tau(&self, tau: f64) -> f64 {
        self.accel_parts(tau).0
    }

    /// `(x0'', sin θ, cos θ)` at τ ∈ [0, 1], (T5.1).
    #[inline]
    fn accel_parts(&self, tau: f64) -> (f64, f64, f64) {
        let tf = self.mv.tf();
        let th = self.theta(tau, 0);
        let th2 = self.theta(tau, 2) / (tf * tf);
        let (s, c) = th.sin_cos();
        let a = (self.pendulum.sigma() * self.pendulum.g() * s - self.pendulum.l() * th2) / c;
        (a, s, c)
    }

    /// A bound on the rounding error of [`Self::accel_tau`] at τ ∈ [0, 1], m/s², given its
    /// [`Self::accel_parts`] there: Horner's bound `2n ε Σ|p_k| τ^k` on θ and θ'' carried
    /// through (T5.1) to first order, plus a few ulps of the result; zero without monomials
    /// (the ansatz's own evaluation has no bound here, and its series must converge by
    /// [`CONVERGED`] alone).
    fn accel_rounding(&self, tau: f64, (a, s, c): (f64, f64, f64)) -> f64 {
        let Some(m) = &self.monomials else {
            return 0.0;
        };
        let tf = self.mv.tf();
        let (sg, l) = (self.pendulum.sigma() * self.pendulum.g(), self.pendulum.l());
        let size = |p: &[f64]| p.iter().rev().fold(0.0, |acc: f64, &a| acc * tau + a.abs());
        let ulps = 2.0 * m[0].len() as f64 * f64::EPSILON;
        let (d0, d2) = (ulps * size(&m[0]), ulps * size(&m[2]) / (tf * tf));
        // ∂x0''/∂θ = σ g + x0'' tan θ, ∂x0''/∂θ'' = −l / cos θ
        (sg.abs() + (a * s / c).abs()) * d0 + l * d2 / c.abs() + 4.0 * f64::EPSILON * a.abs()
    }

    /// `[x0'(τ), x0(τ)]` (m/s, m) from the panel that holds τ ∈ [0, 1].
    #[inline]
    fn integrals(&self, tau: f64) -> [f64; 2] {
        let count = self.panels.len();
        if count == 0 {
            return [0.0; 2];
        }
        let scaled = tau * count as f64;
        let k = (scaled.max(0.0) as usize).min(count - 1);
        let u = scaled - k as f64;
        let panel = &self.panels[k];
        let h = 1.0 / count as f64;
        let [dv, dx] = panel.series.eval(u);
        [
            panel.v0 + dv,
            panel.x0 + panel.v0 * self.mv.tf() * h * u + dx,
        ]
    }

    /// The cart's position, velocity and acceleration and the angle at `n ≥ 2` evenly spaced
    /// instants of `[0, tf]`.
    pub fn sample(&self, n: usize) -> Vec<ExactSample> {
        let n = n.max(2);
        let tf = self.mv.tf();
        (0..n)
            .map(|i| {
                let t = tf * i as f64 / (n - 1) as f64;
                let [theta, theta_dot, _] = self.designed_angle(t);
                ExactSample {
                    t,
                    cart: self.cart(t),
                    theta,
                    theta_dot,
                }
            })
            .collect()
    }

    /// The designed `[θ, θ', θ'']` at time `t` (rad, rad/s, rad/s²); zero outside `[0, tf]`.
    pub fn designed_angle(&self, t: f64) -> [f64; 3] {
        let tf = self.mv.tf();
        if t <= 0.0 || t >= tf {
            return [0.0; 3];
        }
        // one Horner pass over the interleaved monomials (the simulator's tracker asks for
        // the angle a few dozen times a step), each value bit for bit `theta`'s
        let [th, th1, th2, _] = self.theta_all(t / tf);
        [th, th1 / tf, th2 / (tf * tf)]
    }

    /// The first-order sensitivity of the final state to the plant length along this design,
    /// `[∂θ(tf)/∂l, ∂θ'(tf)/∂l]` in rad/m and rad/(m s), from (T5.4) on the report's
    /// `quadrature_nodes` (a plain design's: at least 192).
    pub fn length_sensitivity(&self) -> [f64; 2] {
        let ansatz = &self.ansatz;
        let n = ansatz.len();
        let p = self.pendulum();
        let tf = self.movement().tf();
        let q = self.report().quadrature_nodes;
        let nodes = if self.robust {
            q
        } else {
            q.max(SENSITIVITY_NODES)
        }
        .clamp(16, MAX_NODES);
        let problem = Problem::new(
            &**ansatz,
            &DVector::zeros(n),
            &DMatrix::identity(n, n),
            nodes,
            p.sigma(),
            p.g(),
            p.l(),
            tf,
            true,
        );
        match problem.eval(self.coefficients(), self.movement().d(), false) {
            Ok(e) => [e.r[2] / p.l(), e.r[3] / (p.l() * tf)],
            Err(_) => [f64::INFINITY; 2],
        }
    }
}

/// One sample of an exact protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExactSample {
    /// Time, s.
    pub t: f64,
    /// Cart state.
    #[serde(flatten)]
    pub cart: CartState,
    /// Designed θ(t), rad.
    pub theta: f64,
    /// Designed θ'(t), rad/s.
    pub theta_dot: f64,
}

impl CartMotion for ExactProtocol {
    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn cart(&self, t: f64) -> CartState {
        let tf = self.mv.tf();
        if t <= 0.0 {
            return CartState::default();
        }
        if t >= tf {
            return CartState {
                position: self.final_position,
                ..Default::default()
            };
        }
        let tau = t / tf;
        let [velocity, position] = self.integrals(tau);
        let (sg, l) = (self.pendulum.sigma() * self.pendulum.g(), self.pendulum.l());
        let [th, th1, th2, th3] = self.theta_all(tau);
        let (th1, th2, th3) = (th1 / tf, th2 / (tf * tf), th3 / (tf * tf * tf));
        let (s, c) = th.sin_cos();
        let a = (sg * s - l * th2) / c;
        // d/dt of (T5.1): (σ g θ' cos θ − l θ''')/cos θ + x0'' tan θ θ'
        let jerk = (sg * c * th1 - l * th3) / c + a * s / c * th1;
        CartState {
            position,
            velocity,
            acceleration: a,
            jerk,
        }
    }

    #[inline]
    fn acceleration(&self, t: f64) -> f64 {
        let tf = self.mv.tf();
        if t <= 0.0 || t >= tf {
            return 0.0;
        }
        self.accel_tau(t / tf)
    }

    #[inline]
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        out[0] = self.designed_angle(t);
    }

    /// The designed θ is the exact model's response to the cart motion read off (T5.1).
    fn reference_is_exact(&self) -> bool {
        true
    }

    fn plant(&self) -> &dyn Plant {
        &self.pendulum
    }

    fn label(&self) -> String {
        crate::name::design_name(&*self.ansatz, self.robust)
    }

    /// The peaks' true tops (the `figures` module): cheaper than thousands of samples, and never
    /// below them.
    fn cart_figures(&self) -> sta_core::CartFigures {
        self.true_figures()
    }
}

impl Serialize for ExactProtocol {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Record<'a> {
            design: &'static str,
            ansatz: String,
            robust: bool,
            system: &'static str,
            l: f64,
            g: f64,
            d: f64,
            tf: f64,
            basis_coefficients: &'a [f64],
            theta_monomials: Option<&'a [f64]>,
            newton_iterations: usize,
            continuation_steps: usize,
            report: &'a ExactReport,
        }
        Record {
            design: "exact",
            ansatz: self.ansatz.name(),
            robust: self.robust,
            system: self.pendulum.orientation().as_str(),
            l: self.pendulum.l(),
            g: self.pendulum.g(),
            d: self.mv.d(),
            tf: self.mv.tf(),
            basis_coefficients: &self.coefficients,
            theta_monomials: self.theta_monomials(),
            newton_iterations: self.report.newton_iterations,
            continuation_steps: self.report.continuation_steps,
            report: &self.report,
        }
        .serialize(serializer)
    }
}

mod figures;
#[cfg(test)]
mod tests;
