//! A residual bound over a range of one plant parameter, as a description (`--insensitive
//! l=-10%:+10% --residual-max 0.5`), and its check on the exact model (`docs/theory.md` §7.8,
//! (T7.10)–(T7.13)).
//!
//! The parameter is the common length scale `l`, one link's length `lK`, gravity `g` or one
//! link's mass `mK` (K = 1 at the cart); the range is a pair of relative changes. The design
//! bounds the linear model's residual at sampled values ([`sta_optim::Insensitivity`], a
//! second-order cone each); [`check_exact`] then simulates the exact model at every sample
//! and at the midpoints between them.
//! The linear model being an approximation, the exact residual can exceed the bound by a
//! little: [`Designer`](crate::Designer) tightens the linear bound by the measured ratio and
//! designs again, a few times (T7.13), and says so when the exact model still exceeds it.

use serde::{Deserialize, Serialize};
use sta_core::{CartMotion, Plant};
use sta_optim::{ExactResidual, Insensitivity, RangeReport, RangeSample};
use sta_sim::{SimSettings, Simulator};

use crate::error::DesignError;
use crate::plant::PlantSpec;

/// Fewest sampled values of a range (the count is chosen by the phase the fastest mode sweeps
/// over the range, see [`InsensitivitySpec::ratios`]).
pub const MIN_SAMPLES: usize = 11;
/// Most sampled values chosen automatically.
pub const MAX_AUTO_SAMPLES: usize = 41;

/// A parameter of the plant that a range varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeParameter {
    /// Every length by one factor (`l`).
    Lengths,
    /// The length of link K, 1-based (`lK`).
    Length(usize),
    /// Gravity (`g`).
    Gravity,
    /// The mass of link K, 1-based (`mK`).
    Mass(usize),
}

impl RangeParameter {
    /// Parses `l`, `lK`, `g`, `mK`.
    pub fn parse(name: &str) -> Result<Self, DesignError> {
        let bad = || {
            DesignError::Input(format!(
                "invalid parameter '{name}': give l (every length), lK (link K's length), g or \
                 mK (link K's mass), K = 1 at the cart"
            ))
        };
        let index = |rest: &str| -> Result<usize, DesignError> {
            rest.parse::<usize>()
                .ok()
                .filter(|&k| k >= 1)
                .ok_or_else(bad)
        };
        match name {
            "l" => Ok(Self::Lengths),
            "g" => Ok(Self::Gravity),
            _ if name.starts_with('l') => Ok(Self::Length(index(&name[1..])?)),
            _ if name.starts_with('m') => Ok(Self::Mass(index(&name[1..])?)),
            _ => Err(bad()),
        }
    }
}

/// `--insensitive PARAM=LO:HI` with `--residual-max DEG`: the bound on the residual Θ over the
/// parameter's range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InsensitivitySpec {
    /// `l`, `lK`, `g` or `mK`.
    pub parameter: String,
    /// The lowest relative change (−0.1 for −10 %), above −1.
    pub lo: f64,
    /// The highest relative change, at least `lo`.
    pub hi: f64,
    /// The bound on Θ at every sample, degrees in (0, 90).
    pub residual_max_deg: f64,
    /// Sampled values; `None` chooses them (11 to 41, by the phase the fastest mode sweeps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
}

/// Parses a relative change: `-10%`, `+5%` or a fraction `-0.1`.
fn relative(text: &str) -> Option<f64> {
    let t = text.trim();
    let v = match t.strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().ok()? / 100.0,
        None => t.parse::<f64>().ok()?,
    };
    v.is_finite().then_some(v)
}

