//! An observer for the tracker (`docs/theory.md` §14.4, (T14.30)–(T14.39)): when only the
//! cart's position and speed and the link angles are measured (`sta track --measure angle`),
//! a Kalman filter, discrete at the controller's rate, estimates the whole state on the same
//! time-varying linearisation as the TVLQR (T9.2), and the TVLQR law (T9.3) acts on the
//! estimate. The measurement noise is the angle sensor's (`--noise-deg`), the process noise a
//! white acceleration on the cart and on every link scaled to the plant ((T14.33)), and the
//! initial covariance comes from the start errors asked for (`--theta0-deg`,
//! `--theta0-std-deg`).
//!
//! The filter carries state from sample to sample, so a fresh [`Observed`] controller is built
//! for every run ([`Observed::new`]); the simulator calls it once per sample, in order.

use std::collections::VecDeque;
use std::sync::Mutex;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::controller::Controller;
use crate::error::{non_negative, positive, TrackError};
use crate::model::{linearise_into, PlantScales, MAX_STATE};
use crate::sim::{Drive, Trial};
use crate::tvlqr::Tvlqr;

/// What the controller measures (`--measure`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Measure {
    /// The whole state, rates included (the default).
    #[default]
    Full,
    /// The cart's position and speed and the link angles; the rates are estimated.
    Angle,
}

impl Measure {
    /// Whether the whole state is measured.
    pub fn is_full(&self) -> bool {
        *self == Measure::Full
    }
}

/// The smallest standard deviation of a measured angle the filter assumes, rad (1e-3°, an
/// encoder's resolution): a noiseless sensor still leaves the gain finite.
pub const ANGLE_RESOLUTION_RAD: f64 = 1e-3 * std::f64::consts::PI / 180.0;

/// The cart's measurement noise relative to the plant's scales (T14.34): `1e-6 ℓ` m and
/// `1e-6 ℓω` m/s; the simulator measures the cart exactly.
pub const CART_RESOLUTION: f64 = 1e-6;

/// The least initial angle uncertainty, rad (0.1°), when no start error is stated.
pub const MIN_INITIAL_ANGLE_STD_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// The filter's settings beyond the trial's noise: the process noise and the initial
/// uncertainty.
///
/// ```
/// use sta_track::ObserverSettings;
/// let s = ObserverSettings::default().initial_angle_std_deg(2.0);
/// assert!((s.initial_angle_std_value() - 2f64.to_radians()).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObserverSettings {
    process: f64,
    initial_angle_std: f64,
}

impl Default for ObserverSettings {
    /// Process noise κ = 0.01 (T14.33); initial angle uncertainty 0.1°.
    fn default() -> Self {
        Self {
            process: 0.001,
            initial_angle_std: MIN_INITIAL_ANGLE_STD_RAD,
        }
    }
}

impl ObserverSettings {
    /// The dimensionless process-noise level κ of (T14.33) (default 0.01).
    pub fn process(mut self, kappa: f64) -> Self {
        self.process = kappa;
        self
    }

    /// The standard deviation of each initial angle's estimate, rad (at least
    /// [`MIN_INITIAL_ANGLE_STD_RAD`]).
    pub fn initial_angle_std(mut self, rad: f64) -> Self {
        self.initial_angle_std = rad.max(MIN_INITIAL_ANGLE_STD_RAD);
        self
    }

    /// [`initial_angle_std`](Self::initial_angle_std) in degrees.
    pub fn initial_angle_std_deg(self, deg: f64) -> Self {
        self.initial_angle_std(deg.to_radians())
    }

    /// The initial uncertainty of the start errors a front end states: the largest given
    /// initial angle and the Monte Carlo's spread, combined in quadrature, deg.
    pub fn from_start_errors(theta0_deg: Option<&[f64]>, theta0_std_deg: f64) -> Self {
        let given = theta0_deg
            .unwrap_or(&[])
            .iter()
            .fold(0.0f64, |a, t| a.max(t.abs()));
        Self::default().initial_angle_std_deg(given.hypot(theta0_std_deg))
    }

    /// κ.
    pub fn process_value(&self) -> f64 {
        self.process
    }

    /// The initial angle uncertainty, rad.
    pub fn initial_angle_std_value(&self) -> f64 {
        self.initial_angle_std
    }

    fn check(&self) -> Result<(), TrackError> {
        non_negative("process_noise", self.process)?;
        positive("initial_angle_std", self.initial_angle_std)?;
        Ok(())
    }
}

