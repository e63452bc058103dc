//! The hoisting crane under the trackers (`docs/theory.md` §11.1): the trolley is the
//! controllers' input, the rope follows the design's profile as commanded. The exact model
//! (T11.1) with l(t) prescribed replaces the constant-length plant in the closed loop, its
//! linearisation along the reference replaces (T9.2) in the TVLQR's Riccati equation, and a
//! true plant of another length is the load hung δ lower below the hook throughout (T11.17).

use sta_core::{CartMotion, HoistProfile, Orientation, Pendulum, Plant};

use crate::error::TrackError;

/// The rope of a hoisting move as the closed loop sees it: the profile l(t), the offset δ of
/// the load below the hook (m) and gravity (m/s²).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rope {
    profile: HoistProfile,
    offset: f64,
    g: f64,
}

impl Rope {
    /// The rope of `motion` as designed (δ = 0); `None` when the motion does not hoist.
    pub(crate) fn of(motion: &dyn CartMotion) -> Option<Self> {
        let profile = *motion.rope()?;
        let g = motion.plant().point_pendulum()?.g();
        Some(Self {
            profile,
            offset: 0.0,
            g,
        })
    }

    /// The same rope with the load of `plant` (a pendulum of the length at the start plus δ):
    /// δ = l_plant − l(0) (T11.17).
    pub(crate) fn for_plant(&self, plant: &(impl Plant + ?Sized)) -> Result<Self, TrackError> {
        let p = plant
            .point_pendulum()
            .filter(|p| p.orientation() == Orientation::Hanging && plant.coordinates() == 1)
            .ok_or(TrackError::Hoisting(
                "the true plant is the hanging load on the rope: --plant-l, no --plant",
            ))?;
        let rope = Self {
            offset: p.l() - self.profile.initial(),
            g: p.g(),
            ..*self
        };
        // a load hung above the hook by more than the shortest rope has no rope left
        let shortest = self.profile.initial().min(self.profile.final_length()) + rope.offset;
        if shortest <= 0.0 {
            return Err(TrackError::InvalidInput {
                name: "plant-l",
                value: p.l(),
                reason: "leaves no rope at the hoist's shortest length",
            });
        }
        Ok(rope)
    }

    /// `(l, l')` of the true rope at `t` (m, m/s).
    fn length(&self, t: f64) -> (f64, f64) {
        let s = self.profile.state(t);
        (s.position + self.offset, s.velocity)
    }

    /// θ'' of (T11.1) at `t` for the trolley's acceleration `u` (rad/s²).
    pub(crate) fn acceleration(&self, t: f64, theta: f64, theta_dot: f64, u: f64) -> f64 {
        let (l, ld) = self.length(t);
        (-u * theta.cos() - 2.0 * ld * theta_dot - self.g * theta.sin()) / l
    }

    /// The input column `∂θ''/∂u = −cos θ / l` of (T11.1) at `t` in the state layout
    /// `(x0, x0', θ, θ')` (`b` of length 4).
    pub(crate) fn input_column(&self, t: f64, theta: f64, b: &mut [f64]) {
        let (l, _) = self.length(t);
        b[..4].copy_from_slice(&[0.0, 1.0, 0.0, -theta.cos() / l]);
    }

    /// The linearisation of (T11.1) at `(t, θ, u)` (it does not depend on θ'): `a` row-major
    /// 4×4, `b` of length 4.
    pub(crate) fn linearise_into(&self, t: f64, theta: f64, u: f64, a: &mut [f64], b: &mut [f64]) {
        let (l, ld) = self.length(t);
        a[..16].iter_mut().for_each(|v| *v = 0.0);
        a[1] = 1.0;
        a[2 * 4 + 3] = 1.0;
        a[3 * 4 + 2] = (u * theta.sin() - self.g * theta.cos()) / l;
        a[3 * 4 + 3] = -2.0 * ld / l;
        self.input_column(t, theta, b);
    }

    /// The pendulum the load is after the hoisting: the final length plus δ, where the
    /// terminal regulator holds it and Θ is measured (T11.11).
    pub(crate) fn final_pendulum(&self) -> Result<Pendulum, TrackError> {
        Ok(Pendulum::new(self.profile.final_length() + self.offset)?
            .with_gravity(self.g)?
            .with_orientation(Orientation::Hanging))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::{HoistMove, Move};

    fn rope() -> Rope {
        let profile = HoistProfile::new(8.0, 3.0, 0.0, 20.0).unwrap();
        let m = HoistMove::new(Move::new(20.0, 20.0).unwrap(), profile, 9.81).unwrap();
        Rope::of(&m).unwrap()
    }

    #[test]
    fn the_linearisation_is_the_models_derivative() {
        let r = rope();
        let (t, th, thd, u) = (7.3, 0.2, -0.1, 0.4);
        let (mut a, mut b) = ([0.0; 16], [0.0; 4]);
        r.linearise_into(t, th, u, &mut a, &mut b);
        let h = 1e-6;
        let d = |f: &dyn Fn(f64) -> f64| (f(h) - f(-h)) / (2.0 * h);
        let dth = d(&|e| r.acceleration(t, th + e, thd, u));
        let dthd = d(&|e| r.acceleration(t, th, thd + e, u));
        let du = d(&|e| r.acceleration(t, th, thd, u + e));
        assert!((a[14] - dth).abs() < 1e-8, "{} {dth}", a[14]);
        assert!((a[15] - dthd).abs() < 1e-8, "{} {dthd}", a[15]);
        assert!((b[3] - du).abs() < 1e-8, "{} {du}", b[3]);
        assert!(a[15] > 0.0, "a shortening rope pumps the swing");
    }

    #[test]
    fn a_longer_plant_hangs_the_load_lower() {
        let hanging = |l: f64| {
            Pendulum::new(l)
                .unwrap()
                .with_orientation(Orientation::Hanging)
        };
        let r = rope().for_plant(&hanging(8.5)).unwrap();
        assert_eq!(r.final_pendulum().unwrap().l(), 3.5);
        assert!(rope().for_plant(&hanging(4.0)).is_err());
        assert!(rope().for_plant(&Pendulum::new(8.0).unwrap()).is_err());
    }
}
