//! Monte Carlo trials of the three controllers (`docs/theory.md` §9.5): N runs, each
//! with its own errors drawn from stated distributions — a common relative length error of
//! the true plant, initial angles, sensor noise — run in parallel with rayon, summarised per
//! controller by the success rate and the p50/p95/worst of every figure.
//!
//! A run succeeds when the plant did not fall, Θ after the settle is below the threshold and
//! the cart stayed on the track; the drive's limits act in the run itself (the drive clips
//! the command), so a run that needed more than the drive gives shows it there.
//!
//! Reproducible bit for bit on any number of threads: run `i` draws its errors from a PCG
//! stream seeded by `(seed, i)` alone, and the runs are collected in index order.

use std::sync::atomic::{AtomicUsize, Ordering};

use rand_core::SeedableRng;
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sta_core::Plant;

use crate::error::{non_negative, positive, TrackError};
use crate::report::{Comparison, TrackReport, Tracking};
use crate::sim::{gaussian, Trial};

/// Largest relative length error spread accepted (`--l-error-std`): at 0.5 a draw of
/// `1 + ε` below 0 is a 2σ event, so larger spreads would be mostly clamped draws.
pub const MAX_L_ERROR_STD: f64 = 0.5;

/// Most controller samples of a whole study, runs × `rate × (tf + settle)`: its work is
/// linear in them.
pub const MAX_TOTAL_CONTROL_STEPS: f64 = 2e7;

/// A study's own settings under their command-line names (in `params` of
/// `sta track --runs N --format json`, beside the trial's and the design's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloParams {
    /// `--runs`.
    pub runs: usize,
    /// `--l-error-std`.
    pub l_error_std: f64,
    /// `--theta0-std-deg`, deg.
    pub theta0_std_deg: f64,
    /// `--success-deg`, deg.
    pub success_deg: f64,
}

/// The errors drawn for one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Draw {
    /// The run's index.
    pub index: usize,
    /// The seed of the run's own stream.
    pub seed: u64,
    /// Every length of the true plant is this factor times the base plant's (1 without a
    /// length error; kept at least 0.1).
    pub length_factor: f64,
    /// The initial angle of each link, rad (the trial's plus the drawn error).
    pub theta0: Vec<f64>,
}

/// The distributions the errors are drawn from (all Gaussian, zero mean).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Uncertainty {
    /// Standard deviation of the relative length error: every length of the true plant is
    /// multiplied by `1 + ε` (default 0; `--l-error-std`; below [`MAX_L_ERROR_STD`]). Needs
    /// [`Plant::with_length_factor`]. The factor is kept above 0.1.
    pub l_error_std: f64,
    /// Standard deviation of each link's initial angle, deg, added to the trial's own
    /// (default 0; `--theta0-std-deg`).
    pub theta0_std_deg: f64,
}

/// A Monte Carlo study: how many runs, the seed, the error distributions and the success
/// threshold.
///
/// ```
/// use std::sync::Arc;
/// use sta_core::{bases, LinearDesign, Move, Pendulum};
/// use sta_track::{MonteCarlo, Tracking, Trial, TvlqrSettings};
/// let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, bases::from_name("poly7")?).solve()?;
/// let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default())?;
/// let mc = MonteCarlo::default().runs(8).seed(1).l_error_std(0.05).theta0_std_deg(0.5);
/// let trial = Trial::default().rate_hz(100.0).noise_deg(0.01);
/// let report = mc.run(&tracking, &Pendulum::new(10.0)?, &trial)?;
/// assert_eq!(report.runs, 8);
/// assert!(report.success_rate.tracked >= report.success_rate.open_loop);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarlo {
    runs: usize,
    seed: u64,
    uncertainty: Uncertainty,
    success_deg: f64,
    x_min: Option<f64>,
    x_max: Option<f64>,
}

impl Default for MonteCarlo {
    /// 100 runs, seed 0, no drawn errors, success below 1°, no track limits.
    fn default() -> Self {
        Self {
            runs: 100,
            seed: 0,
            uncertainty: Uncertainty::default(),
            success_deg: 1.0,
            x_min: None,
            x_max: None,
        }
    }
}

