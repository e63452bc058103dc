//! The conditions of a closed-loop run (`docs/theory.md` §9): the machine's drive ([`Drive`]:
//! its acceleration and speed limits), a push on the last link ([`Push`]), and the [`Trial`] —
//! a sampled controller (zero-order hold, optional delay), input saturation, Gaussian sensor
//! noise on the angles (seeded), initial-state errors per link and a settle phase after `tf`.

use serde::{Deserialize, Serialize};

use sta_core::{Boundary, Plant};

use crate::error::{non_negative, positive, TrackError};
use crate::model::PlantScales;
use crate::sim::{MAX_CONTROL_STEPS, MAX_SETTLE_PERIODS};

/// The saturation of the drive that moves the cart: the applied acceleration is the command
/// clipped to `±a_max` (m/s²), and set to 0 where it would drive the speed beyond `±v_max`
/// (m/s). `None`: no limit.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Drive {
    /// Largest |x0''| the drive applies, m/s².
    pub a_max: Option<f64>,
    /// Largest |x0'| the drive reaches, m/s.
    pub v_max: Option<f64>,
}

impl Drive {
    /// The acceleration the drive applies for the command `u` at the cart speed `v`.
    #[inline]
    pub fn apply(&self, u: f64, v: f64) -> f64 {
        let mut a = match self.a_max {
            Some(a) => u.clamp(-a, a),
            None => u,
        };
        if let Some(vm) = self.v_max {
            if (v >= vm && a > 0.0) || (v <= -vm && a < 0.0) {
                a = 0.0;
            }
        }
        a
    }

    /// Whether either limit is set.
    pub fn limits(&self) -> bool {
        self.a_max.is_some() || self.v_max.is_some()
    }
}

/// An angular-velocity kick on the last link (link N) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Push {
    /// When, s.
    pub at: f64,
    /// The change of link N's rate, rad/s.
    pub rate: f64,
}

/// The conditions of one closed-loop run: the controller's implementation and the errors it
/// meets. Every setting has a documented default and a builder method.
///
/// ```
/// use sta_track::Trial;
/// let t = Trial::default().rate_hz(200.0).delay_ms(5.0).a_max(3.0).noise_deg(0.05).seed(7)
///     .theta0_deg(vec![1.5, 0.0]).push(3.0, 0.05).settle(2.0);
/// assert_eq!(t.settle_value(), 2.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trial {
    pub(crate) settle: f64,
    pub(crate) rate_hz: Option<f64>,
    pub(crate) delay: f64,
    pub(crate) drive: Drive,
    pub(crate) noise_std: f64,
    pub(crate) seed: u64,
    pub(crate) theta0: Vec<f64>,
    /// The cart's position and velocity and each link's rate at t = 0 (a run started in
    /// motion, `docs/theory.md` §12.1); absent in older saved trials: at rest at 0.
    #[serde(default)]
    pub(crate) cart0: [f64; 2],
    #[serde(default)]
    pub(crate) omega0: Vec<f64>,
    pub(crate) push: Option<Push>,
    pub(crate) rtol: f64,
    pub(crate) record: bool,
}

impl Default for Trial {
    /// Settle 2 s (the front ends default to two periods of the slowest mode,
    /// [`crate::default_settle`]); a continuous controller (no sampling, no delay); no drive
    /// limits; no noise (seed 0); no initial error; no push; integrator tolerance 1e-10; no
    /// trajectory recorded.
    fn default() -> Self {
        Self {
            settle: 2.0,
            rate_hz: None,
            delay: 0.0,
            drive: Drive::default(),
            noise_std: 0.0,
            seed: 0,
            theta0: Vec::new(),
            cart0: [0.0; 2],
            omega0: Vec::new(),
            push: None,
            rtol: 1e-10,
            record: false,
        }
    }
}

impl Trial {
    /// Time simulated after `tf`, s (default 2; `--settle`).
    pub fn settle(mut self, seconds: f64) -> Self {
        self.settle = seconds;
        self
    }

    /// Samples the controller at `hz` with a zero-order hold (default: continuous; `--rate`).
    pub fn rate_hz(mut self, hz: f64) -> Self {
        self.rate_hz = Some(hz);
        self
    }

