//! The one construction of a tracked run's options from the front ends' settings (`sta
//! track`, `sta animate --track`, Python's `sta.track`): the feedback's weights, the errors of
//! the [`Trial`](crate::Trial), the drive, the push, the input (acceleration or force,
//! `docs/theory.md` §10.3) and the Monte Carlo study (§9), with their defaults and the rules
//! between them in one place, so that the front ends cannot drift apart.

use crate::error::TrackError;
use crate::montecarlo::MonteCarlo;
use crate::observer::{Measure, ObserverSettings};
use crate::options::{TrackOptions, MAX_RUNS};
use crate::report::Input;

/// The settings of a tracked run under their Python keyword names (the command line's flags
/// with dashes), each with the default of [`RunBuilder::default`].
///
/// ```
/// use sta_track::{Input, RunBuilder};
/// let plan = RunBuilder::default()
///     .input(Input::Force)
///     .drive_f_max(Some(2.0))
///     .runs(Some(8))
///     .build()?;
/// assert_eq!(plan.options.drive_f_max, Some(2.0));
/// assert_eq!(plan.monte_carlo.map(|m| m.params().runs), Some(8));
/// // a force limit without a force input is refused
/// assert!(RunBuilder::default().drive_f_max(Some(2.0)).build().is_err());
/// # Ok::<(), sta_track::TrackError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RunBuilder {
    options: TrackOptions,
    push_at: Option<f64>,
    push_rad_s: Option<f64>,
    runs: Option<usize>,
    l_error_std: f64,
    theta0_std_deg: f64,
    success_deg: f64,
    x_min: Option<f64>,
    x_max: Option<f64>,
}

impl Default for RunBuilder {
    /// [`TrackOptions::default`] (settle two periods of the slowest mode, unit weights, no
    /// initial error, no noise, seed 0, a continuous controller without delay, no push, a
    /// drive without limits commanding the acceleration), one run (no Monte Carlo), and for a
    /// study no drawn errors, success below 1°, no track limits.
    fn default() -> Self {
        Self {
            options: TrackOptions::default(),
            push_at: None,
            push_rad_s: None,
            runs: None,
            l_error_std: 0.0,
            theta0_std_deg: 0.0,
            success_deg: 1.0,
            x_min: None,
            x_max: None,
        }
    }
}

/// A tracked run's options as built: the run's [`TrackOptions`] and, for a Monte Carlo, its
/// study.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPlan {
    /// The feedback, the errors, the drive and the input of every run.
    pub options: TrackOptions,
    /// The study, when `runs` was given (its seed is the options').
    pub monte_carlo: Option<MonteCarlo>,
}

impl RunBuilder {
    /// Time the target is held after tf, s (`None`: two periods of the slowest mode).
    pub fn settle(mut self, settle: Option<f64>) -> Self {
        self.options.settle = settle;
        self
    }

    /// Weight on the cart's position and speed, on the plant's own scales (1).
    pub fn q_cart(mut self, q: f64) -> Self {
        self.options.q_cart = q;
        self
    }

    /// Weight on the angles, on the plant's own scales (1).
    pub fn q_angle(mut self, q: f64) -> Self {
        self.options.q_angle = q;
        self
    }

    /// Weight on the command, on the plant's own scales (1).
    pub fn r(mut self, r: f64) -> Self {
        self.options.r = r;
        self
    }

    /// Initial angle of each link, deg (none: all 0).
    pub fn theta0_deg(mut self, theta0: Option<Vec<f64>>) -> Self {
        self.options.theta0_deg = theta0;
        self
    }

    /// Standard deviation of the noise on the measured angles, deg (0).
    pub fn noise_deg(mut self, deg: f64) -> Self {
        self.options.noise_deg = deg;
        self
    }