impl InsensitivitySpec {
    /// Parses `PARAM=LO:HI` (`l=-10%:+10%`, `m2=-0.2:0.2`) with the bound `residual_max_deg`
    /// and an optional sample count, and checks it.
    pub fn parse(
        text: &str,
        residual_max_deg: f64,
        samples: Option<usize>,
    ) -> Result<Self, DesignError> {
        let bad = |why: &str| DesignError::Input(format!("invalid --insensitive '{text}': {why}"));
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| bad("write PARAM=LO:HI, e.g. l=-10%:+10%"))?;
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| bad("write the range as LO:HI, e.g. -10%:+10%"))?;
        let (lo, hi) = match (relative(lo), relative(hi)) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(bad("LO and HI are relative changes such as -10% or -0.1")),
        };
        let spec = Self {
            parameter: name.trim().to_string(),
            lo,
            hi,
            residual_max_deg,
            samples,
        };
        spec.validate()?;
        Ok(spec)
    }

    /// Checks the range, the bound and the sample count.
    pub fn validate(&self) -> Result<(), DesignError> {
        RangeParameter::parse(&self.parameter)?;
        let text = || format!("{}={}:{}", self.parameter, self.lo, self.hi);
        if !(self.lo > -1.0 && self.lo.is_finite() && self.hi.is_finite() && self.hi <= 10.0) {
            return Err(DesignError::Input(format!(
                "invalid --insensitive '{}': the changes must lie in (-100%, +1000%]",
                text()
            )));
        }
        if self.lo > self.hi {
            return Err(DesignError::Input(format!(
                "invalid --insensitive '{}': LO must not exceed HI",
                text()
            )));
        }
        let v = self.residual_max_deg;
        if !(v.is_finite() && v > 0.0 && v < 90.0) {
            return Err(DesignError::Input(format!(
                "invalid --residual-max {v}: must be an angle in degrees strictly between 0 \
                 and 90"
            )));
        }
        if let Some(n) = self.samples {
            if !(2..=sta_optim::insensitivity::MAX_SAMPLES).contains(&n) {
                return Err(DesignError::Input(format!(
                    "invalid --range-samples {n}: need 2 to {}",
                    sta_optim::insensitivity::MAX_SAMPLES
                )));
            }
        }
        Ok(())
    }

    /// `plant` with the parameter at `ratio` times its design value; refuses a parameter the
    /// plant does not have (a link beyond its last, a single pendulum's mass, which only
    /// scales its energy).
    pub fn perturbed(&self, plant: &PlantSpec, ratio: f64) -> Result<PlantSpec, DesignError> {
        perturbed(RangeParameter::parse(&self.parameter)?, plant, ratio)
    }

    /// The sampled ratios for a move of `tf` s on `plant`: evenly spaced over `[1 + lo, 1 +
    /// hi]`, as many as asked, or enough that the fastest mode's phase `ω tf` moves by at most
    /// π/16 between neighbours (11 to 41).
    pub fn ratios(&self, plant: &PlantSpec, tf: f64) -> Result<Vec<f64>, DesignError> {
        let (a, b) = (1.0 + self.lo, 1.0 + self.hi);
        if a == b {
            return Ok(vec![a]);
        }
        let n = match self.samples {
            Some(n) => n,
            None => {
                let fastest = |r: f64| -> Result<f64, DesignError> {
                    Ok(self
                        .perturbed(plant, r)?
                        .build()?
                        .flat()
                        .modes
                        .iter()
                        .fold(0.0f64, |m, k| m.max(k.omega())))
                };
                let sweep = (fastest(b)? - fastest(a)?).abs() * tf;
                let steps = (sweep / (std::f64::consts::PI / 16.0)).ceil();
                (steps as usize + 1).clamp(MIN_SAMPLES, MAX_AUTO_SAMPLES)
            }
        };
        Ok((0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect())
    }

    /// The optimiser's constraint for a move of `tf` s designed on `plant`, with the linear
    /// bound `bound_deg` (the asked bound, or one tightened by the exact check).
    pub fn build(
        &self,
        plant: &PlantSpec,
        tf: f64,
        bound_deg: f64,
    ) -> Result<Insensitivity, DesignError> {
        let samples = self
            .ratios(plant, tf)?
            .into_iter()
            .map(|ratio| {
                Ok(RangeSample {
                    ratio,
                    plant: self.perturbed(plant, ratio)?.build()?,
                })
            })
            .collect::<Result<Vec<_>, DesignError>>()?;
        Ok(Insensitivity::new(
            self.parameter.clone(),
            samples,
            bound_deg,
        )?)
    }

    /// `l −10 %…+10 %`, for reports.
    pub fn describe(&self) -> String {
        format!(
            "{} {:+}%..{:+}%",
            self.parameter,
            round_percent(self.lo),
            round_percent(self.hi)
        )
    }
}

fn round_percent(x: f64) -> f64 {
    (x * 100.0 * 1e6).round() / 1e6
}