    /// A continuous controller (the law evaluated wherever the integrator asks).
    pub fn continuous(mut self) -> Self {
        self.rate_hz = None;
        self
    }

    /// Delay between a measurement and the input it produces, s (default 0; needs a rate).
    pub fn delay(mut self, seconds: f64) -> Self {
        self.delay = seconds;
        self
    }

    /// [`delay`](Trial::delay) in milliseconds (`--delay-ms`).
    pub fn delay_ms(self, ms: f64) -> Self {
        self.delay(ms * 1e-3)
    }

    /// The drive applies at most `|x0''| ≤ a_max` (m/s²; default none; `--drive-a-max`).
    pub fn a_max(mut self, a_max: f64) -> Self {
        self.drive.a_max = Some(a_max);
        self
    }

    /// The drive accelerates the cart to at most `|x0'| ≤ v_max` (m/s; default none;
    /// `--drive-v-max`).
    pub fn v_max(mut self, v_max: f64) -> Self {
        self.drive.v_max = Some(v_max);
        self
    }

    /// The drive's limits.
    pub fn drive_value(&self) -> Drive {
        self.drive
    }

    /// Standard deviation of the Gaussian noise added to every measured angle, rad (default 0;
    /// drawn once per sample: needs a rate). The rates are measured without noise.
    pub fn noise_std(mut self, rad: f64) -> Self {
        self.noise_std = rad;
        self
    }

    /// [`noise_std`](Trial::noise_std) in degrees (`--noise-deg`).
    pub fn noise_deg(self, deg: f64) -> Self {
        self.noise_std(deg.to_radians())
    }

    /// Seed of the noise (default 0; `--seed`): the same seed gives the same run, bit for bit.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Initial angles, rad, link 1 first (missing links start at 0; default all 0).
    pub fn theta0(mut self, rad: Vec<f64>) -> Self {
        self.theta0 = rad;
        self
    }

    /// [`theta0`](Trial::theta0) in degrees (`--theta0-deg`).
    pub fn theta0_deg(self, deg: Vec<f64>) -> Self {
        self.theta0(deg.into_iter().map(f64::to_radians).collect())
    }

    /// The cart's position, m, and velocity, m/s, at t = 0 (default at rest at 0;
    /// `--start-x`, `--start-v`): a reference designed from that state starts there too.
    pub fn cart0(mut self, x: f64, v: f64) -> Self {
        self.cart0 = [x, v];
        self
    }

    /// Each link's angular rate at t = 0, rad/s, link 1 first (missing links start at rest;
    /// `--start-omega-deg-s`).
    pub fn omega0(mut self, rad_s: Vec<f64>) -> Self {
        self.omega0 = rad_s;
        self
    }

    /// Started at the start state of a move between two states (`docs/theory.md` §12.1),
    /// where the reference designed from it starts: the cart's position (m) and velocity
    /// (m/s), each link's angle (rad; kept as set when the boundary gives none) and rate
    /// (rad/s); the start acceleration is the reference's first command. A boundary that
    /// arrives moving (`end.v` ≠ 0) is refused: after tf the tracker holds the cart at d.
    pub fn starting_at(self, boundary: &Boundary) -> Result<Self, TrackError> {
        if boundary.end.v != 0.0 {
            return Err(TrackError::InvalidInput {
                name: "end-v",
                value: boundary.end.v,
                reason: "a tracked run holds the cart at d after the move: it takes the start \
                         state, not an arrival velocity",
            });
        }
        let start = &boundary.start;
        let trial = self.cart0(start.x, start.v).omega0(start.omega.clone());
        Ok(if start.theta.is_empty() {
            trial
        } else {
            trial.theta0(start.theta.clone())
        })
    }

    /// A kick of `rate` rad/s on the last link's rate at `at` s (`--push-at`, `--push-rad-s`).
    pub fn push(mut self, at: f64, rate: f64) -> Self {
        self.push = Some(Push { at, rate });
        self
    }

    /// Relative tolerance of the integration (default 1e-10; absolute 1e-12).
    pub fn rtol(mut self, rtol: f64) -> Self {
        self.rtol = rtol;
        self
    }

