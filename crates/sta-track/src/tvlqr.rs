//! Time-varying LQR along a designed move (`docs/theory.md` §9, (T9.2)–(T9.3)): the exact plant
//! linearised along the design's reference, the Riccati differential equation integrated
//! backwards from the infinite-horizon solution at the target, the gains stored densely
//! (cubic Hermite in `S` between the integrator's steps), and the two-degree-of-freedom law
//! `u = u_ff(t) − R⁻¹B(t)ᵀS(t) (x − x_nom(t))`; after `tf`, the time-invariant LQR at the target.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use sta_core::{CartMotion, Plant, MAX_COORDINATES};

use crate::controller::{check_state, Controller, Lqr};
use crate::error::{positive, TrackError};
use crate::hoist::Rope;
use crate::model::{input_column, linearise_into, Weights, MAX_STATE};
use crate::ode::{integrate, Tolerances};

/// Settings of the time-varying LQR.
///
/// ```
/// use sta_track::{TvlqrSettings, Weights};
/// let s = TvlqrSettings::default().weights(Weights::default().q_angle(10.0)).rtol(1e-9);
/// assert_eq!(s.rtol_value(), 1e-9);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TvlqrSettings {
    weights: Weights,
    rtol: f64,
    nodes: usize,
}

impl Default for TvlqrSettings {
    /// Default weights ([`Weights::default`]), Riccati relative tolerance 1e-8, and at least
    /// 20 stored nodes over the move (the integrator's step is at most `tf/20`).
    fn default() -> Self {
        Self {
            weights: Weights::default(),
            rtol: 1e-8,
            nodes: 20,
        }
    }
}

impl TvlqrSettings {
    /// The LQR weights (shared with the terminal and the baseline regulators).
    pub fn weights(mut self, weights: Weights) -> Self {
        self.weights = weights;
        self
    }

    /// Relative tolerance of the Riccati integration (default 1e-8).
    pub fn rtol(mut self, rtol: f64) -> Self {
        self.rtol = rtol;
        self
    }

    /// The least number of stored nodes over `[0, tf]` (default 20; the integrator's own steps
    /// add more where `S` changes fast).
    pub fn nodes(mut self, nodes: usize) -> Self {
        self.nodes = nodes;
        self
    }

    /// The weights.
    pub fn weights_value(&self) -> &Weights {
        &self.weights
    }

    /// The Riccati relative tolerance.
    pub fn rtol_value(&self) -> f64 {
        self.rtol
    }
}

/// Feedforward plus time-varying LQR along a designed motion (a [`Controller`]).
///
/// ```
/// use std::sync::Arc;
/// use sta_core::{bases, LinearDesign, Move, Pendulum};
/// use sta_track::{Tvlqr, TvlqrSettings};
/// let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, bases::from_name("poly7")?).solve()?;
/// let tracker = Tvlqr::new(Arc::new(design), &TvlqrSettings::default())?;
/// let mut k = [0.0; 4];
/// tracker.gain(3.0, &mut k);
/// // at tf the gain is the terminal regulator's
/// tracker.gain(6.0, &mut k);
/// assert!((k[2] - tracker.terminal().gain()[2]).abs() < 1e-6 * k[2].abs());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct Tvlqr {
    motion: Arc<dyn CartMotion>,
    tf: f64,
    n: usize,
    r: f64,
    terminal: Lqr,
    /// Node times, increasing from 0 to tf.
    times: Vec<f64>,
    /// `S` at each node, row-major `m²` each.
    s: Vec<f64>,
    /// `dS/dt` at each node.
    ds: Vec<f64>,
    evaluations: u32,
    /// The rope of a hoisting move: the model the gains are computed on (`docs/theory.md`
    /// §11.1).
    rope: Option<Rope>,
}

impl std::fmt::Debug for Tvlqr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tvlqr")
            .field("motion", &self.motion.label())
            .field("tf", &self.tf)
            .field("nodes", &self.times.len())
            .finish()
    }
}