/// p50, p95 and max of one figure over the runs (nearest rank). A run where the figure is
/// undefined (fell, or beyond Θ's range) counts as worse than every defined value; a quantile
/// that lands on one is `None`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quantiles {
    /// Median.
    pub p50: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

impl Quantiles {
    /// The quantiles of `values` (`None` = undefined, ranked last).
    pub fn of(values: &[Option<f64>]) -> Self {
        let mut v: Vec<f64> = values
            .iter()
            .map(|x| x.filter(|x| x.is_finite()).unwrap_or(f64::INFINITY))
            .collect();
        v.sort_by(f64::total_cmp);
        let pick = |p: f64| -> Option<f64> {
            if v.is_empty() {
                return None;
            }
            let rank = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len());
            Some(v[rank - 1]).filter(|x| x.is_finite())
        };
        Self {
            p50: pick(0.5),
            p95: pick(0.95),
            max: pick(1.0),
        }
    }
}

impl Quantiles {
    /// The quantiles of `values` where the least is the worst (a cart's least position: its
    /// excursion behind the start): `max` is the least value, `p95` the value that 95 % of the
    /// runs stay above.
    pub fn of_least(values: &[Option<f64>]) -> Self {
        let negated: Vec<Option<f64>> = values.iter().map(|v| v.map(|x| -x)).collect();
        let q = Self::of(&negated);
        let back = |v: Option<f64>| v.map(|x| -x);
        Self {
            p50: back(q.p50),
            p95: back(q.p95),
            max: back(q.max),
        }
    }
}

/// The quantiles of every figure of a [`TrackReport`], under the same names, each ranked by
/// how bad it is: the largest values worst, except `cart_min_m`, whose least value is the worst
/// excursion (its `max` is the least position any run reached).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FigureQuantiles {
    /// Θ at tf, deg.
    pub fictitious_angle_deg: Quantiles,
    /// Θ after the settle phase, deg.
    pub fictitious_angle_settled_deg: Quantiles,
    /// Time of the fall, s (runs that did not fall rank last).
    pub fell_at_s: Quantiles,
    /// Final cart error, m.
    pub cart_final_error_m: Quantiles,
    /// Peak commanded |u|, m/s².
    pub peak_acceleration_m_s2: Quantiles,
    /// Peak applied |x0''|, m/s².
    pub peak_applied_acceleration_m_s2: Quantiles,
    /// Peak |x0'|, m/s.
    pub peak_speed_m_s: Quantiles,
    /// Least cart position, m, ranked from the largest down (`max`: the least of all runs).
    pub cart_min_m: Quantiles,
    /// Largest cart position, m.
    pub cart_max_m: Quantiles,
    /// Peak |θ_i|, deg.
    pub max_abs_theta_deg: Quantiles,
    /// Fraction of the time saturated.
    pub saturated_fraction: Quantiles,
}

impl FigureQuantiles {
    fn of(reports: &[&TrackReport]) -> Self {
        let q = |f: &dyn Fn(&TrackReport) -> Option<f64>| {
            Quantiles::of(&reports.iter().map(|r| f(r)).collect::<Vec<_>>())
        };
        Self {
            fictitious_angle_deg: q(&|r| r.fictitious_angle_deg),
            fictitious_angle_settled_deg: q(&|r| r.fictitious_angle_settled_deg),
            // runs that did not fall have no fall time: ranked last
            fell_at_s: q(&|r| r.fell_at_s),
            cart_final_error_m: q(&|r| Some(r.cart_final_error_m)),
            peak_acceleration_m_s2: q(&|r| Some(r.peak_acceleration_m_s2)),
            peak_applied_acceleration_m_s2: q(&|r| Some(r.peak_applied_acceleration_m_s2)),
            peak_speed_m_s: q(&|r| Some(r.peak_speed_m_s)),
            cart_min_m: Quantiles::of_least(
                &reports
                    .iter()
                    .map(|r| Some(r.cart_min_m))
                    .collect::<Vec<_>>(),
            ),
            cart_max_m: q(&|r| Some(r.cart_max_m)),
            max_abs_theta_deg: q(&|r| Some(r.max_abs_theta_deg)),
            saturated_fraction: q(&|r| Some(r.saturated_fraction)),
        }
    }
}

