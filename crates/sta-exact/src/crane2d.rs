//! The 2-D crane's exact design by shooting with two inputs (`docs/theory.md` §11.2,
//! (T11.38)–(T11.40)): each axis's linear design gets a correction of its acceleration that
//! leaves the trolley's end position and velocity alone, and the four corrections' amplitudes
//! are found by a quasi-Newton method on the exact model's swing at tf (the spherical pendulum
//! (T11.32)–(T11.33), integrated by `sta-sim`'s DOP853), so the load ends at rest.
//!
//! The Jacobian starts as the linear model's (T11.34) in closed form — each correction's end
//! swing is a quadrature of its acceleration against the pendulum's impulse response, and the
//! exact one differs from it by the square of the swing — and is updated by Broyden's rule
//! after every step; only when a step fails to lower the residual is it rebuilt by forward
//! differences on the exact model (T11.39). A residual integrates the exact model alone.

use nalgebra::{Matrix4, Vector4};
use sta_core::quadrature::GaussLegendre;
use sta_core::{CartMotion, CartState, Pendulum, Plant};
use sta_sim::{crane2d_exact_end, SimSettings, SwingState};

use crate::error::ExactError;

/// Residual (rad, and rad/s times `√(l/g)`) at which the end counts as at rest.
pub const REST_TOLERANCE: f64 = 1e-12;

/// Newton iterations at most.
const MAX_ITERATIONS: usize = 30;

/// `(1 − s²)³ p(s)` in powers of τ, `s = 2τ − 1`, for `p` in powers of `s`: the corrections
/// (T11.38) vanish with their first two derivatives at both ends.
fn bump(p: &[f64]) -> Vec<f64> {
    // (1 − s²)³ in s
    let window = [1.0, 0.0, -3.0, 0.0, 3.0, 0.0, -1.0];
    let in_s = multiply(&window, p);
    // substitute s = 2τ − 1 by Horner's scheme on polynomials in τ
    let mut out = vec![0.0];
    for &c in in_s.iter().rev() {
        out = multiply(&out, &[-1.0, 2.0]);
        out[0] += c;
    }
    out
}

fn multiply(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn integral(p: &[f64]) -> Vec<f64> {
    std::iter::once(0.0)
        .chain(p.iter().enumerate().map(|(k, c)| c / (k + 1) as f64))
        .collect()
}

fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| c * k as f64)
        .collect()
}

fn horner(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// The two corrections of one axis (T11.38): the even `(1 − s²)³ (s² − 1/9)` and the odd
/// `(1 − s²)³ (s³ − 3s/11)`, whose integral and first moment over τ vanish, in powers of τ.
fn corrections() -> [Vec<f64>; 2] {
    [
        bump(&[-1.0 / 9.0, 0.0, 1.0]),
        bump(&[0.0, -3.0 / 11.0, 0.0, 1.0]),
    ]
}

/// One axis of the trolley: a design's motion plus the correction `c₁ e(τ) + c₂ o(τ)` of its
/// acceleration (m/s²) over its duration, at rest outside it.
pub struct CorrectedAxis {
    base: Box<dyn CartMotion>,
    tf: f64,
    coefficients: [f64; 2],
    /// The correction's acceleration, velocity (times 1/tf), position (times 1/tf²) and jerk
    /// (times tf) in powers of τ.
    acc: Vec<f64>,
    vel: Vec<f64>,
    pos: Vec<f64>,
    jerk: Vec<f64>,
}

impl CorrectedAxis {
    /// `base` corrected by the amplitudes `coefficients` (m/s²) of (T11.38).
    pub fn new(base: Box<dyn CartMotion>, coefficients: [f64; 2]) -> Self {
        let [e, o] = corrections();
        let at = |p: &[f64], k: usize| p.get(k).copied().unwrap_or(0.0);
        let acc: Vec<f64> = (0..e.len().max(o.len()))
            .map(|k| coefficients[0] * at(&e, k) + coefficients[1] * at(&o, k))
            .collect();
        let vel = integral(&acc);
        let pos = integral(&vel);
        let jerk = derivative(&acc);
        Self {
            tf: base.duration(),
            base,
            coefficients,
            acc,
            vel,
            pos,
            jerk,
        }
    }

    /// The correction's amplitudes, m/s².
    pub fn coefficients(&self) -> [f64; 2] {
        self.coefficients
    }

    /// The design this axis corrects.
    pub fn base(&self) -> &dyn CartMotion {
        self.base.as_ref()
    }

    /// The correction's state at `t` (s): zero outside `[0, tf]`.
    fn correction(&self, t: f64) -> CartState {
        let tau = (t / self.tf).clamp(0.0, 1.0);
        CartState {
            position: self.tf * self.tf * horner(&self.pos, tau),
            velocity: self.tf * horner(&self.vel, tau),
            acceleration: if (0.0..=self.tf).contains(&t) {
                horner(&self.acc, tau)
            } else {
                0.0
            },
            jerk: if (0.0..=self.tf).contains(&t) {
                horner(&self.jerk, tau) / self.tf
            } else {
                0.0
            },
        }
    }
}

impl CartMotion for CorrectedAxis {
    fn duration(&self) -> f64 {
        self.tf
    }

    fn cart(&self, t: f64) -> CartState {
        let (b, c) = (self.base.cart(t), self.correction(t));
        CartState {
            position: b.position + c.position,
            velocity: b.velocity + c.velocity,
            acceleration: b.acceleration + c.acceleration,
            jerk: b.jerk + c.jerk,
        }
    }

    fn acceleration(&self, t: f64) -> f64 {
        let c = if (0.0..=self.tf).contains(&t) {
            horner(&self.acc, t / self.tf)
        } else {
            0.0
        };
        self.base.acceleration(t) + c
    }

    /// The linear design's angles (the exact ones are the 2-D simulator's): the correction
    /// is second order in the swing.
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.base.reference(t, out)
    }

    fn plant(&self) -> &dyn Plant {
        self.base.plant()
    }

    fn label(&self) -> String {
        format!("{} (exact 2-D)", self.base.label())
    }
}

