//! The unit tests' own integrator: a classical fixed-step RK4 of a two-state model (θ, θ')
//! started at rest, independent of the DOP853 that the designs themselves use, so that a test
//! checks a design's end state against a computation that shares none of its code.

/// The state at `tf` (s) of `y' = f(t, y)` from `y(0) = 0` by `n` classical RK4 steps.
pub(crate) fn rk4(f: impl Fn(f64, [f64; 2]) -> [f64; 2], tf: f64, n: usize) -> [f64; 2] {
    let h = tf / n as f64;
    let mut y = [0.0f64; 2];
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = f(t, y);
        let k2 = f(
            t + h / 2.0,
            [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]],
        );
        let k3 = f(
            t + h / 2.0,
            [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]],
        );
        let k4 = f(t + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
        y = [0, 1].map(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    y
}
