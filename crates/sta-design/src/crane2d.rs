//! The 2-D crane's designs (`docs/theory.md` §11.2): a move of `(d_x, d_y)` in one tf, the
//! linear design per axis through the one [`Designer`] (each axis its own choice and limits, the
//! y axis a second input channel of the trolley), limits on the vector's magnitude met by
//! splitting them along the line (T11.41), and the exact design by shooting with both inputs
//! (`sta_exact::crane2d`), validated on the spherical pendulum of `sta_sim::crane2d`.

use sta_core::{CartMotion, Channel, EndState, Move, MultiChannelMotion, Orientation, Pendulum};
use sta_exact::crane2d::{exact_crane2d, Crane2dExactDesign};
use sta_sim::{simulate_crane2d, Crane2dOutcome, Crane2dTrace, SimSettings, SwingState};

use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::designer::Designer;
use crate::error::DesignError;
use crate::plant::PlantSpec;

/// Limits on the trolley's vector `(x0, y0)`: its speed, acceleration and jerk magnitudes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MagnitudeLimits {
    /// `√(x0'² + y0'²) ≤ v_max`, m/s.
    pub v_max: Option<f64>,
    /// `√(x0''² + y0''²) ≤ a_max`, m/s².
    pub a_max: Option<f64>,
    /// `√(x0'''² + y0'''²) ≤ j_max`, m/s³.
    pub j_max: Option<f64>,
}

impl MagnitudeLimits {
    fn is_empty(&self) -> bool {
        self.v_max.is_none() && self.a_max.is_none() && self.j_max.is_none()
    }
}

/// A 2-D move: the plant (a single hanging pendulum), the displacement per axis (m), one
/// duration (s), each axis's design choice (its limits per axis), limits on the magnitude and
/// the swing at the start.
#[derive(Debug, Clone)]
pub struct Crane2dSpec {
    /// The plant: one hanging point pendulum (the rope), no cart mass.
    pub plant: PlantSpec,
    /// `(d_x, d_y)`, m.
    pub d: [f64; 2],
    /// The move's duration, s.
    pub tf: f64,
    /// The design choice of the x axis and of the y axis.
    pub choice: [DesignChoice; 2],
    /// Limits on the trolley's vector.
    pub magnitude: MagnitudeLimits,
    /// The swing at the start (rest by default).
    pub start: SwingState,
}

impl Crane2dSpec {
    /// The move of `d` (m per axis) in `tf` (s) on `plant`, both axes designed by `choice`.
    pub fn new(plant: PlantSpec, d: [f64; 2], tf: f64, choice: DesignChoice) -> Self {
        Self {
            plant,
            d,
            tf,
            choice: [choice.clone(), choice],
            magnitude: MagnitudeLimits::default(),
            start: SwingState::default(),
        }
    }

    /// The hanging pendulum the 2-D crane swings as, or why the plant is not one.
    pub fn pendulum(&self) -> Result<Pendulum, DesignError> {
        let plant = self.plant.build()?;
        match plant.point_pendulum() {
            Some(p)
                if plant.coordinates() == 1
                    && plant.cart_force_model().is_none()
                    && p.orientation() == Orientation::Hanging =>
            {
                Ok(p)
            }
            _ => Err(DesignError::Input(
                "the 2-D crane (--d X,Y) is a single hanging point pendulum without a cart mass: \
                 give one --l and --system hanging"
                    .into(),
            )),
        }
    }

    /// Each axis's choice with the magnitude limits split along the line (T11.41):
    /// `a_max,i = a_max |d_i| / D`, the tighter of it and the axis's own.
    fn axis_choices(&self) -> Result<[DesignChoice; 2], DesignError> {
        if self.magnitude.is_empty() {
            return Ok(self.choice.clone());
        }
        let big = self.d[0].hypot(self.d[1]);
        if self.start != SwingState::default() || big == 0.0 {
            return Err(DesignError::Input(
                "a limit on the trolley's magnitude (--v-max-norm, --a-max-norm, --j-max-norm) \
                 is met by splitting it along the line of a move from rest: give per-axis limits \
                 for a start that swings or a move of zero length"
                    .into(),
            ));
        }
        let mut out = self.choice.clone();
        for (axis, choice) in out.iter_mut().enumerate() {
            let share = self.d[axis].abs() / big;
            let tighter = |own: Option<f64>, norm: Option<f64>| match (own, norm) {
                (o, None) => o,
                (None, Some(n)) => Some(n * share),
                (Some(o), Some(n)) => Some(o.min(n * share)),
            };
            let m = self.magnitude;
            let l = &mut choice.limits;
            // an axis that does not move keeps its own limits: it stands still
            if share > 0.0 {
                l.v_max = tighter(l.v_max, m.v_max);
                l.a_max = tighter(l.a_max, m.a_max);
                l.j_max = tighter(l.j_max, m.j_max);
            }
        }
        Ok(out)
    }
}

/// The trolley's two axes as one motion of the channels [`Channel::CartX`] and
/// [`Channel::CartY`].
pub struct Trolley2d {
    /// The motion along x.
    pub x: Box<dyn CartMotion>,
    /// The motion along y.
    pub y: Box<dyn CartMotion>,
}

