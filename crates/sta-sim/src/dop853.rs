//! The crate's own DOP853 stepper, for a state of any dimension: the explicit Runge–Kutta
//! method of Dormand and Prince of order 8 with embedded error estimators of orders 5 and 3, its
//! step-size controller and initial-step heuristic, as in Hairer's Fortran code `DOP853`
//! (E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Springer 1993, §II.5 and §II.10; `docs/theory.md` §6, the integrator behind (T1.1), (T6.1)
//! and (T7.1)).
//!
//! Time is the true independent variable (stage 12 is evaluated at `t + h`, c₁₂ = 1) and every
//! coefficient is a `const`. The state is any [`State`]: a fixed-size `[f64; D]` (kept on the
//! stack, the loops unrolled: the simulator's pendulum and chains) or a `Vec<f64>` of any
//! length (variational equations, closed-loop systems), whose stage buffers are allocated once
//! per integration. Nothing is allocated per step. After every accepted step the caller's
//! callback receives a [`Step`]: both ends of the step with their derivatives, and the
//! interpolants built from them (cubic Hermite for any component, quintic Hermite for a
//! second-order system), so that values between steps cost no extra evaluation.
//!
//! ```
//! use sta_sim::dop853::{integrate_steps, Settings};
//! // a dynamic-size state: three uncoupled oscillators y_i'' = −i² y_i, written [y, y']
//! let n = 3;
//! let s = Settings { rtol: 1e-12, atol: 1e-14, h_max: 1.0, max_steps: 10_000 };
//! let y0: Vec<f64> = (0..2 * n).map(|i| if i < n { 0.0 } else { 1.0 }).collect();
//! let mut at_half = vec![0.0; 2 * n];
//! integrate_steps(
//!     |_t, y: &Vec<f64>, dy: &mut Vec<f64>| {
//!         for i in 0..n {
//!             let w = (i + 1) as f64;
//!             dy[i] = y[n + i];
//!             dy[n + i] = -w * w * y[i];
//!         }
//!     },
//!     0.0, 1.0, y0, &s,
//!     |step| {
//!         if step.t0 <= 0.5 && 0.5 <= step.t {
//!             for i in 0..n {
//!                 // dense output between the step's ends
//!                 at_half[i] = step.second_order(i).value(0.5);
//!             }
//!         }
//!         false
//!     },
//! )?;
//! for i in 0..n {
//!     let w = (i + 1) as f64;
//!     assert!((at_half[i] - (0.5 * w).sin() / w).abs() < 1e-6);
//! }
//! # Ok::<(), sta_sim::dop853::Failure>(())
//! ```

// The coefficients are Hairer's, digit for digit, beyond what an f64 holds.
#![allow(clippy::excessive_precision)]

use std::fmt;

/// Settings of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step.
    pub h_max: f64,
    /// Budget of steps (accepted and rejected).
    pub max_steps: u32,
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected steps (the first step's rejections are not counted, as in Hairer's code).
    pub rejected: u32,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The step budget was spent before the end.
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Steps taken.
        steps: u32,
    },
    /// The step became negligible against `t`.
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The stiffness test failed 15 times in a row.
    Stiff {
        /// Time reached.
        t: f64,
    },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            // the time is part of the error that wraps this one; "x" in ode_solvers' wording
            // is the independent variable, which here is time
            Failure::TooManySteps { t, steps } => {
                write!(f, "needs more than {steps} steps (stopped at t = {t:e} s)")
            }
            Failure::StepSizeUnderflow { t } => {
                write!(f, "the step size underflowed at t = {t:e} s")
            }
            Failure::Stiff { t } => write!(f, "the problem became stiff at t = {t:e} s"),
        }
    }
}

impl std::error::Error for Failure {}

/// The step-size controller of `DOP853` with β = 0: `h_new = h / clamp(err^(1/8) / 0.9)`,
/// the factor limited to [1/6, 1/0.333].
const SAFETY: f64 = 0.9;
const FACC1: f64 = 1.0 / 0.333;
const FACC2: f64 = 1.0 / 6.0;
const UROUND: f64 = f64::EPSILON;
/// Stiffness test every `NSTIFF` accepted steps, threshold on |h λ|.
const NSTIFF: u32 = 1000;
const STIFF_HLAMB: f64 = 6.1;