impl Tvlqr {
    /// Linearises the design plant of `motion` along its reference (cart trajectory, designed
    /// angles and rates from [`CartMotion::reference`], `u_ff = x0''`), solves the CARE at the
    /// target for `S(tf) = S_∞`, and integrates (T9.3) backwards to 0 with DOP853.
    pub fn new(motion: Arc<dyn CartMotion>, settings: &TvlqrSettings) -> Result<Self, TrackError> {
        let tf = positive("tf", motion.duration())?;
        let rtol = positive("rtol", settings.rtol)?;
        // a hoisting crane is linearised with the rope's length at t; the terminal regulator
        // holds the load on the final length, and the weights are its scales so that S(tf)
        // is the terminal's own
        let rope = Rope::of(&*motion);
        let final_pendulum = rope.as_ref().map(Rope::final_pendulum).transpose()?;
        let plant: &dyn Plant = match &final_pendulum {
            Some(p) => p,
            None => motion.plant(),
        };
        let m = check_state(plant)?;
        let n = plant.coordinates();
        let target = motion.cart(tf).position;
        let terminal = Lqr::at_rest(plant, &settings.weights, target)?;
        let (q, r) = settings.weights.matrices(plant)?;
        let qd: Vec<f64> = (0..m).map(|i| q[(i, i)]).collect();
        let s_final: Vec<f64> = terminal.care().s.transpose().iter().copied().collect();
        let scale = s_final.iter().fold(0.0f64, |a, v| a.max(v.abs()));

        let mut a = vec![0.0; m * m];
        let mut b = vec![0.0; m];
        let mut sa = vec![0.0; m * m];
        let mut sb = vec![0.0; m];
        let mut reference = [[0.0; 3]; MAX_COORDINATES];
        let mut rq = [0.0; MAX_COORDINATES];
        let mut rqd = [0.0; MAX_COORDINATES];
        // dS/ds with s = tf − t: AᵀS + SA − (SB)(SB)ᵀ/R + Q, symmetrised
        let mut rhs = |s: f64, y: &[f64], dy: &mut [f64]| {
            let t = (tf - s).clamp(0.0, tf);
            let u = motion.acceleration(t);
            motion.reference(t, &mut reference[..n]);
            for i in 0..n {
                rq[i] = reference[i][0];
                rqd[i] = reference[i][1];
            }
            match &rope {
                Some(r) => r.linearise_into(t, rq[0], u, &mut a, &mut b),
                None => linearise_into(plant, &rq[..n], &rqd[..n], u, &mut a, &mut b),
            }
            for i in 0..m {
                let mut acc_b = 0.0;
                for k in 0..m {
                    acc_b += y[i * m + k] * b[k];
                }
                sb[i] = acc_b;
                for j in 0..m {
                    let mut acc = 0.0;
                    for k in 0..m {
                        acc += y[i * m + k] * a[k * m + j];
                    }
                    sa[i * m + j] = acc;
                }
            }
            for i in 0..m {
                for j in i..m {
                    let mut v = sa[i * m + j] + sa[j * m + i] - sb[i] * sb[j] / r;
                    if i == j {
                        v += qd[i];
                    }
                    dy[i * m + j] = v;
                    dy[j * m + i] = v;
                }
            }
        };
        let tol = Tolerances {
            rtol,
            atol: rtol * scale.max(f64::MIN_POSITIVE),
            h_max: tf / settings.nodes.max(2) as f64,
            max_steps: 1_000_000,
        };
        let mut times = vec![tf];
        let mut s_nodes = s_final.clone();
        let mut ds_nodes = vec![0.0; m * m];
        rhs(0.0, &s_final, &mut ds_nodes);
        ds_nodes.iter_mut().for_each(|v| *v = -*v);
        let mut y = s_final.clone();
        let evaluations = integrate(&mut rhs, 0.0, tf, &mut y, &tol, &mut |s, y, dy| {
            times.push(tf - s);
            s_nodes.extend_from_slice(y);
            ds_nodes.extend(dy.iter().map(|v| -v));
            false
        })
        .map_err(|e| TrackError::Integration {
            what: "Riccati equation",
            reason: e.to_string(),
        })?;
        // increasing time
        let count = times.len();
        times.reverse();
        let reverse = |v: Vec<f64>| -> Vec<f64> {
            let mut out = Vec::with_capacity(v.len());
            for k in (0..count).rev() {
                out.extend_from_slice(&v[k * m * m..(k + 1) * m * m]);
            }
            out
        };
        let s = reverse(s_nodes);
        let ds = reverse(ds_nodes);
        if let Some(first) = times.first_mut() {
            *first = 0.0;
        }
        Ok(Self {
            motion,
            tf,
            n,
            r,
            terminal,
            times,
            s,
            ds,
            evaluations,
            rope,
        })
    }

    /// The rope of a hoisting move, when the tracker's model is the hoisting crane.
    pub(crate) fn rope(&self) -> Option<&Rope> {
        self.rope.as_ref()
    }

    /// The regulator that holds the target after `tf` (its `S` is the terminal weight).
    pub fn terminal(&self) -> &Lqr {
        &self.terminal
    }

    /// Number of stored nodes of `S(t)`.
    pub fn nodes(&self) -> usize {
        self.times.len()
    }

    /// Right-hand-side evaluations spent on the Riccati equation.
    pub fn evaluations(&self) -> u32 {
        self.evaluations
    }

    /// The motion tracked.
    pub fn motion(&self) -> &Arc<dyn CartMotion> {
        &self.motion
    }

    /// Number of state components `2n + 2`.
    pub fn state_size(&self) -> usize {
        2 * self.n + 2
    }

