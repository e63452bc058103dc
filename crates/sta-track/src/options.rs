//! The options of a tracked run as the front ends take them (`sta track`, `sta animate
//! --track`, Python's `sta.track`): the feedback's weights and the errors of the [`Trial`],
//! with the same defaults and the same rules in one place, their `params` entries, and the
//! per-run figures of a study as columns (the reports themselves are `crate::document`'s).

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use sta_core::{CartMotion, Plant};

use crate::builder::RunBuilder;
use crate::error::TrackError;
use crate::model::{PlantScales, Weights};
use crate::observer::{Measure, ObserverSettings};
use crate::report::{Comparison, Input, Tracking};
use crate::sim::Trial;
use crate::tvlqr::TvlqrSettings;

/// Most Monte Carlo runs a front end accepts (`sta track --runs`, `sta.track(runs=)`).
pub const MAX_RUNS: usize = 1_000_000;

/// The rate a sampled controller runs at when noise or a delay is asked for without one, Hz.
pub const DEFAULT_SAMPLED_RATE_HZ: f64 = 1000.0;

/// The settle time when none is given, in periods `2π/ω` of the design plant's slowest mode:
/// long enough for the regulator to show what it leaves on a slow crane as on a short pole.
pub const DEFAULT_SETTLE_PERIODS: f64 = 2.0;

/// The default settle time of a move designed for `plant`: [`DEFAULT_SETTLE_PERIODS`] periods
/// of its slowest mode, s (8.97 s for a 5 m crane, 2.2 s for a 0.3 m pole).
pub fn default_settle(plant: &(impl Plant + ?Sized)) -> f64 {
    DEFAULT_SETTLE_PERIODS * std::f64::consts::TAU / PlantScales::of(plant).omega
}

/// The feedback and the errors of a closed-loop run, under the command line's names.
///
/// ```
/// use sta_core::Pendulum;
/// use sta_track::TrackOptions;
/// let o = TrackOptions { noise_deg: 0.05, ..TrackOptions::default() };
/// let pole = Pendulum::new(10.0)?;
/// // noise needs a sampled controller: 1000 Hz when no rate is given
/// assert_eq!(o.trial(&pole).rate_value(), Some(1000.0));
/// // the settle: two periods of the pole's swing, 12.7 s
/// assert!((o.trial(&pole).settle_value() - 12.69).abs() < 0.01);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOptions {
    /// Time the target is held by the time-invariant LQR after tf, s (`--settle`; `None`:
    /// [`default_settle`] of the design's plant, two periods of its slowest mode).
    pub settle: Option<f64>,
    /// Weight on the cart's position and speed, on the plant's own scales (`--q-cart`, 1).
    pub q_cart: f64,
    /// Weight on the angles, on the plant's own scales (`--q-angle`, 1).
    pub q_angle: f64,
    /// Weight on the acceleration command, on the plant's own scales (`--r`, 1).
    pub r: f64,
    /// Initial angle of each link, deg, cart outward (`--theta0-deg`; default all 0).
    pub theta0_deg: Option<Vec<f64>>,
    /// Standard deviation of the noise on the measured angles, deg (`--noise-deg`, 0).
    pub noise_deg: f64,
    /// Seed of the noise and of the Monte Carlo draws (`--seed`, 0).
    pub seed: u64,
    /// Controller rate, Hz (`--rate`; continuous when `None`, unless noise or a delay is
    /// asked for: then [`DEFAULT_SAMPLED_RATE_HZ`]).
    pub rate: Option<f64>,
    /// Delay between measurement and command, ms (`--delay-ms`, 0).
    pub delay_ms: f64,
    /// A push: its time, s, and its size, rad/s on the last link (`--push-at`,
    /// `--push-rad-s`).
    pub push: Option<(f64, f64)>,
    /// The drive's largest acceleration, m/s²: the command is clipped to it
    /// (`--drive-a-max`; none by default).
    pub drive_a_max: Option<f64>,
    /// The drive's largest speed, m/s: it does not accelerate beyond it (`--drive-v-max`;
    /// none by default).
    pub drive_v_max: Option<f64>,
    /// What the controllers command (`--input`; the cart's acceleration by default).
    pub input: Input,
    /// With [`Input::Force`]: the drive's largest force, N, the force is clipped to it
    /// (`--drive-f-max`; none by default).
    pub drive_f_max: Option<f64>,
    /// What the controller measures (`--measure`; the whole state by default). With
    /// [`Measure::Angle`] the comparison has a fourth run, the tracker on a Kalman filter's
    /// estimate (`docs/theory.md` §14.4), and the controller is sampled.
    pub measure: Measure,
    /// The filter's settings with [`Measure::Angle`] (its initial uncertainty from the start
    /// errors: [`ObserverSettings::from_start_errors`]).
    pub observer: ObserverSettings,
}