/// The nodes `c_i`, i = 1..=12 (Hairer's `C2`…`C11`; c₁ = 0, c₁₂ = 1).
pub const C: [f64; 12] = [
    0.0,
    0.526001519587677318785587544488E-01,
    0.789002279381515978178381316732E-01,
    0.118350341907227396726757197510E+00,
    0.281649658092772603273242802490E+00,
    0.333333333333333333333333333333E+00,
    0.25E+00,
    0.307692307692307692307692307692E+00,
    0.651282051282051282051282051282E+00,
    0.6E+00,
    0.857142857142857142857142857142E+00,
    1.0,
];

const A21: f64 = 5.26001519587677318785587544488E-2;
const A31: f64 = 1.97250569845378994544595329183E-2;
const A32: f64 = 5.91751709536136983633785987549E-2;
const A41: f64 = 2.95875854768068491816892993775E-2;
const A43: f64 = 8.87627564304205475450678981324E-2;
const A51: f64 = 2.41365134159266685502369798665E-1;
const A53: f64 = -8.84549479328286085344864962717E-1;
const A54: f64 = 9.24834003261792003115737966543E-1;
const A61: f64 = 3.7037037037037037037037037037E-2;
const A64: f64 = 1.70828608729473871279604482173E-1;
const A65: f64 = 1.25467687566822425016691814123E-1;
const A71: f64 = 3.7109375E-2;
const A74: f64 = 1.70252211019544039314978060272E-1;
const A75: f64 = 6.02165389804559606850219397283E-2;
const A76: f64 = -1.7578125E-2;
const A81: f64 = 3.70920001185047927108779319836E-2;
const A84: f64 = 1.70383925712239993810214054705E-1;
const A85: f64 = 1.07262030446373284651809199168E-1;
const A86: f64 = -1.53194377486244017527936158236E-2;
const A87: f64 = 8.27378916381402288758473766002E-3;
const A91: f64 = 6.24110958716075717114429577812E-1;
const A94: f64 = -3.36089262944694129406857109825E0;
const A95: f64 = -8.68219346841726006818189891453E-1;
const A96: f64 = 2.75920996994467083049415600797E1;
const A97: f64 = 2.01540675504778934086186788979E1;
const A98: f64 = -4.34898841810699588477366255144E1;
const A101: f64 = 4.77662536438264365890433908527E-1;
const A104: f64 = -2.48811461997166764192642586468E0;
const A105: f64 = -5.90290826836842996371446475743E-1;
const A106: f64 = 2.12300514481811942347288949897E1;
const A107: f64 = 1.52792336328824235832596922938E1;
const A108: f64 = -3.32882109689848629194453265587E1;
const A109: f64 = -2.03312017085086261358222928593E-2;
const A111: f64 = -9.3714243008598732571704021658E-1;
const A114: f64 = 5.18637242884406370830023853209E0;
const A115: f64 = 1.09143734899672957818500254654E0;
const A116: f64 = -8.14978701074692612513997267357E0;
const A117: f64 = -1.85200656599969598641566180701E1;
const A118: f64 = 2.27394870993505042818970056734E1;
const A119: f64 = 2.49360555267965238987089396762E0;
const A1110: f64 = -3.0467644718982195003823669022E0;
const A121: f64 = 2.27331014751653820792359768449E0;
const A124: f64 = -1.05344954667372501984066689879E1;
const A125: f64 = -2.00087205822486249909675718444E0;
const A126: f64 = -1.79589318631187989172765950534E1;
const A127: f64 = 2.79488845294199600508499808837E1;
const A128: f64 = -2.85899827713502369474065508674E0;
const A129: f64 = -8.87285693353062954433549289258E0;
const A1210: f64 = 1.23605671757943030647266201528E1;
const A1211: f64 = 6.43392746015763530355970484046E-1;