/// The Kalman filter of (T14.30)–(T14.39) along a tracker's reference: [`update`](Self::update)
/// takes the measurement of one sample and leaves the estimate, [`commanded`](Self::commanded)
/// the command sent then.
#[derive(Debug, Clone)]
pub struct Kalman<'a> {
    tracker: &'a Tvlqr,
    n: usize,
    h: f64,
    delay: f64,
    drive: Drive,
    /// Process noise per sample, diagonal (T14.33).
    q: DVector<f64>,
    /// Measurement noise, diagonal (T14.34).
    r: DVector<f64>,
    x: DVector<f64>,
    p: DMatrix<f64>,
    last: Option<f64>,
    /// Commands sent and not yet in effect, `(time in effect, u)`.
    pending: VecDeque<(f64, f64)>,
    held: f64,
}

impl<'a> Kalman<'a> {
    /// The filter of `tracker`'s reference at the rate, delay, drive and angle noise of
    /// `trial` (which must be sampled), with `settings`.
    pub fn new(
        tracker: &'a Tvlqr,
        settings: &ObserverSettings,
        trial: &Trial,
    ) -> Result<Self, TrackError> {
        settings.check()?;
        let Some(rate) = trial.rate_hz else {
            return Err(TrackError::InvalidInput {
                name: "measure",
                value: 0.0,
                reason: "an observer runs at the controller's rate: it needs a rate",
            });
        };
        let h = 1.0 / positive("rate", rate)?;
        let plant = tracker.motion().plant();
        let scales = PlantScales::of(plant);
        let (w, l) = (scales.omega, scales.length);
        let n = plant.coordinates();
        let m = 2 * n + 2;
        let kappa = settings.process;
        // (T14.33): white accelerations of intensity κ² ℓ² ω³ (cart) and κ² ω³ (links)
        let mut q = DVector::zeros(m);
        q[1] = kappa * kappa * l * l * w.powi(3) * h;
        for i in 0..n {
            q[2 + n + i] = kappa * kappa * w.powi(3) * h;
        }
        // (T14.34)
        let angle = trial.noise_std.max(ANGLE_RESOLUTION_RAD);
        let mut r = DVector::from_element(n + 2, angle * angle);
        r[0] = (CART_RESOLUTION * l).powi(2);
        r[1] = (CART_RESOLUTION * l * w).powi(2);
        // (T14.35): the cart known to its resolution, the angles and rates to the start errors
        let s0 = settings.initial_angle_std;
        let mut p0 = DVector::zeros(m);
        p0[0] = r[0];
        p0[1] = r[1];
        for i in 0..n {
            p0[2 + i] = s0 * s0;
            p0[2 + n + i] = (s0 * w).powi(2);
        }
        let mut x = DVector::zeros(m);
        tracker.nominal(0.0, x.as_mut_slice());
        Ok(Self {
            tracker,
            n,
            h,
            delay: trial.delay,
            drive: trial.drive,
            q,
            r,
            x,
            p: DMatrix::from_diagonal(&p0),
            last: None,
            pending: VecDeque::new(),
            held: 0.0,
        })
    }

    /// The current estimate of the state `(x0, x0', q, q')`.
    pub fn estimate(&self) -> &[f64] {
        self.x.as_slice()
    }

