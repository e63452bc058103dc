//! # sta-identify: the plant from a measured swing
//!
//! `docs/theory.md` §14.1 ((T14.1)–(T14.19)): a user knows the rope only roughly. From a
//! measured swing ([`Trace`]: θ(t) of a link, or the load's position, and for one link
//! optionally the cart's measured motion, which forces the swing) this crate fits the
//! modes (ω, ζ) and the plant's parameters — one link's effective length l = g/ω0² and joint
//! damping β = 2ζω0 m l² on the exact (nonlinear) model, or a chain's modes near rest — by
//! Levenberg–Marquardt, with 95 % confidence intervals from the Jacobian (residual variance ×
//! (JᵀJ)⁻¹), and gives the identified plant as the same [`PlantSpec`] the command line's
//! `--l/--m/--damping` fill ([`PlantFile`]).

mod error;
pub mod levenberg_marquardt;
mod modes;
mod report;
mod swing;
pub mod trace;

pub use error::IdentifyError;
pub use report::{Estimate, IdentifyReport, ModeEstimate, PlantFile, PLANT_FILE_FORMAT};
pub use trace::{Measured, Trace};

use sta_core::Orientation;
use sta_design::PlantSpec;

/// The two-sided 95 % quantile of the normal distribution, the limit of [`t95`] for many
/// samples.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The two-sided 95 % quantile of Student's t with `dof` degrees of freedom
/// (`docs/theory.md` (T14.40)): the intervals are value ± t95(N − P) σ, since σ comes from the
/// residual variance s² of N residuals less P parameters rather than from a known noise. The
/// Cornish–Fisher expansion about [`Z95`] to the third order in 1/ν: within 3e-3 of the
/// tabulated quantile at ν = 5 (2.5706), 2e-4 at 10 and 2e-6 from 30; below 5 degrees of
/// freedom the quantile of 5 (the fits need far more samples than parameters).
pub fn t95(dof: usize) -> f64 {
    let v = dof.max(5) as f64;
    let z = Z95;
    let (z3, z5, z7) = (z.powi(3), z.powi(5), z.powi(7));
    z + (z3 + z) / (4.0 * v)
        + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * v * v)
        + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * v * v * v)
}

/// What to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifySettings {
    /// Gravity, m/s².
    pub g: f64,
    /// Links of the plant: 1 (the exact free swing) or 2 (a hanging double's two modes).
    pub links: usize,
    /// Each link's mass, kg (for the damping in N m s/rad; default 1 kg).
    pub masses: Vec<f64>,
}

impl Default for IdentifySettings {
    fn default() -> Self {
        Self {
            g: sta_core::STANDARD_GRAVITY,
            links: 1,
            masses: Vec::new(),
        }
    }
}

/// What the fit found: the report and, for one link, the identified plant.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The figures.
    pub report: IdentifyReport,
    /// The plant, hanging, as the command line's options would describe it (one link).
    pub plant: Option<PlantSpec>,
}

/// A figure with its 95 % interval from `dof` degrees of freedom of the residuals.
fn estimate(value: f64, std: f64, dof: usize) -> Estimate {
    let k = t95(dof);
    Estimate {
        value,
        std,
        lo: value - k * std,
        hi: value + k * std,
    }
}

/// Fits the trace.
///
/// # Errors
/// [`IdentifyError::InvalidInput`] for bad settings, [`IdentifyError::Trace`] for a trace that
/// does not swing, [`IdentifyError::NoFit`] when the fit fails.
pub fn identify(trace: &Trace, settings: &IdentifySettings) -> Result<Identified, IdentifyError> {
    let g = settings.g;
    if !(g.is_finite() && g > 0.0) {
        return Err(IdentifyError::InvalidInput {
            name: "g",
            why: format!("{g} m/s^2: must be positive"),
        });
    }
    let mass = match settings.masses.as_slice() {
        [] => 1.0,
        [m, ..] if m.is_finite() && *m > 0.0 => *m,
        [m, ..] => {
            return Err(IdentifyError::InvalidInput {
                name: "m",
                why: format!("{m} kg: must be positive"),
            })
        }
    };
    match settings.links {
        1 => one_link(trace, g, mass),
        2 => chain_modes(trace, 2),
        n => Err(IdentifyError::InvalidInput {
            name: "links",
            why: format!("{n}: one link (the exact swing) or two (a double's modes)"),
        }),
    }
}

