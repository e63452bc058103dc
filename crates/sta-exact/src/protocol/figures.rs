//! The cart's figures of an exact design (`docs/theory.md` §6) at their true extrema: the
//! peaks of |x0'|, |x0''|, |x0'''| and the cart's range, each the top of its hump found on the
//! motion itself, instead of the largest of thousands of samples.
//!
//! x0'' and x0''' come from θ by (T5.1) and its time derivative, x0' and x0 from the panels'
//! series (T12.7), so every value is as cheap as one cart sample; a coarse grid (a few dozen
//! instants per panel, the resolution the panels' series of x0'' need) separates the humps,
//! and each hump's top is refined by Brent's parabolic search, which needs no derivative of the
//! figure (the jerk's would need θ's fourth).

use sta_core::{CartFigures, CartMotion, CartState};

use super::ExactProtocol;

/// Intervals of the coarse grid per panel of the cart's integrals: a panel's series of x0''
/// converges at about 22 coefficients, so its figures have at most about that many humps.
const GRID_PER_PANEL: usize = 32;

/// Fewest intervals of the coarse grid.
const MIN_GRID: usize = 128;

/// A local maximum of the grid is refined only when it is at least this share of the grid's
/// largest: its top can rise above its samples by a small fraction of the hump's own size on
/// a grid that resolves it, and the noise of a figure at rest near the ends is not a hump.
const HUMP_SHARE: f64 = 0.5;

/// Relative tolerance on τ of the search for a hump's top: at the top the figure is flat, so
/// a step of √ε in τ moves it by about ε of its size.
const TOLERANCE: f64 = 1.5e-8;

/// How far inside `[0, 1]` the figures are taken, as `CartFigures::measure` does: the motion
/// is at rest by definition outside, and a jerk that steps at an end counts with its one-sided
/// value.
const INSIDE: f64 = 1e-12;

/// The figures' order in a sample: |x0'|, |x0''|, |x0'''|, −x0, x0.
const FIGURES: usize = 5;

fn figure_values(s: &CartState) -> [f64; FIGURES] {
    [
        s.velocity.abs(),
        s.acceleration.abs(),
        s.jerk.abs(),
        -s.position,
        s.position,
    ]
}

impl ExactProtocol {
    /// The cart's figures at their true extrema over `[0, tf]` (never below a grid sample); a
    /// figure that is not finite somewhere on the grid is reported as that value, so that a
    /// report refuses it instead of printing a peak that ignores it.
    pub(super) fn true_figures(&self) -> CartFigures {
        let tf = self.mv.tf();
        let at = |tau: f64| self.cart(tf * tau.clamp(INSIDE, 1.0 - INSIDE));
        let n = (GRID_PER_PANEL * self.panels.len()).max(MIN_GRID);
        let grid: Vec<[f64; FIGURES]> = (0..=n)
            .map(|i| figure_values(&at(i as f64 / n as f64)))
            .collect();
        let peaks: [f64; FIGURES] = std::array::from_fn(|k| {
            let column = |i: usize| grid[i][k];
            if let Some(bad) = (0..=n).map(column).find(|v| !v.is_finite()) {
                return bad;
            }
            let largest = (0..=n).map(column).fold(f64::NEG_INFINITY, f64::max);
            let mut best = largest;
            for i in 0..=n {
                let v = column(i);
                let left = i.checked_sub(1).map(column);
                let right = (i < n).then(|| column(i + 1));
                let is_hump = left.is_none_or(|l| v >= l) && right.is_none_or(|r| v >= r);
                if !is_hump || v < HUMP_SHARE * largest {
                    continue;
                }
                let lo = i.saturating_sub(1) as f64 / n as f64;
                let hi = (i + 1).min(n) as f64 / n as f64;
                let f = |tau: f64| self.figure_at(k, tau);
                best = best.max(hump_top(&f, lo, i as f64 / n as f64, v, hi));
            }
            best
        });
        CartFigures::from_peaks(peaks, &self.cart(tf))
    }

    /// Figure `k` of [`figure_values`] at τ, bit for bit the cart sample's, computing only
    /// what that figure needs: the speed and position from the panels alone, x0'' without its
    /// jerk.
    fn figure_at(&self, k: usize, tau: f64) -> f64 {
        let tf = self.mv.tf();
        // the instant and back, as a cart sample at t does
        let t = tf * tau.clamp(INSIDE, 1.0 - INSIDE);
        let tau = t / tf;
        match k {
            0 => self.integrals(tau)[0].abs(),
            1 => self.accel_tau(tau).abs(),
            3 => -self.integrals(tau)[1],
            4 => self.integrals(tau)[1],
            _ => figure_values(&self.cart(t))[k],
        }
    }
}