/// The coupling coefficients `a_ij` as a lower-triangular 12 × 12 matrix (row i, column j,
/// zero-based), for checks; the stepper uses the named constants.
pub const A: [[f64; 12]; 12] = {
    let mut a = [[0.0; 12]; 12];
    a[1][0] = A21;
    a[2][0] = A31;
    a[2][1] = A32;
    a[3][0] = A41;
    a[3][2] = A43;
    a[4][0] = A51;
    a[4][2] = A53;
    a[4][3] = A54;
    a[5][0] = A61;
    a[5][3] = A64;
    a[5][4] = A65;
    a[6][0] = A71;
    a[6][3] = A74;
    a[6][4] = A75;
    a[6][5] = A76;
    a[7][0] = A81;
    a[7][3] = A84;
    a[7][4] = A85;
    a[7][5] = A86;
    a[7][6] = A87;
    a[8][0] = A91;
    a[8][3] = A94;
    a[8][4] = A95;
    a[8][5] = A96;
    a[8][6] = A97;
    a[8][7] = A98;
    a[9][0] = A101;
    a[9][3] = A104;
    a[9][4] = A105;
    a[9][5] = A106;
    a[9][6] = A107;
    a[9][7] = A108;
    a[9][8] = A109;
    a[10][0] = A111;
    a[10][3] = A114;
    a[10][4] = A115;
    a[10][5] = A116;
    a[10][6] = A117;
    a[10][7] = A118;
    a[10][8] = A119;
    a[10][9] = A1110;
    a[11][0] = A121;
    a[11][3] = A124;
    a[11][4] = A125;
    a[11][5] = A126;
    a[11][6] = A127;
    a[11][7] = A128;
    a[11][8] = A129;
    a[11][9] = A1210;
    a[11][10] = A1211;
    a
};

/// The weights `b_i` of the 8th-order solution.
pub const B: [f64; 12] = [
    5.42937341165687622380535766363E-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566E0,
    1.89151789931450038304281599044E0,
    -5.8012039600105847814672114227E0,
    3.1116436695781989440891606237E-1,
    -1.52160949662516078556178806805E-1,
    2.01365400804030348374776537501E-1,
    4.47106157277725905176885569043E-2,
];

/// `b_i − b̂_i` of the embedded 5th-order solution (Hairer's `ER1`…`ER12`).
pub const E5: [f64; 12] = [
    0.1312004499419488073250102996E-01,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753E+01,
    -0.4957589496572501915214079952E+00,
    0.1664377182454986536961530415E+01,
    -0.3503288487499736816886487290E+00,
    0.3341791187130174790297318841E+00,
    0.8192320648511571246570742613E-01,
    -0.2235530786388629525884427845E-01,
];

/// Weights of the 3rd-order solution on the stages 1, 9 and 12 (Hairer's `BHH1`…`BHH3`).
pub const BHH: [f64; 3] = [
    0.244094488188976377952755905512E+00,
    0.733846688281611857341361741547E+00,
    0.220588235294117647058823529412E-01,
];

/// A state vector the stepper can integrate: a fixed-size array or a `Vec<f64>`.
///
/// Implemented for `[f64; D]` (any `D`, kept on the stack) and `Vec<f64>` (any length, fixed
/// for the whole integration).
pub trait State: Clone {
    /// The components.
    fn as_slice(&self) -> &[f64];
    /// The components, mutably.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// A state of the same dimension with every component zero.
    fn zeros_like(&self) -> Self;
}

impl<const D: usize> State for [f64; D] {
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
    #[inline(always)]
    fn zeros_like(&self) -> Self {
        [0.0; D]
    }
}

impl State for Vec<f64> {
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
    fn zeros_like(&self) -> Self {
        vec![0.0; self.len()]
    }
}

/// One accepted step `[t0, t]`, as the callback of [`integrate_steps`] sees it: the state and
/// its derivative `f(t, y)` at both ends (`f` at the end is the next step's first stage, so it
/// costs nothing), and the interpolants they define.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a, S> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step (the new current time).
    pub t: f64,
    /// State at `t0`.
    pub y0: &'a S,
    /// State at `t`.
    pub y: &'a S,
    /// `f(t0, y0)`.
    pub f0: &'a S,
    /// `f(t, y)`.
    pub f: &'a S,
}