/// Every option of a tracked run under its command-line name (the `params` of
/// `sta track --format json`, with the design's own): enough to run it again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackParams {
    /// The settle time used, s (given, or the default of two periods).
    pub settle: f64,
    /// `--q-cart`.
    pub q_cart: f64,
    /// `--q-angle`.
    pub q_angle: f64,
    /// `--r`.
    pub r: f64,
    /// `--theta0-deg`, deg, link 1 first.
    pub theta0_deg: Option<Vec<f64>>,
    /// `--noise-deg`, deg.
    pub noise_deg: f64,
    /// `--seed`.
    pub seed: u64,
    /// `--rate` as given, Hz (`None`: continuous, or the default rate when noise or a delay
    /// is asked for).
    pub rate: Option<f64>,
    /// `--delay-ms`, ms.
    pub delay_ms: f64,
    /// `--push-at`, s.
    pub push_at: Option<f64>,
    /// `--push-rad-s`, rad/s.
    pub push_rad_s: Option<f64>,
    /// `--drive-a-max`, m/s².
    pub drive_a_max: Option<f64>,
    /// `--drive-v-max`, m/s.
    pub drive_v_max: Option<f64>,
    /// `--drive-f-max`, N.
    pub drive_f_max_n: Option<f64>,
    /// `--measure` (absent when the whole state is measured).
    #[serde(default, skip_serializing_if = "Measure::is_full")]
    pub measure: Measure,
    /// `--retarget-at`, s (absent without a change of target).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarget_at: Option<f64>,
    /// `--retarget-d`, m (absent without a change of target).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarget_d: Option<f64>,
}

impl Default for TrackOptions {
    /// Settle two periods of the slowest mode, unit weights, no initial error, no noise
    /// (seed 0), a continuous controller without delay, no push, a drive without limits
    /// commanding the cart's acceleration.
    fn default() -> Self {
        Self {
            settle: None,
            q_cart: 1.0,
            q_angle: 1.0,
            r: 1.0,
            theta0_deg: None,
            noise_deg: 0.0,
            seed: 0,
            rate: None,
            delay_ms: 0.0,
            push: None,
            drive_a_max: None,
            drive_v_max: None,
            input: Input::Acceleration,
            drive_f_max: None,
            measure: Measure::Full,
            observer: ObserverSettings::default(),
        }
    }
}

impl TrackOptions {
    /// A builder of the options of a run with its Monte Carlo study, checking the rules
    /// between the settings ([`RunBuilder`]).
    pub fn builder() -> RunBuilder {
        RunBuilder::default()
    }

    /// The three controllers of `motion` (open loop, feedforward + TVLQR, LQR only) with the
    /// weights given, acting on the input asked for ([`Tracking::force_input`] for a force).
    pub fn tracking(&self, motion: Arc<dyn CartMotion>) -> Result<Tracking, TrackError> {
        let weights = self.weights();
        let mut tracking = Tracking::new(motion, &TvlqrSettings::default().weights(weights))?;
        if self.measure == Measure::Angle {
            tracking = tracking.with_observer(self.observer);
        }
        match self.input {
            Input::Acceleration => Ok(tracking),
            Input::Force => tracking.force_input(self.drive_f_max),
        }
    }

