//! The integrator behind every simulation of this crate: DOP853 (Dormand–Prince, order 8 with
//! embedded orders 5 and 3, Hairer's step-size control and initial-step heuristic) on a state
//! of any size, with a workspace allocated once (`docs/theory.md` §6 for the method, §9 for
//! its uses: the closed loop (T9.1) and the Riccati equation (T9.3)).
//!
//! One small internal function, [`integrate`]: the generic stepper of `sta-sim` replaces it
//! once that crate exposes one. The tableau is Hairer's, digit for digit (the same constants as
//! `sta-sim`'s fixed-size stepper).

// The coefficients are Hairer's, digit for digit, beyond what an f64 holds.
#![allow(clippy::excessive_precision)]

/// The nodes `c_i`, i = 1..=12 (Hairer's `C2`…`C11`; c₁ = 0, c₁₂ = 1).
const C: [f64; 12] = [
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
const A: [[f64; 12]; 12] = {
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
const B: [f64; 12] = [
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
const E5: [f64; 12] = [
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
const BHH: [f64; 3] = [
    0.244094488188976377952755905512E+00,
    0.733846688281611857341361741547E+00,
    0.220588235294117647058823529412E-01,
];

const SAFETY: f64 = 0.9;
const FACC1: f64 = 1.0 / 0.333;
const FACC2: f64 = 1.0 / 6.0;

/// Tolerances and limits of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (one for every component).
    pub atol: f64,
    /// Largest step.
    pub h_max: f64,
    /// Budget of steps (accepted and rejected) for one call.
    pub max_steps: u32,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Failure {
    /// The step budget was spent before the end.
    TooManySteps { t: f64 },
    /// The step became negligible against `t`.
    StepSizeUnderflow { t: f64 },
    /// The state or its derivative stopped being finite.
    NotFinite { t: f64 },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Failure::TooManySteps { t } => write!(f, "step budget spent at t = {t}"),
            Failure::StepSizeUnderflow { t } => write!(f, "step size underflow at t = {t}"),
            Failure::NotFinite { t } => write!(f, "the state is not finite at t = {t}"),
        }
    }
}

/// Scratch vectors of one state size: 12 stages, the next state and a stage argument.
#[derive(Debug, Clone)]
pub(crate) struct Workspace {
    k: Vec<Vec<f64>>,
    arg: Vec<f64>,
    y_new: Vec<f64>,
    incr: Vec<f64>,
}

impl Workspace {
    /// A workspace for states of `n` components.
    pub fn new(n: usize) -> Self {
        Self {
            k: vec![vec![0.0; n]; 13],
            arg: vec![0.0; n],
            y_new: vec![0.0; n],
            incr: vec![0.0; n],
        }
    }
}

/// Integrates `y' = f(t, y)` from `t0` to `t1 > t0` in place, starting with step `h0` (0: Hairer's
/// heuristic), calling `observe(t, y, y')` after every accepted step (`true` stops the run, as a
/// success). Returns the step the controller proposes next (to continue a run in the next
/// segment without a new start-up) and the number of right-hand-side evaluations.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate<F, O>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    h0: f64,
    tol: &Tolerances,
    work: &mut Workspace,
    observe: &mut O,
) -> Result<(f64, u32), Failure>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(f64, &[f64], &[f64]) -> bool,
{
    let n = y.len();
    let Workspace {
        k,
        arg,
        y_new,
        incr,
    } = work;
    if k[0].len() != n {
        *k = vec![vec![0.0; n]; 13];
        *arg = vec![0.0; n];
        *y_new = vec![0.0; n];
        *incr = vec![0.0; n];
    }
    let span = t1 - t0;
    if span <= 0.0 {
        return Ok((h0, 0));
    }
    let h_max = tol.h_max.abs().min(span);
    let mut evaluations = 0u32;
    let mut t = t0;
    f(t, y, &mut k[0]);
    evaluations += 1;
    let mut h = if h0 > 0.0 {
        h0.min(h_max)
    } else {
        evaluations += 1;
        hinit(f, t, y, k, arg, h_max, tol)
    };
    let (mut reject, mut last) = (false, false);
    let mut steps = 0u32;
    let mut h_next = h;
    loop {
        if steps >= tol.max_steps {
            return Err(Failure::TooManySteps { t });
        }
        if 0.1 * h.abs() <= f64::EPSILON * t.abs() {
            return Err(Failure::StepSizeUnderflow { t });
        }
        if t + 1.01 * h - t1 > 0.0 {
            h_next = h;
            h = t1 - t;
            last = true;
        }
        steps += 1;
        for s in 1..12 {
            let (done, rest) = k.split_at_mut(s);
            for i in 0..n {
                let mut acc = y[i];
                for (j, kj) in done.iter().enumerate() {
                    let a = A[s][j];
                    if a != 0.0 {
                        acc += (h * a) * kj[i];
                    }
                }
                arg[i] = acc;
            }
            f(t + C[s] * h, arg, &mut rest[0]);
        }
        evaluations += 11;
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..n {
            let kk = |s: usize| k[s][i];
            let inc = B[0] * kk(0)
                + B[5] * kk(5)
                + B[6] * kk(6)
                + B[7] * kk(7)
                + B[8] * kk(8)
                + B[9] * kk(9)
                + B[10] * kk(10)
                + B[11] * kk(11);
            incr[i] = inc;
            y_new[i] = y[i] + h * inc;
            let sk = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            let e3 = inc - BHH[0] * kk(0) - BHH[1] * kk(8) - BHH[2] * kk(11);
            let e5 = E5[0] * kk(0)
                + E5[5] * kk(5)
                + E5[6] * kk(6)
                + E5[7] * kk(7)
                + E5[8] * kk(8)
                + E5[9] * kk(9)
                + E5[10] * kk(10)
                + E5[11] * kk(11);
            err3 += (e3 / sk) * (e3 / sk);
            err5 += (e5 / sk) * (e5 / sk);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (deno * n as f64)).sqrt();
        if !err.is_finite() {
            if y_new.iter().any(|v| !v.is_finite()) && h <= 1e-9 * span {
                return Err(Failure::NotFinite { t });
            }
            // a non-finite trial step: shrink and retry
            h *= 0.1;
            reject = true;
            last = false;
            continue;
        }
        let fac11 = err.sqrt().sqrt().sqrt();
        let fac = FACC2.max(FACC1.min(fac11 / SAFETY));
        let mut h_new = h / fac;
        if err <= 1.0 {
            let t_new = t + h;
            let (first, rest) = k.split_at_mut(1);
            f(t_new, y_new, &mut first[0]);
            let _ = rest;
            evaluations += 1;
            if h_new.abs() > h_max {
                h_new = h_max;
            }
            if reject {
                h_new = h_new.min(h);
            }
            reject = false;
            y.copy_from_slice(y_new);
            t = t_new;
            if k[0].iter().any(|v| !v.is_finite()) {
                return Err(Failure::NotFinite { t });
            }
            if observe(t, y, &k[0]) || last {
                let proposal = if last { h_next.max(h_new) } else { h_new };
                return Ok((proposal.min(tol.h_max.abs()), evaluations));
            }
        } else {
            h_new = h / FACC1.min(fac11 / SAFETY);
            reject = true;
            last = false;
        }
        h = h_new;
    }
}

/// Hairer's `HINIT`: a step with `h⁸ max(‖f₀‖, ‖f'‖) = 0.01` from one explicit Euler step, at
/// most `100 h₀` and `h_max`. `k[0]` holds `f(t, y)`; costs one evaluation.
fn hinit<F: FnMut(f64, &[f64], &mut [f64])>(
    f: &mut F,
    t: f64,
    y: &[f64],
    k: &mut [Vec<f64>],
    arg: &mut [f64],
    h_max: f64,
    tol: &Tolerances,
) -> f64 {
    let n = y.len();
    let sk = |i: usize| tol.atol + tol.rtol * y[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..n {
        dnf += (k[0][i] / sk(i)).powi(2);
        dny += (y[i] / sk(i)).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    for i in 0..n {
        arg[i] = y[i] + h * k[0][i];
    }
    let (first, rest) = k.split_at_mut(1);
    f(t + h, arg, &mut rest[0]);
    let mut der2 = 0.0;
    for i in 0..n {
        der2 += ((rest[0][i] - first[0][i]) / sk(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max((dnf / n as f64).sqrt());
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (1e-6f64).max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h.abs()).min(h1).min(h_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_and_time_dependence() {
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
            h_max: 10.0,
            max_steps: 10_000,
        };
        let mut work = Workspace::new(2);
        // y'' = −y over ten periods
        let mut y = [0.0, 1.0];
        let tf = 20.0 * std::f64::consts::PI;
        integrate(
            &mut |_t, y: &[f64], d: &mut [f64]| {
                d[0] = y[1];
                d[1] = -y[0];
            },
            0.0,
            tf,
            &mut y,
            0.0,
            &tol,
            &mut work,
            &mut |_, _, _| false,
        )
        .unwrap();
        assert!(y[0].abs() < 1e-10 && (y[1] - 1.0).abs() < 1e-10, "{y:?}");
        // y' = cos t (a right-hand side that depends on t), in three segments continued
        let mut y = [0.0];
        let mut h = 0.0;
        for (a, b) in [(0.0, 1.0), (1.0, 2.5), (2.5, 7.0)] {
            h = integrate(
                &mut |t, _y: &[f64], d: &mut [f64]| d[0] = t.cos(),
                a,
                b,
                &mut y,
                h,
                &tol,
                &mut work,
                &mut |_, _, _| false,
            )
            .unwrap()
            .0;
        }
        assert!((y[0] - 7.0f64.sin()).abs() < 1e-12);
    }

    #[test]
    fn stop_and_budget() {
        let tol = Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 0.01,
            max_steps: 50,
        };
        let mut work = Workspace::new(1);
        let mut y = [1.0];
        let r = integrate(
            &mut |_t, y: &[f64], d: &mut [f64]| d[0] = -y[0],
            0.0,
            10.0,
            &mut y,
            0.0,
            &tol,
            &mut work,
            &mut |_, _, _| false,
        );
        assert!(matches!(r, Err(Failure::TooManySteps { .. })));
        let mut y = [1.0];
        let mut stopped_at = 0.0;
        integrate(
            &mut |_t, y: &[f64], d: &mut [f64]| d[0] = -y[0],
            0.0,
            10.0,
            &mut y,
            0.0,
            &tol,
            &mut work,
            &mut |t, _, _| {
                stopped_at = t;
                t > 0.1
            },
        )
        .unwrap();
        assert!(stopped_at > 0.1 && stopped_at < 0.12);
        assert!((y[0] - (-stopped_at).exp()).abs() < 1e-10);
    }
}