impl<S: State> Step<'_, S> {
    /// The step size `t − t0`.
    pub fn h(&self) -> f64 {
        self.t - self.t0
    }

    /// Component `i` at `s ∈ [t0, t]` by cubic Hermite interpolation of the values and
    /// derivatives at both ends (error O(h⁴); works for any system).
    pub fn cubic(&self, i: usize, s: f64) -> f64 {
        let h = self.h();
        let (y0, y1) = (self.y0.as_slice()[i], self.y.as_slice()[i]);
        let (f0, f1) = (self.f0.as_slice()[i] * h, self.f.as_slice()[i] * h);
        let x = if h != 0.0 { (s - self.t0) / h } else { 1.0 };
        let d = y1 - y0;
        // y0 + x (f0 + x ((3d − 2f0 − f1) + x (f0 + f1 − 2d)))
        y0 + x * (f0 + x * ((3.0 * d - 2.0 * f0 - f1) + x * (f0 + f1 - 2.0 * d)))
    }

    /// Every component at `s ∈ [t0, t]` by cubic Hermite interpolation, into `out`.
    pub fn cubic_into(&self, s: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.cubic(i, s);
        }
    }

    /// For a second-order system laid out as `y = [q, q']` (`n` = half the dimension,
    /// `f = [q', q'']`): the quintic Hermite interpolant of `q_i` from `q_i, q_i', q_i''` at
    /// both ends (error O(h⁶)), with its rate, its maximum and level crossings.
    pub fn second_order(&self, i: usize) -> crate::Quintic {
        let n = self.y.as_slice().len() / 2;
        let (y0, y1) = (self.y0.as_slice(), self.y.as_slice());
        let (f0, f1) = (self.f0.as_slice(), self.f.as_slice());
        crate::Quintic::new(
            self.t0,
            self.h(),
            [y0[i], y0[n + i], f0[n + i]],
            [y1[i], y1[n + i], f1[n + i]],
        )
    }
}

/// `out = y + Σ (h c_j)·k_j` component-wise, summed oldest stage first: the newest stage, on
/// which the next evaluation waits, enters last through one multiply and one add (the products
/// `h c` and the older partial sums are ready before it).
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn stage<const M: usize>(out: &mut [f64], y: &[f64], h: f64, c: [f64; M], k: [&[f64]; M]) {
    let n = out.len();
    let mut hc = [0.0; M];
    for j in 0..M {
        hc[j] = h * c[j];
    }
    out.copy_from_slice(&y[..n]);
    // the same sum per component, oldest stage first; each stage slice is cut to `n` once, so
    // the inner loop has no bounds check (and, for a fixed-size state, is fully unrolled)
    for j in 0..M {
        let kj = &k[j][..n];
        for i in 0..n {
            out[i] += hc[j] * kj[i];
        }
    }
}

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `tf > t0`, calling `solout(t, y, f(t, y))`
/// after every accepted step; `solout` returning `true` stops the run (successfully). `f`
/// writes `y'` into its last argument.
///
/// The step-size control is `DOP853`'s: the error norm mixes the 5th- and 3rd-order estimates
/// (`err₅² / (err₅² + 0.01 err₃²)` weighting), safety factor 0.9, step ratio within
/// [0.333, 6], no PI term (β = 0), the initial step from Hairer's `HINIT`, and the stiffness
/// test every 1000 accepted steps. Returns the counters, or why it stopped early. See
/// [`integrate_steps`] for a callback that sees the whole step (dense output).
///
/// ```
/// use sta_sim::dop853::{integrate, Settings};
/// // y'' = −y from (0, 1): y(π) = 0, y'(π) = −1
/// let s = Settings { rtol: 1e-12, atol: 1e-14, h_max: 1.0, max_steps: 1000 };
/// let mut end = [0.0; 2];
/// integrate(
///     |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
///     0.0, std::f64::consts::PI, [0.0, 1.0], &s,
///     |_t, y, _dy| {
///         end = *y;
///         false
///     },
/// )?;
/// assert!(end[0].abs() < 1e-11 && (end[1] + 1.0).abs() < 1e-11);
/// # Ok::<(), sta_sim::dop853::Failure>(())
/// ```
#[inline]
pub fn integrate<S, F, O>(
    f: F,
    t0: f64,
    tf: f64,
    y0: S,
    settings: &Settings,
    mut solout: O,
) -> Result<Counts, Failure>
where
    S: State,
    F: FnMut(f64, &S, &mut S),
    O: FnMut(f64, &S, &S) -> bool,
{
    integrate_steps(f, t0, tf, y0, settings, |step| {
        solout(step.t, step.y, step.f)
    })
}