/// `plant` with `parameter` at `ratio` times its design value.
pub fn perturbed(
    parameter: RangeParameter,
    plant: &PlantSpec,
    ratio: f64,
) -> Result<PlantSpec, DesignError> {
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(DesignError::Input(format!(
            "invalid parameter ratio {ratio:e}: must be a positive, finite number"
        )));
    }
    match parameter {
        RangeParameter::Lengths => plant.scaled(ratio),
        RangeParameter::Gravity => plant.perturbed("g", None, ratio),
        RangeParameter::Length(k) => plant.perturbed("l", Some(k - 1), ratio),
        RangeParameter::Mass(k) => {
            if plant.links() == 1 && plant.build()?.point_pendulum().is_some() {
                return Err(DesignError::Input(
                    "invalid parameter 'm1': a single pendulum's motion does not depend on its \
                     mass (give l or g)"
                        .into(),
                ));
            }
            plant.perturbed("m", Some(k - 1), ratio)
        }
    }
}

/// The exact-model residual Θ (degrees) of `motion` on `plant`, and whether it fell: `None`
/// for an excitation beyond the measure's range or a fall.
pub fn exact_residual(
    sim: &Simulator,
    motion: &dyn CartMotion,
    plant: &(dyn Plant + 'static),
) -> Result<(Option<f64>, bool), DesignError> {
    let out = sim.simulate(motion, plant)?;
    Ok((
        (!out.fell()).then(|| out.fictitious_angle_deg()).flatten(),
        out.fell(),
    ))
}

/// Simulates the exact model under `motion` (designed on `plant`) at every sample of `report`
/// and at the midpoints between them, and records the residuals in `report` (default
/// simulator settings): the bound is checked between the samples too.
pub fn check_exact(
    report: &mut RangeReport,
    motion: &dyn CartMotion,
    spec: &InsensitivitySpec,
    plant: &PlantSpec,
) -> Result<(), DesignError> {
    let sim = Simulator::new(SimSettings::default())?;
    let exact = report
        .check_ratios()
        .into_iter()
        .map(|ratio| {
            let truth = spec.perturbed(plant, ratio)?.build()?;
            let (exact_deg, fell) = exact_residual(&sim, motion, &*truth)?;
            Ok(ExactResidual {
                ratio,
                exact_deg,
                fell,
            })
        })
        .collect::<Result<Vec<_>, DesignError>>()?;
    report.set_exact(exact);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_percentages_and_fractions() {
        let s = InsensitivitySpec::parse("l=-10%:+10%", 0.5, None).unwrap();
        assert_eq!((s.lo, s.hi), (-0.1, 0.1));
        let s = InsensitivitySpec::parse("m2=-0.2:0.2", 0.5, Some(9)).unwrap();
        assert_eq!(
            (s.parameter.as_str(), s.lo, s.samples),
            ("m2", -0.2, Some(9))
        );
        for bad in [
            "l",
            "l=1",
            "x=-1%:1%",
            "l0=-1%:1%",
            "l=5%:-5%",
            "l=-100%:0%",
            "l=a:b",
        ] {
            assert!(InsensitivitySpec::parse(bad, 0.5, None).is_err(), "{bad}");
        }
        assert!(InsensitivitySpec::parse("l=-1%:1%", 90.0, None).is_err());
    }

    #[test]
    fn perturbs_the_named_parameter() {
        let p = PlantSpec::chain(vec![8.0, 3.0], vec![50.0, 2000.0]).hanging();
        let at = |name: &str| {
            InsensitivitySpec::parse(&format!("{name}=-10%:10%"), 0.5, None)
                .unwrap()
                .perturbed(&p, 1.1)
                .unwrap()
        };
        assert_eq!(at("l").stored("l"), vec![8.0 * 1.1, 3.0 * 1.1]);
        assert_eq!(at("l2").stored("l"), vec![8.0, 3.0 * 1.1]);
        assert_eq!(at("m2").stored("m"), vec![50.0, 2000.0 * 1.1]);
        assert_eq!(at("g").g, p.g * 1.1);
        let s = InsensitivitySpec::parse("l3=-10%:10%", 0.5, None).unwrap();
        assert!(s.perturbed(&p, 1.1).is_err());
        let s = InsensitivitySpec::parse("m1=-10%:10%", 0.5, None).unwrap();
        assert!(s.perturbed(&PlantSpec::pendulum(1.0), 1.1).is_err());
    }
}
