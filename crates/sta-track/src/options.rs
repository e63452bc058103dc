//! The options of a tracked run as the front ends take them (`sta track`, `sta animate
//! --track`, Python's `sta.track`): the feedback's weights and the errors of the [`Trial`],
//! with the same defaults and the same rules in one place, and the JSON of the results, so
//! that every front end gives the same keys (`sta track --format json`).

use std::sync::Arc;

use serde::Serialize;
use serde_json::{Map, Value};
use sta_core::CartMotion;

use crate::error::TrackError;
use crate::model::Weights;
use crate::montecarlo::MonteCarloReport;
use crate::report::{Comparison, Tracking};
use crate::sim::Trial;
use crate::tvlqr::TvlqrSettings;

/// Most Monte Carlo runs a front end accepts (`sta track --runs`, `sta.track(runs=)`).
pub const MAX_RUNS: usize = 1_000_000;

/// The rate a sampled controller runs at when noise or a delay is asked for without one, Hz.
pub const DEFAULT_SAMPLED_RATE_HZ: f64 = 1000.0;

/// The feedback and the errors of a closed-loop run, under the command line's names.
///
/// ```
/// use sta_track::TrackOptions;
/// let o = TrackOptions { noise_deg: 0.05, ..TrackOptions::default() };
/// // noise needs a sampled controller: 1000 Hz when no rate is given
/// assert_eq!(o.trial(None).rate_value(), Some(1000.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOptions {
    /// Time the target is held by the time-invariant LQR after tf, s (`--settle`, default 2).
    pub settle: f64,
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
}

impl Default for TrackOptions {
    /// Settle 2 s, unit weights, no initial error, no noise (seed 0), a continuous controller
    /// without delay, no push.
    fn default() -> Self {
        Self {
            settle: 2.0,
            q_cart: 1.0,
            q_angle: 1.0,
            r: 1.0,
            theta0_deg: None,
            noise_deg: 0.0,
            seed: 0,
            rate: None,
            delay_ms: 0.0,
            push: None,
        }
    }
}

impl TrackOptions {
    /// The three controllers of `motion` (open loop, feedforward + TVLQR, LQR only) with the
    /// weights given.
    pub fn tracking(&self, motion: Arc<dyn CartMotion>) -> Result<Tracking, TrackError> {
        let weights = Weights::default()
            .q_cart(self.q_cart)
            .q_angle(self.q_angle)
            .r(self.r);
        Tracking::new(motion, &TvlqrSettings::default().weights(weights))
    }

    /// The errors of the run, with the command saturated at `saturation` (m/s²).
    pub fn trial(&self, saturation: Option<f64>) -> Trial {
        let mut trial = Trial::default().settle(self.settle).seed(self.seed);
        let sampled = self.noise_deg != 0.0 || self.delay_ms != 0.0;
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
        if let Some(a) = saturation {
            trial = trial.a_max(a);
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

fn to_json(v: &impl Serialize) -> Value {
    // the reports hold only numbers, booleans and options: a non-finite number becomes null
    serde_json::to_value(v).unwrap_or(Value::Null)
}

fn with_params(mut v: Value, params: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.insert("params".into(), params);
    }
    v
}

/// The JSON of one run (`sta track --format json`): `open_loop`, `tracked`, `lqr_only` (each
/// a [`TrackReport`](crate::TrackReport) under its field names, a non-finite number as `null`)
/// and `params`.
pub fn comparison_json(c: &Comparison, params: Value) -> Value {
    with_params(to_json(c), params)
}

/// The JSON of a Monte Carlo study (`sta track --runs N --format json`): the
/// [`MonteCarloReport`] under its field names (`runs`, `seed`, `uncertainty`, `success_deg`,
/// `success_rate`, `fell_rate`, `quantiles`) and `params`.
pub fn monte_carlo_json(r: &MonteCarloReport, params: Value) -> Value {
    with_params(to_json(r), params)
}

/// The figures of every run as columns, per controller: `{"open_loop": {figure: [one value
/// per run]}, "tracked": …, "lqr_only": …}`, under the names of
/// [`TrackReport`](crate::TrackReport) (an undefined or non-finite figure is `null`).
pub fn per_run_columns(comparisons: &[Comparison]) -> Map<String, Value> {
    let mut out = Map::new();
    for c in comparisons {
        let Value::Object(row) = to_json(c) else {
            continue;
        };
        for (controller, report) in row {
            let Value::Object(figures) = report else {
                continue;
            };
            let columns = out
                .entry(controller)
                .or_insert_with(|| Value::Object(Map::new()));
            if let Value::Object(columns) = columns {
                for (name, value) in figures {
                    if let Value::Array(column) = columns
                        .entry(name)
                        .or_insert_with(|| Value::Array(Vec::new()))
                    {
                        column.push(value);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::{bases, LinearDesign, Move, Pendulum};

    #[test]
    fn a_delay_or_noise_samples_the_controller_unless_a_rate_is_given() {
        let o = TrackOptions::default();
        assert_eq!(o.trial(None).rate_value(), None);
        let delayed = TrackOptions {
            delay_ms: 5.0,
            ..o.clone()
        };
        assert_eq!(delayed.trial(None).rate_value(), Some(1000.0));
        let given = TrackOptions {
            rate: Some(100.0),
            ..delayed
        };
        assert_eq!(given.trial(Some(3.0)).rate_value(), Some(100.0));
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
        let v = comparison_json(&c, serde_json::json!({"d": 2.0}));
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        assert_eq!(keys, ["lqr_only", "open_loop", "params", "tracked"]);
        let names: Vec<String> = v["tracked"].as_object().unwrap().keys().cloned().collect();
        assert_eq!(names.len(), 10);
        let columns = per_run_columns(&[c.clone(), c]);
        for controller in ["open_loop", "tracked", "lqr_only"] {
            let figures = columns[controller].as_object().unwrap();
            assert_eq!(figures.keys().cloned().collect::<Vec<_>>(), names);
            assert!(figures.values().all(|c| c.as_array().unwrap().len() == 2));
        }
        assert_eq!(columns["tracked"]["fell"][0], false);
    }
}