/// [`integrate`] with a callback that receives each accepted [`Step`] whole: both ends, their
/// derivatives and the interpolants between them. Returning `true` stops the run.
///
/// The state's dimension is fixed by `y0`; a `Vec<f64>` state has its 14 stage buffers
/// allocated here once, a `[f64; D]` keeps them on the stack.
#[inline]
pub fn integrate_steps<S, F, O>(
    mut f: F,
    t0: f64,
    tf: f64,
    y0: S,
    settings: &Settings,
    mut solout: O,
) -> Result<Counts, Failure>
where
    S: State,
    F: FnMut(f64, &S, &mut S),
    O: FnMut(&Step<'_, S>) -> bool,
{
    let Settings {
        rtol,
        atol,
        h_max,
        max_steps,
    } = *settings;
    let h_max = h_max.abs();
    let mut counts = Counts::default();
    let mut t = t0;
    let mut y = y0;
    let z = y.zeros_like();
    let (mut k1, mut k2, mut k3, mut k4) = (z.clone(), z.clone(), z.clone(), z.clone());
    let (mut k5, mut k6, mut k7, mut k8) = (z.clone(), z.clone(), z.clone(), z.clone());
    let (mut k9, mut k10, mut k11, mut k12) = (z.clone(), z.clone(), z.clone(), z.clone());
    let (mut k13, mut y_new, mut y12) = (z.clone(), z.clone(), z.clone());
    let mut ys = z;
    f(t, &y, &mut k1);
    let mut h = hinit(&mut f, t, &y, &k1, &mut ys, &mut k2, h_max, rtol, atol);
    counts.evaluations += 2;

    let (mut reject, mut last) = (false, false);
    let mut n_step = 0u32;
    let (mut iasti, mut nonsti) = (0u32, 0u32);
    loop {
        if n_step >= max_steps {
            return Err(Failure::TooManySteps { t, steps: n_step });
        }
        if 0.1 * h.abs() <= UROUND * t.abs() {
            return Err(Failure::StepSizeUnderflow { t });
        }
        if t + 1.01 * h - tf > 0.0 {
            h = tf - t;
            last = true;
        }
        n_step += 1;

        macro_rules! eval {
            ($k:ident, $c:expr; $($a:expr, $kk:ident);+) => {{
                stage(ys.as_mut_slice(), y.as_slice(), h, [$($a),+], [$($kk.as_slice()),+]);
                f(t + $c * h, &ys, &mut $k);
            }};
        }
        eval!(k2, C[1]; A21, k1);
        eval!(k3, C[2]; A31, k1; A32, k2);
        eval!(k4, C[3]; A41, k1; A43, k3);
        eval!(k5, C[4]; A51, k1; A53, k3; A54, k4);
        eval!(k6, C[5]; A61, k1; A64, k4; A65, k5);
        eval!(k7, C[6]; A71, k1; A74, k4; A75, k5; A76, k6);
        eval!(k8, C[7]; A81, k1; A84, k4; A85, k5; A86, k6; A87, k7);
        eval!(k9, C[8]; A91, k1; A94, k4; A95, k5; A96, k6; A97, k7; A98, k8);
        eval!(k10, C[9]; A101, k1; A104, k4; A105, k5; A106, k6; A107, k7; A108, k8; A109, k9);
        eval!(k11, C[10]; A111, k1; A114, k4; A115, k5; A116, k6; A117, k7; A118, k8; A119, k9;
            A1110, k10);
        let t_new = t + h;
        stage(
            y12.as_mut_slice(),
            y.as_slice(),
            h,
            [A121, A124, A125, A126, A127, A128, A129, A1210, A1211],
            [
                k1.as_slice(),
                k4.as_slice(),
                k5.as_slice(),
                k6.as_slice(),
                k7.as_slice(),
                k8.as_slice(),
                k9.as_slice(),
                k10.as_slice(),
                k11.as_slice(),
            ],
        );
        f(t_new, &y12, &mut k12);
        counts.evaluations += 11;

        let (mut err5, mut err3) = (0.0, 0.0);
        {
            let n = y.as_slice().len();
            let (yv, yn) = (&y.as_slice()[..n], &mut y_new.as_mut_slice()[..n]);
            let (k1, k6, k7, k8) = (
                &k1.as_slice()[..n],
                &k6.as_slice()[..n],
                &k7.as_slice()[..n],
                &k8.as_slice()[..n],
            );
            let (k9, k10, k11, k12) = (
                &k9.as_slice()[..n],
                &k10.as_slice()[..n],
                &k11.as_slice()[..n],
                &k12.as_slice()[..n],
            );
            for i in 0..n {
                let incr = B[0] * k1[i]
                    + B[5] * k6[i]
                    + B[6] * k7[i]
                    + B[7] * k8[i]
                    + B[8] * k9[i]
                    + B[9] * k10[i]
                    + B[10] * k11[i]
                    + B[11] * k12[i];
                let y_i = yv[i] + h * incr;
                yn[i] = y_i;
                let sk = atol + rtol * yv[i].abs().max(y_i.abs());
                let e3 = incr - BHH[0] * k1[i] - BHH[1] * k9[i] - BHH[2] * k12[i];
                let e5 = E5[0] * k1[i]
                    + E5[5] * k6[i]
                    + E5[6] * k7[i]
                    + E5[7] * k8[i]
                    + E5[8] * k9[i]
                    + E5[9] * k10[i]
                    + E5[10] * k11[i]
                    + E5[11] * k12[i];
                err3 += (e3 / sk) * (e3 / sk);
                err5 += (e5 / sk) * (e5 / sk);
            }
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (deno * 2.0)).sqrt();

        // err^(1/8)
        let fac11 = err.sqrt().sqrt().sqrt();
        let fac = FACC2.max(FACC1.min(fac11 / SAFETY));
        let mut h_new = h / fac;
        if err <= 1.0 {
            counts.accepted += 1;
            f(t_new, &y_new, &mut k13);
            counts.evaluations += 1;
            if counts.accepted % NSTIFF == 0 || iasti > 0 {
                let (mut num, mut den) = (0.0, 0.0);
                for (((a, b), c), d) in k13
                    .as_slice()
                    .iter()
                    .zip(k12.as_slice())
                    .zip(y_new.as_slice())
                    .zip(y12.as_slice())
                {
                    num += (a - b).powi(2);
                    den += (c - d).powi(2);
                }
                let hlamb = if den > 0.0 {
                    h.abs() * (num / den).sqrt()
                } else {
                    0.0
                };
                if hlamb > STIFF_HLAMB {
                    nonsti = 0;
                    iasti += 1;
                    if iasti == 15 {
                        return Err(Failure::Stiff { t });
                    }
                } else {
                    nonsti += 1;
                    if nonsti == 6 {
                        iasti = 0;
                    }
                }
            }
            if h_new.abs() > h_max {
                h_new = h_max;
            }
            if reject {
                h_new = h_new.min(h);
            }
            reject = false;
            let stop = solout(&Step {
                t0: t,
                t: t_new,
                y0: &y,
                y: &y_new,
                f0: &k1,
                f: &k13,
            });
            std::mem::swap(&mut k1, &mut k13);
            std::mem::swap(&mut y, &mut y_new);
            t = t_new;
            if stop || last {
                return Ok(counts);
            }
        } else {
            h_new = h / FACC1.min(fac11 / SAFETY);
            reject = true;
            last = false;
            if counts.accepted >= 1 {
                counts.rejected += 1;
            }
        }
        h = h_new;
    }
}

/// Hairer's `HINIT`: a step with `h⁸ max(‖f₀‖, ‖f'‖) = 0.01` from one explicit Euler step,
/// at most `100 h₀` and `h_max`. Costs one evaluation of `f` (into `f1`, with `y1` as scratch).
#[allow(clippy::too_many_arguments)]
fn hinit<S: State, F: FnMut(f64, &S, &mut S)>(
    f: &mut F,
    t: f64,
    y: &S,
    f0: &S,
    y1: &mut S,
    f1: &mut S,
    h_max: f64,
    rtol: f64,
    atol: f64,
) -> f64 {
    let (yv, f0v) = (y.as_slice(), f0.as_slice());
    let sk = |i: usize| atol + rtol * yv[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..yv.len() {
        dnf += (f0v[i] / sk(i)).powi(2);
        dny += (yv[i] / sk(i)).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    for (i, o) in y1.as_mut_slice().iter_mut().enumerate() {
        *o = yv[i] + h * f0v[i];
    }
    f(t + h, y1, f1);
    let mut der2 = 0.0;
    for (i, &g) in f1.as_slice().iter().enumerate() {
        der2 += ((g - f0v[i]) / sk(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (1e-6f64).max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h.abs()).min(h1).min(h_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn rows_of_a_sum_to_c_and_c12_is_one() {
        for (i, row) in A.iter().enumerate() {
            let s: f64 = row.iter().sum();
            assert!(close(s, C[i], 1e-14), "row {}: {s} vs c = {}", i + 1, C[i]);
        }
        assert_eq!(C[11], 1.0);
    }

    #[test]
    fn weights_satisfy_the_order_conditions() {
        let sum = |w: &[f64; 12], g: &dyn Fn(usize) -> f64| (0..12).map(|i| w[i] * g(i)).sum();
        // quadrature conditions up to order 8: Σ b c^(q−1) = 1/q
        for q in 1..=8 {
            let s: f64 = sum(&B, &|i| C[i].powi(q - 1));
            assert!(close(s, 1.0 / q as f64, 1e-13), "order {q}: {s}");
        }
        // some tree conditions: Σ b_i a_ij c_j^m and Σ b_i c_i a_ij c_j
        let ac = |m: i32| -> [f64; 12] {
            let mut v = [0.0; 12];
            for (i, row) in A.iter().enumerate() {
                v[i] = (0..12).map(|j| row[j] * C[j].powi(m)).sum();
            }
            v
        };
        for m in 1..=6 {
            let v = ac(m);
            let s: f64 = sum(&B, &|i| v[i]);
            let want = 1.0 / ((m + 1) * (m + 2)) as f64;
            assert!(close(s, want, 1e-13), "Σ b a c^{m}: {s} vs {want}");
        }
        let v = ac(1);
        let s: f64 = sum(&B, &|i| C[i] * v[i]);
        assert!(close(s, 1.0 / 8.0, 1e-13));
        // Σ b_i a_ij a_jk c_k = 1/24
        let mut aac = [0.0; 12];
        for (i, row) in A.iter().enumerate() {
            aac[i] = (0..12).map(|j| row[j] * v[j]).sum();
        }
        let s: f64 = sum(&B, &|i| aac[i]);
        assert!(close(s, 1.0 / 24.0, 1e-13));
        // the 5th-order solution b − e satisfies the quadrature conditions to order 5
        for q in 1..=5 {
            let s: f64 = sum(&E5, &|i| C[i].powi(q - 1));
            assert!(s.abs() < 1e-13, "embedded order {q}: {s}");
        }
        // the 3rd-order weights sit on c = 0, c₉, 1
        let c3 = [C[0], C[8], C[11]];
        for q in 1..=3 {
            let s: f64 = (0..3).map(|i| BHH[i] * c3[i].powi(q - 1)).sum();
            assert!(close(s, 1.0 / q as f64, 1e-14), "3rd order {q}: {s}");
        }
    }

    #[test]
    fn harmonic_oscillator_over_ten_periods() {
        let tf = 20.0 * std::f64::consts::PI;
        for (rtol, atol) in [(1e-6, 1e-8), (1e-9, 1e-11), (1e-12, 1e-14)] {
            let s = Settings {
                rtol,
                atol,
                h_max: tf,
                max_steps: 100_000,
            };
            let (mut end, mut t_end, mut max_err) = ([0.0; 2], 0.0, 0.0f64);
            let counts = integrate(
                |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
                0.0,
                tf,
                [1.0, 0.0],
                &s,
                |t, y, dy| {
                    max_err = max_err.max((y[0] - t.cos()).abs());
                    assert_eq!(dy[1], -y[0]);
                    (end, t_end) = (*y, t);
                    false
                },
            )
            .unwrap();
            assert!((t_end - tf).abs() < 1e-12);
            // global error: a modest multiple of the tolerance after 10 periods
            assert!(max_err < 100.0 * rtol, "rtol {rtol}: {max_err}");
            assert!((end[0] - 1.0).abs() < 100.0 * rtol && end[1].abs() < 100.0 * rtol);
            // rejections before the first accepted step are evaluated but not counted
            let counted = 2 + 12 * counts.accepted + 11 * counts.rejected;
            assert!(counts.evaluations >= counted && (counts.evaluations - counted) % 11 == 0);
        }
    }

    #[test]
    fn time_dependent_right_hand_side() {
        // the case the ode_solvers tableau gets wrong: y' = 3 cos 3t, y(5) = sin 15
        let s = Settings {
            rtol: 1e-12,
            atol: 1e-14,
            h_max: 5.0,
            max_steps: 100_000,
        };
        let mut end = 0.0;
        integrate(
            |t, _y: &[f64; 2], dy: &mut [f64; 2]| *dy = [3.0 * (3.0 * t).cos(), 0.0],
            0.0,
            5.0,
            [0.0, 0.0],
            &s,
            |_t, y, _dy| {
                end = y[0];
                false
            },
        )
        .unwrap();
        assert!((end - 15.0f64.sin()).abs() < 1e-10, "{end}");
    }

    #[test]
    fn budget_and_stop() {
        let s = Settings {
            rtol: 1e-12,
            atol: 1e-14,
            h_max: 100.0,
            max_steps: 5,
        };
        let r = integrate(
            |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
            0.0,
            100.0,
            [1.0, 0.0],
            &s,
            |_, _, _| false,
        );
        assert!(
            matches!(r, Err(Failure::TooManySteps { steps: 5, .. })),
            "{r:?}"
        );
        let s = Settings {
            max_steps: 1000,
            ..s
        };
        let mut calls = 0;
        let c = integrate(
            |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
            0.0,
            100.0,
            [1.0, 0.0],
            &s,
            |_, _, _| {
                calls += 1;
                calls == 3
            },
        )
        .unwrap();
        assert_eq!((calls, c.accepted), (3, 3));
    }

    #[test]
    fn vec_state_takes_the_same_steps_as_the_array() {
        // a pendulum-like system with time dependence, as [f64; 4] and as Vec<f64>
        let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[2];
            dy[1] = y[3];
            dy[2] = -9.81 * y[0].sin() + (2.0 * t).cos();
            dy[3] = -4.0 * y[1] + 0.1 * y[0];
        };
        let s = Settings {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 5.0,
            max_steps: 100_000,
        };
        let y0 = [0.3, -0.2, 0.0, 1.0];
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let ca = integrate(
            |t, y: &[f64; 4], dy: &mut [f64; 4]| rhs(t, y, dy),
            0.0,
            5.0,
            y0,
            &s,
            |t, y, _| {
                a.push((t, *y));
                false
            },
        )
        .unwrap();
        let cb = integrate(
            |t, y: &Vec<f64>, dy: &mut Vec<f64>| rhs(t, y, dy),
            0.0,
            5.0,
            y0.to_vec(),
            &s,
            |t, y, _| {
                b.push((t, y.clone()));
                false
            },
        )
        .unwrap();
        assert_eq!(ca, cb);
        assert_eq!(a.len(), b.len());
        for ((ta, ya), (tb, yb)) in a.iter().zip(&b) {
            assert_eq!(ta, tb);
            assert_eq!(&ya[..], &yb[..]);
        }
    }

    #[test]
    fn dense_output_between_steps() {
        // y'' = −y from (0, 1): the quintic and the cubic interpolants of each step against
        // sin and cos at the step's midpoint
        let s = Settings {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 10.0,
            max_steps: 10_000,
        };
        let (mut worst5, mut worst3, mut hmax) = (0.0f64, 0.0f64, 0.0f64);
        integrate_steps(
            |_t, y: &Vec<f64>, dy: &mut Vec<f64>| {
                dy[0] = y[1];
                dy[1] = -y[0];
            },
            0.0,
            10.0,
            vec![0.0, 1.0],
            &s,
            |step| {
                let m = 0.5 * (step.t0 + step.t);
                let q = step.second_order(0);
                worst5 = worst5.max((q.value(m) - m.sin()).abs());
                worst5 = worst5.max((q.rate(m) - m.cos()).abs());
                worst3 = worst3.max((step.cubic(0, m) - m.sin()).abs());
                let mut out = [0.0; 2];
                step.cubic_into(m, &mut out);
                assert_eq!(out[0], step.cubic(0, m));
                assert!((step.cubic(1, step.t) - step.y[1]).abs() < 1e-15);
                hmax = hmax.max(step.h());
                false
            },
        )
        .unwrap();
        // interpolation errors of order h⁶/2⁶/720 and h⁴/384 on steps of about one radian
        assert!(worst5 < 2e-3 * hmax.powi(6), "{worst5} at h = {hmax}");
        assert!(worst3 < 5e-3 * hmax.powi(4), "{worst3} at h = {hmax}");
    }
}
