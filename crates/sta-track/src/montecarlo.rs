//! Monte Carlo trials of the three controllers (`docs/theory.md` §9.5): N runs, each
//! with its own errors drawn from stated distributions — a common relative length error of
//! the true plant, initial angles, sensor noise — run in parallel with rayon, summarised per
//! controller by the success rate and the p50/p95/max of every figure.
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

/// The distributions the errors are drawn from (all Gaussian, zero mean).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Uncertainty {
    /// Standard deviation of the relative length error: every length of the true plant is
    /// multiplied by `1 + ε` (default 0; `--l-error-std`). Needs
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
}

impl Default for MonteCarlo {
    /// 100 runs, seed 0, no drawn errors, success below 1°.
    fn default() -> Self {
        Self {
            runs: 100,
            seed: 0,
            uncertainty: Uncertainty::default(),
            success_deg: 1.0,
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

/// The quantiles of every figure of a [`TrackReport`], under the same names.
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
    /// Least cart position, m.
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
            cart_min_m: q(&|r| Some(r.cart_min_m)),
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
}

/// The summary of one controller over the runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerStats {
    /// Fraction of runs that did not fall and ended with Θ settled below the threshold.
    pub success_rate: f64,
    /// Fraction of runs that fell.
    pub fell_rate: f64,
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
    /// Success rate per controller.
    pub success_rate: PerController<f64>,
    /// Fall rate per controller.
    pub fell_rate: PerController<f64>,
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

    /// The error distributions.
    pub fn uncertainty(&self) -> Uncertainty {
        self.uncertainty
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
        let seed = self.run_seed(index);
        let mut rng = Pcg64::seed_from_u64(seed);
        let epsilon = gaussian(&mut rng) * self.uncertainty.l_error_std;
        let n = base_plant.coordinates();
        let mut theta0 = trial.theta0_value().to_vec();
        theta0.resize(n, 0.0);
        for t in &mut theta0 {
            *t += gaussian(&mut rng) * self.uncertainty.theta0_std_deg.to_radians();
        }
        let plant = if self.uncertainty.l_error_std > 0.0 {
            Some(
                base_plant
                    .with_length_factor((1.0 + epsilon).max(0.1))
                    .ok_or(TrackError::Unsupported(
                        "a length error (with_length_factor)",
                    ))?,
            )
        } else {
            None
        };
        let trial = trial.clone().theta0(theta0).seed(mix(seed ^ 0x5EED));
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
            let success = reports
                .iter()
                .filter(|r| {
                    !r.fell
                        && r.fictitious_angle_settled_deg
                            .is_some_and(|t| t < self.success_deg)
                })
                .count() as f64
                / count;
            let fell = reports.iter().filter(|r| r.fell).count() as f64 / count;
            ControllerStats {
                success_rate: success,
                fell_rate: fell,
                quantiles: FigureQuantiles::of(&reports),
            }
        };
        let open = per(&|c| &c.open_loop);
        let tracked = per(&|c| &c.tracked);
        let lqr = per(&|c| &c.lqr_only);
        MonteCarloReport {
            runs: comparisons.len(),
            seed: self.seed,
            uncertainty: self.uncertainty,
            success_deg: self.success_deg,
            success_rate: PerController {
                open_loop: open.success_rate,
                tracked: tracked.success_rate,
                lqr_only: lqr.success_rate,
            },
            fell_rate: PerController {
                open_loop: open.fell_rate,
                tracked: tracked.fell_rate,
                lqr_only: lqr.fell_rate,
            },
            quantiles: PerController {
                open_loop: open.quantiles,
                tracked: tracked.quantiles,
                lqr_only: lqr.quantiles,
            },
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
