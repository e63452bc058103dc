//! The cart plus plant as one state-space system (`docs/theory.md` (T9.1)–(T9.2)): the state
//! layout, the linearisation `A = ∂f/∂x`, `B = ∂f/∂u` from [`Plant::jacobian`], and the LQR
//! weights with defaults scaled to the plant.
//!
//! The state of a plant with `n` coordinates has `2n + 2` components, in this order:
//! `x = (x0, x0', q_1 … q_n, q_1' … q_n')` — cart position (m) and velocity (m/s), then the
//! coordinates (rad) and their rates (rad/s). The input is the cart's acceleration `u = x0''`.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use sta_core::{Plant, MAX_COORDINATES};

use crate::error::{non_negative, positive, TrackError};

/// The largest state a controller sees (`2·MAX_COORDINATES + 2`): scratch lives on the stack.
pub const MAX_STATE: usize = 2 * MAX_COORDINATES + 2;

/// Number of state components `2n + 2` of a plant with `n` coordinates.
pub fn state_size(plant: &(impl Plant + ?Sized)) -> usize {
    2 * plant.coordinates() + 2
}

/// Writes the linearisation of (T9.1) at `(q, q', u)` (T9.2): `a` row-major `(2n+2)²`, `b` of
/// length `2n + 2`. Rows: `x0' = v`, `v' = u`, `q' = q̇`, `q̇' = f(q, q̇, u)` linearised by
/// [`Plant::jacobian`].
pub(crate) fn linearise_into(
    plant: &(impl Plant + ?Sized),
    q: &[f64],
    qd: &[f64],
    u: f64,
    a: &mut [f64],
    b: &mut [f64],
) {
    let n = plant.coordinates();
    let m = 2 * n + 2;
    let mut dq = [0.0; MAX_COORDINATES * MAX_COORDINATES];
    let mut dqd = [0.0; MAX_COORDINATES * MAX_COORDINATES];
    let mut du = [0.0; MAX_COORDINATES];
    plant.jacobian(
        &q[..n],
        &qd[..n],
        u,
        &mut dq[..n * n],
        &mut dqd[..n * n],
        &mut du[..n],
    );
    a[..m * m].iter_mut().for_each(|v| *v = 0.0);
    b[..m].iter_mut().for_each(|v| *v = 0.0);
    a[1] = 1.0;
    b[1] = 1.0;
    for i in 0..n {
        a[(2 + i) * m + 2 + n + i] = 1.0;
        let row = (2 + n + i) * m;
        for j in 0..n {
            a[row + 2 + j] = dq[i * n + j];
            a[row + 2 + n + j] = dqd[i * n + j];
        }
        b[2 + n + i] = du[i];
    }
}

/// The input column `B` of (T9.2) alone (`b` of length `2n + 2`): `∂q''/∂u` by the same
/// central difference as [`Plant::jacobian`]'s default, two evaluations of the exact model.
pub(crate) fn input_column(
    plant: &(impl Plant + ?Sized),
    q: &[f64],
    qd: &[f64],
    u: f64,
    b: &mut [f64],
) {
    let n = plant.coordinates();
    let mut plus = [0.0; MAX_COORDINATES];
    let mut minus = [0.0; MAX_COORDINATES];
    let step = f64::EPSILON.cbrt() * u.abs().max(1.0);
    plant.acceleration(&q[..n], &qd[..n], u + step, &mut plus[..n]);
    plant.acceleration(&q[..n], &qd[..n], u - step, &mut minus[..n]);
    b[..2 * n + 2].iter_mut().for_each(|v| *v = 0.0);
    b[1] = 1.0;
    for i in 0..n {
        b[2 + n + i] = (plus[i] - minus[i]) / (2.0 * step);
    }
}

/// The linearisation `(A, B)` of the cart plus `plant` at `(q, q', u)` (T9.2), state layout of
/// the module documentation.
///
/// ```
/// use sta_core::Pendulum;
/// use sta_track::model::linearise;
/// // the inverted pendulum at rest: θ'' = (g/l) θ − u/l
/// let (a, b) = linearise(&Pendulum::new(2.0)?, &[0.0], &[0.0], 0.0);
/// assert!((a[(3, 2)] - 9.81 / 2.0).abs() < 1e-8 && (b[3] + 0.5).abs() < 1e-9);
/// assert_eq!((a[(0, 1)], b[1]), (1.0, 1.0));
/// # Ok::<(), sta_core::CoreError>(())
/// ```
pub fn linearise(
    plant: &(impl Plant + ?Sized),
    q: &[f64],
    qd: &[f64],
    u: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let m = state_size(plant);
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    linearise_into(plant, q, qd, u, &mut a, &mut b);
    (
        DMatrix::from_row_slice(m, m, &a),
        DMatrix::from_column_slice(m, 1, &b),
    )
}