    /// Keeps the trajectory (the start and every accepted step, at most `(tf + settle)/400`
    /// apart) in [`Run::samples`](crate::Run::samples) (default off).
    pub fn record(mut self, on: bool) -> Self {
        self.record = on;
        self
    }

    /// The settle time, s.
    pub fn settle_value(&self) -> f64 {
        self.settle
    }

    /// The sampling rate, Hz (`None`: continuous).
    pub fn rate_value(&self) -> Option<f64> {
        self.rate_hz
    }

    /// The noise standard deviation, rad.
    pub fn noise_value(&self) -> f64 {
        self.noise_std
    }

    /// The seed.
    pub fn seed_value(&self) -> u64 {
        self.seed
    }

    /// The initial angles, rad.
    pub fn theta0_value(&self) -> &[f64] {
        &self.theta0
    }

    /// The controller samples of a run of a move of `tf` s (0 for a continuous controller).
    pub fn control_steps(&self, tf: f64) -> f64 {
        self.rate_hz.map_or(0.0, |hz| hz * (tf + self.settle))
    }

    /// The settings checked for a move of `tf` s on `plant` (the true plant), with the bounds
    /// on the work of a run: at most [`MAX_CONTROL_STEPS`] samples and a settle of at most
    /// [`MAX_SETTLE_PERIODS`] periods of the slowest mode.
    pub fn check(&self, plant: &(impl Plant + ?Sized), tf: f64) -> Result<(), TrackError> {
        let n = plant.coordinates();
        non_negative("settle", self.settle)?;
        let period = std::f64::consts::TAU / PlantScales::of(plant).omega;
        if self.settle > MAX_SETTLE_PERIODS * period {
            return Err(TrackError::InvalidInput {
                name: "settle",
                value: self.settle,
                reason: "at most 100 periods of the plant's slowest mode",
            });
        }
        if let Some(hz) = self.rate_hz {
            positive("rate", hz)?;
            if self.control_steps(tf) > MAX_CONTROL_STEPS {
                return Err(TrackError::InvalidInput {
                    name: "rate",
                    value: hz,
                    reason: "rate × (tf + settle) exceeds 1000000 controller samples per run",
                });
            }
        }
        non_negative("delay", self.delay)?;
        if let Some(a) = self.drive.a_max {
            positive("drive_a_max", a)?;
        }
        if let Some(v) = self.drive.v_max {
            positive("drive_v_max", v)?;
        }
        non_negative("noise", self.noise_std)?;
        positive("rtol", self.rtol)?;
        if self.rate_hz.is_none() && self.delay > 0.0 {
            return Err(TrackError::InvalidInput {
                name: "delay",
                value: self.delay,
                reason: "a delay needs a sampled controller (a rate)",
            });
        }
        if self.rate_hz.is_none() && self.noise_std > 0.0 {
            return Err(TrackError::InvalidInput {
                name: "noise",
                value: self.noise_std,
                reason: "sensor noise is drawn once per sample: it needs a rate",
            });
        }
        if self.theta0.len() > n {
            return Err(TrackError::Dimension(format!(
                "{} initial angles for {n} links",
                self.theta0.len()
            )));
        }
        for &t in &self.theta0 {
            if !t.is_finite() {
                return Err(TrackError::InvalidInput {
                    name: "theta0",
                    value: t,
                    reason: "must be finite",
                });
            }
        }
        if self.omega0.len() > n {
            return Err(TrackError::Dimension(format!(
                "{} initial rates for {n} links",
                self.omega0.len()
            )));
        }
        for (name, v) in [("x0", self.cart0[0]), ("v0", self.cart0[1])]
            .into_iter()
            .chain(self.omega0.iter().map(|&w| ("omega0", w)))
        {
            if !v.is_finite() {
                return Err(TrackError::InvalidInput {
                    name,
                    value: v,
                    reason: "must be finite",
                });
            }
        }
        if let Some(p) = self.push {
            non_negative("push_at", p.at)?;
            if !p.rate.is_finite() {
                return Err(TrackError::InvalidInput {
                    name: "push_rad_s",
                    value: p.rate,
                    reason: "must be finite",
                });
            }
        }
        Ok(())
    }
}