impl MultiChannelMotion for Trolley2d {
    fn channels(&self) -> &[Channel] {
        &[Channel::CartX, Channel::CartY]
    }

    fn duration(&self) -> f64 {
        self.x.duration().max(self.y.duration())
    }

    fn channel(&self, channel: Channel, t: f64) -> Option<sta_core::CartState> {
        match channel {
            Channel::CartX => Some(self.x.cart(t)),
            Channel::CartY => Some(self.y.cart(t)),
            Channel::RopeLength => None,
        }
    }
}

impl Trolley2d {
    /// The peaks of the trolley's speed, acceleration and jerk magnitudes (m/s, m/s², m/s³)
    /// on `points` evenly spaced instants of `[0, tf]`.
    pub fn peak_magnitudes(&self, points: usize) -> [f64; 3] {
        let tf = self.duration();
        let n = points.max(3);
        let mut peak = [0.0f64; 3];
        for i in 0..n {
            // just inside the ends: the one-sided values there
            let t = (tf * i as f64 / (n - 1) as f64).clamp(tf * 1e-12, tf * (1.0 - 1e-12));
            let (a, b) = (self.x.cart(t), self.y.cart(t));
            peak[0] = peak[0].max(a.velocity.hypot(b.velocity));
            peak[1] = peak[1].max(a.acceleration.hypot(b.acceleration));
            peak[2] = peak[2].max(a.jerk.hypot(b.jerk));
        }
        peak
    }

    /// Both axes simulated on the 2-D crane of `pendulum` from `start`, on the exact and the
    /// linear model, traced at `samples` (s).
    pub fn simulate(
        &self,
        pendulum: &Pendulum,
        start: SwingState,
        settings: &SimSettings,
        samples: &[f64],
    ) -> Result<(Crane2dOutcome, Crane2dTrace), DesignError> {
        Ok(simulate_crane2d(
            self.x.as_ref(),
            self.y.as_ref(),
            pendulum,
            start,
            settings,
            samples,
        )?)
    }
}

/// Designs both axes of `spec` on the linear model (T11.34), each through the [`Designer`] with
/// its own choice (and the magnitude limits split along the line): exact on the linear model,
/// with the coupling of (T11.32)–(T11.33) left for the exact model to show.
pub fn design_linear(spec: &Crane2dSpec) -> Result<Trolley2d, DesignError> {
    spec.pendulum()?;
    if !spec.d.iter().all(|d| d.is_finite()) {
        return Err(DesignError::Input(
            "the 2-D move's --d X,Y must be finite".into(),
        ));
    }
    for choice in &spec.choice {
        if choice.hoist.is_some() {
            return Err(DesignError::Input(
                "a 2-D move (--d X,Y) keeps the rope's length: it does not take --l-final".into(),
            ));
        }
        // an exact design per axis would answer the planar model: the 2-D exact design is
        // design_exact, from the linear design per axis
        if let Some(a) = &choice.ansatz {
            if sta_exact::is_exact_name(a) || a == crate::SHOOTING || a.starts_with("optimal") {
                return Err(DesignError::Input(format!(
                    "the 2-D move designs each axis on the linear model; '{a}' is a planar exact \
                     design: ask for the 2-D exact design instead"
                )));
            }
        }
    }
    let choices = spec.axis_choices()?;
    let s = spec.start;
    let starts = [(s.alpha, s.alpha_dot), (s.beta, s.beta_dot)];
    let mut axes = Vec::with_capacity(2);
    for axis in 0..2 {
        let mut designer = Designer::new(choices[axis].clone())?;
        let (theta, omega) = starts[axis];
        if theta != 0.0 || omega != 0.0 {
            let start = EndState {
                theta: vec![theta],
                omega: vec![omega],
                ..EndState::default()
            };
            designer = designer.with_ends(start, EndState::default());
        }
        axes.push(designer.design(&spec.plant, Move::new(spec.d[axis], spec.tf)?)?);
    }
    let y = axes.pop().map(Designed::into_motion);
    let x = axes.pop().map(Designed::into_motion);
    match (x, y) {
        (Some(x), Some(y)) => Ok(Trolley2d { x, y }),
        _ => Err(DesignError::Numerical("a 2-D move has two axes".into())),
    }
}

/// The exact 2-D design of `spec` (§11.2, (T11.38)–(T11.40)): the linear design per axis,
/// corrected by shooting with both inputs on the exact model until the load ends at rest.
pub fn design_exact(spec: &Crane2dSpec, settings: &SimSettings) -> Result<Exact2d, DesignError> {
    let pendulum = spec.pendulum()?;
    let linear = design_linear(spec)?;
    let Crane2dExactDesign {
        x,
        y,
        iterations,
        residual,
    } = exact_crane2d(linear.x, linear.y, &pendulum, spec.start, settings)?;
    Ok(Exact2d {
        trolley: Trolley2d {
            x: Box::new(x),
            y: Box::new(y),
        },
        iterations,
        residual,
    })
}

/// The exact 2-D design: the corrected trolley and how the shooting ended.
pub struct Exact2d {
    /// Both corrected axes.
    pub trolley: Trolley2d,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The largest end residual on the exact model (T11.40): rad, and rad/s times `√(l/g)`.
    pub residual: f64,
}