/// The exact 2-D design: both corrected axes and how Newton's method ended.
pub struct Crane2dExactDesign {
    /// The trolley along x.
    pub x: CorrectedAxis,
    /// The trolley along y.
    pub y: CorrectedAxis,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The largest end residual (T11.40): rad, and rad/s times `√(l/g)`.
    pub residual: f64,
}

/// The end residual (T11.40) of the axes `x`, `y` from `start`, scaled.
fn residual(
    x: &dyn CartMotion,
    y: &dyn CartMotion,
    p: &Pendulum,
    start: SwingState,
    settings: &SimSettings,
) -> Result<Vector4<f64>, ExactError> {
    let (e, fell_at) = crane2d_exact_end(x, y, p, start, settings).map_err(|e| {
        if e.is_input_error() {
            ExactError::InvalidInput {
                name: "crane",
                value: p.l(),
                reason: "the 2-D crane is simulated hanging, by dop853, from a start below 90°",
            }
        } else {
            ExactError::Numerical(e.to_string())
        }
    })?;
    if let Some(t) = fell_at {
        return Err(ExactError::Numerical(format!(
            "the load swung up to the trolley's plane at t = {} s",
            sta_core::number_text(t)
        )));
    }
    let k = (p.l() / p.g()).sqrt();
    Ok(Vector4::new(
        e.alpha,
        e.beta,
        k * e.alpha_dot,
        k * e.beta_dot,
    ))
}

/// The end residual's Jacobian on the linear model (T11.34) for the load on `p` over `tf`:
/// a correction `u(t)` of one axis moves that axis's angle at tf by
/// `−∫₀^tf sin(ω(tf − t)) u dt / (l ω)` and its rate by `−∫₀^tf cos(ω(tf − t)) u dt / l`,
/// `ω = √(g/l)`, and the other axis not at all.
fn linear_jacobian(p: &Pendulum, tf: f64) -> Matrix4<f64> {
    let (l, g) = (p.l(), p.g());
    let w = (g / l).sqrt();
    // the corrections are of degree 9 and the kernel turns ω tf rad: a rule far past both
    let rule = GaussLegendre::new(48 + (w * tf).ceil() as usize);
    let mut jac = Matrix4::zeros();
    for (j, q) in corrections().iter().enumerate() {
        let (mut sin, mut cos) = (0.0, 0.0);
        for (&tau, &wt) in rule.nodes().iter().zip(rule.weights()) {
            let u = horner(q, tau) * wt * tf;
            let (s, c) = (w * tf * (1.0 - tau)).sin_cos();
            sin += s * u;
            cos += c * u;
        }
        // the residual's rates are scaled by √(l/g) = 1/ω
        let (angle, rate) = (-sin / (l * w), -cos / (l * w));
        jac[(0, j)] = angle;
        jac[(2, j)] = rate;
        jac[(1, 2 + j)] = angle;
        jac[(3, 2 + j)] = rate;
    }
    jac
}