    /// The LQR weights of every regulator (`--q-cart`, `--q-angle`, `--r`).
    pub fn weights(&self) -> Weights {
        Weights::default()
            .q_cart(self.q_cart)
            .q_angle(self.q_angle)
            .r(self.r)
    }

    /// The settle time for a move designed for `plant`, s: the one given, or
    /// [`default_settle`].
    pub fn settle_for(&self, plant: &(impl Plant + ?Sized)) -> f64 {
        self.settle.unwrap_or_else(|| default_settle(plant))
    }

    /// The options as `params` reports them, for a move designed for `plant`.
    pub fn params(&self, plant: &(impl Plant + ?Sized)) -> TrackParams {
        TrackParams {
            settle: self.settle_for(plant),
            q_cart: self.q_cart,
            q_angle: self.q_angle,
            r: self.r,
            theta0_deg: self.theta0_deg.clone(),
            noise_deg: self.noise_deg,
            seed: self.seed,
            rate: self.rate,
            delay_ms: self.delay_ms,
            push_at: self.push.map(|p| p.0),
            push_rad_s: self.push.map(|p| p.1),
            drive_a_max: self.drive_a_max,
            drive_v_max: self.drive_v_max,
            drive_f_max_n: self.drive_f_max,
            measure: self.measure,
            retarget_at: None,
            retarget_d: None,
        }
    }

    /// The errors of a run of a move designed for `plant` (whose slowest mode sets the default
    /// settle time), with the drive's limits.
    pub fn trial(&self, plant: &(impl Plant + ?Sized)) -> Trial {
        let mut trial = Trial::default()
            .settle(self.settle_for(plant))
            .seed(self.seed);
        let sampled =
            self.noise_deg != 0.0 || self.delay_ms != 0.0 || self.measure == Measure::Angle;
        match self.rate {
            Some(hz) => trial = trial.rate_hz(hz),
            None if sampled => trial = trial.rate_hz(DEFAULT_SAMPLED_RATE_HZ),
            None => {}
        }
        if self.noise_deg != 0.0 {
            trial = trial.noise_deg(self.noise_deg);
        }
        if self.delay_ms != 0.0 {
            trial = trial.delay_ms(self.delay_ms);
        }
        if let Some(a) = self.drive_a_max {
            trial = trial.a_max(a);
        }
        if let Some(v) = self.drive_v_max {
            trial = trial.v_max(v);
        }
        if let Some(t0) = &self.theta0_deg {
            trial = trial.theta0_deg(t0.clone());
        }
        if let Some((at, w)) = self.push {
            trial = trial.push(at, w);
        }
        trial
    }
}

/// One figure over the runs of a study.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// A yes/no figure (`fell`).
    Bool(Vec<bool>),
    /// A number per run, NaN where it is undefined.
    Number(Vec<f64>),
}