/// The largest value of `f` found on `[lo, hi]` by Brent's search for a maximum (of −f),
/// started at `x` where `f(x) = fx`; never below `fx`.
fn hump_top(f: &dyn Fn(f64) -> f64, lo: f64, x: f64, fx: f64, hi: f64) -> f64 {
    let tolerance = sta_core::brent::Tolerance {
        absolute: 0.0,
        relative: TOLERANCE,
    };
    let found = sta_core::brent::brent(lo, hi, (x, -fx), tolerance, |t| -f(t));
    (-found.f).max(fx)
}

#[cfg(test)]
mod tests {
    use super::hump_top;
    use crate::ExactDesign;
    use proptest::prelude::*;
    use sta_core::{CartFigures, CartMotion, Move, Pendulum};

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        /// Against a fine grid of the motion's own samples: every peak at or above the
        /// largest sample (to the samples' rounding: θ's monomials cancel near τ = 1), and
        /// above it by no more than the top of the parabola through that sample and its
        /// neighbours (the grid's own refinement) and that parabola's error.
        #[test]
        fn true_figures_bound_a_fine_grid(
            l in 0.3f64..20.0,
            d in 0.2f64..10.0,
            tf in 1.5f64..10.0,
            hanging in any::<bool>(),
        ) {
            let p = super::super::tests::random_move(l, d, tf, hanging);
            prop_assume!(p.is_ok());
            let p = p.unwrap();
            let got = p.cart_figures();
            let n = 20_000;
            let samples: Vec<_> = (0..=n)
                .map(|i| p.cart((tf * i as f64 / n as f64).clamp(tf * 1e-12, tf * (1.0 - 1e-12))))
                .collect();
            let largest = |f: &dyn Fn(&sta_core::CartState) -> f64| {
                samples.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
            };
            let refined = CartFigures::measure(&p, n + 1);
            let peaks = [
                ("velocity", got.peak_velocity, largest(&|s| s.velocity.abs()), refined.peak_velocity),
                ("acceleration", got.peak_acceleration, largest(&|s| s.acceleration.abs()), refined.peak_acceleration),
                ("jerk", got.peak_jerk, largest(&|s| s.jerk.abs()), refined.peak_jerk),
            ];
            for (name, got, sample, parabola) in peaks {
                prop_assert!(got >= sample * (1.0 - 1e-13), "{name}: {got} vs {sample}");
                prop_assert!(got <= parabola * (1.0 + 1e-8), "{name}: {got} vs {parabola}");
            }
            let range = [
                ("min x0", -got.min_position, largest(&|s| -s.position), -refined.min_position),
                ("max x0", got.max_position, largest(&|s| s.position), refined.max_position),
            ];
            for (name, got, sample, parabola) in range {
                prop_assert!(got >= sample - 1e-14 * d, "{name}: {got} vs {sample}");
                prop_assert!(got <= parabola + 1e-8 * d, "{name}: {got} vs {parabola}");
            }
            prop_assert_eq!(got.final_position, refined.final_position);
            prop_assert_eq!(got.final_velocity, refined.final_velocity);
        }
    }

    #[test]
    fn each_figure_alone_is_the_cart_samples() {
        for (l, d, tf) in [(10.0, 10.0, 6.0), (0.5, 1.0, 2.0)] {
            let p = ExactDesign::new(Pendulum::new(l).unwrap(), Move::new(d, tf).unwrap())
                .solve()
                .unwrap();
            for i in 0..=300 {
                let tau = i as f64 / 300.0;
                let whole = super::figure_values(&p.cart(tf * tau.clamp(1e-12, 1.0 - 1e-12)));
                for (k, v) in whole.iter().enumerate() {
                    assert_eq!(p.figure_at(k, tau).to_bits(), v.to_bits(), "{k} at {tau}");
                }
            }
        }
    }

    #[test]
    fn brent_finds_the_top_of_a_hump_off_its_start() {
        // a skewed hump whose top, at τ = 0.3 + atan(7)/7, is not its start
        let f = |t: f64| (7.0 * (t - 0.3)).sin() * (-(t - 0.3)).exp();
        let want_at = 0.3 + (1.0f64).atan2(1.0 / 7.0) / 7.0;
        let want = f(want_at);
        let got = hump_top(&f, 0.3, 0.45, f(0.45), 0.6);
        assert!((got - want).abs() <= 1e-14 * want, "{got} {want}");
        // a maximum at the bracket's end is approached, never passed
        let edge = hump_top(&|t: f64| t, 0.0, 0.5, 0.5, 1.0);
        assert!(edge <= 1.0 && edge > 1.0 - 1e-7, "{edge}");
    }
}