/// Designs the exact 2-D move from the axes' designs `x` and `y` (one duration) for the load on
/// `pendulum` from `start`: a quasi-Newton method on the four amplitudes of (T11.38), from the
/// linear model's Jacobian updated by Broyden's rule (forward differences (T11.39) when a step
/// fails), until the end residual (T11.40) is at most [`REST_TOLERANCE`] or stops falling.
/// `settings` are the simulator's (rtol 1e-12 and atol 1e-15 reach the tolerance).
pub fn exact_crane2d(
    x: Box<dyn CartMotion>,
    y: Box<dyn CartMotion>,
    pendulum: &Pendulum,
    start: SwingState,
    settings: &SimSettings,
) -> Result<Crane2dExactDesign, ExactError> {
    let tf = x.duration();
    if (y.duration() - tf).abs() > 1e-12 * tf {
        return Err(ExactError::InvalidInput {
            name: "tf",
            value: y.duration(),
            reason: "both axes of a 2-D move take the same tf",
        });
    }
    let mut c = [0.0; 4];
    let mut axes = (
        CorrectedAxis::new(x, [0.0; 2]),
        CorrectedAxis::new(y, [0.0; 2]),
    );
    let with = |axes: (CorrectedAxis, CorrectedAxis), c: &[f64; 4]| {
        (
            CorrectedAxis::new(axes.0.base, [c[0], c[1]]),
            CorrectedAxis::new(axes.1.base, [c[2], c[3]]),
        )
    };
    let mut r = residual(&axes.0, &axes.1, pendulum, start, settings)?;
    let mut iterations = 0;
    // the amplitudes' scale: the acceleration that moves the swing by a radian over the move
    let step = 1e-7 * pendulum.l() / (tf * tf);
    let mut jac = linear_jacobian(pendulum, tf);
    // whether `jac` is the forward-difference Jacobian at the current amplitudes
    let mut fresh = false;
    while r.amax() > REST_TOLERANCE && iterations < MAX_ITERATIONS {
        iterations += 1;
        let dc = jac.lu().solve(&(-r));
        let tried = match dc {
            Some(dc) => {
                // damped: halve until the residual falls
                let mut lambda = 1.0;
                loop {
                    let cn: [f64; 4] = std::array::from_fn(|k| c[k] + lambda * dc[k]);
                    axes = with(axes, &cn);
                    let rn = residual(&axes.0, &axes.1, pendulum, start, settings)?;
                    if rn.amax() < r.amax() || lambda < 1e-3 {
                        break Some((cn, rn));
                    }
                    lambda *= 0.5;
                }
            }
            None => None,
        };
        match tried {
            Some((cn, rn)) if rn.amax() < r.amax() => {
                // Broyden's update: the secant of this step
                let s = Vector4::from_fn(|k, _| cn[k] - c[k]);
                let ss = s.norm_squared();
                if ss > 0.0 {
                    jac += (rn - r - jac * s) * s.transpose() / ss;
                }
                fresh = false;
                c = cn;
                r = rn;
            }
            _ if !fresh => {
                // the secant model is off (or singular): forward differences on the exact model
                for k in 0..4 {
                    let mut ck = c;
                    ck[k] += step;
                    axes = with(axes, &ck);
                    let rk = residual(&axes.0, &axes.1, pendulum, start, settings)?;
                    jac.set_column(k, &((rk - r) / step));
                }
                fresh = true;
            }
            None => {
                return Err(ExactError::Numerical(
                    "the 2-D exact design's Jacobian is singular".into(),
                ));
            }
            Some(_) => {
                // round-off: the last improvement stands
                break;
            }
        }
    }
    axes = with(axes, &c);
    if r.amax() > 1e3 * REST_TOLERANCE {
        return Err(ExactError::Numerical(format!(
            "the 2-D exact design stopped at an end residual of {:e} after {iterations} \
             Newton iteration(s)",
            r.amax()
        )));
    }
    Ok(Crane2dExactDesign {
        x: axes.0,
        y: axes.1,
        iterations,
        residual: r.amax(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_corrections_leave_the_end_position_and_velocity_alone() {
        // zero to the round-off of the expanded powers of τ (their coefficients reach 10³)
        let zero = |q: &[f64], t: f64| {
            let scale: f64 = q.iter().map(|c| c.abs()).sum();
            let v = horner(q, t);
            assert!(v.abs() <= 1e-14 * scale, "{v:e} (scale {scale:e})");
        };
        for p in corrections() {
            let v = integral(&p);
            let x = integral(&v);
            zero(&v, 1.0);
            zero(&x, 1.0);
            // they vanish with their first derivative at both ends
            let d = derivative(&p);
            for t in [0.0, 1.0] {
                zero(&p, t);
                zero(&d, t);
            }
            // and are not zero inside
            assert!(horner(&p, 0.3).abs() > 1e-3);
        }
    }

    #[test]
    fn the_linear_jacobian_is_the_linear_models_response_to_each_correction() {
        // the linear pendulum l θ'' + g θ = −u by a classical RK4 of this test's own
        let (l, g, tf) = (8.0, 9.81, 12.0);
        let p = Pendulum::new(l).unwrap().with_gravity(g).unwrap();
        let jac = linear_jacobian(&p, tf);
        let n = 20_000;
        for (j, q) in corrections().iter().enumerate() {
            let f = |t: f64, y: [f64; 2]| [y[1], -(horner(q, t / tf) + g * y[0]) / l];
            let y = crate::rk4::rk4(f, tf, n);
            let rate = y[1] * (l / g).sqrt();
            let scale = y[0].abs().max(rate.abs());
            for (row, want) in [(0, y[0]), (2, rate)] {
                assert!(
                    (jac[(row, j)] - want).abs() < 1e-9 * scale,
                    "{j} {row}: {jac}"
                );
                assert!(
                    (jac[(row + 1, j + 2)] - want).abs() < 1e-9 * scale,
                    "{j}: {jac}"
                );
                // the other axis does not see it
                assert_eq!(jac[(row + 1, j)], 0.0);
                assert_eq!(jac[(row, j + 2)], 0.0);
            }
        }
    }
}