/// One value per controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerController<T> {
    /// The design alone.
    pub open_loop: T,
    /// Feedforward + TVLQR.
    pub tracked: T,
    /// LQR only.
    pub lqr_only: T,
    /// Re-planning, when it was run (`--controller replan`); absent when it was not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replan: Option<T>,
    /// Feedforward + TVLQR on the observer's estimate, when the study measures only the
    /// angles (not serialised otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observed: Option<T>,
}

impl<T: Copy> PerController<T> {
    /// The values with their controllers' names ([`Comparison::reports`]'s order).
    pub fn named(&self) -> Vec<(&'static str, T)> {
        let mut all = vec![
            (Comparison::CONTROLLERS[0], self.open_loop),
            (Comparison::CONTROLLERS[1], self.tracked),
            (Comparison::CONTROLLERS[2], self.lqr_only),
        ];
        all.extend(self.replan.map(|r| (Comparison::REPLAN, r)));
        all.extend(self.observed.map(|o| (Comparison::OBSERVED, o)));
        all
    }
}

/// The summary of one controller over the runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerStats {
    /// Fraction of runs that did not fall, ended with Θ settled below the threshold and kept
    /// the cart on the track.
    pub success_rate: f64,
    /// Fraction of runs that fell.
    pub fell_rate: f64,
    /// Fraction of runs whose cart left the track `[x_min, x_max]`.
    pub off_track_rate: f64,
    /// Fraction of runs in which the drive saturated (clipped the command) at some time.
    pub saturated_rate: f64,
    /// The figures' quantiles.
    pub quantiles: FigureQuantiles,
}

/// The outcome of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloReport {
    /// Number of runs.
    pub runs: usize,
    /// The seed.
    pub seed: u64,
    /// The distributions drawn from.
    pub uncertainty: Uncertainty,
    /// The success threshold on the settled Θ, deg.
    pub success_deg: f64,
    /// The track's lower end, m (`None`: no limit).
    pub x_min: Option<f64>,
    /// The track's upper end, m (`None`: no limit).
    pub x_max: Option<f64>,
    /// Success rate per controller.
    pub success_rate: PerController<f64>,
    /// Fall rate per controller.
    pub fell_rate: PerController<f64>,
    /// Rate of runs off the track per controller.
    pub off_track_rate: PerController<f64>,
    /// Rate of runs with the drive saturated per controller.
    pub saturated_rate: PerController<f64>,
    /// Quantiles of every figure per controller.
    pub quantiles: PerController<FigureQuantiles>,
}

