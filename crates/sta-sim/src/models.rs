//! The right-hand sides the simulator integrates, in the state `[v, v']` (`v` = q, or the
//! deviation η = q − q_r from the design's reference (T6.1)): the exact equations of motion of any
//! [`Plant`] — the single pendulum (T1.1) and the 2- and 3-link chains (T7.1; rigid links and
//! damped joints, T10.2, on the same kernels) on dedicated kernels (offered by the plant, [`Plant::kernel`]), any user plant through the trait —
//! and the linear model (T1.2) / (T7.3); and the fall criterion [`FALL_ANGLE`]
//! (`docs/theory.md` §3, §6).

// index loops over the coordinates, as in the equations (several arrays per index)
#![allow(clippy::needless_range_loop)]

use sta_core::{CartMotion, ChainDynamics, PendulumDynamics, Plant, MAX_COORDINATES};

/// The angle at which a pendulum or chain link counts as fallen (|θ| = π/2, rod horizontal).
pub const FALL_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// A right-hand side in the state `[v, v']` (`v` = q, or η in the deviation form).
pub(crate) trait Model {
    /// Whether [`Plant::fallen`] ends the run (the exact model; the linear one has no such
    /// limit).
    const FALLS: bool;
    /// Number of coordinates.
    fn n(&self) -> usize;
    /// The motion's duration, s.
    fn duration(&self) -> f64;
    /// `v''` at `(t, v, v')` into `out`.
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]);
    /// The first-order right-hand side `[v', v'']` of the state `y = [v, v']` of size `D = 2n`.
    #[inline(always)]
    fn rhs<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        let n = D / 2;
        let (dq, dqd) = dy.split_at_mut(n);
        dq.copy_from_slice(&y[n..]);
        self.accel(t, &y[..n], &y[n..], dqd);
    }
    /// Whether `v` is a deviation from [`reference`](Model::reference).
    fn deviation(&self) -> bool;
    /// The reference `[q_r, q_r', q_r'']` per coordinate at `t` (deviation form only).
    fn reference(&self, t: f64, out: &mut [[f64; 3]]);
    /// Whether the total state has fallen.
    fn fallen(&self, q: &[f64]) -> bool;
    /// Whether a step whose largest |q_i| are `max_abs` can contain a fall (a cheap test
    /// before [`fallen`](Model::fallen) is evaluated at the step's candidates): `true` unless
    /// the model knows better.
    #[inline(always)]
    fn may_fall(&self, _max_abs: &[(f64, f64)]) -> bool {
        true
    }
}

/// The exact model, in q or in η = q − q_r.
pub(crate) struct Exact<'a, M: ?Sized, P: ?Sized> {
    pub(crate) motion: &'a M,
    pub(crate) plant: &'a P,
    pub(crate) deviation: bool,
    pub(crate) n: usize,
}

/// The exact model of a [`Pendulum`], with its constants precomputed and the formulation fixed
/// at compile time (`DEVIATION`): the hot path of every sweep, a right-hand side small enough to
/// be inlined into every stage, on the same two scalars as a hand-written `[θ, θ']` system.
pub(crate) struct PendulumModel<'a, M: ?Sized, const DEVIATION: bool> {
    pub(crate) motion: &'a M,
    pub(crate) kernel: PendulumDynamics,
}

impl<M: CartMotion + ?Sized, const DEVIATION: bool> PendulumModel<'_, M, DEVIATION> {
    /// θ'' (or η'') at `(t, v)`, out of line: inlined into the stepper's twelve stages it
    /// costs fewer instructions but more time (≈ 20 % on the Fig. 3 case: register pressure
    /// across the stages; `docs/benchmarks.md`).
    #[inline(never)]
    fn accel1(&self, t: f64, v: f64) -> f64 {
        let u = self.motion.acceleration(t);
        if DEVIATION {
            let mut r = [[0.0; 3]; 1];
            self.motion.reference(t, &mut r);
            self.kernel.deviation_acceleration(r[0], v, u)
        } else {
            self.kernel.angular_acceleration(v, u)
        }
    }
}

impl<M: CartMotion + ?Sized, const DEVIATION: bool> Model for PendulumModel<'_, M, DEVIATION> {
    const FALLS: bool = true;
    #[inline(always)]
    fn n(&self) -> usize {
        1
    }
    #[inline(always)]
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    #[inline(always)]
    fn accel(&self, t: f64, v: &[f64], _vd: &[f64], out: &mut [f64]) {
        out[0] = self.accel1(t, v[0]);
    }
    #[inline(always)]
    fn rhs<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        // D = 2 here (the model has one coordinate); the indices are checked at compile time
        // once monomorphised
        let (v, vd) = (y[0], y[D - 1]);
        dy[0] = vd;
        dy[D - 1] = self.accel1(t, v);
    }
    #[inline(always)]
    fn deviation(&self) -> bool {
        DEVIATION
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.motion.reference(t, out)
    }
    fn fallen(&self, q: &[f64]) -> bool {
        q[0].abs() >= FALL_ANGLE
    }
    #[inline(always)]
    fn may_fall(&self, max_abs: &[(f64, f64)]) -> bool {
        max_abs[0].1 >= FALL_ANGLE
    }
}

/// The exact model of an `N`-link [`Chain`] (N = 2, 3; any bodies, any joint damping),
/// formulation fixed at compile time.
pub(crate) struct ChainModel<'a, M: ?Sized, const N: usize, const DEVIATION: bool> {
    pub(crate) motion: &'a M,
    pub(crate) kernel: ChainDynamics<N>,
}