fn one_link(trace: &Trace, g: f64, mass: f64) -> Result<Identified, IdentifyError> {
    if trace.signals.len() != 1 {
        return Err(IdentifyError::Trace(
            "one link needs one signal (theta2 was given: fit a chain with --links 2)".into(),
        ));
    }
    let p0 = swing::first_guess(trace, g).ok_or_else(|| {
        IdentifyError::Trace(
            "the signal does not swing (fewer than three crossings of its mean)".into(),
        )
    })?;
    let accel = trace
        .cart_x
        .as_deref()
        .map_or_else(Vec::new, |x| swing::cart_acceleration(&trace.t, x));
    let model = swing::Swing { trace, g, accel };
    let scale = [p0[0], 0.01, 0.01, 0.01 * p0[0]];
    let fit = levenberg_marquardt::fit(&model, &p0, &scale)?;
    let dof = trace.t.len().saturating_sub(p0.len());
    let c = &fit.covariance;
    let (w, z) = (fit.p[0], fit.p[1]);
    let (sw, sz) = (c[(0, 0)].sqrt(), c[(1, 1)].sqrt());
    let l = g / (w * w);
    // delta method (T14.9): l = g/ω², β = 2ζ m g²/ω³
    let sl = 2.0 * l * sw / w;
    let beta = 2.0 * z * mass * g * g / w.powi(3);
    let (db_dz, db_dw) = (2.0 * mass * g * g / w.powi(3), -3.0 * beta / w);
    let sb =
        (db_dz * db_dz * c[(1, 1)] + db_dw * db_dw * c[(0, 0)] + 2.0 * db_dz * db_dw * c[(0, 1)])
            .max(0.0)
            .sqrt();
    let mut theta = vec![0.0; trace.t.len()];
    swing::simulate(&trace.t, &fit.p, g, &model.accel, &mut theta);
    let amplitude = theta
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .to_degrees();
    let report = IdentifyReport {
        model: match trace.cart_x {
            None => "exact free swing of one hanging link (nonlinear, viscous joint damping)",
            Some(_) => {
                "exact swing of one hanging link forced by the measured cart (nonlinear, viscous joint damping)"
            }
        }
        .into(),
        samples: trace.t.len(),
        modes: vec![ModeEstimate {
            omega_rad_s: estimate(w, sw, dof),
            zeta: estimate(z, sz, dof),
        }],
        length_m: vec![estimate(l, sl, dof)],
        damping_n_m_s_rad: vec![estimate(beta, sb, dof)],
        mass_kg: vec![mass],
        amplitude_deg: amplitude,
        residual_std: fit.residual_std,
        residual_unit: match trace.measured {
            Measured::Angle => "rad",
            Measured::LoadPosition => "m",
        }
        .into(),
        iterations: fit.iterations,
        confidence: 0.95,
    };
    if [w, z, l, beta, sw, sz, sl, sb]
        .iter()
        .any(|v| !v.is_finite())
    {
        return Err(IdentifyError::NoFit(
            "the fit's figures are not finite".into(),
        ));
    }
    let plant = PlantSpec::chain(vec![l], vec![mass])
        .with_gravity(g)
        .with_system(Orientation::Hanging)
        .with_parameter("damping", vec![beta.max(0.0)]);
    Ok(Identified {
        report,
        plant: Some(plant),
    })
}