/// SplitMix64's finaliser: a well-mixed 64-bit function of its input.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl MonteCarlo {
    /// Number of runs (default 100; `--runs`).
    pub fn runs(mut self, runs: usize) -> Self {
        self.runs = runs;
        self
    }

    /// Seed of every draw (default 0; `--seed`).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Standard deviation of the relative length error (default 0; `--l-error-std`).
    pub fn l_error_std(mut self, std: f64) -> Self {
        self.uncertainty.l_error_std = std;
        self
    }

    /// Standard deviation of each initial angle, deg (default 0; `--theta0-std-deg`).
    pub fn theta0_std_deg(mut self, std: f64) -> Self {
        self.uncertainty.theta0_std_deg = std;
        self
    }

    /// Success threshold on the settled Θ, deg (default 1; `--success-deg`).
    pub fn success_deg(mut self, deg: f64) -> Self {
        self.success_deg = deg;
        self
    }

    /// The track: a run whose cart goes below `x_min` or above `x_max` (m) fails (default: no
    /// limits; `--x-min`, `--x-max`).
    pub fn track(mut self, x_min: Option<f64>, x_max: Option<f64>) -> Self {
        self.x_min = x_min;
        self.x_max = x_max;
        self
    }

    /// The study's settings as `params` reports them.
    pub fn params(&self) -> MonteCarloParams {
        MonteCarloParams {
            runs: self.runs,
            l_error_std: self.uncertainty.l_error_std,
            theta0_std_deg: self.uncertainty.theta0_std_deg,
            success_deg: self.success_deg,
        }
    }

    /// The error distributions.
    pub fn uncertainty(&self) -> Uncertainty {
        self.uncertainty
    }

    /// Whether a run's cart stayed within the track (to 1e-9 m of its ends, the rounding of a
    /// design that touches them).
    pub fn on_track(&self, r: &TrackReport) -> bool {
        let slack = |x: f64| 1e-9 * x.abs().max(1.0);
        self.x_min.is_none_or(|lo| r.cart_min_m >= lo - slack(lo))
            && self.x_max.is_none_or(|hi| r.cart_max_m <= hi + slack(hi))
    }

    /// Whether a run succeeded: did not fall, Θ settled below the threshold, on the track.
    pub fn succeeded(&self, r: &TrackReport) -> bool {
        !r.fell
            && r.fictitious_angle_settled_deg
                .is_some_and(|t| t < self.success_deg)
            && self.on_track(r)
    }

    /// The errors drawn for run `index` of a plant with `n` coordinates, on top of `trial`'s.
    pub fn drawn(&self, n: usize, trial: &Trial, index: usize) -> Draw {
        let seed = self.run_seed(index);
        let mut rng = Pcg64::seed_from_u64(seed);
        let epsilon = gaussian(&mut rng) * self.uncertainty.l_error_std;
        let mut theta0 = trial.theta0_value().to_vec();
        theta0.resize(n, 0.0);
        for t in &mut theta0 {
            *t += gaussian(&mut rng) * self.uncertainty.theta0_std_deg.to_radians();
        }
        Draw {
            index,
            seed,
            length_factor: if self.uncertainty.l_error_std > 0.0 {
                (1.0 + epsilon).max(0.1)
            } else {
                1.0
            },
            theta0,
        }
    }

    /// The seed of run `index`'s own stream (errors and noise): a function of `(seed, index)`.
    pub fn run_seed(&self, index: usize) -> u64 {
        mix(mix(self.seed) ^ mix(index as u64 ^ 0xA5A5_5A5A_0F0F_F0F0))
    }

    /// The true plant (`None`: the base plant itself, when no length error is drawn) and the
    /// trial of run `index`.
    pub fn draw(
        &self,
        base_plant: &(impl Plant + ?Sized),
        trial: &Trial,
        index: usize,
    ) -> Result<(Option<std::sync::Arc<dyn Plant>>, Trial), TrackError> {
        let draw = self.drawn(base_plant.coordinates(), trial, index);
        let plant = if self.uncertainty.l_error_std > 0.0 {
            Some(base_plant.with_length_factor(draw.length_factor).ok_or(
                TrackError::Unsupported("a length error (with_length_factor)"),
            )?)
        } else {
            None
        };
        let trial = trial
            .clone()
            .theta0(draw.theta0)
            .seed(mix(draw.seed ^ 0x5EED));
        Ok((plant, trial))
    }

    fn check(&self) -> Result<(), TrackError> {
        if self.runs == 0 {
            return Err(TrackError::InvalidInput {
                name: "runs",
                value: 0.0,
                reason: "at least one run",
            });
        }
        non_negative("l_error_std", self.uncertainty.l_error_std)?;
        if self.uncertainty.l_error_std >= MAX_L_ERROR_STD {
            return Err(TrackError::InvalidInput {
                name: "l_error_std",
                value: self.uncertainty.l_error_std,
                reason: "a relative spread of 50 % or more is not a length error (below 0.5)",
            });
        }
        for (name, v) in [("x_min", self.x_min), ("x_max", self.x_max)] {
            if v.is_some_and(|x| !x.is_finite()) {
                return Err(TrackError::InvalidInput {
                    name,
                    value: v.unwrap_or(f64::NAN),
                    reason: "must be finite",
                });
            }
        }
        non_negative("theta0_std_deg", self.uncertainty.theta0_std_deg)?;
        positive("success_deg", self.success_deg)?;
        Ok(())
    }

    /// Every run's comparison, in index order, in parallel on the current rayon pool;
    /// `progress(done, total)` is called after each run (from any thread).
    pub fn comparisons(
        &self,
        tracking: &Tracking,
        base_plant: &(impl Plant + ?Sized),
        trial: &Trial,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Vec<Comparison>, TrackError> {
        self.check()?;
        trial.check(base_plant, tracking.design().duration())?;
        let tf = tracking.design().duration();
        let mut steps = trial.control_steps(tf);
        if tracking.replanner().is_some() && trial.rate_value().is_none() {
            // the re-planner samples at its own rate when the trial has none
            steps = crate::options::DEFAULT_SAMPLED_RATE_HZ * (tf + trial.settle_value());
        }
        if steps * self.runs as f64 > MAX_TOTAL_CONTROL_STEPS {
            return Err(TrackError::InvalidInput {
                name: "runs",
                value: self.runs as f64,
                reason: "runs × rate × (tf + settle) exceeds 20000000 controller samples",
            });
        }
        let done = AtomicUsize::new(0);
        (0..self.runs)
            .into_par_iter()
            .map(|i| {
                let (plant, trial) = self.draw(base_plant, trial, i)?;
                let c = match &plant {
                    Some(p) => tracking.compare(&**p, &trial),
                    None => tracking.compare(base_plant, &trial),
                };
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, self.runs);
                c
            })
            .collect()
    }

    /// The summary of `comparisons` (one per run).
    pub fn summarise(&self, comparisons: &[Comparison]) -> MonteCarloReport {
        let count = comparisons.len().max(1) as f64;
        let per = |f: &dyn Fn(&Comparison) -> &TrackReport| {
            let reports: Vec<&TrackReport> = comparisons.iter().map(f).collect();
            self.stats(&reports, count)
        };
        let open = per(&|c| &c.open_loop);
        let tracked = per(&|c| &c.tracked);
        let lqr = per(&|c| &c.lqr_only);
        // an optional run is summarised when every comparison has it
        let optional = |f: &dyn Fn(&Comparison) -> Option<&TrackReport>| {
            let reports: Option<Vec<&TrackReport>> = comparisons.iter().map(f).collect();
            reports
                .filter(|r| !r.is_empty())
                .map(|r| self.stats(&r, count))
        };
        let replan = optional(&|c| c.replan.as_ref());
        let observed = optional(&|c| c.observed.as_ref());
        let each = |f: &dyn Fn(&ControllerStats) -> f64| PerController {
            open_loop: f(&open),
            tracked: f(&tracked),
            lqr_only: f(&lqr),
            replan: replan.as_ref().map(f),
            observed: observed.as_ref().map(f),
        };
        MonteCarloReport {
            runs: comparisons.len(),
            seed: self.seed,
            uncertainty: self.uncertainty,
            success_deg: self.success_deg,
            x_min: self.x_min,
            x_max: self.x_max,
            off_track_rate: each(&|s| s.off_track_rate),
            saturated_rate: each(&|s| s.saturated_rate),
            success_rate: each(&|s| s.success_rate),
            fell_rate: each(&|s| s.fell_rate),
            quantiles: PerController {
                open_loop: open.quantiles,
                tracked: tracked.quantiles,
                lqr_only: lqr.quantiles,
                replan: replan.map(|r| r.quantiles),
                observed: observed.map(|o| o.quantiles),
            },
        }
    }

    fn stats(&self, reports: &[&TrackReport], count: f64) -> ControllerStats {
        let rate = |f: &dyn Fn(&TrackReport) -> bool| {
            reports.iter().filter(|r| f(r)).count() as f64 / count
        };
        ControllerStats {
            success_rate: rate(&|r| self.succeeded(r)),
            fell_rate: rate(&|r| r.fell),
            off_track_rate: rate(&|r| !self.on_track(r)),
            saturated_rate: rate(&|r| r.saturated_fraction > 0.0),
            quantiles: FigureQuantiles::of(reports),
        }
    }

    /// Runs the study (no progress reports).
    pub fn run(
        &self,
        tracking: &Tracking,
        base_plant: &(impl Plant + ?Sized),
        trial: &Trial,
    ) -> Result<MonteCarloReport, TrackError> {
        self.run_with_progress(tracking, base_plant, trial, &|_, _| {})
    }

    /// Runs the study, calling `progress(done, total)` after each run.
    pub fn run_with_progress(
        &self,
        tracking: &Tracking,
        base_plant: &(impl Plant + ?Sized),
        trial: &Trial,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<MonteCarloReport, TrackError> {
        let c = self.comparisons(tracking, base_plant, trial, progress)?;
        Ok(self.summarise(&c))
    }
}