    /// Seed of the noise and of the Monte Carlo draws (0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.options.seed = seed;
        self
    }

    /// Controller rate, Hz (`None`: continuous, or 1000 Hz with noise or a delay).
    pub fn rate(mut self, hz: Option<f64>) -> Self {
        self.options.rate = hz;
        self
    }

    /// Delay between measurement and command, ms (0).
    pub fn delay_ms(mut self, ms: f64) -> Self {
        self.options.delay_ms = ms;
        self
    }

    /// Time of a push, s (with [`RunBuilder::push_rad_s`]; none by default).
    pub fn push_at(mut self, t: Option<f64>) -> Self {
        self.push_at = t;
        self
    }

    /// Size of the push on the last link, rad/s (with [`RunBuilder::push_at`]).
    pub fn push_rad_s(mut self, w: Option<f64>) -> Self {
        self.push_rad_s = w;
        self
    }

    /// The drive's largest acceleration, m/s² (none).
    pub fn drive_a_max(mut self, a: Option<f64>) -> Self {
        self.options.drive_a_max = a;
        self
    }

    /// The drive's largest speed, m/s (none).
    pub fn drive_v_max(mut self, v: Option<f64>) -> Self {
        self.options.drive_v_max = v;
        self
    }

    /// What the controllers command ([`Input::Acceleration`] by default).
    pub fn input(mut self, input: Input) -> Self {
        self.options.input = input;
        self
    }

    /// The drive's largest force, N, with a force input (none).
    pub fn drive_f_max(mut self, f: Option<f64>) -> Self {
        self.options.drive_f_max = f;
        self
    }

    /// Monte Carlo runs, 1 to [`MAX_RUNS`] (`None`: one run of the given errors).
    pub fn runs(mut self, runs: Option<usize>) -> Self {
        self.runs = runs;
        self
    }

    /// Monte Carlo: relative standard deviation of a common length error (0).
    pub fn l_error_std(mut self, std: f64) -> Self {
        self.l_error_std = std;
        self
    }

    /// Monte Carlo: standard deviation of each link's initial angle, deg (0).
    pub fn theta0_std_deg(mut self, std: f64) -> Self {
        self.theta0_std_deg = std;
        self
    }

    /// Monte Carlo: the settled Θ below which a run succeeds, deg (1).
    pub fn success_deg(mut self, deg: f64) -> Self {
        self.success_deg = deg;
        self
    }

    /// Monte Carlo: the track a run's cart must stay on, m (the design's `x_min`, `x_max`).
    pub fn track(mut self, x_min: Option<f64>, x_max: Option<f64>) -> Self {
        self.x_min = x_min;
        self.x_max = x_max;
        self
    }

    /// What the controller measures (`measure`; [`Measure::Full`] by default): with
    /// [`Measure::Angle`], a Kalman filter estimates the rates for a fourth run.
    pub fn measure(mut self, measure: Measure) -> Self {
        self.options.measure = measure;
        self
    }

    /// The run's options, with the rules between the settings checked: a push has a time and
    /// a size, a force limit needs a force input, the number of runs is from 1 to
    /// [`MAX_RUNS`]. Values are checked where they are used (the trial, the study), under the
    /// same names.
    pub fn build(self) -> Result<RunPlan, TrackError> {
        let mut options = self.options;
        options.observer =
            ObserverSettings::from_start_errors(options.theta0_deg.as_deref(), self.theta0_std_deg);
        options.push = match (self.push_at, self.push_rad_s) {
            (Some(at), Some(w)) => Some((at, w)),
            (None, None) => None,
            (Some(at), None) => return Err(paired("push_at", at, "needs push_rad_s")),
            (None, Some(w)) => return Err(paired("push_rad_s", w, "needs push_at")),
        };
        if let (Some(f), Input::Acceleration) = (options.drive_f_max, options.input) {
            return Err(TrackError::InvalidInput {
                name: "drive_f_max",
                value: f,
                reason: "limits a force: it needs the force input",
            });
        }
        let monte_carlo = match self.runs {
            None => None,
            Some(n) if n < 1 => {
                return Err(TrackError::InvalidInput {
                    name: "runs",
                    value: n as f64,
                    reason: "need at least 1",
                })
            }
            Some(n) if n > MAX_RUNS => {
                return Err(TrackError::InvalidInput {
                    name: "runs",
                    value: n as f64,
                    reason: "at most 1000000 (the documented bound)",
                })
            }
            Some(n) => Some(
                MonteCarlo::default()
                    .runs(n)
                    .seed(options.seed)
                    .l_error_std(self.l_error_std)
                    .theta0_std_deg(self.theta0_std_deg)
                    .success_deg(self.success_deg)
                    .track(self.x_min, self.x_max),
            ),
        };
        Ok(RunPlan {
            options,
            monte_carlo,
        })
    }
}

fn paired(name: &'static str, value: f64, reason: &'static str) -> TrackError {
    TrackError::InvalidInput {
        name,
        value,
        reason,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // every setting reaches the options or the study under its own name, whatever its
        // value (the values are checked where they are used)
        #[test]
        fn settings_reach_the_options_and_the_study(
            q in 0.01f64..100.0,
            seed in any::<u64>(),
            f in proptest::option::of(0.1f64..100.0),
            runs in proptest::option::of(1usize..1000),
            std in 0.0f64..0.4,
        ) {
            let plan = RunBuilder::default()
                .q_cart(q)
                .q_angle(2.0 * q)
                .seed(seed)
                .input(Input::Force)
                .drive_f_max(f)
                .runs(runs)
                .l_error_std(std)
                .build()
                .unwrap();
            prop_assert_eq!(plan.options.q_cart, q);
            prop_assert_eq!(plan.options.q_angle, 2.0 * q);
            prop_assert_eq!(plan.options.drive_f_max, f);
            prop_assert_eq!(plan.options.input, Input::Force);
            match (runs, plan.monte_carlo) {
                (None, None) => {}
                (Some(n), Some(mc)) => {
                    prop_assert_eq!(mc.params().runs, n);
                    prop_assert_eq!(mc.params().l_error_std, std);
                    prop_assert_eq!(mc.run_seed(0), MonteCarlo::default().seed(seed).run_seed(0));
                }
                _ => prop_assert!(false, "runs {:?} without its study", runs),
            }
        }
    }

    #[test]
    fn the_rules_between_settings_are_refused_by_name() {
        let name = |b: RunBuilder| match b.build() {
            Err(TrackError::InvalidInput { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(name(RunBuilder::default().push_at(Some(1.0))), "push_at");
        assert_eq!(
            name(RunBuilder::default().push_rad_s(Some(1.0))),
            "push_rad_s"
        );
        assert_eq!(
            name(RunBuilder::default().drive_f_max(Some(1.0))),
            "drive_f_max"
        );
        assert_eq!(name(RunBuilder::default().runs(Some(0))), "runs");
        assert_eq!(name(RunBuilder::default().runs(Some(MAX_RUNS + 1))), "runs");
        let pushed = RunBuilder::default()
            .push_at(Some(1.0))
            .push_rad_s(Some(0.2))
            .build()
            .unwrap();
        assert_eq!(pushed.options.push, Some((1.0, 0.2)));
    }
}