/// The figures of every run as columns, per controller: `[(controller, [(figure, column)])]`
/// under the names of [`TrackReport::FIGURES`](crate::TrackReport::FIGURES), built straight
/// from the reports (8 bytes per run and figure).
pub fn per_run_columns(
    comparisons: &[Comparison],
) -> Vec<(&'static str, Vec<(&'static str, Column)>)> {
    let names: Vec<&'static str> = match comparisons.first() {
        Some(c) => c.reports().into_iter().map(|(name, _)| name).collect(),
        None => Comparison::CONTROLLERS.to_vec(),
    };
    names
        .into_iter()
        .enumerate()
        .map(|(k, controller)| {
            let columns = crate::TrackReport::FIGURES
                .iter()
                .enumerate()
                .map(|(i, &name)| {
                    let values = comparisons
                        .iter()
                        .map(|c| c.reports().get(k).map_or([None; 12], |r| r.1.values())[i]);
                    let column = if name == "fell" {
                        Column::Bool(values.map(|v| v == Some(1.0)).collect())
                    } else {
                        Column::Number(values.map(|v| v.unwrap_or(f64::NAN)).collect())
                    };
                    (name, column)
                })
                .collect();
            (controller, columns)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{RunReport, TrackedParams};
    use crate::report::ExactModelTheta;
    use serde_json::Value;
    use sta_core::{bases, LinearDesign, Move, Pendulum};
    use std::collections::BTreeMap;

    #[test]
    fn a_delay_or_noise_samples_the_controller_unless_a_rate_is_given() {
        let o = TrackOptions::default();
        let p = Pendulum::new(1.0).unwrap();
        assert_eq!(o.trial(&p).rate_value(), None);
        let delayed = TrackOptions {
            delay_ms: 5.0,
            ..o.clone()
        };
        assert_eq!(delayed.trial(&p).rate_value(), Some(1000.0));
        let given = TrackOptions {
            rate: Some(100.0),
            ..delayed
        };
        assert_eq!(
            given.trial(&Pendulum::new(1.0).unwrap()).rate_value(),
            Some(100.0)
        );
    }

    #[test]
    fn the_json_of_a_run_and_its_columns_have_the_reports_names() {
        let design = LinearDesign::new(
            Pendulum::new(10.0).unwrap(),
            Move::new(2.0, 6.0).unwrap(),
            bases::from_name("poly7").unwrap(),
        )
        .solve()
        .unwrap();
        let tracking = TrackOptions::default().tracking(Arc::new(design)).unwrap();
        let c = tracking
            .compare(&Pendulum::new(10.5).unwrap(), &Trial::default().settle(0.5))
            .unwrap();
        let exact = ExactModelTheta {
            design_plant_deg: Some(0.0),
            true_plant_deg: None,
        };
        let params = TrackedParams::new(
            BTreeMap::from([("d", 2.0)]),
            TrackOptions::default().params(&Pendulum::new(10.0).unwrap()),
        );
        let report = RunReport {
            comparison: c.clone(),
            exact_model_theta_deg: exact,
            params,
        };
        let v = serde_json::to_value(&report).unwrap();
        assert_eq!(
            v["params"]["settle"],
            2.0 * std::f64::consts::TAU / (9.81f64 / 10.0).sqrt()
        );
        assert_eq!(v["params"]["d"], 2.0);
        assert!(v["params"].get("runs").is_none(), "one run has no study");
        assert_eq!(v["exact_model_theta_deg"]["true_plant_deg"], Value::Null);
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        assert_eq!(
            keys,
            [
                "exact_model_theta_deg",
                "lqr_only",
                "open_loop",
                "params",
                "tracked"
            ]
        );
        let names: Vec<String> = v["tracked"].as_object().unwrap().keys().cloned().collect();
        assert_eq!(names.len(), 12);
        let columns = per_run_columns(&[c.clone(), c.clone()]);
        let controllers: Vec<&str> = columns.iter().map(|(c, _)| *c).collect();
        assert_eq!(controllers, ["open_loop", "tracked", "lqr_only"]);
        for (controller, figures) in &columns {
            let mut figure_names: Vec<String> =
                figures.iter().map(|(n, _)| n.to_string()).collect();
            figure_names.sort();
            assert_eq!(figure_names, names);
            for (name, column) in figures {
                let expected = &v[*controller][*name];
                match column {
                    Column::Bool(b) => assert_eq!(b, &vec![expected.as_bool().unwrap(); 2]),
                    Column::Number(x) => {
                        assert_eq!(x.len(), 2);
                        match expected.as_f64() {
                            Some(e) => assert_eq!(x[0], e, "{name}"),
                            None => assert!(x[0].is_nan(), "{name}"),
                        }
                    }
                }
            }
        }
    }
}
