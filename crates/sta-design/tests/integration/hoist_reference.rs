//! The hoisting crane written out again for the hoisting tests (`docs/theory.md` §11.1),
//! independently of the library: the rope's degree-7 profile (T11.8) and a classical RK4 of the
//! trolley and the load's angle on the exact model (T11.1) or the linear one (T11.2), driven
//! only by a design's trolley acceleration.

use sta_core::CartMotion;
use sta_design::hoist::HoistSpec;

/// Gravity of the tests' plants, m/s².
pub const G: f64 = 9.81;

/// The rope (T11.8) over the whole move, written out: `(l, l')`.
pub fn rope(l0: f64, l1: f64, tf: f64, t: f64) -> (f64, f64) {
    let u = (t / tf).clamp(0.0, 1.0);
    let s = 35.0 * u.powi(4) - 84.0 * u.powi(5) + 70.0 * u.powi(6) - 20.0 * u.powi(7);
    let ds = 140.0 * u.powi(3) * (1.0 - u).powi(3) / tf;
    (l0 + (l1 - l0) * s, (l1 - l0) * ds)
}

/// The rope's acceleration l'' (T11.8) over the whole move, written out, m/s².
pub fn rope_acceleration(l0: f64, l1: f64, tf: f64, t: f64) -> f64 {
    let u = (t / tf).clamp(0.0, 1.0);
    420.0 * u * u * (1.0 - u) * (1.0 - u) * (1.0 - 2.0 * u) * (l1 - l0) / (tf * tf)
}

/// `d·a1(τ)` and its τ-derivatives to the fourth, written out from (T11.6).
pub fn a1(d: f64, tau: f64) -> [f64; 5] {
    let c = [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0];
    let mut out = [0.0; 5];
    for (k, o) in out.iter_mut().enumerate() {
        for (i, &ci) in c.iter().enumerate().skip(k) {
            let falling: f64 = ((i - k + 1)..=i).map(|j| j as f64).product();
            *o += d * ci * falling * tau.powi((i - k) as i32);
        }
    }
    out
}

/// RK4 with `n` fixed steps of `(x0, x0', θ, θ')` under the design's trolley acceleration, on
/// the exact model (`exact`) or the linear one.
pub fn rk4(motion: &dyn CartMotion, l0: f64, l1: f64, exact: bool, n: usize) -> [f64; 4] {
    let tf = motion.duration();
    let f = |t: f64, y: [f64; 4]| {
        let (l, ld) = rope(l0, l1, tf, t);
        let u = motion.acceleration(t);
        let dd = if exact {
            (-u * y[2].cos() - 2.0 * ld * y[3] - G * y[2].sin()) / l
        } else {
            (-u - 2.0 * ld * y[3] - G * y[2]) / l
        };
        [y[1], u, y[3], dd]
    };
    let h = tf / n as f64;
    let mut y = [0.0f64; 4];
    let add = |y: [f64; 4], k: [f64; 4], s: f64| [0, 1, 2, 3].map(|j| y[j] + s * k[j]);
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = f(t, y);
        let k2 = f(t + h / 2.0, add(y, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(y, k2, h / 2.0));
        let k4 = f(t + h, add(y, k3, h));
        y = [0, 1, 2, 3].map(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    y
}

/// The hoist over the whole move from `l0` to `l1` (m) in `tf` (s), no limits.
pub fn spec(l0: f64, l1: f64, tf: f64) -> HoistSpec {
    HoistSpec {
        l0,
        l1,
        start: 0.0,
        end: tf,
        v_max: None,
        a_max: None,
    }
}