impl<M: CartMotion + ?Sized, const N: usize, const DEVIATION: bool>
    ChainModel<'_, M, N, DEVIATION>
{
    /// `[v', v'']` at `(t, [v, v'])` (`D = 2N`, checked by the caller before the model is
    /// built), out of line like the pendulum's, reading the state and writing its derivative
    /// in place: no copies of either on the stepper's side.
    #[inline(never)]
    fn rhs_n<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        let (v, vd) = y.split_at(N);
        let (v, vd): (&[f64; N], &[f64; N]) = (
            v.try_into().expect("D = 2N"),
            vd[..N].try_into().expect("D = 2N"),
        );
        let a = self.accel_n(t, v, vd);
        dy[..N].copy_from_slice(vd);
        dy[N..2 * N].copy_from_slice(&a);
    }

    /// v'' at `(t, v, v')` (v = θ, or η = θ − θ_r): the body of [`rhs_n`](Self::rhs_n), and of
    /// [`Model::accel`] (once per run, for the first step's derivative).
    #[inline(always)]
    fn accel_n(&self, t: f64, v: &[f64; N], vd: &[f64; N]) -> [f64; N] {
        let u = self.motion.acceleration(t);
        if DEVIATION {
            let mut r = [[0.0; 3]; N];
            self.motion.reference(t, &mut r);
            let mut q = [0.0; N];
            let mut qd = [0.0; N];
            for i in 0..N {
                q[i] = r[i][0] + v[i];
                qd[i] = r[i][1] + vd[i];
            }
            let mut a = self.kernel.acceleration(&q, &qd, u);
            for i in 0..N {
                a[i] -= r[i][2];
            }
            a
        } else {
            self.kernel.acceleration(v, vd, u)
        }
    }
}

impl<M: CartMotion + ?Sized, const N: usize, const DEVIATION: bool> Model
    for ChainModel<'_, M, N, DEVIATION>
{
    const FALLS: bool = true;
    #[inline(always)]
    fn n(&self) -> usize {
        N
    }
    #[inline(always)]
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]) {
        let mut a = [0.0; N];
        let mut b = [0.0; N];
        a.copy_from_slice(&v[..N]);
        b.copy_from_slice(&vd[..N]);
        out[..N].copy_from_slice(&self.accel_n(t, &a, &b));
    }
    #[inline(always)]
    fn rhs<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        self.rhs_n(t, y, dy);
    }
    #[inline(always)]
    fn deviation(&self) -> bool {
        DEVIATION
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.motion.reference(t, out)
    }
    fn fallen(&self, q: &[f64]) -> bool {
        q[..N].iter().any(|t| t.abs() >= FALL_ANGLE)
    }
    #[inline(always)]
    fn may_fall(&self, max_abs: &[(f64, f64)]) -> bool {
        max_abs[..N].iter().any(|m| m.1 >= FALL_ANGLE)
    }
}

impl<M: CartMotion + ?Sized, P: Plant + ?Sized> Model for Exact<'_, M, P> {
    const FALLS: bool = true;
    #[inline(always)]
    fn n(&self) -> usize {
        self.n
    }
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    #[inline(always)]
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]) {
        let u = self.motion.acceleration(t);
        if !self.deviation {
            self.plant.acceleration(v, vd, u, out);
            return;
        }
        let mut r = [[0.0; 3]; MAX_COORDINATES];
        let r = &mut r[..self.n];
        self.motion.reference(t, r);
        self.plant.deviation_acceleration(r, v, vd, u, out);
    }
    fn deviation(&self) -> bool {
        self.deviation
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.motion.reference(t, out)
    }
    fn fallen(&self, q: &[f64]) -> bool {
        self.plant.fallen(q)
    }
}

/// The linear model (T1.2) / (T7.3) in q.
pub(crate) struct Linear<'a, M: ?Sized, P: ?Sized> {
    pub(crate) motion: &'a M,
    pub(crate) plant: &'a P,
    pub(crate) n: usize,
}

impl<M: CartMotion + ?Sized, P: Plant + ?Sized> Model for Linear<'_, M, P> {
    const FALLS: bool = false;
    #[inline(always)]
    fn n(&self) -> usize {
        self.n
    }
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    #[inline(always)]
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]) {
        self.plant
            .linear_acceleration(v, vd, self.motion.acceleration(t), out);
    }
    fn deviation(&self) -> bool {
        false
    }
    fn reference(&self, _t: f64, _out: &mut [[f64; 3]]) {}
    fn fallen(&self, _q: &[f64]) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    #[test]
    fn the_dedicated_kernels_are_found_behind_any_pointer() {
        use sta_core::{Chain, Kernel, Pendulum};
        let p = Pendulum::new(2.5).unwrap();
        let c = Chain::new(vec![1.0, 0.7], vec![1.0, 0.4]).unwrap();
        let (dp, dc): (Arc<dyn Plant>, Box<dyn Plant>) = (Arc::new(p), Box::new(c.clone()));
        let pendulum = Some(Kernel::Pendulum(p.dynamics()));
        assert_eq!(p.kernel(), pendulum);
        assert_eq!((*dp).kernel(), pendulum);
        assert_eq!(dp.kernel(), pendulum);
        let chain = ChainDynamics::<2>::new(&c).map(Kernel::Chain2);
        assert!(chain.is_some());
        assert_eq!(c.kernel(), chain);
        assert_eq!((*dc).kernel(), chain);
        assert_eq!(dc.kernel(), chain);
    }
}