fn chain_modes(trace: &Trace, modes: usize) -> Result<Identified, IdentifyError> {
    if trace.cart_x.is_some() {
        return Err(IdentifyError::Trace(
            "x_m (the cart's motion) is used by the one-link fit; a chain's modes are fitted from \
             a free swing with the cart at rest"
                .into(),
        ));
    }
    let w0 = modes::frequency_guess(trace, modes);
    if w0.len() < modes {
        return Err(IdentifyError::Trace(format!(
            "the periodogram shows {} peaks: {modes} modes were asked for",
            w0.len()
        )));
    }
    let model = modes::Modes { trace, modes };
    let signals = trace.signals.len();
    let mut p0 = Vec::new();
    let mut scale = Vec::new();
    for &w in &w0 {
        p0.extend([w, 0.01]);
        scale.extend([w, 0.01]);
    }
    // the amplitudes enter linearly: start them from a least-squares solve at the guessed modes
    let amp = trace
        .signals
        .iter()
        .flatten()
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .max(1e-9);
    for _ in 0..signals * modes {
        p0.extend([0.0, 0.0]);
        scale.extend([amp, amp]);
    }
    linear_amplitudes(trace, modes, &mut p0);
    let fit = levenberg_marquardt::fit(&model, &p0, &scale)?;
    let dof = (trace.t.len() * signals).saturating_sub(p0.len());
    let c = &fit.covariance;
    let mut found: Vec<ModeEstimate> = (0..modes)
        .map(|k| ModeEstimate {
            omega_rad_s: estimate(fit.p[2 * k], c[(2 * k, 2 * k)].sqrt(), dof),
            zeta: estimate(fit.p[2 * k + 1], c[(2 * k + 1, 2 * k + 1)].sqrt(), dof),
        })
        .collect();
    found.sort_by(|a, b| a.omega_rad_s.value.total_cmp(&b.omega_rad_s.value));
    let report = IdentifyReport {
        model: format!("{modes} damped modes near rest (linear)"),
        samples: trace.t.len(),
        modes: found,
        length_m: Vec::new(),
        damping_n_m_s_rad: Vec::new(),
        mass_kg: Vec::new(),
        amplitude_deg: trace
            .signals
            .iter()
            .flatten()
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .to_degrees(),
        residual_std: fit.residual_std,
        residual_unit: "rad".into(),
        iterations: fit.iterations,
        confidence: 0.95,
    };
    Ok(Identified {
        report,
        plant: None,
    })
}

/// The amplitudes (a, b) of every signal and mode by linear least squares at the modes in `p`.
fn linear_amplitudes(trace: &Trace, modes: usize, p: &mut [f64]) {
    let t = &trace.t;
    let cols = 2 * modes;
    let basis = nalgebra::DMatrix::from_fn(t.len(), cols, |i, c| {
        let (m, sin) = (c / 2, c % 2 == 1);
        let (w, z) = (p[2 * m], p[2 * m + 1]);
        let wd = w * (1.0 - z * z).sqrt();
        let tt = t[i] - t[0];
        let e = (-z * w * tt).exp();
        e * if sin {
            (wd * tt).sin()
        } else {
            (wd * tt).cos()
        }
    });
    // a failed solve leaves the amplitudes at zero: Levenberg–Marquardt starts from there
    let Ok(svd) = sta_core::builder::bounded_svd(basis, "the modes' amplitudes") else {
        return;
    };
    for (j, y) in trace.signals.iter().enumerate() {
        let rhs = nalgebra::DVector::from_column_slice(y);
        if let Ok(x) = svd.solve(&rhs, 1e-12) {
            for c in 0..cols {
                p[2 * modes + j * cols + c] = x[c];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::t95;

    #[test]
    fn the_t_quantile_meets_its_table() {
        // two-sided 95 % quantiles of Student's t (any statistics table)
        for (dof, table, within) in [
            (5, 2.570_582, 3e-3),
            (10, 2.228_139, 2e-4),
            (30, 2.042_272, 2e-6),
            (100, 1.983_972, 2e-6),
            (1000, 1.962_339, 2e-6),
        ] {
            assert!((t95(dof) - table).abs() < within, "{dof}: {}", t95(dof));
        }
        assert_eq!(t95(2), t95(5));
    }
}