    /// Hermite interpolation of row `row` of `S(t)` into `out` (`t` clamped to `[0, tf]`).
    fn s_row(&self, t: f64, row: usize, out: &mut [f64]) {
        let m = self.state_size();
        let t = t.clamp(0.0, self.tf);
        let last = self.times.len() - 1;
        let i = match self.times.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => i.min(last.saturating_sub(1)),
            Err(i) => i.saturating_sub(1).min(last.saturating_sub(1)),
        };
        if last == 0 {
            out[..m].copy_from_slice(&self.s[row * m..(row + 1) * m]);
            return;
        }
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let h = t1 - t0;
        let tau = if h > 0.0 { (t - t0) / h } else { 0.0 };
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = (t3 - 2.0 * t2 + tau) * h;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = (t3 - t2) * h;
        let (a, b) = (i * m * m + row * m, (i + 1) * m * m + row * m);
        for (j, o) in out.iter_mut().enumerate().take(m) {
            *o = h00 * self.s[a + j]
                + h10 * self.ds[a + j]
                + h01 * self.s[b + j]
                + h11 * self.ds[b + j];
        }
    }

    /// `S(t)` (row-major `m²`, `m = 2n + 2`), interpolated, into `out` (left untouched when
    /// shorter than `m²`).
    pub fn riccati(&self, t: f64, out: &mut [f64]) {
        let m = self.state_size();
        if out.len() < m * m {
            return;
        }
        for row in 0..m {
            self.s_row(t, row, &mut out[row * m..(row + 1) * m]);
        }
    }

    /// The nominal state `x_nom(t)` into `x` (length `2n + 2`; left untouched when shorter)
    /// and returns `u_ff(t)`; the target at rest after `tf`.
    pub fn nominal(&self, t: f64, x: &mut [f64]) -> f64 {
        let n = self.n;
        if x.len() < 2 * n + 2 {
            return self.motion.acceleration(t.clamp(0.0, self.tf));
        }
        if t >= self.tf {
            x[..2 * n + 2].iter_mut().for_each(|v| *v = 0.0);
            x[0] = self.terminal.target();
            return 0.0;
        }
        let t = t.max(0.0);
        let cart = self.motion.cart(t);
        let mut reference = [[0.0; 3]; MAX_COORDINATES];
        self.motion.reference(t, &mut reference[..n]);
        x[0] = cart.position;
        x[1] = cart.velocity;
        for i in 0..n {
            x[2 + i] = reference[i][0];
            x[2 + n + i] = reference[i][1];
        }
        cart.acceleration
    }

    /// The gain row `K(t) = R⁻¹B(t)ᵀS(t)` into `k` (length `2n + 2`; left untouched when
    /// shorter); the terminal gain after `tf`.
    pub fn gain(&self, t: f64, k: &mut [f64]) {
        let m = self.state_size();
        if k.len() < m {
            return;
        }
        if t >= self.tf {
            k[..m].copy_from_slice(self.terminal.gain());
            return;
        }
        let mut x = [0.0; MAX_STATE];
        let u = self.nominal(t, &mut x);
        self.gain_at(t, &x, u, k);
    }

    fn gain_at(&self, t: f64, x_nom: &[f64], u_ff: f64, k: &mut [f64]) {
        let (n, m) = (self.n, self.state_size());
        let mut b = [0.0; MAX_STATE];
        match &self.rope {
            Some(r) => r.input_column(t, x_nom[2], &mut b[..m]),
            None => input_column(
                self.motion.plant(),
                &x_nom[2..2 + n],
                &x_nom[2 + n..m],
                u_ff,
                &mut b[..m],
            ),
        }
        let mut row = [0.0; MAX_STATE];
        k[..m].iter_mut().for_each(|v| *v = 0.0);
        for (i, &bi) in b[..m].iter().enumerate() {
            if bi == 0.0 {
                continue;
            }
            // S is symmetric: (BᵀS)_j = Σ_i B_i S_ij
            self.s_row(t, i, &mut row[..m]);
            for j in 0..m {
                k[j] += bi * row[j] / self.r;
            }
        }
    }
}

impl Controller for Tvlqr {
    fn name(&self) -> String {
        "feedforward + TVLQR".into()
    }

    fn control(&self, t: f64, x: &[f64]) -> f64 {
        if t >= self.tf {
            return self.terminal.feedback_at_rest(x);
        }
        let m = self.state_size();
        let mut nominal = [0.0; MAX_STATE];
        let u_ff = self.nominal(t, &mut nominal);
        let mut k = [0.0; MAX_STATE];
        self.gain_at(t.max(0.0), &nominal, u_ff, &mut k);
        let mut u = u_ff;
        // a state of another size (a mismatched plant) is never indexed past its end
        for ((kj, xj), nj) in k[..m].iter().zip(x).zip(&nominal[..m]) {
            u -= kj * (xj - nj);
        }
        u
    }
}