/// The plant's own scales, which make the default weights dimensionless (T9.6): the slowest
/// mode's frequency `ω` and a length `ℓ = √(range/2)/ω` (`range` from
/// [`Plant::excitation_range`]; `ℓ = l` for the single pendulum, 1 m when the range is not
/// finite).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantScales {
    /// ω of the slowest mode, rad/s.
    pub omega: f64,
    /// Length scale ℓ, m.
    pub length: f64,
}

impl PlantScales {
    /// The scales of `plant`.
    pub fn of(plant: &(impl Plant + ?Sized)) -> Self {
        let omega = plant
            .flat()
            .modes
            .first()
            .map(|m| m.omega())
            .filter(|w| w.is_finite() && *w > 0.0)
            .unwrap_or(1.0);
        let range = plant.excitation_range();
        let length = if range.is_finite() && range > 0.0 {
            (0.5 * range).sqrt() / omega
        } else {
            1.0
        };
        Self { omega, length }
    }
}

/// The LQR weights `Q` (on the state deviation) and `R` (on the input), shared by the
/// time-varying tracker and the time-invariant regulators (T9.6).
///
/// By default they are dimensionless weights on the plant's own scales ([`PlantScales`]):
/// `xᵀQx + R u² = q_cart (x0/ℓ)² + q_cart (x0'/(ℓω))² + Σ_i [q_angle θ_i² + q_rate (θ_i'/ω)²] +
/// r (u/(ℓω²))²`, with defaults `q_cart = 1`, `q_angle = 1`, `q_rate = 0.1`, `r = 1`. For the
/// paper's pendulum (l = 10 m) that is, up to a common factor, `Q = diag(0.96, 0.98, 96, 9.8)`,
/// `R = 1`. [`Weights::diagonal`] sets `Q` and `R` in SI units instead.
///
/// ```
/// use sta_core::Pendulum;
/// use sta_track::Weights;
/// let (q, r) = Weights::default().matrices(&Pendulum::new(10.0)?)?;
/// assert!((q[(2, 2)] / r - 96.24).abs() < 0.01);
/// let (q, r) = Weights::diagonal(vec![1.0, 1.0, 100.0, 10.0], 1.0).matrices(&Pendulum::new(10.0)?)?;
/// assert_eq!((q[(2, 2)], r), (100.0, 1.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    q_cart: f64,
    q_angle: f64,
    q_rate: f64,
    r: f64,
    explicit: Option<(Vec<f64>, f64)>,
}

impl Default for Weights {
    fn default() -> Self {
        Self {
            q_cart: 1.0,
            q_angle: 1.0,
            q_rate: 0.1,
            r: 1.0,
            explicit: None,
        }
    }
}

impl Weights {
    /// `Q = diag(q)` (SI units, `2n + 2` entries in the state order) and `R = r`.
    pub fn diagonal(q: Vec<f64>, r: f64) -> Self {
        Self {
            explicit: Some((q, r)),
            ..Self::default()
        }
    }

    /// Weight on the cart's position and velocity (dimensionless, default 1; `--q-cart`).
    pub fn q_cart(mut self, value: f64) -> Self {
        self.q_cart = value;
        self
    }

    /// Weight on every angle (dimensionless, default 1; `--q-angle`).
    pub fn q_angle(mut self, value: f64) -> Self {
        self.q_angle = value;
        self
    }

    /// Weight on every angular rate (dimensionless, default 0.1).
    pub fn q_rate(mut self, value: f64) -> Self {
        self.q_rate = value;
        self
    }

    /// Weight on the input (dimensionless, default 1; `--r`).
    pub fn r(mut self, value: f64) -> Self {
        self.r = value;
        self
    }

    /// `Q` (`(2n+2)²`, diagonal) and `R` in SI units for `plant`.
    pub fn matrices(
        &self,
        plant: &(impl Plant + ?Sized),
    ) -> Result<(DMatrix<f64>, f64), TrackError> {
        let n = plant.coordinates();
        let m = 2 * n + 2;
        if let Some((q, r)) = &self.explicit {
            if q.len() != m {
                return Err(TrackError::Dimension(format!(
                    "Q has {} diagonal entries, the state {m}",
                    q.len()
                )));
            }
            for &v in q {
                non_negative("Q", v)?;
            }
            return Ok((
                DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(q)),
                positive("R", *r)?,
            ));
        }
        let q_cart = non_negative("q_cart", self.q_cart)?;
        let q_angle = non_negative("q_angle", self.q_angle)?;
        let q_rate = non_negative("q_rate", self.q_rate)?;
        let r = positive("r", self.r)?;
        let PlantScales { omega, length } = PlantScales::of(plant);
        let mut d = vec![0.0; m];
        d[0] = q_cart / (length * length);
        d[1] = q_cart / (length * omega).powi(2);
        for i in 0..n {
            d[2 + i] = q_angle;
            d[2 + n + i] = q_rate / (omega * omega);
        }
        let accel = length * omega * omega;
        Ok((
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(d)),
            r / (accel * accel),
        ))
    }
}