    /// The current covariance of the estimate (`(2n+2)²`).
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.p
    }

    /// Takes the measurement `z` at `t` (the state's layout; only the cart's position and
    /// speed and the angles are read): predicts from the previous sample (T14.31)–(T14.32),
    /// then corrects (T14.36)–(T14.38). Returns the estimate.
    pub fn update(&mut self, t: f64, z: &[f64]) -> &[f64] {
        if let Some(t0) = self.last {
            self.predict(t0, t);
        }
        self.last = Some(t);
        self.correct(z);
        self.x.as_slice()
    }

    /// Records the command `u` (m/s²) sent at `t`: it acts after the trial's delay.
    pub fn commanded(&mut self, t: f64, u: f64) {
        self.pending.push_back((t + self.delay, u));
    }

    fn predict(&mut self, t0: f64, t1: f64) {
        let (n, m) = (self.n, 2 * self.n + 2);
        // the command in effect over the interval, as the drive applies it (T14.32)
        while let Some(&(at, u)) = self.pending.front() {
            if at <= t0 + 1e-12 {
                self.held = u;
                self.pending.pop_front();
            } else {
                break;
            }
        }
        let u = self.drive.apply(self.held, self.x[1]);
        let mut nominal0 = [0.0; MAX_STATE];
        let u_ff = self.tracker.nominal(t0, &mut nominal0);
        let mut nominal1 = [0.0; MAX_STATE];
        self.tracker.nominal(t1, &mut nominal1);
        let (mut a, mut b) = ([0.0; MAX_STATE * MAX_STATE], [0.0; MAX_STATE]);
        linearise_into(
            self.tracker.motion().plant(),
            &nominal0[2..2 + n],
            &nominal0[2 + n..m],
            u_ff,
            &mut a,
            &mut b,
        );
        // (T14.31): Φ and Γ from the exponential of the augmented matrix
        let dt = if t1 > t0 { t1 - t0 } else { self.h };
        let mut aug = DMatrix::zeros(m + 1, m + 1);
        for i in 0..m {
            for j in 0..m {
                aug[(i, j)] = a[i * m + j] * dt;
            }
            aug[(i, m)] = b[i] * dt;
        }
        let e = aug.exp();
        let phi = e.view((0, 0), (m, m)).into_owned();
        let gamma = e.view((0, m), (m, 1)).into_owned();
        let deviation = DVector::from_iterator(m, (0..m).map(|i| self.x[i] - nominal0[i]));
        let next = &phi * deviation + gamma * (u - u_ff);
        for i in 0..m {
            self.x[i] = nominal1[i] + next[i];
        }
        let scale = dt / self.h;
        self.p = &phi * &self.p * phi.transpose() + DMatrix::from_diagonal(&(&self.q * scale));
    }

    fn correct(&mut self, z: &[f64]) {
        let (n, m) = (self.n, 2 * self.n + 2);
        let k = n + 2;
        // H picks the first n + 2 components, the cart's position and speed and the angles
        // (T14.30)
        let innovation = DVector::from_iterator(k, (0..k).map(|i| z[i] - self.x[i]));
        if innovation.iter().any(|v| !v.is_finite()) {
            return;
        }
        let ph = self.p.columns(0, k).into_owned(); // P Hᵀ
        let mut s = self.p.view((0, 0), (k, k)).into_owned();
        for i in 0..k {
            s[(i, i)] += self.r[i];
        }
        let Some(chol) = s.cholesky() else {
            return;
        };
        // K = P Hᵀ S⁻¹ (T14.36)
        let gain = chol.solve(&ph.transpose()).transpose();
        self.x += &gain * innovation;
        // Joseph form (T14.38): symmetric and positive whatever the rounding
        let mut i_kh = DMatrix::identity(m, m);
        for c in 0..k {
            for row in 0..m {
                i_kh[(row, c)] -= gain[(row, c)];
            }
        }
        let r = DMatrix::from_diagonal(&self.r);
        let p = &i_kh * &self.p * i_kh.transpose() + &gain * r * gain.transpose();
        self.p = (&p + p.transpose()) * 0.5;
    }
}

/// The TVLQR acting on the Kalman filter's estimate (T14.39): a [`Controller`] for one run
/// (the filter's state is the run's), named "feedforward + TVLQR, observed".
pub struct Observed<'a> {
    filter: Mutex<Kalman<'a>>,
    tracker: &'a Tvlqr,
}

impl std::fmt::Debug for Observed<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Observed")
            .field("tracker", self.tracker)
            .finish()
    }
}

impl<'a> Observed<'a> {
    /// The observed tracker of one run under `trial` (which must be sampled).
    pub fn new(
        tracker: &'a Tvlqr,
        settings: &ObserverSettings,
        trial: &Trial,
    ) -> Result<Self, TrackError> {
        Ok(Self {
            filter: Mutex::new(Kalman::new(tracker, settings, trial)?),
            tracker,
        })
    }

    /// The filter's current estimate.
    pub fn estimate(&self) -> Vec<f64> {
        self.filter
            .lock()
            .map(|f| f.estimate().to_vec())
            .unwrap_or_default()
    }
}

impl Controller for Observed<'_> {
    fn name(&self) -> String {
        "feedforward + TVLQR, observed".into()
    }

    fn control(&self, t: f64, x: &[f64]) -> f64 {
        let Ok(mut filter) = self.filter.lock() else {
            return 0.0;
        };
        let mut estimate = [0.0; MAX_STATE];
        let m = 2 * filter.n + 2;
        estimate[..m].copy_from_slice(filter.update(t, x));
        let u = self.tracker.control(t, &estimate[..m]);
        filter.commanded(t, u);
        u
    }
}
